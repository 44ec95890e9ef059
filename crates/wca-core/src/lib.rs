//! Control allocation for planar hexacopters.
//!
//! Three allocators behind one [`Allocator`] interface:
//!
//! - [`Cca`], the classical allocator: the Moore–Penrose pseudo-inverse of the allocation
//!   matrix (eq. 9 of Ducard & Hua, *WCA: A New Efficient Nonlinear Adaptive Control
//!   Allocation for Planar Hexacopters*, IEEE Access 2023), then clipping;
//! - [`Wca`], the paper's weighted pseudo-inverse whose three weights follow closed-form
//!   laws, so every producible roll/pitch torque is reached, thrust comes first, and no
//!   rotor limit is ever exceeded, with no online optimisation;
//! - [`ClampedCca`], the ablation between them: CCA behind WCA's thrust clamp and yaw limit.
//!
//! Signs and orderings follow the project's `conventions.md`: `v = [T, L, M, N]`,
//! `Ω = [ω1², …, ω6²]`, `v = A Ω`.
//!
//! The crate is `no_std` without the default `std` feature (maths from `libm`), and the
//! allocation path allocates nothing.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(unsafe_code)]
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]
#![warn(missing_docs)]
// `max(lo).min(hi)` on purpose: unlike `clamp` it maps NaN into range, never out of it.
#![allow(clippy::manual_clamp)]

mod allocator;
mod attainable;
mod batch;
mod cca;
mod clamped_cca;
mod dispatch;
mod error;
mod math;
mod mixer;
#[cfg(feature = "rayon")]
mod parallel;
mod real;
mod vehicle;
mod wca;
mod weights;

pub use allocator::{Allocation, Allocator};
pub use attainable::{reachable, Reachable, ThrustEnvelope};
pub use batch::{check_commands, BatchOutput};
pub use cca::Cca;
pub use clamped_cca::ClampedCca;
pub use error::AllocError;
pub use mixer::WeightedInverse;
#[cfg(feature = "rayon")]
pub use parallel::allocate_batch_parallel;
pub use real::{Lanes, Real, LANES};
pub use vehicle::{Hexacopter, LIMIT_TOLERANCE, PAPER_YAW_FRACTION};
pub use wca::{Wca, WcaMode, WcaPlan};
pub use weights::{edge_weights, hexagon_norm, interpolated_weights};
