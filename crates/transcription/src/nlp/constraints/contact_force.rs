//! Normal-force and friction rows at the segment start (and, in the last segment of a
//! phase, at the phase end), per normal contact row `r`:
//! `f_y >= 0` (normal force), then, with a friction coefficient and a tangential row,
//! `+-f_x - mu f_y <= 0` (friction).

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};
use gaitopt_model::Axis;

/// The [`RowKind::NormalForce`] and [`RowKind::Friction`] rows.
pub(super) struct ContactForces;

impl SegmentConstraint for ContactForces {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let (p, c, seg, np) = (s.p, s.c, s.seg, s.np);
        let inf = f64::INFINITY;
        let force_sets: Vec<(&[f64], &[f64])> = {
            let mut v = vec![(seg.start_forces.as_slice(), seg.start_forces_jac.as_slice())];
            if s.is_last {
                v.push((
                    c.end_forces[s.node.phase].as_slice(),
                    c.end_forces_jac[s.node.phase].as_slice(),
                ));
            }
            v
        };
        for (set, (forces, fjac)) in force_sets.into_iter().enumerate() {
            let at_end = set == 1;
            let force_term = |r: usize, coef: f64| {
                if at_end {
                    Term::EndForce { r, coef }
                } else {
                    Term::StartForce { r, coef }
                }
            };
            let crow = s.phase.contacts.rows();
            for (r, row) in crow.iter().enumerate() {
                if row.axis != Axis::Y {
                    continue;
                }
                rows.term(force_term(r, 1.0));
                e.clear();
                if s.jac {
                    for (j, &col) in s.cols.iter().enumerate() {
                        e.push((col, fjac[r * np + j]));
                    }
                }
                rows.push(RowKind::NormalForce, 0.0, inf, forces[r], e);
                let Some(mu) = p.friction else {
                    continue;
                };
                let Some(rx) = crow
                    .iter()
                    .position(|o| o.point == row.point && o.axis == Axis::X)
                else {
                    continue;
                };
                for sign in [1.0, -1.0] {
                    rows.term(force_term(rx, sign));
                    rows.term(force_term(r, -mu));
                    e.clear();
                    if s.jac {
                        for (j, &col) in s.cols.iter().enumerate() {
                            e.push((col, sign * fjac[rx * np + j] - mu * fjac[r * np + j]));
                        }
                    }
                    let value = sign * forces[rx] - mu * forces[r];
                    rows.push(RowKind::Friction, -inf, 0.0, value, e);
                }
            }
        }
    }
}
