//! What a solution file says about an impedance prosthesis's law
//! (`summary.impedance`): the optimised parameters of every controller phase in SI
//! units, and how far the continuous law lies from the torque applied between the nodes.

use crate::solution::DenseSample;
use gaitopt_results::solution::{ImpedancePhase, ImpedanceSummary};
use gaitopt_transcription::impedance::ImpedanceLaw;
use gaitopt_transcription::GaitProblem;

/// The law of `problem` at the decision vector `z`, with the law-minus-applied torque over
/// `samples` (the dense samples of `z`); `None` without an impedance prosthesis.
pub fn summary(
    problem: &GaitProblem,
    z: &[f64],
    samples: &[DenseSample],
) -> Option<ImpedanceSummary> {
    let law = ImpedanceLaw::of(problem)?;
    let layout = problem.layout();
    let units = problem.model.units();
    let (torque, time) = (units.torque(), units.time());
    let phases = (0..law.phases())
        .map(|k| {
            let [kk, c, b] = law.params(&layout, z, k);
            let theta0 = (kk != 0.0).then(|| c / kk);
            ImpedancePhase {
                code: law.codes[k].to_string(),
                name: law.name(k).to_string(),
                solution_phases: problem
                    .phases
                    .iter()
                    .zip(&law.group)
                    .filter(|(_, &g)| g == k)
                    .map(|(p, _)| p.name.clone())
                    .collect(),
                stiffness: kk,
                offset: c,
                damping: b,
                stiffness_nm_per_rad: kk * torque,
                damping_nm_s_per_rad: b * torque * time,
                equilibrium_rad: theta0,
                equilibrium_deg: theta0.map(f64::to_degrees),
            }
        })
        .collect();
    let all = mismatch(problem, &law, z, samples, |_| true);
    let blends = blend_windows(problem, &law, z);
    let away = mismatch(problem, &law, z, samples, |t| {
        !blends.iter().any(|&(a, b)| t > a && t <= b)
    });
    Some(ImpedanceSummary {
        phases,
        between_nodes_rms_nm: all.0 * torque,
        between_nodes_max_nm: all.1 * torque,
        away_from_switches_rms_nm: away.0 * torque,
        away_from_switches_max_nm: away.1 * torque,
    })
}

/// The stride times `(from, to]` of the last segment of every contact phase that is followed
/// by another controller phase: there the applied torque, continuous, ramps from this
/// phase's law to the next one's, which the law itself switches at the event.
pub fn blend_windows(problem: &GaitProblem, law: &ImpedanceLaw, z: &[f64]) -> Vec<(f64, f64)> {
    let layout = problem.layout();
    let n = layout.phases;
    let mut start = 0.0;
    let mut out = Vec::new();
    for p in 0..n {
        let d = z[layout.duration(p)];
        if law.group[p] != law.group[(p + 1) % n] {
            out.push((start + d * (1.0 - 1.0 / layout.segments as f64), start + d));
        }
        start += d;
    }
    out
}

/// Time-weighted RMS and largest absolute value of the law's torque at each sample's state
/// minus the applied torque, non-dimensional (trapezoid weights within each phase), over
/// the samples whose stride time `keep` accepts.
pub fn mismatch(
    problem: &GaitProblem,
    law: &ImpedanceLaw,
    z: &[f64],
    samples: &[DenseSample],
    keep: impl Fn(f64) -> bool,
) -> (f64, f64) {
    let samples: Vec<&DenseSample> = samples.iter().filter(|s| keep(s.t)).collect();
    let layout = problem.layout();
    let nq = problem.model.nq();
    let diff = |s: &&DenseSample| {
        let p = law.params(&layout, z, law.group[s.phase]);
        let c = law.coordinate;
        ImpedanceLaw::torque(p, s.x[c], s.x[nq + c]) - s.torque
    };
    let (mut sum, mut span, mut max) = (0.0, 0.0, 0.0_f64);
    for w in samples.windows(2) {
        let d0 = diff(&w[0]);
        max = max.max(d0.abs());
        if w[0].phase != w[1].phase {
            continue;
        }
        let h = w[1].t - w[0].t;
        let d1 = diff(&w[1]);
        sum += 0.5 * h * (d0 * d0 + d1 * d1);
        span += h;
    }
    if let Some(last) = samples.last() {
        max = max.max(diff(last).abs());
    }
    let rms = if span > 0.0 { (sum / span).sqrt() } else { 0.0 };
    (rms, max)
}
