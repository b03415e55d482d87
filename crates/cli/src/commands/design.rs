//! `gaitopt design SOLUTION|SWEEP_DIR`: the prosthesis drive for a solution or a front:
//! the ankle's mechanics in SI, each motor at its best transmission ratio (or `--ratio`)
//! with its limits, electrical energy and battery for a day, an ideal drive for
//! reference, the phase-based impedance fit and its firmware table, and the figures
//! (work loop and power, fitted torque; for a front, the saving against battery mass and
//! peak electrical power). See `docs/design.md`.

use anyhow::Context;
use clap::{Args as ClapArgs, ValueEnum};
use gaitopt_design::battery::BatteryOptions;
use gaitopt_design::charts::{fit_chart, front_chart, torque_chart, work_loop};
use gaitopt_design::firmware::Table;
use gaitopt_design::front::{front_points, read_front};
use gaitopt_design::markdown::markdown;
use gaitopt_design::report::read_solution;
use gaitopt_design::{design, Catalogue, DesignOptions, Motor, Profile, Transmission};
use gaitopt_figures::{Figure, Format};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `gaitopt design`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// A solution.json (or a folder holding one), or a sweep folder (holding summary.json).
    pub input: PathBuf,
    /// One motor file (configs/motors/*.toml).
    #[arg(long, value_name = "FILE", conflicts_with = "catalogue")]
    pub motor: Option<PathBuf>,
    /// A folder of motor files (and at most one transmission file): every motor is sized.
    #[arg(long, value_name = "DIR")]
    pub catalogue: Option<PathBuf>,
    /// A transmission file (default: the catalogue's transmission.toml, else efficiency
    /// 0.9 and ratios 1 to 400, the values of configs/motors/transmission.toml).
    #[arg(long, value_name = "FILE")]
    pub transmission: Option<PathBuf>,
    /// A fixed transmission ratio instead of the search for the best one.
    #[arg(long, value_name = "N")]
    pub ratio: Option<f64>,
    /// Steps walked a day, both legs counted (default 3500, docs/design.md).
    #[arg(long, value_name = "S")]
    pub steps_per_day: Option<f64>,
    /// Recovery efficiency of regenerated electrical power (default 0.5, an assumption).
    #[arg(long, value_name = "E")]
    pub regeneration_efficiency: Option<f64>,
    /// For a sweep folder that varies other keys besides lambda: the rows to use, e.g.
    /// `--where symmetry=false` (repeatable; compared with the summary's cells as text).
    #[arg(long = "where", value_name = "KEY=VALUE", value_parser = parse_where)]
    pub filters: Vec<(String, String)>,
    /// Other solutions to compare the human cost with (repeatable; a folder stands for its
    /// solution.json and every */solution.json), e.g. the ideal-torque optimum at the same
    /// lambda and passive solutions: the report gives the human-cost difference against
    /// each and marks the best of each prosthesis kind; their torques are drawn against
    /// this solution's (torque-compare.svg).
    #[arg(long, value_name = "FILE|DIR")]
    pub compare: Vec<PathBuf>,
    /// Output folder (default: the solution's or the sweep's folder).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Replace output files that exist (without it, an existing output is refused).
    #[arg(long)]
    pub force: bool,
    /// What to print: the Markdown report or its JSON.
    #[arg(long, value_enum, default_value = "md")]
    pub format: Print,
}

/// What `--format` prints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Print {
    /// Markdown.
    Md,
    /// JSON.
    Json,
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let (motors, options) = inputs(&args)?;
    if args
        .input
        .join(gaitopt_results::SUMMARY_JSON_FILE)
        .is_file()
    {
        return front(&args, &motors, &options);
    }
    let (sol, path) = read_solution(&crate::files::solution(&args.input)?)?;
    let mut report = design(&sol, &path, &motors, &options)?;
    let others = compared(&args.compare)?;
    let refs: Vec<(gaitopt_results::SolutionFile, &Path)> = others
        .iter()
        .map(|(s, p)| (s.clone(), p.as_path()))
        .collect();
    report.comparison = gaitopt_design::compare::compare(&sol, &refs);
    let out = args.out.clone().unwrap_or_else(|| folder_of(&path));
    let md = markdown(&report);
    let json = gaitopt_results::to_pretty_json(&report) + "\n";
    let table = Table::of(&report.fit, &report.solution);
    let profile = Profile::from_solution(&sol, &path)?;
    let mut label = report
        .lambda
        .map_or("solution".into(), |l| format!("λ = {l}"));
    if !report.converged {
        label = format!(
            "{label}, {}",
            crate::files::not_converged_note(&report.solver_status)
        );
    }
    let loops = work_loop(
        &[(label.clone(), &profile)],
        &format!("Prosthesis work loop and power, {label}"),
    );
    let fit_title = if report.law == "optimised" {
        format!("Applied torque against the optimised impedance law, {label}")
    } else {
        format!("Optimal against fitted impedance torque, {label}")
    };
    let fitted = fit_chart(&profile, &report.fit, &report.law, &fit_title);
    let this = format!("this solution ({})", gaitopt_design::compare::kind_of(&sol));
    let mut torques = vec![(this, profile.clone())];
    for ((o, p), c) in others.iter().zip(&report.comparison) {
        if c.kind != "none" {
            let stiffness = c
                .stiffness
                .map(|k| format!(", K = {k}"))
                .unwrap_or_default();
            let lambda = c.lambda.map(|l| format!(", λ = {l}")).unwrap_or_default();
            let label = format!("{}{stiffness}{lambda}", c.kind);
            torques.push((label, Profile::from_solution(o, p)?));
        }
    }
    let texts = [
        ("design.md", md.clone()),
        ("design.json", json.clone()),
        ("impedance.json", table.to_json()),
        ("impedance.toml", table.to_toml()),
    ];
    let mut charts = vec![loops, fitted];
    if torques.len() > 1 {
        let labelled: Vec<(String, &Profile)> =
            torques.iter().map(|(l, p)| (l.clone(), p)).collect();
        charts.push(torque_chart(
            &labelled,
            &format!("Prosthesis torque against the compared solutions, {label}"),
        ));
    }
    let mut names: Vec<String> = texts.iter().map(|(n, _)| n.to_string()).collect();
    let stems: Vec<&str> = charts.iter().map(|c| c.name()).collect();
    names.extend(figure_files(&stems));
    claim_all(&out, &names, args.force)?;
    let mut written = Vec::new();
    for (name, text) in &texts {
        written.push(write(&out, name, text)?);
    }
    for fig in &charts {
        written.extend(gaitopt_figures::save(
            fig,
            &out,
            &[Format::Svg, Format::Png],
        )?);
    }
    match args.format {
        Print::Md => print!("{md}"),
        Print::Json => print!("{json}"),
    }
    if !report.converged {
        eprintln!(
            "warning: {} did not converge ({}); the design is of a non-optimal point",
            path.display(),
            report.solver_status
        );
    }
    for p in written {
        if !crate::ui::quiet() {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The solutions of `--compare`, each with its file: a file as it is, a folder as its
/// solution.json and every */solution.json (sorted), as `--init` reads folders.
fn compared(paths: &[PathBuf]) -> anyhow::Result<Vec<(gaitopt_results::SolutionFile, PathBuf)>> {
    let files =
        gaitopt_solve::init::expand(paths).map_err(|e| anyhow::anyhow!("--compare: {e}"))?;
    files
        .into_iter()
        .map(|f| read_solution(&f).with_context(|| format!("--compare {}", f.display())))
        .collect()
}

/// The motors and the options from the arguments.
fn inputs(args: &Args) -> anyhow::Result<(Vec<Motor>, DesignOptions)> {
    let mut options = DesignOptions::default();
    let mut motors = Vec::new();
    if let Some(dir) = &args.catalogue {
        let cat =
            Catalogue::read(dir).with_context(|| format!("reading catalogue {}", dir.display()))?;
        motors = cat.motors;
        if let Some(t) = cat.transmission {
            options.transmission = t;
        }
    }
    if let Some(f) = &args.motor {
        motors.push(Motor::read(f)?);
    }
    if let Some(f) = &args.transmission {
        options.transmission = Transmission::read(f)?;
    }
    if let Some(n) = args.ratio {
        if !(n.is_finite() && n > 0.0 && n <= 100_000.0) {
            anyhow::bail!("--ratio = {n} is not allowed: a number > 0 and <= 100000");
        }
        options.ratio = Some(n);
    }
    if let Some(e) = args.regeneration_efficiency {
        if !(0.0..=1.0).contains(&e) {
            anyhow::bail!("--regeneration-efficiency = {e} is not allowed: 0 <= value <= 1");
        }
        options.regeneration_efficiency = e;
    }
    options.battery = BatteryOptions {
        steps_per_day: args.steps_per_day.unwrap_or(options.battery.steps_per_day),
        ..options.battery
    };
    options.battery.validate("--steps-per-day")?;
    Ok((motors, options))
}

/// A front: the design points of every converged lambda, the chart and the work loops.
fn front(args: &Args, motors: &[Motor], o: &DesignOptions) -> anyhow::Result<ExitCode> {
    let dir = &args.input;
    let (jobs, skipped) = read_front(dir, &args.filters)?;
    if jobs.is_empty() {
        anyhow::bail!(
            "{}: no converged job with a lambda to design for",
            dir.display()
        );
    }
    let mut drives = vec![("ideal drive".to_string(), front_points(&jobs, None, o))];
    for m in motors {
        drives.push((m.motor.name.clone(), front_points(&jobs, Some(m), o)));
    }
    let mut note = vec![format!(
        "{} steps/day, pack {} Wh/kg, electronics {}, usable {}; each motor at its own best ratio; saving vs λ = {} (highest human cost).",
        o.battery.steps_per_day, o.battery.pack_wh_per_kg, o.battery.electronics_efficiency, o.battery.usable_fraction,
        jobs.iter().max_by(|a, b| a.solution.summary.human_cost_rate.total_cmp(&b.solution.summary.human_cost_rate)).map_or(0.0, |j| j.lambda)
    )];
    note.push("Open markers: the motor cannot deliver that solution at any ratio (drawn at its least-infeasible ratio).".into());
    if !skipped.is_empty() {
        note.push(format!("not drawn: {}", skipped.join(", ")));
    }
    let out = args.out.clone().unwrap_or_else(|| dir.clone());
    let chart = front_chart(
        &drives,
        &format!(
            "Human saving against the prosthesis drive, {}",
            dir.display()
        ),
        note,
    );
    let labelled: Vec<(String, &Profile)> = jobs
        .iter()
        .map(|j| (format!("λ = {}", j.lambda), &j.profile))
        .collect();
    let loops = work_loop(
        &labelled,
        &format!("Prosthesis work loops and power, sweep {}", name_of(dir)),
    );
    let mut names = figure_files(&[chart.name(), loops.name()]);
    names.extend([
        "design-front.json".to_string(),
        "design-front.md".to_string(),
    ]);
    claim_all(&out, &names, args.force)?;
    let mut written = gaitopt_figures::save(&chart, &out, &[Format::Svg, Format::Png])?;
    written.extend(gaitopt_figures::save(
        &loops,
        &out,
        &[Format::Svg, Format::Png],
    )?);
    let json = gaitopt_results::to_pretty_json(&serde_json::json!({
        "format": "gaitopt-design-front/1",
        "sweep": dir.display().to_string(),
        "options": o,
        "drives": drives.iter().map(|(n, p)| serde_json::json!({"name": n, "points": p})).collect::<Vec<_>>(),
        "skipped": skipped,
    })) + "\n";
    let md = front_markdown(dir, &drives);
    written.push(write(&out, "design-front.json", &json)?);
    written.push(write(&out, "design-front.md", &md)?);
    match args.format {
        Print::Md => print!("{md}"),
        Print::Json => print!("{json}"),
    }
    for p in written {
        if !crate::ui::quiet() {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn front_markdown(
    dir: &Path,
    drives: &[(String, Vec<gaitopt_design::front::FrontPoint>)],
) -> String {
    let mut s = format!("# Prosthesis drive along the front `{}`\n\n", dir.display());
    s += "| drive | λ | human cost (W/kg) | saving (W/kg) | saving (%) | ratio N | delivers | battery per day (kg) | peak electrical power (W) |\n";
    s += "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (name, pts) in drives {
        for p in pts {
            s += &format!(
                "| {name} | {} | {:.3} | {:.3} | {:.1} | {} | {} | {:.3} | {:.0} |\n",
                p.lambda,
                p.human_w_per_kg,
                p.saving_w_per_kg,
                100.0 * p.saving_share,
                p.ratio.map_or("-".into(), |n| format!("{n:.3}")),
                if p.feasible { "yes" } else { "no" },
                p.battery_kg,
                p.peak_electrical_power_w
            );
        }
    }
    s
}

fn parse_where(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("`{s}` is not KEY=VALUE")),
    }
}

fn name_of(dir: &Path) -> String {
    dir.file_name().map_or(dir.display().to_string(), |n| {
        n.to_string_lossy().into_owned()
    })
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The SVG and PNG files of figures with these stems.
fn figure_files(stems: &[&str]) -> Vec<String> {
    stems
        .iter()
        .flat_map(|s| [format!("{s}.svg"), format!("{s}.png")])
        .collect()
}

/// Claims every output `names` in `out` before any is written.
fn claim_all(out: &Path, names: &[String], force: bool) -> anyhow::Result<()> {
    for name in names {
        crate::files::claim(&out.join(name), force)?;
    }
    Ok(())
}

fn write(dir: &Path, name: &str, text: &str) -> anyhow::Result<PathBuf> {
    let path = dir.join(name);
    gaitopt_results::write_atomic(&path, text.as_bytes())?;
    Ok(path)
}
