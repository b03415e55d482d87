//! The jobs a job is also tried from: its neighbours along the continuation key and along
//! the other varied numeric keys, and which of them would only repeat a branch walked.

use super::*;

impl Certifier<'_> {
    /// The jobs next to `job` along the continuation key (the adjacent values in its
    /// list, every other value equal), across a `split_at` cut too.
    pub(super) fn continuation_neighbours(&self, job: usize) -> Vec<usize> {
        self.sweep
            .continuation_axis()
            .map_or_else(Vec::new, |a| self.adjacent(job, a))
    }

    /// Whether a start of job `i` from its continuation neighbour `n`'s current solution
    /// would only walk along a branch already walked: `i` was started from that very
    /// solution (by the chain, or by a re-solve kept after `n`'s last change), or `n`'s
    /// solution descends from one of `i`'s (whose current one is at least as good). A
    /// neighbour on another branch (across a `split_at` cut, or one that a re-solve
    /// moved) is a start worth trying.
    pub(super) fn same_branch(
        &self,
        summary: &Summary,
        i: usize,
        state_i: &CertifyRecord,
        n: usize,
    ) -> bool {
        self.started_from_current(summary, i, state_i, n)
            || self.init_of(summary, n).as_deref() == Some(self.jobs[i].name.as_str())
    }

    /// The job whose solution the current solution of job `k` was started from (the
    /// summary's `init` column).
    pub(super) fn init_of(&self, summary: &Summary, k: usize) -> Option<String> {
        summary
            .rows
            .iter()
            .find(|r| r.job == self.jobs[k].name)
            .and_then(|r| r.get("init"))
            .and_then(Value::as_str)
            .map(str::to_string)
    }

    /// Whether job `i` was started from job `n`'s current solution: by the chain while
    /// `n` still has the chain's own solution, or by a re-solve kept after `n`'s last
    /// change. A start of `i` from it again would repeat that solve.
    pub(super) fn started_from_current(
        &self,
        summary: &Summary,
        i: usize,
        state_i: &CertifyRecord,
        n: usize,
    ) -> bool {
        let name = |k: usize| self.jobs[k].name.as_str();
        // the round in which a job's current solution was set (0: the chain's own)
        let stamp = |record: &CertifyRecord| {
            record
                .current
                .and_then(|c| record.attempts.iter().find(|a| a.number == c))
                .map_or(0, |a| a.round)
        };
        let dir_i = job_dir(summary, self.out, name(i));
        let state_n = CertifyRecord::read_in(&job_dir(summary, self.out, name(n)));
        let (si, sn) = (stamp(state_i), stamp(&state_n));
        // the job the chain's own solution of `i` started from, once a re-solve replaced it
        let chain_init = gaitopt_results::JobRecord::read(
            &dir_i.join(ATTEMPTS_DIR).join(ORIGINAL_DIR).join(JOB_FILE),
        )
        .ok()
        .and_then(|r| r.init);
        let from_n = Some(name(n));
        (self.init_of(summary, i).as_deref() == from_n && (sn == 0 || sn < si))
            || (chain_init.as_deref() == from_n && sn == 0)
    }

    /// How much the re-solve that gave job `k` its current solution lowered its objective,
    /// relative to the objective before it (`None`: the chain's own solution, or the one
    /// before had not converged).
    pub(super) fn moved(&self, summary: &Summary, k: usize) -> Option<f64> {
        let record = CertifyRecord::read_in(&job_dir(summary, self.out, &self.jobs[k].name));
        let current = record.current?;
        let a = record.attempts.iter().find(|a| a.number == current)?;
        if !a.kept {
            return None;
        }
        let (before, after) = (a.previous?, a.objective?);
        Some((before - after) / before.abs())
    }

    /// The jobs next to `job` along a varied numeric key other than the continuation key
    /// (and other than the keys of [`NOT_NEIGHBOURS`]), or along the `heads_along` key
    /// whatever its values (the sweep names it a homotopy: its jobs start from each
    /// other), every other value equal.
    pub(super) fn neighbours(&self, job: usize) -> Vec<usize> {
        let heads = self.sweep.heads.as_ref().map(|h| h.along.as_str());
        let mut out = Vec::new();
        for (a, axis) in self.sweep.vary.iter().enumerate() {
            let numeric = axis
                .values
                .iter()
                .all(|v| matches!(v, toml::Value::Float(_) | toml::Value::Integer(_)));
            if !(numeric || heads == Some(axis.key.as_str()))
                || NOT_NEIGHBOURS.contains(&axis.key.as_str())
                || self.sweep.continuation.as_deref() == Some(axis.key.as_str())
            {
                continue;
            }
            out.extend(self.adjacent(job, a));
        }
        out
    }

    /// The jobs next to `job` along axis `a` (an index into `[vary]`): the adjacent values
    /// in its list, every other value equal.
    pub(super) fn adjacent(&self, job: usize, a: usize) -> Vec<usize> {
        let values = &self.jobs[job].values;
        let axis = &self.sweep.vary[a];
        let Some(at) = axis.values.iter().position(|v| *v == values[a].1) else {
            return Vec::new();
        };
        [at.checked_sub(1), Some(at + 1)]
            .into_iter()
            .flatten()
            .filter_map(|adjacent| axis.values.get(adjacent))
            .filter_map(|want| {
                self.jobs.iter().position(|o| {
                    o.values.iter().enumerate().all(|(k, (_, v))| {
                        if k == a {
                            v == want
                        } else {
                            *v == values[k].1
                        }
                    })
                })
            })
            .collect()
    }
}
