//! Timing of the hot-path dynamics on the amputee model in double support ("HT0T"):
//! (a) `forward_dynamics::<f64>`, (b) `forward_dynamics_jacobian`,
//! (c) `impact` and `impact_jacobian`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gaitopt_model::{
    forward_dynamics, forward_dynamics_jacobian, impact, impact_jacobian, ContactSet, Data,
    DynamicsJacobian, ImpactJacobian, JacobianWorkspace, Model, Stabilization,
};
use std::path::PathBuf;

fn setup() -> (Model, Vec<f64>, Vec<f64>, Vec<f64>) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../configs/models/amputee.toml");
    let model = Model::from_file(&path).expect("amputee model");
    let q = vec![0.1, 0.95, -0.05, 0.3, -0.2, 0.05, -0.25, -0.1, -0.1];
    let qd = vec![1.2, -0.05, 0.1, -0.8, 0.4, 0.3, 0.9, -0.6, 0.2];
    let mut u: Vec<f64> = model.muscles().iter().map(|m| 0.2 * m.f_iso).collect();
    u.push(0.05);
    (model, q, qd, u)
}

fn bench(c: &mut Criterion) {
    let (model, q, qd, u) = setup();
    let set = ContactSet::from_phase_name(&model, "HT0T").unwrap();
    let stab = Stabilization::NONE;
    let mut data = Data::<f64>::new(&model);
    c.bench_function("(a) forward_dynamics f64 HT0T", |b| {
        b.iter(|| {
            forward_dynamics(
                &model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&u),
                &set,
                stab,
            )
            .unwrap();
            black_box(data.qdd[0])
        })
    });
    let mut ws = JacobianWorkspace::new(&model);
    let mut out = DynamicsJacobian::default();
    c.bench_function("(b) forward_dynamics_jacobian HT0T", |b| {
        b.iter(|| {
            forward_dynamics_jacobian(
                &model,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&u),
                &set,
                stab,
                &mut out,
            )
            .unwrap();
            black_box(out.d_qdd[0])
        })
    });
    c.bench_function("(c) impact f64 HT0T", |b| {
        b.iter(|| {
            impact(&model, &mut data, black_box(&q), black_box(&qd), &set).unwrap();
            black_box(data.qd_plus[0])
        })
    });
    let mut iout = ImpactJacobian::default();
    c.bench_function("(c2) impact_jacobian HT0T", |b| {
        b.iter(|| {
            impact_jacobian(
                &model,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                &set,
                &mut iout,
            )
            .unwrap();
            black_box(iout.d_qd_plus[0])
        })
    });
    let none = ContactSet::none();
    c.bench_function("forward_dynamics f64 flight", |b| {
        b.iter(|| {
            forward_dynamics(
                &model,
                &mut data,
                black_box(&q),
                black_box(&qd),
                black_box(&u),
                &none,
                stab,
            )
            .unwrap();
            black_box(data.qdd[0])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
