//! One Ipopt solve of a stage (`run_stage`), with its progress forwarded and its result
//! re-checked at the returned point, and the options of a stage that starts from a solved
//! point (`warm_options`).

use super::{Progress, StageResult};
use crate::config::Config;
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
        raw_unless_set(&mut o, key, RawValue::Num(1e-8));
    }
    o
}

/// Adds the raw Ipopt option `key = value` to `o`, unless `solver.raw` already sets it.
pub(crate) fn raw_unless_set(
    o: &mut gaitopt_ipopt::Options,
    key: &str,
    value: gaitopt_ipopt::RawValue,
) {
    if !o.raw.iter().any(|(k, _)| k == key) {
        o.raw.push((key.to_string(), value));
    }
}

/// Runs `f` with `strategy.warm_hessian` offered by `full` (when it offers its own
/// Hessian and the warm one differs), and the Hessian it had afterwards.
pub(crate) fn with_warm_hessian<T>(
    config: &Config,
    full: &mut GaitNlp,
    f: impl FnOnce(&mut GaitNlp) -> T,
) -> T {
    let own = full.hessian_model();
    let swap = match (config.strategy.warm_hessian, own) {
        (Some(w), Some(o)) if w != o => Some((w, o)),
        _ => None,
    };
    if let Some((w, _)) = swap {
        full.set_hessian(w);
    }
    let out = f(full);
    if let Some((_, o)) = swap {
        full.set_hessian(o);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use gaitopt_transcription::guess::initial_guess;
    use gaitopt_transcription::HessianModel;
    use std::path::Path;

    #[test]
    fn the_warm_hessian_is_offered_inside_a_warm_stage_and_the_own_one_after_it() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
        let mut config = crate::load(&path, &["segments=2".to_string()]).unwrap();
        let problem = config.problem().unwrap();
        let x = initial_guess(&problem, &problem.layout());
        let mut nlp = GaitNlp::new(problem, x).unwrap();
        let model_inside = |config: &Config, nlp: &mut GaitNlp| {
            with_warm_hessian(config, nlp, |n| n.hessian_model())
        };
        nlp.set_hessian(HessianModel::Shared);
        config.strategy.warm_hessian = Some(HessianModel::Exact);
        assert_eq!(model_inside(&config, &mut nlp), Some(HessianModel::Exact));
        assert_eq!(nlp.hessian_model(), Some(HessianModel::Shared));
        // absent: the stage keeps the NLP's own
        config.strategy.warm_hessian = None;
        assert_eq!(model_inside(&config, &mut nlp), Some(HessianModel::Shared));
        // an NLP that offers no Hessian (Ipopt's limited-memory one) is left as it is
        config.strategy.warm_hessian = Some(HessianModel::Exact);
        let x = initial_guess(&config.problem().unwrap(), &nlp.layout);
        let mut lbfgs = GaitNlp::new(config.problem().unwrap(), x).unwrap();
        assert_eq!(model_inside(&config, &mut lbfgs), None);
    }
}
