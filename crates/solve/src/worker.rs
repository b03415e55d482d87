//! Worker processes: the one way a solve is started beside other solves. `solve --jobs`
//! runs a process per screening share or refined seed, `sweep` a process per job; both go
//! through [`Worker`]. Parallel solves are processes, not threads, because MUMPS (Ipopt's
//! linear solver here) is not thread-safe: two solves in one process crash it.
//!
//! A worker's standard output and error go to its log file; it learns through
//! [`WORKERS_ENV`] how many processes share the machine, so that it takes its share of
//! the cores for its Hessian threads.

use crate::run::WORKERS_ENV;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use thiserror::Error;

/// Why a worker could not be started (a worker that ran and failed is an [`ExitStatus`]).
#[derive(Debug, Error)]
pub enum WorkerError {
    /// The log file could not be created or shared.
    #[error("cannot create {}: {source}", path.display())]
    Log {
        /// The log file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The program could not be started.
    #[error("cannot start {}: {source}", program.display())]
    Start {
        /// The program.
        program: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
}

/// One child process: a program (the `gaitopt` binary), its arguments, its log.
#[derive(Clone, Debug)]
pub struct Worker {
    /// The program, usually `std::env::current_exe()`.
    pub program: PathBuf,
    /// Its arguments, e.g. `solve CONFIG --out DIR -q`.
    pub args: Vec<String>,
    /// Where its standard output and error go (created, or truncated).
    pub log: PathBuf,
    /// How many worker processes run at once, this one included.
    pub sharing: usize,
}

impl Worker {
    /// The command as a POSIX shell line, each word quoted where it needs it.
    pub fn command_line(&self) -> String {
        std::iter::once(self.program.display().to_string())
            .chain(self.args.iter().cloned())
            .map(|a| shell_quote(&a))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// Runs the process to its end, its output into the log.
    pub fn run(&self) -> Result<ExitStatus, WorkerError> {
        let log_error = |source| WorkerError::Log {
            path: self.log.clone(),
            source,
        };
        let log = std::fs::File::create(&self.log).map_err(log_error)?;
        let log_err = log.try_clone().map_err(log_error)?;
        Command::new(&self.program)
            .args(&self.args)
            .env(WORKERS_ENV, self.sharing.to_string())
            .stdin(Stdio::null())
            .stdout(log)
            .stderr(log_err)
            .status()
            .map_err(|source| WorkerError::Start {
                program: self.program.clone(),
                source,
            })
    }
}

/// Runs the worker of every item, at most `at_once` at a time, in the items' order;
/// `on_done` sees each item with its outcome as it ends, in the calling thread.
pub fn run_all<T: Sync>(
    items: &[T],
    at_once: usize,
    worker: impl Fn(&T) -> Worker + Sync,
    mut on_done: impl FnMut(&T, Result<ExitStatus, WorkerError>),
) {
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel();
    std::thread::scope(|s| {
        for _ in 0..at_once.clamp(1, items.len().max(1)) {
            let tx = tx.clone();
            let (next, worker) = (&next, &worker);
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(item) = items.get(i) else { break };
                if tx.send((i, worker(item).run())).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (i, outcome) in rx {
            on_done(&items[i], outcome);
        }
    });
}

/// Why a worker left no result: the signal that killed it, else the last line of its log
/// (without an `error: ` prefix), else its exit code; at most about 300 characters.
/// `expected` names the file it should have written.
pub fn failure_message(status: &ExitStatus, log: &Path, expected: &str) -> String {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            return format!("killed by signal {sig}");
        }
    }
    let last = std::fs::read_to_string(log).ok().and_then(|t| {
        t.lines()
            .rev()
            .map(str::trim)
            .find(|l| !l.is_empty())
            .map(|l| l.strip_prefix("error: ").unwrap_or(l).to_string())
    });
    let mut message = match (last, status.code()) {
        (Some(line), _) => line,
        (None, Some(code)) => format!("exit code {code} without a {expected}"),
        (None, None) => format!("ended without a {expected}"),
    };
    if message.len() > 300 {
        let mut cut = 300;
        while !message.is_char_boundary(cut) {
            cut -= 1;
        }
        message.truncate(cut);
        message.push_str("...");
    }
    message
}

/// Quotes a word for a POSIX shell when it needs it.
pub fn shell_quote(word: &str) -> String {
    let plain = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "_-./=:,+@%".contains(c));
    if plain {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shell_quoting() {
        assert_eq!(shell_quote("lambda=0.1"), "lambda=0.1");
        assert_eq!(shell_quote("cost_model=\"work\""), "'cost_model=\"work\"'");
        assert_eq!(shell_quote("it's"), "'it'\\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    fn sh(dir: &Path, name: &str, script: &str) -> Worker {
        Worker {
            program: "/bin/sh".into(),
            args: vec!["-c".into(), script.into()],
            log: dir.join(format!("{name}.log")),
            sharing: 3,
        }
    }

    #[test]
    fn every_item_runs_once_at_most_at_once_at_a_time_with_its_log_and_share() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        // each worker marks itself running, records how many run with it, then ends
        let items: Vec<usize> = (0..7).collect();
        let mut done = Vec::new();
        run_all(
            &items,
            2,
            |i| {
                let script = format!(
                    "touch {d}/run-{i}; ls {d} | grep -c '^run-' > {d}/seen-{i}; \
                     echo share $GAITOPT_WORKERS; sleep 0.2; rm {d}/run-{i}; exit {}",
                    i % 2,
                    d = d.display()
                );
                sh(d, &i.to_string(), &script)
            },
            |i, outcome| done.push((*i, outcome.unwrap().success())),
        );
        done.sort_unstable();
        let expected: Vec<(usize, bool)> = (0..7).map(|i| (i, i % 2 == 0)).collect();
        assert_eq!(done, expected);
        for i in 0..7 {
            let seen: usize = std::fs::read_to_string(d.join(format!("seen-{i}")))
                .unwrap()
                .trim()
                .parse()
                .unwrap();
            assert!((1..=2).contains(&seen), "worker {i} ran beside {seen} - 1");
            let log = std::fs::read_to_string(d.join(format!("{i}.log"))).unwrap();
            assert_eq!(log.trim(), "share 3");
        }
    }

    #[test]
    fn a_failure_is_told_by_the_logs_last_line_or_the_exit_code() {
        let dir = tempfile::tempdir().unwrap();
        let w = sh(
            dir.path(),
            "a",
            "echo working; echo 'error: lambda = 2'; exit 1",
        );
        let status = w.run().unwrap();
        assert_eq!(
            failure_message(&status, &w.log, "solution.json"),
            "lambda = 2"
        );
        let w = sh(dir.path(), "b", "exit 3");
        let status = w.run().unwrap();
        assert_eq!(
            failure_message(&status, &w.log, "solution.json"),
            "exit code 3 without a solution.json"
        );
        let missing = Worker {
            program: dir.path().join("no-such-program"),
            ..w
        };
        let err = missing.run().unwrap_err().to_string();
        assert!(
            err.contains("cannot start") && err.contains("no-such-program"),
            "{err}"
        );
    }
}
