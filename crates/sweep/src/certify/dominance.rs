//! The dominance check: job `i` is beaten by the solution of job `j` when `j`'s cost
//! rates, weighed with `i`'s own weights, undercut `i`'s objective:
//! `lambda_i h_j + (1 - lambda_i) p_j < J_i` (by more than a relative margin), for jobs of
//! one decision space, or a solution of a more constrained problem against a job of the
//! less constrained one: a symmetric solution against a free job, an impedance-controlled
//! prosthesis's solution against the ideal-torque (robotic) job of the same config.
//!
//! Solutions are compared in the integration they share. A job whose solution was
//! refined (`status.refinement`: solved again with finer RK4 sub-steps because the
//! search's solution failed `verify`'s integration checks) is compared with an unrefined
//! solution by its objective before the refinement, at the sub-steps the two were both
//! solved with. The refined objective is dearer by what the coarser integration let the
//! optimiser gain (4-6% along Fig. S3's force-squared front), so against it an unrefined
//! neighbour looked better where at equal sub-steps it was not: in all.sh at eeb4348,
//! lambda 0.4-0.6 of that front were "beaten" by 0.7's unrefined solution, and each
//! re-solve from it slid back to the job's own 4-sub-step optimum (0.05876 against
//! 0.05880 at lambda 0.4) before the refinement took it up again.

use super::*;

/// A converged solution as the dominance check sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Job name.
    pub job: String,
    /// The job's config without the solve settings and `lambda` ([`decision_space`]).
    pub space: Value,
    /// [`Point::space`] without the symmetry settings.
    pub free_space: Value,
    /// Whether the solution satisfies the symmetry constraint.
    pub symmetric: bool,
    /// [`Point::free_space`] without the prosthesis's kind and impedance bounds, for a
    /// motor (`robotic` or `impedance`; `None` otherwise): an impedance solution is a
    /// torque profile the ideal motor can apply too.
    pub motor_space: Option<Value>,
    /// Whether the solution's torque follows an impedance law (`prosthesis.kind =
    /// "impedance"`).
    pub impedance: bool,
    /// Weights of the human and the prosthesis cost rate in its objective.
    pub weights: (f64, f64),
    /// Human cost rate.
    pub human: f64,
    /// Prosthesis cost rate.
    pub prosthesis: f64,
    /// Its own objective.
    pub objective: f64,
    /// For a refined solution, its objective before the refinement (the search's, at the
    /// sub-steps the config asks for); `None` for an unrefined one, or a refined one
    /// without that record (a solve that started at the refined sub-steps).
    pub unrefined_objective: Option<f64>,
    /// The sub-steps it was refined to ([`SolutionFile::refined_substeps`]); `None`:
    /// solved at the sub-steps its config asks for.
    pub refined_substeps: Option<u64>,
    /// The clearance margin its problem was solved with (`problem.clearance_margin`; a
    /// refinement may have raised it), m.
    pub clearance_margin: Option<f64>,
}

/// The decision-space key of a resolved config: equal keys, equal problems apart from
/// the objective's weights.
pub fn decision_space(problem: &Value) -> Value {
    problem_without(problem, &SOLVE_KEYS)
}

/// The problem family of a resolved config: the config without the solve settings,
/// `lambda`, the symmetry settings and the prosthesis's kind and impedance bounds. Jobs
/// of different families are never compared ([`beats`]); jobs of one family may be.
pub fn family(problem: &Value) -> Value {
    without_kind(free_space(problem))
}

/// The distinct problem families of `problems` ([`family`]), in order of appearance.
pub fn families(problems: &[Value]) -> Vec<Value> {
    let mut out: Vec<Value> = Vec::new();
    for f in problems.iter().map(family) {
        if !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

/// [`decision_space`] without the symmetry settings as well.
fn free_space(problem: &Value) -> Value {
    let mut keys = SOLVE_KEYS.to_vec();
    keys.extend(SYMMETRY_KEYS);
    problem_without(problem, &keys)
}

/// `v` without the prosthesis's kind and impedance bounds.
fn without_kind(mut v: Value) -> Value {
    if let Some(p) = v.get_mut("prosthesis").and_then(Value::as_object_mut) {
        p.remove("kind");
        p.remove("impedance");
    }
    v
}

impl Point {
    /// The point of the solution `doc` of a job whose resolved config is `problem`
    /// (`None` when the summary lacks the cost rates).
    pub fn new(job: &str, problem: &Value, doc: &SolutionFile) -> Option<Point> {
        let s = &doc.summary;
        let known = |v: f64| v.is_finite().then_some(v);
        let human = known(s.human_cost_rate)?;
        let prosthesis = known(s.prosthesis_cost_rate)?;
        let w = &s.objective_weights;
        let weights = match (known(w.human), known(w.prosthesis)) {
            (Some(h), Some(p)) => (h, p),
            _ if problem["prosthesis"]["kind"] == "passive" => (1.0, 0.0),
            _ => {
                let l = problem["lambda"].as_f64()?;
                (l, 1.0 - l)
            }
        };
        let objective =
            known(s.total_cost_rate).unwrap_or(weights.0 * human + weights.1 * prosthesis);
        let refined_substeps = doc.refined_substeps();
        let unrefined_objective = doc
            .status
            .refinement
            .as_ref()
            .filter(|r| refined_substeps.is_some() && r.converged)
            .and_then(|r| r.objective[0])
            .and_then(known);
        let free_space = free_space(problem);
        let kind = problem["prosthesis"]["kind"].as_str().unwrap_or("robotic");
        let motor_space =
            matches!(kind, "robotic" | "impedance").then(|| without_kind(free_space.clone()));
        Some(Point {
            job: job.to_string(),
            space: decision_space(problem),
            free_space,
            motor_space,
            impedance: kind == "impedance",
            symmetric: problem["symmetry"] == true,
            weights,
            human,
            prosthesis,
            objective,
            unrefined_objective,
            refined_substeps,
            clearance_margin: doc.problem.get("clearance_margin").and_then(Value::as_f64),
        })
    }

    /// Whether this solution and `other` were solved with the same RK4 sub-steps (both
    /// refined to the same, or neither) and clearance margin. When they were not, neither
    /// is a feasible point of the other's problem, and a solution that beats a job is a
    /// claim that a re-solve from it tests ([`refuted`]).
    pub fn shares_integration(&self, other: &Point) -> bool {
        self.refined_substeps == other.refined_substeps
            && self.clearance_margin == other.clearance_margin
    }

    /// This solution's objective under `weights`.
    pub fn under(&self, weights: (f64, f64)) -> f64 {
        weights.0 * self.human + weights.1 * self.prosthesis
    }
}

/// By how much solution `j` beats job `i` under i's weights: `Some(J_i - value)` when it
/// does (by more than `margin |J_i|`), `None` when it does not or the two are not
/// comparable (other decision spaces, a free solution against a symmetric job, the same
/// job). `J_i` is i's objective at the sub-steps both were solved with: before its
/// refinement when i was refined and j was not.
pub fn beats(i: &Point, j: &Point, margin: f64) -> Option<f64> {
    if i.job == j.job {
        return None;
    }
    // j's problem is i's with more constraints: its solutions are feasible for i
    let restricts = (!i.symmetric || j.symmetric)
        && (!i.impedance || j.impedance)
        && i.motor_space.is_some()
        && i.motor_space == j.motor_space;
    let comparable = i.space == j.space
        || (!i.symmetric && j.symmetric && i.free_space == j.free_space)
        || restricts;
    if !comparable {
        return None;
    }
    // at the sub-steps both were solved with
    let own = match i.unrefined_objective {
        Some(coarse) if j.refined_substeps.is_none() => coarse,
        _ => i.objective,
    };
    let gain = own - j.under(i.weights);
    (gain > margin * own.abs()).then_some(gain)
}

/// Whether the claim of solution `j` to beat the job with certification record `record`,
/// solved with other sub-steps than `j` ([`Point::shares_integration`]), was tested and
/// failed: a re-solve of the job from `j`'s solution (with `j`'s costs of now) converged,
/// and the job's current objective is at or below where it ended (a job keeps the lower
/// of its solutions). The job's mark then counts `j` no more: `j` is not a point of the
/// job's problem, and that problem, solved from it, went no lower. Along Fig. S3's
/// force-squared front in all.sh at eeb4348, the refined jobs at lambda 0.5 and 0.6,
/// re-solved at 8 sub-steps from their refined neighbour, came out 0.65% lower, and then
/// seemed beaten by lambda 0.7's 4-sub-step solution, from which each had been re-solved
/// at its own sub-steps before and ended at its own objective.
pub fn refuted(record: &CertifyRecord, j: &Point) -> bool {
    attempts_from(record, &j.job, (j.human, j.prosthesis)).any(|a| a.converged)
}

/// For each point, the points that beat it, best first: `(index, gain)`.
pub fn beaten_by(points: &[Point], margin: f64) -> Vec<Vec<(usize, f64)>> {
    points
        .iter()
        .map(|i| {
            let mut by: Vec<(usize, f64)> = points
                .iter()
                .enumerate()
                .filter_map(|(k, j)| beats(i, j, margin).map(|g| (k, g)))
                .collect();
            by.sort_by(|a, b| b.1.total_cmp(&a.1));
            by
        })
        .collect()
}
