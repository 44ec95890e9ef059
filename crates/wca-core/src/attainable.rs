//! The WCA- and CCA-reachable sets of roll/pitch torque at a given thrust (Sections IV–VI).

use crate::error::AllocError;
use crate::math::SQRT_3;
use crate::real::Real;
use crate::vehicle::Hexacopter;

/// The thrust range and yaw limit WCA works within: with a yaw reserve `N_max`, the
/// thrust margin `T_N = (μ/κ) N_max` shrinks `[T_min, T_max]` to
/// `[T̄_min, T̄_max] = [T_min + T_N, T_max − T_N]` (Section VI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThrustEnvelope {
    thrust_min: f64,
    thrust_max: f64,
    yaw_max: f64,
}

impl ThrustEnvelope {
    /// Validates `yaw_reserve` (finite, `≥ 0`, below the vehicle's maximum yaw torque) and
    /// derives `T̄_min`, `T̄_max`.
    pub fn new(hexa: &Hexacopter, yaw_reserve: f64) -> Result<Self, AllocError> {
        if !(yaw_reserve.is_finite() && yaw_reserve >= 0.0) {
            return Err(AllocError::InvalidParameter {
                name: "yaw_reserve",
                value: yaw_reserve,
                requirement: "finite and >= 0",
            });
        }
        let margin = hexa.mu() / hexa.kappa() * yaw_reserve;
        let (thrust_min, thrust_max) = (hexa.thrust_min() + margin, hexa.thrust_max() - margin);
        if yaw_reserve >= hexa.yaw_torque_max() || thrust_min >= thrust_max {
            return Err(AllocError::YawReserveTooLarge {
                yaw_reserve,
                limit: hexa.yaw_torque_max(),
            });
        }
        Ok(Self {
            thrust_min,
            thrust_max,
            yaw_max: yaw_reserve,
        })
    }

    /// `T̄_min` in N.
    pub const fn thrust_min(&self) -> f64 {
        self.thrust_min
    }
    /// `T̄_max` in N.
    pub const fn thrust_max(&self) -> f64 {
        self.thrust_max
    }
    /// `N_max` in N·m: the largest `|N|` WCA produces.
    pub const fn yaw_max(&self) -> f64 {
        self.yaw_max
    }

    /// The command with its thrust clamped to `[T̄_min, T̄_max]` and its yaw torque limited
    /// to `|N| ≤ N_max` (Section VI). Roll and pitch pass unchanged.
    #[inline(always)]
    pub(crate) fn clamp<R: Real>(&self, command: [R; 4]) -> [R; 4] {
        let [thrust_req, roll, pitch, yaw_req] = command;
        let thrust = thrust_req
            .max(R::splat(self.thrust_min))
            .min(R::splat(self.thrust_max));
        let yaw = yaw_req
            .max(R::splat(-self.yaw_max))
            .min(R::splat(self.yaw_max));
        [thrust, roll, pitch, yaw]
    }

    /// The normalised thrust variables `(e, E) = (T̄_min/(3T), T̄_max/(3T))`, eq. (23).
    #[inline(always)]
    pub fn normalized(&self, thrust: f64) -> (f64, f64) {
        self.normalized_inverse(1.0 / thrust)
    }

    /// [`normalized`](Self::normalized) from `1/T`.
    #[inline(always)]
    pub(crate) fn normalized_inverse<R: Real>(&self, inv_thrust: R) -> (R, R) {
        let inv = inv_thrust * R::splat(1.0 / 3.0);
        (
            R::splat(self.thrust_min) * inv,
            R::splat(self.thrust_max) * inv,
        )
    }
}

/// `α = min(1 − 3e, E − e, 3E − 1)`, eq. (40): the WCA hexagon's size.
#[inline(always)]
pub(crate) fn alpha<R: Real>(e: R, big_e: R) -> R {
    let (one, three) = (R::splat(1.0), R::splat(3.0));
    (one - three * e).min(big_e - e).min(three * big_e - one)
}

/// `β = min(1 − 3e, 3E − 1)`, eqs. (24)–(26): the CCA hexagon's size.
#[inline(always)]
pub(crate) fn beta<R: Real>(e: R, big_e: R) -> R {
    let (one, three) = (R::splat(1.0), R::splat(3.0));
    (one - three * e).min(three * big_e - one)
}

/// The reachable `(L, M)` sets of both allocators at one thrust, with `|N| ≤ N_max`.
///
/// In normalised torques both are the flat-topped hexagon `max(2|M̄|, √3|L̄| + |M̄|) ≤ r`,
/// with `r = 3α/2` for WCA (Fig. 19, eqs. 39–47) and `r = β` for CCA (eqs. 24–26).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reachable {
    /// The thrust queried, N.
    pub thrust: f64,
    /// `α` of eq. (40), 0 outside `[T̄_min, T̄_max]`.
    pub alpha: f64,
    /// `β` of eqs. (24)–(26), 0 outside `[T̄_min, T̄_max]`.
    pub beta: f64,
    /// Largest `|L|` WCA reaches at `M = 0`, N·m: `(√3/2) α T l`, eqs. (35), (39)–(40).
    pub wca_l_max: f64,
    /// Largest `|M|` WCA reaches at `L = 0`, N·m: `(3/4) α T l`, eq. (47).
    pub wca_m_max: f64,
    /// Largest `|L|` CCA reaches at `M = 0`, N·m: `β T l / √3`, eq. (24).
    pub cca_l_max: f64,
    /// Largest `|M|` CCA reaches at `L = 0`, N·m: `β T l / 2`, eqs. (25)–(26).
    pub cca_m_max: f64,
}

impl Reachable {
    /// Vertices of the WCA hexagon in `(L, M)`, N·m, counter-clockwise from `+L`.
    pub fn wca_vertices(&self) -> [[f64; 2]; 6] {
        hexagon_vertices(self.wca_l_max, self.wca_m_max)
    }
    /// Vertices of the CCA hexagon in `(L, M)`, N·m, counter-clockwise from `+L`.
    pub fn cca_vertices(&self) -> [[f64; 2]; 6] {
        hexagon_vertices(self.cca_l_max, self.cca_m_max)
    }
}

fn hexagon_vertices(l_max: f64, m_max: f64) -> [[f64; 2]; 6] {
    let half = l_max / 2.0;
    [
        [l_max, 0.0],
        [half, m_max],
        [-half, m_max],
        [-l_max, 0.0],
        [-half, -m_max],
        [half, -m_max],
    ]
}

/// The reachable sets of WCA and CCA at `thrust` with yaw reserve `yaw_reserve`.
/// A thrust outside `[T̄_min, T̄_max]` reaches no torque (all sizes 0).
pub fn reachable(
    hexa: &Hexacopter,
    thrust: f64,
    yaw_reserve: f64,
) -> Result<Reachable, AllocError> {
    let envelope = ThrustEnvelope::new(hexa, yaw_reserve)?;
    if !thrust.is_finite() {
        return Err(AllocError::NonFiniteValue {
            name: "thrust",
            value: thrust,
        });
    }
    let inside = thrust >= envelope.thrust_min() && thrust <= envelope.thrust_max();
    let (e, big_e) = envelope.normalized(thrust);
    let (alpha, beta) = if inside {
        (alpha(e, big_e).max(0.0), beta(e, big_e).max(0.0))
    } else {
        (0.0, 0.0)
    };
    let scale = thrust * hexa.arm();
    let (wca_radius, cca_radius) = (1.5 * alpha * scale, beta * scale);
    Ok(Reachable {
        thrust,
        alpha,
        beta,
        wca_l_max: wca_radius / SQRT_3,
        wca_m_max: wca_radius / 2.0,
        cca_l_max: cca_radius / SQRT_3,
        cca_m_max: cca_radius / 2.0,
    })
}
