//! The allocators, one type per method behind [`TiltAllocate`].

use clarabel::solver::SolverStatus;

use crate::error::TiltError;
use crate::problem::{ExactProblem, Outcome, RelaxedProblem};
use crate::sets::{clip, speed_and_tilt, upright, violations};
use crate::settings::TiltSettings;
use crate::shortcut::Unconstrained;
use crate::vehicle::{TiltRotorVehicle, MAX_ROTORS};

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

    /// The status named `name` (the inverse of [`name`](Self::name)).
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Self::Solved,
            Self::Saturated,
            Self::MaxIterations,
            Self::MaxTime,
            Self::NumericalError,
        ]
        .into_iter()
        .find(|s| s.name() == name)
    }

    fn failure(status: SolverStatus) -> Self {
        match status {
            SolverStatus::MaxIterations => Self::MaxIterations,
            SolverStatus::MaxTime => Self::MaxTime,
            // Everything else, "solved" with a non-finite x included.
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
    /// The objective of the program that ran, evaluated at `thrust` (so, when a solve
    /// failed, at the previous command that was kept), `x_prev` being the previous command:
    /// - [`TiltAllocator`], when Problem 2 or its closed-form shortcut gave the command:
    ///   `xᵀ D x − 2λ x_prevᵀ x`, `D = diag(w_i + λ)`, i.e. `Σ w_i |f_i|² + λ |x − x_prev|²`
    ///   less `λ |x_prev|²`;
    /// - [`TiltAllocator`] when its fallback ran, and [`TiltRelaxed`]: `½ xᵀ P x + qᵀ x`,
    ///   i.e. `|W (Γ x − u)|² + ρ Σ w_i |f_i|² + λ |x − x_prev|²` less `|W u|² + λ |x_prev|²`
    ///   (±inf only if a command near `f64::MAX` overflows it);
    /// - the pseudo-inverse ([`TiltPseudoInverse`]): 0.
    ///
    /// Never NaN.
    pub cost: f64,
    /// Solver iterations (interior-point, or active-set for polytope sets), all solves
    /// together.
    pub iterations: u32,
    /// Speed and tilt bounds the method's raw output violated before the final clip
    /// (0 for the optimisation methods up to the solver tolerance).
    pub violations: u32,
}

impl TiltAllocation {
    /// An empty result for `n` rotors (at most [`MAX_ROTORS`]: no vehicle has more), to be
    /// filled by [`TiltAllocate::allocate_into`], which resizes it to the vehicle if needed.
    pub fn new(n: usize) -> Self {
        let n = n.min(MAX_ROTORS);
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
        let n = vehicle.len();
        self.omega.resize(n, 0.0);
        self.tilt.resize(n, 0.0);
        self.thrust.resize(n, [0.0; 2]);
        self.violations = 0;
        let outputs = self
            .omega
            .iter_mut()
            .zip(self.tilt.iter_mut())
            .zip(self.thrust.iter_mut());
        let (pairs, _) = x.as_chunks::<2>();
        for ((rotor, f), ((omega, tilt), thrust)) in vehicle.rotors().iter().zip(pairs).zip(outputs)
        {
            let (raw_omega, raw_tilt) = speed_and_tilt(rotor, *f);
            self.violations += violations(rotor, raw_omega, raw_tilt);
            (*omega, *tilt, *thrust) = clip(rotor, raw_omega, raw_tilt);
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

    /// Allocates `u` into `out` (sized for this vehicle by [`TiltAllocation::new`]; resized
    /// if not), reusing its buffers.
    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError>;

    /// Allocates `u`.
    fn allocate(&mut self, u: &[f64; 6]) -> Result<TiltAllocation, TiltError> {
        let mut out = TiltAllocation::new(self.vehicle().len());
        self.allocate_into(u, &mut out)?;
        Ok(out)
    }
}

/// The thrust vector every rotor can hold: upright at its least thrust.
fn start(vehicle: &TiltRotorVehicle) -> Vec<f64> {
    vehicle.rotors().iter().flat_map(upright).collect()
}

/// The command a solver-backed allocator keeps, and room for the next candidate.
#[derive(Debug)]
struct Memory {
    /// The last accepted thrust vector (the upright start before any): within every bound,
    /// so it is what a failed solve returns.
    previous: Vec<f64>,
    candidate: Vec<f64>,
}

impl Memory {
    fn new(vehicle: &TiltRotorVehicle) -> Self {
        let previous = start(vehicle);
        Self {
            candidate: previous.clone(),
            previous,
        }
    }

    /// Copies a solved, finite `x` into the candidate; false (candidate unusable) otherwise.
    fn offer(&mut self, outcome: &Outcome<'_>) -> bool {
        let usable = solved(outcome.status)
            && outcome.x.len() == self.candidate.len()
            && outcome.x.iter().all(|v| v.is_finite());
        if usable {
            self.candidate.copy_from_slice(outcome.x);
        }
        usable
    }

    /// The thrust vector to return: the candidate if accepted, else the previous command.
    fn returned(&self, accepted: bool) -> &[f64] {
        if accepted {
            &self.candidate
        } else {
            &self.previous
        }
    }

    /// Makes an accepted candidate the previous command.
    fn commit(&mut self, accepted: bool) {
        if accepted {
            core::mem::swap(&mut self.previous, &mut self.candidate);
        }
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

/// Whether `u` might be producible: no component beyond what any thrusts in `C` give.
fn within_reach(u: &[f64; 6], vehicle: &TiltRotorVehicle) -> bool {
    u.iter()
        .zip(vehicle.max_wrench())
        .all(|(u, reach)| u.abs() <= *reach)
}

/// Runs the fallback program and fills `out`: with its solution if usable, else with the
/// kept previous command and the failure (`earlier`, a failure of Problem 2, first).
fn run_fallback(
    problem: &mut RelaxedProblem,
    memory: &mut Memory,
    vehicle: &TiltRotorVehicle,
    u: &[f64; 6],
    earlier: Option<TiltStatus>,
    out: &mut TiltAllocation,
) {
    let outcome = problem.solve(u, &memory.previous);
    out.iterations += outcome.iterations;
    let status = outcome.status;
    let accepted = memory.offer(&outcome);
    out.finish(vehicle, memory.returned(accepted));
    out.cost = problem.objective(out.thrust.as_flattened());
    out.status = if !accepted {
        earlier.unwrap_or(TiltStatus::failure(status))
    } else if produced(u, &out.achieved) {
        TiltStatus::Solved
    } else {
        TiltStatus::Saturated
    };
    memory.commit(accepted);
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
    memory: Memory,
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
            memory: Memory::new(&vehicle),
            vehicle,
            settings,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &TiltSettings {
        &self.settings
    }

    /// Fills `out` from Problem 2's solution, now in the candidate.
    fn finish_exact(&mut self, out: &mut TiltAllocation, iterations: u32) {
        out.finish(&self.vehicle, &self.memory.candidate);
        out.cost = self
            .exact
            .objective(out.thrust.as_flattened(), &self.memory.previous);
        (out.status, out.iterations) = (TiltStatus::Solved, iterations);
        self.memory.commit(true);
    }
}

impl TiltAllocate for TiltAllocator {
    fn vehicle(&self) -> &TiltRotorVehicle {
        &self.vehicle
    }

    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError> {
        check_finite(u)?;
        // Beyond reach Problem 2 is infeasible: straight to the fallback, and Clarabel never
        // sees a huge `b`.
        let reachable = within_reach(u, &self.vehicle);
        if let Some(shortcut) = self.unconstrained.as_mut().filter(|_| reachable) {
            if let Some(x) = shortcut.solve(u, &self.memory.previous) {
                self.memory.candidate.copy_from_slice(x);
                self.finish_exact(out, 0);
                return Ok(());
            }
        }
        let mut failure = None;
        out.iterations = 0;
        if reachable {
            let exact = self.exact.solve(u, &self.memory.previous);
            let (status, iterations) = (exact.status, exact.iterations);
            if self.memory.offer(&exact) {
                self.finish_exact(out, iterations);
                return Ok(());
            }
            out.iterations = iterations;
            // Not producible within C, or the solve failed.
            failure = (!infeasible(status)).then(|| TiltStatus::failure(status));
        }
        run_fallback(
            &mut self.fallback,
            &mut self.memory,
            &self.vehicle,
            u,
            failure,
            out,
        );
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
    memory: Memory,
}

impl TiltRelaxed {
    /// Builds the program once.
    pub fn new(vehicle: TiltRotorVehicle, settings: TiltSettings) -> Result<Self, TiltError> {
        settings.validate(&vehicle)?;
        Ok(Self {
            problem: RelaxedProblem::new(&vehicle, &settings)?,
            memory: Memory::new(&vehicle),
            vehicle,
            settings,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &TiltSettings {
        &self.settings
    }
}

impl TiltAllocate for TiltRelaxed {
    fn vehicle(&self) -> &TiltRotorVehicle {
        &self.vehicle
    }

    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError> {
        check_finite(u)?;
        out.iterations = 0;
        run_fallback(
            &mut self.problem,
            &mut self.memory,
            &self.vehicle,
            u,
            None,
            out,
        );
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
        for (x, row) in self.x.iter_mut().zip(pinv.row_iter()) {
            *x = row.iter().zip(u).map(|(a, b)| a * b).sum();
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
