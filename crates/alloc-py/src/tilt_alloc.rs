//! Vectoring-rotor allocators (`TiltAllocator`, `TiltRelaxed`, `TiltPseudoInverse`) and
//! their results.
//!
//! An allocator keeps state between calls (its previous solution, Clarabel's workspace), so
//! it lives behind a mutex: one allocator shared between threads serialises its calls, and
//! every solve runs with the GIL released.

use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use tilt_qp::{
    ThrustSet, TiltAllocate, TiltAllocation, TiltAllocator, TiltPseudoInverse, TiltRelaxed,
    TiltRotorVehicle, TiltSettings, TiltStatus,
};

use crate::args::{
    choice, command, commands, flag, instance, integer, real, real_or, real_vector, vector,
};
use crate::buffers::vec_with_capacity;
use crate::errors::{guarded, Error, Result};
use crate::tilt::PyTiltRotorVehicle;

const WRENCH_LAYOUT: &str = "[fx, fy, fz, tx, ty, tz]";
/// Longest stretch of a batch solved without looking at signals (Ctrl-C).
const STRETCH: Duration = Duration::from_millis(20);

/// The lock of an allocator; a poisoned lock (a panic inside, which `guarded` reported) still
/// holds a usable allocator: every solve starts from its stored previous command.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// One vectoring-rotor allocation. Picklable.
///
/// omega: rotor speeds, rad/s, within each rotor's limits; tilt: tilt angles ε, rad, within
/// ±tilt_max; thrust: planar thrust (f_y, f_z) per rotor in rotor axes, N, shape (n, 2);
/// achieved: the wrench Γ x they produce, [fx, fy, fz, tx, ty, tz]; status: "solved",
/// "saturated" (not producible: the closest wrench in the fallback's weighted sense, or by
/// clipping for the pseudo-inverse), "max_iterations", "max_time" or "numerical_error" (the
/// previous command is kept); cost: the objective of the program that ran, at the returned
/// thrusts (0 for the pseudo-inverse; ±inf where that value is beyond the float range, for
/// wrenches near 1.8e308; never NaN); iterations: solver iterations; violations:
/// speed/tilt bounds the raw output violated before the final clip.
#[pyclass(frozen, name = "TiltAllocation", module = "alloc._alloc")]
pub(crate) struct PyTiltAllocation(TiltAllocation);

#[pymethods]
impl PyTiltAllocation {
    /// Rotor speeds, rad/s, shape (n,).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.omega)
    }
    /// Tilt angles, rad, shape (n,).
    #[getter]
    fn tilt<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.tilt)
    }
    /// Planar thrust (f_y, f_z) per rotor, N, shape (n, 2).
    #[getter]
    fn thrust<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let t = &self.0.thrust;
        Array2::from_shape_fn((t.len(), 2), |(i, k)| {
            t.get(i).and_then(|f| f.get(k)).copied().unwrap_or(0.0)
        })
        .into_pyarray(py)
    }
    /// The wrench produced, shape (6,).
    #[getter]
    fn achieved<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.achieved)
    }
    /// How the allocation ended (see the class docstring).
    #[getter]
    fn status(&self) -> &'static str {
        self.0.status.name()
    }
    /// The objective of the program that ran, at the returned thrusts.
    #[getter]
    fn cost(&self) -> f64 {
        self.0.cost
    }
    /// Solver iterations (interior-point or active-set), all solves together.
    #[getter]
    fn iterations(&self) -> u32 {
        self.0.iterations
    }
    /// Bounds the raw output violated before the final clip.
    #[getter]
    fn violations(&self) -> u32 {
        self.0.violations
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let r = &self.0;
        let rebuild = crate::values::unpickler(py, "_tilt_allocation")?;
        let state = (
            r.omega.clone(),
            r.tilt.clone(),
            r.thrust.clone(),
            r.achieved,
            r.status.name(),
            r.cost,
            r.iterations,
            r.violations,
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "TiltAllocation(status={:?}, omega={:?}, tilt={:?}, achieved={:?})",
            r.status.name(),
            r.omega,
            r.tilt,
            r.achieved
        )
    }
}

/// Unpickles a `TiltAllocation`.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn _tilt_allocation(
    omega: Vec<f64>,
    tilt: Vec<f64>,
    thrust: Vec<[f64; 2]>,
    achieved: [f64; 6],
    status: &str,
    cost: f64,
    iterations: u32,
    violations: u32,
) -> Result<PyTiltAllocation> {
    let status = TiltStatus::from_name(status)
        .ok_or_else(|| Error::input(format!("unknown tilt status {status:?}")))?;
    if tilt.len() != omega.len() || thrust.len() != omega.len() {
        return Err(Error::input(
            "omega, tilt and thrust must have one row per rotor",
        ));
    }
    Ok(PyTiltAllocation(TiltAllocation {
        omega,
        tilt,
        thrust,
        achieved,
        status,
        cost,
        iterations,
        violations,
    }))
}

/// Vectoring-rotor allocations of a batch, one row per command: omega, tilt (k, n), thrust
/// (k, n, 2), achieved (k, 6), status (k,) str, cost (k,), iterations and violations (k,)
/// uint32, with the meanings of TiltAllocation. Picklable.
#[pyclass(frozen, name = "TiltBatchAllocation", module = "alloc._alloc")]
pub(crate) struct PyTiltBatch {
    /// Rotor speeds, rad/s, shape (k, n).
    #[pyo3(get)]
    omega: Py<PyAny>,
    /// Tilt angles, rad, shape (k, n).
    #[pyo3(get)]
    tilt: Py<PyAny>,
    /// Planar thrusts, N, shape (k, n, 2).
    #[pyo3(get)]
    thrust: Py<PyAny>,
    /// Wrenches produced, shape (k, 6).
    #[pyo3(get)]
    achieved: Py<PyAny>,
    /// Statuses, shape (k,).
    #[pyo3(get)]
    status: Py<PyAny>,
    /// Costs, shape (k,).
    #[pyo3(get)]
    cost: Py<PyAny>,
    /// Iterations, shape (k,).
    #[pyo3(get)]
    iterations: Py<PyAny>,
    /// Violations, shape (k,).
    #[pyo3(get)]
    violations: Py<PyAny>,
    rows: usize,
}

#[pymethods]
impl PyTiltBatch {
    fn __len__(&self) -> usize {
        self.rows
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let rebuild = crate::values::unpickler(py, "_tilt_batch")?;
        let state = (
            self.omega.clone_ref(py),
            self.tilt.clone_ref(py),
            self.thrust.clone_ref(py),
            self.achieved.clone_ref(py),
            self.status.clone_ref(py),
            self.cost.clone_ref(py),
            self.iterations.clone_ref(py),
            self.violations.clone_ref(py),
            self.rows,
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        format!("TiltBatchAllocation(rows={})", self.rows)
    }
}

/// Unpickles a `TiltBatchAllocation` (its arrays are NumPy's own pickles).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn _tilt_batch(
    omega: Py<PyAny>,
    tilt: Py<PyAny>,
    thrust: Py<PyAny>,
    achieved: Py<PyAny>,
    status: Py<PyAny>,
    cost: Py<PyAny>,
    iterations: Py<PyAny>,
    violations: Py<PyAny>,
    rows: usize,
) -> PyTiltBatch {
    PyTiltBatch {
        omega,
        tilt,
        thrust,
        achieved,
        status,
        cost,
        iterations,
        violations,
        rows,
    }
}

/// A batch's results, column by column, row-major, sized once for the whole batch.
struct TiltColumns {
    omega: Vec<f64>,
    tilt: Vec<f64>,
    thrust: Vec<f64>,
    achieved: Vec<f64>,
    status: Vec<&'static str>,
    cost: Vec<f64>,
    iterations: Vec<u32>,
    violations: Vec<u32>,
}

impl TiltColumns {
    fn with_rows(rows: usize, n: usize) -> Result<Self> {
        let per_rotor = rows
            .checked_mul(n)
            .ok_or_else(|| Error::memory("a batch", None))?;
        let thrusts = per_rotor
            .checked_mul(2)
            .ok_or_else(|| Error::memory("a batch", None))?;
        let wrenches = rows
            .checked_mul(6)
            .ok_or_else(|| Error::memory("a batch", None))?;
        Ok(Self {
            omega: vec_with_capacity("a batch's speeds", per_rotor)?,
            tilt: vec_with_capacity("a batch's tilts", per_rotor)?,
            thrust: vec_with_capacity("a batch's thrusts", thrusts)?,
            achieved: vec_with_capacity("a batch's wrenches", wrenches)?,
            status: vec_with_capacity("a batch's statuses", rows)?,
            cost: vec_with_capacity("a batch's costs", rows)?,
            iterations: vec_with_capacity("a batch's iterations", rows)?,
            violations: vec_with_capacity("a batch's violations", rows)?,
        })
    }

    fn push(&mut self, r: &TiltAllocation) {
        self.omega.extend_from_slice(&r.omega);
        self.tilt.extend_from_slice(&r.tilt);
        self.thrust.extend_from_slice(r.thrust.as_flattened());
        self.achieved.extend_from_slice(&r.achieved);
        self.status.push(r.status.name());
        self.cost.push(r.cost);
        self.iterations.push(r.iterations);
        self.violations.push(r.violations);
    }

    fn into_batch(self, py: Python<'_>, rows: usize, n: usize) -> Result<PyTiltBatch> {
        let shape = |e: numpy::ndarray::ShapeError| Error::input(e.to_string());
        let names: Vec<Bound<'_, PyString>> = self
            .status
            .iter()
            .map(|s| PyString::intern(py, s))
            .collect();
        let status = crate::args::asarray(names, "U", py)?;
        Ok(PyTiltBatch {
            omega: Array2::from_shape_vec((rows, n), self.omega)
                .map_err(shape)?
                .into_pyarray(py)
                .into_any()
                .unbind(),
            tilt: Array2::from_shape_vec((rows, n), self.tilt)
                .map_err(shape)?
                .into_pyarray(py)
                .into_any()
                .unbind(),
            thrust: Array3::from_shape_vec((rows, n, 2), self.thrust)
                .map_err(shape)?
                .into_pyarray(py)
                .into_any()
                .unbind(),
            achieved: Array2::from_shape_vec((rows, 6), self.achieved)
                .map_err(shape)?
                .into_pyarray(py)
                .into_any()
                .unbind(),
            status: status.unbind(),
            cost: Array1::from_vec(self.cost)
                .into_pyarray(py)
                .into_any()
                .unbind(),
            iterations: Array1::from_vec(self.iterations)
                .into_pyarray(py)
                .into_any()
                .unbind(),
            violations: Array1::from_vec(self.violations)
                .into_pyarray(py)
                .into_any()
                .unbind(),
            rows,
        })
    }
}

fn tilt_one<A: TiltAllocate + Send>(
    allocator: &Mutex<A>,
    ob: &Bound<'_, PyAny>,
) -> Result<PyTiltAllocation> {
    guarded(|| {
        let u = command::<6>(ob, WRENCH_LAYOUT)?;
        let result = ob.py().detach(|| lock(allocator).allocate(&u))?;
        Ok(PyTiltAllocation(result))
    })
}

/// Every row of a batch, in stretches of at most `STRETCH` without the GIL, each holding the
/// allocator's lock; between them a pending Ctrl-C raises `KeyboardInterrupt`, with the
/// allocator left between two rows (and another thread's call may run there).
fn tilt_many<A: TiltAllocate + Send>(
    allocator: &Mutex<A>,
    n: usize,
    ob: &Bound<'_, PyAny>,
) -> Result<PyTiltBatch> {
    guarded(|| {
        let py = ob.py();
        let input = commands::<6>(ob, WRENCH_LAYOUT)?;
        let wrenches = input.as_slice().map_err(PyErr::from)?.as_chunks::<6>().0;
        let rows = wrenches.len();
        // Every row is checked before the first solve, so a bad batch leaves the allocator's
        // state (its previous solution) as it was.
        tilt_qp::check_wrenches(wrenches)?;
        let mut cols = TiltColumns::with_rows(rows, n)?;
        let mut done = 0;
        while done < rows {
            let rest = wrenches.get(done..).unwrap_or_default();
            done += py.detach(|| {
                let mut allocator = lock(allocator);
                let mut out = TiltAllocation::new(n);
                let start = Instant::now();
                let mut solved = 0;
                for u in rest {
                    allocator.allocate_into(u, &mut out)?;
                    cols.push(&out);
                    solved += 1;
                    // The clock every few rows: a pseudo-inverse row costs only ~0.3 µs.
                    if solved % 8 == 0 && start.elapsed() >= STRETCH {
                        break;
                    }
                }
                Ok::<_, tilt_qp::TiltError>(solved)
            })?;
            py.check_signals()?;
        }
        cols.into_batch(py, rows, n)
    })
}

/// The keyword arguments shared by `TiltAllocator` and `TiltRelaxed`, read into settings.
struct SettingsArgs<'a, 'py> {
    thrust_set: Option<&'a Bound<'py, PyAny>>,
    facets: Option<&'a Bound<'py, PyAny>>,
    rotor_weights: Option<&'a Bound<'py, PyAny>>,
    smoothing: Option<&'a Bound<'py, PyAny>>,
    wrench_weights: Option<&'a Bound<'py, PyAny>>,
    regularization: Option<&'a Bound<'py, PyAny>>,
    max_iter: Option<&'a Bound<'py, PyAny>>,
    tolerance: Option<&'a Bound<'py, PyAny>>,
    time_limit: Option<&'a Bound<'py, PyAny>>,
    shortcut: Option<&'a Bound<'py, PyAny>>,
    refinement: Option<&'a Bound<'py, PyAny>>,
}

/// Largest number of polygon facets and of interior-point iterations accepted.
const MAX_FACETS: i64 = 1024;

fn given<'a, 'py>(ob: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    ob.filter(|o| !o.is_none())
}

impl SettingsArgs<'_, '_> {
    fn read(&self) -> Result<TiltSettings> {
        let d = TiltSettings::default();
        let facets = match given(self.facets) {
            Some(f) => usize::try_from(integer(f, "facets", 1, MAX_FACETS)?).unwrap_or(1),
            None => 8,
        };
        let thrust_set = match given(self.thrust_set) {
            Some(s) => match choice(s, "thrust_set", &["soc", "polytope"])? {
                "polytope" => ThrustSet::Polytope { facets },
                _ => ThrustSet::Soc,
            },
            None => ThrustSet::Soc,
        };
        let max_iter = match given(self.max_iter) {
            Some(m) => {
                u32::try_from(integer(m, "max_iter", 1, i64::from(u32::MAX))?).unwrap_or(u32::MAX)
            }
            None => d.max_iter,
        };
        let time_limit = match given(self.time_limit) {
            Some(t) => real(t, "time_limit")?,
            None => f64::INFINITY,
        };
        Ok(TiltSettings {
            thrust_set,
            rotor_weights: match given(self.rotor_weights) {
                Some(w) => real_vector(w, "rotor_weights")?,
                None => Vec::new(),
            },
            smoothing: real_or(self.smoothing, "smoothing", d.smoothing)?,
            wrench_weights: match given(self.wrench_weights) {
                Some(w) => vector::<6>(w, "wrench_weights")?,
                None => d.wrench_weights,
            },
            regularization: real_or(self.regularization, "regularization", d.regularization)?,
            max_iter,
            tolerance: real_or(self.tolerance, "tolerance", d.tolerance)?,
            time_limit,
            shortcut: given(self.shortcut).map_or(Ok(d.shortcut), |s| flag(s, "shortcut"))?,
            refinement: given(self.refinement)
                .map_or(Ok(d.refinement), |s| flag(s, "refinement"))?,
            active_set: d.active_set,
        })
    }
}

/// The constructor's arguments that rebuild `settings` (for pickling and copying).
fn settings_kwargs<'py>(py: Python<'py>, s: &TiltSettings) -> PyResult<Bound<'py, PyDict>> {
    let kwargs = PyDict::new(py);
    kwargs.set_item("thrust_set", s.thrust_set.name())?;
    if let ThrustSet::Polytope { facets } = s.thrust_set {
        kwargs.set_item("facets", facets)?;
    }
    if !s.rotor_weights.is_empty() {
        kwargs.set_item("rotor_weights", s.rotor_weights.clone())?;
    }
    kwargs.set_item("smoothing", s.smoothing)?;
    kwargs.set_item("wrench_weights", s.wrench_weights)?;
    kwargs.set_item("regularization", s.regularization)?;
    kwargs.set_item("max_iter", s.max_iter)?;
    kwargs.set_item("tolerance", s.tolerance)?;
    if s.time_limit.is_finite() {
        kwargs.set_item("time_limit", s.time_limit)?;
    }
    kwargs.set_item("shortcut", s.shortcut)?;
    kwargs.set_item("refinement", s.refinement)?;
    Ok(kwargs)
}

/// A solver-backed allocator class: the same constructor (settings) and methods.
macro_rules! solver_allocator {
    ($class:ident, $name:literal, $inner:ident, $doc:literal) => {
        #[doc = $doc]
        #[pyclass(frozen, name = $name, module = "alloc._alloc")]
        pub(crate) struct $class {
            /// The solver state; the vehicle and settings are read without the lock.
            solver: Mutex<$inner>,
            vehicle: TiltRotorVehicle,
            settings: TiltSettings,
        }

        #[pymethods]
        impl $class {
            #[new]
            #[pyo3(signature = (vehicle, thrust_set = None, facets = None, *, rotor_weights = None,
                                smoothing = None, wrench_weights = None, regularization = None,
                                max_iter = None, tolerance = None, time_limit = None,
                                shortcut = None, refinement = None),
                   text_signature = "(vehicle, thrust_set='soc', facets=8, *, rotor_weights=None, \
                                     smoothing=0.0, wrench_weights=None, regularization=1e-06, \
                                     max_iter=100, tolerance=1e-08, time_limit=None, \
                                     shortcut=True, refinement=False)")]
            #[allow(clippy::too_many_arguments)]
            fn new(
                vehicle: &Bound<'_, PyAny>,
                thrust_set: Option<&Bound<'_, PyAny>>,
                facets: Option<&Bound<'_, PyAny>>,
                rotor_weights: Option<&Bound<'_, PyAny>>,
                smoothing: Option<&Bound<'_, PyAny>>,
                wrench_weights: Option<&Bound<'_, PyAny>>,
                regularization: Option<&Bound<'_, PyAny>>,
                max_iter: Option<&Bound<'_, PyAny>>,
                tolerance: Option<&Bound<'_, PyAny>>,
                time_limit: Option<&Bound<'_, PyAny>>,
                shortcut: Option<&Bound<'_, PyAny>>,
                refinement: Option<&Bound<'_, PyAny>>,
            ) -> Result<Self> {
                let vehicle = instance::<PyTiltRotorVehicle>(vehicle, "vehicle", "a TiltRotorVehicle")?;
                let settings = SettingsArgs {
                    thrust_set,
                    facets,
                    rotor_weights,
                    smoothing,
                    wrench_weights,
                    regularization,
                    max_iter,
                    tolerance,
                    time_limit,
                    shortcut,
                    refinement,
                }
                .read()?;
                let vehicle = vehicle.get().0.clone();
                let inner = guarded(|| Ok($inner::new(vehicle.clone(), settings.clone())?))?;
                Ok(Self {
                    solver: Mutex::new(inner),
                    vehicle,
                    settings,
                })
            }
            /// "soc" (the exact cone) or "polytope".
            #[getter]
            fn thrust_set(&self) -> &'static str {
                self.settings.thrust_set.name()
            }
            /// The TiltRotorVehicle allocated for.
            #[getter]
            fn vehicle(&self) -> PyTiltRotorVehicle {
                PyTiltRotorVehicle(self.vehicle.clone())
            }
            /// Allocates one wrench [fx, fy, fz, tx, ty, tz] (N, N·m): a TiltAllocation. Not
            /// producible is not an error: the fallback's closest wrench, status "saturated".
            fn allocate(&self, command: &Bound<'_, PyAny>) -> Result<PyTiltAllocation> {
                tilt_one(&self.solver, command)
            }
            /// Allocates every row of `commands` (shape (k, 6)) in order, as `allocate` would
            /// one after the other: a TiltBatchAllocation. Ctrl-C interrupts it between rows;
            /// another thread sharing this allocator may run between its 20 ms stretches.
            fn allocate_batch(&self, commands: &Bound<'_, PyAny>) -> Result<PyTiltBatch> {
                tilt_many(&self.solver, self.vehicle.len(), commands)
            }
            fn __getnewargs_ex__<'py>(
                &self,
                py: Python<'py>,
            ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
                let kwargs = settings_kwargs(py, &self.settings)?;
                let vehicle = PyTiltRotorVehicle(self.vehicle.clone());
                Ok((PyTuple::new(py, [vehicle])?, kwargs))
            }
            fn __repr__(&self) -> String {
                format!(
                    "{}(TiltRotorVehicle(n={}), thrust_set={:?})",
                    $name,
                    self.vehicle.len(),
                    self.settings.thrust_set.name()
                )
            }
        }
    };
}

solver_allocator!(
    PyTiltAllocator,
    "TiltAllocator",
    TiltAllocator,
    "The proposed allocator of Nery, Bezerra & Santos: Problem 2 on the convex set C, with
the bounded fallback min |W(Γx − u)|² + ρ|x|² over C for wrenches outside it.

vehicle: a TiltRotorVehicle. thrust_set: \"soc\" (the exact cone |f| ≤ k_f ω_max²) or
\"polytope\" (an inscribed polygon of `facets` chords, conservative). rotor_weights: w_i of
the cost Σ w_i |f_i|² (default all 1). smoothing: λ of λ|x − x_prev|² (default 0, off).
wrench_weights: W of the fallback, [fx, fy, fz, tx, ty, tz] (default torques 10× forces,
so attitude is kept before translation). regularization: ρ (1e-6). max_iter (100),
tolerance (1e-8), time_limit (s, None: none): Clarabel's limits. shortcut: try the
closed-form optimum first (exact when it lies in C). refinement: Clarabel's iterative
refinement (off: same accuracy here, a third faster).

Keeps its previous solution between calls; one allocator shared between threads
serialises its calls. Pickles as its configuration (a fresh state on the other side).

>>> qp = TiltAllocator(TiltRotorVehicle.nery_bezerra_santos())
>>> qp.allocate([0.0, 0.0, 4.905, 0.0, 0.0, 0.0]).status
'solved'"
);
solver_allocator!(
    PyTiltRelaxed,
    "TiltRelaxed",
    TiltRelaxed,
    "The relaxed allocator the tilt paper compares with (Dyer et al.): the bounded least
squares min |W(Γx − u)|² + ρ Σ w_i |f_i|² over C for every wrench. Arguments and
threading as TiltAllocator. On a solver failure the previous command is kept.

>>> r = TiltRelaxed(TiltRotorVehicle.nery_bezerra_santos()).allocate([0, 0, 4.905, 0, 0, 0])
>>> r.status
'solved'"
);

/// The pseudo-inverse allocator the tilt paper compares with: x = Γ⁺ u, then speeds and
/// tilts clipped to their limits ("saturated" when a clip acted or the wrench is missed).
/// Thread-safe (its scratch buffer is locked per call) and picklable.
///
/// >>> pinv = TiltPseudoInverse(TiltRotorVehicle.nery_bezerra_santos())
/// >>> pinv.allocate([0.0, 0.0, 4.905, 0.0, 0.0, 0.0]).status
/// 'solved'
#[pyclass(frozen, name = "TiltPseudoInverse", module = "alloc._alloc")]
pub(crate) struct PyTiltPseudoInverse {
    solver: Mutex<TiltPseudoInverse>,
    vehicle: TiltRotorVehicle,
}

#[pymethods]
impl PyTiltPseudoInverse {
    #[new]
    fn new(vehicle: &Bound<'_, PyAny>) -> Result<Self> {
        let vehicle = instance::<PyTiltRotorVehicle>(vehicle, "vehicle", "a TiltRotorVehicle")?;
        let vehicle = vehicle.get().0.clone();
        Ok(Self {
            solver: Mutex::new(TiltPseudoInverse::new(vehicle.clone())),
            vehicle,
        })
    }
    /// The TiltRotorVehicle allocated for.
    #[getter]
    fn vehicle(&self) -> PyTiltRotorVehicle {
        PyTiltRotorVehicle(self.vehicle.clone())
    }
    /// Allocates one wrench [fx, fy, fz, tx, ty, tz]: a TiltAllocation.
    fn allocate(&self, command: &Bound<'_, PyAny>) -> Result<PyTiltAllocation> {
        tilt_one(&self.solver, command)
    }
    /// Allocates every row of `commands` (shape (k, 6)): a TiltBatchAllocation.
    fn allocate_batch(&self, commands: &Bound<'_, PyAny>) -> Result<PyTiltBatch> {
        tilt_many(&self.solver, self.vehicle.len(), commands)
    }
    fn __getnewargs__(&self) -> (PyTiltRotorVehicle,) {
        (self.vehicle(),)
    }
    fn __repr__(&self) -> String {
        format!(
            "TiltPseudoInverse(TiltRotorVehicle(n={}))",
            self.vehicle.len()
        )
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTiltAllocation>()?;
    m.add_class::<PyTiltBatch>()?;
    m.add_class::<PyTiltAllocator>()?;
    m.add_class::<PyTiltRelaxed>()?;
    m.add_class::<PyTiltPseudoInverse>()?;
    m.add_function(wrap_pyfunction!(_tilt_allocation, m)?)?;
    m.add_function(wrap_pyfunction!(_tilt_batch, m)?)?;
    Ok(())
}
