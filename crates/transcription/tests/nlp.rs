//! The NLP on its own, on a reduced amputee problem (2 segments per phase, 2 RK4
//! sub-steps, friction, symmetry and clearance between the nodes switched on, so every
//! kind of row is present): first derivatives against central differences, the sparsity
//! pattern against every nonzero, the number of rows of each kind against a count from
//! the problem's definition, and the evaluation cache against Ipopt's `new_x` protocol.

use gaitopt_costs::{CostModel, Smoothing, Tendon};
use gaitopt_ipopt::Problem;
use gaitopt_model::{Axis, Model, Stabilization};
use gaitopt_transcription::guess::{initial_guess, perturb};
use gaitopt_transcription::testing::{check_first_derivatives, PatternCheck};
use gaitopt_transcription::{
    phase_sequence, DriveLimits, GaitNlp, GaitProblem, HessianModel, Node, Prosthesis, RowKind,
    Symmetry, IMPULSE_FLOOR, PAPER_PHASES,
};
use std::collections::{BTreeMap, HashSet};
use std::path::Path;

/// The paper's amputee problem in its config defaults, reduced to `segments` segments
/// per phase and `substeps` RK4 sub-steps.
fn problem(segments: usize, substeps: usize) -> GaitProblem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/models/amputee.toml");
    let model = Model::from_file(&path).unwrap();
    let units = *model.units();
    let (time, length) = (units.time(), units.length);
    let phases = phase_sequence(&model, &PAPER_PHASES).unwrap();
    let problem = GaitProblem {
        phases,
        segments,
        substeps,
        lambda: 0.95,
        speed: 1.3 / units.speed(),
        cost: CostModel::AlexanderMinetti,
        tendon: Tendon::Elastic,
        smoothing: Smoothing::default(),
        cost_moment_arm: gaitopt_costs::DEFAULT_R_METRES / length,
        eps: 0.01,
        prosthesis: Prosthesis::Robotic,
        stabilization: Stabilization { alpha: 4.0 },
        vbar_max: 0.95,
        friction: Some(1.0),
        clearance: 0.01 / length,
        clearance_margin: 0.005 / length,
        clearance_per_substep: 2,
        duration_bounds: (0.005 / time, 0.6 / time),
        symmetry: Some(Symmetry {
            angle: 0.05,
            rate: 0.05 * time,
        }),
        drive: DriveLimits::default(),
        model,
    };
    problem.validate().unwrap();
    problem
}

/// The NLP of the reduced problem and a perturbed guess inside the bounds.
fn nlp_at(seed: u64) -> (GaitNlp, Vec<f64>) {
    let problem = problem(2, 2);
    let layout = problem.layout();
    let z0 = initial_guess(&problem, &layout);
    let nlp = GaitNlp::new(problem, z0.clone()).unwrap();
    let z = {
        let (lo, hi) = nlp.variable_bounds();
        perturb(&z0, &layout, (lo, hi), seed, 13)
    };
    (nlp, z)
}

#[test]
fn jacobian_gradient_and_pattern_match_central_differences() {
    let (mut nlp, z) = nlp_at(3);
    let columns = 0..z.len();
    let worst = check_first_derivatives(&mut nlp, &z, columns, PatternCheck::Complete);
    eprintln!(
        "worst Jacobian error {:.2e}, worst gradient error {:.2e}",
        worst.jacobian, worst.gradient
    );
}

/// The number of rows of each kind, counted from the problem's definition (see the
/// module docs of `nlp/constraints/*.rs`).
fn expected_counts(p: &GaitProblem) -> BTreeMap<RowKind, usize> {
    let l = p.layout();
    let (nq, nx) = (p.model.nq(), l.nx);
    let nm = p.model.muscles().len();
    let normal = |ph: usize| {
        let rows = p.phases[ph].contacts.rows();
        let ys: Vec<_> = rows.iter().filter(|r| r.axis == Axis::Y).collect();
        let with_x = ys
            .iter()
            .filter(|y| rows.iter().any(|o| o.point == y.point && o.axis == Axis::X))
            .count();
        (ys.len(), with_x)
    };
    let swing_points = |ph: usize| {
        let legs = p.model.legs();
        let points = legs.iter().flat_map(|g| [g.heel, g.toe]);
        points
            .filter(|&pt| !p.phases[ph].contacts.contains(pt))
            .collect::<Vec<_>>()
    };
    let mut c: BTreeMap<RowKind, usize> = BTreeMap::new();
    let mut add = |k: RowKind, v: usize| *c.entry(k).or_default() += v;
    let samples_per_segment = p.substeps * p.clearance_per_substep - 1;
    for ph in 0..l.phases {
        let next = (ph + 1) % l.phases;
        let prev = (ph + l.phases - 1) % l.phases;
        let impact = p.phases[next].starts_with_impact();
        let (ny, nfric) = normal(ph);
        let swing = swing_points(ph);
        let lifted = swing
            .iter()
            .filter(|&&pt| p.phases[prev].contacts.contains(pt));
        let lifted = lifted.count();
        // every segment: muscles, start forces, clearance, continuity
        add(RowKind::Activation, 2 * nm * l.segments);
        add(RowKind::FibreVelocity, nm * l.segments);
        add(RowKind::NormalForce, ny * (l.segments + 1));
        add(RowKind::Friction, 2 * nfric * (l.segments + 1));
        let at_nodes = swing.len() * l.segments - lifted;
        add(
            RowKind::Clearance,
            at_nodes + swing.len() * samples_per_segment * l.segments,
        );
        if 2 * ph < l.phases {
            add(RowKind::Symmetry, 6 * l.segments);
        }
        if impact {
            add(RowKind::Touchdown, p.phases[next].new_points.len());
            add(RowKind::Impact, nq);
            add(RowKind::Continuity, nx * l.segments - nq);
            let (next_y, _) = normal(next);
            add(RowKind::Impulse, next_y);
        } else {
            add(RowKind::Continuity, nx * l.segments);
        }
    }
    c
}

#[test]
fn every_kind_has_the_rows_its_definition_gives() {
    let (nlp, _) = nlp_at(0);
    let meta = nlp.rows();
    let mut counts: BTreeMap<RowKind, usize> = BTreeMap::new();
    for &k in &meta.kind {
        *counts.entry(k).or_default() += 1;
    }
    assert_eq!(counts, expected_counts(&nlp.problem));
    assert_eq!(meta.lower.len(), nlp.num_rows());
    assert_eq!(meta.upper.len(), nlp.num_rows());
    // rows come segment by segment, in node order
    assert!(meta.element.windows(2).all(|w| w[0] <= w[1]));
    let l = nlp.layout;
    let first = l.ordinal(Node { phase: 0, seg: 0 });
    assert_eq!(meta.element[0], first);
    // every equality row is a continuity, impact or touchdown row
    for ((&lo, &hi), &k) in meta.lower.iter().zip(&meta.upper).zip(&meta.kind) {
        let equality = [RowKind::Continuity, RowKind::Impact, RowKind::Touchdown];
        assert_eq!(lo == hi, equality.contains(&k), "{k:?} rows: [{lo}, {hi}]");
    }
}

#[test]
fn impulse_rows_stop_just_below_zero() {
    // a soft landing (every impulse of the collision zero) leaves the rows inactive:
    // at zero they would be active together with parallel gradients (see `IMPULSE_FLOOR`)
    let (nlp, _) = nlp_at(0);
    let meta = nlp.rows();
    let impulse: Vec<usize> = (0..nlp.num_rows())
        .filter(|&r| meta.kind[r] == RowKind::Impulse)
        .collect();
    assert!(!impulse.is_empty());
    for r in impulse {
        assert_eq!(meta.lower[r], IMPULSE_FLOOR, "row {r}");
        assert!(meta.lower[r] < 0.0 && meta.lower[r] > -1e-5, "row {r}");
        assert_eq!(meta.upper[r], f64::INFINITY, "row {r}");
    }
}

#[test]
fn the_cache_follows_new_x() {
    let (mut nlp, x1) = nlp_at(1);
    let (_, x2) = nlp_at(2);
    assert_ne!(x1, x2);
    let m = nlp.num_rows();
    // reference values from NLPs that never saw another point
    let fresh = |x: &[f64]| {
        let (mut other, _) = nlp_at(0);
        let f = Problem::objective(&mut other, x, true).unwrap();
        let mut g = vec![0.0; m];
        Problem::constraints(&mut other, x, false, &mut g).unwrap();
        let mut grad = vec![0.0; x.len()];
        Problem::gradient(&mut other, x, false, &mut grad).unwrap();
        (f, g, grad)
    };
    let (f1, g1, grad1) = fresh(&x1);
    let (f2, g2, grad2) = fresh(&x2);
    assert_ne!(f1, f2);

    assert_eq!(Problem::objective(&mut nlp, &x1, true).unwrap(), f1);
    // a new point is evaluated afresh
    assert_eq!(Problem::objective(&mut nlp, &x2, true).unwrap(), f2);
    let mut g = vec![0.0; m];
    Problem::constraints(&mut nlp, &x2, false, &mut g).unwrap();
    assert_eq!(g, g2);
    // derivatives asked at the same point (new_x false) are computed there
    let mut grad = vec![0.0; x2.len()];
    Problem::gradient(&mut nlp, &x2, false, &mut grad).unwrap();
    assert_eq!(grad, grad2);
    // without new_x the cache is reused as it is: Ipopt promises the same point, so
    // another vector passed without the flag still gets the cached point's values
    assert_eq!(Problem::objective(&mut nlp, &x1, false).unwrap(), f2);
    Problem::gradient(&mut nlp, &x1, false, &mut grad).unwrap();
    assert_eq!(grad, grad2);
    // with new_x it is recomputed, values and derivatives
    Problem::gradient(&mut nlp, &x1, true, &mut grad).unwrap();
    assert_eq!(grad, grad1);
    assert_eq!(Problem::objective(&mut nlp, &x1, false).unwrap(), f1);
    // calls from outside Ipopt always see their point
    nlp.evaluate(&x2, false).unwrap();
    assert_eq!(nlp.objective_value(), f2);
    nlp.evaluate(&x1, false).unwrap();
    nlp.constraint_values(&mut g);
    assert_eq!(g, g1);
}

#[test]
fn each_hessian_model_declares_its_pattern_and_kind() {
    let (mut nlp, z) = nlp_at(4);
    assert!(Problem::hessian_structure(&nlp).is_none());
    assert!(!nlp.has_exact_hessian());
    let m = nlp.num_rows();
    let mult_g: Vec<f64> = (0..m).map(|r| ((r % 7) as f64 - 3.0) * 0.1).collect();
    for model in [
        HessianModel::Exact,
        HessianModel::Shared,
        HessianModel::FiniteDifference,
        HessianModel::BlockBfgs,
        HessianModel::BlockSr1,
    ] {
        nlp.set_hessian(model);
        assert_eq!(nlp.hessian_model(), Some(model));
        let exact = matches!(
            model,
            HessianModel::Exact | HessianModel::Shared | HessianModel::FiniteDifference
        );
        assert_eq!(nlp.has_exact_hessian(), exact, "{model:?}");
        assert_eq!(
            nlp.fd_hessian_groups().is_some(),
            model == HessianModel::FiniteDifference
        );
        let pattern = Problem::hessian_structure(&nlp).unwrap();
        let unique: HashSet<(usize, usize)> = pattern.iter().copied().collect();
        assert_eq!(
            unique.len(),
            pattern.len(),
            "{model:?}: repeated Hessian entries"
        );
        let mut values = vec![0.0; pattern.len()];
        Problem::hessian_values(&mut nlp, &z, true, 1.0, &mult_g, &mut values).unwrap();
        assert!(values.iter().all(|v| v.is_finite()), "{model:?}");
        assert!(values.iter().any(|&v| v != 0.0), "{model:?}");
    }
    // the exact models agree with the differences of the exact gradient
    let hess = |nlp: &mut GaitNlp, model| {
        nlp.set_hessian(model);
        let n = Problem::hessian_structure(nlp).unwrap().len();
        let mut values = vec![0.0; n];
        Problem::hessian_values(nlp, &z, true, 1.0, &mult_g, &mut values).unwrap();
        values
    };
    let exact = hess(&mut nlp, HessianModel::Exact);
    let fd = hess(&mut nlp, HessianModel::FiniteDifference);
    let scale = exact.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
    let worst = exact
        .iter()
        .zip(&fd)
        .fold(0.0_f64, |a, (e, f)| a.max((e - f).abs()));
    assert!(
        worst < 1e-3 * scale,
        "exact vs differences: {worst:.2e} of {scale:.2e}"
    );
}
