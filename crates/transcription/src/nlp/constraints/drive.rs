//! The prosthesis drive's limits at the segment's start node (every node is the start of
//! exactly one segment), with the motor torque `tau = S s` (`s` the actuator's scaled
//! control, `S` its torque limit) and the prosthetic ankle's rate `w`:
//! `-1 <= w / speed <= 1`, `-1 <= tau / peak <= 1`, `-1 <= tau / stall + w / no_load <= 1`
//! (linear) and `-1 <= tau w / power <= 1` (one product term). The limits are not imposed
//! between the nodes; `gaitopt verify` reports how far the dense trajectory goes past them.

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
    }
}
