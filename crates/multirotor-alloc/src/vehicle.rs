use wca_core::Hexacopter;

use crate::error::MultirotorError;
use crate::rank::prioritized_inverse;

/// The most rotors a [`Multirotor`] can have (an octocopter, a coaxial X8 and 16-rotor
/// layouts fit); storage is fixed-size so the allocators never allocate.
pub const MAX_ROTORS: usize = 16;

/// Bounds on every entry of `A`, on the actuator bounds and on `|a_ij| · |u_j|`: with them no
/// intermediate of the laws over- or underflows (as `Hexacopter`'s checks).
const SAFE_MIN: f64 = 1e-150;
const SAFE_MAX: f64 = 1e150;

/// A multirotor with `n` fixed rotors: `v = [T, L, M, N] = A u`, `lower ≤ u ≤ upper`.
///
/// `A` (the effectiveness, rows `T, L, M, N`) is `4 × n`; `u` is whatever the columns of `A`
/// are per unit of (usually squared rotor speed, `squared_speeds`). Immutable: a fault is a
/// new vehicle ([`Multirotor::with_effectiveness`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Multirotor {
    n: usize,
    effectiveness: [[f64; MAX_ROTORS]; 4],
    lower: [f64; MAX_ROTORS],
    upper: [f64; MAX_ROTORS],
    squared_speeds: bool,
    /// Per axis, `Σ_j |a_ij| max(|lower_j|, |upper_j|)`: the scale of the flags' tolerance.
    reach: [f64; 4],
    lost: [bool; 4],
    /// The planar hexacopter this vehicle is exactly (`from_hexacopter`), so WCA and CCA can
    /// take it.
    hexacopter: Option<Hexacopter>,
}

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<(), MultirotorError> {
    if expected == got {
        Ok(())
    } else {
        Err(MultirotorError::LengthMismatch {
            name,
            expected,
            got,
        })
    }
}

fn check_magnitude(name: &'static str, index: usize, value: f64) -> Result<(), MultirotorError> {
    if !value.is_finite() {
        return Err(MultirotorError::invalid(name, Some(index), value, "finite"));
    }
    let a = value.abs();
    if a == 0.0 || (SAFE_MIN..=SAFE_MAX).contains(&a) {
        Ok(())
    } else {
        Err(MultirotorError::invalid(
            name,
            Some(index),
            value,
            "0 or of magnitude within [1e-150, 1e150]",
        ))
    }
}

pub(crate) fn check_rotor_count(n: usize) -> Result<(), MultirotorError> {
    if (4..=MAX_ROTORS).contains(&n) {
        Ok(())
    } else {
        Err(MultirotorError::RotorCount { n })
    }
}

impl Multirotor {
    /// Validates and builds a vehicle from its effectiveness rows `[T, L, M, N]` (each of
    /// length `n`, `4 ≤ n ≤ MAX_ROTORS`) and bounds on `u` (length `n`).
    ///
    /// Every entry finite and `0` or of magnitude in `[1e-150, 1e150]`, `lower ≤ upper`, and
    /// `|a_ij| max(|lower_j|, |upper_j|) ≤ 1e150`. `u` is taken as generic (no `omega`).
    pub fn new(
        effectiveness: [&[f64]; 4],
        lower: &[f64],
        upper: &[f64],
    ) -> Result<Self, MultirotorError> {
        Self::from_parts(effectiveness, lower, upper, false)
    }

    /// As [`Multirotor::new`], stating whether `u` is squared rotor speed (`ω = √u`; then
    /// `lower` must be ≥ 0).
    pub fn from_parts(
        effectiveness: [&[f64]; 4],
        lower: &[f64],
        upper: &[f64],
        squared_speeds: bool,
    ) -> Result<Self, MultirotorError> {
        let n = effectiveness[0].len();
        check_rotor_count(n)?;
        let mut a = [[0.0; MAX_ROTORS]; 4];
        for (row, given) in a.iter_mut().zip(effectiveness) {
            check_len("effectiveness row", n, given.len())?;
            for (j, (slot, &x)) in row.iter_mut().zip(given).enumerate() {
                check_magnitude("effectiveness", j, x)?;
                *slot = x;
            }
        }
        check_len("lower", n, lower.len())?;
        check_len("upper", n, upper.len())?;
        let mut lo = [0.0; MAX_ROTORS];
        let mut hi = [0.0; MAX_ROTORS];
        for (j, (((l, h), &x), &y)) in lo.iter_mut().zip(&mut hi).zip(lower).zip(upper).enumerate()
        {
            check_magnitude("lower", j, x)?;
            check_magnitude("upper", j, y)?;
            if x > y {
                return Err(MultirotorError::invalid(
                    "upper",
                    Some(j),
                    y,
                    "at least lower at the same index",
                ));
            }
            if squared_speeds && x < 0.0 {
                return Err(MultirotorError::invalid(
                    "lower",
                    Some(j),
                    x,
                    "≥ 0 when u is squared rotor speed",
                ));
            }
            *l = x;
            *h = y;
        }
        Self::finish(n, a, lo, hi, squared_speeds)
    }

    fn finish(
        n: usize,
        effectiveness: [[f64; MAX_ROTORS]; 4],
        lower: [f64; MAX_ROTORS],
        upper: [f64; MAX_ROTORS],
        squared_speeds: bool,
    ) -> Result<Self, MultirotorError> {
        let mut reach = [0.0; 4];
        for (r, row) in reach.iter_mut().zip(&effectiveness) {
            for (j, ((a, l), h)) in row.iter().zip(&lower).zip(&upper).take(n).enumerate() {
                let term = a.abs() * l.abs().max(h.abs());
                if term > SAFE_MAX {
                    return Err(MultirotorError::invalid(
                        "effectiveness",
                        Some(j),
                        *a,
                        "such that |a| max(|lower|, |upper|) ≤ 1e150",
                    ));
                }
                *r += term;
            }
        }
        let mut veh = Self {
            n,
            effectiveness,
            lower,
            upper,
            squared_speeds,
            reach,
            lost: [false; 4],
            hexacopter: None,
        };
        veh.lost = prioritized_inverse(&veh).lost;
        Ok(veh)
    }

    /// A vehicle from its rotors: thrust `k_f ω²` along `−z_b` at `positions[i]` (FRD, m),
    /// reaction torque `spins[i] k_m ω²` about `z_b` (`+1`: the propeller turns
    /// counter-clockwise seen from above), `u = ω² ∈ [ω_min², ω_max²]`. Column `i` of `A`
    /// is `k_f [1, −y_i, x_i, s_i k_m/k_f]` (conventions, "General multirotor").
    pub fn from_rotors(
        positions: &[[f64; 3]],
        spins: &[f64],
        kf: f64,
        km: f64,
        omega_min: f64,
        omega_max: f64,
    ) -> Result<Self, MultirotorError> {
        let n = positions.len();
        check_rotor_count(n)?;
        check_len("spins", n, spins.len())?;
        for (name, value) in [("kf", kf), ("km", km), ("omega_max", omega_max)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(MultirotorError::invalid(
                    name,
                    None,
                    value,
                    "finite and > 0",
                ));
            }
        }
        if !(omega_min.is_finite() && omega_min >= 0.0 && omega_min < omega_max) {
            return Err(MultirotorError::invalid(
                "omega_min",
                None,
                omega_min,
                "finite, ≥ 0 and below omega_max",
            ));
        }
        let mut a = [[0.0; MAX_ROTORS]; 4];
        for (j, (p, &s)) in positions.iter().zip(spins).enumerate() {
            if s != 1.0 && s != -1.0 {
                return Err(MultirotorError::invalid("spins", Some(j), s, "+1 or -1"));
            }
            for (k, &x) in p.iter().enumerate() {
                if !x.is_finite() {
                    return Err(MultirotorError::invalid(
                        "positions",
                        Some(3 * j + k),
                        x,
                        "finite",
                    ));
                }
            }
            let column = [kf, -kf * p[1], kf * p[0], s * km];
            for (row, c) in a.iter_mut().zip(column) {
                if let Some(slot) = row.get_mut(j) {
                    *slot = c;
                }
            }
        }
        let rows = a.each_ref().map(|r| r.get(..n).unwrap_or(&[]));
        let lo = [omega_min * omega_min; MAX_ROTORS];
        let hi = [omega_max * omega_max; MAX_ROTORS];
        Self::from_parts(
            rows,
            lo.get(..n).unwrap_or(&[]),
            hi.get(..n).unwrap_or(&[]),
            true,
        )
    }

    /// The planar hexacopter of the WCA paper: `A` its allocation matrix (eq. 6), `u = Ω`
    /// within `[ω_min², ω_max²]`.
    pub fn from_hexacopter(hexa: &Hexacopter) -> Self {
        let matrix = hexa.allocation_matrix();
        let (lo, hi) = hexa.omega_sq_bounds();
        let mut a = [[0.0; MAX_ROTORS]; 4];
        for (row, given) in a.iter_mut().zip(&matrix) {
            for (slot, &x) in row.iter_mut().zip(given) {
                *slot = x;
            }
        }
        let mut lower = [0.0; MAX_ROTORS];
        let mut upper = [0.0; MAX_ROTORS];
        for (l, h) in lower.iter_mut().zip(&mut upper).take(6) {
            *l = lo;
            *h = hi;
        }
        // A validated Hexacopter keeps every entry and product within the safe range.
        let mut veh = Self::finish(6, a, lower, upper, true).unwrap_or_else(|_| Self::degenerate());
        veh.hexacopter = Some(*hexa);
        veh
    }

    /// Never reached (`from_hexacopter` of a validated hexacopter cannot fail); a vehicle
    /// with nothing to allocate rather than a panic.
    fn degenerate() -> Self {
        Self {
            n: 4,
            effectiveness: [[0.0; MAX_ROTORS]; 4],
            lower: [0.0; MAX_ROTORS],
            upper: [0.0; MAX_ROTORS],
            squared_speeds: false,
            reach: [0.0; 4],
            lost: [true; 4],
            hexacopter: None,
        }
    }

    /// The same vehicle with column `j` of `A` scaled by `eta[j] ∈ [0, 1]` (`0`: rotor `j`
    /// failed, `1`: healthy); bounds unchanged. It is still [`Multirotor::hexacopter`]'s only
    /// when every `eta` is 1.
    pub fn with_effectiveness(&self, eta: &[f64]) -> Result<Self, MultirotorError> {
        check_len("eta", self.n, eta.len())?;
        let mut a = self.effectiveness;
        for (j, &e) in eta.iter().enumerate() {
            if !(0.0..=1.0).contains(&e) {
                return Err(MultirotorError::invalid("eta", Some(j), e, "within [0, 1]"));
            }
            for row in a.iter_mut() {
                if let Some(x) = row.get_mut(j) {
                    // Keep entries out of the subnormal range: below 1e-150 is a failed rotor.
                    let scaled = *x * e;
                    *x = if scaled.abs() < SAFE_MIN { 0.0 } else { scaled };
                }
            }
        }
        let mut veh = Self::finish(self.n, a, self.lower, self.upper, self.squared_speeds)?;
        if eta.iter().all(|&e| e == 1.0) {
            veh.hexacopter = self.hexacopter;
        }
        Ok(veh)
    }

    /// The planar hexacopter this vehicle was made from by [`Multirotor::from_hexacopter`]
    /// (and not faulted since), for the hexacopter's own allocators (`Wca`, `Cca`); `None`
    /// for every other vehicle, even one with the same `A` and bounds.
    pub const fn hexacopter(&self) -> Option<&Hexacopter> {
        self.hexacopter.as_ref()
    }

    /// Number of rotors.
    pub const fn n(&self) -> usize {
        self.n
    }
    /// Row `i` (`0..4` = T, L, M, N) of `A`, length `n`.
    pub fn row(&self, i: usize) -> &[f64] {
        self.effectiveness
            .get(i)
            .and_then(|r| r.get(..self.n))
            .unwrap_or(&[])
    }
    /// `A` padded to `MAX_ROTORS` columns with zeros.
    pub const fn effectiveness(&self) -> &[[f64; MAX_ROTORS]; 4] {
        &self.effectiveness
    }
    /// Lower bounds on `u`, length `n`.
    pub fn lower(&self) -> &[f64] {
        self.lower.get(..self.n).unwrap_or(&[])
    }
    /// Upper bounds on `u`, length `n`.
    pub fn upper(&self) -> &[f64] {
        self.upper.get(..self.n).unwrap_or(&[])
    }
    /// Whether `u` is squared rotor speed (so `ω = √u` is meaningful).
    pub const fn squared_speeds(&self) -> bool {
        self.squared_speeds
    }
    /// Per axis `T, L, M, N`: `Σ_j |a_ij| max(|lower_j|, |upper_j|)`, an upper bound of what
    /// the axis can reach; the scale of [`FLAG_TOLERANCE`](crate::FLAG_TOLERANCE).
    pub const fn reach(&self) -> [f64; 4] {
        self.reach
    }
    /// Which of `T, L, M, N` this `A` cannot produce independently of the axes before it
    /// (priority `T > L > M > N`), by the rank test of [`crate::prioritized_inverse`].
    pub const fn lost_axes(&self) -> [bool; 4] {
        self.lost
    }

    /// `A u` for `u` of length `n` (entries past `n` ignored; missing ones taken as 0).
    pub fn wrench(&self, u: &[f64]) -> [f64; 4] {
        self.effectiveness.map(|row| {
            row.iter()
                .zip(u)
                .take(self.n)
                .map(|(a, x)| a * x)
                .sum::<f64>()
        })
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn from_hexacopter_keeps_the_matrix_and_bounds() {
        let hexa = Hexacopter::ducard_hua_2023();
        let veh = Multirotor::from_hexacopter(&hexa);
        let a = hexa.allocation_matrix();
        assert_eq!(veh.n(), 6);
        for (i, row) in a.iter().enumerate() {
            assert_eq!(veh.row(i), &row[..]);
        }
        let (lo, hi) = hexa.omega_sq_bounds();
        assert!(veh.lower().iter().all(|&x| x == lo));
        assert!(veh.upper().iter().all(|&x| x == hi));
        assert_eq!(veh.lost_axes(), [false; 4]);
        assert_eq!(veh.hexacopter(), Some(&hexa));
        let healthy = veh.with_effectiveness(&[1.0; 6]).unwrap();
        assert_eq!(healthy.hexacopter(), Some(&hexa));
        let faulted = veh
            .with_effectiveness(&[1.0, 1.0, 0.5, 1.0, 1.0, 1.0])
            .unwrap();
        assert_eq!(faulted.hexacopter(), None);
        let rows = a.each_ref().map(|r| &r[..]);
        let same = Multirotor::from_parts(rows, veh.lower(), veh.upper(), true).unwrap();
        assert_eq!(same.hexacopter(), None);
        assert_ne!(same, veh);
    }

    #[test]
    fn bad_inputs_name_the_parameter() {
        let row = [1.0; 4];
        let rows = [&row[..], &row[..], &row[..], &row[..]];
        let err = Multirotor::new(rows, &[0.0, 0.0, 2.0, 0.0], &[1.0; 4]).unwrap_err();
        assert!(err.to_string().contains("upper[2]"), "{err}");
        let err = Multirotor::new(rows, &[0.0; 4], &[1.0, f64::NAN, 1.0, 1.0]).unwrap_err();
        assert!(err.to_string().contains("upper[1]"), "{err}");
        let three = [1.0; 3];
        let err = Multirotor::new([&three[..]; 4], &[0.0; 3], &[1.0; 3]).unwrap_err();
        assert_eq!(err, MultirotorError::RotorCount { n: 3 });
        let veh = Multirotor::new(rows, &[0.0; 4], &[1.0; 4]).unwrap();
        let err = veh.with_effectiveness(&[1.0, 1.5, 1.0, 1.0]).unwrap_err();
        assert!(err.to_string().contains("eta[1]"), "{err}");
    }
}
