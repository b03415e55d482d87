//! Batch sweeps of gait solves: the sweep file (a base problem config, fixed overrides
//! and a grid of varied config keys), its expansion into named jobs and continuation
//! chains, shards of a sweep for clusters, running the jobs of one or several sweeps as
//! child processes of the `gaitopt` binary from one queue of workers ([`queue`]), the
//! resumable summary table
//! (`summary.csv`, `summary.json`), the certification of the front after the chains
//! (dominance check and repairs, [`certify`]) and the merge of shards' summaries.
//!
//! It does not solve anything itself: every job is `gaitopt solve` in its own process,
//! because Ipopt's linear solver MUMPS is not thread-safe, and each job's config is
//! loaded and validated by `gaitopt-solve`. It draws no progress bar either: callers
//! receive events through [`Observer`]. The format of a sweep file is in [`spec`] and
//! `configs/sweeps/README.md`; the columns of the summary are in [`summary`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod certify;
pub mod grid;
pub mod merge;
pub mod queue;
mod recorded;
pub mod reuse;
pub mod run;
pub mod spec;
pub mod summary;

pub use certify::{recheck, Certifier, Report};
pub use grid::{chains, expand, Job, Shard, ShardError};
pub use merge::{merge, MergeError};
pub use queue::{run_queue, Listed, Queue, Stats};
pub use reuse::Reuse;
pub use run::{plan, run, Counts, Observer, Outcome, Plan, RunError, RunOptions, Silent};
pub use spec::{CertifySettings, SpecError, Sweep};
pub use summary::{Row, Summary, SummaryError};
