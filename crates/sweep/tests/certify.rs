//! Certification with a stand-in for `gaitopt solve`: a shell script that "solves" a
//! weighted-sum problem on a known convex front, `h = (1 - t)^2 + 0.1`, `p = t`, whose
//! optimum for weight `lambda` is `t = 1 - (1 - lambda) / (2 lambda)`; every solve (cold
//! or warm) lands on that optimum, except a free (`symmetry = false`) job whose lambda has
//! a `stuck-<lambda>` file beside the script, which always lands on `t = 0.5` (a worse
//! local optimum). Solutions are planted by writing other points into job folders.

#![cfg(unix)]

mod common;

use common::{repo, solver_script, stand_in, StandIn};

use gaitopt_sweep::certify::{certify_folder, CertifyRecord, Reason, ATTEMPTS_DIR, ORIGINAL_DIR};
use gaitopt_sweep::{
    merge, recheck, run, run_queue, Listed, Queue, RunOptions, Shard, Silent, Summary, Sweep,
};
use serde_json::{json, Value};
use std::path::Path;

const FAKE_SOLVE: &str = r#"here="$(dirname "$0")"
echo "$out init=$init" >> "$here/runs.txt"
stuck=0
if [ "$sym" = "false" ] && [ -f "$here/stuck-$lambda" ]; then stuck=1; fi
awk -v l="$lambda" -v stuck="$stuck" 'BEGIN {
  t = 1 - (1 - l) / (2 * l); if (t < 0) t = 0; if (stuck == 1) t = 0.5
  h = (1 - t) ^ 2 + 0.1; p = t; J = l * h + (1 - l) * p
  printf "{\"decision_vector\": [%.17g], \"status\": {\"solver_status\": \"Solve_Succeeded\", \"converged\": true, \"iterations\": 5, \"constraint_violation\": 1e-9, \"seeds_tried\": 1, \"seeds_reaching_best\": 1, \"wall_seconds\": 0.1}, \"summary\": {\"human_cost_rate\": %.17g, \"prosthesis_cost_rate\": %.17g, \"total_cost_rate\": %.17g, \"objective_weights\": {\"human\": %.17g, \"prosthesis\": %.17g}}}\n", t, h, p, J, l, 1 - l
}' > "$out/solution.json"
"#;

type Fixture = StandIn;

fn fixture() -> Fixture {
    stand_in(&solver_script(FAKE_SOLVE))
}

impl Fixture {
    /// A sweep on the paper's base config; `top` goes before `[vary]`.
    fn sweep(&self, top: &str, vary: &str) -> Sweep {
        let base = repo().join("configs/paper/amputee.toml");
        let text = format!("base = {base:?}\ncontinuation = \"lambda\"\n{top}[vary]\n{vary}");
        Sweep::parse(&text, &self.root.join("sweep.toml")).unwrap()
    }

    fn options(&self, out: &str) -> RunOptions {
        RunOptions {
            program: self.program.clone(),
            out: self.root.join(out),
            workers: 2,
            shard: None,
            resume: false,
            reuse: Vec::new(),
            certify: true,
        }
    }

    /// `sweep` listed in a queue, into `q/<out>` under the root.
    fn listed<'a>(&self, sweep: &'a Sweep, out: &str, resume: bool, certify: bool) -> Listed<'a> {
        Listed {
            sweep,
            out: self.root.join("q").join(out),
            shard: None,
            resume,
            reuse: Vec::new(),
            certify,
        }
    }

    /// A queue of `sweeps` over `workers` processes of the stand-in.
    fn queue<'a>(&self, workers: usize, sweeps: Vec<Listed<'a>>) -> Queue<'a> {
        Queue {
            program: self.program.clone(),
            workers,
            sweeps,
        }
    }

    /// Options into `out` after the chains of `sweep` ran there without certification and
    /// `job`'s solution was replaced by the worse point `t` (at lambda 0.7): the next
    /// `run` resumes the chains and certifies.
    fn planted(&self, sweep: &Sweep, out: &str, job: &str, t: f64) -> RunOptions {
        let mut opts = RunOptions {
            certify: false,
            ..self.options(out)
        };
        run(sweep, &opts, &mut Silent).unwrap();
        plant(&opts.out.join(job), t, 0.7);
        opts.resume = true;
        opts.certify = true;
        opts
    }

    /// Lines of runs.txt (`<out> init=<file>`), each `--out` relative to the root.
    fn runs(&self) -> Vec<String> {
        let text = std::fs::read_to_string(self.root.join("runs.txt")).unwrap_or_default();
        let root = format!("{}/", self.root.display());
        let mut v: Vec<String> = text.lines().map(|l| l.replace(&root, "")).collect();
        v.sort();
        v
    }
}

/// The front's point for parameter `t`, as a solution of a job with weight `lambda`.
fn point(t: f64, lambda: f64) -> Value {
    let h = (1.0 - t).powi(2) + 0.1;
    json!({
        "decision_vector": [t],
        "status": {"solver_status": "Solve_Succeeded", "converged": true, "iterations": 5,
                   "constraint_violation": 1e-9, "seeds_tried": 1, "seeds_reaching_best": 1,
                   "wall_seconds": 0.1},
        "summary": {"human_cost_rate": h, "prosthesis_cost_rate": t,
                    "total_cost_rate": lambda * h + (1.0 - lambda) * t,
                    "objective_weights": {"human": lambda, "prosthesis": 1.0 - lambda}}
    })
}

fn optimum(lambda: f64) -> f64 {
    1.0 - (1.0 - lambda) / (2.0 * lambda)
}

/// Replaces a job's solution by the point `t` (a feasible, worse solution).
fn plant(dir: &Path, t: f64, lambda: f64) -> String {
    let text = point(t, lambda).to_string();
    std::fs::write(dir.join("solution.json"), &text).unwrap();
    text
}

fn row<'a>(s: &'a Summary, job: &str) -> &'a gaitopt_sweep::Row {
    s.rows.iter().find(|r| r.job == job).unwrap()
}

fn num(s: &Summary, job: &str, col: &str) -> f64 {
    row(s, job)
        .get(col)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{job}: no {col}"))
}

fn text(s: &Summary, job: &str, col: &str) -> String {
    match row(s, job).get(col) {
        None => String::new(),
        Some(Value::String(v)) => v.clone(),
        Some(v) => v.to_string(),
    }
}

const LINE: &str = "lambda = [0.5, 0.7, 0.9]\n";

#[test]
fn a_front_of_optima_is_certified_without_any_re_solve() {
    let f = fixture();
    let opts = f.options("out");
    let outcome = run(&f.sweep("", LINE), &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!(
        (report.rounds, report.attempts, report.capped),
        (0, 0, false)
    );
    assert_eq!((report.certified, report.converged), (3, 3));
    for job in ["lambda=0.5", "lambda=0.7", "lambda=0.9"] {
        assert_eq!(text(&outcome.summary, job, "certified"), "true");
        assert_eq!(text(&outcome.summary, job, "repairs"), "0");
        assert!(!opts.out.join(job).join(ATTEMPTS_DIR).exists());
    }
    assert_eq!(f.runs().len(), 3, "{:?}", f.runs());
    // the columns come last, in the CSV too
    let csv = std::fs::read_to_string(opts.out.join("summary.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.ends_with(",certified,repairs,attempts"), "{header}");
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(opts.out.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(doc["certify"]["rounds"], 0);
    assert_eq!(doc["certify"]["margin"], 1e-4);
}

#[test]
fn a_planted_worse_job_is_re_solved_from_the_solution_that_beats_it_and_certified() {
    let f = fixture();
    let sweep = f.sweep("", LINE);
    let mut opts = f.options("out");
    run(&sweep, &opts, &mut Silent).unwrap();
    // lambda = 0.9 gets the point of lambda = 0.5: feasible, worse for its weights
    let job = opts.out.join("lambda=0.9");
    let planted = plant(&job, optimum(0.5), 0.9);
    let planted_j = point(optimum(0.5), 0.9)["summary"]["total_cost_rate"]
        .as_f64()
        .unwrap();
    std::fs::remove_file(f.root.join("runs.txt")).unwrap();

    opts.resume = true;
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    let s = &outcome.summary;
    assert_eq!(
        report.rounds, 1,
        "one round repairs it, the next finds nothing"
    );
    assert_eq!(report.attempts, 1);
    assert!(!report.capped);
    assert_eq!(report.repaired, ["lambda=0.9"]);
    assert_eq!(report.certified, 3);
    // re-solved once, from lambda = 0.7 (which beats the planted point most)
    assert_eq!(
        f.runs(),
        ["out/lambda=0.9/attempts/1 init=out/lambda=0.7/solution.json"]
    );
    // the re-solve, kept only below the job's objective, is told to stop short of it
    let command = std::fs::read_to_string(job.join("attempts/1/command.txt")).unwrap();
    assert!(
        command.contains(&format!("--set strategy.stop_above={planted_j:?} ")),
        "{command}"
    );
    assert_eq!(text(s, "lambda=0.9", "certified"), "true");
    assert_eq!(text(s, "lambda=0.9", "repairs"), "1");
    assert_eq!(text(s, "lambda=0.9", "attempts"), "1");
    assert_eq!(text(s, "lambda=0.9", "repaired_from"), "lambda=0.7");
    assert_eq!(text(s, "lambda=0.9", "init"), "lambda=0.7");
    let now = num(s, "lambda=0.9", "total_cost_rate");
    assert!(now < planted_j, "{now} >= planted {planted_j}");
    let best = point(optimum(0.9), 0.9)["summary"]["total_cost_rate"]
        .as_f64()
        .unwrap();
    assert!((now - best).abs() <= 1e-12, "{now} vs {best}");
    for other in ["lambda=0.5", "lambda=0.7"] {
        assert_eq!(text(s, other, "repairs"), "0");
        assert_eq!(text(s, other, "repaired_from"), "");
    }
    // nothing lost: the planted solution is kept, the attempt has its own folder
    assert_eq!(
        std::fs::read_to_string(
            job.join(ATTEMPTS_DIR)
                .join(ORIGINAL_DIR)
                .join("solution.json")
        )
        .unwrap(),
        planted
    );
    assert_eq!(
        std::fs::read(job.join("solution.json")).unwrap(),
        std::fs::read(job.join("attempts/1/solution.json")).unwrap()
    );
    let state = CertifyRecord::read_in(&job);
    assert_eq!(state.current, Some(1));
    assert_eq!(state.attempts.len(), 1);
    let a = &state.attempts[0];
    assert_eq!(
        (a.reason, a.from.as_str(), a.kept),
        (Reason::Beaten, "lambda=0.7", true)
    );
    assert_eq!(a.previous, Some(planted_j));
    let facts: Value =
        serde_json::from_str(&std::fs::read_to_string(job.join("job.json")).unwrap()).unwrap();
    assert_eq!(facts["repaired_from"], "lambda=0.7");

    // on disk the same, and resuming again solves nothing and keeps the marks
    let on_disk = Summary::read(&opts.out).unwrap();
    assert_eq!(text(&on_disk, "lambda=0.9", "repairs"), "1");
    std::fs::remove_file(f.root.join("runs.txt")).unwrap();
    let again = run(&sweep, &opts, &mut Silent).unwrap();
    assert_eq!(again.certification.unwrap().attempts, 0);
    assert!(f.runs().is_empty(), "{:?}", f.runs());
    assert_eq!(
        text(&again.summary, "lambda=0.9", "repaired_from"),
        "lambda=0.7"
    );
}

/// lambda = 0.7 planted far off and 0.9 planted at 0.5's point: round 1 repairs 0.7 (0.9's
/// planted point beats nothing yet), and only the repaired 0.7 beats 0.9, in round 2.
fn two_round_case(rounds: &str) -> (Fixture, gaitopt_sweep::Outcome) {
    let f = fixture();
    let sweep = f.sweep(rounds, LINE);
    let mut opts = f.options("out");
    run(&sweep, &opts, &mut Silent).unwrap();
    plant(&opts.out.join("lambda=0.7"), 0.1, 0.7);
    plant(&opts.out.join("lambda=0.9"), optimum(0.5), 0.9);
    opts.resume = true;
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    (f, outcome)
}

#[test]
fn rounds_repeat_until_nothing_is_beaten() {
    let (_f, outcome) = two_round_case("");
    let report = outcome.certification.unwrap();
    assert_eq!(
        (report.rounds, report.attempts, report.capped),
        (2, 2, false)
    );
    assert_eq!(report.certified, 3);
    let s = &outcome.summary;
    assert_eq!(text(s, "lambda=0.7", "repaired_from"), "lambda=0.5");
    assert_eq!(text(s, "lambda=0.9", "repaired_from"), "lambda=0.7");
}

#[test]
fn the_rounds_cap_stops_certification_and_says_so() {
    let (f, outcome) = two_round_case("certify_rounds = 1\n");
    let report = outcome.certification.unwrap();
    assert_eq!(
        (report.rounds, report.attempts, report.capped),
        (1, 1, true)
    );
    assert_eq!(report.certified, 2);
    assert_eq!(
        report.beaten,
        [("lambda=0.9".to_string(), "lambda=0.7".to_string())]
    );
    let s = &outcome.summary;
    assert_eq!(text(s, "lambda=0.7", "certified"), "true");
    assert_eq!(text(s, "lambda=0.9", "certified"), "false");
    assert_eq!(text(s, "lambda=0.9", "repairs"), "0");
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(f.root.join("out/summary.json")).unwrap())
            .unwrap();
    assert_eq!(doc["certify"]["capped"], true);

    // a cap of 0 checks and marks without solving
    let (f, outcome) = two_round_case("certify_rounds = 0\n");
    let report = outcome.certification.unwrap();
    assert_eq!(
        (report.rounds, report.attempts, report.capped),
        (0, 0, true)
    );
    assert_eq!(text(&outcome.summary, "lambda=0.7", "certified"), "false");
    assert!(!f.root.join("out/lambda=0.7").join(ATTEMPTS_DIR).exists());
}

#[test]
fn no_certify_leaves_the_rows_unmarked() {
    let f = fixture();
    let opts = RunOptions {
        certify: false,
        ..f.options("out")
    };
    let outcome = run(&f.sweep("", LINE), &opts, &mut Silent).unwrap();
    assert!(outcome.certification.is_none());
    assert!(outcome
        .summary
        .rows
        .iter()
        .all(|r| r.get("certified").is_none()));
    let outcome = run(
        &f.sweep("certify = false\n", LINE),
        &f.options("b"),
        &mut Silent,
    )
    .unwrap();
    assert!(outcome.certification.is_none());
}

#[test]
fn neighbours_along_a_model_key_are_tried_and_the_better_solution_is_kept() {
    let f = fixture();
    let sweep = f.sweep("", "speed = [1.1, 1.3]\nlambda = [0.7]\n");
    let opts = f.options("out");
    let first = run(&sweep, &opts, &mut Silent).unwrap();
    // round 1: each from the other (the same point: nothing kept); then nothing new
    let report = first.certification.unwrap();
    assert_eq!((report.rounds, report.attempts), (1, 2));
    assert!(report.repaired.is_empty());
    for job in ["speed=1.1_lambda=0.7", "speed=1.3_lambda=0.7"] {
        let state = CertifyRecord::read_in(&opts.out.join(job));
        assert_eq!(state.attempts.len(), 1, "{job}");
        assert_eq!(state.attempts[0].reason, Reason::Neighbour);
        assert!(!state.attempts[0].kept);
        assert_eq!(state.current, None);
        assert_eq!(text(&first.summary, job, "attempts"), "1");
        assert_eq!(text(&first.summary, job, "repairs"), "0");
    }

    // a worse solution at 1.3 (chains without certification, then planted): its
    // neighbour's start repairs it. Different problems are never compared, so no
    // dominance repair runs: only neighbour starts
    let mut opts = RunOptions {
        certify: false,
        ..f.options("planted")
    };
    run(&sweep, &opts, &mut Silent).unwrap();
    let job = opts.out.join("speed=1.3_lambda=0.7");
    plant(&job, 0.1, 0.7);
    opts.resume = true;
    opts.certify = true;
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!(report.repaired, ["speed=1.3_lambda=0.7"]);
    // round 2 tries 1.1 from 1.3's new solution (nothing kept), then nothing is left
    assert_eq!((report.rounds, report.attempts), (2, 3));
    let state = CertifyRecord::read_in(&job);
    assert_eq!(state.attempts.len(), 1);
    let a = &state.attempts[0];
    assert_eq!(
        (a.reason, a.kept, a.from.as_str()),
        (Reason::Neighbour, true, "speed=1.1_lambda=0.7")
    );
    let s = &outcome.summary;
    assert_eq!(text(s, "speed=1.3_lambda=0.7", "repairs"), "1");
    assert_eq!(text(s, "speed=1.1_lambda=0.7", "attempts"), "2");
    assert_eq!(text(s, "speed=1.1_lambda=0.7", "repairs"), "0");
    assert!(
        num(s, "speed=1.3_lambda=0.7", "total_cost_rate")
            < point(0.1, 0.7)["summary"]["total_cost_rate"]
                .as_f64()
                .unwrap()
    );
}

/// With `certify_explore_rounds`, neighbour starts are planned only in the first rounds:
/// the planted job is repaired from its neighbour in round 1, and its new solution is not
/// offered back in a second round; with 0, no neighbour is tried at all.
#[test]
fn neighbour_starts_stop_after_the_explore_rounds() {
    let f = fixture();
    let vary = "speed = [1.1, 1.3]\nlambda = [0.7]\n";
    let job = "speed=1.3_lambda=0.7";
    for (explore, rounds, attempts, repaired) in [(1, 1, 2, true), (0, 0, 0, false)] {
        let sweep = f.sweep(&format!("certify_explore_rounds = {explore}\n"), vary);
        let out = format!("explore{explore}");
        let opts = f.planted(&sweep, &out, job, 0.1);
        let outcome = run(&sweep, &opts, &mut Silent).unwrap();
        let report = outcome.certification.unwrap();
        assert_eq!(
            (report.rounds, report.attempts, report.capped),
            (rounds, attempts, false),
            "explore {explore}"
        );
        assert_eq!(
            report.repaired.len(),
            usize::from(repaired),
            "explore {explore}"
        );
        let planted = point(0.1, 0.7)["summary"]["total_cost_rate"]
            .as_f64()
            .unwrap();
        let now = num(&outcome.summary, job, "total_cost_rate");
        assert_eq!(now < planted, repaired, "explore {explore}: {now}");
    }
}

/// With `certify_follow_margin`, a job that a round moved by more than the margin is
/// offered to its neighbours in the next round, after the exploring rounds too: the
/// planted job (49% above its optimum) is repaired in round 1, and round 2 tries its
/// neighbour from the new solution; a margin above that move plans no second round.
#[test]
fn a_job_moved_beyond_the_follow_margin_is_offered_to_its_neighbours() {
    let f = fixture();
    let vary = "speed = [1.1, 1.3]\nlambda = [0.7]\n";
    let (job, other) = ("speed=1.3_lambda=0.7", "speed=1.1_lambda=0.7");
    for (follow, rounds, attempts) in [(0.005, 2, 3), (0.6, 1, 2)] {
        let top = format!("certify_explore_rounds = 1\ncertify_follow_margin = {follow}\n");
        let sweep = f.sweep(&top, vary);
        let out = format!("follow{follow}");
        let opts = f.planted(&sweep, &out, job, 0.1);
        let outcome = run(&sweep, &opts, &mut Silent).unwrap();
        let report = outcome.certification.unwrap();
        assert_eq!(
            (report.rounds, report.attempts, report.capped),
            (rounds, attempts, false),
            "follow {follow}"
        );
        assert_eq!(report.repaired, [job], "follow {follow}");
        let state = CertifyRecord::read_in(&opts.out.join(other));
        let from_moved: Vec<usize> = state
            .attempts
            .iter()
            .filter(|a| a.from == job)
            .map(|a| a.round)
            .collect();
        let expected: &[usize] = if rounds == 2 { &[1, 2] } else { &[1] };
        assert_eq!(from_moved, expected, "follow {follow}");
    }
}

/// A certification resumed on a folder that records its rounds numbers its rounds on
/// from there: the exploring round is not run again, so the neighbour's new solution
/// (which round 1 moved) is not tried without `certify_follow_margin`, and once with it.
#[test]
fn a_resumed_certification_goes_on_after_the_rounds_its_folder_records() {
    let f = fixture();
    let sweep = f.sweep(
        "certify_explore_rounds = 1\n",
        "speed = [1.1, 1.3]\nlambda = [0.7]\n",
    );
    let opts = f.planted(&sweep, "resumed", "speed=1.3_lambda=0.7", 0.1);
    let first = run(&sweep, &opts, &mut Silent)
        .unwrap()
        .certification
        .unwrap();
    assert_eq!((first.rounds, first.attempts), (1, 2));
    let again = run(&sweep, &opts, &mut Silent)
        .unwrap()
        .certification
        .unwrap();
    assert_eq!((again.rounds, again.attempts, again.capped), (0, 0, false));
    let (_, alone) = certify_folder(&sweep, &opts.program, &opts.out, 2, &mut Silent).unwrap();
    assert_eq!((alone.rounds, alone.attempts), (0, 0));
    // with `certify_follow_margin` added, the move recorded in round 1 is followed: the
    // neighbour is tried from the moved solution in round 2, once
    let follow = f.sweep(
        "certify_explore_rounds = 1\ncertify_follow_margin = 0.005\n",
        "speed = [1.1, 1.3]\nlambda = [0.7]\n",
    );
    for attempts in [1, 0] {
        let (_, report) =
            certify_folder(&follow, &opts.program, &opts.out, 2, &mut Silent).unwrap();
        assert_eq!(report.attempts, attempts);
    }
    let state = CertifyRecord::read_in(&opts.out.join("speed=1.1_lambda=0.7"));
    let last = state.attempts.last().unwrap();
    assert_eq!(
        (last.round, last.from.as_str()),
        (2, "speed=1.3_lambda=0.7")
    );
}

/// The `heads_along` key is a neighbour axis even when its values are words (the cost
/// models of Fig. S3's non-amputee): a worse solution planted at the root is repaired
/// from the heads' solutions, which no dominance check compares with it (another cost
/// model is another objective).
#[test]
fn jobs_along_a_heads_key_of_words_are_tried_from_each_other() {
    let f = fixture();
    let sweep = f.sweep(
        "heads_along = \"cost_model\"\nheads_from = \"alexander-minetti\"\n",
        "cost_model = [\"force-squared\", \"alexander-minetti\", \"work\"]\nlambda = [0.7]\n",
    );
    let root = "cost_model=alexander-minetti_lambda=0.7";
    let opts = f.planted(&sweep, "words", root, 0.1);
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!(report.repaired, [root]);
    let state = CertifyRecord::read_in(&opts.out.join(root));
    let mut from: Vec<&str> = state.attempts.iter().map(|a| a.from.as_str()).collect();
    from.sort_unstable();
    assert_eq!(
        from,
        [
            "cost_model=force-squared_lambda=0.7",
            "cost_model=work_lambda=0.7"
        ]
    );
    assert!(state.attempts.iter().all(|a| a.reason == Reason::Neighbour));
    let planted = point(0.1, 0.7)["summary"]["total_cost_rate"]
        .as_f64()
        .unwrap();
    assert!(num(&outcome.summary, root, "total_cost_rate") < planted);
}

/// A chain head started from its neighbour's solution (`heads_along`) is not tried from
/// that solution again while it is unchanged (the re-solve would repeat the chain's own
/// solve); the neighbour is tried from the head, and once the neighbour moves, the head
/// from its new solution.
#[test]
fn a_chain_head_is_not_tried_again_from_the_solution_it_started_from() {
    let f = fixture();
    let sweep = f.sweep(
        "heads_along = \"speed\"\nheads_from = 1.3\n",
        "speed = [1.1, 1.3]\nlambda = [0.7]\n",
    );
    let opts = f.options("out");
    let first = run(&sweep, &opts, &mut Silent).unwrap();
    let (head, root) = ("speed=1.1_lambda=0.7", "speed=1.3_lambda=0.7");
    assert_eq!(text(&first.summary, head, "init"), root);
    let report = first.certification.unwrap();
    assert_eq!((report.rounds, report.attempts), (1, 1));
    assert!(CertifyRecord::read_in(&opts.out.join(head))
        .attempts
        .is_empty());
    let tried = CertifyRecord::read_in(&opts.out.join(root));
    assert_eq!(tried.attempts.len(), 1);
    assert_eq!(tried.attempts[0].from, head);

    // the root worse (planted), the head's start repairs it; then the head is tried from
    // the root's new solution
    let mut opts = RunOptions {
        certify: false,
        ..f.options("planted")
    };
    run(&sweep, &opts, &mut Silent).unwrap();
    plant(&opts.out.join(root), 0.1, 0.7);
    opts.resume = true;
    opts.certify = true;
    let report = run(&sweep, &opts, &mut Silent)
        .unwrap()
        .certification
        .unwrap();
    assert_eq!(report.repaired, [root]);
    assert_eq!((report.rounds, report.attempts), (2, 2));
    let again = CertifyRecord::read_in(&opts.out.join(head));
    assert_eq!(again.attempts.len(), 1);
    assert_eq!(
        (again.attempts[0].round, again.attempts[0].from.as_str()),
        (2, root)
    );
}

/// A re-solve lower than the job's solution by less than the margin leaves the job as it
/// is (not a move: no repair, no further round); lower by more than it, it is kept.
#[test]
fn a_re_solve_within_the_margin_is_not_a_move_and_one_beyond_it_is_kept() {
    let f = fixture();
    let sweep = f.sweep("", "speed = [1.1, 1.3]\nlambda = [0.7]\n");
    let t = optimum(0.7);
    let best = point(t, 0.7)["summary"]["total_cost_rate"]
        .as_f64()
        .unwrap();
    for (offset, moved) in [(0.004, false), (0.03, true)] {
        let planted = point(t + offset, 0.7)["summary"]["total_cost_rate"]
            .as_f64()
            .unwrap();
        let above = (planted - best) / best;
        assert_eq!(
            above > 1e-4,
            moved,
            "offset {offset}: {above:e} above the optimum"
        );
        let out = format!("out-{offset}");
        let mut opts = RunOptions {
            certify: false,
            ..f.options(&out)
        };
        run(&sweep, &opts, &mut Silent).unwrap();
        let job = opts.out.join("speed=1.3_lambda=0.7");
        plant(&job, t + offset, 0.7);
        opts.resume = true;
        opts.certify = true;
        let outcome = run(&sweep, &opts, &mut Silent).unwrap();
        let report = outcome.certification.unwrap();
        let state = CertifyRecord::read_in(&job);
        assert_eq!(state.attempts.len(), 1, "offset {offset}");
        let a = &state.attempts[0];
        assert_eq!(a.kept, moved, "offset {offset}: {a:?}");
        assert!(
            a.objective.unwrap() < planted,
            "the re-solve is lower either way"
        );
        let s = &outcome.summary;
        let now = num(s, "speed=1.3_lambda=0.7", "total_cost_rate");
        if moved {
            assert_eq!(report.repaired, ["speed=1.3_lambda=0.7"]);
            assert_eq!(report.rounds, 2, "the move offers 1.1 a start from it");
            assert!((now - best).abs() < 1e-12 * best, "{now} against {best}");
        } else {
            assert!(report.repaired.is_empty(), "{:?}", report.repaired);
            assert_eq!(report.rounds, 1, "no move, no second round");
            assert_eq!(now, planted, "the job keeps its own solution");
            assert_eq!(text(s, "speed=1.3_lambda=0.7", "certified"), "true");
        }
    }
}

#[test]
fn merge_recomputes_certified_across_shards_and_certify_only_repairs_the_merged_folder() {
    let f = fixture();
    // the free chain's lambda = 0.9 always lands on a worse optimum
    std::fs::write(f.root.join("stuck-0.9"), "").unwrap();
    let sweep = f.sweep("", "symmetry = [false, true]\nlambda = [0.5, 0.9]\n");
    let mut dirs = Vec::new();
    for k in 1..=2 {
        let mut opts = f.options(&format!("shard-{k}"));
        opts.shard = Some(Shard { k, n: 2 });
        let outcome = run(&sweep, &opts, &mut Silent).unwrap();
        // within its shard, each job is certified (the free 0.9 equals the free 0.5 point)
        let report = outcome.certification.unwrap();
        assert_eq!(report.certified, 2, "shard {k}");
        dirs.push(opts.out);
    }
    let out = f.root.join("merged");
    let mut merged = merge(&dirs, &out).unwrap();
    let report = recheck(&mut merged, &out, 1e-4);
    assert_eq!(report.converged, 4);
    assert_eq!(
        report.beaten,
        [(
            "symmetry=false_lambda=0.9".to_string(),
            "symmetry=true_lambda=0.9".to_string()
        )],
        "the symmetric solution beats the free one; never the other way round"
    );
    assert_eq!(
        text(&merged, "symmetry=false_lambda=0.9", "certified"),
        "false"
    );
    assert_eq!(
        text(&merged, "symmetry=true_lambda=0.9", "certified"),
        "true"
    );
    merged.write(&out).unwrap();

    // re-solving it from the symmetric solution lands on the worse optimum again: the
    // old solution stays, the attempt is recorded in the shard's job folder
    let job = f.root.join("shard-1/symmetry=false_lambda=0.9");
    let before = std::fs::read(job.join("solution.json")).unwrap();
    let (s, report) = certify_folder(&sweep, &f.program, &out, 2, &mut Silent).unwrap();
    assert_eq!((report.rounds, report.attempts), (1, 1));
    assert!(report.repaired.is_empty());
    assert_eq!(std::fs::read(job.join("solution.json")).unwrap(), before);
    let state = CertifyRecord::read_in(&job);
    assert_eq!(state.attempts.len(), 1);
    assert_eq!(state.attempts[0].from, "symmetry=true_lambda=0.9");
    assert!(!state.attempts[0].kept && state.current.is_none());
    assert!(job.join("attempts/1/solution.json").exists());
    assert!(!job.join(ATTEMPTS_DIR).join(ORIGINAL_DIR).exists());
    assert_eq!(text(&s, "symmetry=false_lambda=0.9", "certified"), "false");
    assert_eq!(text(&s, "symmetry=false_lambda=0.9", "attempts"), "1");
}

/// Two branches of local optima on one front: every solve lands on the lambda's optimum of
/// the front `h = (1 - t)^2 + 0.1`, `p = t`, on the good branch, or `0.001` higher in `h`
/// on the bad one. A warm solve stays on its start's branch (the second entry of the
/// decision vector: 1 good, 0 bad); a cold one lands on the bad branch unless a
/// `cold-good-<lambda>` file is beside the script. The bad branch's points are so close to
/// the good ones that no solution of another lambda beats them: only a start from a
/// neighbour on the good branch moves a job there.
const FAKE_BRANCHES: &str = r#"here="$(dirname "$0")"
echo "$out init=$init" >> "$here/runs.txt"
good=0
if [ -n "$init" ]; then
  if grep -q ', 1\]' "$init"; then good=1; fi
elif [ -f "$here/cold-good-$lambda" ]; then good=1; fi
awk -v l="$lambda" -v good="$good" 'BEGIN {
  t = 1 - (1 - l) / (2 * l); if (t < 0) t = 0
  h = (1 - t) ^ 2 + 0.1; if (good == 0) h += 0.001
  p = t; J = l * h + (1 - l) * p
  printf "{\"decision_vector\": [%.17g, %d], \"status\": {\"solver_status\": \"Solve_Succeeded\", \"converged\": true, \"iterations\": 5, \"constraint_violation\": 1e-9, \"seeds_tried\": 1, \"seeds_reaching_best\": 1, \"wall_seconds\": 0.1}, \"summary\": {\"human_cost_rate\": %.17g, \"prosthesis_cost_rate\": %.17g, \"total_cost_rate\": %.17g, \"objective_weights\": {\"human\": %.17g, \"prosthesis\": %.17g}}}\n", t, good, h, p, J, l, 1 - l
}' > "$out/solution.json"
"#;

#[test]
fn a_better_branch_across_a_split_spreads_down_the_front_one_job_per_round() {
    let f = stand_in(&solver_script(FAKE_BRANCHES));
    std::fs::write(f.root.join("cold-good-0.9"), "").unwrap();
    let line = "lambda = [0.5, 0.6, 0.7, 0.8, 0.9]\n";
    // one chain from 0.5 walks up the bad branch, a second one starts at 0.9, on the good
    let sweep = f.sweep("split_at = [0.9]\n", line);
    let opts = f.options("out");
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    let s = &outcome.summary;
    // nothing beats the bad branch's jobs: the check alone would certify them as they are
    assert!(report.repaired.iter().all(|j| j != "lambda=0.9"));
    assert_eq!(
        report.repaired,
        ["lambda=0.8", "lambda=0.7", "lambda=0.6", "lambda=0.5"]
    );
    // round 1 tries both sides of the cut; then each repaired job offers its solution to
    // the next one down, and to nobody it came from
    assert_eq!(
        (report.rounds, report.attempts, report.capped),
        (4, 5, false)
    );
    assert_eq!(report.certified, 5);
    for (job, from) in [
        ("lambda=0.8", "lambda=0.9"),
        ("lambda=0.7", "lambda=0.8"),
        ("lambda=0.6", "lambda=0.7"),
        ("lambda=0.5", "lambda=0.6"),
    ] {
        assert_eq!(text(s, job, "repaired_from"), from);
        let l: f64 = job["lambda=".len()..].parse().unwrap();
        let t = optimum(l);
        let good = l * ((1.0 - t).powi(2) + 0.1) + (1.0 - l) * t;
        assert!(
            (num(s, job, "total_cost_rate") - good).abs() < 1e-12,
            "{job}"
        );
    }
    let top = CertifyRecord::read_in(&opts.out.join("lambda=0.9"));
    assert_eq!(top.attempts.len(), 1);
    assert_eq!(
        (
            top.attempts[0].reason,
            top.attempts[0].from.as_str(),
            top.attempts[0].kept
        ),
        (Reason::Neighbour, "lambda=0.8", false)
    );

    // without the cut one chain walks the bad branch, and nothing is re-solved
    let plain = f.sweep("", line);
    let outcome = run(&plain, &f.options("plain"), &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!((report.attempts, report.certified), (0, 5));
}

/// Sweeps of one queue that share a decision space certify each other: a job beaten by
/// another sweep's solution is re-solved from it (`<folder>/<job>`), and a sweep whose
/// certification had ended is checked again when another sweep's solutions move.
#[test]
fn sweeps_of_one_queue_that_share_a_decision_space_certify_each_other() {
    let f = fixture();
    // one job each: nothing within a sweep can beat it
    let line = "lambda = [0.7]\n";
    let (a, b) = (f.sweep("", line), f.sweep("", line));
    let chains = vec![
        f.listed(&a, "a", false, false),
        f.listed(&b, "b", false, false),
    ];
    run_queue(&f.queue(2, chains), &mut Silent).unwrap();
    // a's lambda 0.7 far off the front, b's nearer
    let job = "lambda=0.7";
    let (in_a, in_b) = (f.root.join("q/a").join(job), f.root.join("q/b").join(job));
    plant(&in_a, 0.1, 0.7);
    plant(&in_b, 0.3, 0.7);

    let both = vec![f.listed(&a, "a", true, true), f.listed(&b, "b", true, true)];
    let (outcomes, _) = run_queue(&f.queue(2, both), &mut Silent).unwrap();
    // a is re-solved from b's solution; b's certification has ended by then (nothing of
    // its own beats it), and a's move opens it again: b is re-solved from a's new one
    let from_a = CertifyRecord::read_in(&in_a);
    assert_eq!(from_a.attempts.len(), 1);
    let t = &from_a.attempts[0];
    assert_eq!(
        (t.reason, t.from.as_str(), t.kept),
        (Reason::Beaten, "b/lambda=0.7", true)
    );
    let from_b = CertifyRecord::read_in(&in_b);
    assert_eq!(from_b.attempts.len(), 1);
    let t = &from_b.attempts[0];
    assert_eq!(
        (t.reason, t.from.as_str(), t.kept),
        (Reason::Beaten, "a/lambda=0.7", true)
    );
    let l = 0.7;
    let best = l * ((1.0 - optimum(l)).powi(2) + 0.1) + (1.0 - l) * optimum(l);
    for (name, outcome) in ["a", "b"].iter().zip(&outcomes) {
        let s = &outcome.summary;
        assert!(
            (num(s, job, "total_cost_rate") - best).abs() < 1e-12,
            "{name}"
        );
        assert_eq!(text(s, job, "certified"), "true", "{name}");
        let report = outcome.certification.as_ref().unwrap();
        assert_eq!((report.certified, report.converged), (1, 1), "{name}");
        let other = if *name == "a" { "b" } else { "a" };
        assert_eq!(
            text(s, job, "repaired_from"),
            format!("{other}/{job}"),
            "{name}"
        );
        let doc: Value = serde_json::from_str(
            &std::fs::read_to_string(f.root.join("q").join(name).join("summary.json")).unwrap(),
        )
        .unwrap();
        let against = doc["certify"]["against"].as_array().unwrap();
        assert_eq!(against.len(), 1, "{name}");
        assert!(against[0]
            .as_str()
            .unwrap()
            .ends_with(&format!("q/{other}")));
    }
    // the same two sweeps run alone: each keeps its planted job, certified by its own
    for (name, t) in [("a", 0.1), ("b", 0.3)] {
        let sweep = f.sweep("", line);
        let mut opts = RunOptions {
            certify: false,
            ..f.options(&format!("alone/{name}"))
        };
        run(&sweep, &opts, &mut Silent).unwrap();
        plant(&opts.out.join(job), t, 0.7);
        opts.resume = true;
        opts.certify = true;
        let outcome = run(&sweep, &opts, &mut Silent).unwrap();
        assert_eq!(outcome.certification.unwrap().attempts, 0, "{name}");
        assert_eq!(text(&outcome.summary, job, "certified"), "true", "{name}");
    }
}

/// A sweep whose certification the rounds cap stopped is opened again when another
/// sweep's solutions change, with the cap counted afresh: `a` (cap 1) is tried from `c`'s
/// symmetric solution, which appears after `a`'s only round. Every free solve at lambda
/// 0.7 lands on the same worse point (`stuck-0.7`), so `a` stays beaten, but tried.
#[test]
fn a_capped_sweep_is_opened_again_by_another_sweeps_new_solution() {
    let f = fixture();
    std::fs::write(f.root.join("stuck-0.7"), "").unwrap();
    let line = "lambda = [0.7]\n";
    let a = f.sweep("certify_rounds = 1\n", line);
    let b = f.sweep("", line);
    let c = f.sweep("[set]\nsymmetry = true\n", line);
    let chains = vec![
        f.listed(&a, "a", false, false),
        f.listed(&b, "b", false, false),
    ];
    run_queue(&f.queue(2, chains), &mut Silent).unwrap();
    let job = "lambda=0.7";
    plant(&f.root.join("q/a").join(job), 0.1, 0.7);
    plant(&f.root.join("q/b").join(job), 0.3, 0.7);

    // one worker: c's chain job runs first (a cold job outranks a re-solve), while a's
    // round from b's solution waits; a's cap is then reached with c's solution untried
    let all = vec![
        f.listed(&a, "a", true, true),
        f.listed(&b, "b", true, true),
        f.listed(&c, "c", false, true),
    ];
    let (outcomes, _) = run_queue(&f.queue(1, all), &mut Silent).unwrap();
    let record = CertifyRecord::read_in(&f.root.join("q/a").join(job));
    let tried: Vec<(usize, &str)> = record
        .attempts
        .iter()
        .map(|t| (t.round, t.from.as_str()))
        .collect();
    assert_eq!(tried, [(1, "b/lambda=0.7"), (2, "c/lambda=0.7")]);
    let report = outcomes[0].certification.as_ref().unwrap();
    assert_eq!((report.rounds, report.capped), (2, false));
    assert_eq!(text(&outcomes[0].summary, job, "certified"), "false");
    assert_eq!(
        report.beaten,
        [(job.to_string(), "c/lambda=0.7".to_string())]
    );
}

/// A sweep's certification starts when its last chain job has ended, so a chain job ranks
/// above the re-solves of another sweep's round: with one worker, every job of b's long
/// chain runs before a's re-solve of its stuck job (without that, the re-solve, ranked by
/// the rounds a's certification may still take, would run before b's last chain job).
#[test]
fn a_chain_job_runs_before_the_re_solves_of_another_sweeps_round() {
    let f = fixture();
    std::fs::write(f.root.join("stuck-0.7"), "").unwrap();
    let a = f.sweep("", LINE);
    let b = f.sweep(
        "[set]\nsymmetry = true\n",
        "lambda = [0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8]\n",
    );
    let all = vec![
        f.listed(&a, "a", false, true),
        f.listed(&b, "b", false, true),
    ];
    run_queue(&f.queue(1, all), &mut Silent).unwrap();
    // runs.txt in the order the one worker ran them
    let runs = std::fs::read_to_string(f.root.join("runs.txt")).unwrap();
    // each run's --out
    let order: Vec<&str> = runs
        .lines()
        .map(|l| l.split(" init=").next().unwrap())
        .collect();
    let first_re_solve = order
        .iter()
        .position(|l| l.contains("/q/a/") && l.contains("/attempts/"))
        .unwrap_or_else(|| panic!("a's stuck job was not re-solved:\n{runs}"));
    let last_of_b = order
        .iter()
        .rposition(|l| l.contains("/q/b/") && !l.contains("/attempts/"))
        .unwrap();
    assert!(last_of_b < first_re_solve, "{runs}");
    assert_eq!(
        order.iter().filter(|l| l.contains("/q/b/")).count(),
        7,
        "{runs}"
    );
}

/// Makes the solution of `job` (a job of `sweep` under `out`) a refined one: its problem
/// the job's config at 8 sub-steps, what it asked for in `refined_from`, and its objective
/// before the refinement `coarse`.
fn mark_refined(sweep: &Sweep, out: &Path, job: &str, coarse: f64) {
    let jobs = gaitopt_sweep::expand(sweep).unwrap();
    let k = jobs.iter().position(|j| j.name == job).unwrap();
    let mut problem = serde_json::to_value(&sweep.check_jobs(&jobs).unwrap()[k]).unwrap();
    problem["refined_from"] = json!({"substeps": problem["substeps"].clone(),
        "clearance_per_substep": problem["clearance_per_substep"].clone()});
    problem["substeps"] = json!(8);
    problem["clearance_per_substep"] = json!(2);
    let path = out.join(job).join("solution.json");
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let j = doc["summary"]["total_cost_rate"].clone();
    doc["problem"] = problem;
    doc["status"]["refinement"] = json!({"converged": true, "objective": [coarse, j],
        "substeps": [4, 8], "clearance_per_substep": [4, 2], "passed": true});
    std::fs::write(path, doc.to_string()).unwrap();
}

#[test]
fn a_refined_job_is_compared_at_the_sub_steps_it_shares_and_re_solved_at_its_own() {
    let f = fixture();
    let sweep = f.sweep("", LINE);
    let mut opts = f.options("out");
    run(&sweep, &opts, &mut Silent).unwrap();
    let under_09 = |t: f64| {
        point(t, 0.9)["summary"]["total_cost_rate"]
            .as_f64()
            .unwrap()
    };
    let (from_07, from_05) = (under_09(optimum(0.7)), under_09(optimum(0.5)));
    let job = opts.out.join("lambda=0.9");
    opts.resume = true;

    // lambda = 0.9 refined to a point worse than 0.7's optimum under its weights, but
    // before its refinement below 0.7's (unrefined) solution: not beaten, nothing solved
    plant(&job, optimum(0.5), 0.9);
    mark_refined(&sweep, &opts.out, "lambda=0.9", from_07 - 0.01);
    std::fs::remove_file(f.root.join("runs.txt")).unwrap();
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!((report.attempts, report.certified), (0, 3));
    assert!(f.runs().is_empty(), "{:?}", f.runs());
    assert!(num(&outcome.summary, "lambda=0.9", "total_cost_rate") > from_07);

    // before its refinement above 0.7's: beaten, and re-solved from 0.7 at the sub-steps
    // it asks for; that re-solve ends higher (stuck at t = 0.5), so 0.7's claim is refuted
    let t = 0.6;
    let own = under_09(t);
    assert!(from_07 < own && own < from_05);
    plant(&job, t, 0.9);
    mark_refined(&sweep, &opts.out, "lambda=0.9", own);
    std::fs::write(f.root.join("stuck-0.9"), "").unwrap();
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!(
        (report.attempts, report.certified),
        (1, 3),
        "{:?}",
        report.beaten
    );
    assert!(report.repaired.is_empty());
    let command = std::fs::read_to_string(job.join("attempts/1/command.txt")).unwrap();
    assert!(command.contains("lambda=0.7/solution.json -q"), "{command}");
    assert!(!command.contains("inherit_refinement"), "{command}");
    assert_eq!(text(&outcome.summary, "lambda=0.9", "certified"), "true");

    // once 0.7's solution is refined too (a point nearby), the two meet at 8 sub-steps,
    // where 0.7's is a point of 0.9's problem: re-solved at the refined sub-steps from
    // it, and beaten while that re-solve does not reach it
    plant(&opts.out.join("lambda=0.7"), optimum(0.7) + 0.002, 0.7);
    mark_refined(&sweep, &opts.out, "lambda=0.7", 0.0);
    let outcome = run(&sweep, &opts, &mut Silent).unwrap();
    let report = outcome.certification.unwrap();
    assert_eq!(report.attempts, 1);
    assert_eq!(
        report.beaten,
        [("lambda=0.9".to_string(), "lambda=0.7".to_string())]
    );
    let command = std::fs::read_to_string(job.join("attempts/2/command.txt")).unwrap();
    assert!(
        command.contains("--set strategy.inherit_refinement=true")
            && command.contains("lambda=0.7/solution.json -q"),
        "{command}"
    );
    assert_eq!(text(&outcome.summary, "lambda=0.9", "certified"), "false");
}
