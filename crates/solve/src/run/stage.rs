//! One Ipopt solve of a stage (`run_stage`), with its progress forwarded, its
//! regularisation watched (`Runaway`) and its result re-checked at the returned point, and
//! the options of a stage that starts from a solved point (`warm_options`).

use super::{Progress, StageResult};
use crate::config::Config;
use gaitopt_ipopt::{IterationInfo, Multipliers, Observer, Status};
use gaitopt_transcription::{GaitNlp, HessianModel};
use std::ops::ControlFlow;
use std::time::Instant;

/// The status of a stage that the runaway guard stopped and could not restart (it had
/// restarted once already, or had no iterations or point left).
pub const REGULARIZATION_RUNAWAY: &str = "Regularization_Runaway";

/// The runaway guard of a stage (`strategy.runaway_regularization`,
/// `strategy.runaway_iterations`): a stage whose Hessian regularisation (Ipopt's inertia
/// correction, `lg(rg)` in its log) stays at or above `regularization` for `iterations`
/// iterations in a row is stopped, and goes on once from where it stopped, without the
/// multipliers that ran away and with the exact Hessian (docs/solve.md, "The
/// regularisation runaway guard"). `iterations = 0`: no guard.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Runaway {
    /// The regularisation that counts as high.
    pub regularization: f64,
    /// Consecutive high iterations that stop the stage; 0 = never.
    pub iterations: usize,
}

impl Runaway {
    /// The guard that `config.strategy` asks for.
    pub fn of(config: &Config) -> Self {
        Self {
            regularization: config.strategy.runaway_regularization,
            iterations: config.strategy.runaway_iterations as usize,
        }
    }

    /// No guard.
    pub const OFF: Self = Self {
        regularization: f64::INFINITY,
        iterations: 0,
    };
}

/// Counts the current and the longest run of high-regularisation iterations.
#[derive(Default)]
struct RunCounter {
    current: usize,
    longest: usize,
}

impl RunCounter {
    /// Records one iteration's regularisation; true when the run reaches the guard's length.
    fn record(&mut self, guard: &Runaway, regularization: f64) -> bool {
        if regularization >= guard.regularization {
            self.current += 1;
        } else {
            self.current = 0;
        }
        self.longest = self.longest.max(self.current);
        guard.iterations > 0 && self.current >= guard.iterations
    }
}

struct Forward<'a> {
    progress: &'a mut dyn Progress,
    seed: u32,
    stage: &'a str,
    mu: f64,
    guard: Runaway,
    runs: RunCounter,
    tripped: bool,
}

impl Observer for Forward<'_> {
    fn on_iteration(&mut self, info: &IterationInfo) -> ControlFlow<()> {
        self.mu = info.mu;
        self.progress.iteration(self.seed, self.stage, info);
        if self.runs.record(&self.guard, info.regularization) {
            self.tripped = true;
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }
}

/// Runs one Ipopt solve of `nlp` from its start point, under the runaway guard `guard`:
/// when it trips, the stage goes on once from the point where it stopped, with the rest
/// of its iterations, Ipopt's own start of the barrier and the multipliers, and the exact
/// Hessian in place of the `shared` one.
pub fn run_stage(
    nlp: &mut GaitNlp,
    options: &gaitopt_ipopt::Options,
    warm: Option<&Multipliers>,
    guard: Runaway,
    progress: &mut dyn Progress,
    seed: u32,
    stage: &str,
) -> StageResult {
    let (r, tripped) = solve_once(nlp, options, warm, guard, progress, seed, stage);
    if !tripped {
        return r;
    }
    let left = (options.max_iter as usize).saturating_sub(r.iterations);
    if left == 0 || !r.usable() {
        return StageResult {
            status: REGULARIZATION_RUNAWAY.into(),
            ..r
        };
    }
    nlp.set_start(r.x.clone());
    let defaults = gaitopt_ipopt::Options::default();
    let restart = gaitopt_ipopt::Options {
        max_iter: left as u32,
        warm_start: false,
        mu_init: defaults.mu_init,
        bound_push: defaults.bound_push,
        bound_frac: defaults.bound_frac,
        ..options.clone()
    };
    let own = nlp.hessian_model();
    if own == Some(HessianModel::Shared) {
        nlp.set_hessian(HessianModel::Exact);
    }
    let label = format!("{stage}-restart");
    let (again, tripped) = solve_once(nlp, &restart, None, guard, progress, seed, &label);
    if let Some(h) = own {
        nlp.set_hessian(h);
    }
    let status = if tripped {
        REGULARIZATION_RUNAWAY.into()
    } else {
        again.status
    };
    StageResult {
        status,
        iterations: r.iterations + again.iterations,
        wall: r.wall + again.wall,
        eval: r.eval + again.eval,
        high_regularization_run: r.high_regularization_run.max(again.high_regularization_run),
        ..again
    }
}

/// One Ipopt solve of a stage; true when the guard stopped it.
fn solve_once(
    nlp: &mut GaitNlp,
    options: &gaitopt_ipopt::Options,
    warm: Option<&Multipliers>,
    guard: Runaway,
    progress: &mut dyn Progress,
    seed: u32,
    stage: &str,
) -> (StageResult, bool) {
    let t0 = Instant::now();
    let eval0 = nlp.stats.total_time();
    let mut fwd = Forward {
        progress,
        seed,
        stage,
        mu: f64::NAN,
        guard,
        runs: RunCounter::default(),
        tripped: false,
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
                high_regularization_run: fwd.runs.longest,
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
            high_regularization_run: fwd.runs.longest,
        },
    };
    fwd.progress.stage_done(seed, stage, &res);
    (res, fwd.tripped)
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
    use std::path::Path;

    #[test]
    fn a_run_of_high_regularisation_trips_the_guard_at_its_length_and_a_low_one_resets_it() {
        let guard = Runaway {
            regularization: 1e4,
            iterations: 3,
        };
        let mut runs = RunCounter::default();
        let trips: Vec<bool> = [0.0, 1e5, 1e4, 1e3, 1e5, 1e6, 2e4, 1e7]
            .iter()
            .map(|&rg| runs.record(&guard, rg))
            .collect();
        // 1e4 counts (at or above), 1e3 resets; the third high one in a row trips
        assert_eq!(
            trips,
            [false, false, false, false, false, false, true, true]
        );
        assert_eq!(runs.longest, 4);
        // length 0: counted, never tripped
        let mut runs = RunCounter::default();
        let off = Runaway {
            iterations: 0,
            ..guard
        };
        assert!((0..100).all(|_| !runs.record(&off, 1e9)));
        assert_eq!(runs.longest, 100);
    }

    /// Stage labels, as the progress sees them end.
    #[derive(Default)]
    struct Labels(Vec<(String, usize)>);

    impl Progress for Labels {
        fn iteration(&mut self, _: u32, _: &str, _: &IterationInfo) {}
        fn stage_done(&mut self, _: u32, stage: &str, r: &StageResult) {
            self.0.push((stage.to_string(), r.iterations));
        }
    }

    fn small_stage() -> (GaitNlp, gaitopt_ipopt::Options, Vec<f64>) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
        let config = crate::load(&path, &["segments=2".to_string()]).unwrap();
        let problem = config.problem().unwrap();
        let x = initial_guess(&problem, &problem.layout());
        let mut nlp = GaitNlp::new(problem, x.clone()).unwrap();
        nlp.set_hessian(HessianModel::Shared);
        let options = gaitopt_ipopt::Options {
            max_iter: 12,
            print_level: 0,
            ..config.solver.clone()
        };
        (nlp, options, x)
    }

    #[test]
    fn a_tripped_stage_goes_on_once_from_its_point_and_reports_a_second_runaway() {
        let (mut nlp, options, _) = small_stage();
        // every iteration counts (0 regularisation included): the guard trips at the
        // fourth callback (iteration 3), and again in the restart
        let guard = Runaway {
            regularization: 0.0,
            iterations: 4,
        };
        let mut labels = Labels::default();
        let r = run_stage(&mut nlp, &options, None, guard, &mut labels, 0, "coarse");
        assert_eq!(r.status, REGULARIZATION_RUNAWAY);
        let stages: Vec<&str> = labels.0.iter().map(|(s, _)| s.as_str()).collect();
        assert_eq!(stages, ["coarse", "coarse-restart"]);
        assert_eq!(
            labels.0[0].1, 3,
            "stopped at the iteration that completed the run"
        );
        assert_eq!(r.iterations, labels.0[0].1 + labels.0[1].1);
        assert!(r.usable() && r.high_regularization_run == 4);
        // the shared Hessian is the NLP's own again after the exact one of the restart
        assert_eq!(nlp.hessian_model(), Some(HessianModel::Shared));
    }

    #[test]
    fn a_guard_that_does_not_trip_changes_nothing() {
        let (mut nlp, options, x0) = small_stage();
        let mut labels = Labels::default();
        let off = run_stage(
            &mut nlp,
            &options,
            None,
            Runaway::OFF,
            &mut labels,
            0,
            "full",
        );
        nlp.set_start(x0);
        // counted but never tripped: every callback is at or above 0
        let watching = Runaway {
            regularization: 0.0,
            iterations: 0,
        };
        let on = run_stage(&mut nlp, &options, None, watching, &mut labels, 0, "full");
        assert_eq!(labels.0.len(), 2, "no restart");
        assert_eq!((on.iterations, &on.status), (off.iterations, &off.status));
        assert_eq!(on.x, off.x);
        assert_eq!(on.high_regularization_run, on.iterations + 1);
        assert_eq!(off.high_regularization_run, 0);
    }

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
