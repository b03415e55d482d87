//! Evaluation cost of the default amputee problem at the built-in guess: constraints
//! (values only), constraints + Jacobian + objective gradient (one derivative pass), and
//! the exact Hessian of the Lagrangian (at a point already evaluated, as Ipopt asks).
//! Plain timing harness: median of repeated runs, printed per case. `GAITOPT_BENCH_REPS`
//! sets the repetitions (default 30) and `GAITOPT_BENCH_SUBSTEPS` the sub-step counts
//! (default `1 4`), e.g. for a run under `valgrind --tool=callgrind`, whose instruction
//! counts do not depend on what else the machine runs.

use gaitopt_ipopt::Problem;
use gaitopt_transcription::guess::initial_guess;
use gaitopt_transcription::GaitNlp;
use std::path::Path;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let cfg = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let reps: usize = std::env::var("GAITOPT_BENCH_REPS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(30);
    let substep_list: Vec<usize> = std::env::var("GAITOPT_BENCH_SUBSTEPS")
        .ok()
        .map(|v| {
            v.split_whitespace()
                .filter_map(|k| k.parse().ok())
                .collect()
        })
        .unwrap_or_else(|| vec![1, 4]);
    for substeps in substep_list {
        let config = gaitopt_solve::load(&cfg, &[format!("substeps={substeps}")]).unwrap();
        let problem = config.problem().unwrap();
        let layout = problem.layout();
        let z = initial_guess(&problem, &layout);
        let mut nlp = GaitNlp::new(problem, z.clone()).unwrap();
        let mut g = vec![0.0; nlp.num_rows()];
        let mut jac = vec![0.0; nlp.pattern().len()];
        let mut grad = vec![0.0; z.len()];
        let (mut values, mut derivs, mut objective) = (Vec::new(), Vec::new(), Vec::new());
        let (mut hessian, mut shared) = (Vec::new(), Vec::new());
        nlp.set_hessian(gaitopt_transcription::HessianModel::Exact);
        let hess_nnz = nlp.hessian_structure().unwrap().len();
        let mut hv = vec![0.0; hess_nnz];
        let lambda: Vec<f64> = (0..nlp.num_rows())
            .map(|i| ((i % 7) as f64 - 3.0) * 0.1)
            .collect();
        for k in 0..reps {
            let mut zk = z.clone();
            zk[8] += 1e-9 * (k as f64 + 1.0); // a new point each time
            let t = Instant::now();
            nlp.evaluate(&zk, false).unwrap();
            nlp.constraint_values(&mut g);
            values.push(t.elapsed().as_secs_f64());
            zk[9] += 1e-9;
            let t = Instant::now();
            nlp.evaluate(&zk, true).unwrap();
            nlp.constraint_values(&mut g);
            nlp.jacobian_values(&mut jac);
            nlp.objective_gradient(&mut grad);
            derivs.push(t.elapsed().as_secs_f64());
            // objective and gradient alone (one derivative pass, no constraint assembly)
            zk[10] += 1e-9;
            let t = Instant::now();
            nlp.evaluate(&zk, true).unwrap();
            let f = nlp.objective_value();
            nlp.objective_gradient(&mut grad);
            objective.push(t.elapsed().as_secs_f64());
            assert!(f.is_finite());
            for (model, times) in [
                (gaitopt_transcription::HessianModel::Exact, &mut hessian),
                (gaitopt_transcription::HessianModel::Shared, &mut shared),
            ] {
                nlp.set_hessian(model);
                nlp.evaluate(&zk, true).unwrap();
                let t = Instant::now();
                nlp.hessian_values(&zk, false, 1.0, &lambda, &mut hv)
                    .unwrap();
                times.push(t.elapsed().as_secs_f64());
            }
        }
        println!(
            "substeps {substeps}: {} unknowns, {} rows, {} Jacobian nonzeros; constraints {:.2} ms, constraints + Jacobian + gradient {:.2} ms, objective + gradient {:.2} ms, Hessian ({hess_nnz} nonzeros) exact {:.1} ms, shared-stage {:.1} ms (median of {reps})",
            z.len(),
            nlp.num_rows(),
            nlp.pattern().len(),
            1e3 * median(values),
            1e3 * median(derivs),
            1e3 * median(objective),
            1e3 * median(hessian),
            1e3 * median(shared)
        );
    }
}
