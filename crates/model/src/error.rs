//! The one error type of this crate.

use thiserror::Error;

/// Everything that can go wrong when loading a model or evaluating its dynamics.
///
/// Model-file errors name the file (`origin`), the offending field, its value and what
/// is allowed, so that a user can fix the file without reading this crate.
#[derive(Debug, Error)]
pub enum ModelError {
    /// The model file could not be read.
    #[error("cannot read model file {path}: {source}")]
    Io {
        /// The path that was opened.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid TOML or does not have the expected keys
    /// (unknown keys are rejected).
    #[error("{origin}: {message}")]
    Parse {
        /// Where the text came from (a path or a label).
        origin: String,
        /// The parser's message, naming the key and line.
        message: String,
    },
    /// A field has a value outside what is allowed.
    #[error("{origin}: `{field}` = {value}: {allowed}")]
    Invalid {
        /// Where the text came from.
        origin: String,
        /// The field, e.g. `segment 'thigh_bio'.mass`.
        field: String,
        /// The offending value as written.
        value: String,
        /// What is allowed instead.
        allowed: String,
    },
    /// A phase name could not be turned into a contact set.
    #[error("phase name '{name}': {reason}")]
    Phase {
        /// The phase name as given.
        name: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An argument slice has the wrong length.
    #[error("{argument}: expected length {expected}, got {got}")]
    Dimension {
        /// The argument's name.
        argument: &'static str,
        /// The length the model needs.
        expected: usize,
        /// The length that was passed.
        got: usize,
    },
    /// An argument contains NaN or an infinity.
    #[error("{argument}[{index}] is not finite ({value})")]
    NonFinite {
        /// The argument's name.
        argument: &'static str,
        /// The first non-finite entry.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A point index does not exist in the model.
    #[error("point index {index} out of range (model has {count} points)")]
    PointIndex {
        /// The index given.
        index: usize,
        /// The number of points in the model.
        count: usize,
    },
    /// The mass matrix or the contact Schur complement `J M^-1 J^T` is singular or too
    /// ill-conditioned to solve reliably (for example a foot whose heel and toe are both
    /// constrained while it stands vertical).
    #[error(
        "{matrix} is singular or ill-conditioned: pivot ratio {ratio:.3e} below {threshold:.1e} \
         (contacts: {contacts})"
    )]
    Singular {
        /// Which matrix: `mass matrix` or `contact Schur complement J M^-1 J^T`.
        matrix: &'static str,
        /// Smallest accepted pivot over largest diagonal entry at the failure.
        ratio: f64,
        /// The threshold below which a pivot is rejected.
        threshold: f64,
        /// The contact set in use.
        contacts: String,
    },
}

impl ModelError {
    /// Shorthand for an [`ModelError::Invalid`] error.
    pub(crate) fn invalid(
        origin: &str,
        field: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        ModelError::Invalid {
            origin: origin.to_string(),
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}
