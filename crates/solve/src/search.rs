//! Searching for the best optimum: which starts a solve has, the cheap screening of many
//! starts on the one-sub-step problem, and the choice of the starts that are refined.
//!
//! Without `--init`, seed `k` starts from member `k` of the guess family
//! ([`GuessParams::member`]; member 0 is the original built-in guess). When
//! `strategy.starts` exceeds `seeds`, all `strategy.starts` members are first screened:
//! each is solved on the one-sub-step problem for at most `strategy.screen_max_iter`
//! iterations, and the `seeds` best by [`rank`] are refined through the full path
//! ([`crate::run::refine`]). With `--init` files, seed `k < files` is file `k` and
//! further seeds perturb the files in turn (no screening: the files are solved points).

use crate::config::Config;
use crate::run::{
    hessian_threads, run_stage, stage_problem, summarize, InitStart, Progress, RunError,
    RunOutcome, Runaway, StageResult,
};
use crate::solution::{multiplier_record, multipliers_of_record};
use gaitopt_ipopt::Multipliers;
use gaitopt_results::solution::SeedOrigin;
use gaitopt_results::ScreenedStart;
use gaitopt_transcription::guess::{guess_from, GuessParams};
use gaitopt_transcription::{GaitNlp, GaitProblem};
use std::time::{Duration, Instant};

/// Where a seed started.
#[derive(Clone, Debug, PartialEq)]
pub enum Origin {
    /// Member `member` of the guess family with these parameters.
    Guess {
        /// Member number (0 = the original built-in guess).
        member: u32,
        /// Its parameters.
        params: GuessParams,
    },
    /// An `--init` file, perturbed by perturbation number `perturbation` (0 = as read).
    Init {
        /// The file.
        file: String,
        /// Random perturbation number (0 = none).
        perturbation: u32,
    },
}

impl Origin {
    /// The record of `status.seeds[].origin`.
    pub fn to_record(&self) -> SeedOrigin {
        match self {
            Origin::Guess { member, params } => SeedOrigin::Guess {
                member: *member,
                stride_time: params.stride_time,
                stance_height: params.stance_height,
                duty: params.duty,
                lean: params.lean,
            },
            Origin::Init { file, perturbation } => SeedOrigin::Init {
                file: file.clone(),
                perturbation: *perturbation,
            },
        }
    }

    /// Reads [`Origin::to_record`] back.
    pub fn from_record(r: &SeedOrigin) -> Self {
        match r {
            SeedOrigin::Guess {
                member,
                stride_time,
                stance_height,
                duty,
                lean,
            } => Origin::Guess {
                member: *member,
                params: GuessParams {
                    stride_time: *stride_time,
                    stance_height: *stance_height,
                    duty: *duty,
                    lean: *lean,
                },
            },
            SeedOrigin::Init { file, perturbation } => Origin::Init {
                file: file.clone(),
                perturbation: *perturbation,
            },
        }
    }
}

/// One start before any solve.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Seed number.
    pub seed: u32,
    /// Where it comes from.
    pub origin: Origin,
    /// Its point (before perturbation).
    pub x: Vec<f64>,
    /// Multipliers of a solved neighbour (`--init` files that store them).
    pub multipliers: Option<Multipliers>,
    /// `x` is a solved neighbour's.
    pub warm_started: bool,
    /// `x` is a solution at another speed replayed at this problem's
    /// ([`crate::init::replay_at_speed`]): a point of the full grid, but no solution.
    pub replayed: bool,
    /// The neighbour's `lambda`, when only `lambda` differs from this problem.
    pub source_lambda: Option<f64>,
    /// Random perturbation number applied to `x` (0 = none).
    pub perturbation: u64,
}

/// The screening stage of a refined seed, as reported.
#[derive(Clone, Debug, PartialEq)]
pub struct ScreenInfo {
    /// Solver status.
    pub status: String,
    /// Objective at the screened point.
    pub objective: f64,
    /// Largest violation at the screened point.
    pub violation: f64,
    /// Iterations.
    pub iterations: usize,
}

impl ScreenInfo {
    /// Of a screening stage.
    pub fn of(r: &StageResult) -> Self {
        Self {
            status: r.status.clone(),
            objective: r.objective,
            violation: r.violation,
            iterations: r.iterations,
        }
    }
}

/// Number of refined seeds: `seeds` (`strategy.init_seeds` when it is given and there are
/// `--init` files), or every `--init` file when there are more.
pub fn refined_count(config: &Config, n_init: usize) -> u32 {
    let wanted = match config.strategy.init_seeds {
        Some(k) if n_init > 0 => k,
        _ => config.seeds,
    };
    wanted.max(n_init as u32)
}

/// Number of family members screened before `refined_count` of them are refined; 0 when
/// nothing is screened (with `--init` files, or when `strategy.starts <= seeds`).
pub fn screened_count(config: &Config, n_init: usize) -> u32 {
    if n_init > 0 || config.strategy.starts <= config.seeds {
        0
    } else {
        config.strategy.starts
    }
}

/// The start of seed `seed`.
pub fn candidate(
    config: &Config,
    problem: &GaitProblem,
    inits: &[InitStart],
    seed: u32,
) -> Result<Candidate, RunError> {
    let _ = config;
    if inits.is_empty() {
        let params = GuessParams::member(seed);
        params
            .validate()
            .map_err(|e| RunError::Init(e.to_string()))?;
        let layout = problem.layout();
        return Ok(Candidate {
            seed,
            origin: Origin::Guess {
                member: seed,
                params,
            },
            x: guess_from(problem, &layout, &params),
            multipliers: None,
            warm_started: false,
            replayed: false,
            source_lambda: None,
            perturbation: 0,
        });
    }
    let n = inits.len() as u32;
    let init = &inits[(seed % n) as usize];
    let perturbation = seed / n;
    Ok(Candidate {
        seed,
        origin: Origin::Init {
            file: init.file.clone(),
            perturbation,
        },
        x: init.start.x.clone(),
        multipliers: init.start.multipliers.clone(),
        // a start replayed from another speed is no solution of this problem
        warm_started: init.start.replayed_from.is_none(),
        replayed: init.start.replayed_from.is_some(),
        source_lambda: init.start.source_lambda,
        perturbation: u64::from(perturbation),
    })
}

/// One screened start.
#[derive(Clone, Debug)]
pub struct Screened {
    /// Seed (family member) number.
    pub seed: u32,
    /// The screening stage.
    pub result: StageResult,
}

/// Screens the family members `seeds` on the one-sub-step problem (with the tendon of
/// `strategy.screen_tendon`, when given), each for at most `strategy.screen_max_iter`
/// iterations (and at most `solver.max_iter`), from its guess with the solver's own
/// options.
pub fn screen(
    config: &Config,
    problem: &GaitProblem,
    seeds: &[u32],
    progress: &mut dyn Progress,
) -> Result<Vec<Screened>, RunError> {
    let coarse = GaitProblem {
        tendon: config.strategy.screen_tendon.unwrap_or(problem.tendon),
        ..stage_problem(config, problem, 1)
    };
    let mut out = Vec::with_capacity(seeds.len());
    let mut nlp: Option<GaitNlp> = None;
    for &seed in seeds {
        let c = candidate(config, problem, &[], seed)?;
        let nlp = match nlp.as_mut() {
            Some(n) => {
                n.set_start(c.x.clone());
                n
            }
            None => {
                let mut n = GaitNlp::new(coarse.clone(), c.x.clone())?;
                if config.solver.hessian == gaitopt_ipopt::Hessian::Exact {
                    n.set_hessian(config.strategy.hessian);
                    n.set_hessian_threads(hessian_threads(config));
                }
                nlp.insert(n)
            }
        };
        nlp.reset_hessian();
        let opts = gaitopt_ipopt::Options {
            // never longer than the solver's own limit (tiny test problems)
            max_iter: config.strategy.screen_max_iter.min(config.solver.max_iter),
            ..config.solver.clone()
        };
        let result = run_stage(
            nlp,
            &opts,
            None,
            Runaway::of(config),
            progress,
            seed,
            "screen",
        );
        out.push(Screened { seed, result });
    }
    Ok(out)
}

/// The objective of a screened point that ranks by objective: usable, finite, violating
/// the constraints by at most `screen_violation`.
fn feasible_objective(r: &StageResult, screen_violation: f64) -> Option<f64> {
    (r.usable() && r.objective.is_finite() && r.violation <= screen_violation)
        .then_some(r.objective)
}

/// The order in which screened starts are refined, best first: first the starts whose
/// screened point violates the constraints by at most `strategy.screen_violation`, by
/// objective; then the others by violation; starts whose evaluation failed last. Ties
/// keep the seed order.
pub fn rank(screened: &[Screened], screen_violation: f64) -> Vec<u32> {
    let key = |s: &Screened| {
        let r = &s.result;
        if let Some(objective) = feasible_objective(r, screen_violation) {
            (0, objective)
        } else if r.usable() && r.objective.is_finite() {
            (1, r.violation)
        } else {
            (2, f64::INFINITY)
        }
    };
    let mut order: Vec<&Screened> = screened.iter().collect();
    order.sort_by(|a, b| {
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0)
            .then(ka.1.total_cmp(&kb.1))
            .then(a.seed.cmp(&b.seed))
    });
    order.into_iter().map(|s| s.seed).collect()
}

/// The whole search in this process: the starts, their screening when there is one, the
/// refinement of the chosen ones.
pub fn run(
    config: &Config,
    inits: &[InitStart],
    progress: &mut dyn Progress,
) -> Result<RunOutcome, RunError> {
    let t0 = Instant::now();
    let problem = config.problem()?;
    let refine_n = refined_count(config, inits.len());
    let screen_n = screened_count(config, inits.len());
    let chosen: Vec<(u32, Option<StageResult>)> = if screen_n > 0 {
        let all: Vec<u32> = (0..screen_n).collect();
        let screened = screen(config, &problem, &all, progress)?;
        choose(&screened, config, refine_n)
    } else {
        (0..refine_n).map(|k| (k, None)).collect()
    };
    let cands = chosen
        .into_iter()
        .map(|(k, s)| candidate(config, &problem, inits, k).map(|c| (c, s)))
        .collect::<Result<Vec<_>, _>>()?;
    let seeds = crate::run::refine(config, &problem, &cands, progress)?;
    let mut outcome = summarize(config, seeds, t0.elapsed());
    outcome.starts_screened = screen_n as usize;
    Ok(outcome)
}

/// Two feasible screened points whose objectives agree within this (relative) are taken
/// for one basin when choosing the starts to refine.
pub const SAME_SCREENED_BASIN: f64 = 1e-3;

/// The `n` screened starts to refine, with their screening results: in [`rank`] order,
/// one start per basin first (a feasible screened point whose objective is within
/// [`SAME_SCREENED_BASIN`] of one already chosen is the same basin, and waits), then the
/// waiting ones in rank order. Refining three starts of one screened basin mostly refines
/// one gait three times; the next basin down may hold the better optimum.
pub fn choose(screened: &[Screened], config: &Config, n: u32) -> Vec<(u32, Option<StageResult>)> {
    let result = |k: u32| screened.iter().find(|s| s.seed == k).map(|s| &s.result);
    let mut picked: Vec<u32> = Vec::new();
    let mut basins: Vec<f64> = Vec::new();
    let mut waiting: Vec<u32> = Vec::new();
    for k in rank(screened, config.strategy.screen_violation) {
        match result(k).and_then(|r| feasible_objective(r, config.strategy.screen_violation)) {
            Some(f)
                if basins
                    .iter()
                    .any(|&g| (f - g).abs() <= SAME_SCREENED_BASIN * f.abs().max(g.abs())) =>
            {
                waiting.push(k)
            }
            found => {
                basins.extend(found);
                picked.push(k);
            }
        }
    }
    picked
        .into_iter()
        .chain(waiting)
        .take(n as usize)
        .map(|k| (k, result(k).cloned()))
        .collect()
}

impl Screened {
    /// The record a screening worker writes (`screen.json`, `screened.json`).
    pub fn to_record(&self) -> ScreenedStart {
        let r = &self.result;
        let finite = |v: f64| v.is_finite().then_some(v);
        ScreenedStart {
            seed: self.seed,
            status: r.status.clone(),
            solver_success: r.solver_success,
            objective: finite(r.objective),
            violation: finite(r.violation),
            iterations: r.iterations,
            wall_seconds: r.wall.as_secs_f64(),
            mu: finite(r.mu),
            x: r.x.clone(),
            multipliers: multiplier_record(r.multipliers.as_ref(), r.x.len()),
        }
    }

    /// A screened start read back from its record: a value that failed is infinite
    /// (unranked), an unknown barrier NaN.
    pub fn from_record(r: ScreenedStart) -> Self {
        let failed = |v: Option<f64>| v.unwrap_or(f64::INFINITY);
        Screened {
            seed: r.seed,
            result: StageResult {
                status: r.status,
                solver_success: r.solver_success,
                objective: failed(r.objective),
                violation: failed(r.violation),
                solver_violation: failed(r.violation),
                iterations: r.iterations,
                wall: Duration::from_secs_f64(r.wall_seconds.max(0.0)),
                eval: Duration::ZERO,
                x: r.x,
                multipliers: multipliers_of_record(&r.multipliers),
                mu: r.mu.unwrap_or(f64::NAN),
                high_regularization_run: 0,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn screened(seed: u32, objective: f64, violation: f64) -> Screened {
        Screened {
            seed,
            result: StageResult {
                status: "Maximum_Iterations_Exceeded".into(),
                solver_success: false,
                objective,
                violation,
                solver_violation: violation,
                iterations: 150,
                wall: Duration::ZERO,
                eval: Duration::ZERO,
                x: vec![0.0; 3],
                multipliers: None,
                mu: 1e-3,
                high_regularization_run: 0,
            },
        }
    }

    #[test]
    fn feasible_starts_rank_by_objective_before_the_others_by_violation() {
        let s = vec![
            screened(0, 0.30, 1e-6),
            screened(1, 0.10, 1e-1),
            screened(2, 0.20, 1e-5),
            screened(3, 0.05, 1e-2),
            screened(4, f64::INFINITY, f64::INFINITY),
        ];
        assert_eq!(rank(&s, 1e-4), vec![2, 0, 3, 1, 4]);
        // a looser threshold lets the cheaper, less feasible starts in
        assert_eq!(rank(&s, 0.2), vec![3, 1, 2, 0, 4]);
    }

    #[test]
    fn the_refined_starts_take_one_screened_basin_each_before_a_second_of_any() {
        // the screening of the default case (2026-12-24): the three lowest screened
        // points are one basin (they refine to 0.1771), the next ones lead elsewhere
        let s = vec![
            screened(0, 0.158366, 1e-8),
            screened(2, 0.171500, 1e-8),
            screened(3, 0.171465, 1e-8),
            screened(5, 0.163017, 1e-8),
            screened(6, 0.169895, 1e-8),
            screened(11, 0.158382, 1e-8),
            screened(13, 0.171560, 1e-8),
            screened(15, 0.158365, 1e-8),
            screened(7, 0.150000, 1e-1),
        ];
        let config = Config::default();
        let chosen = |n| {
            choose(&s, &config, n)
                .into_iter()
                .map(|(k, _)| k)
                .collect::<Vec<_>>()
        };
        assert_eq!(rank(&s, 1e-3), vec![15, 0, 11, 5, 6, 3, 2, 13, 7]);
        // 15, 5, 6 and 3 are four basins; 7 is infeasible, a basin of its own
        assert_eq!(chosen(4), vec![15, 5, 6, 3]);
        assert_eq!(chosen(6), vec![15, 5, 6, 3, 7, 0]);
        assert_eq!(chosen(9), vec![15, 5, 6, 3, 7, 0, 11, 2, 13]);
    }

    #[test]
    fn warm_started_solves_refine_init_seeds_when_given() {
        let mut config = Config {
            seeds: 4,
            ..Config::default()
        };
        assert_eq!(refined_count(&config, 0), 4);
        assert_eq!(refined_count(&config, 1), 4);
        config.strategy.init_seeds = Some(1);
        assert_eq!(refined_count(&config, 0), 4);
        assert_eq!(refined_count(&config, 1), 1);
        assert_eq!(refined_count(&config, 3), 3);
    }

    #[test]
    fn origins_and_screened_points_round_trip_through_json() {
        for o in [
            Origin::Guess {
                member: 7,
                params: GuessParams::member(7),
            },
            Origin::Init {
                file: "a/solution.json".into(),
                perturbation: 2,
            },
        ] {
            assert_eq!(Origin::from_record(&o.to_record()), o);
        }
        let s = screened(3, 0.2, 1e-5);
        let text = serde_json::to_string(&s.to_record()).unwrap();
        let back = Screened::from_record(serde_json::from_str(&text).unwrap());
        assert_eq!(back.seed, 3);
        assert_eq!(back.result.objective, 0.2);
        assert_eq!(back.result.x, s.result.x);
    }
}
