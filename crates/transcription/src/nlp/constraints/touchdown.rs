//! Touchdown rows (last segment of a phase followed by a collision): every point the next
//! phase brings into contact reaches the ground at the integrated end state,
//! `y(q(x_end)) = 0`.

use super::{Segment, SegmentConstraint};
use crate::rows::{RowKind, Rows, Term};

/// The [`RowKind::Touchdown`] rows.
pub(super) struct Touchdown;

impl SegmentConstraint for Touchdown {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        if !s.pre_impact {
            return;
        }
        let next_phase = &s.p.phases[s.next.phase];
        for &point in &next_phase.new_points {
            let (y, dy) = s.point_height(&s.seg.x_end[..s.nq], point);
            rows.term(Term::Height {
                point,
                at_end: true,
                coef: 1.0,
            });
            e.clear();
            if s.jac {
                let grad: Vec<(usize, f64)> = dy.iter().copied().enumerate().collect();
                s.chain(e, &grad, &s.seg.sens, 1.0);
            }
            rows.push(RowKind::Touchdown, 0.0, 0.0, y, e);
        }
    }
}
