//! A front (a sweep folder: `summary.json` and one folder per job): every converged job's
//! design, for the ideal drive and each motor at its own best ratio, with the human
//! saving relative to the front's highest-human-cost point.

use crate::error::DesignError;
use crate::mechanics::{ankle_bounds, Mechanics};
use crate::motor::Motor;
use crate::profile::Profile;
use crate::report::{motor_drive, DesignOptions, Drive};
use gaitopt_results::{SolutionFile, SummaryFile, SOLUTION_FILE, SUMMARY_JSON_FILE};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One lambda of the front for one drive.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontPoint {
    /// The job.
    pub job: String,
    /// Weight of the human cost.
    pub lambda: f64,
    /// Human cost rate, W/kg.
    pub human_w_per_kg: f64,
    /// Saving against the front's highest human cost rate, W/kg.
    pub saving_w_per_kg: f64,
    /// The same as a share of that highest rate.
    pub saving_share: f64,
    /// Battery mass for a day (no regeneration), kg.
    pub battery_kg: f64,
    /// Largest electrical power, W.
    pub peak_electrical_power_w: f64,
    /// Transmission ratio (`None` for the ideal drive).
    pub ratio: Option<f64>,
    /// Whether the drive delivers this solution.
    pub feasible: bool,
}

/// A converged job of the front, read.
pub struct FrontJob {
    /// Job name.
    pub job: String,
    /// Its lambda.
    pub lambda: f64,
    /// Its solution file.
    pub path: PathBuf,
    /// The solution.
    pub solution: SolutionFile,
    /// The prosthetic ankle.
    pub profile: Profile,
}

/// A cell as the text `--where key=value` compares with (`false`, `0.5`, `work`).
fn cell_text(v: &serde_json::Value) -> String {
    match v {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The converged jobs of a sweep folder with a `lambda`, in increasing lambda, among the
/// rows whose cells match every `(key, value)` of `filters`; the jobs left out (not
/// converged, no lambda) by name with the reason. A sweep that varies another key than
/// `lambda` holds several fronts: each such key must be fixed by a filter.
pub fn read_front(
    dir: &Path,
    filters: &[(String, String)],
) -> Result<(Vec<FrontJob>, Vec<String>), DesignError> {
    let summary_path = dir.join(SUMMARY_JSON_FILE);
    let summary = SummaryFile::read(&summary_path)?;
    if let Some(k) = summary
        .varied
        .iter()
        .find(|k| *k != "lambda" && !filters.iter().any(|(f, _)| f == *k))
    {
        return Err(crate::error::invalid(
            summary_path.display().to_string(),
            "varied",
            summary.varied.join(", "),
            &format!("one front at a time: fix `{k}` with --where {k}=VALUE"),
        ));
    }
    let mut jobs = Vec::new();
    let mut skipped = Vec::new();
    for row in summary.table_rows(&summary_path)? {
        let matches = filters
            .iter()
            .all(|(k, v)| row.get(k).map(cell_text).as_deref() == Some(v.as_str()));
        if !matches {
            continue;
        }
        if !row.converged() {
            skipped.push(format!("{} (not converged: {})", row.job, row.status()));
            continue;
        }
        let Some(lambda) = row.get("lambda").and_then(|v| v.as_f64()) else {
            skipped.push(format!("{} (no lambda column)", row.job));
            continue;
        };
        let folder = summary
            .dirs
            .get(&row.job)
            .cloned()
            .unwrap_or(row.job.clone());
        let path = dir.join(folder).join(SOLUTION_FILE);
        let solution = SolutionFile::read(&path)?;
        let profile = Profile::from_solution(&solution, &path)?;
        jobs.push(FrontJob {
            job: row.job.clone(),
            lambda,
            path,
            solution,
            profile,
        });
    }
    jobs.sort_by(|a, b| a.lambda.total_cmp(&b.lambda));
    Ok((jobs, skipped))
}

/// The front for the ideal drive (`motor` `None`) or a motor.
pub fn front_points(
    jobs: &[FrontJob],
    motor: Option<&Motor>,
    o: &DesignOptions,
) -> Vec<FrontPoint> {
    let human: Vec<f64> = jobs
        .iter()
        .map(|j| {
            let u = j.solution.units;
            j.solution.summary.human_cost_rate * u.power_w_per_kg()
        })
        .collect();
    let worst = human.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    jobs.iter()
        .zip(&human)
        .map(|(j, &h)| {
            let d = drive(j, motor, o);
            FrontPoint {
                job: j.job.clone(),
                lambda: j.lambda,
                human_w_per_kg: h,
                saving_w_per_kg: worst - h,
                saving_share: (worst - h) / worst,
                battery_kg: d.battery.mass_kg,
                peak_electrical_power_w: d.peak_electrical_power_w,
                ratio: d.choice.as_ref().map(|c| c.sizing.ratio),
                feasible: d.feasible,
            }
        })
        .collect()
}

fn drive(j: &FrontJob, motor: Option<&Motor>, o: &DesignOptions) -> Drive {
    match motor {
        Some(m) => motor_drive(&j.profile, m, o),
        None => {
            let mech = Mechanics::of(&j.profile, ankle_bounds(&j.solution, &j.path));
            crate::report::ideal_drive(&j.profile, &mech, o)
        }
    }
}
