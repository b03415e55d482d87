//! `gaitopt verify`: re-integrates a solution's controls from each segment start with a
//! much finer integrator and checks drift, constraints, costs and the swing feet's
//! clearance of the floor between the samples the constraints look at. It also measures
//! how far each joint goes past its range of motion between the nodes, where the problem
//! does not bound it (the bounds are on the node states): reported, not a failed check
//! (see [`RangeExcursion`]).

use crate::clearance::{swing_clearance, FootClearance};
use crate::config::{Config, ConfigError};
use gaitopt_model::{impact, point_state, Data, ModelError};
use gaitopt_results::{ResultsError, SolutionFile};
use gaitopt_transcription::integrate::{Integrator, Sample, SegmentInput, SegmentResult};
use gaitopt_transcription::{EvalFailure, GaitNlp};
use std::path::{Path, PathBuf};
use thiserror::Error;

mod drive;
mod impedance;
pub use drive::DriveExcursion;
pub use impedance::LawMismatch;

/// Why a solution file could not be verified (a failed check is not an error: it is in
/// the [`Report`]).
#[derive(Debug, Error)]
pub enum VerifyError {
    /// The file cannot be read, or a field is missing or mistyped.
    #[error(transparent)]
    Read(#[from] ResultsError),
    /// Its `problem` section is not a config.
    #[error("{}: problem section: {source}", path.display())]
    Problem {
        /// The file.
        path: PathBuf,
        /// Cause.
        source: serde_json::Error,
    },
    /// The recorded config does not make a problem.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The decision vector does not fit the problem.
    #[error("decision vector has {found} entries, problem needs {needed}")]
    Length {
        /// Entries in the file.
        found: usize,
        /// Entries of the problem.
        needed: usize,
    },
    /// The stored point cannot be evaluated.
    #[error(transparent)]
    Eval(#[from] EvalFailure),
    /// A segment cannot be integrated.
    #[error("phase {phase} segment {seg}: {source}")]
    Integrate {
        /// Phase index.
        phase: usize,
        /// Segment index.
        seg: usize,
        /// Cause.
        source: ModelError,
    },
    /// A collision map failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The swing clearance cannot be measured.
    #[error("{0}")]
    Clearance(String),
}

/// Verification tolerances.
#[derive(Clone, Copy, Debug)]
pub struct Tolerances {
    /// Sub-steps of the fine integrator as a multiple of the solve's.
    pub refine: usize,
    /// Largest allowed end-of-segment state difference between fine and solve integrators.
    pub state_drift: f64,
    /// Largest allowed constraint violation of the stored point.
    pub constraint: f64,
    /// Largest allowed relative difference of the recomputed costs.
    pub cost: f64,
    /// Largest allowed drift of stance contact points (position and velocity).
    pub contact_drift: f64,
    /// Deepest allowed penetration of a swing heel or toe below the clearance, m, on the
    /// fine integration (between the samples the constraint rows look at).
    pub penetration_m: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            refine: crate::clearance::FINE_REFINE,
            // 1e-2 non-dimensional: 0.57 deg of joint angle, 1 cm of hip position, 3 cm/s
            // or 0.03 rad per time unit of velocity at a segment end (the default problem's
            // 4 RK4 steps per segment: about 1.6e-3)
            state_drift: 1e-2,
            constraint: 1e-6,
            cost: 1e-2,
            contact_drift: 1e-3,
            penetration_m: 1e-4,
        }
    }
}

/// The deepest excursion of one joint past its range of motion on the fine integration.
/// The problem bounds the joint angles at the nodes only, so between them a solution may
/// pass a bound; `verify` reports it (it is not one of the checks: the problem it solved
/// does not ask for it).
#[derive(Clone, Debug, PartialEq)]
pub struct RangeExcursion {
    /// The coordinate.
    pub coordinate: String,
    /// How far past the bound, rad (positive).
    pub beyond: f64,
    /// Which bound: `lower` or `upper`.
    pub bound: &'static str,
    /// The phase where it is deepest.
    pub phase: String,
}

/// What the verification found.
#[derive(Clone, Debug)]
pub struct Report {
    /// Largest end-of-segment state difference (fine vs stored next node).
    pub state_drift: f64,
    /// Largest contact-point drift along the fine trajectory.
    pub contact_drift: f64,
    /// Largest constraint violation of the stored point, with the worst kind.
    pub constraint: (f64, String),
    /// Per-kind violations.
    pub by_kind: Vec<(String, f64)>,
    /// Swing clearance of each foot on the fine integration.
    pub clearance: Vec<FootClearance>,
    /// The height the swing points must keep (the problem's `clearance`), non-dimensional.
    pub floor: f64,
    /// Joints that pass their range of motion between the nodes, deepest first.
    pub range_of_motion: Vec<RangeExcursion>,
    /// Each drive limit the problem sets (`prosthesis.limits`), with the largest fraction
    /// of it on the fine integration, largest first (empty without limits).
    pub drive: Vec<DriveExcursion>,
    /// With an impedance prosthesis: its continuous law against the applied torque on the
    /// fine integration.
    pub impedance: Option<LawMismatch>,
    /// Metres per non-dimensional length (for reports in mm).
    pub length_m: f64,
    /// Human cost rate: stored, recomputed with the fine integrator.
    pub human: (f64, f64),
    /// Prosthesis cost rate: stored, recomputed.
    pub prosthesis: (f64, f64),
    /// The file says converged.
    pub converged: bool,
    /// Every check passed.
    pub passed: bool,
    /// Failed checks, human-readable.
    pub failures: Vec<String>,
}

/// Verifies the solution file at `path`.
pub fn verify(path: &Path, tol: Tolerances) -> Result<Report, VerifyError> {
    verify_solution(&SolutionFile::read(path)?, path, tol)
}

/// Verifies a solution document (`path`: the file it is or will be, for messages).
pub fn verify_solution(
    doc: &SolutionFile,
    path: &Path,
    tol: Tolerances,
) -> Result<Report, VerifyError> {
    let config: Config =
        serde_json::from_value(doc.problem.clone()).map_err(|source| VerifyError::Problem {
            path: path.to_path_buf(),
            source,
        })?;
    let z = doc.decision_vector.clone();
    let problem = config.problem()?;
    let layout = problem.layout();
    if z.len() != layout.len() {
        return Err(VerifyError::Length {
            found: z.len(),
            needed: layout.len(),
        });
    }
    let mut nlp = GaitNlp::new(problem.clone(), z.clone())?;
    nlp.evaluate(&z, false)?;
    let (viol, worst) = nlp.violation();
    let by_kind: Vec<(String, f64)> = nlp
        .violation_by_kind()
        .into_iter()
        .map(|(k, v)| (k.as_str().to_string(), v))
        .collect();
    let fine = problem.substeps * tol.refine;
    let mut integ = Integrator::new(&problem);
    let mut data = Data::new(&problem.model);
    let nq = problem.model.nq();
    let (mut drift, mut contact_drift, mut cm, mut cp) = (0.0_f64, 0.0_f64, 0.0, 0.0);
    let mut excursions = Excursions::new(&problem.model);
    let mut drive = drive::DriveCheck::new(&problem);
    let mut law = impedance::LawCheck::new(&problem, &z);
    for node in layout.all_nodes() {
        let next = layout.next(node);
        let phase = &problem.phases[node.phase];
        let seg = SegmentInput::at(&problem, &z, node);
        let mut rec: Vec<Sample> = Vec::new();
        let mut out = SegmentResult::default();
        integ
            .values(&problem, &seg, fine, Some(&mut rec), &mut out)
            .map_err(|source| VerifyError::Integrate {
                phase: node.phase,
                seg: node.seg,
                source,
            })?;
        cm += out.cost[0];
        cp += out.cost[1];
        excursions.add(&rec, &phase.name);
        drive.add(&rec, &phase.name);
        let blend = law.blends(node.phase, node.seg, layout.segments);
        law.add(&rec, node.phase, &phase.name, blend);
        // contact points of the phase stay on the ground and at rest
        for s in &rec {
            for &pt in phase.contacts.points() {
                let st = point_state(&problem.model, &s.x[..nq], &s.x[nq..], pt);
                contact_drift = contact_drift
                    .max(st[1].abs())
                    .max(st[2].abs())
                    .max(st[3].abs());
            }
        }
        // end state against the next node (through the collision map where one occurs)
        let mut target = out.x_end.clone();
        let next_phase = &problem.phases[next.phase];
        if node.seg + 1 == layout.segments && next_phase.starts_with_impact() {
            let (q, qd) = out.x_end.split_at(nq);
            impact(&problem.model, &mut data, q, qd, &next_phase.contacts)?;
            target[nq..].copy_from_slice(&data.qd_plus);
        }
        if node.seg + 1 == layout.segments && next.phase == 0 {
            let t: f64 = (0..layout.phases).map(|k| z[layout.duration(k)]).sum();
            target[0] -= problem.speed * t;
        }
        let xn = &z[layout.state(next)];
        for (a, b) in xn.iter().zip(&target) {
            drift = drift.max((a - b).abs());
        }
    }
    let t: f64 = (0..layout.phases).map(|k| z[layout.duration(k)]).sum();
    let human = (doc.summary.human_cost_rate, cm / t);
    let pros = (doc.summary.prosthesis_cost_rate, cp / t);
    let converged = doc.status.converged;
    let clearance = swing_clearance(&problem, &z, fine).map_err(VerifyError::Clearance)?;
    let length_m = problem.model.units().length;
    let mut failures = Vec::new();
    if viol > tol.constraint {
        failures.push(format!(
            "constraint violation {viol:.3e} ({}) > {:.1e}",
            worst.map_or("bound", |k| k.as_str()),
            tol.constraint
        ));
    }
    if !converged {
        failures.push("the file is marked converged: false".into());
    }
    let mut report = Report {
        state_drift: drift,
        contact_drift,
        constraint: (
            viol,
            worst.map_or("variable_bound".to_string(), |k| k.as_str().to_string()),
        ),
        by_kind,
        clearance,
        floor: problem.clearance,
        range_of_motion: excursions.report(problem.model.coordinate_names()),
        drive: drive.report(),
        impedance: law.report(),
        length_m,
        human,
        prosthesis: pros,
        converged,
        passed: false,
        failures,
    };
    let mut failures = integration_failures(&report, &tol);
    failures.append(&mut report.failures);
    report.passed = failures.is_empty();
    report.failures = failures;
    Ok(report)
}

/// The checks of `report` that a finer integration of the same controls decides: the state
/// drift at the segment ends, the stance contact points' drift and the costs recomputed
/// (each failure as `verify` words it), and the swing feet's clearance on the fine
/// integration: the problem's rows hold it at samples of its own RK4 path, and a swing
/// point below the floor between them on the fine path is that path's error. The
/// constraint rows at the stored point and the convergence flag are not among them.
pub fn integration_failures(report: &Report, tol: &Tolerances) -> Vec<String> {
    let mut failures = Vec::new();
    for f in &report.clearance {
        let depth = (report.floor - f.lowest) * report.length_m;
        if penetrates(depth, tol) {
            failures.push(format!(
                "{} foot: {} at {:.2} mm below the clearance in phase {} (allowed {:.1} mm)",
                f.leg,
                f.lowest_at.0,
                1e3 * depth,
                f.lowest_at.1,
                1e3 * tol.penetration_m
            ));
        }
    }
    if report.state_drift.is_nan() || report.state_drift > tol.state_drift {
        failures.push(format!(
            "state drift {:.3e} > {:.1e}",
            report.state_drift, tol.state_drift
        ));
    }
    if report.contact_drift.is_nan() || report.contact_drift > tol.contact_drift {
        failures.push(format!(
            "contact drift {:.3e} > {:.1e}",
            report.contact_drift, tol.contact_drift
        ));
    }
    for (name, (a, b)) in [
        ("human cost rate", report.human),
        ("prosthesis cost rate", report.prosthesis),
    ] {
        let rel = (a - b).abs() / a.abs().max(1e-6);
        if rel.is_nan() || rel > tol.cost {
            failures.push(format!(
                "{name}: stored {a:.6} vs recomputed {b:.6} (relative {rel:.2e} > {:.1e})",
                tol.cost
            ));
        }
    }
    failures
}

/// How far the deepest swing heel or toe of `report` goes below the clearance on the
/// fine integration, m (negative: above it; NaN when a depth is not a number).
pub fn deepest_penetration_m(report: &Report) -> f64 {
    report
        .clearance
        .iter()
        .map(|f| (report.floor - f.lowest) * report.length_m)
        .fold(
            f64::NEG_INFINITY,
            |a, d| if d.is_nan() { d } else { a.max(d) },
        )
}

fn penetrates(depth_m: f64, tol: &Tolerances) -> bool {
    depth_m.is_nan() || depth_m > tol.penetration_m
}

/// Excursions past a range-of-motion bound below this are the node bounds' own tolerance
/// (the solver meets bounds to about 1e-8), not reported, rad.
const EXCURSION_REPORTED: f64 = 1e-6;

/// The deepest excursion past each coordinate's range of motion seen so far.
struct Excursions {
    /// Per coordinate: (depth past the bound, `lower`/`upper`, phase); depth 0 when none.
    worst: Vec<(f64, &'static str, String)>,
    limits: Vec<(f64, f64)>,
}

impl Excursions {
    fn new(model: &gaitopt_model::Model) -> Self {
        let limits = model.coordinate_limits().to_vec();
        Self {
            worst: vec![(0.0, "lower", String::new()); limits.len()],
            limits,
        }
    }

    /// Takes in the samples of one segment of phase `phase`.
    fn add(&mut self, samples: &[Sample], phase: &str) {
        for s in samples {
            for (i, &(lo, hi)) in self.limits.iter().enumerate() {
                let q = s.x[i];
                let (depth, bound) = if lo - q > q - hi {
                    (lo - q, "lower")
                } else {
                    (q - hi, "upper")
                };
                if depth > self.worst[i].0 {
                    self.worst[i] = (depth, bound, phase.to_string());
                }
            }
        }
    }

    /// The coordinates that went past a bound, deepest first.
    fn report(self, names: &[String]) -> Vec<RangeExcursion> {
        let mut out: Vec<RangeExcursion> = self
            .worst
            .into_iter()
            .zip(names)
            .filter(|((depth, _, _), _)| *depth > EXCURSION_REPORTED)
            .map(|((beyond, bound, phase), name)| RangeExcursion {
                coordinate: name.clone(),
                beyond,
                bound,
                phase,
            })
            .collect();
        out.sort_by(|a, b| b.beyond.total_cmp(&a.beyond));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(q: &[f64]) -> Sample {
        Sample {
            t: 0.0,
            x: q.to_vec(),
            u: Vec::new(),
            udot: Vec::new(),
        }
    }

    #[test]
    fn the_deepest_excursion_past_each_bound_is_reported_with_its_phase_deepest_first() {
        let mut e = Excursions {
            worst: vec![(0.0, "lower", String::new()); 3],
            limits: vec![(f64::NEG_INFINITY, f64::INFINITY), (0.0, 1.0), (-1.0, 0.5)],
        };
        e.add(
            &[sample(&[5.0, 0.5, 0.0]), sample(&[-9.0, 1.02, 0.5])],
            "HT00",
        );
        e.add(
            &[sample(&[0.0, 1.01, -1.1]), sample(&[0.0, -1e-9, 0.0])],
            "0T00",
        );
        let names = ["x".to_string(), "knee".to_string(), "ankle".to_string()];
        let got = e.report(&names);
        // the base is unbounded; -1e-9 below a bound is the node tolerance, not reported
        assert_eq!(got.len(), 2, "{got:?}");
        let (ankle, knee) = (&got[0], &got[1]);
        assert_eq!((ankle.coordinate.as_str(), ankle.bound), ("ankle", "lower"));
        assert_eq!(ankle.phase, "0T00");
        assert!((ankle.beyond - 0.1).abs() < 1e-12);
        assert_eq!((knee.coordinate.as_str(), knee.bound), ("knee", "upper"));
        assert_eq!(knee.phase, "HT00");
        assert!((knee.beyond - 0.02).abs() < 1e-12);
    }
}
