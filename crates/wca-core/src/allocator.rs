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
    check_commands(commands)
}

/// Checks that every command of a batch is finite, naming the first bad row and component.
pub fn check_commands(commands: &[[f64; 4]]) -> Result<(), AllocError> {
    for (row, command) in commands.iter().enumerate() {
        check_finite(command, row)?;
    }
    Ok(())
}

impl<'a> BatchOutput<'a> {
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

    /// The output rows, one `(omega, omega_sq, achieved, weights, saturated)` slot each.
    fn into_rows(self) -> impl Iterator<Item = RowSlots<'a>> {
        self.omega
            .iter_mut()
            .zip(self.omega_sq.iter_mut())
            .zip(self.achieved.iter_mut())
            .zip(self.weights.iter_mut())
            .zip(self.saturated.iter_mut())
            .map(
                |((((omega, omega_sq), achieved), weights), saturated)| RowSlots {
                    omega,
                    omega_sq,
                    achieved,
                    weights,
                    saturated,
                },
            )
    }
}

/// The output slots of one row of a batch.
struct RowSlots<'a> {
    omega: &'a mut [f64; 6],
    omega_sq: &'a mut [f64; 6],
    achieved: &'a mut [f64; 4],
    weights: &'a mut [f64; 3],
    saturated: &'a mut bool,
}

impl RowSlots<'_> {
    #[inline(always)]
    fn write(self, r: &Allocation) {
        *self.omega = r.omega;
        *self.omega_sq = r.omega_sq;
        *self.achieved = r.achieved;
        *self.weights = r.weights;
        *self.saturated = r.saturated;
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

/// Every row of `commands` into `out`, `LANES` rows at a time through the same kernel,
/// compiled for x86-64-v3 where the CPU has it (checked at run time, so the same build runs
/// on every x86-64 CPU).
#[allow(unsafe_code)]
pub(crate) fn allocate_rows<K: Kernel>(
    kernel: &K,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
) -> Result<(), AllocError> {
    validate(commands, &out)?;
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if has_x86_64_v3() {
        // SAFETY: `rows_v3` needs exactly the features `has_x86_64_v3` found on this CPU.
        unsafe { rows_v3(kernel, commands, out) };
        return Ok(());
    }
    rows(kernel, commands, out);
    Ok(())
}

/// Whether the CPU has every feature [`rows_v3`] is compiled for (x86-64-v3's).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
fn has_x86_64_v3() -> bool {
    use std::is_x86_feature_detected as has;
    has!("avx")
        && has!("avx2")
        && has!("fma")
        && has!("bmi1")
        && has!("bmi2")
        && has!("lzcnt")
        && has!("movbe")
        && has!("popcnt")
        && has!("f16c")
}

/// [`rows`] compiled for x86-64-v3 (AVX2, FMA, BMI1/2, ...).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[target_feature(enable = "avx,avx2,fma,bmi1,bmi2,lzcnt,movbe,popcnt,f16c")]
fn rows_v3<K: Kernel>(kernel: &K, commands: &[[f64; 4]], out: BatchOutput<'_>) {
    rows(kernel, commands, out);
}

/// Rows of a batch as lanes: `rows[i][j]` becomes `lanes[j].0[i]`.
#[inline(always)]
#[allow(
    clippy::indexing_slicing,
    reason = "both indices come from `from_fn` over the arrays' own constant lengths"
)]
fn to_lanes<const N: usize>(rows: &[[f64; N]; LANES]) -> [Lanes; N] {
    core::array::from_fn(|j| Lanes(core::array::from_fn(|i| rows[i][j])))
}

/// The inverse of [`to_lanes`].
#[inline(always)]
#[allow(
    clippy::indexing_slicing,
    reason = "both indices come from `from_fn` over the arrays' own constant lengths"
)]
fn to_rows<const N: usize>(lanes: &[Lanes; N]) -> [[f64; N]; LANES] {
    core::array::from_fn(|i| core::array::from_fn(|j| lanes[j].0[i]))
}

/// The batch driver: sizes already checked by [`validate`].
#[inline(always)]
fn rows<K: Kernel>(kernel: &K, commands: &[[f64; 4]], out: BatchOutput<'_>) {
    let (mixer, bounds) = (kernel.mixer(), kernel.bounds());
    let (groups, rest) = commands.as_chunks::<LANES>();
    let (omega, omega_rest) = out.omega.as_chunks_mut::<LANES>();
    let (omega_sq, omega_sq_rest) = out.omega_sq.as_chunks_mut::<LANES>();
    let (achieved, achieved_rest) = out.achieved.as_chunks_mut::<LANES>();
    let (weights, weights_rest) = out.weights.as_chunks_mut::<LANES>();
    let (saturated, saturated_rest) = out.saturated.as_chunks_mut::<LANES>();
    let slots = omega
        .iter_mut()
        .zip(omega_sq.iter_mut())
        .zip(achieved.iter_mut())
        .zip(weights.iter_mut())
        .zip(saturated.iter_mut());
    for (group, ((((o, osq), ach), w), sat)) in groups.iter().zip(slots) {
        let d = kernel.decide(to_lanes(group));
        let (lane_omega, lane_omega_sq, lane_achieved) = finish(mixer, bounds, d.omega_sq);
        *o = to_rows(&lane_omega);
        *osq = to_rows(&lane_omega_sq);
        *ach = to_rows(&lane_achieved);
        *w = to_rows(&d.weights);
        let raw = to_rows(&d.omega_sq);
        for ((s, reduced), (clipped, raw)) in
            sat.iter_mut().zip(d.reduced.0).zip(osq.iter().zip(raw))
        {
            *s = reduced != 0.0 || (K::REPORTS_CLIPPING && *clipped != raw);
        }
    }
    let rest_out = BatchOutput {
        omega: omega_rest,
        omega_sq: omega_sq_rest,
        achieved: achieved_rest,
        weights: weights_rest,
        saturated: saturated_rest,
    };
    for (command, row) in rest.iter().zip(rest_out.into_rows()) {
        row.write(&allocate_one(kernel, *command));
    }
}
