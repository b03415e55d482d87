//! Marking a sweep's summary: which converged jobs are certified (no other solution
//! beats them under their own weights, [`beats`]; a solution of other RK4 sub-steps only
//! until a re-solve from it has failed to, [`refuted`]), from the solutions in the job
//! folders.

use super::*;

/// A job folder of a summary in folder `out`.
pub(super) fn job_dir(summary: &Summary, out: &Path, job: &str) -> PathBuf {
    out.join(summary.dirs.get(job).map(String::as_str).unwrap_or(job))
}

/// The converged rows' points, from their solution files (`problem_of` gives a job's
/// resolved config, else the file's `problem` is used).
pub(super) fn points(
    summary: &Summary,
    out: &Path,
    problem_of: &dyn Fn(&str) -> Option<Value>,
) -> Vec<Point> {
    summary
        .rows
        .iter()
        .filter(|r| r.converged())
        .filter_map(|r| {
            let doc = read_solution(&job_dir(summary, out, &r.job).join(SOLUTION_FILE))?;
            let problem = problem_of(&r.job).unwrap_or_else(|| doc.problem.clone());
            Point::new(&r.job, &problem, &doc)
        })
        .collect()
}

/// Sets the certification cells of every row: `certified` from `points`, the rest from
/// the jobs' `certify.json` (rows of jobs without a readable solution get no cells).
pub(super) fn mark(summary: &mut Summary, out: &Path, points: &[Point], margin: f64) -> Report {
    let by = beaten_by(points, margin);
    // `points` may hold other sweeps' solutions besides this summary's
    let converged = points
        .iter()
        .filter(|p| summary.rows.iter().any(|r| r.job == p.job))
        .count();
    let mut report = Report {
        converged,
        ..Report::default()
    };
    let dirs: Vec<PathBuf> = summary
        .rows
        .iter()
        .map(|r| job_dir(summary, out, &r.job))
        .collect();
    for (row, dir) in summary.rows.iter_mut().zip(dirs) {
        row.cells
            .retain(|(c, _)| !CERTIFY_COLUMNS.contains(&c.as_str()));
        let state = CertifyRecord::read_in(&dir);
        let certified = match points.iter().position(|p| p.job == row.job) {
            // a solution of other sub-steps beats a job only until a re-solve from it
            // says otherwise
            Some(k) => match by[k].iter().find(|(j, _)| {
                let j = &points[*j];
                points[k].shares_integration(j) || !refuted(&state, j)
            }) {
                None => {
                    report.certified += 1;
                    true
                }
                Some((j, _)) => {
                    report
                        .beaten
                        .push((row.job.clone(), points[*j].job.clone()));
                    false
                }
            },
            None if row.converged() => continue,
            None => false,
        };
        row.cells.push(("certified".into(), json!(certified)));
        row.cells.push(("repairs".into(), json!(state.repairs())));
        row.cells
            .push(("attempts".into(), json!(state.attempts.len())));
        if let Some(from) = state.repaired_from() {
            row.cells.push(("repaired_from".into(), json!(from)));
        }
    }
    report
}

/// Recomputes `certified` for the rows of `summary` (e.g. merged shards, whose jobs were
/// certified only within their shard) without solving anything; `dir` is the summary's
/// folder. A converged row whose solution cannot be read gets no certification cells.
pub fn recheck(summary: &mut Summary, dir: &Path, margin: f64) -> Report {
    let pts = points(summary, dir, &|_| None);
    mark(summary, dir, &pts, margin)
}
