//! `gaitopt plot`: the paper's figures as SVG and PNG, from solution files (Fig. 2 style)
//! or sweep folders (Fig. 3A, 3B, 4A, 4B, S3, S4, S5, Table S5).

use anyhow::Context;
use clap::{Args as ClapArgs, ValueEnum};
use gaitopt_figures::{FigureKind, Format, Inputs};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt plot`: solution files give the gait figure (Fig. 2 style);
/// `--figure NAME --sweep DIR` gives a paper figure from sweeps. `--help` prints one
/// command per figure ([`EXAMPLES`]).
#[derive(Debug, ClapArgs)]
#[command(after_help = EXAMPLES)]
pub struct Args {
    /// Solution files (solution.json, or folders holding one) for the gait figure: one gives gait.svg/.png
    /// (stick figures and joint angles), several give fig2.svg/.png with one row each. The
    /// kinetics figures (kinetics, grf, moments, muscles, clearance) take one.
    pub solutions: Vec<PathBuf>,
    /// The figure to draw: a paper figure from sweeps, or a kinetics figure of one
    /// solution; without it, solution files give the gait figure.
    #[arg(long, value_enum)]
    pub figure: Option<FigureKind>,
    /// A sweep folder (holding summary.csv); repeat to draw rows of several sweeps
    /// together (e.g. separate asymmetric and symmetric sweeps).
    #[arg(long = "sweep", value_name = "DIR")]
    pub sweeps: Vec<PathBuf>,
    /// A sweep of passive prostheses (fig3a: a grey dashed line through their optima,
    /// labelled by stiffness). Rows of --sweep with prosthesis.kind = passive count too.
    #[arg(long, value_name = "DIR")]
    pub passive: Vec<PathBuf>,
    /// Non-amputee optimum: a solution.json, or a sweep folder whose converged jobs are
    /// used (fig3a, s3: non-amputee and replacement-strategy levels per cost model;
    /// table-s5: the non-amputee and replacement columns). Repeatable.
    #[arg(long = "non-amputee", value_name = "PATH")]
    pub non_amputee: Vec<PathBuf>,
    /// Key whose values get one line each (defaults: fig3a `symmetry`, fig4a
    /// `prosthesis.mass_factor`, fig4b `speed`; s3 none).
    #[arg(long, value_name = "KEY")]
    pub group: Option<String>,
    /// Key whose values get one panel each (defaults: s3 `cost_model`, fig3b `symmetry`).
    #[arg(long, value_name = "KEY")]
    pub panel: Option<String>,
    /// Label of each solution of the gait figure, in order (default: from its config,
    /// e.g. "amputee, asymmetric, λ = 0.95").
    #[arg(long = "label", value_name = "TEXT")]
    pub labels: Vec<String>,
    /// The lambda of the amputee column of table-s5.
    #[arg(long, default_value_t = 0.95)]
    pub lambda: f64,
    /// Image formats to write.
    #[arg(long, value_enum, default_value = "both")]
    pub format: ImageFormat,
    /// Output folder (default: the first solution's or the first sweep's folder).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace output files that exist (without it, an existing output is refused).
    #[arg(long)]
    pub force: bool,
}

/// One command per paper figure, printed after `--help`.
const EXAMPLES: &str = "One command per paper figure (sweep folders from `gaitopt sweep configs/sweeps/<name>.toml`):
  gaitopt plot results/amputee/solution.json                       gait.svg, gait.png
  gaitopt plot results/fig3a/lambda=0.95_symmetry=false results/fig3a/lambda=0.95_symmetry=true results/fig3a-non-amputee/base --out results/figures
  gaitopt plot --figure fig3a --sweep results/fig3a --passive results/fig3a-passive --non-amputee results/fig3a-non-amputee
  gaitopt plot --figure fig3b --sweep results/fig3a
  gaitopt plot --figure fig4a --sweep results/fig4a
  gaitopt plot --figure fig4b --sweep results/fig4b
  gaitopt plot --figure s3 --sweep results/figS3 --non-amputee results/figS3-non-amputee
  gaitopt plot --figure s4 --sweep results/fig4a
  gaitopt plot --figure s5 --sweep results/fig3a
  gaitopt plot --figure table-s5 --sweep results/figS3 --non-amputee results/figS3-non-amputee
Kinetics of one solution (into its folder): ground forces, joint moments and powers, muscles, clearance:
  gaitopt plot --figure kinetics results/amputee
  gaitopt plot --figure grf results/amputee      (or moments, muscles, clearance: one kind each)
Each writes <figure>.svg and <figure>.png (table-s5: .md and .csv) into --out; only converged jobs are drawn, the others are listed under the figure.";

/// Image formats of `--format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ImageFormat {
    /// SVG only.
    Svg,
    /// PNG only.
    Png,
    /// SVG and PNG.
    Both,
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let kind = args.figure.unwrap_or(FigureKind::Fig2);
    if !kind.from_solutions() && !args.solutions.is_empty() {
        anyhow::bail!(
            "--figure {} is drawn from sweeps (--sweep DIR), not from solution files ({})",
            kind.name(),
            args.solutions[0].display()
        );
    }
    let solutions = args
        .solutions
        .iter()
        .map(|p| crate::files::solution(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let out = args.out.clone().unwrap_or_else(|| {
        match solutions
            .first()
            .map(|p| p.parent())
            .or(args.sweeps.first().map(|p| Some(p.as_path())))
        {
            Some(Some(d)) => d.to_path_buf(),
            _ => PathBuf::from("."),
        }
    });
    let formats = match args.format {
        ImageFormat::Svg => vec![Format::Svg],
        ImageFormat::Png => vec![Format::Png],
        ImageFormat::Both => vec![Format::Svg, Format::Png],
    };
    for file in outputs(kind, solutions.len(), &formats) {
        crate::files::claim(&out.join(file), args.force)?;
    }
    let inputs = Inputs {
        solutions,
        labels: args.labels,
        sweeps: args.sweeps,
        passive: args.passive,
        non_amputee: args.non_amputee,
        group: args.group,
        panel: args.panel,
        lambda: args.lambda,
        formats,
    };
    let made = gaitopt_figures::make(Some(kind), &inputs, &out)
        .with_context(|| format!("plotting {}", kind.name()))?;
    if kind == FigureKind::TableS5 {
        print!("{}", made.text);
    }
    for p in &made.written {
        crate::say!("wrote {}", p.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// The files `gaitopt plot` writes for figure `kind` (from `solutions` solution files).
fn outputs(kind: FigureKind, solutions: usize, formats: &[Format]) -> Vec<String> {
    let stem = match kind {
        FigureKind::Fig2 if solutions == 1 => "gait",
        _ => kind.name(),
    };
    if kind == FigureKind::TableS5 {
        return vec![format!("{stem}.md"), format!("{stem}.csv")];
    }
    formats
        .iter()
        .map(|f| format!("{stem}.{}", f.extension()))
        .collect()
}
