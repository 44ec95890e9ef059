use crate::math::SQRT_3;
use crate::real::Real;
use crate::vehicle::{apply, Hexacopter};

/// The weighted right inverse of eq. (20), `A_W⁺ = W Aᵀ (A W Aᵀ)⁻¹` with
/// `W = diag(a, b, c, a, b, c)`, `a + b + c = 1`, in closed form, plus the forward map `A`.
///
/// With `a = b = c = 1/3` it is the Moore–Penrose pseudo-inverse of eq. (9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightedInverse {
    forward: [[f64; 6]; 4],
    /// `1/(2μ)`: thrust column, times `3a`, `3b`, `3c`.
    thrust: f64,
    /// `√3/(6μl)`: roll column.
    roll: f64,
    /// `1/(6μl)`: pitch column (rotors 1, 4 take twice this).
    pitch: f64,
    /// `1/(6κ)`: yaw column.
    yaw: f64,
}

impl WeightedInverse {
    /// Precomputes the columns of eq. (20) for one vehicle.
    pub fn new(hexa: &Hexacopter) -> Self {
        let (mu, l) = (hexa.mu(), hexa.arm());
        Self {
            forward: hexa.allocation_matrix(),
            thrust: 1.0 / (2.0 * mu),
            roll: SQRT_3 / (6.0 * mu * l),
            pitch: 1.0 / (6.0 * mu * l),
            yaw: 1.0 / (6.0 * hexa.kappa()),
        }
    }

    /// `Ω = A_W⁺ v`, eqs. (20)–(21), for weights `[a, b, c]` and `v = [T, L, M, N]`.
    #[inline(always)]
    pub fn omega_sq<R: Real>(&self, weights: [R; 3], v: [R; 4]) -> [R; 6] {
        let [a, b, c] = weights;
        let [t, l, m, n] = v;
        let thrust = t * R::splat(self.thrust);
        let (ta, tb, tc) = (a * thrust, b * thrust, c * thrust);
        let r = l * R::splat(self.roll);
        let p = m * R::splat(self.pitch);
        let y = n * R::splat(self.yaw);
        let two_p = p + p;
        [
            ta + two_p - y,
            tb - r + p + y,
            tc - r - p - y,
            ta - two_p + y,
            tb + r - p - y,
            tc + r + p + y,
        ]
    }

    /// The wrench `A Ω`, eq. (6).
    #[inline(always)]
    pub fn wrench<R: Real>(&self, omega_sq: &[R; 6]) -> [R; 4] {
        apply(&self.forward, omega_sq)
    }
}
