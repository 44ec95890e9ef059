//! The per-rotor thrust sets: the true non-convex bounds and the convex `C_i` of Problem 2.

use crate::vehicle::Rotor;

/// How the magnitude bound `|(f_y, f_z)| ≤ k_f ω_max²` enters the convex set `C_i`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ThrustSet {
    /// Exactly, as a second-order cone.
    #[default]
    Soc,
    /// By the inscribed polygon whose `facets + 1` vertices lie on the circle at angles
    /// evenly spaced over `[−ε_max, ε_max]`: conservative, a linear program's constraints.
    Polytope {
        /// Number of chords, `≥ 1`.
        facets: usize,
    },
}

impl ThrustSet {
    /// `"soc"` or `"polytope"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Soc => "soc",
            Self::Polytope { .. } => "polytope",
        }
    }
}

/// A linear constraint `a · (f_y, f_z) ≤ b`.
pub(crate) type HalfPlane = ([f64; 2], f64);

/// The thrust every allocator starts from, upright at the rotor's least thrust: on the
/// wedge and the floor of `C_i`, and strictly inside its upper bound once the settings are
/// validated ([`chords_hold_upright`]).
pub(crate) fn upright(rotor: &Rotor) -> [f64; 2] {
    [0.0, rotor.thrust_min()]
}

/// The linear part of `C_i`, eqs. (16)–(21): the wedge `|f_y| ≤ tan(ε_max) f_z` and
/// `f_z ≥ k_f ω_min²`, plus the chords of the polytope if asked for.
pub(crate) fn half_planes(rotor: &Rotor, set: ThrustSet) -> Vec<HalfPlane> {
    let t = rotor.tilt_max.tan();
    let mut rows = vec![
        ([1.0, -t], 0.0),
        ([-1.0, -t], 0.0),
        ([0.0, -1.0], -rotor.thrust_min()),
    ];
    if let ThrustSet::Polytope { facets } = set {
        rows.extend(chords(rotor, facets));
    }
    rows
}

/// The polytope's upper bound: chord k joins the vertices at tilts θ_k, θ_{k+1}; its outward
/// normal points at the mid tilt φ, where a thrust of magnitude f is f (−sin φ, cos φ).
fn chords(rotor: &Rotor, facets: usize) -> impl Iterator<Item = HalfPlane> + '_ {
    let half = rotor.tilt_max / facets as f64;
    let reach = rotor.thrust_max() * half.cos();
    (0..facets).map(move |k| {
        let phi = -rotor.tilt_max + (2 * k + 1) as f64 * half;
        ([-phi.sin(), phi.cos()], reach)
    })
}

/// Whether the upright thrust lies strictly below every chord: too few chords on a wide
/// tilt range leave `C_i` empty. (The cone always holds it: `thrust_min < thrust_max` is a
/// rotor check.)
pub(crate) fn chords_hold_upright(rotor: &Rotor, facets: usize) -> bool {
    let [fy, fz] = upright(rotor);
    chords(rotor, facets).all(|(a, b)| a[0] * fy + a[1] * fz < b)
}

/// Speed and tilt commands for a planar thrust, eqs. (22)–(23), before any limit.
pub(crate) fn speed_and_tilt(rotor: &Rotor, thrust: [f64; 2]) -> (f64, f64) {
    let [fy, fz] = thrust;
    ((fy.hypot(fz) / rotor.kf).sqrt(), (-fy).atan2(fz))
}

/// Clips speed and tilt to the rotor's true limits (`max`/`min`: NaN lands in range) and
/// returns them with the thrust they produce.
pub(crate) fn clip(rotor: &Rotor, omega: f64, tilt: f64) -> (f64, f64, [f64; 2]) {
    let omega = omega.max(rotor.omega_min).min(rotor.omega_max);
    let tilt = tilt.max(-rotor.tilt_max).min(rotor.tilt_max);
    let f = rotor.kf * omega * omega;
    (omega, tilt, [-f * tilt.sin(), f * tilt.cos()])
}

/// Relative tolerance within which a command counts as respecting a bound.
pub const BOUND_TOLERANCE: f64 = 1e-7;

/// How many of the rotor's bounds (speed, tilt) the command violates.
pub(crate) fn violations(rotor: &Rotor, omega: f64, tilt: f64) -> u32 {
    let tol = BOUND_TOLERANCE;
    let speed_ok = omega >= rotor.omega_min * (1.0 - tol) && omega <= rotor.omega_max * (1.0 + tol);
    let tilt_ok = tilt.abs() <= rotor.tilt_max * (1.0 + tol) + tol;
    u32::from(!speed_ok) + u32::from(!tilt_ok)
}

/// Relative tolerance within which a returned rotor counts as sitting on a bound: the
/// interior-point solvers stop within `tolerance` (1e-8 by default) of an active constraint,
/// and the speed is a square root of the thrust, so 1e-6 leaves two decades of margin.
pub const ON_BOUND_TOLERANCE: f64 = 1e-6;

/// Whether a returned rotor (speed, tilt and the thrust they give) sits on a speed bound and
/// on its tilt bound: `ω` at `ω_min` or `ω_max`, or the thrust on the floor `f_z = k_f ω_min²`
/// or the upper boundary (cone or chord) of `C_i`; `|ε|` at `ε_max`.
pub(crate) fn on_bounds(rotor: &Rotor, set: ThrustSet, omega: f64, tilt: f64) -> (bool, bool) {
    let tol = ON_BOUND_TOLERANCE;
    let [fy, fz] = [-tilt.sin(), tilt.cos()].map(|c| c * rotor.kf * omega * omega);
    let speed = omega <= rotor.omega_min * (1.0 + tol)
        || omega >= rotor.omega_max * (1.0 - tol)
        || fz <= rotor.thrust_min() * (1.0 + tol)
        || match set {
            ThrustSet::Soc => false,
            ThrustSet::Polytope { facets } => {
                let slack = tol * rotor.thrust_max();
                chords(rotor, facets).any(|(a, b)| a[0] * fy + a[1] * fz >= b - slack)
            }
        };
    let tilt = tilt.abs() >= rotor.tilt_max * (1.0 - tol) - tol;
    (speed, tilt)
}
