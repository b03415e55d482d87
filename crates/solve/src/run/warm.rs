//! The warm re-solve of the full problem from a solved neighbour's primal-dual point
//! (`warm_stage`), and its second try with the exact Hessian when the first one crept to
//! its cap (`retry_exact`).

use super::{run_stage, warm_options, with_warm_hessian, Progress, Runaway, StageResult};
use crate::config::Config;
use gaitopt_ipopt::Multipliers;
use gaitopt_transcription::{GaitNlp, HessianModel};

/// A usable stage stopped by its iteration cap.
pub(super) fn capped(r: &StageResult) -> bool {
    r.status == "Maximum_Iterations_Exceeded" && r.usable()
}

/// The second warm re-solve (`strategy.warm_retry_max_iter`), from where the warm re-solve
/// `r` stopped, when its cap stopped it: with the exact Hessian in the warm stages. `None`
/// when there is none to run: `r` was not capped, or its Hessian was exact already (or
/// Ipopt's own).
pub(super) fn retry_exact(
    config: &Config,
    full: &mut GaitNlp,
    r: &StageResult,
    progress: &mut dyn Progress,
    seed: u32,
) -> Option<StageResult> {
    let used = config.strategy.warm_hessian.or(full.hessian_model())?;
    let max_iter = config.strategy.warm_retry_max_iter;
    let m = r.multipliers.as_ref().filter(|_| capped(r))?;
    if max_iter == 0 || used == HessianModel::Exact {
        return None;
    }
    let mut exact = config.clone();
    exact.strategy.warm_hessian = Some(HessianModel::Exact);
    Some(warm_stage(
        &exact,
        full,
        &r.x,
        m,
        max_iter,
        progress,
        seed,
        "warm-exact",
    ))
}

/// A re-solve of the full problem from `point` and its multipliers `m`, with the warm
/// options, the warm barrier settings of `strategy` and at most `max_iter` iterations.
#[allow(clippy::too_many_arguments)]
pub(super) fn warm_stage(
    config: &Config,
    full: &mut GaitNlp,
    point: &[f64],
    m: &Multipliers,
    max_iter: u32,
    progress: &mut dyn Progress,
    seed: u32,
    stage: &str,
) -> StageResult {
    full.set_start(point.to_vec());
    let st = &config.strategy;
    let warm = warm_options(&config.solver, true);
    let opts = gaitopt_ipopt::Options {
        max_iter,
        mu_init: st.warm_mu_init,
        mu_strategy: st.warm_mu_strategy.unwrap_or(warm.mu_strategy),
        ..warm
    };
    with_warm_hessian(config, full, |full| {
        run_stage(
            full,
            &opts,
            Some(m),
            Runaway::of(config),
            progress,
            seed,
            stage,
        )
    })
}
