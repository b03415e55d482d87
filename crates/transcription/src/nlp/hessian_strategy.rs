//! Where the Hessian of the Lagrangian `sigma grad^2 f + sum_i lambda_i grad^2 g_i` comes
//! from: the user's choice ([`HessianModel`]) and the strategy that owns what that choice
//! needs (its block pattern, its worker threads, its column groups or its quasi-Newton
//! pairs), so no strategy can run without its state.

use super::exact::HessianWorker;
use super::{EvalFailure, GaitNlp, SegmentBlock};
use crate::hessian::{BlockUpdate, PartitionedQuasiNewton, UpdateStats};
use crate::rows::RowKind;

/// Where the Hessian of the Lagrangian comes from (config: `strategy.hessian`, in
/// kebab case: `"exact"`, `"shared"`, `"finite-difference"`, `"block-bfgs"`,
/// `"block-sr1"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HessianModel {
    /// Second-order adjoints through every RK4 stage (see `nlp/exact.rs`): exact cost-term
    /// curvature, and the second derivatives of the dynamics and the collision map by
    /// forward differences of their exact Jacobians.
    Exact,
    /// As [`HessianModel::Exact`], with the dynamics' second derivatives shared between
    /// RK4 stages at the same time (states `O(h^2)` apart): a third faster, and as many
    /// iterations on the default case (the default).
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

/// One impedance-law row's curvature: the row, its `(K, theta)` and `(B, rate)` column
/// pairs, and their coefficient.
type LawProducts = (usize, [(usize, usize); 2], f64);

/// The block pattern of the Hessian (segment blocks plus the duration rows), with the
/// partitioned quasi-Newton state of the block strategies (unused by the others).
pub(super) struct BlockPattern {
    /// Pattern, positions and (for the block strategies) the updated blocks.
    pub blocks: PartitionedQuasiNewton,
    /// Positions in the pattern of the duration rows, `phases x unknowns`.
    pub duration_pos: Vec<usize>,
    /// Per impedance-law row: the row, the positions of its two products `K theta` and
    /// `B rate`, and their coefficient (`1 / S`).
    pub impedance_pos: Vec<(usize, [usize; 2], f64)>,
    /// Buffers reused between evaluations.
    jac: Vec<f64>,
    extra: Vec<f64>,
    exact: Vec<f64>,
    grad: Vec<f64>,
}

/// The second-order adjoint models' settings and per-thread buffers.
pub(super) struct SecondOrder {
    pub pattern: BlockPattern,
    /// Threads for the segment Hessians (at least 1).
    pub threads: usize,
    /// RK4 sub-steps differentiated twice (`None`: the problem's own, the exact Hessian).
    pub coarse_substeps: Option<usize>,
    workers: Vec<HessianWorker>,
}

/// Column groups for the finite-difference Hessian: columns of a group share no nonzero
/// row outside the duration rows, so one gradient difference gives all their columns.
pub(super) struct FdHessian {
    pub pattern: BlockPattern,
    groups: Vec<Vec<usize>>,
    /// Per column, the rows (not durations) of its structural nonzeros.
    rows_of: Vec<Vec<usize>>,
}

/// The Hessian the NLP offers Ipopt, with the state it needs.
#[derive(Default)]
pub(super) enum HessianStrategy {
    /// None: Ipopt must use its limited-memory approximation.
    #[default]
    None,
    /// [`HessianModel::Exact`].
    Exact(SecondOrder),
    /// [`HessianModel::Shared`].
    Shared(SecondOrder),
    /// [`HessianModel::FiniteDifference`].
    FiniteDifference(FdHessian),
    /// [`HessianModel::BlockBfgs`] (the blocks are damped-BFGS updated).
    BlockBfgs(BlockPattern),
    /// [`HessianModel::BlockSr1`] (the blocks are SR1 updated).
    BlockSr1(BlockPattern),
}

impl HessianStrategy {
    /// The block pattern, if a Hessian is offered.
    pub fn pattern(&self) -> Option<&BlockPattern> {
        match self {
            Self::None => None,
            Self::Exact(s) | Self::Shared(s) => Some(&s.pattern),
            Self::FiniteDifference(f) => Some(&f.pattern),
            Self::BlockBfgs(b) | Self::BlockSr1(b) => Some(b),
        }
    }

    fn pattern_mut(&mut self) -> Option<&mut BlockPattern> {
        match self {
            Self::None => None,
            Self::Exact(s) | Self::Shared(s) => Some(&mut s.pattern),
            Self::FiniteDifference(f) => Some(&mut f.pattern),
            Self::BlockBfgs(b) | Self::BlockSr1(b) => Some(b),
        }
    }

    fn second_order_mut(&mut self) -> Option<&mut SecondOrder> {
        match self {
            Self::Exact(s) | Self::Shared(s) => Some(s),
            _ => None,
        }
    }
}

impl FdHessian {
    /// Greedy column grouping on `pattern`: a column joins the first group none of whose
    /// rows it touches; the `nd` duration columns each form their own group.
    fn new(pattern: BlockPattern, n: usize, nd: usize) -> Self {
        let mut rows_of: Vec<Vec<usize>> = vec![Vec::new(); n];
        for &(r, c) in pattern.blocks.pattern() {
            if r >= nd {
                rows_of[c].push(r);
            }
            if c >= nd && r != c {
                rows_of[r].push(c);
            }
        }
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
        Self {
            pattern,
            groups,
            rows_of,
        }
    }
}

impl GaitNlp {
    /// Offers Ipopt a Hessian of the Lagrangian of the given kind (see [`HessianModel`]).
    /// Without this call the NLP declares no Hessian and Ipopt must use its
    /// limited-memory one. The thread count and coarse sub-steps of a previous exact
    /// model are kept.
    pub fn set_hessian(&mut self, model: HessianModel) {
        let (threads, coarse_substeps) = match self.hessian.second_order_mut() {
            Some(s) => (s.threads, s.coarse_substeps),
            None => (1, None),
        };
        let second_order = |pattern| SecondOrder {
            pattern,
            threads,
            coarse_substeps,
            workers: Vec::new(),
        };
        self.hessian = match model {
            HessianModel::Exact | HessianModel::Shared => {
                let pattern = self.block_pattern(BlockUpdate::DampedBfgs, false);
                let shared = model == HessianModel::Shared;
                self.integrator.set_shared_curvature(shared);
                if shared {
                    HessianStrategy::Shared(second_order(pattern))
                } else {
                    HessianStrategy::Exact(second_order(pattern))
                }
            }
            HessianModel::FiniteDifference => {
                let pattern = self.block_pattern(BlockUpdate::DampedBfgs, false);
                let (n, nd) = (self.layout.len(), self.layout.phases);
                HessianStrategy::FiniteDifference(FdHessian::new(pattern, n, nd))
            }
            HessianModel::BlockBfgs => {
                HessianStrategy::BlockBfgs(self.block_pattern(BlockUpdate::DampedBfgs, true))
            }
            HessianModel::BlockSr1 => {
                HessianStrategy::BlockSr1(self.block_pattern(BlockUpdate::Sr1, true))
            }
        };
    }

    /// The model of the Hessian offered (`None`: Ipopt's limited-memory one).
    pub fn hessian_model(&self) -> Option<HessianModel> {
        match &self.hessian {
            HessianStrategy::None => None,
            HessianStrategy::Exact(_) => Some(HessianModel::Exact),
            HessianStrategy::Shared(_) => Some(HessianModel::Shared),
            HessianStrategy::FiniteDifference(_) => Some(HessianModel::FiniteDifference),
            HessianStrategy::BlockBfgs(_) => Some(HessianModel::BlockBfgs),
            HessianStrategy::BlockSr1(_) => Some(HessianModel::BlockSr1),
        }
    }

    /// The block pattern, with a partitioned quasi-Newton approximation of the segment
    /// elements (see [`crate::hessian`]) plus the exact second derivatives of the
    /// objective's division by the stride time. With `cost_curvature`, the curvature of
    /// every cost term in its own inputs (force, force rate, shortening velocity) is
    /// computed exactly at every stage and chained through the first-order sensitivities;
    /// the blocks then learn only the rest.
    fn block_pattern(&mut self, kind: BlockUpdate, cost_curvature: bool) -> BlockPattern {
        self.integrator.set_cost_curvature(cost_curvature);
        self.cache.invalidate_jacobian(); // the next evaluation must fill the curvature
        let l = self.layout;
        let blocks: Vec<Vec<usize>> = l.all_nodes().map(|n| self.seg_cols(n)).collect();
        let row_block: Vec<Option<usize>> = self
            .meta
            .element
            .iter()
            .zip(&self.meta.kind)
            .map(|(&e, &k)| {
                let linear_here = matches!(
                    k,
                    RowKind::Symmetry | RowKind::ImpedanceLaw | RowKind::ImpedanceEquilibrium
                );
                (!linear_here).then_some(e)
            })
            .collect();
        let n = l.len();
        let durations = 0..l.phases;
        let impedance = self.impedance_products();
        let extra = durations
            .flat_map(|p| (0..n).map(move |j| (j, l.duration(p))))
            .chain(
                impedance
                    .iter()
                    .flat_map(|(_, pairs, _)| pairs.iter().copied()),
            );
        let blocks = PartitionedQuasiNewton::new(kind, blocks, &self.pattern, &row_block, extra, 2);
        let impedance_pos = impedance
            .iter()
            .map(|&(row, [a, b], coef)| {
                let pos = |(i, j)| {
                    blocks
                        .position(i, j)
                        .expect("the impedance products are in the pattern by construction")
                };
                (row, [pos(a), pos(b)], coef)
            })
            .collect();
        let duration_pos = (0..l.phases)
            .flat_map(|p| {
                let blocks = &blocks;
                (0..n).map(move |j| {
                    blocks
                        .position(l.duration(p), j)
                        .expect("the duration rows are in the pattern by construction")
                })
            })
            .collect();
        BlockPattern {
            blocks,
            duration_pos,
            impedance_pos,
            jac: Vec::new(),
            extra: Vec::new(),
            exact: Vec::new(),
            grad: Vec::new(),
        }
    }

    /// The products of the impedance-law rows: per row, its `(K, theta)` and `(B, rate)`
    /// column pairs and their coefficient `1 / S` (none without an impedance prosthesis).
    fn impedance_products(&self) -> Vec<LawProducts> {
        let Some(law) = &self.impedance else {
            return Vec::new();
        };
        let l = self.layout;
        let nq = self.problem.model.nq();
        let mut nodes = l.all_nodes();
        self.meta
            .kind
            .iter()
            .enumerate()
            .filter(|(_, &k)| k == RowKind::ImpedanceLaw)
            .map(|(row, _)| {
                let node = nodes.next().expect("one law row per node");
                let [ck, _, cb] = law.columns(&l, law.group[node.phase]);
                let xs = l.state(node).start;
                let pairs = [(ck, xs + law.coordinate), (cb, xs + nq + law.coordinate)];
                (row, pairs, 1.0 / law.torque_limit)
            })
            .collect()
    }

    /// Adds the impedance-law rows' curvature (`lambda_row / S` on each of its two
    /// products) into `values`.
    fn add_impedance_curvature(b: &BlockPattern, mult_g: &[f64], values: &mut [f64]) {
        for &(row, pos, coef) in &b.impedance_pos {
            for p in pos {
                values[p] += mult_g[row] * coef;
            }
        }
    }

    /// Forgets the pairs of the block Hessian (a new seed starts from scratch).
    pub fn reset_hessian(&mut self) {
        if let Some(p) = self.hessian.pattern_mut() {
            p.blocks.reset();
        }
    }

    /// Number of gradient evaluations per finite-difference Hessian.
    pub fn fd_hessian_groups(&self) -> Option<usize> {
        match &self.hessian {
            HessianStrategy::FiniteDifference(f) => Some(f.groups.len()),
            _ => None,
        }
    }

    /// Threads for the segment Hessians of the exact models (default 1). Ipopt and MUMPS
    /// stay on one thread; only the Hessian's segments are shared out. No effect on the
    /// other models.
    pub fn set_hessian_threads(&mut self, threads: usize) {
        if let Some(s) = self.hessian.second_order_mut() {
            s.threads = threads.max(1);
        }
    }

    /// Sub-steps of the integration whose second derivatives the exact Hessian models take
    /// (`None` or the problem's own: exact). Fewer sub-steps than the constraints use give
    /// an inexact Hessian of the same NLP: the constraints and gradients stay those of
    /// `problem.substeps`, so the optimum does not change, only the path to it. No effect
    /// on the other models.
    pub fn set_hessian_substeps(&mut self, substeps: Option<usize>) {
        let own = self.problem.substeps;
        if let Some(s) = self.hessian.second_order_mut() {
            s.coarse_substeps = substeps.filter(|&k| k > 0 && k < own);
        }
    }

    /// Counters of the block updates (`None` without a Hessian).
    pub fn hessian_stats(&self) -> Option<UpdateStats> {
        self.hessian.pattern().map(|p| p.blocks.stats())
    }

    /// Whether the Hessian given to Ipopt is the exact one (second-order adjoints or
    /// differences of the exact gradient), not a quasi-Newton model.
    pub fn has_exact_hessian(&self) -> bool {
        matches!(
            self.hessian,
            HessianStrategy::Exact(_)
                | HessianStrategy::Shared(_)
                | HessianStrategy::FiniteDifference(_)
        )
    }

    /// The declared Hessian pattern (`None` without a Hessian).
    pub(super) fn hessian_pattern(&self) -> Option<&[(usize, usize)]> {
        self.hessian.pattern().map(|p| p.blocks.pattern())
    }

    /// The Hessian of the Lagrangian at `z` (`new_x` as Ipopt passes it) with
    /// multipliers `mult_g` and objective factor `sigma`, in pattern order.
    pub(super) fn lagrangian_hessian(
        &mut self,
        z: &[f64],
        new_x: bool,
        sigma: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalFailure> {
        self.ensure(z, new_x, true)?;
        let mut strategy = std::mem::take(&mut self.hessian);
        let r = match &mut strategy {
            HessianStrategy::None => Ok(()),
            HessianStrategy::Exact(s) | HessianStrategy::Shared(s) => {
                self.exact_hessian_values(s, sigma, mult_g, values)
            }
            HessianStrategy::FiniteDifference(f) => {
                self.fd_hessian_values(f, z, sigma, mult_g, values)
            }
            HessianStrategy::BlockBfgs(b) | HessianStrategy::BlockSr1(b) => {
                self.block_hessian(b, z, sigma, mult_g, values);
                Ok(())
            }
        };
        self.hessian = strategy;
        r
    }

    /// The block Hessian at the cached point `z`, in the order of its pattern; updates
    /// the blocks with the step from the previous point.
    fn block_hessian(
        &mut self,
        b: &mut BlockPattern,
        z: &[f64],
        sigma: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) {
        let mut jac = std::mem::take(&mut b.jac);
        jac.resize(self.pattern.len(), 0.0);
        self.jacobian_values(&mut jac);
        let np = self.integrator.np();
        let nx = self.layout.nx;
        // element gradients of the segment cost integrals, [block][C_met, C_pros][param]
        b.extra.clear();
        for seg in &self.cache.segs {
            b.extra.extend_from_slice(&seg.sens[nx * np..(nx + 2) * np]);
        }
        let (wm, wp) = self.weights();
        let (_, _, t) = self.costs();
        let (km, kp) = (sigma * wm / t, sigma * wp / t);
        b.exact.clear();
        for seg in &self.cache.segs {
            let (met, pros) = seg.cost_curvature.split_at(seg.cost_curvature.len() / 2);
            b.exact
                .extend(met.iter().zip(pros).map(|(a, b)| km * a + kp * b));
        }
        b.blocks
            .update(z, &jac, &b.extra, mult_g, &[km, kp], &b.exact);
        values.fill(0.0);
        b.blocks.add_to(1.0, values);
        self.add_duration_terms(b, sigma, values);
        Self::add_impedance_curvature(b, mult_g, values);
        b.jac = jac;
    }

    /// The exact second derivatives of the objective's division by the stride time:
    /// with `f = A / T`, the duration rows of `-(grad A e' + e grad A') / T^2 + 2 A e e' / T^3`.
    fn add_duration_terms(&self, b: &mut BlockPattern, sigma: f64, values: &mut [f64]) {
        let l = self.layout;
        let np = self.integrator.np();
        let nx = l.nx;
        let (wm, wp) = self.weights();
        let (cm, cp, t) = self.costs();
        let grad_a = &mut b.grad;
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
                values[b.duration_pos[p * n + j]] += sigma * v;
            }
        }
    }

    /// The second-order adjoint Hessian at the cached point, segments shared out among
    /// `s.threads` threads.
    fn exact_hessian_values(
        &mut self,
        s: &mut SecondOrder,
        sigma: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalFailure> {
        values.fill(0.0);
        let np = self.integrator.np();
        let n = self.layout.nodes();
        let threads = s.threads.clamp(1, n);
        let shared = self.integrator.shared_curvature();
        while s.workers.len() < threads {
            s.workers.push(HessianWorker::new(&self.problem));
        }
        for w in &mut s.workers {
            w.integrator.set_shared_curvature(shared);
        }
        let coarse = s.coarse_substeps;
        // segments dealt round-robin to the threads; each returns its dense blocks
        let this = &*self;
        let results: Vec<Result<Vec<SegmentBlock>, EvalFailure>> = std::thread::scope(|scope| {
            let handles: Vec<_> = s
                .workers
                .iter_mut()
                .take(threads)
                .enumerate()
                .map(|(t, worker)| {
                    scope.spawn(move || {
                        let mut blocks = Vec::new();
                        for k in (t..n).step_by(threads) {
                            let mut dense = vec![0.0; np * np];
                            this.element_hessian(worker, k, coarse, sigma, mult_g, &mut dense)?;
                            blocks.push((k, dense));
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
        // summed in segment order whatever the thread count: the same values bit for bit
        let mut blocks: Vec<SegmentBlock> = Vec::with_capacity(n);
        for r in results {
            blocks.extend(r?);
        }
        blocks.sort_by_key(|b| b.0);
        for (k, dense) in &blocks {
            s.pattern.blocks.add_dense_block(*k, dense, values);
        }
        self.add_duration_terms(&mut s.pattern, sigma, values);
        Self::add_impedance_curvature(&s.pattern, mult_g, values);
        Ok(())
    }

    /// `sigma grad f + J' mult_g` at `z` (`new_x`: evaluated there afresh).
    fn lagrangian_gradient(
        &mut self,
        b: &mut BlockPattern,
        z: &[f64],
        new_x: bool,
        sigma: f64,
        mult_g: &[f64],
        out: &mut Vec<f64>,
    ) -> Result<(), EvalFailure> {
        self.ensure(z, new_x, true)?;
        out.resize(z.len(), 0.0);
        self.objective_gradient(out);
        for v in out.iter_mut() {
            *v *= sigma;
        }
        let mut jac = std::mem::take(&mut b.jac);
        jac.resize(self.pattern.len(), 0.0);
        self.jacobian_values(&mut jac);
        for (&(r, c), v) in self.pattern.iter().zip(&jac) {
            out[c] += mult_g[r] * v;
        }
        b.jac = jac;
        Ok(())
    }

    /// Forward differences of the exact Lagrangian gradient along the grouped columns;
    /// leaves the cache at `z`.
    fn fd_hessian_values(
        &mut self,
        fd: &mut FdHessian,
        z: &[f64],
        sigma: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalFailure> {
        let mut g0 = Vec::new();
        self.lagrangian_gradient(&mut fd.pattern, z, false, sigma, mult_g, &mut g0)?;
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
            self.lagrangian_gradient(&mut fd.pattern, &zp, true, sigma, mult_g, &mut g1)?;
            for (&j, &h) in group.iter().zip(&steps) {
                zp[j] = z[j];
                cols[j] = if j < nd {
                    (0..n).map(|i| (g1[i] - g0[i]) / h).collect()
                } else {
                    fd.rows_of[j].iter().map(|&i| (g1[i] - g0[i]) / h).collect()
                };
            }
        }
        for (k, &(r, c)) in fd.pattern.blocks.pattern().iter().enumerate() {
            values[k] = if c < nd {
                // column c is a duration: its whole column was differenced
                if r < nd {
                    0.5 * (cols[c][r] + cols[r][c])
                } else {
                    cols[c][r]
                }
            } else {
                let pos = fd.rows_of[c].iter().position(|&i| i == r);
                let pos = pos.expect("every pattern entry is in its column's rows");
                let pos_t = fd.rows_of[r].iter().position(|&i| i == c);
                match pos_t {
                    Some(pt) => 0.5 * (cols[c][pos] + cols[r][pt]),
                    None => cols[c][pos],
                }
            };
        }
        // leave the cache at z
        self.evaluate(z, true)
    }
}
