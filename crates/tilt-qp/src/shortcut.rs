//! The closed-form optimum of Problem 2 without the set constraint: when it lies in `C`, it
//! is the constrained optimum too (the same KKT point), and no program need be solved.

use nalgebra::DMatrix;

use crate::error::TiltError;
use crate::sets::{half_planes, half_planes_within, thrust_cap, HalfPlane, RotorBounds, ThrustSet};
use crate::settings::TiltSettings;
use crate::vehicle::TiltRotorVehicle;

/// `x = M u + K x_prev`, the minimiser of `Σ w_i |f_i|² + λ |x − x_prev|²` subject to
/// `Γ x = u`: with `D = diag(w + λ)`, `M = D⁻¹ Γᵀ (Γ D⁻¹ Γᵀ)⁻¹` and `K = λ (I − M Γ) D⁻¹`.
#[derive(Debug, Clone)]
pub(crate) struct Unconstrained {
    /// `M`, row-major, 2n × 6.
    m: Vec<[f64; 6]>,
    /// `K`, row-major, 2n × 2n; empty without smoothing.
    k: Vec<Vec<f64>>,
    /// Per rotor: the linear part of `C_i` and, for the cone, `f_max` (those of the call's
    /// bounds once they differ from the vehicle's).
    sets: Vec<(Vec<HalfPlane>, Option<f64>)>,
    thrust_set: ThrustSet,
    /// The last candidate.
    x: Vec<f64>,
}

/// Refuses `M` or `K` with a non-finite entry: `Γ D⁻¹ Γᵀ` is then numerically singular.
fn check_finite(name: &'static str, matrix: &DMatrix<f64>) -> Result<(), TiltError> {
    if matrix.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(TiltError::described(
            name,
            "a matrix with non-finite entries",
            "finite: rotor_weights + smoothing too small for this vehicle (or shortcut = false)",
        ))
    }
}

impl Unconstrained {
    pub fn new(vehicle: &TiltRotorVehicle, settings: &TiltSettings) -> Result<Self, TiltError> {
        let n2 = 2 * vehicle.len();
        let lambda = settings.smoothing;
        let gamma = vehicle.effectiveness();
        let d_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n2,
            settings
                .cost_diagonal(vehicle.len())
                .iter()
                .map(|x| 1.0 / x),
        ));
        let s = gamma * &d_inv * gamma.transpose();
        let name = "shortcut matrix M = D⁻¹ Γᵀ (Γ D⁻¹ Γᵀ)⁻¹";
        let s_inv = s.try_inverse().ok_or_else(|| {
            TiltError::described(name, "Γ D⁻¹ Γᵀ singular", "finite and invertible")
        })?;
        let m = &d_inv * gamma.transpose() * s_inv;
        check_finite(name, &m)?;
        let k = if lambda > 0.0 {
            let k = (DMatrix::identity(n2, n2) - &m * gamma) * &d_inv * lambda;
            check_finite("shortcut matrix K = λ (I − M Γ) D⁻¹", &k)?;
            k.row_iter()
                .map(|row| row.iter().copied().collect())
                .collect()
        } else {
            Vec::new()
        };
        let sets = vehicle
            .rotors()
            .iter()
            .map(|r| {
                let cone = (settings.thrust_set == ThrustSet::Soc).then(|| r.thrust_max());
                (half_planes(r, settings.thrust_set), cone)
            })
            .collect();
        let m = m
            .row_iter()
            .map(|row| {
                let mut r = [0.0; 6];
                for (slot, v) in r.iter_mut().zip(row.iter()) {
                    *slot = *v;
                }
                r
            })
            .collect();
        Ok(Self {
            m,
            k,
            sets,
            thrust_set: settings.thrust_set,
            x: vec![0.0; n2],
        })
    }

    /// Rebuilds `C` on one call's bounds (one per rotor), in place.
    pub fn set_bounds(&mut self, vehicle: &TiltRotorVehicle, bounds: &[RotorBounds]) {
        let set = self.thrust_set;
        for ((planes, cone), (rotor, b)) in self
            .sets
            .iter_mut()
            .zip(vehicle.rotors().iter().zip(bounds))
        {
            half_planes_within(rotor, b, set, planes);
            *cone = (set == ThrustSet::Soc).then(|| thrust_cap(rotor, b));
        }
    }

    /// The unconstrained optimum if it lies in `C` (strictly, so rounding cannot put it
    /// outside).
    pub fn solve(&mut self, u: &[f64; 6], previous: &[f64]) -> Option<&[f64]> {
        for (j, (row, x)) in self.m.iter().zip(self.x.iter_mut()).enumerate() {
            let mut v: f64 = row.iter().zip(u).map(|(a, b)| a * b).sum();
            if let Some(k) = self.k.get(j) {
                v += k.iter().zip(previous).map(|(a, b)| a * b).sum::<f64>();
            }
            *x = v;
        }
        let (pairs, _) = self.x.as_chunks::<2>();
        let inside = self
            .sets
            .iter()
            .zip(pairs)
            .all(|((planes, cone), [fy, fz])| {
                planes.iter().all(|(a, b)| a[0] * fy + a[1] * fz < *b)
                    && cone.is_none_or(|fmax| fy.hypot(*fz) < fmax)
            });
        inside.then_some(self.x.as_slice())
    }
}
