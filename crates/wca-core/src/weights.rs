//! The closed-form WCA weight laws (Section V-E), branch-free: `min`/`max`/`abs`/`copysign`
//! and selects only, written once over [`Real`] so a batch evaluates them for several
//! commands at a time.

use crate::math::{FRAC_1_SQRT_3, SQRT_3};
use crate::real::Real;

/// The hexagon gauge `max(2|M̄|, √3|L̄| + |M̄|)`: a normalised torque lies in the WCA hexagon
/// iff this is `≤ 3α/2` (Fig. 19) and in the CCA hexagon iff it is `≤ β` (eqs. 24–26).
#[inline(always)]
pub fn hexagon_norm<R: Real>(l: R, m: R) -> R {
    (R::splat(2.0) * m.abs()).max(R::splat(SQRT_3) * l.abs() + m.abs())
}

/// Weights on the top edge, `M̄ = 3α/4`, `|L̄| ≤ √3α/4`, for all three thrust ranges of
/// Appendix B-A:
///
/// - Case 1, `e ≥ (1−E)/2`: `a = (1−e)/2`, `b = (1+e)/4 − L̄/√3`, eq. (75);
/// - Case 2, `1−2E ≤ e ≤ (1−E)/2`: `a = (e+E)/2`,
///   `b = (2−e−E)/4 − sgn(σL̄) min(|L̄|/√3, 3|σ|/4)` with `σ = e + E − 2/3`, eq. (86);
/// - Case 3, `e ≤ 1−2E`: `a = (1−E)/2`, `b = (1+E)/4 + L̄/√3`, eq. (89).
///
/// Fused without branches: `a` is the median of the three candidates (eq. 57), so
/// `b = (1−a)/2 − sgn(σ) clamp(L̄/√3, ±3|σ|/4)`; `σ > 0` in Case 1 and `σ < 0` in Case 3,
/// where the clamp is inactive on the edge.
#[inline(always)]
fn top_edge_weights<R: Real>(l: R, e: R, big_e: R) -> [R; 3] {
    let (half, one) = (R::splat(0.5), R::splat(1.0));
    let a = (half * (e + big_e))
        .max(half * (one - big_e))
        .min(half * (one - e));
    let sigma = e + big_e - R::splat(2.0 / 3.0);
    let limit = R::splat(0.75) * sigma.abs();
    let b = half * (one - a) - sigma.sign() * (l * R::splat(FRAC_1_SQRT_3)).max(-limit).min(limit);
    [a, b, one - a - b]
}

/// Weights `[a, b, c]` for a normalised torque `(L̄, M̄)` on the boundary of the WCA hexagon,
/// all six edges of Section V-E1 (the Appendix B laws).
///
/// Constraints (51) are even in `(L̄, M̄)`, so the lower half takes the weights of its mirror
/// `(−L̄, −M̄)`. The side edges are rotated onto the top edge by the 60° change of variables
/// of Appendix B-B (eqs. 90–92) or its mirror (B-C), which permutes the weights:
/// top-left `(a, b, c) = (c', a', b')`, top-right `(a, b, c) = (b', c', a')`.
#[inline(always)]
pub fn edge_weights<R: Real>(l: R, m: R, e: R, big_e: R) -> [R; 3] {
    let flip = m.sign();
    let (l, m) = (l * flip, m * flip);
    let rise = R::splat(SQRT_3) * l.abs(); // on the top edge iff rise <= m
    let l_side = R::splat(0.5) * l - l.sign() * R::splat(0.5 * SQRT_3) * m;
    let [ta, tb, tc] = top_edge_weights(R::if_le(rise, m, l, l_side), e, big_e);
    let zero = R::splat(0.0);
    let side = [
        R::if_lt(l, zero, tc, tb),
        R::if_lt(l, zero, ta, tc),
        R::if_lt(l, zero, tb, ta),
    ];
    [
        R::if_le(rise, m, ta, side[0]),
        R::if_le(rise, m, tb, side[1]),
        R::if_le(rise, m, tc, side[2]),
    ]
}

/// Approach 2 of Section V-E2: `1/3` inside the CCA hexagon, and between it and the WCA
/// hexagon the interpolation of eq. (48) towards the edge weights `edge`.
///
/// `norm` is the gauge of the (already scaled) torque, `wca_radius = 3α/2`, `cca_radius = β`.
/// The three points of eq. (48) share a ray, so `δ = (norm − β)/(3α/2 − β)`.
#[inline(always)]
pub fn interpolated_weights<R: Real>(
    norm: R,
    wca_radius: R,
    cca_radius: R,
    edge: [R; 3],
) -> [R; 3] {
    let span = (wca_radius - cca_radius).max(R::splat(f64::MIN_POSITIVE));
    let delta = ((norm - cca_radius) / span)
        .max(R::splat(0.0))
        .min(R::splat(1.0));
    let third = R::splat(1.0 / 3.0);
    // `c` interpolated like `a` and `b` (equal to `1 − a − b` of eq. 48 up to rounding) so
    // that the weights are exactly `1/3` inside the CCA hexagon.
    edge.map(|w| third + (w - third) * delta)
}
