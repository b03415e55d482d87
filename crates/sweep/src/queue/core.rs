//! The queue's scheduler: which task is ready, starting work in the free slots, and what
//! a finished job, copy or certification round unlocks next.

use super::*;

impl<'a> Core<'a, '_> {
    /// The whole queue's counts.
    pub(super) fn total(&self) -> Counts {
        let mut c = Counts::default();
        for u in &self.units {
            c.add(&u.counts);
        }
        c
    }

    /// Chains with jobs to run plus re-solves of current rounds.
    pub(super) fn live(&self) -> usize {
        self.units
            .iter()
            .map(|u| u.live + u.progress.as_ref().map_or(0, Progress::outstanding))
            .sum()
    }

    pub(super) fn certifier(&self, u: usize) -> Certifier<'a> {
        let unit = &self.units[u];
        Certifier {
            sweep: unit.sweep,
            program: self.program,
            out: unit.out,
            workers: self.workers,
            settings: unit.settings,
            jobs: unit.jobs,
            problems: unit.problems,
        }
    }

    /// Priority of a ready task: higher first.
    pub(super) fn key(&self, t: &Task) -> (usize, Reverse<usize>, bool, Reverse<usize>) {
        match *t {
            Task::Chain { unit, node } => (
                self.units[unit].nodes[node].rank,
                Reverse(unit),
                true,
                Reverse(node),
            ),
            Task::Resolve { unit, k, rank } => (rank, Reverse(unit), false, Reverse(k)),
        }
    }

    pub(super) fn pop_ready(&mut self) -> Option<Task> {
        let best = (0..self.ready.len()).max_by_key(|&i| self.key(&self.ready[i]))?;
        Some(self.ready.remove(best))
    }

    /// Begins every chain whose first job to run can start, then the certification of
    /// sweeps with nothing to run.
    pub(super) fn begin_all(&mut self) {
        for u in 0..self.units.len() {
            for n in 0..self.units[u].nodes.len() {
                let unit = &self.units[u];
                let node = &unit.nodes[n];
                let free = unit
                    .before(n)
                    .is_none_or(|b| unit.nodes[b].phase == Phase::Resumed);
                if node.phase == Phase::Blocked && free {
                    self.begin(u, n);
                }
            }
        }
        for u in 0..self.units.len() {
            if self.units[u].left == 0 && !self.units[u].chains_over {
                self.chains_done(u);
            }
        }
    }

    /// Runs tasks until none is ready or running.
    pub(super) fn drive(&mut self) {
        let (tx, rx) = mpsc::channel::<Ended>();
        std::thread::scope(|s| loop {
            while self.failure.is_none() && self.running < self.workers {
                let Some(task) = self.pop_ready() else { break };
                let work = self.start(task);
                self.running += 1;
                self.stats.most_at_once = self.stats.most_at_once.max(self.running);
                let tx = tx.clone();
                s.spawn(move || {
                    let t0 = Instant::now();
                    let row = work.run();
                    let seconds = t0.elapsed().as_secs_f64();
                    let _ = tx.send(Ended { task, row, seconds });
                });
            }
            if self.running == 0 {
                if self.failure.is_none() && self.unstick() {
                    continue;
                }
                break;
            }
            let Ok(ended) = rx.recv() else { break };
            self.running -= 1;
            self.stats.busy_seconds += ended.seconds;
            self.stats.processes += 1;
            self.ended(ended);
        });
    }

    /// Nothing runs and nothing is ready, yet jobs wait: cannot happen (a job waits only
    /// for jobs of earlier sweeps, which end), but if it did, the waiting jobs are solved
    /// rather than left.
    pub(super) fn unstick(&mut self) -> bool {
        let mut any = false;
        for u in 0..self.units.len() {
            for n in 0..self.units[u].nodes.len() {
                if self.units[u].nodes[n].phase == Phase::Waiting {
                    debug_assert!(false, "job {n} of sweep {u} waits for nothing");
                    self.units[u].nodes[n].phase = Phase::Ready;
                    self.ready.push(Task::Chain { unit: u, node: n });
                    any = true;
                }
            }
        }
        any
    }

    /// Marks `task` running and returns its child process.
    pub(super) fn start(&mut self, task: Task) -> Work<'a> {
        let sharing = self.workers.min(self.live()).max(1);
        match task {
            Task::Chain { unit: u, node: n } => {
                self.mark_running(u, n);
                let unit = &self.units[u];
                let node = &unit.nodes[n];
                let job = unit.jobs[node.job].clone();
                let init = node
                    .init
                    .clone()
                    .map(|name| (name.clone(), unit.out.join(&name).join(SOLUTION_FILE)));
                Work {
                    sweep: unit.sweep,
                    program: self.program,
                    dir: unit.out.join(&job.name),
                    job,
                    init,
                    sharing,
                }
            }
            Task::Resolve { unit: u, k, .. } => {
                let c = self.certifier(u);
                let r = c.resolve(self.units[u].progress.as_ref().expect("certifying"), k);
                Work {
                    sweep: c.sweep,
                    program: self.program,
                    job: r.job,
                    init: Some((r.from, r.from_file)),
                    sharing,
                    dir: r.dir,
                }
            }
        }
    }

    /// Takes in a task that ended.
    pub(super) fn ended(&mut self, e: Ended) {
        match e.task {
            Task::Chain { unit: u, node: n } => {
                self.units[u].counts.running -= 1;
                self.finish(u, n, e.row, None);
            }
            Task::Resolve { unit: u, k, .. } => {
                let c = self.certifier(u);
                let unit = &mut self.units[u];
                let progress = unit.progress.as_mut().expect("certifying");
                let last = c.resolved(
                    &unit.summary,
                    progress,
                    (k, e.row, e.seconds),
                    u,
                    &mut *self.observer,
                );
                if last && self.failure.is_none() {
                    match c.end_round(&mut unit.summary, progress) {
                        Ok(moves) => {
                            self.next_round(u);
                            if moves > 0 {
                                self.reopen(u);
                            }
                        }
                        Err(err) => {
                            self.failure.get_or_insert((u, err));
                        }
                    }
                }
            }
        }
    }

    /// Job `n` of unit `u` can start: the job before it in its chain (or, for a chain's
    /// first job, its parent chain's first job) has ended. Its warm start is that job when
    /// it converged, else the nearest converged job before it ([`Unit::warm_source`]).
    pub(super) fn begin(&mut self, u: usize, n: usize) {
        let unit = &mut self.units[u];
        let init = unit
            .warm_source(n)
            .map(|b| unit.jobs[unit.nodes[b].job].name.clone());
        let node = &unit.nodes[n];
        let need_start = node.wanted || !node.sources.is_empty() || !unit.reuse.is_empty();
        let start = need_start.then(|| match &init {
            None => Start::Cold,
            Some(name) => decision_vector(&unit.out.join(name).join(SOLUTION_FILE))
                .map_or(Start::Unreadable, Start::Warm),
        });
        let node = &mut unit.nodes[n];
        node.init = init;
        node.start = start;
        node.phase = Phase::Waiting;
        // jobs that waited while its start was unknown can now compare starts
        let waiters = std::mem::take(&mut node.waiters);
        for (wu, wn) in waiters {
            self.resolve(wu, wn);
        }
        self.resolve(u, n);
    }

    /// Decides how waiting job `n` of unit `u` ends: copied from a `--reuse` folder or from
    /// an ended job of an earlier sweep, waiting for one that may still match, or solved.
    pub(super) fn resolve(&mut self, u: usize, n: usize) {
        if self.failure.is_some() || self.units[u].nodes[n].phase != Phase::Waiting {
            return;
        }
        let unit = &self.units[u];
        let node = &unit.nodes[n];
        if !unit.reuse.is_empty() || !node.sources.is_empty() {
            let start = node.start.clone().expect("known once begun");
            if start != Start::Unreadable {
                if !node.looked {
                    let vector = match &start {
                        Start::Warm(v) => Some(v.as_slice()),
                        _ => None,
                    };
                    let found = unit.reuse.find(&unit.problems[node.job], vector);
                    if let Some(src) = found.map(Path::to_path_buf) {
                        self.copy(u, n, src);
                        return;
                    }
                    self.units[u].nodes[n].looked = true;
                }
                let node = &self.units[u].nodes[n];
                let mut next = node.next_source;
                let mut wait_on = None;
                let mut copy_from = None;
                while let Some(&(su, sn)) = node.sources.get(next) {
                    let source_unit = &self.units[su];
                    let s = &source_unit.nodes[sn];
                    let same_start = s.start.as_ref() == Some(&start);
                    match s.phase {
                        Phase::Resumed | Phase::Done => {
                            if s.usable && same_start {
                                let dir = source_unit.out.join(&source_unit.jobs[s.job].name);
                                copy_from = Some(chain_solution_dir(&dir));
                                break;
                            }
                        }
                        Phase::Blocked => {
                            wait_on = Some((su, sn));
                            break;
                        }
                        Phase::Waiting | Phase::Ready | Phase::Running => {
                            if same_start || s.start.is_none() {
                                wait_on = Some((su, sn));
                                break;
                            }
                        }
                    }
                    next += 1;
                }
                self.units[u].nodes[n].next_source = next;
                if let Some(src) = copy_from {
                    self.copy(u, n, src);
                    return;
                }
                if let Some((su, sn)) = wait_on {
                    self.units[su].nodes[sn].waiters.push((u, n));
                    return;
                }
            }
        }
        self.units[u].nodes[n].phase = Phase::Ready;
        self.ready.push(Task::Chain { unit: u, node: n });
    }

    /// Marks job `n` of unit `u` running and tells the observer it started.
    fn mark_running(&mut self, u: usize, n: usize) {
        let total = {
            let unit = &mut self.units[u];
            unit.nodes[n].phase = Phase::Running;
            unit.counts.running += 1;
            self.total()
        };
        let unit = &self.units[u];
        let node = &unit.nodes[n];
        self.observer
            .started(u, &unit.jobs[node.job], node.init.as_deref(), &total);
    }

    /// Copies job `n` of unit `u` from the job folder `src` (no worker slot taken).
    pub(super) fn copy(&mut self, u: usize, n: usize, src: PathBuf) {
        self.mark_running(u, n);
        let unit = &self.units[u];
        let node = &unit.nodes[n];
        let job = &unit.jobs[node.job];
        let row = reuse_job(unit.out, job, node.init.as_deref(), &src);
        self.units[u].counts.running -= 1;
        self.finish(u, n, row, Some(src));
    }

    /// Job `n` of unit `u` ended with `row` (copied from `from`): the row goes into the
    /// summary, the next job of the chain and the jobs waiting for this one go on.
    pub(super) fn finish(&mut self, u: usize, n: usize, row: Row, from: Option<PathBuf>) {
        let unit = &mut self.units[u];
        let node = &mut unit.nodes[n];
        node.phase = Phase::Done;
        node.converged = row.converged();
        node.usable =
            node.converged && matches!(node.start, Some(Start::Cold) | Some(Start::Warm(_)));
        let (chain, pos) = (node.chain, node.pos);
        unit.counts.done += 1;
        unit.counts.reused += usize::from(from.is_some());
        unit.counts.failed += usize::from(!row.converged());
        unit.summary.dirs.insert(row.job.clone(), row.job.clone());
        unit.summary.insert(row.clone());
        if let Err(e) = unit.summary.write(unit.out) {
            self.failure.get_or_insert((u, e));
        }
        unit.left -= 1;
        unit.chain_left[chain] -= 1;
        if unit.chain_left[chain] == 0 {
            unit.live -= 1;
        }
        let total = self.total();
        self.observer.finished(u, &row, from.as_deref(), &total);
        if self.failure.is_some() {
            return;
        }
        let unit = &self.units[u];
        let mut next: Vec<usize> = unit.chains[chain]
            .get(pos + 1)
            .copied()
            .into_iter()
            .collect();
        if pos == 0 {
            next.extend(unit.children[chain].iter().map(|&c| unit.chains[c][0]));
        }
        for next in next {
            if self.units[u].nodes[next].phase == Phase::Blocked {
                self.begin(u, next);
            }
        }
        let waiters = std::mem::take(&mut self.units[u].nodes[n].waiters);
        for (wu, wn) in waiters {
            self.resolve(wu, wn);
        }
        if self.units[u].left == 0 && !self.units[u].chains_over {
            self.chains_done(u);
        }
    }

    /// Every job of unit `u` has ended: its certification starts, or it is done.
    pub(super) fn chains_done(&mut self, u: usize) {
        if self.failure.is_some() {
            return;
        }
        let c = self.certifier(u);
        let unit = &mut self.units[u];
        unit.chains_over = true;
        if unit.certify {
            unit.progress = Some(Progress::after(c.recorded_rounds(&unit.summary)));
            self.next_round(u);
        } else {
            unit.done = true;
        }
        self.reopen(u);
    }

    /// Whether units `u` and `v` have jobs whose solutions may beat each other: a problem
    /// of one equal to a problem of the other apart from the objective's weights, the
    /// solve settings, the symmetry constraint and the prosthesis's kind
    /// ([`crate::certify::family`]).
    fn share_a_space(&self, u: usize, v: usize) -> bool {
        let theirs = &self.units[v].families;
        self.units[u].families.iter().any(|f| theirs.contains(f))
    }

    /// The converged solutions of the other units that share a decision space with unit
    /// `u` ([`Others`]).
    fn others(&self, u: usize) -> Others {
        let mut others = Others::default();
        for (v, unit) in self.units.iter().enumerate() {
            if v == u || !self.share_a_space(u, v) {
                continue;
            }
            let problem_of = |job: &str| {
                unit.jobs
                    .iter()
                    .position(|j| j.name == job)
                    .map(|i| unit.problems[i].clone())
            };
            others.add(&unit.summary, unit.out, &problem_of);
        }
        others
    }

    /// Unit `v`'s solutions changed (its chains ended, or a round kept re-solves): every
    /// other unit that certifies and shares a decision space with it counts its rounds cap
    /// afresh ([`Progress::reopen`]), and one whose certification has ended plans another
    /// round, in which a job that one of `v`'s solutions beats is re-solved from it (and
    /// is marked against them when there is nothing to re-solve). A unit in the middle of
    /// a round plans its next one against `v`'s new solutions anyway.
    pub(super) fn reopen(&mut self, v: usize) {
        for w in 0..self.units.len() {
            if w == v || self.failure.is_some() || !self.share_a_space(v, w) {
                continue;
            }
            let unit = &mut self.units[w];
            let Some(progress) = unit.progress.as_mut() else {
                continue;
            };
            progress.reopen();
            if unit.done {
                unit.done = false;
                self.next_round(w);
            }
        }
    }

    /// Plans unit `u`'s next certification round into the ready list, or ends it.
    pub(super) fn next_round(&mut self, u: usize) {
        let c = self.certifier(u);
        let others = self.others(u);
        let unit = &mut self.units[u];
        let progress = unit.progress.as_mut().expect("certifying");
        if c.next_round(&unit.summary, progress, (u, &others), &mut *self.observer) {
            let rounds_left = progress.rounds_left(unit.settings.rounds) + 1;
            for k in 0..progress.len() {
                let rank = rounds_left * weight(&unit.problems[progress.job(k)], true);
                self.ready.push(Task::Resolve { unit: u, k, rank });
            }
        } else {
            match c.finish(&mut unit.summary, progress, &others) {
                Ok(report) => unit.report = Some(report),
                Err(e) => {
                    self.failure.get_or_insert((u, e));
                }
            }
            unit.done = true;
        }
    }
}

/// Where a node starts from (the chains' order, in the unit's nodes).
impl Unit<'_> {
    /// The node that node `n` starts after and from: the job before it in its chain, or
    /// for a chain's first job the first job of its parent chain (`heads_along`).
    pub(super) fn before(&self, n: usize) -> Option<usize> {
        let node = &self.nodes[n];
        if node.pos > 0 {
            Some(self.chains[node.chain][node.pos - 1])
        } else {
            self.parents[node.chain].map(|p| self.chains[p][0])
        }
    }

    /// The warm start of node `n`: the nearest node back along [`Unit::before`] that
    /// converged. A job that did not converge does not cut its chain's homotopy: the job
    /// after it starts from the last converged solution before it, and only a chain with
    /// none (its head failed, and its parents' heads) starts cold.
    pub(super) fn warm_source(&self, n: usize) -> Option<usize> {
        let mut b = self.before(n);
        while let Some(k) = b {
            if self.nodes[k].converged {
                return Some(k);
            }
            b = self.before(k);
        }
        None
    }
}
