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
    let blends = blend_windows(problem, &law, z);
    let in_blend = |t: f64| blends.iter().any(|&(a, b)| t > a && t <= b);
    let (all, away) = mismatch(problem, &law, z, samples, in_blend);
    Some(ImpedanceSummary {
        phases,
        between_nodes_rms_nm: all.rms() * torque,
        between_nodes_max_nm: all.max * torque,
        away_from_switches_rms_nm: away.rms() * torque,
        away_from_switches_max_nm: away.max * torque,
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
        if law.switches_after(p) {
            out.push((start + d * (1.0 - 1.0 / layout.segments as f64), start + d));
        }
        start += d;
    }
    out
}

/// A running time-weighted RMS (trapezoid rule) and largest absolute value of a
/// difference along a trajectory, non-dimensional.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    /// Integral of the squared difference.
    sum: f64,
    /// Time covered.
    span: f64,
    /// Largest absolute difference.
    pub max: f64,
}

impl Spread {
    /// Takes in an interval of length `h` with the differences `d0`, `d1` at its ends.
    pub fn interval(&mut self, h: f64, d0: f64, d1: f64) {
        self.sum += 0.5 * h * (d0 * d0 + d1 * d1);
        self.span += h;
    }

    /// Takes in the difference at one sample.
    pub fn point(&mut self, d: f64) {
        self.max = self.max.max(d.abs());
    }

    /// The RMS over the time taken in (0 when none).
    pub fn rms(&self) -> f64 {
        if self.span > 0.0 {
            (self.sum / self.span).sqrt()
        } else {
            0.0
        }
    }
}

/// The law's torque at each sample's state minus the applied torque, over the stride and
/// over the samples whose stride time `in_blend` rejects: `(all, away)` (trapezoid weights
/// within each phase).
pub fn mismatch(
    problem: &GaitProblem,
    law: &ImpedanceLaw,
    z: &[f64],
    samples: &[DenseSample],
    in_blend: impl Fn(f64) -> bool,
) -> (Spread, Spread) {
    let layout = problem.layout();
    let nq = problem.model.nq();
    let c = law.coordinate;
    let diffs: Vec<f64> = samples
        .iter()
        .map(|s| {
            let p = law.params(&layout, z, law.group[s.phase]);
            ImpedanceLaw::torque(p, s.x[c], s.x[nq + c]) - s.torque
        })
        .collect();
    let blend: Vec<bool> = samples.iter().map(|s| in_blend(s.t)).collect();
    let (mut all, mut away) = (Spread::default(), Spread::default());
    for (i, (s, &d)) in samples.iter().zip(&diffs).enumerate() {
        all.point(d);
        if !blend[i] {
            away.point(d);
        }
        let Some(next) = samples.get(i + 1).filter(|n| n.phase == s.phase) else {
            continue;
        };
        let (h, d1) = (next.t - s.t, diffs[i + 1]);
        all.interval(h, d, d1);
        if !blend[i] && !blend[i + 1] {
            away.interval(h, d, d1);
        }
    }
    (all, away)
}
