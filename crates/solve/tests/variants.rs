//! The problem variants build the NLP they promise, on the built-in guess.

use gaitopt_transcription::guess::initial_guess;
use gaitopt_transcription::{GaitNlp, Prosthesis, RowKind};
use std::path::Path;

fn config(sets: &[&str]) -> gaitopt_solve::Config {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    gaitopt_solve::load(&path, &sets).unwrap()
}

fn nlp(sets: &[&str]) -> GaitNlp {
    let problem = config(sets).problem().unwrap();
    let layout = problem.layout();
    let z = initial_guess(&problem, &layout);
    GaitNlp::new(problem, z).unwrap()
}

fn count(nlp: &GaitNlp, kind: RowKind) -> usize {
    nlp.rows().kind.iter().filter(|k| **k == kind).count()
}

#[test]
fn symmetry_adds_six_rows_per_node_of_the_first_step() {
    let plain = nlp(&["segments=2"]);
    let sym = nlp(&["segments=2", "symmetry=true"]);
    assert_eq!(count(&plain, RowKind::Symmetry), 0);
    // 4 phases x 2 nodes x (3 angles + 3 rates)
    assert_eq!(count(&sym, RowKind::Symmetry), 4 * 2 * 6);
    // 0.05 rad on angles and 0.05 rad/s on rates, in time units of sqrt(l / g)
    let rate = 0.05 * (0.9538f64 / 9.81).sqrt();
    let rows = sym.rows();
    let mut seen = (0, 0);
    for (i, k) in rows.kind.iter().enumerate() {
        if *k == RowKind::Symmetry {
            assert_eq!(rows.lower[i], -rows.upper[i]);
            if (rows.upper[i] - 0.05).abs() < 1e-15 {
                seen.0 += 1;
            } else {
                assert!((rows.upper[i] - rate).abs() < 1e-12, "{}", rows.upper[i]);
                seen.1 += 1;
            }
        }
    }
    assert_eq!(seen, (24, 24));
}

#[test]
fn passive_prosthesis_fixes_the_torque_control_and_weighs_only_the_human_cost() {
    let base = [
        "segments=2",
        "prosthesis.kind=passive",
        "prosthesis.stiffness=0.5",
        "lambda=0.5",
    ];
    // too few sub-steps for the stiff spring-damper foot: a clear error, not NaN
    let err = config(&base).problem().unwrap_err().to_string();
    assert!(err.contains("substeps") && err.contains("passive"), "{err}");
    let n = nlp(&[&base[..], &["substeps=60"]].concat());
    match n.problem.prosthesis {
        Prosthesis::Passive { stiffness, damping } => {
            assert_eq!(stiffness, 0.5);
            let inertia = n
                .problem
                .model
                .segments()
                .iter()
                .find(|s| s.prosthesis)
                .unwrap()
                .inertia;
            assert!((damping - 1.73 * 2.0 * (inertia * stiffness).sqrt()).abs() < 1e-12);
        }
        other => panic!("expected passive, got {other:?}"),
    }
    let (lo, hi) = n.variable_bounds();
    let torque = n
        .layout
        .controls(gaitopt_transcription::Node { phase: 3, seg: 1 })
        .end
        - 1;
    assert_eq!((lo[torque], hi[torque]), (0.0, 0.0));
    assert_eq!(n.weights(), (1.0, 0.0));
}

#[test]
fn non_amputee_model_has_sixteen_muscles_and_no_prosthesis_cost() {
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/models/non-amputee.toml");
    let set = format!("model={:?}", model.to_str().unwrap());
    let n = nlp(&["segments=2", &set]);
    assert_eq!(n.problem.nu(), 16);
    assert_eq!(n.layout.len(), 8 + 8 * 2 * (18 + 16));
    assert_eq!(n.weights(), (1.0, 0.0));
}

#[test]
fn mass_factor_scales_the_prosthetic_foot() {
    let light = nlp(&["segments=2", "prosthesis.mass_factor=0.5"]);
    let heavy = nlp(&["segments=2", "prosthesis.mass_factor=1.5"]);
    let foot = |n: &GaitNlp| {
        n.problem
            .model
            .segments()
            .iter()
            .find(|s| s.prosthesis)
            .unwrap()
            .mass
    };
    assert!((foot(&heavy) / foot(&light) - 3.0).abs() < 1e-12);
}

#[test]
fn speed_is_converted_to_the_non_dimensional_speed() {
    let n = nlp(&["segments=2", "speed=1.1"]);
    assert!((n.problem.speed - 1.1 / (9.81f64 * 0.9538).sqrt()).abs() < 1e-12);
}

#[test]
fn every_cost_model_builds_and_evaluates_a_finite_objective() {
    for cost in ["alexander-minetti", "force-squared", "work"] {
        let set = format!("cost_model={cost:?}");
        let mut n = nlp(&["segments=2", &set]);
        let mut z = vec![0.0; n.layout.len()];
        gaitopt_ipopt::Problem::initial_point(&n, &mut z);
        n.evaluate(&z, false).unwrap();
        let f = n.objective_value();
        assert!(f.is_finite() && f > 0.0, "{cost}: {f}");
    }
}

/// The default grid's clearance rows: at the nodes (92) and, with two samples per sub-step,
/// at the 3 interior boundaries and 4 midpoints of every segment of every swing point.
#[test]
fn clearance_rows_between_the_nodes_follow_the_samples_per_substep() {
    let count_with = |m: usize| {
        let set = format!("clearance_per_substep={m}");
        count(&nlp(&[&set]), RowKind::Clearance)
    };
    let (nodes, boundaries, default) = (count_with(0), count_with(1), count_with(2));
    eprintln!("clearance rows: {nodes} at the nodes, {boundaries} with the boundaries, {default} with the midpoints");
    assert_eq!(nodes, 92);
    // every swing point-segment (those of the node rows plus the lift-off ones) gains 3
    // boundary rows, then 4 midpoint rows
    let per_segment = (boundaries - nodes) / 3;
    assert_eq!(boundaries - nodes, 3 * per_segment);
    assert_eq!(default - boundaries, 4 * per_segment);
    assert!(per_segment >= nodes);
}

#[test]
fn auto_substeps_take_the_fewest_a_stiff_passive_foot_allows() {
    let passive = |k: &str, substeps: &str| {
        gaitopt_solve::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml"),
            &[
                "prosthesis.kind=\"passive\"".to_string(),
                "lambda=1.0".to_string(),
                format!("prosthesis.stiffness={k}"),
                format!("substeps={substeps}"),
            ],
        )
        .unwrap()
        .problem()
    };
    // a motor has no stiff foot: "auto" is the default 4
    assert_eq!(
        config(&["substeps=\"auto\""]).problem().unwrap().substeps,
        4
    );
    let mut last = 0;
    for k in ["0.1", "0.5", "1.0", "1.5"] {
        let p = passive(k, "auto").unwrap();
        let fewest = p.fewest_substeps();
        assert_eq!(p.substeps, fewest.max(4), "K = {k}");
        // stiffer feet need more, and one fewer is refused by name, pointing to "auto"
        assert!(fewest >= last, "K = {k}: {fewest} after {last}");
        last = fewest;
        if fewest > 1 {
            let err = passive(k, &(fewest - 1).to_string())
                .err()
                .unwrap()
                .to_string();
            assert!(err.contains("substeps") && err.contains("auto"), "{err}");
            passive(k, &fewest.to_string()).unwrap();
        }
    }
    assert!(
        last > 4,
        "the stiffest foot needs more than the default: {last}"
    );
}
