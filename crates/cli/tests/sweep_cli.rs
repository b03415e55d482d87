//! `gaitopt sweep` and `gaitopt merge` end to end on a tiny problem (one seed, one
//! segment, one sub-step, three iterations: every job ends unconverged in a fraction of
//! a second, which is all the sweep mechanics need). Each test works in its own temporary
//! folder.

mod common;
use common::{gaitopt, repo, run, write_pointing_at};

use std::path::{Path, PathBuf};

/// Overrides that make every job tiny (no polish stage: it would add its own iterations
/// after the iteration limit).
const TINY: &str = "[set]\nseeds = 1\nsegments = 1\nsubsteps = 1\nsolver.max_iter = 3\n\
                    strategy.polish_max_iter = 0\n";

/// A sweep file in `dir` on the paper's base config; `body` follows the `base` line.
fn write_sweep(dir: &Path, body: &str) -> PathBuf {
    write_pointing_at(
        dir,
        "sweep.toml",
        "base",
        "configs/paper/amputee.toml",
        body,
    )
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> (i32, String, String) {
    run(gaitopt()
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(["--jobs", "2"])
        .args(extra))
}

/// The rows of a summary.csv as (header, records).
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let split = |l: &str| l.split(',').map(str::to_string).collect::<Vec<_>>();
    let header = split(lines.next().unwrap());
    (header, lines.map(split).collect())
}

fn column(header: &[String], rows: &[Vec<String>], name: &str) -> Vec<String> {
    let i = header.iter().position(|h| h == name).unwrap();
    rows.iter().map(|r| r[i].clone()).collect()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const GRID: &str = "[vary]\nlambda = [0.1, 0.5]\nsymmetry = [false, true]\n";

#[test]
fn two_by_two_sweep_writes_four_rows_with_a_column_per_varied_key() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), &format!("{TINY}{GRID}"));
    let out = dir.path().join("out");
    let (code, stdout, stderr) = sweep(&file, &out, &[]);
    assert_eq!(
        code, 4,
        "unconverged jobs make the sweep fail\n{stdout}\n{stderr}"
    );
    assert!(stdout.contains("4 of 4 jobs did not converge"), "{stdout}");
    assert!(
        stdout.contains("lambda=0.5_symmetry=true   Maximum_Iterations_Exceeded"),
        "{stdout}"
    );

    let (header, rows) = read_csv(&out.join("summary.csv"));
    assert_eq!(rows.len(), 4);
    assert_eq!(
        &header[..12],
        [
            "job",
            "status",
            "converged",
            "exit_code",
            "wall_seconds",
            "seeds_tried",
            "seeds_reaching_best",
            "iterations",
            "constraint_violation",
            "init",
            "lambda",
            "symmetry"
        ]
    );
    for col in [
        "stride_time",
        "total_cost_rate",
        "duty_factor_bio",
        "duty_factor_pros",
        "ankle_share_bio",
        "prosthesis_peak_torque",
    ] {
        assert!(header.iter().any(|h| h == col), "no {col} in {header:?}");
    }
    assert_eq!(
        column(&header, &rows, "job"),
        [
            "lambda=0.1_symmetry=false",
            "lambda=0.1_symmetry=true",
            "lambda=0.5_symmetry=false",
            "lambda=0.5_symmetry=true"
        ]
    );
    assert_eq!(
        column(&header, &rows, "lambda"),
        ["0.1", "0.1", "0.5", "0.5"]
    );
    assert_eq!(
        column(&header, &rows, "symmetry"),
        ["false", "true", "false", "true"]
    );
    assert_eq!(column(&header, &rows, "exit_code"), ["4"; 4]);
    assert_eq!(column(&header, &rows, "seeds_tried"), ["1"; 4]);

    let job = out.join("lambda=0.5_symmetry=true");
    let doc = json(&job.join("solution.json"));
    assert_eq!(doc["problem"]["lambda"], 0.5);
    assert_eq!(doc["problem"]["symmetry"], true);
    let cmd = std::fs::read_to_string(job.join("command.txt")).unwrap();
    assert!(
        cmd.contains(" solve ")
            && cmd.contains("--set lambda=0.5 --set symmetry=true -q")
            && cmd.contains("--set seeds=1"),
        "{cmd}"
    );
    assert!(job.join("solve.log").exists());
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["rows"].as_array().unwrap().len(), 4);
    assert_eq!(summary["varied"], serde_json::json!(["lambda", "symmetry"]));
}

#[test]
fn bad_sweep_files_are_refused_before_any_work_starts() {
    // (top-level lines, the rest after the tiny [set]), expected parts of the message
    let cases = [
        (
            "lamda = 1\n",
            "[vary]\nlambda = [0.1]\n",
            &["unknown field `lamda`"][..],
        ),
        (
            "",
            "[vary]\nlambda = []\n",
            &["vary.lambda = []", "at least one value"],
        ),
        (
            "",
            "[vary]\nlamda = [0.1, 0.2]\n",
            &["job lamda=0.1", "unknown field `lamda`"],
        ),
        (
            "",
            "[vary]\nlambda = [0.5, 1.5]\n",
            &["job lambda=1.5", "lambda = 1.5", "0 <= lambda <= 1"],
        ),
        (
            "continuation = \"speed\"\n",
            "[vary]\nlambda = [0.1]\n",
            &["continuation = \"speed\"", "a key of [vary] (lambda)"],
        ),
    ];
    for (top, rest, expected) in cases {
        let body = format!("{top}{TINY}{rest}");
        let dir = tempfile::tempdir().unwrap();
        let file = write_sweep(dir.path(), &body);
        let out = dir.path().join("out");
        let (code, _, err) = sweep(&file, &out, &[]);
        assert_eq!(code, 3, "{body}: {err}");
        for e in expected {
            assert!(err.contains(e), "{body}: expected {e:?} in {err}");
        }
        assert!(!out.exists(), "{body}: work started before validation");
    }
}

#[test]
fn shard_must_be_k_of_n() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), &format!("{TINY}{GRID}"));
    for bad in ["0/2", "3/2", "2"] {
        let (code, _, err) = sweep(&file, &dir.path().join("out"), &["--shard", bad]);
        assert_ne!(code, 0);
        assert!(err.contains("1 <= K <= N"), "{bad}: {err}");
    }
}

#[test]
fn resume_after_deleting_one_job_reruns_only_that_job() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), &format!("{TINY}{GRID}"));
    let out = dir.path().join("out");
    sweep(&file, &out, &[]);
    let log = |job: &str| out.join(job).join("solve.log");
    let mtime = |job: &str| std::fs::metadata(log(job)).unwrap().modified().unwrap();
    let kept = [
        "lambda=0.1_symmetry=false",
        "lambda=0.1_symmetry=true",
        "lambda=0.5_symmetry=true",
    ];
    let before: Vec<_> = kept.iter().map(|j| mtime(j)).collect();
    let (_, rows_before) = read_csv(&out.join("summary.csv"));
    std::fs::remove_dir_all(out.join("lambda=0.5_symmetry=false")).unwrap();

    let (code, _, err) = sweep(&file, &out, &["--resume"]);
    assert_eq!(code, 4, "{err}");
    let after: Vec<_> = kept.iter().map(|j| mtime(j)).collect();
    assert_eq!(before, after, "finished jobs were rerun");
    assert!(log("lambda=0.5_symmetry=false").exists());
    let (_, rows_after) = read_csv(&out.join("summary.csv"));
    assert_eq!(rows_after.len(), 4);
    // the resumed rows are read back exactly
    for (a, b) in rows_before.iter().zip(&rows_after) {
        if a[0] != "lambda=0.5_symmetry=false" {
            assert_eq!(a, b);
        }
    }
}

#[test]
fn resume_reruns_a_job_whose_config_changed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let file = write_sweep(dir.path(), &format!("{TINY}[vary]\nlambda = [0.1, 0.5]\n"));
    sweep(&file, &out, &[]);
    let mtime = |job: &str| {
        std::fs::metadata(out.join(job).join("solve.log"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before = (mtime("lambda=0.1"), mtime("lambda=0.5"));
    // the same jobs with one more iteration each: the old results are not theirs
    let file = write_sweep(
        dir.path(),
        &format!(
            "{}[vary]\nlambda = [0.1, 0.5]\n",
            TINY.replace("max_iter = 3", "max_iter = 4")
        ),
    );
    let (_, _, err) = run(gaitopt()
        .arg("sweep")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--jobs", "2", "--resume"]));
    assert!(err.contains("rerunning 2 jobs"), "{err}");
    assert_ne!(before.0, mtime("lambda=0.1"));
    assert_ne!(before.1, mtime("lambda=0.5"));
    let (h, rows) = read_csv(&out.join("summary.csv"));
    assert_eq!(column(&h, &rows, "iterations"), ["4", "4"]);
}

#[test]
fn shards_merged_equal_the_unsharded_rows() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(dir.path(), &format!("{TINY}{GRID}"));
    let whole = dir.path().join("whole");
    sweep(&file, &whole, &[]);
    let shards: Vec<PathBuf> = (1..=2)
        .map(|k| {
            let out = dir.path().join(format!("shard-{k}"));
            sweep(&file, &out, &["--shard", &format!("{k}/2")]);
            let (_, rows) = read_csv(&out.join("summary.csv"));
            assert_eq!(rows.len(), 2, "shard {k}/2 holds one chain of two jobs");
            out
        })
        .collect();
    let merged = dir.path().join("merged");
    let (code, stdout, err) = run(gaitopt()
        .arg("merge")
        .args(&shards)
        .arg("--out")
        .arg(&merged));
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("merged 4 rows from 2 folders"), "{stdout}");

    let key = |dir: &Path| {
        let (h, rows) = read_csv(&dir.join("summary.csv"));
        let cols = ["job", "lambda", "symmetry", "status", "iterations"];
        let picked: Vec<Vec<String>> = cols.iter().map(|c| column(&h, &rows, c)).collect();
        (h, picked)
    };
    let (h_whole, rows_whole) = key(&whole);
    let (h_merged, rows_merged) = key(&merged);
    assert_eq!(h_whole, h_merged);
    assert_eq!(rows_whole, rows_merged);
    let doc = json(&merged.join("summary.json"));
    let job_dir = doc["dirs"]["lambda=0.5_symmetry=true"].as_str().unwrap();
    assert!(
        Path::new(job_dir).join("solution.json").exists(),
        "{job_dir}"
    );

    // the same shard twice is no conflict; a changed row is
    let (code, _, _) = run(gaitopt()
        .arg("merge")
        .args([&shards[0], &shards[0], &shards[1]])
        .arg("--out")
        .arg(dir.path().join("twice")));
    assert_eq!(code, 0);
    let csv = shards[1].join("summary.csv");
    let json_file = shards[1].join("summary.json");
    std::fs::remove_file(&json_file).unwrap();
    let text = std::fs::read_to_string(&csv).unwrap();
    std::fs::write(&csv, text.replace("Maximum_Iterations_Exceeded", "Other")).unwrap();
    let (code, _, err) = run(gaitopt()
        .arg("merge")
        .args([&whole, &shards[1]])
        .arg("--out")
        .arg(dir.path().join("conflict")));
    assert_eq!(code, 1);
    assert!(
        err.contains("different rows") && err.contains("status"),
        "{err}"
    );
}

#[test]
fn continuation_passes_init_to_the_next_job_of_a_chain() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(
        dir.path(),
        // without certification: a converged second job may beat the first one, whose
        // re-solve from it would then be kept, and its row name that start instead
        &format!("continuation = \"lambda\"\ncertify = false\n{TINY}[vary]\nlambda = [0.1, 0.2]\n"),
    );
    let out = dir.path().join("out");
    sweep(&file, &out, &[]);
    let first = out.join("lambda=0.1");
    let second = out.join("lambda=0.2");
    let cmd = std::fs::read_to_string(second.join("command.txt")).unwrap();
    assert!(
        !cmd.contains("--init"),
        "an unconverged neighbour: cold start\n{cmd}"
    );

    // let the first job count as converged, then rerun the second
    let mut doc = json(&first.join("solution.json"));
    doc["status"]["converged"] = true.into();
    std::fs::write(first.join("solution.json"), doc.to_string()).unwrap();
    std::fs::write(first.join("job.json"), r#"{"exit_code": 0}"#).unwrap();
    std::fs::remove_dir_all(&second).unwrap();
    let (_, _, err) = sweep(&file, &out, &["--resume"]);

    let cmd = std::fs::read_to_string(second.join("command.txt")).unwrap();
    let init = first.join("solution.json");
    assert!(
        cmd.contains(&format!("--init {}", init.display())),
        "{cmd}\n{err}"
    );
    let (h, rows) = read_csv(&out.join("summary.csv"));
    assert_eq!(column(&h, &rows, "init"), ["", "lambda=0.1"]);
    // the child accepted the warm start (a rejected one exits 1 without a solution):
    // within its 3 iterations it converged (exit 0) or not (exit 4)
    let converged = column(&h, &rows, "converged");
    let codes = column(&h, &rows, "exit_code");
    assert_eq!(converged[0], "true");
    assert_eq!(codes[0], "0");
    let expected = if converged[1] == "true" { "0" } else { "4" };
    assert_eq!(codes[1], expected, "{converged:?} {codes:?}");
    assert!(second.join("solution.json").exists());
}

#[test]
fn a_model_override_is_relative_to_the_sweep_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("models")).unwrap();
    std::fs::copy(
        repo().join("configs/models/non-amputee.toml"),
        dir.path().join("models/legs.toml"),
    )
    .unwrap();
    let file = write_sweep(dir.path(), &format!("{TINY}model = \"models/legs.toml\"\n"));
    let out = dir.path().join("out");
    let (code, stdout, err) = sweep(&file, &out, &[]);
    assert_eq!(code, 4, "{stdout}{err}");
    let doc = json(&out.join("base/solution.json"));
    assert_eq!(doc["legs"], serde_json::json!(["right", "left"]));
    let cmd = std::fs::read_to_string(out.join("base/command.txt")).unwrap();
    let model = dir.path().join("models/legs.toml").canonicalize().unwrap();
    assert!(cmd.contains(model.to_str().unwrap()), "{cmd}");
}

#[test]
fn every_shipped_sweep_file_checks_out() {
    let expected = [
        ("design-front.toml", 3, 1),
        ("fig3a.toml", 26, 4),
        ("fig3a-one-seed.toml", 20, 2),
        ("fig3a-speed-limit.toml", 10, 2),
        ("impedance-front.toml", 8, 2),
        ("fig3a-passive.toml", 4, 1),
        ("fig3a-non-amputee.toml", 1, 1),
        ("fig4a.toml", 50, 10),
        ("fig4b.toml", 45, 5),
        ("figS3.toml", 39, 6),
        ("figS3-non-amputee.toml", 3, 3),
        ("tableS5-amputee.toml", 3, 3),
    ];
    let mut files: Vec<String> = std::fs::read_dir(repo().join("configs/sweeps"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    files.sort();
    let mut listed: Vec<&str> = expected.iter().map(|e| e.0).collect();
    listed.sort();
    assert_eq!(files, listed, "a sweep file without an expectation here");
    for (name, jobs, chains) in expected {
        let (code, stdout, err) = run(gaitopt()
            .arg("sweep")
            .arg(repo().join("configs/sweeps").join(name))
            .arg("--dry-run"));
        assert_eq!(code, 0, "{name}: {err}");
        let head = format!("{jobs} jobs in {chains} chains");
        assert!(stdout.starts_with(&head), "{name}: {stdout}");
        if name == "fig4b.toml" {
            // the chain heads start outward from 1.3 m/s (heads_along)
            for line in [
                "chain 1: speed=0.9_lambda=0.1 => speed=0.7_lambda=0.1 -> ",
                "chain 4: speed=1.3_lambda=0.1 -> ",
                "chain 5: speed=1.3_lambda=0.1 => speed=1.5_lambda=0.1 -> ",
            ] {
                assert!(stdout.contains(line), "{line}: {stdout}");
            }
        }
        if name == "fig3a.toml" {
            // a second chain starts at lambda 0.95 (split_at), on its own search
            for line in [
                "chain 1: lambda=0.1_symmetry=false -> lambda=0.2_symmetry=false -> ",
                "chain 2: lambda=0.95_symmetry=false -> lambda=0.99_symmetry=false -> ",
            ] {
                assert!(stdout.contains(line), "{line}: {stdout}");
            }
        }
        if name == "figS3-non-amputee.toml" {
            // both other cost models start from the Alexander-Minetti optimum
            for line in [
                "chain 1: cost_model=alexander-minetti => cost_model=force-squared\n",
                "chain 3: cost_model=alexander-minetti => cost_model=work\n",
            ] {
                assert!(stdout.contains(line), "{line}: {stdout}");
            }
        }
    }
}

/// A reduced problem that converges in seconds (3 segments per phase, 4 sub-steps).
const SMALL: &str = "[set]\nseeds = 1\nsegments = 3\nsubsteps = 4\n";

/// A real solve of lambda = 0.9 replaced by lambda = 0.5's solution (feasible for the
/// same problem, worse under 0.9's weights): the resumed sweep finds it beaten, re-solves
/// it from the solution that beats it most, keeps the better result and marks it.
#[test]
fn a_planted_worse_solution_is_re_solved_from_the_one_that_beats_it_and_certified() {
    let dir = tempfile::tempdir().unwrap();
    let file = write_sweep(
        dir.path(),
        &format!("continuation = \"lambda\"\n{SMALL}[vary]\nlambda = [0.5, 0.7, 0.9]\n"),
    );
    let out = dir.path().join("out");
    let (code, stdout, err) = sweep(&file, &out, &[]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    assert!(
        stdout.contains("certified 3 of 3 converged jobs; 0 repaired; 0 re-solves in 0 rounds"),
        "{stdout}"
    );

    let job = out.join("lambda=0.9");
    let chain = json(&job.join("solution.json"));
    let mut planted = json(&out.join("lambda=0.5/solution.json"));
    let (h, p) = (
        planted["summary"]["human_cost_rate"].as_f64().unwrap(),
        planted["summary"]["prosthesis_cost_rate"].as_f64().unwrap(),
    );
    let planted_j = 0.9 * h + 0.1 * p;
    planted["problem"] = chain["problem"].clone();
    planted["summary"]["total_cost_rate"] = planted_j.into();
    planted["summary"]["objective_weights"] = serde_json::json!({"human": 0.9, "prosthesis": 0.1});
    let planted_text = planted.to_string();
    std::fs::write(job.join("solution.json"), &planted_text).unwrap();

    let (code, stdout, err) = sweep(&file, &out, &["--resume"]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    assert!(
        stdout.contains(
            "certified 3 of 3 converged jobs; 1 repaired (lambda=0.9); 1 re-solves in 1 rounds"
        ),
        "{stdout}"
    );
    let (h, rows) = read_csv(&out.join("summary.csv"));
    assert_eq!(column(&h, &rows, "certified"), ["true", "true", "true"]);
    assert_eq!(column(&h, &rows, "repairs"), ["0", "0", "1"]);
    assert_eq!(column(&h, &rows, "repaired_from"), ["", "", "lambda=0.7"]);
    let now: f64 = column(&h, &rows, "total_cost_rate")[2].parse().unwrap();
    assert!(now < planted_j, "{now} >= planted {planted_j}");
    let cmd = std::fs::read_to_string(job.join("attempts/1/command.txt")).unwrap();
    let init = out.join("lambda=0.7/solution.json");
    assert!(cmd.contains(&format!("--init {}", init.display())), "{cmd}");
    assert!(cmd.contains("--set lambda=0.9"), "{cmd}");
    assert_eq!(
        std::fs::read_to_string(job.join("attempts/original/solution.json")).unwrap(),
        planted_text
    );
    let doc = json(&job.join("solution.json"));
    assert_eq!(doc["status"]["converged"], true);
    // the job's own problem; the file also records the objective the re-solve was told to
    // beat (the job's, as the planted solution had it), and whether it inherited its
    // start's refinement (when that start was refined)
    assert_eq!(
        doc["problem"]["strategy"]["stop_above"].as_f64(),
        Some(planted_j)
    );
    let without_target = |mut problem: serde_json::Value| {
        let st = problem["strategy"].as_object_mut().unwrap();
        st.remove("stop_above");
        st.remove("inherit_refinement");
        problem
    };
    assert_eq!(
        without_target(doc["problem"].clone()),
        without_target(chain["problem"].clone())
    );

    // certifying again finds nothing to do
    let (code, stdout, err) = sweep(&file, &out, &["--certify-only"]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    assert!(
        stdout.contains("certified 3 of 3 converged jobs; 0 repaired; 0 re-solves in 0 rounds"),
        "{stdout}"
    );
}

/// `gaitopt sweep A.toml B.toml --out-root DIR` with `args` (not quiet): the progress lines
/// go to stderr.
fn queue(files: &[&Path], root: &Path, args: &[&str]) -> (i32, String, String) {
    run(gaitopt()
        .arg("sweep")
        .args(files)
        .arg("--out-root")
        .arg(root)
        .args(["--jobs", "2"])
        .args(args))
}

#[test]
fn several_sweeps_run_from_one_queue_each_into_its_own_folder() {
    let dir = tempfile::tempdir().unwrap();
    let a = write_pointing_at(
        dir.path(),
        "a.toml",
        "base",
        "configs/paper/amputee.toml",
        &format!("{TINY}{GRID}"),
    );
    let b = write_pointing_at(
        dir.path(),
        "b.toml",
        "base",
        "configs/paper/amputee.toml",
        &format!("continuation = \"lambda\"\n{TINY}[vary]\nlambda = [0.2, 0.3]\n"),
    );
    let root = dir.path().join("results");
    let (code, stdout, err) = queue(&[&a, &b], &root, &[]);
    assert_eq!(
        code, 4,
        "unconverged jobs: exit 4 as for one sweep\n{stdout}\n{err}"
    );
    for line in [
        "a: 4 of 4 jobs did not converge:",
        "b: 2 of 2 jobs did not converge:",
        "queue: 2 worker slots busy",
    ] {
        assert!(stdout.contains(line), "{line:?} in\n{stdout}");
    }
    assert!(
        stdout.contains(&format!("wrote {}", root.join("a/summary.csv").display()))
            && stdout.contains(&format!("wrote {}", root.join("b/summary.csv").display())),
        "{stdout}"
    );
    // every progress line names its sweep
    for job in [
        "a/lambda=0.1_symmetry=false",
        "b/lambda=0.2",
        "b/lambda=0.3",
    ] {
        assert!(
            err.lines()
                .any(|l| l.contains(&format!("] {job}: Maximum_Iterations_Exceeded"))),
            "{job} in\n{err}"
        );
    }
    // each summary is the one its sweep writes alone
    let alone = dir.path().join("alone");
    sweep(&b, &alone, &[]);
    let (h, rows) = read_csv(&root.join("b/summary.csv"));
    let (h_alone, rows_alone) = read_csv(&alone.join("summary.csv"));
    assert_eq!(h, h_alone);
    let cols = [
        "job",
        "status",
        "converged",
        "exit_code",
        "iterations",
        "init",
        "lambda",
    ];
    for c in cols {
        assert_eq!(
            column(&h, &rows, c),
            column(&h_alone, &rows_alone, c),
            "{c}"
        );
    }
    assert_eq!(read_csv(&root.join("a/summary.csv")).1.len(), 4);

    // resumed, nothing runs again
    let (code, _, err) = queue(&[&a, &b], &root, &["--resume", "-q"]);
    assert_eq!(code, 4, "{err}");
    let doc = json(&root.join("b/lambda=0.3/job.json"));
    assert_eq!(doc["exit_code"], 4);
}

#[test]
fn a_queue_of_several_sweeps_refuses_one_folder_options_and_shared_folders() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!("{TINY}[vary]\nlambda = [0.1]\n");
    let a = write_pointing_at(
        dir.path(),
        "a.toml",
        "base",
        "configs/paper/amputee.toml",
        &body,
    );
    let b = write_pointing_at(
        dir.path(),
        "b.toml",
        "base",
        "configs/paper/amputee.toml",
        &body,
    );
    for extra in [
        &["--out", "x"][..],
        &["--shard", "1/2"],
        &["--certify-only"],
    ] {
        let (code, _, err) = run(gaitopt().arg("sweep").arg(&a).arg(&b).args(extra));
        assert_eq!(code, 1, "{extra:?}: {err}");
        assert!(
            err.contains("takes one sweep file (2 given)"),
            "{extra:?}: {err}"
        );
    }
    // two files of one name would share DIR/<name>
    std::fs::create_dir(dir.path().join("other")).unwrap();
    let a2 = write_pointing_at(
        &dir.path().join("other"),
        "a.toml",
        "base",
        "configs/paper/amputee.toml",
        &body,
    );
    let root = dir.path().join("results");
    let (code, _, err) = queue(&[&a, &a2], &root, &["-q"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("would both write into"), "{err}");
    assert!(!root.exists(), "work started");
    // --dry-run lists each
    let (code, stdout, err) = run(gaitopt().arg("sweep").arg(&a).arg(&b).arg("--dry-run"));
    assert_eq!(code, 0, "{err}");
    assert_eq!(stdout.matches("1 jobs in 1 chains").count(), 2, "{stdout}");
}

/// The reduced problem of [`SMALL`] from a single screened start: one solve that
/// converges in well under a minute.
const ONE_START: &str = "[set]\nseeds = 1\nsegments = 3\nsubsteps = 4\nstrategy.starts = 1\n";

/// A job that two listed sweeps share, on a reduced problem that converges: solved by the
/// first sweep, copied into the second (one real solve in all).
#[test]
fn a_job_two_sweeps_share_is_solved_once_and_copied() {
    let dir = tempfile::tempdir().unwrap();
    let body = format!("{ONE_START}[vary]\nlambda = [0.5]\n");
    let a = write_pointing_at(
        dir.path(),
        "a.toml",
        "base",
        "configs/paper/amputee.toml",
        &body,
    );
    let b = write_pointing_at(
        dir.path(),
        "b.toml",
        "base",
        "configs/paper/amputee.toml",
        &body,
    );
    let root = dir.path().join("results");
    let (code, stdout, err) = queue(&[&a, &b], &root, &[]);
    assert_eq!(code, 0, "{stdout}\n{err}");
    assert!(
        stdout.contains(
            "b: copied 1 jobs from other sweeps (the same problem, started the same way)"
        ),
        "{stdout}"
    );
    assert!(stdout.contains("(1 child processes"), "one solve: {stdout}");
    let copy = root.join("b/lambda=0.5");
    let facts = json(&copy.join("job.json"));
    assert_eq!(
        facts["reused_from"],
        root.join("a/lambda=0.5").display().to_string()
    );
    assert_eq!(
        std::fs::read_to_string(copy.join("solution.json")).unwrap(),
        std::fs::read_to_string(root.join("a/lambda=0.5/solution.json")).unwrap()
    );
    assert!(
        err.lines()
            .any(|l| l.contains("] b/lambda=0.5: Solve_Succeeded")
                && l.contains(&format!(
                    "copied from {}",
                    root.join("a/lambda=0.5").display()
                ))),
        "{err}"
    );
    let (h, rows) = read_csv(&root.join("b/summary.csv"));
    assert_eq!(column(&h, &rows, "converged"), ["true"]);
    assert_eq!(column(&h, &rows, "certified"), ["true"]);
}
