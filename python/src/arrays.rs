//! Numpy in and out: array-likes read as typed arrays, results handed over without copies.

use crate::errors::invalid;
use numpy::{
    AllowTypeChange, Element, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use std::borrow::Cow;

/// An input array read as element type `T` (numpy converts other dtypes and array-likes).
pub struct Input<'py, T: Element> {
    array: PyArrayLikeDyn<'py, T, AllowTypeChange>,
}

impl<'py, T: Element + Copy + 'py> Input<'py, T>
where
    Vec<T>: for<'a> FromPyObject<'a, 'py>,
{
    /// Reads `value` (an array or array-like) as `T`; `name` names it in the error.
    pub fn read(value: &Bound<'py, PyAny>, name: &str) -> PyResult<Self> {
        let py = value.py();
        let array = value.extract().map_err(|_: PyErr| {
            let found = value
                .get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string());
            invalid(
                py,
                format!(
                    "{name}: expected an array-like of numbers (numpy dtype {}), got {found}",
                    numpy::dtype::<T>(py)
                ),
            )
        })?;
        Ok(Input { array })
    }

    /// The shape.
    pub fn shape(&self) -> Vec<usize> {
        self.array.shape().to_vec()
    }

    /// The elements in row-major order: the array's own memory when it is C-contiguous, else
    /// a copy.
    pub fn data(&self) -> Cow<'_, [T]> {
        // `as_slice` also accepts Fortran order, whose memory is not row-major.
        match self.array.as_slice() {
            Ok(slice) if self.array.is_c_contiguous() => Cow::Borrowed(slice),
            _ => Cow::Owned(self.array.as_array().iter().copied().collect()),
        }
    }
}

/// A numpy array of `shape` that takes ownership of `data` (no copy).
pub fn output<'py, T: Element>(
    py: Python<'py>,
    data: Vec<T>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, data)
        .reshape(shape.to_vec())?
        .into_any())
}
