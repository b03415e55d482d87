//! One module per subcommand, each with an `Args` struct (clap) and
//! `exec(args: Args) -> anyhow::Result<ExitCode>`.
//!
//! To add a command: write `commands/<name>.rs` with those two items, declare the module
//! below, and add a variant to [`Command`] and its arm to [`Command::exec`].

use std::process::ExitCode;

use clap::Subcommand;

pub mod plot;
pub mod solve;
pub mod solver_check;
pub mod verify;

/// The subcommands of `gaitopt`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a small built-in problem (HS071) to check that Ipopt works.
    SolverCheck(solver_check::Args),
    /// Solve a gait problem config: the energy-optimal periodic walk and prosthesis torque.
    Solve(solve::Args),
    /// Draw a solution's stick figures and joint angles (SVG).
    Plot(plot::Args),
    /// Re-integrate a solution.json with a finer integrator and check its constraints.
    Verify(verify::Args),
}

impl Command {
    /// Runs the chosen subcommand.
    pub fn exec(self) -> anyhow::Result<ExitCode> {
        match self {
            Command::SolverCheck(args) => solver_check::exec(args),
            Command::Solve(args) => solve::exec(args),
            Command::Verify(args) => verify::exec(args),
            Command::Plot(args) => plot::exec(args),
        }
    }
}
