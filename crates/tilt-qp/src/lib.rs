//! Control allocation for fully actuated multicopters with `n` one-axis vectoring rotors,
//! after Nery, Bezerra & Santos, *Control allocation of an arbitrary fully actuated
//! multicopter aerial vehicle equipped with one-DOF vectoring rotors*.
//!
//! The per-rotor planar thrust vector `(f_y, f_z)` (rotor axes) is the design variable, so
//! the allocation equation `u = Γ x` is linear; the non-convex speed/tilt limits are
//! replaced by a convex set `C_i` (exact second-order cone or inscribed polygon), and a
//! convex program is solved with Clarabel, built once and updated in place per command; a
//! dense dual active-set method solves it first, warm-started: the polytope's programs
//! directly, the cone's by tangents of an outer polytope that move as in sequential
//! quadratic programming.
//!
//! Wrenches are `u = [f_x, f_y, f_z, τ_x, τ_y, τ_z]` in body axes (`z` up), as in the
//! project's conventions.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// No panics outside tests (unit-test modules allow these): bad input is an error value, a
// failed solve a status.
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing
)]
// `max(lo).min(hi)` on purpose: unlike `clamp` it maps NaN into range, never out of it.
#![allow(clippy::manual_clamp)]

mod active_set;
mod allocator;
mod cuts;
mod error;
mod parallel;
mod problem;
mod sets;
mod settings;
mod shortcut;
mod vehicle;

pub use allocator::{
    check_wrenches, TiltAllocate, TiltAllocation, TiltAllocator, TiltPseudoInverse, TiltRelaxed,
    TiltStatus, CLOSED_FORM_LIMIT_TOLERANCE, SOLVER_LIMIT_TOLERANCE,
};
pub use error::TiltError;
pub use parallel::{allocate_split, allocate_split_within, BatchBounds};
pub use sets::{check_rotor_bounds, RotorBounds, ThrustSet, BOUND_TOLERANCE, ON_BOUND_TOLERANCE};
pub use settings::TiltSettings;
pub use vehicle::{Rotor, TiltRotorVehicle, MAX_ROTORS};
