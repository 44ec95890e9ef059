use crate::allocator::{limit_tolerances, Decision, Kernel};
use crate::dispatch;
use crate::mixer::WeightedInverse;
use crate::real::Real;
use crate::vehicle::Hexacopter;

/// The classical allocator (CCA): `Ω = A⁺ v` (eqs. 9–10), clipped to `[ω_min², ω_max²]`
/// (Section III-G).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cca {
    hexa: Hexacopter,
    inverse: WeightedInverse,
    bounds: (f64, f64),
    tolerances: [f64; 4],
}

impl Cca {
    /// The classical allocator for `hexa`.
    pub fn new(hexa: Hexacopter) -> Self {
        Self {
            hexa,
            inverse: WeightedInverse::new(&hexa),
            bounds: hexa.omega_sq_bounds(),
            tolerances: limit_tolerances(&hexa),
        }
    }
}

impl Kernel for Cca {
    const PRODUCED_IS_DELIVERED: bool = false;
    fn mixer(&self) -> &WeightedInverse {
        &self.inverse
    }
    fn bounds(&self) -> (f64, f64) {
        self.bounds
    }
    fn tolerances(&self) -> &[f64; 4] {
        &self.tolerances
    }
    #[inline(always)]
    fn decide<R: Real>(&self, command: [R; 4]) -> Decision<R> {
        let weights = [R::splat(1.0 / 3.0); 3];
        Decision {
            weights,
            omega_sq: self.inverse.omega_sq(weights, command),
            produced: command,
        }
    }
}

dispatch::kernel_allocator!(Cca);
