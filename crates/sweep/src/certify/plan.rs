//! Which re-solves a certification round plans: the repairs of beaten jobs, and the
//! neighbour starts that the round's [`Starts`] asks for.

use super::*;

/// Which neighbour starts a round plans besides the repairs of beaten jobs.
#[derive(Clone, Copy, Debug)]
pub(super) enum Starts {
    /// None (after the exploring rounds, without `certify_follow_margin`).
    Repairs,
    /// From every neighbour's solution not tried (`certify_explore_rounds`).
    Explore,
    /// From the neighbours along the other varied numeric keys whose current solution is
    /// a re-solve that lowered its objective by more than `margin` of it
    /// (`certify_follow_margin`), each solution once.
    Follow { margin: f64 },
}

impl Certifier<'_> {
    /// The re-solves of the next round: each beaten job from the best solution beating it
    /// (its sweep's or one of `others`) that it was not tried from, and, as `starts` says,
    /// each job from its neighbours' solutions not tried.
    pub(super) fn plan(
        &self,
        summary: &Summary,
        pts: &[Point],
        others: &Others,
        starts: Starts,
    ) -> Vec<Planned> {
        let all: Vec<Point> = pts.iter().chain(&others.points).cloned().collect();
        let by = beaten_by(&all, self.settings.margin);
        let file_of = |k: usize| match k.checked_sub(pts.len()) {
            Some(o) => others.files[o].clone(),
            None => job_dir(summary, self.out, &pts[k].job).join(SOLUTION_FILE),
        };
        let mut planned: Vec<Planned> = Vec::new();
        for row in &summary.rows {
            let Some(job) = self.index(&row.job) else {
                continue;
            };
            let dir = job_dir(summary, self.out, &row.job);
            let state = CertifyRecord::read_in(&dir);
            let mut next = state.attempts.iter().map(|a| a.number).max().unwrap_or(0);
            let target = converged_objective(row);
            let own = pts.iter().find(|p| p.job == row.job);
            let mut add = |reason, from: usize, planned: &mut Vec<Planned>| {
                next += 1;
                let p = &all[from];
                planned.push(Planned {
                    job,
                    dir: dir.clone(),
                    number: next,
                    reason,
                    from: p.job.clone(),
                    from_file: file_of(from),
                    from_costs: (p.human, p.prosthesis),
                    target,
                    refined: own
                        .is_some_and(|o| o.refined_substeps.is_some() && o.shares_integration(p)),
                });
            };
            if let Some(k) = pts.iter().position(|p| p.job == row.job) {
                let best = by[k].iter().map(|(j, _)| *j).find(|&j| {
                    let p = &all[j];
                    !tried(&state, &p.job, (p.human, p.prosthesis))
                });
                if let Some(j) = best {
                    add(Reason::Beaten, j, &mut planned);
                }
            }
            let from: Vec<usize> = match starts {
                Starts::Repairs => continue,
                Starts::Explore => {
                    let along = self
                        .continuation_neighbours(job)
                        .into_iter()
                        .filter(|&n| !self.same_branch(summary, job, &state, n));
                    // a chain head started from its neighbour's solution (`heads_along`)
                    // would only repeat its own solve from that solution while it is
                    // unchanged
                    self.neighbours(job)
                        .into_iter()
                        .filter(|&n| !self.started_from_current(summary, job, &state, n))
                        .chain(along)
                        .collect()
                }
                Starts::Follow { margin } => self
                    .neighbours(job)
                    .into_iter()
                    .filter(|&n| self.moved(summary, n).is_some_and(|d| d > margin))
                    .collect(),
            };
            for n in from {
                let Some(k) = pts.iter().position(|p| p.job == self.jobs[n].name) else {
                    continue;
                };
                let p = &pts[k];
                let already = planned.iter().any(|q| q.job == job && q.from == p.job);
                if !already && !tried(&state, &p.job, (p.human, p.prosthesis)) {
                    add(Reason::Neighbour, k, &mut planned);
                }
            }
        }
        planned
    }
}
