use super::*;

#[test]
fn defaults_are_valid_and_silent() {
    let options = Options::default();
    options.validate().unwrap();
    assert_eq!(options.print_level, 0);
    assert_eq!(options.linear_solver.as_str(), "mumps");
}

#[test]
fn validate_names_field_value_and_range() {
    let options = Options {
        tol: -1.0,
        ..Options::default()
    };
    let err = options.validate().unwrap_err();
    assert_eq!(err.name, "tol");
    assert_eq!(err.value, "-1");
    assert!(err.to_string().contains("> 0"), "{err}");

    let options = Options {
        bound_frac: 0.7,
        ..Options::default()
    };
    assert_eq!(options.validate().unwrap_err().name, "bound_frac");

    let options = Options {
        print_level: 13,
        ..Options::default()
    };
    let err = options.validate().unwrap_err();
    assert_eq!(
        (err.name.as_str(), err.value.as_str()),
        ("print_level", "13")
    );

    let options = Options {
        max_wall_time: Some(0.0),
        ..Options::default()
    };
    assert_eq!(options.validate().unwrap_err().name, "max_wall_time");
}

#[test]
fn raw_settings_that_would_abort_are_refused() {
    let options = Options {
        raw: vec![("nlp_scaling_method".into(), "equilibration-based".into())],
        ..Options::default()
    };
    assert!(options.validate().unwrap_err().reason.contains("MC19"));
    let options = Options {
        raw: vec![("linear_solver".into(), "mumps".into())],
        ..Options::default()
    };
    options.validate().unwrap();
}

#[test]
fn raw_hsl_solver_is_refused() {
    let options = Options {
        raw: vec![("linear_solver".into(), "ma97".into())],
        ..Options::default()
    };
    let err = options.validate().unwrap_err();
    assert_eq!(err.name, "raw.linear_solver");
    assert!(err.reason.contains("mumps"), "{err}");
}

#[test]
fn linear_solver_parse_error_lists_valid_names() {
    let err = "ma97".parse::<LinearSolver>().unwrap_err();
    assert_eq!(
        err.to_string(),
        "unknown linear solver `ma97`; valid names: mumps"
    );
    assert_eq!(
        "mumps".parse::<LinearSolver>().unwrap(),
        LinearSolver::Mumps
    );
}

#[test]
fn deserializes_from_toml_with_ipopt_words() {
    let options: Options = toml::from_str(
        r#"
        tol = 1e-6
        max_iter = 50
        hessian = "limited-memory"
        mu_strategy = "adaptive"
        derivative_test = "first-order"
        raw = { nlp_scaling_method = "none", max_soc = 0, mu_min = 1e-9, honor_original_bounds = true }
        "#,
    )
    .unwrap();
    assert_eq!(options.tol, 1e-6);
    assert_eq!(options.max_iter, 50);
    assert_eq!(options.hessian, Hessian::LimitedMemory);
    assert_eq!(options.mu_strategy, MuStrategy::Adaptive);
    assert_eq!(options.derivative_test, DerivativeTest::FirstOrder);
    assert_eq!(
        options.acceptable_iter, 15,
        "unset fields keep their defaults"
    );
    let raw: std::collections::HashMap<_, _> = options.raw.iter().cloned().collect();
    assert_eq!(raw["nlp_scaling_method"], RawValue::from("none"));
    assert_eq!(raw["max_soc"], RawValue::Int(0));
    assert_eq!(raw["mu_min"], RawValue::Num(1e-9));
    assert_eq!(raw["honor_original_bounds"], RawValue::from("yes"));
}

#[test]
fn raw_accepts_a_list_of_pairs_and_round_trips() {
    let options: Options = toml::from_str(r#"raw = [["mu_init", 1e-3], ["max_soc", 2]]"#).unwrap();
    assert_eq!(
        options.raw,
        [
            ("mu_init".to_owned(), RawValue::Num(1e-3)),
            ("max_soc".to_owned(), RawValue::Int(2))
        ]
    );
    let json = serde_json::to_string(&options).unwrap();
    let back: Options = serde_json::from_str(&json).unwrap();
    assert_eq!(back, options);
}

#[test]
fn unknown_fields_and_bad_words_are_rejected() {
    let err = toml::from_str::<Options>("tolerance = 1e-6").unwrap_err();
    assert!(err.to_string().contains("tolerance"), "{err}");
    let err = toml::from_str::<Options>(r#"linear_solver = "ma57""#).unwrap_err();
    assert!(err.to_string().contains("valid names: mumps"), "{err}");
}
