//! Allocator settings, kept apart from the data and the solver (builder style).

use clarabel::solver::{DefaultSettings, DefaultSettingsBuilder};

use crate::error::TiltError;
use crate::sets::{chords_hold_upright, ThrustSet};
use crate::vehicle::TiltRotorVehicle;

/// Most chords of a polytope set: far more than any accuracy needs, and it bounds the
/// program's size.
const MAX_FACETS: usize = 1024;

/// Everything an allocator can be told; `TiltSettings::default()` is the paper's set-up with
/// the exact cone.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltSettings {
    /// The convex thrust set.
    pub thrust_set: ThrustSet,
    /// Per-rotor weights `w_i` of the cost `Σ w_i |f_i|²` (empty: all 1).
    pub rotor_weights: Vec<f64>,
    /// `λ` of the term `λ |x − x_prev|²` pulling towards the previous solution (0: off).
    pub smoothing: f64,
    /// Wrench weights `W` of the fallback `|W (Γ x − u)|²`, `[f_x, f_y, f_z, τ_x, τ_y, τ_z]`.
    /// Default: torques 10× forces, so attitude is kept before translation.
    pub wrench_weights: [f64; 6],
    /// `ρ` of the fallback's `ρ Σ w_i |f_i|²`, which keeps it strictly convex.
    pub regularization: f64,
    /// Interior-point iteration limit.
    pub max_iter: u32,
    /// Absolute and relative duality-gap tolerance and feasibility tolerance.
    pub tolerance: f64,
    /// Time limit per solve, s (`inf`: none).
    pub time_limit: f64,
    /// Try the closed-form optimum without the set constraint first; when it lies in `C` it
    /// is Problem 2's optimum and no program is solved.
    pub shortcut: bool,
    /// Clarabel's iterative refinement of each KKT solve. Off by default: on these small,
    /// regularised systems it leaves the iteration count and the accuracy the tests demand
    /// unchanged and costs about a third of the solve time (BENCHMARKS.md).
    pub refinement: bool,
    /// Solve the programs with the dense dual active-set method, warm-started from the last
    /// call: the polytope's directly, the cone's (Problem 2 and the fallback) by tangents of
    /// an outer polytope moved as in sequential quadratic programming; Clarabel only when
    /// it fails.
    /// False: Clarabel alone.
    pub active_set: bool,
}

impl Default for TiltSettings {
    fn default() -> Self {
        Self {
            thrust_set: ThrustSet::Soc,
            rotor_weights: Vec::new(),
            smoothing: 0.0,
            wrench_weights: [1.0, 1.0, 1.0, 10.0, 10.0, 10.0],
            regularization: 1e-6,
            max_iter: 100,
            tolerance: 1e-8,
            time_limit: f64::INFINITY,
            shortcut: true,
            refinement: false,
            active_set: true,
        }
    }
}

impl TiltSettings {
    /// Sets the thrust set.
    pub fn with_thrust_set(mut self, set: ThrustSet) -> Self {
        self.thrust_set = set;
        self
    }
    /// Sets the per-rotor cost weights.
    pub fn with_rotor_weights(mut self, weights: Vec<f64>) -> Self {
        self.rotor_weights = weights;
        self
    }
    /// Sets `λ`.
    pub fn with_smoothing(mut self, smoothing: f64) -> Self {
        self.smoothing = smoothing;
        self
    }
    /// Sets `W`.
    pub fn with_wrench_weights(mut self, weights: [f64; 6]) -> Self {
        self.wrench_weights = weights;
        self
    }

    pub(crate) fn rotor_weight(&self, i: usize) -> f64 {
        self.rotor_weights.get(i).copied().unwrap_or(1.0)
    }

    /// `D = diag(w_i + λ)` over the `2n` variables: the cost is `xᵀ D x − 2λ x_prevᵀ x`
    /// plus a constant.
    pub(crate) fn cost_diagonal(&self, n: usize) -> Vec<f64> {
        (0..2 * n)
            .map(|j| self.rotor_weight(j / 2) + self.smoothing)
            .collect()
    }

    /// Checks every value against `vehicle`; each error names the value. Building an
    /// allocator also refuses programs whose objective could overflow over `C`.
    pub fn validate(&self, vehicle: &TiltRotorVehicle) -> Result<(), TiltError> {
        let n = vehicle.len();
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if let ThrustSet::Polytope { facets } = self.thrust_set {
            if !(1..=MAX_FACETS).contains(&facets) {
                return Err(TiltError::invalid(
                    "facets",
                    facets,
                    "an integer in [1, 1024]",
                ));
            }
            // The allocators start from the upright thrust.
            if !vehicle
                .rotors()
                .iter()
                .all(|r| chords_hold_upright(r, facets))
            {
                return Err(TiltError::invalid(
                    "facets",
                    facets,
                    "enough for every C_i to hold the upright thrust (0, kf omega_min²) strictly",
                ));
            }
        }
        if !(self.rotor_weights.is_empty() || self.rotor_weights.len() == n) {
            return Err(TiltError::described(
                "rotor_weights",
                format!("{} weights for {n} rotors", self.rotor_weights.len()),
                "one weight per rotor, or none",
            ));
        }
        if let Some((i, &w)) = self
            .rotor_weights
            .iter()
            .enumerate()
            .find(|(_, &w)| !positive(w))
        {
            return Err(TiltError::invalid(
                format!("rotor_weights[{i}]"),
                w,
                "finite and > 0",
            ));
        }
        if !(self.smoothing.is_finite() && self.smoothing >= 0.0) {
            return Err(TiltError::invalid(
                "smoothing",
                self.smoothing,
                "finite and >= 0",
            ));
        }
        if let Some((k, &w)) = self
            .wrench_weights
            .iter()
            .enumerate()
            .find(|(_, &w)| !(w > 0.0 && (w * w).is_normal()))
        {
            // The fallback weighs by W²: a square that overflows or underflows would
            // drop or swamp the command.
            return Err(TiltError::invalid(
                format!("wrench_weights[{k}]"),
                w,
                "> 0 with a finite, normal square (about 1.5e-154 to 1.3e154)",
            ));
        }
        if !positive(self.regularization) {
            return Err(TiltError::invalid(
                "regularization",
                self.regularization,
                "finite and > 0",
            ));
        }
        if self.max_iter == 0 {
            return Err(TiltError::invalid("max_iter", self.max_iter, ">= 1"));
        }
        if !(positive(self.tolerance) && self.tolerance < 1.0) {
            return Err(TiltError::invalid("tolerance", self.tolerance, "in (0, 1)"));
        }
        if self.time_limit.is_nan() || self.time_limit <= 0.0 {
            return Err(TiltError::invalid(
                "time_limit",
                self.time_limit,
                "> 0 (inf for none)",
            ));
        }
        Ok(())
    }

    /// Clarabel's settings: presolve off so that `b` and `q` can be updated in place;
    /// refinement as asked.
    pub(crate) fn clarabel(&self) -> Result<DefaultSettings<f64>, TiltError> {
        DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .iterative_refinement_enable(self.refinement)
            .max_iter(self.max_iter)
            .time_limit(self.time_limit)
            .tol_gap_abs(self.tolerance)
            .tol_gap_rel(self.tolerance)
            .tol_feas(self.tolerance)
            .build()
            .map_err(|e| TiltError::Setup(format!("Clarabel settings: {e}")))
    }
}
