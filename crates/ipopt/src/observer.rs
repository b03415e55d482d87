//! Per-iteration progress reports, as Ipopt's intermediate callback gives them.

use std::ops::ControlFlow;

/// The state of one Ipopt iteration: the columns of Ipopt's iteration log.
///
/// Ipopt 3.11's C interface gives no access to the iterate itself, only these numbers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IterationInfo {
    /// Iteration number; 0 is the starting point.
    pub iteration: usize,
    /// Objective value at the current iterate (unscaled).
    pub objective: f64,
    /// Primal infeasibility (constraint violation), `inf_pr`.
    pub inf_pr: f64,
    /// Dual infeasibility, `inf_du`.
    pub inf_du: f64,
    /// Barrier parameter `mu`.
    pub mu: f64,
    /// Infinity norm of the primal step, `||d||`.
    pub d_norm: f64,
    /// Hessian regularisation added to the step computation, `lg(rg)` before the log.
    pub regularization: f64,
    /// Step size for the primal variables.
    pub alpha_pr: f64,
    /// Step size for the dual variables.
    pub alpha_du: f64,
    /// Number of backtracking line-search trials.
    pub ls_trials: usize,
    /// True while Ipopt is in its feasibility restoration phase.
    pub restoration: bool,
}

/// Watches a solve once per iteration and may stop it.
///
/// Returning [`ControlFlow::Break`] stops the solve, which then ends with
/// [`Status::UserRequestedStop`](crate::Status::UserRequestedStop). A closure
/// `FnMut(&IterationInfo) -> ControlFlow<()>` is an observer.
pub trait Observer {
    /// Called after every iteration (and once for the starting point).
    fn on_iteration(&mut self, info: &IterationInfo) -> ControlFlow<()>;
}

impl<F> Observer for F
where
    F: FnMut(&IterationInfo) -> ControlFlow<()>,
{
    fn on_iteration(&mut self, info: &IterationInfo) -> ControlFlow<()> {
        self(info)
    }
}
