//! The prosthesis drive's limits at the segment's start node (every node is the start of
//! exactly one segment), with the motor torque `tau = S s` (`s` the actuator's scaled
//! control, `S` its torque limit) and the prosthetic ankle's rate `w`:
//! `-1 <= w / speed <= 1`, `-1 <= tau / peak <= 1`, `-1 <= tau / stall + w / no_load <= 1`
//! (linear) and `-1 <= tau w / power <= 1` (one product term).
//!
//! The speed and torque-speed rows are also imposed at every RK4 sub-step boundary inside
//! the segment (and at the integrated end state before a collision, whose velocities the
//! next node does not hold), where `w` is the integrator's state, a function of the
//! segment's parameters, and the torque the controls' linear interpolation. The torque is
//! linear between the nodes, so the peak-torque rows at the nodes hold it everywhere; the
//! power rows are at the nodes only. `gaitopt verify` reports how far the dense
//! trajectory goes past each limit.

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};

/// The [`RowKind::DriveSpeed`], [`RowKind::DrivePeak`], [`RowKind::DriveEnvelope`] and
/// [`RowKind::DrivePower`] rows.
pub(super) struct DriveRows;

impl SegmentConstraint for DriveRows {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let d = &s.p.drive;
        let Some(actuator) = s.p.model.actuators().first() else {
            return;
        };
        if !d.any() {
            return;
        }
        let a = s.p.model.muscles().len(); // the actuator's control follows the muscles'
        let scale = s.scales[a];
        let c = s.nq + actuator.coordinate; // the ankle rate in the state
        let tau = scale * s.s0[a];
        let w = s.x0[c];
        let col_u = s.l.controls(s.node).start + a;
        let col_w = s.l.state(s.node).start + c;
        // `du`, `dw`: the row's derivatives in the torque control and the ankle rate,
        // `None` where the row does not depend on it; the entries never depend on the
        // values (the pattern is taken once)
        let mut row =
            |kind: RowKind, value: f64, du: Option<f64>, dw: Option<f64>, rows: &mut Rows| {
                e.clear();
                if s.jac {
                    e.extend(du.map(|v| (col_u, v)));
                    e.extend(dw.map(|v| (col_w, v)));
                }
                rows.push(kind, -1.0, 1.0, value, e);
            };
        if let Some(speed) = d.speed {
            row(
                RowKind::DriveSpeed,
                w / speed,
                None,
                Some(1.0 / speed),
                rows,
            );
        }
        if let Some(peak) = d.peak {
            row(
                RowKind::DrivePeak,
                tau / peak,
                Some(scale / peak),
                None,
                rows,
            );
        }
        if let Some((stall, no_load)) = d.line {
            let value = tau / stall + w / no_load;
            let (du, dw) = (Some(scale / stall), Some(1.0 / no_load));
            row(RowKind::DriveEnvelope, value, du, dw, rows);
        }
        if let Some(power) = d.power {
            if rows.building() {
                // parameters of the segment: the start state first, then s0
                rows.term(Term::Product {
                    a: c,
                    b: s.nx + a,
                    coef: scale / power,
                });
            }
            let (du, dw) = (Some(scale * w / power), Some(tau / power));
            row(RowKind::DrivePower, tau * w / power, du, dw, rows);
        }
        sub_steps(s, rows, e, (a, c));
    }
}

/// The speed and torque-speed rows at the sub-step boundaries `1 .. substeps` of the
/// segment, and at its end before a collision; `(a, c)` are the torque's control index
/// and the ankle rate's state index.
fn sub_steps(s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>, (a, c): (usize, usize)) {
    let d = &s.p.drive;
    if d.speed.is_none() && d.line.is_none() {
        return;
    }
    let n = s.p.substeps;
    let scale = s.scales[a];
    let (np, nx) = (s.np, s.nx);
    let last = if s.pre_impact { n } else { n - 1 };
    for k in 1..=last {
        let (x, sens) = if k == n {
            (&s.seg.x_end[..], &s.seg.sens[..])
        } else {
            let at = (k - 1) * nx;
            let sens = if s.jac {
                &s.seg.sub_sens[(k - 1) * nx * np..k * nx * np]
            } else {
                &[][..]
            };
            (&s.seg.sub_x[at..at + nx], sens)
        };
        let w = x[c];
        let f = k as f64 / n as f64;
        let tau = scale * (s.s0[a] + f * (s.s1[a] - s.s0[a]));
        let mut push = |kind: RowKind, value: f64, dw: f64, dtau: Option<f64>, rows: &mut Rows| {
            rows.term(Term::SubState { k, i: c, coef: dw });
            e.clear();
            if s.jac {
                s.chain(e, &[(c, dw)], sens, 1.0);
                if let Some(g) = dtau {
                    e.push((s.l.controls(s.node).start + a, g * scale * (1.0 - f)));
                    e.push((s.l.controls(s.next).start + a, g * scale * f));
                }
            }
            rows.push(kind, -1.0, 1.0, value, e);
        };
        if let Some(speed) = d.speed {
            push(RowKind::DriveSpeed, w / speed, 1.0 / speed, None, rows);
        }
        if let Some((stall, no_load)) = d.line {
            let value = tau / stall + w / no_load;
            push(
                RowKind::DriveEnvelope,
                value,
                1.0 / no_load,
                Some(1.0 / stall),
                rows,
            );
        }
    }
}
