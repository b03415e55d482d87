//! What a job folder records, read back: its result files and whether the problem its
//! `solution.json` records is a job's config (for `--resume`, `--reuse` and the
//! certification). Shared by [`crate::run`], [`crate::reuse`], [`crate::queue`] and
//! [`crate::certify`].

use gaitopt_results::{JobRecord, SolutionFile};
use serde_json::Value;
use std::path::Path;

/// The `solution.json` at `path`, if it is readable as one (its `format` unchecked, as
/// `--resume` always read it).
pub(crate) fn read_solution(path: &Path) -> Option<SolutionFile> {
    gaitopt_results::read(path).ok()
}

/// The `job.json` at `path`, if it is readable as one.
pub(crate) fn read_job(path: &Path) -> Option<JobRecord> {
    gaitopt_results::read(path).ok()
}

/// Whether a solution's recorded `problem` is `expected`. The model is compared by file
/// name, so that a result folder still resumes after the repository moved. A key the
/// record lacks is a setting added to gaitopt after the file was written; it matches when
/// the expected value is that setting's default (what the older run used).
pub(crate) fn same_problem(recorded: &Value, expected: &Value) -> bool {
    let defaults = serde_json::to_value(gaitopt_solve::Config::default()).unwrap_or(Value::Null);
    matches_with_defaults(&problem_key(recorded), &problem_key(expected), &defaults)
}

/// A resolved config with its model by file name: two complete configs (every key
/// present, as a plan's are) are the same problem for [`same_problem`] when their keys
/// are equal.
pub(crate) fn problem_key(problem: &Value) -> Value {
    gaitopt_solve::config::problem_without(problem, &[])
}

/// `recorded == expected`, where keys missing from `recorded` compare equal when
/// `expected` holds the value of `defaults` there.
fn matches_with_defaults(recorded: &Value, expected: &Value, defaults: &Value) -> bool {
    match (recorded, expected) {
        (Value::Object(r), Value::Object(e)) => {
            r.keys().all(|k| e.contains_key(k))
                && e.iter().all(|(k, ev)| match r.get(k) {
                    Some(rv) => matches_with_defaults(rv, ev, &defaults[k.as_str()]),
                    None => defaults.get(k) == Some(ev),
                })
        }
        _ => recorded == expected,
    }
}

#[cfg(test)]
mod tests {
    use super::same_problem;
    use serde_json::{json, Value};

    fn config() -> Value {
        serde_json::to_value(gaitopt_solve::Config::default()).unwrap()
    }

    #[test]
    fn a_setting_added_later_matches_only_at_its_default() {
        let expected = config();
        let mut older = expected.clone();
        older["strategy"]
            .as_object_mut()
            .unwrap()
            .remove("hessian_threads");
        assert!(same_problem(&older, &expected));
        let mut changed = expected.clone();
        changed["strategy"]["hessian_threads"] = json!(3);
        assert!(!same_problem(&older, &changed));
        // a value that differs is stale, and so is a key the expected config lacks
        let mut other = expected.clone();
        other["lambda"] = json!(0.5);
        assert!(!same_problem(&other, &expected));
        let mut extra = expected.clone();
        extra["unknown"] = json!(1);
        assert!(!same_problem(&extra, &expected));
    }

    /// A certification re-solve was told the objective to beat; kept, it is still the
    /// job's own problem, and `--resume` must not solve it again.
    #[test]
    fn the_objective_a_re_solve_was_told_to_beat_is_not_part_of_its_problem() {
        let expected = config();
        let mut kept = expected.clone();
        kept["strategy"]["stop_above"] = json!(0.0788);
        assert!(same_problem(&kept, &expected));
        kept["strategy"]["stop_margin"] = json!(0.05);
        assert!(!same_problem(&kept, &expected));
    }

    /// A re-solve from a refined start inherits its sub-steps
    /// (`strategy.inherit_refinement`, which the certification sets); kept, it is still
    /// the job's own problem.
    #[test]
    fn a_re_solve_that_inherited_its_starts_refinement_is_the_jobs_own_problem() {
        let expected = config();
        let mut kept = expected.clone();
        kept["strategy"]["inherit_refinement"] = json!(true);
        assert!(same_problem(&kept, &expected));
        kept["strategy"]["refine_substeps"] = json!(16);
        assert!(!same_problem(&kept, &expected));
    }
}
