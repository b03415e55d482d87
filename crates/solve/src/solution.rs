//! `solution.json` (format `gaitopt-solution/1`): dense samples, summary and the decision vector,
//! written atomically.

use crate::clearance::{swing_clearance, FINE_REFINE};
use crate::config::Config;
use crate::run::{RunOutcome, WarmStart};
use gaitopt_costs::MuscleState;
use gaitopt_ipopt::Multipliers;
use gaitopt_model::{point_state, Axis};
use gaitopt_transcription::dynamics::StageDynamics;
use gaitopt_transcription::integrate::{Integrator, Sample, SegmentInput, SegmentResult};
use gaitopt_transcription::stage_cost::{self, StageCost};
use gaitopt_transcription::{GaitNlp, GaitProblem};
use serde_json::{json, Map, Value};
use std::path::Path;

/// Format tag.
pub const FORMAT: &str = "gaitopt-solution/1";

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
pub fn summary(nlp: &GaitNlp, z: &[f64], samples: &[DenseSample]) -> Value {
    let problem = &nlp.problem;
    let model = &problem.model;
    let (cm, cp, t) = nlp.costs();
    let (wm, wp) = nlp.weights();
    let nq = model.nq();
    let layout = nlp.layout;
    let durations: Vec<f64> = (0..layout.phases).map(|p| z[layout.duration(p)]).collect();
    let mut duty = Map::new();
    for leg in model.legs() {
        let stance: f64 = problem
            .phases
            .iter()
            .zip(&durations)
            .filter(|(ph, _)| ph.contacts.contains(leg.heel) || ph.contacts.contains(leg.toe))
            .map(|(_, d)| d)
            .sum();
        duty.insert(leg.name.clone(), json!(stance / t));
    }
    let per_muscle: Vec<f64> = (0..model.muscles().len())
        .map(|i| integrate(samples, |s| s.muscle_rate[i]))
        .collect();
    let total_m: f64 = per_muscle.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut share = Map::new();
    for (m, c) in model.muscles().iter().zip(&per_muscle) {
        share.insert(m.name.clone(), json!(c / total_m));
    }
    let mut ankle_share = Map::new();
    for leg in model.legs() {
        let s: f64 = model
            .muscles()
            .iter()
            .zip(&per_muscle)
            .filter(|(m, _)| m.crosses(leg.ankle))
            .map(|(_, c)| c)
            .sum();
        ankle_share.insert(leg.name.clone(), json!(s / total_m));
    }
    let pros = match model.actuators().first() {
        Some(a) => {
            let c = a.coordinate;
            let power = |s: &DenseSample| s.torque * s.x[nq + c];
            json!({
                "peak_torque": samples.iter().map(|s| s.torque.abs()).fold(0.0, f64::max),
                "peak_power": samples.iter().map(|s| power(s).abs()).fold(0.0, f64::max),
                "positive_work": integrate(samples, |s| power(s).max(0.0)),
                "negative_work": integrate(samples, |s| (-power(s)).max(0.0)),
                "net_work": integrate(samples, power),
            })
        }
        None => {
            json!({"peak_torque": 0.0, "peak_power": 0.0, "positive_work": 0.0, "negative_work": 0.0, "net_work": 0.0})
        }
    };
    let length_mm = 1000.0 * model.units().length;
    let mut clearance = Map::new();
    if let Ok(feet) = swing_clearance(problem, z, problem.substeps * FINE_REFINE) {
        for f in feet {
            clearance.insert(
                f.leg.clone(),
                json!({
                    "lowest": f.lowest,
                    "lowest_mm": f.lowest * length_mm,
                    "lowest_point": f.lowest_at.0,
                    "lowest_phase": f.lowest_at.1,
                    "mid_swing_toe": f.mid_swing_toe,
                    "mid_swing_toe_mm": f.mid_swing_toe.map(|v| v * length_mm),
                }),
            );
        }
    }
    json!({
        "stride_time": t,
        "stride_length": problem.speed * t,
        "speed": problem.speed,
        "human_cost_rate": cm / t,
        "prosthesis_cost_rate": cp / t,
        "total_cost_rate": (wm * cm + wp * cp) / t,
        "objective_weights": {"human": wm, "prosthesis": wp},
        "duty_factor": duty,
        "muscle_cost_share": share,
        "ankle_muscle_cost_share": ankle_share,
        "prosthesis": pros,
        "swing_clearance": clearance,
    })
}

/// Writes `value` to `path` atomically (temporary file, then rename).
pub fn write_atomic(path: &Path, value: &Value) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(
        ".{}.tmp",
        path.file_name()
            .and_then(|s| s.to_str())
            .unwrap_or("solution.json")
    ));
    let text = serde_json::to_string_pretty(value).map_err(std::io::Error::other)?;
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

/// Builds the whole solution document for point `z`.
pub fn document(config: &Config, nlp: &mut GaitNlp, z: &[f64], outcome: &RunOutcome) -> Value {
    nlp.set_start(z.to_vec());
    let _ = nlp.evaluate(z, false);
    let (violation, worst) = nlp.violation();
    let problem = nlp.problem.clone();
    let model = &problem.model;
    let samples = dense_samples(&problem, z, problem.substeps);
    let best = outcome.best();
    let converged = best.converged;
    let nq = model.nq();
    let legs: Vec<&str> = model.legs().iter().map(|l| l.name.as_str()).collect();
    let segments: Vec<Value> = model
        .segments()
        .iter()
        .map(|s| json!({"name": s.name, "mass": s.mass, "inertia": s.inertia, "com": s.com, "length": s.length}))
        .collect();
    let muscles: Vec<Value> = model
        .muscles()
        .iter()
        .map(|m| {
            let leg = &model.legs()[m.leg];
            json!({"name": m.name, "leg": leg.name, "f_iso": m.f_iso, "v_max": m.v_max, "k_tendon": m.k_tendon,
                   "moment_arm": {"hip": m.moment_arms[leg.hip], "knee": m.moment_arms[leg.knee], "ankle": m.moment_arms[leg.ankle]}})
        })
        .collect();
    let layout = nlp.layout;
    let mut start = 0.0;
    let phases: Vec<Value> = problem
        .phases
        .iter()
        .enumerate()
        .map(|(k, ph)| {
            let d = z[layout.duration(k)];
            let v = json!({"name": ph.name, "start": start, "duration": d});
            start += d;
            v
        })
        .collect();
    let point_names: Vec<String> = ["hip", "head"]
        .iter()
        .map(|s| s.to_string())
        .chain(
            legs.iter()
                .flat_map(|l| ["knee", "ankle", "heel", "toe"].map(|p| format!("{p}_{l}"))),
        )
        .collect();
    let mut points = Map::new();
    for name in &point_names {
        if let Some(pi) = model.point_index(name) {
            let track: Vec<[f64; 4]> = samples
                .iter()
                .map(|s| point_state(model, &s.x[..nq], &s.x[nq..], pi))
                .collect();
            points.insert(name.clone(), json!(track));
        }
    }
    let mut contact = Map::new();
    for (k, leg) in model.legs().iter().enumerate() {
        for (j, p) in ["heel", "toe"].iter().enumerate() {
            let track: Vec<[f64; 2]> = samples.iter().map(|s| s.contact[2 * k + j]).collect();
            contact.insert(format!("{p}_{}", leg.name), json!(track));
        }
    }
    let summary = summary(nlp, z, &samples);
    let (reports, optima) = crate::optima::analyse(config, &problem, outcome);
    let seeds: Vec<Value> = outcome
        .seeds
        .iter()
        .zip(&reports)
        .map(|(s, r)| {
            json!({"seed": s.seed, "origin": s.origin.to_json(), "status": s.result.status, "converged": s.converged,
                   "objective": finite(s.result.objective), "constraint_violation": finite(s.result.violation),
                   "human_cost_rate": finite(r.human_cost_rate), "prosthesis_cost_rate": finite(r.prosthesis_cost_rate),
                   "signature": r.signature.as_ref().map(crate::optima::Signature::to_json),
                   "screened": s.screened.as_ref().map(|c| json!({"status": c.status, "objective": finite(c.objective),
                        "constraint_violation": finite(c.violation), "iterations": c.iterations})),
                   "iterations": s.iterations, "wall_seconds": s.wall.as_secs_f64()})
        })
        .collect();
    let units = model.units();
    json!({
        "format": FORMAT,
        "status": {
            "solver_status": best.result.status,
            "converged": converged,
            "iterations": best.iterations,
            "constraint_violation": violation,
            "worst_constraint": worst.map_or("variable_bound", |k| k.as_str()),
            "seeds_tried": outcome.seeds.len() + outcome.seeds_lost.len(),
            "seeds_without_result": outcome.seeds_lost,
            "seeds_reaching_best": outcome.seeds_reaching_best,
            "starts_screened": outcome.starts_screened,
            "distinct_optima": optima.len(),
            "optima": crate::optima::optima_json(&reports, &optima),
            "wall_seconds": outcome.wall.as_secs_f64(),
            "seeds": seeds,
        },
        "problem": serde_json::to_value(config).unwrap_or(Value::Null),
        "units": {"mass_kg": units.mass, "length_m": units.length, "gravity_m_s2": units.gravity},
        "legs": legs,
        "coordinates": model.coordinate_names(),
        "segments": segments,
        "muscles": muscles,
        "phases": phases,
        "summary": summary,
        "samples": {
            "t": samples.iter().map(|s| s.t).collect::<Vec<_>>(),
            "phase": samples.iter().map(|s| s.phase).collect::<Vec<_>>(),
            "q": samples.iter().map(|s| s.x[..nq].to_vec()).collect::<Vec<_>>(),
            "qdot": samples.iter().map(|s| s.x[nq..].to_vec()).collect::<Vec<_>>(),
            "muscle_force": samples.iter().map(|s| s.force.clone()).collect::<Vec<_>>(),
            "activation": samples.iter().map(|s| s.activation.clone()).collect::<Vec<_>>(),
            "fibre_velocity": samples.iter().map(|s| s.fibre_velocity.clone()).collect::<Vec<_>>(),
            "prosthesis_torque": samples.iter().map(|s| s.torque).collect::<Vec<_>>(),
            "points": points,
            "contact_force": contact,
        },
        "layout": {"phases": layout.phases, "segments": layout.segments, "nx": layout.nx, "nu": layout.nu},
        "decision_vector": z,
        "multipliers": multipliers_json(best.result.multipliers.as_ref(), z.len()),
    })
}

/// The best seed's multipliers (for warm starts of a neighbour's solve), or null when the
/// solver returned none or they do not belong to `z`.
pub(crate) fn multipliers_json(m: Option<&Multipliers>, n: usize) -> Value {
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
            json!({"constraints": m.g, "lower_bounds": m.x_l, "upper_bounds": m.x_u})
        }
        _ => Value::Null,
    }
}

/// JSON has no infinities: failed values become null.
fn finite(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        Value::Null
    }
}

/// Reads a solution file as JSON, checking its format.
pub(crate) fn read_document(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let v: Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: not JSON: {e}", path.display()))?;
    if v.get("format").and_then(Value::as_str) != Some(FORMAT) {
        return Err(format!("{}: not a {FORMAT} file", path.display()));
    }
    Ok(v)
}

/// The numbers of the array `doc[key]...` (every key in turn), named in errors by `what`.
fn numbers(doc: &Value, keys: &[&str], path: &Path) -> Result<Vec<f64>, String> {
    let what = keys.join(".");
    let mut v = doc;
    for k in keys {
        v = v
            .get(k)
            .ok_or_else(|| format!("{}: no {what}", path.display()))?;
    }
    let arr = v
        .as_array()
        .ok_or_else(|| format!("{}: {what} is not an array", path.display()))?;
    arr.iter()
        .map(|x| {
            x.as_f64()
                .ok_or_else(|| format!("{}: non-numeric {what} entry", path.display()))
        })
        .collect()
}

/// Reads the decision vector of a solution file.
pub fn read_decision_vector(path: &Path) -> Result<Vec<f64>, String> {
    numbers(&read_document(path)?, &["decision_vector"], path)
}

/// Reads a solution file as a warm start (for `--init`): the decision vector, and the
/// multipliers when the file has them (files written before they were stored, or by a
/// solve that returned none, give the point alone).
pub fn read_warm_start(path: &Path) -> Result<WarmStart, String> {
    warm_start_of(&read_document(path)?, path)
}

/// The warm start held by the solution document `doc` read from `path`.
pub(crate) fn warm_start_of(doc: &Value, path: &Path) -> Result<WarmStart, String> {
    let x = numbers(doc, &["decision_vector"], path)?;
    let multipliers = multipliers_of(doc, path)?;
    Ok(WarmStart {
        x,
        multipliers,
        source_lambda: None,
    })
}

/// The `multipliers` of a document written with [`multipliers_json`] (`None` when null or
/// absent).
pub(crate) fn multipliers_of(doc: &Value, path: &Path) -> Result<Option<Multipliers>, String> {
    Ok(match doc.get("multipliers") {
        None | Some(Value::Null) => None,
        Some(_) => Some(Multipliers {
            g: numbers(doc, &["multipliers", "constraints"], path)?,
            x_l: numbers(doc, &["multipliers", "lower_bounds"], path)?,
            x_u: numbers(doc, &["multipliers", "upper_bounds"], path)?,
        }),
    })
}

/// Reads the result of a one-seed worker's solution file back as a seed result.
pub fn read_seed_result(path: &Path, seed: u32) -> Result<crate::run::SeedResult, String> {
    let v = read_document(path)?;
    let WarmStart { x, multipliers, .. } = warm_start_of(&v, path)?;
    let s = &v["status"]["seeds"][0];
    let num = |key: &str| s[key].as_f64().unwrap_or(f64::INFINITY);
    let status = s["status"].as_str().unwrap_or("unknown").to_string();
    let wall = std::time::Duration::from_secs_f64(s["wall_seconds"].as_f64().unwrap_or(0.0));
    let iterations = s["iterations"].as_u64().unwrap_or(0) as usize;
    let result = crate::run::StageResult {
        solver_success: matches!(
            status.as_str(),
            "Solve_Succeeded" | "Solved_To_Acceptable_Level"
        ),
        status,
        objective: num("objective"),
        violation: num("constraint_violation"),
        solver_violation: num("constraint_violation"),
        iterations,
        wall,
        eval: std::time::Duration::ZERO,
        x,
        multipliers,
        mu: f64::NAN,
    };
    let screened = s["screened"].as_object().map(|c| crate::run::ScreenInfo {
        status: c["status"].as_str().unwrap_or("unknown").to_string(),
        objective: c["objective"].as_f64().unwrap_or(f64::INFINITY),
        violation: c["constraint_violation"].as_f64().unwrap_or(f64::INFINITY),
        iterations: c["iterations"].as_u64().unwrap_or(0) as usize,
    });
    let origin = crate::run::Origin::from_json(&s["origin"])
        .ok_or_else(|| format!("{}: status.seeds[0] has no readable origin", path.display()))?;
    Ok(crate::run::SeedResult {
        seed,
        origin,
        screened,
        converged: s["converged"].as_bool().unwrap_or(false),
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
