//! Batches of independent rows split over threads, one allocator state per piece.

use crate::allocator::{TiltAllocate, TiltAllocation};
use crate::error::TiltError;
use rayon::prelude::*;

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
    let pieces = states.len().min(sinks.len());
    if pieces == 0 {
        return Ok(());
    }
    let len = wrenches.len().div_ceil(pieces).max(1);
    let jobs: Vec<_> = states
        .iter_mut()
        .zip(sinks.iter_mut())
        .zip(wrenches.chunks(len))
        .collect();
    jobs.into_par_iter()
        .map(|((state, sink), rows)| piece(&mut **state, rows, sink, &push))
        .collect()
}

fn piece<A: TiltAllocate, S>(
    state: &mut A,
    rows: &[[f64; 6]],
    sink: &mut S,
    push: &(impl Fn(&mut S, &TiltAllocation) + Sync),
) -> Result<(), TiltError> {
    let mut out = TiltAllocation::new(state.vehicle().len());
    for u in rows {
        state.allocate_row_into(u, &mut out)?;
        push(sink, &out);
    }
    Ok(())
}
