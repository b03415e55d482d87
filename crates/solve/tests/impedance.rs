//! The impedance prosthesis (`prosthesis.kind = "impedance"`): its parameters after the
//! nodes, its rows, their first and second derivatives against central differences, the
//! start fitted from an ideal-torque solution, and a coarse solve in which the law holds
//! at every node and costs the human something against the ideal torque.

use gaitopt_ipopt::Problem;
use gaitopt_solve::run::StageResult;
use gaitopt_solve::{solve, Progress, Quiet};
use gaitopt_transcription::guess::{initial_guess, perturb};
use gaitopt_transcription::impedance::{ImpedanceLaw, PER_PHASE};
use gaitopt_transcription::testing::{check_first_derivatives, PatternCheck};
use gaitopt_transcription::{GaitNlp, HessianModel, RowKind};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

fn config(sets: &[&str]) -> gaitopt_solve::Config {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    gaitopt_solve::load(&repo("configs/paper/amputee.toml"), &sets).unwrap()
}

/// The coarse grid, with 2 clearance samples per sub-step: the paper config's 4 are for
/// its own 6 x 4 grid, and on this one a cold solve with them ends in restoration.
const COARSE: [&str; 5] = [
    "segments=2",
    "substeps=2",
    "seeds=1",
    "strategy.starts=1",
    "clearance_per_substep=2",
];

/// A perturbed guess of the coarse impedance problem with random law parameters inside
/// their bounds (the guess's own are the fit to zero torque, all at a bound).
fn perturbed(nlp: &GaitNlp, z0: &[f64], seed: u64) -> Vec<f64> {
    let layout = nlp.layout;
    let (lo, hi) = nlp.variable_bounds();
    let mut z = perturb(z0, &layout, (lo, hi), seed, 13);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for k in 0..layout.params {
        let c = layout.param(k);
        let (a, b) = (lo[c].max(-2.0), hi[c].min(2.0));
        z[c] = a + (b - a) * rng.gen_range(0.1..0.9);
    }
    z
}

fn impedance_nlp() -> (GaitNlp, Vec<f64>) {
    let problem = config(&["segments=2", "substeps=2", "prosthesis.kind=\"impedance\""])
        .problem()
        .unwrap();
    let layout = problem.layout();
    let z0 = initial_guess(&problem, &layout);
    let nlp = GaitNlp::new(problem, z0.clone()).unwrap();
    let z = perturbed(&nlp, &z0, 3);
    (nlp, z)
}

#[test]
fn the_law_adds_three_parameters_per_controller_phase_and_a_row_per_node() {
    let robotic = config(&["segments=2", "substeps=2"]).problem().unwrap();
    let (nlp, _) = impedance_nlp();
    let law = ImpedanceLaw::of(&nlp.problem).expect("an impedance law");
    // the paper's 8 phases hold all four controller phases of the prosthetic foot
    assert_eq!(law.codes, ["H0", "HT", "0T", "00"]);
    let names: Vec<&str> = nlp.problem.phases.iter().map(|p| p.name.as_str()).collect();
    for (name, &g) in names.iter().zip(&law.group) {
        assert_eq!(&name[2..4], law.codes[g], "{name}");
    }
    assert_eq!(nlp.layout.params, PER_PHASE * 4);
    assert_eq!(nlp.layout.len(), robotic.layout().len() + 12);
    let count = |k: RowKind| nlp.rows().kind.iter().filter(|r| **r == k).count();
    assert_eq!(count(RowKind::ImpedanceLaw), nlp.layout.nodes());
    assert_eq!(count(RowKind::ImpedanceEquilibrium), 2 * 4);
    assert!(ImpedanceLaw::of(&robotic).is_none());
    assert_eq!(robotic.layout().params, 0);
}

#[test]
fn the_impedance_rows_first_derivatives_match_central_differences() {
    let (mut nlp, z) = impedance_nlp();
    let worst = check_first_derivatives(&mut nlp, &z, 0..z.len(), PatternCheck::Complete);
    eprintln!(
        "worst Jacobian error {:.2e}, worst gradient error {:.2e}",
        worst.jacobian, worst.gradient
    );
}

/// `H v` of the Lagrangian against central differences of its exact gradient, with
/// random multipliers on the rows of `kind` only (all rows: `None`).
fn hessian_error(nlp: &mut GaitNlp, z: &[f64], kind: Option<RowKind>, sigma: f64) -> f64 {
    let pattern = nlp.hessian_structure().unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mult: Vec<f64> = nlp
        .rows()
        .kind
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
    nlp.hessian_values(z, true, sigma, &mult, &mut values)
        .unwrap();
    let grad = |nlp: &mut GaitNlp, z: &[f64]| {
        let mut g = vec![0.0; z.len()];
        nlp.gradient(z, true, &mut g).unwrap();
        g.iter_mut().for_each(|v| *v *= sigma);
        let mut jac = vec![0.0; nlp.pattern().len()];
        Problem::jacobian_values(nlp, z, false, &mut jac).unwrap();
        for (&(r, c), v) in nlp.pattern().iter().zip(&jac) {
            g[c] += mult[r] * v;
        }
        g
    };
    let v: Vec<f64> = (0..z.len()).map(|_| rng.gen_range(-1.0..1.0)).collect();
    let h = 1e-7;
    let zp: Vec<f64> = z.iter().zip(&v).map(|(a, b)| a + h * b).collect();
    let zm: Vec<f64> = z.iter().zip(&v).map(|(a, b)| a - h * b).collect();
    let (gp, gm) = (grad(nlp, &zp), grad(nlp, &zm));
    let mut hv = vec![0.0; z.len()];
    for (&(r, c), &x) in pattern.iter().zip(&values) {
        hv[r] += x * v[c];
        if r != c {
            hv[c] += x * v[r];
        }
    }
    let (mut err, mut norm) = (0.0, 0.0);
    for i in 0..z.len() {
        let fd = (gp[i] - gm[i]) / (2.0 * h);
        err += (fd - hv[i]).powi(2);
        norm += fd * fd;
    }
    err.sqrt() / norm.sqrt().max(1e-12)
}

#[test]
fn the_impedance_rows_curvature_is_in_every_hessian_that_claims_it() {
    for model in [HessianModel::Exact, HessianModel::Shared] {
        let (mut nlp, z) = impedance_nlp();
        nlp.set_hessian(model);
        let law = hessian_error(&mut nlp, &z, Some(RowKind::ImpedanceLaw), 0.0);
        let all = hessian_error(&mut nlp, &z, None, 1.0);
        eprintln!("{model:?}: relative error of H v {law:.2e} (law rows), {all:.2e} (all)");
        // the law rows are bilinear: their curvature is exact to rounding in both; the
        // whole Lagrangian is exact only with `Exact` (`Shared` approximates the
        // dynamics' curvature: on this coarse grid its error is 0.86 without the law too)
        assert!(law < 1e-6, "{model:?}: {law}");
        if model == HessianModel::Exact {
            assert!(all < 1e-5, "{model:?}: {all}");
        }
    }
    // the finite-difference reference sees the same entries (they are in its pattern)
    let (mut nlp, z) = impedance_nlp();
    nlp.set_hessian(HessianModel::FiniteDifference);
    let law = hessian_error(&mut nlp, &z, Some(RowKind::ImpedanceLaw), 0.0);
    assert!(law < 1e-4, "finite-difference Hessian: {law}");
}

#[test]
fn bad_impedance_bounds_are_refused_by_name() {
    let refused = |sets: &[&str]| -> String {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        gaitopt_solve::load(&repo("configs/paper/amputee.toml"), &sets)
            .unwrap_err()
            .to_string()
    };
    let e = refused(&["prosthesis.impedance.stiffness=[-1.0, 10.0]"]);
    assert!(
        e.contains("prosthesis.impedance.stiffness") && e.contains("-1"),
        "{e}"
    );
    let e = refused(&["prosthesis.impedance.damping=[5.0, 1.0]"]);
    assert!(
        e.contains("prosthesis.impedance.damping") && e.contains("min <= max"),
        "{e}"
    );
    let e = refused(&["prosthesis.impedance.equilibrium=[-200.0, 10.0]"]);
    assert!(e.contains("prosthesis.impedance.equilibrium"), "{e}");
    let e = refused(&["prosthesis.impedance.gain=1.0"]);
    assert!(e.contains("gain"), "an unknown key is named: {e}");
}

/// The stages a solve went through, in order.
#[derive(Default)]
struct Stages(Vec<String>);

impl Progress for Stages {
    fn iteration(&mut self, _: u32, _: &str, _: &gaitopt_ipopt::IterationInfo) {}
    fn stage_done(&mut self, _: u32, stage: &str, _: &StageResult) {
        self.0.push(stage.to_string());
    }
}

/// A coarse ideal-torque solve, then the impedance problem started from it (the law fitted
/// to its node torques): the law holds at every node of the impedance optimum, within the
/// parameters' bounds.
#[test]
fn a_coarse_impedance_solve_holds_its_law_at_every_node() {
    let ideal_cfg = config(&COARSE);
    let ideal = solve(&ideal_cfg, None, &mut Quiet).unwrap();
    assert!(ideal.best().converged, "{}", ideal.best().result.status);
    let sets: Vec<&str> = COARSE
        .iter()
        .copied()
        .chain(["prosthesis.kind=\"impedance\""])
        .collect();
    let cfg = config(&sets);
    let problem = cfg.problem().unwrap();
    let layout = problem.layout();
    // the start: the ideal optimum's nodes and the law fitted to them
    let mut z0 = ideal.best().result.x[..layout.params_start()].to_vec();
    z0.resize(layout.len(), 0.0);
    gaitopt_transcription::impedance::fill_initial_params(&problem, &mut z0);
    let start = gaitopt_solve::WarmStart {
        x: z0,
        multipliers: None,
        source_lambda: None,
        replayed_from: None,
        refined_substeps: None,
    };
    let mut stages = Stages::default();
    let out = solve(&cfg, Some(start), &mut stages).unwrap();
    let best = out.best();
    assert!(best.converged, "{}", best.result.status);
    // a solved start without multipliers that fit goes straight to the full problem: a
    // one-sub-step stage would first move it to that grid's integration error
    // (a polish stage may follow an acceptable-level stop)
    assert_eq!(
        stages.0.first().map(String::as_str),
        Some("full"),
        "{:?}",
        stages.0
    );
    assert!(
        stages.0.iter().all(|s| s == "full" || s == "polish"),
        "{:?}",
        stages.0
    );
    let z = &best.result.x;
    let law = ImpedanceLaw::of(&problem).unwrap();
    let nq = problem.model.nq();
    let mut worst = 0.0_f64;
    for node in layout.all_nodes() {
        let x = &z[layout.state(node)];
        let tau = z[layout.controls(node).start + law.control] * law.torque_limit;
        let p = law.params(&layout, z, law.group[node.phase]);
        let want = ImpedanceLaw::torque(p, x[law.coordinate], x[nq + law.coordinate]);
        worst = worst.max((tau - want).abs());
    }
    let human = |cfg: &gaitopt_solve::Config, z: &[f64]| {
        let nlp = GaitNlp::new(cfg.problem().unwrap(), z.to_vec()).unwrap();
        let (cm, _, t) = nlp.costs();
        cm / t
    };
    eprintln!(
        "ideal: objective {:.5}, human {:.5}; impedance: objective {:.5}, human {:.5}; law residual at the nodes {worst:.2e}",
        ideal.best().result.objective,
        human(&ideal_cfg, &ideal.best().result.x),
        best.result.objective,
        human(&cfg, z)
    );
    assert!(worst <= 1e-7 * law.torque_limit.max(1.0), "{worst}");
    // the parameters stay inside their bounds
    let b = match problem.prosthesis {
        gaitopt_transcription::Prosthesis::Impedance(b) => b,
        _ => unreachable!(),
    };
    for k in 0..law.phases() {
        let [kk, c, d] = law.params(&layout, z, k);
        assert!((b.stiffness.0..=b.stiffness.1).contains(&kk));
        assert!((b.damping.0..=b.damping.1).contains(&d));
        assert!(c >= kk * b.equilibrium.0 - 1e-9 && c <= kk * b.equilibrium.1 + 1e-9);
    }
}

/// The torque ramps into the next controller phase's law over the last segment before
/// each switch; those windows are where the paper's sequence changes the prosthetic foot's
/// contact: toe-off (HT0T to HT00), heel strike (0T00 to 0TH0), toe-down (0TH0 to 0THT)
/// and heel-off (00HT to 000T).
#[test]
fn the_blend_windows_are_the_last_segments_before_each_switch() {
    let (nlp, z) = impedance_nlp();
    let problem = &nlp.problem;
    let law = ImpedanceLaw::of(problem).unwrap();
    let windows = gaitopt_solve::impedance::blend_windows(problem, &law, &z);
    let layout = nlp.layout;
    let ends: Vec<f64> = (0..layout.phases)
        .scan(0.0, |t, p| {
            *t += z[layout.duration(p)];
            Some(*t)
        })
        .collect();
    let after = [1, 3, 4, 6];
    assert_eq!(windows.len(), after.len());
    for (&(a, b), &p) in windows.iter().zip(&after) {
        let seg = z[layout.duration(p)] / layout.segments as f64;
        assert!(
            (b - ends[p]).abs() < 1e-12 && (b - a - seg).abs() < 1e-12,
            "{a} {b}"
        );
    }
}
