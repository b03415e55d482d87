//! `gaitopt solve CONFIG`: the energy-optimal periodic gait of one problem config.

use anyhow::Context;
use clap::Args as ClapArgs;
use gaitopt_ipopt::IterationInfo;
use gaitopt_results::{
    to_pretty_json, write_atomic, ScreenFile, SolutionFile, SCREENED_FILE, SCREEN_FILE,
    SOLUTION_FILE,
};
use gaitopt_solve::run::{InitStart, Progress, StageResult};
use gaitopt_solve::{load, search, solution};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt solve`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Problem config (TOML), e.g. configs/paper/amputee.toml.
    pub config: PathBuf,
    /// Output folder; `solution.json` is written there.
    #[arg(long, default_value = "results/solve")]
    pub out: PathBuf,
    /// Override a config key, e.g. `--set lambda=0.5 --set prosthesis.kind=passive`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Start from previous solutions: each file, and each folder's `solution.json` and
    /// `*/solution.json`, is one seed (same problem size, or another model with the same
    /// coordinates, phases and segments: docs/solve.md). Several may follow one `--init`.
    #[arg(long, num_args = 1..)]
    pub init: Vec<PathBuf>,
    /// No progress output: the global `-q` (set by `main`).
    #[arg(skip)]
    pub quiet: bool,
    /// Worker processes for the seeds (Ipopt's MUMPS is not thread-safe, so parallel
    /// seeds run as separate processes). Each writes DIR/seeds/seed-K/.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Run only this seed (used by the worker processes of `--jobs`).
    #[arg(long, hide = true)]
    pub only_seed: Option<u32>,
    /// With `--only-seed`: the screened point (JSON) the seed goes on from.
    #[arg(long, hide = true)]
    pub screened: Option<PathBuf>,
    /// Screen the family members `k` with `k % N == I` and write `screen.json` to the
    /// output folder (used by the worker processes of `--jobs`), as `I/N`.
    #[arg(long, hide = true)]
    pub screen: Option<String>,
}

/// Prints seed, stage, iteration, objective and infeasibilities.
struct Terminal {
    every: usize,
}

impl Progress for Terminal {
    fn iteration(&mut self, seed: u32, stage: &str, info: &IterationInfo) {
        if info.iteration % self.every == 0 {
            eprintln!(
                "seed {seed} {stage:>6} iter {:>5}  objective {:>12.6e}  inf_pr {:>9.2e}  inf_du {:>9.2e}  lg(rg) {:>5}{}",
                info.iteration,
                info.objective,
                info.inf_pr,
                info.inf_du,
                if info.regularization > 0.0 {
                    format!("{:.1}", info.regularization.log10())
                } else {
                    "-".to_string()
                },
                if info.restoration { "  (restoration)" } else { "" }
            );
        }
    }
    fn stage_done(&mut self, seed: u32, stage: &str, r: &StageResult) {
        eprintln!(
            "seed {seed} {stage:>6} done: {} after {} iterations, objective {:.6}, violation {:.2e} (solver's last {:.2e}), {:.1} s ({:.0}% in evaluations){}",
            r.status,
            r.iterations,
            r.objective,
            r.violation,
            r.solver_violation,
            r.wall.as_secs_f64(),
            100.0 * r.eval.as_secs_f64() / r.wall.as_secs_f64().max(1e-9),
            if r.high_regularization_run > 0 {
                format!(
                    ", regularisation high for up to {} iterations in a row",
                    r.high_regularization_run
                )
            } else {
                String::new()
            }
        );
    }
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    check_files(&args)?;
    let config = load(&args.config, &args.sets).map_err(crate::exit::as_invalid)?;
    let problem = config.problem().map_err(crate::exit::as_invalid)?;
    let files = gaitopt_solve::init::expand(&args.init).map_err(crate::exit::as_invalid)?;
    let inits = files
        .iter()
        .map(|p| {
            gaitopt_solve::init::read_init(p, &config, &problem).map(|start| InitStart {
                file: p.display().to_string(),
                start,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    // a start that was refined to finer sub-steps: this solve takes them at once
    let (config, problem, inherited_from) =
        match gaitopt_solve::refinement::inherited(&config, problem.substeps, &inits) {
            Some(refined) => {
                let p = refined.problem().map_err(crate::exit::as_invalid)?;
                (refined, p, Some(problem.substeps))
            }
            None => (config, problem, None),
        };
    let layout_len = problem.layout().len();
    let refine_n = search::refined_count(&config, inits.len());
    let screen_n = search::screened_count(&config, inits.len());
    let mut quiet = gaitopt_solve::Quiet;
    let mut term = Terminal { every: 25 };
    let progress: &mut dyn Progress = if args.quiet { &mut quiet } else { &mut term };
    if let Some(spec) = &args.screen {
        return screen_worker(&args, &config, &problem, spec, screen_n, progress);
    }
    if !args.quiet && args.only_seed.is_none() {
        eprintln!(
            "gaitopt solve {}: {} unknowns ({} phases x {} segments x {} + {} durations{}), {} sub-steps, {} seeds{}",
            args.config.display(),
            layout_len,
            problem.phases.len(),
            problem.segments,
            problem.nx() + problem.nu(),
            problem.phases.len(),
            match problem.layout().params {
                0 => String::new(),
                n => format!(" + {n} impedance-law parameters"),
            },
            match inherited_from {
                Some(asked) => format!(
                    "{} (refined from {asked}, as a start was)",
                    problem.substeps
                ),
                None => problem.substeps.to_string(),
            },
            refine_n,
            if screen_n > 0 {
                format!(
                    " refined from {screen_n} screened starts of the guess family (at most {} iterations each, 1 sub-step{})",
                    config.strategy.screen_max_iter.min(config.solver.max_iter),
                    match config.strategy.screen_tendon {
                        Some(t) if t != problem.tendon => format!(
                            ", {} tendon",
                            serde_json::to_value(t).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default()
                        ),
                        _ => String::new(),
                    }
                )
            } else if inits.is_empty() {
                " (members of the guess family, unscreened)".to_string()
            } else {
                format!(" from {} --init file(s)", inits.len())
            }
        );
        let units = problem.model.units();
        for init in &inits {
            if let Some(from) = init.start.replayed_from {
                let a = from / problem.speed;
                eprintln!(
                    "  {}: walks at {:.3} m/s, replayed at {:.3} m/s (phase durations x {a:.3}, velocities / {a:.3}), then solved on the cold path, from the intermediate stage when there is one",
                    init.file,
                    from * units.speed(),
                    problem.speed * units.speed(),
                );
            }
        }
    }
    let outcome = if let Some(k) = args.only_seed {
        let limit = if screen_n > 0 { screen_n } else { refine_n };
        if k >= limit {
            anyhow::bail!("--only-seed {k}: this solve has seeds 0..{limit}");
        }
        let screened = match &args.screened {
            Some(p) => {
                let record: gaitopt_results::ScreenedStart = gaitopt_results::read(p)?;
                Some(search::Screened::from_record(record).result)
            }
            None => None,
        };
        let t0 = std::time::Instant::now();
        let cand = search::candidate(&config, &problem, &inits, k)?;
        let seeds = gaitopt_solve::run::refine(&config, &problem, &[(cand, screened)], progress)?;
        gaitopt_solve::run::summarize(&config, seeds, t0.elapsed())
    } else if args.jobs > 1 && (refine_n > 1 || screen_n > 1) {
        parallel(&args, &config, refine_n, screen_n)?
    } else {
        search::run(&config, &inits, progress)?
    };
    let z = outcome.documented_point(&problem, &inits);
    let mut nlp = gaitopt_transcription::GaitNlp::new(problem.clone(), z.clone())?;
    let mut doc = solution::document(&config, &mut nlp, &z, &outcome);
    let mut problem = problem;
    // a worker process (`--only-seed`) reports its seed as solved; its parent refines
    if args.only_seed.is_none() {
        if let Some(r) =
            gaitopt_solve::refinement::refine(&config, problem.substeps, &outcome, &doc, progress)?
        {
            if r.record.converged {
                problem = r.config.problem()?;
                let z = r.outcome.documented_point(&problem, &inits);
                let mut nlp = gaitopt_transcription::GaitNlp::new(problem.clone(), z.clone())?;
                doc = solution::document(&r.config, &mut nlp, &z, &r.outcome);
            }
            let mut record = r.record;
            record.passed = record.converged && gaitopt_solve::refinement::passes(&doc);
            doc.status.refinement = Some(record);
        }
    }
    let path = args.out.join(SOLUTION_FILE);
    doc.write(&path)?;
    print_summary(&doc, &problem);
    crate::say!("wrote {}", path.display());
    Ok(if doc.status.converged {
        ExitCode::SUCCESS
    } else {
        crate::exit::code(crate::exit::NOT_CONVERGED)
    })
}

/// Refuses a config argument that is not a config, and an `--init` file that is not a
/// solution, before any work (invalid input, saying what each is).
fn check_files(args: &Args) -> anyhow::Result<()> {
    crate::files::config(&args.config)?;
    for p in args.init.iter().filter(|p| p.is_file()) {
        crate::files::solution(p)?;
    }
    Ok(())
}

/// A screening worker: screens its share of the family members and writes `screen.json`.
fn screen_worker(
    args: &Args,
    config: &gaitopt_solve::Config,
    problem: &gaitopt_transcription::GaitProblem,
    spec: &str,
    screen_n: u32,
    progress: &mut dyn Progress,
) -> anyhow::Result<ExitCode> {
    let (i, n) = spec
        .split_once('/')
        .and_then(|(i, n)| Some((i.parse::<u32>().ok()?, n.parse::<u32>().ok()?)))
        .filter(|(i, n)| i < n)
        .with_context(|| format!("--screen {spec}: expected I/N with I < N"))?;
    let mine: Vec<u32> = (0..screen_n).filter(|k| k % n == i).collect();
    let screened = search::screen(config, problem, &mine, progress)?;
    let doc = ScreenFile {
        screened: screened.iter().map(search::Screened::to_record).collect(),
    };
    let path = args.out.join(SCREEN_FILE);
    write_atomic(&path, to_pretty_json(&doc).as_bytes())?;
    Ok(ExitCode::SUCCESS)
}

/// Worker processes, at most `--jobs` at a time: first (when there is screening) one
/// screening worker per job, each screening its share of the starts; then one worker per
/// refined seed.
fn parallel(
    args: &Args,
    config: &gaitopt_solve::Config,
    refine_n: u32,
    screen_n: u32,
) -> anyhow::Result<gaitopt_solve::RunOutcome> {
    let t0 = std::time::Instant::now();
    let mut chosen: Vec<(u32, Option<PathBuf>)> = (0..refine_n).map(|k| (k, None)).collect();
    if screen_n > 0 {
        let n = args.jobs.min(screen_n as usize).max(1);
        let jobs: Vec<Job> = (0..n)
            .map(|i| Job {
                label: format!("screen {i}/{n}"),
                dir: args.out.join("screen").join(format!("worker-{i}")),
                extra: vec!["--screen".into(), format!("{i}/{n}")],
            })
            .collect();
        run_jobs(args, &jobs, n, &mut |_| {})?;
        let mut screened = Vec::new();
        for job in &jobs {
            let path = job.dir.join(SCREEN_FILE);
            match gaitopt_results::read::<ScreenFile>(&path) {
                Ok(doc) => {
                    screened.extend(doc.screened.into_iter().map(search::Screened::from_record))
                }
                Err(e) => eprintln!(
                    "{} failed: {e:#}; see {}",
                    job.label,
                    job.dir.join(gaitopt_results::LOG_FILE).display()
                ),
            }
        }
        if screened.is_empty() {
            anyhow::bail!(
                "no start was screened; see {}",
                args.out.join("screen").display()
            );
        }
        if !args.quiet {
            eprintln!(
                "screened {} starts in {:.1} s; refining {}",
                screened.len(),
                t0.elapsed().as_secs_f64(),
                refine_n.min(screened.len() as u32)
            );
        }
        chosen = Vec::new();
        for (k, s) in search::choose(&screened, config, refine_n) {
            let dir = args.out.join("seeds").join(format!("seed-{k}"));
            std::fs::create_dir_all(&dir)?;
            let file = dir.join(SCREENED_FILE);
            if let Some(s) = s {
                let doc = search::Screened { seed: k, result: s }.to_record();
                write_atomic(&file, to_pretty_json(&doc).as_bytes())?;
                chosen.push((k, Some(file)));
            } else {
                chosen.push((k, None));
            }
        }
    }
    let jobs: Vec<Job> = chosen
        .iter()
        .map(|(k, screened)| {
            let mut extra = vec!["--only-seed".into(), k.to_string()];
            if let Some(f) = screened {
                extra.push("--screened".into());
                extra.push(f.display().to_string());
            }
            Job {
                label: format!("seed {k}"),
                dir: args.out.join("seeds").join(format!("seed-{k}")),
                extra,
            }
        })
        .collect();
    let mut results = Vec::new();
    let mut lost = Vec::new();
    let mut collect = |job: &Job| {
        let Some((k, _)) = chosen
            .iter()
            .zip(&jobs)
            .find(|(_, j)| j.dir == job.dir)
            .map(|(c, _)| c)
        else {
            return;
        };
        match gaitopt_solve::solution::read_seed_result(&job.dir.join(SOLUTION_FILE), *k) {
            Ok(s) => {
                if !args.quiet {
                    eprintln!(
                        "seed {k} done: {} after {} iterations, objective {:.6}, violation {:.2e}, {:.1} s",
                        s.result.status,
                        s.iterations,
                        s.result.objective,
                        s.result.violation,
                        s.wall.as_secs_f64()
                    );
                }
                results.push(s);
            }
            Err(e) => {
                eprintln!(
                    "seed {k} failed: {e}; see {}",
                    job.dir.join(gaitopt_results::LOG_FILE).display()
                );
                lost.push(*k);
            }
        }
    };
    run_jobs(args, &jobs, args.jobs.min(jobs.len()).max(1), &mut collect)?;
    if results.is_empty() {
        anyhow::bail!(
            "no seed produced a solution; see {}",
            args.out.join("seeds").display()
        );
    }
    results.sort_by_key(|s| s.seed);
    let mut outcome = gaitopt_solve::run::summarize(config, results, t0.elapsed());
    outcome.starts_screened = screen_n as usize;
    lost.sort_unstable();
    outcome.seeds_lost = lost;
    Ok(outcome)
}

/// One worker process: its label, its output folder, its extra arguments.
struct Job {
    label: String,
    dir: PathBuf,
    extra: Vec<String>,
}

/// Runs `jobs` as `gaitopt solve` worker processes (`gaitopt_solve::worker`), at most
/// `at_once` at a time, each with the parent's config, `--set`s and `--init`s and its own
/// extra arguments, logging to `DIR/solve.log`.
fn run_jobs(
    args: &Args,
    jobs: &[Job],
    at_once: usize,
    on_done: &mut dyn FnMut(&Job),
) -> anyhow::Result<()> {
    use gaitopt_solve::worker::{failure_message, run_all, Worker};
    let exe = std::env::current_exe().context("locating the gaitopt executable")?;
    for job in jobs {
        std::fs::create_dir_all(&job.dir)
            .with_context(|| format!("creating {}", job.dir.display()))?;
    }
    let worker = |job: &Job| {
        let mut a: Vec<String> = vec![
            "solve".into(),
            args.config.display().to_string(),
            "--out".into(),
            job.dir.display().to_string(),
            "-q".into(),
        ];
        a.extend(job.extra.iter().cloned());
        for set in &args.sets {
            a.push("--set".into());
            a.push(set.clone());
        }
        if !args.init.is_empty() {
            a.push("--init".into());
            a.extend(args.init.iter().map(|p| p.display().to_string()));
        }
        Worker {
            program: exe.clone(),
            args: a,
            log: job.dir.join(gaitopt_results::LOG_FILE),
            sharing: at_once,
        }
    };
    run_all(jobs, at_once, worker, |job, outcome| {
        let log = job.dir.join(gaitopt_results::LOG_FILE);
        // a seed that did not converge exits NOT_CONVERGED with its result written: its
        // `done` line says how it ended
        let unconverged = |status: &std::process::ExitStatus| {
            status.code() == Some(i32::from(crate::exit::NOT_CONVERGED))
                && job.dir.join(gaitopt_results::SOLUTION_FILE).is_file()
        };
        match outcome {
            Ok(status) if status.success() || unconverged(&status) => {}
            Ok(status) if !args.quiet => eprintln!(
                "{} ended with {status} ({}); see {}",
                job.label,
                failure_message(&status, &log, "result"),
                log.display()
            ),
            Ok(_) => {}
            Err(e) => eprintln!("{}: {e}", job.label),
        }
        on_done(job);
    });
    Ok(())
}

fn print_summary(doc: &SolutionFile, problem: &gaitopt_transcription::GaitProblem) {
    let units = problem.model.units();
    let s = &doc.summary;
    let st = &doc.status;
    let w_per_kg = |v: f64| units.power_to_w_per_kg(v);
    crate::say!();
    crate::say!("{:<28} {:>14} {:>14}", "quantity", "non-dim", "SI");
    crate::say!(
        "{:<28} {:>14.5} {:>12.3} W/kg",
        "human cost rate",
        s.human_cost_rate,
        w_per_kg(s.human_cost_rate)
    );
    crate::say!(
        "{:<28} {:>14.5} {:>12.3} W/kg",
        "prosthesis cost rate",
        s.prosthesis_cost_rate,
        w_per_kg(s.prosthesis_cost_rate)
    );
    crate::say!(
        "{:<28} {:>14.5} {:>12.3} W/kg",
        "total cost rate",
        s.total_cost_rate,
        w_per_kg(s.total_cost_rate)
    );
    crate::say!(
        "{:<28} {:>14.4} {:>12.3} s",
        "stride time",
        s.stride_time,
        s.stride_time * units.time()
    );
    crate::say!(
        "{:<28} {:>14.4} {:>12.3} m",
        "stride length",
        s.stride_length,
        s.stride_length * units.length
    );
    for (leg, v) in &s.duty_factor {
        crate::say!("{:<28} {:>14.3}", format!("duty factor {leg}"), v);
    }
    crate::say!(
        "{:<28} {:>14.3}",
        "peak prosthesis torque",
        s.prosthesis.peak_torque
    );
    crate::say!(
        "{:<28} {:>14} ({} iterations, violation {:.2e}, {}/{} seeds reach the best, {:.1} s)",
        "solver status",
        st.solver_status,
        shown(st.iterations),
        number(st.constraint_violation),
        shown(st.seeds_reaching_best),
        shown(st.seeds_tried),
        number(st.wall_seconds)
    );
    crate::say!("{:<28} {:>14}", "converged", st.converged);
    if let Some(r) = &st.refinement {
        crate::say!(
            "integration refined          {} -> {} sub-steps{} ({}): {}, objective {} -> {} ({} iterations, {:.1} s), {}",
            r.substeps[0],
            r.substeps[1],
            r.clearance_margin.map_or(String::new(), |[a, b]| format!(
                ", clearance margin {:.2} -> {:.2} mm",
                1e3 * a,
                1e3 * b
            )),
            r.failed.join("; "),
            r.status,
            r.objective[0].map_or("null".into(), |v| format!("{v:.6}")),
            r.objective[1].map_or("null".into(), |v| format!("{v:.6}")),
            r.iterations,
            r.wall_seconds,
            match (r.converged, r.passed) {
                (false, _) => "not converged: the stored point is the search's",
                (true, true) => "passes the integration checks",
                (true, false) => "still fails an integration check",
            }
        );
    }
    print_optima(st);
}

/// A count as the file writes it (`null` when absent).
fn shown(v: Option<u64>) -> String {
    v.map_or_else(|| "null".to_string(), |n| n.to_string())
}

/// A number, NaN when absent.
fn number(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::NAN)
}

/// The distinct optima the converged seeds reached, best first.
fn print_optima(st: &gaitopt_results::solution::Status) {
    let optima = &st.optima;
    crate::say!();
    let screened = st.starts_screened;
    crate::say!(
        "{} distinct optima among {} converged of {} refined seeds{}",
        optima.len(),
        st.seeds.iter().filter(|s| s.converged).count(),
        shown(st.seeds_tried),
        if screened > 0 {
            format!(" ({screened} starts screened)")
        } else {
            String::new()
        }
    );
    let lost = &st.seeds_without_result;
    if !lost.is_empty() {
        let names: Vec<String> = lost.iter().map(|k| k.to_string()).collect();
        crate::say!(
            "  {} refined seed(s) returned no result (seed {}): see their solve.log",
            lost.len(),
            names.join(", ")
        );
    }
    let stopped: Vec<String> = st
        .seeds
        .iter()
        .filter(|s| s.status == gaitopt_solve::run::STOPPED_ABOVE)
        .map(|s| format!("seed {} at {:.6}", s.seed, number(s.objective)))
        .collect();
    if !stopped.is_empty() {
        crate::say!(
            "  {} seed(s) stopped after the intermediate stage, above `strategy.stop_above` by more than `strategy.stop_margin`: {}",
            stopped.len(),
            stopped.join(", ")
        );
    }
    if optima.is_empty() {
        return;
    }
    crate::say!(
        "{:>3} {:>10} {:>9} {:>10} {:>7} {:>12} {:>7}  seeds",
        "#",
        "total",
        "human",
        "prosthesis",
        "stride",
        "duty",
        "torque"
    );
    for (i, o) in optima.iter().enumerate() {
        let sig = o
            .signature
            .clone()
            .unwrap_or(gaitopt_results::solution::Signature {
                stride_time: f64::NAN,
                duty_factor: Vec::new(),
                peak_torque: f64::NAN,
            });
        let duty: Vec<String> = sig.duty_factor.iter().map(|d| format!("{d:.3}")).collect();
        let seeds: Vec<String> = o.seeds.iter().map(|s| s.to_string()).collect();
        crate::say!(
            "{:>3} {:>10.5} {:>9.5} {:>10.5} {:>7.3} {:>12} {:>7.3}  {} ({})",
            i + 1,
            number(o.objective),
            number(o.human_cost_rate),
            number(o.prosthesis_cost_rate),
            sig.stride_time,
            duty.join("/"),
            sig.peak_torque,
            seeds.len(),
            seeds.join(",")
        );
    }
}
