//! `gaitopt solve` and `gaitopt verify` end to end on small problems, and the errors that
//! bad configs give. Each test works in its own temporary folder.

mod common;
use common::{gaitopt, run, write_pointing_at};

use std::path::{Path, PathBuf};

/// A config next to the model files of the repository.
fn write_config(dir: &Path, body: &str) -> PathBuf {
    write_pointing_at(
        dir,
        "case.toml",
        "model",
        "configs/models/amputee.toml",
        body,
    )
}

/// Solves a config with `body` (and `sets`), expecting a refusal; returns stderr. Nothing
/// may be written: a refused config does no work.
fn refused(body: &str, sets: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), body);
    let mut cmd = gaitopt();
    cmd.args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("out"));
    for set in sets {
        cmd.args(["--set", set]);
    }
    let (code, _, err) = run(&mut cmd);
    assert_ne!(code, 0, "{err}");
    assert!(
        !dir.path().join("out").exists(),
        "a refused config wrote output"
    );
    err
}

#[test]
fn unknown_key_is_named() {
    let err = refused("lamda = 0.5\n", &[]);
    assert!(err.contains("lamda"), "{err}");
}

#[test]
fn lambda_out_of_range_is_refused_with_the_range() {
    let err = refused("", &["lambda=1.5"]);
    assert!(
        err.contains("lambda = 1.5") && err.contains("0 <= lambda <= 1"),
        "{err}"
    );
}

#[test]
fn lambda_one_with_a_robotic_prosthesis_explains_why() {
    let err = refused("lambda = 1.0\n", &[]);
    assert!(err.contains("ill-posed"), "{err}");
}

#[test]
fn negative_speed_is_refused() {
    let err = refused("speed = -1.3\n", &[]);
    assert!(err.contains("speed = -1.3"), "{err}");
}

#[test]
fn missing_model_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("case.toml");
    std::fs::write(&path, "model = \"no/such/model.toml\"\n").unwrap();
    let (code, _, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&path)
        .arg("--out")
        .arg(dir.path()));
    assert_ne!(code, 0);
    assert!(err.contains("model.toml"), "{err}");
}

#[test]
fn iteration_limit_exits_non_zero_and_keeps_its_point() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 2\nsubsteps = 1\n[solver]\nmax_iter = 5\n",
    );
    let (code, out, _) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path()));
    assert_ne!(code, 0, "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("solution.json")).unwrap())
            .unwrap();
    assert_eq!(doc["status"]["converged"], false);
    assert_eq!(
        doc["status"]["solver_status"],
        "Maximum_Iterations_Exceeded"
    );
    assert_eq!(
        doc["decision_vector"].as_array().unwrap().len(),
        8 + 8 * 2 * 32
    );
    // verify refuses a non-converged file
    let (vcode, vout, _) = run(gaitopt()
        .arg("verify")
        .arg(dir.path().join("solution.json")));
    assert_ne!(vcode, 0, "{vout}");
}

/// 3 segments per phase with the default 4 RK4 steps each (776 unknowns), solved cold from
/// the guess, passes `gaitopt verify` with its default tolerances.
#[test]
fn reduced_problem_converges_from_the_built_in_guess_and_verifies() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 3\nsubsteps = 4\n[strategy]\ncontinuation = false\n",
    );
    let (code, out, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path()));
    assert_eq!(code, 0, "{out}\n{err}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("solution.json")).unwrap())
            .unwrap();
    assert_eq!(doc["format"], "gaitopt-solution/1");
    assert_eq!(doc["status"]["converged"], true);
    assert!(doc["status"]["constraint_violation"].as_f64().unwrap() <= 1e-7);
    let human = doc["summary"]["human_cost_rate"].as_f64().unwrap();
    assert!(human > 0.0 && human.is_finite());
    assert_eq!(doc["phases"].as_array().unwrap().len(), 8);
    let (vcode, vout, _) = run(gaitopt()
        .arg("verify")
        .arg(dir.path().join("solution.json")));
    assert_eq!(vcode, 0, "{vout}");
}

/// Iterations a solution file reports.
fn iterations(path: &Path) -> u64 {
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert_eq!(doc["status"]["converged"], true, "{}", path.display());
    doc["status"]["iterations"].as_u64().unwrap()
}

/// A solution file stores its multipliers, and `--init` from it re-solves a neighbouring
/// problem directly (the "warm" stage), in fewer iterations than the same start without
/// them (which goes the cold way: one-sub-step stage, then the full problem).
#[test]
fn warm_start_with_multipliers_skips_the_cold_path() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "seeds = 1\nsegments = 3\nsubsteps = 4\n");
    let solve = |out: &str, lambda: &str, init: Option<&Path>| {
        let mut cmd = gaitopt();
        cmd.arg("solve")
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join(out))
            .args(["--set", lambda]);
        if let Some(p) = init {
            cmd.arg("--init").arg(p);
        }
        let (code, out, err) = run(&mut cmd);
        assert_eq!(code, 0, "{out}\n{err}");
        err
    };
    solve("a", "lambda=0.5", None);
    let first = dir.path().join("a/solution.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&first).unwrap()).unwrap();
    let n = doc["decision_vector"].as_array().unwrap().len();
    let m = &doc["multipliers"];
    assert_eq!(m["lower_bounds"].as_array().unwrap().len(), n);
    assert_eq!(m["upper_bounds"].as_array().unwrap().len(), n);
    assert!(!m["constraints"].as_array().unwrap().is_empty());

    let err = solve("b", "lambda=0.6", Some(&first));
    assert!(err.contains("warm done"), "{err}");
    assert!(!err.contains("coarse"), "{err}");

    // the same point without its multipliers
    let mut point_only = doc.clone();
    point_only.as_object_mut().unwrap().remove("multipliers");
    let bare = dir.path().join("bare.json");
    std::fs::write(&bare, point_only.to_string()).unwrap();
    let err = solve("c", "lambda=0.6", Some(&bare));
    assert!(!err.contains("warm done"), "{err}");
    let (warm, cold) = (
        iterations(&dir.path().join("b/solution.json")),
        iterations(&dir.path().join("c/solution.json")),
    );
    assert!(
        warm < cold,
        "warm {warm} iterations, without multipliers {cold}"
    );
}

/// When the warm stage stops at its cap and the cold path fails too (here both are cut
/// short on purpose), the warm stage goes on where it stopped and converges.
#[test]
fn a_capped_warm_stage_goes_on_when_the_cold_path_fails() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "seeds = 1\nsegments = 3\nsubsteps = 4\n");
    let first = dir.path().join("a");
    let (code, out, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(&first)
        .args(["--set", "lambda=0.5"]));
    assert_eq!(code, 0, "{out}\n{err}");
    let (code, out, err) = run(gaitopt()
        .arg("solve")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("b"))
        .arg("--init")
        .arg(first.join("solution.json"))
        .args(["--set", "lambda=0.6"])
        .args(["--set", "strategy.warm_max_iter=5"])
        .args(["--set", "strategy.coarse_max_iter=1"])
        .args(["--set", "solver.max_iter=60"]));
    assert!(
        err.contains("warm done: Maximum_Iterations_Exceeded"),
        "{err}"
    );
    assert!(
        err.contains("full done: Maximum_Iterations_Exceeded"),
        "{err}"
    );
    assert!(err.contains("warm+ done: Solve_Succeeded"), "{err}");
    assert_eq!(code, 0, "{out}\n{err}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("b/solution.json")).unwrap())
            .unwrap();
    assert_eq!(doc["status"]["converged"], true);
}
