//! Several sweeps from one queue of worker processes, with a stand-in for `gaitopt solve`:
//! a shell script that appends `start <out>` and `end <out>` to `events.txt` beside it (so
//! the order of the children and how many ran at once can be read back), sleeps 0.05 s (1 s
//! where a `slow-<speed>` file is beside it), and "solves" a weighted-sum problem on a
//! known front (`h = (1 - t)^2 + 0.1`, `p = t`, `t` the optimum of the job's lambda). It
//! fails (not converged, exit 4 as `gaitopt solve`) where a `fail-<lambda>-<speed>` file is beside it. Its
//! decision vector is `[lambda, speed, d]`, `d` one more than its warm start's (0 when
//! cold), so the start shows in the result. It records the job's resolved config, which the
//! test writes to `problems/<sweep folder>/<job>.json`, as `gaitopt solve` does.

#![cfg(unix)]

mod common;

use common::{repo, solver_script, stand_in, StandIn};

use gaitopt_sweep::certify::AttemptEvent;
use gaitopt_sweep::{
    plan, run, run_queue, Counts, Job, Listed, Observer, Queue, Row, RunError, RunOptions, Silent,
    Summary, Sweep,
};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::Path;

const FAKE_SOLVE: &str = r#"here="$(dirname "$0")"
job_dir="$out"
case "$out" in */attempts/*) job_dir="${out%/attempts/*}" ;; esac
key="$(basename "$(dirname "$job_dir")")/$(basename "$job_dir")"
rel="${out#"$here"/}"
echo "start $rel" >> "$here/events.txt"
if [ -f "$here/slow-$speed" ]; then sleep 1; else sleep 0.05; fi
depth=0
if [ -n "$init" ]; then
  depth=$(awk -F'[][,]' '/decision_vector/ { print $4 + 1; exit }' "$init")
fi
converged=true; status=Solve_Succeeded; code=0
if [ -f "$here/fail-$lambda-$speed" ]; then converged=false; status=Maximum_Iterations_Exceeded; code=4; fi
echo "init=$init"
awk -v l="$lambda" -v s="$speed" -v d="$depth" -v c="$converged" -v st="$status" 'BEGIN {
  t = 1 - (1 - l) / (2 * l); if (t < 0) t = 0
  h = (1 - t) ^ 2 + 0.1; p = t; J = l * h + (1 - l) * p
  printf "{\"decision_vector\": [%s, %s, %d],\n", l, s, d
  printf "\"status\": {\"solver_status\": \"%s\", \"converged\": %s, \"iterations\": 5, \"constraint_violation\": 1e-9, \"seeds_tried\": 1, \"seeds_reaching_best\": 1, \"wall_seconds\": 0.5},\n", st, c
  printf "\"summary\": {\"human_cost_rate\": %.17g, \"prosthesis_cost_rate\": %.17g, \"total_cost_rate\": %.17g, \"objective_weights\": {\"human\": %.17g, \"prosthesis\": %.17g}},\n", h, p, J, l, 1 - l
}' > "$out/solution.json"
printf '"problem": ' >> "$out/solution.json"
cat "$here/problems/$key.json" >> "$out/solution.json"
echo "}" >> "$out/solution.json"
echo "end $rel" >> "$here/events.txt"
exit $code
"#;

type Fixture = StandIn;

fn fixture() -> Fixture {
    stand_in(&solver_script(FAKE_SOLVE))
}

/// Sweep `a`: two chains along lambda (speed 1.1 and 1.3). Sweep `b`: speed 1.3 (lambda
/// 0.1-0.3 are `a`'s jobs, 0.4 is new) and 1.5. Both certify: speed is a varied numeric
/// key besides the continuation key, so every job is also re-solved from its neighbours'.
const A: &str = "speed = [1.1, 1.3]\nlambda = [0.1, 0.2, 0.3]\n";
const B: &str = "speed = [1.3, 1.5]\nlambda = [0.1, 0.2, 0.3, 0.4]\n";
/// Sweep `c`: `a`'s and `b`'s problems at lambda 0.1 and 0.2 (speed 1.3), started another
/// way (from 0.05): nothing to copy.
const C: &str = "speed = [1.3]\nlambda = [0.05, 0.1, 0.2]\n";

impl Fixture {
    fn sweep(&self, name: &str, vary: &str) -> Sweep {
        self.sweep_with(name, "", vary)
    }

    /// A sweep with more top-level lines (`top`) than the continuation key.
    fn sweep_with(&self, name: &str, top: &str, vary: &str) -> Sweep {
        let base = repo().join("configs/paper/amputee.toml");
        let text = format!("base = {base:?}\ncontinuation = \"lambda\"\n{top}[vary]\n{vary}");
        let sweep = Sweep::parse(&text, &self.root.join(format!("{name}.toml"))).unwrap();
        // what the stand-in records as each job's config
        let p = plan(&sweep, None).unwrap();
        let dir = self.root.join("problems").join(name);
        std::fs::create_dir_all(&dir).unwrap();
        for (job, problem) in p.jobs.iter().zip(&p.problems) {
            std::fs::write(dir.join(format!("{}.json", job.name)), problem.to_string()).unwrap();
        }
        sweep
    }

    fn listed<'a>(&self, sweep: &'a Sweep, out: &str) -> Listed<'a> {
        Listed {
            sweep,
            out: self.root.join(out),
            shard: None,
            resume: false,
            reuse: Vec::new(),
            certify: true,
        }
    }

    fn queue<'a>(&self, workers: usize, sweeps: Vec<Listed<'a>>) -> Queue<'a> {
        Queue {
            program: self.program.clone(),
            workers,
            sweeps,
        }
    }

    fn options(&self, out: &str, reuse: &[&str]) -> RunOptions {
        RunOptions {
            program: self.program.clone(),
            out: self.root.join(out),
            workers: 2,
            shard: None,
            resume: false,
            reuse: reuse.iter().map(|r| self.root.join(r)).collect(),
            certify: true,
        }
    }

    fn touch(&self, name: &str) {
        std::fs::write(self.root.join(name), "").unwrap();
    }

    /// `events.txt` as (`start` or `end`, the child's `--out` relative to the root).
    fn events(&self) -> Vec<(String, String)> {
        std::fs::read_to_string(self.root.join("events.txt"))
            .unwrap_or_default()
            .lines()
            .map(|l| {
                let (what, out) = l.split_once(' ').unwrap();
                (what.to_string(), out.to_string())
            })
            .collect()
    }

    fn clear_events(&self) {
        let _ = std::fs::remove_file(self.root.join("events.txt"));
    }
}

/// Every file under `dir`, relative, with its text: paths under the fixture's root written
/// relative to `root_out` (the folder of the run), `process_seconds` lines dropped.
fn tree(dir: &Path, run_root: &Path) -> BTreeMap<String, String> {
    fn walk(d: &Path, base: &Path, run_root: &Path, out: &mut BTreeMap<String, String>) {
        let mut entries: Vec<_> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, base, run_root, out);
            } else {
                let text = std::fs::read_to_string(&p).unwrap();
                let text = text.replace(&run_root.display().to_string(), "<run>");
                let text: Vec<&str> = text
                    .lines()
                    .filter(|l| !l.contains("process_seconds"))
                    .collect();
                let rel = p.strip_prefix(base).unwrap().display().to_string();
                out.insert(rel, text.join("\n"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, run_root, &mut out);
    out
}

fn cell(s: &Summary, job: &str, col: &str) -> String {
    let row = s.rows.iter().find(|r| r.job == job).unwrap();
    match row.get(col) {
        None => String::new(),
        Some(serde_json::Value::String(v)) => v.clone(),
        Some(v) => v.to_string(),
    }
}

/// What an observer saw, in order: `(sweep, what, job, copied)`.
#[derive(Default)]
struct Recorder {
    seen: Vec<(usize, &'static str, String, bool)>,
}

impl Observer for Recorder {
    fn planned(&mut self, _counts: &Counts) {}
    fn started(&mut self, sweep: usize, job: &Job, _init: Option<&str>, _c: &Counts) {
        self.seen.push((sweep, "started", job.name.clone(), false));
    }
    fn finished(&mut self, sweep: usize, row: &Row, from: Option<&Path>, _c: &Counts) {
        self.seen
            .push((sweep, "finished", row.job.clone(), from.is_some()));
    }
    fn certify_round(&mut self, sweep: usize, round: usize, _attempts: usize) {
        self.seen.push((sweep, "round", round.to_string(), false));
    }
    fn attempt_finished(&mut self, sweep: usize, a: &AttemptEvent) {
        self.seen.push((sweep, "attempt", a.job.clone(), false));
    }
}

impl Recorder {
    fn position(&self, sweep: usize, what: &str, job: &str) -> usize {
        self.seen
            .iter()
            .position(|(s, w, j, _)| *s == sweep && *w == what && j == job)
            .unwrap_or_else(|| panic!("no {what} {job} of sweep {sweep}: {:?}", self.seen))
    }
}

#[test]
fn one_queue_writes_the_files_of_the_sweeps_run_one_after_another() {
    let f = fixture();
    // a's lambda 0.2 at speed 1.3 fails, and so does b's (the same problem): 0.3 then
    // starts from 0.1 in both sweeps, so b's 0.3 is a's 0.3 again
    f.touch("fail-0.2-1.3");
    let (a, b, c) = (f.sweep("a", A), f.sweep("b", B), f.sweep("c", C));

    // today's way: a, then b with --reuse of a, then c with --reuse of both
    let seq_a = run(&a, &f.options("seq/a", &[]), &mut Silent).unwrap();
    let seq_b = run(&b, &f.options("seq/b", &["seq/a"]), &mut Silent).unwrap();
    let seq_c = run(&c, &f.options("seq/c", &["seq/a", "seq/b"]), &mut Silent).unwrap();

    let listed = vec![
        f.listed(&a, "queue/a"),
        f.listed(&b, "queue/b"),
        f.listed(&c, "queue/c"),
    ];
    let (outcomes, stats) = run_queue(&f.queue(2, listed), &mut Silent).unwrap();

    let runs = [("a", &seq_a), ("b", &seq_b), ("c", &seq_c)];
    for ((name, seq), q) in runs.into_iter().zip(&outcomes) {
        assert_eq!(seq.summary.rows, q.summary.rows, "{name}: summary rows");
        assert_eq!(seq.counts, q.counts, "{name}: counts");
        assert_eq!(seq.certification, q.certification, "{name}: certification");
        let seq_tree = tree(&f.root.join("seq").join(name), &f.root.join("seq"));
        let q_tree = tree(&f.root.join("queue").join(name), &f.root.join("queue"));
        assert_eq!(
            seq_tree.keys().collect::<Vec<_>>(),
            q_tree.keys().collect::<Vec<_>>(),
            "{name}: the same files"
        );
        for (file, text) in &seq_tree {
            if file == "summary.json" {
                // in one queue each sweep is also checked against the others' solutions
                // (none beats another here): the summary names them, and is otherwise equal
                let mut seq: Value = serde_json::from_str(text).unwrap();
                let mut q: Value = serde_json::from_str(&q_tree[file]).unwrap();
                assert_eq!(seq["certify"]["against"], json!([]), "{name}");
                let others: Vec<String> = ["a", "b", "c"]
                    .iter()
                    .filter(|o| **o != name)
                    .map(|o| format!("<run>/{o}"))
                    .collect();
                assert_eq!(q["certify"]["against"], json!(others), "{name}");
                seq["certify"]["against"].take();
                q["certify"]["against"].take();
                assert_eq!(seq, q, "{name}/{file}");
                continue;
            }
            assert_eq!(text, &q_tree[file], "{name}/{file}");
        }
    }
    let b_out = &outcomes[1];
    assert_eq!(b_out.counts.reused, 2, "b's 0.1 and 0.3 at speed 1.3");
    let s = &b_out.summary;
    assert_eq!(cell(s, "speed=1.3_lambda=0.2", "converged"), "false");
    assert_eq!(
        cell(s, "speed=1.3_lambda=0.3", "init"),
        "speed=1.3_lambda=0.1",
        "from the last converged job, past the failed 0.2"
    );
    assert_eq!(
        cell(s, "speed=1.3_lambda=0.4", "init"),
        "speed=1.3_lambda=0.3"
    );
    assert_eq!(
        cell(s, "speed=1.5_lambda=0.2", "init"),
        "speed=1.5_lambda=0.1"
    );
    let facts =
        std::fs::read_to_string(f.root.join("queue/b/speed=1.3_lambda=0.3/job.json")).unwrap();
    assert!(
        facts.contains(
            &f.root
                .join("queue/a/speed=1.3_lambda=0.3")
                .display()
                .to_string()
        ),
        "{facts}"
    );
    let report = b_out.certification.as_ref().unwrap();
    assert!(
        report.attempts > 0,
        "b's certification re-solved its jobs from neighbours"
    );
    let b_tree = tree(&f.root.join("queue/b"), &f.root.join("queue"));
    assert!(b_tree["speed=1.3_lambda=0.1/job.json"].contains("reused_from"));
    assert!(b_tree.keys().any(|k| k.contains("/attempts/1/")));
    assert_eq!(outcomes[2].counts.reused, 0, "c's jobs start another way");
    assert!(stats.processes > 0 && stats.busy_seconds > 0.0);
}

#[test]
fn a_shared_job_is_solved_once_and_copied_as_soon_as_its_source_ends() {
    let f = fixture();
    f.touch("slow-1.1"); // a's other chain: 1 s per job
    let (a, b) = (f.sweep("a", A), f.sweep("b", B));
    let queue = f.queue(2, vec![f.listed(&a, "a"), f.listed(&b, "b")]);
    let mut seen = Recorder::default();
    let (outcomes, _) = run_queue(&queue, &mut seen).unwrap();

    let starts: Vec<String> = f
        .events()
        .into_iter()
        .filter(|(w, o)| w == "start" && !o.contains("/attempts/"))
        .map(|(_, o)| o)
        .collect();
    for lambda in ["0.1", "0.2", "0.3"] {
        let job = format!("speed=1.3_lambda={lambda}");
        let solved = |sweep: &str| {
            starts
                .iter()
                .filter(|o| **o == format!("{sweep}/{job}"))
                .count()
        };
        assert_eq!((solved("a"), solved("b")), (1, 0), "{job}: {starts:?}");
        let facts = std::fs::read_to_string(f.root.join("b").join(&job).join("job.json")).unwrap();
        assert!(facts.contains("reused_from"), "{facts}");
        assert_eq!(
            std::fs::read_to_string(f.root.join("b").join(&job).join("solution.json")).unwrap(),
            std::fs::read_to_string(f.root.join("a").join(&job).join("solution.json")).unwrap()
        );
    }
    assert_eq!(
        starts.len(),
        6 + 5,
        "a's 6 jobs and b's other 5: {starts:?}"
    );
    assert_eq!(outcomes[1].counts.reused, 3);
    assert_eq!(outcomes[1].counts.done, 8);

    // the copies did not wait for sweep a to end: the last one came before a's slow chain
    // ended, and before a's certification began
    let last_copy = seen.position(1, "finished", "speed=1.3_lambda=0.3");
    assert!(seen.seen[last_copy].3, "a copy");
    assert!(last_copy < seen.position(0, "finished", "speed=1.1_lambda=0.3"));
    assert!(last_copy < seen.position(0, "round", "1"));
    // a's certification began once a's jobs were done; b's, while a's slow chain ran
    assert!(seen.position(0, "round", "1") > seen.position(0, "finished", "speed=1.1_lambda=0.3"));
    assert!(seen.position(1, "round", "1") < seen.position(0, "finished", "speed=1.1_lambda=0.3"));
}

/// Replays `events` and checks chain order and the number of children at once.
fn check_order_and_limit(f: &Fixture, sweeps: &[(&str, &Sweep)], workers: usize) -> usize {
    let events = f.events();
    let at = |what: &str, out: &str| events.iter().position(|(w, o)| w == what && o == out);
    for (name, sweep) in sweeps {
        let p = plan(sweep, None).unwrap();
        for chain in &p.chains {
            for pair in chain.windows(2) {
                let (prev, next) = (&p.jobs[pair[0]].name, &p.jobs[pair[1]].name);
                let (prev, next) = (format!("{name}/{prev}"), format!("{name}/{next}"));
                if let (Some(end), Some(start)) = (at("end", &prev), at("start", &next)) {
                    assert!(
                        end < start,
                        "{next} started before {prev} ended: {events:?}"
                    );
                }
            }
        }
        // a sweep's re-solves start after every job of it has ended
        let last_end = events
            .iter()
            .rposition(|(w, o)| {
                w == "end" && o.starts_with(&format!("{name}/")) && !o.contains("/attempts/")
            })
            .unwrap();
        let first_attempt = events.iter().position(|(w, o)| {
            w == "start" && o.starts_with(&format!("{name}/")) && o.contains("/attempts/")
        });
        if let Some(first) = first_attempt {
            assert!(
                first > last_end,
                "{name}: a re-solve before the chains ended"
            );
        }
    }
    let (mut now, mut most) = (0usize, 0usize);
    for (what, _) in &events {
        if what == "start" {
            now += 1;
            most = most.max(now);
        } else {
            now -= 1;
        }
    }
    assert_eq!(now, 0);
    assert!(
        most <= workers,
        "{most} children at once with {workers} workers"
    );
    most
}

#[test]
fn jobs_start_after_their_chain_predecessor_and_never_more_than_n_at_once() {
    for workers in [2, 3] {
        let f = fixture();
        f.touch("slow-1.5");
        let (a, b) = (f.sweep("a", A), f.sweep("b", B));
        let queue = f.queue(workers, vec![f.listed(&a, "a"), f.listed(&b, "b")]);
        let (_, stats) = run_queue(&queue, &mut Silent).unwrap();
        let most = check_order_and_limit(&f, &[("a", &a), ("b", &b)], workers);
        assert_eq!(most, workers, "the slots are used: {:?}", f.events());
        assert_eq!(stats.most_at_once, most);
        assert!(stats.busy_fraction() > 0.0 && stats.busy_fraction() <= 1.0);
    }
}

#[test]
fn resume_reruns_only_missing_jobs_of_every_sweep() {
    let f = fixture();
    let (a, b) = (f.sweep("a", A), f.sweep("b", B));
    let mut listed = vec![f.listed(&a, "a"), f.listed(&b, "b")];
    let (first, _) = run_queue(&f.queue(2, listed.clone()), &mut Silent).unwrap();
    for gone in ["a/speed=1.1_lambda=0.2", "b/speed=1.5_lambda=0.3"] {
        std::fs::remove_dir_all(f.root.join(gone)).unwrap();
    }
    f.clear_events();
    for l in &mut listed {
        l.resume = true;
    }
    let (second, _) = run_queue(&f.queue(2, listed), &mut Silent).unwrap();
    let mut solved: Vec<String> = f
        .events()
        .into_iter()
        .filter(|(w, o)| w == "start" && !o.contains("/attempts/"))
        .map(|(_, o)| o)
        .collect();
    solved.sort();
    assert_eq!(solved, ["a/speed=1.1_lambda=0.2", "b/speed=1.5_lambda=0.3"]);
    assert_eq!(second[0].counts.resumed, 5);
    assert_eq!(second[1].counts.resumed, 7);
    for (x, y) in first.iter().zip(&second) {
        assert_eq!(x.summary.rows, y.summary.rows);
    }
    assert_eq!(Summary::read(&f.root.join("b")).unwrap().rows.len(), 8);
}

#[test]
fn a_failed_job_affects_only_its_own_chain() {
    let f = fixture();
    f.touch("fail-0.2-1.1");
    let (a, b) = (f.sweep("a", A), f.sweep("b", B));
    let queue = f.queue(2, vec![f.listed(&a, "a"), f.listed(&b, "b")]);
    let (outcomes, _) = run_queue(&queue, &mut Silent).unwrap();
    let s = &outcomes[0].summary;
    assert_eq!(outcomes[0].counts.failed, 1);
    assert_eq!(
        cell(s, "speed=1.1_lambda=0.3", "init"),
        "speed=1.1_lambda=0.1",
        "from the last converged job, past the failure"
    );
    assert_eq!(cell(s, "speed=1.1_lambda=0.3", "converged"), "true");
    assert_eq!(
        cell(s, "speed=1.3_lambda=0.3", "init"),
        "speed=1.3_lambda=0.2"
    );
    assert_eq!(outcomes[1].counts.failed, 0);
    assert_eq!(outcomes[1].counts.reused, 3);
}

/// `heads_along = "speed"` from 1.3: the chains at 1.1 and 1.5 start from 1.3's first job,
/// 0.9's from 1.1's, each after it has ended; when a head fails, its children start cold.
#[test]
fn chain_heads_start_from_their_neighbour_along_heads_along() {
    const VARY: &str = "speed = [0.9, 1.1, 1.3, 1.5]\nlambda = [0.1, 0.2]\n";
    const TOP: &str = "heads_along = \"speed\"\nheads_from = 1.3\ncertify = false\n";
    for fail_root in [false, true] {
        let f = fixture();
        if fail_root {
            f.touch("fail-0.1-1.3");
        }
        let sweep = f.sweep_with("h", TOP, VARY);
        let (outcomes, _) =
            run_queue(&f.queue(2, vec![f.listed(&sweep, "h")]), &mut Silent).unwrap();
        let s = &outcomes[0].summary;
        let expected = [
            ("speed=1.3_lambda=0.1", ""),
            ("speed=1.1_lambda=0.1", "speed=1.3_lambda=0.1"),
            ("speed=1.5_lambda=0.1", "speed=1.3_lambda=0.1"),
            ("speed=0.9_lambda=0.1", "speed=1.1_lambda=0.1"),
            ("speed=0.9_lambda=0.2", "speed=0.9_lambda=0.1"),
        ];
        for (job, init) in expected {
            let init = if fail_root && init == "speed=1.3_lambda=0.1" {
                ""
            } else {
                init
            };
            assert_eq!(
                cell(s, job, "init"),
                init,
                "{job} (root failed: {fail_root})"
            );
        }
        // the start shows in the decision vector: one more than the warm start's
        let depth = |job: &str| {
            let text =
                std::fs::read_to_string(f.root.join("h").join(job).join("solution.json")).unwrap();
            let doc: serde_json::Value = serde_json::from_str(&text).unwrap();
            doc["decision_vector"][2].as_i64().unwrap()
        };
        let shift = if fail_root { 1 } else { 0 };
        assert_eq!(depth("speed=0.9_lambda=0.2"), 3 - shift);
        // a head starts only after its parent head has ended
        let events = f.events();
        let at = |what: &str, job: &str| {
            events
                .iter()
                .position(|(w, o)| w == what && o == &format!("h/{job}"))
                .unwrap()
        };
        for (job, parent) in &expected[1..4] {
            assert!(at("end", parent) < at("start", job), "{job}: {events:?}");
        }
    }
}

#[test]
fn bad_queues_are_refused_before_any_work_starts() {
    let f = fixture();
    let a = f.sweep("a", A);
    let same = f.queue(2, vec![f.listed(&a, "x"), f.listed(&a, "./x")]);
    match run_queue(&same, &mut Silent) {
        Err(RunError::SameFolder { out, .. }) => assert!(out.ends_with("x"), "{out}"),
        other => panic!("{:?}", other.map(|_| ())),
    }
    let base = repo().join("configs/paper/amputee.toml");
    let bad = Sweep::parse(
        &format!("base = {base:?}\n[vary]\nlambda = [0.5, 1.5]\n"),
        &f.root.join("bad.toml"),
    )
    .unwrap();
    let queue = f.queue(2, vec![f.listed(&a, "a"), f.listed(&bad, "bad")]);
    let err = run_queue(&queue, &mut Silent).map(|_| ()).unwrap_err();
    let text = format!("{err}");
    assert!(
        text.starts_with(&format!(
            "{}: job lambda=1.5",
            f.root.join("bad.toml").display()
        )),
        "{text}"
    );
    assert!(!f.root.join("a").exists(), "work started before validation");
    assert!(f.events().is_empty());
}
