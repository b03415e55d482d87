//! Finished jobs of other sweeps standing in for this sweep's jobs (`gaitopt sweep
//! --reuse DIR`).
//!
//! Several figures share problems: Fig. 4A's mass-1.0 chain, Fig. 4B's 1.3 m/s chain and
//! Fig. S3's Alexander-Minetti chain are all Fig. 3A's asymmetric chain, and the
//! non-amputee of Table S5 is Fig. 3A's. A job is taken from another sweep's folder when
//! it is the same problem (its recorded `problem` equals this job's resolved config, the
//! model compared by file name as `--resume` does) started the same way: both cold, or
//! both warm-started from solutions with the same decision vector. A solve is
//! deterministic for the same build, so the copy is what solving again would give. Only
//! converged jobs are taken. The copy's `job.json` names its origin (`reused_from`).
//! A job whose solution certification replaced, or whose warm start's did
//! ([`crate::certify`]: its folder holds `attempts/original`), is not taken: its start can
//! no longer be told from its folder.

use crate::recorded::{read_job, read_solution, same_problem};
use gaitopt_results::{JOB_FILE, SOLUTION_FILE};
use serde::Deserialize;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A finished, converged job of another sweep.
#[derive(Clone, Debug)]
struct Candidate {
    /// Its job folder.
    dir: PathBuf,
    /// Its resolved config, as its `solution.json` records it.
    problem: Value,
    /// The decision vector of the solution it was warm-started from (`None`: cold).
    start: Option<Vec<f64>>,
}

/// The finished jobs of the folders given with `--reuse`.
#[derive(Clone, Debug, Default)]
pub struct Reuse {
    candidates: Vec<Candidate>,
}

/// The decision vector of the solution file at `path` (`None` without one).
pub(crate) fn decision_vector(path: &Path) -> Option<Vec<f64>> {
    /// A solution file's decision vector, required.
    #[derive(Deserialize)]
    struct Point {
        decision_vector: Vec<f64>,
    }
    gaitopt_results::read::<Point>(path)
        .ok()
        .map(|p| p.decision_vector)
}

impl Reuse {
    /// Collects the converged jobs of every sweep folder in `dirs` (a folder that is not
    /// there, or a job folder without a readable result, gives nothing).
    pub fn load(dirs: &[PathBuf]) -> Self {
        let mut candidates = Vec::new();
        for sweep_dir in dirs {
            let Ok(entries) = std::fs::read_dir(sweep_dir) else {
                continue;
            };
            let mut job_dirs: Vec<PathBuf> = entries
                .filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.is_dir())
                .collect();
            job_dirs.sort();
            for dir in job_dirs {
                if let Some(c) = candidate(sweep_dir, &dir) {
                    candidates.push(c);
                }
            }
        }
        Self { candidates }
    }

    /// Number of jobs that may be reused.
    pub fn len(&self) -> usize {
        self.candidates.len()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.candidates.is_empty()
    }

    /// The job folder holding the solution of `problem` started from `start` (the
    /// decision vector of the warm start, `None` for a cold job).
    pub fn find(&self, problem: &Value, start: Option<&[f64]>) -> Option<&Path> {
        self.candidates
            .iter()
            .find(|c| c.start.as_deref() == start && same_problem(&c.problem, problem))
            .map(|c| c.dir.as_path())
    }
}

/// Whether job folder `dir` is a candidate of sweep folder `sweep_dir` (see
/// [`Reuse::load`]): `Some(start)`, the decision vector of its warm start (`None`: cold).
pub(crate) fn start_of_candidate(sweep_dir: &Path, dir: &Path) -> Option<Option<Vec<f64>>> {
    candidate(sweep_dir, dir).map(|c| c.start)
}

/// The job folder a copy of job folder `dir` is taken from: the chain's own solution,
/// `dir/attempts/original`, when a certification re-solve has replaced it (a job of
/// another sweep of the same queue is copied as its chain solved it), else `dir`.
pub(crate) fn chain_solution_dir(dir: &Path) -> PathBuf {
    let original = dir
        .join(crate::certify::ATTEMPTS_DIR)
        .join(crate::certify::ORIGINAL_DIR);
    if original.join(SOLUTION_FILE).exists() {
        original
    } else {
        dir.to_path_buf()
    }
}

/// The candidate in job folder `dir` of sweep folder `sweep_dir`: converged (exit code 0
/// and `converged` in its solution), with its warm start still readable.
fn candidate(sweep_dir: &Path, dir: &Path) -> Option<Candidate> {
    let replaced = |d: &Path| {
        d.join(crate::certify::ATTEMPTS_DIR)
            .join(crate::certify::ORIGINAL_DIR)
            .exists()
    };
    if replaced(dir) {
        return None;
    }
    let facts = read_job(&dir.join(JOB_FILE))?;
    if facts.exit_code != Some(0) {
        return None;
    }
    let doc = read_solution(&dir.join(SOLUTION_FILE))?;
    if !doc.status.converged || doc.problem.is_null() {
        return None;
    }
    let start = match facts.init.as_deref() {
        None => None,
        Some(init) if replaced(&sweep_dir.join(init)) => return None,
        Some(init) => Some(decision_vector(&sweep_dir.join(init).join(SOLUTION_FILE))?),
    };
    Some(Candidate {
        dir: dir.to_path_buf(),
        problem: doc.problem,
        start,
    })
}
