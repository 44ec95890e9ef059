//! The allocators, one type per method behind [`TiltAllocate`].

use clarabel::solver::SolverStatus;

use crate::error::TiltError;
use crate::problem::{ExactProblem, Outcome, RelaxedProblem};
use crate::sets::{clip, speed_and_tilt, upright, violations};
use crate::settings::TiltSettings;
use crate::shortcut::Unconstrained;
use crate::vehicle::TiltRotorVehicle;

/// How an allocation ended. Never a panic: a failed solve is a status and the speeds and
/// angles still respect every bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TiltStatus {
    /// The command is produced (to the solver's tolerance) within every bound.
    Solved,
    /// The command cannot be produced within the bounds; the closest wrench (in the
    /// fallback's weighted sense, or by clipping for the pseudo-inverse) is produced.
    Saturated,
    /// The solver hit its iteration limit.
    MaxIterations,
    /// The solver hit its time limit.
    MaxTime,
    /// The solver stopped on a numerical error or made no progress.
    NumericalError,
}

impl TiltStatus {
    /// `"solved"`, `"saturated"`, `"max_iterations"`, `"max_time"` or `"numerical_error"`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Solved => "solved",
            Self::Saturated => "saturated",
            Self::MaxIterations => "max_iterations",
            Self::MaxTime => "max_time",
            Self::NumericalError => "numerical_error",
        }
    }

    fn failure(status: SolverStatus) -> Self {
        match status {
            SolverStatus::MaxIterations => Self::MaxIterations,
            SolverStatus::MaxTime => Self::MaxTime,
            _ => Self::NumericalError,
        }
    }
}

fn solved(status: SolverStatus) -> bool {
    matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved)
}

fn infeasible(status: SolverStatus) -> bool {
    matches!(
        status,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible
    )
}

/// One allocation for an `n`-rotor vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct TiltAllocation {
    /// Rotor speed commands `ω_i`, rad/s, within `[ω_min, ω_max]`.
    pub omega: Vec<f64>,
    /// Tilt commands `ε_i`, rad, within `[−ε_max, ε_max]`.
    pub tilt: Vec<f64>,
    /// Planar thrust `(f_y, f_z)` per rotor in rotor axes, N, from `omega` and `tilt`.
    pub thrust: Vec<[f64; 2]>,
    /// The wrench `[f; τ] = Γ x` these commands produce.
    pub achieved: [f64; 6],
    /// How the allocation ended.
    pub status: TiltStatus,
    /// The objective value of the last program solved (0 for the pseudo-inverse).
    pub cost: f64,
    /// Interior-point iterations, all solves together.
    pub iterations: u32,
    /// Speed and tilt bounds the method's raw output violated before the final clip
    /// (0 for the optimisation methods up to the solver tolerance).
    pub violations: u32,
}

impl TiltAllocation {
    /// An empty result for `n` rotors, to be filled by [`TiltAllocate::allocate_into`].
    pub fn new(n: usize) -> Self {
        Self {
            omega: vec![0.0; n],
            tilt: vec![0.0; n],
            thrust: vec![[0.0; 2]; n],
            achieved: [0.0; 6],
            status: TiltStatus::Solved,
            cost: 0.0,
            iterations: 0,
            violations: 0,
        }
    }

    /// Fills speeds, tilts, thrusts, wrench and violations from the raw thrust vector `x`.
    fn finish(&mut self, vehicle: &TiltRotorVehicle, x: &[f64]) {
        self.violations = 0;
        for (i, rotor) in vehicle.rotors().iter().enumerate() {
            let (omega, tilt) = speed_and_tilt(rotor, [x[2 * i], x[2 * i + 1]]);
            self.violations += violations(rotor, omega, tilt);
            (self.omega[i], self.tilt[i], self.thrust[i]) = clip(rotor, omega, tilt);
        }
        self.achieved = vehicle.wrench(self.thrust.as_flattened());
    }
}

fn check_finite(u: &[f64; 6]) -> Result<(), TiltError> {
    check_wrenches(core::slice::from_ref(u))
}

/// Checks that every wrench of a batch is finite, naming the first bad row and component;
/// run before the first solve, so a bad batch leaves an allocator's state as it was.
pub fn check_wrenches(wrenches: &[[f64; 6]]) -> Result<(), TiltError> {
    let bad = wrenches.iter().enumerate().find_map(|(row, u)| {
        u.iter()
            .position(|x| !x.is_finite())
            .map(|component| (row, component))
    });
    match bad {
        Some((row, component)) => Err(TiltError::NonFiniteInput { row, component }),
        None => Ok(()),
    }
}

/// A vectoring-rotor allocation method: `u = [f_x, f_y, f_z, τ_x, τ_y, τ_z]` in, rotor
/// speeds and tilts out.
pub trait TiltAllocate {
    /// The vehicle allocated for.
    fn vehicle(&self) -> &TiltRotorVehicle;

    /// Allocates `u` into `out` (sized for this vehicle by [`TiltAllocation::new`]),
    /// reusing its buffers.
    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError>;

    /// Allocates `u`.
    fn allocate(&mut self, u: &[f64; 6]) -> Result<TiltAllocation, TiltError> {
        let mut out = TiltAllocation::new(self.vehicle().len());
        self.allocate_into(u, &mut out)?;
        Ok(out)
    }
}

/// The proposed allocator: Problem 2 of Nery, Bezerra & Santos on the convex set `C`, with
/// the bounded fallback for commands outside it.
#[derive(Debug)]
pub struct TiltAllocator {
    vehicle: TiltRotorVehicle,
    settings: TiltSettings,
    exact: ExactProblem,
    fallback: RelaxedProblem,
    unconstrained: Option<Unconstrained>,
    previous: Vec<f64>,
}

/// The thrust vector every rotor can hold: upright at its least thrust.
fn start(vehicle: &TiltRotorVehicle) -> Vec<f64> {
    vehicle.rotors().iter().flat_map(upright).collect()
}

impl TiltAllocator {
    /// Builds both programs once; every command after that only updates their data.
    pub fn new(vehicle: TiltRotorVehicle, settings: TiltSettings) -> Result<Self, TiltError> {
        settings.validate(&vehicle)?;
        Ok(Self {
            exact: ExactProblem::new(&vehicle, &settings)?,
            fallback: RelaxedProblem::new(&vehicle, &settings)?,
            unconstrained: if settings.shortcut {
                Some(Unconstrained::new(&vehicle, &settings)?)
            } else {
                None
            },
            previous: start(&vehicle),
            vehicle,
            settings,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &TiltSettings {
        &self.settings
    }
}

/// Copies a solved `x` into `store`, or keeps `store` when the solver returned non-finite values.
fn accept(store: &mut [f64], outcome: &Outcome<'_>) {
    if outcome.x.iter().all(|v| v.is_finite()) {
        store.copy_from_slice(outcome.x);
    }
}

impl TiltAllocate for TiltAllocator {
    fn vehicle(&self) -> &TiltRotorVehicle {
        &self.vehicle
    }

    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError> {
        check_finite(u)?;
        if let Some(shortcut) = self.unconstrained.as_mut() {
            if let Some(cost) = shortcut.solve(u, &self.previous) {
                self.previous.copy_from_slice(&shortcut.x);
                out.finish(&self.vehicle, &self.previous);
                (out.status, out.cost, out.iterations) = (TiltStatus::Solved, cost, 0);
                return Ok(());
            }
        }
        let exact = self.exact.solve(u, &self.previous);
        out.iterations = exact.iterations;
        out.cost = exact.cost;
        if solved(exact.status) {
            accept(&mut self.previous, &exact);
            out.finish(&self.vehicle, &self.previous);
            out.status = TiltStatus::Solved;
            return Ok(());
        }
        // Not producible within C (or the solve failed): the bounded fallback.
        let failure = (!infeasible(exact.status)).then(|| TiltStatus::failure(exact.status));
        let fallback = self.fallback.solve(u, &self.previous);
        out.iterations += fallback.iterations;
        out.cost = fallback.cost;
        let fallback_status = fallback.status;
        if solved(fallback_status) {
            accept(&mut self.previous, &fallback);
        }
        // Otherwise the previous command stays: it respects every bound.
        out.finish(&self.vehicle, &self.previous);
        out.status = if !solved(fallback_status) {
            failure.unwrap_or(TiltStatus::failure(fallback_status))
        } else if produced(u, &out.achieved) {
            TiltStatus::Solved
        } else {
            TiltStatus::Saturated
        };
        Ok(())
    }
}

/// The relaxed allocator the paper compares with (Dyer et al.): the fallback program for
/// every command.
#[derive(Debug)]
pub struct TiltRelaxed {
    vehicle: TiltRotorVehicle,
    settings: TiltSettings,
    problem: RelaxedProblem,
    previous: Vec<f64>,
}

impl TiltRelaxed {
    /// Builds the program once.
    pub fn new(vehicle: TiltRotorVehicle, settings: TiltSettings) -> Result<Self, TiltError> {
        settings.validate(&vehicle)?;
        Ok(Self {
            problem: RelaxedProblem::new(&vehicle, &settings)?,
            previous: start(&vehicle),
            vehicle,
            settings,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &TiltSettings {
        &self.settings
    }
}

/// Relative wrench error below which the relaxed and pseudo-inverse results count as solved.
const WRENCH_TOLERANCE: f64 = 1e-6;

fn produced(u: &[f64; 6], achieved: &[f64; 6]) -> bool {
    let scale = 1.0 + u.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    u.iter()
        .zip(achieved)
        .all(|(a, b)| (a - b).abs() <= WRENCH_TOLERANCE * scale)
}

impl TiltAllocate for TiltRelaxed {
    fn vehicle(&self) -> &TiltRotorVehicle {
        &self.vehicle
    }

    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError> {
        check_finite(u)?;
        let outcome = self.problem.solve(u, &self.previous);
        out.iterations = outcome.iterations;
        out.cost = outcome.cost;
        let status = outcome.status;
        accept(&mut self.previous, &outcome);
        out.finish(&self.vehicle, &self.previous);
        out.status = if !solved(status) {
            TiltStatus::failure(status)
        } else if produced(u, &out.achieved) {
            TiltStatus::Solved
        } else {
            TiltStatus::Saturated
        };
        Ok(())
    }
}

/// The pseudo-inverse allocator the paper compares with: `x = Γ⁺ u`, then speeds and tilts
/// clipped to their limits.
#[derive(Debug, Clone)]
pub struct TiltPseudoInverse {
    vehicle: TiltRotorVehicle,
    x: Vec<f64>,
}

impl TiltPseudoInverse {
    /// The pseudo-inverse allocator for `vehicle`.
    pub fn new(vehicle: TiltRotorVehicle) -> Self {
        let n = vehicle.len();
        Self {
            vehicle,
            x: vec![0.0; 2 * n],
        }
    }
}

impl TiltAllocate for TiltPseudoInverse {
    fn vehicle(&self) -> &TiltRotorVehicle {
        &self.vehicle
    }

    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError> {
        check_finite(u)?;
        let pinv = self.vehicle.effectiveness_pinv();
        for (j, x) in self.x.iter_mut().enumerate() {
            *x = (0..6).map(|r| pinv[(j, r)] * u[r]).sum();
        }
        out.iterations = 0;
        out.cost = 0.0;
        out.finish(&self.vehicle, &self.x);
        out.status = if out.violations == 0 && produced(u, &out.achieved) {
            TiltStatus::Solved
        } else {
            TiltStatus::Saturated
        };
        Ok(())
    }
}
