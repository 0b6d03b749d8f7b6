//! `jam::Error` → the Python exception classes of `jam._errors`, with the Rust message.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// The class in `jam._errors` that an error becomes.
fn class_name(e: &jam::Error) -> &'static str {
    use jam::Error::*;
    match e {
        Shape { .. } | NonFinite { .. } | Category { .. } | Invalid(_) | Limit { .. } => {
            "InvalidInputError"
        }
        MissingWeight { .. } | WeightShape { .. } | Config(_) => "WeightsError",
        Format { .. } | Json(_) => "FormatError",
        Io { .. } => "FileError",
        NonFiniteOutput(_) => "PredictionError",
        _ => "JamError",
    }
}

/// The Python exception for `e`: a `jam.JamError` subclass whose message is the Rust one.
pub fn to_py(py: Python<'_>, e: jam::Error) -> PyErr {
    let message = e.to_string();
    let class = py
        .import("jam._errors")
        .and_then(|m| m.getattr(class_name(&e)));
    match class.and_then(|c| c.call1((message.clone(),))) {
        Ok(instance) => PyErr::from_value(instance),
        // Only when the Python half of the package is missing.
        Err(_) if matches!(class_name(&e), "InvalidInputError") => PyValueError::new_err(message),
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
