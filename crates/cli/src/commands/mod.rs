//! One module per subcommand, each with an `Args` struct (clap) and
//! `exec(args: Args) -> anyhow::Result<ExitCode>`.
//!
//! To add a command: write `commands/<name>.rs` with those two items, declare the module
//! below, and add a variant to [`Command`] and its arm to [`Command::exec`].

use std::process::ExitCode;

use clap::Subcommand;

pub mod solver_check;

/// The subcommands of `gaitopt`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a small built-in problem (HS071) to check that Ipopt works.
    SolverCheck(solver_check::Args),
}

impl Command {
    /// Runs the chosen subcommand.
    pub fn exec(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::SolverCheck(args) => solver_check::exec(args),
        }
    }
}
