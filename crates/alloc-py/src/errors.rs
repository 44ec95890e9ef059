//! The exception hierarchy, and the one mapping from the core error enum onto it.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use tilt_qp::TiltError;
use wca_core::AllocError as CoreError;

create_exception!(
    alloc,
    AllocError,
    PyValueError,
    "Base of every error alloc raises."
);
create_exception!(
    alloc,
    InvalidParameterError,
    AllocError,
    "A vehicle or allocator parameter is out of its domain."
);
create_exception!(
    alloc,
    InvalidInputError,
    AllocError,
    "A command has the wrong shape or a dtype that cannot be read as float64."
);
create_exception!(
    alloc,
    NonFiniteInputError,
    InvalidInputError,
    "A command holds NaN or an infinity."
);

/// The single mapping from hexacopter errors to Python exceptions.
pub(crate) fn to_py(err: CoreError) -> PyErr {
    let message = err.to_string();
    match err {
        CoreError::InvalidParameter { .. }
        | CoreError::YawReserveTooLarge { .. }
        | CoreError::UnknownMode => InvalidParameterError::new_err(message),
        CoreError::NonFiniteInput { .. } => NonFiniteInputError::new_err(message),
        CoreError::LengthMismatch { .. } => InvalidInputError::new_err(message),
    }
}

/// The single mapping from vectoring-rotor errors to Python exceptions.
pub(crate) fn tilt_to_py(err: TiltError) -> PyErr {
    let message = err.to_string();
    match err {
        TiltError::InvalidParameter { .. } | TiltError::RankDeficient { .. } => {
            InvalidParameterError::new_err(message)
        }
        TiltError::NonFiniteInput { .. } => NonFiniteInputError::new_err(message),
        TiltError::Setup(_) => AllocError::new_err(message),
    }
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
