//! The closed-form WCA weight laws (Section V-E), branch-free: `min`/`max`/`abs`/`copysign`
//! and selects only, so batch loops vectorise.

use crate::math::{abs, sign, SQRT_3};

/// The hexagon gauge `max(2|M̄|, √3|L̄| + |M̄|)`: a normalised torque lies in the WCA hexagon
/// iff this is `≤ 3α/2` (Fig. 19) and in the CCA hexagon iff it is `≤ β` (eqs. 24–26).
#[inline(always)]
pub fn hexagon_norm(l: f64, m: f64) -> f64 {
    (2.0 * abs(m)).max(SQRT_3 * abs(l) + abs(m))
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
fn top_edge_weights(l: f64, e: f64, big_e: f64) -> [f64; 3] {
    let a = (0.5 * (e + big_e))
        .max(0.5 * (1.0 - big_e))
        .min(0.5 * (1.0 - e));
    let sigma = e + big_e - 2.0 / 3.0;
    let limit = 0.75 * abs(sigma);
    let b = 0.5 * (1.0 - a) - sign(sigma) * (l / SQRT_3).max(-limit).min(limit);
    [a, b, 1.0 - a - b]
}

/// Weights `[a, b, c]` for a normalised torque `(L̄, M̄)` on the boundary of the WCA hexagon,
/// all six edges of Section V-E1 (the Appendix B laws).
///
/// Constraints (51) are even in `(L̄, M̄)`, so the lower half takes the weights of its mirror
/// `(−L̄, −M̄)`. The side edges are rotated onto the top edge by the 60° change of variables
/// of Appendix B-B (eqs. 90–92) or its mirror (B-C), which permutes the weights:
/// top-left `(a, b, c) = (c', a', b')`, top-right `(a, b, c) = (b', c', a')`.
#[inline(always)]
pub fn edge_weights(l: f64, m: f64, e: f64, big_e: f64) -> [f64; 3] {
    let flip = sign(m);
    let (l, m) = (l * flip, m * flip);
    let on_top = SQRT_3 * abs(l) <= m;
    let l_side = 0.5 * l - sign(l) * (0.5 * SQRT_3) * m;
    let [ta, tb, tc] = top_edge_weights(if on_top { l } else { l_side }, e, big_e);
    let side = if l < 0.0 { [tc, ta, tb] } else { [tb, tc, ta] };
    if on_top {
        [ta, tb, tc]
    } else {
        side
    }
}

/// Approach 2 of Section V-E2: `1/3` inside the CCA hexagon, and between it and the WCA
/// hexagon the interpolation of eq. (48) towards the edge weights `edge`.
///
/// `norm` is the gauge of the (already scaled) torque, `wca_radius = 3α/2`, `cca_radius = β`.
/// The three points of eq. (48) share a ray, so `δ = (norm − β)/(3α/2 − β)`.
#[inline(always)]
pub fn interpolated_weights(
    norm: f64,
    wca_radius: f64,
    cca_radius: f64,
    edge: [f64; 3],
) -> [f64; 3] {
    let span = (wca_radius - cca_radius).max(f64::MIN_POSITIVE);
    let delta = ((norm - cca_radius) / span).max(0.0).min(1.0);
    let third = 1.0 / 3.0;
    // `c` interpolated like `a` and `b` (equal to `1 − a − b` of eq. 48 up to rounding) so
    // that the weights are exactly `1/3` inside the CCA hexagon.
    edge.map(|w| third + (w - third) * delta)
}
