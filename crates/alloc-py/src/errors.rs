//! The exception hierarchy, and the one mapping from the core crates' error enums onto it:
//! an [`Error`] newtype with a `From` impl per core error (as polars does), so every binding
//! function returns `Result<T, Error>` and `?` converts.

use std::panic::{catch_unwind, AssertUnwindSafe};

use multirotor_alloc::MultirotorError;
use pyo3::create_exception;
use pyo3::exceptions::{PyMemoryError, PyValueError};
use pyo3::prelude::*;
use tilt_qp::TiltError;
use wca_core::AllocError as CoreError;

create_exception!(
    alloc,
    AllocError,
    PyValueError,
    "Base of every error alloc raises (a subclass of ValueError)."
);
create_exception!(
    alloc,
    InvalidParameterError,
    AllocError,
    "A vehicle, allocator or simulation parameter is out of its domain or of the wrong type; \
     the message names the parameter and the value."
);
create_exception!(
    alloc,
    InvalidInputError,
    AllocError,
    "A command, a batch or an `out=` result has the wrong type, dtype, shape or layout, or \
     shares memory it must not."
);
create_exception!(
    alloc,
    NonFiniteInputError,
    InvalidInputError,
    "A command holds NaN or an infinity."
);

/// A Python exception on its way out of a binding function.
pub(crate) struct Error(PyErr);

/// What every binding function returns.
pub(crate) type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// An `InvalidParameterError`.
    pub(crate) fn parameter(message: impl Into<String>) -> Self {
        Self(InvalidParameterError::new_err(message.into()))
    }
    /// An `InvalidInputError`.
    pub(crate) fn input(message: impl Into<String>) -> Self {
        Self(InvalidInputError::new_err(message.into()))
    }
    /// A `MemoryError` for a result of `bytes` that cannot be allocated.
    pub(crate) fn memory(what: &str, bytes: Option<usize>) -> Self {
        let size = bytes.map_or_else(
            || "more than the address space".into(),
            |b| format!("{b} bytes"),
        );
        Self(PyMemoryError::new_err(format!(
            "cannot allocate {what}: {size}"
        )))
    }
}

impl From<PyErr> for Error {
    fn from(err: PyErr) -> Self {
        Self(err)
    }
}

impl From<Error> for PyErr {
    fn from(err: Error) -> Self {
        err.0
    }
}

impl From<CoreError> for Error {
    fn from(err: CoreError) -> Self {
        let message = err.to_string();
        Self(match err {
            CoreError::InvalidParameter { .. }
            | CoreError::YawReserveTooLarge { .. }
            | CoreError::UnknownMode => InvalidParameterError::new_err(message),
            CoreError::NonFiniteInput { .. } | CoreError::NonFiniteValue { .. } => {
                NonFiniteInputError::new_err(message)
            }
            CoreError::LengthMismatch { .. } => InvalidInputError::new_err(message),
        })
    }
}

impl From<TiltError> for Error {
    fn from(err: TiltError) -> Self {
        let message = err.to_string();
        Self(match err {
            TiltError::InvalidParameter { .. } | TiltError::RankDeficient { .. } => {
                InvalidParameterError::new_err(message)
            }
            TiltError::NonFiniteInput { .. } => NonFiniteInputError::new_err(message),
            TiltError::SvdNotConverged { .. } | TiltError::Setup(_) => AllocError::new_err(message),
        })
    }
}

impl From<MultirotorError> for Error {
    fn from(err: MultirotorError) -> Self {
        let message = err.to_string();
        Self(match err {
            MultirotorError::InvalidParameter { .. }
            | MultirotorError::RotorCount { .. }
            | MultirotorError::UnknownOption { .. } => InvalidParameterError::new_err(message),
            MultirotorError::NonFiniteInput { .. } => NonFiniteInputError::new_err(message),
            MultirotorError::LengthMismatch { .. } => InvalidInputError::new_err(message),
            MultirotorError::SolverFailed { .. } => AllocError::new_err(message),
        })
    }
}

/// Runs `f`, turning a panic (a bug: the core crates deny every panicking construct) into an
/// `AllocError` instead of pyo3's `PanicException`, which derives from `BaseException` and
/// escapes `except Exception`.
pub(crate) fn guarded<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let text = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(Error(AllocError::new_err(format!(
            "internal error (please report it): {text}"
        ))))
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AllocError", py.get_type::<AllocError>())?;
    m.add(
        "InvalidParameterError",
        py.get_type::<InvalidParameterError>(),
    )?;
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("NonFiniteInputError", py.get_type::<NonFiniteInputError>())?;
    Ok(())
}
