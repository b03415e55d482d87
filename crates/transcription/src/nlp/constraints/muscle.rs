//! Activation and fibre-velocity rows of every muscle at both ends of the segment
//! (interleaved per muscle: activation at the start, fibre velocity at the start,
//! activation at the end):
//! `s + vbar <= 1` (activation) and `vbar <= vbar_max` (fibre velocity, start only), with
//! `vbar = (d . qd) / v_max + c (s_{k+1} - s_k) / h` (the tendon-rate term elastic only).

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};

/// The [`RowKind::Activation`] and [`RowKind::FibreVelocity`] rows.
pub(super) struct MuscleBounds;

impl SegmentConstraint for MuscleBounds {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let (p, l, z) = (s.p, s.l, s.z);
        let (node, next, nq) = (s.node, s.next, s.nq);
        let elastic = p.tendon == gaitopt_costs::Tendon::Elastic;
        let inf = f64::INFINITY;
        for (i, m) in p.model.muscles().iter().enumerate() {
            let rate_coef = if elastic {
                s.scales[i] / (s.h_seg * m.k_tendon * m.v_max)
            } else {
                0.0
            };
            let rate_term = rate_coef * (s.s1[i] - s.s0[i]);
            for at_end in [false, true] {
                // the end of a segment is the next node, except before a collision,
                // where the velocities jump: there the integrated end state is used
                let chained_end = at_end && s.pre_impact;
                let qd = if chained_end {
                    &s.seg.x_end[nq..]
                } else if at_end {
                    &z[l.state(next)][nq..]
                } else {
                    &s.x0[nq..]
                };
                let force = if at_end { s.s1[i] } else { s.s0[i] };
                let v_mtu: f64 = m.moment_arms.iter().zip(qd).map(|(d, v)| d * v).sum();
                let vbar = v_mtu / m.v_max + rate_term;
                let value_a = force - 1.0 + vbar;
                // the fibre-velocity bound keeps the force-velocity denominator away from
                // zero at the samples; at a segment end the activation row
                // `s <= 1 - vbar` already bounds vbar wherever the force is not zero
                let rows_here: &[(RowKind, f64, f64, f64)] = if at_end {
                    &[(RowKind::Activation, value_a, 1.0, 0.0)]
                } else {
                    &[
                        (RowKind::Activation, value_a, 1.0, 0.0),
                        (RowKind::FibreVelocity, vbar, 0.0, p.vbar_max),
                    ]
                };
                for &(kind, value, force_coef, hi) in rows_here {
                    if rows.building() {
                        if elastic {
                            rows.term(Term::Rate { i, coef: 1.0 });
                        }
                        if chained_end {
                            for (j, &d) in m.moment_arms.iter().enumerate() {
                                if d != 0.0 {
                                    rows.term(Term::XEnd {
                                        i: nq + j,
                                        coef: d / m.v_max,
                                    });
                                }
                            }
                        }
                    }
                    e.clear();
                    if s.jac {
                        let ctl = if at_end {
                            l.controls(next).start
                        } else {
                            l.controls(node).start
                        } + i;
                        e.push((ctl, force_coef));
                        if elastic {
                            e.push((l.controls(next).start + i, rate_coef));
                            e.push((l.controls(node).start + i, -rate_coef));
                            e.push((l.duration(node.phase), -rate_term / s.t_phase));
                        }
                        let grad: Vec<(usize, f64)> = m
                            .moment_arms
                            .iter()
                            .enumerate()
                            .filter(|(_, d)| **d != 0.0)
                            .map(|(j, d)| (nq + j, d / m.v_max))
                            .collect();
                        if chained_end {
                            s.chain(e, &grad, &s.seg.sens, 1.0);
                        } else {
                            let base = if at_end {
                                l.state(next).start
                            } else {
                                l.state(node).start
                            };
                            for &(j, g) in &grad {
                                e.push((base + j, g));
                            }
                        }
                    }
                    rows.push(kind, -inf, hi, value, e);
                }
            }
        }
    }
}
