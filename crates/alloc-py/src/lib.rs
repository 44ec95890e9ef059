//! Python bindings of `alloc`: conversion of types, arrays and errors only; every law
//! lives in the core crates.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]

use pyo3::prelude::*;

mod args;
mod batch;
mod buffers;
mod errors;
mod hexa;
mod multirotor;
mod multirotor_alloc;
mod tilt;
mod tilt_alloc;
mod values;

#[pymodule]
fn _alloc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    hexa::register(m)?;
    tilt::register(m)?;
    tilt_alloc::register(m)?;
    multirotor::register(m)?;
    multirotor_alloc::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // The unpickling helpers (`_allocation`, ...) are importable but not exported.
    let all = m.index()?;
    let public: Vec<String> = all
        .iter()
        .filter_map(|name| name.extract::<String>().ok())
        .filter(|name| !name.starts_with('_') || name == "__version__")
        .collect();
    m.setattr("__all__", public)?;
    Ok(())
}
