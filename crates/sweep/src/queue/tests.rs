//! The weight of a job in the queue's ranks.

use super::weight;

#[test]
fn a_job_weighs_the_seeds_its_solve_refines() {
    let mut config = gaitopt_solve::Config {
        seeds: 4,
        ..gaitopt_solve::Config::default()
    };
    let value = |c: &gaitopt_solve::Config| serde_json::to_value(c).unwrap();
    assert_eq!(weight(&value(&config), false), 4);
    assert_eq!(weight(&value(&config), true), 4);
    config.strategy.init_seeds = Some(1);
    assert_eq!(weight(&value(&config), false), 4);
    assert_eq!(weight(&value(&config), true), 1);
}

#[test]
fn a_job_weighs_its_iterations_cost_a_passive_foot_with_many_sub_steps_the_most() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let load = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        gaitopt_solve::load(&path, &sets).unwrap()
    };
    let value = |c: &gaitopt_solve::Config| serde_json::to_value(c).unwrap();
    let default = load(&["seeds=2"]);
    assert_eq!(default.problem().unwrap().substeps, 4);
    assert_eq!(weight(&value(&default), false), 2);
    // twice the sub-steps, twice the weight
    assert_eq!(weight(&value(&load(&["seeds=2", "substeps=8"])), false), 4);
    // a stiff passive foot: "auto" resolves with the model, and the weight follows it
    let passive = load(&[
        "seeds=2",
        "prosthesis.kind=passive",
        "prosthesis.stiffness=1.0",
        "substeps=auto",
    ]);
    let n = passive.problem().unwrap().substeps;
    assert!(n > 8, "a stiff foot needs short steps: {n}");
    assert_eq!(weight(&value(&passive), false), 2 * n.div_ceil(4));
    assert_eq!(weight(&value(&passive), true), 2 * n.div_ceil(4));
}
