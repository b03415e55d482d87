//! `gaitopt sweep` (being built).

use clap::Args as ClapArgs;
use std::process::ExitCode;

/// Arguments of `gaitopt sweep`.
#[derive(Debug, ClapArgs)]
pub struct Args {}

/// Runs the command.
pub fn exec(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`gaitopt sweep` is not built yet")
}
