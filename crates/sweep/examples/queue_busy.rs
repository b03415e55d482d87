//! How busy the worker slots stay when the sweeps of `scripts/figures/all.sh` run from one
//! queue, against the schedule all.sh had before it (Fig. 3A's sweep on every slot, then
//! the others as two streams of one worker process each: `fig3a-passive fig3a-non-amputee
//! figS3-non-amputee fig4a` and `figS3 fig4b`, each sweep with `--reuse` of every folder
//! already there). Busy fraction = sum of the child processes' wall times / (N x wall).
//!
//! The sweeps are the real files of `configs/sweeps/` (their jobs, chains, shared jobs and
//! certification); the solves are a stand-in shell script that sleeps for the sweep's
//! mean job time of the all.sh run recorded in `docs/results.md` (commit 3b20d49: cold and
//! warm-started jobs separately; a certification re-solve as long as a warm job), times
//! `--scale`, and lands on the optimum of a known convex front, so certification re-solves
//! only what the sweep files ask for regardless of the costs (the neighbour starts of
//! `fig4a` and `fig4b`) and keeps none. It measures the scheduling, not the solver.
//!
//! `--spread S` multiplies each job's time by a log-normal factor of mean 1 and log
//! standard deviation S (default 0: every job of a kind takes the mean), drawn from a hash
//! of the job's folder, so that both schedules see the same time for the same job: the
//! recorded times vary widely (warm-started jobs from 1 s to 562 s in one sweep).
//!
//! ```sh
//! cargo run -p gaitopt-sweep --example queue_busy -- [--scale 0.01] [--jobs 2] [--spread 1]
//! ```
//!
//! About 3 minutes of wall time at the default scale, almost all of it sleeping; it is not
//! run by the tests.

use gaitopt_sweep::{plan, run_queue, Listed, Queue, Silent, Stats, Sweep};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Per sweep: mean wall time of a cold and of a warm-started job, seconds (docs/results.md:
/// cold medians as listed; warm = (job time sum - cold jobs) / warm jobs solved).
const TIMES: [(&str, f64, f64); 7] = [
    ("fig3a", 52.8, 13.6),
    ("fig3a-passive", 136.2, 130.7),
    ("fig3a-non-amputee", 878.2, 878.2),
    ("figS3-non-amputee", 365.5, 365.5),
    ("fig4a", 44.2, 38.9),
    ("figS3", 267.1, 39.8),
    ("fig4b", 68.8, 53.7),
];

const FAKE_SOLVE: &str = r#"#!/bin/sh
out=""; init=""; lambda="1.0"
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift ;;
    --init) init="$2"; shift ;;
    --set) case "$2" in lambda=*) lambda="${2#lambda=}" ;; esac; shift ;;
  esac
  shift
done
here="$(dirname "$0")"
job_dir="$out"
case "$out" in */attempts/*) job_dir="${out%/attempts/*}" ;; esac
sweep="$(basename "$(dirname "$job_dir")")"
key="$sweep/$(basename "$job_dir")"
kind=cold; depth=0
if [ -n "$init" ]; then
  kind=warm
  depth=$(awk -F'[][,]' '/decision_vector/ { print $3 + 1; exit }' "$init")
fi
# the job's time: the sweep's mean times a log-normal factor of mean 1 (sigma in
# times/spread) drawn from a hash of the job's path below the schedule's folder, so that
# both schedules see the same time for the same job
rel="${out#"$here"/}"
echo "$(date +%s.%N) start $rel" >> "$here/events.txt"
rel="${rel#*/}"
h=$(printf '%s' "$rel" | cksum | cut -d' ' -f1)
sleep "$(awk -v t="$(cat "$here/times/$sweep.$kind")" -v s="$(cat "$here/times/spread")" -v h="$h" 'BEGIN {
  u1 = (h % 100003 + 0.5) / 100003; u2 = (int(h / 100003) % 99991 + 0.5) / 99991
  z = sqrt(-2 * log(u1)) * cos(6.283185307179586 * u2)
  printf "%.3f", t * exp(s * z - s * s / 2)
}')"
awk -v l="$lambda" -v d="$depth" 'BEGIN {
  t = 1 - (1 - l) / (2 * l); if (t < 0) t = 0
  h = (1 - t) ^ 2 + 0.1; p = t; J = l * h + (1 - l) * p
  printf "{\"decision_vector\": [%.17g, %d],\n", t, d
  printf "\"status\": {\"solver_status\": \"Solve_Succeeded\", \"converged\": true, \"iterations\": 5, \"constraint_violation\": 1e-9, \"seeds_tried\": 1, \"seeds_reaching_best\": 1},\n"
  printf "\"summary\": {\"human_cost_rate\": %.17g, \"prosthesis_cost_rate\": %.17g, \"total_cost_rate\": %.17g, \"objective_weights\": {\"human\": %.17g, \"prosthesis\": %.17g}},\n", h, p, J, l, 1 - l
}' > "$out/solution.json"
printf '"problem": ' >> "$out/solution.json"
cat "$here/problems/$key.json" >> "$out/solution.json"
echo "}" >> "$out/solution.json"
echo "$(date +%s.%N) end ${out#"$here"/}" >> "$here/events.txt"
"#;

/// Idle slot time of the schedule whose children's folders start with `prefix`, from the
/// stand-in's `events.txt`: (all, after the last moment every slot was busy), seconds.
fn idle(root: &Path, prefix: &str, workers: usize) -> (f64, f64) {
    let text = std::fs::read_to_string(root.join("events.txt")).unwrap_or_default();
    let mut events: Vec<(f64, i64)> = text
        .lines()
        .filter_map(|l| {
            let mut it = l.split(' ');
            let t: f64 = it.next()?.parse().ok()?;
            let what = it.next()?;
            let out = it.next()?;
            out.starts_with(prefix)
                .then_some((t, if what == "start" { 1 } else { -1 }))
        })
        .collect();
    events.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let (Some(first), Some(last)) = (events.first(), events.last()) else {
        return (0.0, 0.0);
    };
    let (t0, t1) = (first.0, last.0);
    let (mut running, mut at, mut idle, mut full_until) = (0i64, t0, 0.0, t0);
    let mut idle_at: Vec<(f64, f64)> = Vec::new();
    for (t, d) in events {
        let gap = (workers as i64 - running).max(0) as f64 * (t - at);
        idle += gap;
        idle_at.push((at, gap));
        running += d;
        if running >= workers as i64 {
            full_until = t;
        }
        at = t;
    }
    let tail: f64 = idle_at
        .iter()
        .filter(|(t, _)| *t >= full_until)
        .map(|(_, g)| g)
        .sum();
    let _ = t1;
    (idle, tail)
}

/// What one schedule did.
#[derive(Default)]
struct Measured {
    wall: f64,
    busy: f64,
    processes: usize,
    copied: usize,
    jobs: usize,
}

impl Measured {
    fn add(&mut self, stats: &Stats, copied: usize, jobs: usize) {
        self.busy += stats.busy_seconds;
        self.processes += stats.processes;
        self.copied += copied;
        self.jobs += jobs;
    }
}

/// Runs `names` one after another into `root`, each alone on `workers` slots with
/// `--reuse` of every other folder of `root` that has a summary (as all.sh's `sweep` did).
fn stream(
    names: &[&str],
    sweeps: &[(String, Sweep)],
    root: &Path,
    program: &Path,
    workers: usize,
) -> Measured {
    let mut m = Measured::default();
    for name in names {
        let sweep = &sweeps.iter().find(|(n, _)| n == name).expect("listed").1;
        let mut reuse: Vec<PathBuf> = std::fs::read_dir(root)
            .expect("root")
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.join("summary.json").exists() && p.file_name() != Some(name.as_ref()))
            .collect();
        reuse.sort();
        let queue = Queue {
            program: program.to_path_buf(),
            workers,
            sweeps: vec![Listed {
                sweep,
                out: root.join(name),
                shard: None,
                resume: true,
                reuse,
                certify: true,
            }],
        };
        let (outcomes, stats) = run_queue(&queue, &mut Silent).expect("a sweep");
        m.add(&stats, outcomes[0].counts.reused, outcomes[0].counts.total);
    }
    m
}

fn arg(args: &[String], name: &str, default: f64) -> f64 {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .map(|v| v.parse().expect("a number"))
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scale = arg(&args, "--scale", 0.01);
    let workers = arg(&args, "--jobs", 2.0) as usize;
    let spread = arg(&args, "--spread", 0.0);
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().expect("a temporary folder");
    let root = dir.path();
    let program = root.join("fake-gaitopt");
    std::fs::write(&program, FAKE_SOLVE).expect("the stand-in");
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&program, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    std::fs::create_dir_all(root.join("times")).unwrap();
    std::fs::write(root.join("times/spread"), spread.to_string()).unwrap();
    let mut sweeps = Vec::new();
    for (name, cold, warm) in TIMES {
        let sweep = Sweep::load(&repo.join("configs/sweeps").join(format!("{name}.toml")))
            .expect("a shipped sweep file");
        let p = plan(&sweep, None).expect("its jobs");
        let problems = root.join("problems").join(name);
        std::fs::create_dir_all(&problems).unwrap();
        for (job, problem) in p.jobs.iter().zip(&p.problems) {
            std::fs::write(
                problems.join(format!("{}.json", job.name)),
                problem.to_string(),
            )
            .unwrap();
        }
        for (kind, t) in [("cold", cold), ("warm", warm)] {
            std::fs::write(
                root.join("times").join(format!("{name}.{kind}")),
                format!("{:.3}", t * scale),
            )
            .unwrap();
        }
        sweeps.push((name.to_string(), sweep));
    }

    // before: fig3a on every slot, then two streams of one worker each
    let before_root = root.join("before");
    std::fs::create_dir_all(&before_root).unwrap();
    let t0 = Instant::now();
    let mut before = stream(&["fig3a"], &sweeps, &before_root, &program, workers);
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| {
            stream(
                &[
                    "fig3a-passive",
                    "fig3a-non-amputee",
                    "figS3-non-amputee",
                    "fig4a",
                ],
                &sweeps,
                &before_root,
                &program,
                1,
            )
        });
        let b = s.spawn(|| stream(&["figS3", "fig4b"], &sweeps, &before_root, &program, 1));
        (a.join().unwrap(), b.join().unwrap())
    });
    before.wall = t0.elapsed().as_secs_f64();
    for m in [a, b] {
        before.busy += m.busy;
        before.processes += m.processes;
        before.copied += m.copied;
        before.jobs += m.jobs;
    }

    // now: one queue
    let queue = Queue {
        program: program.clone(),
        workers,
        sweeps: sweeps
            .iter()
            .map(|(name, sweep)| Listed {
                sweep,
                out: root.join("queue").join(name),
                shard: None,
                resume: true,
                reuse: Vec::new(),
                certify: true,
            })
            .collect(),
    };
    let t0 = Instant::now();
    let (outcomes, stats) = run_queue(&queue, &mut Silent).expect("the queue");
    let mut now = Measured {
        wall: t0.elapsed().as_secs_f64(),
        ..Measured::default()
    };
    now.add(
        &stats,
        outcomes.iter().map(|o| o.counts.reused).sum(),
        outcomes.iter().map(|o| o.counts.total).sum(),
    );

    println!(
        "the sweeps of all.sh on {workers} worker slots, stand-in solves at {scale} x the recorded mean job times, spread {spread}"
    );
    println!("(times below scaled back to real seconds: measured / {scale})");
    println!("| schedule | wall | child processes | their wall times | busy fraction | idle slot time (of it at the end) | jobs copied |");
    println!("|---|---|---|---|---|---|---|");
    for (label, m, prefix) in [
        ("before: fig3a, then two streams", &before, "before/"),
        ("one queue", &now, "queue/"),
    ] {
        let (all, tail) = idle(root, prefix, workers);
        println!(
            "| {label} | {:.0} s | {} | {:.0} s | {:.1}% | {:.0} s ({:.0} s) | {} of {} |",
            m.wall / scale,
            m.processes,
            m.busy / scale,
            100.0 * m.busy / (workers as f64 * m.wall),
            all / scale,
            tail / scale,
            m.copied,
            m.jobs
        );
    }
}
