//! One module per subcommand, each with an `Args` struct (clap) and
//! `exec(args: Args) -> anyhow::Result<ExitCode>`.
//!
//! To add a command: write `commands/<name>.rs` with those two items, declare the module
//! below, and add a variant to [`Command`] and its arm to [`Command::exec`].

use std::process::ExitCode;

use clap::Subcommand;

pub mod animate;
pub mod design;
pub mod export;
pub mod merge;
pub mod plot;
pub mod report;
pub mod solve;
pub mod solver_check;
pub mod sweep;
pub mod verify;

/// The subcommands of `gaitopt`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Solve a small built-in problem (HS071) to check that Ipopt works.
    SolverCheck(solver_check::Args),
    /// Solve a gait problem config: the energy-optimal periodic walk and prosthesis torque.
    Solve(solve::Args),
    /// Run a batch of solves from a sweep file (grid of config overrides, continuation,
    /// worker processes, resumable, shardable).
    Sweep(sweep::Args),
    /// Join the summaries of sweep shards.
    Merge(merge::Args),
    /// Export a solution for other tools (CSV, OpenSim: .sto, model, motion, ground forces).
    Export(export::Args),
    /// Derived numbers of solutions (e.g. the muscle-replacement cost of a non-amputee gait);
    /// --html: a self-contained page of a solution or a sweep.
    Report(report::Args),
    /// Design the prosthesis drive of a solution or a front: mechanics in SI, motors at
    /// their best ratio, battery for a day, impedance controller fit, figures.
    Design(design::Args),
    /// Animate a solution's walk (animated SVG).
    Animate(animate::Args),
    /// Draw the paper's figures (SVG, PNG) from solutions or sweep folders, and Table S5.
    Plot(plot::Args),
    /// Re-integrate a solution.json with a finer integrator and check its constraints.
    Verify(verify::Args),
}

impl Command {
    /// Runs the chosen subcommand; `quiet` is the global `-q`.
    pub fn exec(self, quiet: bool) -> anyhow::Result<ExitCode> {
        match self {
            Command::SolverCheck(args) => solver_check::exec(args),
            Command::Solve(mut args) => {
                args.quiet = quiet;
                solve::exec(args)
            }
            Command::Verify(args) => verify::exec(args),
            Command::Plot(args) => plot::exec(args),
            Command::Sweep(mut args) => {
                args.quiet = quiet;
                sweep::exec(args)
            }
            Command::Merge(args) => merge::exec(args),
            Command::Export(args) => export::exec(args),
            Command::Report(args) => report::exec(args),
            Command::Design(args) => design::exec(args),
            Command::Animate(args) => animate::exec(args),
        }
    }
}
