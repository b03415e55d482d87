//! Swing clearance between the nodes. A coarse problem (2 segments per phase, 2 RK4
//! sub-steps) solved with clearance rows at the nodes only drags a swing toe through the
//! floor between the nodes; the fine re-integration sees it, and so do the clearance rows
//! between the nodes, which the node rows do not.

use gaitopt_solve::clearance::{swing_clearance, FINE_REFINE};
use gaitopt_solve::{solve, Quiet};
use gaitopt_transcription::{GaitNlp, RowKind};
use std::path::Path;

fn config(sets: &[&str]) -> gaitopt_solve::Config {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    gaitopt_solve::load(&path, &sets).unwrap()
}

/// Largest clearance-row violation of `z` in the problem of `sets`.
fn clearance_violation(sets: &[&str], z: &[f64]) -> (f64, usize) {
    let problem = config(sets).problem().unwrap();
    let mut nlp = GaitNlp::new(problem, z.to_vec()).unwrap();
    nlp.evaluate(z, false).unwrap();
    let rows = nlp.violation_by_kind();
    let n = nlp
        .rows()
        .kind
        .iter()
        .filter(|k| **k == RowKind::Clearance)
        .count();
    let v = rows
        .iter()
        .find(|(k, _)| *k == RowKind::Clearance)
        .map_or(0.0, |r| r.1);
    (v, n)
}

#[test]
fn a_toe_that_dips_between_the_nodes_is_seen_by_the_rows_between_them() {
    // one start, the built-in guess (the paper config screens 16: four minutes of this
    // test that the rows do not need)
    let coarse = ["segments=2", "substeps=2", "seeds=1", "strategy.starts=1"];
    let nodes_only: Vec<&str> = coarse
        .iter()
        .copied()
        .chain(["clearance_per_substep=0"])
        .collect();
    let cfg = config(&nodes_only);
    let out = solve(&cfg, None, &mut Quiet).unwrap();
    let best = out.best();
    assert!(best.converged, "{}", best.result.status);
    let z = &best.result.x;
    let problem = cfg.problem().unwrap();
    let length_mm = 1000.0 * problem.model.units().length;
    let feet = swing_clearance(&problem, z, problem.substeps * FINE_REFINE).unwrap();
    let lowest = feet.iter().map(|f| f.lowest).fold(f64::INFINITY, f64::min);
    eprintln!(
        "nodes only: lowest swing point {:.2} mm",
        lowest * length_mm
    );
    // through the floor by more than a millimetre, where no row looks
    assert!(lowest * length_mm < -1.0, "{}", lowest * length_mm);
    let (at_nodes, n_nodes) = clearance_violation(&nodes_only, z);
    assert!(at_nodes < 1e-7, "the node rows hold: {at_nodes}");
    let between: Vec<&str> = coarse
        .iter()
        .copied()
        .chain(["clearance_per_substep=4"])
        .collect();
    let (seen, n_between) = clearance_violation(&between, z);
    eprintln!(
        "{n_nodes} rows at the nodes see {at_nodes:.1e}; {n_between} rows see {:.2} mm",
        seen * length_mm
    );
    assert!(n_between > 4 * n_nodes);
    // the rows between the nodes see most of the dip the fine integration finds
    assert!(seen > 0.5 * -lowest, "{seen} vs {lowest}");
}

/// With `clearance_margin`, the clearance rows ask for the margin on top of the clearance,
/// except in the segments where a point lifts off or touches down (where it starts or
/// ends on the ground): both kinds of rows exist, and only those two bounds.
#[test]
fn the_margin_is_asked_away_from_lift_off_and_touchdown() {
    let sets = [
        "segments=2",
        "substeps=2",
        "clearance=0.002",
        "clearance_margin=0.001",
    ];
    let cfg = config(&sets);
    let problem = cfg.problem().unwrap();
    let length = problem.model.units().length;
    let z = gaitopt_transcription::guess::initial_guess(&problem, &problem.layout());
    let mut nlp = GaitNlp::new(problem, z.clone()).unwrap();
    nlp.evaluate(&z, false).unwrap();
    let lower = clearance_lower_bounds(&nlp, length);
    let count = |bound: f64| {
        lower
            .iter()
            .filter(|lo| (*lo - bound).abs() < 1e-12)
            .count()
    };
    let (plain, raised) = (count(0.002), count(0.003));
    eprintln!(
        "{} clearance rows: {plain} at the clearance, {raised} with the margin",
        lower.len()
    );
    assert_eq!(plain + raised, lower.len(), "no other bound: {lower:?}");
    assert!(plain > 0 && raised > plain, "{plain} / {raised}");
    // without the margin every row asks for the clearance alone
    let cfg = config(&["segments=2", "substeps=2", "clearance=0.002"]);
    let nlp = GaitNlp::new(cfg.problem().unwrap(), z).unwrap();
    let lower = clearance_lower_bounds(&nlp, length);
    assert!(!lower.is_empty());
    assert!(
        lower.iter().all(|lo| (lo - 0.002).abs() < 1e-12),
        "{lower:?}"
    );
}

/// The lower bounds of the clearance rows, m.
fn clearance_lower_bounds(nlp: &GaitNlp, length: f64) -> Vec<f64> {
    let rows = nlp.rows();
    rows.kind
        .iter()
        .zip(&rows.lower)
        .filter(|(k, _)| **k == RowKind::Clearance)
        .map(|(_, lo)| lo * length)
        .collect()
}
