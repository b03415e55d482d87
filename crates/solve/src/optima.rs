//! Distinct optima: every seed's costs and gait signature (stride time, duty factor of
//! each leg, peak prosthesis torque), and the clustering of the converged seeds into
//! distinct optima.
//!
//! Two converged seeds are the same optimum when their objectives agree within
//! `strategy.reach_tolerance` (relative to the better one) and their signatures within
//! `strategy.optimum_tolerance`: stride time within 1% (relative), each duty factor
//! within 0.01, peak prosthesis torque within 2% of the torque limit (the defaults).
//! Seeds are taken best first; each joins the first optimum whose best seed it matches,
//! else it starts a new one.

use crate::config::{Config, OptimumTolerance};
use crate::run::RunOutcome;
use gaitopt_results::solution::OptimumRecord;
use gaitopt_transcription::{GaitNlp, GaitProblem};

/// The gait of one solution, in a few numbers (non-dimensional).
#[derive(Clone, Debug, PartialEq)]
pub struct Signature {
    /// Stride time.
    pub stride_time: f64,
    /// Duty factor of each leg (model order).
    pub duty: Vec<f64>,
    /// Largest prosthesis torque magnitude over the dense samples (0 without one).
    pub peak_torque: f64,
}

impl Signature {
    /// Of the decision vector `z` of `problem`.
    pub fn of(problem: &GaitProblem, z: &[f64]) -> Self {
        let layout = problem.layout();
        let d: Vec<f64> = (0..layout.phases).map(|k| z[layout.duration(k)]).collect();
        let t: f64 = d.iter().sum();
        let duty = problem
            .model
            .legs()
            .iter()
            .map(|leg| {
                let stance: f64 = problem
                    .phases
                    .iter()
                    .zip(&d)
                    .filter(|(ph, _)| {
                        ph.contacts.contains(leg.heel) || ph.contacts.contains(leg.toe)
                    })
                    .map(|(_, d)| d)
                    .sum();
                stance / t
            })
            .collect();
        let peak_torque = if problem.model.actuators().is_empty() {
            0.0
        } else {
            crate::solution::dense_samples(problem, z, problem.substeps)
                .iter()
                .map(|s| s.torque.abs())
                .fold(0.0, f64::max)
        };
        Self {
            stride_time: t,
            duty,
            peak_torque,
        }
    }

    /// Same gait within `tol` (torque relative to `torque_limit`).
    pub fn matches(&self, other: &Signature, tol: &OptimumTolerance, torque_limit: f64) -> bool {
        (self.stride_time - other.stride_time).abs()
            <= tol.stride_time * self.stride_time.abs().max(other.stride_time.abs())
            && self.duty.len() == other.duty.len()
            && self
                .duty
                .iter()
                .zip(&other.duty)
                .all(|(a, b)| (a - b).abs() <= tol.duty)
            && (self.peak_torque - other.peak_torque).abs() <= tol.peak_torque * torque_limit
    }

    /// As the solution file records it.
    pub fn to_record(&self) -> gaitopt_results::solution::Signature {
        gaitopt_results::solution::Signature {
            stride_time: self.stride_time,
            duty_factor: self.duty.clone(),
            peak_torque: self.peak_torque,
        }
    }
}

/// One seed's result as reported in `status.seeds[]`.
#[derive(Clone, Debug)]
pub struct SeedReport {
    /// Seed number.
    pub seed: u32,
    /// Converged.
    pub converged: bool,
    /// Objective.
    pub objective: f64,
    /// Human cost rate (cost over stride time).
    pub human_cost_rate: f64,
    /// Prosthesis cost rate.
    pub prosthesis_cost_rate: f64,
    /// Gait signature (None when the seed has no point).
    pub signature: Option<Signature>,
}

/// A distinct optimum: its best seed's numbers and every seed that reached it.
#[derive(Clone, Debug)]
pub struct Optimum {
    /// Index into the reports of its best seed.
    pub best: usize,
    /// Indices into the reports of every seed that reached it, best first.
    pub members: Vec<usize>,
}

/// Reports of every seed of `outcome` (costs recomputed at each seed's point).
pub fn seed_reports(problem: &GaitProblem, outcome: &RunOutcome) -> Vec<SeedReport> {
    let mut nlp: Option<GaitNlp> = None;
    outcome
        .seeds
        .iter()
        .map(|s| {
            let x = &s.result.x;
            let mut report = SeedReport {
                seed: s.seed,
                converged: s.converged,
                objective: s.result.objective,
                human_cost_rate: f64::NAN,
                prosthesis_cost_rate: f64::NAN,
                signature: None,
            };
            if x.len() != problem.layout().len() {
                return report;
            }
            let nlp = match nlp.as_mut() {
                Some(n) => n,
                None => match GaitNlp::new(problem.clone(), x.clone()) {
                    Ok(n) => nlp.insert(n),
                    Err(_) => return report,
                },
            };
            if nlp.evaluate(x, false).is_ok() {
                let (cm, cp, t) = nlp.costs();
                report.human_cost_rate = cm / t;
                report.prosthesis_cost_rate = cp / t;
            }
            report.signature = Some(Signature::of(problem, x));
            report
        })
        .collect()
}

/// Clusters the converged reports into distinct optima, best first.
pub fn cluster(
    reports: &[SeedReport],
    reach_tolerance: f64,
    tol: &OptimumTolerance,
    torque_limit: f64,
) -> Vec<Optimum> {
    let mut order: Vec<usize> = (0..reports.len())
        .filter(|&i| reports[i].converged && reports[i].signature.is_some())
        .collect();
    order.sort_by(|&a, &b| reports[a].objective.total_cmp(&reports[b].objective));
    let mut optima: Vec<Optimum> = Vec::new();
    for i in order {
        let r = &reports[i];
        let sig = r.signature.as_ref().expect("filtered");
        let home = optima.iter_mut().find(|o| {
            let b = &reports[o.best];
            let same_cost =
                (r.objective - b.objective).abs() <= reach_tolerance * b.objective.abs();
            same_cost
                && b.signature
                    .as_ref()
                    .is_some_and(|s| s.matches(sig, tol, torque_limit))
        });
        match home {
            Some(o) => o.members.push(i),
            None => optima.push(Optimum {
                best: i,
                members: vec![i],
            }),
        }
    }
    optima
}

/// Torque limit of the problem's prosthesis (1 without one, so the tolerance is absolute).
pub fn torque_limit(problem: &GaitProblem) -> f64 {
    problem
        .model
        .actuators()
        .first()
        .map_or(1.0, |a| a.torque_limit)
}

/// `status.optima` as JSON, best first.
pub fn optima_records(reports: &[SeedReport], optima: &[Optimum]) -> Vec<OptimumRecord> {
    optima
        .iter()
        .map(|o| {
            let b = &reports[o.best];
            OptimumRecord {
                objective: Some(b.objective),
                human_cost_rate: Some(b.human_cost_rate),
                prosthesis_cost_rate: Some(b.prosthesis_cost_rate),
                signature: b.signature.as_ref().map(Signature::to_record),
                seeds: o.members.iter().map(|&i| reports[i].seed).collect(),
            }
        })
        .collect()
}

/// Reports and optima of a run.
pub fn analyse(
    config: &Config,
    problem: &GaitProblem,
    outcome: &RunOutcome,
) -> (Vec<SeedReport>, Vec<Optimum>) {
    let reports = seed_reports(problem, outcome);
    let optima = cluster(
        &reports,
        config.strategy.reach_tolerance,
        &config.strategy.optimum_tolerance,
        torque_limit(problem),
    );
    (reports, optima)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(seed: u32, objective: f64, t: f64, duty: [f64; 2], torque: f64) -> SeedReport {
        SeedReport {
            seed,
            converged: true,
            objective,
            human_cost_rate: objective,
            prosthesis_cost_rate: 0.0,
            signature: Some(Signature {
                stride_time: t,
                duty: duty.to_vec(),
                peak_torque: torque,
            }),
        }
    }

    #[test]
    fn equal_optima_group_and_different_ones_separate() {
        let tol = OptimumTolerance::default();
        let limit = 0.25;
        let reports = vec![
            report(0, 0.2076, 3.30, [0.551, 0.583], 0.100),
            // the same optimum, tiny differences
            report(1, 0.20761, 3.301, [0.552, 0.582], 0.101),
            // a cheaper, different gait
            report(2, 0.1800, 3.00, [0.43, 0.64], 0.200),
            // same cost as seed 0 but another stride time: a different optimum
            report(3, 0.2076, 3.60, [0.551, 0.583], 0.100),
            // same gait as 0 but 1% dearer: different
            report(4, 0.2097, 3.30, [0.551, 0.583], 0.100),
            // not converged: in no optimum
            SeedReport {
                converged: false,
                ..report(5, 0.1, 3.3, [0.55, 0.58], 0.1)
            },
            // same as 2 except peak torque 0.2 + 3% of the limit
            report(6, 0.1800, 3.00, [0.43, 0.64], 0.2075),
        ];
        let optima = cluster(&reports, 1e-3, &tol, limit);
        let groups: Vec<Vec<u32>> = optima
            .iter()
            .map(|o| o.members.iter().map(|&i| reports[i].seed).collect())
            .collect();
        assert_eq!(groups.len(), 5, "{groups:?}");
        assert_eq!(groups[0].len(), 1);
        assert!(groups
            .iter()
            .any(|g| g.len() == 2 && g.contains(&0) && g.contains(&1)));
        assert!(groups.iter().all(|g| !g.contains(&5)));
        assert!(groups.iter().any(|g| g == &vec![3]));
        assert!(groups.iter().any(|g| g == &vec![4]));
        // best first
        for w in optima.windows(2) {
            assert!(reports[w[0].best].objective <= reports[w[1].best].objective);
        }
        // a looser torque tolerance merges 2 and 6
        let loose = OptimumTolerance {
            peak_torque: 0.05,
            ..tol
        };
        assert_eq!(cluster(&reports, 1e-3, &loose, limit).len(), 4);
    }
}
