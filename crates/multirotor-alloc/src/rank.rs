//! The right inverse of `A` on the axes it can produce, found by prioritised Gram–Schmidt:
//! rank loss drops axes instead of inverting a near-singular matrix.

use crate::vehicle::{Multirotor, MAX_ROTORS};

/// An axis is lost when the part of its row of `A` that the rows before it (priority
/// `T > L > M > N`) cannot produce is below this fraction of the row's norm. Inverting such
/// an axis multiplies every gain, thrust's included, by about `2.3/residual` (measured on a
/// quad × with one weak rotor and a hexacopter with a weak opposite pair): with 0.25 no gain
/// exceeds about 9× the healthy vehicle's, where a plain pseudo-inverse reaches 100× at 1 %
/// effectiveness. Healthy frames have residuals of 0.8 to 1; a quad loses yaw below about
/// 11 % effectiveness of one rotor.
pub const RANK_TOLERANCE: f64 = 0.25;

/// `u = P v` solving the kept rows of `A u = v` exactly with least `‖u‖₂`, and which axes
/// were dropped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrioritizedInverse {
    /// `P`, row `j` for rotor `j` (rows past `n` are zero); column `i` is zero for a lost axis.
    pub gains: [[f64; 4]; MAX_ROTORS],
    /// Which of `T, L, M, N` were dropped.
    pub lost: [bool; 4],
}

fn dot(a: &[f64; MAX_ROTORS], b: &[f64; MAX_ROTORS]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The Moore–Penrose pseudo-inverse `A_kᵀ (A_k A_kᵀ)⁻¹` of the kept rows `A_k` of `A`.
///
/// Rows are taken in the order `T, L, M, N`; each is orthogonalised (modified Gram–Schmidt,
/// twice, for accuracy) against the kept ones, and kept when its residual exceeds
/// [`RANK_TOLERANCE`] times its norm. Then `A_k = R Q` with `Q` orthonormal rows and `R`
/// lower triangular, and `A_k⁺ = Qᵀ R⁻¹`. Finite work, no iteration: unaffected by repeated
/// singular values (the quad ×), and thrust, first, is always kept if `A` has any thrust.
pub fn prioritized_inverse(veh: &Multirotor) -> PrioritizedInverse {
    inverse_of(veh.effectiveness(), veh.n())
}

/// [`prioritized_inverse`] of any `4 × n` matrix (columns past `n` ignored).
pub(crate) fn inverse_of(a: &[[f64; MAX_ROTORS]; 4], n: usize) -> PrioritizedInverse {
    let mut q = [[0.0; MAX_ROTORS]; 4];
    // r[i][k]: coefficient of basis vector k in row i (lower triangular over kept rows).
    let mut r = [[0.0; 4]; 4];
    let mut kept = [false; 4];
    let mut count = 0;
    for (i, row) in a.iter().enumerate() {
        let norm = dot(row, row).sqrt();
        let mut w = *row;
        let mut coeffs = [0.0; 4];
        for _ in 0..2 {
            for (basis, c) in q.iter().zip(coeffs.iter_mut()).take(count) {
                let d = dot(basis, &w);
                *c += d;
                for (x, b) in w.iter_mut().zip(basis) {
                    *x -= d * b;
                }
            }
        }
        let residual = dot(&w, &w).sqrt();
        let keep = norm > 0.0 && residual > RANK_TOLERANCE * norm;
        if let (true, Some(slot), Some(rr)) = (keep, q.get_mut(count), r.get_mut(i)) {
            *slot = w.map(|x| x / residual);
            *rr = coeffs;
            if let Some(diag) = rr.get_mut(count) {
                *diag = residual;
            }
            if let Some(k) = kept.get_mut(i) {
                *k = true;
            }
            count += 1;
        }
    }
    // Compact R to the kept rows: rk[m] is row of the m-th kept axis.
    let mut rk = [[0.0; 4]; 4];
    let mut axis_of = [0usize; 4];
    let mut m = 0;
    for (i, (&k, row)) in kept.iter().zip(&r).enumerate() {
        if let (true, Some(slot), Some(ax)) = (k, rk.get_mut(m), axis_of.get_mut(m)) {
            *slot = *row;
            *ax = i;
            m += 1;
        }
    }
    let mut gains = [[0.0; 4]; MAX_ROTORS];
    for (col, &axis) in axis_of.iter().enumerate().take(count) {
        // y = R⁻¹ e_col by forward substitution; then column `axis` of P is Qᵀ y.
        let mut y = [0.0; 4];
        for (i, row) in rk.iter().enumerate().take(count) {
            let rhs = if i == col { 1.0 } else { 0.0 };
            let known: f64 = row.iter().zip(&y).take(i).map(|(a, b)| a * b).sum();
            let diag = row.get(i).copied().unwrap_or(1.0);
            if let Some(yi) = y.get_mut(i) {
                *yi = (rhs - known) / diag;
            }
        }
        for (j, g) in gains.iter_mut().enumerate().take(n) {
            let value: f64 = q
                .iter()
                .zip(&y)
                .take(count)
                .map(|(basis, yk)| basis.get(j).copied().unwrap_or(0.0) * yk)
                .sum();
            if let Some(slot) = g.get_mut(axis) {
                *slot = value;
            }
        }
    }
    PrioritizedInverse {
        gains,
        lost: kept.map(|k| !k),
    }
}
