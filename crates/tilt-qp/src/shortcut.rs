//! The closed-form optimum of Problem 2 without the set constraint: when it lies in `C`, it
//! is the constrained optimum too (the same KKT point), and no program need be solved.

use nalgebra::DMatrix;

use crate::error::TiltError;
use crate::sets::{half_planes, HalfPlane, ThrustSet};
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
    /// Per rotor: the linear part of `C_i` and, for the cone, `f_max`.
    sets: Vec<(Vec<HalfPlane>, Option<f64>)>,
    /// `D` diagonal, for the cost.
    d: Vec<f64>,
    smoothing: f64,
    /// The last candidate.
    pub x: Vec<f64>,
}

impl Unconstrained {
    pub fn new(vehicle: &TiltRotorVehicle, settings: &TiltSettings) -> Result<Self, TiltError> {
        let n2 = 2 * vehicle.len();
        let lambda = settings.smoothing;
        let d = settings.cost_diagonal(vehicle.len());
        let gamma = vehicle.effectiveness();
        let d_inv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
            n2,
            d.iter().map(|x| 1.0 / x),
        ));
        let s = gamma * &d_inv * gamma.transpose();
        let s_inv = s
            .try_inverse()
            .ok_or(TiltError::RankDeficient { rank: 5 })?;
        let m = &d_inv * gamma.transpose() * s_inv;
        let k = if lambda > 0.0 {
            let k = (DMatrix::identity(n2, n2) - &m * gamma) * &d_inv * lambda;
            (0..n2)
                .map(|r| (0..n2).map(|c| k[(r, c)]).collect())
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
        Ok(Self {
            m: (0..n2)
                .map(|r| core::array::from_fn(|c| m[(r, c)]))
                .collect(),
            k,
            sets,
            d,
            smoothing: lambda,
            x: vec![0.0; n2],
        })
    }

    /// The unconstrained optimum if it lies in `C` (strictly, so rounding cannot put it
    /// outside), with its cost in the program's form `xᵀ D x − 2λ x_prevᵀ x`.
    pub fn solve(&mut self, u: &[f64; 6], previous: &[f64]) -> Option<f64> {
        for (j, row) in self.m.iter().enumerate() {
            let mut v = row[0] * u[0]
                + row[1] * u[1]
                + row[2] * u[2]
                + row[3] * u[3]
                + row[4] * u[4]
                + row[5] * u[5];
            if let Some(k) = self.k.get(j) {
                v += k.iter().zip(previous).map(|(a, b)| a * b).sum::<f64>();
            }
            self.x[j] = v;
        }
        let inside = self.sets.iter().enumerate().all(|(i, (planes, cone))| {
            let f = [self.x[2 * i], self.x[2 * i + 1]];
            planes.iter().all(|(a, b)| a[0] * f[0] + a[1] * f[1] < *b)
                && cone.is_none_or(|fmax| f[0].hypot(f[1]) < fmax)
        });
        inside.then(|| {
            self.x
                .iter()
                .zip(&self.d)
                .zip(previous)
                .map(|((x, d), p)| d * x * x - 2.0 * self.smoothing * p * x)
                .sum()
        })
    }
}
