//! The allocator interface, its result type, and the driver that runs a method's kernel on
//! one command (batches: [`crate::batch`]).

use crate::batch::{validate, BatchOutput};
use crate::error::AllocError;
use crate::mixer::WeightedInverse;
use crate::real::Real;
use crate::vehicle::Hexacopter;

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
    /// The command was outside what the method can produce and was reduced: for WCA the
    /// thrust was clamped, the roll/pitch torque scaled or the yaw torque limited; for CCA a
    /// rotor speed was clipped.
    pub saturated: bool,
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
/// clip, and `1` where it reduced the command (`0` otherwise).
pub(crate) struct Decision<R> {
    pub weights: [R; 3],
    pub omega_sq: [R; 6],
    pub reduced: R,
}

/// A method's law, written once over [`Real`].
pub(crate) trait Kernel {
    /// Whether clipping `Ω` to its bounds counts as saturation (CCA) or only removes
    /// rounding (WCA, whose `Ω` is within bounds by construction).
    const REPORTS_CLIPPING: bool;
    fn mixer(&self) -> &WeightedInverse;
    fn bounds(&self) -> (f64, f64);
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
    let clipped = K::REPORTS_CLIPPING && omega_sq != d.omega_sq;
    Allocation {
        omega,
        omega_sq,
        achieved,
        weights: d.weights,
        saturated: d.reduced != 0.0 || clipped,
    }
}
