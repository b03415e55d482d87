//! The committed result files of a real small run (`tests/golden/`: a one-segment sweep
//! of two jobs, written by `gaitopt sweep`; see its README) read into the structs and written back: the
//! text must come out identical, so that a change of the format fails here.

use gaitopt_results::summary::{from_csv, to_csv};
use gaitopt_results::{JobRecord, ResultsError, SolutionFile, SummaryFile};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn golden(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

fn text(name: &str) -> String {
    std::fs::read_to_string(golden(name)).unwrap()
}

fn value(name: &str) -> Value {
    serde_json::from_str(&text(name)).unwrap()
}

/// The file's text as this build prints it (pretty, keys sorted), with its final newline
/// if it has one. serde_json (without its `float_roundtrip` feature, which the workspace
/// does not enable) may read a number one unit in the last place off, so the text is
/// compared through this build's reading of the golden file.
fn reprinted(name: &str) -> String {
    let mut t = gaitopt_results::to_pretty_json(&value(name));
    if text(name).ends_with('\n') {
        t.push('\n');
    }
    t
}

#[test]
fn solution_json_round_trips() {
    let doc = SolutionFile::read(&golden("solution.json")).unwrap();
    assert_eq!(serde_json::to_value(&doc).unwrap(), value("solution.json"));
    assert_eq!(doc.to_text(), reprinted("solution.json"));
    assert!(doc.summary.total_cost_rate.is_finite());
    assert!(!doc.decision_vector.is_empty());
}

#[test]
fn job_json_round_trips() {
    let doc = JobRecord::read(&golden("job.json")).unwrap();
    assert_eq!(serde_json::to_value(&doc).unwrap(), value("job.json"));
    assert_eq!(doc.to_text(), text("job.json"));
    assert_eq!(doc.to_text(), reprinted("job.json"));
}

#[test]
fn summary_json_round_trips() {
    let path = golden("summary.json");
    let doc = SummaryFile::read(&path).unwrap();
    assert_eq!(serde_json::to_value(&doc).unwrap(), value("summary.json"));
    assert_eq!(doc.to_text(), reprinted("summary.json"));
    let rows = doc.table_rows(&path).unwrap();
    assert_eq!(rows.len(), doc.jobs.len());
}

#[test]
fn summary_csv_round_trips() {
    let bytes = std::fs::read(golden("summary.csv")).unwrap();
    let (header, rows) = from_csv(&bytes, &golden("summary.csv")).unwrap();
    assert_eq!(to_csv(&header, &rows), bytes);
    // the CSV and the JSON hold the same cells
    let json = SummaryFile::read(&golden("summary.json")).unwrap();
    assert_eq!(header, json.columns);
    let json_rows = json.table_rows(&golden("summary.json")).unwrap();
    for (a, b) in rows.iter().zip(&json_rows) {
        assert_eq!(a.job, b.job);
        for (c, v) in &b.cells {
            let csv = a
                .get(c)
                .unwrap_or_else(|| panic!("{}: no {c} in the CSV", a.job));
            match (csv, v) {
                (Value::Number(x), Value::Number(y)) => {
                    assert_eq!(x.as_f64(), y.as_f64(), "{}: {c}", a.job)
                }
                _ => assert_eq!(csv, v, "{}: {c}", a.job),
            }
        }
    }
}

/// A file written before a field existed still reads, the field taking its default.
#[test]
fn older_solution_files_read_with_defaults() {
    let mut v = value("solution.json");
    let summary = v["summary"].as_object_mut().unwrap();
    summary.remove("swing_clearance");
    summary.remove("objective_weights");
    let status = v["status"].as_object_mut().unwrap();
    status.remove("optima");
    status.remove("seeds_without_result");
    let top = v.as_object_mut().unwrap();
    top.remove("multipliers");
    top.remove("layout");
    let doc: SolutionFile =
        gaitopt_results::parse(&v.to_string(), Path::new("old/solution.json")).unwrap();
    assert!(doc.summary.swing_clearance.is_empty());
    assert!(doc.summary.objective_weights.human.is_nan());
    assert!(doc.status.optima.is_empty());
    assert!(doc.multipliers.is_none() && doc.layout.is_none());
    assert!(doc.summary.total_cost_rate.is_finite());
}

#[test]
fn errors_name_the_file_and_the_field() {
    let mut v = value("solution.json");
    v["summary"]["total_cost_rate"] = Value::String("high".into());
    let path = Path::new("results/x/solution.json");
    let e = gaitopt_results::parse::<SolutionFile>(&v.to_string(), path).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("results/x/solution.json: field `summary.total_cost_rate`: invalid type"),
        "{e}"
    );
    let mut v = value("solution.json");
    v["format"] = Value::String("gaitopt-solution/0".into());
    let e = gaitopt_results::parse::<SolutionFile>(&v.to_string(), path)
        .and_then(|d| {
            gaitopt_results::io::check_format(&d.format, gaitopt_results::solution::FORMAT, path)
        })
        .unwrap_err();
    assert!(matches!(e, ResultsError::Format { .. }), "{e}");
}
