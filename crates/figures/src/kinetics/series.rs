//! The kinetic quantities of one solution over its stride, per leg, computed from the
//! recorded samples and the model's muscles as `solution.json` stores them (nothing is
//! integrated again):
//!
//! - ground reaction force of a leg: the sum over its contact points (heel, toe);
//! - joint moment: the sum of `muscle force x moment arm` over the leg's muscles, plus the
//!   motor torque at the prosthetic ankle, positive in the joint angle's direction (hip
//!   flexion, knee extension, ankle dorsiflexion: counter-clockwise on the distal segment);
//! - joint power: moment times the joint's angular velocity (positive: generating);
//! - heel and toe heights above the ground.
//!
//! Every value is non-dimensional, as in the file (force `M g`, moment `M g l`, power
//! `M g^1.5 l^0.5`, length `l`); the figures add the SI axis.

use crate::solution::Solution;

/// The joints of a leg, in the order of the panels.
pub(crate) const JOINTS: [&str; 3] = ["hip", "knee", "ankle"];

/// One quantity of one leg over the stride: `(stride %, value)` per sample.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Trace {
    /// Index into the solution's `legs`.
    pub leg: usize,
    /// `(stride %, value)`.
    pub points: Vec<(f64, f64)>,
}

fn trace(s: &Solution, leg: usize, value: impl Fn(usize) -> f64) -> Trace {
    Trace {
        leg,
        points: (0..s.samples.t.len())
            .map(|i| (s.stride_percent(i), value(i)))
            .collect(),
    }
}

/// Stance intervals of leg `leg` in stride percent, contiguous phases merged. A phase's
/// name lists the heel and toe contact of the first leg, then of the second
/// (`H00T`: first heel and second toe on the ground), so leg `k` is in stance where
/// letters `2k` and `2k + 1` are not both `0`.
pub(crate) fn stance(s: &Solution, leg: usize) -> Vec<(f64, f64)> {
    let t0 = s.samples.t[0];
    let period = s.summary.stride_time;
    let mut out: Vec<(f64, f64)> = Vec::new();
    for p in &s.phases {
        let code = p.name.as_bytes();
        let on = code
            .get(2 * leg..2 * leg + 2)
            .is_some_and(|c| c.iter().any(|&b| b != b'0'));
        if !on {
            continue;
        }
        let a = 100.0 * (p.start - t0) / period;
        let b = 100.0 * (p.start + p.duration - t0) / period;
        match out.last_mut() {
            Some(last) if (last.1 - a).abs() < 1e-6 => last.1 = b,
            _ => out.push((a, b)),
        }
    }
    out
}

/// The contact points of leg `leg` that carry a recorded ground force.
fn contact_points(s: &Solution, leg: usize) -> Vec<&Vec<[f64; 2]>> {
    let name = &s.legs[leg];
    ["heel", "toe"]
        .iter()
        .filter_map(|p| s.samples.contact_force.get(&format!("{p}_{name}")))
        .collect()
}

/// The ground reaction force on leg `leg`, component `axis` (0 fore-aft, 1 vertical), in
/// body weights; `None` when the file records no contact force for the leg.
pub(crate) fn ground_force(s: &Solution, leg: usize, axis: usize) -> Option<Trace> {
    let points = contact_points(s, leg);
    if points.is_empty() {
        return None;
    }
    Some(trace(s, leg, |i| {
        points
            .iter()
            .map(|f| f.get(i).map_or(0.0, |f| f[axis]))
            .sum()
    }))
}

/// The moment about joint `joint` of leg `leg`: muscle forces times moment arms, plus the
/// motor at the prosthetic ankle. `None` when the file has no muscles or no muscle forces.
pub(crate) fn joint_moment(s: &Solution, leg: usize, joint: &str) -> Option<Trace> {
    if s.muscles.is_empty() || s.samples.muscle_force.len() != s.samples.t.len() {
        return None;
    }
    let name = &s.legs[leg];
    let arms: Vec<(usize, f64)> = s
        .muscles
        .iter()
        .enumerate()
        .filter(|(_, m)| &m.leg == name)
        .map(|(k, m)| {
            let d = match joint {
                "hip" => m.moment_arm.hip,
                "knee" => m.moment_arm.knee,
                _ => m.moment_arm.ankle,
            };
            (k, d)
        })
        .filter(|(_, d)| *d != 0.0)
        .collect();
    let motor = joint == "ankle"
        && crate::solution::is_prosthetic_leg(name)
        && s.samples.prosthesis_torque.len() == s.samples.t.len();
    Some(trace(s, leg, |i| {
        let f = &s.samples.muscle_force[i];
        let muscles: f64 = arms.iter().map(|&(k, d)| d * f[k]).sum();
        muscles
            + if motor {
                s.samples.prosthesis_torque[i]
            } else {
                0.0
            }
    }))
}

/// The power at joint `joint` of leg `leg`: its moment times its angular velocity.
pub(crate) fn joint_power(s: &Solution, leg: usize, joint: &str) -> Option<Trace> {
    let moment = joint_moment(s, leg, joint)?;
    let k = s.coordinate(&format!("{joint}_{}", s.legs[leg]))?;
    if s.samples.qdot.len() != s.samples.t.len() {
        return None;
    }
    Some(Trace {
        leg,
        points: moment
            .points
            .iter()
            .enumerate()
            .map(|(i, &(x, m))| (x, m * s.samples.qdot[i][k]))
            .collect(),
    })
}

/// The name a muscle has on every leg: its own without the `_<leg>` ending.
pub(crate) fn muscle_kind(name: &str, leg: &str) -> String {
    name.strip_suffix(&format!("_{leg}"))
        .unwrap_or(name)
        .to_string()
}

/// The kinds of muscle in the model, in the order of the file's first appearance.
pub(crate) fn muscle_kinds(s: &Solution) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for m in &s.muscles {
        let k = muscle_kind(&m.name, &m.leg);
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

/// Force (`activation = false`) or activation of muscle kind `kind` on leg `leg`; `None`
/// when the leg has no such muscle or the file no such samples.
pub(crate) fn muscle(s: &Solution, leg: usize, kind: &str, activation: bool) -> Option<Trace> {
    let k = s
        .muscles
        .iter()
        .position(|m| m.leg == s.legs[leg] && muscle_kind(&m.name, &m.leg) == kind)?;
    let rows = if activation {
        &s.samples.activation
    } else {
        &s.samples.muscle_force
    };
    if rows.len() != s.samples.t.len() {
        return None;
    }
    Some(trace(s, leg, |i| rows[i][k]))
}

/// Height above the ground of point `point` (`heel`, `toe`) of leg `leg`.
pub(crate) fn height(s: &Solution, leg: usize, point: &str) -> Option<Trace> {
    let track = s.samples.points.get(&format!("{point}_{}", s.legs[leg]))?;
    Some(trace(s, leg, |i| track.get(i).map_or(f64::NAN, |p| p[1])))
}

/// The time integral over the stride of `f(value)` of a trace (trapezoids, stride percent
/// converted back to time with the stride period).
pub(crate) fn integral(t: &Trace, period: f64, f: impl Fn(f64) -> f64) -> f64 {
    t.points
        .windows(2)
        .map(|w| 0.5 * (f(w[0].1) + f(w[1].1)) * (w[1].0 - w[0].0) / 100.0 * period)
        .sum()
}
