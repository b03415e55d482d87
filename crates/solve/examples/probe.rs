//! Development probe: one seed of a config, printing progress.
use gaitopt_ipopt::IterationInfo;
use gaitopt_solve::run::{Progress, StageResult};

struct P;
impl Progress for P {
    fn iteration(&mut self, seed: u32, stage: &str, i: &IterationInfo) {
        if i.iteration % 20 == 0 {
            eprintln!(
                "{seed} {stage} {} obj {:.5e} pr {:.2e} du {:.2e} {}",
                i.iteration, i.objective, i.inf_pr, i.inf_du, i.restoration
            );
        }
    }
    fn stage_done(&mut self, seed: u32, stage: &str, r: &StageResult) {
        eprintln!(
            "{seed} {stage}: {} it {} obj {} viol {:.2e} wall {:.1}s eval {:.1}s",
            r.status,
            r.iterations,
            r.objective,
            r.violation,
            r.wall.as_secs_f64(),
            r.eval.as_secs_f64()
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let config = gaitopt_solve::load(std::path::Path::new(&args[0]), &args[1..]).unwrap();
    sizes(&config);
    if std::env::var("SIZES_ONLY").is_ok() {
        return;
    }
    let out = gaitopt_solve::solve(&config, None, &mut P).unwrap();
    eprintln!(
        "best seed {} converged {}",
        out.best().seed,
        out.best().converged
    );
}

#[allow(dead_code)]
fn sizes(config: &gaitopt_solve::Config) {
    let problem = config.problem().unwrap();
    let layout = gaitopt_transcription::Layout {
        phases: 8,
        segments: problem.segments,
        nx: problem.nx(),
        nu: problem.nu(),
    };
    let z = gaitopt_transcription::guess::initial_guess(&problem, &layout);
    let nlp = gaitopt_transcription::GaitNlp::new(problem, z).unwrap();
    let mut counts = std::collections::BTreeMap::new();
    for k in &nlp.rows().kind {
        *counts.entry(k.as_str()).or_insert(0) += 1;
    }
    eprintln!(
        "vars {} rows {} nnz {} {:?}",
        layout.len(),
        nlp.num_rows(),
        nlp.pattern().len(),
        counts
    );
}
