//! What the active-set tests against Clarabel share (`tests/active_set.rs` for the polytope,
//! `tests/cone_cuts.rs` for the cone): reproducible draws, thrusts inside `C`, the cost
//! comparison and the check that a solved command is reproduced.
// Each test file uses its own part.
#![allow(dead_code)]

use tilt_qp::{TiltAllocation, TiltRotorVehicle};

/// xorshift64*: reproducible draws without a dependency.
pub struct Draws(pub u64);

impl Draws {
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A thrust vector inside every rotor's set, from draws in [0, 1]: a tilt within the wedge
/// and a magnitude between the floor and `cap` times the rotor's `T_max` (1 for the cone,
/// `cos(ε_max / facets)` for a polytope of `facets` chords).
pub fn inside(
    vehicle: &TiltRotorVehicle,
    draws: &[[f64; 2]],
    cap: impl Fn(f64) -> f64,
) -> Vec<f64> {
    vehicle
        .rotors()
        .iter()
        .zip(draws)
        .flat_map(|(r, &[a, b])| {
            let tilt = (2.0 * a - 1.0) * r.tilt_max;
            let f_lo = r.thrust_min() / tilt.cos();
            let f_hi = r.thrust_max() * cap(r.tilt_max);
            let f = f_lo + b * (f_hi - f_lo).max(0.0);
            [-f * tilt.sin(), f * tilt.cos()]
        })
        .collect()
}

/// `|a − b|` relative to `scale`, the magnitude of the terms the costs sum (with smoothing
/// Problem 2's cost `xᵀ D x − 2λ x_prevᵀ x` nearly cancels, so `|cost|` alone is no scale).
pub fn relative(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(scale).max(f64::MIN_POSITIVE)
}

/// A solved result reproduces `u` to 1e-7 of its largest component.
pub fn assert_reproduces(r: &TiltAllocation, u: &[f64; 6], what: &str) {
    let scale = u.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    assert!(
        r.achieved
            .iter()
            .zip(u)
            .all(|(p, q)| (p - q).abs() <= 1e-7 * scale),
        "{what}: produced {:?}",
        r.achieved
    );
}
