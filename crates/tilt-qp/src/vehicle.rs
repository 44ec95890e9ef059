//! Vehicle model: rotors, the effectiveness matrix `Γ` and its pseudo-inverse (Section 2).

use nalgebra::{DMatrix, Matrix3, RowVector3, Vector3};

use crate::error::TiltError;

/// Most rotors a vehicle may have: far above any multicopter, and it keeps `Γ` (6 × 2n) and
/// the programs small, so that a rotor count from input never reaches an allocation or a
/// size computation that could overflow.
pub const MAX_ROTORS: usize = 256;

/// Iteration limit of the SVD of `Γ`: a well-posed layout needs a few dozen (six singular
/// values), so this only stops a pathological one from running forever.
pub(crate) const SVD_MAX_ITERATIONS: usize = 1000;

/// Relative size below which a singular value of `Γ` counts as zero.
const RANK_TOLERANCE: f64 = 1e-10;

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
    /// `xy` plane), `z_r = z_b`, `y_r = z_r × x_r`. `None` only for a rotor exactly on the
    /// `z` axis; any finite position off it, huge or subnormal, gives an orthonormal frame (a
    /// non-finite one gives a non-finite frame, which [`TiltRotorVehicle::new`] refuses).
    pub fn radial_orientation(position: [f64; 3]) -> Option<[[f64; 3]; 3]> {
        let [px, py, _] = position;
        if px == 0.0 && py == 0.0 {
            return None;
        }
        // Divided by the larger component first, as `hypot` does, so the norm neither
        // overflows nor underflows.
        let scale = px.abs().max(py.abs());
        let (x, y) = (-px / scale, -py / scale);
        let norm = x.hypot(y);
        let (x, y) = (x / norm, y / norm);
        // y_r = z_b × x_r.
        Some([[x, y, 0.0], [-y, x, 0.0], [0.0, 0.0, 1.0]])
    }

    /// Smallest thrust `k_f ω_min²`, N.
    pub fn thrust_min(&self) -> f64 {
        self.kf * self.omega_min * self.omega_min
    }

    /// Largest thrust `k_f ω_max²`, N.
    pub fn thrust_max(&self) -> f64 {
        self.kf * self.omega_max * self.omega_max
    }

    /// `k_t/k_f`, the reaction torque per newton of thrust, m.
    fn torque_ratio(&self) -> f64 {
        self.kt / self.kf
    }

    /// Checks every value and derived quantity of this rotor alone (what
    /// [`TiltRotorVehicle::new`] checks of each rotor); errors name the bare parameter.
    pub fn check(&self) -> Result<(), TiltError> {
        self.validate_as("")
    }

    fn validate(&self, i: usize) -> Result<(), TiltError> {
        self.validate_as(&format!("rotors[{i}]."))
    }

    fn validate_as(&self, prefix: &str) -> Result<(), TiltError> {
        let name = |p: &str| format!("{prefix}{p}");
        if !self.position.iter().all(|x| x.is_finite()) {
            return Err(TiltError::invalid(
                name("position"),
                self.position,
                "finite",
            ));
        }
        let [x, y, z] = self.orientation;
        let d = Matrix3::from_rows(&[RowVector3::from(x), y.into(), z.into()]);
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
        if !self.torque_ratio().is_finite() {
            return Err(TiltError::invalid(
                name("kt/kf"),
                self.torque_ratio(),
                "finite",
            ));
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
        // 0 <= ω_min < ω_max and k_f > 0: the ω_max quantities bound the ω_min ones.
        let omega_max_squared = self.omega_max * self.omega_max;
        if !omega_max_squared.is_finite() {
            return Err(TiltError::invalid(
                name("omega_max²"),
                omega_max_squared,
                "finite",
            ));
        }
        if !self.thrust_max().is_normal() {
            return Err(TiltError::invalid(
                name("thrust_max (kf omega_max²)"),
                self.thrust_max(),
                "finite, positive and normal",
            ));
        }
        if self.thrust_min() >= self.thrust_max() {
            return Err(TiltError::invalid(
                name("thrust_max (kf omega_max²)"),
                self.thrust_max(),
                "> thrust_min (kf omega_min²)",
            ));
        }
        if !(self.tilt_max >= 0.0 && self.tilt_max < core::f64::consts::FRAC_PI_2) {
            return Err(TiltError::invalid(
                name("tilt_max"),
                self.tilt_max,
                "finite and in [0, pi/2)",
            ));
        }
        Ok(())
    }
}

/// A fully actuated multicopter with `2 ≤ n ≤ MAX_ROTORS` one-axis vectoring rotors.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltRotorVehicle {
    rotors: Vec<Rotor>,
    gamma: DMatrix<f64>,
    gamma_pinv: DMatrix<f64>,
    max_wrench: [f64; 6],
}

fn check_rotor_count(name: &str, n: usize) -> Result<(), TiltError> {
    if (2..=MAX_ROTORS).contains(&n) {
        Ok(())
    } else {
        Err(TiltError::invalid(name, n, "from 2 to MAX_ROTORS = 256"))
    }
}

impl TiltRotorVehicle {
    /// Validates every rotor and the quantities derived from them (`Γ` and the largest
    /// wrench finite), and checks that `Γ` has rank 6.
    pub fn new(rotors: Vec<Rotor>) -> Result<Self, TiltError> {
        check_rotor_count("rotors", rotors.len())?;
        for (i, rotor) in rotors.iter().enumerate() {
            rotor.validate(i)?;
        }
        let gamma = effectiveness(&rotors);
        if let Some((j, column)) = gamma
            .column_iter()
            .enumerate()
            .find(|(_, c)| !c.iter().all(|v| v.is_finite()))
        {
            return Err(TiltError::described(
                format!("effectiveness Γ, column {j} (rotors[{}])", j / 2),
                format!("{:?}", column.as_slice()),
                "finite (position or kt/kf too large)",
            ));
        }
        let max_wrench = largest_wrench(&gamma, &rotors);
        if let Some((r, v)) = max_wrench.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(TiltError::invalid(
                format!("largest wrench |Γ| T_max, component {r}"),
                v,
                "finite (positions or thrusts too large)",
            ));
        }
        let gamma_pinv = pseudo_inverse(&gamma, SVD_MAX_ITERATIONS)?;
        Ok(Self {
            rotors,
            gamma,
            gamma_pinv,
            max_wrench,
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
        check_rotor_count("n", n)?;
        if !(arm.is_finite() && arm > 0.0) {
            return Err(TiltError::invalid("arm", arm, "finite and > 0"));
        }
        let rotors = (0..n)
            .map(|i| {
                let psi = 2.0 * core::f64::consts::PI * i as f64 / n as f64;
                let position = [arm * psi.cos(), arm * psi.sin(), 0.0];
                let orientation = Rotor::radial_orientation(position).ok_or_else(|| {
                    TiltError::invalid("arm", arm, "large enough to keep rotors off the z axis")
                })?;
                Ok(Rotor {
                    position,
                    orientation,
                    spin: if i % 2 == 0 { 1.0 } else { -1.0 },
                    kf,
                    kt,
                    omega_min,
                    omega_max,
                    tilt_max,
                })
            })
            .collect::<Result<_, TiltError>>()?;
        Self::new(rotors)
    }

    /// The hexacopter of Section 4 of the tilt paper.
    pub fn nery_bezerra_santos() -> Result<Self, TiltError> {
        Self::regular(
            6,
            0.25,
            2.5e-5,
            5.0e-7,
            100.0,
            500.0,
            core::f64::consts::FRAC_PI_3,
        )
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

    /// The wrench `Γ x`; all NaN unless `x` has `2n` entries.
    pub fn wrench(&self, x: &[f64]) -> [f64; 6] {
        if x.len() != self.gamma.ncols() {
            return [f64::NAN; 6];
        }
        let mut u = [0.0; 6];
        for (column, xj) in self.gamma.column_iter().zip(x) {
            for (ui, g) in u.iter_mut().zip(column.iter()) {
                *ui += g * xj;
            }
        }
        u
    }

    /// Per component, a bound on the wrench any thrust vector within the rotors' limits
    /// produces: `|Γ| T_max`.
    pub fn max_wrench(&self) -> &[f64; 6] {
        &self.max_wrench
    }
}

/// Columns of `Γ`, eqs. (1), (2), (7)–(8) reduced to the planar thrust `(f_y, f_z)`:
/// force `a` and torque `ℓ × a + spin (k_t/k_f) a` for each rotor axis `a ∈ {y_r, z_r}`.
fn effectiveness(rotors: &[Rotor]) -> DMatrix<f64> {
    let entries = rotors.iter().flat_map(|rotor| {
        let arm = Vector3::from(rotor.position);
        let drag = rotor.spin * rotor.torque_ratio();
        let [_, y, z] = rotor.orientation;
        [y, z].into_iter().flat_map(move |axis| {
            let a = Vector3::from(axis);
            let torque = arm.cross(&a) + a * drag;
            [a.x, a.y, a.z, torque.x, torque.y, torque.z]
        })
    });
    DMatrix::from_iterator(6, 2 * rotors.len(), entries)
}

/// `|Γ| t` with `t` each variable's largest magnitude `T_max` of its rotor.
fn largest_wrench(gamma: &DMatrix<f64>, rotors: &[Rotor]) -> [f64; 6] {
    let limits = rotors.iter().flat_map(|r| [r.thrust_max(); 2]);
    let mut reach = [0.0; 6];
    for (column, t) in gamma.column_iter().zip(limits) {
        for (slot, g) in reach.iter_mut().zip(column.iter()) {
            *slot += g.abs() * t;
        }
    }
    reach
}

/// `Γ⁺` by a bounded SVD, once `Γ` is known to have rank 6.
fn pseudo_inverse(gamma: &DMatrix<f64>, max_iterations: usize) -> Result<DMatrix<f64>, TiltError> {
    let svd = gamma
        .clone()
        .try_svd(true, true, f64::EPSILON, max_iterations)
        .ok_or(TiltError::SvdNotConverged {
            iterations: max_iterations,
        })?;
    let largest = svd.singular_values.max();
    let rank = svd
        .singular_values
        .iter()
        .filter(|&&s| s > RANK_TOLERANCE * largest)
        .count();
    if rank < 6 {
        return Err(TiltError::RankDeficient { rank });
    }
    svd.pseudo_inverse(RANK_TOLERANCE * largest)
        .map_err(|e| TiltError::Setup(e.into()))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn an_svd_that_does_not_converge_is_an_error() {
        let gamma = TiltRotorVehicle::nery_bezerra_santos().unwrap().gamma;
        assert_eq!(
            pseudo_inverse(&gamma, 1),
            Err(TiltError::SvdNotConverged { iterations: 1 })
        );
        assert!(pseudo_inverse(&gamma, SVD_MAX_ITERATIONS).is_ok());
    }
}
