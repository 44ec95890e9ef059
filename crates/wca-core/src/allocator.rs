//! The allocator interface, its result types, and the drivers that run a method's kernel on
//! one command or, `LANES` at a time, on a batch.

use crate::error::AllocError;
use crate::mixer::WeightedInverse;
use crate::real::{Lanes, Real, LANES};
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

/// Output slices of a batch, one row per command.
#[derive(Debug)]
pub struct BatchOutput<'a> {
    /// `ω`, rad/s.
    pub omega: &'a mut [[f64; 6]],
    /// `Ω = ω²`.
    pub omega_sq: &'a mut [[f64; 6]],
    /// `A Ω`.
    pub achieved: &'a mut [[f64; 4]],
    /// `[a, b, c]`.
    pub weights: &'a mut [[f64; 3]],
    /// See [`Allocation::saturated`].
    pub saturated: &'a mut [bool],
}

/// Checks a batch before any row is allocated: output sizes match, every command is finite.
pub(crate) fn validate(commands: &[[f64; 4]], out: &BatchOutput<'_>) -> Result<(), AllocError> {
    out.check_rows(commands.len())?;
    for (row, command) in commands.iter().enumerate() {
        check_finite(command, row)?;
    }
    Ok(())
}

impl BatchOutput<'_> {
    fn check_rows(&self, expected: usize) -> Result<(), AllocError> {
        let rows = [
            self.omega.len(),
            self.omega_sq.len(),
            self.achieved.len(),
            self.weights.len(),
            self.saturated.len(),
        ];
        match rows.into_iter().find(|&got| got != expected) {
            Some(got) => Err(AllocError::LengthMismatch { expected, got }),
            None => Ok(()),
        }
    }

    #[inline(always)]
    fn write(&mut self, row: usize, r: &Allocation) {
        self.omega[row] = r.omega;
        self.omega_sq[row] = r.omega_sq;
        self.achieved[row] = r.achieved;
        self.weights[row] = r.weights;
        self.saturated[row] = r.saturated;
    }
}

fn check_finite(command: &[f64; 4], row: usize) -> Result<(), AllocError> {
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
        mut out: BatchOutput<'_>,
    ) -> Result<(), AllocError> {
        validate(commands, &out)?;
        for (row, command) in commands.iter().enumerate() {
            out.write(row, &self.allocate_finite(*command));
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

/// Clipped squared speeds, speeds and the wrench they produce.
#[inline(always)]
fn finish<R: Real>(
    mixer: &WeightedInverse,
    bounds: (f64, f64),
    raw: [R; 6],
) -> ([R; 6], [R; 6], [R; 4]) {
    let (lo, hi) = (R::splat(bounds.0), R::splat(bounds.1));
    let omega_sq = raw.map(|x| x.max(lo).min(hi));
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

/// Every row of `commands` into `out`, `LANES` rows at a time through the same kernel.
pub(crate) fn allocate_rows<K: Kernel>(
    kernel: &K,
    commands: &[[f64; 4]],
    mut out: BatchOutput<'_>,
) -> Result<(), AllocError> {
    validate(commands, &out)?;
    let (mixer, bounds) = (kernel.mixer(), kernel.bounds());
    let (groups, rest) = commands.as_chunks::<LANES>();
    for (g, group) in groups.iter().enumerate() {
        let v: [Lanes; 4] = core::array::from_fn(|j| Lanes(core::array::from_fn(|i| group[i][j])));
        let d = kernel.decide(v);
        let (omega, omega_sq, achieved) = finish(mixer, bounds, d.omega_sq);
        for i in 0..LANES {
            let row = g * LANES + i;
            let lane = |x: &[Lanes; 6]| core::array::from_fn(|j| x[j].0[i]);
            out.omega[row] = lane(&omega);
            out.omega_sq[row] = lane(&omega_sq);
            out.achieved[row] = core::array::from_fn(|j| achieved[j].0[i]);
            out.weights[row] = core::array::from_fn(|j| d.weights[j].0[i]);
            let clipped =
                K::REPORTS_CLIPPING && (0..6).any(|j| omega_sq[j].0[i] != d.omega_sq[j].0[i]);
            out.saturated[row] = d.reduced.0[i] != 0.0 || clipped;
        }
    }
    let start = groups.len() * LANES;
    for (i, command) in rest.iter().enumerate() {
        out.write(start + i, &allocate_one(kernel, *command));
    }
    Ok(())
}
