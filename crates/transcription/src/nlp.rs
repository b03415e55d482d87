//! The NLP: constraint rows, objective and their exact first derivatives, evaluated once
//! per new point and shared between the objective, the constraints and the Jacobian.
//!
//! Layout: `nlp/cache.rs` evaluates and keeps the segments' integrations (Ipopt's
//! `new_x` decides when), `nlp/constraints/` writes the rows (one module per kind, bound
//! per segment), `nlp/bounds.rs` the simple bounds, `nlp/hessian_strategy.rs` the Hessian
//! of the Lagrangian the user chose (with `nlp/exact.rs` and `nlp/swing.rs` for the
//! second-order adjoints and the swing samples).

use crate::integrate::Integrator;
use crate::layout::{Layout, Node};
use crate::problem::{GaitProblem, Prosthesis};
use crate::rows::{RowKind, RowMeta, Rows, Term};
use cache::Cache;
use gaitopt_ipopt::Multipliers;
use gaitopt_model::{Data, JacobianWorkspace, ModelError};
use hessian_strategy::HessianStrategy;
use std::time::{Duration, Instant};

mod bounds;
mod cache;
mod constraints;
pub use constraints::IMPULSE_FLOOR;
mod exact;
mod hessian_strategy;
mod swing;

pub use hessian_strategy::HessianModel;

/// One segment's dense Hessian block: the segment index and its `np x np` values.
type SegmentBlock = (usize, Vec<f64>);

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
    /// The Hessian offered to Ipopt, with its state.
    hessian: HessianStrategy,
    /// Per segment, the nonlinear row terms `(row, term)` whose curvature it carries.
    seg_terms: Vec<Vec<(usize, Term)>>,
    /// The impedance law, with an impedance prosthesis.
    impedance: Option<crate::impedance::ImpedanceLaw>,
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
        let (x_lower, x_upper) = bounds::variable_bounds(&problem, &layout);
        let mut nlp = Self {
            integrator: recording_integrator(&problem),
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
            hessian: HessianStrategy::None,
            seg_terms: Vec::new(),
            impedance: crate::impedance::ImpedanceLaw::of(&problem),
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

    /// Objective weights `(w_met, w_pros)`: `(lambda, 1 - lambda)` with a motor (robotic
    /// or impedance prosthesis); a passive one spends no energy and a model without an actuator has no
    /// prosthesis cost, so both weigh the human cost alone.
    pub fn weights(&self) -> (f64, f64) {
        match (
            &self.problem.prosthesis,
            self.problem.model.actuators().is_empty(),
        ) {
            (Prosthesis::Robotic | Prosthesis::Impedance(_), false) => {
                (self.problem.lambda, 1.0 - self.problem.lambda)
            }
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
}

/// Ipopt's callbacks: each honours `new_x` (the cache is recomputed at a new point and
/// reused otherwise, see `nlp/cache.rs`).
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
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, gaitopt_ipopt::EvalError> {
        self.ensure(x, new_x, false).map_err(recoverable)?;
        Ok(self.objective_value())
    }
    fn gradient(
        &mut self,
        x: &[f64],
        new_x: bool,
        grad: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        self.ensure(x, new_x, true).map_err(recoverable)?;
        self.objective_gradient(grad);
        Ok(())
    }
    fn constraints(
        &mut self,
        x: &[f64],
        new_x: bool,
        g: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        self.ensure(x, new_x, false).map_err(recoverable)?;
        self.constraint_values(g);
        Ok(())
    }
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        values: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        self.ensure(x, new_x, true).map_err(recoverable)?;
        self.jacobian_values(values);
        Ok(())
    }
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        self.hessian_pattern().map(<[_]>::to_vec)
    }
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), gaitopt_ipopt::EvalError> {
        let t0 = Instant::now();
        let r = self.lagrangian_hessian(x, new_x, obj_factor, mult_g, values);
        self.stats.hessian_evals += 1;
        self.stats.hessian_time += t0.elapsed();
        r.map_err(recoverable)
    }
}

/// A failed evaluation as Ipopt's recoverable error (it shortens the step).
fn recoverable(e: EvalFailure) -> gaitopt_ipopt::EvalError {
    gaitopt_ipopt::EvalError::recoverable(e.to_string())
}

/// The evaluation's integrator: it keeps each segment's RK4 stages in the cache, so the
/// exact Hessian at the same point does not integrate the segments again.
fn recording_integrator(problem: &GaitProblem) -> Integrator {
    let mut integrator = Integrator::new(problem);
    integrator.set_record(true);
    integrator
}
