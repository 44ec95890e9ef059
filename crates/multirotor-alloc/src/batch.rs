//! Batches: any [`Allocate`] over `k` commands, with shared or per-row bounds and optional
//! outputs; everything is checked before the first row is allocated.

use crate::allocate::{check_bounds, check_command, Allocate, Allocation, Bounds};
use crate::error::MultirotorError;
use crate::vehicle::Multirotor;

/// Per-call bounds for a batch: `lower`/`upper` of length `n` (every row) or `k n` (row `r`
/// uses entries `r n .. (r + 1) n`).
#[derive(Debug, Clone, Copy)]
pub struct BatchBounds<'a> {
    /// Lower bounds on `u`.
    pub lower: &'a [f64],
    /// Upper bounds on `u`.
    pub upper: &'a [f64],
}

/// Output slices of a batch (row-major, one row per command); `None` for one not wanted.
#[derive(Debug, Default)]
pub struct BatchOutput<'a> {
    /// `u`, `k × n`.
    pub u: Option<&'a mut [f64]>,
    /// `ω = √u`, `k × n` (see [`Allocation::omega`]).
    pub omega: Option<&'a mut [f64]>,
    /// `A u`, `k × 4`.
    pub achieved: Option<&'a mut [[f64; 4]]>,
    /// See [`Allocation::saturated`].
    pub saturated: Option<&'a mut [bool]>,
    /// See [`Allocation::thrust_limited`].
    pub thrust_limited: Option<&'a mut [bool]>,
    /// See [`Allocation::torque_limited`].
    pub torque_limited: Option<&'a mut [bool]>,
    /// See [`Allocation::yaw_limited`].
    pub yaw_limited: Option<&'a mut [bool]>,
}

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<(), MultirotorError> {
    if expected == got {
        Ok(())
    } else {
        Err(MultirotorError::LengthMismatch {
            name,
            expected,
            got,
        })
    }
}

/// Bounds of row `r`, or `None` (the vehicle's).
fn row_bounds<'a>(bounds: &Option<BatchBounds<'a>>, n: usize, r: usize) -> Option<Bounds<'a>> {
    bounds.map(|b| {
        let shared = b.lower.len() == n;
        let span = if shared { 0..n } else { r * n..(r + 1) * n };
        Bounds {
            lower: b.lower.get(span.clone()).unwrap_or(&[]),
            upper: b.upper.get(span).unwrap_or(&[]),
        }
    })
}

/// Checks a batch as [`allocate_batch`] does before its first row: bounds and output
/// lengths, every command finite, every row's bounds valid for `veh`.
pub fn check_batch(
    veh: &Multirotor,
    commands: &[[f64; 4]],
    bounds: Option<BatchBounds<'_>>,
    out: &BatchOutput<'_>,
) -> Result<(), MultirotorError> {
    let (n, k) = (veh.n(), commands.len());
    if let Some(b) = &bounds {
        let expected = if b.lower.len() == n && k != 0 {
            n
        } else {
            k.saturating_mul(n)
        };
        check_len("lower", expected, b.lower.len())?;
        check_len("upper", expected, b.upper.len())?;
    }
    for (name, s) in [("u", &out.u), ("omega", &out.omega)] {
        if let Some(s) = s {
            check_len(name, k.saturating_mul(n), s.len())?;
        }
    }
    if let Some(a) = &out.achieved {
        check_len("achieved", k, a.len())?;
    }
    for (name, s) in [
        ("saturated", &out.saturated),
        ("thrust_limited", &out.thrust_limited),
        ("torque_limited", &out.torque_limited),
        ("yaw_limited", &out.yaw_limited),
    ] {
        if let Some(s) = s {
            check_len(name, k, s.len())?;
        }
    }
    for (r, command) in commands.iter().enumerate() {
        check_command(command, r)?;
        if let Some(b) = row_bounds(&bounds, n, r) {
            check_bounds(veh, &b)?;
        }
    }
    Ok(())
}

/// Allocates every row of `commands` with `allocator` into `out`. Checks everything first
/// ([`check_batch`]), so on a bad input nothing is written and the allocator is untouched
/// (a solver failure, [`MultirotorError::SolverFailed`], stops at its row).
pub fn allocate_batch<A: Allocate + ?Sized>(
    allocator: &mut A,
    commands: &[[f64; 4]],
    bounds: Option<BatchBounds<'_>>,
    mut out: BatchOutput<'_>,
) -> Result<(), MultirotorError> {
    let n = allocator.vehicle().n();
    check_batch(allocator.vehicle(), commands, bounds, &out)?;
    let mut result = Allocation::default();
    for (r, command) in commands.iter().enumerate() {
        allocator.allocate(*command, row_bounds(&bounds, n, r), &mut result)?;
        let span = r * n..(r + 1) * n;
        if let Some(dst) = out.u.as_deref_mut().and_then(|u| u.get_mut(span.clone())) {
            dst.iter_mut().zip(&result.u).for_each(|(d, s)| *d = *s);
        }
        if let Some(dst) = out.omega.as_deref_mut().and_then(|u| u.get_mut(span)) {
            dst.iter_mut()
                .zip(&result.omega())
                .for_each(|(d, s)| *d = *s);
        }
        if let Some(dst) = out.achieved.as_deref_mut().and_then(|a| a.get_mut(r)) {
            *dst = result.achieved;
        }
        for (slice, value) in [
            (&mut out.saturated, result.saturated),
            (&mut out.thrust_limited, result.thrust_limited),
            (&mut out.torque_limited, result.torque_limited),
            (&mut out.yaw_limited, result.yaw_limited),
        ] {
            if let Some(dst) = slice.as_deref_mut().and_then(|s| s.get_mut(r)) {
                *dst = value;
            }
        }
    }
    Ok(())
}
