//! The page of a sweep folder: its jobs as `summary.json` records them, a link to each
//! job's page (`report.html` in its folder, or its `solution.json` when it has no page),
//! the certification, and the front when the sweep varies lambda.

use super::{inline, page, table};
use crate::canvas::to_svg;
use crate::markup::escape;
use crate::pareto::{ParetoFigure, ParetoOptions};
use crate::sweep::Sweeps;
use gaitopt_results::summary::SummaryFile;
use serde_json::Value;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors making a sweep's page.
#[derive(Debug, Error)]
pub enum SweepPageError {
    /// `summary.json` is missing or not a sweep summary.
    #[error(transparent)]
    Summary(#[from] gaitopt_results::ResultsError),
}

/// The columns shown, in order, when the sweep has them (after the job and its varied
/// keys); `duty_factor_*` columns follow `stride_time`.
const SHOWN: [&str; 8] = [
    "status",
    "certified",
    "repairs",
    "human_cost_rate",
    "prosthesis_cost_rate",
    "total_cost_rate",
    "stride_time",
    "iterations",
];

fn cell(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => "-".into(),
        Some(Value::String(s)) => escape(s),
        Some(Value::Number(n)) => match n.as_f64() {
            Some(x) if n.is_f64() => crate::solution::fmt_num(x),
            _ => n.to_string(),
        },
        Some(v) => escape(&v.to_string()),
    }
}

/// The page of the sweep in folder `dir`; a job's link is relative to `dir`, where the
/// page is written.
pub fn sweep_page(dir: &Path) -> Result<String, SweepPageError> {
    let path = dir.join(gaitopt_results::SUMMARY_JSON_FILE);
    let summary = SummaryFile::read(&path)?;
    let name = summary
        .sweep
        .clone()
        .unwrap_or_else(|| dir.display().to_string());
    let mut cols: Vec<String> = summary.varied.clone();
    for c in SHOWN {
        if summary.columns.iter().any(|k| k == c) {
            cols.push(c.into());
        }
        if c == "stride_time" {
            cols.extend(
                summary
                    .columns
                    .iter()
                    .filter(|k| k.starts_with("duty_factor_"))
                    .cloned(),
            );
        }
    }
    let converged =
        |r: &serde_json::Map<String, Value>| r.get("converged") == Some(&Value::Bool(true));
    let mut rows = Vec::new();
    let mut classes = Vec::new();
    for r in &summary.rows {
        let job = r.get("job").and_then(Value::as_str).unwrap_or("?");
        let folder = summary
            .dirs
            .get(job)
            .map_or_else(|| PathBuf::from(job), PathBuf::from);
        let target = if dir.join(&folder).join("report.html").is_file() {
            folder.join("report.html")
        } else {
            folder.join(gaitopt_results::SOLUTION_FILE)
        };
        let mut row = vec![format!(
            "<a href=\"{}\">{}</a>",
            escape(&target.display().to_string()),
            escape(job)
        )];
        row.extend(cols.iter().map(|c| cell(r.get(c))));
        rows.push(row);
        let beaten = r.get("certified") == Some(&Value::Bool(false));
        classes.push(if !converged(r) || beaten { "bad" } else { "" });
    }
    let done = summary.rows.iter().filter(|r| converged(r)).count();
    let mut b = String::new();
    let _ = writeln!(b, "<h1>Sweep {}</h1>", escape(&name));
    let _ = writeln!(b, "<p>{}</p>", escape(&dir.display().to_string()));
    let class = if done == summary.rows.len() {
        "ok"
    } else {
        "bad"
    };
    let _ = writeln!(
        b,
        "<p id=\"status\" class=\"status {class}\">{done} of {} jobs converged ({} in the sweep){}</p>",
        summary.rows.len(),
        summary.jobs.len().max(summary.rows.len()),
        certification(&summary)
    );
    b.push_str(&front(dir, &summary));
    let mut head = vec!["job".to_string()];
    head.extend(cols.iter().map(|c| escape(c)));
    let _ = writeln!(
        b,
        "<section id=\"jobs\">\n<h2>Jobs</h2>\n<p>Highlighted: not converged, or beaten by another job's solution under its own weights (not certified). A job links to its page when it has one (<code>gaitopt report --html JOB_FOLDER</code>), else to its solution file.</p>\n{}</section>",
        table(&head, &rows, |k| classes[k])
    );
    let _ = writeln!(b, "<footer>Written by gaitopt report --html.</footer>");
    Ok(page(&format!("gaitopt: sweep {name}"), &b, ""))
}

/// `; certified: N of M converged jobs, R rounds` from the summary, or nothing when the
/// sweep was not certified.
fn certification(s: &SummaryFile) -> String {
    let marks: Vec<bool> = s
        .rows
        .iter()
        .filter_map(|r| r.get("certified").and_then(Value::as_bool))
        .collect();
    if marks.is_empty() {
        return "; not certified".into();
    }
    let rounds = s
        .certify
        .as_ref()
        .and_then(|c| c.get("rounds"))
        .map_or(String::new(), |r| format!(" after {r} rounds"));
    format!(
        "; certified {} of {} marked jobs{rounds}",
        marks.iter().filter(|m| **m).count(),
        marks.len()
    )
}

/// The front (human against prosthesis cost rate) when the sweep varies lambda: one line
/// per value of its first other varied key, one panel per cost model.
fn front(dir: &Path, s: &SummaryFile) -> String {
    if !s.varied.iter().any(|k| k == "lambda") {
        return "<p>No front: the sweep does not vary lambda.</p>\n".into();
    }
    let panel = s.varied.iter().find(|k| *k == "cost_model").cloned();
    let group = s
        .varied
        .iter()
        .find(|k| *k != "lambda" && *k != "cost_model")
        .cloned();
    let drawn = Sweeps::load(&[dir.to_path_buf()])
        .map_err(|e| e.to_string())
        .and_then(|sw| {
            let fig = ParetoFigure::new(
                &sw,
                None,
                ParetoOptions {
                    name: "front".into(),
                    title: "Pareto front: human against prosthesis cost rate".into(),
                    group,
                    panel,
                    references: Vec::new(),
                },
            )
            .map_err(|e| e.to_string())?;
            to_svg(&fig).map_err(|e| e.to_string())
        });
    match drawn {
        Ok(svg) => format!(
            "<section id=\"front\">\n<h2>Front</h2>\n<figure>\n{}</figure>\n</section>\n",
            inline(&svg)
        ),
        Err(e) => format!("<p>No front: {}</p>\n", escape(&e)),
    }
}
