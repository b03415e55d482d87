//! A full cold solve of the default paper case from the built-in guess, one seed: wall
//! time, iterations and the share of time in Ipopt against evaluations, repeated
//! `GAITOPT_BENCH_RUNS` times (default 3) with the median printed.
//! Run: `cargo bench -p gaitopt-solve --bench cold_solve`; `GAITOPT_BENCH_SET` adds
//! config overrides separated by spaces (e.g. `strategy.hessian_substeps=2`).

use gaitopt_ipopt::IterationInfo;
use gaitopt_solve::run::{Progress, StageResult};

/// Adds up the time of every stage and the part spent in evaluations.
#[derive(Default)]
struct Times {
    wall: f64,
    eval: f64,
}

impl Progress for Times {
    fn iteration(&mut self, _: u32, _: &str, _: &IterationInfo) {}
    fn stage_done(&mut self, _: u32, _: &str, r: &StageResult) {
        self.wall += r.wall.as_secs_f64();
        self.eval += r.eval.as_secs_f64();
    }
}
use std::path::Path;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let cfg = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let mut sets = vec!["seeds=1".to_string(), "strategy.starts=1".to_string()];
    if let Ok(extra) = std::env::var("GAITOPT_BENCH_SET") {
        sets.extend(extra.split_whitespace().map(str::to_string));
    }
    println!("overrides: {}", sets.join(" "));
    let config = gaitopt_solve::load(&cfg, &sets).unwrap();
    let runs: usize = std::env::var("GAITOPT_BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let mut walls = Vec::new();
    for run in 0..runs {
        let mut times = Times::default();
        let out = gaitopt_solve::solve(&config, None, &mut times).unwrap();
        let best = out.best();
        let r: &StageResult = &best.result;
        let wall = out.wall.as_secs_f64();
        walls.push(wall);
        println!(
            "run {run}: {} (converged {}), {} iterations over all stages, objective {:.6}, wall {:.1} s, {:.0}% in Ipopt, {:.0}% in evaluations",
            r.status,
            best.converged,
            best.iterations,
            r.objective,
            wall,
            100.0 * (times.wall - times.eval) / times.wall,
            100.0 * times.eval / times.wall
        );
    }
    println!(
        "cold solve, default case, 1 seed: median wall {:.1} s over {runs} runs",
        median(walls)
    );
}
