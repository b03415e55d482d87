//! Scheduling with a stand-in for `gaitopt solve`: a shell script that "converges",
//! fails or dies depending on the job's lambda, so that continuation, warm starts past
//! a failed neighbour, crashed jobs, resume and shards can be checked exactly and fast.

#![cfg(unix)]

mod common;

use common::{repo, solver_script, stand_in, StandIn};

use gaitopt_sweep::{merge, plan, run, RunOptions, Shard, Silent, Summary, Sweep};
use std::path::{Path, PathBuf};

/// Converges (exit 0) except at lambda = 0.3 (not converged, exit 4 as `gaitopt solve`) and lambda = 0.5
/// (killed by a signal, no solution.json). Appends its --out folder to ../runs.txt. Its
/// decision vector is `[lambda, 1 if warm-started else 0]`.
const FAKE_SOLVE: &str = r#"echo "$out" >> "$(dirname "$out")/runs.txt"
echo "init=$init"
echo "workers=$GAITOPT_WORKERS"
if [ "$lambda" = "0.5" ]; then kill -9 $$; fi
status=Solve_Succeeded; converged=true; code=0
if [ "$lambda" = "0.3" ]; then status=Maximum_Iterations_Exceeded; converged=false; code=4; fi
started=0; if [ -n "$init" ]; then started=1; fi
cat > "$out/solution.json" <<JSON
{"decision_vector": [$lambda, $started],
 "status": {"solver_status": "$status", "converged": $converged, "iterations": 7,
  "constraint_violation": 1e-9, "seeds_tried": 1, "seeds_reaching_best": 1,
  "wall_seconds": 0.5},
 "summary": {"total_cost_rate": $lambda, "duty_factor": {"bio": 0.6, "pros": 0.58}}}
JSON
exit $code
"#;

struct Fixture {
    _stand_in: StandIn,
    root: PathBuf,
    sweep: Sweep,
    program: PathBuf,
}

fn fixture(vary: &str) -> Fixture {
    let stand = stand_in(&solver_script(FAKE_SOLVE));
    let base = repo().join("configs/paper/amputee.toml");
    let text = format!(
        "base = {:?}\ncontinuation = \"lambda\"\n[vary]\n{vary}",
        base
    );
    let sweep = Sweep::parse(&text, &stand.root.join("sweep.toml")).unwrap();
    Fixture {
        root: stand.root.clone(),
        program: stand.program.clone(),
        _stand_in: stand,
        sweep,
    }
}

impl Fixture {
    fn options(&self, out: &str) -> RunOptions {
        RunOptions {
            program: self.program.clone(),
            out: self.root.join(out),
            workers: 2,
            shard: None,
            resume: false,
            reuse: Vec::new(),
            certify: true,
        }
    }

    /// A sweep along `lambda` in this fixture's folder.
    fn line(&self, name: &str, lambdas: &str) -> Sweep {
        let base = repo().join("configs/paper/amputee.toml");
        let text =
            format!("base = {base:?}\ncontinuation = \"lambda\"\n[vary]\nlambda = {lambdas}\n");
        Sweep::parse(&text, &self.root.join(format!("{name}.toml"))).unwrap()
    }
}

fn runs(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_to_string(out.join("runs.txt"))
        .unwrap_or_default()
        .lines()
        .map(|l| {
            Path::new(l)
                .file_name()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    v.sort();
    v
}

fn cell(s: &Summary, job: &str, col: &str) -> String {
    let row = s.rows.iter().find(|r| r.job == job).unwrap();
    match row.get(col) {
        None => String::new(),
        Some(serde_json::Value::String(v)) => v.clone(),
        Some(v) => v.to_string(),
    }
}

const LINE: &str = "lambda = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]\n";

#[test]
fn continuation_warm_starts_from_the_last_converged_job_before_it() {
    let f = fixture(LINE);
    let opts = f.options("out");
    let outcome = run(&f.sweep, &opts, &mut Silent).unwrap();
    let s = &outcome.summary;
    let inits: Vec<String> = s.rows.iter().map(|r| cell(s, &r.job, "init")).collect();
    assert_eq!(
        inits,
        [
            "",
            "lambda=0.1",
            "lambda=0.2",
            "lambda=0.2",
            "lambda=0.4",
            "lambda=0.4"
        ],
        "0.4 starts from 0.2, past the failed 0.3; 0.6 from 0.4, past the crashed 0.5"
    );
    for (job, from) in [("lambda=0.2", "lambda=0.1"), ("lambda=0.4", "lambda=0.2")] {
        let cmd = std::fs::read_to_string(opts.out.join(job).join("command.txt")).unwrap();
        let init = opts.out.join(from).join("solution.json");
        assert!(
            cmd.contains(&format!("--init {}", init.display())),
            "{job}: {cmd}"
        );
    }
    let log = std::fs::read_to_string(opts.out.join("lambda=0.2/solve.log")).unwrap();
    assert!(log.contains("lambda=0.1/solution.json"), "{log}");
    assert_eq!(
        cell(s, "lambda=0.3", "status"),
        "Maximum_Iterations_Exceeded"
    );
    assert_eq!(cell(s, "lambda=0.3", "exit_code"), "4");
    assert_eq!(cell(s, "lambda=0.5", "status"), "error: killed by signal 9");
    assert_eq!(cell(s, "lambda=0.5", "exit_code"), "");
    assert_eq!(outcome.counts.failed, 2);
    assert_eq!(outcome.counts.done, 6);
}

#[test]
fn a_lone_chain_tells_its_solves_they_have_the_machine_to_themselves() {
    // one chain along lambda: with 2 workers allowed, only one process ever runs, so each
    // solve may use every core for its Hessian threads
    let f = fixture("lambda = [0.1, 0.2]\n");
    let opts = f.options("out");
    run(&f.sweep, &opts, &mut Silent).unwrap();
    for job in ["lambda=0.1", "lambda=0.2"] {
        let log = std::fs::read_to_string(opts.out.join(job).join("solve.log")).unwrap();
        assert!(log.contains("workers=1\n"), "{job}: {log}");
    }
}

#[test]
fn parallel_chains_tell_their_solves_how_many_share_the_machine() {
    // two chains of one job each; the jobs start together (or one after the other, when
    // the first has finished): never more sharing than workers, never less than 1
    let f = fixture("lambda = [0.1]\nspeed = [1.1, 1.3]\n");
    let opts = f.options("out");
    run(&f.sweep, &opts, &mut Silent).unwrap();
    let mut told = Vec::new();
    for job in ["lambda=0.1_speed=1.1", "lambda=0.1_speed=1.3"] {
        let log = std::fs::read_to_string(opts.out.join(job).join("solve.log")).unwrap();
        let n: usize = log
            .lines()
            .find_map(|l| l.strip_prefix("workers="))
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("{job}: {log}"));
        told.push(n);
    }
    assert!(told.iter().all(|&n| (1..=2).contains(&n)), "{told:?}");
    // no chain ends before the first job has started, so the first to start saw both
    assert_eq!(told.iter().max(), Some(&2), "{told:?}");
}

#[test]
fn resume_reruns_only_missing_and_crashed_jobs() {
    let f = fixture(LINE);
    let mut opts = f.options("out");
    let first = run(&f.sweep, &opts, &mut Silent).unwrap();
    std::fs::remove_dir_all(opts.out.join("lambda=0.4")).unwrap();
    std::fs::remove_file(opts.out.join("runs.txt")).unwrap();
    opts.resume = true;
    let second = run(&f.sweep, &opts, &mut Silent).unwrap();
    assert_eq!(runs(&opts.out), ["lambda=0.4", "lambda=0.5"]);
    assert_eq!(second.counts.resumed, 4);
    // resumed rows read back exactly, including exit codes and warm starts
    for job in ["lambda=0.1", "lambda=0.2", "lambda=0.3", "lambda=0.6"] {
        let a = first.summary.rows.iter().find(|r| r.job == job).unwrap();
        let b = second.summary.rows.iter().find(|r| r.job == job).unwrap();
        assert_eq!(a.as_map(), b.as_map(), "{job}");
    }
    let on_disk = Summary::read(&opts.out).unwrap();
    assert_eq!(on_disk.rows.len(), 6);
}

#[test]
fn shards_hold_whole_chains_and_merge_to_the_whole() {
    let f = fixture("symmetry = [false, true]\nlambda = [0.1, 0.2]\nspeed = [1.1, 1.3]\n");
    let whole = run(&f.sweep, &f.options("whole"), &mut Silent).unwrap();
    assert_eq!(whole.summary.rows.len(), 8);
    let mut dirs = Vec::new();
    for k in 1..=3 {
        let mut opts = f.options(&format!("shard-{k}"));
        opts.shard = Some(Shard { k, n: 3 });
        let part = run(&f.sweep, &opts, &mut Silent).unwrap();
        // every chain (a line along lambda) is inside one shard: its second job warm-starts
        for row in &part.summary.rows {
            if row.job.contains("lambda=0.2") {
                assert!(row.get("init").is_some(), "{}", row.job);
            }
        }
        dirs.push(opts.out);
    }
    let merged = merge(&dirs, &f.root.join("merged")).unwrap();
    let strip = |s: &Summary| -> Vec<(String, Vec<(String, serde_json::Value)>)> {
        s.rows
            .iter()
            .map(|r| {
                let cells = r
                    .cells
                    .iter()
                    .filter(|(c, _)| c != "wall_seconds")
                    .cloned()
                    .collect();
                (r.job.clone(), cells)
            })
            .collect()
    };
    assert_eq!(strip(&merged), strip(&whole.summary));
    assert!(merged.dirs["symmetry=true_lambda=0.1_speed=1.1"].contains("shard-"));
}

#[test]
fn reuse_copies_the_same_job_started_the_same_way_and_solves_the_rest() {
    let f = fixture("lambda = [0.1, 0.2]\n");
    let a = f.options("a");
    run(&f.sweep, &a, &mut Silent).unwrap();
    // the stand-in does not record its config: give each result the one gaitopt would
    let p = plan(&f.sweep, None).unwrap();
    for (job, problem) in p.jobs.iter().zip(&p.problems) {
        let path = a.out.join(&job.name).join("solution.json");
        let mut doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        doc["problem"] = problem.clone();
        std::fs::write(&path, doc.to_string()).unwrap();
    }

    // 0.1 (cold) and 0.2 (from 0.1) are a's jobs; 0.4 is new
    let b = RunOptions {
        reuse: vec![a.out.clone(), f.root.join("not-there")],
        ..f.options("b")
    };
    let outcome = run(&f.line("b", "[0.1, 0.2, 0.4]"), &b, &mut Silent).unwrap();
    assert_eq!(runs(&b.out), ["lambda=0.4"]);
    assert_eq!(outcome.counts.reused, 2);
    assert_eq!(outcome.counts.done, 3);
    let s = &outcome.summary;
    assert_eq!(cell(s, "lambda=0.2", "status"), "Solve_Succeeded");
    assert_eq!(cell(s, "lambda=0.2", "init"), "lambda=0.1");
    assert_eq!(cell(s, "lambda=0.4", "init"), "lambda=0.2");
    let facts = std::fs::read_to_string(b.out.join("lambda=0.2/job.json")).unwrap();
    assert!(
        facts.contains(&a.out.join("lambda=0.2").display().to_string()),
        "{facts}"
    );
    assert_eq!(
        std::fs::read_to_string(b.out.join("lambda=0.2/solution.json")).unwrap(),
        std::fs::read_to_string(a.out.join("lambda=0.2/solution.json")).unwrap()
    );

    // started from 0.05, the same lambdas are other jobs: nothing is copied
    let c = RunOptions {
        reuse: vec![a.out.clone()],
        ..f.options("c")
    };
    let outcome = run(&f.line("c", "[0.05, 0.1, 0.2]"), &c, &mut Silent).unwrap();
    assert_eq!(outcome.counts.reused, 0);
    assert_eq!(runs(&c.out), ["lambda=0.05", "lambda=0.1", "lambda=0.2"]);
}
