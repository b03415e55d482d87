//! The design report of one solution (format `gaitopt-design/1`): mechanics, each motor
//! at its best (or a given) ratio with its battery, an ideal drive for reference, the
//! impedance fit, the assumptions and warnings. Written as JSON (this struct) and as
//! Markdown ([`crate::markdown`]).

use crate::battery::{Battery, BatteryOptions};
use crate::error::DesignError;
use crate::fit::{fit, ImpedanceFit};
use crate::mechanics::{ankle_bounds, Mechanics};
use crate::motor::{Motor, Source, Transmission};
use crate::profile::Profile;
use crate::sizing::{best_ratio, size, RatioChoice, DEFAULT_REGENERATION_EFFICIENCY};
use gaitopt_results::SolutionFile;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The `format` word of a design report.
pub const FORMAT: &str = "gaitopt-design/1";

/// What the design assumes beyond the solution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignOptions {
    /// The transmission and the ratios searched.
    pub transmission: Transmission,
    /// A fixed ratio instead of the search.
    pub ratio: Option<f64>,
    /// Recovery efficiency of regenerated power.
    pub regeneration_efficiency: f64,
    /// The battery's assumptions.
    pub battery: BatteryOptions,
}

impl Default for DesignOptions {
    fn default() -> Self {
        Self {
            transmission: Transmission::default(),
            ratio: None,
            regeneration_efficiency: DEFAULT_REGENERATION_EFFICIENCY,
            battery: BatteryOptions::default(),
        }
    }
}

/// One drive: a motor at its ratio (or the ideal drive) and its battery.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// Motor name (`ideal drive` for the reference).
    pub name: String,
    /// The motor file (`None` for the ideal drive).
    pub file: Option<String>,
    /// The motor's source (`None` for the ideal drive).
    pub source: Option<Source>,
    /// The ratio and the motor there (`None` for the ideal drive).
    pub choice: Option<RatioChoice>,
    /// Whether the drive delivers the solution (every limit holds).
    pub feasible: bool,
    /// One sentence: delivers it at which ratio, or why not.
    pub verdict: String,
    /// Largest electrical power, W.
    pub peak_electrical_power_w: f64,
    /// Battery for the energy without regeneration.
    pub battery: Battery,
    /// Battery for the energy with regeneration.
    pub battery_regen: Battery,
}

/// The whole report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignReport {
    /// Always [`FORMAT`].
    pub format: String,
    /// The solution file.
    pub solution: String,
    /// Its weight of the human cost, when recorded.
    pub lambda: Option<f64>,
    /// Whether the solve converged.
    pub converged: bool,
    /// The solver's status word.
    pub solver_status: String,
    /// Human cost rate, W/kg.
    pub human_cost_rate_w_per_kg: f64,
    /// Things to know before using the numbers.
    pub warnings: Vec<String>,
    /// The assumptions.
    pub options: DesignOptions,
    /// The ankle's mechanics.
    pub mechanics: Mechanics,
    /// The ideal drive: the transmission's efficiency only, no motor losses or limits.
    pub ideal: Drive,
    /// Each motor, in catalogue order.
    pub drives: Vec<Drive>,
    /// The impedance law: fitted to the optimal torque, or, for an impedance prosthesis,
    /// its optimised law evaluated at the solution's states.
    pub fit: ImpedanceFit,
    /// Where [`Self::fit`] comes from: `fitted` or `optimised`.
    pub law: String,
    /// The solutions given to compare with (`gaitopt design --compare`), empty without.
    #[serde(default)]
    pub comparison: Vec<crate::compare::ComparedTo>,
}

/// Reads a solution (a `solution.json` or a folder holding one).
pub fn read_solution(path: &Path) -> Result<(SolutionFile, std::path::PathBuf), DesignError> {
    let inner = path.join(gaitopt_results::SOLUTION_FILE);
    let file = if path.is_dir() {
        inner
    } else {
        path.to_path_buf()
    };
    Ok((SolutionFile::read(&file)?, file))
}

/// The design report of a solution for `motors`.
pub fn design(
    sol: &SolutionFile,
    path: &Path,
    motors: &[Motor],
    o: &DesignOptions,
) -> Result<DesignReport, DesignError> {
    let profile = Profile::from_solution(sol, path)?;
    let mechanics = Mechanics::of(&profile, ankle_bounds(sol, path));
    let mut warnings = Vec::new();
    if !sol.status.converged {
        warnings.push(format!(
            "the solution did NOT converge (solver status `{}`): its numbers are not an optimum",
            sol.status.solver_status
        ));
    }
    if mechanics.bounds.source.starts_with("the paper's") {
        warnings.push(format!("ankle range: {}", mechanics.bounds.source));
    }
    if mechanics.largest_rate_jump_rad_s > 1e-6 {
        warnings.push(format!(
            "the ankle rate jumps by up to {:.3} rad/s at an impact or node; the rotor would need an impulsive torque there, which the sizing does not count",
            mechanics.largest_rate_jump_rad_s
        ));
    }
    let drives = motors.iter().map(|m| motor_drive(&profile, m, o)).collect();
    let (fit, law) = match &sol.summary.impedance {
        Some(imp) => {
            let law: Vec<(String, f64, Option<f64>, f64)> = imp
                .phases
                .iter()
                .map(|p| {
                    let theta0 = p.equilibrium_rad;
                    (
                        p.code.clone(),
                        p.stiffness_nm_per_rad,
                        theta0,
                        p.damping_nm_s_per_rad,
                    )
                })
                .collect();
            (crate::fit::evaluate(&profile, &law), "optimised")
        }
        None => (fit(&profile), "fitted"),
    };
    let wkg = sol.units.power_w_per_kg();
    Ok(DesignReport {
        format: FORMAT.into(),
        solution: path.display().to_string(),
        lambda: sol.problem.get("lambda").and_then(|v| v.as_f64()),
        converged: sol.status.converged,
        solver_status: sol.status.solver_status.clone(),
        human_cost_rate_w_per_kg: sol.summary.human_cost_rate * wkg,
        warnings,
        options: o.clone(),
        ideal: ideal_drive(&profile, &mechanics, o),
        mechanics,
        drives,
        fit,
        law: law.into(),
        comparison: Vec::new(),
    })
}

/// The ideal drive: electrical power `P/η` when driving, `P η` when back-driven.
pub fn ideal_drive(p: &Profile, m: &Mechanics, o: &DesignOptions) -> Drive {
    let eta = o.transmission.efficiency;
    let e = m.positive_work_j / eta;
    let e_regen = e - o.regeneration_efficiency * eta * m.negative_work_j;
    let peak = p.power().iter().map(|x| x / eta).fold(0.0, f64::max);
    Drive {
        name: "ideal drive".into(),
        file: None,
        source: None,
        choice: None,
        feasible: true,
        verdict: format!("transmission efficiency {eta} only: no motor losses, no motor limits"),
        peak_electrical_power_w: peak,
        battery: Battery::for_energy(e, &o.battery),
        battery_regen: Battery::for_energy(e_regen, &o.battery),
    }
}

/// A motor at its best ratio (or `o.ratio`) and its battery.
pub fn motor_drive(p: &Profile, m: &Motor, o: &DesignOptions) -> Drive {
    let regen = o.regeneration_efficiency;
    let choice = match o.ratio {
        Some(n) => {
            let s = size(p, m, o.transmission.efficiency, regen, n);
            RatioChoice {
                feasible: s.utilisation.feasible(),
                binding: s.utilisation.binding().into(),
                method: "fixed by --ratio".into(),
                sizing: s,
            }
        }
        None => best_ratio(p, m, &o.transmission, regen),
    };
    let s = &choice.sizing;
    let verdict = verdict(m, &choice);
    Drive {
        name: m.motor.name.clone(),
        file: Some(m.file.display().to_string()),
        source: Some(m.source.clone()),
        feasible: choice.feasible,
        verdict,
        peak_electrical_power_w: s.peak_electrical_power_w,
        battery: Battery::for_energy(s.energy.electrical_j, &o.battery),
        battery_regen: Battery::for_energy(s.energy.electrical_regen_j, &o.battery),
        choice: Some(choice),
    }
}

fn verdict(m: &Motor, c: &RatioChoice) -> String {
    let s = &c.sizing;
    let u = &s.utilisation;
    if c.feasible {
        return format!(
            "delivers the solution at N = {:.3}; closest limit: {} at {:.0}% of its bound",
            s.ratio,
            c.binding,
            100.0 * u.worst()
        );
    }
    let mut why = Vec::new();
    if u.speed > 1.0 {
        why.push(format!(
            "speed: needs {:.1} V at {:.0} rpm, supply {} V",
            s.peak_voltage_v, s.peak_motor_speed_rpm, m.motor.nominal_voltage_v
        ));
    }
    if u.peak_current > 1.0 {
        why.push(format!(
            "peak current {:.1} A > {:.1} A",
            s.peak_current_a,
            m.peak_current_limit_a()
        ));
    }
    if u.thermal > 1.0 {
        why.push(format!(
            "thermal: RMS current {:.2} A > {:.2} A continuous",
            s.rms_current_a, m.motor.continuous_current_a
        ));
    }
    let at = if c.method.starts_with("fixed") {
        "at the given"
    } else {
        "even at its least-infeasible"
    };
    format!(
        "cannot deliver the solution ({}) {at} ratio N = {:.3}",
        why.join("; "),
        s.ratio
    )
}
