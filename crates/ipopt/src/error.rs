//! Why a solve could not produce an outcome.

use crate::options::OptionsError;

/// A solve that failed before Ipopt could report an outcome, or that the problem's own
/// callbacks stopped. Ipopt's outcomes (infeasible, iteration limit, ...) are
/// [`Status`](crate::Status)es on `Ok` instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// An option is out of range, or Ipopt refused it (unknown name, wrong type or value).
    #[error("invalid Ipopt option `{name}` = {value}: {reason}")]
    InvalidOption {
        /// The option's name.
        name: String,
        /// The rejected value, as text.
        value: String,
        /// The allowed range, or why it was refused.
        reason: String,
    },
    /// A problem callback returned an error, which stopped the solve.
    #[error("the problem's {callback} callback failed: {reason}")]
    Evaluation {
        /// The callback: `objective`, `gradient`, `constraints`, `jacobian_values` or
        /// `hessian_values`.
        callback: &'static str,
        /// The reason the callback gave.
        reason: String,
    },
    /// A problem callback or the observer panicked; the panic was caught and stopped the
    /// solve. The problem may be left in an inconsistent state.
    #[error("the {callback} callback panicked: {message}")]
    Panic {
        /// The callback that panicked (`observer` for the observer).
        callback: &'static str,
        /// The panic message.
        message: String,
    },
    /// The problem's sizes, bounds, starting point, sparsity structure, scaling or
    /// warm-start multipliers are inconsistent.
    #[error("invalid problem: {reason}")]
    InvalidProblem {
        /// What is wrong, with the offending index.
        reason: String,
    },
    /// Ipopt called back with arguments that contradict the problem it was given.
    #[error("Ipopt called {callback} with inconsistent arguments: {reason}")]
    Interface {
        /// The callback.
        callback: &'static str,
        /// What did not match.
        reason: String,
    },
    /// Ipopt returned a status code that version 3.11 does not define.
    #[error("Ipopt returned unknown status code {code}")]
    UnknownStatus {
        /// The raw `ApplicationReturnStatus`.
        code: i32,
    },
}

impl From<OptionsError> for SolveError {
    fn from(err: OptionsError) -> Self {
        SolveError::InvalidOption {
            name: err.name,
            value: err.value,
            reason: err.reason,
        }
    }
}

impl SolveError {
    pub(crate) fn invalid_problem(reason: impl Into<String>) -> Self {
        SolveError::InvalidProblem {
            reason: reason.into(),
        }
    }
}
