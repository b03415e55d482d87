//! The whole NLP's exact first derivatives (objective gradient and constraint Jacobian)
//! agree with central finite differences on the default amputee problem.

use gaitopt_transcription::guess::{initial_guess, perturb};
use gaitopt_transcription::GaitNlp;
use std::path::Path;

fn config_path() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml")
}

fn check_at(seed: u64, substeps: usize) {
    let config = gaitopt_solve::load(&config_path(), &[format!("substeps={substeps}")]).unwrap();
    let problem = config.problem().unwrap();
    let layout = problem.layout();
    assert_eq!(layout.len(), 1544);
    let z0 = initial_guess(&problem, &layout);
    let mut nlp = GaitNlp::new(problem, z0.clone()).unwrap();
    let z = {
        let (lo, hi) = nlp.variable_bounds();
        perturb(&z0, &layout, (lo, hi), seed, 13)
    };
    let m = nlp.num_rows();
    nlp.evaluate(&z, true).unwrap();
    let mut grad = vec![0.0; z.len()];
    nlp.objective_gradient(&mut grad);
    let nnz = nlp.pattern().len();
    let mut jac = vec![0.0; nnz];
    nlp.jacobian_values(&mut jac);
    let pattern = nlp.pattern().to_vec();
    // dense Jacobian columns from the sparse values
    let mut by_col: Vec<Vec<(usize, f64)>> = vec![Vec::new(); z.len()];
    for (&(r, c), &v) in pattern.iter().zip(&jac) {
        by_col[c].push((r, v));
    }
    let (mut gp, mut gm) = (vec![0.0; m], vec![0.0; m]);
    let mut worst = 0.0_f64;
    let mut worst_grad = 0.0_f64;
    // every duration and a spread of node variables
    let cols: Vec<usize> = (0..8).chain((8..z.len()).step_by(7)).collect();
    for &c in &cols {
        let h = 1e-6 * (1.0 + z[c].abs());
        let mut zp = z.clone();
        zp[c] += h;
        nlp.evaluate(&zp, false).unwrap();
        let fp = nlp.objective_value();
        nlp.constraint_values(&mut gp);
        let mut zm = z.clone();
        zm[c] -= h;
        nlp.evaluate(&zm, false).unwrap();
        let fm = nlp.objective_value();
        nlp.constraint_values(&mut gm);
        let fd_grad = (fp - fm) / (2.0 * h);
        let e = (fd_grad - grad[c]).abs() / (1.0 + grad[c].abs());
        worst_grad = worst_grad.max(e);
        let mut exact = vec![0.0; m];
        for &(r, v) in &by_col[c] {
            exact[r] = v;
        }
        for r in 0..m {
            let fd = (gp[r] - gm[r]) / (2.0 * h);
            let e = (fd - exact[r]).abs() / (1.0 + exact[r].abs());
            assert!(
                e < 1e-4,
                "column {c} row {r} ({:?}): exact {} vs fd {fd}",
                nlp.rows().kind[r],
                exact[r]
            );
            worst = worst.max(e);
        }
    }
    assert!(worst_grad < 1e-5, "objective gradient error {worst_grad}");
    eprintln!(
        "seed {seed}: worst Jacobian error {worst:.2e}, worst gradient error {worst_grad:.2e}"
    );
}

#[test]
fn nlp_derivatives_match_finite_differences_at_the_guess() {
    check_at(0, 1);
}

#[test]
fn nlp_derivatives_match_finite_differences_at_perturbed_points() {
    check_at(3, 2);
}
