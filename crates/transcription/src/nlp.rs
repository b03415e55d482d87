//! The NLP: constraint rows, objective and their exact first derivatives, evaluated once
//! per new point and shared between the objective, the constraints and the Jacobian.

use crate::hessian::{BlockUpdate, PartitionedQuasiNewton, UpdateStats};
use crate::integrate::{chain_rows, ControlChain, Integrator, SegmentInput, SegmentResult};
use crate::layout::{Layout, Node};
use crate::problem::{GaitProblem, Prosthesis};
use crate::rows::{RowKind, RowMeta, Rows, Term};
use gaitopt_ad::Dual;
use gaitopt_ipopt::Multipliers;
use gaitopt_model::{
    impact, impact_jacobian, point_state, Axis, Data, ImpactJacobian, JacobianWorkspace, ModelError,
};
use std::time::{Duration, Instant};

mod exact;
mod swing;

/// One segment's dense Hessian block: the segment index and its `np x np` values.
type SegmentBlock = (usize, Vec<f64>);

/// Largest number of coordinates the point-height derivatives support.
const MAX_NQ: usize = 16;

/// Why an evaluation failed.
#[derive(Debug, thiserror::Error)]
pub enum EvalFailure {
    /// The dynamics failed (singular contact configuration, non-finite state, ...).
    #[error("phase {phase} segment {seg}: {source}")]
    Dynamics {
        /// Phase index.
        phase: usize,
        /// Segment index.
        seg: usize,
        /// The model's error.
        source: ModelError,
    },
}

/// Cached results at one point.
#[derive(Default)]
struct Cache {
    z: Vec<f64>,
    values: bool,
    jac: bool,
    segs: Vec<SegmentResult>,
    /// Per phase: forces at the phase end and `nrows x np` derivatives.
    end_forces: Vec<Vec<f64>>,
    end_forces_jac: Vec<Vec<f64>>,
    /// Per phase `p`: collision into phase `p + 1` (values; derivatives in `impact_jac`).
    impact_qd: Vec<Vec<f64>>,
    impact_impulses: Vec<Vec<f64>>,
    impact_jac: Vec<Option<ImpactJacobian>>,
}

/// Time spent in evaluations, for benchmarks and reports.
#[derive(Clone, Copy, Debug, Default)]
pub struct EvalStats {
    /// Value-only evaluations.
    pub value_evals: usize,
    /// Evaluations with derivatives.
    pub jacobian_evals: usize,
    /// Time in value-only evaluations.
    pub value_time: Duration,
    /// Time in evaluations with derivatives.
    pub jacobian_time: Duration,
    /// Hessian evaluations.
    pub hessian_evals: usize,
    /// Time in Hessian evaluations (beyond the first-order evaluation they reuse).
    pub hessian_time: Duration,
}

impl EvalStats {
    /// Time in all evaluations.
    pub fn total_time(&self) -> Duration {
        self.value_time + self.jacobian_time + self.hessian_time
    }
}

/// The transcribed gait problem.
pub struct GaitNlp {
    /// The problem.
    pub problem: GaitProblem,
    /// Variable layout.
    pub layout: Layout,
    integrator: Integrator,
    impact_data: Data<f64>,
    impact_ws: JacobianWorkspace,
    cache: Cache,
    meta: RowMeta,
    pattern: Vec<(usize, usize)>,
    g_buf: Vec<f64>,
    jac_buf: Vec<(usize, usize, f64)>,
    /// Evaluation statistics.
    pub stats: EvalStats,
    x_lower: Vec<f64>,
    x_upper: Vec<f64>,
    start: Vec<f64>,
    hessian: Option<PartitionedQuasiNewton>,
    hess_jac: Vec<f64>,
    hess_extra: Vec<f64>,
    hess_grad: Vec<f64>,
    /// Positions in the Hessian pattern of the duration rows, `phases x unknowns` (filled
    /// with the pattern: no lookup per evaluation).
    duration_pos: Vec<usize>,
    hess_exact: Vec<f64>,
    fd_hessian: Option<FdHessian>,
    /// Per segment, the nonlinear row terms `(row, term)` whose curvature it carries.
    seg_terms: Vec<Vec<(usize, Term)>>,
    exact_hessian: bool,
    hessian_threads: usize,
    /// RK4 sub-steps of the integration that the exact Hessian models differentiate twice
    /// (`None`: the problem's own).
    hessian_substeps: Option<usize>,
    hess_workers: Vec<exact::HessianWorker>,
}

/// Where the Hessian of the Lagrangian comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum HessianModel {
    /// Second-order adjoints through every RK4 stage (see `nlp/exact.rs`): exact cost-term
    /// curvature, and the second derivatives of the dynamics and the collision map by
    /// forward differences of their exact Jacobians.
    Exact,
    /// As [`HessianModel::Exact`], with the dynamics' second derivatives shared between
    /// RK4 stages at the same time (states `O(h^2)` apart): a third faster, and as many
    /// iterations on the default case.
    #[default]
    Shared,
    /// Forward differences of the exact Lagrangian gradient along grouped columns (about
    /// 100 gradient evaluations per Hessian): a slow reference.
    FiniteDifference,
    /// Exact cost-term curvature plus Powell-damped BFGS blocks per segment for the rest.
    BlockBfgs,
    /// Exact cost-term curvature plus symmetric rank-one blocks per segment for the rest.
    BlockSr1,
}

/// Column groups for the finite-difference Hessian: columns of a group share no nonzero
/// row outside the duration rows, so one gradient difference gives all their columns.
struct FdHessian {
    groups: Vec<Vec<usize>>,
    /// Per column, the rows (not durations) of its structural nonzeros.
    rows_of: Vec<Vec<usize>>,
}

impl GaitNlp {
    /// Builds the NLP and declares its sparsity at `initial` (the pattern does not
    /// depend on the point).
    pub fn new(problem: GaitProblem, initial: Vec<f64>) -> Result<Self, EvalFailure> {
        let layout = problem.layout();
        assert_eq!(
            initial.len(),
            layout.len(),
            "initial point has the wrong length"
        );
        let (x_lower, x_upper) = variable_bounds(&problem, &layout);
        let mut nlp = Self {
            integrator: Integrator::new(&problem),
            impact_data: Data::new(&problem.model),
            impact_ws: JacobianWorkspace::new(&problem.model),
            layout,
            cache: Cache::default(),
            meta: RowMeta::default(),
            pattern: Vec::new(),
            g_buf: Vec::new(),
            jac_buf: Vec::new(),
            stats: EvalStats::default(),
            x_lower,
            x_upper,
            start: initial.clone(),
            hessian: None,
            hess_jac: Vec::new(),
            hess_extra: Vec::new(),
            hess_grad: Vec::new(),
            duration_pos: Vec::new(),
            hess_exact: Vec::new(),
            fd_hessian: None,
            seg_terms: Vec::new(),
            exact_hessian: false,
            hessian_threads: 1,
            hessian_substeps: None,
            hess_workers: Vec::new(),
            problem,
        };
        nlp.evaluate(&initial, true)?;
        let mut g = Vec::new();
        let mut meta = RowMeta::default();
        let mut jac = Vec::new();
        nlp.assemble(&mut Rows::new(&mut g, Some(&mut meta), Some(&mut jac)));
        nlp.pattern = jac.iter().map(|&(r, c, _)| (r, c)).collect();
        let mut seg_terms = vec![Vec::new(); layout.nodes()];
        for &(row, term) in &meta.terms {
            seg_terms[meta.element[row]].push((row, term));
        }
        nlp.seg_terms = seg_terms;
        nlp.meta = meta;
        Ok(nlp)
    }

    /// Offers Ipopt a Hessian of the Lagrangian of the given kind (see [`HessianModel`]).
    /// Without this call the NLP declares no Hessian and Ipopt must use its
    /// limited-memory one.
    pub fn set_hessian(&mut self, model: HessianModel) {
        match model {
            HessianModel::Exact | HessianModel::Shared => {
                self.block_structure(BlockUpdate::DampedBfgs, false);
                self.integrator
                    .set_shared_curvature(model == HessianModel::Shared);
                self.exact_hessian = true;
            }
            HessianModel::FiniteDifference => self.use_fd_hessian(),
            HessianModel::BlockBfgs => self.block_structure(BlockUpdate::DampedBfgs, true),
            HessianModel::BlockSr1 => self.block_structure(BlockUpdate::Sr1, true),
        }
    }

    /// The block pattern, with a partitioned quasi-Newton approximation of the segment
    /// elements (see [`crate::hessian`]) plus the exact second derivatives of the
    /// objective's division by the stride time. With `cost_curvature`, the curvature of
    /// every cost term in its own inputs (force, force rate, shortening velocity) is
    /// computed exactly at every stage and chained through the first-order sensitivities;
    /// the blocks then learn only the rest.
    fn block_structure(&mut self, kind: BlockUpdate, cost_curvature: bool) {
        self.exact_hessian = false;
        self.fd_hessian = None;
        self.integrator.set_cost_curvature(cost_curvature);
        self.cache.jac = false; // the next evaluation must fill the curvature
        let l = self.layout;
        let blocks: Vec<Vec<usize>> = l.all_nodes().map(|n| self.seg_cols(n)).collect();
        let row_block: Vec<Option<usize>> = self
            .meta
            .element
            .iter()
            .zip(&self.meta.kind)
            .map(|(&e, &k)| (k != RowKind::Symmetry).then_some(e))
            .collect();
        let n = l.len();
        let durations = 0..l.phases;
        let extra = durations.flat_map(|p| (0..n).map(move |j| (j, l.duration(p))));
        self.hessian = Some(PartitionedQuasiNewton::new(
            kind,
            blocks,
            &self.pattern,
            &row_block,
            extra,
            2,
        ));
        let hess = self.hessian.as_ref().expect("Hessian pattern");
        self.duration_pos = (0..l.phases)
            .flat_map(|p| {
                (0..n).map(move |j| {
                    hess.position(l.duration(p), j)
                        .expect("duration row in the pattern")
                })
            })
            .collect();
    }

    /// Forgets the pairs of the block Hessian (a new seed starts from scratch).
    pub fn reset_hessian(&mut self) {
        if let Some(h) = self.hessian.as_mut() {
            h.reset();
        }
    }

    /// Forward differences of the exact Lagrangian gradient along grouped columns.
    fn use_fd_hessian(&mut self) {
        self.block_structure(BlockUpdate::DampedBfgs, false);
        let hess = self.hessian.as_ref().expect("pattern");
        let n = self.layout.len();
        let nd = self.layout.phases;
        let mut rows_of: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(r, c) in hess.pattern() {
            if r >= nd {
                rows_of[c].push(r);
            }
            if c >= nd && r != c {
                rows_of[r].push(c);
            }
        }
        // greedy grouping: a column joins the first group none of whose rows it touches
        let mut groups: Vec<Vec<usize>> = (0..nd).map(|d| vec![d]).collect();
        let mut used: Vec<Vec<bool>> = Vec::new();
        for (j, rows) in rows_of.iter().enumerate().skip(nd) {
            let slot = used.iter().position(|u| rows.iter().all(|&r| !u[r]));
            let g = match slot {
                Some(g) => g,
                None => {
                    used.push(vec![false; n]);
                    groups.push(Vec::new());
                    used.len() - 1
                }
            };
            for &r in rows {
                used[g][r] = true;
            }
            groups[nd + g].push(j);
        }
        self.fd_hessian = Some(FdHessian { groups, rows_of });
    }

    /// Number of gradient evaluations per finite-difference Hessian.
    pub fn fd_hessian_groups(&self) -> Option<usize> {
        self.fd_hessian.as_ref().map(|f| f.groups.len())
    }

    fn lagrangian_gradient(
        &mut self,
        z: &[f64],
        sigma: f64,
        lambda: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<(), EvalFailure> {
        self.evaluate(z, true)?;
        out.resize(z.len(), 0.0);
        self.objective_gradient(out);
        for v in out.iter_mut() {
            *v *= sigma;
        }
        let mut jac = std::mem::take(&mut self.hess_jac);
        jac.resize(self.pattern.len(), 0.0);
        self.jacobian_values(&mut jac);
        for (&(r, c), v) in self.pattern.iter().zip(&jac) {
            out[c] += lambda[r] * v;
        }
        self.hess_jac = jac;
        Ok(())
    }

    fn fd_hessian_values(
        &mut self,
        z: &[f64],
        sigma: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalFailure> {
        let fd = self.fd_hessian.take().expect("fd Hessian enabled");
        let result = (|| {
            let mut g0 = Vec::new();
            self.lagrangian_gradient(z, sigma, lambda, &mut g0)?;
            let n = z.len();
            let nd = self.layout.phases;
            let mut cols = vec![vec![0.0; 0]; n]; // H[:, j] at rows_of[j] (or all rows: durations)
            let mut zp = z.to_vec();
            let mut g1 = Vec::new();
            for group in &fd.groups {
                let steps: Vec<f64> = group.iter().map(|&j| 1e-7 * (1.0 + z[j].abs())).collect();
                for (&j, &h) in group.iter().zip(&steps) {
                    zp[j] = z[j] + h;
                }
                self.lagrangian_gradient(&zp, sigma, lambda, &mut g1)?;
                for (&j, &h) in group.iter().zip(&steps) {
                    zp[j] = z[j];
                    cols[j] = if j < nd {
                        (0..n).map(|i| (g1[i] - g0[i]) / h).collect()
                    } else {
                        fd.rows_of[j].iter().map(|&i| (g1[i] - g0[i]) / h).collect()
                    };
                }
            }
            let hess = self.hessian.as_ref().expect("pattern");
            for (k, &(r, c)) in hess.pattern().iter().enumerate() {
                values[k] = if c < nd {
                    // column c is a duration: its whole column was differenced
                    if r < nd {
                        0.5 * (cols[c][r] + cols[r][c])
                    } else {
                        cols[c][r]
                    }
                } else {
                    let pos = fd.rows_of[c].iter().position(|&i| i == r).expect("row");
                    let pos_t = fd.rows_of[r].iter().position(|&i| i == c);
                    match pos_t {
                        Some(pt) => 0.5 * (cols[c][pos] + cols[r][pt]),
                        None => cols[c][pos],
                    }
                };
            }
            // leave the cache at z
            self.evaluate(z, true)
        })();
        self.fd_hessian = Some(fd);
        result
    }

    /// Threads for the segment Hessians of the exact models (default 1). Ipopt and MUMPS
    /// stay on one thread; only the Hessian's segments are shared out.
    pub fn set_hessian_threads(&mut self, threads: usize) {
        self.hessian_threads = threads.max(1);
    }

    /// Sub-steps of the integration whose second derivatives the exact Hessian models take
    /// (`None` or the problem's own: exact). Fewer sub-steps than the constraints use give
    /// an inexact Hessian of the same NLP: the constraints and gradients stay those of
    /// `problem.substeps`, so the optimum does not change, only the path to it.
    pub fn set_hessian_substeps(&mut self, substeps: Option<usize>) {
        self.hessian_substeps = substeps.filter(|&k| k > 0 && k < self.problem.substeps);
    }

    /// Counters of the block updates (`None` without a block Hessian).
    pub fn hessian_stats(&self) -> Option<UpdateStats> {
        self.hessian.as_ref().map(PartitionedQuasiNewton::stats)
    }

    /// The block Hessian at `z` with multipliers `lambda` and objective factor `sigma`,
    /// in the order of its pattern; updates the blocks when `z` is a new point.
    fn block_hessian(
        &mut self,
        z: &[f64],
        sigma: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalFailure> {
        self.evaluate(z, true)?;
        let mut jac = std::mem::take(&mut self.hess_jac);
        jac.resize(self.pattern.len(), 0.0);
        self.jacobian_values(&mut jac);
        let l = self.layout;
        let np = self.integrator.np();
        let nx = l.nx;
        // element gradients of the segment cost integrals, [block][C_met, C_pros][param]
        let mut extra = std::mem::take(&mut self.hess_extra);
        extra.clear();
        for seg in &self.cache.segs {
            extra.extend_from_slice(&seg.sens[nx * np..(nx + 2) * np]);
        }
        let (wm, wp) = self.weights();
        let (_, _, t) = self.costs();
        let (km, kp) = (sigma * wm / t, sigma * wp / t);
        let mut exact = std::mem::take(&mut self.hess_exact);
        exact.clear();
        for seg in &self.cache.segs {
            let (met, pros) = seg.cost_curvature.split_at(seg.cost_curvature.len() / 2);
            exact.extend(met.iter().zip(pros).map(|(a, b)| km * a + kp * b));
        }
        let hess = self.hessian.as_mut().expect("block Hessian enabled");
        hess.update(z, &jac, &extra, lambda, &[km, kp], &exact);
        self.hess_exact = exact;
        values.fill(0.0);
        hess.add_to(1.0, values);
        self.add_duration_terms(sigma, values);
        self.hess_jac = jac;
        self.hess_extra = extra;
        Ok(())
    }

    /// The exact second derivatives of the objective's division by the stride time:
    /// with `f = A / T`, the duration rows of `-(grad A e' + e grad A') / T^2 + 2 A e e' / T^3`.
    fn add_duration_terms(&mut self, sigma: f64, values: &mut [f64]) {
        let l = self.layout;
        let np = self.integrator.np();
        let nx = l.nx;
        let (wm, wp) = self.weights();
        let (cm, cp, t) = self.costs();
        // f = A / T: the T rows of  -(grad A e' + e grad A') / T^2 + 2 A e e' / T^3
        let mut grad_a = std::mem::take(&mut self.hess_grad);
        grad_a.clear();
        grad_a.resize(l.len(), 0.0);
        for node in l.all_nodes() {
            let seg = &self.cache.segs[l.ordinal(node)];
            for (j, c) in self.seg_cols(node).into_iter().enumerate() {
                grad_a[c] += wm * seg.sens[nx * np + j] + wp * seg.sens[(nx + 1) * np + j];
            }
        }
        let a = wm * cm + wp * cp;
        let n = l.len();
        for p in 0..l.phases {
            let tp = l.duration(p);
            for (j, &g) in grad_a.iter().enumerate() {
                let is_duration = j < l.phases;
                let v = if !is_duration {
                    -g / (t * t)
                } else if j <= p {
                    -(grad_a[tp] + g) / (t * t) + 2.0 * a / (t * t * t)
                } else {
                    continue; // the (j, p) pair is written from row j
                };
                values[self.duration_pos[p * n + j]] += sigma * v;
            }
        }
        self.hess_grad = grad_a;
    }

    fn exact_hessian_values(
        &mut self,
        z: &[f64],
        sigma: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalFailure> {
        self.evaluate(z, true)?;
        values.fill(0.0);
        let np = self.integrator.np();
        let n = self.layout.nodes();
        let threads = self.hessian_threads.clamp(1, n);
        let shared = self.integrator.shared_curvature();
        while self.hess_workers.len() < threads {
            self.hess_workers
                .push(exact::HessianWorker::new(&self.problem));
        }
        let mut workers = std::mem::take(&mut self.hess_workers);
        for w in &mut workers {
            w.integrator.set_shared_curvature(shared);
        }
        // segments dealt round-robin to the threads; each returns its dense blocks
        let this = &*self;
        let results: Vec<Result<Vec<SegmentBlock>, EvalFailure>> = std::thread::scope(|scope| {
            let handles: Vec<_> = workers
                .iter_mut()
                .take(threads)
                .enumerate()
                .map(|(t, worker)| {
                    scope.spawn(move || {
                        let mut blocks = Vec::new();
                        for s in (t..n).step_by(threads) {
                            let mut dense = vec![0.0; np * np];
                            this.element_hessian(worker, s, sigma, lambda, &mut dense)?;
                            blocks.push((s, dense));
                        }
                        Ok(blocks)
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().expect("Hessian thread panicked"))
                .collect()
        });
        self.hess_workers = workers;
        // summed in segment order whatever the thread count: the same values bit for bit
        let mut blocks: Vec<(usize, Vec<f64>)> = Vec::with_capacity(n);
        for r in results {
            blocks.extend(r?);
        }
        blocks.sort_by_key(|b| b.0);
        let hess = self.hessian.as_ref().expect("Hessian pattern");
        for (s, dense) in &blocks {
            hess.add_dense_block(*s, dense, values);
        }
        self.add_duration_terms(sigma, values);
        Ok(())
    }

    /// Bounds and kinds of the constraint rows.
    pub fn rows(&self) -> &RowMeta {
        &self.meta
    }

    /// Number of constraint rows.
    pub fn num_rows(&self) -> usize {
        self.meta.kind.len()
    }

    /// Multipliers `m` of the problem whose rows are `from` (the same problem with other
    /// sub-steps, such as the one-sub-step stage) in this problem's row order, or `None`
    /// when they do not fit. The two differ only in the clearance rows between the
    /// nodes, whose number and places follow the sub-steps: those start at zero, every
    /// other row takes its counterpart's multiplier.
    pub fn adapt_multipliers(&self, m: Multipliers, from: &RowMeta) -> Option<Multipliers> {
        let n = self.layout.len();
        if m.x_l.len() != n || m.x_u.len() != n || m.g.len() != from.kind.len() {
            return None;
        }
        if from.kind == self.meta.kind && from.element == self.meta.element {
            return Some(m);
        }
        let between = |meta: &RowMeta| {
            let mut b = vec![false; meta.kind.len()];
            for (row, term) in &meta.terms {
                if matches!(term, Term::SwingHeight { .. }) {
                    b[*row] = true;
                }
            }
            b
        };
        let (here, there) = (between(&self.meta), between(from));
        let other: Vec<f64> =
            m.g.iter()
                .zip(&there)
                .filter(|(_, b)| !**b)
                .map(|(v, _)| *v)
                .collect();
        if other.len() != here.iter().filter(|b| !**b).count() {
            return None;
        }
        let mut other = other.into_iter();
        let g = here
            .iter()
            .map(|&b| if b { 0.0 } else { other.next().unwrap_or(0.0) })
            .collect();
        Some(Multipliers { g, ..m })
    }

    /// Variable bounds.
    pub fn variable_bounds(&self) -> (&[f64], &[f64]) {
        (&self.x_lower, &self.x_upper)
    }

    /// Replaces the starting point.
    pub fn set_start(&mut self, z: Vec<f64>) {
        assert_eq!(z.len(), self.layout.len());
        self.start = z;
    }

    /// Columns of a segment's parameters `[x0, s0, s1, T]`.
    fn seg_cols(&self, node: Node) -> Vec<usize> {
        let l = &self.layout;
        l.state(node)
            .chain(l.controls(node))
            .chain(l.controls(l.next(node)))
            .chain(std::iter::once(l.duration(node.phase)))
            .collect()
    }

    /// Evaluates every segment, collision and end-of-phase force at `z`.
    pub fn evaluate(&mut self, z: &[f64], with_jac: bool) -> Result<(), EvalFailure> {
        if self.cache.z == z && (self.cache.jac || (self.cache.values && !with_jac)) {
            return Ok(());
        }
        let t0 = Instant::now();
        let l = self.layout;
        let p = &self.problem;
        let n_nodes = l.nodes();
        self.cache.segs.resize_with(n_nodes, SegmentResult::default);
        self.cache.end_forces.resize_with(l.phases, Vec::new);
        self.cache.end_forces_jac.resize_with(l.phases, Vec::new);
        self.cache.impact_qd.resize_with(l.phases, Vec::new);
        self.cache.impact_impulses.resize_with(l.phases, Vec::new);
        self.cache.impact_jac.resize_with(l.phases, || None);
        let scales = p.control_scales();
        let (nq, nx, nu) = (p.model.nq(), l.nx, l.nu);
        let np = self.integrator.np();
        for node in l.all_nodes() {
            let next = l.next(node);
            let seg = SegmentInput::at(p, z, node);
            let out = &mut self.cache.segs[l.ordinal(node)];
            let res = if with_jac {
                self.integrator.with_sensitivities(p, &seg, p.substeps, out)
            } else {
                self.integrator.values(p, &seg, p.substeps, None, out)
            };
            res.map_err(|source| EvalFailure::Dynamics {
                phase: node.phase,
                seg: node.seg,
                source,
            })?;
            if node.seg + 1 < l.segments {
                continue;
            }
            // end of phase: forces with the end controls, and the collision into `next`
            let out = &self.cache.segs[l.ordinal(node)];
            let x_end = out.x_end.clone();
            let u_end: Vec<f64> = z[l.controls(next)]
                .iter()
                .zip(&scales)
                .map(|(s, c)| s * c)
                .collect();
            let err = |source| EvalFailure::Dynamics {
                phase: node.phase,
                seg: node.seg,
                source,
            };
            let contacts = &p.phases[node.phase].contacts;
            if with_jac {
                let dy = self.integrator.dynamics();
                dy.jacobian(p, contacts, &x_end, &u_end).map_err(err)?;
                let nr = dy.jac.forces.len();
                let zeros = vec![0.0; nu];
                let controls = ControlChain {
                    col_s0: nx,
                    col_s1: nx + nu,
                    c0: &zeros,
                    c1: &scales,
                };
                let mut jac = vec![0.0; nr * np];
                chain_rows(
                    &dy.jac.d_forces,
                    nr,
                    nx,
                    nu,
                    &out.sens,
                    np,
                    controls,
                    &mut jac,
                );
                self.cache.end_forces[node.phase] = dy.jac.forces.clone();
                self.cache.end_forces_jac[node.phase] = jac;
            } else {
                let (_, f) = self
                    .integrator
                    .dynamics()
                    .values(p, contacts, &x_end, &u_end)
                    .map_err(err)?;
                self.cache.end_forces[node.phase] = f.to_vec();
            }
            let next_phase = &p.phases[next.phase];
            if next_phase.starts_with_impact() {
                let (q, qd) = x_end.split_at(nq);
                if with_jac {
                    let mut ij = self.cache.impact_jac[node.phase].take().unwrap_or_default();
                    impact_jacobian(
                        &p.model,
                        &mut self.impact_ws,
                        q,
                        qd,
                        &next_phase.contacts,
                        &mut ij,
                    )
                    .map_err(err)?;
                    self.cache.impact_qd[node.phase] = ij.qd_plus.clone();
                    self.cache.impact_impulses[node.phase] = ij.impulses.clone();
                    self.cache.impact_jac[node.phase] = Some(ij);
                } else {
                    impact(&p.model, &mut self.impact_data, q, qd, &next_phase.contacts)
                        .map_err(err)?;
                    self.cache.impact_qd[node.phase] = self.impact_data.qd_plus.clone();
                    self.cache.impact_impulses[node.phase] = self.impact_data.impulses.clone();
                }
            }
        }
        self.cache.z.clear();
        self.cache.z.extend_from_slice(z);
        self.cache.values = true;
        self.cache.jac = with_jac;
        let dt = t0.elapsed();
        if with_jac {
            self.stats.jacobian_evals += 1;
            self.stats.jacobian_time += dt;
        } else {
            self.stats.value_evals += 1;
            self.stats.value_time += dt;
        }
        Ok(())
    }

    /// Integrated costs `(C_met, C_pros, T_stride)` at the cached point.
    pub fn costs(&self) -> (f64, f64, f64) {
        let (mut cm, mut cp) = (0.0, 0.0);
        for s in &self.cache.segs {
            cm += s.cost[0];
            cp += s.cost[1];
        }
        let t: f64 = (0..self.layout.phases).map(|p| self.cache.z[p]).sum();
        (cm, cp, t)
    }

    /// Objective weights `(w_met, w_pros)`: `(lambda, 1 - lambda)` with a robotic
    /// prosthesis; a passive one spends no energy and a model without an actuator has no
    /// prosthesis cost, so both weigh the human cost alone.
    pub fn weights(&self) -> (f64, f64) {
        match (
            &self.problem.prosthesis,
            self.problem.model.actuators().is_empty(),
        ) {
            (Prosthesis::Robotic, false) => (self.problem.lambda, 1.0 - self.problem.lambda),
            _ => (1.0, 0.0),
        }
    }

    /// Objective at the cached point.
    pub fn objective_value(&self) -> f64 {
        let (cm, cp, t) = self.costs();
        let (wm, wp) = self.weights();
        (wm * cm + wp * cp) / t
    }

    /// Objective gradient at the cached point (requires derivatives).
    pub fn objective_gradient(&self, grad: &mut [f64]) {
        self.weighted_cost_gradient(self.weights(), grad);
    }

    /// Gradient of `(w_met C_met + w_pros C_pros) / T` at the cached point (requires
    /// derivatives).
    fn weighted_cost_gradient(&self, (wm, wp): (f64, f64), grad: &mut [f64]) {
        grad.fill(0.0);
        let (cm, cp, t) = self.costs();
        let f = (wm * cm + wp * cp) / t;
        let np = self.integrator.np();
        let nx = self.layout.nx;
        for node in self.layout.all_nodes() {
            let s = &self.cache.segs[self.layout.ordinal(node)];
            let cols = self.seg_cols(node);
            for (j, &c) in cols.iter().enumerate() {
                grad[c] += (wm * s.sens[nx * np + j] + wp * s.sens[(nx + 1) * np + j]) / t;
            }
        }
        for p in 0..self.layout.phases {
            grad[self.layout.duration(p)] -= f / t;
        }
    }

    /// Whether the Hessian given to Ipopt is the exact one (second-order adjoints or
    /// differences of the exact gradient), not a quasi-Newton model.
    pub fn has_exact_hessian(&self) -> bool {
        self.hessian.is_some() && (self.exact_hessian || self.fd_hessian.is_some())
    }

    /// Gradients of the human and the prosthesis cost rates, `C_met / T` and
    /// `C_pros / T`, at the cached point (requires derivatives): the objective's gradient
    /// is `w_met` times the first plus `w_pros` times the second.
    pub fn cost_rate_gradients(&self) -> [Vec<f64>; 2] {
        let n = self.layout.len();
        let mut grads = [vec![0.0; n], vec![0.0; n]];
        self.weighted_cost_gradient((1.0, 0.0), &mut grads[0]);
        self.weighted_cost_gradient((0.0, 1.0), &mut grads[1]);
        grads
    }

    /// Constraint values at the cached point.
    pub fn constraint_values(&mut self, g: &mut [f64]) {
        let mut buf = std::mem::take(&mut self.g_buf);
        self.assemble(&mut Rows::new(&mut buf, None, None));
        g.copy_from_slice(&buf);
        self.g_buf = buf;
    }

    /// Jacobian values in pattern order at the cached point (requires derivatives).
    pub fn jacobian_values(&mut self, values: &mut [f64]) {
        let mut buf = std::mem::take(&mut self.g_buf);
        let mut jac = std::mem::take(&mut self.jac_buf);
        jac.clear();
        self.assemble(&mut Rows::new(&mut buf, None, Some(&mut jac)));
        debug_assert_eq!(jac.len(), self.pattern.len());
        for (v, e) in values.iter_mut().zip(&jac) {
            *v = e.2;
        }
        self.g_buf = buf;
        self.jac_buf = jac;
    }

    /// The declared Jacobian pattern.
    pub fn pattern(&self) -> &[(usize, usize)] {
        &self.pattern
    }

    /// Largest violation of the constraint rows and variable bounds at the cached point,
    /// with the kind of the worst row (`None` when a variable bound is the worst).
    pub fn violation(&mut self) -> (f64, Option<RowKind>) {
        let mut g = vec![0.0; self.num_rows()];
        self.constraint_values(&mut g);
        let mut worst = (0.0, None);
        for (e, &kind) in self.meta.violations(&g).zip(&self.meta.kind) {
            if e > worst.0 {
                worst = (e, Some(kind));
            }
        }
        for (i, &v) in self.cache.z.iter().enumerate() {
            let e = (self.x_lower[i] - v).max(v - self.x_upper[i]).max(0.0);
            if e > worst.0 {
                worst = (e, None);
            }
        }
        worst
    }

    /// Per-kind largest violation at the cached point.
    pub fn violation_by_kind(&mut self) -> Vec<(RowKind, f64)> {
        let mut g = vec![0.0; self.num_rows()];
        self.constraint_values(&mut g);
        let mut out: Vec<(RowKind, f64)> = Vec::new();
        for (e, &k) in self.meta.violations(&g).zip(&self.meta.kind) {
            match out.iter_mut().find(|(kk, _)| *kk == k) {
                Some(slot) => slot.1 = slot.1.max(e),
                None => out.push((k, e)),
            }
        }
        out
    }

    /// Height of `point` and its gradient with respect to `q`.
    fn point_height(&self, q: &[f64], point: usize) -> (f64, Vec<f64>) {
        let nq = q.len();
        assert!(
            nq <= MAX_NQ,
            "models with more than {MAX_NQ} coordinates are not supported"
        );
        let qd: Vec<Dual<MAX_NQ>> = (0..nq).map(|i| Dual::variable(q[i], i)).collect();
        let zero = vec![Dual::<MAX_NQ>::constant(0.0); nq];
        let s = point_state(&self.problem.model, &qd, &zero, point);
        (s[1].re, s[1].eps[..nq].to_vec())
    }

    /// Writes every row. The entry lists do not depend on values, only on structure.
    fn assemble(&self, rows: &mut Rows) {
        let l = self.layout;
        let p = &self.problem;
        let c = &self.cache;
        let z = &c.z;
        let (nq, nx, nu) = (p.model.nq(), l.nx, l.nu);
        let np = nx + 2 * nu + 1;
        let jac = rows.wants_jac();
        let scales = p.control_scales();
        let muscles = p.model.muscles();
        let n_seg = p.segments as f64;
        let elastic = p.tendon == gaitopt_costs::Tendon::Elastic;
        let mut e: Vec<(usize, f64)> = Vec::with_capacity(4 * np);
        let inf = f64::INFINITY;
        // d f / d params = sum_i grad_i S[i, :], mapped to columns
        let chain = |e: &mut Vec<(usize, f64)>,
                     grad: &[(usize, f64)],
                     sens: &[f64],
                     cols: &[usize],
                     sign: f64| {
            for &(i, g) in grad {
                for (j, &col) in cols.iter().enumerate() {
                    e.push((col, sign * g * sens[i * np + j]));
                }
            }
        };

        for node in l.all_nodes() {
            rows.set_element(l.ordinal(node));
            let phase = &p.phases[node.phase];
            let next = l.next(node);
            let seg = &c.segs[l.ordinal(node)];
            let cols = self.seg_cols(node);
            let x0 = &z[l.state(node)];
            let s0 = &z[l.controls(node)];
            let s1 = &z[l.controls(next)];
            let t_phase = z[l.duration(node.phase)];
            let h_seg = t_phase / n_seg;
            let is_last = node.seg + 1 == l.segments;
            let pre_impact = is_last && p.phases[next.phase].starts_with_impact();

            // activation and fibre-velocity bounds at the segment start and end
            for (i, m) in muscles.iter().enumerate() {
                let rate_coef = if elastic {
                    scales[i] / (h_seg * m.k_tendon * m.v_max)
                } else {
                    0.0
                };
                let rate_term = rate_coef * (s1[i] - s0[i]);
                for at_end in [false, true] {
                    // the end of a segment is the next node, except before a collision,
                    // where the velocities jump: there the integrated end state is used
                    let chained_end = at_end && pre_impact;
                    let qd = if chained_end {
                        &seg.x_end[nq..]
                    } else if at_end {
                        &z[l.state(next)][nq..]
                    } else {
                        &x0[nq..]
                    };
                    let force = if at_end { s1[i] } else { s0[i] };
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
                        if jac {
                            let ctl = if at_end {
                                l.controls(next).start
                            } else {
                                l.controls(node).start
                            } + i;
                            e.push((ctl, force_coef));
                            if elastic {
                                e.push((l.controls(next).start + i, rate_coef));
                                e.push((l.controls(node).start + i, -rate_coef));
                                e.push((l.duration(node.phase), -rate_term / t_phase));
                            }
                            let grad: Vec<(usize, f64)> = m
                                .moment_arms
                                .iter()
                                .enumerate()
                                .filter(|(_, d)| **d != 0.0)
                                .map(|(j, d)| (nq + j, d / m.v_max))
                                .collect();
                            if chained_end {
                                chain(&mut e, &grad, &seg.sens, &cols, 1.0);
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
                        rows.push(kind, -inf, hi, value, &e);
                    }
                }
            }

            // contact forces at the segment start (and at the phase end)
            let force_sets: Vec<(&[f64], &[f64])> = {
                let mut v = vec![(seg.start_forces.as_slice(), seg.start_forces_jac.as_slice())];
                if is_last {
                    v.push((
                        c.end_forces[node.phase].as_slice(),
                        c.end_forces_jac[node.phase].as_slice(),
                    ));
                }
                v
            };
            for (set, (forces, fjac)) in force_sets.into_iter().enumerate() {
                let at_end = set == 1;
                let force_term = |r: usize, coef: f64| {
                    if at_end {
                        Term::EndForce { r, coef }
                    } else {
                        Term::StartForce { r, coef }
                    }
                };
                let crow = phase.contacts.rows();
                for (r, row) in crow.iter().enumerate() {
                    if row.axis != Axis::Y {
                        continue;
                    }
                    rows.term(force_term(r, 1.0));
                    e.clear();
                    if jac {
                        for (j, &col) in cols.iter().enumerate() {
                            e.push((col, fjac[r * np + j]));
                        }
                    }
                    rows.push(RowKind::NormalForce, 0.0, inf, forces[r], &e);
                    if let Some(mu) = p.friction {
                        if let Some(rx) = crow
                            .iter()
                            .position(|o| o.point == row.point && o.axis == Axis::X)
                        {
                            for sign in [1.0, -1.0] {
                                rows.term(force_term(rx, sign));
                                rows.term(force_term(r, -mu));
                                e.clear();
                                if jac {
                                    for (j, &col) in cols.iter().enumerate() {
                                        e.push((
                                            col,
                                            sign * fjac[rx * np + j] - mu * fjac[r * np + j],
                                        ));
                                    }
                                }
                                rows.push(
                                    RowKind::Friction,
                                    -inf,
                                    0.0,
                                    sign * forces[rx] - mu * forces[r],
                                    &e,
                                );
                            }
                        }
                    }
                }
            }

            // clearance of swing points at the node (not where a point just lifted off)
            let prev_phase = &p.phases[(node.phase + l.phases - 1) % l.phases];
            let next_phase = &p.phases[(node.phase + 1) % l.phases];
            // the margin, except in the segment a point lifts off or touches down in
            let margin = |point| {
                let lifts_off = node.seg == 0 && prev_phase.contacts.contains(point);
                let touches_down = is_last && next_phase.contacts.contains(point);
                if lifts_off || touches_down {
                    0.0
                } else {
                    p.clearance_margin
                }
            };
            for leg in p.model.legs() {
                for point in [leg.heel, leg.toe] {
                    if phase.contacts.contains(point) {
                        continue;
                    }
                    if node.seg == 0 && prev_phase.contacts.contains(point) {
                        continue;
                    }
                    let (y, dy) = self.point_height(&x0[..nq], point);
                    rows.term(Term::Height {
                        point,
                        at_end: false,
                        coef: 1.0,
                    });
                    e.clear();
                    if jac {
                        for (j, &g) in dy.iter().enumerate() {
                            e.push((l.state(node).start + j, g));
                        }
                    }
                    rows.push(RowKind::Clearance, p.clearance + margin(point), inf, y, &e);
                }
            }
            // and between the nodes: at the sub-step boundaries the integrator passes
            // through and at points inside every sub-step (see `swing`)
            if p.clearance_per_substep > 0 {
                let bounds = swing::Boundaries {
                    x0,
                    seg,
                    substeps: p.substeps,
                    nx,
                    np,
                };
                let h = h_seg / p.substeps as f64;
                let dh_dt = h / t_phase;
                let col_t = nx + 2 * nu;
                for sample in swing::samples(p.substeps, p.clearance_per_substep) {
                    let sp = swing::swing_point(&bounds, sample, nq, (h, dh_dt, col_t), jac);
                    for leg in p.model.legs() {
                        for point in [leg.heel, leg.toe] {
                            if phase.contacts.contains(point) {
                                continue;
                            }
                            let (y, dy) = self.point_height(&sp.q, point);
                            rows.term(Term::SwingHeight {
                                point,
                                step: sample.step,
                                frac: sample.frac,
                                coef: 1.0,
                            });
                            e.clear();
                            if jac {
                                let grad: Vec<(usize, f64)> =
                                    dy.iter().copied().enumerate().collect();
                                chain(&mut e, &grad, &sp.tangent, &cols, 1.0);
                            }
                            let lower = p.clearance + margin(point);
                            rows.push(RowKind::Clearance, lower, inf, y, &e);
                        }
                    }
                }
            }

            // approximate symmetry: the first leg's joint angles and rates at this node
            // against the second leg's half a stride (one step) of phases later
            if let Some(sym) = p.symmetry {
                if 2 * node.phase < l.phases && l.phases % 2 == 0 {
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
                            if jac {
                                e.push((xa + off + ja, 1.0));
                                e.push((xb + off + jb, -1.0));
                            }
                            rows.push(RowKind::Symmetry, -tol, tol, value, &e);
                        }
                    }
                }
            }

            // continuity (with collision and periodic shift at phase ends)
            let wrap = is_last && next.phase == 0;
            let next_phase = &p.phases[next.phase];
            let impact_here = is_last && next_phase.starts_with_impact();
            let xn = &z[l.state(next)];
            let xs = l.state(next).start;
            let stride_t: f64 = (0..l.phases).map(|k| z[l.duration(k)]).sum();
            if impact_here {
                for &point in &next_phase.new_points {
                    let (y, dy) = self.point_height(&seg.x_end[..nq], point);
                    rows.term(Term::Height {
                        point,
                        at_end: true,
                        coef: 1.0,
                    });
                    e.clear();
                    if jac {
                        let grad: Vec<(usize, f64)> = dy.iter().copied().enumerate().collect();
                        chain(&mut e, &grad, &seg.sens, &cols, 1.0);
                    }
                    rows.push(RowKind::Touchdown, 0.0, 0.0, y, &e);
                }
            }
            for (i, &xn_i) in xn.iter().enumerate() {
                let is_vel = i >= nq;
                let mut value = xn_i;
                e.clear();
                if jac {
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
                    if jac {
                        let ij = c.impact_jac[node.phase].as_ref().expect("impact jacobian");
                        let grad: Vec<(usize, f64)> = (0..nx)
                            .map(|k| (k, ij.d_qd_plus[(i - nq) * nx + k]))
                            .collect();
                        chain(&mut e, &grad, &seg.sens, &cols, -1.0);
                    }
                } else {
                    value -= seg.x_end[i];
                    if jac {
                        for (j, &col) in cols.iter().enumerate() {
                            e.push((col, -seg.sens[i * np + j]));
                        }
                    }
                }
                if wrap && i == 0 {
                    value += p.speed * stride_t;
                    if jac {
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
                rows.push(kind, 0.0, 0.0, value, &e);
            }
            if impact_here {
                let ij = c.impact_jac[node.phase].as_ref();
                for (r, row) in next_phase.contacts.rows().iter().enumerate() {
                    if row.axis != Axis::Y {
                        continue;
                    }
                    rows.term(Term::Impulse { r, coef: 1.0 });
                    e.clear();
                    if jac {
                        let ij = ij.expect("impact jacobian");
                        let grad: Vec<(usize, f64)> =
                            (0..nx).map(|k| (k, ij.d_impulses[r * nx + k])).collect();
                        chain(&mut e, &grad, &seg.sens, &cols, 1.0);
                    }
                    rows.push(
                        RowKind::Impulse,
                        0.0,
                        inf,
                        c.impact_impulses[node.phase][r],
                        &e,
                    );
                }
            }
        }
    }
}

/// Simple bounds on the unknowns.
fn variable_bounds(p: &GaitProblem, l: &Layout) -> (Vec<f64>, Vec<f64>) {
    let n = l.len();
    let mut lo = vec![f64::NEG_INFINITY; n];
    let mut hi = vec![f64::INFINITY; n];
    for k in 0..l.phases {
        lo[l.duration(k)] = p.duration_bounds.0;
        hi[l.duration(k)] = p.duration_bounds.1;
    }
    let nq = p.model.nq();
    let limits = p.model.coordinate_limits();
    let nm = p.model.muscles().len();
    for node in l.all_nodes() {
        let xs = l.state(node).start;
        for (j, &(a, b)) in limits.iter().enumerate() {
            lo[xs + j] = a;
            hi[xs + j] = b;
        }
        // hip height and trunk lean: generous physical bounds that keep the solver away
        // from meaningless regions (never active at a walking optimum)
        lo[xs + 1] = lo[xs + 1].max(0.3);
        hi[xs + 1] = hi[xs + 1].min(1.5);
        lo[xs + 2] = lo[xs + 2].max(-1.0);
        hi[xs + 2] = hi[xs + 2].min(1.0);
        // generalised velocities: 20 units is 61 m/s or 64 rad/s, far above walking (and
        // never active at a walking optimum), but it keeps trial points away from states
        // the explicit integrator cannot follow
        for j in nq..2 * nq {
            lo[xs + j] = -20.0;
            hi[xs + j] = 20.0;
        }
        let cs = l.controls(node).start;
        for i in 0..l.nu {
            if i < nm {
                lo[cs + i] = 0.0;
                hi[cs + i] = 1.0;
            } else if p.prosthesis == Prosthesis::Robotic {
                lo[cs + i] = -1.0;
                hi[cs + i] = 1.0;
            } else {
                lo[cs + i] = 0.0;
                hi[cs + i] = 0.0;
            }
        }
    }
    // the stride starts with the hip at x = 0 (removes the free horizontal translation)
    let first = l.state(Node { phase: 0, seg: 0 }).start;
    lo[first] = 0.0;
    hi[first] = 0.0;
    (lo, hi)
}

impl gaitopt_ipopt::Problem for GaitNlp {
    fn num_variables(&self) -> usize {
        self.layout.len()
    }
    fn num_constraints(&self) -> usize {
        self.num_rows()
    }
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]) {
        x_l.copy_from_slice(&self.x_lower);
        x_u.copy_from_slice(&self.x_upper);
        g_l.copy_from_slice(&self.meta.lower);
        g_u.copy_from_slice(&self.meta.upper);
    }
    fn initial_point(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.start);
    }
    fn jacobian_structure(&self) -> Vec<(usize, usize)> {
        self.pattern.clone()
    }
    fn objective(&mut self, x: &[f64], _new_x: bool) -> Result<f64, gaitopt_ipopt::EvalError> {
        self.evaluate(x, false)
            .map_err(|e| gaitopt_ipopt::EvalError::recoverable(e.to_string()))?;
        Ok(self.objective_value())
    }
    fn gradient(
        &mut self,
        x: &[f64],
        _new_x: bool,
        grad: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        self.evaluate(x, true)
            .map_err(|e| gaitopt_ipopt::EvalError::recoverable(e.to_string()))?;
        self.objective_gradient(grad);
        Ok(())
    }
    fn constraints(
        &mut self,
        x: &[f64],
        _new_x: bool,
        g: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        self.evaluate(x, false)
            .map_err(|e| gaitopt_ipopt::EvalError::recoverable(e.to_string()))?;
        self.constraint_values(g);
        Ok(())
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        values: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        self.evaluate(x, true)
            .map_err(|e| gaitopt_ipopt::EvalError::recoverable(e.to_string()))?;
        self.jacobian_values(values);
        Ok(())
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.hessian.as_ref().map(|h| h.pattern().to_vec())
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        _new_x: bool,
        obj_factor: f64,
        lambda: &[f64],
        values: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        let t0 = Instant::now();
        let r = if self.exact_hessian {
            self.exact_hessian_values(x, obj_factor, lambda, values)
        } else if self.fd_hessian.is_some() {
            self.fd_hessian_values(x, obj_factor, lambda, values)
        } else {
            self.block_hessian(x, obj_factor, lambda, values)
        };
        self.stats.hessian_evals += 1;
        self.stats.hessian_time += t0.elapsed();
        r.map_err(|e| gaitopt_ipopt::EvalError::recoverable(e.to_string()))
    }
}
