//! Exports of a solution's trajectory for other tools: OpenSim Storage (`.sto`) and CSV.
//!
//! Columns, in SI units: `time` (s); `hip_x`, `hip_y` (m, the coordinates `x`, `y`);
//! every other coordinate under its own name (`phi_hat`, `hip_bio`, ...) in degrees;
//! then the ground reaction force on each contact point in N, `<point>_fx`, `<point>_fy`
//! (heel and toe of each leg in leg order, then any other point by name).
//!
//! Repeated times: the solution repeats a time at each impact (pre-impact sample, then
//! post-impact) and at interior nodes. OpenSim needs strictly increasing time, so of each
//! run of equal times only the **last** sample (the post-impact one) is kept; the
//! pre-impact duplicate is dropped. No time is shifted.

use crate::solution::{Solution, TIME_EPS};
use std::fmt::Write;

/// Export formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    /// OpenSim Storage: header, `endheader`, tab-separated columns, angles in degrees.
    Sto,
    /// Comma-separated with one header line.
    Csv,
}

impl ExportFormat {
    /// File extension.
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Sto => "sto",
            ExportFormat::Csv => "csv",
        }
    }
}

/// The exported columns and rows (SI units, angles in degrees).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, `time` first.
    pub columns: Vec<String>,
    /// One row per kept sample.
    pub rows: Vec<Vec<f64>>,
}

fn contact_order(s: &Solution) -> Vec<String> {
    let mut names: Vec<String> = s
        .legs
        .iter()
        .flat_map(|l| [format!("heel_{l}"), format!("toe_{l}")])
        .filter(|n| s.samples.contact_force.contains_key(n))
        .collect();
    for k in s.samples.contact_force.keys() {
        if !names.contains(k) {
            names.push(k.clone());
        }
    }
    names
}

/// Indices of the samples kept: the last of each run of equal times (equal within
/// [`TIME_EPS`], as a repeated time can differ from its twin by a rounding error).
pub fn kept_samples(t: &[f64]) -> Vec<usize> {
    (0..t.len())
        .filter(|&i| i + 1 == t.len() || t[i + 1] > t[i] + TIME_EPS)
        .collect()
}

/// Builds the exported table of a solution.
pub fn table(s: &Solution) -> Table {
    let u = s.units;
    let mut columns = vec!["time".to_string()];
    for c in &s.coordinates {
        columns.push(match c.as_str() {
            "x" | "y" => format!("hip_{c}"),
            other => other.to_string(),
        });
    }
    let contacts = contact_order(s);
    for c in &contacts {
        columns.push(format!("{c}_fx"));
        columns.push(format!("{c}_fy"));
    }
    let rows = kept_samples(&s.samples.t)
        .into_iter()
        .map(|i| {
            let mut row = vec![s.samples.t[i] * u.time_s()];
            for (k, c) in s.coordinates.iter().enumerate() {
                let v = s.samples.q[i][k];
                row.push(match c.as_str() {
                    "x" | "y" => v * u.length_m,
                    _ => v.to_degrees(),
                });
            }
            for c in &contacts {
                let f = s.samples.contact_force[c][i];
                row.push(f[0] * u.force_n());
                row.push(f[1] * u.force_n());
            }
            row
        })
        .collect();
    Table { columns, rows }
}

/// A value with 8 decimals, without a negative zero.
fn num(v: f64) -> String {
    let s = format!("{v:.8}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn body(t: &Table, sep: &str) -> String {
    let mut s = t.columns.join(sep);
    s.push('\n');
    for row in &t.rows {
        let cells: Vec<String> = row.iter().map(|v| num(*v)).collect();
        s.push_str(&cells.join(sep));
        s.push('\n');
    }
    s
}

/// The solution as an OpenSim Storage file named `name`.
pub fn sto(s: &Solution, name: &str) -> String {
    let t = table(s);
    let mut out = String::new();
    let _ = writeln!(out, "{name}");
    let _ = writeln!(out, "version=1");
    let _ = writeln!(out, "nRows={}", t.rows.len());
    let _ = writeln!(out, "nColumns={}", t.columns.len());
    let _ = writeln!(out, "inDegrees=yes");
    let _ = writeln!(out, "endheader");
    out.push_str(&body(&t, "\t"));
    out
}

/// The solution as CSV (same columns as [`sto`]).
pub fn csv(s: &Solution) -> String {
    body(&table(s), ",")
}

/// The solution in `format`; `name` is the `.sto` header name.
pub fn export(s: &Solution, format: ExportFormat, name: &str) -> String {
    match format {
        ExportFormat::Sto => sto(s, name),
        ExportFormat::Csv => csv(s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_last_of_equal_times() {
        assert_eq!(
            kept_samples(&[0.0, 0.1, 0.1, 0.2, 0.2, 0.2, 0.3]),
            [0, 2, 5, 6]
        );
        assert_eq!(kept_samples(&[0.0]), [0]);
        // a twin one rounding error smaller still counts as the same time
        assert_eq!(kept_samples(&[0.0, 1.0 + 2e-16, 1.0, 2.0]), [0, 2, 3]);
    }

    #[test]
    fn numbers_have_no_negative_zero() {
        assert_eq!(num(-1e-12), "0.00000000");
        assert_eq!(num(-0.5), "-0.50000000");
    }
}
