//! The impedance prosthesis's rows ([`crate::impedance`]). At the segment's start node
//! (every node starts exactly one segment), with the motor's scaled control `s`, its torque
//! limit `S`, the prosthetic ankle's angle `theta` and rate `w`, and the parameters
//! `(K, c, B)` of the node's controller phase:
//! `s + (K theta - c + B w) / S = 0` ([`RowKind::ImpedanceLaw`]: the node torque `S s` is
//! the law's `-K theta + c - B w`). Its only curvature is the two products `K theta` and
//! `B w`, whose Hessian entries lie outside the segment blocks; `GaitNlp` adds them
//! itself (`add_impedance_curvature`), so the rows declare no terms.
//!
//! With the first segment, once per controller phase: `c - K theta_lo >= 0` and
//! `c - K theta_hi <= 0` ([`RowKind::ImpedanceEquilibrium`], linear), so that the
//! equilibrium `theta0 = c / K` stays within its bounds.

use super::{Segment, SegmentConstraint};
use crate::problem::Prosthesis;
use crate::rows::{RowKind, Rows};

/// The [`RowKind::ImpedanceLaw`] and [`RowKind::ImpedanceEquilibrium`] rows.
pub(super) struct ImpedanceRows;

impl SegmentConstraint for ImpedanceRows {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let Prosthesis::Impedance(bounds) = s.p.prosthesis else {
            return;
        };
        let Some(law) = s.impedance else {
            return;
        };
        let k = law.group[s.node.phase];
        let cols = law.columns(&s.l, k);
        let [kk, c, b] = cols.map(|col| s.z[col]);
        let (ci, cw) = (law.coordinate, s.nq + law.coordinate);
        let (theta, w) = (s.x0[ci], s.x0[cw]);
        let scale = law.torque_limit;
        let value = s.s0[law.control] + (kk * theta - c + b * w) / scale;
        e.clear();
        if s.jac {
            let xs = s.l.state(s.node).start;
            e.extend([
                (s.l.controls(s.node).start + law.control, 1.0),
                (xs + ci, kk / scale),
                (xs + cw, b / scale),
                (cols[0], theta / scale),
                (cols[1], -1.0 / scale),
                (cols[2], w / scale),
            ]);
        }
        rows.push(RowKind::ImpedanceLaw, 0.0, 0.0, value, e);
        if s.l.ordinal(s.node) != 0 {
            return;
        }
        let (lo, hi) = bounds.equilibrium;
        for k in 0..law.phases() {
            let cols = law.columns(&s.l, k);
            let [kk, c, _] = cols.map(|col| s.z[col]);
            for (theta, lower, upper) in [(lo, 0.0, f64::INFINITY), (hi, f64::NEG_INFINITY, 0.0)] {
                e.clear();
                if s.jac {
                    e.extend([(cols[0], -theta), (cols[1], 1.0)]);
                }
                rows.push(
                    RowKind::ImpedanceEquilibrium,
                    lower,
                    upper,
                    c - kk * theta,
                    e,
                );
            }
        }
    }
}
