//! One shooting segment: fixed-step RK4 over the constrained dynamics, with the cost
//! integrals as two extra quadrature states and exact forward sensitivities.
//!
//! A segment of phase `p` has the parameters `[x0 (nx), s0 (nu), s1 (nu), T_p]`: its
//! initial state, the scaled controls at its start and end (piecewise linear in between)
//! and the phase duration (the segment lasts `T_p / N`). The sensitivity matrix holds
//! `d (x_end, C_met, C_pros) / d parameters`, propagated through every RK4 stage with the
//! dynamics Jacobian, so first derivatives are exact for the discretised problem.

#![allow(clippy::needless_range_loop)] // dense index arithmetic reads best with indices

mod chain;
mod dynamics_curvature;
mod second_order;

pub(crate) use chain::{chain_rows, ControlChain, TermGeometry};

pub(crate) use dynamics_curvature::{add_curvature, weighted_curvature, FdBuffers};
pub(crate) use second_order::{chain_state_curvature, sym_add};
pub use second_order::{SampleWeight, SegmentWeights};

use crate::dynamics::StageDynamics;
use crate::problem::{GaitProblem, Phase};
use crate::stage_cost::{self, StageCost};
use gaitopt_costs::MuscleParams;
use gaitopt_model::ModelError;

/// RK4 stage offsets and weights.
const STAGE_OFFSET: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
const STAGE_WEIGHT: [f64; 4] = [1.0, 2.0, 2.0, 1.0];

/// Inputs of one segment.
#[derive(Clone, Copy, Debug)]
pub struct SegmentInput<'a> {
    /// Phase the segment belongs to.
    pub phase: &'a Phase,
    /// Initial state.
    pub x0: &'a [f64],
    /// Scaled controls at the start.
    pub s0: &'a [f64],
    /// Scaled controls at the end.
    pub s1: &'a [f64],
    /// Duration of the whole phase.
    pub phase_duration: f64,
}

impl<'a> SegmentInput<'a> {
    /// The segment that starts at `node` of the decision vector `z`.
    pub fn at(problem: &'a GaitProblem, z: &'a [f64], node: crate::Node) -> Self {
        let l = problem.layout();
        Self {
            phase: &problem.phases[node.phase],
            x0: &z[l.state(node)],
            s0: &z[l.controls(node)],
            s1: &z[l.controls(l.next(node))],
            phase_duration: z[l.duration(node.phase)],
        }
    }
}

/// A state sample recorded while integrating (for dense output).
#[derive(Clone, Debug)]
pub struct Sample {
    /// Time from the segment start.
    pub t: f64,
    /// State.
    pub x: Vec<f64>,
    /// Physical controls.
    pub u: Vec<f64>,
    /// Physical control rates (constant within the segment).
    pub udot: Vec<f64>,
}

/// Results of one segment.
#[derive(Clone, Debug, Default)]
pub struct SegmentResult {
    /// State at the end.
    pub x_end: Vec<f64>,
    /// `[C_met, C_pros]` integrated over the segment.
    pub cost: [f64; 2],
    /// `(nx + 2) x np` row-major: rows `x_end`, `C_met`, `C_pros`; columns the parameters.
    pub sens: Vec<f64>,
    /// Contact forces at the segment start (one per contact row of the phase).
    pub start_forces: Vec<f64>,
    /// `nrows x np`: derivatives of the start forces.
    pub start_forces_jac: Vec<f64>,
    /// States at the interior sub-step boundaries, `(substeps - 1) x nx` row-major (sample
    /// `k` = 1 .. substeps - 1 at row `k - 1`): where the swing-clearance rows between the
    /// nodes look.
    pub sub_x: Vec<f64>,
    /// With sensitivities: `d x / d params` at those boundaries, `(substeps - 1) x nx x np`.
    pub sub_sens: Vec<f64>,
    /// With [`Integrator::set_cost_curvature`]: `2 x np x np` (C_met, then C_pros), each
    /// `sum over stages of w D' H D`, the curvature of the cost terms in their own inputs
    /// chained through the first-order sensitivities `D` of those inputs (symmetric).
    pub cost_curvature: Vec<f64>,
    /// With [`Integrator::set_record`]: every RK4 stage of the pass, for the second-order
    /// pass at the same point ([`Integrator::segment_hessian`]), which then need not
    /// integrate again.
    pub(crate) stages: Vec<second_order::Stage>,
}

/// Workspace for integrating segments of one problem.
pub struct Integrator {
    dyn_: StageDynamics,
    cost: StageCost,
    params: Vec<MuscleParams>,
    scales: Vec<f64>,
    nq: usize,
    nx: usize,
    nu: usize,
    // scratch
    x: Vec<f64>,
    xs: Vec<f64>,
    u: Vec<f64>,
    udot: Vec<f64>,
    k: [Vec<f64>; 4],
    s: Vec<f64>,
    ds: Vec<f64>,
    dk: [Vec<f64>; 4],
    c0: Vec<f64>,
    c1: Vec<f64>,
    /// RK4 weighted sums of the stage derivatives and of their sensitivities.
    acc: Vec<f64>,
    dacc: Vec<f64>,
    curvature: bool,
    g: Vec<f64>,
    /// Stage records of the last [`Integrator::with_sensitivities`] when `record` is set
    /// (for the second-order pass).
    record: bool,
    /// Share the dynamics' second derivatives between RK4 stages (see
    /// [`Integrator::set_shared_curvature`]).
    share_curvature: bool,
    stages: Vec<second_order::Stage>,
    so: second_order::Workspace,
}

impl Integrator {
    /// Workspace sized for `problem`.
    pub fn new(problem: &GaitProblem) -> Self {
        let (nq, nx, nu) = (problem.model.nq(), problem.nx(), problem.nu());
        let np = nx + 2 * nu + 1;
        let nz = nx + 2;
        Self {
            dyn_: StageDynamics::new(problem),
            cost: StageCost::new(problem),
            params: stage_cost::muscle_params(problem),
            scales: problem.control_scales(),
            nq,
            nx,
            nu,
            x: vec![0.0; nx],
            xs: vec![0.0; nx],
            u: vec![0.0; nu],
            udot: vec![0.0; nu],
            k: std::array::from_fn(|_| vec![0.0; nz]),
            s: vec![0.0; nz * np],
            ds: vec![0.0; nz * np],
            dk: std::array::from_fn(|_| vec![0.0; nz * np]),
            c0: vec![0.0; nu],
            c1: vec![0.0; nu],
            acc: vec![0.0; nz],
            dacc: vec![0.0; nz * np],
            curvature: false,
            g: vec![0.0; np],
            record: false,
            share_curvature: true,
            stages: Vec::new(),
            so: second_order::Workspace::new(nx, nu, np),
        }
    }

    /// In [`Integrator::segment_hessian`], take the dynamics' second derivatives of RK4
    /// stages 3 and 4 from stage 2 and from the next step's stage 1 (same times, states
    /// `O(h^2)` apart): 9 instead of 16 evaluations per segment of 4 steps. Off: every
    /// stage its own (exact up to the forward differences).
    pub fn set_shared_curvature(&mut self, on: bool) {
        self.share_curvature = on;
    }

    /// Whether [`Integrator::set_shared_curvature`] is on.
    pub fn shared_curvature(&self) -> bool {
        self.share_curvature
    }

    /// Also accumulate [`SegmentResult::cost_curvature`] in
    /// [`Integrator::with_sensitivities`] (for the block Hessian).
    pub fn set_cost_curvature(&mut self, on: bool) {
        self.curvature = on;
    }

    /// Keep every stage of [`Integrator::with_sensitivities`] in its result
    /// ([`SegmentResult`]'s stages; the buffers are exchanged, not copied).
    pub fn set_record(&mut self, on: bool) {
        self.record = on;
    }

    /// Number of segment parameters.
    pub fn np(&self) -> usize {
        self.nx + 2 * self.nu + 1
    }

    /// Dynamics buffers, for single evaluations outside a segment.
    pub fn dynamics(&mut self) -> &mut StageDynamics {
        &mut self.dyn_
    }

    fn controls_at(&mut self, seg: &SegmentInput, theta: f64, h_seg: f64) {
        for i in 0..self.nu {
            let sc = self.scales[i];
            self.u[i] = sc * ((1.0 - theta) * seg.s0[i] + theta * seg.s1[i]);
            self.udot[i] = sc * (seg.s1[i] - seg.s0[i]) / h_seg;
        }
    }

    /// Integrates one segment: values only, optionally recording a sample at every
    /// sub-step boundary (including the start and the end).
    pub fn values(
        &mut self,
        problem: &GaitProblem,
        seg: &SegmentInput,
        substeps: usize,
        mut record: Option<&mut Vec<Sample>>,
        out: &mut SegmentResult,
    ) -> Result<(), ModelError> {
        let (nq, nx) = (self.nq, self.nx);
        let h_seg = seg.phase_duration / problem.segments as f64;
        let h = h_seg / substeps as f64;
        self.x.copy_from_slice(seg.x0);
        let mut cost = [0.0; 2];
        out.start_forces.clear();
        out.sub_x.clear();
        out.sub_sens.clear();
        for step in 0..substeps {
            if step > 0 {
                out.sub_x.extend_from_slice(&self.x);
            }
            if let Some(rec) = record.as_deref_mut() {
                self.controls_at(seg, step as f64 / substeps as f64, h_seg);
                rec.push(Sample {
                    t: step as f64 * h,
                    x: self.x.clone(),
                    u: self.u.clone(),
                    udot: self.udot.clone(),
                });
            }
            self.acc.fill(0.0);
            for st in 0..4 {
                let theta = (step as f64 + STAGE_OFFSET[st]) / substeps as f64;
                self.controls_at(seg, theta, h_seg);
                for i in 0..nx {
                    self.xs[i] = self.x[i]
                        + if st == 0 {
                            0.0
                        } else {
                            STAGE_OFFSET[st] * h * self.k[st - 1][i]
                        };
                }
                let (qdd, forces) =
                    self.dyn_
                        .values(problem, &seg.phase.contacts, &self.xs, &self.u)?;
                if step == 0 && st == 0 {
                    out.start_forces.extend_from_slice(forces);
                }
                let k = &mut self.k[st];
                k[..nq].copy_from_slice(&self.xs[nq..]);
                k[nq..nx].copy_from_slice(qdd);
                stage_cost::evaluate(
                    problem,
                    &self.params,
                    &self.xs,
                    self.dyn_.applied_controls(),
                    &self.udot,
                    Some(&self.k[st][nq..nx]),
                    &mut self.cost,
                );
                let k = &mut self.k[st];
                k[nx] = self.cost.met;
                k[nx + 1] = self.cost.pros;
                for i in 0..nx + 2 {
                    self.acc[i] += STAGE_WEIGHT[st] * k[i];
                }
            }
            for i in 0..nx {
                self.x[i] += h / 6.0 * self.acc[i];
            }
            cost[0] += h / 6.0 * self.acc[nx];
            cost[1] += h / 6.0 * self.acc[nx + 1];
            check_finite(&self.x)?;
        }
        if let Some(rec) = record {
            self.controls_at(seg, 1.0, h_seg);
            rec.push(Sample {
                t: h_seg,
                x: self.x.clone(),
                u: self.u.clone(),
                udot: self.udot.clone(),
            });
        }
        out.x_end.clear();
        out.x_end.extend_from_slice(&self.x);
        out.cost = cost;
        Ok(())
    }

    /// Integrates one segment with exact sensitivities.
    pub fn with_sensitivities(
        &mut self,
        problem: &GaitProblem,
        seg: &SegmentInput,
        substeps: usize,
        out: &mut SegmentResult,
    ) -> Result<(), ModelError> {
        let (nq, nx, nu) = (self.nq, self.nx, self.nu);
        let np = self.np();
        let nz = nx + 2;
        let n_seg = problem.segments as f64;
        let t_phase = seg.phase_duration;
        let h_seg = t_phase / n_seg;
        let h = h_seg / substeps as f64;
        let dh_dt = 1.0 / (n_seg * substeps as f64);
        let col_s0 = nx;
        let col_s1 = nx + nu;
        let col_t = nx + 2 * nu;

        self.x.copy_from_slice(seg.x0);
        let mut cost = [0.0; 2];
        // S = d z / d p, z = (x, c_met, c_pros); starts as [I 0 ...] for the x rows.
        self.s.fill(0.0);
        for i in 0..nx {
            self.s[i * np + i] = 1.0;
        }
        out.start_forces.clear();
        out.start_forces_jac.clear();
        out.cost_curvature.clear();
        out.sub_x.clear();
        out.sub_sens.clear();
        if self.curvature {
            out.cost_curvature.resize(2 * np * np, 0.0);
        }

        for step in 0..substeps {
            if step > 0 {
                out.sub_x.extend_from_slice(&self.x);
                out.sub_sens.extend_from_slice(&self.s[..nx * np]);
            }
            self.acc.fill(0.0);
            self.dacc.fill(0.0);
            for st in 0..4 {
                let a = STAGE_OFFSET[st];
                let theta = (step as f64 + a) / substeps as f64;
                self.controls_at(seg, theta, h_seg);
                self.stage_input(st, h, dh_dt);
                // du/dp: (1 - theta) scale on s0, theta scale on s1
                for i in 0..nu {
                    self.c0[i] = (1.0 - theta) * self.scales[i];
                    self.c1[i] = theta * self.scales[i];
                }
                let controls = ControlChain {
                    col_s0,
                    col_s1,
                    c0: &self.c0,
                    c1: &self.c1,
                };
                self.dyn_
                    .jacobian(problem, &seg.phase.contacts, &self.xs, &self.u)?;
                let jac = &self.dyn_.jac;
                if step == 0 && st == 0 {
                    let nr = jac.forces.len();
                    out.start_forces.extend_from_slice(&jac.forces);
                    out.start_forces_jac.resize(nr * np, 0.0);
                    chain_rows(
                        &jac.d_forces,
                        nr,
                        nx,
                        nu,
                        &self.ds,
                        np,
                        controls,
                        &mut out.start_forces_jac,
                    );
                }
                // k = [qd; qdd; L_met; L_pros]
                let k = &mut self.k[st];
                k[..nq].copy_from_slice(&self.xs[nq..]);
                k[nq..nx].copy_from_slice(&jac.qdd);
                let dk = &mut self.dk[st];
                // d qd rows: copy the qd rows of ds
                dk[..nq * np].copy_from_slice(&self.ds[nq * np..nx * np]);
                // d qdd rows
                chain_rows(
                    &jac.d_qdd,
                    nq,
                    nx,
                    nu,
                    &self.ds,
                    np,
                    controls,
                    &mut dk[nq * np..nx * np],
                );
                stage_cost::evaluate(
                    problem,
                    &self.params,
                    &self.xs,
                    self.dyn_.applied_controls(),
                    &self.udot,
                    Some(&jac.qdd),
                    &mut self.cost,
                );
                if self.curvature {
                    let times = (theta, h, h_seg, t_phase);
                    self.add_stage_cost_curvature(problem, st, times, &mut out.cost_curvature);
                }
                self.stage_cost_rows(st, theta, h_seg, t_phase);
                if self.record {
                    self.record_stage(step * 4 + st, theta);
                }
            }
            // z += h/6 acc; S += h/6 dacc + acc/6 dh
            for i in 0..nz {
                let row = i * np;
                for j in 0..np {
                    self.s[row + j] += h / 6.0 * self.dacc[row + j];
                }
                self.s[row + col_t] += self.acc[i] / 6.0 * dh_dt;
            }
            for i in 0..nx {
                self.x[i] += h / 6.0 * self.acc[i];
            }
            cost[0] += h / 6.0 * self.acc[nx];
            cost[1] += h / 6.0 * self.acc[nx + 1];
            check_finite(&self.x)?;
        }
        out.x_end.clear();
        out.x_end.extend_from_slice(&self.x);
        out.cost = cost;
        out.sens.clear();
        out.sens.extend_from_slice(&self.s);
        // the stages filled lower triangles; mirror them
        for m in out.cost_curvature.chunks_mut(np * np) {
            for r in 0..np {
                for c in 0..r {
                    m[c * np + r] = m[r * np + c];
                }
            }
        }
        if self.record {
            std::mem::swap(&mut self.stages, &mut out.stages);
            out.stages.truncate(substeps * 4);
        } else {
            out.stages.clear();
        }
        Ok(())
    }

    /// The input of RK4 stage `st` of the current sub-step (of length `h`) and its
    /// sensitivity: `Y = x + a h k_prev`, `dY = S + a h dk_prev + a k_prev dh`.
    fn stage_input(&mut self, st: usize, h: f64, dh_dt: f64) {
        let (nx, np) = (self.nx, self.np());
        let col_t = nx + 2 * self.nu;
        let a = STAGE_OFFSET[st];
        if st == 0 {
            self.xs.copy_from_slice(&self.x);
            self.ds[..nx * np].copy_from_slice(&self.s[..nx * np]);
        } else {
            let (kp, dkp) = (&self.k[st - 1], &self.dk[st - 1]);
            for i in 0..nx {
                self.xs[i] = self.x[i] + a * h * kp[i];
                let row = i * np;
                for j in 0..np {
                    self.ds[row + j] = self.s[row + j] + a * h * dkp[row + j];
                }
                self.ds[row + col_t] += a * kp[i] * dh_dt;
            }
        }
    }

    /// The curvature of stage `st`'s cost terms in their own inputs, chained through the
    /// stage's sensitivities, into `cost_curvature` (`C_met` then `C_pros`, lower
    /// triangles); `times` = `(theta, h, h_seg, t_phase)`.
    fn add_stage_cost_curvature(
        &mut self,
        problem: &GaitProblem,
        st: usize,
        (theta, h, h_seg, t_phase): (f64, f64, f64, f64),
        cost_curvature: &mut [f64],
    ) {
        let (nq, nx, nu) = (self.nq, self.nx, self.nu);
        let np = self.np();
        let (col_s0, col_s1, col_t) = (nx, nx + nu, nx + 2 * nu);
        stage_cost::hessians(
            problem,
            &self.params,
            &self.xs,
            self.dyn_.applied_controls(),
            &self.udot,
            &mut self.cost,
        );
        let w = h / 6.0 * STAGE_WEIGHT[st];
        let geom = TermGeometry {
            np,
            col_s0,
            col_s1,
            col_t,
            theta,
            h_seg,
            t_phase,
        };
        let (met, pros) = cost_curvature.split_at_mut(np * np);
        let muscles = problem.model.muscles();
        for (i, m) in muscles.iter().enumerate() {
            self.g.fill(0.0);
            for (j, &d) in m.moment_arms.iter().enumerate() {
                if d != 0.0 {
                    let src = &self.ds[(nq + j) * np..(nq + j + 1) * np];
                    for (a, b) in self.g.iter_mut().zip(src) {
                        *a += d * b;
                    }
                }
            }
            let sc = self.scales[i];
            geom.add(met, w, &self.cost.met_hess[i], i, sc, self.udot[i], &self.g);
        }
        for (a, act) in problem.model.actuators().iter().enumerate() {
            let hm = &self.cost.pros_hess[a];
            if hm.iter().flatten().all(|v| *v == 0.0) {
                continue;
            }
            let kk = muscles.len() + a;
            let c = nq + act.coordinate;
            self.g.copy_from_slice(&self.ds[c * np..(c + 1) * np]);
            let sc = self.scales[kk];
            geom.add(pros, w, hm, kk, sc, self.udot[kk], &self.g);
        }
    }

    /// Stage `st`'s cost rates `k[nx..]` and their sensitivities, and the stage's
    /// weighted share of the sub-step's increments `acc`, `dacc`.
    fn stage_cost_rows(&mut self, st: usize, theta: f64, h_seg: f64, t_phase: f64) {
        let (nx, nu) = (self.nx, self.nu);
        let np = self.np();
        let nz = nx + 2;
        let (col_s0, col_s1, col_t) = (nx, nx + nu, nx + 2 * nu);
        let k = &mut self.k[st];
        let dk = &mut self.dk[st];
        let c = &self.cost;
        k[nx] = c.met;
        k[nx + 1] = c.pros;
        // cost sensitivities
        for (row, lx, lu, ludot) in [
            (nx, &c.met_x, &c.met_u, &c.met_udot),
            (nx + 1, &c.pros_x, &c.pros_u, &c.pros_udot),
        ] {
            let d = &mut dk[row * np..(row + 1) * np];
            d.fill(0.0);
            for (i, &g) in lx.iter().enumerate() {
                if g != 0.0 {
                    let src = &self.ds[i * np..(i + 1) * np];
                    for j in 0..np {
                        d[j] += g * src[j];
                    }
                }
            }
            for i in 0..nu {
                let sc = self.scales[i];
                d[col_s0 + i] += lu[i] * (1.0 - theta) * sc;
                d[col_s1 + i] += lu[i] * theta * sc;
                // udot = sc (s1 - s0) N / T
                let gd = ludot[i];
                if gd != 0.0 {
                    d[col_s0 + i] -= gd * sc / h_seg;
                    d[col_s1 + i] += gd * sc / h_seg;
                    d[col_t] -= gd * self.udot[i] / t_phase;
                }
            }
        }
        for i in 0..nz {
            self.acc[i] += STAGE_WEIGHT[st] * k[i];
        }
        for (a_, d_) in self.dacc.iter_mut().zip(dk.iter()) {
            *a_ += STAGE_WEIGHT[st] * d_;
        }
    }

    /// Records stage `n` (of the whole segment) for the second-order pass.
    fn record_stage(&mut self, n: usize, theta: f64) {
        let (nx, np) = (self.nx, self.np());
        if self.stages.len() <= n {
            self.stages.push(second_order::Stage::default());
        }
        let rec = &mut self.stages[n];
        rec.theta = theta;
        for (dst, src) in [
            (&mut rec.xs, &self.xs),
            (&mut rec.u, &self.u),
            (&mut rec.udot, &self.udot),
            (&mut rec.ds, &self.ds),
            (&mut rec.dk, &self.dk[n % 4]),
            (&mut rec.d_qdd, &self.dyn_.jac.d_qdd),
            (&mut rec.met_x, &self.cost.met_x),
            (&mut rec.pros_x, &self.cost.pros_x),
            (&mut rec.met_udot, &self.cost.met_udot),
            (&mut rec.pros_udot, &self.cost.pros_udot),
        ] {
            dst.clear();
            dst.extend_from_slice(src);
        }
        rec.ds.truncate(nx * np);
    }
}

fn check_finite(x: &[f64]) -> Result<(), ModelError> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(ModelError::NonFinite {
            argument: "integrated state",
            index,
            value: x[index],
        }),
    }
}
