//! The allocators: one type per method behind the [`Allocator`] interface.

use core::str::FromStr;

use crate::attainable::{alpha, beta, ThrustEnvelope};
use crate::error::AllocError;
use crate::math::{abs, sqrt};
use crate::mixer::WeightedInverse;
use crate::vehicle::Hexacopter;
use crate::weights::{edge_weights, hexagon_norm, interpolated_weights};

const THIRD: f64 = 1.0 / 3.0;

/// The result of one allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocation {
    /// Rotor speeds `ω_i` in rad/s, within `[ω_min, ω_max]`.
    pub omega: [f64; 6],
    /// Squared rotor speeds `Ω_i = ω_i²`.
    pub omega_sq: [f64; 6],
    /// The wrench `[T, L, M, N]` these speeds produce, `A Ω`.
    pub achieved: [f64; 4],
    /// The weights `[a, b, c]` of eq. (18) (`1/3` each for CCA).
    pub weights: [f64; 3],
    /// The command was outside what the method can produce and was reduced: for WCA the
    /// thrust was clamped, the roll/pitch torque scaled or the yaw torque limited; for CCA a
    /// rotor speed was clipped.
    pub saturated: bool,
}

/// Output slices of a batch, one row per command.
#[derive(Debug)]
pub struct BatchOutput<'a> {
    /// `ω`, rad/s.
    pub omega: &'a mut [[f64; 6]],
    /// `Ω = ω²`.
    pub omega_sq: &'a mut [[f64; 6]],
    /// `A Ω`.
    pub achieved: &'a mut [[f64; 4]],
    /// `[a, b, c]`.
    pub weights: &'a mut [[f64; 3]],
    /// See [`Allocation::saturated`].
    pub saturated: &'a mut [bool],
}

impl BatchOutput<'_> {
    fn check_rows(&self, expected: usize) -> Result<(), AllocError> {
        let rows = [
            self.omega.len(),
            self.omega_sq.len(),
            self.achieved.len(),
            self.weights.len(),
            self.saturated.len(),
        ];
        match rows.into_iter().find(|&got| got != expected) {
            Some(got) => Err(AllocError::LengthMismatch { expected, got }),
            None => Ok(()),
        }
    }

    #[inline(always)]
    fn write(&mut self, row: usize, r: &Allocation) {
        self.omega[row] = r.omega;
        self.omega_sq[row] = r.omega_sq;
        self.achieved[row] = r.achieved;
        self.weights[row] = r.weights;
        self.saturated[row] = r.saturated;
    }
}

fn check_finite(command: &[f64; 4], row: usize) -> Result<(), AllocError> {
    match command.iter().position(|x| !x.is_finite()) {
        Some(component) => Err(AllocError::NonFiniteInput { row, component }),
        None => Ok(()),
    }
}

/// One allocation method for the planar hexacopter: `v = [T, L, M, N]` in, rotor speeds out.
pub trait Allocator {
    /// The vehicle allocated for.
    fn vehicle(&self) -> &Hexacopter;

    /// Allocates a command known to be finite (a non-finite one gives meaningless speeds
    /// within the limits, never a panic).
    fn allocate_finite(&self, command: [f64; 4]) -> Allocation;

    /// Allocates one command; errors only on non-finite input.
    fn allocate(&self, command: [f64; 4]) -> Result<Allocation, AllocError> {
        check_finite(&command, 0)?;
        Ok(self.allocate_finite(command))
    }

    /// Allocates every row of `commands` into `out`. Checks all rows first, so on error
    /// nothing is written.
    fn allocate_batch(
        &self,
        commands: &[[f64; 4]],
        mut out: BatchOutput<'_>,
    ) -> Result<(), AllocError> {
        out.check_rows(commands.len())?;
        for (row, command) in commands.iter().enumerate() {
            check_finite(command, row)?;
        }
        for (row, command) in commands.iter().enumerate() {
            out.write(row, &self.allocate_finite(*command));
        }
        Ok(())
    }
}

/// Clips squared speeds to `bounds` and derives speeds and the produced wrench;
/// `saturated` says whether the clip changed anything.
#[inline(always)]
fn finish(
    inverse: &WeightedInverse,
    bounds: (f64, f64),
    raw: [f64; 6],
    weights: [f64; 3],
) -> Allocation {
    let omega_sq = raw.map(|x| x.max(bounds.0).min(bounds.1));
    let clipped = omega_sq.iter().zip(&raw).any(|(c, r)| c != r);
    Allocation {
        omega: omega_sq.map(sqrt),
        omega_sq,
        achieved: inverse.wrench(&omega_sq),
        weights,
        saturated: clipped,
    }
}

/// The classical allocator (CCA): `Ω = A⁺ v` (eqs. 9–10), clipped to `[ω_min², ω_max²]`
/// (Section III-G).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cca {
    hexa: Hexacopter,
    inverse: WeightedInverse,
    bounds: (f64, f64),
}

impl Cca {
    /// The classical allocator for `hexa`.
    pub fn new(hexa: Hexacopter) -> Self {
        Self {
            hexa,
            inverse: WeightedInverse::new(&hexa),
            bounds: hexa.omega_sq_bounds(),
        }
    }
}

impl Allocator for Cca {
    fn vehicle(&self) -> &Hexacopter {
        &self.hexa
    }

    #[inline]
    fn allocate_finite(&self, command: [f64; 4]) -> Allocation {
        let weights = [THIRD; 3];
        finish(
            &self.inverse,
            self.bounds,
            self.inverse.omega_sq(weights, command),
            weights,
        )
    }
}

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
    /// Whether any of the three reductions changed the command.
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
    #[inline(always)]
    pub fn plan(&self, command: [f64; 4]) -> WcaPlan {
        let [thrust_req, roll_req, pitch_req, yaw_req] = command;
        let env = &self.envelope;
        // Thrust first and the yaw reserve (Section VI).
        let thrust = thrust_req.max(env.thrust_min()).min(env.thrust_max());
        let yaw = yaw_req.max(-env.yaw_max()).min(env.yaw_max());
        let (e, big_e) = env.normalized(thrust);
        let wca_radius = 1.5 * alpha(e, big_e).max(0.0);
        let cca_radius = beta(e, big_e).max(0.0);

        // Normalised torque (eq. 23), handled through its direction so that no command,
        // however large, overflows.
        let torque_scale = thrust * self.hexa.arm();
        let magnitude = abs(roll_req).max(abs(pitch_req)).max(f64::MIN_POSITIVE);
        let (dir_l, dir_m) = (roll_req / magnitude, pitch_req / magnitude);
        let dir_norm = hexagon_norm(dir_l, dir_m); // 0, or in [1, 1 + √3]
        let norm = dir_norm * (magnitude / torque_scale);
        // Outside the WCA hexagon: onto its boundary along the ray (Section V-E).
        let to_edge = wca_radius / dir_norm.max(1.0);
        let (edge_l, edge_m) = (dir_l * to_edge, dir_m * to_edge);
        let inside = norm <= wca_radius;
        let (l, m) = if inside {
            (roll_req / torque_scale, pitch_req / torque_scale)
        } else {
            (edge_l, edge_m)
        };

        let edge = edge_weights(edge_l, edge_m, e, big_e);
        let edge = if dir_norm > 0.0 { edge } else { [THIRD; 3] };
        let weights = match self.mode {
            WcaMode::Edge => edge,
            WcaMode::Interpolated => {
                interpolated_weights(norm.min(wca_radius), wca_radius, cca_radius, edge)
            }
        };
        WcaPlan {
            weights,
            command: [thrust, l * torque_scale, m * torque_scale, yaw],
            reduced: !inside || thrust != thrust_req || yaw != yaw_req,
        }
    }
}

impl Allocator for Wca {
    fn vehicle(&self) -> &Hexacopter {
        &self.hexa
    }

    #[inline]
    fn allocate_finite(&self, command: [f64; 4]) -> Allocation {
        let plan = self.plan(command);
        // Eq. (20) keeps Ω within bounds by construction: the clip only removes rounding,
        // so it is not reported as saturation.
        let raw = self.inverse.omega_sq(plan.weights, plan.command);
        Allocation {
            saturated: plan.reduced,
            ..finish(&self.inverse, self.bounds, raw, plan.weights)
        }
    }
}
