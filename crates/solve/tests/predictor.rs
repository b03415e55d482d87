//! The predictor along the front (`strategy.lambda_predictor`): the tangent of the
//! primal-dual solution in lambda, from the KKT system, is the derivative of the solution
//! path (checked against central differences of solutions), and it moves a solution at
//! lambda_0 much closer to the solution at lambda_1 than the solution itself is: its
//! distance falls like d lambda^2 where the solution's falls like d lambda (checked at two
//! step sizes), on a reduced problem.
//!
//! Both hold only while the active set holds: where a free variable or an inactive row
//! reaches its bound the path bends. The step is therefore taken inside the stretch the
//! tangent itself predicts free of such a change.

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

/// How far in lambda the tangent `(dx, dg = J dx)` keeps every free variable and every
/// inactive inequality row off its bounds.
fn reach(
    x: &[f64],
    dx: &[f64],
    bounds: (&[f64], &[f64]),
    g: &[f64],
    dg: &[f64],
    rows: (&[f64], &[f64]),
) -> f64 {
    let to_bound = |v: f64, d: f64, lo: f64, hi: f64| {
        let slack = if d < 0.0 { v - lo } else { hi - v };
        // already at the bound (held there): not a change of the active set
        if d == 0.0 || slack <= 1e-7 * (1.0 + v.abs()) {
            f64::INFINITY
        } else {
            slack / d.abs()
        }
    };
    let vars = (0..x.len()).map(|j| to_bound(x[j], dx[j], bounds.0[j], bounds.1[j]));
    let cons = (0..g.len())
        .filter(|&i| rows.0[i] != rows.1[i])
        .map(|i| to_bound(g[i], dg[i], rows.0[i], rows.1[i]));
    vars.chain(cons).fold(f64::INFINITY, f64::min)
}

fn solve_from(
    c: &Config,
    x: &[f64],
    m: &gaitopt_ipopt::Multipliers,
) -> (Vec<f64>, gaitopt_ipopt::Multipliers) {
    let warm = WarmStart {
        x: x.to_vec(),
        multipliers: Some(m.clone()),
        source_lambda: None,
        replayed_from: None,
        refined_substeps: None,
    };
    let s = solve(c, Some(warm), &mut Quiet).unwrap();
    let b = s.best();
    assert!(b.converged, "lambda {}: {}", c.lambda, b.result.status);
    (
        b.result.x.clone(),
        b.result.multipliers.clone().expect("multipliers"),
    )
}

#[test]
fn the_tangent_is_the_solution_paths_derivative_and_its_step_lands_much_closer_than_the_solution() {
    let l0 = 0.5;
    let c0 = config(l0);
    let s0 = solve(&c0, None, &mut Quiet).unwrap();
    let b0 = s0.best();
    assert!(b0.converged, "{}", b0.result.status);
    let (x0, m0) = (
        &b0.result.x,
        b0.result.multipliers.clone().expect("multipliers"),
    );
    let mut nlp = GaitNlp::new(c0.problem().unwrap(), x0.clone()).unwrap();
    nlp.set_hessian(HessianModel::Shared);
    let t = nlp.lambda_tangent(x0, &m0).unwrap();
    // the rows' rate along the tangent, J dx
    let mut g = vec![0.0; nlp.num_rows()];
    nlp.constraint_values(&mut g);
    let mut jac = vec![0.0; nlp.pattern().len()];
    nlp.jacobian_values(&mut jac);
    let mut dg = vec![0.0; g.len()];
    for (&(r, c), v) in nlp.pattern().iter().zip(&jac) {
        dg[r] += v * t.dx[c];
    }
    let rows = nlp.rows();
    let reach = reach(
        x0,
        &t.dx,
        nlp.variable_bounds(),
        &g,
        &dg,
        (&rows.lower, &rows.upper),
    );
    // at most 0.01: from the cold solve's optimum at lambda 0.5 the path bends within 0.02
    // (there the solution moves 2.4 times its tangent's step), beyond first order
    let step = (0.5 * reach).min(0.01);
    eprintln!("the active set holds for d lambda < {reach:.3e}; step {step:.3e}");
    assert!(step > 1e-5, "too short a stretch to test on: {reach}");

    // the derivative: central differences of the solutions at lambda_0 -+ step / 4
    let h = 0.25 * step;
    let (xp, _) = solve_from(&config(l0 + h), x0, &m0);
    let (xm, _) = solve_from(&config(l0 - h), x0, &m0);
    let fd: Vec<f64> = xp
        .iter()
        .zip(&xm)
        .map(|(a, b)| (a - b) / (2.0 * h))
        .collect();
    let err = distance(&fd, &t.dx);
    let size = distance(&fd, &vec![0.0; fd.len()]);
    eprintln!("|dx/dlambda| by differences {size:.3e}, tangent's error {err:.3e}");
    assert!(size > 1e-3, "the path must move: {size}");
    assert!(err < 0.1 * size, "{err} vs {size}");

    // the predictor's step, at two step sizes: with a true tangent the predicted point's
    // distance to the solution falls like the step squared, the solution's own distance
    // like the step (how much closer the prediction lands at one size depends on the
    // path's curvature there, which differs between local optima)
    let mut dist = Vec::new();
    for s in [step, 0.5 * step] {
        let l1 = l0 + s;
        let c1 = config(l1);
        let (x1, m1) = solve_from(&c1, x0, &m0);
        let problem1 = c1.problem().unwrap();
        let (x_pred, _) = predict(&c1, &problem1, x0, &m0, l0).unwrap();
        let plain = distance(x0, &x1);
        let predicted = distance(&x_pred, &x1);
        // the multipliers' tangent itself (the predictor moves only the equality rows' ones)
        let y_pred: Vec<f64> = m0.g.iter().zip(&t.dy).map(|(y, d)| y + s * d).collect();
        let (plain_y, predicted_y) = (distance(&m0.g, &m1.g), distance(&y_pred, &m1.g));
        eprintln!(
            "lambda {l0} -> {l1}: |x0 - x1| = {plain:.3e}, |x_pred - x1| = {predicted:.3e}; \
             |y0 - y1| = {plain_y:.3e}, |y_pred - y1| = {predicted_y:.3e}"
        );
        assert!(plain > 1e-4, "the step must move the solution: {plain}");
        assert!(predicted < 0.5 * plain, "{predicted} vs {plain}");
        assert!(predicted_y < 0.5 * plain_y, "{predicted_y} vs {plain_y}");
        dist.push((plain, predicted));
    }
    let (plain_ratio, predicted_ratio) = (dist[0].0 / dist[1].0, dist[0].1 / dist[1].1);
    eprintln!("halving the step: the solution's distance / {plain_ratio:.2}, the prediction's / {predicted_ratio:.2}");
    // a wrong tangent leaves the prediction a first-order distance: both ratios alike
    assert!(predicted_ratio > 3.0, "second order: {predicted_ratio}");
    assert!(
        predicted_ratio > 1.5 * plain_ratio,
        "{predicted_ratio} against {plain_ratio}"
    );
}
