//! Integration refinement: a solution that `gaitopt verify`'s finer integration disagrees
//! with is solved once more with shorter RK4 sub-steps.
//!
//! An optimiser exploits every error of the integration it is given. Four sub-steps per
//! segment hold the default gait to a state drift of about 2e-3 against an integration 16
//! times finer; but the slowest walk of Fig. 4B (0.7 m/s, longer phases) drifted by up to
//! 1.3e-2, and the force-squared cost's optima at low lambda let the stance contact points
//! drift by 1.5e-3 (both beyond what `verify` allows) and were 2.4% cheaper than the same
//! problem solved with 6 sub-steps (docs/solve.md, "Integration refinement"). Raising
//! `substeps` for every job would cost every job; so after the search, the best solution
//! is checked, and only when an integration check fails ([`integration_failures`]: state
//! drift, stance contact drift, costs recomputed, swing clearance on the fine path) is it
//! re-solved with
//! `strategy.refine_substeps` sub-steps, warm from its own primal-dual point. The
//! clearance samples per segment are kept (`clearance_per_substep` scaled down when the
//! counts divide), so the rows, and with them the multipliers, keep their shape. When a
//! swing point dipped below the floor on the fine path, the clearance margin is raised
//! as well ([`with_raised_margin`]): finer sub-steps do not lift a dip between samples.
//!
//! The refined solution is the result: its file records the refined `substeps` and
//! `clearance_per_substep`, what the config asked for in `refined_from` (configs are
//! compared as asked for, [`crate::config::problem_without`]), and the refinement in
//! `status.refinement`. A refinement that does not converge is recorded and the search's
//! solution kept.

use crate::config::{Config, Discretisation, Substeps};
use crate::run::{solve_seeds, InitStart, Progress, RunError, RunOutcome, WarmStart};
use crate::verify::{deepest_penetration_m, integration_failures, verify_solution, Tolerances};
use gaitopt_results::solution::RefinementRecord;
use gaitopt_results::SolutionFile;
use std::path::Path;

/// The refined config of `config` (whose problem has `substeps` sub-steps), or `None`
/// when `strategy.refine_substeps` is not above them.
pub fn refined_config(config: &Config, substeps: usize) -> Option<Config> {
    let to = config.strategy.refine_substeps;
    if to <= substeps {
        return None;
    }
    let per_segment = substeps * config.clearance_per_substep;
    let per_substep = if per_segment % to == 0 && per_segment >= to {
        per_segment / to
    } else {
        config.clearance_per_substep
    };
    let mut refined = config.clone();
    refined.refined_from = Some(config.refined_from.unwrap_or(Discretisation {
        substeps: config.substeps,
        clearance_per_substep: config.clearance_per_substep,
        clearance_margin: None,
    }));
    refined.substeps = Substeps::Count(to);
    refined.clearance_per_substep = per_substep;
    Some(refined)
}

/// The refined config that a solve from a refined solution takes at once (with
/// `strategy.inherit_refinement`): when one of
/// `inits` was refined to `strategy.refine_substeps` sub-steps (a neighbour along a chain,
/// or the job that a certification re-solve starts from), this solve, of a problem of
/// `substeps` sub-steps, would most likely fail the same integration check, and its own
/// optimum at `substeps` is a poor start for the refinement: along Fig. S3's force-squared
/// chain, each job's search at 4 sub-steps followed by its refinement took 330-4530
/// iterations, where a warm step at 8 sub-steps from the refined neighbour took 211
/// (docs/solve.md, "Integration refinement"). `None`: no refined start, or refinement off
/// or not above `substeps`.
pub fn inherited(config: &Config, substeps: usize, inits: &[InitStart]) -> Option<Config> {
    if !config.strategy.inherit_refinement {
        return None;
    }
    let to = config.strategy.refine_substeps;
    let from_refined = inits.iter().any(|i| i.start.refined_substeps == Some(to));
    refined_config(config, substeps).filter(|_| from_refined)
}

/// A finished refinement: the config and outcome to document (the refined ones when it
/// converged, else the search's) and its record.
pub struct Refined {
    /// Config of the documented solution.
    pub config: Config,
    /// Outcome of the documented solution.
    pub outcome: RunOutcome,
    /// What the refinement did.
    pub record: RefinementRecord,
}

/// Checks `doc` (the solution document of `outcome` under `config`, whose problem has
/// `substeps` sub-steps) with `verify`'s integration checks and, when one fails and
/// `strategy.refine_substeps` allows, re-solves the best seed's point with finer
/// sub-steps. `None`: nothing to refine (the search did not converge, refinement is off
/// or not above `substeps`, or the checks pass).
pub fn refine(
    config: &Config,
    substeps: usize,
    outcome: &RunOutcome,
    doc: &SolutionFile,
    progress: &mut dyn Progress,
) -> Result<Option<Refined>, RunError> {
    let best = outcome.best();
    // the check only where a refinement could follow it (a passive foot's 8-30
    // sub-steps are not below the paper configs' 8)
    let Some(refined) = refined_config(config, substeps).filter(|_| best.converged) else {
        return Ok(None);
    };
    let tol = Tolerances::default();
    let report = verify_solution(doc, Path::new("(the search's solution)"), tol)
        .map_err(|e| RunError::Init(format!("integration check of the solution: {e}")))?;
    let failed = integration_failures(&report, &tol);
    if failed.is_empty() {
        return Ok(None);
    }
    let refined = with_raised_margin(refined, deepest_penetration_m(&report), &tol);
    // one seed from the search's best point, whatever the config's seed counts
    let mut one_seed = refined.clone();
    one_seed.seeds = 1;
    one_seed.strategy.init_seeds = Some(1);
    let start = WarmStart {
        x: best.result.x.clone(),
        multipliers: best.result.multipliers.clone(),
        source_lambda: None,
        replayed_from: None,
        refined_substeps: None,
    };
    let run = solve_seeds(&one_seed, Some(start), &[0], progress)?;
    let new = run.best();
    let record = RefinementRecord {
        failed,
        substeps: [substeps as u64, refined.substeps.resolve(substeps) as u64],
        clearance_per_substep: [
            config.clearance_per_substep as u64,
            refined.clearance_per_substep as u64,
        ],
        clearance_margin: (refined.clearance_margin != config.clearance_margin)
            .then_some([config.clearance_margin, refined.clearance_margin]),
        objective: [finite(best.result.objective), finite(new.result.objective)],
        status: new.result.status.clone(),
        converged: new.converged,
        iterations: new.iterations as u64,
        wall_seconds: new.wall.as_secs_f64(),
        passed: false,
    };
    if !new.converged {
        return Ok(Some(Refined {
            config: config.clone(),
            outcome: outcome.clone(),
            record,
        }));
    }
    // the search's seeds stay as they were found; the best one ends at the refined point
    let mut documented = outcome.clone();
    let seed = &mut documented.seeds[outcome.best];
    seed.result = new.result.clone();
    seed.iterations += new.iterations;
    seed.wall += new.wall;
    documented.wall += run.wall;
    Ok(Some(Refined {
        config: refined,
        outcome: documented,
        record,
    }))
}

/// `refined` with its clearance margin raised when a swing point of the search's solution
/// went `depth_m` below the clearance on the fine integration, more than `tol` allows.
///
/// Finer sub-steps do not lift a dip between the clearance samples: force-squared lambda
/// 0.99 of Fig. S3 (all.sh at eeb4348) had a toe 0.13 mm below the floor at 4 sub-steps
/// and 0.14 mm at 8, in its 1.16-long swing phase, 16 samples per segment either way.
/// Denser samples put near-duplicate rows into the phases of minimum duration (there the
/// refinement's warm stage climbed 14% above the search's objective with the dual
/// infeasibility at 6e13 before it was stopped). So the samples stay and every clearance
/// row asks for the margin plus 1.2 times the depth, in steps of 0.01 mm (the segments a
/// point lifts off or touches down in excepted, as for `clearance_margin` itself); the
/// refined problem records the config's margin in `refined_from`. Only for a dip between
/// samples (`clearance_per_substep > 0`: with rows at the nodes alone, the dips between
/// them are what was asked for) of at most [`MAX_DIP_M`].
fn with_raised_margin(mut refined: Config, depth_m: f64, tol: &Tolerances) -> Config {
    let between_samples = refined.clearance_per_substep > 0;
    if !between_samples || depth_m.is_nan() || depth_m <= tol.penetration_m || depth_m > MAX_DIP_M {
        return refined;
    }
    let asked = refined.clearance_margin;
    let raised = ((asked + 1.2 * depth_m) / MARGIN_STEP_M).ceil() * MARGIN_STEP_M;
    if let Some(d) = refined.refined_from.as_mut() {
        d.clearance_margin.get_or_insert(asked);
    }
    refined.clearance_margin = raised;
    refined
}

/// The step of a raised clearance margin, m.
const MARGIN_STEP_M: f64 = 1e-5;

/// The deepest dip that raises the margin, m. A deeper one says the clearance samples are
/// too sparse for the gait, not that its path runs a little off them: half a millimetre
/// of margin already costs the default case 2.3% (docs/solve.md, "A margin for the
/// integration error"). Such a solution is refined without it, and `verify` fails it.
const MAX_DIP_M: f64 = 5e-4;

/// Whether a document passes the integration checks (the refined one's answer goes into
/// `status.refinement.passed`).
pub fn passes(doc: &SolutionFile) -> bool {
    let tol = Tolerances::default();
    verify_solution(doc, Path::new("(the refined solution)"), tol)
        .map(|r| integration_failures(&r, &tol).is_empty())
        .unwrap_or(false)
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A config of 4 clearance samples per sub-step asking for a refinement to 8.
    fn asking_for_8() -> Config {
        let mut c = Config {
            clearance_per_substep: 4,
            ..Config::default()
        };
        c.strategy.refine_substeps = 8;
        c.strategy.inherit_refinement = true;
        c
    }

    #[test]
    fn the_refined_config_keeps_the_clearance_samples_per_segment_when_the_counts_divide() {
        let mut c = asking_for_8();
        let r = refined_config(&c, 4).unwrap();
        assert_eq!(r.substeps, Substeps::Count(8));
        assert_eq!(r.clearance_per_substep, 2);
        assert_eq!(
            r.refined_from,
            Some(Discretisation {
                substeps: Substeps::Count(4),
                clearance_per_substep: 4,
                clearance_margin: None,
            })
        );
        // 4 x 4 = 16 samples do not divide into 6 sub-steps: the rate per sub-step stays
        c.strategy.refine_substeps = 6;
        assert_eq!(refined_config(&c, 4).unwrap().clearance_per_substep, 4);
        // not above the problem's own: no refinement
        c.strategy.refine_substeps = 4;
        assert!(refined_config(&c, 4).is_none());
        c.strategy.refine_substeps = 0;
        assert!(refined_config(&c, 4).is_none());
    }

    #[test]
    fn a_start_refined_to_the_configs_sub_steps_passes_them_on() {
        let init = |refined: Option<usize>| InitStart {
            file: "neighbour".into(),
            start: WarmStart {
                x: vec![],
                multipliers: None,
                source_lambda: None,
                replayed_from: None,
                refined_substeps: refined,
            },
        };
        let c = asking_for_8();
        let r = inherited(&c, 4, &[init(None), init(Some(8))]).unwrap();
        assert_eq!(r, refined_config(&c, 4).unwrap());
        // no refined start, one refined to other sub-steps, or refinement off: as asked
        assert!(inherited(&c, 4, &[init(None)]).is_none());
        assert!(inherited(&c, 4, &[init(Some(6))]).is_none());
        assert!(inherited(&c, 4, &[]).is_none());
        let mut off = c.clone();
        off.strategy.refine_substeps = 0;
        assert!(inherited(&off, 4, &[init(Some(8))]).is_none());
        let mut not_asked = c.clone();
        not_asked.strategy.inherit_refinement = false;
        assert!(inherited(&not_asked, 4, &[init(Some(8))]).is_none());
        // a problem already at the refined sub-steps: nothing to take
        assert!(inherited(&c, 8, &[init(Some(8))]).is_none());
    }

    #[test]
    fn a_refined_config_compares_as_the_config_it_was_asked_for() {
        use crate::config::problem_without;
        let c = asking_for_8();
        let r = refined_config(&c, 4).unwrap();
        let asked = serde_json::to_value(&c).unwrap();
        let solved = serde_json::to_value(&r).unwrap();
        assert_ne!(asked, solved);
        assert_eq!(problem_without(&solved, &[]), problem_without(&asked, &[]));
        // a refined config read back is the refined problem
        let back: Config = serde_json::from_value(solved).unwrap();
        assert_eq!(back, r);
        // another problem stays another problem
        let other = Config {
            speed: 0.7,
            ..c.clone()
        };
        let other = serde_json::to_value(refined_config(&other, 4).unwrap()).unwrap();
        assert_ne!(problem_without(&other, &[]), problem_without(&asked, &[]));
    }

    #[test]
    fn a_dip_between_the_samples_raises_the_margin_and_the_problem_compares_as_asked() {
        use crate::config::problem_without;
        let tol = Tolerances::default();
        let c = asking_for_8();
        let r = refined_config(&c, 4).unwrap();
        // within the tolerance (0.1 mm), or above the floor: as refined
        assert_eq!(with_raised_margin(r.clone(), 0.8e-4, &tol), r);
        assert_eq!(with_raised_margin(r.clone(), -1e-3, &tol), r);
        // 0.13 mm down: 1.2 x 0.13 = 0.156, up to 0.16 mm
        let m = with_raised_margin(r.clone(), 1.3e-4, &tol);
        assert!(
            (m.clearance_margin - 1.6e-4).abs() < 1e-12,
            "{}",
            m.clearance_margin
        );
        assert_eq!(m.refined_from.unwrap().clearance_margin, Some(0.0));
        assert_eq!(
            (m.substeps, m.clearance_per_substep),
            (r.substeps, r.clearance_per_substep)
        );
        let asked = serde_json::to_value(&c).unwrap();
        let solved = serde_json::to_value(&m).unwrap();
        assert_eq!(problem_without(&solved, &[]), problem_without(&asked, &[]));
        // a margin asked for already is raised by the depth on top of it
        let mut with = c.clone();
        with.clearance_margin = 5e-4;
        let m = with_raised_margin(refined_config(&with, 4).unwrap(), 1.3e-4, &tol);
        assert!(
            (m.clearance_margin - 6.6e-4).abs() < 1e-12,
            "{}",
            m.clearance_margin
        );
        assert_eq!(m.refined_from.unwrap().clearance_margin, Some(5e-4));
        // a NaN depth is no measured dip; nor is one deeper than half a millimetre, or one
        // between the nodes of a problem with rows at the nodes alone
        assert_eq!(with_raised_margin(r.clone(), f64::NAN, &tol), r);
        assert_eq!(with_raised_margin(r.clone(), 5.1e-4, &tol), r);
        assert!(with_raised_margin(r.clone(), 5.0e-4, &tol).clearance_margin > 0.0);
        let mut nodes_only = r.clone();
        nodes_only.clearance_per_substep = 0;
        assert_eq!(
            with_raised_margin(nodes_only.clone(), 1.3e-4, &tol),
            nodes_only
        );
    }
}
