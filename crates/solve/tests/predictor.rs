//! The predictor along the front (`strategy.lambda_predictor`): the tangent of the
//! primal-dual solution in lambda, from the KKT system, moves a solution at lambda_0 much
//! closer to the solution at lambda_1 than the solution itself is (to first order the
//! distance falls from O(d lambda) to O(d lambda^2)), on a reduced problem.

use gaitopt_solve::{predict::predict, solve, Config, Quiet, WarmStart};
use gaitopt_transcription::{GaitNlp, HessianModel};
use std::path::Path;

fn config(lambda: f64) -> Config {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/paper/amputee.toml");
    let sets: Vec<String> = [
        "seeds=1",
        "segments=2",
        "substeps=2",
        "strategy.starts=1",
        "solver.tol=1e-10",
        &format!("lambda={lambda}"),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    gaitopt_solve::load(&path, &sets).unwrap()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn the_tangent_step_lands_much_closer_to_the_neighbouring_solution_than_the_solution_itself() {
    let (l0, l1) = (0.5, 0.52);
    let c0 = config(l0);
    let s0 = solve(&c0, None, &mut Quiet).unwrap();
    let b0 = s0.best();
    assert!(b0.converged, "{}", b0.result.status);
    let m0 = b0.result.multipliers.clone().expect("multipliers");
    let c1 = config(l1);
    let warm = WarmStart {
        x: b0.result.x.clone(),
        multipliers: Some(m0.clone()),
        source_lambda: None,
    };
    let s1 = solve(&c1, Some(warm), &mut Quiet).unwrap();
    let b1 = s1.best();
    assert!(b1.converged, "{}", b1.result.status);
    let problem1 = c1.problem().unwrap();
    let (x_pred, _) = predict(&c1, &problem1, &b0.result.x, &m0, l0).unwrap();
    let plain = distance(&b0.result.x, &b1.result.x);
    let predicted = distance(&x_pred, &b1.result.x);
    // the multipliers' tangent itself (the predictor moves only the equality rows' ones)
    let mut nlp = GaitNlp::new(c0.problem().unwrap(), b0.result.x.clone()).unwrap();
    nlp.set_hessian(HessianModel::Shared);
    let t = nlp.lambda_tangent(&b0.result.x, &m0).unwrap();
    let y_pred: Vec<f64> =
        m0.g.iter()
            .zip(&t.dy)
            .map(|(y, d)| y + (l1 - l0) * d)
            .collect();
    let m1 = b1.result.multipliers.as_ref().unwrap();
    let (plain_y, predicted_y) = (distance(&m0.g, &m1.g), distance(&y_pred, &m1.g));
    eprintln!(
        "lambda {l0} -> {l1}: |x0 - x1| = {plain:.3e}, |x_pred - x1| = {predicted:.3e}; \
         |y0 - y1| = {plain_y:.3e}, |y_pred - y1| = {predicted_y:.3e}"
    );
    assert!(plain > 1e-4, "the step must move the solution: {plain}");
    assert!(predicted < 0.25 * plain, "{predicted} vs {plain}");
    assert!(predicted_y < 0.5 * plain_y, "{predicted_y} vs {plain_y}");
}
