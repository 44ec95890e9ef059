//! Control allocation for any multirotor (`v = [T, L, M, N] = A u`, `lower ≤ u ≤ upper`).
#![deny(unsafe_code)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]
#![warn(missing_docs)]
#![allow(clippy::manual_clamp)]

/// The most inputs (rotors) a vehicle may have; arrays are sized for it.
pub const MAX_ROTORS: usize = 12;

pub mod prioritized;
pub mod wls;
