//! A solution against other solutions of the same person (`gaitopt design --compare`): what
//! its prosthesis costs or saves the human against, typically, the ideal-torque optimum at
//! the same λ (what a perfect controller would deliver) and the best passive prosthesis
//! (what no motor delivers). The question a designer asks of an impedance controller:
//! does a standard controller deliver the predicted saving?

use gaitopt_results::SolutionFile;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One solution compared with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComparedTo {
    /// Its file.
    pub file: String,
    /// Its `prosthesis.kind` (`robotic`, `passive`, `impedance`; `none` without one).
    pub kind: String,
    /// Its λ, when recorded.
    pub lambda: Option<f64>,
    /// Its passive stiffness (`prosthesis.stiffness`, non-dimensional), for a passive one.
    pub stiffness: Option<f64>,
    /// Whether its solve converged.
    pub converged: bool,
    /// Its human cost rate, W/kg.
    pub human_w_per_kg: f64,
    /// Its prosthesis cost rate, non-dimensional.
    pub prosthesis_cost_rate: f64,
    /// This solution's human cost rate minus its, W/kg (positive: this costs the human more).
    pub human_penalty_w_per_kg: f64,
    /// The same as a share of its human cost rate, %.
    pub human_penalty_percent: f64,
    /// The lowest human cost among the converged solutions of its kind that were given.
    pub best_of_kind: bool,
}

/// `prosthesis.kind` of `sol`; `none` for a model without a prosthesis (its torque samples
/// are all zero and its objective has no prosthesis weight).
pub fn kind_of(sol: &SolutionFile) -> String {
    let kind = sol
        .problem
        .pointer("/prosthesis/kind")
        .and_then(|v| v.as_str())
        .unwrap_or("robotic");
    let no_torque = sol.samples.prosthesis_torque.iter().all(|t| *t == 0.0);
    if kind != "passive" && no_torque && sol.summary.objective_weights.prosthesis == 0.0 {
        return "none".into();
    }
    kind.to_string()
}

/// `sol` (at `path`) against each of `others`, in the order given; the converged solution
/// with the lowest human cost of each kind is marked `best_of_kind`.
pub fn compare(sol: &SolutionFile, others: &[(SolutionFile, &Path)]) -> Vec<ComparedTo> {
    let this = sol.summary.human_cost_rate * sol.units.power_w_per_kg();
    let mut rows: Vec<ComparedTo> = others
        .iter()
        .map(|(o, file)| {
            let human = o.summary.human_cost_rate * o.units.power_w_per_kg();
            let kind = kind_of(o);
            ComparedTo {
                file: file.display().to_string(),
                stiffness: (kind == "passive")
                    .then(|| {
                        o.problem
                            .pointer("/prosthesis/stiffness")
                            .and_then(|v| v.as_f64())
                    })
                    .flatten(),
                kind,
                lambda: o.problem.get("lambda").and_then(|v| v.as_f64()),
                converged: o.status.converged,
                human_w_per_kg: human,
                prosthesis_cost_rate: o.summary.prosthesis_cost_rate,
                human_penalty_w_per_kg: this - human,
                human_penalty_percent: 100.0 * (this - human) / human,
                best_of_kind: false,
            }
        })
        .collect();
    let kinds: Vec<String> = rows.iter().map(|r| r.kind.clone()).collect();
    for kind in kinds {
        let best = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| r.kind == kind && r.converged)
            .min_by(|a, b| a.1.human_w_per_kg.total_cmp(&b.1.human_w_per_kg))
            .map(|(i, _)| i);
        if let Some(i) = best {
            rows[i].best_of_kind = true;
        }
    }
    rows
}
