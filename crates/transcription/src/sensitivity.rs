//! Parametric sensitivity of a solved gait NLP to its cost weight `lambda`: the tangent of
//! the primal-dual solution along the Pareto front, from the KKT system at the solution
//! with its active set held fixed (as sIPOPT does).
//!
//! With `f = w_met h + w_pros p` (`h`, `p` the human and prosthesis cost rates, weights
//! `(lambda, 1 - lambda)`), the first-order conditions at a solution `(x, y)` on the free
//! variables `F` (those not held at a bound) and the active rows `A` (equalities, and
//! inequalities at a bound or with a multiplier) are `grad f + J_A' y_A = 0` and `g_A(x) =
//! const`. Their derivative in `lambda` is
//!
//! ```text
//! [ W_FF  J_AF' ] [ dx_F ]   [ -(grad h - grad p)_F ]
//! [ J_AF   0    ] [ dy_A ] = [          0           ]
//! ```
//!
//! where `W` is the Hessian of the Lagrangian `f + y' g` (Ipopt's sign convention). The
//! matrix is assembled sparse and factorised with faer's sparse LU; a tiny regularisation
//! (`REG`) of both blocks keeps a rank-deficient active set solvable. Held variables and
//! inactive rows get zero derivatives.

use crate::nlp::{EvalFailure, GaitNlp};
use faer::prelude::SpSolver;
use faer::sparse::SparseColMat;
use gaitopt_ipopt::{Multipliers, Problem};
use std::collections::BTreeMap;
use thiserror::Error;

/// Regularisation of the KKT blocks (`+REG` on the primal diagonal, `-REG` on the dual).
pub const REG: f64 = 1e-9;
/// A row or a bound is active when its multiplier exceeds this, or its slack is below
/// [`ACTIVE_SLACK`].
pub const ACTIVE_MULTIPLIER: f64 = 1e-6;
/// See [`ACTIVE_MULTIPLIER`].
pub const ACTIVE_SLACK: f64 = 1e-7;

/// Why no tangent could be computed.
#[derive(Debug, Error)]
pub enum SensitivityError {
    /// The point could not be evaluated.
    #[error("the point could not be evaluated: {0}")]
    Eval(#[from] EvalFailure),
    /// The NLP's Hessian is not the exact one (a quasi-Newton model would give a wrong
    /// tangent).
    #[error("the tangent needs the exact Hessian of the Lagrangian (set an exact Hessian model)")]
    NoExactHessian,
    /// The Hessian evaluation failed.
    #[error("the Hessian could not be evaluated: {0}")]
    Hessian(String),
    /// The point or the multipliers do not have this problem's sizes.
    #[error("the start does not fit: {what} has {got} entries, this problem {want}")]
    Shape {
        /// Which vector.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The problem's.
        want: usize,
    },
    /// faer's LU failed.
    #[error("the KKT matrix could not be factorised: {0}")]
    Factor(String),
    /// The solve gave NaN or infinity.
    #[error("the tangent is not finite")]
    NotFinite,
}

/// `d(x, y) / d lambda` at a solution.
#[derive(Clone, Debug)]
pub struct Tangent {
    /// Derivative of the decision vector (zero for held variables).
    pub dx: Vec<f64>,
    /// Derivative of the constraint multipliers (zero for inactive rows).
    pub dy: Vec<f64>,
    /// Variables left free.
    pub free: usize,
    /// Rows held active.
    pub active: usize,
}

impl GaitNlp {
    /// The tangent of the solution `(x, m)` of this problem in its cost weight `lambda`.
    pub fn lambda_tangent(
        &mut self,
        x: &[f64],
        m: &Multipliers,
    ) -> Result<Tangent, SensitivityError> {
        let n = self.layout.len();
        let rows = self.num_rows();
        for (what, got, want) in [
            ("the point", x.len(), n),
            ("the constraint multipliers", m.g.len(), rows),
            ("the lower-bound multipliers", m.x_l.len(), n),
            ("the upper-bound multipliers", m.x_u.len(), n),
        ] {
            if got != want {
                return Err(SensitivityError::Shape { what, got, want });
            }
        }
        if !self.has_exact_hessian() {
            return Err(SensitivityError::NoExactHessian);
        }
        let hess_pattern = self
            .hessian_structure()
            .ok_or(SensitivityError::NoExactHessian)?;
        self.evaluate(x, true)?;
        let mut g = vec![0.0; rows];
        self.constraint_values(&mut g);
        let mut jac = vec![0.0; self.pattern().len()];
        self.jacobian_values(&mut jac);
        let mut hess = vec![0.0; hess_pattern.len()];
        Problem::hessian_values(self, x, false, 1.0, &m.g, &mut hess)
            .map_err(|e| SensitivityError::Hessian(e.to_string()))?;
        let [grad_h, grad_p] = self.cost_rate_gradients();

        // the free variables and the active rows, numbered in the KKT matrix
        let (lo, hi) = self.variable_bounds();
        let held = |j: usize| {
            let at_lo =
                x[j] - lo[j] <= ACTIVE_SLACK * (1.0 + lo[j].abs()) || m.x_l[j] > ACTIVE_MULTIPLIER;
            let at_hi =
                hi[j] - x[j] <= ACTIVE_SLACK * (1.0 + hi[j].abs()) || m.x_u[j] > ACTIVE_MULTIPLIER;
            (lo[j].is_finite() && at_lo) || (hi[j].is_finite() && at_hi)
        };
        let mut col_of = vec![usize::MAX; n];
        let mut free = 0;
        for (j, c) in col_of.iter_mut().enumerate() {
            if !held(j) {
                *c = free;
                free += 1;
            }
        }
        let meta = self.rows();
        let mut row_of = vec![usize::MAX; rows];
        let mut active = 0;
        for (i, r) in row_of.iter_mut().enumerate() {
            let (l, u) = (meta.lower[i], meta.upper[i]);
            let tight = (l.is_finite() && g[i] - l <= ACTIVE_SLACK * (1.0 + l.abs()))
                || (u.is_finite() && u - g[i] <= ACTIVE_SLACK * (1.0 + u.abs()));
            if l == u || tight || m.g[i].abs() > ACTIVE_MULTIPLIER {
                *r = free + active;
                active += 1;
            }
        }
        let dim = free + active;
        let mut entries: BTreeMap<(usize, usize), f64> = BTreeMap::new();
        let mut add = |r: usize, c: usize, v: f64| *entries.entry((r, c)).or_insert(0.0) += v;
        for (&(r, c), &v) in hess_pattern.iter().zip(&hess) {
            let (fr, fc) = (col_of[r], col_of[c]);
            if fr == usize::MAX || fc == usize::MAX {
                continue;
            }
            add(fr, fc, v);
            if fr != fc {
                add(fc, fr, v);
            }
        }
        for (&(r, c), &v) in self.pattern().iter().zip(&jac) {
            let (kr, fc) = (row_of[r], col_of[c]);
            if kr == usize::MAX || fc == usize::MAX {
                continue;
            }
            add(kr, fc, v);
            add(fc, kr, v);
        }
        for k in 0..dim {
            add(k, k, if k < free { REG } else { -REG });
        }
        let triplets: Vec<(usize, usize, f64)> =
            entries.into_iter().map(|((r, c), v)| (r, c, v)).collect();
        let kkt = SparseColMat::<usize, f64>::try_new_from_triplets(dim, dim, &triplets)
            .map_err(|e| SensitivityError::Factor(format!("{e:?}")))?;
        let lu = kkt
            .sp_lu()
            .map_err(|e| SensitivityError::Factor(format!("{e:?}")))?;
        let mut rhs = faer::Mat::<f64>::zeros(dim, 1);
        for (j, &c) in col_of.iter().enumerate() {
            if c != usize::MAX {
                rhs[(c, 0)] = -(grad_h[j] - grad_p[j]);
            }
        }
        lu.solve_in_place(rhs.as_mut());
        let unpack = |index: &[usize]| -> Vec<f64> {
            index
                .iter()
                .map(|&k| if k == usize::MAX { 0.0 } else { rhs[(k, 0)] })
                .collect()
        };
        let (dx, dy) = (unpack(&col_of), unpack(&row_of));
        if dx.iter().chain(&dy).any(|v| !v.is_finite()) {
            return Err(SensitivityError::NotFinite);
        }
        Ok(Tangent {
            dx,
            dy,
            free,
            active,
        })
    }
}
