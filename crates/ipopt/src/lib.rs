//! A safe interface to the Ipopt nonlinear solver (Debian's Ipopt 3.11 with MUMPS).
//!
//! This crate owns the boundary to Ipopt: the [`Problem`] trait a nonlinear program
//! implements (sizes, bounds, sparsity declared once, callbacks returning
//! `Result<_, EvalError>`), the typed and validated [`Options`], the [`solve`] call, its
//! [`Status`] outcomes and [`SolveError`] failures, and per-iteration [`Observer`]s. It
//! does not know about walking models or transcriptions (that is `gaitopt-transcription`),
//! does no linear algebra of its own, and offers only what Ipopt 3.11's C interface can do:
//! no access to the iterate during the solve, MUMPS as the only linear solver.
//!
//! Guarantees:
//! - Every callback from Ipopt runs under `catch_unwind` and checks Ipopt's pointers and
//!   sizes. A panic or an `Err` in the problem stops the solve, and [`solve`] returns
//!   [`SolveError::Panic`] or [`SolveError::Evaluation`]; the process carries on.
//! - Solver outcomes, good or bad (infeasible, iteration limit, ...), are a [`Status`] on
//!   `Ok`, never an `Err`.
//! - An `ipopt.opt` in the working directory is never read silently: `option_file_name`
//!   is set to the empty name (no file) unless [`Options::raw`] names one.
//! - Ipopt's banner is suppressed and the default print level is 0.
//!
//! **Concurrency.** MUMPS as Debian builds it is not thread-safe, so one process-wide lock
//! is held from creating an Ipopt problem to freeing it: solves from several threads are
//! safe but run one at a time. Parallel speed-up needs separate processes.
//!
//! ```
//! use gaitopt_ipopt::{check::Hs071, solve, Options, Status};
//!
//! let result = solve(&mut Hs071, &Options::default(), None, None)?;
//! assert_eq!(result.status, Status::SolveSucceeded);
//! assert!((result.objective - gaitopt_ipopt::check::HS071_OBJECTIVE).abs() < 1e-6);
//! # Ok::<(), gaitopt_ipopt::SolveError>(())
//! ```

#![warn(missing_docs)]
// `unsafe` only in `ffi`, the one module that talks to Ipopt's C interface
#![deny(unsafe_code)]

pub mod check;
mod error;
#[allow(unsafe_code)]
mod ffi;
mod observer;
mod options;
mod problem;
mod solve;
mod status;

pub use error::SolveError;
pub use observer::{IterationInfo, Observer};
pub use options::{
    DerivativeTest, Hessian, LinearSolver, MuStrategy, Options, OptionsError, ParseChoiceError,
    RawValue,
};
pub use problem::{EvalError, Problem, Scaling};
pub use solve::{solve, Multipliers, SolveResult, IPOPT_INFINITY};
pub use status::Status;

/// The Ipopt version this crate was built against (`IPOPT_VERSION` from the headers;
/// Ipopt 3.11's C interface has no run-time version query), e.g. `"3.11.9"`.
pub fn version() -> &'static str {
    ipopt_sys::IPOPT_VERSION.to_str().unwrap_or("unknown")
}
