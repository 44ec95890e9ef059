//! The few float functions that need `std` or `libm`.

#[cfg(feature = "std")]
#[inline(always)]
pub(crate) fn sqrt(x: f64) -> f64 {
    x.sqrt()
}

#[cfg(not(feature = "std"))]
#[inline(always)]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

#[inline(always)]
pub(crate) fn abs(x: f64) -> f64 {
    libm::fabs(x)
}

/// `+1` for `x ≥ +0`, `-1` for `x ≤ -0`.
#[inline(always)]
pub(crate) fn sign(x: f64) -> f64 {
    libm::copysign(1.0, x)
}

/// `√3`, to full precision.
pub(crate) const SQRT_3: f64 = 1.732_050_807_568_877_2;
