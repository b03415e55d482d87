//! The study layer between the transcription and the command line: configs and their
//! validation ([`config`]), seeded solves with continuation ([`run`]), the solution file
//! ([`solution`]), the swing clearance of each foot ([`clearance`]) and the solution's
//! independent verification ([`verify`]).
//!
//! It owns files and policies (which seeds, which stages, what counts as converged); it
//! does not own the physics, the costs or the NLP's structure.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod clearance;
pub mod config;
pub mod impedance;
pub mod init;
pub mod optima;
pub mod predict;
pub mod refinement;
pub mod run;
pub mod search;
pub mod solution;
pub mod verify;
pub mod worker;

pub use config::{load, Config, ConfigError};
pub use run::{solve, Progress, Quiet, RunError, RunOutcome, WarmStart, WORKERS_ENV};
