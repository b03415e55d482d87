//! Impulse rows (last segment of a phase followed by a collision): every normal impulse
//! of the collision into the next phase is compressive, `Lambda_y(Phi) >= IMPULSE_FLOOR`.
//!
//! Why the floor sits just below zero: the points of the new contact set that were already
//! on the ground arrive with zero velocity, so the impulses of a toe landing (one new
//! normal row) are the toe's approach speed times a pattern of the posture alone. At a
//! soft landing (approach speed zero, which the optima favour: a collision costs energy)
//! they vanish together with parallel gradients; with the bound at zero they would all be
//! active at once, no step could raise them all (the pattern's entries differ in sign),
//! and the multipliers of the solve would be unbounded. Measured
//! on the symmetric lambda = 0.1 head: from its one-sub-step optimum the finer stages
//! took the dual infeasibility from 1e0 to 1e13 with the bound at zero; with the floor the
//! same path converged in 39 and 79 iterations (`docs/solve.md`, "Soft landings").

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};
use gaitopt_model::Axis;

/// Lower bound of every normal impulse (non-dimensional, `M sqrt(g l)`; 1e-6 is about
/// 2e-4 N s for a 70 kg, 1 m leg walker, far below what a force plate resolves).
pub const IMPULSE_FLOOR: f64 = -1e-6;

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
            rows.push(RowKind::Impulse, IMPULSE_FLOOR, f64::INFINITY, value, e);
        }
    }
}
