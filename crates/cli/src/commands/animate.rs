//! `gaitopt animate` (being built).

use clap::Args as ClapArgs;
use std::process::ExitCode;

/// Arguments of `gaitopt animate`.
#[derive(Debug, ClapArgs)]
pub struct Args {}

/// Runs the command.
pub fn exec(_args: Args) -> anyhow::Result<ExitCode> {
    anyhow::bail!("`gaitopt animate` is not built yet")
}
