//! `solution.json` (format `gaitopt-solution/1`, laid out by `gaitopt_results::solution`):
//! the dense samples, the summary and the decision vector of a solve, and reading them back.

use crate::clearance::{swing_clearance, FINE_REFINE};
use crate::config::Config;
use crate::optima::SeedReport;
use crate::run::{RunOutcome, WarmStart};
use gaitopt_costs::MuscleState;
use gaitopt_ipopt::Multipliers;
use gaitopt_model::{point_state, Axis};
pub use gaitopt_results::solution::FORMAT;
use gaitopt_results::solution::{
    FootClearance, Layout, MomentArms, MultiplierRecord, Muscle, ObjectiveWeights, Phase,
    ProsthesisSummary, Samples, ScreenRecord, SeedRecord, Segment, Status, Summary, Units,
};
use gaitopt_results::{ResultsError, SolutionFile};
use gaitopt_transcription::dynamics::StageDynamics;
use gaitopt_transcription::integrate::{Integrator, Sample, SegmentInput, SegmentResult};
use gaitopt_transcription::stage_cost::{self, StageCost};
use gaitopt_transcription::{GaitNlp, GaitProblem};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors reading a solution file back.
#[derive(Debug, Error)]
pub enum SolutionError {
    /// The file cannot be read, or a field is missing or mistyped.
    #[error(transparent)]
    Results(#[from] ResultsError),
    /// A one-seed worker's file without the seed's origin.
    #[error("{}: status.seeds[0] has no readable origin", path.display())]
    NoOrigin {
        /// The file.
        path: PathBuf,
    },
}

/// One dense sample with everything the file reports.
#[derive(Clone, Debug)]
pub struct DenseSample {
    /// Time from the stride start.
    pub t: f64,
    /// Phase index.
    pub phase: usize,
    /// State `(q, qd)`.
    pub x: Vec<f64>,
    /// Muscle forces.
    pub force: Vec<f64>,
    /// Activations.
    pub activation: Vec<f64>,
    /// Fibre velocities (shortening positive).
    pub fibre_velocity: Vec<f64>,
    /// Per-muscle cost rates.
    pub muscle_rate: Vec<f64>,
    /// Prosthesis torque (0 without a prosthesis).
    pub torque: f64,
    /// Prosthesis cost rate.
    pub pros_rate: f64,
    /// Contact force `[fx, fy]` per contact point of the legs (zeros when not in contact).
    pub contact: Vec<[f64; 2]>,
}

/// Re-integrates the solution `z` with the problem's integrator and returns every sub-step
/// sample of every segment.
pub fn dense_samples(problem: &GaitProblem, z: &[f64], substeps: usize) -> Vec<DenseSample> {
    let layout = problem.layout();
    let mut integ = Integrator::new(problem);
    let mut dy = StageDynamics::new(problem);
    let params = stage_cost::muscle_params(problem);
    let mut cost = StageCost::new(problem);
    let model = &problem.model;
    let nq = model.nq();
    let nm = model.muscles().len();
    let contact_points: Vec<usize> = model.legs().iter().flat_map(|l| [l.heel, l.toe]).collect();
    let mut out = Vec::new();
    let mut t0 = 0.0;
    for node in layout.all_nodes() {
        let phase = &problem.phases[node.phase];
        let seg = SegmentInput::at(problem, z, node);
        let mut rec: Vec<Sample> = Vec::new();
        let mut res = SegmentResult::default();
        if integ
            .values(problem, &seg, substeps, Some(&mut rec), &mut res)
            .is_err()
        {
            // keep what integrated; the verification reports the failure
        }
        let n_rec = rec.len();
        for (i, s) in rec.iter().enumerate() {
            let mut contact = vec![[0.0, 0.0]; contact_points.len()];
            let (qdd, applied) = match dy.values(problem, &phase.contacts, &s.x, &s.u) {
                Ok((qdd, forces)) => {
                    for (r, row) in phase.contacts.rows().iter().enumerate() {
                        if let Some(k) = contact_points.iter().position(|&p| p == row.point) {
                            contact[k][if row.axis == Axis::X { 0 } else { 1 }] = forces[r];
                        }
                    }
                    (qdd.to_vec(), dy.applied_controls().to_vec())
                }
                Err(_) => (vec![0.0; nq], s.u.clone()),
            };
            stage_cost::evaluate(
                problem,
                &params,
                &s.x,
                &applied,
                &s.udot,
                Some(&qdd),
                &mut cost,
            );
            let mut force = Vec::with_capacity(nm);
            let mut activation = Vec::with_capacity(nm);
            let mut vf = Vec::with_capacity(nm);
            let mut rates = Vec::with_capacity(nm);
            for (i, (m, p)) in model.muscles().iter().zip(&params).enumerate() {
                let v_mtu: f64 = m
                    .moment_arms
                    .iter()
                    .zip(&s.x[nq..])
                    .map(|(d, v)| d * v)
                    .sum();
                let st = MuscleState::new(p, problem.tendon, applied[i], s.udot[i], v_mtu);
                force.push(applied[i]);
                activation.push(st.activation(p, &problem.smoothing));
                vf.push(st.v_fibre);
                rates.push(stage_cost::muscle_rate(
                    problem, p, applied[i], s.udot[i], v_mtu,
                ));
            }
            out.push(DenseSample {
                t: sample_time(
                    t0,
                    seg.phase_duration,
                    problem.segments,
                    node.seg,
                    s.t,
                    i + 1 == n_rec,
                ),
                phase: node.phase,
                x: s.x.clone(),
                force,
                activation,
                fibre_velocity: vf,
                muscle_rate: rates,
                torque: applied.get(nm).copied().unwrap_or(0.0),
                pros_rate: cost.pros,
                contact,
            });
        }
        if node.seg + 1 == layout.segments {
            t0 += seg.phase_duration;
        }
    }
    out
}

/// Time of a sample from the stride start. A segment's last sample gets exactly the time
/// of the next segment's first one (and a phase's last, the next phase's start), so that
/// repeated times at nodes and collisions are equal, not one rounding error apart.
fn sample_time(
    phase_start: f64,
    duration: f64,
    segments: usize,
    seg: usize,
    t: f64,
    last: bool,
) -> f64 {
    let h = duration / segments as f64;
    if last {
        if seg + 1 == segments {
            phase_start + duration
        } else {
            phase_start + (seg + 1) as f64 * h
        }
    } else {
        phase_start + seg as f64 * h + t
    }
}

/// Trapezoidal integral of `f(sample)` over the samples (skipping zero-length steps).
fn integrate(samples: &[DenseSample], f: impl Fn(&DenseSample) -> f64) -> f64 {
    samples
        .windows(2)
        .map(|w| 0.5 * (f(&w[0]) + f(&w[1])) * (w[1].t - w[0].t))
        .sum()
}

/// Summary quantities (non-dimensional).
pub fn summary(nlp: &GaitNlp, z: &[f64], samples: &[DenseSample]) -> Summary {
    let problem = &nlp.problem;
    let model = &problem.model;
    let (cm, cp, t) = nlp.costs();
    let (wm, wp) = nlp.weights();
    let nq = model.nq();
    let layout = nlp.layout;
    let durations: Vec<f64> = (0..layout.phases).map(|p| z[layout.duration(p)]).collect();
    let mut duty = BTreeMap::new();
    for leg in model.legs() {
        let stance: f64 = problem
            .phases
            .iter()
            .zip(&durations)
            .filter(|(ph, _)| ph.contacts.contains(leg.heel) || ph.contacts.contains(leg.toe))
            .map(|(_, d)| d)
            .sum();
        duty.insert(leg.name.clone(), stance / t);
    }
    let per_muscle: Vec<f64> = (0..model.muscles().len())
        .map(|i| integrate(samples, |s| s.muscle_rate[i]))
        .collect();
    let total_m: f64 = per_muscle.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut share = BTreeMap::new();
    for (m, c) in model.muscles().iter().zip(&per_muscle) {
        share.insert(m.name.clone(), c / total_m);
    }
    let mut ankle_share = BTreeMap::new();
    for leg in model.legs() {
        let s: f64 = model
            .muscles()
            .iter()
            .zip(&per_muscle)
            .filter(|(m, _)| m.crosses(leg.ankle))
            .map(|(_, c)| c)
            .sum();
        ankle_share.insert(leg.name.clone(), s / total_m);
    }
    let prosthesis = match model.actuators().first() {
        Some(a) => {
            let c = a.coordinate;
            let power = |s: &DenseSample| s.torque * s.x[nq + c];
            ProsthesisSummary {
                peak_torque: samples.iter().map(|s| s.torque.abs()).fold(0.0, f64::max),
                peak_power: samples.iter().map(|s| power(s).abs()).fold(0.0, f64::max),
                positive_work: integrate(samples, |s| power(s).max(0.0)),
                negative_work: integrate(samples, |s| (-power(s)).max(0.0)),
                net_work: integrate(samples, power),
            }
        }
        None => ProsthesisSummary {
            peak_torque: 0.0,
            peak_power: 0.0,
            positive_work: 0.0,
            negative_work: 0.0,
            net_work: 0.0,
        },
    };
    let length_mm = 1000.0 * model.units().length;
    let mut clearance = BTreeMap::new();
    if let Ok(feet) = swing_clearance(problem, z, problem.substeps * FINE_REFINE) {
        for f in feet {
            clearance.insert(
                f.leg.clone(),
                FootClearance {
                    lowest: f.lowest,
                    lowest_mm: f.lowest * length_mm,
                    lowest_point: f.lowest_at.0,
                    lowest_phase: f.lowest_at.1,
                    mid_swing_toe: f.mid_swing_toe,
                    mid_swing_toe_mm: f.mid_swing_toe.map(|v| v * length_mm),
                },
            );
        }
    }
    Summary {
        stride_time: t,
        stride_length: problem.speed * t,
        speed: problem.speed,
        human_cost_rate: cm / t,
        prosthesis_cost_rate: cp / t,
        total_cost_rate: (wm * cm + wp * cp) / t,
        objective_weights: ObjectiveWeights {
            human: wm,
            prosthesis: wp,
        },
        duty_factor: duty,
        muscle_cost_share: share,
        ankle_muscle_cost_share: ankle_share,
        prosthesis,
        swing_clearance: clearance,
        impedance: crate::impedance::summary(problem, z, samples),
    }
}

/// The model's numbers as the file records them: segments and muscles.
fn model_records(model: &gaitopt_model::Model) -> (Vec<Segment>, Vec<Muscle>) {
    let segments = model
        .segments()
        .iter()
        .map(|s| Segment {
            name: s.name.clone(),
            mass: s.mass,
            inertia: s.inertia,
            com: s.com,
            length: s.length,
        })
        .collect();
    let muscles = model
        .muscles()
        .iter()
        .map(|m| {
            let leg = &model.legs()[m.leg];
            Muscle {
                name: m.name.clone(),
                leg: leg.name.clone(),
                f_iso: m.f_iso,
                v_max: m.v_max,
                k_tendon: m.k_tendon,
                moment_arm: MomentArms {
                    hip: m.moment_arms[leg.hip],
                    knee: m.moment_arms[leg.knee],
                    ankle: m.moment_arms[leg.ankle],
                },
            }
        })
        .collect();
    (segments, muscles)
}

/// The `samples` section of the dense samples of `problem`.
fn samples_record(problem: &GaitProblem, samples: &[DenseSample]) -> Samples {
    let model = &problem.model;
    let nq = model.nq();
    let point_names: Vec<String> = ["hip", "head"]
        .iter()
        .map(|s| s.to_string())
        .chain(
            model
                .legs()
                .iter()
                .flat_map(|l| ["knee", "ankle", "heel", "toe"].map(|p| format!("{p}_{}", l.name))),
        )
        .collect();
    let mut points = BTreeMap::new();
    for name in &point_names {
        if let Some(pi) = model.point_index(name) {
            let track: Vec<[f64; 4]> = samples
                .iter()
                .map(|s| point_state(model, &s.x[..nq], &s.x[nq..], pi))
                .collect();
            points.insert(name.clone(), track);
        }
    }
    let mut contact_force = BTreeMap::new();
    for (k, leg) in model.legs().iter().enumerate() {
        for (j, p) in ["heel", "toe"].iter().enumerate() {
            let track: Vec<[f64; 2]> = samples.iter().map(|s| s.contact[2 * k + j]).collect();
            contact_force.insert(format!("{p}_{}", leg.name), track);
        }
    }
    Samples {
        t: samples.iter().map(|s| s.t).collect(),
        phase: samples.iter().map(|s| s.phase).collect(),
        q: samples.iter().map(|s| s.x[..nq].to_vec()).collect(),
        qdot: samples.iter().map(|s| s.x[nq..].to_vec()).collect(),
        muscle_force: samples.iter().map(|s| s.force.clone()).collect(),
        activation: samples.iter().map(|s| s.activation.clone()).collect(),
        fibre_velocity: samples.iter().map(|s| s.fibre_velocity.clone()).collect(),
        prosthesis_torque: samples.iter().map(|s| s.torque).collect(),
        points,
        contact_force,
    }
}

/// The `status.seeds[]` records of `outcome`.
fn seed_records(outcome: &RunOutcome, reports: &[SeedReport]) -> Vec<SeedRecord> {
    outcome
        .seeds
        .iter()
        .zip(reports)
        .map(|(s, r)| SeedRecord {
            seed: s.seed,
            origin: Some(s.origin.to_record()),
            status: s.result.status.clone(),
            converged: s.converged,
            objective: finite(s.result.objective),
            constraint_violation: finite(s.result.violation),
            human_cost_rate: finite(r.human_cost_rate),
            prosthesis_cost_rate: finite(r.prosthesis_cost_rate),
            signature: r
                .signature
                .as_ref()
                .map(crate::optima::Signature::to_record),
            screened: s.screened.as_ref().map(|c| ScreenRecord {
                status: c.status.clone(),
                objective: finite(c.objective),
                constraint_violation: finite(c.violation),
                iterations: c.iterations as u64,
            }),
            iterations: s.iterations as u64,
            wall_seconds: s.wall.as_secs_f64(),
        })
        .collect()
}

/// Builds the whole solution file for point `z`.
pub fn document(
    config: &Config,
    nlp: &mut GaitNlp,
    z: &[f64],
    outcome: &RunOutcome,
) -> SolutionFile {
    nlp.set_start(z.to_vec());
    let _ = nlp.evaluate(z, false);
    let (violation, worst) = nlp.violation();
    let problem = nlp.problem.clone();
    let model = &problem.model;
    let samples = dense_samples(&problem, z, problem.substeps);
    let best = outcome.best();
    let layout = nlp.layout;
    let mut start = 0.0;
    let phases: Vec<Phase> = problem
        .phases
        .iter()
        .enumerate()
        .map(|(k, ph)| {
            let d = z[layout.duration(k)];
            let v = Phase {
                name: ph.name.clone(),
                start,
                duration: d,
            };
            start += d;
            v
        })
        .collect();
    let summary = summary(nlp, z, &samples);
    let (reports, optima) = crate::optima::analyse(config, &problem, outcome);
    let (segments, muscles) = model_records(model);
    let units = model.units();
    SolutionFile {
        format: Some(FORMAT.to_string()),
        status: Status {
            solver_status: best.result.status.clone(),
            converged: best.converged,
            iterations: Some(best.iterations as u64),
            constraint_violation: Some(violation),
            worst_constraint: worst.map_or("variable_bound", |k| k.as_str()).to_string(),
            seeds_tried: Some((outcome.seeds.len() + outcome.seeds_lost.len()) as u64),
            seeds_without_result: outcome.seeds_lost.clone(),
            seeds_reaching_best: Some(outcome.seeds_reaching_best as u64),
            starts_screened: outcome.starts_screened as u64,
            distinct_optima: optima.len() as u64,
            optima: crate::optima::optima_records(&reports, &optima),
            wall_seconds: Some(outcome.wall.as_secs_f64()),
            seeds: seed_records(outcome, &reports),
            refinement: None,
        },
        problem: serde_json::to_value(config).unwrap_or(serde_json::Value::Null),
        units: Units {
            mass_kg: units.mass,
            length_m: units.length,
            gravity_m_s2: units.gravity,
        },
        legs: model.legs().iter().map(|l| l.name.clone()).collect(),
        coordinates: model.coordinate_names().to_vec(),
        segments,
        muscles,
        phases,
        summary,
        samples: samples_record(&problem, &samples),
        layout: Some(Layout {
            phases: layout.phases,
            segments: layout.segments,
            nx: layout.nx,
            nu: layout.nu,
            params: layout.params,
        }),
        decision_vector: z.to_vec(),
        multipliers: multiplier_record(best.result.multipliers.as_ref(), z.len()),
    }
}

/// The best seed's multipliers (for warm starts of a neighbour's solve), or `None` when
/// the solver returned none or they do not belong to a point of `n` entries.
pub(crate) fn multiplier_record(m: Option<&Multipliers>, n: usize) -> Option<MultiplierRecord> {
    match m {
        Some(m)
            if m.x_l.len() == n
                && m.x_u.len() == n
                && m.g
                    .iter()
                    .chain(&m.x_l)
                    .chain(&m.x_u)
                    .all(|v| v.is_finite()) =>
        {
            Some(MultiplierRecord {
                constraints: m.g.clone(),
                lower_bounds: m.x_l.clone(),
                upper_bounds: m.x_u.clone(),
            })
        }
        _ => None,
    }
}

/// JSON has no infinities: failed values become `None` (written as null).
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// The multipliers of a record written by [`multiplier_record`].
pub(crate) fn multipliers_of_record(m: &Option<MultiplierRecord>) -> Option<Multipliers> {
    m.as_ref().map(|m| Multipliers {
        g: m.constraints.clone(),
        x_l: m.lower_bounds.clone(),
        x_u: m.upper_bounds.clone(),
    })
}

/// Reads the decision vector of a solution file.
pub fn read_decision_vector(path: &Path) -> Result<Vec<f64>, SolutionError> {
    Ok(SolutionFile::read(path)?.decision_vector)
}

/// Reads a solution file as a warm start (for `--init`): the decision vector, and the
/// multipliers when the file has them (files written before they were stored, or by a
/// solve that returned none, give the point alone).
pub fn read_warm_start(path: &Path) -> Result<WarmStart, SolutionError> {
    Ok(warm_start_of(&SolutionFile::read(path)?))
}

/// The warm start held by the solution file `doc`.
pub(crate) fn warm_start_of(doc: &SolutionFile) -> WarmStart {
    WarmStart {
        x: doc.decision_vector.clone(),
        multipliers: multipliers_of_record(&doc.multipliers),
        source_lambda: None,
        replayed_from: None,
        refined_substeps: doc.refined_substeps().map(|n| n as usize),
    }
}

/// Reads the result of a one-seed worker's solution file back as a seed result.
pub fn read_seed_result(path: &Path, seed: u32) -> Result<crate::run::SeedResult, SolutionError> {
    let doc = SolutionFile::read(path)?;
    let WarmStart { x, multipliers, .. } = warm_start_of(&doc);
    let no_origin = || SolutionError::NoOrigin {
        path: path.to_path_buf(),
    };
    let s = doc.status.seeds.first().ok_or_else(no_origin)?;
    let num = |v: Option<f64>| v.unwrap_or(f64::INFINITY);
    let wall = std::time::Duration::from_secs_f64(s.wall_seconds);
    let iterations = s.iterations as usize;
    let result = crate::run::StageResult {
        solver_success: matches!(
            s.status.as_str(),
            "Solve_Succeeded" | "Solved_To_Acceptable_Level"
        ),
        status: s.status.clone(),
        objective: num(s.objective),
        violation: num(s.constraint_violation),
        solver_violation: num(s.constraint_violation),
        iterations,
        wall,
        eval: std::time::Duration::ZERO,
        x,
        multipliers,
        mu: f64::NAN,
        high_regularization_run: 0,
    };
    let screened = s.screened.as_ref().map(|c| crate::run::ScreenInfo {
        status: c.status.clone(),
        objective: num(c.objective),
        violation: num(c.constraint_violation),
        iterations: c.iterations as usize,
    });
    let origin = s
        .origin
        .as_ref()
        .map(crate::run::Origin::from_record)
        .ok_or_else(no_origin)?;
    Ok(crate::run::SeedResult {
        seed,
        origin,
        screened,
        converged: s.converged,
        result,
        iterations,
        wall,
    })
}

#[cfg(test)]
mod tests {
    use super::sample_time;

    /// regression: the last sample of a phase came out one rounding error before the first
    /// sample of the next phase, so `samples.t` decreased at a collision
    #[test]
    fn boundary_samples_share_their_time() {
        let (start, d, n) = (0.1, 0.3, 6);
        let end_of_phase = sample_time(start, d, n, n - 1, d / n as f64, true);
        assert_eq!(end_of_phase, start + d);
        let next_start = sample_time(start + d, 0.2, n, 0, 0.0, false);
        assert_eq!(end_of_phase, next_start);
        for k in 0..n - 1 {
            assert_eq!(
                sample_time(start, d, n, k, d / n as f64, true),
                sample_time(start, d, n, k + 1, 0.0, false)
            );
        }
    }
}
