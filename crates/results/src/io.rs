//! Typed reading of a result file and the one atomic writer.

use crate::ResultsError;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Reads the JSON file at `path` into `T`.
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T, ResultsError> {
    let text = std::fs::read_to_string(path).map_err(|source| ResultsError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path)
}

/// Parses JSON `text` into `T` (`path` names the file in errors). A missing or mistyped
/// field is named by its path in the document.
pub fn parse<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T, ResultsError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| field_error(path, e))?;
    de.end().map_err(|source| ResultsError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    Ok(value)
}

fn field_error(path: &Path, e: serde_path_to_error::Error<serde_json::Error>) -> ResultsError {
    let at = e.path().to_string();
    let inner = e.into_inner();
    if inner.is_syntax() || inner.is_eof() || inner.is_io() {
        return ResultsError::Json {
            path: path.to_path_buf(),
            source: inner,
        };
    }
    let text = inner.to_string();
    let text = match text.rfind(" at line ") {
        Some(k) => text[..k].to_string(),
        None => text,
    };
    // serde names a missing field from its parent: name the field itself (the message
    // keeps serde's words, `missing field `x``)
    let missing = text
        .strip_prefix("missing field `")
        .and_then(|s| s.strip_suffix('`'));
    let field = match missing {
        Some(name) if at == "." => name.to_string(),
        Some(name) => format!("{at}.{name}"),
        None => at,
    };
    let message = text;
    ResultsError::Field {
        path: path.to_path_buf(),
        field,
        message,
    }
}

/// `value` as pretty-printed JSON with the keys of every object in sorted order (as the
/// result files have always been written), without a final newline.
pub fn to_pretty_json<T: Serialize>(value: &T) -> String {
    let v = serde_json::to_value(value).expect("result structs serialise to JSON");
    serde_json::to_string_pretty(&v).expect("a JSON value always serialises")
}

/// [`to_pretty_json`] with a final newline: the text of `job.json` and `summary.json`.
pub(crate) fn to_json_file_text<T: Serialize>(value: &T) -> String {
    let mut text = to_pretty_json(value);
    text.push('\n');
    text
}

/// Writes `bytes` to a temporary file beside `path` (creating the folder) and renames it
/// over `path`, so that a reader never sees a half-written file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ResultsError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ResultsError::Io { path, source }
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let mut f = std::fs::File::create(&tmp).map_err(io(&tmp))?;
    f.write_all(bytes).map_err(io(&tmp))?;
    f.sync_all().map_err(io(&tmp))?;
    drop(f);
    std::fs::rename(&tmp, path).map_err(io(path))
}

/// Checks the `format` word `found` of a document read from `path`.
pub fn check_format(
    found: &Option<String>,
    expected: &'static str,
    path: &Path,
) -> Result<(), ResultsError> {
    if found.as_deref() == Some(expected) {
        return Ok(());
    }
    Err(ResultsError::Format {
        path: path.to_path_buf(),
        found: serde_json::to_string(found).unwrap_or_default(),
        expected,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Outer {
        summary: Inner,
    }
    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Inner {
        total_cost_rate: f64,
    }

    #[test]
    fn errors_name_the_file_and_the_field() {
        let p = Path::new("results/x/solution.json");
        let e = parse::<Outer>(r#"{"summary": {}}"#, p).unwrap_err();
        assert_eq!(
            e.to_string(),
            "results/x/solution.json: field `summary.total_cost_rate`: missing field `total_cost_rate`"
        );
        let e = parse::<Outer>(r#"{"summary": {"total_cost_rate": "a"}}"#, p).unwrap_err();
        assert!(
            e.to_string().starts_with(
                "results/x/solution.json: field `summary.total_cost_rate`: invalid type"
            ),
            "{e}"
        );
        let e = parse::<Outer>(r#"{"summary": "#, p).unwrap_err();
        assert!(matches!(e, ResultsError::Json { .. }), "{e}");
    }
}
