//! `gaitopt solve CONFIG`: the energy-optimal periodic gait of one problem config.

use anyhow::Context;
use clap::Args as ClapArgs;
use gaitopt_ipopt::IterationInfo;
use gaitopt_solve::run::{Progress, StageResult};
use gaitopt_solve::{load, solution};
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
    /// Warm start from a previous solution.json of the same problem size.
    #[arg(long)]
    pub init: Option<PathBuf>,
    /// No progress output.
    #[arg(short, long)]
    pub quiet: bool,
    /// Worker processes for the seeds (Ipopt's MUMPS is not thread-safe, so parallel
    /// seeds run as separate processes). Each writes DIR/seeds/seed-K/.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Run only this seed (used by the worker processes of `--jobs`).
    #[arg(long, hide = true)]
    pub only_seed: Option<u32>,
}

/// Prints seed, stage, iteration, objective and infeasibilities.
struct Terminal {
    every: usize,
}

impl Progress for Terminal {
    fn iteration(&mut self, seed: u32, stage: &str, info: &IterationInfo) {
        if info.iteration % self.every == 0 {
            eprintln!(
                "seed {seed} {stage:>6} iter {:>5}  objective {:>12.6e}  inf_pr {:>9.2e}  inf_du {:>9.2e}{}",
                info.iteration,
                info.objective,
                info.inf_pr,
                info.inf_du,
                if info.restoration { "  (restoration)" } else { "" }
            );
        }
    }
    fn stage_done(&mut self, seed: u32, stage: &str, r: &StageResult) {
        eprintln!(
            "seed {seed} {stage:>6} done: {} after {} iterations, objective {:.6}, violation {:.2e} (solver's last {:.2e}), {:.1} s ({:.0}% in evaluations)",
            r.status,
            r.iterations,
            r.objective,
            r.violation,
            r.solver_violation,
            r.wall.as_secs_f64(),
            100.0 * r.eval.as_secs_f64() / r.wall.as_secs_f64().max(1e-9)
        );
    }
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let config = load(&args.config, &args.sets)?;
    let init = match &args.init {
        Some(p) => Some(solution::read_warm_start(p).map_err(anyhow::Error::msg)?),
        None => None,
    };
    let problem = config.problem()?;
    let layout_len = problem.layout().len();
    if !args.quiet {
        eprintln!(
            "gaitopt solve {}: {} unknowns ({} phases x {} segments x {} + {} durations), {} sub-steps, {} seeds",
            args.config.display(),
            layout_len,
            problem.phases.len(),
            problem.segments,
            problem.nx() + problem.nu(),
            problem.phases.len(),
            problem.substeps,
            config.seeds
        );
    }
    let mut quiet = gaitopt_solve::Quiet;
    let mut term = Terminal { every: 25 };
    let progress: &mut dyn Progress = if args.quiet { &mut quiet } else { &mut term };
    let outcome = if let Some(k) = args.only_seed {
        if k >= config.seeds {
            anyhow::bail!("--only-seed {k}: the config has seeds 0..{}", config.seeds);
        }
        gaitopt_solve::run::solve_seeds(&config, init.clone(), &[k], progress)?
    } else if args.jobs > 1 && config.seeds > 1 {
        parallel_seeds(&args, &config)?
    } else {
        gaitopt_solve::solve(&config, init.clone(), progress)?
    };
    let best = outcome.best();
    let z = if best.result.x.is_empty() {
        init.map(|w| w.x).unwrap_or_else(|| {
            let layout = problem.layout();
            gaitopt_transcription::guess::initial_guess(&problem, &layout)
        })
    } else {
        best.result.x.clone()
    };
    let mut nlp = gaitopt_transcription::GaitNlp::new(problem.clone(), z.clone())?;
    let doc = solution::document(&config, &mut nlp, &z, &outcome);
    let path = args.out.join("solution.json");
    solution::write_atomic(&path, &doc).with_context(|| format!("writing {}", path.display()))?;
    print_summary(&doc, &problem);
    println!("wrote {}", path.display());
    Ok(if best.converged {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

/// Runs every seed in its own worker process (`--only-seed K`), at most `--jobs` at a
/// time, and combines their results.
fn parallel_seeds(
    args: &Args,
    config: &gaitopt_solve::Config,
) -> anyhow::Result<gaitopt_solve::RunOutcome> {
    use std::process::{Command, Stdio};
    let t0 = std::time::Instant::now();
    let exe = std::env::current_exe().context("locating the gaitopt executable")?;
    let mut pending: Vec<u32> = (0..config.seeds).rev().collect();
    let mut running: Vec<(u32, std::process::Child)> = Vec::new();
    let mut results = Vec::new();
    while !pending.is_empty() || !running.is_empty() {
        while running.len() < args.jobs {
            let Some(k) = pending.pop() else { break };
            let dir = args.out.join("seeds").join(format!("seed-{k}"));
            std::fs::create_dir_all(&dir)?;
            let log = std::fs::File::create(dir.join("solve.log"))?;
            let mut cmd = Command::new(&exe);
            cmd.arg("solve")
                .arg(&args.config)
                .arg("--out")
                .arg(&dir)
                .arg("-q");
            cmd.arg("--only-seed").arg(k.to_string());
            let workers = args.jobs.min(config.seeds as usize).max(1);
            cmd.env(gaitopt_solve::WORKERS_ENV, workers.to_string());
            for set in &args.sets {
                cmd.arg("--set").arg(set);
            }
            if let Some(init) = &args.init {
                cmd.arg("--init").arg(init);
            }
            cmd.stdout(Stdio::from(log.try_clone()?))
                .stderr(Stdio::from(log));
            running.push((k, cmd.spawn().context("starting a seed worker")?));
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
        let mut i = 0;
        while i < running.len() {
            if let Some(status) = running[i].1.try_wait()? {
                let (k, _) = running.swap_remove(i);
                let dir = args.out.join("seeds").join(format!("seed-{k}"));
                let seed = gaitopt_solve::solution::read_seed_result(&dir.join("solution.json"), k);
                match seed {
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
                    Err(e) => eprintln!(
                        "seed {k} failed ({status}): {e}; see {}",
                        dir.join("solve.log").display()
                    ),
                }
            } else {
                i += 1;
            }
        }
    }
    if results.is_empty() {
        anyhow::bail!(
            "no seed produced a solution; see {}",
            args.out.join("seeds").display()
        );
    }
    results.sort_by_key(|s| s.seed);
    Ok(gaitopt_solve::run::summarize(config, results, t0.elapsed()))
}

fn print_summary(doc: &serde_json::Value, problem: &gaitopt_transcription::GaitProblem) {
    let units = problem.model.units();
    let s = &doc["summary"];
    let st = &doc["status"];
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let w_per_kg = |v: f64| units.power_to_w_per_kg(v);
    println!();
    println!("{:<28} {:>14} {:>14}", "quantity", "non-dim", "SI");
    println!(
        "{:<28} {:>14.5} {:>12.3} W/kg",
        "human cost rate",
        f(&s["human_cost_rate"]),
        w_per_kg(f(&s["human_cost_rate"]))
    );
    println!(
        "{:<28} {:>14.5} {:>12.3} W/kg",
        "prosthesis cost rate",
        f(&s["prosthesis_cost_rate"]),
        w_per_kg(f(&s["prosthesis_cost_rate"]))
    );
    println!(
        "{:<28} {:>14.5} {:>12.3} W/kg",
        "total cost rate",
        f(&s["total_cost_rate"]),
        w_per_kg(f(&s["total_cost_rate"]))
    );
    println!(
        "{:<28} {:>14.4} {:>12.3} s",
        "stride time",
        f(&s["stride_time"]),
        f(&s["stride_time"]) * units.time()
    );
    println!(
        "{:<28} {:>14.4} {:>12.3} m",
        "stride length",
        f(&s["stride_length"]),
        f(&s["stride_length"]) * units.length
    );
    if let Some(d) = s["duty_factor"].as_object() {
        for (leg, v) in d {
            println!("{:<28} {:>14.3}", format!("duty factor {leg}"), f(v));
        }
    }
    println!(
        "{:<28} {:>14.3}",
        "peak prosthesis torque",
        f(&s["prosthesis"]["peak_torque"])
    );
    println!(
        "{:<28} {:>14} ({} iterations, violation {:.2e}, {}/{} seeds reach the best, {:.1} s)",
        "solver status",
        st["solver_status"].as_str().unwrap_or("?"),
        st["iterations"],
        f(&st["constraint_violation"]),
        st["seeds_reaching_best"],
        st["seeds_tried"],
        f(&st["wall_seconds"])
    );
    println!("{:<28} {:>14}", "converged", st["converged"]);
}
