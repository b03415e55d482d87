//! `gaitopt export` (being built).

use clap::Args as ClapArgs;
use std::process::ExitCode;

/// Arguments of `gaitopt export`.
#[derive(Debug, ClapArgs)]
pub struct Args {}

/// Runs the command.
pub fn exec(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`gaitopt export` is not built yet")
}
