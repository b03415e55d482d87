//! `gaitopt report solution.json...`: derived numbers of solutions: costs in
//! non-dimensional units and W/kg, muscle and ankle-muscle cost shares, prosthesis
//! torque, power and work, and for a non-amputee gait the muscle-replacement cost
//! `C_human (1 - ankle share of one leg)` with its reduction. With `--html`, one
//! self-contained page per solution or sweep folder instead (`report.html` in its
//! folder): status, summary, search, the walk with play/pause and a scrubber, the gait
//! and kinetics figures; for a sweep its jobs, certification and front.

use clap::Args as ClapArgs;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt report`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Solution files written by `gaitopt solve` or `gaitopt sweep` (or folders holding one);
    /// with --html also sweep folders (holding summary.json).
    #[arg(required = true)]
    pub solutions: Vec<PathBuf>,
    /// Write a self-contained HTML page (report.html in the solution's or sweep's folder)
    /// instead of printing the text report.
    #[arg(long)]
    pub html: bool,
    /// With --html: replace a report.html that exists.
    #[arg(long, requires = "html")]
    pub force: bool,
}

/// The file name of the HTML page, in the folder it reports on.
pub const HTML_FILE: &str = "report.html";

/// Writes the HTML page of each argument: a sweep folder's, or a solution's.
fn html(args: &Args) -> anyhow::Result<ExitCode> {
    for path in &args.solutions {
        let sweep = path.is_dir() && path.join(gaitopt_results::SUMMARY_JSON_FILE).is_file();
        let (out, text) = if sweep {
            let out = path.join(HTML_FILE);
            crate::files::claim(&out, args.force)?;
            let text = gaitopt_figures::html::sweep_page(path).map_err(crate::exit::as_invalid)?;
            (out, text)
        } else {
            let sol = crate::files::load_solution(path)?;
            let out = html_path(&sol.path);
            crate::files::claim(&out, args.force)?;
            let text = gaitopt_figures::html::solution_page(&sol).map_err(|e| {
                anyhow::anyhow!("drawing the figures of {}: {e}", sol.path.display())
            })?;
            (out, text)
        };
        crate::files::write(&out, &text, args.force)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The page of the solution file at `solution`: beside it, in its folder.
fn html_path(solution: &std::path::Path) -> PathBuf {
    solution.with_file_name(HTML_FILE)
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    if args.html {
        return html(&args);
    }
    for (k, path) in args.solutions.iter().enumerate() {
        let sol = crate::files::load_solution(path)?;
        if k > 0 {
            println!();
        }
        if !sol.status.converged {
            println!(
                "WARNING: {}: {}",
                sol.path.display(),
                crate::files::not_converged_note(&sol.status.solver_status)
            );
        }
        print!("{}", gaitopt_figures::report::text(&sol));
    }
    Ok(ExitCode::SUCCESS)
}
