//! Clearance rows of the swing points (heels and toes not in contact): at the segment's
//! start node (not where a point has just lifted off) and, with
//! `clearance_per_substep > 0`, at samples between the nodes (see `nlp/swing.rs`):
//! `y(q) >= clearance + margin`, the margin zero in the segment a point lifts off or
//! touches down in.

use super::{Segment, SegmentConstraint};
use crate::nlp::swing;
use crate::rows::{RowKind, Rows, Term};

/// The [`RowKind::Clearance`] rows.
pub(super) struct Clearance;

impl SegmentConstraint for Clearance {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let (p, l, node) = (s.p, s.l, s.node);
        let inf = f64::INFINITY;
        let prev_phase = &p.phases[(node.phase + l.phases - 1) % l.phases];
        let next_phase = &p.phases[(node.phase + 1) % l.phases];
        // the margin, except in the segment a point lifts off or touches down in
        let margin = |point| {
            let lifts_off = node.seg == 0 && prev_phase.contacts.contains(point);
            let touches_down = s.is_last && next_phase.contacts.contains(point);
            if lifts_off || touches_down {
                0.0
            } else {
                p.clearance_margin
            }
        };
        for leg in p.model.legs() {
            for point in [leg.heel, leg.toe] {
                if s.phase.contacts.contains(point) {
                    continue;
                }
                if node.seg == 0 && prev_phase.contacts.contains(point) {
                    continue;
                }
                let (y, dy) = s.point_height(&s.x0[..s.nq], point);
                rows.term(Term::Height {
                    point,
                    at_end: false,
                    coef: 1.0,
                });
                e.clear();
                if s.jac {
                    for (j, &g) in dy.iter().enumerate() {
                        e.push((l.state(node).start + j, g));
                    }
                }
                rows.push(RowKind::Clearance, p.clearance + margin(point), inf, y, e);
            }
        }
        if p.clearance_per_substep == 0 {
            return;
        }
        // and between the nodes: at the sub-step boundaries the integrator passes
        // through and at points inside every sub-step (see `swing`)
        let bounds = swing::Boundaries {
            x0: s.x0,
            seg: s.seg,
            substeps: p.substeps,
            nx: s.nx,
            np: s.np,
        };
        let h = s.h_seg / p.substeps as f64;
        let dh_dt = h / s.t_phase;
        let col_t = s.nx + 2 * s.nu;
        for sample in swing::samples(p.substeps, p.clearance_per_substep) {
            let sp = swing::swing_point(&bounds, sample, s.nq, (h, dh_dt, col_t), s.jac);
            for leg in p.model.legs() {
                for point in [leg.heel, leg.toe] {
                    if s.phase.contacts.contains(point) {
                        continue;
                    }
                    let (y, dy) = s.point_height(&sp.q, point);
                    rows.term(Term::SwingHeight {
                        point,
                        step: sample.step,
                        frac: sample.frac,
                        coef: 1.0,
                    });
                    e.clear();
                    if s.jac {
                        let grad: Vec<(usize, f64)> = dy.iter().copied().enumerate().collect();
                        s.chain(e, &grad, &sp.tangent, 1.0);
                    }
                    let lower = p.clearance + margin(point);
                    rows.push(RowKind::Clearance, lower, inf, y, e);
                }
            }
        }
    }
}
