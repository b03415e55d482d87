//! Continuity rows, one per state coordinate: `x_{k+1} - Phi(x_k, s_k, s_{k+1}, T_p) = 0`;
//! before a collision the velocity rows are impact rows `qd_{k+1} - Delta(Phi) = 0`
//! (the collision map); at the end of the stride the hip's x also shifts by the stride
//! length, `+ v sum_p T_p` (periodicity).

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};

/// The [`RowKind::Continuity`] and [`RowKind::Impact`] rows.
pub(super) struct Continuity;

impl SegmentConstraint for Continuity {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let (p, l, c, z, seg) = (s.p, s.l, s.c, s.z, s.seg);
        let (node, next, nq, nx, np) = (s.node, s.next, s.nq, s.nx, s.np);
        let wrap = s.is_last && next.phase == 0;
        let impact_here = s.pre_impact;
        let xn = &z[l.state(next)];
        let xs = l.state(next).start;
        let stride_t: f64 = (0..l.phases).map(|k| z[l.duration(k)]).sum();
        for (i, &xn_i) in xn.iter().enumerate() {
            let is_vel = i >= nq;
            let mut value = xn_i;
            e.clear();
            if s.jac {
                e.push((xs + i, 1.0));
            }
            rows.term(if impact_here && is_vel {
                Term::ImpactQd {
                    i: i - nq,
                    coef: -1.0,
                }
            } else {
                Term::XEnd { i, coef: -1.0 }
            });
            if impact_here && is_vel {
                value -= c.impact_qd[node.phase][i - nq];
                if s.jac {
                    let ij = c.impact_jac[node.phase].as_ref();
                    let ij = ij.expect("the collision's derivatives are cached with the Jacobian");
                    let grad: Vec<(usize, f64)> = (0..nx)
                        .map(|k| (k, ij.d_qd_plus[(i - nq) * nx + k]))
                        .collect();
                    s.chain(e, &grad, &seg.sens, -1.0);
                }
            } else {
                value -= seg.x_end[i];
                if s.jac {
                    for (j, &col) in s.cols.iter().enumerate() {
                        e.push((col, -seg.sens[i * np + j]));
                    }
                }
            }
            if wrap && i == 0 {
                value += p.speed * stride_t;
                if s.jac {
                    for k in 0..l.phases {
                        e.push((l.duration(k), p.speed));
                    }
                }
            }
            let kind = if impact_here && is_vel {
                RowKind::Impact
            } else {
                RowKind::Continuity
            };
            rows.push(kind, 0.0, 0.0, value, e);
        }
    }
}
