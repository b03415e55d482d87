//! `strategy.stop_above`: a seed that cannot end below an objective stops after its
//! intermediate stage.

use super::StageResult;
use crate::config::Config;

/// The status of a seed stopped by `strategy.stop_above`: its intermediate stage
/// converged above the objective to beat, by more than `strategy.stop_margin`.
pub const STOPPED_ABOVE: &str = "Stopped_Above_Target";

/// Whether the intermediate stage's result `r` converged above `strategy.stop_above` by
/// more than `strategy.stop_margin` (relative): the full problem's optimum lies within a
/// fraction of a percent of that stage's, so the seed would end above it too.
pub(super) fn above_target(config: &Config, r: &StageResult) -> bool {
    let st = &config.strategy;
    st.stop_above.is_some_and(|target| {
        r.converged(config.solver.constr_viol_tol)
            && r.objective > target + st.stop_margin * target.abs()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn stage(status: &str, objective: f64, violation: f64) -> StageResult {
        StageResult {
            status: status.into(),
            solver_success: status == "Solve_Succeeded",
            objective,
            violation,
            solver_violation: violation,
            iterations: 10,
            wall: Duration::ZERO,
            eval: Duration::ZERO,
            x: vec![0.0],
            multipliers: None,
            mu: f64::NAN,
            high_regularization_run: 0,
        }
    }

    #[test]
    fn a_converged_stage_above_the_target_by_more_than_the_margin_stops_its_seed() {
        let mut config = Config::default();
        let ok = |c: &Config, j| above_target(c, &stage("Solve_Succeeded", j, 1e-9));
        // no target: never
        assert!(!ok(&config, 1e9));
        config.strategy.stop_above = Some(0.1);
        assert_eq!(config.strategy.stop_margin, 0.01);
        assert!(ok(&config, 0.1011));
        assert!(!ok(&config, 0.1009), "within the 1% margin");
        assert!(!ok(&config, 0.09));
        config.strategy.stop_margin = 0.0;
        assert!(ok(&config, 0.1001));
        // a negative target: the margin is relative to its size
        config.strategy.stop_above = Some(-0.1);
        config.strategy.stop_margin = 0.01;
        assert!(ok(&config, -0.0985));
        assert!(!ok(&config, -0.0995));
        // an unconverged or infeasible stage says nothing about the full problem
        config.strategy.stop_above = Some(0.1);
        assert!(!above_target(
            &config,
            &stage("Maximum_Iterations_Exceeded", 0.5, 1e-9)
        ));
        assert!(!above_target(&config, &stage("Solve_Succeeded", 0.5, 1e-3)));
    }
}
