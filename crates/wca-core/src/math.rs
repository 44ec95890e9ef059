//! The one float function that needs `std` or `libm`, and constants.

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

/// `√3`, to full precision.
pub(crate) const SQRT_3: f64 = 1.732_050_807_568_877_2;

/// `1/√3`.
pub(crate) const FRAC_1_SQRT_3: f64 = 0.577_350_269_189_625_8;
