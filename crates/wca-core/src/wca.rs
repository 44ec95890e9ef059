use core::str::FromStr;

use crate::allocator::{limit_masks, limit_tolerances, Decision, Kernel};
use crate::attainable::{alpha, beta, ThrustEnvelope};
use crate::dispatch;
use crate::error::AllocError;
use crate::mixer::WeightedInverse;
use crate::real::Real;
use crate::vehicle::Hexacopter;
use crate::weights::{edge_weights, hexagon_norm, interpolated_weights};

/// Torques above `HUGE` or below `TINY` (N·m) are rescaled by `SHRINK` or `GROW`
/// (powers of two, so exactly) before normalising.
const HUGE: f64 = 3.273_390_607_896_142e150; // 2^500
const TINY: f64 = 3.054_936_363_499_605e-151; // 2^-500
const SHRINK: f64 = 2.409_919_865_102_884e-181; // 2^-600
const GROW: f64 = 4.149_515_568_880_993e180; // 2^600

/// How WCA chooses weights inside the WCA hexagon (Section V-E2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WcaMode {
    /// Approach 2: `1/3` inside the CCA hexagon, eq. (48) between the two hexagons.
    #[default]
    Interpolated,
    /// Approach 1: the edge weights of the torque's projection onto the WCA hexagon.
    Edge,
}

impl WcaMode {
    /// `"interpolated"` or `"edge"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Interpolated => "interpolated",
            Self::Edge => "edge",
        }
    }
}

impl FromStr for WcaMode {
    type Err = AllocError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "interpolated" => Ok(Self::Interpolated),
            "edge" => Ok(Self::Edge),
            _ => Err(AllocError::UnknownMode),
        }
    }
}

/// What WCA decides for a command before mixing: the weights and the command it produces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WcaPlan {
    /// `[a, b, c]`.
    pub weights: [f64; 3],
    /// `[T, L, M, N]` after thrust clamping, torque scaling and yaw limiting.
    pub command: [f64; 4],
    /// Whether any of the three reductions changed the command by more than the limit
    /// flags' tolerance: the `saturated` of [`Allocation`].
    pub reduced: bool,
}

/// The weighted pseudo-inverse allocator of Ducard & Hua (Sections IV–VI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wca {
    hexa: Hexacopter,
    envelope: ThrustEnvelope,
    mode: WcaMode,
    inverse: WeightedInverse,
    bounds: (f64, f64),
    inv_arm: f64,
    tolerances: [f64; 4],
}

impl Wca {
    /// WCA for `hexa` keeping `|N| ≤ yaw_reserve` (N·m) producible (Section VI).
    pub fn new(hexa: Hexacopter, yaw_reserve: f64, mode: WcaMode) -> Result<Self, AllocError> {
        Ok(Self {
            hexa,
            envelope: ThrustEnvelope::new(&hexa, yaw_reserve)?,
            mode,
            inverse: WeightedInverse::new(&hexa),
            bounds: hexa.omega_sq_bounds(),
            inv_arm: 1.0 / hexa.arm(),
            tolerances: limit_tolerances(&hexa),
        })
    }

    /// The thrust range and yaw limit in force.
    pub const fn envelope(&self) -> &ThrustEnvelope {
        &self.envelope
    }

    /// The weight mode.
    pub const fn mode(&self) -> WcaMode {
        self.mode
    }

    /// Weights and produced command for a finite `command`, before mixing.
    pub fn plan(&self, command: [f64; 4]) -> WcaPlan {
        let (weights, produced) = self.weigh(command);
        let masks = limit_masks(&self.tolerances, command, produced);
        WcaPlan {
            weights,
            command: produced,
            reduced: masks.iter().any(|&m| m != 0.0),
        }
    }

    /// The method for one command or one per lane: weights and the command produced.
    #[inline(always)]
    fn weigh<R: Real>(&self, command: [R; 4]) -> ([R; 3], [R; 4]) {
        let env = &self.envelope;
        let (zero, one) = (R::splat(0.0), R::splat(1.0));
        // Thrust first and the yaw reserve (Section VI).
        let [thrust, roll_req, pitch_req, yaw] = env.clamp(command);
        let inv_thrust = one / thrust;
        let (e, big_e) = env.normalized_inverse(inv_thrust);
        let wca_radius = R::splat(1.5) * alpha(e, big_e).max(zero);
        let cca_radius = beta(e, big_e).max(zero);

        // Normalised torque (eq. 23). Commands of absurd or vanishing size are first scaled
        // exactly by a power of two, so that nothing overflows or underflows on the way.
        let torque_scale = thrust * R::splat(self.hexa.arm());
        let inv_scale = inv_thrust * R::splat(self.inv_arm);
        let magnitude = roll_req.abs().max(pitch_req.abs());
        let (huge, tiny) = (R::splat(HUGE), R::splat(TINY));
        let pre = R::if_lt(
            huge,
            magnitude,
            R::splat(SHRINK),
            R::if_lt(magnitude, tiny, R::splat(GROW), one),
        );
        let post = R::if_lt(
            huge,
            magnitude,
            R::splat(GROW),
            R::if_lt(magnitude, tiny, R::splat(SHRINK), one),
        );
        let (l, m) = (roll_req * pre * inv_scale, pitch_req * pre * inv_scale);
        let norm = hexagon_norm(l, m);
        let true_norm = norm * post;
        // Outside the WCA hexagon: onto its boundary along the ray (Section V-E).
        let to_edge = wca_radius / norm.max(R::splat(f64::MIN_POSITIVE));
        let (edge_l, edge_m) = (l * to_edge, m * to_edge);
        let roll = R::if_le(true_norm, wca_radius, roll_req, edge_l * torque_scale);
        let pitch = R::if_le(true_norm, wca_radius, pitch_req, edge_m * torque_scale);

        let third = R::splat(1.0 / 3.0);
        let edge = edge_weights(edge_l, edge_m, e, big_e).map(|w| R::if_lt(zero, norm, w, third));
        let weights = match self.mode {
            WcaMode::Edge => edge,
            WcaMode::Interpolated => {
                interpolated_weights(true_norm.min(wca_radius), wca_radius, cca_radius, edge)
            }
        };
        (weights, [thrust, roll, pitch, yaw])
    }
}

impl Kernel for Wca {
    // Eq. (20) keeps Ω within bounds by construction: the final clip only removes rounding.
    const PRODUCED_IS_DELIVERED: bool = true;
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
        let (weights, produced) = self.weigh(command);
        Decision {
            weights,
            omega_sq: self.inverse.omega_sq(weights, produced),
            produced,
        }
    }
}

dispatch::kernel_allocator!(Wca);
