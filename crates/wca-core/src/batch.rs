//! Batches: the output slices (each optional, so a caller pays only for what it reads), their
//! checks, and the driver that runs a method's kernel `LANES` commands at a time.

use crate::allocator::{allocate_one, check_finite, clip_sq, limit_masks, Allocation, Kernel};
use crate::error::AllocError;
use crate::real::{Lanes, Real, LANES};

/// Output slices of a batch, one row per command; `None` for an output not wanted (it is
/// then not computed either, where the method allows).
#[derive(Debug, Default)]
pub struct BatchOutput<'a> {
    /// `ω`, rad/s.
    pub omega: Option<&'a mut [[f64; 6]]>,
    /// `Ω = ω²`.
    pub omega_sq: Option<&'a mut [[f64; 6]]>,
    /// `A Ω`.
    pub achieved: Option<&'a mut [[f64; 4]]>,
    /// `[a, b, c]`.
    pub weights: Option<&'a mut [[f64; 3]]>,
    /// See [`Allocation::thrust_limited`].
    pub thrust_limited: Option<&'a mut [bool]>,
    /// See [`Allocation::torque_limited`].
    pub torque_limited: Option<&'a mut [bool]>,
    /// See [`Allocation::yaw_limited`].
    pub yaw_limited: Option<&'a mut [bool]>,
    /// See [`Allocation::saturated`].
    pub saturated: Option<&'a mut [bool]>,
}

/// Checks a batch before any row is allocated: output sizes match, every command is finite.
#[inline(always)]
pub(crate) fn validate(commands: &[[f64; 4]], out: &BatchOutput<'_>) -> Result<(), AllocError> {
    out.check_rows(commands.len())?;
    check_commands(commands)
}

/// Checks that every command of a batch is finite, naming the first bad row and component.
#[inline(always)]
pub fn check_commands(commands: &[[f64; 4]]) -> Result<(), AllocError> {
    // A branch-free scan that vectorises; the row is looked for only when one is bad.
    let all_finite = commands
        .as_flattened()
        .iter()
        .fold(true, |ok, x| ok & x.is_finite());
    if all_finite {
        return Ok(());
    }
    for (row, command) in commands.iter().enumerate() {
        check_finite(command, row)?;
    }
    Ok(())
}

/// An optional output slice split in two.
type Halves<'a, T> = (Option<&'a mut [T]>, Option<&'a mut [T]>);

/// Splits an optional slice at `mid` (`None` stays `None` on both sides).
fn split<T>(s: Option<&mut [T]>, mid: usize) -> Result<Halves<'_, T>, AllocError> {
    match s {
        None => Ok((None, None)),
        Some(s) => {
            let got = s.len();
            let (a, b) = s
                .split_at_mut_checked(mid)
                .ok_or(AllocError::LengthMismatch { expected: mid, got })?;
            Ok((Some(a), Some(b)))
        }
    }
}

/// Iterates an optional slice's elements, or yields `None` forever.
fn slots<T>(s: Option<&mut [T]>) -> impl Iterator<Item = Option<&mut T>> {
    let (some, none) = match s {
        Some(s) => (Some(s.iter_mut().map(Some)), None),
        None => (None, Some(core::iter::repeat_with(|| None))),
    };
    some.into_iter().flatten().chain(none.into_iter().flatten())
}

impl<'a> BatchOutput<'a> {
    /// Every output, each with `rows` rows; `flags` are `[thrust_limited, torque_limited,
    /// yaw_limited, saturated]`.
    pub fn all(
        omega: &'a mut [[f64; 6]],
        omega_sq: &'a mut [[f64; 6]],
        achieved: &'a mut [[f64; 4]],
        weights: &'a mut [[f64; 3]],
        flags: [&'a mut [bool]; 4],
    ) -> Self {
        let [thrust_limited, torque_limited, yaw_limited, saturated] = flags;
        Self {
            omega: Some(omega),
            omega_sq: Some(omega_sq),
            achieved: Some(achieved),
            weights: Some(weights),
            thrust_limited: Some(thrust_limited),
            torque_limited: Some(torque_limited),
            yaw_limited: Some(yaw_limited),
            saturated: Some(saturated),
        }
    }

    fn check_rows(&self, expected: usize) -> Result<(), AllocError> {
        let rows = [
            self.omega.as_ref().map(|s| s.len()),
            self.omega_sq.as_ref().map(|s| s.len()),
            self.achieved.as_ref().map(|s| s.len()),
            self.weights.as_ref().map(|s| s.len()),
            self.thrust_limited.as_ref().map(|s| s.len()),
            self.torque_limited.as_ref().map(|s| s.len()),
            self.yaw_limited.as_ref().map(|s| s.len()),
            self.saturated.as_ref().map(|s| s.len()),
        ];
        match rows.into_iter().flatten().find(|&got| got != expected) {
            Some(got) => Err(AllocError::LengthMismatch { expected, got }),
            None => Ok(()),
        }
    }

    /// The first `mid` rows and the rest.
    pub fn split_at(self, mid: usize) -> Result<(Self, Self), AllocError> {
        let (omega, omega_rest) = split(self.omega, mid)?;
        let (omega_sq, omega_sq_rest) = split(self.omega_sq, mid)?;
        let (achieved, achieved_rest) = split(self.achieved, mid)?;
        let (weights, weights_rest) = split(self.weights, mid)?;
        let (thrust_limited, thrust_rest) = split(self.thrust_limited, mid)?;
        let (torque_limited, torque_rest) = split(self.torque_limited, mid)?;
        let (yaw_limited, yaw_rest) = split(self.yaw_limited, mid)?;
        let (saturated, saturated_rest) = split(self.saturated, mid)?;
        Ok((
            Self {
                omega,
                omega_sq,
                achieved,
                weights,
                thrust_limited,
                torque_limited,
                yaw_limited,
                saturated,
            },
            Self {
                omega: omega_rest,
                omega_sq: omega_sq_rest,
                achieved: achieved_rest,
                weights: weights_rest,
                thrust_limited: thrust_rest,
                torque_limited: torque_rest,
                yaw_limited: yaw_rest,
                saturated: saturated_rest,
            },
        ))
    }

    /// The output rows, one slot per wanted output each.
    pub(crate) fn into_rows(self) -> impl Iterator<Item = RowSlots<'a>> {
        slots(self.omega)
            .zip(slots(self.omega_sq))
            .zip(slots(self.achieved))
            .zip(slots(self.weights))
            .zip(
                slots(self.thrust_limited)
                    .zip(slots(self.torque_limited))
                    .zip(slots(self.yaw_limited))
                    .zip(slots(self.saturated)),
            )
            .map(
                |((((omega, omega_sq), achieved), weights), (((thrust, torque), yaw), sat))| {
                    RowSlots {
                        omega,
                        omega_sq,
                        achieved,
                        weights,
                        flags: [thrust, torque, yaw, sat],
                    }
                },
            )
    }
}

/// The output slots of one row of a batch.
pub(crate) struct RowSlots<'a> {
    omega: Option<&'a mut [f64; 6]>,
    omega_sq: Option<&'a mut [f64; 6]>,
    achieved: Option<&'a mut [f64; 4]>,
    weights: Option<&'a mut [f64; 3]>,
    /// `[thrust_limited, torque_limited, yaw_limited, saturated]`.
    flags: [Option<&'a mut bool>; 4],
}

fn put<T: Copy>(slot: Option<&mut T>, value: T) {
    if let Some(slot) = slot {
        *slot = value;
    }
}

impl RowSlots<'_> {
    #[inline(always)]
    pub(crate) fn write(self, r: &Allocation) {
        put(self.omega, r.omega);
        put(self.omega_sq, r.omega_sq);
        put(self.achieved, r.achieved);
        put(self.weights, r.weights);
        let [thrust, torque, yaw, sat] = self.flags;
        put(thrust, r.thrust_limited);
        put(torque, r.torque_limited);
        put(yaw, r.yaw_limited);
        put(sat, r.saturated);
    }
}

/// The checks (the finiteness scan vectorises too), then every row, `LANES` at a time
/// through the same kernel.
#[inline(always)]
pub(crate) fn checked_rows<K: Kernel>(
    kernel: &K,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
) -> Result<(), AllocError> {
    validate(commands, &out)?;
    rows(kernel, commands, out);
    Ok(())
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

/// An optional output cut into groups of `LANES` rows and the remaining rows.
struct Grouped<'a, T> {
    groups: Option<&'a mut [[T; LANES]]>,
    rest: Option<&'a mut [T]>,
}

impl<T> Grouped<'_, T> {
    /// Group `g`, if this output is wanted (`g` is always in range: sizes were checked).
    #[inline(always)]
    fn group(&mut self, g: usize) -> Option<&mut [T; LANES]> {
        self.groups
            .as_deref_mut()
            .and_then(|groups| groups.get_mut(g))
    }
}

fn grouped<T>(s: Option<&mut [T]>) -> Grouped<'_, T> {
    match s {
        Some(s) => {
            let (groups, rest) = s.as_chunks_mut::<LANES>();
            Grouped {
                groups: Some(groups),
                rest: Some(rest),
            }
        }
        None => Grouped {
            groups: None,
            rest: None,
        },
    }
}

/// The batch driver: sizes already checked by [`validate`]. Each wanted output is written;
/// `ω` (a square root per rotor) and `A Ω` (24 products) are computed only when wanted (`A Ω`
/// also for CCA's limit flags).
#[inline(always)]
fn rows<K: Kernel>(kernel: &K, commands: &[[f64; 4]], out: BatchOutput<'_>) {
    let (mixer, bounds) = (kernel.mixer(), kernel.bounds());
    let (cmd_groups, rest) = commands.as_chunks::<LANES>();
    let (mut omega, mut omega_sq) = (grouped(out.omega), grouped(out.omega_sq));
    let (mut achieved, mut weights) = (grouped(out.achieved), grouped(out.weights));
    let mut flags = [
        grouped(out.thrust_limited),
        grouped(out.torque_limited),
        grouped(out.yaw_limited),
        grouped(out.saturated),
    ];
    let want_flags = flags.iter().any(|f| f.groups.is_some());
    let want_wrench = achieved.groups.is_some() || (want_flags && !K::PRODUCED_IS_DELIVERED);
    for (g, group) in cmd_groups.iter().enumerate() {
        let command = to_lanes(group);
        let d = kernel.decide(command);
        let clipped_sq = clip_sq(bounds, d.omega_sq);
        if let Some(o) = omega.group(g) {
            *o = to_rows(&clipped_sq.map(Lanes::sqrt));
        }
        let wrench = want_wrench.then(|| mixer.wrench(&clipped_sq));
        if let (Some(ach), Some(wrench)) = (achieved.group(g), wrench.as_ref()) {
            *ach = to_rows(wrench);
        }
        if let Some(w) = weights.group(g) {
            *w = to_rows(&d.weights);
        }
        if want_flags {
            let delivered = match wrench {
                Some(wrench) if !K::PRODUCED_IS_DELIVERED => wrench,
                _ => d.produced,
            };
            let [thrust, torque, yaw] = limit_masks(kernel.tolerances(), command, delivered);
            let any = thrust.max(torque).max(yaw);
            for (flag, mask) in flags.iter_mut().zip([thrust, torque, yaw, any]) {
                if let Some(f) = flag.group(g) {
                    for (slot, m) in f.iter_mut().zip(mask.0) {
                        *slot = m != 0.0;
                    }
                }
            }
        }
        if let Some(osq) = omega_sq.group(g) {
            *osq = to_rows(&clipped_sq);
        }
    }
    let [thrust, torque, yaw, sat] = flags.map(|f| f.rest);
    let rest_out = BatchOutput {
        omega: omega.rest,
        omega_sq: omega_sq.rest,
        achieved: achieved.rest,
        weights: weights.rest,
        thrust_limited: thrust,
        torque_limited: torque,
        yaw_limited: yaw,
        saturated: sat,
    };
    for (command, row) in rest.iter().zip(rest_out.into_rows()) {
        row.write(&allocate_one(kernel, *command));
    }
}
