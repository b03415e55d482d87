//! `[strategy]`: how a problem is solved (search, stages, warm starts, Hessian,
//! refinement), none of which changes the problem itself.

use gaitopt_costs::{CostModel, Tendon};
use gaitopt_transcription::HessianModel;
use serde::{Deserialize, Serialize};

/// Solve strategy settings.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct StrategyConfig {
    /// Solve first with one RK4 sub-step, then warm-start the full problem.
    pub continuation: bool,
    /// Iteration limit of the one-sub-step stage.
    pub coarse_max_iter: u32,
    /// Iteration limit of the direct re-solve of the full problem from a warm start that
    /// carries multipliers (a solved neighbour); when it does not converge, the seed falls
    /// back to the cold path (one-sub-step stage, then the full problem). 0 = never try.
    pub warm_max_iter: u32,
    /// Iteration limit of a second warm re-solve, with the exact Hessian, from where the
    /// first one stopped at its cap (`warm_max_iter`), before the cold path; 0 = none.
    /// Skipped when the warm re-solve's Hessian is already exact. Next to an optimum an
    /// inexact Hessian can cost Newton's quadratic convergence: the warm step creeps
    /// (docs/solve.md, "A creeping warm step goes on with the exact Hessian").
    pub warm_retry_max_iter: u32,
    /// The Hessian regularisation (Ipopt's inertia correction `delta_w`, `lg(rg)` in its
    /// log) that counts toward a runaway, > 0.
    pub runaway_regularization: f64,
    /// A stage whose regularisation stays at or above `runaway_regularization` for this
    /// many iterations in a row is stopped and goes on once from that point, without its
    /// multipliers and with the exact Hessian; 0 = no guard. In a runaway the inertia
    /// correction climbs to 1e7 and stays there for hundreds of iterations, each of them
    /// several factorisations (docs/solve.md, "The regularisation runaway guard").
    pub runaway_iterations: u32,
    /// Barrier parameter at which the warm re-solve starts (Ipopt `mu_init`), > 0. The
    /// neighbour's point sits at a barrier of about 1e-9 (its `tol`); a larger start lets
    /// the iterates leave the neighbour's active set instead of creeping along it.
    pub warm_mu_init: f64,
    /// Barrier update of the warm re-solve: `monotone` starts from `warm_mu_init`;
    /// Ipopt's `adaptive` update chooses its own first barrier. Absent: the solver's
    /// `mu_strategy`.
    pub warm_mu_strategy: Option<gaitopt_ipopt::MuStrategy>,
    /// A seed "reaches" the best when its cost is within this relative margin.
    pub reach_tolerance: f64,
    /// Iteration limit of the warm re-solve after an acceptable-level stop (0 = none).
    pub polish_max_iter: u32,
    /// Where the Hessian comes from when `solver.hessian = "exact"` (the problem's own
    /// Hessian; `"limited-memory"` selects Ipopt's L-BFGS instead): `exact`, `shared`
    /// (the default), `finite-difference`, `block-bfgs` or `block-sr1`.
    pub hessian: HessianModel,
    /// The Hessian of the warm re-solves (the direct re-solve from a solved neighbour and
    /// the polish stage), which start next to an optimum; absent: `hessian`.
    pub warm_hessian: Option<HessianModel>,
    /// Threads computing the segment Hessians; 0 = the cores shared among the worker
    /// processes running at once (`GAITOPT_WORKERS`, set by `solve --jobs` and `sweep`).
    pub hessian_threads: usize,
    /// RK4 sub-steps of the integration that the exact Hessian differentiates twice in
    /// the full problem: 0 = the problem's own `substeps` (the exact Hessian); fewer give
    /// an inexact Hessian of the same NLP (same constraints, gradients and optimum; a
    /// cheaper iteration, perhaps more of them). At most `substeps`.
    pub hessian_substeps: usize,
    /// RK4 sub-steps of an intermediate stage between the one-sub-step stage and the full
    /// problem on the cold path (0 = none): the one-sub-step optimum is first re-solved at
    /// this resolution, warm, then the full problem from that. Skipped unless it is below
    /// `substeps`.
    pub middle_substeps: usize,
    /// Factor (>= 1) on both smoothing widths of every stage before the full problem: the
    /// screening, the one-sub-step and the intermediate stage solve a smoother problem, and
    /// only the full problem has the configured `smoothing`. 1 = the same widths
    /// everywhere. Absent: 10 for the work-based cost, 1 for the others. The work-based
    /// cost, a sum of smoothed absolute values, needs 3000-5000 iterations from a guess at
    /// its own widths and about 650 through stages ten times wider; the Alexander-Minetti
    /// cost gains nothing from it (docs/solve.md).
    pub stage_smoothing: Option<f64>,
    /// Start a warm-started seed along the front's tangent: when the `--init` solution is
    /// this problem at another `lambda`, its point and multipliers are moved by the
    /// parametric sensitivity `d(x, y)/d lambda` times the step in `lambda` before the
    /// warm re-solve.
    pub lambda_predictor: bool,
    /// Members of the guess family screened when there is no `--init`; the best `seeds`
    /// of them are refined. At most `seeds`: no screening, seeds `0..seeds` are refined
    /// directly (member 0 is the original built-in guess).
    pub starts: u32,
    /// Iteration limit of each screening solve (one RK4 sub-step).
    pub screen_max_iter: u32,
    /// Tendon model of the screening solves: absent, the problem's own `tendon`;
    /// `"rigid"` screens the starts on the rigid-tendon problem, whose cost is smoother
    /// (no `Fdot / k` term), and refines the best of them in the problem's own (the
    /// rigid-to-elastic homotopy of docs/solve.md, for every refined seed).
    pub screen_tendon: Option<Tendon>,
    /// Screened points violating the constraints by at most this much rank by
    /// objective, ahead of the others (which rank by violation).
    pub screen_violation: f64,
    /// Seeds refined when the solve starts from `--init` files: each file at least once,
    /// then perturbed copies up to this many. Absent: `seeds`. A sweep that searches its
    /// chain heads with several seeds sets 1 here, so that its warm-started jobs refine
    /// their neighbour's solution once instead of `seeds` times.
    pub init_seeds: Option<u32>,
    /// RK4 sub-steps per segment of the integration refinement (0 = none): when the
    /// converged solution fails `gaitopt verify`'s integration checks (state drift, stance
    /// contact drift, recomputed costs, swing clearance on the fine integration;
    /// [`crate::refinement`]), it is solved once more,
    /// warm from its own primal-dual point, with this many sub-steps and as many clearance
    /// samples per segment as before, and that solution is the result. Nothing happens when
    /// it is not above the problem's `substeps`. Off by default; the paper configs set 8.
    pub refine_substeps: usize,
    /// A solve one of whose `--init` starts was refined to `refine_substeps` takes them
    /// at once ([`crate::refinement::inherited`]). Off by default: faster along
    /// Fig. S3's force-squared chain, but the chain then kept its long-stride branch and
    /// ended 7.5-15% higher at lambda 0.8-0.95 (docs/solve.md).
    pub inherit_refinement: bool,
    /// An objective the solve is only worth finishing below (absent: none). A seed on the
    /// cold path whose intermediate stage (`middle_substeps`) ends converged above
    /// `stop_above` by more than `stop_margin |stop_above|` stops there, unconverged, with
    /// the status [`crate::run::STOPPED_ABOVE`]. On 32 measured cold paths the full
    /// problem ended within 0.6% of that stage's objective, but up to 29% below the
    /// one-sub-step stage's, so only the intermediate stage is checked (docs/solve.md). A
    /// sweep's certification sets it to the job's current objective on every re-solve,
    /// which it keeps only below that.
    pub stop_above: Option<f64>,
    /// Relative margin of `stop_above` (0 ..= 1).
    pub stop_margin: f64,
    /// Two converged seeds are the same optimum when their objectives agree within
    /// `reach_tolerance` (relative) and their signatures within these: stride time
    /// (relative), duty factor of each leg (absolute), peak prosthesis torque (fraction
    /// of the torque limit).
    pub optimum_tolerance: OptimumTolerance,
}

/// How close two converged seeds' gait signatures must be to be one optimum.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(default, deny_unknown_fields)]
pub struct OptimumTolerance {
    /// Stride time, relative.
    pub stride_time: f64,
    /// Duty factor of each leg, absolute.
    pub duty: f64,
    /// Peak prosthesis torque, as a fraction of the torque limit.
    pub peak_torque: f64,
}

impl Default for OptimumTolerance {
    fn default() -> Self {
        Self {
            stride_time: 0.01,
            duty: 0.01,
            peak_torque: 0.02,
        }
    }
}

impl StrategyConfig {
    /// The factor on the smoothing widths of the stages before the full problem, for the
    /// cost model `cost` (`stage_smoothing`, or its default).
    pub fn stage_smoothing(&self, cost: CostModel) -> f64 {
        self.stage_smoothing.unwrap_or(match cost {
            CostModel::Work => 10.0,
            CostModel::AlexanderMinetti | CostModel::ForceSquared => 1.0,
        })
    }
}

impl Default for StrategyConfig {
    fn default() -> Self {
        Self {
            continuation: true,
            coarse_max_iter: 1000,
            warm_max_iter: 300,
            warm_retry_max_iter: 300,
            runaway_regularization: 1e4,
            runaway_iterations: 10,
            warm_mu_init: 1e-6,
            warm_mu_strategy: None,
            reach_tolerance: 1e-3,
            polish_max_iter: 500,
            hessian: HessianModel::Shared,
            warm_hessian: None,
            hessian_threads: 0,
            hessian_substeps: 0,
            middle_substeps: 2,
            stage_smoothing: None,
            lambda_predictor: false,
            starts: 16,
            screen_max_iter: 1000,
            screen_tendon: None,
            screen_violation: 1e-3,
            init_seeds: None,
            refine_substeps: 0,
            inherit_refinement: false,
            stop_above: None,
            stop_margin: 0.01,
            optimum_tolerance: OptimumTolerance::default(),
        }
    }
}
