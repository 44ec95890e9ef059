//! Vehicle model: rotors, the effectiveness matrix `Γ` and its pseudo-inverse (Section 2).

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::error::TiltError;

/// One vectoring rotor.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    /// Position `ℓ_i` of the rotor centre in body axes, m.
    pub position: [f64; 3],
    /// `D^{r_i/b}`: its rows are the rotor axes `x_r`, `y_r`, `z_r` in body coordinates. The
    /// rotor tilts about `x_r`; at zero tilt it thrusts along `z_r`.
    pub orientation: [[f64; 3]; 3],
    /// Spin sign: the reaction torque is `spin · (k_t/k_f) F` (`(−1)^(i+1)` in the regular layout).
    pub spin: f64,
    /// Thrust coefficient, N/(rad/s)².
    pub kf: f64,
    /// Reaction-torque coefficient, N·m/(rad/s)².
    pub kt: f64,
    /// Minimum rotor speed, rad/s.
    pub omega_min: f64,
    /// Maximum rotor speed, rad/s.
    pub omega_max: f64,
    /// Tilt limit `ε_max`, rad, in `[0, π/2)`.
    pub tilt_max: f64,
}

impl Rotor {
    /// The radial rotor frame of the conventions: `x_r` towards the centre (in the body
    /// `xy` plane), `z_r = z_b`, `y_r = z_r × x_r`. `None` for a rotor on the `z` axis.
    pub fn radial_orientation(position: [f64; 3]) -> Option<[[f64; 3]; 3]> {
        let horizontal = Vector3::new(-position[0], -position[1], 0.0);
        let norm = horizontal.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return None;
        }
        let x = horizontal / norm;
        let z = Vector3::z();
        let y = z.cross(&x);
        Some([[x[0], x[1], x[2]], [y[0], y[1], y[2]], [z[0], z[1], z[2]]])
    }

    /// Smallest thrust `k_f ω_min²`, N.
    pub fn thrust_min(&self) -> f64 {
        self.kf * self.omega_min * self.omega_min
    }

    /// Largest thrust `k_f ω_max²`, N.
    pub fn thrust_max(&self) -> f64 {
        self.kf * self.omega_max * self.omega_max
    }

    fn axis(&self, row: usize) -> Vector3<f64> {
        Vector3::from(self.orientation[row])
    }

    fn validate(&self, i: usize) -> Result<(), TiltError> {
        let name = |p: &str| format!("rotors[{i}].{p}");
        if !self.position.iter().all(|x| x.is_finite()) {
            return Err(TiltError::invalid(
                name("position"),
                self.position,
                "finite",
            ));
        }
        let d = Matrix3::from_fn(|r, c| self.orientation[r][c]);
        let (error, det) = (
            (d * d.transpose() - Matrix3::identity()).abs().max(),
            d.determinant(),
        );
        if !(error < 1e-9 && det > 0.0) {
            return Err(TiltError::described(
                name("orientation"),
                format!("a matrix with |D Dᵀ − I| = {error:?}, det {det:?}"),
                "a rotation matrix (orthonormal, det +1)",
            ));
        }
        if self.spin != 1.0 && self.spin != -1.0 {
            return Err(TiltError::invalid(name("spin"), self.spin, "+1 or -1"));
        }
        if !(self.kf.is_finite() && self.kf > 0.0) {
            return Err(TiltError::invalid(name("kf"), self.kf, "finite and > 0"));
        }
        if !(self.kt.is_finite() && self.kt >= 0.0) {
            return Err(TiltError::invalid(name("kt"), self.kt, "finite and >= 0"));
        }
        if !(self.omega_min.is_finite() && self.omega_min >= 0.0) {
            return Err(TiltError::invalid(
                name("omega_min"),
                self.omega_min,
                "finite and >= 0",
            ));
        }
        if !(self.omega_max.is_finite() && self.omega_max > self.omega_min) {
            return Err(TiltError::invalid(
                name("omega_max"),
                self.omega_max,
                "finite and > omega_min",
            ));
        }
        if !(self.tilt_max >= 0.0 && self.tilt_max < core::f64::consts::FRAC_PI_2) {
            return Err(TiltError::invalid(
                name("tilt_max"),
                self.tilt_max,
                "in [0, pi/2)",
            ));
        }
        Ok(())
    }
}

/// A fully actuated multicopter with `n ≥ 2` one-axis vectoring rotors.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltRotorVehicle {
    rotors: Vec<Rotor>,
    gamma: DMatrix<f64>,
    gamma_pinv: DMatrix<f64>,
}

/// Relative size below which a singular value of `Γ` counts as zero.
const RANK_TOLERANCE: f64 = 1e-10;

impl TiltRotorVehicle {
    /// Validates every rotor and checks that `Γ` has rank 6.
    pub fn new(rotors: Vec<Rotor>) -> Result<Self, TiltError> {
        if rotors.len() < 2 {
            return Err(TiltError::described(
                "rotors",
                format!("{} rotors", rotors.len()),
                "at least 2 rotors",
            ));
        }
        for (i, rotor) in rotors.iter().enumerate() {
            rotor.validate(i)?;
        }
        let gamma = effectiveness(&rotors);
        let svd = gamma.clone().svd(true, true);
        let largest = svd.singular_values.max();
        let rank = svd
            .singular_values
            .iter()
            .filter(|&&s| s > RANK_TOLERANCE * largest)
            .count();
        if rank < 6 {
            return Err(TiltError::RankDeficient { rank });
        }
        let gamma_pinv = svd
            .pseudo_inverse(RANK_TOLERANCE * largest)
            .map_err(|e| TiltError::Setup(e.into()))?;
        Ok(Self {
            rotors,
            gamma,
            gamma_pinv,
        })
    }

    /// The regular layout of the conventions: rotor `i` (1-based) at azimuth
    /// `2π(i−1)/n`, radius `arm`, radial frame, spin `(−1)^(i+1)`, identical limits.
    #[allow(clippy::too_many_arguments)]
    pub fn regular(
        n: usize,
        arm: f64,
        kf: f64,
        kt: f64,
        omega_min: f64,
        omega_max: f64,
        tilt_max: f64,
    ) -> Result<Self, TiltError> {
        if !(arm.is_finite() && arm > 0.0) {
            return Err(TiltError::invalid("arm", arm, "finite and > 0"));
        }
        let rotors = (0..n)
            .map(|i| {
                let psi = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
                let position = [arm * psi.cos(), arm * psi.sin(), 0.0];
                Rotor {
                    position,
                    orientation: Rotor::radial_orientation(position).expect("arm > 0"),
                    spin: if i % 2 == 0 { 1.0 } else { -1.0 },
                    kf,
                    kt,
                    omega_min,
                    omega_max,
                    tilt_max,
                }
            })
            .collect();
        Self::new(rotors)
    }

    /// The hexacopter of Section 4 of the tilt paper.
    pub fn nery_bezerra_santos() -> Self {
        Self::regular(
            6,
            0.25,
            2.5e-5,
            5.0e-7,
            100.0,
            500.0,
            core::f64::consts::FRAC_PI_3,
        )
        .expect("the paper's vehicle is valid")
    }

    /// The rotors.
    pub fn rotors(&self) -> &[Rotor] {
        &self.rotors
    }

    /// Number of rotors `n`.
    pub fn len(&self) -> usize {
        self.rotors.len()
    }

    /// Always false: a vehicle has at least two rotors.
    pub fn is_empty(&self) -> bool {
        self.rotors.is_empty()
    }

    /// `Γ` (6 × 2n): `[f; τ] = Γ x`, `x = (f_y1, f_z1, …, f_yn, f_zn)` in rotor axes.
    pub fn effectiveness(&self) -> &DMatrix<f64> {
        &self.gamma
    }

    /// `Γ⁺`, the Moore–Penrose pseudo-inverse (2n × 6).
    pub fn effectiveness_pinv(&self) -> &DMatrix<f64> {
        &self.gamma_pinv
    }

    /// The wrench `Γ x`.
    pub fn wrench(&self, x: &[f64]) -> [f64; 6] {
        core::array::from_fn(|r| (0..x.len()).map(|c| self.gamma[(r, c)] * x[c]).sum())
    }
}

/// Columns of `Γ`, eqs. (1), (2), (7)–(8) reduced to the planar thrust `(f_y, f_z)`:
/// force `a` and torque `ℓ × a + spin (k_t/k_f) a` for each rotor axis `a ∈ {y_r, z_r}`.
fn effectiveness(rotors: &[Rotor]) -> DMatrix<f64> {
    let mut gamma = DMatrix::zeros(6, 2 * rotors.len());
    for (i, rotor) in rotors.iter().enumerate() {
        let arm = Vector3::from(rotor.position);
        let drag = rotor.spin * rotor.kt / rotor.kf;
        for (k, axis) in [rotor.axis(1), rotor.axis(2)].into_iter().enumerate() {
            let torque = arm.cross(&axis) + axis * drag;
            let col = 2 * i + k;
            for r in 0..3 {
                gamma[(r, col)] = axis[r];
                gamma[(r + 3, col)] = torque[r];
            }
        }
    }
    gamma
}
