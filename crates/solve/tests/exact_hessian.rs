//! The exact Hessian of the Lagrangian agrees with central differences of the exact
//! Lagrangian gradient, as Hessian-vector products, for every kind of row on its own (so a
//! failure names the part that is wrong) and for the whole Lagrangian, on the default
//! amputee problem (one RK4 sub-step to keep the test short; friction rows switched on).

use gaitopt_ipopt::Problem;
use gaitopt_transcription::guess::{initial_guess, perturb};
use gaitopt_transcription::{GaitNlp, HessianModel};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

fn lagrangian_gradient(nlp: &mut GaitNlp, z: &[f64], sigma: f64, mult_g: &[f64]) -> Vec<f64> {
    let mut g = vec![0.0; z.len()];
    nlp.gradient(z, true, &mut g).unwrap();
    for v in &mut g {
        *v *= sigma;
    }
    let mut jac = vec![0.0; nlp.pattern().len()];
    Problem::jacobian_values(nlp, z, false, &mut jac).unwrap();
    for (&(r, c), v) in nlp.pattern().iter().zip(&jac) {
        g[c] += mult_g[r] * v;
    }
    g
}

fn hess_times(pattern: &[(usize, usize)], values: &[f64], v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; v.len()];
    for (&(r, c), &h) in pattern.iter().zip(values) {
        out[r] += h * v[c];
        if r != c {
            out[c] += h * v[r];
        }
    }
    out
}

fn problem_nlp(sets: &[&str], model: HessianModel) -> (GaitNlp, Vec<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let config = gaitopt_solve::load(&path, &sets).unwrap();
    let problem = config.problem().unwrap();
    let layout = problem.layout();
    let z0 = initial_guess(&problem, &layout);
    let mut nlp = GaitNlp::new(problem, z0.clone()).unwrap();
    let z = {
        let (lo, hi) = nlp.variable_bounds();
        perturb(&z0, &layout, (lo, hi), 3, 13)
    };
    nlp.set_hessian(model);
    (nlp, z)
}

/// Worst relative error of `H v` over two random directions, with the multipliers of the
/// rows of `kind` random (all rows: `None`) and the objective weight `sigma`.
fn worst_error(nlp: &mut GaitNlp, z: &[f64], kind: Option<&str>, sigma: f64) -> f64 {
    let pattern = nlp.hessian_structure().unwrap();
    let kinds: Vec<&str> = nlp.rows().kind.iter().map(|k| k.as_str()).collect();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mult_g: Vec<f64> = kinds
        .iter()
        .map(|k| {
            let v = rng.gen_range(-1.0..1.0);
            if kind.is_none_or(|want| want == *k) {
                v
            } else {
                0.0
            }
        })
        .collect();
    let mut values = vec![0.0; pattern.len()];
    nlp.hessian_values(z, true, sigma, &mult_g, &mut values)
        .unwrap();
    let mut worst = 0.0_f64;
    for _ in 0..2 {
        let v: Vec<f64> = (0..z.len()).map(|_| rng.gen_range(-1.0..1.0)).collect();
        let h = 1e-7;
        let zp: Vec<f64> = z.iter().zip(&v).map(|(a, b)| a + h * b).collect();
        let zm: Vec<f64> = z.iter().zip(&v).map(|(a, b)| a - h * b).collect();
        let gp = lagrangian_gradient(nlp, &zp, sigma, &mult_g);
        let gm = lagrangian_gradient(nlp, &zm, sigma, &mult_g);
        let fd: Vec<f64> = gp
            .iter()
            .zip(&gm)
            .map(|(a, b)| (a - b) / (2.0 * h))
            .collect();
        let hv = hess_times(&pattern, &values, &v);
        let norm = fd.iter().map(|x| x * x).sum::<f64>().sqrt();
        let err = fd
            .iter()
            .zip(&hv)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt();
        worst = worst.max(err / norm.max(1e-12));
    }
    worst
}

#[test]
fn exact_hessian_matches_differences_of_the_gradient() {
    let (mut nlp, z) = problem_nlp(&["substeps=1", "friction=1.0"], HessianModel::Exact);
    let mut failures = Vec::new();
    let mut kinds: Vec<&str> = nlp.rows().kind.iter().map(|k| k.as_str()).collect();
    kinds.sort_unstable();
    kinds.dedup();
    // a kind no row has: the objective alone
    let mut cases: Vec<(Option<&str>, f64)> = vec![(Some("objective only"), 1.0)];
    cases.extend(kinds.iter().map(|k| (Some(*k), 0.0)));
    cases.push((None, 1.0));
    for (kind, sigma) in cases {
        let e = worst_error(&mut nlp, &z, kind, sigma);
        eprintln!(
            "{:>20}: relative error of H v {e:.2e}",
            kind.unwrap_or("all rows + objective")
        );
        if e > 1e-4 {
            failures.push((kind, e));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// Sharing the dynamics' second derivatives between RK4 stages is an approximation whose
/// error falls like h^2: halving the step (2 to 4 sub-steps) cuts it about fourfold.
#[test]
fn shared_stage_curvature_error_falls_with_the_step_squared() {
    let err = |substeps: usize| {
        let set = format!("substeps={substeps}");
        let (mut nlp, z) = problem_nlp(&[&set], HessianModel::Shared);
        worst_error(&mut nlp, &z, None, 1.0)
    };
    let (e2, e4) = (err(2), err(4));
    eprintln!("shared curvature: relative error of H v {e2:.2e} at 2 sub-steps, {e4:.2e} at 4");
    assert!(e4 < 1e-3, "{e4}");
    assert!(e2 / e4 > 2.5, "error ratio {} (h^2 would give 4)", e2 / e4);
}

/// The same check on the problem variants: passive prosthesis, non-amputee model, the two
/// other cost models, the symmetry rows, a heavier prosthesis, another speed, the
/// impedance prosthesis (its law's parameters at the guess's fit, the law rows' products
/// in the Hessian outside the segment blocks; `tests/impedance.rs` checks them at random
/// parameters).
#[test]
fn exact_hessian_matches_on_every_variant() {
    let model = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/models/non-amputee.toml")
        .to_string_lossy()
        .into_owned();
    let non_amputee = format!("model={model:?}");
    let cases: [&[&str]; 7] = [
        &["prosthesis.kind=\"passive\"", "lambda=1.0", "substeps=30"],
        &["prosthesis.kind=\"impedance\"", "substeps=1", "segments=2"],
        &[non_amputee.as_str(), "substeps=1", "segments=2"],
        &["cost_model=\"work\"", "substeps=1", "segments=2"],
        &["cost_model=\"force-squared\"", "substeps=1", "segments=2"],
        &["symmetry=true", "substeps=1", "segments=2"],
        &[
            "prosthesis.mass_factor=1.5",
            "speed=0.9",
            "substeps=2",
            "segments=2",
        ],
    ];
    let mut failures = Vec::new();
    for sets in cases {
        let (mut nlp, z) = problem_nlp(sets, HessianModel::Exact);
        let e = worst_error(&mut nlp, &z, None, 1.0);
        eprintln!("{sets:?}: relative error of H v {e:.2e}");
        if e > 1e-4 {
            failures.push((sets.to_vec(), e));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// Segments shared out to threads give the same Hessian, bit for bit.
#[test]
fn hessian_threads_do_not_change_the_values() {
    let (mut nlp, z) = problem_nlp(&["substeps=1"], HessianModel::Shared);
    let m = nlp.num_rows();
    let mult_g: Vec<f64> = (0..m).map(|i| ((i % 11) as f64 - 5.0) * 0.1).collect();
    let nnz = nlp.hessian_structure().unwrap().len();
    let mut serial = vec![0.0; nnz];
    nlp.hessian_values(&z, true, 1.0, &mult_g, &mut serial)
        .unwrap();
    for threads in [2, 3] {
        nlp.set_hessian_threads(threads);
        let mut parallel = vec![0.0; nnz];
        nlp.hessian_values(&z, true, 1.0, &mult_g, &mut parallel)
            .unwrap();
        assert!(serial == parallel, "{threads} threads differ");
    }
}

/// The clearance rows between the nodes on their own, at three sub-steps with two samples
/// each: point heights at the interior sub-step boundaries (their curvature enters
/// through the integration's second-order pass) and at the middle of every sub-step, on
/// the Hermite dense output (bilinear in the phase duration and the boundary velocities).
#[test]
fn exact_hessian_of_the_clearance_between_nodes() {
    let rows_with = |per_substep: usize| {
        let set = format!("clearance_per_substep={per_substep}");
        let (nlp, z) = problem_nlp(&["substeps=3", "segments=2", &set], HessianModel::Exact);
        let n = nlp
            .rows()
            .kind
            .iter()
            .filter(|k| k.as_str() == "clearance")
            .count();
        (nlp, z, n)
    };
    let (_, _, at_nodes) = rows_with(0);
    let (_, _, at_boundaries) = rows_with(1);
    let (mut nlp, z, all) = rows_with(2);
    // every segment of a swing point: 2 interior boundaries, 3 midpoints, beside its node
    assert!(
        at_boundaries >= 3 * at_nodes,
        "{at_boundaries} vs {at_nodes}"
    );
    assert!(all >= 6 * at_nodes, "{all} vs {at_nodes}");
    let e = worst_error(&mut nlp, &z, Some("clearance"), 0.0);
    eprintln!("clearance between nodes: relative error of H v {e:.2e}");
    assert!(e < 1e-5, "{e}");
}

/// `strategy.hessian_substeps`: the Hessian of a coarser integration than the constraints'
/// is the exact one at the problem's own sub-steps and an approximation below, one whose
/// error falls as its sub-steps approach the problem's.
#[test]
fn a_coarser_hessian_integration_is_exact_only_at_the_problems_own_substeps() {
    let mut errors = Vec::new();
    for hs in [4, 2, 1] {
        let (mut nlp, z) = problem_nlp(&["substeps=4", "segments=2"], HessianModel::Exact);
        nlp.set_hessian_substeps(Some(hs));
        errors.push(worst_error(&mut nlp, &z, None, 1.0));
    }
    eprintln!(
        "Hessian on 4 / 2 / 1 sub-steps of a 4-sub-step problem: relative error of H v {errors:?}"
    );
    assert!(errors[0] < 1e-5, "{errors:?}");
    assert!(errors[1] > 1e-4 && errors[2] > errors[1], "{errors:?}");
}

/// The drive limits' rows (`prosthesis.limits`): the product term of the power rows, and
/// the linear speed, peak and torque-speed rows, each kind's curvature on its own.
#[test]
fn exact_hessian_of_the_drive_limits() {
    let motor = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../configs/motors/maxon-ec-4pole-32-hd-48v.toml")
        .to_string_lossy()
        .into_owned();
    let motor = format!("prosthesis.limits.motor={motor:?}");
    let sets = [
        "substeps=2",
        "segments=2",
        "prosthesis.limits.speed=8.0",
        "prosthesis.limits.power=150.0",
        motor.as_str(),
        "prosthesis.limits.ratio=100.0",
    ];
    let (mut nlp, z) = problem_nlp(&sets, HessianModel::Exact);
    let mut failures = Vec::new();
    for kind in ["drive_speed", "drive_peak", "drive_envelope", "drive_power"] {
        assert!(
            nlp.rows().kind.iter().any(|k| k.as_str() == kind),
            "{kind} rows"
        );
        let e = worst_error(&mut nlp, &z, Some(kind), 0.0);
        eprintln!("{kind:>20}: relative error of H v {e:.2e}");
        if e > 1e-4 {
            failures.push((kind, e));
        }
    }
    let e = worst_error(&mut nlp, &z, None, 1.0);
    eprintln!("all rows + objective: relative error of H v {e:.2e}");
    assert!(e < 1e-4, "{e}");
    assert!(failures.is_empty(), "{failures:?}");
}
