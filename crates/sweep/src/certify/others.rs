//! The solutions of the other sweeps of a queue, as extra points of the dominance check.

use super::*;

/// The solutions of the other sweeps of one queue that a sweep's jobs are checked
/// against ([`crate::queue`]): each point named `<folder>/<job>` (the other sweep's output
/// folder name), with its solution file. Empty for a sweep certified alone. The other
/// sweep may replace such a file while a re-solve is under way (its rounds end on their
/// own schedule): the re-solve then starts from the newer solution, which is at least as
/// good, while `certify.json` records the costs of the one planned.
#[derive(Clone, Debug, Default)]
pub(crate) struct Others {
    /// The converged solutions, as the dominance check sees them.
    pub(crate) points: Vec<Point>,
    /// Each point's `solution.json`.
    pub(crate) files: Vec<PathBuf>,
    /// The other sweeps' output folders that were read, for the summary.
    pub(crate) folders: Vec<String>,
}

impl Others {
    /// The converged solutions of the sweep in folder `out` (its summary and each job's
    /// resolved config), named `<folder name>/<job>`, added to these.
    pub(crate) fn add(
        &mut self,
        summary: &Summary,
        out: &Path,
        problem_of: &dyn Fn(&str) -> Option<Value>,
    ) {
        let folder = out
            .file_name()
            .map_or_else(|| out.display().to_string(), |f| f.to_string_lossy().into());
        for mut p in points(summary, out, problem_of) {
            self.files
                .push(job_dir(summary, out, &p.job).join(SOLUTION_FILE));
            p.job = format!("{folder}/{}", p.job);
            self.points.push(p);
        }
        self.folders.push(out.display().to_string());
    }
}
