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

use serde_json::{json, Map, Value};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The `format` word of `summary.json`.
pub const FORMAT: &str = "gaitopt-sweep-summary/1";

/// File names inside a sweep's output folder.
pub const CSV_FILE: &str = "summary.csv";
/// See [`CSV_FILE`].
pub const JSON_FILE: &str = "summary.json";

/// The columns every row has after `job`, in order. `status` is the solver's status word
/// or `error: ...`; `exit_code` is that of `gaitopt solve` (0 converged, 2 not converged,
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
    /// A file that is not a sweep summary.
    #[error("{path}: {message}")]
    Format {
        /// Path.
        path: String,
        /// What is wrong.
        message: String,
    },
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> SummaryError + '_ {
    move |source| SummaryError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// One job's results.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Job name.
    pub job: String,
    /// Every other column this row has, in column order.
    pub cells: Vec<(String, Value)>,
}

impl Row {
    /// The cell of `column`, if the row has it.
    pub fn get(&self, column: &str) -> Option<&Value> {
        self.cells.iter().find(|(c, _)| c == column).map(|(_, v)| v)
    }

    /// Whether the job converged.
    pub fn converged(&self) -> bool {
        self.get("converged") == Some(&Value::Bool(true))
    }

    /// The status word (`error: ...` for a job without a solution).
    pub fn status(&self) -> &str {
        self.get("status").and_then(Value::as_str).unwrap_or("?")
    }

    /// The cells as a map, for comparisons that ignore column order.
    pub fn as_map(&self) -> BTreeMap<&str, &Value> {
        self.cells.iter().map(|(c, v)| (c.as_str(), v)).collect()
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
pub fn row_from_solution(facts: &JobFacts, doc: &Value) -> Row {
    let st = &doc["status"];
    let status = st["solver_status"]
        .as_str()
        .unwrap_or("unknown")
        .to_string();
    let converged = st["converged"].as_bool() == Some(true) && facts.exit_code == Some(0);
    let number = |key: &str| st[key].clone();
    let wall = if st["wall_seconds"].is_number() {
        st["wall_seconds"].clone()
    } else {
        json!(facts.wall_seconds)
    };
    let mut cells = vec![
        ("status".to_string(), Value::String(status)),
        ("converged".to_string(), Value::Bool(converged)),
        ("exit_code".to_string(), exit_cell(facts)),
        ("wall_seconds".to_string(), wall),
        ("seeds_tried".to_string(), number("seeds_tried")),
        (
            "seeds_reaching_best".to_string(),
            number("seeds_reaching_best"),
        ),
        ("iterations".to_string(), number("iterations")),
        (
            "constraint_violation".to_string(),
            number("constraint_violation"),
        ),
        ("init".to_string(), init_cell(facts)),
    ];
    cells.extend(varied_cells(facts));
    let varied: Vec<&str> = facts.values.iter().map(|(k, _)| k.as_str()).collect();
    cells.extend(flatten_summary(&doc["summary"], &varied));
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
        let mut json =
            serde_json::to_string_pretty(&self.to_json()).expect("a JSON value always serialises");
        json.push('\n');
        write_atomic(&dir.join(JSON_FILE), json.as_bytes())
    }

    /// The CSV text.
    pub fn to_csv(&self) -> Vec<u8> {
        let cols = self.columns();
        let mut w = csv::Writer::from_writer(Vec::new());
        let record = |row: &Row| -> Vec<String> {
            cols.iter()
                .map(|c| {
                    if c == "job" {
                        row.job.clone()
                    } else {
                        row.get(c).map(csv_cell).unwrap_or_default()
                    }
                })
                .collect()
        };
        // writing to a Vec cannot fail
        w.write_record(&cols).expect("in-memory CSV");
        for row in &self.rows {
            w.write_record(record(row)).expect("in-memory CSV");
        }
        w.into_inner().expect("in-memory CSV")
    }

    /// The JSON document.
    pub fn to_json(&self) -> Value {
        let rows: Vec<Value> = self
            .rows
            .iter()
            .map(|r| {
                let mut m = Map::new();
                m.insert("job".into(), Value::String(r.job.clone()));
                for (c, v) in &r.cells {
                    m.insert(c.clone(), v.clone());
                }
                Value::Object(m)
            })
            .collect();
        json!({
            "format": FORMAT,
            "sweep": self.sweep,
            "shard": self.shard,
            "varied": self.varied,
            "jobs": self.jobs,
            "columns": self.columns(),
            "rows": rows,
            "dirs": self.dirs,
            "certify": self.certify,
        })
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
        let bad = |message: String| SummaryError::Format {
            path: path.display().to_string(),
            message,
        };
        let doc: Value = serde_json::from_str(text).map_err(|e| bad(format!("not JSON: {e}")))?;
        if doc["format"] != FORMAT {
            return Err(bad(format!(
                "format is {}, expected \"{FORMAT}\"",
                doc["format"]
            )));
        }
        let strings = |v: &Value| -> Vec<String> {
            v.as_array()
                .map(|a| {
                    a.iter()
                        .filter_map(|s| s.as_str().map(str::to_string))
                        .collect()
                })
                .unwrap_or_default()
        };
        let columns = strings(&doc["columns"]);
        let mut rows = Vec::new();
        for (i, r) in doc["rows"].as_array().into_iter().flatten().enumerate() {
            let obj = r
                .as_object()
                .ok_or_else(|| bad(format!("row {i} is not an object")))?;
            let job = obj
                .get("job")
                .and_then(Value::as_str)
                .ok_or_else(|| bad(format!("row {i} has no job name")))?
                .to_string();
            let mut cells: Vec<(String, Value)> = columns
                .iter()
                .filter(|c| *c != "job")
                .filter_map(|c| {
                    obj.get(c)
                        .filter(|v| !v.is_null())
                        .map(|v| (c.clone(), v.clone()))
                })
                .collect();
            for (c, v) in obj {
                if c != "job" && !v.is_null() && !columns.contains(c) {
                    cells.push((c.clone(), v.clone()));
                }
            }
            rows.push(Row { job, cells });
        }
        let dirs = doc["dirs"]
            .as_object()
            .map(|m| {
                m.iter()
                    .filter_map(|(k, v)| v.as_str().map(|s| (k.clone(), s.to_string())))
                    .collect()
            })
            .unwrap_or_default();
        Ok(Summary {
            sweep: doc["sweep"].as_str().map(str::to_string),
            shard: doc["shard"].as_str().map(str::to_string),
            varied: strings(&doc["varied"]),
            jobs: strings(&doc["jobs"]),
            rows,
            dirs,
            certify: doc.get("certify").filter(|v| !v.is_null()).cloned(),
        })
    }

    /// Parses `summary.csv` text (`path` for messages). Cells read back as booleans,
    /// numbers or strings; the varied keys are the columns between the job columns and
    /// the first summary column, which a CSV cannot tell apart: they are left empty.
    pub fn from_csv(text: &[u8], path: &Path) -> Result<Summary, SummaryError> {
        let bad = |message: String| SummaryError::Format {
            path: path.display().to_string(),
            message,
        };
        let mut r = csv::Reader::from_reader(text);
        let header: Vec<String> = r
            .headers()
            .map_err(|e| bad(e.to_string()))?
            .iter()
            .map(str::to_string)
            .collect();
        let job_col = header
            .iter()
            .position(|c| c == "job")
            .ok_or_else(|| bad("no `job` column".into()))?;
        let mut rows = Vec::new();
        for rec in r.records() {
            let rec = rec.map_err(|e| bad(e.to_string()))?;
            let job = rec.get(job_col).unwrap_or("").to_string();
            let cells = header
                .iter()
                .zip(rec.iter())
                .enumerate()
                .filter(|(i, (_, cell))| *i != job_col && !cell.is_empty())
                .map(|(_, (c, cell))| (c.clone(), parse_cell(cell)))
                .collect();
            rows.push(Row { job, cells });
        }
        Ok(Summary {
            rows,
            ..Summary::default()
        })
    }
}

fn csv_cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn parse_cell(s: &str) -> Value {
    match s {
        "true" => return Value::Bool(true),
        "false" => return Value::Bool(false),
        _ => {}
    }
    if let Ok(i) = s.parse::<i64>() {
        return json!(i);
    }
    if let Some(n) = s.parse::<f64>().ok().and_then(serde_json::Number::from_f64) {
        return Value::Number(n);
    }
    Value::String(s.to_string())
}

/// Writes `bytes` to a temporary file beside `path` and renames it over `path`, so that
/// a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), SummaryError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let mut f = std::fs::File::create(&tmp).map_err(io_error(&tmp))?;
    f.write_all(bytes).map_err(io_error(&tmp))?;
    f.sync_all().map_err(io_error(&tmp))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io_error(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solution(converged: bool) -> Value {
        json!({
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
        })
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
        let row = row_from_solution(&facts, &solution(true));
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
        assert!(!row_from_solution(&facts, &solution(true)).converged());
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
        s.insert(row_from_solution(&ok, &solution(true)));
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

    #[test]
    fn atomic_write_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }
}
