//! The arithmetic the laws are written in: one `f64`, or `LANES` of them at once, so that
//! a batch runs the same code over several commands in SIMD registers.

use core::hint::select_unpredictable;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A number, or a fixed group of numbers operated on lane by lane.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The same value in every lane.
    fn splat(x: f64) -> Self;
    /// Lane-wise `if self < other { self } else { other }`: a NaN `self` gives `other`, so
    /// `x.max(lo).min(hi)` maps NaN into `[lo, hi]`. One instruction on x86.
    fn min(self, other: Self) -> Self;
    /// Lane-wise `if self > other { self } else { other }`: a NaN `self` gives `other`.
    fn max(self, other: Self) -> Self;
    /// Lane-wise `|x|`.
    fn abs(self) -> Self;
    /// `+1` where the sign bit is clear, `−1` where it is set.
    fn sign(self) -> Self;
    /// Lane-wise square root.
    fn sqrt(self) -> Self;
    /// Lane-wise `if a <= b { then } else { otherwise }`.
    fn if_le(a: Self, b: Self, then: Self, otherwise: Self) -> Self;
    /// Lane-wise `if a < b { then } else { otherwise }`.
    fn if_lt(a: Self, b: Self, then: Self, otherwise: Self) -> Self;
}

// Selects rather than branches: one command costs the same whichever side of a bound it
// falls on (a flight loop is judged by its worst call), as the lanes of a batch do.
impl Real for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        select_unpredictable(self < other, self, other)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        select_unpredictable(self > other, self, other)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn sign(self) -> Self {
        f64::copysign(1.0, self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        crate::math::sqrt(self)
    }
    #[inline(always)]
    fn if_le(a: Self, b: Self, then: Self, otherwise: Self) -> Self {
        select_unpredictable(a <= b, then, otherwise)
    }
    #[inline(always)]
    fn if_lt(a: Self, b: Self, then: Self, otherwise: Self) -> Self {
        select_unpredictable(a < b, then, otherwise)
    }
}

/// Lanes processed together in a batch.
pub const LANES: usize = 8;

/// `LANES` values operated on together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes(pub [f64; LANES]);

macro_rules! lanewise {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}
lanewise!(Add, add, +);
lanewise!(Sub, sub, -);
lanewise!(Mul, mul, *);
lanewise!(Div, div, /);

impl Neg for Lanes {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        Self(self.0.map(|x| -x))
    }
}

impl Lanes {
    #[inline(always)]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self(self.0.map(f))
    }
    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let mut out = self.0;
        for (x, y) in out.iter_mut().zip(other.0) {
            *x = f(*x, y);
        }
        Self(out)
    }
    /// Lane-wise `if keep(a, b) { then } else { otherwise }`.
    #[inline(always)]
    fn select(
        a: Self,
        b: Self,
        then: Self,
        otherwise: Self,
        keep: impl Fn(f64, f64) -> bool,
    ) -> Self {
        let mut out = otherwise.0;
        for (((x, a), b), t) in out.iter_mut().zip(a.0).zip(b.0).zip(then.0) {
            *x = if keep(a, b) { t } else { *x };
        }
        Self(out)
    }
}

impl Real for Lanes {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        Self([x; LANES])
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        self.zip(other, |a, b| if a < b { a } else { b })
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn abs(self) -> Self {
        self.map(f64::abs)
    }
    #[inline(always)]
    fn sign(self) -> Self {
        self.map(|x| f64::copysign(1.0, x))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        self.map(crate::math::sqrt)
    }
    #[inline(always)]
    fn if_le(a: Self, b: Self, then: Self, otherwise: Self) -> Self {
        Self::select(a, b, then, otherwise, |a, b| a <= b)
    }
    #[inline(always)]
    fn if_lt(a: Self, b: Self, then: Self, otherwise: Self) -> Self {
        Self::select(a, b, then, otherwise, |a, b| a < b)
    }
}
