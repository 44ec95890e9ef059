//! Python bindings of `alloc`: conversion of types, arrays and errors only; every law
//! lives in the core crates.

use pyo3::prelude::*;

mod convert;
mod errors;
mod hexa;
mod tilt;

#[pymodule]
fn _alloc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    hexa::register(m)?;
    tilt::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
