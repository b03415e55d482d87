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
use crate::rows::Term;
use crate::EvalFailure;
use gaitopt_ad::Dual2;
use gaitopt_model::{impact_jacobian, point_state, ImpactJacobian, JacobianWorkspace};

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
    /// segments can be done on several threads).
    pub(super) fn element_hessian(
        &self,
        worker: &mut HessianWorker,
        s: usize,
        sigma: f64,
        lambda: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalFailure> {
        let l = self.layout;
        let node = l.all_nodes().nth(s).expect("segment");
        let next = l.next(node);
        let (nq, nx, nu) = (self.problem.model.nq(), l.nx, l.nu);
        let np = worker.integrator.np();
        let z = &self.cache.z;
        let t_phase = z[l.duration(node.phase)];
        let h_seg = t_phase / self.problem.segments as f64;
        let scales = self.problem.control_scales();
        let (col_s0, col_s1, col_t) = (nx, nx + nu, nx + 2 * nu);
        let err = |source| EvalFailure::Dynamics {
            phase: node.phase,
            seg: node.seg,
            source,
        };
        out.fill(0.0);

        // weights of every nonlinear term of this segment's rows
        let n_rows_here = self.problem.phases[node.phase].contacts.n_rows();
        let n_rows_next = self.problem.phases[next.phase].contacts.n_rows();
        let mut mu_x = vec![0.0; nx];
        let mut start_w = vec![0.0; n_rows_here];
        let mut end_w = vec![0.0; n_rows_here];
        let mut qd_w = vec![0.0; nq];
        let mut impulse_w = vec![0.0; n_rows_next];
        let mut heights: Vec<(usize, bool, f64)> = Vec::new();
        let mut swing_heights: Vec<(usize, SwingSample, f64)> = Vec::new();
        let mut rate_w = vec![0.0; nu];
        for &(row, term) in &self.seg_terms[s] {
            let lam = lambda[row];
            if lam == 0.0 {
                continue;
            }
            match term {
                Term::XEnd { i, coef } => mu_x[i] += lam * coef,
                Term::StartForce { r, coef } => start_w[r] += lam * coef,
                Term::EndForce { r, coef } => end_w[r] += lam * coef,
                Term::ImpactQd { i, coef } => qd_w[i] += lam * coef,
                Term::Impulse { r, coef } => impulse_w[r] += lam * coef,
                Term::Height {
                    point,
                    at_end,
                    coef,
                } => heights.push((point, at_end, lam * coef)),
                Term::SwingHeight {
                    point,
                    step,
                    frac,
                    coef,
                } => swing_heights.push((point, SwingSample { step, frac }, lam * coef)),
                Term::Rate { i, coef } => rate_w[i] += lam * coef,
            }
        }

        // end-state functions: first order into mu, own curvature chained with S_end
        let x_end = self.cache.segs[s].x_end.clone();
        let sens_x: Vec<f64> = self.cache.segs[s].sens[..nx * np].to_vec();
        let mut w_xx = vec![0.0; nx * nx];
        let mut w_xu = vec![0.0; nx * nu];
        let mut any_end = false;
        let mut lower = vec![0.0; np * np];
        let mut m = vec![0.0; nx * np];
        let mut p = vec![0.0; np * nu];
        if end_w.iter().any(|v| *v != 0.0) {
            let u_end: Vec<f64> = z[l.controls(next)]
                .iter()
                .zip(&scales)
                .map(|(s, c)| s * c)
                .collect();
            let contacts = &self.problem.phases[node.phase].contacts;
            let dy = worker.integrator.dynamics();
            let mut fd = FdBuffers::default();
            let weights: Vec<f64> = std::iter::repeat_n(0.0, nq)
                .chain(end_w.iter().copied())
                .collect();
            let mut curv = Vec::new();
            weighted_curvature(
                dy,
                &self.problem,
                contacts,
                &x_end,
                &u_end,
                &weights,
                &mut fd,
                &mut curv,
            )
            .map_err(err)?;
            add_curvature(&curv, nx, nu, &mut w_xx, &mut w_xu);
            // first order: the weighted row at the base point
            for (m, r) in mu_x.iter_mut().zip(&fd.base_rows()[..nx]) {
                *m += r;
            }
            let zeros = vec![0.0; nu];
            let controls = ControlChain {
                col_s0,
                col_s1,
                c0: &zeros,
                c1: &scales,
            };
            chain_state_curvature(
                &mut lower,
                np,
                &sens_x,
                &w_xx,
                Some(&w_xu),
                controls,
                &mut m,
                &mut p,
            );
        }
        w_xx.fill(0.0);
        if qd_w.iter().chain(&impulse_w).any(|v| *v != 0.0) {
            any_end = true;
            let contacts = self.problem.phases[next.phase].contacts.clone();
            let (q, qd) = x_end.split_at(nq);
            let mut base = ImpactJacobian::default();
            let mut pert = ImpactJacobian::default();
            impact_jacobian(
                &self.problem.model,
                &mut worker.impact_ws,
                q,
                qd,
                &contacts,
                &mut base,
            )
            .map_err(err)?;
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
            for (j, mu) in mu_x.iter_mut().enumerate() {
                *mu += weighted(&base, j);
            }
            let mut xp = x_end.clone();
            for j in 0..nx {
                let hj = FD_STEP * (1.0 + x_end[j].abs());
                xp[j] = x_end[j] + hj;
                let (qp, qdp) = xp.split_at(nq);
                impact_jacobian(
                    &self.problem.model,
                    &mut worker.impact_ws,
                    qp,
                    qdp,
                    &contacts,
                    &mut pert,
                )
                .map_err(err)?;
                xp[j] = x_end[j];
                for c in 0..nx {
                    let v = (weighted(&pert, c) - weighted(&base, c)) / hj;
                    w_xx[j * nx + c] += 0.5 * v;
                    w_xx[c * nx + j] += 0.5 * v;
                }
            }
        }
        for &(point, at_end, w) in &heights {
            let q = if at_end {
                &x_end[..nq]
            } else {
                &z[l.state(node)][..nq]
            };
            let (grad, hess) = self.point_height_hessian(q, point);
            if at_end {
                any_end = true;
                for a in 0..nq {
                    mu_x[a] += w * grad[a];
                    for b in 0..nq {
                        w_xx[a * nx + b] += w * hess[a * nq + b];
                    }
                }
            } else {
                // the start state is the first parameters
                for a in 0..nq {
                    for b in 0..=a {
                        lower[a * np + b] += w * hess[a * nq + b];
                    }
                }
            }
        }
        // the curvature of functions of the state alone (no control columns)
        let zeros = vec![0.0; nu];
        let state_only = ControlChain {
            col_s0,
            col_s1,
            c0: &zeros,
            c1: &zeros,
        };
        if any_end {
            chain_state_curvature(
                &mut lower, np, &sens_x, &w_xx, None, state_only, &mut m, &mut p,
            );
        }
        // tendon-rate terms  c (s1 - s0) / T, c = sc N / (k v_max)
        for (i, &w) in rate_w.iter().enumerate() {
            if w == 0.0 {
                continue;
            }
            let mus = &self.problem.model.muscles()[i];
            let rate_coef = scales[i] / (h_seg * mus.k_tendon * mus.v_max);
            let rate_term = rate_coef * (z[l.controls(next)][i] - z[l.controls(node)][i]);
            sym_add(
                &mut lower,
                np,
                col_t,
                col_t,
                w * rate_term / (t_phase * t_phase),
            );
            sym_add(&mut lower, np, col_t, col_s1 + i, -w * rate_coef / t_phase);
            sym_add(&mut lower, np, col_t, col_s0 + i, w * rate_coef / t_phase);
        }
        // point heights between the nodes, `y(q(s))` with `q(s)` linear in the boundary
        // states `x_k`, `x_(k+1)` and bilinear in the sub-step `h(T)` and their
        // velocities (see `swing`): the height's own curvature chained with the tangent
        // of `q(s)`; the cross terms of `h(T)` with the boundary velocities; and the
        // height's gradient, weighted, into the adjoints of the boundary states, which the
        // integration's second-order pass carries (the start state is a parameter: its
        // second derivatives are zero)
        let substeps = self.problem.substeps;
        let mut samples: Vec<SampleWeight> = Vec::new();
        {
            let bounds = Boundaries {
                x0: &z[l.state(node)],
                seg: &self.cache.segs[s],
                substeps,
                nx,
                np,
            };
            let h = h_seg / substeps as f64;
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
            let mut row = vec![0.0; np];
            for &(point, sample, w) in &swing_heights {
                let sp = swing_point(&bounds, sample, nq, (h, dh_dt, col_t), true);
                let (grad, hess) = self.point_height_hessian(&sp.q, point);
                let weighted: Vec<f64> = hess.iter().map(|v| w * v).collect();
                chain_state_curvature(
                    &mut lower,
                    np,
                    &sp.tangent,
                    &weighted,
                    None,
                    state_only,
                    &mut m,
                    &mut p,
                );
                let (k0, k1) = (sample.step, sample.step + 1);
                for a in 0..nq {
                    let g = w * grad[a];
                    if g == 0.0 {
                        continue;
                    }
                    adjoint(k0, a, g * sp.pos_weights[0], &mut mu_x);
                    adjoint(k1, a, g * sp.pos_weights[1], &mut mu_x);
                    adjoint(k0, nq + a, g * sp.vel_weights[0], &mut mu_x);
                    adjoint(k1, nq + a, g * sp.vel_weights[1], &mut mu_x);
                    if sample.frac > 0.0 {
                        // d2 / dT dp of h(T) (h10 qd_k + h11 qd_(k+1))
                        let [_, h10, _, h11] = hermite(sample.frac);
                        for (k, c) in [(k0, h10), (k1, h11)] {
                            bounds.sens_row(k, nq + a, &mut row);
                            for (j, &r) in row.iter().enumerate() {
                                if r != 0.0 {
                                    sym_add(&mut lower, np, col_t, j, g * dh_dt * c * r);
                                }
                            }
                        }
                    }
                }
            }
        }
        for r in 0..np {
            for c in 0..=r {
                let v = lower[r * np + c];
                out[r * np + c] += v;
                if r != c {
                    out[c * np + r] += v;
                }
            }
        }

        // the integration, differentiated twice on `hs` sub-steps: a coarser integration
        // moves each interior sample's adjoint to the nearest coarse boundary (the start
        // state is a parameter, so a sample nearest to it carries no curvature)
        let hs = self.hessian_substeps.unwrap_or(substeps);
        if hs != substeps {
            let mut coarse: Vec<SampleWeight> = Vec::new();
            for sw in samples.drain(..) {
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
            samples = coarse;
        }
        let (wm, wp) = self.weights();
        let t: f64 = (0..l.phases).map(|k| z[l.duration(k)]).sum();
        let kappa = [sigma * wm / t, sigma * wp / t];
        let weights = SegmentWeights {
            mu_x: &mu_x,
            kappa,
            start_forces: &start_w,
            samples: &samples,
        };
        let seg = SegmentInput::at(&self.problem, z, node);
        worker
            .integrator
            .segment_hessian(&self.problem, &seg, hs, &weights, out)
            .map_err(err)
    }
}
