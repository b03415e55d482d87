//! Joining the summaries of sweep shards (or of any runs of one sweep) into one table.
//!
//! The merged rows are the union of the inputs' rows, in the sweep's grid order when the
//! inputs' `summary.json` carry it (rows of unknown jobs last). A job in several inputs
//! must have equal rows; different ones are an error naming the job and the column. The
//! solutions stay where they are: `dirs` of the merged `summary.json` points at them.

use crate::summary::{Summary, SummaryError};
use serde_json::Value;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors merging summaries.
#[derive(Debug, Error)]
pub enum MergeError {
    /// An input could not be read.
    #[error(transparent)]
    Summary(#[from] SummaryError),
    /// Nothing to merge.
    #[error("no input folders given")]
    NoInputs,
    /// Inputs of different sweeps.
    #[error("{first} and {second} are not parts of one sweep: {what} differ")]
    Mismatch {
        /// An input folder.
        first: String,
        /// Another input folder.
        second: String,
        /// What differs.
        what: String,
    },
    /// One job with two different rows.
    #[error("job {job} has different rows: {detail} (keep one of them or rerun it once)")]
    Conflict {
        /// Job name.
        job: String,
        /// The first differing column, its values and the folders.
        detail: String,
    },
}

/// Merges the summaries of the folders `inputs`; `out` is where the result will be
/// written (the solution folders are recorded relative to it when inside it).
pub fn merge(inputs: &[PathBuf], out: &Path) -> Result<Summary, MergeError> {
    if inputs.is_empty() {
        return Err(MergeError::NoInputs);
    }
    let parts = inputs
        .iter()
        .map(|dir| Summary::read(dir).map(|s| (dir, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let show = |p: &Path| p.display().to_string();

    let mut merged = Summary::default();
    // from which input each row came
    let mut origin: Vec<(String, &PathBuf)> = Vec::new();
    let mut first_with_grid: Option<&PathBuf> = None;
    for (dir, part) in &parts {
        // the certification settings of the first certified input (its margin)
        if merged.certify.is_none() {
            merged.certify = part.certify.clone();
        }
        if !part.jobs.is_empty() {
            match first_with_grid {
                None => {
                    first_with_grid = Some(dir);
                    merged.jobs = part.jobs.clone();
                    merged.varied = part.varied.clone();
                    merged.sweep = part.sweep.clone();
                }
                Some(first) => {
                    for (what, same) in [
                        ("the varied keys", part.varied == merged.varied),
                        ("the job lists", part.jobs == merged.jobs),
                    ] {
                        if !same {
                            return Err(MergeError::Mismatch {
                                first: show(first),
                                second: show(dir),
                                what: what.into(),
                            });
                        }
                    }
                }
            }
        }
    }
    for (dir, part) in &parts {
        for row in &part.rows {
            if let Some(old) = merged.rows.iter().find(|r| r.job == row.job) {
                let (a, b) = (old.as_map(), row.as_map());
                if a != b {
                    let column = a
                        .keys()
                        .chain(b.keys())
                        .find(|c| a.get(*c) != b.get(*c))
                        .map(|c| c.to_string())
                        .unwrap_or_default();
                    let cell = |m: &std::collections::BTreeMap<&str, &Value>| {
                        m.get(column.as_str())
                            .map(|v| v.to_string())
                            .unwrap_or_else(|| "absent".into())
                    };
                    let first = origin
                        .iter()
                        .find(|(j, _)| *j == row.job)
                        .map(|(_, d)| show(d))
                        .unwrap_or_default();
                    return Err(MergeError::Conflict {
                        job: row.job.clone(),
                        detail: format!(
                            "{column} is {} in {first} and {} in {}",
                            cell(&a),
                            cell(&b),
                            show(dir)
                        ),
                    });
                }
                continue;
            }
            let job_dir = dir.join(part.dirs.get(&row.job).unwrap_or(&row.job));
            merged
                .dirs
                .insert(row.job.clone(), relative_to(&job_dir, out));
            origin.push((row.job.clone(), dir));
            merged.insert(row.clone());
        }
    }
    Ok(merged)
}

/// `path` relative to `base` when inside it, else absolute (as given if it does not
/// exist).
fn relative_to(path: &Path, base: &Path) -> String {
    let Ok(path) = path.canonicalize() else {
        return path.display().to_string();
    };
    match base.canonicalize() {
        Ok(base) => match path.strip_prefix(&base) {
            Ok(rel) => rel.display().to_string(),
            Err(_) => path.display().to_string(),
        },
        Err(_) => path.display().to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::summary::Row;
    use serde_json::json;

    fn row(job: &str, x: f64) -> Row {
        Row {
            job: job.into(),
            cells: vec![
                ("status".into(), json!("Solve_Succeeded")),
                ("converged".into(), json!(true)),
                ("lambda".into(), json!(x)),
            ],
        }
    }

    fn shard(dir: &Path, rows: Vec<Row>) {
        let s = Summary {
            varied: vec!["lambda".into()],
            jobs: vec!["a".into(), "b".into(), "c".into()],
            rows,
            ..Summary::default()
        };
        s.write(dir).unwrap();
    }

    #[test]
    fn union_in_grid_order_with_identical_duplicates() {
        let t = tempfile::tempdir().unwrap();
        let (one, two, out) = (t.path().join("1"), t.path().join("2"), t.path().join("m"));
        shard(&one, vec![row("c", 0.3), row("a", 0.1)]);
        shard(&two, vec![row("b", 0.2), row("a", 0.1)]);
        let m = merge(&[one, two], &out).unwrap();
        let jobs: Vec<&str> = m.rows.iter().map(|r| r.job.as_str()).collect();
        assert_eq!(jobs, ["a", "b", "c"]);
        assert_eq!(m.varied, ["lambda"]);
        assert!(m.dirs["b"].ends_with("2/b"), "{:?}", m.dirs);
    }

    #[test]
    fn conflicting_duplicate_is_an_error_naming_job_and_column() {
        let t = tempfile::tempdir().unwrap();
        let (one, two) = (t.path().join("1"), t.path().join("2"));
        shard(&one, vec![row("a", 0.1)]);
        shard(&two, vec![row("a", 0.5)]);
        let err = merge(&[one, two], t.path()).unwrap_err().to_string();
        assert!(
            err.contains("job a") && err.contains("lambda is 0.1 in") && err.contains("and 0.5 in"),
            "{err}"
        );
    }

    #[test]
    fn different_sweeps_are_refused() {
        let t = tempfile::tempdir().unwrap();
        let (one, two) = (t.path().join("1"), t.path().join("2"));
        shard(&one, vec![row("a", 0.1)]);
        Summary {
            varied: vec!["speed".into()],
            jobs: vec!["a".into()],
            ..Summary::default()
        }
        .write(&two)
        .unwrap();
        let err = merge(&[one, two], t.path()).unwrap_err().to_string();
        assert!(err.contains("varied keys"), "{err}");
        assert!(matches!(merge(&[], t.path()), Err(MergeError::NoInputs)));
    }
}
