//! The per-rotor thrust sets: the true non-convex bounds and the convex `C_i` of Problem 2.

use crate::error::TiltError;
use crate::vehicle::{Rotor, TiltRotorVehicle};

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

/// One rotor's limits for one call: speed `[ω_lo, ω_hi]` within `[ω_min, ω_max]` and tilt
/// `[ε_lo, ε_hi]` within `[−ε_max, ε_max]` (a rate limit gives them, for instance). Lemmas 1
/// and 2 of the paper hold on any such interval: the rotor's response (eqs. 9, 13) is a
/// convex combination of its state and its command, so a command inside an interval that
/// holds the state keeps the state inside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorBounds {
    /// `[ω_lo, ω_hi]`, rad/s.
    pub speed: [f64; 2],
    /// `[ε_lo, ε_hi]`, rad.
    pub tilt: [f64; 2],
}

impl RotorBounds {
    /// The rotor's own limits, `[ω_min, ω_max]` and `[−ε_max, ε_max]`.
    pub fn of(rotor: &Rotor) -> Self {
        Self {
            speed: [rotor.omega_min, rotor.omega_max],
            tilt: [-rotor.tilt_max, rotor.tilt_max],
        }
    }
}

/// Each rotor's bounds for a call: `bounds` if given, else the rotor's own.
pub(crate) fn bounds_of<'a>(
    vehicle: &'a TiltRotorVehicle,
    bounds: Option<&'a [RotorBounds]>,
) -> impl Iterator<Item = (&'a Rotor, RotorBounds)> + 'a {
    vehicle.rotors().iter().enumerate().map(move |(i, r)| {
        let own = || RotorBounds::of(r);
        (
            r,
            bounds.and_then(|b| b.get(i).copied()).unwrap_or_else(own),
        )
    })
}

/// Checks per-call bounds against `vehicle`: one per rotor, finite, lower ≤ upper, inside
/// the rotor's limits. Errors name the Python keyword and the rotor (and `row` of a batch).
pub fn check_rotor_bounds(
    vehicle: &TiltRotorVehicle,
    bounds: &[RotorBounds],
    row: Option<usize>,
) -> Result<(), TiltError> {
    if bounds.len() != vehicle.len() {
        return Err(TiltError::described(
            "per-call bounds",
            format!("{} rotors' bounds", bounds.len()),
            "one per rotor of the vehicle",
        ));
    }
    for (i, (rotor, b)) in vehicle.rotors().iter().zip(bounds).enumerate() {
        let name = |side: &str| match row {
            Some(r) => format!("{side}[{r}, {i}]"),
            None => format!("{side}[{i}]"),
        };
        let limits = [
            (
                "speed",
                b.speed,
                [rotor.omega_min, rotor.omega_max],
                "omega_min, omega_max",
            ),
            (
                "tilt",
                b.tilt,
                [-rotor.tilt_max, rotor.tilt_max],
                "-tilt_max, tilt_max",
            ),
        ];
        for (kind, [lo, hi], [min, max], limit) in limits {
            for (side, v) in [("lower", lo), ("upper", hi)] {
                // Named only on error: a valid call formats nothing.
                let name = || name(&format!("{kind}_{side}"));
                if !v.is_finite() {
                    return Err(TiltError::invalid(name(), v, "finite"));
                }
                if v < min || v > max {
                    return Err(TiltError::described(
                        name(),
                        format!("{v:?}, outside the rotor's [{limit}] = [{min:?}, {max:?}]"),
                        "inside the rotor's own limits",
                    ));
                }
            }
            if lo > hi {
                return Err(TiltError::described(
                    name(&format!("{kind}_upper")),
                    format!("{hi:?}, below {} = {lo:?}", name(&format!("{kind}_lower"))),
                    "at least the lower bound of the same rotor",
                ));
            }
        }
    }
    Ok(())
}

/// The thrust every allocator starts from, upright at the rotor's least thrust: on the
/// wedge and the floor of `C_i`, and strictly inside its upper bound once the settings are
/// validated ([`chords_hold_upright`]).
pub(crate) fn upright(rotor: &Rotor) -> [f64; 2] {
    [0.0, rotor.thrust_min()]
}

/// The annulus sector of one call, `k_f ω_lo² ≤ |f| ≤ k_f ω_hi²` and `ε_lo ≤ ε ≤ ε_hi`, and
/// the convex `C_i` inside it.
///
/// The inner bound `|f| ≥ k_f ω_lo²` is not convex; as in the paper (eqs. 16–21, where the
/// floor is `f_z ≥ k_f ω_min²`) it is replaced by the tangent to the inner circle at the
/// interval's mid tilt `φ = (ε_lo + ε_hi)/2`, `(−sin φ, cos φ) · f ≥ k_f ω_lo²`: every
/// thrust above it has `|f| ≥ k_f ω_lo²`, and among tangents it cuts the least off the
/// wedge. On the vehicle's own symmetric interval `φ = 0` and it is the paper's floor. The
/// narrower the speed interval, the thinner `C_i` (`ω_lo = ω_hi` leaves one thrust, at `φ`).
#[derive(Clone, Copy)]
struct Sector {
    lo: f64,
    hi: f64,
    mid: f64,
    /// `k_f ω_lo²` and `k_f ω_hi²`.
    floor: f64,
    cap: f64,
}

impl Sector {
    fn new(rotor: &Rotor, b: &RotorBounds) -> Self {
        let ([w_lo, w_hi], [lo, hi]) = (b.speed, b.tilt);
        Self {
            lo,
            hi,
            mid: 0.5 * (lo + hi),
            floor: rotor.kf * w_lo * w_lo,
            cap: rotor.kf * w_hi * w_hi,
        }
    }

    /// The wedge `ε_lo ≤ ε ≤ ε_hi` (eq. 17: `f_y + tan(ε_lo) f_z ≤ 0`, `−f_y − tan(ε_hi) f_z
    /// ≤ 0`) and the floor. `−tan(−ε_lo)` so that the vehicle's `ε_lo = −ε_max` gives the bits of
    /// `−tan(ε_max)`.
    fn linear(&self) -> [HalfPlane; 3] {
        let (s, c) = self.mid.sin_cos();
        [
            ([1.0, -(-self.lo).tan()], 0.0),
            ([-1.0, -self.hi.tan()], 0.0),
            ([s, -c], -self.floor),
        ]
    }

    /// The polytope's upper bound: `facets` chords of the outer circle spanning `[ε_lo,
    /// ε_hi]`; chord k joins the vertices at tilts θ_k, θ_{k+1}, its outward normal points at
    /// the mid tilt ψ, where a thrust of magnitude f is f (−sin ψ, cos ψ).
    fn chords(&self, facets: usize) -> impl Iterator<Item = HalfPlane> {
        let (from, half) = (self.lo, (self.hi - self.lo) / (2.0 * facets.max(1) as f64));
        let reach = self.cap * half.cos();
        (0..facets).map(move |k| {
            let psi = from + (2 * k + 1) as f64 * half;
            ([-psi.sin(), psi.cos()], reach)
        })
    }

    /// The sector the polytope is built on: this one, as the vehicle's set, unless a thin
    /// annulus (a narrow speed interval) leaves no point of its polygon above the floor;
    /// then the tilts where the outer circle is above the floor, `φ ± α` with
    /// `cos α = ω_lo²/ω_hi²` (within the interval): every thrust of the polygon lies there
    /// anyway, and its chords then hold the floor's mid point (on their boundary for a
    /// single chord; the point itself when `ω_lo = ω_hi`).
    fn for_chords(&self, facets: usize) -> Self {
        if self.chords(facets).all(|plane| self.holds_floor(plane)) {
            return *self;
        }
        let alpha = (self.floor / self.cap).min(1.0).acos();
        let beta = alpha.min(0.5 * (self.hi - self.lo));
        Self {
            lo: self.mid - beta,
            hi: self.mid + beta,
            ..*self
        }
    }

    /// Whether the floor's mid point `k_f ω_lo² (−sin φ, cos φ)` lies strictly below `plane`.
    fn holds_floor(&self, (a, b): HalfPlane) -> bool {
        let (s, c) = self.mid.sin_cos();
        let [fy, fz] = [-s * self.floor, c * self.floor];
        a[0] * fy + a[1] * fz < b
    }
}

/// The linear part of `C_i` on the rotor's own limits, eqs. (16)–(21): the wedge
/// `|f_y| ≤ tan(ε_max) f_z` and `f_z ≥ k_f ω_min²`, plus the chords of the polytope if
/// asked for.
pub(crate) fn half_planes(rotor: &Rotor, set: ThrustSet) -> Vec<HalfPlane> {
    let mut rows = Vec::new();
    half_planes_within(rotor, &RotorBounds::of(rotor), set, &mut rows);
    rows
}

/// The linear part of `C_i` for one call's bounds into `rows` (cleared; as many rows as
/// [`half_planes`] gives, in the same order): the wedge, the floor, the chords.
pub(crate) fn half_planes_within(
    rotor: &Rotor,
    b: &RotorBounds,
    set: ThrustSet,
    rows: &mut Vec<HalfPlane>,
) {
    let sector = Sector::new(rotor, b);
    rows.clear();
    match set {
        ThrustSet::Soc => rows.extend(sector.linear()),
        ThrustSet::Polytope { facets } => {
            let sector = sector.for_chords(facets);
            rows.extend(sector.linear());
            rows.extend(sector.chords(facets));
        }
    }
}

/// `k_f ω_hi²`, the cone's radius for one call.
pub(crate) fn thrust_cap(rotor: &Rotor, b: &RotorBounds) -> f64 {
    Sector::new(rotor, b).cap
}

/// Whether the upright thrust lies strictly below every chord: too few chords on a wide
/// tilt range leave `C_i` empty. (The cone always holds it: `thrust_min < thrust_max` is a
/// rotor check.)
pub(crate) fn chords_hold_upright(rotor: &Rotor, facets: usize) -> bool {
    let sector = Sector::new(rotor, &RotorBounds::of(rotor));
    sector.chords(facets).all(|plane| sector.holds_floor(plane))
}

/// Speed and tilt commands for a planar thrust, eqs. (22)–(23), before any limit.
pub(crate) fn speed_and_tilt(rotor: &Rotor, thrust: [f64; 2]) -> (f64, f64) {
    let [fy, fz] = thrust;
    ((fy.hypot(fz) / rotor.kf).sqrt(), (-fy).atan2(fz))
}

/// Clips speed and tilt to one call's bounds (`max`/`min`: NaN lands in range) and returns
/// them with the thrust they produce.
pub(crate) fn clip(rotor: &Rotor, b: &RotorBounds, omega: f64, tilt: f64) -> (f64, f64, [f64; 2]) {
    let ([w_lo, w_hi], [lo, hi]) = (b.speed, b.tilt);
    let omega = omega.max(w_lo).min(w_hi);
    let tilt = tilt.max(lo).min(hi);
    let f = rotor.kf * omega * omega;
    (omega, tilt, [-f * tilt.sin(), f * tilt.cos()])
}

/// `x` moved up (`grow`) or down by `tol |x| + tol`, written `x (1 ± tol) ± tol` so that
/// `ε_max` gives the bits of the symmetric test `|ε| ≥ ε_max (1 − tol) − tol`.
fn widened(x: f64, tol: f64, grow: bool) -> f64 {
    let relative = tol.copysign(x);
    if grow {
        x * (1.0 + relative) + tol
    } else {
        x * (1.0 - relative) - tol
    }
}

/// Tolerance within which a command counts as respecting a bound, as a fraction of the
/// rotor's largest thrust `T_max = k_f ω_max²`: the thrust the speed and tilt give may lie
/// up to `BOUND_TOLERANCE T_max` outside the call's bounds, radially for a speed bound
/// (`k_f ω² ≥ k_f ω_lo² − tol`, `≤ k_f ω_hi² + tol`), across the ray of a tilt bound for a
/// tilt bound (`|f| (ε − ε_hi) ≤ tol`). The solvers keep their constraints, of order
/// `T_max`, to `tolerance` (1e-8 by default) of the data: an absolute error in thrust, which
/// a bound relative to `ω` or `ε` alone would not cover on thin intervals or at small
/// thrust. A looser solver `tolerance` can count violations of its size, and so can a
/// sliver of the cone's set (a speed interval thinner than about 1e-3 of the range), where
/// Clarabel can stop short of its tolerance.
pub const BOUND_TOLERANCE: f64 = 1e-7;

/// How many of the call's bounds (speed, tilt) the command violates by more than
/// [`BOUND_TOLERANCE`].
pub(crate) fn violations(rotor: &Rotor, b: &RotorBounds, omega: f64, tilt: f64) -> u32 {
    let tol = BOUND_TOLERANCE * rotor.thrust_max();
    let thrust = |w: f64| rotor.kf * w * w;
    let ([w_lo, w_hi], [lo, hi]) = (b.speed, b.tilt);
    let f = thrust(omega);
    let speed_ok = f >= thrust(w_lo) - tol && f <= thrust(w_hi) + tol;
    let tilt_ok = f * (tilt - hi) <= tol && f * (lo - tilt) <= tol;
    u32::from(!speed_ok) + u32::from(!tilt_ok)
}

/// Relative tolerance within which a returned rotor counts as sitting on a bound: the
/// interior-point solvers stop within `tolerance` (1e-8 by default) of an active constraint,
/// and the speed is a square root of the thrust, so 1e-6 leaves two decades of margin.
pub const ON_BOUND_TOLERANCE: f64 = 1e-6;

/// Whether a returned rotor (speed, tilt and the thrust they give) sits on a speed bound and
/// on a tilt bound of the call: `ω` at `ω_lo` or `ω_hi`, or the thrust on the floor or the
/// upper boundary (cone or chord) of `C_i`; `ε` at `ε_lo` or `ε_hi`.
pub(crate) fn on_bounds(
    rotor: &Rotor,
    b: &RotorBounds,
    set: ThrustSet,
    omega: f64,
    tilt: f64,
) -> (bool, bool) {
    let tol = ON_BOUND_TOLERANCE;
    let sector = Sector::new(rotor, b);
    let [fy, fz] = [-tilt.sin(), tilt.cos()].map(|c| c * rotor.kf * omega * omega);
    let (s, c) = sector.mid.sin_cos();
    let ([w_lo, w_hi], [lo, hi]) = (b.speed, b.tilt);
    let speed = omega <= w_lo * (1.0 + tol)
        || omega >= w_hi * (1.0 - tol)
        || -s * fy + c * fz <= sector.floor * (1.0 + tol)
        || match set {
            ThrustSet::Soc => false,
            ThrustSet::Polytope { facets } => {
                let slack = tol * sector.cap;
                sector
                    .for_chords(facets)
                    .chords(facets)
                    .any(|(a, b)| a[0] * fy + a[1] * fz >= b - slack)
            }
        };
    let tilt = tilt >= widened(hi, tol, false) || -tilt >= widened(-lo, tol, false);
    (speed, tilt)
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;

    fn rotor() -> Rotor {
        TiltRotorVehicle::nery_bezerra_santos().unwrap().rotors()[0].clone()
    }

    /// On the rotor's own limits the set is the paper's, bit for bit: eqs. (17), (21) with
    /// `ε_min = −ε_max` and the chords at `−ε_max + (2k + 1) ε_max / facets`.
    #[test]
    fn own_limits_give_the_paper_set() {
        let r = rotor();
        let t = r.tilt_max.tan();
        let mut expected = vec![
            ([1.0, -t], 0.0),
            ([-1.0, -t], 0.0),
            ([0.0, -1.0], -r.thrust_min()),
        ];
        assert_eq!(half_planes(&r, ThrustSet::Soc), expected);
        let facets = 5;
        let half = r.tilt_max / facets as f64;
        expected.extend((0..facets).map(|k| {
            let phi = -r.tilt_max + (2 * k + 1) as f64 * half;
            ([-phi.sin(), phi.cos()], r.thrust_max() * half.cos())
        }));
        assert_eq!(half_planes(&r, ThrustSet::Polytope { facets }), expected);
    }

    /// A small deterministic generator (xorshift), for draws without a dependency.
    fn draws(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Random sub-intervals of the rotor's limits, degenerate ones included.
    fn random_bounds(r: &Rotor, next: &mut impl FnMut() -> f64) -> RotorBounds {
        let pick = |a: f64, b: f64, next: &mut dyn FnMut() -> f64| {
            let (x, y) = (a + next() * (b - a), a + next() * (b - a));
            if next() < 0.1 {
                [x, x]
            } else {
                [x.min(y), x.max(y)]
            }
        };
        RotorBounds {
            speed: pick(r.omega_min, r.omega_max, next),
            tilt: pick(-r.tilt_max, r.tilt_max, next),
        }
    }

    /// Every point of the convex set of a call lies in the call's true (annulus-sector)
    /// set, and the set is not empty: it holds the floor's mid point.
    #[test]
    fn per_call_sets_lie_inside_the_bounds_and_are_not_empty() {
        let r = rotor();
        let mut next = draws(0x9e37_79b9_7f4a_7c15);
        let mut rows = Vec::new();
        for case in 0..400 {
            let b = random_bounds(&r, &mut next);
            let set = if case % 2 == 0 {
                ThrustSet::Soc
            } else {
                ThrustSet::Polytope {
                    facets: 1 + case % 12,
                }
            };
            half_planes_within(&r, &b, set, &mut rows);
            assert_eq!(rows.len(), half_planes(&r, set).len());
            let cap = thrust_cap(&r, &b);
            let inside = |f: [f64; 2], slack: f64| {
                rows.iter()
                    .all(|(a, c)| a[0] * f[0] + a[1] * f[1] <= c + slack)
                    && (set != ThrustSet::Soc || f[0].hypot(f[1]) <= cap + slack)
            };
            let mid = 0.5 * (b.tilt[0] + b.tilt[1]);
            let floor = r.kf * b.speed[0] * b.speed[0];
            assert!(
                inside(
                    [-mid.sin() * floor, mid.cos() * floor],
                    1e-9 * r.thrust_max()
                ),
                "{b:?} {set:?}: empty"
            );
            let reach = r.thrust_max();
            for _ in 0..200 {
                let f = [(2.0 * next() - 1.0) * reach, next() * reach];
                if !inside(f, 0.0) {
                    continue;
                }
                let (omega, tilt) = speed_and_tilt(&r, f);
                assert_eq!(violations(&r, &b, omega, tilt), 0, "{b:?} {set:?}: {f:?}");
            }
        }
    }
}
