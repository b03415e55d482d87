//! `gaitopt report --html`: one self-contained HTML page (no network access: figures as
//! inline SVG, the style and the player's script inline) for a solution or a sweep.
//!
//! - A solution's page: its solver status, the summary table, the search (distinct optima
//!   and the seeds that reached each), the animated walk with play/pause and a time
//!   scrubber, the gait and kinetics figures, the full text report and the problem.
//! - A sweep's page: its jobs (status, certification, costs, gait numbers) with a link to
//!   each job's page (or its solution file when the job has no page yet), and its front.

mod sweep;

pub use sweep::{sweep_page, SweepPageError};

use crate::animate::{animated_svg, STRIDES};
use crate::canvas::{to_svg, DrawError};
use crate::gait::{leg_label, GaitFigure};
use crate::kinetics::{KineticsFigure, KineticsPart};
use crate::markup::escape;
use crate::solution::{fmt_num, Solution};
use std::fmt::Write;

/// The page's style sheet.
const STYLE: &str = include_str!("style.css");
/// The walk player's script.
const PLAYER: &str = include_str!("player.js");

/// An SVG made for a file (`<?xml ...?>` prolog dropped) to put inside HTML.
fn inline(svg: &str) -> &str {
    match svg.find("<svg") {
        Some(k) => &svg[k..],
        None => svg,
    }
}

/// The page around `body`, titled `title`; `script` runs at the end of the body.
pub(crate) fn page(title: &str, body: &str, script: &str) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">"
    );
    let _ = writeln!(
        o,
        "<meta name=\"generator\" content=\"gaitopt report --html\">"
    );
    let _ = writeln!(
        o,
        "<title>{}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>",
        escape(title)
    );
    o.push_str(body);
    if !script.is_empty() {
        let _ = writeln!(o, "<script>\n{script}</script>");
    }
    o.push_str("</body>\n</html>\n");
    o
}

/// A table: header cells and rows of cells (already HTML); a cell that parses as a number
/// is right-aligned. `class_of(k)` is row `k`'s class (empty: none).
pub(crate) fn table(
    head: &[String],
    rows: &[Vec<String>],
    class_of: impl Fn(usize) -> &'static str,
) -> String {
    let mut o = String::from("<table>\n<tr>");
    for h in head {
        let _ = write!(o, "<th>{h}</th>");
    }
    o.push_str("</tr>\n");
    for (k, r) in rows.iter().enumerate() {
        let class = class_of(k);
        if class.is_empty() {
            o.push_str("<tr>");
        } else {
            let _ = write!(o, "<tr class=\"{class}\">");
        }
        for c in r {
            let num = c.trim().trim_end_matches('%').parse::<f64>().is_ok();
            let _ = write!(
                o,
                "{}{c}</td>",
                if num { "<td class=\"num\">" } else { "<td>" }
            );
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</table>\n");
    o
}

fn status_line(s: &Solution) -> String {
    let st = &s.status;
    let mut parts = vec![format!("solver status {}", escape(&st.solver_status))];
    if let Some(i) = st.iterations {
        parts.push(format!("{i} iterations"));
    }
    if let Some(v) = st.constraint_violation {
        let worst = if st.worst_constraint.is_empty() {
            String::new()
        } else {
            format!(" (worst: {})", escape(&st.worst_constraint))
        };
        parts.push(format!("constraint violation {v:.1e}{worst}"));
    }
    if let Some(w) = st.wall_seconds {
        parts.push(format!("solved in {w:.1} s"));
    }
    let (class, word) = if st.converged {
        ("ok", "Converged")
    } else {
        ("bad", "NOT CONVERGED")
    };
    format!(
        "<p id=\"status\" class=\"status {class}\">{word}: {}</p>\n",
        parts.join(", ")
    )
}

fn summary_table(s: &Solution) -> String {
    let u = s.units;
    let sm = &s.summary;
    let wkg = u.power_w_per_kg();
    let cost = |v: f64| format!("{} ({:.2} W/kg)", fmt_num(v), v * wkg);
    let mut rows: Vec<Vec<String>> = vec![
        vec![
            "total cost rate (objective)".into(),
            cost(sm.total_cost_rate),
        ],
        vec!["human cost rate".into(), cost(sm.human_cost_rate)],
    ];
    if s.is_amputee() {
        rows.push(vec![
            "prosthesis cost rate".into(),
            format!("{} (non-dimensional)", fmt_num(sm.prosthesis_cost_rate)),
        ]);
    }
    rows.push(vec![
        "stride time".into(),
        format!(
            "{} ({:.3} s)",
            fmt_num(sm.stride_time),
            sm.stride_time * u.time_s()
        ),
    ]);
    rows.push(vec![
        "stride length".into(),
        format!(
            "{} ({:.3} m)",
            fmt_num(sm.stride_length),
            sm.stride_length * u.length_m
        ),
    ]);
    rows.push(vec![
        "speed".into(),
        format!(
            "{} ({:.3} m/s)",
            fmt_num(sm.speed),
            sm.speed * u.speed_m_s()
        ),
    ]);
    for leg in &s.legs {
        if let Some(d) = sm.duty_factor.get(leg) {
            rows.push(vec![
                format!("duty factor, {}", leg_label(leg)),
                format!("{d:.3} of the stride"),
            ]);
        }
        if let Some(c) = sm.swing_clearance.get(leg) {
            rows.push(vec![
                format!("lowest swing clearance, {}", leg_label(leg)),
                format!(
                    "{:.3} mm ({} in {})",
                    c.lowest_mm,
                    escape(&c.lowest_point),
                    escape(&c.lowest_phase)
                ),
            ]);
        }
    }
    if s.is_amputee() {
        let p = &sm.prosthesis;
        rows.push(vec![
            "prosthesis peak torque".into(),
            format!("{:.1} N m", p.peak_torque * u.torque_nm()),
        ]);
        rows.push(vec![
            "prosthesis peak power".into(),
            format!("{:.0} W", p.peak_power * u.power_w()),
        ]);
        rows.push(vec![
            "prosthesis work per stride".into(),
            format!(
                "+{:.1} / -{:.1} J",
                p.positive_work * u.torque_nm(),
                p.negative_work * u.torque_nm()
            ),
        ]);
    }
    table(&["quantity".into(), "value".into()], &rows, |_| "")
}

fn search_section(s: &Solution) -> String {
    let st = &s.status;
    let mut o = String::from("<section id=\"search\">\n<h2>Search</h2>\n");
    let tried = st.seeds_tried.map_or("?".into(), |n| n.to_string());
    let _ = writeln!(
        o,
        "<p>{} starts screened, {tried} seeds refined: <strong>{} distinct optima</strong>; seeds reaching the best: {}.</p>",
        st.starts_screened,
        st.distinct_optima,
        st.seeds_reaching_best.map_or("?".into(), |n| n.to_string())
    );
    if !st.optima.is_empty() {
        let num = |v: Option<f64>| v.map_or("-".into(), fmt_num);
        // a non-amputee has no prosthesis column (column 2)
        let keep = |k: usize| s.is_amputee() || k != 2;
        let rows: Vec<Vec<String>> = st
            .optima
            .iter()
            .map(|m| {
                let sig = m.signature.as_ref();
                vec![
                    num(m.objective),
                    num(m.human_cost_rate),
                    num(m.prosthesis_cost_rate),
                    sig.map_or("-".into(), |g| fmt_num(g.stride_time)),
                    sig.map_or("-".into(), |g| {
                        g.duty_factor
                            .iter()
                            .map(|d| format!("{d:.3}"))
                            .collect::<Vec<_>>()
                            .join(" / ")
                    }),
                    m.seeds
                        .iter()
                        .map(u32::to_string)
                        .collect::<Vec<_>>()
                        .join(", "),
                ]
                .into_iter()
                .enumerate()
                .filter(|(k, _)| keep(*k))
                .map(|(_, c)| c)
                .collect()
            })
            .collect();
        let head: Vec<String> = [
            "objective",
            "human",
            "prosthesis",
            "stride time",
            "duty factors",
            "seeds",
        ]
        .into_iter()
        .enumerate()
        .filter(|(k, _)| keep(*k))
        .map(|(_, h)| h.to_string())
        .collect();
        o.push_str(&table(&head, &rows, |_| ""));
    }
    o.push_str("</section>\n");
    o
}

/// The page of one solution.
pub fn solution_page(s: &Solution) -> Result<String, DrawError> {
    let title = format!("gaitopt: {}", s.label());
    let mut b = String::new();
    let _ = writeln!(b, "<h1>{}</h1>", escape(&s.label()));
    let _ = writeln!(b, "<p>{}</p>", escape(&s.path.display().to_string()));
    b.push_str(&status_line(s));
    let _ = writeln!(
        b,
        "<section id=\"summary\">\n<h2>Summary</h2>\n{}</section>",
        summary_table(s)
    );
    b.push_str(&search_section(s));
    let lap = s.summary.stride_time * s.units.time_s() * STRIDES as f64;
    let _ = writeln!(
        b,
        "<section id=\"walk\">\n<h2>The walk</h2>\n<div id=\"walk-player\" data-loop=\"{lap:.4}\">\n{}</div>",
        inline(&animated_svg(s, None))
    );
    let _ = writeln!(
        b,
        "<div class=\"controls\"><button id=\"walk-play\" type=\"button\">Pause</button>\
<input id=\"walk-scrub\" type=\"range\" min=\"0\" max=\"{lap:.4}\" step=\"0.001\" value=\"0\" aria-label=\"time in the loop\">\
<output id=\"walk-clock\">0.00 s</output></div>\n</section>"
    );
    b.push_str("<section id=\"figures\">\n<h2>Figures</h2>\n");
    let gait = GaitFigure::new("gait", vec![(s.clone(), None)]);
    let kinetics = KineticsFigure::new(s, KineticsPart::All, "kinetics");
    for (svg, caption) in [
        (
            to_svg(&gait)?,
            "Stick figures and joint angles (gaitopt plot)",
        ),
        (
            to_svg(&kinetics)?,
            "Kinetics, stance shaded (gaitopt plot --figure kinetics)",
        ),
    ] {
        let _ = writeln!(
            b,
            "<figure>\n{}<figcaption>{}</figcaption>\n</figure>",
            inline(&svg),
            escape(caption)
        );
    }
    b.push_str("</section>\n");
    let _ = writeln!(
        b,
        "<section id=\"report\">\n<h2>Every derived number</h2>\n<pre>{}</pre>\n</section>",
        escape(&crate::report::text(s))
    );
    let problem = serde_json::to_string_pretty(&s.problem).unwrap_or_default();
    let _ = writeln!(
        b,
        "<section id=\"problem\">\n<h2>Problem</h2>\n<details><summary>the resolved configuration</summary><pre>{}</pre></details>\n</section>",
        escape(&problem)
    );
    let _ = writeln!(b, "<footer>Written by gaitopt report --html.</footer>");
    Ok(page(&title, &b, PLAYER))
}

#[cfg(test)]
mod tests;
