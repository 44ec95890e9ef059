//! Control allocation for general multirotors: `n` fixed rotors (`4 ≤ n ≤ MAX_ROTORS`) whose
//! thrusts act along `−z_b`, the allocators of the common flight stacks behind one
//! [`Allocate`] trait, rotor faults (effectiveness) and per-call bounds (rate limits).
//!
//! It is its own crate, not part of `wca-core`, because it serves other vehicles (quad,
//! octo, coaxial X8, arbitrary layouts, failed rotors) with other methods (PX4's, ArduPilot's,
//! least squares, exact prioritisation): nothing here relies on the planar hexacopter's
//! closed forms, and `wca-core` stays the small `no_std` implementation of one paper. It
//! depends on `wca-core` only for [`Multirotor::from_hexacopter`].
//!
//! Signs and frames are those of the project's `docs/conventions.md` ("General
//! multirotor"): `v = [T, L, M, N] = A u`, body frame FRD, `A` is `4 × n`.
//!
//! Every method implements [`Law`] (its law only); the blanket [`Allocate`] impl adds the
//! checks, per-call bounds, final clip, achieved wrench and flags, and [`allocate_batch`]
//! runs any of them over a batch. The allocation path allocates nothing on the heap.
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

mod allocate;
mod batch;
mod error;
mod method;
mod pinv;
mod presets;
pub mod prioritized;
mod priority;
mod rank;
mod rate;
mod sequential;
mod vehicle;
pub mod wls;

pub use allocate::{axis_flags, Allocate, Allocation, AxisFlags, Bounds, Law, FLAG_TOLERANCE};
pub use batch::{allocate_batch, check_batch, BatchBounds, BatchOutput};
pub use error::MultirotorError;
pub use method::{Kind, Method, Setting, Spec};
pub use pinv::PseudoInverse;
pub use presets::Frame;
pub use prioritized::Prioritized;
pub use priority::PriorityMixer;
pub use rank::{prioritized_inverse, PrioritizedInverse, RANK_TOLERANCE};
pub use rate::{rate_bounds, RateBounds};
pub use sequential::{Airmode, SequentialDesaturation, MINIMUM_YAW_MARGIN};
pub use vehicle::{Multirotor, MAX_ROTORS};
pub use wls::Wls;

/// Names of the four axes of `v`, in order.
pub const AXES: [&str; 4] = ["T", "L", "M", "N"];
