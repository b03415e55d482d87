//! Approximate left-right symmetry rows (with `symmetry` set, an even number of phases,
//! in the first half of the stride): the first leg's hip, knee and ankle angles and rates
//! at the segment's start node against the second leg's one step (half the phases) later,
//! `|q_a(k) - q_b(k + half)| <= tol` (angle, then rate tolerance).

use super::{Segment, SegmentConstraint};
use crate::layout::Node;
use crate::rows::{RowKind, Rows};

/// The [`RowKind::Symmetry`] rows.
pub(super) struct Symmetry;

impl SegmentConstraint for Symmetry {
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>) {
        let (p, l, node, z, nq) = (s.p, s.l, s.node, s.z, s.nq);
        let Some(sym) = p.symmetry else {
            return;
        };
        if !(2 * node.phase < l.phases && l.phases % 2 == 0) {
            return;
        }
        let later = Node {
            phase: node.phase + l.phases / 2,
            seg: node.seg,
        };
        let (a, b) = (&p.model.legs()[0], &p.model.legs()[1]);
        let xa = l.state(node).start;
        let xb = l.state(later).start;
        for (ja, jb) in [(a.hip, b.hip), (a.knee, b.knee), (a.ankle, b.ankle)] {
            for (off, tol) in [(0, sym.angle), (nq, sym.rate)] {
                let value = z[xa + off + ja] - z[xb + off + jb];
                e.clear();
                if s.jac {
                    e.push((xa + off + ja, 1.0));
                    e.push((xb + off + jb, -1.0));
                }
                rows.push(RowKind::Symmetry, -tol, tol, value, e);
            }
        }
    }
}
