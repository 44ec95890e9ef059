//! Batches split over threads (feature `rayon`).

use rayon::prelude::*;

use crate::allocator::{validate, Allocator, BatchOutput};
use crate::error::AllocError;

/// [`Allocator::allocate_batch`] on rayon's thread pool, in chunks of `chunk_rows` rows.
/// Rows are checked first, so on error nothing is written.
pub fn allocate_batch_parallel<A: Allocator + Sync>(
    allocator: &A,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
    chunk_rows: usize,
) -> Result<(), AllocError> {
    validate(commands, &out)?;
    let n = chunk_rows.max(1);
    commands
        .par_chunks(n)
        .zip(out.omega.par_chunks_mut(n))
        .zip(out.omega_sq.par_chunks_mut(n))
        .zip(out.achieved.par_chunks_mut(n))
        .zip(out.weights.par_chunks_mut(n))
        .zip(out.saturated.par_chunks_mut(n))
        .try_for_each(
            |(((((c, omega), omega_sq), achieved), weights), saturated)| {
                allocator.allocate_batch(
                    c,
                    BatchOutput {
                        omega,
                        omega_sq,
                        achieved,
                        weights,
                        saturated,
                    },
                )
            },
        )
}
