//! Second derivatives of one segment: the Hessian, in the segment parameters
//! `p = [x0, s0, s1, T_p]`, of `mu' x_end + kappa_met C_met + kappa_pros C_pros` plus a
//! weighted sum of the contact forces at the segment start.
//!
//! Second-order adjoint of the RK4 recursion. The forward pass (the first-order one, with
//! every stage recorded: the evaluation cache's at the same point, else one of its own)
//! gives each stage's input `Y_i` and its tangent `dY_i/dp`; a
//! backward pass gives the adjoint `kbar_i` of each stage derivative `k_i = F(Y_i, u, udot)`.
//! The Hessian is then the sum over the nonlinear operations of adjoint times curvature in
//! the forward tangents:
//! - `dY' [d2 (kbar' F) / dY du] dY` per stage: the dynamics part by forward differences of
//!   the weighted dynamics Jacobian along the 18 state directions (the dynamics are
//!   linear in the controls; `dynamics_curvature.rs`), the cost part exactly (second-order
//!   dual numbers in each cost term's three inputs; the terms in the velocity `v = a' x`
//!   become state-space weights, taken through the stage's tangent in one dense
//!   product);
//! - the products of the step `h(T)` with stage derivatives (`y+ = y + h/6 sum w_i k_i`,
//!   `Y_i = y + a_i h k_(i-1)`), bilinear in `T` and `k`;
//! - the control rates `udot = sc (s1 - s0) N / T`, curved in `T`.

use super::{
    add_curvature, stage_cost, weighted_curvature, ControlChain, FdBuffers, Integrator,
    SegmentInput, TermGeometry, STAGE_OFFSET, STAGE_WEIGHT,
};
use crate::problem::GaitProblem;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::Parallelism;
use gaitopt_model::ModelError;

/// What the segment's element weighs.
#[derive(Clone, Copy, Debug)]
pub struct SegmentWeights<'a> {
    /// Adjoint of the end state (`nx`).
    pub mu_x: &'a [f64],
    /// Weights of `C_met` and `C_pros`.
    pub kappa: [f64; 2],
    /// Weights of the contact-force rows at the segment start (empty: none).
    pub start_forces: &'a [f64],
    /// Functions of the state at interior sub-step boundaries (empty: none).
    pub samples: &'a [SampleWeight],
}

/// The adjoint of the state at an interior sub-step boundary of the segment from the
/// functions of that state outside the integration (the point heights of the clearance
/// rows between the nodes), already weighted by the multipliers. Their own curvature is
/// the caller's.
#[derive(Clone, Debug)]
pub struct SampleWeight {
    /// Sub-step boundary, 1 .. substeps - 1.
    pub sample: usize,
    /// Weighted gradient in the state there (`nx`).
    pub mu_x: Vec<f64>,
}

/// One recorded stage of the forward pass.
#[derive(Clone, Debug, Default)]
pub(crate) struct Stage {
    pub theta: f64,
    pub xs: Vec<f64>,
    pub u: Vec<f64>,
    pub udot: Vec<f64>,
    /// `d Y / d p` (x rows, `nx x np`).
    pub ds: Vec<f64>,
    /// `d k / d p` (`nz x np`).
    pub dk: Vec<f64>,
    /// `d qdd / d [q, qd, u]`.
    pub d_qdd: Vec<f64>,
    pub met_x: Vec<f64>,
    pub pros_x: Vec<f64>,
    pub met_udot: Vec<f64>,
    pub pros_udot: Vec<f64>,
}

/// Buffers of the second-order pass.
#[derive(Clone, Debug)]
pub(crate) struct Workspace {
    ybar: Vec<f64>,
    ysum: Vec<f64>,
    ynext: Vec<f64>,
    kbar: Vec<f64>,
    ybar_stage: Vec<f64>,
    fd: FdBuffers,
    /// First-order adjoints of every stage: `kbar`, the step's `ybar`, `Ybar_stage`.
    kbars: Vec<f64>,
    ybars: Vec<f64>,
    ystages: Vec<f64>,
    /// Weight vectors on `[qdd; forces]` of the stages sharing one dynamics curvature.
    weights: Vec<f64>,
    /// Their curvatures (`nx x ncol` each) from [`weighted_curvature`].
    curv: Vec<f64>,
    w_xx: Vec<f64>,
    w_xu: Vec<f64>,
    m: Vec<f64>,
    p: Vec<f64>,
    h: Vec<f64>,
    c0: Vec<f64>,
    c1: Vec<f64>,
    g: Vec<f64>,
}

impl Workspace {
    pub fn new(nx: usize, nu: usize, np: usize) -> Self {
        let nz = nx + 2;
        Self {
            ybar: vec![0.0; nz],
            ysum: vec![0.0; nz],
            ynext: vec![0.0; nz],
            kbar: vec![0.0; nz],
            ybar_stage: vec![0.0; nz],
            fd: FdBuffers::default(),
            kbars: Vec::new(),
            ybars: Vec::new(),
            ystages: Vec::new(),
            weights: Vec::new(),
            curv: Vec::new(),
            w_xx: vec![0.0; nx * nx],
            w_xu: vec![0.0; nx * nu],
            m: vec![0.0; nx * np],
            p: vec![0.0; np * nu],
            h: vec![0.0; np * np],
            c0: vec![0.0; nu],
            c1: vec![0.0; nu],
            g: vec![0.0; np],
        }
    }

    /// Adds `Z' W Z` for the workspace's weights `w_xx`, `w_xu` to `h`
    /// ([`chain_state_curvature`]), `Z` the stage's state tangent `ds` and its control
    /// tangent: the controls interpolated at `theta` between the columns `cols` of `s0`
    /// and `s1`, times their `scales`.
    fn chain_stage(
        &mut self,
        np: usize,
        ds: &[f64],
        theta: f64,
        scales: &[f64],
        cols: (usize, usize),
    ) {
        for ((c0, c1), &sc) in self.c0.iter_mut().zip(&mut self.c1).zip(scales) {
            *c0 = (1.0 - theta) * sc;
            *c1 = theta * sc;
        }
        let controls = ControlChain {
            col_s0: cols.0,
            col_s1: cols.1,
            c0: &self.c0,
            c1: &self.c1,
        };
        chain_state_curvature(
            &mut self.h,
            np,
            ds,
            &self.w_xx,
            Some(&self.w_xu),
            controls,
            &mut self.m,
            &mut self.p,
        );
    }
}

/// Adds `v` to the symmetric pair `(r, c)` of a lower-triangle accumulator: the full matrix
/// gains `v` at both `(r, c)` and `(c, r)` (`2 v` on the diagonal).
#[inline]
pub(crate) fn sym_add(h: &mut [f64], np: usize, r: usize, c: usize, v: f64) {
    if r == c {
        h[r * np + r] += 2.0 * v;
    } else {
        h[r.max(c) * np + r.min(c)] += v;
    }
}

/// Adds `Z' W Z` to the lower triangle of `h` for `Z = [ds; du]`: `ds` the `nx x np` state
/// tangent, `du` the control tangent (`c0` on the `s0` columns, `c1` on the `s1` columns),
/// `W` with state block `w_xx` (`nx x nx`, symmetric) and cross block `w_xu` (`nx x nu`);
/// the control block is zero.
#[allow(clippy::too_many_arguments)]
pub(crate) fn chain_state_curvature(
    h: &mut [f64],
    np: usize,
    ds: &[f64],
    w_xx: &[f64],
    w_xu: Option<&[f64]>,
    controls: ControlChain,
    m: &mut [f64],
    p: &mut [f64],
) {
    let nx = ds.len() / np;
    let nu = controls.c0.len();
    let ds_m = faer::mat::from_row_major_slice(ds, nx, np);
    // m = W_xx ds (nx x np), then h += ds' m on the lower triangle: dense products
    // (faer's small-matrix kernels, 2-4x fewer instructions than the loops they replaced)
    matmul(
        faer::mat::from_row_major_slice_mut(&mut m[..nx * np], nx, np),
        faer::mat::from_row_major_slice(w_xx, nx, nx),
        ds_m,
        None,
        1.0,
        Parallelism::None,
    );
    triangular::matmul(
        faer::mat::from_row_major_slice_mut(&mut h[..np * np], np, np),
        BlockStructure::TriangularLower,
        ds_m.transpose(),
        BlockStructure::Rectangular,
        faer::mat::from_row_major_slice(&m[..nx * np], nx, np),
        BlockStructure::Rectangular,
        Some(1.0),
        1.0,
        Parallelism::None,
    );
    let Some(w_xu) = w_xu else { return };
    // p = ds' W_xu (np x nu); cross terms onto the control columns
    matmul(
        faer::mat::from_row_major_slice_mut(&mut p[..np * nu], np, nu),
        ds_m.transpose(),
        faer::mat::from_row_major_slice(w_xu, nx, nu),
        None,
        1.0,
        Parallelism::None,
    );
    for a in 0..np {
        for k in 0..nu {
            let v = p[a * nu + k];
            if v != 0.0 {
                if controls.c0[k] != 0.0 {
                    sym_add(h, np, a, controls.col_s0 + k, v * controls.c0[k]);
                }
                if controls.c1[k] != 0.0 {
                    sym_add(h, np, a, controls.col_s1 + k, v * controls.c1[k]);
                }
            }
        }
    }
}

/// Sizes, steps and parameter columns of one segment's integration.
#[derive(Clone, Copy)]
struct Steps {
    nq: usize,
    nx: usize,
    nu: usize,
    np: usize,
    nz: usize,
    ncol: usize,
    substeps: usize,
    h: f64,
    h_seg: f64,
    t_phase: f64,
    dh_dt: f64,
    col_s0: usize,
    col_s1: usize,
    col_t: usize,
}

impl Integrator {
    /// Adds the Hessian of the segment element weighted by `w` to `out` (`np x np`, full
    /// symmetric). Runs its own forward pass (the cached first-order results are not
    /// touched).
    pub(crate) fn segment_hessian(
        &mut self,
        problem: &GaitProblem,
        seg: &SegmentInput,
        substeps: usize,
        w: &SegmentWeights,
        recorded: Option<&[Stage]>,
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let (nq, nx, nu) = (self.nq, self.nx, self.nu);
        let np = self.np();
        let n_seg = problem.segments as f64;
        let t_phase = seg.phase_duration;
        let h_seg = t_phase / n_seg;
        let s = Steps {
            nq,
            nx,
            nu,
            np,
            nz: nx + 2,
            ncol: nx + nu,
            substeps,
            h: h_seg / substeps as f64,
            h_seg,
            t_phase,
            dh_dt: 1.0 / (n_seg * substeps as f64),
            col_s0: nx,
            col_s1: nx + nu,
            col_t: nx + 2 * nu,
        };

        // the stages of the first-order pass at this point when the caller kept them
        // (the evaluation cache records them), else a forward pass of its own
        let mut scratch = super::SegmentResult::default();
        let recorded = recorded.filter(|st| st.len() >= substeps * 4);
        if recorded.is_none() {
            let (record, curvature) = (self.record, self.curvature);
            self.record = true;
            self.curvature = false;
            let fwd = self.with_sensitivities(problem, seg, substeps, &mut scratch);
            self.record = record;
            self.curvature = curvature;
            if let Err(e) = fwd {
                self.stages = std::mem::take(&mut scratch.stages);
                return Err(e);
            }
        }
        let stages: &[Stage] = recorded.unwrap_or(&scratch.stages);

        let mut ws = std::mem::replace(&mut self.so, Workspace::new(0, 0, 0));
        ws.h.fill(0.0);
        ws.ybar.fill(0.0);
        ws.ybar[..nx].copy_from_slice(w.mu_x);
        ws.ybar[nx] = w.kappa[0];
        ws.ybar[nx + 1] = w.kappa[1];
        self.adjoint_pass(&mut ws, &s, w, stages);
        let result = self.dynamics_curvature_pass(&mut ws, &s, problem, seg, w, stages);
        if result.is_ok() {
            self.stage_pass(&mut ws, &s, problem, stages);
            for r in 0..np {
                for c in 0..=r {
                    let v = ws.h[r * np + c];
                    out[r * np + c] += v;
                    if r != c {
                        out[c * np + r] += v;
                    }
                }
            }
        }
        self.so = ws;
        if recorded.is_none() {
            self.stages = std::mem::take(&mut scratch.stages);
        }
        result
    }

    /// Pass 1: the first-order adjoint of every stage (it does not depend on the
    /// curvature), so that a stage's dynamics curvature can be taken together with the
    /// other stages that share it.
    fn adjoint_pass(&self, ws: &mut Workspace, s: &Steps, w: &SegmentWeights, stages: &[Stage]) {
        let (nq, nx, nz, ncol, h) = (s.nq, s.nx, s.nz, s.ncol, s.h);
        let nst = s.substeps * 4;
        ws.kbars.resize(nst * nz, 0.0);
        ws.ybars.resize(nst * nz, 0.0);
        ws.ystages.resize(nst * nz, 0.0);
        for step in (0..s.substeps).rev() {
            ws.ysum.fill(0.0);
            ws.ynext.fill(0.0);
            for st in (0..4).rev() {
                let n = step * 4 + st;
                // kbar = h/6 w_st ybar+ + a_(st+1) h Ybar_(st+1)
                let a_next = if st < 3 { STAGE_OFFSET[st + 1] } else { 0.0 };
                for i in 0..nz {
                    ws.kbar[i] = h / 6.0 * STAGE_WEIGHT[st] * ws.ybar[i] + a_next * h * ws.ynext[i];
                }
                let rec = &stages[n];
                // Ybar_st = J' kbar (x components)
                ws.ybar_stage.fill(0.0);
                for j in 0..nq {
                    ws.ybar_stage[nq + j] += ws.kbar[j];
                }
                for r in 0..nq {
                    let kb = ws.kbar[nq + r];
                    if kb != 0.0 {
                        for j in 0..nx {
                            ws.ybar_stage[j] += kb * rec.d_qdd[r * ncol + j];
                        }
                    }
                }
                for j in 0..nx {
                    ws.ybar_stage[j] +=
                        ws.kbar[nx] * rec.met_x[j] + ws.kbar[nx + 1] * rec.pros_x[j];
                }
                ws.kbars[n * nz..(n + 1) * nz].copy_from_slice(&ws.kbar);
                ws.ybars[n * nz..(n + 1) * nz].copy_from_slice(&ws.ybar);
                ws.ystages[n * nz..(n + 1) * nz].copy_from_slice(&ws.ybar_stage);
                ws.ynext.copy_from_slice(&ws.ybar_stage);
                for i in 0..nz {
                    ws.ysum[i] += ws.ybar_stage[i];
                }
            }
            for i in 0..nz {
                ws.ybar[i] += ws.ysum[i];
            }
            // ybar is now the adjoint of the state at the start of `step`: functions
            // of that state outside the integration join it
            for sw in w.samples.iter().filter(|sw| sw.sample == step) {
                for (a, v) in sw.mu_x.iter().enumerate() {
                    ws.ybar[a] += v;
                }
            }
        }
    }

    /// Pass 2: the dynamics curvature, `dY' [d2 (kbar' F) / dY du] dY` per stage, by
    /// forward differences of the weighted dynamics Jacobian at the stage whose
    /// derivatives it takes (the curvature of stages 3 and 4 is taken at stage 2 and at
    /// the next step's stage 1, the same times, states O(h^2) apart), every stage sharing
    /// a source in one pass.
    fn dynamics_curvature_pass(
        &mut self,
        ws: &mut Workspace,
        s: &Steps,
        problem: &GaitProblem,
        seg: &SegmentInput,
        w: &SegmentWeights,
        stages: &[Stage],
    ) -> Result<(), ModelError> {
        let (nq, nx, nu, np, nz, ncol) = (s.nq, s.nx, s.nu, s.np, s.nz, s.ncol);
        let (substeps, nst) = (s.substeps, s.substeps * 4);
        let contacts = &seg.phase.contacts;
        let nr = contacts.n_rows();
        let nw = nq + nr;
        let has_start = !w.start_forces.is_empty();
        let share = self.share_curvature;
        let source = |n: usize| -> usize {
            let (step, st) = (n / 4, n % 4);
            if !share {
                return n;
            }
            match st {
                0 => n,
                1 | 2 => step * 4 + 1,
                _ if step + 1 < substeps => (step + 1) * 4,
                _ => n,
            }
        };
        let mut users: Vec<usize> = Vec::with_capacity(3);
        for src in 0..nst {
            users.clear();
            users.extend((0..nst).filter(|&n| {
                source(n) == src
                    && ((n == 0 && has_start)
                        || ws.kbars[n * nz + nq..n * nz + nx].iter().any(|v| *v != 0.0))
            }));
            if users.is_empty() {
                continue;
            }
            ws.weights.clear();
            for &n in &users {
                ws.weights
                    .extend_from_slice(&ws.kbars[n * nz + nq..n * nz + nx]);
                if n == 0 && has_start {
                    ws.weights.extend_from_slice(w.start_forces);
                } else {
                    ws.weights.extend(std::iter::repeat_n(0.0, nr));
                }
            }
            debug_assert_eq!(ws.weights.len(), users.len() * nw);
            let rec_src = &stages[src];
            weighted_curvature(
                &mut self.dyn_,
                problem,
                contacts,
                &rec_src.xs,
                &rec_src.u,
                &ws.weights,
                &mut ws.fd,
                &mut ws.curv,
            )?;
            for (i, &n) in users.iter().enumerate() {
                ws.w_xx.fill(0.0);
                ws.w_xu.fill(0.0);
                add_curvature(
                    &ws.curv[i * nx * ncol..(i + 1) * nx * ncol],
                    nx,
                    nu,
                    &mut ws.w_xx,
                    &mut ws.w_xu,
                );
                let rec = &stages[n];
                ws.chain_stage(np, &rec.ds, rec.theta, &self.scales, (s.col_s0, s.col_s1));
            }
        }
        Ok(())
    }

    /// Pass 3, per stage: the cost terms, exactly in their own inputs, and the products
    /// of `h(T)` with the stage derivatives.
    fn stage_pass(
        &mut self,
        ws: &mut Workspace,
        s: &Steps,
        problem: &GaitProblem,
        stages: &[Stage],
    ) {
        let (nx, np, nz, dh_dt, col_t) = (s.nx, s.np, s.nz, s.dh_dt, s.col_t);
        for n in (0..s.substeps * 4).rev() {
            let st = n % 4;
            let kbar = &ws.kbars[n * nz..(n + 1) * nz];
            let (km, kp) = (kbar[nx], kbar[nx + 1]);
            if km != 0.0 || kp != 0.0 {
                self.stage_cost_curvature(ws, s, problem, &stages[n], km, kp);
            }

            // h(T) k products: y+ = y + h/6 sum w k, Y_st = y + a_st h k_(st-1)
            let rec = &stages[n];
            let ybar = &ws.ybars[n * nz..(n + 1) * nz];
            let ystage = &ws.ystages[n * nz..(n + 1) * nz];
            for j in 0..np {
                let mut v = 0.0;
                for i in 0..nz {
                    v += ybar[i] * rec.dk[i * np + j];
                }
                v *= STAGE_WEIGHT[st] / 6.0 * dh_dt;
                if st > 0 {
                    let prev = &stages[n - 1];
                    let mut u = 0.0;
                    for i in 0..nx {
                        u += ystage[i] * prev.dk[i * np + j];
                    }
                    v += STAGE_OFFSET[st] * dh_dt * u;
                }
                sym_add(&mut ws.h, np, col_t, j, v);
            }
        }
    }

    /// The cost terms of stage `n` weighted by `km` (human) and `kp` (prosthesis),
    /// exactly in their own inputs, and the curvature of `udot = sc (s1 - s0) N / T`
    /// in `T`.
    fn stage_cost_curvature(
        &mut self,
        ws: &mut Workspace,
        s: &Steps,
        problem: &GaitProblem,
        rec: &Stage,
        km: f64,
        kp: f64,
    ) {
        let (nq, np, h_seg, t_phase) = (s.nq, s.np, s.h_seg, s.t_phase);
        let (col_s0, col_s1, col_t) = (s.col_s0, s.col_s1, s.col_t);
        stage_cost::hessians(
            problem,
            &self.params,
            &rec.xs,
            &rec.u_applied(problem, nq),
            &rec.udot,
            &mut self.cost,
        );
        let geom = TermGeometry {
            np,
            col_s0,
            col_s1,
            col_t,
            theta: rec.theta,
            h_seg,
            t_phase,
        };
        // A term's velocity input `v = a' x` is linear in the state, so its curvature in
        // `v` and its cross curvature with `u` are state-space weights (`a a'`, `a e_k'`),
        // taken through the stage's tangent in one dense product below; only the terms
        // in `udot` (and `T`) are added per term.
        ws.w_xx.fill(0.0);
        ws.w_xu.fill(0.0);
        let (nx, nu) = (s.nx, s.nu);
        let muscles = problem.model.muscles();
        for (i, m) in muscles.iter().enumerate() {
            if km == 0.0 {
                break;
            }
            let hm = &self.cost.met_hess[i];
            ws.g.fill(0.0);
            for (j, &d) in m.moment_arms.iter().enumerate() {
                if d == 0.0 {
                    continue;
                }
                let src = &rec.ds[(nq + j) * np..(nq + j + 1) * np];
                for (a, b) in ws.g.iter_mut().zip(src) {
                    *a += d * b;
                }
                ws.w_xu[(nq + j) * nu + i] += km * hm[0][2] * d;
                for (l, &e) in m.moment_arms.iter().enumerate() {
                    ws.w_xx[(nq + j) * nx + nq + l] += km * hm[2][2] * d * e;
                }
            }
            geom.add_outside_state(&mut ws.h, km, hm, i, self.scales[i], rec.udot[i], &ws.g);
        }
        for (a, act) in problem.model.actuators().iter().enumerate() {
            let hm = &self.cost.pros_hess[a];
            if kp == 0.0 || hm.iter().flatten().all(|v| *v == 0.0) {
                continue;
            }
            let kk = muscles.len() + a;
            let c = nq + act.coordinate;
            ws.g.copy_from_slice(&rec.ds[c * np..(c + 1) * np]);
            ws.w_xu[c * nu + kk] += kp * hm[0][2];
            ws.w_xx[c * nx + c] += kp * hm[2][2];
            geom.add_outside_state(&mut ws.h, kp, hm, kk, self.scales[kk], rec.udot[kk], &ws.g);
        }
        ws.chain_stage(np, &rec.ds, rec.theta, &self.scales, (col_s0, col_s1));
        // udot = sc (s1 - s0) N / T is curved in T
        for k in 0..s.nu {
            let gk = km * rec.met_udot[k] + kp * rec.pros_udot[k];
            if gk == 0.0 {
                continue;
            }
            let sc = self.scales[k];
            let udot = rec.udot[k];
            sym_add(&mut ws.h, np, col_t, col_t, gk * udot / (t_phase * t_phase));
            sym_add(
                &mut ws.h,
                np,
                col_t,
                col_s1 + k,
                -gk * sc / (h_seg * t_phase),
            );
            sym_add(
                &mut ws.h,
                np,
                col_t,
                col_s0 + k,
                gk * sc / (h_seg * t_phase),
            );
        }
    }
}

impl Stage {
    /// The applied controls at this stage (the passive law recomputed from the state).
    fn u_applied(&self, problem: &GaitProblem, nq: usize) -> Vec<f64> {
        let mut u = self.u.clone();
        if let crate::problem::Prosthesis::Passive { stiffness, damping } = problem.prosthesis {
            let nm = problem.model.muscles().len();
            for (a, act) in problem.model.actuators().iter().enumerate() {
                let c = act.coordinate;
                u[nm + a] = -stiffness * self.xs[c] - damping * self.xs[nq + c];
            }
        }
        u
    }
}
