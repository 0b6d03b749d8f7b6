//! `jam::Error` → the Python exception classes of `jam._errors`, with the Rust message.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// The class in `jam._errors` that an error of `kind` becomes: one table for every function
/// (the C API's status comes from the same kinds).
pub fn class_name(kind: jam::ErrorKind) -> &'static str {
    use jam::ErrorKind as K;
    match kind {
        K::Input => "InvalidInputError",
        K::Format => "FormatError",
        K::Weights => "WeightsError",
        K::Limit => "LimitError",
        K::Io => "FileError",
        K::Inference => "PredictionError",
        // `ErrorKind` is non-exhaustive: a kind added later is a bug here until mapped.
        _ => "InternalError",
    }
}

/// The Python exception for `e`: a `jam.JamError` subclass whose message is the Rust one.
pub fn to_py(py: Python<'_>, e: jam::Error) -> PyErr {
    let message = e.to_string();
    let name = class_name(e.kind());
    let class = py.import("jam._errors").and_then(|m| m.getattr(name));
    match class.and_then(|c| c.call1((message.clone(),))) {
        Ok(instance) => PyErr::from_value(instance),
        // Only when the Python half of the package is missing.
        Err(_) if matches!(name, "InvalidInputError" | "LimitError") => {
            PyValueError::new_err(message)
        }
        Err(_) => PyRuntimeError::new_err(message),
    }
}

/// `jam::Result` → `PyResult`.
pub trait IntoPy<T> {
    /// Converts the error with [`to_py`].
    fn py(self, py: Python<'_>) -> PyResult<T>;
}

impl<T> IntoPy<T> for jam::Result<T> {
    fn py(self, py: Python<'_>) -> PyResult<T> {
        self.map_err(|e| to_py(py, e))
    }
}

/// An `InvalidInputError` with `message`.
pub fn invalid(py: Python<'_>, message: impl Into<String>) -> PyErr {
    to_py(py, jam::Error::Invalid(message.into()))
}
