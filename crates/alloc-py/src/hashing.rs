//! `__hash__` for value types made of floats, consistent with their `==`.

use std::hash::{DefaultHasher, Hash, Hasher};

/// A hash of `values` such that equal values (`-0.0 == 0.0` included) hash equally.
pub(crate) fn hash_floats(values: &[f64]) -> u64 {
    let mut hasher = DefaultHasher::new();
    for v in values {
        // `+ 0.0` maps -0.0 to 0.0, which compare equal; NaN never reaches a value type.
        (v + 0.0).to_bits().hash(&mut hasher);
    }
    hasher.finish()
}
