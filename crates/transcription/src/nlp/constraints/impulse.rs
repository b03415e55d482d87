//! Impulse rows (last segment of a phase followed by a collision): every normal impulse
//! of the collision into the next phase is compressive, `Lambda_y(Phi) >= 0`.

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};
use gaitopt_model::Axis;

/// The [`RowKind::Impulse`] rows.
pub(super) struct Impulses;

impl SegmentConstraint for Impulses {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        if !s.pre_impact {
            return;
        }
        let (c, nx, phase) = (s.c, s.nx, s.node.phase);
        let next_phase = &s.p.phases[s.next.phase];
        let ij = c.impact_jac[phase].as_ref();
        for (r, row) in next_phase.contacts.rows().iter().enumerate() {
            if row.axis != Axis::Y {
                continue;
            }
            rows.term(Term::Impulse { r, coef: 1.0 });
            e.clear();
            if s.jac {
                let ij = ij.expect("the collision's derivatives are cached with the Jacobian");
                let grad: Vec<(usize, f64)> =
                    (0..nx).map(|k| (k, ij.d_impulses[r * nx + k])).collect();
                s.chain(e, &grad, &s.seg.sens, 1.0);
            }
            let value = c.impact_impulses[phase][r];
            rows.push(RowKind::Impulse, 0.0, f64::INFINITY, value, e);
        }
    }
}
