//! Problem configs: the TOML file, `--set key=value` overrides and their validation into
//! one resolved problem before any work starts.
//!
//! Every key, its unit, default and range is documented in `configs/README.md`.

use gaitopt_costs::{CostModel, Smoothing, Tendon};
use gaitopt_model::{Model, Stabilization};
pub use gaitopt_transcription::ProsthesisKind;
use gaitopt_transcription::{
    phase_sequence, DriveLimits, GaitProblem, ImpedanceBounds, Prosthesis, Symmetry, PAPER_PHASES,
};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use thiserror::Error;

mod strategy;
mod substeps;
mod validate;
pub use strategy::{OptimumTolerance, StrategyConfig};
pub use substeps::{Substeps, DEFAULT_SUBSTEPS};

/// Errors reading or validating a config.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read config {path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax or an unknown key.
    #[error("{origin}: {message}")]
    Parse {
        /// File or `--set`.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A value outside its allowed range.
    #[error("{field} = {value} is not allowed: {allowed}")]
    Invalid {
        /// Key.
        field: String,
        /// Value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The model file failed to load.
    #[error("model: {0}")]
    Model(#[from] gaitopt_model::ModelError),
    /// The problem failed to build.
    #[error(transparent)]
    Problem(#[from] gaitopt_transcription::ProblemError),
}

/// The default `clearance_margin`, m: none, the paper's problem (clearance at every RK4
/// sample). A margin is the price of certainty between the RK4 path and the true one: at
/// the front's high-torque end (Fig. 3A at lambda 0.995 and 0.999) the swing toes were 0.28
/// and 0.31 mm lower on `gaitopt verify`'s fine integration than at the samples, beyond the
/// 0.1 mm verify allows, and 0.5 mm removes that; but on the default case it raised the
/// best seed's cost rate from 0.17332 to 0.17724 (+2.3%): the optimum skims the floor
/// (docs/solve.md, "Swing clearance between the nodes").
pub const DEFAULT_CLEARANCE_MARGIN: f64 = 0.0;

/// Config keys that change how a problem is solved or only weigh its costs (`lambda`), not
/// its decision space.
pub const SOLVE_KEYS: [&str; 4] = ["lambda", "seeds", "solver", "strategy"];

/// A resolved config, as a solution file records it (`problem`), without the keys of
/// `drop`, with its model by file name, with renamed keys under their current names (a
/// file written before a rename records the same problem) and with the discretisation it
/// asked for before an integration refinement (`refined_from`), and without the two keys
/// a certification re-solve adds to its job's config, `strategy.stop_above` (the objective
/// it was told to beat) and `strategy.inherit_refinement` (set when its start was refined:
/// the start's sub-steps, which `refined_from` already accounts for), since a kept
/// re-solve solved the job's own problem: the form in which two configs are compared.
pub fn problem_without(problem: &serde_json::Value, drop: &[&str]) -> serde_json::Value {
    let mut v = problem.clone();
    gaitopt_results::upgrade_recorded_config(&mut v);
    if let Some(serde_json::Value::Object(st)) = v.get_mut("strategy") {
        st.remove("stop_above");
        st.remove("inherit_refinement");
    }
    if let Some(map) = v.as_object_mut() {
        if let Some(serde_json::Value::Object(asked)) = map.remove("refined_from") {
            for (k, value) in asked {
                map.insert(k, value);
            }
        }
        for k in drop {
            map.remove(*k);
        }
        if let Some(m) = map.get_mut("model") {
            let name = m
                .as_str()
                .and_then(|s| Path::new(s).file_name())
                .map(|n| n.to_string_lossy().into_owned());
            *m = name
                .map(serde_json::Value::String)
                .unwrap_or(serde_json::Value::Null);
        }
    }
    v
}

fn invalid(field: &str, value: impl ToString, allowed: &str) -> ConfigError {
    ConfigError::Invalid {
        field: field.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// Prosthesis settings.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ProsthesisConfig {
    /// `robotic` (ideal torque motor), `passive` (spring-damper) or `impedance` (a motor
    /// run by a phase-based impedance law whose parameters are optimised with the gait).
    pub kind: ProsthesisKind,
    /// Prosthetic foot mass and inertia as a multiple of the biological foot's.
    pub mass_factor: f64,
    /// Passive stiffness, non-dimensional (`M g l` per rad).
    pub stiffness: f64,
    /// Passive damping ratio multiplier: `B = damping_factor * 2 sqrt(I K)` (paper: 1.73).
    pub damping_factor: f64,
    /// The moment arm `r` of eq. 4, m, that turns the motor torque into the force its cost
    /// squares ("a typical muscle moment arm"). Old name `r`, still read.
    #[serde(alias = "r")]
    pub cost_moment_arm: f64,
    /// Torque-rate weight of the prosthesis cost.
    pub eps: f64,
    /// Optional limits on a robotic prosthesis's drive, imposed at every node.
    pub limits: DriveLimitsConfig,
    /// Bounds on the impedance law's parameters (`kind = "impedance"`).
    pub impedance: ImpedanceConfig,
}

/// `[prosthesis.impedance]`: bounds on the parameters of the impedance law
/// `tau = -K_k (theta - theta0_k) - B_k theta_rate` of `prosthesis.kind = "impedance"`, the
/// same for every controller phase, in SI units. The defaults admit the range of published
/// powered-ankle impedance controllers with room to spare (a human ankle's quasi-stiffness
/// in stance is about 5-10 N m/rad per kg of body mass).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct ImpedanceConfig {
    /// `[min, max]` stiffness `K`, N m/rad (`min >= 0`).
    pub stiffness: [f64; 2],
    /// `[min, max]` damping `B`, N m s/rad (a negative `min` lets the law add energy
    /// within a phase, which a standard impedance controller does not).
    pub damping: [f64; 2],
    /// `[min, max]` equilibrium angle `theta0`, degrees (prosthetic ankle, dorsiflexion
    /// positive).
    pub equilibrium: [f64; 2],
}

impl Default for ImpedanceConfig {
    fn default() -> Self {
        Self {
            stiffness: [0.0, 2000.0],
            damping: [0.0, 20.0],
            equilibrium: [-90.0, 90.0],
        }
    }
}

impl ImpedanceConfig {
    /// The bounds in the problem's units.
    fn resolve(&self, units: &gaitopt_model::Units) -> ImpedanceBounds {
        let t = units.torque();
        let [k0, k1] = self.stiffness;
        let [b0, b1] = self.damping;
        let [e0, e1] = self.equilibrium;
        let damping = |b: f64| b / (t * units.time());
        ImpedanceBounds {
            stiffness: (k0 / t, k1 / t),
            damping: (damping(b0), damping(b1)),
            equilibrium: (e0.to_radians(), e1.to_radians()),
        }
    }
}

/// `[prosthesis.limits]`: limits on the robotic prosthesis's drive, each optional, imposed
/// at every node (`gaitopt verify` reports the trajectory between the nodes against them).
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct DriveLimitsConfig {
    /// Largest prosthetic ankle speed, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed: Option<f64>,
    /// Largest mechanical power of the prosthesis, `|torque x ankle speed|`, W.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub power: Option<f64>,
    /// A motor file of the catalogue (`configs/motors/*.toml`, relative to the config
    /// file): its peak torque and its torque-speed line at the nominal voltage, through
    /// the transmission, bound the ankle torque and speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motor: Option<PathBuf>,
    /// Transmission ratio, motor turns per ankle turn (needed with `motor`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ratio: Option<f64>,
    /// Transmission efficiency with `motor`, `0 < efficiency <= 1` (default 0.9, an
    /// assumption: `configs/motors/transmission.toml`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub efficiency: Option<f64>,
}

impl DriveLimitsConfig {
    /// The limits in the problem's units (`Units` of the model), reading the motor file.
    fn resolve(&self, units: &gaitopt_model::Units) -> Result<DriveLimits, ConfigError> {
        let mut d = DriveLimits {
            speed: self.speed.map(|w| w * units.time()),
            power: self.power.map(|p| p / units.power()),
            ..DriveLimits::default()
        };
        if let Some(path) = &self.motor {
            let motor = gaitopt_design::Motor::read(path)
                .map_err(|e| invalid("prosthesis.limits.motor", path.display(), &e.to_string()))?;
            let n = self.ratio.unwrap_or(f64::NAN);
            let eta = self
                .efficiency
                .unwrap_or(gaitopt_design::motor::DEFAULT_EFFICIENCY);
            let kt = motor.motor.torque_constant_nm_per_a;
            d.peak = Some(eta * n * kt * motor.peak_current_limit_a() / units.torque());
            d.line = Some((
                eta * n * motor.stall_torque_nm() / units.torque(),
                motor.no_load_speed_rad_s() / n * units.time(),
            ));
        }
        Ok(d)
    }
}

impl Default for ProsthesisConfig {
    fn default() -> Self {
        Self {
            kind: ProsthesisKind::Robotic,
            mass_factor: 1.0,
            stiffness: 1.0,
            damping_factor: 1.73,
            cost_moment_arm: gaitopt_costs::DEFAULT_R_METRES,
            eps: 0.01,
            limits: DriveLimitsConfig::default(),
            impedance: ImpedanceConfig::default(),
        }
    }
}

/// The whole config file.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Model file; relative paths are relative to the config file.
    pub model: PathBuf,
    /// Weight of the human cost (eq. 1).
    pub lambda: f64,
    /// Average walking speed, m/s.
    pub speed: f64,
    /// `alexander-minetti`, `force-squared` or `work`.
    pub cost_model: CostModel,
    /// Approximate left-right symmetry constraint.
    pub symmetry: bool,
    /// Symmetry angle tolerance, rad.
    pub symmetry_angle: f64,
    /// Symmetry rate tolerance, rad/s.
    pub symmetry_rate: f64,
    /// `elastic` or `rigid`.
    pub tendon: Tendon,
    /// Number of seeds refined to full tolerance: the best `seeds` of `strategy.starts`
    /// screened members of the guess family (member 0 = the original built-in guess), or
    /// the `--init` files and perturbations of them.
    pub seeds: u32,
    /// Shooting segments per phase.
    pub segments: usize,
    /// RK4 sub-steps per segment, or `"auto"`: the fewest stable ones, at least 4.
    pub substeps: Substeps,
    /// Baumgarte stabilisation rate of contact constraints, non-dimensional (1/time unit).
    pub stabilization: f64,
    /// Bound on normalised fibre shortening velocity at the samples.
    pub vbar_max: f64,
    /// Friction coefficient; 0 = unlimited friction.
    pub friction: f64,
    /// Minimum height of swing points, m: what `gaitopt verify` checks on its fine
    /// integration.
    pub clearance: f64,
    /// Extra height the clearance rows of the full problem ask for, m, except in the segment
    /// where a point lifts off or touches down: a margin for the difference between the
    /// problem's RK4 path and the true one, which no sampling of the RK4 path sees.
    pub clearance_margin: f64,
    /// Clearance samples per RK4 sub-step between the nodes: 0 = at the nodes only
    /// (which lets a swing foot dip through the floor between them), 1 = also at every
    /// sub-step boundary, `m` = the boundaries and `m - 1` points inside each sub-step.
    pub clearance_per_substep: usize,
    /// Shortest phase duration, s.
    pub duration_min: f64,
    /// Longest phase duration, s.
    pub duration_max: f64,
    /// Smoothing of non-smooth cost terms.
    pub smoothing: Smoothing,
    /// Prosthesis.
    pub prosthesis: ProsthesisConfig,
    /// Solve strategy.
    pub strategy: StrategyConfig,
    /// Ipopt options.
    pub solver: gaitopt_ipopt::Options,
    /// Written by the solver, not set by hand: the discretisation this config asked for
    /// before the integration refinement ([`crate::refinement`]) replaced `substeps` and
    /// `clearance_per_substep` with finer ones (and `clearance_margin` with a higher one).
    /// Configs are compared ([`problem_without`]) as they were asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refined_from: Option<Discretisation>,
}

/// The RK4 sub-steps of a segment and the clearance samples of each (and the clearance
/// margin, when the refinement raised it).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Discretisation {
    /// `substeps`.
    pub substeps: Substeps,
    /// `clearance_per_substep`.
    pub clearance_per_substep: usize,
    /// `clearance_margin`, m, when the refinement changed it (`None`: it did not).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clearance_margin: Option<f64>,
}

impl Default for Config {
    fn default() -> Self {
        let solver = gaitopt_ipopt::Options {
            tol: 1e-5,
            constr_viol_tol: 1e-7,
            acceptable_tol: 1e-3,
            acceptable_iter: 5,
            acceptable_constr_viol_tol: 1e-7,
            // no bound relaxation: with it, the point Ipopt returns after an
            // acceptable-level stop is moved by ~1e-8 at its active bounds, which broke
            // continuity rows by up to 1.5e-6 (docs/solve.md)
            bound_relax_factor: 0.0,
            max_iter: 3000,
            hessian: gaitopt_ipopt::Hessian::Exact,
            mu_strategy: gaitopt_ipopt::MuStrategy::Adaptive,
            limited_memory_max_history: 6,
            // approximate minimum fill ordering: half the time per iteration of MUMPS's
            // automatic choice on this problem (measured, docs/solve.md)
            raw: vec![(
                "mumps_pivot_order".to_string(),
                gaitopt_ipopt::RawValue::Int(2),
            )],
            ..gaitopt_ipopt::Options::default()
        };
        Self {
            model: PathBuf::from("../models/amputee.toml"),
            lambda: 0.95,
            speed: 1.3,
            cost_model: CostModel::AlexanderMinetti,
            symmetry: false,
            symmetry_angle: 0.05,
            symmetry_rate: 0.05,
            tendon: Tendon::Elastic,
            seeds: 4,
            segments: 6,
            substeps: Substeps::default(),
            stabilization: 4.0,
            vbar_max: 0.95,
            friction: 0.0,
            clearance: 0.0,
            clearance_margin: DEFAULT_CLEARANCE_MARGIN,
            clearance_per_substep: 2,
            duration_min: 0.005,
            duration_max: 0.6,
            smoothing: Smoothing::default(),
            prosthesis: ProsthesisConfig::default(),
            strategy: StrategyConfig::default(),
            solver,
            refined_from: None,
        }
    }
}

/// Splits `key=value`, parsing the value as TOML (a bare word is taken as a string).
fn parse_set(set: &str) -> Result<(Vec<String>, toml::Value), ConfigError> {
    let (k, v) = set.split_once('=').ok_or_else(|| ConfigError::Parse {
        origin: "--set".into(),
        message: format!("'{set}' is not of the form key=value"),
    })?;
    // an old key name (e.g. `prosthesis.r`) sets the setting under its current name
    let path: Vec<String> = gaitopt_results::current_key(k.trim())
        .split('.')
        .map(str::to_string)
        .collect();
    if path.iter().any(String::is_empty) {
        return Err(ConfigError::Parse {
            origin: "--set".into(),
            message: format!("empty key in '{set}'"),
        });
    }
    let v = v.trim();
    let value = toml::from_str::<toml::Table>(&format!("v = {v}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(v.to_string()));
    Ok((path, value))
}

/// Moves the settings a config file writes under an old key name
/// ([`gaitopt_results::RENAMED_KEYS`]) to their current name. A file that writes both names
/// of one setting is refused: which one it means is not clear.
fn rename_old_keys(table: &mut toml::Table, origin: &str) -> Result<(), ConfigError> {
    for (old, new) in gaitopt_results::RENAMED_KEYS {
        let (parent, old_leaf) = gaitopt_results::renamed::split_leaf(old);
        let (_, new_leaf) = gaitopt_results::renamed::split_leaf(new);
        let Some(t) = subtable(table, parent) else {
            continue;
        };
        let Some(value) = t.remove(old_leaf) else {
            continue;
        };
        if t.contains_key(new_leaf) {
            return Err(ConfigError::Parse {
                origin: origin.into(),
                message: format!(
                    "`{old}` is the old name of `{new}`, and both are set: keep `{new}`"
                ),
            });
        }
        t.insert(new_leaf.into(), value);
    }
    Ok(())
}

/// The table at a dotted path (`""` is `table` itself), if every part is a table.
fn subtable<'a>(table: &'a mut toml::Table, dotted: &str) -> Option<&'a mut toml::Table> {
    let mut t = table;
    for part in dotted.split('.').filter(|p| !p.is_empty()) {
        t = t.get_mut(part)?.as_table_mut()?;
    }
    Some(t)
}

/// Reads a config file, applies `--set` overrides and validates it. Relative model paths
/// are resolved against the config file's folder.
pub fn load(path: &Path, sets: &[String]) -> Result<Config, ConfigError> {
    let text = std::fs::read_to_string(path).map_err(|source| ConfigError::Io {
        path: path.display().to_string(),
        source,
    })?;
    let mut table: toml::Table = toml::from_str(&text).map_err(|e| ConfigError::Parse {
        origin: path.display().to_string(),
        message: e.to_string(),
    })?;
    rename_old_keys(&mut table, &path.display().to_string())?;
    for set in sets {
        let (keys, value) = parse_set(set)?;
        let mut t = &mut table;
        for k in &keys[..keys.len() - 1] {
            let entry = t
                .entry(k.clone())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            t = entry.as_table_mut().ok_or_else(|| ConfigError::Parse {
                origin: "--set".into(),
                message: format!("'{k}' is not a table in '{set}'"),
            })?;
        }
        t.insert(keys[keys.len() - 1].clone(), value);
    }
    if let Some(v) = table.get("refined_from") {
        return Err(invalid(
            "refined_from",
            v,
            "not set in a config: gaitopt solve writes it into a refined solution's `problem` (set `substeps` and `clearance_per_substep` instead)",
        ));
    }
    // the solver table overrides gaitopt's solver defaults key by key (not Ipopt's own)
    if let Some(user) = table.remove("solver") {
        let user = user.as_table().cloned().ok_or_else(|| ConfigError::Parse {
            origin: path.display().to_string(),
            message: "`solver` must be a table".into(),
        })?;
        let mut merged =
            toml::Table::try_from(Config::default().solver).map_err(|e| ConfigError::Parse {
                origin: "solver defaults".into(),
                message: e.to_string(),
            })?;
        merged.extend(user);
        table.insert("solver".into(), toml::Value::Table(merged));
    }
    let origin = if sets.is_empty() {
        path.display().to_string()
    } else {
        format!("{} (with --set)", path.display())
    };
    let mut config: Config =
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| ConfigError::Parse {
                origin,
                message: e.to_string(),
            })?;
    let base = path.parent().unwrap_or(Path::new("."));
    if config.model.is_relative() {
        config.model = base.join(&config.model);
    }
    if let Some(motor) = config.prosthesis.limits.motor.as_mut() {
        if motor.is_relative() {
            *motor = base.join(&*motor);
        }
    }
    config.validate()?;
    Ok(config)
}

impl Config {
    /// Loads the model and builds the non-dimensional problem.
    pub fn problem(&self) -> Result<GaitProblem, ConfigError> {
        if !self.model.exists() {
            return Err(invalid(
                "model",
                self.model.display(),
                "an existing model file (e.g. configs/models/amputee.toml)",
            ));
        }
        let model = Model::from_file(&self.model)?;
        let model = if model.actuators().is_empty() {
            model
        } else {
            model.with_prosthesis_mass_factor(self.prosthesis.mass_factor)?
        };
        let units = *model.units();
        let phases = phase_sequence(&model, &PAPER_PHASES)?;
        let prosthesis = match self.prosthesis.kind {
            ProsthesisKind::Robotic => Prosthesis::Robotic,
            // a model without a motor is refused by `GaitProblem::validate`
            ProsthesisKind::Impedance => {
                Prosthesis::Impedance(self.prosthesis.impedance.resolve(&units))
            }
            ProsthesisKind::Passive => {
                let foot = model
                    .legs()
                    .iter()
                    .find(|l| l.prosthesis)
                    .map(|l| l.foot)
                    .ok_or_else(|| {
                        invalid(
                            "prosthesis.kind",
                            "passive",
                            "a model with a prosthetic foot",
                        )
                    })?;
                let inertia = model.segments()[foot].inertia;
                let k = self.prosthesis.stiffness;
                Prosthesis::Passive {
                    stiffness: k,
                    damping: self.prosthesis.damping_factor * 2.0 * (inertia * k).sqrt(),
                }
            }
        };
        let time = units.time();
        let length = units.length;
        let mut problem = GaitProblem {
            phases,
            segments: self.segments,
            substeps: self.substeps.count().unwrap_or(DEFAULT_SUBSTEPS),
            lambda: self.lambda,
            speed: self.speed / units.speed(),
            cost: self.cost_model,
            tendon: self.tendon,
            smoothing: self.smoothing,
            cost_moment_arm: self.prosthesis.cost_moment_arm / length,
            eps: self.prosthesis.eps,
            prosthesis,
            stabilization: Stabilization {
                alpha: self.stabilization,
            },
            vbar_max: self.vbar_max,
            friction: (self.friction > 0.0).then_some(self.friction),
            clearance: self.clearance / length,
            clearance_margin: self.clearance_margin / length,
            clearance_per_substep: self.clearance_per_substep,
            duration_bounds: (self.duration_min / time, self.duration_max / time),
            symmetry: self.symmetry.then_some(Symmetry {
                angle: self.symmetry_angle,
                rate: self.symmetry_rate * time,
            }),
            drive: self.prosthesis.limits.resolve(&units)?,
            model,
        };
        if self.substeps == Substeps::Auto {
            problem.substeps = self.substeps.resolve(problem.fewest_substeps());
            self.strategy.validate_substeps(problem.substeps)?;
        }
        problem.validate()?;
        Ok(problem)
    }
}

#[cfg(test)]
mod tests;
