//! Grid expansion, job names, continuation chains and shards.
//!
//! The grid is every combination of the `[vary]` lists, the first key varying slowest
//! (nested loops in file order). A job is named by its varied values,
//! `key=value` joined by `_` (`lambda=0.1_symmetry=false`), with characters outside
//! `[A-Za-z0-9._+-]` in a value replaced by `-` and a `model` path shortened to its file
//! stem. A sweep without `[vary]` is one job named `base`.
//!
//! A chain is the jobs on one line of the continuation key (all other varied values
//! equal), in the order of that key's list, cut before each value of `split_at` (each
//! piece a chain of its own); without continuation each job is its own chain. Chains are
//! numbered by their first job in grid order, and shard `K/N` takes the chains `K-1`,
//! `K-1+N`, `K-1+2N`, ... so that continuation stays inside a shard.
//!
//! With `heads_along` (see [`crate::spec::Heads`]) the chains form trees: a chain's first
//! job starts from its parent chain's first job. A tree is then one unit of sharding: its
//! root chain's number decides the shard of every chain in it.

use crate::spec::{set_literal, SpecError, Sweep};
use std::fmt;
use std::path::Path;
use std::str::FromStr;

/// The name of the one job of a sweep without `[vary]`.
pub const BASE_JOB: &str = "base";

/// One solve of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Job {
    /// Position in grid order.
    pub index: usize,
    /// Folder name under the sweep's output folder.
    pub name: String,
    /// The varied keys and this job's values, in `[vary]` order.
    pub values: Vec<(String, toml::Value)>,
    /// `key=value` overrides handed to `gaitopt solve --set`: `[set]`, then the varied
    /// values.
    pub sets: Vec<String>,
}

/// The text of a value in a job name.
fn name_part(key: &str, value: &toml::Value) -> String {
    let text = match value {
        toml::Value::String(s) if key == "model" => Path::new(s)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| s.clone()),
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    let safe: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._+-".contains(c) {
                c
            } else {
                '-'
            }
        })
        .collect();
    format!("{key}={safe}")
}

/// Every job of the sweep, in grid order.
pub fn expand(sweep: &Sweep) -> Result<Vec<Job>, SpecError> {
    let fixed: Vec<String> = sweep
        .set
        .iter()
        .map(|(k, v)| format!("{k}={}", set_literal(v)))
        .collect();
    let total: usize = sweep.vary.iter().map(|a| a.values.len()).product();
    let mut jobs = Vec::with_capacity(total);
    for index in 0..total {
        // mixed-radix digits, the last axis fastest
        let mut rest = index;
        let mut picks = vec![0; sweep.vary.len()];
        for (i, axis) in sweep.vary.iter().enumerate().rev() {
            picks[i] = rest % axis.values.len();
            rest /= axis.values.len();
        }
        let values: Vec<(String, toml::Value)> = sweep
            .vary
            .iter()
            .zip(&picks)
            .map(|(a, &p)| (a.key.clone(), a.values[p].clone()))
            .collect();
        let name = if values.is_empty() {
            BASE_JOB.to_string()
        } else {
            values
                .iter()
                .map(|(k, v)| name_part(k, v))
                .collect::<Vec<_>>()
                .join("_")
        };
        let mut sets = fixed.clone();
        sets.extend(
            values
                .iter()
                .map(|(k, v)| format!("{k}={}", set_literal(v))),
        );
        jobs.push(Job {
            index,
            name,
            values,
            sets,
        });
    }
    for (i, job) in jobs.iter().enumerate() {
        if let Some(other) = jobs[..i].iter().find(|o| o.name == job.name) {
            return Err(SpecError::Invalid {
                field: "vary".into(),
                value: format!("{:?} and {:?}", other.values, job.values),
                allowed: format!(
                    "values that give distinct job names (both are `{}`)",
                    job.name
                ),
            });
        }
    }
    Ok(jobs)
}

/// A job's varied values, leaving out those of the axes `skip` (indices into `[vary]`).
fn values_except<'j>(job: &'j Job, skip: &[usize]) -> Vec<&'j toml::Value> {
    job.values
        .iter()
        .enumerate()
        .filter(|(k, _)| !skip.contains(k))
        .map(|(_, (_, v))| v)
        .collect()
}

/// Where a job's value of axis `a` (an index into `[vary]`) stands in that axis's list.
fn value_index(sweep: &Sweep, job: &Job, a: usize) -> usize {
    sweep.vary[a]
        .values
        .iter()
        .position(|v| *v == job.values[a].1)
        .expect("a job's value is one of its axis's")
}

/// The continuation chains: each a list of indices into `jobs`, in the order they run.
pub fn chains(sweep: &Sweep, jobs: &[Job]) -> Vec<Vec<usize>> {
    if sweep.continuation.is_none() {
        return (0..jobs.len()).map(|i| vec![i]).collect();
    }
    let along = sweep
        .continuation_axis()
        .expect("continuation is a varied key (checked when parsing)");
    let mut lines: Vec<(Vec<&toml::Value>, Vec<usize>)> = Vec::new();
    for (i, job) in jobs.iter().enumerate() {
        let others = values_except(job, &[along]);
        match lines.iter_mut().find(|(o, _)| *o == others) {
            Some((_, members)) => members.push(i),
            None => lines.push((others, vec![i])),
        }
    }
    let mut out = Vec::with_capacity(lines.len());
    for (_, mut members) in lines {
        members.sort_by_key(|&i| value_index(sweep, &jobs[i], along));
        let mut piece = Vec::new();
        for i in members {
            if !piece.is_empty()
                && sweep
                    .split_at
                    .contains(&value_index(sweep, &jobs[i], along))
            {
                out.push(std::mem::take(&mut piece));
            }
            piece.push(i);
        }
        out.push(piece);
    }
    out
}

/// The parent of every chain (indices into `chains`): the chain whose first job its first
/// job starts from (`heads_along`), `None` for a chain that starts cold. The parent has the
/// same varied values but for `heads_along`, whose value is one step nearer to
/// `heads_from` in its list.
pub fn head_parents(sweep: &Sweep, jobs: &[Job], chains: &[Vec<usize>]) -> Vec<Option<usize>> {
    let Some(heads) = &sweep.heads else {
        return vec![None; chains.len()];
    };
    let along = sweep
        .vary
        .iter()
        .position(|a| a.key == heads.along)
        .expect("heads_along is a varied key (checked when parsing)");
    // a chain is named by its first job's values; its parent's differ from them in
    // `along` alone (the continuation value too is the same: the first of the list, or
    // the same `split_at` value)
    let skip = [along];
    let index_of = |job: &Job| value_index(sweep, job, along);
    chains
        .iter()
        .map(|chain| {
            let head = &jobs[chain[0]];
            let i = index_of(head);
            let nearer = match i.cmp(&heads.from) {
                std::cmp::Ordering::Equal => return None,
                std::cmp::Ordering::Less => i + 1,
                std::cmp::Ordering::Greater => i - 1,
            };
            let key = values_except(head, &skip);
            chains.iter().position(|c| {
                let job = &jobs[c[0]];
                index_of(job) == nearer && values_except(job, &skip) == key
            })
        })
        .collect()
}

/// The root of chain `c`'s tree: `c` itself when it has no parent.
pub fn root(parents: &[Option<usize>], mut c: usize) -> usize {
    while let Some(p) = parents[c] {
        c = p;
    }
    c
}

/// Shard `k` of `n` (1-based): every `n`-th chain starting at chain `k - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1 ..= n.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// Whether chain `chain` (0-based) belongs to this shard.
    pub fn holds(&self, chain: usize) -> bool {
        chain % self.n == self.k - 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// A `--shard` value that is not `K/N` with `1 <= K <= N`.
#[derive(Debug, thiserror::Error)]
#[error("shard {0:?} is not allowed: K/N with whole numbers 1 <= K <= N, e.g. 2/8")]
pub struct ShardError(pub String);

impl FromStr for Shard {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Self, ShardError> {
        let bad = || ShardError(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn sweep(body: &str) -> Sweep {
        let path: PathBuf =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/sweeps/t.toml");
        Sweep::parse(&format!("base = \"../paper/amputee.toml\"\n{body}"), &path).unwrap()
    }

    fn names(jobs: &[Job]) -> Vec<&str> {
        jobs.iter().map(|j| j.name.as_str()).collect()
    }

    #[test]
    fn grid_is_every_combination_first_key_slowest() {
        let s = sweep("[vary]\nlambda = [0.1, 0.95]\nsymmetry = [false, true]\n");
        let jobs = expand(&s).unwrap();
        assert_eq!(
            names(&jobs),
            [
                "lambda=0.1_symmetry=false",
                "lambda=0.1_symmetry=true",
                "lambda=0.95_symmetry=false",
                "lambda=0.95_symmetry=true",
            ]
        );
        assert_eq!(jobs[3].sets, ["lambda=0.95", "symmetry=true"]);
        assert_eq!(jobs[2].index, 2);
    }

    #[test]
    fn names_are_filesystem_safe_and_sets_are_toml() {
        let s = sweep(
            "[set]\nseeds = 1\n[vary]\ncost_model = [\"force-squared\", \"a b/c\"]\nprosthesis.mass_factor = [1.0, 0.5]\n",
        );
        let jobs = expand(&s).unwrap();
        assert_eq!(
            names(&jobs),
            [
                "cost_model=force-squared_prosthesis.mass_factor=1.0",
                "cost_model=force-squared_prosthesis.mass_factor=0.5",
                "cost_model=a-b-c_prosthesis.mass_factor=1.0",
                "cost_model=a-b-c_prosthesis.mass_factor=0.5",
            ]
        );
        assert_eq!(
            jobs[0].sets,
            [
                "seeds=1",
                "cost_model=\"force-squared\"",
                "prosthesis.mass_factor=1.0"
            ]
        );
    }

    #[test]
    fn model_values_are_named_by_file_stem() {
        let s = sweep(
            "continuation = \"none\"\n[vary]\nmodel = [\"../models/amputee.toml\", \"../models/non-amputee.toml\"]\n",
        );
        assert_eq!(
            names(&expand(&s).unwrap()),
            ["model=amputee", "model=non-amputee"]
        );
    }

    #[test]
    fn colliding_names_are_refused() {
        let s = sweep("[vary]\ncost_model = [\"a/b\", \"a b\"]\n");
        let err = expand(&s).unwrap_err();
        assert!(err.to_string().contains("distinct job names"), "{err}");
    }

    #[test]
    fn no_vary_is_one_base_job() {
        let s = sweep("[set]\nseeds = 1\n");
        let jobs = expand(&s).unwrap();
        assert_eq!(names(&jobs), ["base"]);
        assert_eq!(jobs[0].sets, ["seeds=1"]);
        assert_eq!(chains(&s, &jobs), [[0]]);
    }

    #[test]
    fn chains_follow_the_continuation_key_in_list_order() {
        let s = sweep(
            "continuation = \"lambda\"\n[vary]\nsymmetry = [false, true]\nlambda = [0.9, 0.1, 0.5]\n",
        );
        let jobs = expand(&s).unwrap();
        assert_eq!(chains(&s, &jobs), [vec![0, 1, 2], vec![3, 4, 5]]);
        // the continuation key first: chains interleave in grid order
        let s = sweep("[vary]\nlambda = [0.1, 0.2]\nsymmetry = [false, true]\n");
        let jobs = expand(&s).unwrap();
        assert_eq!(chains(&s, &jobs), [vec![0, 2], vec![1, 3]]);
        let s = sweep("continuation = \"none\"\n[vary]\nlambda = [0.1, 0.2]\n");
        let jobs = expand(&s).unwrap();
        assert_eq!(chains(&s, &jobs), [vec![0], vec![1]]);
    }

    #[test]
    fn split_at_cuts_each_line_into_chains_that_start_at_the_cut() {
        let s = sweep(
            "continuation = \"lambda\"\nsplit_at = [0.95]\n[vary]\nsymmetry = [false, true]\n\
             lambda = [0.1, 0.5, 0.95, 0.99]\n",
        );
        let jobs = expand(&s).unwrap();
        assert_eq!(
            chains(&s, &jobs),
            [vec![0, 1], vec![2, 3], vec![4, 5], vec![6, 7]]
        );
        assert_eq!(jobs[2].name, "symmetry=false_lambda=0.95");
        // heads_along: a piece's first job starts from the piece at the same cut
        let s = sweep(
            "continuation = \"lambda\"\nsplit_at = [0.95]\nheads_along = \"speed\"\n\
             heads_from = 1.3\n[vary]\nspeed = [1.1, 1.3]\nlambda = [0.1, 0.95]\n",
        );
        let jobs = expand(&s).unwrap();
        let c = chains(&s, &jobs);
        assert_eq!(c, [vec![0], vec![1], vec![2], vec![3]]);
        assert_eq!(head_parents(&s, &jobs, &c), [Some(2), Some(3), None, None]);
        // only values of the continuation key other than its first, each once
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/sweeps/t.toml");
        for (bad, said) in [
            ("split_at = [0.1]", "other than its first"),
            ("split_at = [0.3]", "0.5, 0.95"),
            ("split_at = [0.5, 0.5]", "each once"),
            (
                "continuation = \"none\"\nsplit_at = [0.5]",
                "only with a continuation key",
            ),
        ] {
            let text = format!(
                "base = \"../paper/amputee.toml\"\n{bad}\n[vary]\nlambda = [0.1, 0.5, 0.95]\n"
            );
            let err = Sweep::parse(&text, &path).unwrap_err().to_string();
            assert!(
                err.contains("split_at") && err.contains(said),
                "{bad}: {err}"
            );
        }
    }

    #[test]
    fn chain_heads_start_outward_from_the_root_value() {
        let s = sweep(
            "continuation = \"lambda\"\nheads_along = \"speed\"\nheads_from = 1.3\n\
             [vary]\nspeed = [0.9, 1.1, 1.3, 1.5]\nlambda = [0.1, 0.2]\nsymmetry = [false, true]\n",
        );
        let jobs = expand(&s).unwrap();
        let chains = chains(&s, &jobs);
        let parents = head_parents(&s, &jobs, &chains);
        let head = |c: usize| jobs[chains[c][0]].name.as_str();
        let parent = |c: usize| parents[c].map(head);
        for c in 0..chains.len() {
            let name = head(c);
            let expected = match &name[..9] {
                "speed=1.3" => None,
                "speed=1.1" => Some(name.replace("speed=1.1", "speed=1.3")),
                "speed=0.9" => Some(name.replace("speed=0.9", "speed=1.1")),
                "speed=1.5" => Some(name.replace("speed=1.5", "speed=1.3")),
                other => panic!("{other}"),
            };
            assert_eq!(parent(c), expected.as_deref(), "{name}");
            // every tree has its root at the root value, the symmetry value kept
            assert!(head(root(&parents, c)).starts_with("speed=1.3"));
            assert_eq!(head(root(&parents, c))[9..], name[9..]);
        }
        // without heads_along every chain starts on its own
        let plain = sweep("[vary]\nspeed = [0.9, 1.3]\nlambda = [0.1, 0.2]\n");
        let jobs = expand(&plain).unwrap();
        let chains = super::chains(&plain, &jobs);
        assert_eq!(head_parents(&plain, &jobs, &chains), [None, None]);
    }

    #[test]
    fn shards_split_chains_and_are_validated() {
        let shard: Shard = "2/3".parse().unwrap();
        assert_eq!(shard, Shard { k: 2, n: 3 });
        let held: Vec<usize> = (0..7).filter(|&c| shard.holds(c)).collect();
        assert_eq!(held, [1, 4]);
        for bad in ["0/2", "3/2", "1", "a/b", "1/0", "-1/2"] {
            let err = bad.parse::<Shard>().unwrap_err();
            assert!(err.to_string().contains("1 <= K <= N"), "{bad}: {err}");
        }
        // every chain lands in exactly one shard
        for c in 0..10 {
            let n = (1..=4).filter(|&k| Shard { k, n: 4 }.holds(c)).count();
            assert_eq!(n, 1);
        }
    }
}
