use crate::allocator::{limit_tolerances, Decision, Kernel};
use crate::attainable::ThrustEnvelope;
use crate::dispatch;
use crate::error::AllocError;
use crate::mixer::WeightedInverse;
use crate::real::Real;
use crate::vehicle::Hexacopter;

/// The ablation of WCA's weight laws: CCA behind WCA's own thrust clamp and yaw limit.
///
/// The command's thrust is clamped to `[T̄_min, T̄_max]` and its yaw torque limited to
/// `|N| ≤ N_max` exactly as [`Wca`](crate::Wca) does (Section VI), then `Ω = A⁺ v`
/// (eqs. 9–10) is clipped to `[ω_min², ω_max²]` as [`Cca`](crate::Cca) does. Inside the
/// CCA hexagon WCA's weights are `1/3` (Approach 2), so there the two agree; what differs
/// beyond it is what the weight laws contribute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClampedCca {
    hexa: Hexacopter,
    envelope: ThrustEnvelope,
    inverse: WeightedInverse,
    bounds: (f64, f64),
    tolerances: [f64; 4],
}

impl ClampedCca {
    /// The clamped CCA for `hexa` keeping `|N| ≤ yaw_reserve` (N·m), validated as for WCA.
    pub fn new(hexa: Hexacopter, yaw_reserve: f64) -> Result<Self, AllocError> {
        Ok(Self {
            hexa,
            envelope: ThrustEnvelope::new(&hexa, yaw_reserve)?,
            inverse: WeightedInverse::new(&hexa),
            bounds: hexa.omega_sq_bounds(),
            tolerances: limit_tolerances(&hexa),
        })
    }

    /// The thrust range and yaw limit in force.
    pub const fn envelope(&self) -> &ThrustEnvelope {
        &self.envelope
    }
}

impl Kernel for ClampedCca {
    // Clipping may change what A⁺ v would produce, as for CCA.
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
        let limited = self.envelope.clamp(command);
        let weights = [R::splat(1.0 / 3.0); 3];
        Decision {
            weights,
            omega_sq: self.inverse.omega_sq(weights, limited),
            produced: limited,
        }
    }
}

dispatch::kernel_allocator!(ClampedCca);
