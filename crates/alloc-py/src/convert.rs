//! Python objects to plain Rust values, with every failure raised as an `AllocError`.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{InvalidInputError, InvalidParameterError};

/// A real-valued parameter; anything not convertible to float is an `InvalidParameterError`.
pub(crate) fn real(ob: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    ob.extract::<f64>().map_err(|_| {
        let kind = ob
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        InvalidParameterError::new_err(format!("{name} must be a real number, got {kind}"))
    })
}

/// `ob` as a C-contiguous float64 array, converting like `numpy.ascontiguousarray`.
fn float64_array<'py>(ob: &Bound<'py, PyAny>, what: &str) -> PyResult<Bound<'py, PyAny>> {
    let py = ob.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    py.import("numpy")?
        .getattr("ascontiguousarray")?
        .call((ob,), Some(&kwargs))
        .map_err(|e| InvalidInputError::new_err(format!("{what} cannot be read as float64: {e}")))
}

fn shape_of(ob: &Bound<'_, PyAny>) -> String {
    ob.getattr("shape")
        .and_then(|s| s.str())
        .map(|s| s.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// One command of `N` components from a 1-D array or any sequence of numbers.
pub(crate) fn command<const N: usize>(ob: &Bound<'_, PyAny>, layout: &str) -> PyResult<[f64; N]> {
    if let Ok(array) = ob.cast::<PyArray1<f64>>() {
        if let Ok(slice) = array.readonly().as_slice() {
            if let Ok(values) = <[f64; N]>::try_from(slice) {
                return Ok(values);
            }
        }
    } else if let Ok(values) = ob.extract::<[f64; N]>() {
        return Ok(values);
    }
    let array = float64_array(ob, "command")?;
    let shape = shape_of(&array);
    let values = array
        .cast::<PyArray1<f64>>()
        .ok()
        .and_then(|a| a.to_vec().ok());
    values
        .and_then(|v| <[f64; N]>::try_from(v).ok())
        .ok_or_else(|| {
            InvalidInputError::new_err(format!(
                "command must have shape ({N},) as {layout}, got shape {shape}"
            ))
        })
}

/// A batch of commands, shape `(k, N)`, as a contiguous float64 array.
pub(crate) fn commands<'py, const N: usize>(
    ob: &Bound<'py, PyAny>,
    layout: &str,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let array = match ob.cast::<PyArray2<f64>>() {
        Ok(a) if a.is_c_contiguous() => a.clone().into_any(),
        _ => float64_array(ob, "commands")?,
    };
    match array.cast::<PyArray2<f64>>() {
        Ok(a) if a.shape()[1] == N => Ok(a.readonly()),
        _ => Err(InvalidInputError::new_err(format!(
            "commands must have shape (k, {N}), one row {layout} each, got shape {}",
            shape_of(&array)
        ))),
    }
}
