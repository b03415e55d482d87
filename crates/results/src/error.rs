//! The error of reading and writing result files: it names the file and, for a field that
//! is missing or of the wrong type, the field's path inside the document.

use std::path::PathBuf;
use thiserror::Error;

/// Errors reading or writing a result file.
#[derive(Debug, Error)]
pub enum ResultsError {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// The text is not JSON (syntax error or cut short).
    #[error("{}: not JSON: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's message (line and column).
        #[source]
        source: serde_json::Error,
    },
    /// A field is missing or has the wrong type.
    #[error("{}: field `{field}`: {message}", path.display())]
    Field {
        /// The file.
        path: PathBuf,
        /// The field's path in the document, e.g. `summary.total_cost_rate` (`.` for the
        /// document itself).
        field: String,
        /// What is wrong with it (serde's message without its line and column, e.g.
        /// ``missing field `total_cost_rate` ``).
        message: String,
    },
    /// The `format` word is not the expected one.
    #[error("{}: format is {found}, expected \"{expected}\"", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// The format found (JSON text, `null` when absent).
        found: String,
        /// The format expected.
        expected: &'static str,
    },
    /// A CSV file that cannot be read as a table.
    #[error("{}: {message}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}
