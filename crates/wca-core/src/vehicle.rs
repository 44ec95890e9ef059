use crate::error::AllocError;
use crate::math::SQRT_3;
use crate::real::Real;

/// `γ` of the WCA paper's yaw reserve (Section VII-A2): 5 % of the thrust range's top.
pub const PAPER_YAW_FRACTION: f64 = 0.05;

/// Relative tolerance of the limit flags of a result ([`crate::Allocation`]): an axis counts
/// as limited when the delivered wrench misses the command on it by more than this times the
/// axis's reach ([`Hexacopter::axis_reach`]). The laws are closed forms whose rounding is
/// about 1e-15 of the reach, so 1e-9 leaves six decades for rounding and flags every real
/// reduction larger than a billionth of what the axis can do.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// A planar hexacopter as in Fig. 1 of the WCA paper: six rotors on a circle of radius
/// `arm`, rotor 1 on the nose (+x) arm, spin directions alternating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hexacopter {
    mu: f64,
    kappa: f64,
    arm: f64,
    omega_min: f64,
    omega_max: f64,
}

fn positive_finite(name: &'static str, value: f64) -> Result<f64, AllocError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AllocError::InvalidParameter {
            name,
            value,
            requirement: "finite and > 0",
        })
    }
}

/// Bounds on every vehicle parameter and derived quantity the laws multiply or divide by:
/// with these, and commands pre-scaled by powers of two into the same range, no intermediate
/// of WCA or CCA over- or underflows. Physical vehicles sit many decades inside them.
const SAFE_MIN: f64 = 1e-150;
const SAFE_MAX: f64 = 1e150;

fn in_safe_range(name: &'static str, value: f64) -> Result<(), AllocError> {
    if (SAFE_MIN..=SAFE_MAX).contains(&value) {
        Ok(())
    } else {
        Err(AllocError::InvalidParameter {
            name,
            value,
            requirement: "within [1e-150, 1e150], so that no intermediate of the laws \
                          over- or underflows",
        })
    }
}

impl Hexacopter {
    /// Validates and builds a vehicle: every parameter finite and positive,
    /// `omega_min < omega_max`, and every derived quantity (`ω²`, `T_min`, `T_max`, `μ/κ`,
    /// `T l`) within `[1e-150, 1e150]`.
    ///
    /// `mu`: thrust coefficient N/(rad/s)²; `kappa`: reactive-torque coefficient
    /// N·m/(rad/s)²; `arm`: m; `omega_min`, `omega_max`: rotor speed limits in rad/s.
    pub fn new(
        mu: f64,
        kappa: f64,
        arm: f64,
        omega_min: f64,
        omega_max: f64,
    ) -> Result<Self, AllocError> {
        let hexa = Self {
            mu: positive_finite("mu", mu)?,
            kappa: positive_finite("kappa", kappa)?,
            arm: positive_finite("arm", arm)?,
            omega_min: positive_finite("omega_min", omega_min)?,
            omega_max: positive_finite("omega_max", omega_max)?,
        };
        if omega_min >= omega_max {
            return Err(AllocError::InvalidParameter {
                name: "omega_max",
                value: omega_max,
                requirement: "greater than omega_min",
            });
        }
        let (omega_min_sq, omega_max_sq) = hexa.omega_sq_bounds();
        let derived = [
            ("mu", mu),
            ("kappa", kappa),
            ("arm", arm),
            ("omega_min²", omega_min_sq),
            ("omega_max²", omega_max_sq),
            ("T_min = 6 mu omega_min²", hexa.thrust_min()),
            ("T_max = 6 mu omega_max²", hexa.thrust_max()),
            ("mu/kappa", mu / kappa),
            ("kappa/mu", kappa / mu),
            ("mu arm", mu * arm),
            ("T_min arm", hexa.thrust_min() * arm),
            ("T_max arm", hexa.thrust_max() * arm),
        ];
        for (name, value) in derived {
            in_safe_range(name, value)?;
        }
        Ok(hexa)
    }

    /// The vehicle of Table 1 of the WCA paper.
    pub const fn ducard_hua_2023() -> Self {
        Self {
            mu: 1.55899e-5,
            kappa: 2.62212e-7,
            arm: 0.277,
            omega_min: 209.4395,
            omega_max: 837.758,
        }
    }

    /// Thrust coefficient `μ` in N/(rad/s)².
    pub const fn mu(&self) -> f64 {
        self.mu
    }
    /// Reactive-torque coefficient `κ` in N·m/(rad/s)².
    pub const fn kappa(&self) -> f64 {
        self.kappa
    }
    /// Arm length `l` in m.
    pub const fn arm(&self) -> f64 {
        self.arm
    }
    /// Minimum rotor speed in rad/s.
    pub const fn omega_min(&self) -> f64 {
        self.omega_min
    }
    /// Maximum rotor speed in rad/s.
    pub const fn omega_max(&self) -> f64 {
        self.omega_max
    }
    /// Bounds `[ω_min², ω_max²]` on each entry of `Ω`, eq. (7).
    pub fn omega_sq_bounds(&self) -> (f64, f64) {
        (
            self.omega_min * self.omega_min,
            self.omega_max * self.omega_max,
        )
    }
    /// `T_min = 6 μ ω_min²`.
    pub fn thrust_min(&self) -> f64 {
        6.0 * self.mu * self.omega_min * self.omega_min
    }
    /// `T_max = 6 μ ω_max²`.
    pub fn thrust_max(&self) -> f64 {
        6.0 * self.mu * self.omega_max * self.omega_max
    }
    /// The largest producible yaw torque, eq. (8): `κ/(2μ) (T_max − T_min)`.
    pub fn yaw_torque_max(&self) -> f64 {
        self.kappa / (2.0 * self.mu) * (self.thrust_max() - self.thrust_min())
    }

    /// The yaw reserve the WCA paper's simulations keep, as the project reads it: the paper
    /// reserves `γ = 5 %` "of the total thrust" for yaw (Section VII-A2), read as the thrust
    /// margin `T_N = γ T_max`, hence `N_max = (κ/μ) γ T_max` (0.0552 N·m on Table 1).
    /// The default yaw reserve of WCA, `reachable` and the simulator.
    pub fn paper_yaw_reserve(&self) -> f64 {
        self.kappa / self.mu * PAPER_YAW_FRACTION * self.thrust_max()
    }

    /// The largest magnitude of each axis of `[T, L, M, N]` the rotors can produce, one axis
    /// at a time: `T_max`, `√3 μ l Δ`, `2 μ l Δ`, `3 κ Δ` with `Δ = ω_max² − ω_min²`
    /// (eq. 6). The scale of the limit flags' tolerance ([`LIMIT_TOLERANCE`]).
    pub fn axis_reach(&self) -> [f64; 4] {
        let (lo, hi) = self.omega_sq_bounds();
        let span = hi - lo;
        [
            self.thrust_max(),
            SQRT_3 * self.mu * self.arm * span,
            2.0 * self.mu * self.arm * span,
            3.0 * self.kappa * span,
        ]
    }

    /// The allocation matrix `A` (4 × 6) of the conventions: `v = A Ω`, eq. (6).
    pub fn allocation_matrix(&self) -> [[f64; 6]; 4] {
        let (mu, k, l) = (self.mu, self.kappa, self.arm);
        let s = mu * l * SQRT_3 / 2.0;
        [
            [mu; 6],
            [0.0, -s, -s, 0.0, s, s],
            [
                mu * l,
                mu * l / 2.0,
                -mu * l / 2.0,
                -mu * l,
                -mu * l / 2.0,
                mu * l / 2.0,
            ],
            [-k, k, -k, k, -k, k],
        ]
    }

    /// The wrench `A Ω` produced by squared rotor speeds `Ω`.
    pub fn wrench(&self, omega_sq: &[f64; 6]) -> [f64; 4] {
        apply(&self.allocation_matrix(), omega_sq)
    }
}

/// `A x` for the 4 × 6 allocation matrix.
#[inline(always)]
pub(crate) fn apply<R: Real>(a: &[[f64; 6]; 4], x: &[R; 6]) -> [R; 4] {
    let [x0, x1, x2, x3, x4, x5] = *x;
    a.map(|row| {
        let [a0, a1, a2, a3, a4, a5] = row.map(R::splat);
        a0 * x0 + a1 * x1 + a2 * x2 + a3 * x3 + a4 * x4 + a5 * x5
    })
}
