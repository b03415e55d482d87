//! The constraint rows, one module per kind, bound per shooting segment in the manner of
//! Drake's `MultipleShooting`: a kind ([`SegmentConstraint`]) writes, for one segment
//! `k` of phase `p`, its rows' bounds, values, Jacobian entries (whose columns are the
//! sparsity) and nonlinear terms through one [`Rows`] path; the assembler loops over the
//! segments in node order and binds every kind to each, in a fixed order (the row order).
//!
//! Every row depends only on its segment's parameters `(x_k, s_k, s_{k+1}, T_p)`, the
//! next node's state and, for the stride, the phase durations; the impedance law's rows
//! also on the law's parameters after the nodes.

use super::cache::Cache;
use super::GaitNlp;
use crate::impedance::ImpedanceLaw;
use crate::integrate::SegmentResult;
use crate::layout::{Layout, Node};
use crate::problem::{GaitProblem, Phase};
use crate::rows::Rows;
use gaitopt_ad::Dual;
use gaitopt_model::point_state;

mod clearance;
mod contact_force;
mod continuity;
mod drive;
mod impedance;
mod impulse;
pub use impulse::IMPULSE_FLOOR;
mod muscle;
mod symmetry;
mod touchdown;

/// Largest number of coordinates the point-height derivatives support.
const MAX_NQ: usize = 16;

/// One kind of constraint row, bound to one segment at a time.
pub(super) trait SegmentConstraint {
    /// Pushes this kind's rows of segment `s` (none where it has no rows), with the entry
    /// buffer `e` to fill per row.
    fn bind(&self, s: &Segment, rows: &mut Rows, e: &mut Vec<(usize, f64)>);
}

/// Every kind, in the order its rows appear within a segment.
const KINDS: [&dyn SegmentConstraint; 9] = [
    &muscle::MuscleBounds,
    &drive::DriveRows,
    &impedance::ImpedanceRows,
    &contact_force::ContactForces,
    &clearance::Clearance,
    &symmetry::Symmetry,
    &touchdown::Touchdown,
    &continuity::Continuity,
    &impulse::Impulses,
];

/// A shooting segment and everything its rows read at the cached point.
pub(super) struct Segment<'a> {
    /// The problem.
    pub p: &'a GaitProblem,
    /// Variable layout.
    pub l: Layout,
    /// The cached evaluation.
    pub c: &'a Cache,
    /// The cached point.
    pub z: &'a [f64],
    /// The segment's start node and the next node.
    pub node: Node,
    pub next: Node,
    /// The segment's phase.
    pub phase: &'a Phase,
    /// The segment's integration.
    pub seg: &'a SegmentResult,
    /// Columns of the segment's parameters `[x0, s0, s1, T]`.
    pub cols: Vec<usize>,
    /// Start state and the controls at both ends.
    pub x0: &'a [f64],
    pub s0: &'a [f64],
    pub s1: &'a [f64],
    /// Phase duration and segment duration.
    pub t_phase: f64,
    pub h_seg: f64,
    /// Last segment of its phase; and followed by a collision.
    pub is_last: bool,
    pub pre_impact: bool,
    /// Sizes: coordinates, states, controls, segment parameters.
    pub nq: usize,
    pub nx: usize,
    pub nu: usize,
    pub np: usize,
    /// Whether Jacobian entries are wanted.
    pub jac: bool,
    /// Control scales of the problem.
    pub scales: &'a [f64],
    /// The impedance law, with an impedance prosthesis.
    pub impedance: Option<&'a ImpedanceLaw>,
}

impl Segment<'_> {
    /// `d f / d params = sum_i grad_i S[i, :]`, mapped to the segment's columns, times
    /// `sign`, appended to `e`.
    pub fn chain(&self, e: &mut Vec<(usize, f64)>, grad: &[(usize, f64)], sens: &[f64], sign: f64) {
        let np = self.np;
        for &(i, g) in grad {
            for (j, &col) in self.cols.iter().enumerate() {
                e.push((col, sign * g * sens[i * np + j]));
            }
        }
    }

    /// Height of `point` and its gradient with respect to `q`.
    pub fn point_height(&self, q: &[f64], point: usize) -> (f64, Vec<f64>) {
        let nq = q.len();
        assert!(
            nq <= MAX_NQ,
            "models with more than {MAX_NQ} coordinates are not supported"
        );
        let qd: Vec<Dual<MAX_NQ>> = (0..nq).map(|i| Dual::variable(q[i], i)).collect();
        let zero = vec![Dual::<MAX_NQ>::constant(0.0); nq];
        let s = point_state(&self.p.model, &qd, &zero, point);
        (s[1].re, s[1].eps[..nq].to_vec())
    }
}

impl GaitNlp {
    /// Writes every row: each segment in node order, with every kind bound to it. The
    /// entry lists do not depend on values, only on structure.
    pub(super) fn assemble(&self, rows: &mut Rows) {
        let l = self.layout;
        let p = &self.problem;
        let c = &self.cache;
        let z = &c.z;
        let (nq, nx, nu) = (p.model.nq(), l.nx, l.nu);
        let np = nx + 2 * nu + 1;
        let jac = rows.wants_jac();
        let scales = p.control_scales();
        let n_seg = p.segments as f64;
        let mut e: Vec<(usize, f64)> = Vec::with_capacity(4 * np);
        for node in l.all_nodes() {
            rows.set_element(l.ordinal(node));
            let next = l.next(node);
            let t_phase = z[l.duration(node.phase)];
            let is_last = node.seg + 1 == l.segments;
            let s = Segment {
                p,
                l,
                c,
                z,
                node,
                next,
                phase: &p.phases[node.phase],
                seg: &c.segs[l.ordinal(node)],
                cols: self.seg_cols(node),
                x0: &z[l.state(node)],
                s0: &z[l.controls(node)],
                s1: &z[l.controls(next)],
                t_phase,
                h_seg: t_phase / n_seg,
                is_last,
                pre_impact: is_last && p.phases[next.phase].starts_with_impact(),
                nq,
                nx,
                nu,
                np,
                jac,
                scales: &scales,
                impedance: self.impedance.as_ref(),
            };
            for kind in KINDS {
                kind.bind(&s, rows, &mut e);
            }
        }
    }
}
