//! Fronts that certify themselves: after a sweep's chains, every converged job is checked
//! against every other converged job of its decision space, and a job that another
//! solution beats under its own weights is re-solved from that solution.
//!
//! **Dominance.** Job i, with weights `(w_h, w_p)` (its `summary.objective_weights`:
//! `(lambda, 1 - lambda)` for a robotic prosthesis, `(1, 0)` for a passive one or a
//! non-amputee) and objective `J_i` (its `summary.total_cost_rate`), is *beaten* by job
//! j when `w_h h_j + w_p p_j < J_i - margin |J_i|`, where `h_j`, `p_j` are j's
//! `human_cost_rate` and `prosthesis_cost_rate`. The relative margin (default
//! [`DEFAULT_MARGIN`], `certify_margin` in the sweep file) keeps rounding in the
//! reported costs from triggering repairs.
//!
//! **Decision space.** Two jobs are compared when their resolved configs (the
//! `problem` their `solution.json` records) are equal apart from `lambda` and the
//! settings that change how a problem is solved but not the problem: `seeds`, `solver`,
//! `strategy` (the model is compared by file name, as `--resume` does). A symmetric
//! solution is feasible for the problem without the symmetry constraint, so a symmetric
//! job may also beat a free one whose config is equal apart from `symmetry`,
//! `symmetry_angle` and `symmetry_rate` besides those; never the other way round. In the
//! same way an impedance prosthesis's solution (`prosthesis.kind = "impedance"`) may beat
//! the robotic job whose config is equal apart from `prosthesis.kind` and
//! `prosthesis.impedance`: its torque is one the ideal motor can apply.
//!
//! **Sub-steps.** A refined solution (solved again with finer RK4 sub-steps after it
//! failed `verify`'s integration checks) meets an unrefined one at the sub-steps both
//! were solved with ([`beats`]), a refined job is re-solved from a refined solution at the
//! refined sub-steps (`strategy.inherit_refinement`), and a solution of other sub-steps
//! counts against a job's mark only until a re-solve from it has converged ([`refuted`]).
//!
//! **Across sweeps.** In a queue of several sweeps ([`crate::queue`]), a sweep's jobs are
//! checked against the other sweeps' converged solutions as well (named
//! `<folder>/<job>`, the other sweep's output folder name): Fig. 3A's free front, Fig.
//! 4A's mass-1.0 chain and Fig. 4B's 1.3 m/s chain are one problem, and each sweep's
//! search finds points the others miss. A sweep whose certification has ended is checked
//! again whenever another sweep's solutions change (its chains end, or a round keeps a
//! re-solve), with the rounds cap counted afresh; the summary's `certify.against` lists
//! the folders it was checked against.
//! A sweep certified alone (`gaitopt sweep A.toml`, `--certify-only`, `gaitopt merge`)
//! is checked against its own jobs only.
//!
//! **Repair.** A beaten job is re-solved with its own config from the solution that
//! beats it most and that it has not yet been tried from (`gaitopt solve ... --init
//! <j>/solution.json`, as the chains warm-start). In sweeps that vary a numeric key
//! besides the continuation key (`prosthesis.mass_factor`, `speed`), every job is also
//! tried from the solutions of its neighbours along that key (the adjacent values in
//! its list, every other value equal): other problems, so only extra starts; not from the
//! one its current solution was started from while that is unchanged (a chain head of
//! `heads_along`: the re-solve would repeat its own solve). Every job
//! is tried in the same way from its neighbours along the continuation key unless the two
//! are one branch already (one started from the other's current solution): across a
//! `split_at` cut, and next to a job that a re-solve moved, so that a better branch
//! spreads along the front one job per round. Each
//! re-solve goes into `DIR/<job>/attempts/<n>/` (`solution.json`, `solve.log`,
//! `command.txt`, `job.json`) and is never deleted. Each re-solve is told the job's current
//! objective (`--set strategy.stop_above=J`, when the job converged): a seed whose
//! intermediate stage ends above it by more than `strategy.stop_margin` stops there
//! (`Stopped_Above_Target`), as it could not be kept. The job keeps the better of its
//! current and new solutions: a re-solve is kept when it converged and its objective is
//! lower by more than the margin (or the current one did not converge). Within the
//! margin the two are the same point as far as the summary can tell: keeping such a
//! re-solve would count as a move and send its neighbours another round of starts (in
//! all.sh at da2c75f, 65 of Fig. 4A's 121 kept re-solves were lower by less than
//! `1e-4 |J|`, each one widening the next round). Keeping one copies its files into
//! `DIR/<job>/` (the folder every other tool reads); the first time, the chain's own
//! solution is copied to `DIR/<job>/attempts/original/` first. `DIR/<job>/certify.json`
//! records every attempt (round, reason, start, status, objectives, kept) and which is
//! current. Rounds repeat until no job is beaten by a solution it has not been tried
//! from and no neighbour start is untried, at most `certify_rounds` (default
//! [`DEFAULT_ROUNDS`]) rounds; the report says when the cap stopped it. Neighbour starts
//! are planned only in the first `certify_explore_rounds` rounds (default: every round):
//! they are a search, and in a speed or mass sweep each round of them moves some jobs,
//! whose new solutions are new starts for their neighbours (Fig. 4B: a third of 50-70
//! starts per round, for as many rounds as were run). After those rounds, a round
//! re-solves beaten jobs and, with `certify_follow_margin`, tries each job from the
//! solution of a neighbour along the other numeric keys that a kept re-solve lowered by
//! more than that fraction, once per solution (no dominance check can see what a moved
//! solution offers another mass or speed); these
//! rounds end: each kept re-solve lowers a job's objective by more than the margin. The
//! rounds count across runs: a resumed sweep or `--certify-only` numbers its rounds on
//! from the last one its jobs' `certify.json` record, so an ended exploration is not run
//! again (a larger `certify_explore_rounds` asks for more), and the cap counts afresh.
//!
//! **Marks.** The summary gains the columns [`CERTIFY_COLUMNS`]: `certified` (converged
//! and beaten by no converged solution of its decision space in this summary or in the
//! other sweeps of its queue),
//! `repairs` (re-solves kept), `attempts` (re-solves tried) and `repaired_from` (the job
//! whose solution started the current one, when it was repaired). A shard certifies
//! within its own jobs; `gaitopt merge` recomputes `certified` across the merged jobs
//! ([`recheck`], without solving) and `gaitopt sweep --certify-only` repairs an existing
//! folder.

use crate::grid::Job;
use crate::recorded::read_solution;
use crate::run::{Observer, COMMAND_FILE, JOB_FILE, LOG_FILE, SOLUTION_FILE};
use crate::spec::{CertifySettings, Sweep};
use crate::summary::{row_of_solution, write_atomic, JobFacts, Row, Summary, SummaryError};
pub use gaitopt_results::certify::{
    Attempt, CertifyRecord, Reason, ATTEMPTS_DIR, CERTIFY_FILE, CERTIFY_FORMAT, ORIGINAL_DIR,
};
use gaitopt_results::SolutionFile;
use gaitopt_solve::config::{problem_without, SOLVE_KEYS};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

mod dominance;
mod neighbours;
mod plan;
use plan::Starts;
mod others;
pub use dominance::{beaten_by, beats, decision_space, families, family, refuted, Point};
pub(crate) use others::Others;
mod mark;
pub use mark::recheck;
use mark::{job_dir, mark, points};

/// Default relative margin of the dominance check: a solution beats job i only when its
/// objective under i's weights is lower than `J_i` by more than `1e-4 |J_i|` (the costs
/// in a summary have about 6 significant digits).
pub const DEFAULT_MARGIN: f64 = 1e-4;
/// Default cap on the rounds of re-solves.
pub const DEFAULT_ROUNDS: usize = 5;
/// The columns certification adds to a summary, after every other column.
pub const CERTIFY_COLUMNS: [&str; 4] = ["certified", "repairs", "attempts", "repaired_from"];

/// Relative difference below which two cost rates are those of the same solution.
const SAME_COSTS: f64 = 1e-12;
/// Config keys of the symmetry constraint.
const SYMMETRY_KEYS: [&str; 3] = ["symmetry", "symmetry_angle", "symmetry_rate"];
/// Varied keys that are never neighbours: they change the problem size or only the solve.
const NOT_NEIGHBOURS: [&str; 5] = ["segments", "model", "seeds", "symmetry", "lambda"];

/// Whether `record`'s job was tried from `from`'s solution with these costs (equal to
/// [`SAME_COSTS`] relative: JSON readers may differ in the last bit).
fn tried(record: &CertifyRecord, from: &str, costs: (f64, f64)) -> bool {
    attempts_from(record, from, costs).next().is_some()
}

/// The attempts of `record` started from `from`'s solution with these costs.
fn attempts_from<'a>(
    record: &'a CertifyRecord,
    from: &'a str,
    costs: (f64, f64),
) -> impl Iterator<Item = &'a Attempt> {
    let same = |a: f64, b: f64| (a - b).abs() <= SAME_COSTS * a.abs().max(b.abs());
    record.attempts.iter().filter(move |a| {
        a.from == from && same(a.from_costs.0, costs.0) && same(a.from_costs.1, costs.1)
    })
}

/// A re-solve that ended, for progress output.
#[derive(Clone, Debug)]
pub struct AttemptEvent {
    /// The job re-solved.
    pub job: String,
    /// The job whose solution started it.
    pub from: String,
    /// Why.
    pub reason: Reason,
    /// Status word of the re-solve.
    pub status: String,
    /// Its objective, when it has a solution.
    pub objective: Option<f64>,
    /// The job's objective before it.
    pub previous: Option<f64>,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// What a certification did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Rounds of re-solves run.
    pub rounds: usize,
    /// Whether the rounds cap stopped it with re-solves still to try.
    pub capped: bool,
    /// Re-solves run.
    pub attempts: usize,
    /// Jobs whose solution a re-solve replaced in this run.
    pub repaired: Vec<String>,
    /// Converged jobs checked.
    pub converged: usize,
    /// Converged jobs that nothing beats.
    pub certified: usize,
    /// Converged jobs still beaten, with the job that beats each most.
    pub beaten: Vec<(String, String)>,
}

/// Certification of one output folder: what it needs to re-solve jobs.
pub struct Certifier<'a> {
    /// The sweep (base config of the re-solves).
    pub sweep: &'a Sweep,
    /// The `gaitopt` binary.
    pub program: &'a Path,
    /// The folder of the summary (job folders are found through its `dirs`).
    pub out: &'a Path,
    /// Worker processes at once.
    pub workers: usize,
    /// Rounds cap and margin.
    pub settings: CertifySettings,
    /// Every job of the sweep.
    pub jobs: &'a [Job],
    /// Each job's resolved config.
    pub problems: &'a [Value],
}

/// One re-solve to run.
struct Planned {
    job: usize,
    dir: PathBuf,
    number: usize,
    reason: Reason,
    from: String,
    from_file: PathBuf,
    from_costs: (f64, f64),
    /// The job's objective when the re-solve was planned (converged only): the re-solve,
    /// kept only below it, is told to stop a seed that cannot get there
    /// (`strategy.stop_above`).
    target: Option<f64>,
    /// Whether the job's solution and the start were both refined: the re-solve then runs
    /// at the refined sub-steps from the start (`strategy.inherit_refinement`), where the
    /// start's advantage was measured.
    refined: bool,
}

/// A certification under way: its rounds so far and the re-solves of the current one.
#[derive(Default)]
pub(crate) struct Progress {
    /// Rounds started.
    pub(crate) rounds: usize,
    /// Rounds started before its last opening: 0, or the rounds when another sweep's
    /// change opened it again ([`Progress::reopen`]); the rounds cap counts from here.
    opened: usize,
    /// Rounds its folder recorded when it started ([`Progress::after`]).
    resumed: usize,
    /// Whether the rounds cap stopped it.
    capped: bool,
    /// Re-solves planned so far.
    attempts: usize,
    /// Jobs whose solution a re-solve replaced.
    repaired: Vec<String>,
    /// The current round's re-solves in planned order, each with its row once finished.
    round: Vec<(Planned, Option<Row>)>,
    /// Re-solves of the current round not finished.
    outstanding: usize,
}

impl Progress {
    /// A certification that goes on after the `rounds` rounds its folder records (0 for a
    /// new one): a resumed sweep or `--certify-only` numbers its rounds on from there, so
    /// that `certify_explore_rounds` counts the rounds of all runs, and its rounds cap
    /// counts afresh.
    pub(crate) fn after(rounds: usize) -> Self {
        Self {
            rounds,
            opened: rounds,
            resumed: rounds,
            ..Self::default()
        }
    }

    /// Opens an ended certification again (another sweep's solutions changed): the rounds
    /// cap counts afresh from here, while the neighbour starts stay within the first
    /// `certify_explore_rounds` rounds of all.
    pub(crate) fn reopen(&mut self) {
        self.opened = self.rounds;
        self.capped = false;
    }

    /// Rounds the cap still allows in this opening, `rounds` the cap.
    pub(crate) fn rounds_left(&self, rounds: usize) -> usize {
        rounds.saturating_sub(self.rounds - self.opened)
    }

    /// Re-solves in the current round.
    pub(crate) fn len(&self) -> usize {
        self.round.len()
    }

    /// The job (index into the sweep's jobs) of re-solve `k` of the current round.
    pub(crate) fn job(&self, k: usize) -> usize {
        self.round[k].0.job
    }

    /// Re-solves of the current round not finished.
    pub(crate) fn outstanding(&self) -> usize {
        self.outstanding
    }
}

/// One re-solve as a worker process runs it.
pub(crate) struct Resolve {
    /// The job re-solved (its config).
    pub(crate) job: Job,
    /// The job whose solution starts it.
    pub(crate) from: String,
    /// That solution's file.
    pub(crate) from_file: PathBuf,
    /// The attempt's folder, `DIR/<job>/attempts/<n>`.
    pub(crate) dir: PathBuf,
}

impl Certifier<'_> {
    fn index(&self, job: &str) -> Option<usize> {
        self.jobs.iter().position(|j| j.name == job)
    }

    /// The last round that the records of `summary`'s jobs name (0: none recorded).
    pub(crate) fn recorded_rounds(&self, summary: &Summary) -> usize {
        summary
            .rows
            .iter()
            .flat_map(|r| CertifyRecord::read_in(&job_dir(summary, self.out, &r.job)).attempts)
            .map(|a| a.round)
            .max()
            .unwrap_or(0)
    }

    /// Checks the front of `summary`, re-solving beaten jobs round by round, marks every
    /// row and writes the summary. The re-solves run over `workers` processes: the queue of
    /// [`crate::queue`] with this certification alone in it.
    pub fn run(
        &self,
        summary: &mut Summary,
        observer: &mut dyn Observer,
    ) -> Result<Report, SummaryError> {
        crate::queue::certify_alone(self, summary, observer)
    }

    /// Plans the next round into `progress` and tells the observer (as sweep `sweep`):
    /// `true` when it has re-solves to run, `false` when certification is over (nothing
    /// left to try, or the rounds cap reached: then `progress` says so).
    pub(crate) fn next_round(
        &self,
        summary: &Summary,
        progress: &mut Progress,
        (sweep, others): (usize, &Others),
        observer: &mut dyn Observer,
    ) -> bool {
        let problem_of = |job: &str| self.index(job).map(|i| self.problems[i].clone());
        let pts = points(summary, self.out, &problem_of);
        // the round to plan is `rounds + 1`: neighbour starts only within the first ones,
        // then only from the neighbours that a re-solve moved far enough
        let starts = if progress.rounds < self.settings.explore_rounds {
            Starts::Explore
        } else {
            self.settings
                .follow_margin
                .map_or(Starts::Repairs, |margin| Starts::Follow { margin })
        };
        let planned = self.plan(summary, &pts, others, starts);
        if planned.is_empty() {
            return false;
        }
        if progress.rounds_left(self.settings.rounds) == 0 {
            progress.capped = true;
            return false;
        }
        progress.rounds += 1;
        progress.attempts += planned.len();
        observer.certify_round(sweep, progress.rounds, planned.len());
        progress.round = planned.into_iter().map(|p| (p, None)).collect();
        progress.outstanding = progress.round.len();
        true
    }

    /// Re-solve `k` of the current round: the job and the solve (job, start, folder).
    pub(crate) fn resolve(&self, progress: &Progress, k: usize) -> Resolve {
        let p = &progress.round[k].0;
        let mut job = self.jobs[p.job].clone();
        if let Some(target) = p.target {
            job.sets.push(format!("strategy.stop_above={target:?}"));
        }
        if p.refined {
            job.sets
                .push("strategy.inherit_refinement=true".to_string());
        }
        Resolve {
            job,
            from: p.from.clone(),
            from_file: p.from_file.clone(),
            dir: p.dir.join(ATTEMPTS_DIR).join(p.number.to_string()),
        }
    }

    /// Records the end of re-solve `k` of the current round (its row and wall time in
    /// seconds) and tells the observer; `true` when it was the round's last. The summary is
    /// not changed before the round's end ([`Certifier::end_round`]).
    pub(crate) fn resolved(
        &self,
        summary: &Summary,
        progress: &mut Progress,
        (k, row, seconds): (usize, Row, f64),
        sweep: usize,
        observer: &mut dyn Observer,
    ) -> bool {
        let p = &progress.round[k].0;
        let job = &self.jobs[p.job].name;
        let previous = summary
            .rows
            .iter()
            .find(|r| &r.job == job)
            .and_then(converged_objective);
        observer.attempt_finished(
            sweep,
            &AttemptEvent {
                job: job.clone(),
                from: p.from.clone(),
                reason: p.reason,
                status: row.status().to_string(),
                objective: row.get("total_cost_rate").and_then(Value::as_f64),
                previous,
                seconds,
            },
        );
        progress.round[k].1 = Some(row);
        progress.outstanding -= 1;
        progress.outstanding == 0
    }

    /// Applies the finished round's re-solves in the order they were planned (each kept
    /// when better) and writes the summary; how many were kept.
    pub(crate) fn end_round(
        &self,
        summary: &mut Summary,
        progress: &mut Progress,
    ) -> Result<usize, SummaryError> {
        let round = progress.rounds;
        let mut moves = 0;
        for (p, row) in std::mem::take(&mut progress.round) {
            let Some(row) = row else { continue };
            let kept = self.apply(summary, &p, row, round)?;
            moves += usize::from(kept);
            if kept && !progress.repaired.contains(&self.jobs[p.job].name) {
                progress.repaired.push(self.jobs[p.job].name.clone());
            }
        }
        summary.write(self.out)?;
        Ok(moves)
    }

    /// Marks every row (against its own sweep's solutions and `others`), records how
    /// certification went in the summary and writes it.
    pub(crate) fn finish(
        &self,
        summary: &mut Summary,
        progress: &Progress,
        others: &Others,
    ) -> Result<Report, SummaryError> {
        let problem_of = |job: &str| self.index(job).map(|i| self.problems[i].clone());
        let margin = self.settings.margin;
        let mut pts = points(summary, self.out, &problem_of);
        pts.extend(others.points.iter().cloned());
        let mut report = mark(summary, self.out, &pts, margin);
        // the rounds this run made (the summary's `rounds` counts those of all runs)
        report.rounds = progress.rounds - progress.resumed;
        report.capped = progress.capped;
        report.attempts = progress.attempts;
        report.repaired = progress.repaired.clone();
        summary.certify = Some(json!({
            "margin": margin,
            "max_rounds": self.settings.rounds,
            "explore_rounds": self.settings.explore_rounds,
            "rounds": progress.rounds,
            "capped": progress.capped,
            "scope": summary.shard.as_ref().map_or("sweep".to_string(), |s| format!("shard {s}")),
            "against": others.folders,
        }));
        summary.write(self.out)?;
        Ok(report)
    }

    /// Records a finished re-solve in the job's `certify.json` and, when it is better
    /// than the job's current solution, makes it the current one (files and summary row).
    /// Whether it was kept.
    fn apply(
        &self,
        summary: &mut Summary,
        p: &Planned,
        row: Row,
        round: usize,
    ) -> Result<bool, SummaryError> {
        let job = &self.jobs[p.job];
        let attempt_dir = p.dir.join(ATTEMPTS_DIR).join(p.number.to_string());
        let current = summary.rows.iter().find(|r| r.job == job.name);
        let previous = current.and_then(converged_objective);
        let objective = row.get("total_cost_rate").and_then(Value::as_f64);
        let kept = row.converged()
            && match (previous, objective) {
                (None, Some(_)) => true,
                (Some(old), Some(new)) => new < old - self.settings.margin * old.abs(),
                _ => false,
            };
        let mut state = CertifyRecord::read_in(&p.dir);
        if kept {
            promote(&p.dir, &attempt_dir, &state, p)?;
            let doc = read_solution(&p.dir.join(SOLUTION_FILE)).unwrap_or_default();
            let wall = row
                .get("wall_seconds")
                .and_then(Value::as_f64)
                .unwrap_or(0.0);
            let facts = JobFacts {
                job: &job.name,
                values: &job.values,
                exit_code: Some(0),
                wall_seconds: wall,
                init: Some(&p.from),
            };
            summary.insert(row_of_solution(&facts, &doc));
            state.current = Some(p.number);
        }
        state.attempts.push(Attempt {
            number: p.number,
            round,
            reason: p.reason,
            from: p.from.clone(),
            from_costs: p.from_costs,
            status: row.status().to_string(),
            converged: row.converged(),
            objective,
            previous,
            kept,
        });
        state.write_in(&p.dir)?;
        Ok(kept)
    }
}

/// A summary row's objective (`total_cost_rate`) when the job converged: what a re-solve
/// must beat to be kept.
fn converged_objective(row: &Row) -> Option<f64> {
    row.converged()
        .then(|| row.get("total_cost_rate").and_then(Value::as_f64))
        .flatten()
}

/// Makes attempt `attempt_dir` the job's solution: the chain's own files are copied
/// to `attempts/original/` the first time, then the attempt's files are copied over
/// the job folder's (each atomically), its `job.json` naming the start.
fn promote(
    dir: &Path,
    attempt_dir: &Path,
    state: &CertifyRecord,
    p: &Planned,
) -> Result<(), SummaryError> {
    let io = |path: &Path| {
        let path = path.display().to_string();
        move |source| SummaryError::Io { path, source }
    };
    let original = dir.join(ATTEMPTS_DIR).join(ORIGINAL_DIR);
    if state.current.is_none() && !original.join(SOLUTION_FILE).exists() {
        std::fs::create_dir_all(&original).map_err(io(&original))?;
        for name in [SOLUTION_FILE, LOG_FILE, COMMAND_FILE, JOB_FILE] {
            let src = dir.join(name);
            if src.exists() {
                let bytes = std::fs::read(&src).map_err(io(&src))?;
                write_atomic(&original.join(name), &bytes)?;
            }
        }
    }
    for name in [LOG_FILE, COMMAND_FILE, SOLUTION_FILE] {
        let src = attempt_dir.join(name);
        if let Ok(bytes) = std::fs::read(&src) {
            write_atomic(&dir.join(name), &bytes)?;
        }
    }
    let process_seconds = gaitopt_results::JobRecord::read(&attempt_dir.join(JOB_FILE))
        .ok()
        .and_then(|r| r.process_seconds);
    let record = gaitopt_results::JobRecord {
        exit_code: Some(0),
        init: Some(p.from.clone()),
        process_seconds,
        reused_from: None,
        repaired_from: Some(p.from.clone()),
        attempt: Some(format!("{ATTEMPTS_DIR}/{}", p.number)),
    };
    record.write(&dir.join(JOB_FILE))?;
    Ok(())
}

/// Jobs that a re-solve replaced, for messages: `a, b and 3 more`.
pub fn short_list(jobs: &[String], most: usize) -> String {
    let mut s = jobs
        .iter()
        .take(most)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if jobs.len() > most {
        s.push_str(&format!(" and {} more", jobs.len() - most));
    }
    s
}

/// Certifies the existing results of output folder `out` (`gaitopt sweep --certify-only`):
/// its summary's rows, the sweep's settings (whatever its `certify` says), re-solving
/// beaten jobs over `workers` processes of `program`.
pub fn certify_folder(
    sweep: &Sweep,
    program: &Path,
    out: &Path,
    workers: usize,
    observer: &mut dyn Observer,
) -> Result<(Summary, Report), crate::run::RunError> {
    let plan = crate::run::plan(sweep, None)?;
    let mut summary = Summary::read(out)?;
    let certifier = Certifier {
        sweep,
        program,
        out,
        workers,
        settings: sweep.certify,
        jobs: &plan.jobs,
        problems: &plan.problems,
    };
    let report = certifier.run(&mut summary, observer)?;
    Ok((summary, report))
}

#[cfg(test)]
mod tests;
