//! Batches of independent rows split over threads, one allocator state per piece.

use crate::allocator::{TiltAllocate, TiltAllocation};
use crate::error::TiltError;
use crate::sets::RotorBounds;
use rayon::prelude::*;

/// Per-call bounds for the rows of a batch: none (the vehicle's), one set shared by every
/// row, or one set per row (`rows × n`, row-major).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BatchBounds<'a> {
    /// The vehicle's own limits for every row.
    Vehicle,
    /// The same `n` bounds for every row.
    Shared(&'a [RotorBounds]),
    /// `n` bounds per row.
    PerRow(&'a [RotorBounds]),
}

impl<'a> BatchBounds<'a> {
    /// The bounds of row `r` for `n` rotors.
    pub fn row(&self, r: usize, n: usize) -> Option<&'a [RotorBounds]> {
        match *self {
            Self::Vehicle => None,
            Self::Shared(b) => Some(b),
            // Too short: an empty row, which the check refuses.
            Self::PerRow(b) => Some(b.get(r * n..(r + 1) * n).unwrap_or_default()),
        }
    }

    /// The bounds of the rows from `start` on.
    pub fn from_row(&self, start: usize, n: usize) -> Self {
        match *self {
            Self::PerRow(b) => Self::PerRow(b.get(start * n..).unwrap_or_default()),
            other => other,
        }
    }
}

/// Allocates `wrenches` split into `states.len()` contiguous pieces of near-equal length,
/// piece `k` by `states[k]` into `sinks[k]` (through `push`, row by row, in order), the
/// pieces on rayon's thread pool. Every row goes through
/// [`TiltAllocate::allocate_row_into`], so with [`TiltAllocate::rows_independent`] states
/// the results do not depend on the split. With fewer states than sinks (or the reverse)
/// only the common count is used, and pieces without rows leave their sinks untouched.
pub fn allocate_split<A, S, P>(
    states: &mut [&mut A],
    wrenches: &[[f64; 6]],
    sinks: &mut [S],
    push: P,
) -> Result<(), TiltError>
where
    A: TiltAllocate + Send,
    S: Send,
    P: Fn(&mut S, &TiltAllocation) + Sync,
{
    allocate_split_within(states, wrenches, BatchBounds::Vehicle, sinks, push)
}

/// [`allocate_split`] with per-call bounds for the rows (checked row by row, as
/// [`TiltAllocate::allocate_within_into`] checks them).
pub fn allocate_split_within<A, S, P>(
    states: &mut [&mut A],
    wrenches: &[[f64; 6]],
    bounds: BatchBounds<'_>,
    sinks: &mut [S],
    push: P,
) -> Result<(), TiltError>
where
    A: TiltAllocate + Send,
    S: Send,
    P: Fn(&mut S, &TiltAllocation) + Sync,
{
    let pieces = states.len().min(sinks.len());
    if pieces == 0 {
        return Ok(());
    }
    let len = wrenches.len().div_ceil(pieces).max(1);
    let jobs: Vec<_> = states
        .iter_mut()
        .zip(sinks.iter_mut())
        .zip(wrenches.chunks(len).enumerate())
        .collect();
    jobs.into_par_iter()
        .map(|((state, sink), (k, rows))| {
            let n = state.vehicle().len();
            let bounds = bounds.from_row(k * len, n);
            piece(&mut **state, rows, bounds, sink, &push)
        })
        .collect()
}

fn piece<A: TiltAllocate, S>(
    state: &mut A,
    rows: &[[f64; 6]],
    bounds: BatchBounds<'_>,
    sink: &mut S,
    push: &(impl Fn(&mut S, &TiltAllocation) + Sync),
) -> Result<(), TiltError> {
    let n = state.vehicle().len();
    let mut out = TiltAllocation::new(n);
    for (r, u) in rows.iter().enumerate() {
        state.allocate_row_within_into(u, bounds.row(r, n), &mut out)?;
        push(sink, &out);
    }
    Ok(())
}
