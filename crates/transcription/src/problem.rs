//! The resolved, validated optimal-control problem that the transcription turns into an NLP.

use gaitopt_costs::{CostModel, Smoothing, Tendon};
use gaitopt_model::{ContactSet, Model, Stabilization};
use thiserror::Error;

/// The paper's contact sequence (Fig. 1B): biological heel, biological toe, prosthesis
/// heel, prosthesis toe; `H`/`T` in contact, `0` not.
pub const PAPER_PHASES: [&str; 8] = [
    "H00T", "HT0T", "HT00", "0T00", "0TH0", "0THT", "00HT", "000T",
];

/// Errors building a problem.
#[derive(Debug, Error)]
pub enum ProblemError {
    /// A model-level failure (bad phase name, ...).
    #[error(transparent)]
    Model(#[from] gaitopt_model::ModelError),
    /// A value outside its allowed range.
    #[error("{field} = {value} is not allowed: {allowed}")]
    Invalid {
        /// Field name as configs spell it.
        field: &'static str,
        /// The rejected value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
}

/// One contact phase of the stride.
#[derive(Clone, Debug)]
pub struct Phase {
    /// Four-letter name, e.g. `HT0T`.
    pub name: String,
    /// Points in contact during the phase.
    pub contacts: ContactSet,
    /// Points that make contact at the start of the phase (an inelastic impact when
    /// non-empty).
    pub new_points: Vec<usize>,
}

impl Phase {
    /// True when the phase starts with a collision.
    pub fn starts_with_impact(&self) -> bool {
        !self.new_points.is_empty()
    }
}

/// Builds the phases of a periodic stride from their names.
pub fn phase_sequence(model: &Model, names: &[&str]) -> Result<Vec<Phase>, ProblemError> {
    if names.len() < 2 {
        return Err(ProblemError::Invalid {
            field: "phases",
            value: format!("{names:?}"),
            allowed: "at least two phases".into(),
        });
    }
    let sets = names
        .iter()
        .map(|n| ContactSet::from_phase_name(model, n))
        .collect::<Result<Vec<_>, _>>()?;
    let phases = (0..names.len())
        .map(|i| {
            let prev = &sets[(i + names.len() - 1) % names.len()];
            let new_points = sets[i]
                .points()
                .iter()
                .copied()
                .filter(|p| !prev.contains(*p))
                .collect();
            Phase {
                name: names[i].to_string(),
                contacts: sets[i].clone(),
                new_points,
            }
        })
        .collect();
    Ok(phases)
}

/// The rule for the cost weight `lambda` (eq. 1), written once for every validator: in
/// `0 ..= 1`, and below 1 with a robotic prosthesis. `Err` holds what is allowed.
pub fn lambda_allowed(lambda: f64, prosthesis: ProsthesisKind) -> Result<(), &'static str> {
    if !(0.0..=1.0).contains(&lambda) {
        return Err("0 <= lambda <= 1");
    }
    if lambda >= 1.0 && prosthesis == ProsthesisKind::Robotic {
        return Err(
            "lambda < 1 with a robotic prosthesis: lambda = 1 makes the motor cost-free and \
             the problem ill-posed (erratic torques, as the paper reports); use e.g. 0.95",
        );
    }
    Ok(())
}

/// How the prosthetic ankle is actuated, without the parameters: what a config's
/// `prosthesis.kind` names and what the lambda rule depends on. [`Prosthesis::kind`] is the
/// one map from an actuation to its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProsthesisKind {
    /// Ideal torque motor.
    Robotic,
    /// Spring-damper.
    Passive,
    /// A motor run by a phase-based impedance law whose parameters are optimised with
    /// the gait ([`crate::impedance`]).
    Impedance,
}

/// How the prosthetic ankle is actuated, with the parameters of its law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Prosthesis {
    /// An ideal torque motor: the torque is a control, bounded by the actuator limit.
    Robotic,
    /// A spring-damper: `tau = -stiffness * ankle - damping * ankle_rate` (non-dimensional).
    Passive {
        /// Stiffness per radian, non-dimensional (`M g l`).
        stiffness: f64,
        /// Damping, non-dimensional.
        damping: f64,
    },
    /// A motor whose torque follows `tau = -K_k (theta - theta0_k) - B_k theta_rate` at
    /// every node, with the parameters of each controller phase `k` decision variables
    /// ([`crate::impedance`]); the bounds on them.
    Impedance(ImpedanceBounds),
}

/// Bounds on the parameters of the impedance law, non-dimensional (torque `M g l`, time
/// `sqrt(l/g)`), each `(lower, upper)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpedanceBounds {
    /// Stiffness `K`, per radian.
    pub stiffness: (f64, f64),
    /// Damping `B`, per radian per time unit.
    pub damping: (f64, f64),
    /// Equilibrium angle `theta0`, rad (held through `K theta_lo <= K theta0 <= K theta_hi`).
    pub equilibrium: (f64, f64),
}

impl Prosthesis {
    /// The kind of this actuation.
    pub fn kind(&self) -> ProsthesisKind {
        match self {
            Prosthesis::Robotic => ProsthesisKind::Robotic,
            Prosthesis::Passive { .. } => ProsthesisKind::Passive,
            Prosthesis::Impedance(_) => ProsthesisKind::Impedance,
        }
    }

    /// Whether the motor torque is a control of the problem (robotic and impedance; the
    /// passive foot's torque follows from its state). The prosthesis cost is then that of
    /// the control torque.
    pub fn torque_is_control(&self) -> bool {
        !matches!(self, Prosthesis::Passive { .. })
    }
}

/// Optional limits on the prosthesis drive, imposed at every node (non-dimensional: torque
/// `M g l`, rate per time unit `sqrt(l/g)`, power `M g^1.5 l^0.5`); `None` = no limit.
/// With a motor and transmission of ratio `n` and efficiency `eta`, the limits at the
/// ankle are the motor's: peak torque `eta n k_t I_peak` and the torque-speed line of its
/// winding at the nominal voltage, `|tau / stall + rate / no_load| <= 1`, with the ankle
/// torque at zero speed `stall = eta n k_t U / R` and the ankle rate at zero torque
/// `no_load = omega_0 / n` (the motoring quadrants; braking is bounded by the peak torque).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveLimits {
    /// `|ankle rate| <= speed`.
    pub speed: Option<f64>,
    /// `|torque x ankle rate| <= power`.
    pub power: Option<f64>,
    /// `|torque| <= peak`.
    pub peak: Option<f64>,
    /// `(stall, no_load)` of the torque-speed line.
    pub line: Option<(f64, f64)>,
}

impl DriveLimits {
    /// Whether any limit is set.
    pub fn any(&self) -> bool {
        self.speed.is_some() || self.power.is_some() || self.peak.is_some() || self.line.is_some()
    }

    /// Each set limit's name and its measure at torque `tau` and ankle rate `w`: the value
    /// that its rows keep within `[-1, 1]`. In the order speed, power, peak torque,
    /// torque-speed line.
    pub fn measures(&self, tau: f64, w: f64) -> impl Iterator<Item = (&'static str, f64)> {
        [
            ("speed", self.speed.map(|v| w / v)),
            ("power", self.power.map(|v| tau * w / v)),
            ("peak torque", self.peak.map(|v| tau / v)),
            (
                "torque-speed line",
                self.line.map(|(stall, no_load)| tau / stall + w / no_load),
            ),
        ]
        .into_iter()
        .filter_map(|(name, m)| m.map(|m| (name, m)))
    }
}

/// Approximate left-right symmetry: joint angles and rates of the first leg during one
/// step within a tolerance of the second leg's one step (half the phases) later.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Symmetry {
    /// Angle tolerance, rad.
    pub angle: f64,
    /// Angular-rate tolerance, non-dimensional (rad per time unit).
    pub rate: f64,
}

/// Everything that defines one gait optimisation, non-dimensional and validated.
#[derive(Clone, Debug)]
pub struct GaitProblem {
    /// The biped.
    pub model: Model,
    /// Contact phases of one stride, in order.
    pub phases: Vec<Phase>,
    /// Shooting segments per phase.
    pub segments: usize,
    /// RK4 steps per segment.
    pub substeps: usize,
    /// Weight of the human cost, `0 <= lambda <= 1` (eq. 1).
    pub lambda: f64,
    /// Average forward speed, non-dimensional.
    pub speed: f64,
    /// Human cost model; the prosthesis cost is its matching one.
    pub cost: CostModel,
    /// Tendon model used for fibre velocities.
    pub tendon: Tendon,
    /// Smoothing of non-smooth cost terms.
    pub smoothing: Smoothing,
    /// The moment arm `r` of eq. 4 (`prosthesis.cost_moment_arm`), non-dimensional.
    pub cost_moment_arm: f64,
    /// Torque-rate weight `eps` of the prosthesis cost (eq. 4).
    pub eps: f64,
    /// Prosthesis actuation.
    pub prosthesis: Prosthesis,
    /// Baumgarte stabilisation of the contact constraints in the integrator.
    pub stabilization: Stabilization,
    /// Bound on normalised fibre shortening velocity at the samples.
    pub vbar_max: f64,
    /// Friction coefficient; `None` = unlimited friction.
    pub friction: Option<f64>,
    /// Minimum height of swing points above the ground, non-dimensional.
    pub clearance: f64,
    /// Extra height asked of swing points away from their lift-off and touchdown,
    /// non-dimensional: a margin for the difference between the RK4 path and the true one.
    /// It does not apply at the samples of the segment in which a point lifts off or
    /// touches down, which start or end on the ground: there the point moves off or onto
    /// the ground with a finite velocity, and asking it to be a margin above the ground
    /// a fraction of a segment later would ask for a large acceleration.
    pub clearance_margin: f64,
    /// Clearance samples per RK4 sub-step between the nodes: 0 = at the nodes only (a
    /// swing toe may dip through the floor between them), 1 = also at every sub-step
    /// boundary, `m` = the boundaries and `m - 1` points inside every sub-step (on RK4's
    /// Hermite dense output).
    pub clearance_per_substep: usize,
    /// Bounds on each phase duration, non-dimensional.
    pub duration_bounds: (f64, f64),
    /// Optional approximate symmetry constraint.
    pub symmetry: Option<Symmetry>,
    /// Optional limits on the prosthesis drive.
    pub drive: DriveLimits,
}

/// The largest `|lambda_fast| h` allowed to the RK4 integrator (its stability limit on the
/// real axis is about 2.785).
const STABLE_RK4_STEP: f64 = 2.5;

impl GaitProblem {
    /// The fastest rate of the passive spring-damper foot about its ankle (1 / time unit;
    /// 0 without a passive prosthesis).
    fn fastest_foot_rate(&self) -> f64 {
        let Prosthesis::Passive { stiffness, damping } = self.prosthesis else {
            return 0.0;
        };
        let inertia = self
            .model
            .segments()
            .iter()
            .find(|s| s.prosthesis)
            .map_or(f64::INFINITY, |s| s.inertia);
        let disc = damping * damping - 4.0 * inertia * stiffness;
        if disc > 0.0 {
            (damping + disc.sqrt()) / (2.0 * inertia)
        } else {
            (stiffness / inertia).sqrt()
        }
    }

    /// The fewest RK4 sub-steps per segment that keep the integration stable: explicit RK4
    /// is stable only for `|lambda_fast| h` below about 2.7, and the check keeps 2.5 with
    /// `h` from the longest phase `duration_bounds.1`. 1 unless the prosthesis is passive
    /// (the light, stiff spring-damper foot).
    pub fn fewest_substeps(&self) -> usize {
        let fast = self.fastest_foot_rate();
        if fast == 0.0 || self.segments == 0 {
            return 1;
        }
        let needed = self.duration_bounds.1 * fast / (STABLE_RK4_STEP * self.segments as f64);
        if needed.is_finite() {
            (needed.ceil() as usize).max(1)
        } else {
            usize::MAX
        }
    }

    /// Checks the ranges that the transcription relies on.
    // `!(x > a)` also rejects NaN, which `x <= a` would let through
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    pub fn validate(&self) -> Result<(), ProblemError> {
        let bad = |field: &'static str, value: f64, allowed: &str| {
            Err(ProblemError::Invalid {
                field,
                value: value.to_string(),
                allowed: allowed.into(),
            })
        };
        if let Err(allowed) = lambda_allowed(self.lambda, self.prosthesis.kind()) {
            return bad("lambda", self.lambda, allowed);
        }
        if !(self.speed > 0.0 && self.speed.is_finite()) {
            return bad("speed", self.speed, "a positive speed");
        }
        if self.segments == 0 {
            return bad("segments", 0.0, "at least 1 segment per phase");
        }
        if self.substeps == 0 {
            return bad("substeps", 0.0, "at least 1 sub-step per segment");
        }
        if !(self.cost_moment_arm > 0.0) {
            return bad(
                "prosthesis.cost_moment_arm",
                self.cost_moment_arm,
                "a positive length",
            );
        }
        if !(self.vbar_max > 0.0 && self.vbar_max < 1.0) {
            return bad("vbar_max", self.vbar_max, "0 < vbar_max < 1");
        }
        let (lo, hi) = self.duration_bounds;
        if !(lo > 0.0 && hi > lo) {
            return bad("duration_min", lo, "0 < duration_min < duration_max");
        }
        if let Some(mu) = self.friction {
            if !(mu > 0.0) {
                return bad("friction", mu, "a positive coefficient, or none");
            }
        }
        let fewest = self.fewest_substeps();
        if self.substeps < fewest {
            return bad(
                "substeps",
                self.substeps as f64,
                &format!(
                    "at least {fewest} sub-steps with this passive prosthesis and {} segments \
                     (or `substeps = \"auto\"`): its spring-damper foot (fastest rate {:.0} per \
                     time unit) makes the explicit RK4 integrator unstable with longer steps",
                    self.segments,
                    self.fastest_foot_rate()
                ),
            );
        }
        if self.drive.any() && self.prosthesis.kind() == ProsthesisKind::Passive {
            return Err(ProblemError::Invalid {
                field: "prosthesis.limits",
                value: "set".into(),
                allowed: "drive limits only with a motor (prosthesis.kind = \"robotic\" or \
                          \"impedance\")"
                    .into(),
            });
        }
        if let Prosthesis::Impedance(b) = self.prosthesis {
            for (field, (lo, hi)) in [
                ("prosthesis.impedance.stiffness", b.stiffness),
                ("prosthesis.impedance.damping", b.damping),
                ("prosthesis.impedance.equilibrium", b.equilibrium),
            ] {
                if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                    return Err(ProblemError::Invalid {
                        field,
                        value: format!("[{lo}, {hi}]"),
                        allowed: "[lower, upper], finite, lower <= upper".into(),
                    });
                }
            }
            if b.stiffness.0 < 0.0 {
                return bad(
                    "prosthesis.impedance.stiffness (lower bound)",
                    b.stiffness.0,
                    "a stiffness >= 0: the law's equilibrium is bounded through K theta0, \
                     whose bounds keep their direction only for K >= 0",
                );
            }
            if self.model.actuators().len() != 1 {
                return Err(ProblemError::Invalid {
                    field: "prosthesis.kind",
                    value: "\"impedance\"".into(),
                    allowed: "a model with one prosthesis actuator".into(),
                });
            }
        }
        let d = &self.drive;
        for (field, v) in [
            ("prosthesis.limits.speed", d.speed),
            ("prosthesis.limits.power", d.power),
            ("prosthesis.limits (peak torque)", d.peak),
            ("prosthesis.limits (stall torque)", d.line.map(|l| l.0)),
            ("prosthesis.limits (no-load speed)", d.line.map(|l| l.1)),
        ] {
            if let Some(v) = v {
                if !(v > 0.0 && v.is_finite()) {
                    return bad(field, v, "a positive, finite limit");
                }
            }
        }
        if self.model.actuators().is_empty() && self.lambda < 1.0 {
            // A model without a prosthesis (non-amputee) has no prosthesis cost: lambda only
            // rescales the objective. Accept it.
        }
        Ok(())
    }

    /// The decision-variable layout of this problem.
    pub fn layout(&self) -> crate::Layout {
        crate::Layout {
            phases: self.phases.len(),
            segments: self.segments,
            nx: self.nx(),
            nu: self.nu(),
            params: crate::impedance::n_params(self),
        }
    }

    /// Number of controls (muscle forces then actuator torques).
    pub fn nu(&self) -> usize {
        self.model.n_controls()
    }

    /// State size.
    pub fn nx(&self) -> usize {
        2 * self.model.nq()
    }

    /// Physical value of each scaled control: muscles by `F_iso`, actuators by their
    /// torque limit, so every scaled control lies in `[0, 1]` or `[-1, 1]`.
    pub fn control_scales(&self) -> Vec<f64> {
        self.model
            .muscles()
            .iter()
            .map(|m| m.f_iso)
            .chain(self.model.actuators().iter().map(|a| a.torque_limit))
            .collect()
    }
}
