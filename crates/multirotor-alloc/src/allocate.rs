//! The allocator interface: [`Law`] (what a method writes), [`Allocate`] (what users call,
//! implemented once for every law), per-call bounds and the result with its flags.

use crate::error::MultirotorError;
use crate::vehicle::{Multirotor, MAX_ROTORS};

/// Relative tolerance of the axis flags: an axis is limited when `|achieved − command|`
/// exceeds `FLAG_TOLERANCE` times that axis's reach ([`Multirotor::reach`]). Far above
/// rounding of the exact methods (~1e-15), far below any deliberate reduction.
pub const FLAG_TOLERANCE: f64 = 1e-9;

/// Per-call bounds on `u`, each of length `n`, overriding the vehicle's (rate limits,
/// faults). They must be finite, `lower ≤ upper`, and within the vehicle's bounds.
#[derive(Debug, Clone, Copy)]
pub struct Bounds<'a> {
    /// Lower bounds on `u`.
    pub lower: &'a [f64],
    /// Upper bounds on `u`.
    pub upper: &'a [f64],
}

/// Which axes a result did not produce, see [`FLAG_TOLERANCE`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AxisFlags {
    /// `T` differs from the command.
    pub thrust_limited: bool,
    /// `L` or `M` differs from the command.
    pub torque_limited: bool,
    /// `N` differs from the command.
    pub yaw_limited: bool,
}

/// The flags of `achieved` against `command` on a vehicle of axis reach `reach`.
pub fn axis_flags(command: &[f64; 4], achieved: &[f64; 4], reach: &[f64; 4]) -> AxisFlags {
    let off = |i: usize| {
        let (c, a, r) = (
            command.get(i).copied().unwrap_or(0.0),
            achieved.get(i).copied().unwrap_or(0.0),
            reach.get(i).copied().unwrap_or(0.0),
        );
        let gap = (c - a).abs();
        gap.is_nan() || gap > FLAG_TOLERANCE * r
    };
    AxisFlags {
        thrust_limited: off(0),
        torque_limited: off(1) || off(2),
        yaw_limited: off(3),
    }
}

/// The result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// The actuator command (`n` entries used), within the bounds in force.
    pub u: [f64; MAX_ROTORS],
    /// Number of rotors.
    pub n: usize,
    /// `A u`, the wrench `[T, L, M, N]` produced.
    pub achieved: [f64; 4],
    /// The command was not produced: any of the three axis flags.
    pub saturated: bool,
    /// See [`AxisFlags`].
    pub thrust_limited: bool,
    /// See [`AxisFlags`].
    pub torque_limited: bool,
    /// See [`AxisFlags`].
    pub yaw_limited: bool,
    /// Axes the current `A` cannot produce ([`Multirotor::lost_axes`]).
    pub lost_axes: [bool; 4],
}

impl Default for Allocation {
    fn default() -> Self {
        Self {
            u: [0.0; MAX_ROTORS],
            n: 0,
            achieved: [0.0; 4],
            saturated: false,
            thrust_limited: false,
            torque_limited: false,
            yaw_limited: false,
            lost_axes: [false; 4],
        }
    }
}

impl Allocation {
    /// The used part of `u`.
    pub fn u(&self) -> &[f64] {
        self.u.get(..self.n).unwrap_or(&[])
    }
    /// Rotor speeds `ω = √u` (rad/s) for a vehicle whose `u` is squared speed (meaningless
    /// otherwise; negative `u` gives 0).
    pub fn omega(&self) -> [f64; MAX_ROTORS] {
        self.u.map(|x| x.max(0.0).sqrt())
    }
}

/// What one allocation method writes: its law, and how it adapts to a changed `A`.
///
/// The [`Allocate`] blanket impl does the rest: input checks, per-call bounds, the final
/// clip to the bounds (which also maps NaN into range), `A u`, the flags.
pub trait Law {
    /// The vehicle allocated for now (with the effectiveness last set).
    fn vehicle(&self) -> &Multirotor;
    /// The vehicle as built (effectiveness 1), which [`Allocate::set_effectiveness`] scales.
    fn nominal(&self) -> &Multirotor;
    /// Adopts `vehicle` (the nominal one with its columns scaled), rebuilding only what
    /// depends on `A`.
    fn refit(&mut self, vehicle: Multirotor) -> Result<(), MultirotorError>;
    /// Writes `u` (length `n`) for a finite `command`, within `lower ≤ u ≤ upper` (length
    /// `n`, already validated) as far as the method guarantees (the driver clips after).
    fn solve(
        &mut self,
        command: &[f64; 4],
        lower: &[f64],
        upper: &[f64],
        u: &mut [f64],
    ) -> Result<(), MultirotorError>;
}

/// Checks a command is finite.
pub(crate) fn check_command(command: &[f64; 4], row: usize) -> Result<(), MultirotorError> {
    match command.iter().position(|x| !x.is_finite()) {
        Some(component) => Err(MultirotorError::NonFiniteInput { row, component }),
        None => Ok(()),
    }
}

/// Checks per-call bounds against the vehicle: length `n`, finite, `lower ≤ upper`, within
/// the vehicle's own bounds.
pub(crate) fn check_bounds(veh: &Multirotor, bounds: &Bounds<'_>) -> Result<(), MultirotorError> {
    let n = veh.n();
    for (name, s) in [("lower", bounds.lower), ("upper", bounds.upper)] {
        if s.len() != n {
            return Err(MultirotorError::LengthMismatch {
                name,
                expected: n,
                got: s.len(),
            });
        }
    }
    let rows = bounds
        .lower
        .iter()
        .zip(bounds.upper)
        .zip(veh.lower().iter().zip(veh.upper()));
    for (j, ((&lo, &hi), (&vlo, &vhi))) in rows.enumerate() {
        if !lo.is_finite() {
            return Err(MultirotorError::invalid("lower", Some(j), lo, "finite"));
        }
        if !hi.is_finite() {
            return Err(MultirotorError::invalid("upper", Some(j), hi, "finite"));
        }
        if lo < vlo {
            return Err(MultirotorError::invalid(
                "lower",
                Some(j),
                lo,
                "at least the vehicle's lower bound",
            ));
        }
        if hi > vhi {
            return Err(MultirotorError::invalid(
                "upper",
                Some(j),
                hi,
                "at most the vehicle's upper bound",
            ));
        }
        if lo > hi {
            return Err(MultirotorError::invalid(
                "upper",
                Some(j),
                hi,
                "at least lower at the same index",
            ));
        }
    }
    Ok(())
}

/// Runs a law on a checked command and bounds, then clips, evaluates and flags.
pub(crate) fn run<L: Law + ?Sized>(
    law: &mut L,
    command: &[f64; 4],
    lower: &[f64],
    upper: &[f64],
    out: &mut Allocation,
) -> Result<(), MultirotorError> {
    let n = law.vehicle().n();
    out.n = n;
    out.u = [0.0; MAX_ROTORS];
    let u = out.u.get_mut(..n).unwrap_or(&mut []);
    law.solve(command, lower, upper, u)?;
    for ((x, lo), hi) in u.iter_mut().zip(lower).zip(upper) {
        *x = x.max(*lo).min(*hi);
    }
    let veh = law.vehicle();
    out.achieved = veh.wrench(&out.u);
    let flags = axis_flags(command, &out.achieved, &veh.reach());
    out.thrust_limited = flags.thrust_limited;
    out.torque_limited = flags.torque_limited;
    out.yaw_limited = flags.yaw_limited;
    out.saturated = flags.thrust_limited || flags.torque_limited || flags.yaw_limited;
    out.lost_axes = veh.lost_axes();
    Ok(())
}

/// One allocation method on a [`Multirotor`]: `v = [T, L, M, N]` in, `u` out. Implemented
/// for every [`Law`].
pub trait Allocate {
    /// Allocates `command` within `bounds` (the vehicle's if `None`) into `out`. Errors on
    /// non-finite input or invalid bounds, leaving `out` and the allocator's state as they
    /// were; a command the vehicle cannot produce is no error (see the flags).
    fn allocate(
        &mut self,
        command: [f64; 4],
        bounds: Option<Bounds<'_>>,
        out: &mut Allocation,
    ) -> Result<(), MultirotorError>;
    /// The vehicle allocated for now.
    fn vehicle(&self) -> &Multirotor;
    /// Sets the per-rotor effectiveness `eta` (in `[0, 1]`, length `n`) relative to the
    /// vehicle as built; on error nothing changes.
    fn set_effectiveness(&mut self, eta: &[f64]) -> Result<(), MultirotorError>;
}

impl<L: Law + ?Sized> Allocate for L {
    fn allocate(
        &mut self,
        command: [f64; 4],
        bounds: Option<Bounds<'_>>,
        out: &mut Allocation,
    ) -> Result<(), MultirotorError> {
        check_command(&command, 0)?;
        let (mut lower, mut upper) = ([0.0; MAX_ROTORS], [0.0; MAX_ROTORS]);
        let veh = Law::vehicle(self);
        let n = veh.n();
        let (lo, hi) = match bounds {
            Some(b) => {
                check_bounds(veh, &b)?;
                (b.lower, b.upper)
            }
            None => (veh.lower(), veh.upper()),
        };
        lower.iter_mut().zip(lo).for_each(|(d, s)| *d = *s);
        upper.iter_mut().zip(hi).for_each(|(d, s)| *d = *s);
        let (lower, upper) = (lower.get(..n).unwrap_or(&[]), upper.get(..n).unwrap_or(&[]));
        let mut result = Allocation::default();
        run(self, &command, lower, upper, &mut result)?;
        *out = result;
        Ok(())
    }

    fn vehicle(&self) -> &Multirotor {
        Law::vehicle(self)
    }

    fn set_effectiveness(&mut self, eta: &[f64]) -> Result<(), MultirotorError> {
        let vehicle = self.nominal().with_effectiveness(eta)?;
        self.refit(vehicle)
    }
}
