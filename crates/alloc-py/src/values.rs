//! What value types share: `__hash__` consistent with `==`, and the module function that
//! rebuilds one in `__reduce__`.

use std::hash::{DefaultHasher, Hash, Hasher};

use pyo3::prelude::*;

/// The private function of `alloc._alloc` that rebuilds a value from its `__reduce__` state.
pub(crate) fn unpickler<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("alloc._alloc")?.getattr(name)
}

/// A hash of `values` such that equal values (`-0.0 == 0.0` included) hash equally.
pub(crate) fn hash_floats(values: &[f64]) -> u64 {
    let mut hasher = DefaultHasher::new();
    for v in values {
        // `+ 0.0` maps -0.0 to 0.0, which compare equal; NaN never reaches a value type.
        (v + 0.0).to_bits().hash(&mut hasher);
    }
    hasher.finish()
}
