//! Table S5: non-amputee, muscle-replacement and amputee (lambda = 0.95) human cost rates
//! per cost model, next to the paper's values.
//!
//! replacement = non-amputee cost x (1 - share of the muscles crossing the first leg's
//! ankle); reductions are relative to the non-amputee cost.

use crate::keys::{cost_model_label, same_value};
use crate::solution::Solution;
use crate::sweep::{SweepError, Sweeps};
use std::fmt::Write;

/// The paper's numbers for one cost model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaperRow {
    /// Non-amputee human cost rate.
    pub non_amputee: f64,
    /// Replacement-strategy cost rate.
    pub replacement: f64,
    /// Its reduction, %.
    pub replacement_pct: f64,
    /// Amputee (lambda = 0.95) human cost rate.
    pub amputee: f64,
    /// Its reduction, %.
    pub amputee_pct: f64,
}

/// The paper's Table S5, by cost model name.
pub const PAPER: [(&str, PaperRow); 3] = [
    (
        "alexander-minetti",
        PaperRow {
            non_amputee: 0.1054,
            replacement: 0.0622,
            replacement_pct: 41.0,
            amputee: 0.0312,
            amputee_pct: 73.0,
        },
    ),
    (
        "force-squared",
        PaperRow {
            non_amputee: 0.0547,
            replacement: 0.0319,
            replacement_pct: 42.0,
            amputee: 0.0143,
            amputee_pct: 74.0,
        },
    ),
    (
        "work",
        PaperRow {
            non_amputee: 0.0437,
            replacement: 0.0357,
            replacement_pct: 18.0,
            amputee: 0.0335,
            amputee_pct: 23.0,
        },
    ),
];

/// One row of the reproduced table.
#[derive(Clone, Debug, PartialEq)]
pub struct TableRow {
    /// Cost model name (`alexander-minetti`, `force-squared`, `work`).
    pub cost_model: String,
    /// Non-amputee human cost rate.
    pub non_amputee: Option<f64>,
    /// Share of the non-amputee human cost of the muscles crossing one ankle.
    pub ankle_share: Option<f64>,
    /// Replacement-strategy cost rate.
    pub replacement: Option<f64>,
    /// Amputee human cost rate at the chosen lambda.
    pub amputee: Option<f64>,
    /// The sweep job the amputee value came from.
    pub amputee_job: Option<String>,
    /// The paper's values, where the paper has this cost model.
    pub paper: Option<PaperRow>,
}

impl TableRow {
    /// Reduction of the replacement cost from the non-amputee cost, %.
    pub fn replacement_pct(&self) -> Option<f64> {
        reduction(self.non_amputee?, self.replacement?)
    }
    /// Reduction of the amputee cost from the non-amputee cost, %.
    pub fn amputee_pct(&self) -> Option<f64> {
        reduction(self.non_amputee?, self.amputee?)
    }
}

fn reduction(base: f64, v: f64) -> Option<f64> {
    (base != 0.0).then(|| 100.0 * (1.0 - v / base))
}

/// Builds the table: amputee values from the converged robotic asymmetric jobs of
/// `amputee` at `lambda` (preferring the paper's default mass factor 1 and speed 1.3 m/s
/// where several match, then the lowest objective: of a warm-started chain's point and a
/// cold solve of the same problem, the better optimum), non-amputee values from `non_amputee` (the lowest human cost
/// per cost model). Rows: the paper's three cost models, then any other found.
pub fn table_s5(
    amputee: Option<&Sweeps>,
    non_amputee: &[Solution],
    lambda: f64,
) -> Result<Vec<TableRow>, SweepError> {
    let mut models: Vec<String> = PAPER.iter().map(|(m, _)| m.to_string()).collect();
    // (cost model, job, human cost rate, distance from the default case, objective)
    let mut candidates: Vec<(String, String, f64, i32, f64)> = Vec::new();
    if let Some(sw) = amputee {
        let mut s = sw.clone();
        for k in [
            "prosthesis.kind",
            "symmetry",
            "prosthesis.mass_factor",
            "speed",
        ] {
            s.fill(k);
        }
        let (_, rob) = s.split(|r| r.get("prosthesis.kind") == Some("passive"));
        let (_, mut rob) = rob.split(|r| r.flag("symmetry") == Some(true));
        rob.require(&["lambda", "cost_model", "human_cost_rate"], "table-s5")?;
        for r in rob.converged() {
            if !same_value(&rob.num(r, "lambda")?.to_string(), &lambda.to_string()) {
                continue;
            }
            let model = r.get("cost_model").unwrap_or_default().to_string();
            // 0 = the paper's default case, higher = further from it
            let off = i32::from(
                r.num("prosthesis.mass_factor")
                    .is_some_and(|m| (m - 1.0).abs() > 1e-9),
            ) + i32::from(r.num("speed").is_some_and(|v| (v - 1.3).abs() > 1e-9));
            let objective = r.num("total_cost_rate").unwrap_or(f64::INFINITY);
            candidates.push((
                model,
                r.job.clone(),
                rob.num(r, "human_cost_rate")?,
                off,
                objective,
            ));
        }
    }
    for m in candidates
        .iter()
        .map(|c| c.0.clone())
        .chain(non_amputee.iter().map(Solution::cost_model))
    {
        if !models.contains(&m) {
            models.push(m);
        }
    }
    let rows = models
        .into_iter()
        .map(|model| {
            let best = candidates
                .iter()
                .filter(|c| c.0 == model)
                .min_by(|a, b| a.3.cmp(&b.3).then(a.4.total_cmp(&b.4)));
            let reference = non_amputee
                .iter()
                .filter(|s| s.cost_model() == model)
                .min_by(|a, b| {
                    a.summary
                        .human_cost_rate
                        .total_cmp(&b.summary.human_cost_rate)
                });
            TableRow {
                paper: PAPER.iter().find(|(m, _)| *m == model).map(|(_, p)| *p),
                non_amputee: reference.map(|s| s.summary.human_cost_rate),
                ankle_share: reference.and_then(Solution::first_ankle_share),
                replacement: reference.and_then(Solution::replacement_cost),
                amputee: best.map(|c| c.2),
                amputee_job: best.map(|c| c.1.clone()),
                cost_model: model,
            }
        })
        .filter(|r| r.paper.is_some() || r.non_amputee.is_some() || r.amputee.is_some())
        .collect();
    Ok(rows)
}

fn cell(v: Option<f64>, pct: Option<f64>) -> String {
    match (v, pct) {
        (Some(v), Some(p)) => format!("{v:.4} ({p:.0}%)"),
        (Some(v), None) => format!("{v:.4}"),
        _ => "–".into(),
    }
}

/// The table as Markdown, with a note on how the columns are computed.
pub fn markdown(rows: &[TableRow], lambda: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Table S5: non-dimensional human cost rate per cost model (this run | paper)\n"
    );
    let _ = writeln!(
        s,
        "| cost model | non-amputee | replacement (reduction) | amputee λ = {lambda} (reduction) | paper: non-amputee | paper: replacement | paper: amputee |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for r in rows {
        let p = r.paper;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            cost_model_label(&r.cost_model),
            cell(r.non_amputee, None),
            cell(r.replacement, r.replacement_pct()),
            cell(r.amputee, r.amputee_pct()),
            cell(p.map(|p| p.non_amputee), None),
            cell(p.map(|p| p.replacement), p.map(|p| p.replacement_pct)),
            cell(p.map(|p| p.amputee), p.map(|p| p.amputee_pct)),
        );
    }
    let _ = writeln!(
        s,
        "\nreplacement = non-amputee cost × (1 − share of the muscles crossing one ankle); reductions are relative to the non-amputee cost; – = no converged result given."
    );
    let _ = writeln!(
        s,
        "The paper prints 73% for its Alexander-Minetti amputee reduction; its own numbers give 1 − 0.0312 / 0.1054 = 70.4%."
    );
    for r in rows {
        if let Some(a) = r.ankle_share {
            let _ = writeln!(
                s,
                "{}: ankle-muscle share of the non-amputee cost {:.1}%{}",
                cost_model_label(&r.cost_model),
                100.0 * a,
                r.amputee_job
                    .as_ref()
                    .map(|j| format!("; amputee from job `{j}`"))
                    .unwrap_or_default()
            );
        } else if let Some(j) = &r.amputee_job {
            let _ = writeln!(
                s,
                "{}: amputee from job `{j}`",
                cost_model_label(&r.cost_model)
            );
        }
    }
    s
}

/// The table as CSV (empty cells where there is no value).
pub fn csv(rows: &[TableRow]) -> String {
    let num = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
    let pct = |v: Option<f64>| v.map(|v| format!("{v:.1}")).unwrap_or_default();
    let mut s = String::from(
        "cost_model,non_amputee,ankle_share,replacement,replacement_reduction_pct,amputee,amputee_reduction_pct,amputee_job,paper_non_amputee,paper_replacement,paper_replacement_reduction_pct,paper_amputee,paper_amputee_reduction_pct\n",
    );
    for r in rows {
        let p = r.paper;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.cost_model,
            num(r.non_amputee),
            num(r.ankle_share),
            num(r.replacement),
            pct(r.replacement_pct()),
            num(r.amputee),
            pct(r.amputee_pct()),
            r.amputee_job.clone().unwrap_or_default(),
            num(p.map(|p| p.non_amputee)),
            num(p.map(|p| p.replacement)),
            pct(p.map(|p| p.replacement_pct)),
            num(p.map(|p| p.amputee)),
            pct(p.map(|p| p.amputee_pct)),
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's percentages follow from its own numbers, except one: the
    /// Alexander-Minetti amputee reduction is printed as 73%, while 0.0312 / 0.1054 gives
    /// 70.4%. The table keeps the printed value and notes the difference.
    #[test]
    fn paper_reductions_match_paper_values_but_one() {
        for (model, p) in PAPER {
            let r = 100.0 * (1.0 - p.replacement / p.non_amputee);
            let a = 100.0 * (1.0 - p.amputee / p.non_amputee);
            assert!(
                (r - p.replacement_pct).abs() < 1.0,
                "{model}: {r} vs {}",
                p.replacement_pct
            );
            if model == "alexander-minetti" {
                assert!((a - 70.4).abs() < 0.05, "{a}");
            } else {
                assert!(
                    (a - p.amputee_pct).abs() < 1.0,
                    "{model}: {a} vs {}",
                    p.amputee_pct
                );
            }
        }
    }

    /// Of a warm-started chain's point and a cold solve of the same problem, the table
    /// takes the lower objective (total cost rate), whichever sweep is given first.
    #[test]
    fn the_lower_objective_of_the_same_problem_is_taken() {
        let dir = tempfile::tempdir().unwrap();
        let head = "job,status,converged,lambda,cost_model,human_cost_rate,total_cost_rate\n";
        let chain = dir.path().join("chain");
        let cold = dir.path().join("cold");
        for (d, row) in [
            (
                &chain,
                "cost_model=work_lambda=0.95,ok,true,0.95,work,0.0117,0.0160\n",
            ),
            (&cold, "cost_model=work,ok,true,0.95,work,0.0098,0.0123\n"),
        ] {
            std::fs::create_dir_all(d).unwrap();
            std::fs::write(d.join("summary.csv"), format!("{head}{row}")).unwrap();
        }
        for order in [[&chain, &cold], [&cold, &chain]] {
            let sweeps = Sweeps::load(&[order[0].clone(), order[1].clone()]).unwrap();
            let rows = table_s5(Some(&sweeps), &[], 0.95).unwrap();
            let work = rows.iter().find(|r| r.cost_model == "work").unwrap();
            assert_eq!(work.amputee, Some(0.0098));
            assert_eq!(work.amputee_job.as_deref(), Some("cost_model=work"));
        }
    }

    #[test]
    fn missing_values_print_as_dashes() {
        let rows = table_s5(None, &[], 0.95).unwrap();
        assert_eq!(rows.len(), 3);
        let md = markdown(&rows, 0.95);
        assert!(
            md.contains("| Alexander-Minetti | – | – | – | 0.1054 | 0.0622 (41%) | 0.0312 (73%) |")
        );
        let c = csv(&rows);
        assert!(c
            .lines()
            .nth(1)
            .unwrap()
            .starts_with("alexander-minetti,,,,,,,,0.105400"));
    }
}
