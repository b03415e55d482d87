//! A sweep's table of results: `summary.json` (format `gaitopt-sweep-summary/1`) and
//! `summary.csv`, one row per finished job.
//!
//! `summary.json` holds `format`, `sweep` (the sweep file), `shard`, `varied`, `jobs`
//! (every job name of the sweep in grid order), `columns`, `rows` (objects keyed by
//! column, with `job`), `dirs` (job name to the folder of its `solution.json`) and
//! `certify` (`null` without certification). `summary.csv` has the same columns as a
//! header; a cell a row does not have is empty in the CSV and absent in the JSON. Which
//! columns there are is the sweep's business (`gaitopt-sweep`'s `summary` module).

use crate::io::{check_format, to_json_file_text, write_atomic};
use crate::ResultsError;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};
use std::collections::BTreeMap;
use std::path::Path;

/// The `format` word of `summary.json`.
pub const FORMAT: &str = "gaitopt-sweep-summary/1";

/// One job's results.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Job name.
    pub job: String,
    /// Every other column this row has, in column order (no `null` cells).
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

    /// The row as a `summary.json` row object (with `job`).
    pub fn to_object(&self) -> Map<String, Value> {
        let mut m = Map::new();
        m.insert("job".into(), Value::String(self.job.clone()));
        for (c, v) in &self.cells {
            m.insert(c.clone(), v.clone());
        }
        m
    }
}

/// The whole `summary.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct SummaryFile {
    /// Always [`FORMAT`] when written.
    pub format: Option<String>,
    /// The sweep file.
    pub sweep: Option<String>,
    /// The shard (`K/N`) the table comes from; `None` for a whole sweep or a merge.
    pub shard: Option<String>,
    /// The varied keys, in `[vary]` order.
    pub varied: Vec<String>,
    /// Every job name of the sweep in grid order (empty when unknown).
    pub jobs: Vec<String>,
    /// The columns in order, `job` first.
    pub columns: Vec<String>,
    /// The rows in grid order, keyed by column.
    pub rows: Vec<Map<String, Value>>,
    /// Job name to the folder of its `solution.json`.
    pub dirs: BTreeMap<String, String>,
    /// How the rows were certified (`margin`, `max_rounds`, `explore_rounds`, `rounds`,
    /// `capped`, `scope`, and `against`: the other sweeps' folders whose solutions the
    /// rows were checked against too); `None` when they were not.
    pub certify: Option<Value>,
}

impl SummaryFile {
    /// Reads a `summary.json`, checking its format.
    pub fn read(path: &Path) -> Result<Self, ResultsError> {
        let text = std::fs::read_to_string(path).map_err(|source| ResultsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses `summary.json` text (`path` for messages), checking its format.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ResultsError> {
        let doc: Self = crate::parse(text, path)?;
        check_format(&doc.format, FORMAT, path)?;
        Ok(doc)
    }

    /// The text of the file (pretty JSON, keys sorted, final newline).
    pub fn to_text(&self) -> String {
        to_json_file_text(self)
    }

    /// Writes the file atomically.
    pub fn write(&self, path: &Path) -> Result<(), ResultsError> {
        write_atomic(path, self.to_text().as_bytes())
    }

    /// The rows as [`Row`]s: cells in column order, then the keys no column names;
    /// `null` cells dropped.
    pub fn table_rows(&self, path: &Path) -> Result<Vec<Row>, ResultsError> {
        let bad = |message: String| ResultsError::Field {
            path: path.to_path_buf(),
            field: "rows".into(),
            message,
        };
        let mut rows = Vec::new();
        for (i, obj) in self.rows.iter().enumerate() {
            let job = obj
                .get("job")
                .and_then(Value::as_str)
                .ok_or_else(|| bad(format!("row {i} has no job name")))?
                .to_string();
            let mut cells: Vec<(String, Value)> = self
                .columns
                .iter()
                .filter(|c| *c != "job")
                .filter_map(|c| {
                    obj.get(c)
                        .filter(|v| !v.is_null())
                        .map(|v| (c.clone(), v.clone()))
                })
                .collect();
            for (c, v) in obj {
                if c != "job" && !v.is_null() && !self.columns.contains(c) {
                    cells.push((c.clone(), v.clone()));
                }
            }
            rows.push(Row { job, cells });
        }
        Ok(rows)
    }
}

/// The text of `summary.csv`: a header of `columns`, then one record per row (`job` from
/// the row's name, a cell the row does not have empty).
pub fn to_csv(columns: &[String], rows: &[Row]) -> Vec<u8> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let record = |row: &Row| -> Vec<String> {
        columns
            .iter()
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
    w.write_record(columns).expect("in-memory CSV");
    for row in rows {
        w.write_record(record(row)).expect("in-memory CSV");
    }
    w.into_inner().expect("in-memory CSV")
}

/// Parses `summary.csv` text (`path` for messages): the header and the rows. Cells read
/// back as booleans, numbers or strings; empty cells are absent.
pub fn from_csv(text: &[u8], path: &Path) -> Result<(Vec<String>, Vec<Row>), ResultsError> {
    let bad = |message: String| ResultsError::Csv {
        path: path.to_path_buf(),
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
    Ok((header, rows))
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
        return Value::from(i);
    }
    if let Some(n) = s.parse::<f64>().ok().and_then(serde_json::Number::from_f64) {
        return Value::Number(n);
    }
    Value::String(s.to_string())
}
