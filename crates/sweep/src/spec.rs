//! The sweep file: its TOML format, reading and validation.
//!
//! ```toml
//! base = "../paper/amputee.toml"   # problem config, relative to the sweep file
//! continuation = "lambda"          # optional; default: the first key of [vary]; "none"
//! certify = true                   # optional: the dominance check and repairs after the
//! certify_rounds = 5               # chains (crate::certify), its rounds cap and margin
//! certify_margin = 1e-4
//! certify_explore_rounds = 1       # optional: neighbour starts in the first rounds only
//! certify_follow_margin = 0.005    # optional: then from neighbours a re-solve moved > 0.5%
//! heads_along = "prosthesis.mass_factor"  # optional: each chain's first job starts from
//! heads_from = 1.0                 # the first job of its neighbour along this key, nearer
//!                                  # to this value; the chain at the value starts cold
//! split_at = [0.95]                # optional: a new chain starts at these values of the
//!                                  # continuation key, as at its first (a search, or heads_along)
//! [set]                            # optional overrides applied to every job
//! seeds = 4
//! [vary]                           # the grid: every combination, lists in their order
//! lambda = [0.1, 0.2, 0.95]
//! symmetry = [false, true]
//! ```
//!
//! Keys are config keys as `gaitopt solve --set` takes them; dotted keys
//! (`prosthesis.mass_factor = [...]`) and sub-tables (`[vary.prosthesis]`) are the same
//! thing. A `model` path in `[set]` or `[vary]` is relative to the sweep file (like
//! `base`) and is handed to the solver as an absolute path.

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

mod certify;
use certify::{certify_settings, RawCertify};
pub use certify::{CertifySettings, MAX_CERTIFY_MARGIN, MAX_CERTIFY_ROUNDS};

/// The value of `continuation` that disables warm starts between jobs.
pub const NO_CONTINUATION: &str = "none";

/// Keys whose change alters the problem size, so a solution cannot warm-start a
/// neighbour along them.
const SIZE_KEYS: [&str; 2] = ["segments", "model"];

/// Errors reading or validating a sweep file.
#[derive(Debug, Error)]
pub enum SpecError {
    /// The file could not be read.
    #[error("cannot read sweep file {path}: {source}")]
    Io {
        /// Path.
        path: String,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax, a missing or an unknown field.
    #[error("{path}: {message}")]
    Parse {
        /// Path.
        path: String,
        /// The parser's message.
        message: String,
    },
    /// A value that is not allowed.
    #[error("{field} = {value} is not allowed: {allowed}")]
    Invalid {
        /// Field of the sweep file.
        field: String,
        /// Value.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A job's config does not load: the error `gaitopt solve` would give.
    #[error("job {job}: {source}")]
    Job {
        /// Job name.
        job: String,
        /// The config error.
        #[source]
        source: Box<gaitopt_solve::ConfigError>,
    },
}

fn invalid(field: &str, value: impl fmt::Display, allowed: &str) -> SpecError {
    SpecError::Invalid {
        field: field.into(),
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// One varied key and its values, in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Config key, dotted (`prosthesis.mass_factor`).
    pub key: String,
    /// Values, in file order; scalars only.
    pub values: Vec<toml::Value>,
}

/// A validated sweep file.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The sweep file as given.
    pub file: PathBuf,
    /// The base problem config, resolved against the sweep file's folder.
    pub base: PathBuf,
    /// Fixed overrides of every job, in file order.
    pub set: Vec<(String, toml::Value)>,
    /// The grid axes, in file order (the first varies slowest).
    pub vary: Vec<Axis>,
    /// The key along which jobs warm-start from their neighbour; `None` disables.
    pub continuation: Option<String>,
    /// What to do after the chains: the dominance check and repairs
    /// ([`crate::certify`]).
    pub certify: CertifySettings,
    /// How the chains' first jobs start: cold (`None`), or from a neighbouring chain's
    /// first job ([`Heads`]).
    pub heads: Option<Heads>,
    /// Where the continuation key's list is cut into separate chains (`split_at`): the
    /// indices, into that key's list, of the values at which a new chain starts, each as
    /// the list's first value does (a search, or from its `heads_along` parent). Empty:
    /// one chain per line. Certification then carries the better of two branches across
    /// the cut ([`crate::certify`], continuation neighbours).
    pub split_at: Vec<usize>,
}

/// Chain heads that start from each other (`heads_along`, `heads_from`): a homotopy
/// across chains. The chain whose `along` value is `from` starts as it would alone (cold,
/// or copied from another sweep); every other chain's first job warm-starts from the first
/// job of the chain one value nearer to `from` in `along`'s list (all other varied values
/// equal), when that converged, else from the nearest converged head nearer to `from`
/// (cold when there is none). With `from = 1.0` in
/// `mass_factor = [0.5, 0.75, 1.0, 1.25, 1.5]`, 0.75 starts from 1.0 and 0.5 from 0.75; 1.25
/// from 1.0 and 1.5 from 1.25. One cold search then serves every chain.
#[derive(Clone, Debug, PartialEq)]
pub struct Heads {
    /// A varied key other than the continuation key.
    pub along: String,
    /// Index of the root value in `along`'s list.
    pub from: usize,
}

/// The file as written, before validation.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    base: PathBuf,
    continuation: Option<String>,
    certify: Option<bool>,
    certify_rounds: Option<i64>,
    certify_margin: Option<f64>,
    certify_explore_rounds: Option<i64>,
    certify_follow_margin: Option<f64>,
    heads_along: Option<String>,
    heads_from: Option<toml::Value>,
    split_at: Option<Vec<toml::Value>>,
    #[serde(default)]
    set: Ordered,
    #[serde(default)]
    vary: Ordered,
}

/// A TOML table in document order (`toml::Table` sorts its keys).
#[derive(Debug, Default)]
struct Ordered(Vec<(String, Node)>);

#[derive(Debug)]
enum Node {
    Table(Ordered),
    Leaf(toml::Value),
}

impl Ordered {
    /// Flattens sub-tables into dotted keys, in document order.
    fn flatten(self, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
        for (k, node) in self.0 {
            let key = if prefix.is_empty() {
                k
            } else {
                format!("{prefix}.{k}")
            };
            match node {
                Node::Table(t) => t.flatten(&key, out),
                Node::Leaf(v) => out.push((key, v)),
            }
        }
    }
}

impl<'de> Deserialize<'de> for Ordered {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Node::deserialize(d)? {
            Node::Table(t) => Ok(t),
            Node::Leaf(v) => Err(de::Error::custom(format!(
                "expected a table, found {}",
                v.type_str()
            ))),
        }
    }
}

impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

struct NodeVisitor;

impl<'de> Visitor<'de> for NodeVisitor {
    type Value = Node;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a TOML value or table")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Node, E> {
        Ok(Node::Leaf(toml::Value::Boolean(v)))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Node, E> {
        Ok(Node::Leaf(toml::Value::Integer(v)))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Node, E> {
        i64::try_from(v)
            .map(|v| Node::Leaf(toml::Value::Integer(v)))
            .map_err(|_| E::custom(format!("integer {v} is too large")))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Node, E> {
        Ok(Node::Leaf(toml::Value::Float(v)))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Node, E> {
        Ok(Node::Leaf(toml::Value::String(v.to_string())))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Node, A::Error> {
        let mut items = Vec::new();
        while let Some(v) = seq.next_element::<toml::Value>()? {
            items.push(v);
        }
        Ok(Node::Leaf(toml::Value::Array(items)))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Node, A::Error> {
        let mut entries = Vec::new();
        while let Some((k, v)) = map.next_entry::<String, Node>()? {
            entries.push((k, v));
        }
        Ok(Node::Table(Ordered(entries)))
    }
}

/// A value as `--set key=VALUE` takes it (TOML syntax: strings quoted).
pub fn set_literal(value: &toml::Value) -> String {
    value.to_string()
}

/// Equal TOML scalars, an integer equal to a float of the same value (`heads_from = 1`
/// names `1.0`).
fn same_value(a: &toml::Value, b: &toml::Value) -> bool {
    match (a, b) {
        (toml::Value::Integer(i), toml::Value::Float(f))
        | (toml::Value::Float(f), toml::Value::Integer(i)) => *i as f64 == *f,
        _ => a == b,
    }
}

fn is_scalar(v: &toml::Value) -> bool {
    matches!(
        v,
        toml::Value::String(_)
            | toml::Value::Integer(_)
            | toml::Value::Float(_)
            | toml::Value::Boolean(_)
    )
}

/// Makes a relative `model` path absolute against `dir` (the sweep file's folder).
fn resolve_model(field: &str, value: &toml::Value, dir: &Path) -> Result<toml::Value, SpecError> {
    let s = value.as_str().ok_or_else(|| {
        invalid(
            field,
            value,
            "a path to a model file (a string, relative to the sweep file)",
        )
    })?;
    let path = Path::new(s);
    let joined = if path.is_relative() {
        dir.join(path)
    } else {
        path.to_path_buf()
    };
    let absolute = joined.canonicalize().map_err(|e| {
        invalid(
            field,
            value,
            &format!(
                "an existing model file relative to the sweep file ({}: {e})",
                joined.display()
            ),
        )
    })?;
    Ok(toml::Value::String(absolute.display().to_string()))
}

/// The folder relative paths in the sweep file at `path` are relative to (`.` for a
/// bare file name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    }
}

/// `base`: the problem config, which must exist, resolved against `dir`.
fn resolve_base(base: &Path, dir: &Path) -> Result<PathBuf, SpecError> {
    let joined = dir.join(base);
    joined.canonicalize().map_err(|e| {
        invalid(
            "base",
            base.display(),
            &format!(
                "an existing problem config relative to the sweep file ({}: {e})",
                joined.display()
            ),
        )
    })
}

/// `[set]`: the fixed overrides as dotted keys in file order, a `model` path made
/// absolute.
fn set_overrides(raw: Ordered, dir: &Path) -> Result<Vec<(String, toml::Value)>, SpecError> {
    let mut set = Vec::new();
    raw.flatten("", &mut set);
    for (key, value) in &mut set {
        if key == "model" {
            *value = resolve_model("set.model", value, dir)?;
        }
    }
    Ok(set)
}

/// `[vary]`: the grid axes in file order, none of them a key of `set`.
fn grid_axes(
    raw: Ordered,
    set: &[(String, toml::Value)],
    dir: &Path,
) -> Result<Vec<Axis>, SpecError> {
    let mut flat = Vec::new();
    raw.flatten("", &mut flat);
    flat.into_iter()
        .map(|(key, value)| grid_axis(key, value, set, dir))
        .collect()
}

/// One axis of `[vary]`: a non-empty list of distinct scalars (`model` paths made
/// absolute), for a key not also in `[set]`.
fn grid_axis(
    key: String,
    value: toml::Value,
    set: &[(String, toml::Value)],
    dir: &Path,
) -> Result<Axis, SpecError> {
    let field = format!("vary.{key}");
    let toml::Value::Array(values) = value else {
        return Err(invalid(&field, &value, "a list of values, e.g. [0.1, 0.2]"));
    };
    if values.is_empty() {
        return Err(invalid(&field, "[]", "a list of at least one value"));
    }
    let mut resolved = Vec::with_capacity(values.len());
    for v in &values {
        if !is_scalar(v) {
            return Err(invalid(
                &field,
                v,
                "scalar values (numbers, strings, booleans)",
            ));
        }
        resolved.push(if key == "model" {
            resolve_model(&field, v, dir)?
        } else {
            v.clone()
        });
    }
    for (i, v) in values.iter().enumerate() {
        if values[..i].contains(v) {
            return Err(invalid(&field, v, "each value once in the list"));
        }
    }
    if set.iter().any(|(k, _)| *k == key) {
        return Err(invalid(
            &field,
            toml::Value::Array(values),
            &format!("a key either in [set] or in [vary], not both (`{key}` is in both)"),
        ));
    }
    Ok(Axis {
        key,
        values: resolved,
    })
}

/// `continuation`: a varied key that keeps the problem size, `"none"`, or by default the
/// first varied key (none when that changes the problem size).
fn continuation_key(written: Option<&str>, vary: &[Axis]) -> Result<Option<String>, SpecError> {
    let continuation = match written {
        Some(NO_CONTINUATION) => None,
        Some(key) => {
            if !vary.iter().any(|a| a.key == key) {
                let keys: Vec<&str> = vary.iter().map(|a| a.key.as_str()).collect();
                return Err(invalid(
                    "continuation",
                    format!("{key:?}"),
                    &format!(
                        "a key of [vary] ({}) or \"{NO_CONTINUATION}\"",
                        if keys.is_empty() {
                            "none given".to_string()
                        } else {
                            keys.join(", ")
                        }
                    ),
                ));
            }
            Some(key.to_string())
        }
        None => vary
            .first()
            .map(|a| a.key.clone())
            .filter(|k| !SIZE_KEYS.contains(&k.as_str())),
    };
    if let Some(key) = &continuation {
        if SIZE_KEYS.contains(&key.as_str()) {
            return Err(invalid(
                "continuation",
                format!("{key:?}"),
                &format!(
                    "a key that keeps the problem size (`{key}` changes it, so a neighbour's \
                     solution cannot warm-start the next job); use \"{NO_CONTINUATION}\""
                ),
            ));
        }
    }
    Ok(continuation)
}

/// `heads_along`, `heads_from`: both or neither; `along` a varied key other than the
/// continuation key that keeps the problem size, `from` one of its values.
fn chain_heads(
    along: Option<String>,
    from: Option<toml::Value>,
    vary: &[Axis],
    continuation: Option<&str>,
) -> Result<Option<Heads>, SpecError> {
    let along = match (along, from.as_ref()) {
        (None, None) => return Ok(None),
        (None, Some(from)) => {
            return Err(invalid(
                "heads_from",
                from,
                "only together with heads_along (the varied key the heads start along)",
            ))
        }
        (Some(along), _) => along,
    };
    let bad_along = |allowed: &str| invalid("heads_along", format!("{along:?}"), allowed);
    let Some(axis) = vary.iter().find(|a| a.key == along) else {
        let keys: Vec<&str> = vary.iter().map(|a| a.key.as_str()).collect();
        return Err(bad_along(&format!("a key of [vary] ({})", keys.join(", "))));
    };
    if continuation == Some(along.as_str()) {
        return Err(bad_along(
            "a varied key other than the continuation key (the chains run along that)",
        ));
    }
    if SIZE_KEYS.contains(&along.as_str()) {
        return Err(bad_along(&format!(
            "a key that keeps the problem size (`{along}` changes it)"
        )));
    }
    let listed: Vec<String> = axis.values.iter().map(|v| v.to_string()).collect();
    let one_of = format!("one of vary.{along}'s values ({})", listed.join(", "));
    let Some(from) = from else {
        return Err(invalid("heads_from", "(missing)", &one_of));
    };
    let Some(index) = axis.values.iter().position(|v| same_value(v, &from)) else {
        return Err(invalid("heads_from", &from, &one_of));
    };
    Ok(Some(Heads { along, from: index }))
}

/// `split_at`: values of the continuation key's list other than its first, each once.
fn split_points(
    written: Option<Vec<toml::Value>>,
    vary: &[Axis],
    continuation: Option<&str>,
) -> Result<Vec<usize>, SpecError> {
    let Some(values) = written else {
        return Ok(Vec::new());
    };
    let shown = || {
        let items: Vec<String> = values.iter().map(|v| v.to_string()).collect();
        format!("[{}]", items.join(", "))
    };
    let Some(key) = continuation else {
        return Err(invalid(
            "split_at",
            shown(),
            "only with a continuation key (the chains it cuts run along that)",
        ));
    };
    let axis = vary
        .iter()
        .find(|a| a.key == key)
        .expect("the continuation key is a varied key (checked before)");
    let listed: Vec<String> = axis.values.iter().skip(1).map(|v| v.to_string()).collect();
    let allowed = format!(
        "values of vary.{key} other than its first ({}), each once",
        listed.join(", ")
    );
    let mut out = Vec::with_capacity(values.len());
    for v in &values {
        match axis.values.iter().position(|a| same_value(a, v)) {
            Some(i) if i > 0 && !out.contains(&i) => out.push(i),
            _ => return Err(invalid("split_at", v, &allowed)),
        }
    }
    out.sort_unstable();
    Ok(out)
}

impl Sweep {
    /// Reads and validates a sweep file (not yet the jobs' configs: see
    /// [`Sweep::check_jobs`]).
    pub fn load(path: &Path) -> Result<Sweep, SpecError> {
        let text = std::fs::read_to_string(path).map_err(|source| SpecError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Sweep::parse(&text, path)
    }

    /// Validates the text of a sweep file found at `path` (relative paths in it are
    /// relative to `path`'s folder).
    pub fn parse(text: &str, path: &Path) -> Result<Sweep, SpecError> {
        let raw: RawSweep = toml::from_str(text).map_err(|e| SpecError::Parse {
            path: path.display().to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let dir = folder_of(path);
        let base = resolve_base(&raw.base, dir)?;
        let set = set_overrides(raw.set, dir)?;
        let vary = grid_axes(raw.vary, &set, dir)?;
        let continuation = continuation_key(raw.continuation.as_deref(), &vary)?;
        let certify = certify_settings(RawCertify {
            enabled: raw.certify,
            rounds: raw.certify_rounds,
            explore_rounds: raw.certify_explore_rounds,
            margin: raw.certify_margin,
            follow_margin: raw.certify_follow_margin,
        })?;
        let heads = chain_heads(
            raw.heads_along,
            raw.heads_from,
            &vary,
            continuation.as_deref(),
        )?;
        let split_at = split_points(raw.split_at, &vary, continuation.as_deref())?;
        Ok(Sweep {
            file: path.to_path_buf(),
            base,
            set,
            vary,
            continuation,
            certify,
            heads,
            split_at,
        })
    }

    /// The index into `[vary]` of the continuation key's axis, when there is one.
    pub fn continuation_axis(&self) -> Option<usize> {
        let key = self.continuation.as_ref()?;
        self.vary.iter().position(|a| &a.key == key)
    }

    /// The varied keys, in file order.
    pub fn varied_keys(&self) -> Vec<String> {
        self.vary.iter().map(|a| a.key.clone()).collect()
    }

    /// Loads every job's config as `gaitopt solve` would (file, overrides, model,
    /// problem), so that bad input is reported before any work starts.
    pub fn check_jobs(&self, jobs: &[crate::Job]) -> Result<Vec<gaitopt_solve::Config>, SpecError> {
        let mut configs = Vec::with_capacity(jobs.len());
        for job in jobs {
            let job_error = |source| SpecError::Job {
                job: job.name.clone(),
                source: Box::new(source),
            };
            let config = gaitopt_solve::load(&self.base, &job.sets).map_err(job_error)?;
            config.problem().map_err(job_error)?;
            configs.push(config);
        }
        Ok(configs)
    }
}

#[cfg(test)]
mod tests;
