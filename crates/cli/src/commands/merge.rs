//! `gaitopt merge` (being built).

use clap::Args as ClapArgs;
use std::process::ExitCode;

/// Arguments of `gaitopt merge`.
#[derive(Debug, ClapArgs)]
pub struct Args {}

/// Runs the command.
pub fn exec(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`gaitopt merge` is not built yet")
}
