//! `gaitopt`: predictive simulation of amputee gait with a robotic ankle prosthesis.
//!
//! A thin binary: each subcommand lives in `commands/<name>.rs` and calls library
//! operations. Errors are printed with their causes (`{:#}`) and end with exit code 1;
//! a command that ran but did not reach its goal returns its own non-zero code.

#![forbid(unsafe_code)]

mod commands;

use std::process::ExitCode;

use clap::Parser;

/// Trajectory optimisation of a muscle-driven biped walking with a robotic ankle
/// prosthesis.
#[derive(Debug, Parser)]
#[command(name = "gaitopt", version)]
struct Cli {
    #[command(subcommand)]
    command: commands::Command,
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> anyhow::Result<ExitCode> {
    let cli = Cli::parse();
    cli.command.exec()
}
