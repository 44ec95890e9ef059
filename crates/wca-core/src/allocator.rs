//! The allocator interface, its result type, and the driver that runs a method's kernel on
//! one command (batches: [`crate::batch`]).

use crate::batch::{validate, BatchOutput};
use crate::error::AllocError;
use crate::mixer::WeightedInverse;
use crate::real::Real;
use crate::vehicle::{Hexacopter, LIMIT_TOLERANCE};

/// The result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Rotor speeds `ω_i` in rad/s, within `[ω_min, ω_max]`.
    pub omega: [f64; 6],
    /// Squared rotor speeds `Ω_i = ω_i²`.
    pub omega_sq: [f64; 6],
    /// The wrench `[T, L, M, N]` these speeds produce, `A Ω`.
    pub achieved: [f64; 4],
    /// The weights `[a, b, c]` of eq. (18) (`1/3` each for CCA).
    pub weights: [f64; 3],
    /// The thrust `T` delivered misses the command's: WCA clamped it to `[T̄_min, T̄_max]`;
    /// CCA's clipping changed it.
    pub thrust_limited: bool,
    /// The roll/pitch torque `(L, M)` delivered misses the command's (either component):
    /// WCA scaled it onto its hexagon; CCA's clipping changed it.
    pub torque_limited: bool,
    /// The yaw torque `N` delivered misses the command's: WCA limited it to `±N_max`; CCA's
    /// clipping changed it.
    pub yaw_limited: bool,
    /// `thrust_limited || torque_limited || yaw_limited`: the command was outside what the
    /// method produces. Each flag means "misses by more than [`LIMIT_TOLERANCE`] times the
    /// axis's reach" ([`Hexacopter::axis_reach`]), so rounding never counts. "Delivered" is
    /// the wrench the method produces: WCA's planned command ([`crate::Wca::plan`], which
    /// `A Ω` reproduces to rounding), CCA's `A Ω` after clipping.
    pub saturated: bool,
}

/// The limit flags `[thrust, torque, yaw]` as `1`/`0` per lane: where `delivered` misses
/// `requested` by more than `tolerance` (per axis of `[T, L, M, N]`).
#[inline(always)]
pub(crate) fn limit_masks<R: Real>(
    tolerance: &[f64; 4],
    requested: [R; 4],
    delivered: [R; 4],
) -> [R; 3] {
    let (zero, one) = (R::splat(0.0), R::splat(1.0));
    let miss = |k: usize| {
        let (r, d, t) = (
            requested.get(k).copied().unwrap_or(zero),
            delivered.get(k).copied().unwrap_or(zero),
            tolerance.get(k).copied().unwrap_or(0.0),
        );
        R::if_le((r - d).abs(), R::splat(t), zero, one)
    };
    [miss(0), miss(1).max(miss(2)), miss(3)]
}

/// The per-axis tolerances of the limit flags for `hexa`.
pub(crate) fn limit_tolerances(hexa: &Hexacopter) -> [f64; 4] {
    hexa.axis_reach().map(|r| LIMIT_TOLERANCE * r)
}

pub(crate) fn check_finite(command: &[f64; 4], row: usize) -> Result<(), AllocError> {
    match command.iter().position(|x| !x.is_finite()) {
        Some(component) => Err(AllocError::NonFiniteInput { row, component }),
        None => Ok(()),
    }
}

/// One allocation method for the planar hexacopter: `v = [T, L, M, N]` in, rotor speeds out.
pub trait Allocator {
    /// The vehicle allocated for.
    fn vehicle(&self) -> &Hexacopter;

    /// Allocates a command known to be finite (a non-finite one gives meaningless speeds
    /// within the limits, never a panic).
    fn allocate_finite(&self, command: [f64; 4]) -> Allocation;

    /// Allocates one command; errors only on non-finite input.
    fn allocate(&self, command: [f64; 4]) -> Result<Allocation, AllocError> {
        check_finite(&command, 0)?;
        Ok(self.allocate_finite(command))
    }

    /// Allocates every row of `commands` into `out`. Checks all rows first, so on error
    /// nothing is written.
    fn allocate_batch(
        &self,
        commands: &[[f64; 4]],
        out: BatchOutput<'_>,
    ) -> Result<(), AllocError> {
        validate(commands, &out)?;
        for (command, row) in commands.iter().zip(out.into_rows()) {
            row.write(&self.allocate_finite(*command));
        }
        Ok(())
    }
}

/// What a method decides for one command (or one per lane): weights, `Ω` before the final
/// clip, and the wrench it means to produce.
pub(crate) struct Decision<R> {
    pub weights: [R; 3],
    pub omega_sq: [R; 6],
    pub produced: [R; 4],
}

/// A method's law, written once over [`Real`].
pub(crate) trait Kernel {
    /// Whether `A Ω` equals the decision's `produced` to rounding (WCA: `Ω` is within bounds
    /// by construction, the final clip only removes rounding), so the limit flags compare
    /// that; otherwise (CCA) they compare the achieved `A Ω` after clipping.
    const PRODUCED_IS_DELIVERED: bool;
    fn mixer(&self) -> &WeightedInverse;
    fn bounds(&self) -> (f64, f64);
    /// [`limit_tolerances`] of the vehicle.
    fn tolerances(&self) -> &[f64; 4];
    fn decide<R: Real>(&self, command: [R; 4]) -> Decision<R>;
}

/// `Ω` clipped to `[ω_min², ω_max²]` (NaN lands in range: see [`Real::min`]).
#[inline(always)]
pub(crate) fn clip_sq<R: Real>(bounds: (f64, f64), raw: [R; 6]) -> [R; 6] {
    let (lo, hi) = (R::splat(bounds.0), R::splat(bounds.1));
    raw.map(|x| x.max(lo).min(hi))
}

/// Clipped squared speeds, speeds and the wrench they produce.
#[inline(always)]
fn finish<R: Real>(
    mixer: &WeightedInverse,
    bounds: (f64, f64),
    raw: [R; 6],
) -> ([R; 6], [R; 6], [R; 4]) {
    let omega_sq = clip_sq(bounds, raw);
    (omega_sq.map(R::sqrt), omega_sq, mixer.wrench(&omega_sq))
}

#[inline(always)]
pub(crate) fn allocate_one<K: Kernel>(kernel: &K, command: [f64; 4]) -> Allocation {
    let d = kernel.decide(command);
    let (omega, omega_sq, achieved) = finish(kernel.mixer(), kernel.bounds(), d.omega_sq);
    let delivered = if K::PRODUCED_IS_DELIVERED {
        d.produced
    } else {
        achieved
    };
    let [thrust, torque, yaw] =
        limit_masks(kernel.tolerances(), command, delivered).map(|m| m != 0.0);
    Allocation {
        omega,
        omega_sq,
        achieved,
        weights: d.weights,
        thrust_limited: thrust,
        torque_limited: torque,
        yaw_limited: yaw,
        saturated: thrust || torque || yaw,
    }
}
