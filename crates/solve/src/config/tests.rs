use super::*;

#[test]
fn set_values_parse_as_toml_or_strings() {
    let (k, v) = parse_set("prosthesis.kind=passive").unwrap();
    assert_eq!(k, vec!["prosthesis", "kind"]);
    assert_eq!(v, toml::Value::String("passive".into()));
    let (_, v) = parse_set("lambda=0.5").unwrap();
    assert_eq!(v, toml::Value::Float(0.5));
    assert!(parse_set("lambda").is_err());
}

#[test]
fn the_clearance_margin_reaches_the_problem_in_leg_lengths() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let sets = [
        "clearance=0.01".to_string(),
        "clearance_margin=0.0005".to_string(),
    ];
    let mut config = crate::load(&path, &sets).unwrap();
    let p = config.problem().unwrap();
    let length = p.model.units().length;
    assert!((p.clearance * length - 0.01).abs() < 1e-12);
    assert!((p.clearance_margin * length - 0.0005).abs() < 1e-12);
    config.clearance_margin = 0.0;
    assert_eq!(config.problem().unwrap().clearance_margin, 0.0);
}

/// A config written with `prosthesis.r` (the name before the rename) is a file with
/// `prosthesis.cost_moment_arm`.
fn write_config(dir: &Path, prosthesis: &str) -> PathBuf {
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/models/amputee.toml");
    let path = dir.join("c.toml");
    std::fs::write(
        &path,
        format!(
            "model = {:?}\n[prosthesis]\n{prosthesis}\n",
            model.display().to_string()
        ),
    )
    .unwrap();
    path
}

#[test]
fn the_old_name_of_the_cost_moment_arm_is_read_in_a_file_and_in_a_set() {
    let dir = tempfile::tempdir().unwrap();
    let old = write_config(dir.path(), "r = 0.1");
    assert_eq!(load(&old, &[]).unwrap().prosthesis.cost_moment_arm, 0.1);
    // a --set of either name overrides the file
    let set = |k: &str| vec![format!("{k}=0.2")];
    for key in ["prosthesis.r", "prosthesis.cost_moment_arm"] {
        let c = load(&old, &set(key)).unwrap();
        assert_eq!(c.prosthesis.cost_moment_arm, 0.2, "{key}");
    }
    // the error of a bad value names the current key
    let err = load(&old, &["prosthesis.r=-1".to_string()])
        .unwrap_err()
        .to_string();
    assert!(err.contains("prosthesis.cost_moment_arm"), "{err}");
    // what a config records is the current name
    let recorded = serde_json::to_value(load(&old, &[]).unwrap()).unwrap();
    assert_eq!(recorded["prosthesis"]["cost_moment_arm"], 0.1);
    assert!(recorded["prosthesis"].get("r").is_none());
}

#[test]
fn a_config_that_writes_both_names_of_one_setting_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let both = write_config(dir.path(), "r = 0.1\ncost_moment_arm = 0.2");
    let err = load(&both, &[]).unwrap_err().to_string();
    assert!(
        err.contains("prosthesis.r") && err.contains("prosthesis.cost_moment_arm"),
        "{err}"
    );
}

#[test]
fn a_recorded_config_from_before_the_rename_is_the_same_problem() {
    let mut config = serde_json::to_value(Config::default()).unwrap();
    let here = problem_without(&config, &[]);
    let arm = config["prosthesis"]
        .as_object_mut()
        .unwrap()
        .remove("cost_moment_arm")
        .unwrap();
    config["prosthesis"]["r"] = arm;
    assert_eq!(problem_without(&config, &[]), here);
}

#[test]
fn the_stages_before_the_full_problem_widen_the_work_costs_smoothing_only() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let stage = |sets: &[&str]| {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let config = crate::load(&path, &sets).unwrap();
        let full = config.problem().unwrap();
        let coarse = crate::run::stage_problem(&config, &full, 1);
        (full.smoothing, coarse.smoothing)
    };
    // the work-based cost: ten times wider before the full problem, its own widths in it
    let (full, coarse) = stage(&["cost_model=work"]);
    assert_eq!(full, gaitopt_costs::Smoothing::default());
    assert!((coarse.velocity_width - 10.0 * full.velocity_width).abs() < 1e-15);
    assert!((coarse.power_width - 10.0 * full.power_width).abs() < 1e-15);
    assert_eq!(coarse.force_velocity_floor, full.force_velocity_floor);
    // Alexander-Minetti: unchanged unless asked
    let (full, coarse) = stage(&[]);
    assert_eq!(coarse, full);
    let (full, coarse) = stage(&["strategy.stage_smoothing=3"]);
    assert!((coarse.velocity_width - 3.0 * full.velocity_width).abs() < 1e-15);
    // out of range: refused by name
    let sets = ["strategy.stage_smoothing=0.5".to_string()];
    let err = crate::load(&path, &sets).unwrap_err().to_string();
    assert!(
        err.contains("strategy.stage_smoothing") && err.contains("0.5"),
        "{err}"
    );
}
