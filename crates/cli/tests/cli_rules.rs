//! The rules every command follows: a solution is given as its file or its folder, outputs
//! land inside the solution's folder and are replaced only with `--force`, distinct exit
//! codes listed in every `--help`, unconverged solutions marked on every figure, export and
//! report, `-q` and `-v` on every command, and errors that print their cause once and say
//! what a file of the wrong kind is (compared with `tests/golden/errors.txt`; set
//! `UPDATE_GOLDEN=1` to rewrite it).

mod common;
use common::{fixture, gaitopt, repo, run, write_pointing_at};

use std::path::{Path, PathBuf};

/// A folder `dir/run` holding the fixture as `solution.json` (it did not converge).
fn solution_folder(dir: &Path) -> PathBuf {
    let folder = dir.join("run");
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::copy(fixture(), folder.join("solution.json")).unwrap();
    folder
}

/// The fixture as a converged solution in `dir/ok/solution.json`.
fn converged_folder(dir: &Path) -> PathBuf {
    let folder = dir.join("ok");
    std::fs::create_dir_all(&folder).unwrap();
    let text = std::fs::read_to_string(fixture()).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["status"]["converged"] = serde_json::Value::Bool(true);
    doc["status"]["solver_status"] = "Solve_Succeeded".into();
    std::fs::write(folder.join("solution.json"), doc.to_string()).unwrap();
    folder
}

#[test]
fn every_command_that_reads_a_solution_accepts_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let folder = solution_folder(dir.path());
    for args in [
        vec!["report"],
        vec!["export", "--format", "csv"],
        vec!["animate"],
        vec!["plot", "--format", "svg"],
    ] {
        let (code, out, err) = run(gaitopt().args(&args).arg(&folder));
        assert_eq!(code, 0, "{args:?}: {out}{err}");
    }
    // verify reads the folder's solution too (from the repository, where the fixture's
    // model path points): the fixture has no decision vector, which verify names,
    // instead of `Is a directory`
    let (code, _, err) = run(gaitopt().current_dir(repo()).arg("verify").arg(&folder));
    assert_ne!(code, 0);
    assert!(err.contains("decision vector"), "{err}");
    assert!(!err.contains("directory"), "{err}");
}

#[test]
fn outputs_land_inside_the_solutions_folder_and_nothing_beside_it() {
    let dir = tempfile::tempdir().unwrap();
    let folder = solution_folder(dir.path());
    let with_slash = format!("{}/", folder.display());
    for args in [
        vec!["animate", &with_slash],
        vec!["export", &with_slash],
        vec!["export", "--format", "csv", &with_slash],
        vec!["plot", "--format", "svg", &with_slash],
    ] {
        let (code, _, err) = run(gaitopt().args(&args));
        assert_eq!(code, 0, "{args:?}: {err}");
    }
    for name in ["walk.svg", "solution.sto", "solution.csv", "gait.svg"] {
        assert!(folder.join(name).is_file(), "{name} not in the folder");
    }
    let beside: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(beside, ["run"], "files written beside the folder");
}

#[test]
fn an_existing_output_is_refused_by_name_and_replaced_with_force() {
    let dir = tempfile::tempdir().unwrap();
    let folder = solution_folder(dir.path());
    for (args, file) in [
        (vec!["animate"], "walk.svg"),
        (vec!["export"], "solution.sto"),
        (vec!["plot", "--format", "svg"], "gait.svg"),
    ] {
        let out = folder.join(file);
        std::fs::write(&out, "mine").unwrap();
        let (code, _, err) = run(gaitopt().args(&args).arg(&folder));
        assert_eq!(code, 3, "{args:?}: {err}");
        assert!(err.contains(file) && err.contains("--force"), "{err}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "mine");
        let (code, _, err) = run(gaitopt().args(&args).arg(&folder).arg("--force"));
        assert_eq!(code, 0, "{args:?}: {err}");
        assert_ne!(std::fs::read_to_string(&out).unwrap(), "mine");
    }
}

#[test]
fn design_refuses_to_replace_its_report_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let folder = solution_folder(dir.path());
    std::fs::write(folder.join("design.md"), "mine").unwrap();
    let (code, _, err) = run(gaitopt().arg("design").arg(&folder));
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("design.md") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(folder.join("design.md")).unwrap(),
        "mine"
    );
    let (code, _, err) = run(gaitopt().arg("design").arg(&folder).arg("--force"));
    assert_eq!(code, 0, "{err}");
}

#[test]
fn every_commands_help_lists_the_exit_codes() {
    let commands = [
        "solver-check",
        "solve",
        "sweep",
        "merge",
        "export",
        "report",
        "design",
        "animate",
        "plot",
        "verify",
    ];
    for c in commands {
        let (code, out, _) = run(gaitopt().args([c, "--help"]));
        assert_eq!(code, 0);
        for word in [
            "3 invalid input",
            "4 not converged",
            "5 verification failed",
        ] {
            assert!(out.contains(word), "{c} --help lacks {word:?}");
        }
    }
}

#[test]
fn usage_errors_invalid_input_and_an_unconverged_solve_exit_differently() {
    let dir = tempfile::tempdir().unwrap();
    let (usage, _, _) = run(gaitopt().args(["solve", "--no-such-option"]));
    let (missing, _, _) = run(gaitopt().args(["solve", "missing.toml"]));
    let cfg = write_pointing_at(
        dir.path(),
        "case.toml",
        "model",
        "configs/models/amputee.toml",
        "seeds = 1\nsegments = 2\nsubsteps = 1\n[strategy]\nstarts = 1\n[solver]\nmax_iter = 5\n",
    );
    let (bad_value, _, _) = run(gaitopt()
        .args(["solve", "-q", "--set", "lambda=7"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("bad")));
    let (limited, _, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("limited")));
    assert_eq!(
        [usage, missing, bad_value, limited],
        [2, 3, 3, 4],
        "usage, missing file, bad value, iteration limit: {err}"
    );
}

#[test]
fn verify_failing_a_tolerance_exits_with_its_own_code() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_pointing_at(
        dir.path(),
        "case.toml",
        "model",
        "configs/models/amputee.toml",
        "seeds = 1\nsegments = 2\nsubsteps = 1\n[strategy]\nstarts = 1\n[solver]\nmax_iter = 5\n",
    );
    let out = dir.path().join("limited");
    let (code, _, err) = run(gaitopt()
        .args(["solve", "-q"])
        .arg(&cfg)
        .arg("--out")
        .arg(&out));
    assert_eq!(code, 4, "{err}");
    // five iterations leave the constraints far from met; the folder is accepted
    let (code, stdout, err) = run(gaitopt().arg("verify").arg(&out));
    assert_eq!(code, 5, "{stdout}{err}");
    assert!(stdout.contains("FAILED"), "{stdout}");
}

#[test]
fn an_unconverged_solution_is_marked_on_figures_exports_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let bad = solution_folder(dir.path());
    let good = converged_folder(dir.path());
    for folder in [&bad, &good] {
        for args in [
            vec!["animate"],
            vec!["export"],
            vec!["export", "--format", "csv"],
            vec!["plot", "--format", "svg"],
            vec!["plot", "--format", "svg", "--figure", "kinetics"],
        ] {
            let (code, _, err) = run(gaitopt().args(&args).arg(folder));
            assert_eq!(code, 0, "{args:?}: {err}");
        }
    }
    let read = |f: &Path, name: &str| std::fs::read_to_string(f.join(name)).unwrap();
    for name in ["walk.svg", "gait.svg", "kinetics.svg"] {
        assert!(read(&bad, name).contains("NOT CONVERGED"), "{name}");
        assert!(!read(&good, name).contains("NOT CONVERGED"), "{name}");
    }
    let sto = read(&bad, "solution.sto");
    let header: Vec<&str> = sto.lines().take_while(|l| *l != "endheader").collect();
    assert!(
        header
            .iter()
            .any(|l| l.starts_with("comment=NOT CONVERGED")),
        "{sto:.300}"
    );
    assert!(!read(&good, "solution.sto").contains("NOT CONVERGED"));
    assert!(read(&bad, "solution.csv").starts_with("# NOT CONVERGED"));
    assert!(read(&good, "solution.csv").starts_with("time,"));
    let (_, report, _) = run(gaitopt().arg("report").arg(&bad));
    assert!(
        report.starts_with("WARNING: ") && report.lines().next().unwrap().contains("NOT CONVERGED"),
        "{report}"
    );
    let (_, report, _) = run(gaitopt().arg("report").arg(&good));
    assert!(!report.contains("WARNING"), "{report}");
}

#[test]
fn quiet_prints_nothing_and_verbose_names_the_files_read_and_written() {
    let dir = tempfile::tempdir().unwrap();
    let folder = solution_folder(dir.path());
    let (code, out, err) = run(gaitopt().args(["-q", "animate"]).arg(&folder));
    assert_eq!(code, 0, "{err}");
    assert_eq!((out.as_str(), err.as_str()), ("", ""));
    let (code, out, err) = run(gaitopt()
        .args(["export", "-v", "--format", "csv"])
        .arg(&folder));
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("reading") && err.contains("solution.json"),
        "{err}"
    );
    assert!(
        out.contains("wrote") && out.contains("solution.csv"),
        "{out}"
    );
    // both flags are accepted by every command, before or after its name
    for c in [
        "solver-check",
        "merge",
        "report",
        "verify",
        "plot",
        "design",
        "sweep",
    ] {
        for flag in ["-q", "-v"] {
            let (code, _, err) = run(gaitopt().args([flag, c, "--help"]));
            assert_eq!(code, 0, "{flag} {c}: {err}");
            let (code, _, err) = run(gaitopt().args([c, flag, "--help"]));
            assert_eq!(code, 0, "{c} {flag}: {err}");
        }
    }
    let (code, out, _) = run(gaitopt().args(["-q", "solver-check"]));
    assert_eq!((code, out.as_str()), (0, ""));
}

/// Runs `args` in `dir` and returns its stderr, expecting invalid input (exit 3).
fn refusal(dir: &Path, args: &[&str]) -> String {
    let (code, _, err) = run(gaitopt().current_dir(dir).args(args));
    assert_eq!(code, 3, "{args:?}: {err}");
    err
}

#[test]
fn errors_print_their_cause_once_and_say_what_a_wrong_file_is() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    solution_folder(d);
    std::fs::write(d.join("x.json"), std::fs::read(fixture()).unwrap()).unwrap();
    std::fs::write(d.join("job.json"), "{\"format\": \"gaitopt-job/1\"}").unwrap();
    std::fs::write(d.join("cut.json"), "{\"format\": \"gaitopt-solu").unwrap();
    std::fs::write(d.join("case.toml"), "lambda = \"high\"\n").unwrap();
    std::fs::create_dir(d.join("empty")).unwrap();
    let cases: [&[&str]; 10] = [
        &["solve", "missing.toml"],
        &["solve", "x.json"],
        &["solve", "run"],
        &["solve", "case.toml"],
        &["verify", "case.toml"],
        &["report", "job.json"],
        &["export", "cut.json"],
        &["animate", "empty"],
        &["plot", "missing.json"],
        &["solve", "case.toml", "--init", "case.toml"],
    ];
    let mut text = String::new();
    for args in cases {
        let err = refusal(d, args);
        assert_eq!(err.matches("error:").count(), 1, "{args:?}: {err}");
        text += &format!("$ gaitopt {}\n{err}", args.join(" "));
    }
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/errors.txt");
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&golden, &text).unwrap();
    }
    assert_eq!(
        text,
        std::fs::read_to_string(&golden).unwrap(),
        "run with UPDATE_GOLDEN=1 to accept"
    );
}
