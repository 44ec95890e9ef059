//! Batches split over threads (feature `rayon`).

use crate::allocator::Allocator;
use crate::batch::{validate, BatchOutput};
use crate::error::AllocError;

/// [`Allocator::allocate_batch`] on rayon's thread pool, in pieces of at most `chunk_rows`
/// rows. Rows are checked first, so on error nothing is written.
pub fn allocate_batch_parallel<A: Allocator + Sync>(
    allocator: &A,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
    chunk_rows: usize,
) -> Result<(), AllocError> {
    validate(commands, &out)?;
    halves(allocator, commands, out, chunk_rows.max(1))
}

/// Splits in halves down to `chunk_rows`, each half on its own task.
fn halves<A: Allocator + Sync>(
    allocator: &A,
    commands: &[[f64; 4]],
    out: BatchOutput<'_>,
    chunk_rows: usize,
) -> Result<(), AllocError> {
    if commands.len() <= chunk_rows {
        return allocator.allocate_batch(commands, out);
    }
    let mid = commands.len() / 2;
    let (first, second) = commands.split_at(mid);
    let (out_first, out_second) = out.split_at(mid)?;
    let (a, b) = rayon::join(
        || halves(allocator, first, out_first, chunk_rows),
        || halves(allocator, second, out_second, chunk_rows),
    );
    a.and(b)
}
