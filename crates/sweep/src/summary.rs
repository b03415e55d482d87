//! The sweep's table of results: one row per finished job, written as `summary.csv` and
//! `summary.json` (atomically: a temporary file renamed over the old one).
//!
//! Columns, in order: `job`, the job columns ([`JOB_COLUMNS`]), one column per varied key
//! named exactly as the key, then every scalar of the solution's `summary` flattened with
//! `_` (`duty_factor_bio`, `prosthesis_peak_torque`; `ankle_muscle_cost_share` becomes
//! `ankle_share_*` and `muscle_cost_share` becomes `muscle_share_*`). A summary column
//! whose name is also a varied key (`speed`: the non-dimensional speed of the solution,
//! when the sweep varies the `speed` key in m/s) gets the prefix `summary_`. A cell a row
//! does not have is empty in the CSV and absent in the JSON. After a certification the
//! last columns are `certified`, `repairs`, `attempts` and `repaired_from`
//! ([`crate::certify`]); a summary without them was not certified (unknown).
//!
//! `summary.json` holds `format`, `sweep` (the sweep file), `shard`, `varied`, `jobs`
//! (every job name of the sweep in grid order, also those of other shards), `columns`,
//! `rows` (objects keyed by column), `dirs` (job name to the folder holding its
//! `solution.json`, relative to the summary's folder when inside it) and `certify` (the
//! margin, rounds cap, rounds run, whether the cap stopped it and the scope: `sweep`,
//! `shard K/N` or `merge`; `null` without certification).

use gaitopt_results::{ResultsError, SolutionFile, SummaryFile};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::Path;
use thiserror::Error;

pub use gaitopt_results::summary::{Row, FORMAT};
pub use gaitopt_results::write_atomic;

/// File names inside a sweep's output folder.
pub const CSV_FILE: &str = gaitopt_results::SUMMARY_CSV_FILE;
/// See [`CSV_FILE`].
pub const JSON_FILE: &str = gaitopt_results::SUMMARY_JSON_FILE;

/// The columns every row has after `job`, in order. `status` is the solver's status word
/// or `error: ...`; `exit_code` is that of `gaitopt solve` (0 converged, 4 not converged, 3 invalid input,
/// 1 error; empty when killed by a signal); `init` names the job whose solution
/// warm-started this one (empty for a cold start).
pub const JOB_COLUMNS: [&str; 9] = [
    "status",
    "converged",
    "exit_code",
    "wall_seconds",
    "seeds_tried",
    "seeds_reaching_best",
    "iterations",
    "constraint_violation",
    "init",
];

/// Top-level summary keys in the order their columns appear; others follow sorted.
const SUMMARY_ORDER: [&str; 11] = [
    "stride_time",
    "stride_length",
    "speed",
    "human_cost_rate",
    "prosthesis_cost_rate",
    "total_cost_rate",
    "duty_factor",
    "ankle_muscle_cost_share",
    "prosthesis",
    "objective_weights",
    "muscle_cost_share",
];

/// Errors reading or writing summaries.
#[derive(Debug, Error)]
pub enum SummaryError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// A file that is not a sweep summary, or a result file that cannot be written.
    #[error(transparent)]
    Results(#[from] ResultsError),
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> SummaryError + '_ {
    move |source| SummaryError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// A TOML scalar as JSON.
pub fn json_of_toml(v: &toml::Value) -> Value {
    match v {
        toml::Value::String(s) => Value::String(s.clone()),
        toml::Value::Integer(i) => json!(i),
        toml::Value::Float(f) => serde_json::Number::from_f64(*f)
            .map(Value::Number)
            .unwrap_or_else(|| Value::String(f.to_string())),
        toml::Value::Boolean(b) => Value::Bool(*b),
        other => Value::String(other.to_string()),
    }
}

/// What the sweep knows about a job apart from its solution file.
#[derive(Clone, Debug, Default)]
pub struct JobFacts<'a> {
    /// Job name.
    pub job: &'a str,
    /// Varied keys and values.
    pub values: &'a [(String, toml::Value)],
    /// Exit code of the child (`None`: killed by a signal).
    pub exit_code: Option<i32>,
    /// Wall time of the child process, used when the solution has none.
    pub wall_seconds: f64,
    /// The job that warm-started this one.
    pub init: Option<&'a str>,
}

fn varied_cells(facts: &JobFacts) -> Vec<(String, Value)> {
    facts
        .values
        .iter()
        .map(|(k, v)| (k.clone(), json_of_toml(v)))
        .collect()
}

fn init_cell(facts: &JobFacts) -> Value {
    facts
        .init
        .map(|j| Value::String(j.to_string()))
        .unwrap_or(Value::Null)
}

fn exit_cell(facts: &JobFacts) -> Value {
    facts.exit_code.map(|c| json!(c)).unwrap_or(Value::Null)
}

/// The row of a job that wrote `doc` (its `solution.json`). It counts as converged when
/// the file says so and `gaitopt solve` exited 0.
pub fn row_of_solution(facts: &JobFacts, doc: &SolutionFile) -> Row {
    let st = &doc.status;
    let status = match st.solver_status.as_str() {
        "" => "unknown".to_string(),
        s => s.to_string(),
    };
    let converged = st.converged && facts.exit_code == Some(0);
    let wall = json!(st.wall_seconds.unwrap_or(facts.wall_seconds));
    let mut cells = vec![
        ("status".to_string(), Value::String(status)),
        ("converged".to_string(), Value::Bool(converged)),
        ("exit_code".to_string(), exit_cell(facts)),
        ("wall_seconds".to_string(), wall),
        ("seeds_tried".to_string(), json!(st.seeds_tried)),
        (
            "seeds_reaching_best".to_string(),
            json!(st.seeds_reaching_best),
        ),
        ("iterations".to_string(), json!(st.iterations)),
        (
            "constraint_violation".to_string(),
            json!(st.constraint_violation),
        ),
        ("init".to_string(), init_cell(facts)),
        // the sub-steps of a refined solution (its own refinement, or a refined start's
        // that it took at once); none: the problem's own
        (
            "refined_substeps".to_string(),
            json!(doc.refined_substeps()),
        ),
    ];
    cells.extend(varied_cells(facts));
    let varied: Vec<&str> = facts.values.iter().map(|(k, _)| k.as_str()).collect();
    let summary = serde_json::to_value(&doc.summary).unwrap_or(Value::Null);
    cells.extend(flatten_summary(&summary, &varied));
    cells.retain(|(_, v)| !v.is_null());
    Row {
        job: facts.job.to_string(),
        cells,
    }
}

/// The row of a job that left no solution: `status` is `error: {message}`.
pub fn error_row(facts: &JobFacts, message: &str) -> Row {
    let mut cells = vec![
        (
            "status".to_string(),
            Value::String(format!("error: {message}")),
        ),
        ("converged".to_string(), Value::Bool(false)),
        ("exit_code".to_string(), exit_cell(facts)),
        ("wall_seconds".to_string(), json!(facts.wall_seconds)),
        ("init".to_string(), init_cell(facts)),
    ];
    cells.extend(varied_cells(facts));
    cells.retain(|(_, v)| !v.is_null());
    Row {
        job: facts.job.to_string(),
        cells,
    }
}

/// Every scalar of a solution's `summary`, flattened with `_` (see the module doc).
pub fn flatten_summary(summary: &Value, varied: &[&str]) -> Vec<(String, Value)> {
    let Some(map) = summary.as_object() else {
        return Vec::new();
    };
    let mut keys: Vec<&String> = map.keys().collect();
    keys.sort_by_key(|k| {
        (
            SUMMARY_ORDER
                .iter()
                .position(|o| o == k)
                .unwrap_or(SUMMARY_ORDER.len()),
            k.as_str(),
        )
    });
    let mut out = Vec::new();
    for k in keys {
        let prefix = match k.as_str() {
            "ankle_muscle_cost_share" => "ankle_share",
            "muscle_cost_share" => "muscle_share",
            other => other,
        };
        flatten_into(prefix, &map[k], &mut out);
    }
    for (name, _) in &mut out {
        if varied.contains(&name.as_str())
            || name == "job"
            || JOB_COLUMNS.contains(&name.as_str())
            || crate::certify::CERTIFY_COLUMNS.contains(&name.as_str())
        {
            *name = format!("summary_{name}");
        }
    }
    out
}

fn flatten_into(name: &str, v: &Value, out: &mut Vec<(String, Value)>) {
    match v {
        Value::Object(m) => {
            for (k, inner) in m {
                flatten_into(&format!("{name}_{k}"), inner, out);
            }
        }
        Value::Number(_) | Value::Bool(_) | Value::String(_) => {
            out.push((name.to_string(), v.clone()))
        }
        Value::Null | Value::Array(_) => {}
    }
}

/// The table of a sweep or of a merge of shards.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// The sweep file.
    pub sweep: Option<String>,
    /// The shard (`K/N`) this table comes from; `None` for a whole sweep or a merge.
    pub shard: Option<String>,
    /// The varied keys, in `[vary]` order.
    pub varied: Vec<String>,
    /// Every job name of the sweep in grid order (empty when unknown).
    pub jobs: Vec<String>,
    /// Rows in grid order.
    pub rows: Vec<Row>,
    /// Job name to the folder of its `solution.json`.
    pub dirs: BTreeMap<String, String>,
    /// How the rows were certified (`margin`, `max_rounds`, `rounds`, `capped`, `scope`;
    /// [`crate::certify`]); `None` when they were not.
    pub certify: Option<Value>,
}

impl Summary {
    /// The columns in order: `job`, the job columns, the varied keys, the summary
    /// columns in order of first appearance, then the certification columns
    /// ([`crate::certify::CERTIFY_COLUMNS`]) that any row has.
    pub fn columns(&self) -> Vec<String> {
        let certify = crate::certify::CERTIFY_COLUMNS;
        let mut cols: Vec<String> = std::iter::once("job")
            .chain(JOB_COLUMNS)
            .map(str::to_string)
            .chain(self.varied.iter().cloned())
            .collect();
        for row in &self.rows {
            for (c, _) in &row.cells {
                if !cols.contains(c) && !certify.contains(&c.as_str()) {
                    cols.push(c.clone());
                }
            }
        }
        for c in certify {
            if self.rows.iter().any(|r| r.get(c).is_some()) {
                cols.push(c.to_string());
            }
        }
        cols
    }

    /// Adds or replaces the row of `row.job`, keeping grid order (jobs unknown to
    /// [`Summary::jobs`] go last, in order of arrival).
    pub fn insert(&mut self, row: Row) {
        if let Some(old) = self.rows.iter_mut().find(|r| r.job == row.job) {
            *old = row;
            return;
        }
        let rank = |job: &str| {
            self.jobs
                .iter()
                .position(|j| j == job)
                .unwrap_or(usize::MAX)
        };
        let r = rank(&row.job);
        let at = self
            .rows
            .iter()
            .position(|other| rank(&other.job) > r)
            .unwrap_or(self.rows.len());
        self.rows.insert(at, row);
    }

    /// The rows that did not converge: job and status.
    pub fn failed(&self) -> Vec<(&str, &str)> {
        self.rows
            .iter()
            .filter(|r| !r.converged())
            .map(|r| (r.job.as_str(), r.status()))
            .collect()
    }

    /// Writes `summary.csv` and `summary.json` into `dir`, each atomically.
    pub fn write(&self, dir: &Path) -> Result<(), SummaryError> {
        std::fs::create_dir_all(dir).map_err(io_error(dir))?;
        write_atomic(&dir.join(CSV_FILE), &self.to_csv())?;
        self.to_file().write(&dir.join(JSON_FILE))?;
        Ok(())
    }

    /// The CSV text.
    pub fn to_csv(&self) -> Vec<u8> {
        gaitopt_results::summary::to_csv(&self.columns(), &self.rows)
    }

    /// The `summary.json` document.
    pub fn to_file(&self) -> SummaryFile {
        SummaryFile {
            format: Some(FORMAT.to_string()),
            sweep: self.sweep.clone(),
            shard: self.shard.clone(),
            varied: self.varied.clone(),
            jobs: self.jobs.clone(),
            columns: self.columns(),
            rows: self.rows.iter().map(Row::to_object).collect(),
            dirs: self.dirs.clone(),
            certify: self.certify.clone(),
        }
    }

    /// The JSON document.
    pub fn to_json(&self) -> Value {
        serde_json::to_value(self.to_file()).expect("a summary serialises")
    }

    /// Reads the summary of an output folder: `summary.json`, or `summary.csv` when
    /// there is no JSON.
    pub fn read(dir: &Path) -> Result<Summary, SummaryError> {
        let json = dir.join(JSON_FILE);
        if json.exists() {
            let text = std::fs::read_to_string(&json).map_err(io_error(&json))?;
            return Summary::from_json(&text, &json);
        }
        let csv = dir.join(CSV_FILE);
        let text = std::fs::read(&csv).map_err(io_error(&csv))?;
        Summary::from_csv(&text, &csv)
    }

    /// Parses `summary.json` text (`path` for messages).
    pub fn from_json(text: &str, path: &Path) -> Result<Summary, SummaryError> {
        let file = SummaryFile::parse(text, path)?;
        Ok(Summary {
            rows: file.table_rows(path)?,
            sweep: file.sweep,
            shard: file.shard,
            varied: file.varied,
            jobs: file.jobs,
            dirs: file.dirs,
            certify: file.certify.filter(|v| !v.is_null()),
        })
    }

    /// Parses `summary.csv` text (`path` for messages). Cells read back as booleans,
    /// numbers or strings; the varied keys are the columns between the job columns and
    /// the first summary column, which a CSV cannot tell apart: they are left empty.
    pub fn from_csv(text: &[u8], path: &Path) -> Result<Summary, SummaryError> {
        let (_, rows) = gaitopt_results::summary::from_csv(text, path)?;
        Ok(Summary {
            rows,
            ..Summary::default()
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solution(converged: bool) -> SolutionFile {
        serde_json::from_value(json!({
            "status": {
                "solver_status": if converged { "Solve_Succeeded" } else { "Maximum_Iterations_Exceeded" },
                "converged": converged, "iterations": 12, "constraint_violation": 1e-9,
                "seeds_tried": 2, "seeds_reaching_best": 1, "wall_seconds": 1.5
            },
            "summary": {
                "stride_time": 2.9, "speed": 0.42, "total_cost_rate": 0.03,
                "duty_factor": { "bio": 0.6, "pros": 0.58 },
                "ankle_muscle_cost_share": { "bio": 0.4, "pros": 0.0 },
                "prosthesis": { "peak_torque": 0.1, "net_work": 0.01 },
                "muscle_cost_share": { "soleus_bio": 0.3 }
            }
        }))
        .unwrap()
    }

    fn values() -> Vec<(String, toml::Value)> {
        vec![
            ("speed".to_string(), toml::Value::Float(1.1)),
            ("symmetry".to_string(), toml::Value::Boolean(true)),
        ]
    }

    #[test]
    fn summary_scalars_flatten_with_renames_and_collisions() {
        let v = values();
        let facts = JobFacts {
            job: "a",
            values: &v,
            exit_code: Some(0),
            ..JobFacts::default()
        };
        let row = row_of_solution(&facts, &solution(true));
        let cols: Vec<&str> = row.cells.iter().map(|(c, _)| c.as_str()).collect();
        assert_eq!(
            cols,
            [
                "status",
                "converged",
                "exit_code",
                "wall_seconds",
                "seeds_tried",
                "seeds_reaching_best",
                "iterations",
                "constraint_violation",
                "speed",
                "symmetry",
                "stride_time",
                "summary_speed",
                "total_cost_rate",
                "duty_factor_bio",
                "duty_factor_pros",
                "ankle_share_bio",
                "ankle_share_pros",
                "prosthesis_net_work",
                "prosthesis_peak_torque",
                "muscle_share_soleus_bio",
            ]
        );
        assert!(row.converged());
        assert_eq!(row.get("speed"), Some(&json!(1.1)));
        assert_eq!(row.get("summary_speed"), Some(&json!(0.42)));
    }

    #[test]
    fn converged_needs_exit_code_zero() {
        let v = values();
        let facts = JobFacts {
            job: "a",
            values: &v,
            exit_code: Some(1),
            ..JobFacts::default()
        };
        assert!(!row_of_solution(&facts, &solution(true)).converged());
    }

    #[test]
    fn csv_and_json_round_trip() {
        let v = values();
        let dir = tempfile::tempdir().unwrap();
        let mut s = Summary {
            sweep: Some("s.toml".into()),
            varied: vec!["speed".into(), "symmetry".into()],
            jobs: vec!["a".into(), "b, \"quoted\"".into(), "c".into()],
            ..Summary::default()
        };
        let ok = JobFacts {
            job: "c",
            values: &v,
            exit_code: Some(0),
            init: Some("a"),
            ..JobFacts::default()
        };
        s.insert(row_of_solution(&ok, &solution(true)));
        let err = JobFacts {
            job: "b, \"quoted\"",
            values: &v,
            exit_code: None,
            wall_seconds: 0.25,
            ..JobFacts::default()
        };
        s.insert(error_row(&err, "killed by signal 9, \"x\""));
        assert_eq!(
            s.rows[0].job, "b, \"quoted\"",
            "grid order, not arrival order"
        );
        s.write(dir.path()).unwrap();

        let back = Summary::read(dir.path()).unwrap();
        assert_eq!(back, s);
        assert_eq!(
            back.failed(),
            [("b, \"quoted\"", "error: killed by signal 9, \"x\"")]
        );

        let csv = std::fs::read(dir.path().join(CSV_FILE)).unwrap();
        let from_csv = Summary::from_csv(&csv, Path::new(CSV_FILE)).unwrap();
        for (a, b) in from_csv.rows.iter().zip(&s.rows) {
            assert_eq!(a.job, b.job);
            assert_eq!(a.as_map(), b.as_map());
        }
        let header = String::from_utf8(csv).unwrap();
        assert!(header.starts_with("job,status,converged,exit_code,wall_seconds,seeds_tried,"));
    }
}
