//! The exact Hessian of the Lagrangian, segment by segment.
//!
//! Each segment's element is the part of the Lagrangian whose curvature lies in that
//! segment's parameters (see [`crate::hessian`] for the block structure). From the row
//! terms declared when the NLP was built ([`Term`]) and the multipliers, it collects:
//! - the adjoint `mu` of the integrated end state (continuity rows, and the gradients in
//!   `x_end` of the collision, touchdown and end-force rows), the cost weights and the
//!   start-force weights, which the integrator's second-order pass turns into the
//!   integration's Hessian;
//! - the own curvature of the end-state functions (collision map, impulses, point heights,
//!   end contact forces) in `x_end` (and `u(s1)`), chained with the first-order end-state
//!   sensitivities;
//! - point heights at the start (clearance), exactly; point heights at interior sub-step
//!   boundaries (clearance between the nodes) through the integrator's second-order pass;
//! - the tendon-rate terms of the activation rows, curved in the phase duration.
//!
//! The objective's division by the stride time is added exactly by the caller.

#![allow(clippy::needless_range_loop)] // dense index arithmetic reads best with indices

use super::swing::{hermite, swing_point, Boundaries, SwingSample};
use super::GaitNlp;
use crate::integrate::{
    add_curvature, chain_state_curvature, sym_add, weighted_curvature, ControlChain, FdBuffers,
    Integrator, SampleWeight, SegmentInput, SegmentWeights,
};
use crate::layout::Node;
use crate::rows::Term;
use crate::EvalFailure;
use gaitopt_ad::Dual2;
use gaitopt_model::{impact_jacobian, point_state, ImpactJacobian, JacobianWorkspace, ModelError};

/// Largest number of coordinates the point-height Hessians support.
const MAX_NQ: usize = 16;
/// Width of the second-order duals for models of up to this many coordinates.
const NARROW_NQ: usize = 10;

/// Height of `point` with its gradient and Hessian in `q`, in duals of width `N >= nq`.
fn point_height_hessian_in<const N: usize>(
    model: &gaitopt_model::Model,
    q: &[f64],
    point: usize,
) -> (Vec<f64>, Vec<f64>) {
    let nq = q.len();
    let qv: Vec<Dual2<N>> = (0..nq).map(|i| Dual2::variable(q[i], i)).collect();
    let zero = vec![Dual2::<N>::constant(0.0); nq];
    let y = point_state(model, &qv, &zero, point)[1];
    let grad = y.grad[..nq].to_vec();
    let mut hess = vec![0.0; nq * nq];
    for a in 0..nq {
        for b in 0..nq {
            hess[a * nq + b] = y.hess[a][b];
        }
    }
    (grad, hess)
}

/// Relative step of the forward differences of the collision Jacobian.
const FD_STEP: f64 = 1e-7;

/// Buffers of one thread computing segment Hessians.
pub(super) struct HessianWorker {
    pub integrator: Integrator,
    pub impact_ws: JacobianWorkspace,
}

impl HessianWorker {
    pub fn new(problem: &crate::GaitProblem) -> Self {
        let mut integrator = Integrator::new(problem);
        integrator.set_shared_curvature(true);
        Self {
            integrator,
            impact_ws: JacobianWorkspace::new(&problem.model),
        }
    }
}

impl GaitNlp {
    /// Height of `point` with its gradient and Hessian in `q`.
    fn point_height_hessian(&self, q: &[f64], point: usize) -> (Vec<f64>, Vec<f64>) {
        let nq = q.len();
        assert!(
            nq <= MAX_NQ,
            "models with more than {MAX_NQ} coordinates are not supported"
        );
        // the second-order duals cost the square of their width: the paper's models (9
        // coordinates) take the narrow ones
        if nq <= NARROW_NQ {
            point_height_hessian_in::<NARROW_NQ>(&self.problem.model, q, point)
        } else {
            point_height_hessian_in::<MAX_NQ>(&self.problem.model, q, point)
        }
    }

    /// The dense `np x np` Hessian of segment `s`'s element into `out`, with the
    /// evaluation buffers of `worker` (the cached first-order results are only read, so
    /// segments can be done on several threads), the integration differentiated twice on
    /// `coarse_substeps` sub-steps (`None`: the problem's own).
    pub(super) fn element_hessian(
        &self,
        worker: &mut HessianWorker,
        s: usize,
        coarse_substeps: Option<usize>,
        sigma: f64,
        mult_g: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalFailure> {
        let at = ElementAt::new(self, s, worker.integrator.np());
        let (nx, np) = (at.nx, at.np);
        out.fill(0.0);
        let mut w = self.term_weights(&at, mult_g);

        // end-state functions: first order into mu, own curvature chained with S_end
        let x_end = self.cache.segs[s].x_end.clone();
        let sens_x: Vec<f64> = self.cache.segs[s].sens[..nx * np].to_vec();
        let mut acc = Accumulator {
            lower: vec![0.0; np * np],
            m: vec![0.0; nx * np],
            p: vec![0.0; np * at.nu],
        };
        if w.end_w.iter().any(|v| *v != 0.0) {
            self.end_force_curvature(&at, worker, &x_end, &sens_x, &mut w, &mut acc)?;
        }
        let mut w_xx = vec![0.0; nx * nx];
        let mut any_end = false;
        if w.qd_w.iter().chain(&w.impulse_w).any(|v| *v != 0.0) {
            any_end = true;
            self.collision_curvature(&at, worker, &x_end, &mut w, &mut w_xx)?;
        }
        any_end |= self.height_curvature(&at, &x_end, &mut w, &mut w_xx, &mut acc.lower);
        if any_end {
            let zeros = vec![0.0; at.nu];
            let (m, p) = (&mut acc.m, &mut acc.p);
            let state_only = at.state_only(&zeros);
            chain_state_curvature(&mut acc.lower, np, &sens_x, &w_xx, None, state_only, m, p);
        }
        self.rate_curvature(&at, &w.rate_w, &mut acc.lower);
        for &(a, b, wt) in &w.products {
            sym_add(&mut acc.lower, np, a, b, wt);
        }
        let mut samples = self.swing_curvature(&at, &mut w, &mut acc);
        for r in 0..np {
            for c in 0..=r {
                let v = acc.lower[r * np + c];
                out[r * np + c] += v;
                if r != c {
                    out[c * np + r] += v;
                }
            }
        }

        // the integration, differentiated twice on `hs` sub-steps
        let substeps = self.problem.substeps;
        let hs = coarse_substeps.unwrap_or(substeps);
        if hs != substeps {
            samples = coarsen(samples, &mut w.mu_x, hs, substeps);
        }
        let (wm, wp) = self.weights();
        let l = self.layout;
        let t: f64 = (0..l.phases).map(|k| at.z[l.duration(k)]).sum();
        let kappa = [sigma * wm / t, sigma * wp / t];
        let weights = SegmentWeights {
            mu_x: &w.mu_x,
            kappa,
            start_forces: &w.start_w,
            samples: &samples,
        };
        let seg = SegmentInput::at(&self.problem, at.z, at.node);
        let recorded = (hs == substeps).then(|| self.cache.segs[s].stages.as_slice());
        worker
            .integrator
            .segment_hessian(&self.problem, &seg, hs, &weights, recorded, out)
            .map_err(|e| at.err(e))
    }

    /// The weights of every nonlinear term of the segment's rows, `lambda_row * coef`.
    fn term_weights(&self, at: &ElementAt, mult_g: &[f64]) -> TermWeights {
        let n_rows_here = self.problem.phases[at.node.phase].contacts.n_rows();
        let n_rows_next = self.problem.phases[at.next.phase].contacts.n_rows();
        let mut w = TermWeights {
            mu_x: vec![0.0; at.nx],
            start_w: vec![0.0; n_rows_here],
            end_w: vec![0.0; n_rows_here],
            qd_w: vec![0.0; at.nq],
            impulse_w: vec![0.0; n_rows_next],
            heights: Vec::new(),
            swing_heights: Vec::new(),
            rate_w: vec![0.0; at.nu],
            products: Vec::new(),
            sub_states: Vec::new(),
        };
        for &(row, term) in &self.seg_terms[at.s] {
            let lam = mult_g[row];
            if lam == 0.0 {
                continue;
            }
            match term {
                Term::XEnd { i, coef } => w.mu_x[i] += lam * coef,
                Term::StartForce { r, coef } => w.start_w[r] += lam * coef,
                Term::EndForce { r, coef } => w.end_w[r] += lam * coef,
                Term::ImpactQd { i, coef } => w.qd_w[i] += lam * coef,
                Term::Impulse { r, coef } => w.impulse_w[r] += lam * coef,
                Term::Height {
                    point,
                    at_end,
                    coef,
                } => w.heights.push((point, at_end, lam * coef)),
                Term::SwingHeight {
                    point,
                    step,
                    frac,
                    coef,
                } => w
                    .swing_heights
                    .push((point, SwingSample { step, frac }, lam * coef)),
                Term::Rate { i, coef } => w.rate_w[i] += lam * coef,
                Term::Product { a, b, coef } => w.products.push((a, b, lam * coef)),
                Term::SubState { k, i, coef } => w.sub_states.push((k, i, lam * coef)),
            }
        }
        w
    }

    /// The end contact forces `f(x_end, u(s1))`, weighted: their gradient into `mu_x` and
    /// their curvature in `(x_end, u(s1))` chained with the end-state sensitivities.
    fn end_force_curvature(
        &self,
        at: &ElementAt,
        worker: &mut HessianWorker,
        x_end: &[f64],
        sens_x: &[f64],
        w: &mut TermWeights,
        acc: &mut Accumulator,
    ) -> Result<(), EvalFailure> {
        let (l, nq, nx, nu, np) = (self.layout, at.nq, at.nx, at.nu, at.np);
        let mut w_xx = vec![0.0; nx * nx];
        let mut w_xu = vec![0.0; nx * nu];
        let u_end: Vec<f64> = at.z[l.controls(at.next)]
            .iter()
            .zip(&at.scales)
            .map(|(s, c)| s * c)
            .collect();
        let contacts = &self.problem.phases[at.node.phase].contacts;
        let dy = worker.integrator.dynamics();
        let mut fd = FdBuffers::default();
        let weights: Vec<f64> = std::iter::repeat_n(0.0, nq)
            .chain(w.end_w.iter().copied())
            .collect();
        let mut curv = Vec::new();
        weighted_curvature(
            dy,
            &self.problem,
            contacts,
            x_end,
            &u_end,
            &weights,
            &mut fd,
            &mut curv,
        )
        .map_err(|e| at.err(e))?;
        add_curvature(&curv, nx, nu, &mut w_xx, &mut w_xu);
        // first order: the weighted row at the base point
        for (m, r) in w.mu_x.iter_mut().zip(&fd.base_rows()[..nx]) {
            *m += r;
        }
        let zeros = vec![0.0; nu];
        let controls = ControlChain {
            col_s0: at.col_s0,
            col_s1: at.col_s1,
            c0: &zeros,
            c1: &at.scales,
        };
        chain_state_curvature(
            &mut acc.lower,
            np,
            sens_x,
            &w_xx,
            Some(&w_xu),
            controls,
            &mut acc.m,
            &mut acc.p,
        );
        Ok(())
    }

    /// The collision map at the phase end, weighted (post-impact velocities and normal
    /// impulses): its gradient into `mu_x`, its curvature in `x_end` (forward differences
    /// of its exact Jacobian) into `w_xx`.
    fn collision_curvature(
        &self,
        at: &ElementAt,
        worker: &mut HessianWorker,
        x_end: &[f64],
        w: &mut TermWeights,
        w_xx: &mut [f64],
    ) -> Result<(), EvalFailure> {
        let (nq, nx) = (at.nq, at.nx);
        let contacts = self.problem.phases[at.next.phase].contacts.clone();
        let (q, qd) = x_end.split_at(nq);
        let mut base = ImpactJacobian::default();
        let mut pert = ImpactJacobian::default();
        let model = &self.problem.model;
        impact_jacobian(model, &mut worker.impact_ws, q, qd, &contacts, &mut base)
            .map_err(|e| at.err(e))?;
        let (qd_w, impulse_w) = (&w.qd_w, &w.impulse_w);
        let weighted = |ij: &ImpactJacobian, col: usize| -> f64 {
            let mut v = 0.0;
            for (i, &w) in qd_w.iter().enumerate() {
                v += w * ij.d_qd_plus[i * nx + col];
            }
            for (r, &w) in impulse_w.iter().enumerate() {
                v += w * ij.d_impulses[r * nx + col];
            }
            v
        };
        for (j, mu) in w.mu_x.iter_mut().enumerate() {
            *mu += weighted(&base, j);
        }
        let mut xp = x_end.to_vec();
        for j in 0..nx {
            let hj = FD_STEP * (1.0 + x_end[j].abs());
            xp[j] = x_end[j] + hj;
            let (qp, qdp) = xp.split_at(nq);
            impact_jacobian(model, &mut worker.impact_ws, qp, qdp, &contacts, &mut pert)
                .map_err(|e| at.err(e))?;
            xp[j] = x_end[j];
            for c in 0..nx {
                let v = (weighted(&pert, c) - weighted(&base, c)) / hj;
                w_xx[j * nx + c] += 0.5 * v;
                w_xx[c * nx + j] += 0.5 * v;
            }
        }
        Ok(())
    }

    /// Point heights at the start (exactly, into `lower`) and at the end state (gradient
    /// into `mu_x`, curvature into `w_xx`); true when there is an end-state height.
    fn height_curvature(
        &self,
        at: &ElementAt,
        x_end: &[f64],
        w: &mut TermWeights,
        w_xx: &mut [f64],
        lower: &mut [f64],
    ) -> bool {
        let (nq, nx, np) = (at.nq, at.nx, at.np);
        let mut any_end = false;
        for &(point, at_end, wt) in &w.heights {
            let q = if at_end {
                &x_end[..nq]
            } else {
                &at.z[self.layout.state(at.node)][..nq]
            };
            let (grad, hess) = self.point_height_hessian(q, point);
            if at_end {
                any_end = true;
                for a in 0..nq {
                    w.mu_x[a] += wt * grad[a];
                    for b in 0..nq {
                        w_xx[a * nx + b] += wt * hess[a * nq + b];
                    }
                }
            } else {
                // the start state is the first parameters
                for a in 0..nq {
                    for b in 0..=a {
                        lower[a * np + b] += wt * hess[a * nq + b];
                    }
                }
            }
        }
        any_end
    }

    /// The tendon-rate terms `c (s1 - s0) / T`, `c = sc N / (k v_max)`, curved in `T`.
    fn rate_curvature(&self, at: &ElementAt, rate_w: &[f64], lower: &mut [f64]) {
        let (l, np, z) = (self.layout, at.np, at.z);
        let (col_s0, col_s1, col_t, t_phase) = (at.col_s0, at.col_s1, at.col_t, at.t_phase);
        for (i, &w) in rate_w.iter().enumerate() {
            if w == 0.0 {
                continue;
            }
            let mus = &self.problem.model.muscles()[i];
            let rate_coef = at.scales[i] / (at.h_seg * mus.k_tendon * mus.v_max);
            let rate_term = rate_coef * (z[l.controls(at.next)][i] - z[l.controls(at.node)][i]);
            sym_add(lower, np, col_t, col_t, w * rate_term / (t_phase * t_phase));
            sym_add(lower, np, col_t, col_s1 + i, -w * rate_coef / t_phase);
            sym_add(lower, np, col_t, col_s0 + i, w * rate_coef / t_phase);
        }
    }

    /// Point heights between the nodes, `y(q(s))` with `q(s)` linear in the boundary
    /// states `x_k`, `x_(k+1)` and bilinear in the sub-step `h(T)` and their velocities
    /// (see `swing`): the height's own curvature chained with the tangent of `q(s)`; the
    /// cross terms of `h(T)` with the boundary velocities; and the height's gradient,
    /// weighted, into the adjoints of the boundary states (returned per interior sample,
    /// the end's in `mu_x`), which the integration's second-order pass carries (the start
    /// state is a parameter: its second derivatives are zero). The rows that use a
    /// boundary state linearly (`Term::SubState`) add their weights to the same adjoints.
    fn swing_curvature(
        &self,
        at: &ElementAt,
        w: &mut TermWeights,
        acc: &mut Accumulator,
    ) -> Vec<SampleWeight> {
        let (nq, nx, np) = (at.nq, at.nx, at.np);
        let (col_t, t_phase) = (at.col_t, at.t_phase);
        let substeps = self.problem.substeps;
        let mut samples: Vec<SampleWeight> = Vec::new();
        let bounds = Boundaries {
            x0: &at.z[self.layout.state(at.node)],
            seg: &self.cache.segs[at.s],
            substeps,
            nx,
            np,
        };
        let h = at.h_seg / substeps as f64;
        let dh_dt = h / t_phase;
        let mut adjoint = |k: usize, i: usize, v: f64, mu_x: &mut [f64]| {
            if k == substeps {
                mu_x[i] += v;
            } else if k > 0 {
                let slot = match samples.iter().position(|sw| sw.sample == k) {
                    Some(j) => j,
                    None => {
                        samples.push(SampleWeight {
                            sample: k,
                            mu_x: vec![0.0; nx],
                        });
                        samples.len() - 1
                    }
                };
                samples[slot].mu_x[i] += v;
            }
        };
        let zeros = vec![0.0; at.nu];
        let state_only = at.state_only(&zeros);
        let mut row = vec![0.0; np];
        let mu_x = &mut w.mu_x;
        for &(point, sample, wt) in &w.swing_heights {
            let sp = swing_point(&bounds, sample, nq, (h, dh_dt, col_t), true);
            let (grad, hess) = self.point_height_hessian(&sp.q, point);
            let weighted: Vec<f64> = hess.iter().map(|v| wt * v).collect();
            chain_state_curvature(
                &mut acc.lower,
                np,
                &sp.tangent,
                &weighted,
                None,
                state_only,
                &mut acc.m,
                &mut acc.p,
            );
            let (k0, k1) = (sample.step, sample.step + 1);
            for a in 0..nq {
                let g = wt * grad[a];
                if g == 0.0 {
                    continue;
                }
                adjoint(k0, a, g * sp.pos_weights[0], mu_x);
                adjoint(k1, a, g * sp.pos_weights[1], mu_x);
                adjoint(k0, nq + a, g * sp.vel_weights[0], mu_x);
                adjoint(k1, nq + a, g * sp.vel_weights[1], mu_x);
                if sample.frac > 0.0 {
                    // d2 / dT dp of h(T) (h10 qd_k + h11 qd_(k+1))
                    let [_, h10, _, h11] = hermite(sample.frac);
                    for (k, c) in [(k0, h10), (k1, h11)] {
                        bounds.sens_row(k, nq + a, &mut row);
                        for (j, &r) in row.iter().enumerate() {
                            if r != 0.0 {
                                sym_add(&mut acc.lower, np, col_t, j, g * dh_dt * c * r);
                            }
                        }
                    }
                }
            }
        }
        for &(k, i, wt) in &w.sub_states {
            adjoint(k, i, wt, mu_x);
        }
        samples
    }
}

/// The weights `lambda_row * coef` of one segment's nonlinear row terms.
struct TermWeights {
    /// Adjoint of the integrated end state.
    mu_x: Vec<f64>,
    /// Start and end contact forces (rows of the phase).
    start_w: Vec<f64>,
    end_w: Vec<f64>,
    /// Post-impact velocities and impulses (rows of the next phase).
    qd_w: Vec<f64>,
    impulse_w: Vec<f64>,
    /// Point heights `(point, at_end, weight)` and between the nodes.
    heights: Vec<(usize, bool, f64)>,
    swing_heights: Vec<(usize, SwingSample, f64)>,
    /// Tendon-rate terms per muscle.
    rate_w: Vec<f64>,
    /// Products of two segment parameters `(a, b, weight)`.
    products: Vec<(usize, usize, f64)>,
    /// Sub-step boundary states `(k, i, weight)`.
    sub_states: Vec<(usize, usize, f64)>,
}

/// The element's lower triangle being summed, with the buffers of
/// [`chain_state_curvature`].
struct Accumulator {
    lower: Vec<f64>,
    m: Vec<f64>,
    p: Vec<f64>,
}

/// One segment as its element Hessian reads it.
struct ElementAt<'a> {
    s: usize,
    node: Node,
    next: Node,
    nq: usize,
    nx: usize,
    nu: usize,
    np: usize,
    z: &'a [f64],
    t_phase: f64,
    h_seg: f64,
    scales: Vec<f64>,
    col_s0: usize,
    col_s1: usize,
    col_t: usize,
}

impl<'a> ElementAt<'a> {
    fn new(nlp: &'a GaitNlp, s: usize, np: usize) -> Self {
        let l = nlp.layout;
        let node = l.all_nodes().nth(s).expect("a segment of the layout");
        let (nx, nu) = (l.nx, l.nu);
        let z = nlp.cache.z.as_slice();
        let t_phase = z[l.duration(node.phase)];
        Self {
            s,
            node,
            next: l.next(node),
            nq: nlp.problem.model.nq(),
            nx,
            nu,
            np,
            z,
            t_phase,
            h_seg: t_phase / nlp.problem.segments as f64,
            scales: nlp.problem.control_scales(),
            col_s0: nx,
            col_s1: nx + nu,
            col_t: nx + 2 * nu,
        }
    }

    /// The segment's evaluation failure.
    fn err(&self, source: ModelError) -> EvalFailure {
        EvalFailure::Dynamics {
            phase: self.node.phase,
            seg: self.node.seg,
            source,
        }
    }

    /// The control chain of functions of the state alone (no control columns).
    fn state_only<'z>(&self, zeros: &'z [f64]) -> ControlChain<'z> {
        ControlChain {
            col_s0: self.col_s0,
            col_s1: self.col_s1,
            c0: zeros,
            c1: zeros,
        }
    }
}

/// A coarser integration of `hs` sub-steps (of `substeps`) moves each interior sample's
/// adjoint to the nearest coarse boundary (the start state is a parameter, so a sample
/// nearest to it carries no curvature; one nearest to the end joins `mu_x`).
fn coarsen(
    samples: Vec<SampleWeight>,
    mu_x: &mut [f64],
    hs: usize,
    substeps: usize,
) -> Vec<SampleWeight> {
    let mut coarse: Vec<SampleWeight> = Vec::new();
    for sw in samples {
        let k = (sw.sample * hs + substeps / 2) / substeps;
        if k == 0 {
            continue;
        }
        if k >= hs {
            for (a, v) in mu_x.iter_mut().zip(&sw.mu_x) {
                *a += v;
            }
        } else if let Some(c) = coarse.iter_mut().find(|c| c.sample == k) {
            for (a, v) in c.mu_x.iter_mut().zip(&sw.mu_x) {
                *a += v;
            }
        } else {
            coarse.push(SampleWeight {
                sample: k,
                mu_x: sw.mu_x,
            });
        }
    }
    coarse
}
