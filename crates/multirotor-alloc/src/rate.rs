//! Per-call bounds from actuator rate limits.

use crate::allocate::Bounds;
use crate::error::MultirotorError;
use crate::vehicle::MAX_ROTORS;

/// Bounds produced by [`rate_bounds`], `n` entries used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateBounds {
    /// Number of entries.
    pub n: usize,
    /// Lower bounds.
    pub lower: [f64; MAX_ROTORS],
    /// Upper bounds.
    pub upper: [f64; MAX_ROTORS],
}

impl RateBounds {
    /// As per-call [`Bounds`].
    pub fn as_bounds(&self) -> Bounds<'_> {
        Bounds {
            lower: self.lower.get(..self.n).unwrap_or(&[]),
            upper: self.upper.get(..self.n).unwrap_or(&[]),
        }
    }
}

/// The bounds on `u` for the next call, `[u⁻ − r Δt, u⁻ + r Δt] ∩ [lower, upper]` per entry,
/// with `u⁻ = previous` and `r = rate` (units of `u` per second).
///
/// When `previous` lies outside `[lower, upper]` (a vehicle whose bounds just shrank, a
/// fault) by more than `r Δt`, the intersection is empty; each end is then clamped to the
/// box, so the entry is pinned to the nearest box edge: the box always wins over the rate
/// limit, and the result is never empty.
///
/// All slices of one length `n ≤ MAX_ROTORS`; everything finite, `rate ≥ 0`, `dt > 0`,
/// `lower ≤ upper`.
pub fn rate_bounds(
    previous: &[f64],
    rate: &[f64],
    dt: f64,
    lower: &[f64],
    upper: &[f64],
) -> Result<RateBounds, MultirotorError> {
    let n = previous.len();
    if n > MAX_ROTORS {
        return Err(MultirotorError::RotorCount { n });
    }
    for (name, s) in [("rate", rate), ("lower", lower), ("upper", upper)] {
        if s.len() != n {
            return Err(MultirotorError::LengthMismatch {
                name,
                expected: n,
                got: s.len(),
            });
        }
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(MultirotorError::invalid("dt", None, dt, "finite and > 0"));
    }
    let mut out = RateBounds {
        n,
        lower: [0.0; MAX_ROTORS],
        upper: [0.0; MAX_ROTORS],
    };
    let entries = previous.iter().zip(rate).zip(lower.iter().zip(upper));
    let slots = out.lower.iter_mut().zip(out.upper.iter_mut());
    for (j, (((&p, &r), (&lo, &hi)), (ol, oh))) in entries.zip(slots).enumerate() {
        for (name, value) in [("previous", p), ("lower", lo), ("upper", hi)] {
            if !value.is_finite() {
                return Err(MultirotorError::invalid(name, Some(j), value, "finite"));
            }
        }
        if !(r.is_finite() && r >= 0.0) {
            return Err(MultirotorError::invalid(
                "rate",
                Some(j),
                r,
                "finite and ≥ 0",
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
        let step = r * dt;
        *ol = (p - step).max(lo).min(hi);
        *oh = (p + step).max(lo).min(hi);
    }
    Ok(out)
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn intersects_the_step_with_the_box_and_pins_outside_commands_to_it() {
        let b = rate_bounds(
            &[5.0, 0.0, 20.0, -3.0],
            &[10.0; 4],
            0.1,
            &[0.0; 4],
            &[10.0; 4],
        )
        .unwrap();
        assert_eq!(&b.lower[..4], &[4.0, 0.0, 10.0, 0.0]);
        assert_eq!(&b.upper[..4], &[6.0, 1.0, 10.0, 0.0]);
        let err = rate_bounds(&[0.0], &[-1.0], 0.1, &[0.0], &[1.0]).unwrap_err();
        assert!(err.to_string().contains("rate[0]"), "{err}");
    }
}
