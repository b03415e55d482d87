//! `solution.json`, format `gaitopt-solution/1`: the solver's outcome, the resolved
//! problem, the model's numbers, the summary, the dense samples, the decision vector and
//! its multipliers.
//!
//! Every field is written. On reading, a field that an older file lacks takes its
//! default: an empty list or map, `None`, or NaN for a number (written back as `null`,
//! which is also how a non-finite number is written).

use crate::io::{check_format, to_pretty_json, write_atomic};
use crate::ResultsError;
use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The `format` word of `solution.json`.
pub const FORMAT: &str = "gaitopt-solution/1";

/// A number that reads `null` (a non-finite number) or absence as NaN.
fn nan() -> f64 {
    f64::NAN
}

fn nullable<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The whole `solution.json`.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct SolutionFile {
    /// Always [`FORMAT`] when written.
    pub format: Option<String>,
    /// The solver's outcome.
    pub status: Status,
    /// The resolved configuration (the solver's `Config`, free-form here).
    pub problem: serde_json::Value,
    /// Base units.
    pub units: Units,
    /// Leg names, e.g. `["bio", "pros"]`.
    pub legs: Vec<String>,
    /// Coordinate names in `q` order.
    pub coordinates: Vec<String>,
    /// The model's segments.
    pub segments: Vec<Segment>,
    /// The model's muscles.
    pub muscles: Vec<Muscle>,
    /// Contact phases in order.
    pub phases: Vec<Phase>,
    /// Summary quantities (non-dimensional).
    pub summary: Summary,
    /// The dense trajectory.
    pub samples: Samples,
    /// Sizes of the decision vector's blocks (`None` in older files).
    pub layout: Option<Layout>,
    /// The solution point.
    pub decision_vector: Vec<f64>,
    /// The best seed's multipliers (`None`: the solver returned none, or older file).
    pub multipliers: Option<MultiplierRecord>,
}

impl SolutionFile {
    /// Reads a solution file, checking its format.
    pub fn read(path: &Path) -> Result<Self, ResultsError> {
        let doc: Self = crate::read(path)?;
        check_format(&doc.format, FORMAT, path)?;
        Ok(doc)
    }

    /// The text of the file (pretty JSON, keys sorted, no final newline).
    pub fn to_text(&self) -> String {
        to_pretty_json(self)
    }

    /// Writes the file atomically.
    pub fn write(&self, path: &Path) -> Result<(), ResultsError> {
        write_atomic(path, self.to_text().as_bytes())
    }

    /// The RK4 sub-steps of a refined solution (its `problem` records what was asked for
    /// before in `refined_from`); `None`: solved at the problem's own.
    pub fn refined_substeps(&self) -> Option<u64> {
        self.problem
            .get("refined_from")
            .filter(|v| v.is_object())
            .and_then(|_| self.problem.get("substeps")?.as_u64())
    }
}

/// `status`: how the solve went.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Status {
    /// The NLP solver's status word of the best seed.
    pub solver_status: String,
    /// Solver success and constraint violation within tolerance.
    pub converged: bool,
    /// Iterations of the best seed.
    pub iterations: Option<u64>,
    /// Largest absolute constraint violation of the stored point.
    pub constraint_violation: Option<f64>,
    /// The kind of the worst constraint (`variable_bound` when a bound is worst).
    pub worst_constraint: String,
    /// Seeds tried (with and without a result).
    pub seeds_tried: Option<u64>,
    /// Seeds whose worker left no result.
    pub seeds_without_result: Vec<u32>,
    /// Seeds that reached the best objective.
    pub seeds_reaching_best: Option<u64>,
    /// Starts of the guess family screened before refining.
    pub starts_screened: u64,
    /// Number of distinct optima among the seeds.
    pub distinct_optima: u64,
    /// The distinct optima, best first.
    pub optima: Vec<OptimumRecord>,
    /// Wall time of the whole solve, s.
    pub wall_seconds: Option<f64>,
    /// Every seed with a result.
    pub seeds: Vec<SeedRecord>,
    /// The integration refinement, when the best seed's solution failed the integration
    /// checks of `gaitopt verify` and was solved once more with finer sub-steps (`None`:
    /// it passed them, or refinement is off). When the refinement converged, the stored
    /// point, summary and samples are its own, the best seed ends at its point, and every
    /// seed's costs are evaluated in the refined problem; otherwise the file is the search's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refinement: Option<RefinementRecord>,
}

/// The integration refinement of a solve (`status.refinement`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct RefinementRecord {
    /// The checks the search's best solution failed, as `gaitopt verify` words them.
    pub failed: Vec<String>,
    /// RK4 sub-steps per segment before and after.
    pub substeps: [u64; 2],
    /// Clearance samples per sub-step before and after (the samples per segment kept when
    /// the counts allow it).
    pub clearance_per_substep: [u64; 2],
    /// The clearance margin before and after, m, when the refinement raised it (a swing
    /// point dipped below the floor between the clearance samples); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clearance_margin: Option<[f64; 2]>,
    /// Objective of the search's best solution and of the refined one (`None`: not finite).
    pub objective: [Option<f64>; 2],
    /// The refined solve's status word.
    pub status: String,
    /// Whether the refined solve converged (if not, the stored point is the search's).
    pub converged: bool,
    /// Its iterations.
    pub iterations: u64,
    /// Its wall time, s.
    pub wall_seconds: f64,
    /// Whether the refined solution passes the integration checks.
    pub passed: bool,
}

/// One distinct optimum: its best seed's numbers and every seed that reached it.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct OptimumRecord {
    /// Objective of its best seed.
    pub objective: Option<f64>,
    /// Human cost rate.
    pub human_cost_rate: Option<f64>,
    /// Prosthesis cost rate.
    pub prosthesis_cost_rate: Option<f64>,
    /// Gait signature.
    pub signature: Option<Signature>,
    /// The seeds that reached it.
    pub seeds: Vec<u32>,
}

/// A gait's signature: what tells two optima apart.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Signature {
    /// Stride period.
    pub stride_time: f64,
    /// Stance fraction per leg.
    pub duty_factor: Vec<f64>,
    /// Largest absolute prosthesis torque.
    pub peak_torque: f64,
}

/// One seed's result (`status.seeds[]`).
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct SeedRecord {
    /// Seed number.
    pub seed: u32,
    /// Where it started.
    pub origin: Option<SeedOrigin>,
    /// The solver's status word.
    pub status: String,
    /// Converged.
    pub converged: bool,
    /// Objective (`None`: not finite).
    pub objective: Option<f64>,
    /// Constraint violation (`None`: not finite).
    pub constraint_violation: Option<f64>,
    /// Human cost rate (`None`: not finite).
    pub human_cost_rate: Option<f64>,
    /// Prosthesis cost rate (`None`: not finite).
    pub prosthesis_cost_rate: Option<f64>,
    /// Gait signature (`None` without a point).
    pub signature: Option<Signature>,
    /// The screening solve it was refined from (`None`: not screened).
    pub screened: Option<ScreenRecord>,
    /// Iterations.
    pub iterations: u64,
    /// Wall time, s.
    pub wall_seconds: f64,
}

/// Where a seed started.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum SeedOrigin {
    /// A member of the guess family with these parameters.
    Guess {
        /// Member number (0 = the original built-in guess).
        member: u32,
        /// Stride period of the guess.
        stride_time: f64,
        /// Stance height of the guess.
        stance_height: f64,
        /// Duty factors of the guess.
        duty: [f64; 2],
        /// Trunk lean of the guess.
        lean: f64,
    },
    /// An `--init` file, perturbed by perturbation number `perturbation` (0 = as read).
    Init {
        /// The file.
        file: String,
        /// Random perturbation number (0 = none).
        perturbation: u32,
    },
}

/// A seed's screening solve.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct ScreenRecord {
    /// The solver's status word.
    pub status: String,
    /// Objective (`None`: not finite).
    pub objective: Option<f64>,
    /// Constraint violation (`None`: not finite).
    pub constraint_violation: Option<f64>,
    /// Iterations.
    pub iterations: u64,
}

/// `units`: the base units of the non-dimensional numbers (body mass `M`, leg length
/// `l`, gravity `g`), and the SI size of one non-dimensional unit of each quantity the
/// results report.
///
/// A file that lacks `units`, or one of its fields, reads NaN there (the default); a
/// reader that needs SI numbers from such a file chooses its fallback, e.g.
/// [`Units::PAPER_SUBJECT`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Units {
    /// Body mass `M`, kg.
    pub mass_kg: f64,
    /// Leg length `l`, m.
    pub length_m: f64,
    /// Gravity `g`, m/s².
    pub gravity_m_s2: f64,
}

impl Default for Units {
    /// NaN everywhere: not known.
    fn default() -> Self {
        Self {
            mass_kg: f64::NAN,
            length_m: f64::NAN,
            gravity_m_s2: f64::NAN,
        }
    }
}

impl Units {
    /// The paper's subject: 73.917 kg, 0.9538 m, 9.81 m/s².
    pub const PAPER_SUBJECT: Units = Units {
        mass_kg: 73.917,
        length_m: 0.9538,
        gravity_m_s2: 9.81,
    };

    /// Which base unit is missing (NaN, as a file without it reads), by its field name.
    pub fn missing_field(&self) -> Option<&'static str> {
        [
            ("mass_kg", self.mass_kg),
            ("length_m", self.length_m),
            ("gravity_m_s2", self.gravity_m_s2),
        ]
        .into_iter()
        .find(|(_, v)| v.is_nan())
        .map(|(name, _)| name)
    }

    /// Time unit `sqrt(l / g)`, s.
    pub fn time_s(&self) -> f64 {
        (self.length_m / self.gravity_m_s2).sqrt()
    }
    /// Force unit `M g`, N.
    pub fn force_n(&self) -> f64 {
        self.mass_kg * self.gravity_m_s2
    }
    /// Torque unit `M g l`, N m.
    pub fn torque_nm(&self) -> f64 {
        self.force_n() * self.length_m
    }
    /// Energy unit `M g l`, J.
    pub fn energy_j(&self) -> f64 {
        self.torque_nm()
    }
    /// Power unit `M g^1.5 l^0.5`, W.
    pub fn power_w(&self) -> f64 {
        self.mass_kg * self.power_w_per_kg()
    }
    /// Power per body mass `g^1.5 l^0.5`, W/kg (about 30.01 for the paper's subject).
    pub fn power_w_per_kg(&self) -> f64 {
        self.gravity_m_s2.powf(1.5) * self.length_m.sqrt()
    }
    /// Speed unit `sqrt(g l)`, m/s.
    pub fn speed_m_s(&self) -> f64 {
        (self.gravity_m_s2 * self.length_m).sqrt()
    }
}

/// One segment of the model.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Segment {
    /// Name.
    pub name: String,
    /// Mass.
    pub mass: f64,
    /// Moment of inertia about its centre of mass.
    pub inertia: f64,
    /// Centre of mass in the segment frame.
    pub com: [f64; 2],
    /// Length.
    pub length: f64,
}

/// One muscle of the model.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Muscle {
    /// Name.
    pub name: String,
    /// Its leg's name.
    pub leg: String,
    /// Isometric force.
    pub f_iso: f64,
    /// Largest shortening velocity.
    pub v_max: f64,
    /// Tendon stiffness.
    pub k_tendon: f64,
    /// Moment arms about its leg's joints.
    pub moment_arm: MomentArms,
}

/// A muscle's moment arms.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct MomentArms {
    /// About the hip.
    pub hip: f64,
    /// About the knee.
    pub knee: f64,
    /// About the ankle.
    pub ankle: f64,
}

/// One contact phase.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Phase {
    /// Four-letter contact code, e.g. `H00T`.
    pub name: String,
    /// Start time.
    pub start: f64,
    /// Duration.
    pub duration: f64,
}

/// `summary`: the solution's numbers (non-dimensional). A number an older file lacks
/// reads as NaN and is written as `null`.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Summary {
    /// Stride period.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub stride_time: f64,
    /// Distance covered in one stride.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub stride_length: f64,
    /// Average speed.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub speed: f64,
    /// Human (metabolic) cost per time.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub human_cost_rate: f64,
    /// Prosthesis cost per time.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub prosthesis_cost_rate: f64,
    /// Weighted total cost per time (the objective over the stride time).
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub total_cost_rate: f64,
    /// The objective's weights.
    pub objective_weights: ObjectiveWeights,
    /// Stance fraction per leg.
    pub duty_factor: BTreeMap<String, f64>,
    /// Share of the human cost per muscle (sums to 1).
    pub muscle_cost_share: BTreeMap<String, f64>,
    /// Share of the human cost of the muscles crossing each leg's ankle.
    pub ankle_muscle_cost_share: BTreeMap<String, f64>,
    /// Prosthesis torque, power and work.
    pub prosthesis: ProsthesisSummary,
    /// Swing clearance per leg (empty in files written before it existed).
    pub swing_clearance: BTreeMap<String, FootClearance>,
    /// The optimised impedance law (`prosthesis.kind = "impedance"` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impedance: Option<ImpedanceSummary>,
}

/// `summary.impedance`: the law `tau = -K (theta - theta0) - B theta_rate` of an impedance
/// prosthesis, one set of parameters per controller phase.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct ImpedanceSummary {
    /// One law per controller phase, in parameter order (heel contact, flat foot, toe
    /// contact, swing; the ones the contact sequence has).
    pub phases: Vec<ImpedancePhase>,
    /// RMS over the stride (time-weighted) of the law's torque at the dense samples'
    /// states minus the torque applied there, N m: the law holds at the nodes, and the
    /// torque is interpolated between them.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub between_nodes_rms_nm: f64,
    /// Largest absolute such difference, N m.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub between_nodes_max_nm: f64,
    /// The RMS without the last segment before each switch of controller phase, N m: the
    /// law switches at the gait event, while the applied torque, continuous, ramps into
    /// the next phase's law over that segment.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub away_from_switches_rms_nm: f64,
    /// Largest absolute difference there, N m.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub away_from_switches_max_nm: f64,
}

impl Default for ImpedanceSummary {
    fn default() -> Self {
        Self {
            phases: Vec::new(),
            between_nodes_rms_nm: nan(),
            between_nodes_max_nm: nan(),
            away_from_switches_rms_nm: nan(),
            away_from_switches_max_nm: nan(),
        }
    }
}

/// One controller phase of [`ImpedanceSummary`].
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct ImpedancePhase {
    /// Contact code of the prosthetic foot (`H0`, `HT`, `0T`, `00`).
    pub code: String,
    /// Its name (`heel contact`, `flat foot`, `toe contact`, `swing`).
    pub name: String,
    /// The solution's contact phases it covers.
    pub solution_phases: Vec<String>,
    /// Stiffness `K`, `M g l` per rad.
    pub stiffness: f64,
    /// `K theta0`, `M g l`.
    pub offset: f64,
    /// Damping `B`, `M g l` per rad per time unit.
    pub damping: f64,
    /// Stiffness, N m/rad.
    pub stiffness_nm_per_rad: f64,
    /// Damping, N m s/rad.
    pub damping_nm_s_per_rad: f64,
    /// Equilibrium angle `theta0`, rad (`None` when `K` is 0).
    pub equilibrium_rad: Option<f64>,
    /// The same in degrees.
    pub equilibrium_deg: Option<f64>,
}

impl Default for Summary {
    fn default() -> Self {
        Self {
            stride_time: nan(),
            stride_length: nan(),
            speed: nan(),
            human_cost_rate: nan(),
            prosthesis_cost_rate: nan(),
            total_cost_rate: nan(),
            objective_weights: ObjectiveWeights::default(),
            duty_factor: BTreeMap::new(),
            muscle_cost_share: BTreeMap::new(),
            ankle_muscle_cost_share: BTreeMap::new(),
            prosthesis: ProsthesisSummary::default(),
            swing_clearance: BTreeMap::new(),
            impedance: None,
        }
    }
}

/// `summary.objective_weights`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct ObjectiveWeights {
    /// Weight of the human cost.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub human: f64,
    /// Weight of the prosthesis cost.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub prosthesis: f64,
}

impl Default for ObjectiveWeights {
    fn default() -> Self {
        Self {
            human: nan(),
            prosthesis: nan(),
        }
    }
}

/// `summary.prosthesis` (zeros without a prosthesis).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct ProsthesisSummary {
    /// Largest absolute torque, `M g l`.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub peak_torque: f64,
    /// Largest absolute power, `M g^1.5 l^0.5`.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub peak_power: f64,
    /// Positive work over a stride, `M g l`.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub positive_work: f64,
    /// Negative work over a stride (a positive number), `M g l`.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub negative_work: f64,
    /// Net work over a stride, `M g l`.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub net_work: f64,
}

impl Default for ProsthesisSummary {
    fn default() -> Self {
        Self {
            peak_torque: nan(),
            peak_power: nan(),
            positive_work: nan(),
            negative_work: nan(),
            net_work: nan(),
        }
    }
}

/// One foot's swing clearance, from a fine re-integration of the solution.
#[derive(Clone, Debug, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct FootClearance {
    /// Lowest height of the foot's heel or toe while out of contact (negative: below the
    /// floor).
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub lowest: f64,
    /// The same in mm.
    #[serde(deserialize_with = "nullable")]
    #[schemars(with = "Option<f64>")]
    pub lowest_mm: f64,
    /// The point where it occurs.
    pub lowest_point: String,
    /// The phase where it occurs.
    pub lowest_phase: String,
    /// Minimum toe clearance of mid-swing (`None`: no mid-swing).
    pub mid_swing_toe: Option<f64>,
    /// The same in mm.
    pub mid_swing_toe_mm: Option<f64>,
}

impl Default for FootClearance {
    fn default() -> Self {
        Self {
            lowest: nan(),
            lowest_mm: nan(),
            lowest_point: String::new(),
            lowest_phase: String::new(),
            mid_swing_toe: None,
            mid_swing_toe_mm: None,
        }
    }
}

/// `samples`: the dense trajectory, one entry per sample. `t` and `q` are required
/// (every solution file has them); a missing `samples` section reads as empty.
#[derive(Clone, Debug, Default, Serialize, Deserialize, JsonSchema)]
pub struct Samples {
    /// Times, non-decreasing (a time repeats at impacts and interior nodes).
    pub t: Vec<f64>,
    /// Phase index.
    #[serde(default)]
    pub phase: Vec<usize>,
    /// Generalised coordinates, in `coordinates` order.
    pub q: Vec<Vec<f64>>,
    /// Generalised velocities.
    #[serde(default)]
    pub qdot: Vec<Vec<f64>>,
    /// Muscle forces, in `muscles` order.
    #[serde(default)]
    pub muscle_force: Vec<Vec<f64>>,
    /// Activations.
    #[serde(default)]
    pub activation: Vec<Vec<f64>>,
    /// Fibre velocities (shortening positive).
    #[serde(default)]
    pub fibre_velocity: Vec<Vec<f64>>,
    /// Prosthesis torque (CCW on the prosthetic foot; 0 without a prosthesis).
    #[serde(default)]
    pub prosthesis_torque: Vec<f64>,
    /// Ground-frame `[x, y, vx, vy]` of named points.
    #[serde(default)]
    pub points: BTreeMap<String, Vec<[f64; 4]>>,
    /// Ground reaction `[fx, fy]` per contact point (`heel_bio`, ...).
    #[serde(default)]
    pub contact_force: BTreeMap<String, Vec<[f64; 2]>>,
}

/// `layout`: sizes of the decision vector's blocks.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize, JsonSchema)]
#[serde(default)]
pub struct Layout {
    /// Phases.
    pub phases: usize,
    /// Segments per phase.
    pub segments: usize,
    /// States per node.
    pub nx: usize,
    /// Controls per node.
    pub nu: usize,
    /// Parameters after the nodes (the impedance law's `K`, `K theta0`, `B` per controller
    /// phase); absent when there are none.
    #[serde(skip_serializing_if = "is_zero")]
    pub params: usize,
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// `multipliers`: the best seed's multipliers, for warm starts.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct MultiplierRecord {
    /// Of the constraints.
    pub constraints: Vec<f64>,
    /// Of the lower bounds.
    pub lower_bounds: Vec<f64>,
    /// Of the upper bounds.
    pub upper_bounds: Vec<f64>,
}

#[cfg(test)]
mod tests;
