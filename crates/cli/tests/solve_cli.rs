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
fn a_hessian_finer_than_the_integration_is_refused_with_the_range() {
    let err = refused("substeps = 2\n[strategy]\nhessian_substeps = 3\n", &[]);
    assert!(
        err.contains("strategy.hessian_substeps = 3") && err.contains("substeps = 2"),
        "{err}"
    );
}

#[test]
fn a_refinement_beyond_its_range_or_a_config_writing_refined_from_is_refused() {
    let err = refused("[strategy]\nrefine_substeps = 101\n", &[]);
    assert!(err.contains("strategy.refine_substeps = 101"), "{err}");
    let err = refused(
        "[refined_from]\nsubsteps = 4\nclearance_per_substep = 4\n",
        &[],
    );
    assert!(
        err.contains("refined_from") && err.contains("substeps"),
        "{err}"
    );
}

#[test]
fn an_intermediate_stage_of_one_substep_is_refused_with_the_range() {
    let err = refused("[strategy]\nmiddle_substeps = 1\n", &[]);
    assert!(
        err.contains("strategy.middle_substeps = 1") && err.contains("2 ..= 100"),
        "{err}"
    );
}

#[test]
fn a_clearance_margin_beyond_a_centimetre_is_refused_with_the_range() {
    let err = refused("clearance_margin = 0.02\n", &[]);
    assert!(
        err.contains("clearance_margin = 0.02") && err.contains("0 <= clearance_margin <= 0.01 m"),
        "{err}"
    );
}

#[test]
fn a_stop_target_that_is_not_finite_or_a_margin_beyond_one_is_refused() {
    let err = refused("[strategy]\nstop_margin = 1.5\n", &[]);
    assert!(
        err.contains("strategy.stop_margin") && err.contains("1.5") && err.contains("0 ..= 1"),
        "{err}"
    );
    let err = refused("[strategy]\nstop_above = nan\n", &[]);
    assert!(
        err.contains("strategy.stop_above") && err.contains("a finite objective"),
        "{err}"
    );
}

#[test]
fn a_warm_barrier_outside_its_range_or_strategy_is_refused_with_what_is_allowed() {
    let err = refused("[strategy]\nwarm_mu_init = 0.0\n", &[]);
    assert!(
        err.contains("strategy.warm_mu_init") && err.contains("0 < warm_mu_init <= 1"),
        "{err}"
    );
    let err = refused("[strategy]\nwarm_mu_strategy = \"fast\"\n", &[]);
    assert!(
        err.contains("fast") && err.contains("monotone") && err.contains("adaptive"),
        "{err}"
    );
}

/// The cold path's stages, in the order the progress lines name them.
fn stages_of(middle: &str, substeps: &str) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    let body = format!(
        "seeds = 1\nsegments = 2\nsubsteps = {substeps}\n[strategy]\nstarts = 1\n\
         coarse_max_iter = 3\nmiddle_substeps = {middle}\n[solver]\nmax_iter = 3\n"
    );
    solve_stages(dir.path(), &body, None, &[]).0
}

/// Solves a config with `body` into `dir/out`, from `init` when given, with `sets`: the
/// stages its progress output reports done, in order, and that output.
fn solve_stages(
    dir: &Path,
    body: &str,
    init: Option<&Path>,
    sets: &[&str],
) -> (Vec<String>, String) {
    let cfg = write_config(dir, body);
    let mut cmd = gaitopt();
    cmd.arg("solve").arg(&cfg).arg("--out").arg(dir.join("out"));
    if let Some(init) = init {
        cmd.arg("--init").arg(init);
    }
    for s in sets {
        cmd.args(["--set", s]);
    }
    let (_, _, err) = run(&mut cmd);
    (stage_names(&err), err)
}

/// The stages a solve's progress output reports as done, in order ("seed 0 coarse
/// done: ...", "seed 0   full done: ...").
fn stage_names(err: &str) -> Vec<String> {
    err.lines()
        .filter_map(|l| l.split_once(" done: ").map(|(head, _)| head))
        .filter(|head| head.starts_with("seed "))
        .filter_map(|head| head.split_whitespace().nth(2).map(String::from))
        .collect()
}

/// `strategy.middle_substeps`: the one-sub-step point is re-solved at the intermediate
/// resolution before the full problem, only when that resolution is below the problem's.
#[test]
fn the_cold_path_passes_through_the_intermediate_resolution_below_the_problems_own() {
    assert_eq!(stages_of("2", "3"), ["coarse", "middle", "full"]);
    assert_eq!(stages_of("0", "3"), ["coarse", "full"]);
    assert_eq!(stages_of("3", "3"), ["coarse", "full"]);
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
        "seeds = 1\nsegments = 2\nsubsteps = 1\n[strategy]\nstarts = 1\n[solver]\nmax_iter = 5\n",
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
        // the default grid: on 3 segments per phase the 4-step RK4 path itself lies 0.1 mm
        // from the fine integration's, which verify's clearance check then catches
        "seeds = 1\nsegments = 6\nsubsteps = 4\n[strategy]\nstarts = 1\n",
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
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 3\nsubsteps = 4\n[strategy]\nstarts = 1\n",
    );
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

/// Solves `cfg` quietly into `out` with `set`, expecting it to converge; its solution file.
fn converged_solution(cfg: &Path, out: &Path, set: &str) -> PathBuf {
    let (code, stdout, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(cfg)
        .arg("--out")
        .arg(out)
        .args(["--set", set]));
    assert_eq!(code, 0, "{stdout}\n{err}");
    out.join("solution.json")
}

/// When the warm stage stops at its cap and the cold path fails too (here both are cut
/// short on purpose), the warm stage goes on where it stopped and converges.
#[test]
fn a_capped_warm_stage_goes_on_when_the_cold_path_fails() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 3\nsubsteps = 4\n[strategy]\nstarts = 1\n",
    );
    let first = converged_solution(&cfg, &dir.path().join("a"), "lambda=0.5");
    let (code, out, err) = run(gaitopt()
        .arg("solve")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("b"))
        .arg("--init")
        .arg(&first)
        .args(["--set", "lambda=0.6"])
        .args(["--set", "strategy.warm_max_iter=5"])
        .args(["--set", "strategy.warm_retry_max_iter=0"])
        .args(["--set", "strategy.coarse_max_iter=1"])
        .args(["--set", "solver.max_iter=40"]));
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

/// `strategy.warm_retry_max_iter`: a warm stage stopped by its cap with the inexact
/// (`shared`) Hessian goes on from where it stopped with the exact one, and converges
/// there without the cold path; when the warm stage's Hessian is exact already, or the
/// retry is off, the cold path follows at once.
#[test]
fn a_warm_stage_capped_with_the_shared_hessian_goes_on_with_the_exact_one() {
    let dir = tempfile::tempdir().unwrap();
    let body =
        "seeds = 1\nsegments = 3\nsubsteps = 2\n[strategy]\nstarts = 1\nmiddle_substeps = 0\n";
    let cfg = write_config(dir.path(), body);
    let init = converged_solution(&cfg, &dir.path().join("a"), "lambda=0.5");
    let capped = ["lambda=0.7", "strategy.warm_max_iter=3"];
    let stages = |case: &str, more: &[&str]| {
        let sets: Vec<&str> = capped.iter().chain(more).copied().collect();
        let case = dir.path().join(case);
        std::fs::create_dir_all(&case).unwrap();
        let (stages, err) = solve_stages(&case, body, Some(&init), &sets);
        assert!(
            err.contains("warm done: Maximum_Iterations_Exceeded after 3 iterations"),
            "{err}"
        );
        (stages, err)
    };
    let (retried, err) = stages("retry", &[]);
    assert_eq!(retried, ["warm", "warm-exact"], "{err}");
    assert!(err.contains("warm-exact done: Solve_Succeeded"), "{err}");
    let doc = json(&dir.path().join("retry/out/solution.json"));
    assert_eq!(doc["status"]["converged"], true);
    let (exact, err) = stages("exact", &["strategy.warm_hessian=\"exact\""]);
    assert_eq!(exact, ["warm", "coarse", "full"], "{err}");
    let (off, err) = stages("off", &["strategy.warm_retry_max_iter=0"]);
    assert_eq!(off, ["warm", "coarse", "full"], "{err}");
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A tiny, unconverged solution (a few iterations) of `model` at `lambda` in `out`.
fn tiny_solution(dir: &Path, model: &str, lambda: &str, out: &str) -> PathBuf {
    let cfg = write_pointing_at(
        dir,
        &format!("{out}.toml"),
        "model",
        model,
        "seeds = 1\nsegments = 2\nsubsteps = 1\n[strategy]\nstarts = 1\n[solver]\nmax_iter = 3\n",
    );
    let (_, out_text, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.join(out))
        .args(["--set", lambda]));
    let path = dir.join(out).join("solution.json");
    assert!(path.exists(), "{out_text}\n{err}");
    path
}

/// `strategy.lambda_predictor`: a warm start from the same problem at another lambda is
/// moved along the front's tangent before the re-solve (its stage is named `tangent`);
/// from a problem that differs in more than lambda (here the foot's mass) it is not. A
/// start from another speed is replayed at this speed and solved as a guess: no warm
/// stage (with one sub-step there is no stage before the full problem).
#[test]
fn the_predictor_steps_along_the_tangent_only_from_the_same_problem_at_another_lambda() {
    let dir = tempfile::tempdir().unwrap();
    let src = tiny_solution(
        dir.path(),
        "configs/models/amputee.toml",
        "lambda=0.5",
        "src",
    );
    let stage_of = |sets: &[&str]| {
        let (stages, err) = solve_stages(
            dir.path(),
            "seeds = 1\nsegments = 2\nsubsteps = 1\n[strategy]\nstarts = 1\n\
             lambda_predictor = true\n[solver]\nmax_iter = 3\n",
            Some(&src),
            sets,
        );
        (stages.into_iter().next().unwrap_or_default(), err)
    };
    let (stage, err) = stage_of(&["lambda=0.55"]);
    assert_eq!(stage, "tangent", "{err}");
    let (stage, err) = stage_of(&["lambda=0.55", "prosthesis.mass_factor=1.25"]);
    assert_eq!(stage, "warm", "{err}");
    let (stage, err) = stage_of(&["lambda=0.55", "speed=1.2"]);
    assert_eq!(stage, "full", "{err}");
    assert!(
        err.contains("walks at 1.300 m/s, replayed at 1.200 m/s (phase durations x 1.083"),
        "{err}"
    );
}

/// A start replayed from another speed is a point of the full grid: its cold path begins
/// at the intermediate stage, where a guess begins at the one-sub-step stage; without an
/// intermediate stage it takes the one-sub-step stage.
#[test]
fn a_start_from_another_speed_begins_at_the_intermediate_stage() {
    let dir = tempfile::tempdir().unwrap();
    let src = tiny_solution(
        dir.path(),
        "configs/models/amputee.toml",
        "lambda=0.5",
        "src",
    );
    let stages = |middle: &str| {
        let body = format!(
            "seeds = 1\nsegments = 2\nsubsteps = 3\nlambda = 0.5\n[strategy]\nstarts = 1\n\
             coarse_max_iter = 3\nmiddle_substeps = {middle}\n[solver]\nmax_iter = 3\n"
        );
        let (stages, err) = solve_stages(dir.path(), &body, Some(&src), &["speed=1.2"]);
        assert!(err.contains("replayed at 1.200 m/s"), "{err}");
        stages
    };
    assert_eq!(stages("2"), ["middle", "full"]);
    assert_eq!(stages("0"), ["coarse", "full"]);
}

/// `strategy.stop_above`: a seed whose intermediate stage converges above the objective
/// to beat stops there, reported as unconverged with its own status and exit code.
#[test]
fn a_seed_whose_intermediate_stage_ends_above_stop_above_stops_there() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 2\nsubsteps = 3\n[strategy]\nstarts = 1\n\
         middle_substeps = 2\nstop_above = 1e-9\n",
    );
    let (code, out, err) = run(gaitopt()
        .arg("solve")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path()));
    assert_eq!(stage_names(&err), ["coarse", "middle"], "{err}");
    assert_eq!(code, 4, "{out}\n{err}");
    assert!(
        out.contains("1 seed(s) stopped after the intermediate stage, above `strategy.stop_above`"),
        "{out}"
    );
    let doc = json(&dir.path().join("solution.json"));
    assert_eq!(doc["status"]["converged"], false);
    assert_eq!(doc["status"]["solver_status"], "Stopped_Above_Target");
    assert_eq!(doc["status"]["seeds"][0]["status"], "Stopped_Above_Target");
}

/// `--init` with several files, or with a folder of solutions, gives one seed per file,
/// each recorded with its file as origin.
#[test]
fn init_with_several_files_or_a_folder_gives_one_seed_per_file() {
    let dir = tempfile::tempdir().unwrap();
    let model = "configs/models/amputee.toml";
    let runs = dir.path().join("runs");
    std::fs::create_dir_all(&runs).unwrap();
    let a = tiny_solution(&runs, model, "lambda=0.5", "a");
    let b = tiny_solution(&runs, model, "lambda=0.6", "b");
    let c = tiny_solution(&runs, model, "lambda=0.7", "c");
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 2\nsubsteps = 1\n[solver]\nmax_iter = 2\n",
    );
    let origins = |out: &str, inits: &[&Path], jobs: &str| {
        let mut cmd = gaitopt();
        cmd.args(["solve", "-q", "--jobs", jobs])
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join(out))
            .arg("--init")
            .args(inits);
        let (_, o, e) = run(&mut cmd);
        let doc = json(&dir.path().join(out).join("solution.json"));
        let seeds = doc["status"]["seeds"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        assert_eq!(doc["status"]["seeds_tried"], seeds.len(), "{o}\n{e}");
        assert_eq!(doc["status"]["starts_screened"], 0);
        seeds
            .iter()
            .map(|s| {
                assert_eq!(s["origin"]["kind"], "init", "{s}");
                s["origin"]["file"].as_str().unwrap().to_string()
            })
            .collect::<Vec<_>>()
    };
    let two = origins("two", &[&a, &c], "1");
    assert_eq!(two, [a.display().to_string(), c.display().to_string()]);
    // a folder: every */solution.json in it, sorted; in worker processes too
    let all = origins("folder", &[&runs], "2");
    assert_eq!(all.len(), 3, "{all:?}");
    for (f, want) in all.iter().zip([&a, &b, &c]) {
        assert!(
            Path::new(f).ends_with(want.strip_prefix(&runs).unwrap()),
            "{f}"
        );
    }
}

/// With more starts than seeds, the starts are screened and the best are refined; the
/// worker processes of `--jobs 2` choose the same seeds as one process, and the report
/// has the seeds' origins, signatures and the distinct optima.
#[test]
fn screening_refines_the_best_starts_in_one_process_or_in_workers() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "seeds = 2\nsegments = 2\nsubsteps = 2\n[strategy]\nstarts = 5\nscreen_max_iter = 8\n\
         coarse_max_iter = 5\n[solver]\nmax_iter = 5\n",
    );
    let solve = |out: &str, jobs: &str| {
        let (_, o, e) = run(gaitopt()
            .args(["solve", "--jobs", jobs])
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join(out)));
        assert!(e.contains("5 screened starts"), "{e}");
        assert!(o.contains("distinct optima"), "{o}");
        json(&dir.path().join(out).join("solution.json"))
    };
    let one = solve("one", "1");
    let two = solve("two", "2");
    for doc in [&one, &two] {
        let st = &doc["status"];
        assert_eq!(st["starts_screened"], 5);
        assert_eq!(st["seeds_tried"], 2);
        let seeds = st["seeds"].as_array().unwrap();
        assert_eq!(seeds.len(), 2);
        for s in seeds {
            assert_eq!(s["origin"]["kind"], "guess");
            assert_eq!(s["origin"]["member"], s["seed"]);
            assert!(s["screened"]["iterations"].as_u64().unwrap() <= 8);
            assert!(s["signature"]["stride_time"].as_f64().unwrap() > 0.0);
            assert_eq!(s["signature"]["duty_factor"].as_array().unwrap().len(), 2);
        }
        let n = st["optima"].as_array().unwrap().len();
        assert_eq!(st["distinct_optima"], n);
    }
    let chosen = |doc: &serde_json::Value| -> Vec<u64> {
        let mut v: Vec<u64> = doc["status"]["seeds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["seed"].as_u64().unwrap())
            .collect();
        v.sort();
        v
    };
    assert_eq!(chosen(&one), chosen(&two));
    // the screened objectives the workers report are the ones of one process, seed by
    // seed (the two list their seeds in different orders)
    let screened = |doc: &serde_json::Value| -> Vec<(u64, f64)> {
        let mut v: Vec<(u64, f64)> = doc["status"]["seeds"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| {
                (
                    s["seed"].as_u64().unwrap(),
                    s["screened"]["objective"].as_f64().unwrap(),
                )
            })
            .collect();
        v.sort_by_key(|p| p.0);
        v
    };
    assert_eq!(screened(&one), screened(&two));
}

/// A non-amputee solution starts the amputee problem: states as they are, muscles by name
/// and leg, the motor's torque from the dropped ankle muscles.
#[test]
fn a_non_amputee_solution_maps_onto_the_amputee_problem() {
    let dir = tempfile::tempdir().unwrap();
    let src = tiny_solution(
        dir.path(),
        "configs/models/non-amputee.toml",
        "lambda=0.5",
        "n",
    );
    let cfg = write_config(dir.path(), "seeds = 1\nsegments = 2\nsubsteps = 1\n");
    let config = gaitopt_solve::load(&cfg, &[]).unwrap();
    let problem = config.problem().unwrap();
    let start = gaitopt_solve::init::read_init(&src, &config, &problem).unwrap();
    let layout = problem.layout();
    assert_eq!(start.x.len(), layout.len());
    assert!(start.multipliers.is_none());
    let doc = json(&src);
    let zs: Vec<f64> = doc["decision_vector"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let muscles = doc["muscles"].as_array().unwrap();
    let (nx, nu_src) = (layout.nx, muscles.len());
    let model = &problem.model;
    let act = &model.actuators()[0];
    let pros = model
        .legs()
        .iter()
        .position(|l| l.ankle == act.coordinate)
        .unwrap();
    let src_legs: Vec<&str> = doc["legs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    // the source muscles of the prosthesis-side leg with no amputee counterpart
    let base = |name: &str, leg: &str| name.trim_end_matches(leg).trim_end_matches('_').to_string();
    let kept: Vec<String> = model
        .muscles()
        .iter()
        .map(|m| format!("{}@{}", base(&m.name, &model.legs()[m.leg].name), m.leg))
        .collect();
    let dropped: Vec<usize> = (0..nu_src)
        .filter(|&j| {
            let leg_name = muscles[j]["leg"].as_str().unwrap();
            let leg = src_legs.iter().position(|l| *l == leg_name).unwrap();
            let key = format!(
                "{}@{leg}",
                base(muscles[j]["name"].as_str().unwrap(), leg_name)
            );
            leg == pros && !kept.contains(&key)
        })
        .collect();
    assert_eq!(dropped.len(), nu_src - model.muscles().len(), "{dropped:?}");
    let mut some_torque = false;
    for node in layout.all_nodes() {
        let s0 = layout.state(node).start;
        let src0 = layout.phases + (node.phase * layout.segments + node.seg) * (nx + nu_src);
        assert_eq!(&start.x[s0..s0 + nx], &zs[src0..src0 + nx]);
        let su = &zs[src0 + nx..src0 + nx + nu_src];
        let torque: f64 = dropped
            .iter()
            .map(|&j| {
                muscles[j]["moment_arm"]["ankle"].as_f64().unwrap()
                    * su[j]
                    * muscles[j]["f_iso"].as_f64().unwrap()
            })
            .sum();
        let want = (torque / act.torque_limit).clamp(-1.0, 1.0);
        let got = start.x[layout.controls(node).start + model.muscles().len()];
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        some_torque |= want.abs() > 1e-6;
    }
    assert!(
        some_torque,
        "the dropped muscles carry no torque in this test"
    );
    // and the mapped start solves (a few iterations)
    let (_, o, e) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("mapped"))
        .arg("--init")
        .arg(&src)
        .args(["--set", "solver.max_iter=3"]));
    let out = json(&dir.path().join("mapped/solution.json"));
    assert_eq!(
        out["status"]["seeds"][0]["origin"]["kind"], "init",
        "{o}\n{e}"
    );
}

/// The deepest swing point below the floor that `failed` (a refinement's failed checks)
/// names, mm: "... at 0.27 mm below the clearance ...".
fn report_depth_mm(failed: &[serde_json::Value]) -> f64 {
    failed
        .iter()
        .filter_map(|f| {
            let (before, _) = f.as_str()?.split_once(" mm below the clearance")?;
            before.rsplit(' ').next()?.parse::<f64>().ok()
        })
        .fold(f64::NAN, f64::max)
}

/// `strategy.refine_substeps`: a solution of the 1-sub-step problem fails `verify`'s
/// integration checks; the solve then refines it to 4 sub-steps (4 clearance samples per
/// segment kept: 1 per sub-step), and the file it writes is the refined problem's, passes
/// `verify`, and records what the config asked for and what the refinement did.
#[test]
fn a_solution_the_fine_integration_disagrees_with_is_refined_until_it_verifies() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(
        dir.path(),
        "seeds = 1\nsegments = 3\nsubsteps = 1\nclearance_per_substep = 4\n\
         [strategy]\nstarts = 1\nrefine_substeps = 4\n",
    );
    let (code, out, err) = run(gaitopt()
        .args(["solve"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path()));
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains("integration refined"), "{out}");
    let doc = json(&dir.path().join("solution.json"));
    let r = &doc["status"]["refinement"];
    assert!(!r["failed"].as_array().unwrap().is_empty(), "{r}");
    assert_eq!(r["substeps"], serde_json::json!([1, 4]));
    assert_eq!(r["clearance_per_substep"], serde_json::json!([4, 1]));
    assert_eq!(r["converged"], true);
    assert_eq!(r["passed"], true);
    assert_eq!(doc["problem"]["substeps"], 4);
    assert_eq!(doc["problem"]["clearance_per_substep"], 1);
    assert_eq!(doc["problem"]["refined_from"]["substeps"], 1);
    assert_eq!(doc["problem"]["refined_from"]["clearance_per_substep"], 4);
    // the toes dipped below the floor between the samples: the margin is raised by 1.2
    // times the depth, and the config's is what the problem was asked for
    let [before, after] = [0, 1].map(|k| r["clearance_margin"][k].as_f64().unwrap());
    let depth = 1e-3 * report_depth_mm(r["failed"].as_array().unwrap());
    assert_eq!(before, 0.0, "{r}");
    // (the message gives the depth to 0.01 mm)
    let (lo, hi) = (1.2 * (depth - 5e-6), 1.2 * (depth + 5e-6) + 1e-5);
    assert!(after >= lo && after <= hi, "{after} for {depth}");
    assert_eq!(doc["problem"]["clearance_margin"], after);
    assert_eq!(doc["problem"]["refined_from"]["clearance_margin"], 0.0);
    let refined = doc["summary"]["total_cost_rate"].as_f64().unwrap();
    assert!((refined - r["objective"][1].as_f64().unwrap()).abs() <= 1e-9 * refined);
    let (vcode, vout, _) = run(gaitopt()
        .arg("verify")
        .arg(dir.path().join("solution.json")));
    assert_eq!(vcode, 0, "{vout}");
    // with `strategy.inherit_refinement`, a solve started from the refined solution (a
    // chain's next lambda) takes its sub-steps at once: no search at 1 sub-step, no
    // refinement of its own
    let next = dir.path().join("next");
    let (code, out, err) = run(gaitopt()
        .args(["solve"])
        .arg(&cfg)
        .arg("--out")
        .arg(&next)
        .args([
            "--set",
            "lambda=0.9",
            "--set",
            "strategy.inherit_refinement=true",
        ])
        .arg("--init")
        .arg(dir.path().join("solution.json")));
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        err.contains("4 (refined from 1, as a start was) sub-steps"),
        "{err}"
    );
    let doc = json(&next.join("solution.json"));
    assert_eq!(doc["problem"]["substeps"], 4);
    assert_eq!(doc["problem"]["clearance_per_substep"], 1);
    assert_eq!(doc["problem"]["refined_from"]["substeps"], 1);
    assert!(doc["status"]["refinement"].is_null(), "{}", doc["status"]);
    assert_eq!(doc["status"]["converged"], true);
    let (vcode, vout, _) = run(gaitopt().arg("verify").arg(next.join("solution.json")));
    assert_eq!(vcode, 0, "{vout}");
}
