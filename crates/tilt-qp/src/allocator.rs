//! The allocators, one type per method behind [`TiltAllocate`].

use clarabel::solver::SolverStatus;

use crate::error::TiltError;
use crate::problem::{ExactProblem, Outcome, RelaxedProblem};
use crate::sets::{
    bounds_of, check_rotor_bounds, clip, on_bounds, speed_and_tilt, upright, violations,
    RotorBounds, ThrustSet,
};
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
    /// Rotor speed commands `ω_i`, rad/s, within `[ω_min, ω_max]` (the call's
    /// [`RotorBounds`] when given).
    pub omega: Vec<f64>,
    /// Tilt commands `ε_i`, rad, within `[−ε_max, ε_max]` (the call's bounds when given).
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
    /// Speed and tilt bounds the method's raw output violated before the final clip, by
    /// more than [`crate::BOUND_TOLERANCE`] of `T_max` in thrust (0 for the optimisation
    /// methods, whose tolerance it covers; but on the cone a speed interval thinner than
    /// about 1e-3 of the range can make Clarabel stop short of it, and count some).
    pub violations: u32,
    /// `|W (Γ x − u)|`, the 2-norm of the weighted wrench residual at the returned thrusts,
    /// `W` the allocator's wrench weights ([`TiltAllocate::wrench_weights`]): the same
    /// measure for every method, unlike `cost`.
    pub wrench_error: f64,
    /// The force `[f_x, f_y, f_z]` delivered misses the command's (any component).
    pub thrust_limited: bool,
    /// The roll/pitch torque `[τ_x, τ_y]` delivered misses the command's.
    pub torque_limited: bool,
    /// The yaw torque `τ_z` delivered misses the command's.
    pub yaw_limited: bool,
    /// `thrust_limited || torque_limited || yaw_limited`. "Misses" means by more than
    /// [`TiltAllocate::limit_tolerance`] times the component's reach
    /// ([`TiltRotorVehicle::max_wrench`]), so the solver's tolerance never counts.
    pub saturated: bool,
    /// Per rotor: on a speed bound (`ω_min`, `ω_max`, or the floor or upper boundary of its
    /// convex set `C_i`; those of the call's bounds when given), within
    /// [`crate::ON_BOUND_TOLERANCE`].
    pub speed_bound: Vec<bool>,
    /// Per rotor: on its tilt bound `|ε| = ε_max` (`ε_lo` or `ε_hi` of the call's bounds
    /// when given), within [`crate::ON_BOUND_TOLERANCE`].
    pub tilt_bound: Vec<bool>,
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
            wrench_error: 0.0,
            thrust_limited: false,
            torque_limited: false,
            yaw_limited: false,
            saturated: false,
            speed_bound: vec![false; n],
            tilt_bound: vec![false; n],
        }
    }

    /// Fills what explains the result, from the command `u`: the wrench error, the limit
    /// flags and the rotors on a bound (of the call's `bounds`, by default the vehicle's).
    fn explain(
        &mut self,
        vehicle: &TiltRotorVehicle,
        bounds: Option<&[RotorBounds]>,
        u: &[f64; 6],
        limits: &Limits,
    ) {
        let residual: [f64; 6] = core::array::from_fn(|k| {
            let (a, c) = (
                self.achieved.get(k).copied().unwrap_or(0.0),
                u.get(k).copied().unwrap_or(0.0),
            );
            a - c
        });
        let weighted = residual
            .iter()
            .zip(&limits.wrench_weights)
            .map(|(r, w)| (r * w).abs());
        // Scaled by the largest term, as `hypot`, so huge residuals do not overflow.
        let largest = weighted.clone().fold(0.0f64, f64::max);
        self.wrench_error = if largest > 0.0 && largest.is_finite() {
            largest * weighted.map(|x| (x / largest).powi(2)).sum::<f64>().sqrt()
        } else {
            largest
        };
        let missed: [bool; 6] = core::array::from_fn(|k| {
            let reach = vehicle.max_wrench().get(k).copied().unwrap_or(0.0);
            residual
                .get(k)
                .is_some_and(|r| r.abs() > limits.tolerance * reach)
        });
        let [fx, fy, fz, tx, ty, tz] = missed;
        self.thrust_limited = fx || fy || fz;
        self.torque_limited = tx || ty;
        self.yaw_limited = tz;
        self.saturated = self.thrust_limited || self.torque_limited || self.yaw_limited;
        let n = vehicle.len();
        self.speed_bound.resize(n, false);
        self.tilt_bound.resize(n, false);
        let rotors = bounds_of(vehicle, bounds).zip(self.omega.iter().zip(&self.tilt));
        let flags = self.speed_bound.iter_mut().zip(self.tilt_bound.iter_mut());
        for (((rotor, b), (omega, tilt)), (speed, tilt_flag)) in rotors.zip(flags) {
            (*speed, *tilt_flag) = on_bounds(rotor, &b, limits.thrust_set, *omega, *tilt);
        }
    }

    /// Fills speeds, tilts, thrusts, wrench and violations from the raw thrust vector `x`,
    /// clipped to the call's `bounds` (by default the vehicle's).
    fn finish(&mut self, vehicle: &TiltRotorVehicle, bounds: Option<&[RotorBounds]>, x: &[f64]) {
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
        for (((rotor, b), f), ((omega, tilt), thrust)) in
            bounds_of(vehicle, bounds).zip(pairs).zip(outputs)
        {
            let (raw_omega, raw_tilt) = speed_and_tilt(rotor, *f);
            self.violations += violations(rotor, &b, raw_omega, raw_tilt);
            (*omega, *tilt, *thrust) = clip(rotor, &b, raw_omega, raw_tilt);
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

/// What explains a result: the wrench weights, the limit flags' tolerance, the thrust set.
struct Limits {
    wrench_weights: [f64; 6],
    tolerance: f64,
    thrust_set: ThrustSet,
}

/// The limit flags' tolerance of the closed-form pseudo-inverse: rounding is about 1e-15 of
/// the reach, as for the hexacopter's closed forms (`wca_core::LIMIT_TOLERANCE`).
pub const CLOSED_FORM_LIMIT_TOLERANCE: f64 = 1e-9;

/// The least limit flags' tolerance of the interior-point methods: Clarabel stops when its
/// residuals fall below `tolerance` (1e-8 by default) relative to the data, and the final
/// clip to the true bounds moves a thrust by up to [`crate::BOUND_TOLERANCE`] (1e-7) of
/// `T_max`; 1e-6 of the reach is above both. A looser solver `tolerance` raises it to
/// `100 × tolerance`.
pub const SOLVER_LIMIT_TOLERANCE: f64 = 1e-6;

fn solver_limit_tolerance(settings: &TiltSettings) -> f64 {
    SOLVER_LIMIT_TOLERANCE.max(100.0 * settings.tolerance)
}

/// A vectoring-rotor allocation method: `u = [f_x, f_y, f_z, τ_x, τ_y, τ_z]` in, rotor
/// speeds and tilts out. The force `[f_x, f_y, f_z]` is the "thrust" axis of the limit
/// flags, `[τ_x, τ_y]` the "torque" (roll/pitch) axis, `τ_z` the "yaw" axis.
pub trait TiltAllocate {
    /// The vehicle allocated for.
    fn vehicle(&self) -> &TiltRotorVehicle;

    /// The method itself, within the call's `bounds` (checked; `None`: the vehicle's): fills
    /// `out`'s speeds, tilts, thrusts, wrench, status, cost, iterations and violations (what
    /// [`allocate_within_into`](Self::allocate_within_into) then explains).
    fn solve_into(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError>;

    /// The wrench weights `W` of [`TiltAllocation::wrench_error`].
    fn wrench_weights(&self) -> [f64; 6];

    /// The relative tolerance of the limit flags ([`TiltAllocation::saturated`]).
    fn limit_tolerance(&self) -> f64;

    /// The convex thrust set whose boundary counts as a speed bound
    /// ([`TiltAllocation::speed_bound`]).
    fn thrust_set(&self) -> ThrustSet;

    /// Forgets the previous command and any solver state: the next call gives what a fresh
    /// allocator's first call gives. Not for the hot path (it may rebuild the programs).
    fn reset(&mut self);

    /// Whether every command's result is independent of the commands before it (no
    /// smoothing toward the previous command), so that a batch may be split over threads.
    fn rows_independent(&self) -> bool;

    /// A fresh allocator with this one's vehicle and settings (one more state for a split
    /// batch), sharing nothing with it.
    fn fork(&self) -> Result<Self, TiltError>
    where
        Self: Sized;

    /// Forgets the previous command only (cheap, unlike [`reset`](Self::reset)): the kept
    /// command becomes the upright start, what a failed solve then returns.
    fn forget_command(&mut self);

    /// One row of a batch whose rows are independent: [`allocate_into`](Self::allocate_into)
    /// after [`forget_command`](Self::forget_command), so that the result (even a failed
    /// solve's) does not depend on the rows before it.
    fn allocate_row_into(
        &mut self,
        u: &[f64; 6],
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError> {
        self.allocate_row_within_into(u, None, out)
    }

    /// [`allocate_row_into`](Self::allocate_row_into) within per-call bounds (bad ones are
    /// refused before the command is forgotten).
    fn allocate_row_within_into(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError> {
        if let Some(b) = bounds {
            check_rotor_bounds(self.vehicle(), b, None)?;
        }
        self.forget_command();
        self.allocate_within_into(u, bounds, out)
    }

    /// Allocates `u` into `out` (sized for this vehicle by [`TiltAllocation::new`]; resized
    /// if not), reusing its buffers.
    fn allocate_into(&mut self, u: &[f64; 6], out: &mut TiltAllocation) -> Result<(), TiltError> {
        self.allocate_within_into(u, None, out)
    }

    /// Allocates `u` into `out` within per-call `bounds`, one per rotor (`None`: the
    /// vehicle's own limits, exactly as [`allocate_into`](Self::allocate_into)): every
    /// speed and tilt returned lies inside them, and the convex set `C` of the call is built
    /// on them. Bad bounds are refused before anything changes.
    fn allocate_within_into(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError> {
        if let Some(b) = bounds {
            check_rotor_bounds(self.vehicle(), b, None)?;
        }
        self.solve_into(u, bounds, out)?;
        let limits = Limits {
            wrench_weights: self.wrench_weights(),
            tolerance: self.limit_tolerance(),
            thrust_set: self.thrust_set(),
        };
        out.explain(self.vehicle(), bounds, u, &limits);
        Ok(())
    }

    /// Allocates `u`.
    fn allocate(&mut self, u: &[f64; 6]) -> Result<TiltAllocation, TiltError> {
        self.allocate_within(u, None)
    }

    /// Allocates `u` within per-call `bounds` (see
    /// [`allocate_within_into`](Self::allocate_within_into)).
    fn allocate_within(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
    ) -> Result<TiltAllocation, TiltError> {
        let mut out = TiltAllocation::new(self.vehicle().len());
        self.allocate_within_into(u, bounds, &mut out)?;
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

    /// Back to the upright start, as [`new`](Self::new).
    fn reset(&mut self, vehicle: &TiltRotorVehicle) {
        for (slot, x) in self.previous.iter_mut().zip(start(vehicle)) {
            *slot = x;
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

/// The per-call bounds the programs hold (at first the vehicle's), rewritten into them
/// only when a call brings others: a stream without per-call bounds never touches them.
#[derive(Debug)]
struct InForce {
    bounds: Vec<RotorBounds>,
}

impl InForce {
    fn new(vehicle: &TiltRotorVehicle) -> Self {
        Self {
            bounds: vehicle.rotors().iter().map(RotorBounds::of).collect(),
        }
    }

    /// Makes `bounds` (`None`: the vehicle's) those in force; whether they changed.
    fn update(&mut self, vehicle: &TiltRotorVehicle, bounds: Option<&[RotorBounds]>) -> bool {
        let mut changed = false;
        for (slot, (_, b)) in self.bounds.iter_mut().zip(bounds_of(vehicle, bounds)) {
            changed |= *slot != b;
            *slot = b;
        }
        changed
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
    (vehicle, bounds): (&TiltRotorVehicle, &[RotorBounds]),
    u: &[f64; 6],
    earlier: Option<TiltStatus>,
    out: &mut TiltAllocation,
) {
    let outcome = problem.solve(u, &memory.previous);
    out.iterations += outcome.iterations;
    let status = outcome.status;
    let accepted = memory.offer(&outcome);
    out.finish(vehicle, Some(bounds), memory.returned(accepted));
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
    in_force: InForce,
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
            in_force: InForce::new(&vehicle),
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
        out.finish(
            &self.vehicle,
            Some(&self.in_force.bounds),
            &self.memory.candidate,
        );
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

    fn wrench_weights(&self) -> [f64; 6] {
        self.settings.wrench_weights
    }

    fn limit_tolerance(&self) -> f64 {
        solver_limit_tolerance(&self.settings)
    }

    fn thrust_set(&self) -> ThrustSet {
        self.settings.thrust_set
    }

    fn rows_independent(&self) -> bool {
        self.settings.smoothing == 0.0
    }

    fn fork(&self) -> Result<Self, TiltError> {
        Self::new(self.vehicle.clone(), self.settings.clone())
    }

    fn forget_command(&mut self) {
        self.memory.reset(&self.vehicle);
    }

    /// Rebuilds the programs too, so that no solver state (scalings, workspaces) of earlier
    /// commands remains: the next call is exactly a fresh allocator's first. (Building
    /// succeeded once with these settings; should it fail now, only the command is reset.)
    fn reset(&mut self) {
        match Self::new(self.vehicle.clone(), self.settings.clone()) {
            Ok(fresh) => *self = fresh,
            Err(_) => self.memory.reset(&self.vehicle),
        }
    }

    fn solve_into(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError> {
        check_finite(u)?;
        if self.in_force.update(&self.vehicle, bounds) {
            let (vehicle, b) = (&self.vehicle, &self.in_force.bounds);
            self.exact.set_bounds(vehicle, b);
            self.fallback.set_bounds(vehicle, b);
            if let Some(shortcut) = self.unconstrained.as_mut() {
                shortcut.set_bounds(vehicle, b);
            }
        }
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
            (&self.vehicle, &self.in_force.bounds),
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
    in_force: InForce,
}

impl TiltRelaxed {
    /// Builds the program once.
    pub fn new(vehicle: TiltRotorVehicle, settings: TiltSettings) -> Result<Self, TiltError> {
        settings.validate(&vehicle)?;
        Ok(Self {
            problem: RelaxedProblem::new(&vehicle, &settings)?,
            memory: Memory::new(&vehicle),
            in_force: InForce::new(&vehicle),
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

    fn wrench_weights(&self) -> [f64; 6] {
        self.settings.wrench_weights
    }

    fn limit_tolerance(&self) -> f64 {
        solver_limit_tolerance(&self.settings)
    }

    fn thrust_set(&self) -> ThrustSet {
        self.settings.thrust_set
    }

    fn rows_independent(&self) -> bool {
        self.settings.smoothing == 0.0
    }

    fn fork(&self) -> Result<Self, TiltError> {
        Self::new(self.vehicle.clone(), self.settings.clone())
    }

    fn forget_command(&mut self) {
        self.memory.reset(&self.vehicle);
    }

    /// Rebuilds the programs too, so that no solver state (scalings, workspaces) of earlier
    /// commands remains: the next call is exactly a fresh allocator's first. (Building
    /// succeeded once with these settings; should it fail now, only the command is reset.)
    fn reset(&mut self) {
        match Self::new(self.vehicle.clone(), self.settings.clone()) {
            Ok(fresh) => *self = fresh,
            Err(_) => self.memory.reset(&self.vehicle),
        }
    }

    fn solve_into(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError> {
        check_finite(u)?;
        if self.in_force.update(&self.vehicle, bounds) {
            self.problem
                .set_bounds(&self.vehicle, &self.in_force.bounds);
        }
        out.iterations = 0;
        run_fallback(
            &mut self.problem,
            &mut self.memory,
            (&self.vehicle, &self.in_force.bounds),
            u,
            None,
            out,
        );
        Ok(())
    }
}

/// The pseudo-inverse allocator the paper compares with: `x = Γ⁺ u`, then speeds and tilts
/// clipped to their limits (a call's bounds, when given).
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

    /// The default wrench weights of [`TiltSettings`] (torques 10× forces), so that its
    /// `wrench_error` compares with the solver methods' at their defaults.
    fn wrench_weights(&self) -> [f64; 6] {
        TiltSettings::default().wrench_weights
    }

    fn limit_tolerance(&self) -> f64 {
        CLOSED_FORM_LIMIT_TOLERANCE
    }

    /// Its clip is to the true bounds, which the cone holds exactly.
    fn thrust_set(&self) -> ThrustSet {
        ThrustSet::Soc
    }

    /// Stateless: nothing to forget.
    fn reset(&mut self) {}

    fn rows_independent(&self) -> bool {
        true
    }

    fn fork(&self) -> Result<Self, TiltError> {
        Ok(self.clone())
    }

    fn forget_command(&mut self) {}

    fn solve_into(
        &mut self,
        u: &[f64; 6],
        bounds: Option<&[RotorBounds]>,
        out: &mut TiltAllocation,
    ) -> Result<(), TiltError> {
        check_finite(u)?;
        let pinv = self.vehicle.effectiveness_pinv();
        for (x, row) in self.x.iter_mut().zip(pinv.row_iter()) {
            *x = row.iter().zip(u).map(|(a, b)| a * b).sum();
        }
        out.iterations = 0;
        out.cost = 0.0;
        out.finish(&self.vehicle, bounds, &self.x);
        out.status = if out.violations == 0 && produced(u, &out.achieved) {
            TiltStatus::Solved
        } else {
            TiltStatus::Saturated
        };
        Ok(())
    }
}
