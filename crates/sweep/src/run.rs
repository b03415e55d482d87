//! Running a sweep: every job is a child process `gaitopt solve BASE --out DIR/<job>
//! --set ... [--init DIR/<neighbour>/solution.json] -q` (Ipopt's linear solver MUMPS is
//! not thread-safe, so solves never share a process). The jobs run from the queue of
//! [`crate::queue`] (a sweep alone is a queue of one sweep): a job starts once the job
//! before it in its continuation chain has ended, so it can warm-start from that job's
//! converged solution.
//!
//! Per job, `DIR/<job>/` receives `solution.json` (written by the child), `solve.log` (its
//! stdout and stderr), `command.txt` (the exact command, shell-quoted) and `job.json`
//! (exit code, warm start, process wall time: what `--resume` reads back). The summary
//! is rewritten after every finished job.

use crate::grid::{chains, expand, head_parents, root, Job, Shard};
use crate::spec::{SpecError, Sweep};
use crate::summary::{error_row, row_from_solution, JobFacts, Row, Summary, SummaryError};
use gaitopt_solve::worker::failure_message;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::time::Instant;
use thiserror::Error;

/// The child's result file inside a job folder.
pub const SOLUTION_FILE: &str = "solution.json";
/// The child's captured output inside a job folder.
pub const LOG_FILE: &str = "solve.log";
/// The child's command line inside a job folder.
pub const COMMAND_FILE: &str = "command.txt";
/// What the sweep knows of a finished child (exit code, warm start).
pub const JOB_FILE: &str = "job.json";

/// Errors that stop a sweep (a failing job does not: it is a row).
#[derive(Debug, Error)]
pub enum RunError {
    /// The sweep file or a job's config is invalid.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The summary could not be written.
    #[error("writing the summary: {0}")]
    Summary(#[from] SummaryError),
    /// The output folder could not be made.
    #[error("cannot create output folder {path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// A worker count of zero.
    #[error("jobs = 0 is not allowed: at least one worker process")]
    NoWorkers,
    /// Two sweeps of one queue with the same output folder.
    #[error("{first} and {second} would both write into {out}: one output folder per sweep")]
    SameFolder {
        /// One sweep file.
        first: String,
        /// The other.
        second: String,
        /// Their output folder.
        out: String,
    },
    /// An error of one sweep of a queue of several.
    #[error("{sweep}: {source}")]
    InSweep {
        /// The sweep file.
        sweep: String,
        /// The error.
        #[source]
        source: Box<RunError>,
    },
}

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// The `gaitopt` binary that runs `solve` (usually `std::env::current_exe()`).
    pub program: PathBuf,
    /// Output folder.
    pub out: PathBuf,
    /// Number of worker processes at once.
    pub workers: usize,
    /// Run only this shard's chains.
    pub shard: Option<Shard>,
    /// Skip jobs whose `solution.json` exists, reading their results back.
    pub resume: bool,
    /// Other sweeps' output folders whose converged jobs stand in for this sweep's jobs
    /// of the same problem started the same way ([`crate::reuse`]).
    pub reuse: Vec<PathBuf>,
    /// Certify the front after the chains ([`crate::certify`]) when the sweep file's
    /// `certify` is on too; `false` (`gaitopt sweep --no-certify`) skips it.
    pub certify: bool,
}

/// Progress of a run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Jobs of this run (the shard's, with resumed ones).
    pub total: usize,
    /// Finished or resumed.
    pub done: usize,
    /// Running now.
    pub running: usize,
    /// Finished or resumed without converging.
    pub failed: usize,
    /// Resumed from an earlier run.
    pub resumed: usize,
    /// Found with a `solution.json` of a different config (the sweep or the base config
    /// changed since): run again.
    pub stale: usize,
    /// Copied from another sweep's folder (`--reuse`) instead of solved.
    pub reused: usize,
}

/// Receives progress on the thread that called [`run`] (or [`crate::queue::run_queue`]).
/// `sweep` is the sweep's position in the queue's list (0 for a sweep run alone);
/// `counts` are the whole queue's.
pub trait Observer {
    /// Before the first job starts (resumed jobs are already counted).
    fn planned(&mut self, _counts: &Counts) {}
    /// A job started (a child, or a copy from another sweep); `init` is the job it
    /// warm-starts from.
    fn started(&mut self, _sweep: usize, _job: &Job, _init: Option<&str>, _counts: &Counts) {}
    /// A job ended and its row is in its sweep's summary; `copied_from` is the job folder
    /// it was copied from instead of solved.
    fn finished(
        &mut self,
        _sweep: usize,
        _row: &Row,
        _copied_from: Option<&Path>,
        _counts: &Counts,
    ) {
    }
    /// A certification round of a sweep starts with this many re-solves.
    fn certify_round(&mut self, _sweep: usize, _round: usize, _attempts: usize) {}
    /// A certification re-solve ended (before the round's results are applied).
    fn attempt_finished(&mut self, _sweep: usize, _attempt: &crate::certify::AttemptEvent) {}
}

impl Counts {
    /// Adds `other`'s counts to these (the counts of a queue of several sweeps).
    pub fn add(&mut self, other: &Counts) {
        self.total += other.total;
        self.done += other.done;
        self.running += other.running;
        self.failed += other.failed;
        self.resumed += other.resumed;
        self.stale += other.stale;
        self.reused += other.reused;
    }
}

/// An observer that ignores everything.
pub struct Silent;

impl Observer for Silent {}

/// The result of a run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The summary as last written.
    pub summary: Summary,
    /// Final counts.
    pub counts: Counts,
    /// What certification did (`None`: it did not run).
    pub certification: Option<crate::certify::Report>,
}

/// The jobs of a sweep and the continuation chains of one shard, every job's config
/// checked.
#[derive(Clone, Debug)]
pub struct Plan {
    /// Every job of the sweep, in grid order.
    pub jobs: Vec<Job>,
    /// The chains of this shard (all chains without a shard): indices into `jobs`.
    pub chains: Vec<Vec<usize>>,
    /// Each chain's parent (an index into `chains`): the chain whose first job its first
    /// job starts from (`heads_along`); `None` for a chain that starts cold.
    pub parents: Vec<Option<usize>>,
    /// Each job's resolved config as `solution.json` records it (its `problem`).
    pub problems: Vec<Value>,
}

/// Expands the sweep, loads every job's config as `gaitopt solve` would (so that bad
/// input is reported before any work starts) and selects the shard's chains.
pub fn plan(sweep: &Sweep, shard: Option<Shard>) -> Result<Plan, SpecError> {
    let jobs = expand(sweep)?;
    let problems = sweep
        .check_jobs(&jobs)?
        .iter()
        .map(|c| serde_json::to_value(c).unwrap_or(Value::Null))
        .collect();
    let all = chains(sweep, &jobs);
    let all_parents = head_parents(sweep, &jobs, &all);
    // a tree of chains (heads_along) goes to its root chain's shard
    let kept: Vec<usize> = (0..all.len())
        .filter(|&c| shard.is_none_or(|s| s.holds(root(&all_parents, c))))
        .collect();
    let parents = kept
        .iter()
        .map(|&c| all_parents[c].and_then(|p| kept.iter().position(|&k| k == p)))
        .collect();
    let chains = kept.iter().map(|&c| all[c].clone()).collect();
    Ok(Plan {
        jobs,
        chains,
        parents,
        problems,
    })
}

/// Runs the sweep's jobs (those of `opts.shard`), writing `opts.out/summary.{csv,json}`
/// after each, then certifies its front (when `opts.certify` and the sweep file's
/// `certify` are on). Every job's config is loaded first, so a bad one stops the sweep
/// before any work starts. This is [`crate::queue::run_queue`] with one sweep.
pub fn run(
    sweep: &Sweep,
    opts: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<Outcome, RunError> {
    let queue = crate::queue::Queue {
        program: opts.program.clone(),
        workers: opts.workers,
        sweeps: vec![crate::queue::Listed {
            sweep,
            out: opts.out.clone(),
            shard: opts.shard,
            resume: opts.resume,
            reuse: opts.reuse.clone(),
            certify: opts.certify,
        }],
    };
    let (mut outcomes, _) = crate::queue::run_queue(&queue, observer)?;
    Ok(outcomes.remove(0))
}

/// The JSON file at `path`, if it is readable JSON.
pub(crate) fn read_json(path: &Path) -> Option<Value> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

/// What `--resume` finds in a job folder.
pub(crate) enum Resumed {
    /// No readable `solution.json`.
    Missing,
    /// A `solution.json` of another config.
    Stale,
    /// The row read back.
    Row(Row),
}

/// Whether a solution's recorded `problem` is `expected`. The model is compared by file
/// name, so that a result folder still resumes after the repository moved. A key the
/// record lacks is a setting added to gaitopt after the file was written; it matches when
/// the expected value is that setting's default (what the older run used).
pub(crate) fn same_problem(recorded: &Value, expected: &Value) -> bool {
    let defaults = serde_json::to_value(gaitopt_solve::Config::default()).unwrap_or(Value::Null);
    matches_with_defaults(&problem_key(recorded), &problem_key(expected), &defaults)
}

/// A resolved config with its model by file name: two complete configs (every key
/// present, as a plan's are) are the same problem for [`same_problem`] when their keys
/// are equal.
pub(crate) fn problem_key(problem: &Value) -> Value {
    gaitopt_solve::config::problem_without(problem, &[])
}

/// `recorded == expected`, where keys missing from `recorded` compare equal when
/// `expected` holds the value of `defaults` there.
fn matches_with_defaults(recorded: &Value, expected: &Value, defaults: &Value) -> bool {
    match (recorded, expected) {
        (Value::Object(r), Value::Object(e)) => {
            r.keys().all(|k| e.contains_key(k))
                && e.iter().all(|(k, ev)| match r.get(k) {
                    Some(rv) => matches_with_defaults(rv, ev, &defaults[k.as_str()]),
                    None => defaults.get(k) == Some(ev),
                })
        }
        _ => recorded == expected,
    }
}

/// The row of a job finished by an earlier run, if its `solution.json` is readable and
/// was made with the job's config (a file without `problem` is taken as it is).
pub(crate) fn resumed_row(job: &Job, dir: &Path, problem: &Value) -> Resumed {
    let Some(doc) = read_json(&dir.join(SOLUTION_FILE)) else {
        return Resumed::Missing;
    };
    if doc.get("problem").is_some() && !same_problem(&doc["problem"], problem) {
        return Resumed::Stale;
    }
    let facts = read_json(&dir.join(JOB_FILE)).unwrap_or(Value::Null);
    // without job.json, the exit code `gaitopt solve` gives for this file
    let exit_code = match facts["exit_code"].as_i64() {
        Some(c) => i32::try_from(c).ok(),
        None if facts.is_object() => None,
        None => Some(if doc["status"]["converged"] == true {
            0
        } else {
            2
        }),
    };
    let init = facts["init"].as_str();
    Resumed::Row(row_from_solution(
        &JobFacts {
            job: &job.name,
            values: &job.values,
            exit_code,
            wall_seconds: facts["process_seconds"].as_f64().unwrap_or(0.0),
            init,
        },
        &doc,
    ))
}

/// Solves `job` into the folder `dir` (its own folder, or one of its certification
/// attempts), warm-started from `init` (the name of the job and the solution file),
/// writing `job.json` there; the row of the result.
pub(crate) fn solve_into(
    sweep: &Sweep,
    program: &Path,
    job: &Job,
    init: Option<(&str, &Path)>,
    sharing: usize,
    dir: &Path,
) -> Row {
    let start = Instant::now();
    let mut facts = JobFacts {
        job: &job.name,
        values: &job.values,
        exit_code: None,
        wall_seconds: 0.0,
        init: init.map(|(name, _)| name),
    };
    let result = launch(sweep, program, job, init.map(|(_, p)| p), sharing, dir);
    facts.wall_seconds = start.elapsed().as_secs_f64();
    match result {
        Err(message) => error_row(&facts, &message),
        Ok(status) => {
            facts.exit_code = status.code();
            let record = json!({
                "exit_code": facts.exit_code,
                "init": facts.init,
                "process_seconds": facts.wall_seconds,
            });
            let _ = std::fs::write(dir.join(JOB_FILE), format!("{record:#}\n"));
            match read_json(&dir.join(SOLUTION_FILE)) {
                Some(doc) => row_from_solution(&facts, &doc),
                None => error_row(
                    &facts,
                    &failure_message(&status, &dir.join(LOG_FILE), SOLUTION_FILE),
                ),
            }
        }
    }
}

/// Fills the job folder from the same job `src` of another sweep: its `solution.json` and
/// `command.txt` (how it was solved), a `solve.log` and a `job.json` naming the origin.
/// A copy that fails becomes the row's status.
pub(crate) fn reuse_job(out: &Path, job: &Job, init: Option<&str>, src: &Path) -> Row {
    let dir = out.join(&job.name);
    let facts = JobFacts {
        job: &job.name,
        values: &job.values,
        exit_code: Some(0),
        wall_seconds: 0.0,
        init,
    };
    let copy = || -> Result<Value, String> {
        let fail = |what: &Path, e: std::io::Error| format!("reusing {}: {e}", what.display());
        std::fs::create_dir_all(&dir).map_err(|e| fail(&dir, e))?;
        let text = std::fs::read_to_string(src.join(SOLUTION_FILE))
            .map_err(|e| fail(&src.join(SOLUTION_FILE), e))?;
        let doc: Value =
            serde_json::from_str(&text).map_err(|e| format!("reusing {}: {e}", src.display()))?;
        let tmp = dir.join(format!("{SOLUTION_FILE}.tmp"));
        std::fs::write(&tmp, &text).map_err(|e| fail(&tmp, e))?;
        std::fs::rename(&tmp, dir.join(SOLUTION_FILE)).map_err(|e| fail(&tmp, e))?;
        let solved_by = std::fs::read_to_string(src.join(COMMAND_FILE)).unwrap_or_default();
        let notes = [
            (
                COMMAND_FILE,
                format!(
                    "# reused from {}; it was solved by:\n{solved_by}",
                    src.display()
                ),
            ),
            (
                LOG_FILE,
                format!(
                    "reused from {}: the same problem, started the same way\n",
                    src.display()
                ),
            ),
            (
                JOB_FILE,
                format!(
                    "{:#}\n",
                    json!({
                        "exit_code": 0,
                        "init": init,
                        "process_seconds": 0.0,
                        "reused_from": src.display().to_string(),
                    })
                ),
            ),
        ];
        for (name, body) in notes {
            std::fs::write(dir.join(name), body).map_err(|e| fail(&dir.join(name), e))?;
        }
        Ok(doc)
    };
    match copy() {
        Ok(doc) => row_from_solution(&facts, &doc),
        Err(message) => error_row(&facts, &message),
    }
}

/// Prepares the job folder and runs the child to its end.
fn launch(
    sweep: &Sweep,
    program: &Path,
    job: &Job,
    init: Option<&Path>,
    sharing: usize,
    dir: &Path,
) -> Result<std::process::ExitStatus, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    // a stale result must not pass for this run's (nor the certification record and
    // attempts of an earlier solution of this folder)
    for stale in [SOLUTION_FILE, JOB_FILE, crate::certify::STATE_FILE] {
        let path = dir.join(stale);
        match std::fs::remove_file(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(e) => return Err(format!("cannot remove {}: {e}", path.display())),
        }
    }
    let attempts = dir.join(crate::certify::ATTEMPTS_DIR);
    if attempts.is_dir() {
        std::fs::remove_dir_all(&attempts)
            .map_err(|e| format!("cannot remove {}: {e}", attempts.display()))?;
    }
    let mut args: Vec<String> = vec![
        "solve".into(),
        sweep.base.display().to_string(),
        "--out".into(),
        dir.display().to_string(),
    ];
    for set in &job.sets {
        args.push("--set".into());
        args.push(set.clone());
    }
    if let Some(file) = init {
        args.push("--init".into());
        args.push(file.display().to_string());
    }
    args.push("-q".into());

    let worker = gaitopt_solve::worker::Worker {
        program: program.to_path_buf(),
        args,
        log: dir.join(LOG_FILE),
        // the solve shares the cores among this many processes (Hessian threads)
        sharing,
    };
    let command_file = dir.join(COMMAND_FILE);
    std::fs::write(&command_file, format!("{}\n", worker.command_line()))
        .map_err(|e| format!("cannot write {}: {e}", command_file.display()))?;
    worker.run().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_program_is_a_row_not_a_crash() {
        let dir = tempfile::tempdir().unwrap();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/sweeps/t.toml");
        let sweep = Sweep::parse(
            "base = \"../paper/amputee.toml\"\n[vary]\nlambda = [0.5]\n",
            &path,
        )
        .unwrap();
        let opts = RunOptions {
            program: dir.path().join("no-such-gaitopt"),
            out: dir.path().join("out"),
            workers: 1,
            shard: None,
            resume: false,
            reuse: Vec::new(),
            certify: true,
        };
        let outcome = run(&sweep, &opts, &mut Silent).unwrap();
        let failed = outcome.summary.failed();
        assert_eq!(failed.len(), 1);
        assert!(failed[0].1.starts_with("error: cannot start"), "{failed:?}");
        assert_eq!(outcome.counts.failed, 1);
        assert!(opts.out.join("summary.csv").exists());
    }
}

#[cfg(test)]
mod resume_tests {
    use super::same_problem;
    use serde_json::{json, Value};

    fn config() -> Value {
        serde_json::to_value(gaitopt_solve::Config::default()).unwrap()
    }

    #[test]
    fn a_setting_added_later_matches_only_at_its_default() {
        let expected = config();
        let mut older = expected.clone();
        older["strategy"]
            .as_object_mut()
            .unwrap()
            .remove("hessian_threads");
        assert!(same_problem(&older, &expected));
        let mut changed = expected.clone();
        changed["strategy"]["hessian_threads"] = json!(3);
        assert!(!same_problem(&older, &changed));
        // a value that differs is stale, and so is a key the expected config lacks
        let mut other = expected.clone();
        other["lambda"] = json!(0.5);
        assert!(!same_problem(&other, &expected));
        let mut extra = expected.clone();
        extra["unknown"] = json!(1);
        assert!(!same_problem(&extra, &expected));
    }
}
