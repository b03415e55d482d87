//! `gaitopt verify`: re-integrates a solution's controls from each segment start with a
//! much finer integrator and checks drift, constraints, costs and the swing feet's
//! clearance of the floor between the samples the constraints look at.

use crate::clearance::{swing_clearance, FootClearance};
use crate::config::{Config, ConfigError};
use gaitopt_model::{impact, point_state, Data, ModelError};
use gaitopt_results::{ResultsError, SolutionFile};
use gaitopt_transcription::integrate::{Integrator, Sample, SegmentInput, SegmentResult};
use gaitopt_transcription::{EvalFailure, GaitNlp};
use std::path::{Path, PathBuf};
use thiserror::Error;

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
    let doc = SolutionFile::read(path)?;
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
    for f in &clearance {
        let depth = (problem.clearance - f.lowest) * length_m;
        if depth > tol.penetration_m {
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
    if drift > tol.state_drift {
        failures.push(format!("state drift {drift:.3e} > {:.1e}", tol.state_drift));
    }
    if contact_drift > tol.contact_drift {
        failures.push(format!(
            "contact drift {contact_drift:.3e} > {:.1e}",
            tol.contact_drift
        ));
    }
    if viol > tol.constraint {
        failures.push(format!(
            "constraint violation {viol:.3e} ({}) > {:.1e}",
            worst.map_or("bound", |k| k.as_str()),
            tol.constraint
        ));
    }
    for (name, (a, b)) in [("human cost rate", human), ("prosthesis cost rate", pros)] {
        let rel = (a - b).abs() / a.abs().max(1e-6);
        if rel.is_nan() || rel > tol.cost {
            failures.push(format!(
                "{name}: stored {a:.6} vs recomputed {b:.6} (relative {rel:.2e} > {:.1e})",
                tol.cost
            ));
        }
    }
    if !converged {
        failures.push("the file is marked converged: false".into());
    }
    Ok(Report {
        state_drift: drift,
        contact_drift,
        constraint: (
            viol,
            worst.map_or("variable_bound".to_string(), |k| k.as_str().to_string()),
        ),
        by_kind,
        clearance,
        length_m,
        human,
        prosthesis: pros,
        converged,
        passed: failures.is_empty(),
        failures,
    })
}
