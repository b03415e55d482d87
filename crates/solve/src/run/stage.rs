//! One Ipopt solve of a stage (`run_stage`), with its progress forwarded and its result
//! re-checked at the returned point, and the options of a stage that starts from a solved
//! point (`warm_options`).

use super::{Progress, StageResult};
use gaitopt_ipopt::{IterationInfo, Multipliers, Observer, Status};
use gaitopt_transcription::GaitNlp;
use std::ops::ControlFlow;
use std::time::Instant;

struct Forward<'a> {
    progress: &'a mut dyn Progress,
    seed: u32,
    stage: &'a str,
    mu: f64,
}

impl Observer for Forward<'_> {
    fn on_iteration(&mut self, info: &IterationInfo) -> ControlFlow<()> {
        self.mu = info.mu;
        self.progress.iteration(self.seed, self.stage, info);
        ControlFlow::Continue(())
    }
}

/// Runs one Ipopt solve of `nlp` from its start point.
pub fn run_stage(
    nlp: &mut GaitNlp,
    options: &gaitopt_ipopt::Options,
    warm: Option<&Multipliers>,
    progress: &mut dyn Progress,
    seed: u32,
    stage: &str,
) -> StageResult {
    let t0 = Instant::now();
    let eval0 = nlp.stats.total_time();
    let mut fwd = Forward {
        progress,
        seed,
        stage,
        mu: f64::NAN,
    };
    let outcome = gaitopt_ipopt::solve(nlp, options, Some(&mut fwd), warm);
    let wall = t0.elapsed();
    let eval = nlp.stats.total_time() - eval0;
    let res = match outcome {
        Ok(r) => {
            let (objective, violation) = match nlp.evaluate(&r.x, false) {
                Ok(()) => (nlp.objective_value(), nlp.violation().0),
                Err(_) => (f64::INFINITY, f64::INFINITY),
            };
            let solver_violation = nlp.rows().violations(&r.g).fold(0.0, f64::max);
            StageResult {
                solver_violation,
                status: r.status.as_str().to_string(),
                solver_success: matches!(
                    r.status,
                    Status::SolveSucceeded | Status::SolvedToAcceptableLevel
                ),
                objective,
                violation,
                iterations: r.iterations,
                wall,
                eval,
                x: r.x,
                multipliers: Some(r.multipliers),
                mu: fwd.mu,
            }
        }
        Err(e) => StageResult {
            status: format!("error: {e}"),
            solver_success: false,
            objective: f64::INFINITY,
            violation: f64::INFINITY,
            solver_violation: f64::INFINITY,
            iterations: 0,
            wall,
            eval,
            x: Vec::new(),
            multipliers: None,
            mu: fwd.mu,
        },
    };
    fwd.progress.stage_done(seed, stage, &res);
    res
}

/// Options for a stage that starts from a solved point: keep the point where it is.
/// Ipopt's defaults push a starting point 1e-3 into the bounds and restart the barrier at
/// 0.1, which moves every muscle force at zero and undoes a converged point.
pub(crate) fn warm_options(
    solver: &gaitopt_ipopt::Options,
    with_multipliers: bool,
) -> gaitopt_ipopt::Options {
    use gaitopt_ipopt::RawValue;
    let mut o = gaitopt_ipopt::Options {
        warm_start: with_multipliers,
        mu_init: 1e-6,
        bound_push: 1e-8,
        bound_frac: 1e-8,
        warm_start_bound_push: 1e-8,
        warm_start_mult_bound_push: 1e-8,
        ..solver.clone()
    };
    for key in [
        "warm_start_bound_frac",
        "warm_start_slack_bound_push",
        "warm_start_slack_bound_frac",
    ] {
        if !o.raw.iter().any(|(k, _)| k == key) {
            o.raw.push((key.to_string(), RawValue::Num(1e-8)));
        }
    }
    o
}
