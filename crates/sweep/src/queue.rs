//! One queue of worker processes for the jobs of several sweeps (`gaitopt sweep A.toml
//! B.toml ... --out-root DIR`). A sweep run alone ([`crate::run()`]) is the queue of one
//! sweep, and a certification alone ([`crate::certify::Certifier::run`]) the queue of one
//! certification: every child process of `gaitopt sweep` is started here.
//!
//! **Ready jobs.** A job is ready when the job before it in its continuation chain (in its
//! own sweep) has ended, or at once for a chain's first job, unless the sweep's chains
//! start from each other (`heads_along`): then a chain's first job waits for its parent
//! chain's first job. It warm-starts from the job it waited for when that converged, else
//! from the nearest converged job before that one (a failed job does not cut the chain's
//! homotopy), and starts cold only when there is none. Jobs
//! resumed from an earlier run (`--resume`) count as ended. At most `workers` children run
//! at once; whenever one ends, the ready task with the highest rank starts: the estimated
//! work left on its path, so that long chains and long jobs start early and none is left
//! alone at the end. For a chain job, the rank is
//! the sum of the weights of the jobs of its chain from it to the chain's end that are
//! still to run, a job weighing its `seeds` times [`COLD_WEIGHT`] when it starts cold (a
//! chain's first job without a parent chain) and its `seeds` when it is warm-started, each
//! times its RK4 sub-steps over the default 4 (rounded up: an iteration's cost), a
//! chain's first job also carrying the work of every chain below it; for a certification
//! re-solve (warm-started), its job's `seeds` times the rounds its certification may still
//! take (`certify_rounds` minus the rounds started, plus one). A chain job of a sweep that
//! certifies with re-solves also carries its weight as a re-solve times `certify_rounds`
//! plus one: the sweep's certification waits for its last chain job, so that job ranks
//! above the re-solves of any round with as many rounds left (in the all.sh run at eeb4348,
//! Fig. S3's force-squared lambda 0.9, one warm job and the last of its chain, was ready
//! for 20 minutes while Fig. 3A's and Fig. 4A's re-solves ran, and Fig. S3's
//! certification waited with it). Ties go to the sweep listed first, then to the earlier
//! chain (grid order), then to the earlier re-solve.
//!
//! **Copies.** A job is copied instead of solved when a converged job is the same problem
//! (equal resolved configs, the model by file name) started the same way (both cold, or
//! warm-started from solutions with equal decision vectors): first from the `--reuse`
//! folders, as [`crate::reuse`] says, then from the jobs of the sweeps listed before its
//! own, in list order and, within a sweep, by job name (the order in which running the
//! sweeps one after another with `--reuse` of the earlier ones would look). Such a job
//! waits for that other job to end (not for its sweep), and is solved when it did not
//! converge or started another way. The copy is of the other job's chain solution
//! (`attempts/original` once that sweep's certification has replaced it): what solving
//! the job again would give. A `--reuse` folder that is another listed sweep's output
//! folder is left out (its jobs are found as listed jobs).
//!
//! **Certification.** When every job of a sweep has ended, its certification starts
//! ([`crate::certify`]): each round's re-solves go into the same queue, so they run beside
//! other sweeps' jobs; the round's results are applied, in planned order, when its last
//! re-solve has ended, and the next round is planned as before. Each round is planned
//! against the converged solutions of the other sweeps too, when they share a decision
//! space ([`crate::certify::family`]), and a sweep whose certification has ended plans
//! another round whenever such a sweep's solutions change (its chains end, or one of its
//! rounds keeps a re-solve): a job beaten by another sweep's solution is re-solved from it.
//!
//! **Sharing.** A child is told (`GAITOPT_WORKERS`) how many processes share the machine:
//! the number of chains of all sweeps with jobs still to run plus the re-solves of the
//! current rounds, at most `workers`, at least 1.
//!
//! Each sweep writes its own summary after every job of it, exactly as alone. A job that
//! fails is a row; the next job of its chain starts from the last converged job before
//! it (cold when there is none), and nothing else changes. A
//! summary that cannot be written stops the queue: no further task starts, the running
//! ones are waited for and the error is returned.

use crate::certify::{families, Certifier, Others, Progress, Report};
use crate::grid::{Job, Shard};
use crate::recorded::problem_key;
use crate::reuse::{chain_solution_dir, decision_vector, start_of_candidate, Reuse};
use crate::run::{
    plan, resumed_row, reuse_job, solve_into, Counts, Observer, Outcome, Plan, Resumed, RunError,
    SOLUTION_FILE,
};
use crate::spec::{CertifySettings, Sweep};
use crate::summary::{error_row, JobFacts, Row, Summary, SummaryError};
use serde_json::Value;
use std::cmp::Reverse;
use std::path::{Component, Path, PathBuf};
use std::sync::mpsc;
use std::time::Instant;

mod core;

/// How many warm-started jobs a cold one counts for in a task's rank (see the module doc):
/// in the all.sh run of `docs/results.md`, a cold job took 3 to 38 times as long as the
/// median warm-started job of its sweep.
pub const COLD_WEIGHT: usize = 10;

/// The work of one job in seed-solves of the default problem: the seeds it refines (every
/// seed is refined, warm-started or not; at least 1), what `gaitopt solve` refines with one
/// `--init` file when it is `warm`-started (`strategy.init_seeds` when given) and without one
/// otherwise, times what one of its iterations costs against the default problem's: its RK4
/// sub-steps over the default 4, rounded up. An iteration's evaluations and Hessian grow
/// with the sub-steps: in the all.sh run at 874f567 the passive K = 1.0 job (25 sub-steps,
/// `substeps = "auto"`) took 0.95 s per iteration against 0.2 s for the default problem's
/// cold searches, so that chain of 4 jobs ran last and alone.
fn weight(problem: &Value, warm: bool) -> usize {
    let Ok(config) = serde_json::from_value::<gaitopt_solve::Config>(problem.clone()) else {
        return 1;
    };
    let seeds = gaitopt_solve::search::refined_count(&config, usize::from(warm)) as usize;
    // "auto" needs the model; a config whose model cannot be read weighs as the default
    let substeps = config
        .problem()
        .map_or(gaitopt_solve::config::DEFAULT_SUBSTEPS, |p| p.substeps);
    seeds.max(1)
        * substeps
            .div_ceil(gaitopt_solve::config::DEFAULT_SUBSTEPS)
            .max(1)
}

/// One sweep of a queue and where it goes.
#[derive(Clone, Debug)]
pub struct Listed<'a> {
    /// The sweep.
    pub sweep: &'a Sweep,
    /// Its output folder.
    pub out: PathBuf,
    /// Run only this shard's chains.
    pub shard: Option<Shard>,
    /// Skip jobs whose `solution.json` exists, reading their results back.
    pub resume: bool,
    /// Finished sweeps' output folders whose converged jobs stand in for this sweep's jobs
    /// ([`crate::reuse`]).
    pub reuse: Vec<PathBuf>,
    /// Certify the front after the chains when the sweep file's `certify` is on too.
    pub certify: bool,
}

/// Sweeps run from one pool of worker processes.
#[derive(Clone, Debug)]
pub struct Queue<'a> {
    /// The `gaitopt` binary that runs `solve`.
    pub program: PathBuf,
    /// Worker processes at once.
    pub workers: usize,
    /// The sweeps, in priority order (see the module doc).
    pub sweeps: Vec<Listed<'a>>,
}

/// How busy a queue kept its worker slots.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stats {
    /// Worker slots (`workers`).
    pub workers: usize,
    /// Wall time from the first task to the end, seconds.
    pub wall_seconds: f64,
    /// Sum of the wall times of the child processes (chain jobs and re-solves; copies
    /// take none), seconds.
    pub busy_seconds: f64,
    /// Child processes run.
    pub processes: usize,
    /// Most child processes running at one time.
    pub most_at_once: usize,
}

impl Stats {
    /// `busy_seconds / (workers * wall_seconds)`: the share of the slots' time spent in
    /// child processes (0 for an empty run).
    pub fn busy_fraction(&self) -> f64 {
        if self.workers == 0 || self.wall_seconds <= 0.0 {
            0.0
        } else {
            self.busy_seconds / (self.workers as f64 * self.wall_seconds)
        }
    }
}

/// How a job starts, as far as copying is concerned.
#[derive(Clone, Debug, PartialEq)]
enum Start {
    /// From the built-in guess.
    Cold,
    /// From a solution with this decision vector.
    Warm(Vec<f64>),
    /// From a solution whose decision vector cannot be read: never copied, never a copy's
    /// source.
    Unreadable,
}

/// Where a job is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Finished by an earlier run.
    Resumed,
    /// Waiting for the job before it in its chain.
    Blocked,
    /// Its start is known; waiting for a job of an earlier sweep that may be its copy.
    Waiting,
    /// To be solved, in the ready list.
    Ready,
    /// Being solved.
    Running,
    /// Ended (solved or copied) in this run.
    Done,
}

struct Node {
    /// Index into the sweep's jobs.
    job: usize,
    /// Its chain (index into `Unit::chains`) and position there.
    chain: usize,
    pos: usize,
    phase: Phase,
    /// Whether it converged (once resumed or done).
    converged: bool,
    /// The job it warm-starts from (once begun).
    init: Option<String>,
    /// How it starts (once begun, when it may be copied or be copied from; for a resumed
    /// source, read back at the start).
    start: Option<Start>,
    /// Whether a job of a later sweep may be copied from it (once resumed or done).
    usable: bool,
    /// The listed jobs (unit, node) of earlier sweeps that are the same problem, in the
    /// order they are tried, and the next one to try.
    sources: Vec<(usize, usize)>,
    next_source: usize,
    /// Whether the `--reuse` folders were searched.
    looked: bool,
    /// Jobs of later sweeps waiting for this one.
    waiters: Vec<(usize, usize)>,
    /// Whether a job of a later sweep is the same problem.
    wanted: bool,
    /// Estimated work of its chain from it to the end (see the module doc).
    rank: usize,
}

/// One sweep (or certification) in the queue.
struct Unit<'a> {
    sweep: &'a Sweep,
    out: &'a Path,
    jobs: &'a [Job],
    problems: &'a [Value],
    /// The problem families of its jobs ([`crate::certify::family`]): units that share one may beat each
    /// other's jobs.
    families: Vec<Value>,
    settings: CertifySettings,
    /// Whether to certify after the chains.
    certify: bool,
    summary: Summary,
    counts: Counts,
    reuse: Reuse,
    nodes: Vec<Node>,
    /// Node ids of each chain, in order.
    chains: Vec<Vec<usize>>,
    /// Each chain's parent chain, whose first job its first job starts from
    /// (`heads_along`), and each chain's children.
    parents: Vec<Option<usize>>,
    children: Vec<Vec<usize>>,
    /// Jobs of each chain still to end.
    chain_left: Vec<usize>,
    /// Jobs still to end.
    left: usize,
    /// Chains with jobs still to end.
    live: usize,
    /// Whether the chains are over (certification started or skipped).
    chains_over: bool,
    progress: Option<Progress>,
    report: Option<Report>,
    done: bool,
}

impl<'a> Unit<'a> {
    /// A listed sweep's unit: its output folder made, resumed jobs read back, its first
    /// summary written (as a sweep alone does before any job).
    fn listed(l: &'a Listed<'a>, plan: &'a Plan) -> Result<Unit<'a>, RunError> {
        let (sweep, out) = (l.sweep, l.out.as_path());
        std::fs::create_dir_all(out).map_err(|source| RunError::Io {
            path: out.display().to_string(),
            source,
        })?;
        let mut summary = Summary {
            sweep: Some(sweep.file.display().to_string()),
            shard: l.shard.map(|s| s.to_string()),
            varied: sweep.varied_keys(),
            jobs: plan.jobs.iter().map(|j| j.name.clone()).collect(),
            ..Summary::default()
        };
        let mut counts = Counts::default();
        let mut nodes: Vec<Node> = Vec::new();
        let mut chains = Vec::new();
        let mut chain_left = Vec::new();
        let mut live = 0;
        // every chain job gates its sweep's certification, which starts when the last one
        // has ended: it ranks above a re-solve of as many rounds left (see the module doc)
        let rounds = sweep.certify.rounds;
        let gate = if l.certify && sweep.certify.enabled && rounds > 0 {
            rounds + 1
        } else {
            0
        };
        for (c, chain) in plan.chains.iter().enumerate() {
            let mut ids = Vec::new();
            for (pos, &i) in chain.iter().enumerate() {
                let job = &plan.jobs[i];
                let resumed = if l.resume {
                    match resumed_row(job, &out.join(&job.name), &plan.problems[i]) {
                        Resumed::Row(row) => Some(row),
                        Resumed::Stale => {
                            counts.stale += 1;
                            None
                        }
                        Resumed::Missing => None,
                    }
                } else {
                    None
                };
                counts.total += 1;
                let mut phase = Phase::Blocked;
                let mut converged = false;
                if let Some(row) = resumed {
                    counts.done += 1;
                    counts.resumed += 1;
                    counts.failed += usize::from(!row.converged());
                    converged = row.converged();
                    phase = Phase::Resumed;
                    summary.dirs.insert(job.name.clone(), job.name.clone());
                    summary.insert(row);
                }
                ids.push(nodes.len());
                nodes.push(Node {
                    job: i,
                    chain: c,
                    pos,
                    phase,
                    converged,
                    init: None,
                    start: None,
                    usable: false,
                    sources: Vec::new(),
                    next_source: 0,
                    looked: false,
                    waiters: Vec::new(),
                    wanted: false,
                    rank: 0,
                });
            }
            let (mut left, mut work) = (0, 0);
            for &id in ids.iter().rev() {
                let node = &mut nodes[id];
                let warm = weight(&plan.problems[node.job], true);
                if node.phase != Phase::Resumed {
                    left += 1;
                    let head = node.pos == 0 && plan.parents[c].is_none();
                    work += if head {
                        COLD_WEIGHT * weight(&plan.problems[node.job], false)
                    } else {
                        warm
                    };
                }
                node.rank = work + gate * warm;
            }
            live += usize::from(left > 0);
            chain_left.push(left);
            chains.push(ids);
        }
        // a chain's first job also gates the chains below it: each chain's own work counts
        // on the first job of every chain above it
        let mut children = vec![Vec::new(); chains.len()];
        let own: Vec<usize> = chains.iter().map(|ids| nodes[ids[0]].rank).collect();
        for (c, &work) in own.iter().enumerate() {
            if let Some(p) = plan.parents[c] {
                children[p].push(c);
            }
            let mut above = plan.parents[c];
            while let Some(p) = above {
                nodes[chains[p][0]].rank += work;
                above = plan.parents[p];
            }
        }
        summary.write(out)?;
        Ok(Unit {
            sweep,
            out,
            jobs: &plan.jobs,
            problems: &plan.problems,
            families: families(&plan.problems),
            settings: sweep.certify,
            certify: l.certify && sweep.certify.enabled,
            summary,
            counts,
            reuse: Reuse::default(),
            nodes,
            chains,
            parents: plan.parents.clone(),
            children,
            left: chain_left.iter().sum(),
            chain_left,
            live,
            chains_over: false,
            progress: None,
            report: None,
            done: false,
        })
    }
}

/// A task of the ready list or running.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Task {
    /// A chain job.
    Chain { unit: usize, node: usize },
    /// Re-solve `k` of a certification's current round, ranked `rank`.
    Resolve { unit: usize, k: usize, rank: usize },
}

/// A child process to run, with everything it needs.
struct Work<'a> {
    sweep: &'a Sweep,
    program: &'a Path,
    job: Job,
    init: Option<(String, PathBuf)>,
    sharing: usize,
    dir: PathBuf,
}

impl Work<'_> {
    fn run(&self) -> Row {
        let solve = || {
            solve_into(
                self.sweep,
                self.program,
                &self.job,
                self.init.as_ref().map(|(n, p)| (n.as_str(), p.as_path())),
                self.sharing,
                &self.dir,
            )
        };
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(solve)).unwrap_or_else(|_| {
            let facts = JobFacts {
                job: &self.job.name,
                values: &self.job.values,
                init: self.init.as_ref().map(|(n, _)| n.as_str()),
                ..JobFacts::default()
            };
            error_row(&facts, "the worker thread running this job panicked")
        })
    }
}

/// A task that ended.
struct Ended {
    task: Task,
    row: Row,
    seconds: f64,
}

/// The scheduler: every unit's state, the ready list and the running count.
struct Core<'a, 'o> {
    units: Vec<Unit<'a>>,
    program: &'a Path,
    workers: usize,
    ready: Vec<Task>,
    running: usize,
    /// The first summary that could not be written, and its unit.
    failure: Option<(usize, SummaryError)>,
    observer: &'o mut dyn Observer,
    stats: Stats,
}

/// Runs the sweeps of `queue` from one pool of `queue.workers` worker processes (see the
/// module doc); each sweep's outcome in list order, and how busy the pool was. Every job's
/// config of every sweep is loaded first, so a bad one stops the queue before any work
/// starts. Errors of a queue of several sweeps name the sweep ([`RunError::InSweep`]).
pub fn run_queue(
    queue: &Queue,
    observer: &mut dyn Observer,
) -> Result<(Vec<Outcome>, Stats), RunError> {
    if queue.workers == 0 {
        return Err(RunError::NoWorkers);
    }
    let several = queue.sweeps.len() > 1;
    let in_sweep = |l: &Listed, e: RunError| {
        if several {
            RunError::InSweep {
                sweep: l.sweep.file.display().to_string(),
                source: Box::new(e),
            }
        } else {
            e
        }
    };
    let plans = queue
        .sweeps
        .iter()
        .map(|l| plan(l.sweep, l.shard).map_err(|e| in_sweep(l, e.into())))
        .collect::<Result<Vec<Plan>, RunError>>()?;
    for (i, a) in queue.sweeps.iter().enumerate() {
        if let Some(b) = queue.sweeps[..i].iter().find(|b| same_dir(&a.out, &b.out)) {
            return Err(RunError::SameFolder {
                first: b.sweep.file.display().to_string(),
                second: a.sweep.file.display().to_string(),
                out: a.out.display().to_string(),
            });
        }
    }
    let mut units = Vec::with_capacity(plans.len());
    for (l, p) in queue.sweeps.iter().zip(&plans) {
        units.push(Unit::listed(l, p).map_err(|e| in_sweep(l, e))?);
    }
    let mut total = Counts::default();
    for u in &units {
        total.add(&u.counts);
    }
    observer.planned(&total);
    for (u, l) in units.iter_mut().zip(&queue.sweeps) {
        let dirs: Vec<PathBuf> = l
            .reuse
            .iter()
            .filter(|d| {
                !queue
                    .sweeps
                    .iter()
                    .any(|o| !std::ptr::eq(o, l) && same_dir(d, &o.out))
            })
            .cloned()
            .collect();
        u.reuse = Reuse::load(&dirs);
    }
    link_sources(&mut units);

    let mut core = Core {
        units,
        program: &queue.program,
        workers: queue.workers,
        ready: Vec::new(),
        running: 0,
        failure: None,
        observer,
        stats: Stats {
            workers: queue.workers,
            ..Stats::default()
        },
    };
    let t0 = Instant::now();
    core.begin_all();
    core.drive();
    core.stats.wall_seconds = t0.elapsed().as_secs_f64();
    if let Some((u, e)) = core.failure {
        return Err(in_sweep(&queue.sweeps[u], e.into()));
    }
    let stats = core.stats;
    let outcomes = core
        .units
        .into_iter()
        .map(|u| Outcome {
            summary: u.summary,
            counts: u.counts,
            certification: u.report,
        })
        .collect();
    Ok((outcomes, stats))
}

/// Runs a certification alone: its re-solves over its own `workers` processes.
pub(crate) fn certify_alone(
    c: &Certifier,
    summary: &mut Summary,
    observer: &mut dyn Observer,
) -> Result<Report, SummaryError> {
    let unit = Unit {
        sweep: c.sweep,
        out: c.out,
        jobs: c.jobs,
        problems: c.problems,
        families: families(c.problems),
        settings: c.settings,
        certify: true,
        summary: std::mem::take(summary),
        counts: Counts::default(),
        reuse: Reuse::default(),
        nodes: Vec::new(),
        chains: Vec::new(),
        parents: Vec::new(),
        children: Vec::new(),
        chain_left: Vec::new(),
        left: 0,
        live: 0,
        chains_over: false,
        progress: None,
        report: None,
        done: false,
    };
    let mut core = Core {
        units: vec![unit],
        program: c.program,
        workers: c.workers.max(1),
        ready: Vec::new(),
        running: 0,
        failure: None,
        observer,
        stats: Stats::default(),
    };
    core.begin_all();
    core.drive();
    let unit = core.units.pop().expect("one unit");
    *summary = unit.summary;
    match core.failure {
        Some((_, e)) => Err(e),
        None => Ok(unit.report.unwrap_or_default()),
    }
}

/// Gives every job the jobs of earlier sweeps that are the same problem (its possible
/// sources, in the order they are tried), and reads back the start of resumed ones.
fn link_sources(units: &mut [Unit]) {
    let keys: Vec<Vec<Value>> = units
        .iter()
        .map(|u| {
            u.nodes
                .iter()
                .map(|n| problem_key(&u.problems[n.job]))
                .collect()
        })
        .collect();
    for k in 1..units.len() {
        for n in 0..units[k].nodes.len() {
            if units[k].nodes[n].phase == Phase::Resumed {
                continue;
            }
            let mut sources = Vec::new();
            for (j, unit) in units[..k].iter().enumerate() {
                let mut same: Vec<usize> = (0..unit.nodes.len())
                    .filter(|&m| keys[j][m] == keys[k][n])
                    .collect();
                same.sort_by(|a, b| {
                    let name = |m: &usize| &unit.jobs[unit.nodes[*m].job].name;
                    name(a).cmp(name(b))
                });
                sources.extend(same.into_iter().map(|m| (j, m)));
            }
            for &(j, m) in &sources {
                units[j].nodes[m].wanted = true;
            }
            units[k].nodes[n].sources = sources;
        }
    }
    for unit in units.iter_mut() {
        for node in &mut unit.nodes {
            if node.wanted && node.phase == Phase::Resumed {
                let dir = unit.out.join(&unit.jobs[node.job].name);
                if let Some(start) = start_of_candidate(unit.out, &dir) {
                    node.usable = true;
                    node.start = Some(start.map_or(Start::Cold, Start::Warm));
                }
            }
        }
    }
}

/// Whether two output folders are the same (lexically, after making them absolute, or as
/// the file system resolves them when both exist).
fn same_dir(a: &Path, b: &Path) -> bool {
    if let (Ok(x), Ok(y)) = (a.canonicalize(), b.canonicalize()) {
        return x == y;
    }
    let normal = |p: &Path| {
        let p = if p.is_absolute() {
            p.to_path_buf()
        } else {
            std::env::current_dir().unwrap_or_default().join(p)
        };
        let mut out = PathBuf::new();
        for c in p.components() {
            match c {
                Component::CurDir => {}
                Component::ParentDir => {
                    out.pop();
                }
                other => out.push(other),
            }
        }
        out
    };
    normal(a) == normal(b)
}

#[cfg(test)]
mod tests;
