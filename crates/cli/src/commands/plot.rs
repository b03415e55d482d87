//! `gaitopt plot solution.json`: figures of one solution (stick figures and joint angles).

use anyhow::Context;
use clap::Args as ClapArgs;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt plot`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// A solution.json written by `gaitopt solve`.
    pub solution: PathBuf,
    /// Output folder (default: the solution's folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let text = std::fs::read_to_string(&args.solution)
        .with_context(|| format!("reading {}", args.solution.display()))?;
    let doc: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("parsing {}", args.solution.display()))?;
    let svg = gaitopt_solve::figure::gait_svg(&doc).map_err(anyhow::Error::msg)?;
    let dir = args.out.unwrap_or_else(|| {
        args.solution
            .parent()
            .map(PathBuf::from)
            .unwrap_or_default()
    });
    std::fs::create_dir_all(&dir)?;
    let path = dir.join("gait.svg");
    std::fs::write(&path, svg).with_context(|| format!("writing {}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(ExitCode::SUCCESS)
}
