//! What a nonlinear program must provide to be solved: sizes, bounds, a starting point,
//! sparsity patterns declared once, and callbacks that fill values.

use std::fmt;

/// A nonlinear program in Ipopt's form:
///
/// ```text
/// minimise    f(x)            over x in R^n
/// subject to  g_l <= g(x) <= g_u   (m constraints)
///             x_l <=  x   <= x_u
/// ```
///
/// Sparsity comes before values: [`Problem::jacobian_structure`] and
/// [`Problem::hessian_structure`] are asked once per solve, and the `*_values` callbacks
/// then fill the values in that same order on every call. Ipopt sets `new_x` when `x`
/// differs from the point of the previous callback, so an implementation can evaluate its
/// model once per point and reuse it for the objective, constraints and derivatives.
///
/// A callback that returns `Err` (or panics) stops the solve, which then returns
/// [`SolveError::Evaluation`](crate::SolveError::Evaluation) (or
/// [`SolveError::Panic`](crate::SolveError::Panic)) carrying the reason; the problem is
/// not called again during that solve. The methods that describe the problem (`bounds`,
/// `initial_point`, the structures, `scaling`) run before Ipopt starts, and a panic in
/// them propagates from `solve` as usual.
pub trait Problem {
    /// Number of decision variables `n` (at least 1).
    fn num_variables(&self) -> usize;

    /// Number of constraints `m` (may be 0).
    fn num_constraints(&self) -> usize;

    /// Fills the bounds: `x_l`, `x_u` have `n` entries, `g_l`, `g_u` have `m`.
    ///
    /// Use `f64::INFINITY` / `f64::NEG_INFINITY` for a missing bound (passed to Ipopt as
    /// `±1e19`, its own infinity); an equality constraint has `g_l[i] == g_u[i]`.
    fn bounds(&self, x_l: &mut [f64], x_u: &mut [f64], g_l: &mut [f64], g_u: &mut [f64]);

    /// Fills the starting point (`n` entries).
    fn initial_point(&self, x: &mut [f64]);

    /// (row, col) of every Jacobian nonzero, declared once; row < m, col < n.
    /// Repeated entries are summed by Ipopt.
    fn jacobian_structure(&self) -> Vec<(usize, usize)>;

    /// Objective value f(x).
    fn objective(&mut self, x: &[f64], new_x: bool) -> Result<f64, EvalError>;

    /// Gradient of the objective, `grad` has `n` entries.
    fn gradient(&mut self, x: &[f64], new_x: bool, grad: &mut [f64]) -> Result<(), EvalError>;

    /// Constraint values g(x), `g` has `m` entries.
    fn constraints(&mut self, x: &[f64], new_x: bool, g: &mut [f64]) -> Result<(), EvalError>;

    /// Jacobian values in the order of [`Problem::jacobian_structure`].
    fn jacobian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        values: &mut [f64],
    ) -> Result<(), EvalError>;

    /// Lower triangle (row >= col) of the Hessian of the Lagrangian, declared once;
    /// `None` makes Ipopt use a limited-memory (L-BFGS) approximation instead.
    fn hessian_structure(&self) -> Option<Vec<(usize, usize)>> {
        None
    }

    /// Values, in the order of [`Problem::hessian_structure`], of
    /// `obj_factor * ∇²f(x) + Σ_i mult_g[i] * ∇²g_i(x)`, with `mult_g` the constraint
    /// multipliers (Ipopt's `lambda`; gaitopt keeps that name for the cost weight).
    fn hessian_values(
        &mut self,
        x: &[f64],
        new_x: bool,
        obj_factor: f64,
        mult_g: &[f64],
        values: &mut [f64],
    ) -> Result<(), EvalError> {
        let _ = (x, new_x, obj_factor, mult_g, values);
        Err(EvalError::new(
            "hessian_values is not implemented for this problem",
        ))
    }

    /// Optional user scaling of objective, variables and constraints; `None` keeps Ipopt's
    /// default (gradient-based) scaling.
    fn scaling(&self) -> Option<Scaling> {
        None
    }
}

/// User scaling, handed to Ipopt with `nlp_scaling_method = user-scaling`: Ipopt solves
/// for `objective * f`, `variables[j] * x_j` and `constraints[i] * g_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaling {
    /// Factor on the objective (negative maximises).
    pub objective: f64,
    /// One factor per variable, or `None` for no variable scaling.
    pub variables: Option<Vec<f64>>,
    /// One factor per constraint, or `None` for no constraint scaling.
    pub constraints: Option<Vec<f64>>,
}

/// Why a problem callback could not produce a value (for example a model evaluated
/// outside its domain). By default it stops the solve and is returned with the callback's
/// name; a [recoverable](EvalError::recoverable) one only tells Ipopt that this point
/// cannot be evaluated, and Ipopt shortens its step and goes on (its own mechanism for
/// trial points outside a function's domain).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EvalError {
    reason: String,
    recoverable: bool,
}

impl EvalError {
    /// An error with the given reason; it stops the solve.
    pub fn new(reason: impl Into<String>) -> Self {
        Self {
            reason: reason.into(),
            recoverable: false,
        }
    }

    /// A point that cannot be evaluated, for Ipopt to step back from. The solve goes on;
    /// the count and the last reason are reported in [`crate::SolveResult`].
    pub fn recoverable(reason: impl Into<String>) -> Self {
        Self {
            reason: reason.into(),
            recoverable: true,
        }
    }

    /// True for [`EvalError::recoverable`] errors.
    pub fn is_recoverable(&self) -> bool {
        self.recoverable
    }

    /// The reason given when the error was made.
    pub fn reason(&self) -> &str {
        &self.reason
    }
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.reason)
    }
}

impl std::error::Error for EvalError {}

impl From<String> for EvalError {
    fn from(reason: String) -> Self {
        Self::new(reason)
    }
}

impl From<&str> for EvalError {
    fn from(reason: &str) -> Self {
        Self::new(reason)
    }
}
