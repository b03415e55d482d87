//! Seeded solves: every seed starts from a member of the guess family (possibly screened
//! first, [`crate::search`]) or a warm start (perturbed for the seeds beyond the `--init`
//! files), optionally runs a one-sub-step stage first (continuation), then the full
//! problem; the best converged seed is the reported optimum.

use crate::config::Config;
pub use crate::search::{Candidate, Origin, ScreenInfo};
use gaitopt_ipopt::{IterationInfo, Multipliers};
use gaitopt_transcription::guess::perturb;
use gaitopt_transcription::{GaitNlp, GaitProblem, RowMeta};
use std::time::{Duration, Instant};
use thiserror::Error;

mod stage;
mod stop;
mod warm;
pub(crate) use stage::{raw_unless_set, warm_options, with_warm_hessian};
pub use stage::{run_stage, Runaway, REGULARIZATION_RUNAWAY};
use stop::above_target;
pub use stop::STOPPED_ABOVE;
use warm::{capped, retry_exact, warm_stage};

/// Errors that stop a solve before it has a result.
#[derive(Debug, Error)]
pub enum RunError {
    /// Config or model failure.
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    /// The NLP could not be built at the starting point.
    #[error("building the NLP: {0}")]
    Build(#[from] gaitopt_transcription::EvalFailure),
    /// A warm start does not fit the problem.
    #[error("--init: {0}")]
    Init(String),
}

/// Progress events for the terminal.
pub trait Progress {
    /// An Ipopt iteration of `seed` in `stage` ("coarse" or "full").
    fn iteration(&mut self, seed: u32, stage: &str, info: &IterationInfo);
    /// A stage finished.
    fn stage_done(&mut self, seed: u32, stage: &str, result: &StageResult);
}

/// No progress output.
pub struct Quiet;

impl Progress for Quiet {
    fn iteration(&mut self, _: u32, _: &str, _: &IterationInfo) {}
    fn stage_done(&mut self, _: u32, _: &str, _: &StageResult) {}
}

/// Outcome of one Ipopt run.
#[derive(Clone, Debug)]
pub struct StageResult {
    /// Solver status (or the evaluation error that stopped it).
    pub status: String,
    /// Solver reported success.
    pub solver_success: bool,
    /// Objective at the returned point.
    pub objective: f64,
    /// Largest constraint or bound violation at the returned point.
    pub violation: f64,
    /// Largest violation of the constraint rows in the values Ipopt itself last saw
    /// (`g` of the result); equals `violation` unless the returned point moved.
    pub solver_violation: f64,
    /// Iterations.
    pub iterations: usize,
    /// Wall time.
    pub wall: Duration,
    /// Time inside evaluations.
    pub eval: Duration,
    /// Returned point.
    pub x: Vec<f64>,
    /// Multipliers, when the solver returned any.
    pub multipliers: Option<Multipliers>,
    /// Barrier parameter at the last iteration (NaN when unknown); a stage that goes on
    /// from this point starts its barrier there.
    pub mu: f64,
    /// The longest run of consecutive iterations whose Hessian regularisation was at or
    /// above the runaway guard's (`strategy.runaway_regularization`); 0 when unknown.
    pub high_regularization_run: usize,
}

impl StageResult {
    /// The solver reported success and the returned point meets the constraint tolerance.
    pub fn converged(&self, tol: f64) -> bool {
        self.solver_success && self.violation <= tol
    }

    /// A point that another stage can start from.
    pub fn usable(&self) -> bool {
        !self.x.is_empty() && self.violation.is_finite()
    }
}

/// One seed's final result.
#[derive(Clone, Debug)]
pub struct SeedResult {
    /// Seed number: the guess-family member, or the `--init` start (files first, then
    /// perturbations of them).
    pub seed: u32,
    /// Where the seed started: a member of the guess family or an `--init` file.
    pub origin: Origin,
    /// The screening stage this seed was chosen by, when there was one.
    pub screened: Option<ScreenInfo>,
    /// The full-problem stage.
    pub result: StageResult,
    /// Solver success and violation within tolerance.
    pub converged: bool,
    /// Iterations of all stages.
    pub iterations: usize,
    /// Wall time of all stages.
    pub wall: Duration,
}

/// The whole run.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// Every seed.
    pub seeds: Vec<SeedResult>,
    /// Index into `seeds` of the reported point: the best converged seed, or the
    /// least-violating one when none converged.
    pub best: usize,
    /// Seeds whose cost is within the reach tolerance of the best (converged only).
    pub seeds_reaching_best: usize,
    /// Starts screened before the seeds were chosen (0 = no screening).
    pub starts_screened: usize,
    /// Refined seeds that returned no result at all (a worker process that died or
    /// wrote no solution): counted as tried, never as converged.
    pub seeds_lost: Vec<u32>,
    /// Total wall time.
    pub wall: Duration,
}

impl RunOutcome {
    /// The reported seed.
    pub fn best(&self) -> &SeedResult {
        &self.seeds[self.best]
    }

    /// The point that `solution.json` documents: the reported seed's, converged or not
    /// (a failed solve is written up as failed, at the point where it stopped); when that
    /// seed has no point at all (its solver gave up before an iterate), the first `--init`
    /// start, else the built-in guess, so that the file still shows where the solve began.
    pub fn documented_point(&self, problem: &GaitProblem, inits: &[InitStart]) -> Vec<f64> {
        let best = self.best();
        if !best.result.x.is_empty() {
            return best.result.x.clone();
        }
        inits.first().map(|w| w.start.x.clone()).unwrap_or_else(|| {
            let layout = problem.layout();
            gaitopt_transcription::guess::initial_guess(problem, &layout)
        })
    }
}

/// Environment variable through which a parent process tells a solve how many worker
/// processes share the machine with it.
pub const WORKERS_ENV: &str = "GAITOPT_WORKERS";

/// Threads for the segment Hessians: the configured number, or the cores divided among
/// the worker processes running at once.
pub(crate) fn hessian_threads(config: &Config) -> usize {
    if config.strategy.hessian_threads > 0 {
        return config.strategy.hessian_threads;
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let workers: usize = std::env::var(WORKERS_ENV)
        .ok()
        .and_then(|v| v.parse().ok())
        .filter(|&w| w > 0)
        .unwrap_or(1);
    (cores / workers).max(1)
}

/// The problem of a stage before the full one (the screening's, the cold path's): fewer
/// sub-steps, smoothing widths times `strategy.stage_smoothing`, and no clearance margin. The margin stands for the difference between the
/// full problem's RK4 path and the true one, which a coarser stage's path does not share;
/// asked of the one-sub-step screening too, it made the main job's screening take more
/// than 9 minutes instead of 3 (docs/solve.md).
pub(crate) fn stage_problem(
    config: &Config,
    problem: &GaitProblem,
    substeps: usize,
) -> GaitProblem {
    GaitProblem {
        substeps,
        clearance_margin: 0.0,
        smoothing: problem
            .smoothing
            .widened(config.strategy.stage_smoothing(problem.cost)),
        ..problem.clone()
    }
}

/// A start from a solved neighbour: its decision vector and, when its file has them, its
/// multipliers.
#[derive(Clone, Debug, PartialEq)]
pub struct WarmStart {
    /// Decision vector.
    pub x: Vec<f64>,
    /// Constraint and bound multipliers of the neighbour's solution.
    pub multipliers: Option<Multipliers>,
    /// The neighbour's cost weight `lambda`, when its problem is this one in every other
    /// respect (then `strategy.lambda_predictor` may step along the front's tangent).
    pub source_lambda: Option<f64>,
    /// The non-dimensional speed of the solution that this start replays at this problem's
    /// speed ([`crate::init::replay_at_speed`]). Such a start is no solution of this
    /// problem: it takes the cold path, from the intermediate stage when there is one.
    pub replayed_from: Option<f64>,
    /// The RK4 sub-steps that the neighbour's solution was refined to
    /// ([`crate::refinement`]), when it was; a solve from it may take them at once
    /// ([`crate::refinement::inherited`]).
    pub refined_substeps: Option<usize>,
}

/// The single `--init` start of [`solve`] and [`solve_seeds`] as a start list.
fn one_init(init: Option<WarmStart>) -> Vec<InitStart> {
    init.map(|start| InitStart {
        file: "--init".into(),
        start,
    })
    .into_iter()
    .collect()
}

/// Solves `config` from its starts: the guess family (screened when
/// `strategy.starts` exceeds `seeds`), or `init` and perturbations of it
/// ([`crate::search`]).
pub fn solve(
    config: &Config,
    init: Option<WarmStart>,
    progress: &mut dyn Progress,
) -> Result<RunOutcome, RunError> {
    let inits = one_init(init);
    crate::search::run(config, &inits, progress)
}

/// Solves `config` from the listed seeds only, unscreened (a worker process of a
/// parallel solve runs one seed; the parent combines the results with [`summarize`]).
pub fn solve_seeds(
    config: &Config,
    init: Option<WarmStart>,
    seed_list: &[u32],
    progress: &mut dyn Progress,
) -> Result<RunOutcome, RunError> {
    let inits = one_init(init);
    let t0 = Instant::now();
    let problem = config.problem()?;
    let cands = seed_list
        .iter()
        .map(|&k| crate::search::candidate(config, &problem, &inits, k).map(|c| (c, None)))
        .collect::<Result<Vec<_>, _>>()?;
    let seeds = refine(config, &problem, &cands, progress)?;
    Ok(summarize(config, seeds, t0.elapsed()))
}

/// A start read from a file (`--init`): the file's name and its point.
#[derive(Clone, Debug)]
pub struct InitStart {
    /// The file, as the user named it.
    pub file: String,
    /// Its point (and multipliers).
    pub start: WarmStart,
}

/// Solves every candidate through the full path (the screened point, when given, goes on
/// in the one-sub-step stage with its multipliers, then the full problem).
pub fn refine(
    config: &Config,
    problem: &GaitProblem,
    cands: &[(Candidate, Option<StageResult>)],
    progress: &mut dyn Progress,
) -> Result<Vec<SeedResult>, RunError> {
    let layout = problem.layout();
    for (c, _) in cands {
        if c.x.len() != layout.len() {
            return Err(RunError::Init(format!(
                "the start of seed {} has {} unknowns, this problem has {} (segments or model differ)",
                c.seed,
                c.x.len(),
                layout.len()
            )));
        }
    }
    let Some(first) = cands.first() else {
        return Ok(Vec::new());
    };
    let mut full = GaitNlp::new(problem.clone(), first.0.x.clone())?;
    // multipliers of a differently shaped problem (e.g. another symmetry setting) are
    // dropped: the point alone still starts the solve
    let n_rows = full.rows().lower.len();
    let fits = |m: &Multipliers| {
        m.g.len() == n_rows && m.x_l.len() == layout.len() && m.x_u.len() == layout.len()
    };
    let own_hessian = config.solver.hessian == gaitopt_ipopt::Hessian::Exact;
    let threads = hessian_threads(config);
    if own_hessian {
        full.set_hessian(config.strategy.hessian);
        full.set_hessian_threads(threads);
        full.set_hessian_substeps(Some(config.strategy.hessian_substeps));
    }
    // the stages before the full problem: one sub-step, then `strategy.middle_substeps`
    // when set; the one-sub-step stage is skipped where one sub-step is not a valid problem
    // (a passive prosthesis's stiff foot needs short steps), and the intermediate one with it
    let stage_nlp = |substeps: usize| -> Result<Option<GaitNlp>, RunError> {
        let p = stage_problem(config, problem, substeps);
        if p.validate().is_err() {
            return Ok(None);
        }
        let mut c = GaitNlp::new(p, first.0.x.clone())?;
        if own_hessian {
            c.set_hessian(config.strategy.hessian);
            c.set_hessian_threads(threads);
        }
        Ok(Some(c))
    };
    let mut pre = Vec::new();
    if config.strategy.continuation && problem.substeps > 1 {
        if let Some(c) = stage_nlp(1)? {
            pre.push(c);
            let m = config.strategy.middle_substeps;
            if m > 1 && m < problem.substeps {
                pre.extend(stage_nlp(m)?);
            }
        }
    }
    let mut out = Vec::with_capacity(cands.len());
    for (c, screened) in cands {
        // a screened point comes from the one-sub-step problem, with that problem's rows
        let screened = screened.as_ref().filter(|s| s.usable());
        let start = Start {
            point: &c.x,
            warm_started: c.warm_started,
            replayed: c.replayed,
            multipliers: c.multipliers.as_ref().filter(|m| fits(m)),
            source_lambda: c.source_lambda,
            perturbation: c.perturbation,
            screened,
        };
        let mut r = solve_seed(config, c.seed, &start, &mut full, &mut pre, progress);
        r.origin = c.origin.clone();
        r.screened = screened.map(ScreenInfo::of);
        out.push(r);
    }
    Ok(out)
}

/// Where one seed starts.
struct Start<'a> {
    /// The guess family member or the warm start's point.
    point: &'a [f64],
    /// `point` is a solved neighbour's.
    warm_started: bool,
    /// `point` is a solution at another speed, replayed at this one.
    replayed: bool,
    /// The neighbour's `lambda`, when only `lambda` differs from this problem.
    source_lambda: Option<f64>,
    /// The neighbour's multipliers, when it has them and they fit.
    multipliers: Option<&'a Multipliers>,
    /// Random perturbation number of `point` (0 = none).
    perturbation: u64,
    /// The screening stage's result for this start, which the one-sub-step stage
    /// continues from.
    screened: Option<&'a StageResult>,
}

/// One seed. From a warm start with multipliers, an unperturbed seed first re-solves the full problem
/// directly (a few dozen iterations for a nearby neighbour); otherwise, or when that does
/// not converge, an optional one-sub-step stage and the full problem. When that fails too
/// and the direct re-solve was stopped only by its cap, the direct re-solve goes on. A
/// polish stage follows an acceptable-level stop.
fn solve_seed(
    config: &Config,
    seed: u32,
    start: &Start,
    full: &mut GaitNlp,
    pre: &mut [GaitNlp],
    progress: &mut dyn Progress,
) -> SeedResult {
    let tol = config.solver.constr_viol_tol;
    let (mut iterations, mut wall) = (0, Duration::ZERO);
    full.reset_hessian();
    let direct = match start.multipliers {
        Some(m) if start.perturbation == 0 && config.strategy.warm_max_iter > 0 => {
            // along the front's tangent from the neighbour's solution, when asked and
            // computable; else from the neighbour's point itself
            let predicted = start
                .source_lambda
                .filter(|_| config.strategy.lambda_predictor)
                .and_then(|from| {
                    crate::predict::predict(config, &full.problem, start.point, m, from).ok()
                });
            let (point, m) = match &predicted {
                Some((x, pm)) => (x.as_slice(), pm),
                None => (start.point, m),
            };
            let r = warm_stage(
                config,
                full,
                point,
                m,
                config.strategy.warm_max_iter,
                progress,
                seed,
                if predicted.is_some() {
                    "tangent"
                } else {
                    "warm"
                },
            );
            iterations += r.iterations;
            wall += r.wall;
            let done = |r: &StageResult| {
                (r.status == "Solve_Succeeded" && r.violation <= tol)
                    || (r.status == "Solved_To_Acceptable_Level" && r.usable())
            };
            // a warm step that crept to its cap with an inexact Hessian goes on from where
            // it stopped with the exact one, before the cold path
            let r = match retry_exact(config, full, &r, progress, seed) {
                Some(more) => {
                    iterations += more.iterations;
                    wall += more.wall;
                    if more.usable() {
                        more
                    } else {
                        r
                    }
                }
                None => r,
            };
            if done(&r) {
                Ok(r)
            } else {
                Err(Some(r))
            }
        }
        _ => Err(None),
    };
    let mut r = match direct {
        Ok(r) => r,
        Err(stopped) => {
            let (r, its, w) = cold_path(config, seed, start, full, pre, progress);
            iterations += its;
            wall += w;
            // both ways failed: the warm stage stopped only by its cap goes on from where
            // it stopped, up to the solver's own iteration limit (on this branch it may
            // merely be slow, while the cold path lost its way)
            let resumable =
                stopped.filter(|c| capped(c) && !r.converged(tol) && r.status != STOPPED_ABOVE);
            match resumable {
                Some(StageResult {
                    x,
                    multipliers: Some(m),
                    ..
                }) => {
                    let max_iter = config.solver.max_iter;
                    let more = warm_stage(config, full, &x, &m, max_iter, progress, seed, "warm+");
                    iterations += more.iterations;
                    wall += more.wall;
                    if more.converged(tol) || (!r.solver_success && more.violation < r.violation) {
                        more
                    } else {
                        r
                    }
                }
                _ => r,
            }
        }
    };
    // Polish: a point that stopped at Ipopt's acceptable level (or that drifted from the
    // values Ipopt last saw) is re-solved warm, to a full Solve_Succeeded when it can.
    let stopped_early = r.status == "Solved_To_Acceptable_Level"
        || (r.status == "Solve_Succeeded" && r.violation > tol);
    let polish = config.strategy.polish_max_iter > 0 && r.usable() && stopped_early;
    if polish {
        full.set_start(r.x.clone());
        let mut opts = gaitopt_ipopt::Options {
            max_iter: config.strategy.polish_max_iter,
            ..warm_options(&config.solver, r.multipliers.is_some())
        };
        // at a point this close to an optimum, Ipopt's second-order corrections make the
        // iterates zigzag along a nearly flat valley (full corrected steps alternating
        // with halved ones): 300 iterations without convergence from Fig. S3's
        // force-squared optimum at lambda 0.9, where without them it took 45
        // (docs/solve.md, "Solver settings"); a `max_soc` of the user's own stays
        raw_unless_set(&mut opts, "max_soc", gaitopt_ipopt::RawValue::Int(0));
        let p = with_warm_hessian(config, full, |full| {
            run_stage(
                full,
                &opts,
                r.multipliers.as_ref(),
                Runaway::of(config),
                progress,
                seed,
                "polish",
            )
        });
        iterations += p.iterations;
        wall += p.wall;
        if p.converged(tol) || (!r.converged(tol) && p.violation < r.violation) {
            r = p;
        }
    }
    let converged = r.converged(tol);
    SeedResult {
        seed,
        origin: Origin::Guess {
            member: seed,
            params: Default::default(),
        },
        screened: None,
        result: r,
        converged,
        iterations,
        wall,
    }
}

/// The path without the neighbour's multipliers: the (perturbed) start, the stages before
/// the full problem (`pre`: one sub-step, then the intermediate resolution, each warm from
/// the one before; skipped for an unperturbed solved start without multipliers), then the
/// full problem. Returns the full stage with the iterations and
/// wall time of all stages.
fn cold_path(
    config: &Config,
    seed: u32,
    start: &Start,
    full: &mut GaitNlp,
    pre: &mut [GaitNlp],
    progress: &mut dyn Progress,
) -> (StageResult, usize, Duration) {
    let layout = full.layout;
    let nm = full.problem.model.muscles().len();
    let mut from = {
        let (lo, hi) = full.variable_bounds();
        perturb(start.point, &layout, (lo, hi), start.perturbation, nm)
    };
    let (mut iterations, mut wall) = (0, Duration::ZERO);
    // multipliers for the next stage, with the rows of the stage they come from
    let mut warm: Option<(Multipliers, Option<RowMeta>)> = None;
    // a screened start goes on from where its screening stopped, barrier included
    let mut mu_init = None;
    if let Some(s) = start.screened {
        from = s.x.clone();
        // its multipliers fit the one-sub-step stage that goes on from it (without that
        // stage, the full problem starts from the point alone)
        warm = s
            .multipliers
            .clone()
            .filter(|m| pre.first().is_some_and(|c| c.num_rows() == m.g.len()))
            .map(|m| (m, None));
        mu_init = Some(if s.mu.is_finite() {
            s.mu.max(1e-6)
        } else {
            1e-6
        })
        .filter(|_| warm.is_some());
    }
    let adapt = |nlp: &GaitNlp, warm: Option<(Multipliers, Option<RowMeta>)>| match warm {
        Some((m, Some(rows))) => nlp.adapt_multipliers(m, &rows),
        Some((m, None)) => Some(m),
        None => None,
    };
    full.reset_hessian();
    // an unperturbed start from a solution without multipliers that fit (an ideal-torque
    // optimum starting an impedance problem, a solution of another model or symmetry) is
    // already a point of the full grid: a one-sub-step stage would first move it to the
    // coarse grid's integration error and lose it there
    let on_full_grid = start.warm_started
        && start.perturbation == 0
        && start.multipliers.is_none()
        && start.screened.is_none();
    let pre = if on_full_grid { &mut [][..] } else { pre };
    // a start replayed from another speed is a point of the full grid too, off this
    // problem's dynamics by the speed change: the intermediate stage takes it from there.
    // On 16 of Fig. 4B's neighbour starts this took 24% less time than the one-sub-step
    // stage first, and found as many lower optima (docs/solve.md, "Starts from another
    // speed skip the one-sub-step stage")
    let pre = match pre {
        [_, rest @ ..] if start.replayed && start.perturbation == 0 && !rest.is_empty() => rest,
        all => all,
    };
    // the intermediate stage's result, for `strategy.stop_above`
    let mut middle = None;
    for (i, c) in pre.iter_mut().enumerate() {
        c.reset_hessian();
        c.set_start(from.clone());
        let m = adapt(c, warm.clone());
        let max_iter = config.strategy.coarse_max_iter;
        let mut opts = if i == 0 && mu_init.is_none() {
            config.solver.clone()
        } else {
            warm_options(&config.solver, m.is_some())
        };
        opts.max_iter = max_iter;
        if let Some(mu) = mu_init {
            opts.mu_init = mu;
        }
        let one_substep = c.problem.substeps == 1;
        let label = if one_substep { "coarse" } else { "middle" };
        let r = run_stage(
            c,
            &opts,
            m.as_ref(),
            Runaway::of(config),
            progress,
            seed,
            label,
        );
        iterations += r.iterations;
        wall += r.wall;
        if !r.usable() {
            break;
        }
        from = r.x.clone();
        warm = r.multipliers.clone().map(|m| (m, Some(c.rows().clone())));
        mu_init = None;
        if !one_substep {
            middle = Some(r);
        }
    }
    if let Some(r) = middle.filter(|r| above_target(config, r)) {
        return (
            StageResult {
                status: STOPPED_ABOVE.into(),
                solver_success: false,
                ..r
            },
            iterations,
            wall,
        );
    }
    full.set_start(from);
    let warm = adapt(full, warm);
    // without multipliers, a start taken straight to the full problem gets the solver's own
    // barrier and bound push: the warm ones (barrier 1e-6, push 1e-8) with zero multipliers
    // send Ipopt into restoration from a solution at a neighbouring lambda
    let mut opts = if warm.is_some() || (start.warm_started && !on_full_grid) {
        warm_options(&config.solver, warm.is_some())
    } else {
        config.solver.clone()
    };
    if let Some(mu) = mu_init {
        opts.mu_init = mu;
    }
    let guard = Runaway::of(config);
    let r = run_stage(full, &opts, warm.as_ref(), guard, progress, seed, "full");
    iterations += r.iterations;
    wall += r.wall;
    (r, iterations, wall)
}

/// Combines seed results: the best converged seed and how many reach it.
pub fn summarize(config: &Config, seeds: Vec<SeedResult>, wall: Duration) -> RunOutcome {
    assert!(!seeds.is_empty(), "at least one seed");
    let best = pick_best(&seeds);
    let best_obj = seeds[best].result.objective;
    let reach = config.strategy.reach_tolerance;
    let seeds_reaching_best = if seeds[best].converged {
        seeds
            .iter()
            .filter(|s| s.converged && s.result.objective <= best_obj + reach * best_obj.abs())
            .count()
    } else {
        0
    };
    RunOutcome {
        seeds,
        best,
        seeds_reaching_best,
        starts_screened: 0,
        seeds_lost: Vec::new(),
        wall,
    }
}

/// Best converged seed by objective, else the one with the smallest violation.
fn pick_best(seeds: &[SeedResult]) -> usize {
    let by = |f: &dyn Fn(&SeedResult) -> f64, filter: &dyn Fn(&SeedResult) -> bool| {
        seeds
            .iter()
            .enumerate()
            .filter(|(_, s)| filter(s))
            .min_by(|a, b| f(a.1).total_cmp(&f(b.1)))
            .map(|(i, _)| i)
    };
    by(&|s| s.result.objective, &|s| s.converged)
        .or_else(|| by(&|s| s.result.violation, &|s| !s.result.x.is_empty()))
        .unwrap_or(0)
}
