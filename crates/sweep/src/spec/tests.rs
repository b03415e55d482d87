use super::*;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Parses `body` as if it were a file in configs/sweeps/.
fn parse(body: &str) -> Result<Sweep, SpecError> {
    let path = repo().join("configs/sweeps/test.toml");
    Sweep::parse(body, &path)
}

const BASE: &str = "base = \"../paper/amputee.toml\"\n";

#[test]
fn keys_keep_file_order_and_dotted_keys_flatten() {
    let s = parse(&format!(
        "{BASE}[set]\nseeds = 1\nprosthesis.kind = \"passive\"\n\
         [vary]\nsymmetry = [true, false]\nprosthesis.stiffness = [1.5, 0.1]\nlambda = [0.9]\n"
    ))
    .unwrap();
    assert_eq!(
        s.varied_keys(),
        ["symmetry", "prosthesis.stiffness", "lambda"]
    );
    assert_eq!(
        s.vary[1].values,
        [toml::Value::Float(1.5), toml::Value::Float(0.1)]
    );
    assert_eq!(s.set[1].0, "prosthesis.kind");
    assert_eq!(s.continuation.as_deref(), Some("symmetry"));
    assert!(s.base.is_absolute());
}

#[test]
fn sub_tables_are_dotted_keys() {
    let s = parse(&format!(
        "{BASE}[vary.prosthesis]\nmass_factor = [0.5, 1.0]\n"
    ))
    .unwrap();
    assert_eq!(s.varied_keys(), ["prosthesis.mass_factor"]);
}

#[test]
fn unknown_field_is_named() {
    let err = parse(&format!("{BASE}vari = {{ lambda = [0.1] }}\n")).unwrap_err();
    assert!(err.to_string().contains("vari"), "{err}");
}

#[test]
fn missing_base_is_named() {
    let err = parse("[vary]\nlambda = [0.1]\n").unwrap_err();
    assert!(err.to_string().contains("base"), "{err}");
    let err = parse("base = \"nowhere.toml\"\n").unwrap_err();
    assert!(err.to_string().contains("base = nowhere.toml"), "{err}");
}

#[test]
fn empty_list_is_refused() {
    let err = parse(&format!("{BASE}[vary]\nlambda = []\n")).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("vary.lambda = []"), "{msg}");
    assert!(msg.contains("at least one value"), "{msg}");
}

#[test]
fn a_scalar_instead_of_a_list_is_refused() {
    let err = parse(&format!("{BASE}[vary]\nlambda = 0.5\n")).unwrap_err();
    assert!(err.to_string().contains("a list of values"), "{err}");
}

#[test]
fn repeated_value_is_refused() {
    let err = parse(&format!("{BASE}[vary]\nlambda = [0.1, 0.1]\n")).unwrap_err();
    assert!(err.to_string().contains("each value once"), "{err}");
}

#[test]
fn key_in_set_and_vary_is_refused() {
    let err = parse(&format!(
        "{BASE}[set]\nlambda = 0.5\n[vary]\nlambda = [0.1]\n"
    ))
    .unwrap_err();
    assert!(err.to_string().contains("not both"), "{err}");
}

#[test]
fn continuation_must_be_a_varied_key_or_none() {
    let err = parse(&format!(
        "{BASE}continuation = \"speed\"\n[vary]\nlambda = [0.1]\n"
    ))
    .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("continuation = \"speed\""), "{msg}");
    assert!(msg.contains("lambda"), "{msg}");
    let s = parse(&format!(
        "{BASE}continuation = \"none\"\n[vary]\nlambda = [0.1]\n"
    ))
    .unwrap();
    assert_eq!(s.continuation, None);
}

#[test]
fn heads_along_must_be_another_varied_key_and_heads_from_one_of_its_values() {
    let vary = "[vary]\nprosthesis.mass_factor = [0.5, 1.0, 1.5]\nlambda = [0.1, 0.2]\n";
    let s = parse(&format!(
        "{BASE}continuation = \"lambda\"\nheads_along = \"prosthesis.mass_factor\"\nheads_from = 1\n{vary}"
    ))
    .unwrap();
    let heads = s.heads.unwrap();
    assert_eq!(
        (heads.along.as_str(), heads.from),
        ("prosthesis.mass_factor", 1)
    );
    let refused = |top: &str| {
        parse(&format!("{BASE}continuation = \"lambda\"\n{top}{vary}"))
            .unwrap_err()
            .to_string()
    };
    let msg = refused("heads_along = \"speed\"\nheads_from = 1.0\n");
    assert!(
        msg.contains("heads_along = \"speed\"") && msg.contains("prosthesis.mass_factor"),
        "{msg}"
    );
    let msg = refused("heads_along = \"lambda\"\nheads_from = 0.1\n");
    assert!(msg.contains("other than the continuation key"), "{msg}");
    let msg = refused("heads_along = \"prosthesis.mass_factor\"\nheads_from = 0.75\n");
    assert!(
        msg.contains("heads_from = 0.75") && msg.contains("0.5, 1.0, 1.5"),
        "{msg}"
    );
    let msg = refused("heads_along = \"prosthesis.mass_factor\"\n");
    assert!(msg.contains("heads_from"), "{msg}");
    let msg = refused("heads_from = 1.0\n");
    assert!(msg.contains("only together with heads_along"), "{msg}");
}

#[test]
fn certify_settings_have_defaults_and_are_validated() {
    let s = parse(&format!("{BASE}[vary]\nlambda = [0.1]\n")).unwrap();
    assert_eq!(s.certify, CertifySettings::default());
    assert!(s.certify.enabled);
    assert_eq!(s.certify.rounds, 5);
    assert_eq!(s.certify.margin, 1e-4);
    let s = parse(&format!(
        "{BASE}certify = false\ncertify_rounds = 0\ncertify_margin = 0.001\n\
         certify_explore_rounds = 2\ncertify_follow_margin = 0.005\n"
    ))
    .unwrap();
    assert_eq!(
        s.certify,
        CertifySettings {
            enabled: false,
            rounds: 0,
            margin: 0.001,
            explore_rounds: 2,
            follow_margin: Some(0.005),
        }
    );
    for (line, expected) in [
        (
            "certify_rounds = -1",
            "certify_rounds = -1 is not allowed: a whole number 0 <=",
        ),
        ("certify_rounds = 101", "certify_rounds = 101"),
        (
            "certify_explore_rounds = -2",
            "certify_explore_rounds = -2 is not allowed: a whole number 0 <= \
             certify_explore_rounds <= 100 (0: no neighbour starts",
        ),
        (
            "certify_margin = 0.5",
            "certify_margin = 0.5 is not allowed: a relative margin",
        ),
        ("certify_margin = -0.1", "certify_margin = -0.1"),
        (
            "certify_follow_margin = 0.0",
            "certify_follow_margin = 0 is not allowed: a fraction 0 < certify_follow_margin < 1",
        ),
        ("certify_follow_margin = 1.5", "certify_follow_margin = 1.5"),
    ] {
        let err = parse(&format!("{BASE}{line}\n")).unwrap_err().to_string();
        assert!(err.contains(expected), "{line}: {err}");
    }
    let err = parse(&format!("{BASE}certify = \"yes\"\n"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("certify"), "{err}");
}

#[test]
fn continuation_along_a_size_key_is_refused() {
    let err = parse(&format!(
        "{BASE}continuation = \"segments\"\n[vary]\nsegments = [1, 2]\n"
    ))
    .unwrap_err();
    assert!(err.to_string().contains("problem size"), "{err}");
    // as the default it is simply off
    let s = parse(&format!("{BASE}[vary]\nsegments = [1, 2]\n")).unwrap();
    assert_eq!(s.continuation, None);
}

#[test]
fn model_paths_are_relative_to_the_sweep_file_and_made_absolute() {
    let s = parse(&format!(
        "{BASE}[set]\nmodel = \"../models/non-amputee.toml\"\n"
    ))
    .unwrap();
    let model = s.set[0].1.as_str().unwrap();
    assert!(Path::new(model).is_absolute(), "{model}");
    assert!(model.ends_with("non-amputee.toml"), "{model}");
    let err = parse(&format!("{BASE}[set]\nmodel = \"../models/none.toml\"\n")).unwrap_err();
    assert!(err.to_string().contains("set.model"), "{err}");
}
