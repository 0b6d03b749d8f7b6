//! The crate's one error type.

use std::path::PathBuf;

/// Everything that can go wrong in `jam`, each variant naming what is wrong.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input array has the wrong number of elements or the wrong nesting.
    #[error("{what}: expected shape {expected:?}, found {found}")]
    Shape {
        what: String,
        expected: Vec<usize>,
        found: String,
    },
    /// An input value is NaN or infinite.
    #[error("{what}: non-finite value {value} at index {index:?}")]
    NonFinite {
        what: String,
        index: Vec<usize>,
        value: f32,
    },
    /// A categorical value (agent type, lane type, ...) is outside its table.
    #[error("{what}: value {value} at index {index:?} is outside 0..{limit}")]
    Category {
        what: String,
        index: Vec<usize>,
        value: f32,
        limit: usize,
    },
    /// Any other semantically invalid input (a padding target agent, an empty batch, ...).
    #[error("invalid input: {0}")]
    Invalid(String),
    /// An input claims or needs more than one of the documented limits (`jam::limits`) allows.
    #[error("{input}: {what} is {value}, over the limit of {limit} (jam::limits::{name})")]
    Limit {
        /// The limit's constant in `jam::limits`.
        name: &'static str,
        /// What was measured (a record length, a nesting depth, a number of tracks, ...).
        what: String,
        /// The input it concerns (a file, a scenario, a track).
        input: String,
        /// The value found or claimed.
        value: u64,
        /// The limit.
        limit: u64,
    },
    /// A weight is missing from the weight file.
    #[error("weight `{name}` is missing from the weight file")]
    MissingWeight { name: String },
    /// A weight has the wrong shape.
    #[error("weight `{name}`: expected shape {expected:?}, found {found:?}")]
    WeightShape {
        name: String,
        expected: Vec<usize>,
        found: Vec<usize>,
    },
    /// The weights do not describe a consistent JAM configuration.
    #[error("inconsistent weights: {0}")]
    Config(String),
    /// A file could not be parsed (weights, npz, JSON, TFRecord, ...).
    #[error("{path}: {message}")]
    Format { path: PathBuf, message: String },
    /// [`crate::Kernels::Required`] was asked for, and an op's fast CPU kernel does not apply to
    /// its inputs (another device, dtype or layout).
    #[error(
        "Kernels::Required: the fast `{op}` kernel does not apply here ({reason}); \
         Kernels::Auto would take candle's ops"
    )]
    KernelUnavailable {
        /// The op.
        op: &'static str,
        /// Why its kernel does not apply.
        reason: &'static str,
    },
    /// The network produced a NaN or infinite value (never returned to the caller as data).
    #[error("the network produced a non-finite value in `{0}`")]
    NonFiniteOutput(String),
    /// I/O error with the file it concerns.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Drawing or encoding a picture failed (in memory: a bug, [`ErrorKind::Internal`]; writing
    /// the file is [`Error::Io`]).
    #[error("rendering failed: {0}")]
    Render(String),
    /// An error from candle (without the backtrace candle attaches when `RUST_BACKTRACE`
    /// is set: messages stay one line).
    #[error(transparent)]
    Candle(candle_core::Error),
    /// A JSON error.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A broken invariant inside `jam`: a bug, never the input's fault (please report it).
    #[error("internal error: {0}")]
    Internal(String),
}

impl From<candle_core::Error> for Error {
    fn from(e: candle_core::Error) -> Self {
        Error::Candle(without_backtrace(e))
    }
}

/// `e` without the backtraces candle wraps errors in (they would print with the message).
fn without_backtrace(e: candle_core::Error) -> candle_core::Error {
    use candle_core::Error as C;
    match e {
        C::WithBacktrace { inner, .. } => without_backtrace(*inner),
        C::Context { inner, context } => C::Context {
            inner: Box::new(without_backtrace(*inner)),
            context,
        },
        C::WithPath { inner, path } => C::WithPath {
            inner: Box::new(without_backtrace(*inner)),
            path,
        },
        other => other,
    }
}

/// `Result` with [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What an [`Error`] is about, for callers that handle classes of errors rather than variants
/// (the C status and the Python exception class are derived from it, one table each).
///
/// | kind | variants | C status | Python exception |
/// |---|---|---|---|
/// | `Input` | `Shape`, `NonFinite`, `Category`, `Invalid` | `JAM_ERROR_INVALID_INPUT` | `InvalidInputError` |
/// | `Format` | `Format`, `Json` | `JAM_ERROR_FORMAT` | `FormatError` |
/// | `Weights` | `MissingWeight`, `WeightShape`, `Config` | `JAM_ERROR_WEIGHTS` | `WeightsError` |
/// | `Limit` | `Limit` | `JAM_ERROR_LIMIT` | `LimitError` |
/// | `Io` | `Io` | `JAM_ERROR_IO` | `FileError` |
/// | `Inference` | `NonFiniteOutput`, `KernelUnavailable`, `Candle` | `JAM_ERROR_INFERENCE` | `PredictionError` |
/// | `Internal` | `Internal`, `Render` | `JAM_ERROR_INTERNAL` | `InternalError` |
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// An input value or array is invalid (shape, non-finite number, category, semantics).
    Input,
    /// A file or buffer could not be parsed (weights, npz, JSON, TFRecord, a proto).
    Format,
    /// The weights parse but do not describe a consistent JAM model.
    Weights,
    /// An input claims or needs more than a documented limit ([`crate::limits`]) allows.
    Limit,
    /// A file could not be read or written.
    Io,
    /// The network failed on valid input (a non-finite output, a candle error).
    Inference,
    /// A bug in `jam`: a broken internal invariant.
    Internal,
}

impl ErrorKind {
    /// Every kind, in the order of the table above.
    pub const ALL: [ErrorKind; 7] = [
        ErrorKind::Input,
        ErrorKind::Format,
        ErrorKind::Weights,
        ErrorKind::Limit,
        ErrorKind::Io,
        ErrorKind::Inference,
        ErrorKind::Internal,
    ];

    /// A short lower-case name (`input`, `format`, ...).
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Input => "input",
            ErrorKind::Format => "format",
            ErrorKind::Weights => "weights",
            ErrorKind::Limit => "limit",
            ErrorKind::Io => "io",
            ErrorKind::Inference => "inference",
            ErrorKind::Internal => "internal",
        }
    }
}

impl std::fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl Error {
    /// What the error is about ([`ErrorKind`]).
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Shape { .. } | Error::NonFinite { .. } | Error::Category { .. } => {
                ErrorKind::Input
            }
            Error::Invalid(_) => ErrorKind::Input,
            Error::Limit { .. } => ErrorKind::Limit,
            Error::MissingWeight { .. } | Error::WeightShape { .. } | Error::Config(_) => {
                ErrorKind::Weights
            }
            Error::Format { .. } | Error::Json(_) => ErrorKind::Format,
            Error::Io { .. } => ErrorKind::Io,
            Error::NonFiniteOutput(_) | Error::KernelUnavailable { .. } | Error::Candle(_) => {
                ErrorKind::Inference
            }
            Error::Render(_) | Error::Internal(_) => ErrorKind::Internal,
        }
    }

    /// An [`Error::Format`] for `path`.
    pub fn format(path: impl Into<PathBuf>, message: impl std::fmt::Display) -> Self {
        Error::Format {
            path: path.into(),
            message: message.to_string(),
        }
    }

    /// An [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
