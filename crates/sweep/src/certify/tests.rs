use super::*;

fn config() -> Value {
    serde_json::to_value(gaitopt_solve::Config::default()).unwrap()
}

/// A point of job `job` with `lambda`, `symmetry` and the costs `(h, p)`.
fn at(job: &str, lambda: f64, symmetry: bool, (h, p): (f64, f64)) -> Point {
    let mut problem = config();
    problem["lambda"] = json!(lambda);
    problem["symmetry"] = json!(symmetry);
    let doc = solution(weighted(lambda, (h, p)));
    Point::new(job, &problem, &doc).unwrap()
}

/// The summary of a solution with costs `(h, p)` and weights `(lambda, 1 - lambda)`.
fn weighted(lambda: f64, (h, p): (f64, f64)) -> Value {
    json!({"summary": {
        "human_cost_rate": h, "prosthesis_cost_rate": p,
        "total_cost_rate": lambda * h + (1.0 - lambda) * p,
        "objective_weights": {"human": lambda, "prosthesis": 1.0 - lambda}}})
}

/// A solution file with the keys of `doc` (the others at their defaults).
fn solution(doc: Value) -> SolutionFile {
    serde_json::from_value(doc).unwrap()
}

#[test]
fn a_solution_beats_a_job_only_below_its_objective_by_the_margin() {
    let i = at("i", 0.9, false, (0.30, 0.50)); // J = 0.32
    let better = at("j", 0.5, false, (0.20, 0.60)); // 0.9 * 0.2 + 0.1 * 0.6 = 0.24
    let gain = beats(&i, &better, DEFAULT_MARGIN).unwrap();
    assert!((gain - 0.08).abs() < 1e-12, "{gain}");
    // worse under i's weights, though better under its own
    let worse = at("k", 0.1, false, (0.50, 0.05)); // 0.45 + 0.005 = 0.455 > 0.32
    assert_eq!(beats(&i, &worse, DEFAULT_MARGIN), None);
    // within the margin: 0.32 * (1 - 0.5e-4) is not low enough
    let h = (0.32 * (1.0 - 0.5e-4) - 0.1 * 0.5) / 0.9;
    let close = at("c", 0.5, false, (h, 0.5));
    assert_eq!(beats(&i, &close, DEFAULT_MARGIN), None);
    assert!(beats(&i, &close, 0.0).is_some());
    // never itself
    assert_eq!(beats(&i, &i, 0.0), None);
}

#[test]
fn a_symmetric_solution_may_beat_a_free_job_but_not_the_other_way_round() {
    let free = at("free", 0.9, false, (0.30, 0.50));
    let sym = at("sym", 0.9, true, (0.20, 0.40));
    assert!(beats(&free, &sym, DEFAULT_MARGIN).is_some());
    let sym_worse = at("sym2", 0.9, true, (0.40, 0.60));
    let free_better = at("free", 0.9, false, (0.10, 0.10));
    assert_eq!(beats(&sym_worse, &free_better, DEFAULT_MARGIN), None);
    // symmetric jobs compare among themselves
    assert!(beats(&sym_worse, &sym, DEFAULT_MARGIN).is_some());
}

/// A point of `kind` (`robotic` or `impedance`), free, otherwise as [`at`].
fn of_kind(job: &str, kind: &str, lambda: f64, (h, p): (f64, f64)) -> Point {
    let mut problem = config();
    problem["lambda"] = json!(lambda);
    problem["prosthesis"]["kind"] = json!(kind);
    let doc = solution(weighted(lambda, (h, p)));
    Point::new(job, &problem, &doc).unwrap()
}

#[test]
fn an_impedance_solution_may_beat_a_robotic_job_but_not_the_other_way_round() {
    let robotic = of_kind("rob", "robotic", 0.5, (0.26, 0.006)); // J = 0.133
    let imp = of_kind("imp", "impedance", 0.5, (0.258, 0.0055)); // 0.13175
    assert!(beats(&robotic, &imp, DEFAULT_MARGIN).is_some());
    let imp_worse = of_kind("imp2", "impedance", 0.5, (0.30, 0.01));
    let rob_better = of_kind("rob2", "robotic", 0.5, (0.10, 0.001));
    assert_eq!(beats(&imp_worse, &rob_better, DEFAULT_MARGIN), None);
    // impedance jobs compare among themselves
    assert!(beats(&imp_worse, &imp, DEFAULT_MARGIN).is_some());
    // a passive solution is no motor's
    let mut passive = config();
    passive["prosthesis"]["kind"] = json!("passive");
    passive["lambda"] = json!(1.0);
    let doc = solution(
        json!({"summary": {"human_cost_rate": 0.01, "prosthesis_cost_rate": 0.0,
        "total_cost_rate": 0.01, "objective_weights": {"human": 1.0, "prosthesis": 0.0}}}),
    );
    let p = Point::new("passive", &passive, &doc).unwrap();
    assert_eq!(p.motor_space, None);
    assert_eq!(beats(&robotic, &p, DEFAULT_MARGIN), None);
}

#[test]
fn different_decision_spaces_are_never_compared() {
    let i = at("i", 0.9, false, (0.30, 0.50));
    let mut j = at("j", 0.9, false, (0.01, 0.01));
    assert!(beats(&i, &j, DEFAULT_MARGIN).is_some());
    for (key, value) in [
        ("speed", json!(1.1)),
        ("segments", json!(3)),
        ("cost_model", json!("work")),
    ] {
        let mut problem = config();
        problem[key] = value;
        j.space = decision_space(&problem);
        j.free_space = j.space.clone();
        j.motor_space = Some(j.space.clone());
        assert_eq!(beats(&i, &j, DEFAULT_MARGIN), None, "{key}");
    }
    // the solve settings and lambda do not change the decision space
    let mut a = config();
    let mut b = config();
    a["seeds"] = json!(4);
    b["lambda"] = json!(0.2);
    b["solver"]["max_iter"] = json!(7);
    b["strategy"] = json!({});
    b["model"] = json!("/elsewhere/configs/models/amputee.toml");
    a["model"] = json!("configs/models/amputee.toml");
    assert_eq!(decision_space(&a), decision_space(&b));
    let mut c = a.clone();
    c["prosthesis"]["mass_factor"] = json!(1.5);
    assert_ne!(decision_space(&a), decision_space(&c));
}

#[test]
fn passive_and_unweighted_solutions_compare_human_cost() {
    let mut problem = config();
    problem["prosthesis"]["kind"] = json!("passive");
    problem["lambda"] = json!(1.0);
    let doc = |h: f64, p: f64| {
        solution(json!({"summary": {"human_cost_rate": h, "prosthesis_cost_rate": p}}))
    };
    // no objective_weights, no total: (1, 0) for a passive foot, J = h
    let i = Point::new("i", &problem, &doc(0.30, 0.01)).unwrap();
    assert_eq!((i.weights, i.objective), ((1.0, 0.0), 0.30));
    let j = Point::new("j", &problem, &doc(0.29, 5.0)).unwrap();
    assert!(beats(&i, &j, DEFAULT_MARGIN).is_some());
    assert_eq!(beats(&j, &i, DEFAULT_MARGIN), None);
}

#[test]
fn beaten_by_lists_the_best_first() {
    let pts = [
        at("a", 0.9, false, (0.30, 0.50)),
        at("b", 0.9, false, (0.25, 0.50)),
        at("c", 0.9, false, (0.20, 0.50)),
    ];
    let by = beaten_by(&pts, DEFAULT_MARGIN);
    assert_eq!(by[0].iter().map(|x| x.0).collect::<Vec<_>>(), [2, 1]);
    assert_eq!(by[1].iter().map(|x| x.0).collect::<Vec<_>>(), [2]);
    assert!(by[2].is_empty());
}

/// A point as [`at`] (free), refined from 4 to 8 sub-steps when `coarse` is given (its
/// objective before the refinement).
fn refined_at(job: &str, lambda: f64, (h, p): (f64, f64), coarse: Option<f64>) -> Point {
    let mut problem = config();
    problem["lambda"] = json!(lambda);
    let mut doc = weighted(lambda, (h, p));
    if let Some(c) = coarse {
        doc["problem"] = json!({"substeps": 8,
            "refined_from": {"substeps": 4, "clearance_per_substep": 4}});
        doc["status"] = json!({"refinement": {"converged": true,
            "objective": [c, lambda * h + (1.0 - lambda) * p], "substeps": [4, 8]}});
    }
    Point::new(job, &problem, &solution(doc)).unwrap()
}

#[test]
fn a_refined_job_meets_an_unrefined_solution_at_the_sub_steps_both_were_solved_with() {
    // lambda 0.4 of Fig. S3's force-squared front at eeb4348: 0.0617 refined, 0.0588
    // before; lambda 0.7's unrefined solution weighs 0.0601 under 0.4's weights
    let i = refined_at("0.4", 0.4, (0.149577, 0.003122), Some(0.058802));
    assert!((i.objective - 0.061704).abs() < 1e-5, "{}", i.objective);
    assert_eq!(i.refined_substeps, Some(8));
    let unrefined = refined_at("0.7", 0.7, (0.138957, 0.007575), None);
    assert_eq!(unrefined.refined_substeps, None);
    assert_eq!(beats(&i, &unrefined, DEFAULT_MARGIN), None);
    // a refined solution with the same costs meets i at 8 sub-steps, and beats it there
    let refined = refined_at("0.7r", 0.7, (0.138957, 0.007575), Some(0.0990));
    assert!(beats(&i, &refined, DEFAULT_MARGIN).is_some());
    // an unrefined solution below i's objective before the refinement still beats it
    let better = refined_at("b", 0.7, (0.13, 0.007), None); // 0.052 + 0.0042
    let gain = beats(&i, &better, DEFAULT_MARGIN).unwrap();
    assert!((gain - (0.058802 - 0.0562)).abs() < 1e-9, "{gain}");
    // and an unrefined job meets either at its own objective
    let j = refined_at("0.5", 0.5, (0.149087, 0.004365), None); // 0.076726
    assert!(beats(&j, &unrefined, DEFAULT_MARGIN).is_some());
    // a refinement that did not converge left the search's solution: not refined
    let mut doc = json!({"summary": {"human_cost_rate": 0.15, "prosthesis_cost_rate": 0.003,
        "total_cost_rate": 0.0618, "objective_weights": {"human": 0.4, "prosthesis": 0.6}}});
    doc["status"] = json!({"refinement": {"converged": false, "objective": [0.0618, null]}});
    let mut problem = config();
    problem["lambda"] = json!(0.4);
    let kept = Point::new("k", &problem, &solution(doc)).unwrap();
    assert_eq!(
        (kept.refined_substeps, kept.unrefined_objective),
        (None, None)
    );
    assert!(beats(&kept, &unrefined, DEFAULT_MARGIN).is_some());
}
