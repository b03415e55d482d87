//! The predictor along a Pareto front (`strategy.lambda_predictor`): a neighbour's
//! solution at `lambda_0`, moved along the tangent of the primal-dual solution in
//! `lambda` ([`gaitopt_transcription::sensitivity`]) to this problem's `lambda`, starts the
//! warm re-solve.

use crate::config::{problem_without, Config, SOLVE_KEYS};
use crate::run::hessian_threads;
use gaitopt_ipopt::Multipliers;
use gaitopt_transcription::{GaitNlp, GaitProblem, HessianModel};
use serde_json::Value;

/// The `lambda` of a solution file's recorded problem when that problem is `config` in
/// every other respect (the model compared by file name; `seeds`, `solver` and
/// `strategy` change how a problem is solved, not the problem). `None` when anything else
/// differs or the file records no problem.
pub fn same_but_lambda(recorded: &Value, config: &Config) -> Option<f64> {
    let lambda = recorded.get("lambda")?.as_f64()?;
    let here = serde_json::to_value(config).ok()?;
    (problem_without(recorded, &SOLVE_KEYS) == problem_without(&here, &SOLVE_KEYS))
        .then_some(lambda)
}

/// The solution `(x, m)` of `problem` at `lambda = from`, moved to `problem.lambda` along
/// its tangent: `x + d lambda dx/d lambda`, clipped into the bounds, and the multipliers
/// of the equality rows `y + d lambda dy/d lambda` (those of the inequality rows and the
/// bounds as they were).
pub fn predict(
    config: &Config,
    problem: &GaitProblem,
    x: &[f64],
    m: &Multipliers,
    from: f64,
) -> Result<(Vec<f64>, Multipliers), String> {
    let step = problem.lambda - from;
    if step == 0.0 {
        return Err("no step in lambda".into());
    }
    let source = GaitProblem {
        lambda: from,
        ..problem.clone()
    };
    let mut nlp = GaitNlp::new(source, x.to_vec()).map_err(|e| e.to_string())?;
    if nlp.weights() == (1.0, 0.0) {
        return Err("the objective does not depend on lambda here".into());
    }
    // the tangent needs the exact Hessian: a block quasi-Newton choice gives way to it
    let model = match config.strategy.hessian {
        HessianModel::BlockBfgs | HessianModel::BlockSr1 => HessianModel::Shared,
        exact => exact,
    };
    nlp.set_hessian(model);
    nlp.set_hessian_threads(hessian_threads(config));
    let t = nlp.lambda_tangent(x, m).map_err(|e| e.to_string())?;
    let (lo, hi) = nlp.variable_bounds();
    let moved = x
        .iter()
        .zip(&t.dx)
        .enumerate()
        .map(|(j, (&xj, &d))| (xj + step * d).clamp(lo[j], hi[j]))
        .collect();
    // the multipliers of equality rows move along the tangent; those of inequality rows
    // stay the neighbour's: moved too, they cost Ipopt 82 instead of 8 iterations on a
    // step of 0.02 (docs/solve.md, "A predictor along the front")
    let rows = nlp.rows();
    let g =
        m.g.iter()
            .zip(&t.dy)
            .enumerate()
            .map(|(i, (&y, &d))| {
                if rows.lower[i] == rows.upper[i] {
                    y + step * d
                } else {
                    y
                }
            })
            .collect();
    Ok((moved, Multipliers { g, ..m.clone() }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn recorded(config: &Config) -> Value {
        serde_json::to_value(config).unwrap()
    }

    #[test]
    fn only_a_problem_that_differs_in_lambda_alone_gives_its_lambda() {
        let here = Config {
            lambda: 0.6,
            model: "configs/models/amputee.toml".into(),
            ..Config::default()
        };
        let other_lambda = Config {
            lambda: 0.5,
            seeds: 3,
            ..here.clone()
        };
        assert_eq!(same_but_lambda(&recorded(&other_lambda), &here), Some(0.5));
        let other_speed = Config {
            lambda: 0.5,
            speed: 1.1,
            ..here.clone()
        };
        assert_eq!(same_but_lambda(&recorded(&other_speed), &here), None);
        let mut moved_model = recorded(&other_lambda);
        moved_model["model"] = Value::String(format!(
            "/elsewhere/{}",
            here.model.file_name().unwrap().to_string_lossy()
        ));
        assert_eq!(same_but_lambda(&moved_model, &here), Some(0.5));
        assert_eq!(same_but_lambda(&Value::Null, &here), None);
    }
}
