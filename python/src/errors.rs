//! `jam::Error` → the Python exception classes of `jam._errors`, with the Rust message and
//! the error's fields as attributes.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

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

/// The structured fields of an error, as the exception's attributes (`None` where the error
/// has no such field; `jam._errors.JamError` documents them).
/// A field's number: a float (a non-finite or categorical value) or a count (a limit's).
enum Number {
    Float(f64),
    Count(u64),
}

#[derive(Default)]
struct Fields {
    what: Option<String>,
    index: Option<Vec<usize>>,
    value: Option<Number>,
    limit: Option<u64>,
    limit_name: Option<&'static str>,
    input: Option<String>,
    path: Option<String>,
}

impl Fields {
    fn of(e: &jam::Error) -> Fields {
        use jam::Error as E;
        match e {
            E::Shape { what, .. } => Fields {
                what: Some(what.clone()),
                ..Fields::default()
            },
            E::NonFinite { what, index, value } => Fields {
                what: Some(what.clone()),
                index: Some(index.clone()),
                value: Some(Number::Float(f64::from(*value))),
                ..Fields::default()
            },
            E::Category {
                what,
                index,
                value,
                limit,
            } => Fields {
                what: Some(what.clone()),
                index: Some(index.clone()),
                value: Some(Number::Float(f64::from(*value))),
                limit: Some(*limit as u64),
                ..Fields::default()
            },
            E::Limit {
                name,
                what,
                input,
                value,
                limit,
            } => Fields {
                what: Some(what.clone()),
                value: Some(Number::Count(*value)),
                limit: Some(*limit),
                limit_name: Some(name),
                input: Some(input.clone()),
                ..Fields::default()
            },
            E::Format { path, .. } | E::Io { path, .. } => Fields {
                path: Some(path.display().to_string()),
                ..Fields::default()
            },
            _ => Fields::default(),
        }
    }

    /// Sets the attributes on `exception`.
    fn set(self, exception: &Bound<'_, PyAny>, kind: jam::ErrorKind) -> PyResult<()> {
        exception.setattr("kind", kind.name())?;
        exception.setattr("what", self.what)?;
        let py = exception.py();
        let index = self.index.map(|i| PyTuple::new(py, i)).transpose()?;
        exception.setattr("index", index)?;
        let value = match self.value {
            Some(Number::Float(v)) => v.into_pyobject(py)?.into_any(),
            Some(Number::Count(v)) => v.into_pyobject(py)?.into_any(),
            None => py.None().into_bound(py),
        };
        exception.setattr("value", value)?;
        exception.setattr("limit", self.limit)?;
        exception.setattr("limit_name", self.limit_name)?;
        exception.setattr("input", self.input)?;
        exception.setattr("path", self.path)?;
        Ok(())
    }
}

/// The Python exception for `e`: a `jam.JamError` subclass whose message is the Rust one and
/// whose attributes are its kind and fields.
pub fn to_py(py: Python<'_>, e: jam::Error) -> PyErr {
    let message = e.to_string();
    let kind = e.kind();
    let name = class_name(kind);
    let class = py.import("jam._errors").and_then(|m| m.getattr(name));
    let instance = class.and_then(|c| {
        let instance = c.call1((message.clone(),))?;
        Fields::of(&e).set(&instance, kind)?;
        Ok(instance)
    });
    match instance {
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
