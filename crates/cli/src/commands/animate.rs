//! `gaitopt animate solution.json`: an animated SVG of the walk (two strides in real
//! time, looping; prosthetic leg blue, biological grey), to open in a web browser.

use anyhow::Context;
use clap::Args as ClapArgs;
use gaitopt_figures::Solution;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt animate`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// A solution.json written by `gaitopt solve` (or a folder holding one).
    pub solution: PathBuf,
    /// Output file (default: `walk.svg` beside the solution).
    #[arg(long, value_name = "FILE.svg")]
    pub out: Option<PathBuf>,
    /// Title line (default: from the solution's config, e.g. "amputee, asymmetric, λ = 0.95").
    #[arg(long)]
    pub title: Option<String>,
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let sol = Solution::load(&args.solution)?;
    let out = args
        .out
        .unwrap_or_else(|| args.solution.with_file_name("walk.svg"));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let svg = gaitopt_figures::animate::animated_svg(&sol, args.title.as_deref());
    std::fs::write(&out, svg).with_context(|| format!("writing {}", out.display()))?;
    println!("wrote {}", out.display());
    Ok(ExitCode::SUCCESS)
}
