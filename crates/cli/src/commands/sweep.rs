//! `gaitopt sweep SWEEP.toml`: a grid of solves, each a `gaitopt solve` child process,
//! warm-started along continuation chains, then certified (beaten jobs re-solved from the
//! solutions that beat them), resumable and shardable. The format and the
//! outputs are in `configs/sweeps/README.md` and `docs/sweeps.md`.

use anyhow::Context;
use clap::Args as ClapArgs;
use gaitopt_sweep::certify::{short_list, AttemptEvent, Reason};
use gaitopt_sweep::{Counts, Job, Observer, Report, Row, RunOptions, Shard, Sweep};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `gaitopt sweep`.
#[derive(Debug, ClapArgs)]
pub struct Args {
    /// Sweep file (TOML), e.g. configs/sweeps/fig3a.toml.
    pub sweep: PathBuf,
    /// Output folder [default: results/<sweep file name>, with /shard-K for a shard].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker processes at once [default: the number of cores].
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only shard K of N (1-based): every N-th continuation chain.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Skip jobs whose solution.json exists and read their results back.
    #[arg(long)]
    pub resume: bool,
    /// Another sweep's output folder (repeatable): a job that is the same problem as one
    /// of its converged jobs, started the same way, is copied from it instead of solved.
    #[arg(long, value_name = "DIR")]
    pub reuse: Vec<PathBuf>,
    /// Check every job's config and list the jobs by chain, without solving.
    #[arg(long)]
    pub dry_run: bool,
    /// Skip the certification after the chains (the dominance check and repairs), whatever
    /// the sweep file's `certify` says.
    #[arg(long, conflicts_with = "certify_only")]
    pub no_certify: bool,
    /// Only certify the existing results of the output folder (--out): check every
    /// converged job against the others of its decision space and re-solve beaten ones;
    /// no chain job is run. Works on a merged folder too.
    #[arg(long)]
    pub certify_only: bool,
    /// No progress bar.
    #[arg(short, long)]
    pub quiet: bool,
}

/// The progress bar: jobs done, running, failed and an ETA; one line per finished job
/// (printed plainly when stderr is not a terminal, e.g. in a cluster's log file).
struct Bar {
    bar: ProgressBar,
    quiet: bool,
}

impl Bar {
    fn new(quiet: bool) -> Bar {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
        };
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:30} {pos}/{len} done, {msg}  [{elapsed_precise}, ETA {eta}]",
            )
            .expect("a valid template"),
        );
        Bar { bar, quiet }
    }

    fn message(&self, c: &Counts) {
        self.bar
            .set_message(format!("{} running, {} failed", c.running, c.failed));
    }

    fn line(&self, text: String) {
        if self.quiet {
            return;
        }
        if self.bar.is_hidden() {
            eprintln!("{text}");
        } else {
            self.bar.println(text);
        }
    }
}

impl Observer for Bar {
    fn planned(&mut self, c: &Counts) {
        self.bar.set_length(c.total as u64);
        self.bar.set_position(c.done as u64);
        self.bar.reset_eta();
        self.bar
            .enable_steady_tick(std::time::Duration::from_secs(1));
        self.message(c);
        if c.resumed > 0 {
            self.line(format!("resumed {} finished jobs", c.resumed));
        }
        if c.stale > 0 {
            self.line(format!(
                "rerunning {} jobs whose solution.json was made with a different config",
                c.stale
            ));
        }
    }
    fn started(&mut self, _job: &Job, _init: Option<&str>, c: &Counts) {
        self.message(c);
    }
    fn finished(&mut self, row: &Row, c: &Counts) {
        self.bar.set_position(c.done as u64);
        self.message(c);
        let secs = row
            .get("wall_seconds")
            .and_then(|v| v.as_f64())
            .unwrap_or(0.0);
        self.line(format!(
            "[{}/{}] {}: {} ({secs:.1} s)",
            c.done,
            c.total,
            row.job,
            row.status()
        ));
    }
    fn certify_round(&mut self, round: usize, attempts: usize) {
        self.line(format!("certify round {round}: {attempts} re-solves"));
    }
    fn attempt_finished(&mut self, a: &AttemptEvent) {
        let why = match a.reason {
            Reason::Beaten => "beaten by",
            Reason::Neighbour => "neighbour",
        };
        let cost = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.6}"));
        self.line(format!(
            "  {} from {} ({why}): {}, objective {} (was {}) ({:.1} s)",
            a.job,
            a.from,
            a.status,
            cost(a.objective),
            cost(a.previous),
            a.seconds
        ));
    }
}

/// Prints what certification did.
fn print_report(r: &Report, sweep: &Sweep) {
    println!(
        "certified {} of {} converged jobs; {} repaired{}; {} re-solves in {} rounds",
        r.certified,
        r.converged,
        r.repaired.len(),
        if r.repaired.is_empty() {
            String::new()
        } else {
            format!(" ({})", short_list(&r.repaired, 6))
        },
        r.attempts,
        r.rounds
    );
    if r.capped {
        println!(
            "the rounds cap stopped certification with re-solves left to try (certify_rounds = {})",
            sweep.certify.rounds
        );
    }
    if !r.beaten.is_empty() {
        let width = r.beaten.iter().map(|(j, _)| j.len()).max().unwrap_or(0);
        println!("{} jobs not certified (beaten by):", r.beaten.len());
        for (job, by) in &r.beaten {
            println!("  {job:<width$}  {by}");
        }
    }
}

/// Runs the command.
pub fn exec(args: Args) -> anyhow::Result<ExitCode> {
    let sweep = Sweep::load(&args.sweep)?;
    if args.dry_run {
        return dry_run(&sweep, args.shard);
    }
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args
            .sweep
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        let dir = PathBuf::from("results").join(stem);
        match args.shard {
            Some(s) => dir.join(format!("shard-{}", s.k)),
            None => dir,
        }
    });
    let workers = match args.jobs {
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, usize::from),
    };
    let program = std::env::current_exe().context("locating the gaitopt binary")?;
    if args.certify_only {
        if workers == 0 {
            anyhow::bail!("--jobs 0 is not allowed: at least one worker process");
        }
        let mut bar = Bar::new(args.quiet);
        let result =
            gaitopt_sweep::certify::certify_folder(&sweep, &program, &out, workers, &mut bar);
        bar.bar.finish_and_clear();
        let (summary, report) = result?;
        print_report(&report, &sweep);
        println!(
            "wrote {}",
            out.join(gaitopt_sweep::summary::CSV_FILE).display()
        );
        return Ok(if summary.failed().is_empty() {
            ExitCode::SUCCESS
        } else {
            ExitCode::from(2)
        });
    }
    let opts = RunOptions {
        program,
        out: out.clone(),
        workers,
        shard: args.shard,
        resume: args.resume,
        reuse: args.reuse.clone(),
        certify: !args.no_certify,
    };
    let mut bar = Bar::new(args.quiet);
    let outcome = gaitopt_sweep::run(&sweep, &opts, &mut bar);
    bar.bar.finish_and_clear();
    let outcome = outcome?;
    if outcome.counts.reused > 0 {
        println!(
            "copied {} jobs from --reuse folders (the same problem, started the same way)",
            outcome.counts.reused
        );
    }
    let failed = outcome.summary.failed();
    if !failed.is_empty() {
        let width = failed.iter().map(|(j, _)| j.len()).max().unwrap_or(0);
        println!(
            "{} of {} jobs did not converge:",
            failed.len(),
            outcome.counts.total
        );
        for (job, status) in &failed {
            println!("  {job:<width$}  {status}");
        }
    } else if outcome.counts.total == 0 {
        println!("no jobs in this shard");
    } else if !args.quiet {
        println!("all {} jobs converged", outcome.counts.total);
    }
    if let Some(report) = &outcome.certification {
        print_report(report, &sweep);
    }
    println!(
        "wrote {}",
        out.join(gaitopt_sweep::summary::CSV_FILE).display()
    );
    Ok(if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

/// Prints the jobs chain by chain, with the first job's command line options.
fn dry_run(sweep: &Sweep, shard: Option<Shard>) -> anyhow::Result<ExitCode> {
    let plan = gaitopt_sweep::plan(sweep, shard)?;
    let n: usize = plan.chains.iter().map(Vec::len).sum();
    println!(
        "{} jobs in {} chains{} (of {} jobs), continuation along {}; every config checked",
        n,
        plan.chains.len(),
        shard.map(|s| format!(" in shard {s}")).unwrap_or_default(),
        plan.jobs.len(),
        sweep.continuation.as_deref().unwrap_or("nothing"),
    );
    for (c, chain) in plan.chains.iter().enumerate() {
        let names: Vec<&str> = chain.iter().map(|&i| plan.jobs[i].name.as_str()).collect();
        println!("chain {}: {}", c + 1, names.join(" -> "));
    }
    if let Some(job) = plan.chains.first().and_then(|c| c.first()) {
        println!(
            "first job: gaitopt solve {} --set {}",
            sweep.base.display(),
            plan.jobs[*job].sets.join(" --set ")
        );
    }
    Ok(ExitCode::SUCCESS)
}
