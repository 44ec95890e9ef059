//! Fresh result arrays and buffers whose allocation failure is a `MemoryError`, never an
//! abort or a panic.

use numpy::npyffi::PY_ARRAY_API;
use numpy::{Element, PyArray, PyArrayDescrMethods, PyArrayDyn};
use pyo3::prelude::*;

use crate::errors::{Error, Result};

/// A zero-filled C-contiguous NumPy array of `shape` (NumPy's `zeros`, so a failed allocation
/// raises `MemoryError`; rust-numpy's `PyArray::zeros` panics on it instead).
pub(crate) fn zeros<'py, T: Element>(
    py: Python<'py>,
    shape: &[usize],
) -> Result<Bound<'py, PyArrayDyn<T>>> {
    let mut dims = shape
        .iter()
        .map(|&d| isize::try_from(d).map_err(|_| Error::memory("a result", None)))
        .collect::<Result<Vec<isize>>>()?;
    let ndim = i32::try_from(dims.len()).map_err(|_| Error::input("too many dimensions"))?;
    // SAFETY: `dims` holds `ndim` valid extents and outlives the call; `into_dtype_ptr` hands
    // NumPy the reference it steals; a null return means NumPy set a Python error, fetched
    // below, and a non-null one is a new reference to an array of `T` of dimension `ndim`.
    unsafe {
        let ptr = PY_ARRAY_API.PyArray_Zeros(
            py,
            ndim,
            dims.as_mut_ptr(),
            T::get_dtype(py).into_dtype_ptr(),
            0,
        );
        match Bound::from_owned_ptr_or_opt(py, ptr) {
            Some(array) => Ok(array.cast_into_unchecked::<PyArray<T, _>>()),
            None => Err(PyErr::fetch(py).into()),
        }
    }
}

/// `Vec::with_capacity` that reports a `MemoryError` instead of aborting.
pub(crate) fn vec_with_capacity<T>(what: &str, len: usize) -> Result<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| Error::memory(what, len.checked_mul(std::mem::size_of::<T>())))?;
    Ok(v)
}
