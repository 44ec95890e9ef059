//! Vectoring-rotor allocators (`TiltAllocator`, `TiltRelaxed`, `TiltPseudoInverse`) and
//! their results.
//!
//! An allocator keeps state between calls (its previous solution, Clarabel's workspace), so
//! it lives behind a mutex: one allocator shared between threads serialises its calls, and
//! every solve runs with the GIL released.

use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayDescrMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use tilt_qp::{
    check_rotor_bounds, BatchBounds, RotorBounds, ThrustSet, TiltAllocate, TiltAllocation,
    TiltAllocator, TiltPseudoInverse, TiltRelaxed, TiltRotorVehicle, TiltSettings, TiltStatus,
};

use crate::args::{
    any_overlap, byte_range, choice, command, commands, describe, flag, instance, integer,
    out_array, per_rotor, real, real_or, real_vector, vector,
};
use crate::buffers::vec_with_capacity;
use crate::errors::{guarded, Error, Result};
use crate::tilt::PyTiltRotorVehicle;

const WRENCH_LAYOUT: &str = "[fx, fy, fz, tx, ty, tz]";
/// Longest stretch of a batch solved without looking at signals (Ctrl-C).
const STRETCH: Duration = Duration::from_millis(20);
/// Rows per allocator state per stretch of a batch split over threads: a few ms of solver
/// rows (well under `STRETCH`), and a fraction of one for the pseudo-inverse.
const PARALLEL_PIECE: usize = 256;
/// Batches with independent rows (no smoothing) from this many rows are split over threads,
/// as the hexacopter's from two pieces (see BENCHMARKS.md for the speed-up).
const PARALLEL_ROWS: usize = 2 * PARALLEL_PIECE;

/// The lock of an allocator; a poisoned lock (a panic inside, which `guarded` reported) still
/// holds a usable allocator: every solve starts from its stored previous command.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// One vectoring-rotor allocation. Picklable.
///
/// omega: rotor speeds, rad/s, within each rotor's limits; tilt: tilt angles ε, rad, within
/// ±tilt_max (both within the call's speed_lower … tilt_upper when given); thrust: planar
/// thrust (f_y, f_z) per rotor in rotor axes, N, shape (n, 2);
/// achieved: the wrench Γ x they produce, [fx, fy, fz, tx, ty, tz]; status: "solved",
/// "saturated" (not producible: the closest wrench in the fallback's weighted sense, or by
/// clipping for the pseudo-inverse), "max_iterations", "max_time" or "numerical_error" (the
/// previous command is kept); iterations: solver iterations (interior-point or active-set);
/// violations: speed/tilt bounds the raw output violated before the final clip, by more
/// than 1e-7 of the rotor's largest thrust k_f omega_max² (radially for a speed bound, across
/// the tilt bound's ray for a tilt bound: this covers the solver's tolerance, but for the
/// cone on a speed interval thinner than about 1e-3 of the range, where it can count some).
///
/// wrench_error: |W (Γx − u)|, the 2-norm of the weighted residual at the returned thrusts,
/// W the allocator's wrench_weights: the one measure comparable across methods.
/// cost: the objective of the program that ran, at the returned thrusts, so NOT comparable
/// across methods: TiltAllocator when Problem 2 (or its closed-form shortcut) gave the
/// command: Σ w_i |f_i|² + λ|x − x_prev|² − λ|x_prev|² (≥ 0 without smoothing); TiltAllocator
/// when its fallback ran, and TiltRelaxed: |W(Γx − u)|² + ρ Σ w_i |f_i|² + λ|x − x_prev|² less
/// the constants |W u|² + λ|x_prev|² (so often negative); TiltPseudoInverse: 0. ±inf only
/// for wrenches near 1.8e308; never NaN.
///
/// Which limit acted: thrust_limited (the force [fx, fy, fz]), torque_limited (roll/pitch
/// [tx, ty]), yaw_limited (tz): the achieved wrench misses the command on that part by more
/// than the allocator's limit_tolerance times the component's reach
/// (TiltRotorVehicle.max_wrench), so the solver's tolerance never counts; saturated is their
/// union. speed_bound, tilt_bound (n,): the rotors on a speed bound (ω_min, ω_max, or the
/// floor or upper boundary of their convex set C_i) or on their tilt bound (the call's
/// bounds when given), within 1e-6.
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
    /// The objective of the program that ran, at the returned thrusts (see the class
    /// docstring: it differs per method).
    #[getter]
    fn cost(&self) -> f64 {
        self.0.cost
    }
    /// |W (Γx − u)|, the weighted wrench residual, the same for every method.
    #[getter]
    fn wrench_error(&self) -> f64 {
        self.0.wrench_error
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
    /// The force [fx, fy, fz] was not delivered (see the class docstring).
    #[getter]
    fn thrust_limited(&self) -> bool {
        self.0.thrust_limited
    }
    /// The roll/pitch torque [tx, ty] was not delivered.
    #[getter]
    fn torque_limited(&self) -> bool {
        self.0.torque_limited
    }
    /// The yaw torque tz was not delivered.
    #[getter]
    fn yaw_limited(&self) -> bool {
        self.0.yaw_limited
    }
    /// thrust_limited or torque_limited or yaw_limited.
    #[getter]
    fn saturated(&self) -> bool {
        self.0.saturated
    }
    /// The rotors on a speed bound, shape (n,).
    #[getter]
    fn speed_bound<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.0.speed_bound)
    }
    /// The rotors on their tilt bound, shape (n,).
    #[getter]
    fn tilt_bound<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_slice(py, &self.0.tilt_bound)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let r = &self.0;
        let rebuild = crate::values::unpickler(py, "_tilt_allocation")?;
        let solve = (r.status.name(), r.cost, r.iterations, r.violations);
        let explained = (
            r.wrench_error,
            [r.thrust_limited, r.torque_limited, r.yaw_limited],
            r.speed_bound.clone(),
            r.tilt_bound.clone(),
        );
        let state = (
            r.omega.clone(),
            r.tilt.clone(),
            r.thrust.clone(),
            r.achieved,
            solve,
            explained,
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "TiltAllocation(status={:?}, omega={:?}, tilt={:?}, achieved={:?}, \
             wrench_error={:?}, saturated={})",
            r.status.name(),
            r.omega,
            r.tilt,
            r.achieved,
            r.wrench_error,
            if r.saturated { "True" } else { "False" }
        )
    }
}

/// What a `TiltAllocation` pickles besides its arrays: status, cost, iterations, violations.
type SolveState = (String, f64, u32, u32);
/// And what explains it: wrench_error, the three limit flags, speed_bound, tilt_bound.
type Explained = (f64, [bool; 3], Vec<bool>, Vec<bool>);

/// Unpickles a `TiltAllocation`.
#[pyfunction]
fn _tilt_allocation(
    omega: Vec<f64>,
    tilt: Vec<f64>,
    thrust: Vec<[f64; 2]>,
    achieved: [f64; 6],
    solve: SolveState,
    explained: Explained,
) -> Result<PyTiltAllocation> {
    let (status, cost, iterations, violations) = solve;
    let (wrench_error, [thrust_limited, torque_limited, yaw_limited], speed_bound, tilt_bound) =
        explained;
    let status = TiltStatus::from_name(&status)
        .ok_or_else(|| Error::input(format!("unknown tilt status {status:?}")))?;
    let n = omega.len();
    if [
        tilt.len(),
        thrust.len(),
        speed_bound.len(),
        tilt_bound.len(),
    ] != [n; 4]
    {
        return Err(Error::input(
            "omega, tilt, thrust, speed_bound and tilt_bound must have one row per rotor",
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
        wrench_error,
        thrust_limited,
        torque_limited,
        yaw_limited,
        saturated: thrust_limited || torque_limited || yaw_limited,
        speed_bound,
        tilt_bound,
    }))
}

/// The arrays of a `TiltBatchAllocation`, in order: name, dtype, and the shape after the
/// row count (`N` stands for the rotor count).
const N: usize = usize::MAX;
const TILT_FIELDS: [(&str, &str, &[usize]); 15] = [
    ("omega", "float64", &[N]),
    ("tilt", "float64", &[N]),
    ("thrust", "float64", &[N, 2]),
    ("achieved", "float64", &[6]),
    ("status", STATUS_DTYPE, &[]),
    ("cost", "float64", &[]),
    ("wrench_error", "float64", &[]),
    ("iterations", "uint32", &[]),
    ("violations", "uint32", &[]),
    ("thrust_limited", "bool", &[]),
    ("torque_limited", "bool", &[]),
    ("yaw_limited", "bool", &[]),
    ("saturated", "bool", &[]),
    ("speed_bound", "bool", &[N]),
    ("tilt_bound", "bool", &[N]),
];
/// Statuses as fixed-width strings long enough for every name, so `out=` can hold any.
const STATUS_DTYPE: &str = "<U15";

fn field_shape(rows: usize, n: usize, tail: &[usize]) -> Vec<usize> {
    std::iter::once(rows)
        .chain(tail.iter().map(|&d| if d == N { n } else { d }))
        .collect()
}

/// Vectoring-rotor allocations of a batch, one row per command: omega, tilt (k, n), thrust
/// (k, n, 2), achieved (k, 6), status (k,) str, cost, wrench_error (k,), iterations and
/// violations (k,) uint32, thrust_limited, torque_limited, yaw_limited, saturated (k,) bool,
/// speed_bound, tilt_bound (k, n) bool, with the meanings of TiltAllocation. Pass it back as
/// `out=` to write the next batch of as many rows into its arrays. Picklable.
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
    /// Weighted wrench residuals |W (Γx − u)|, shape (k,).
    #[pyo3(get)]
    wrench_error: Py<PyAny>,
    /// Iterations, shape (k,).
    #[pyo3(get)]
    iterations: Py<PyAny>,
    /// Violations, shape (k,).
    #[pyo3(get)]
    violations: Py<PyAny>,
    /// Force not delivered, shape (k,).
    #[pyo3(get)]
    thrust_limited: Py<PyAny>,
    /// Roll/pitch torque not delivered, shape (k,).
    #[pyo3(get)]
    torque_limited: Py<PyAny>,
    /// Yaw torque not delivered, shape (k,).
    #[pyo3(get)]
    yaw_limited: Py<PyAny>,
    /// The union of the three flags, shape (k,).
    #[pyo3(get)]
    saturated: Py<PyAny>,
    /// Rotors on a speed bound, shape (k, n).
    #[pyo3(get)]
    speed_bound: Py<PyAny>,
    /// Rotors on their tilt bound, shape (k, n).
    #[pyo3(get)]
    tilt_bound: Py<PyAny>,
    rows: usize,
}

impl PyTiltBatch {
    fn arrays(&self) -> [&Py<PyAny>; 15] {
        [
            &self.omega,
            &self.tilt,
            &self.thrust,
            &self.achieved,
            &self.status,
            &self.cost,
            &self.wrench_error,
            &self.iterations,
            &self.violations,
            &self.thrust_limited,
            &self.torque_limited,
            &self.yaw_limited,
            &self.saturated,
            &self.speed_bound,
            &self.tilt_bound,
        ]
    }

    fn from_arrays(arrays: [Py<PyAny>; 15], rows: usize) -> Self {
        let [omega, tilt, thrust, achieved, status, cost, wrench_error, iterations, violations, thrust_limited, torque_limited, yaw_limited, saturated, speed_bound, tilt_bound] =
            arrays;
        Self {
            omega,
            tilt,
            thrust,
            achieved,
            status,
            cost,
            wrench_error,
            iterations,
            violations,
            thrust_limited,
            torque_limited,
            yaw_limited,
            saturated,
            speed_bound,
            tilt_bound,
            rows,
        }
    }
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
        let arrays = self.arrays().map(|a| a.clone_ref(py));
        Ok((rebuild, (arrays, self.rows).into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        format!("TiltBatchAllocation(rows={})", self.rows)
    }
}

/// Unpickles a `TiltBatchAllocation` (its arrays are NumPy's own pickles; `out=` checks them
/// when it is used).
#[pyfunction]
fn _tilt_batch(arrays: [Py<PyAny>; 15], rows: usize) -> PyTiltBatch {
    PyTiltBatch::from_arrays(arrays, rows)
}

/// A batch's results, column by column, row-major, sized once for the whole batch.
struct TiltColumns {
    omega: Vec<f64>,
    tilt: Vec<f64>,
    thrust: Vec<f64>,
    achieved: Vec<f64>,
    status: Vec<&'static str>,
    cost: Vec<f64>,
    wrench_error: Vec<f64>,
    iterations: Vec<u32>,
    violations: Vec<u32>,
    /// thrust_limited, torque_limited, yaw_limited, saturated.
    flags: [Vec<bool>; 4],
    speed_bound: Vec<bool>,
    tilt_bound: Vec<bool>,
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
        let flag = || vec_with_capacity("a batch's limit flags", rows);
        Ok(Self {
            omega: vec_with_capacity("a batch's speeds", per_rotor)?,
            tilt: vec_with_capacity("a batch's tilts", per_rotor)?,
            thrust: vec_with_capacity("a batch's thrusts", thrusts)?,
            achieved: vec_with_capacity("a batch's wrenches", wrenches)?,
            status: vec_with_capacity("a batch's statuses", rows)?,
            cost: vec_with_capacity("a batch's costs", rows)?,
            wrench_error: vec_with_capacity("a batch's wrench errors", rows)?,
            iterations: vec_with_capacity("a batch's iterations", rows)?,
            violations: vec_with_capacity("a batch's violations", rows)?,
            flags: [flag()?, flag()?, flag()?, flag()?],
            speed_bound: vec_with_capacity("a batch's speed bounds", per_rotor)?,
            tilt_bound: vec_with_capacity("a batch's tilt bounds", per_rotor)?,
        })
    }

    /// Moves `other`'s rows after this one's.
    fn append(&mut self, other: &mut Self) {
        self.omega.append(&mut other.omega);
        self.tilt.append(&mut other.tilt);
        self.thrust.append(&mut other.thrust);
        self.achieved.append(&mut other.achieved);
        self.status.append(&mut other.status);
        self.cost.append(&mut other.cost);
        self.wrench_error.append(&mut other.wrench_error);
        self.iterations.append(&mut other.iterations);
        self.violations.append(&mut other.violations);
        for (column, more) in self.flags.iter_mut().zip(other.flags.iter_mut()) {
            column.append(more);
        }
        self.speed_bound.append(&mut other.speed_bound);
        self.tilt_bound.append(&mut other.tilt_bound);
    }

    fn push(&mut self, r: &TiltAllocation) {
        self.omega.extend_from_slice(&r.omega);
        self.tilt.extend_from_slice(&r.tilt);
        self.thrust.extend_from_slice(r.thrust.as_flattened());
        self.achieved.extend_from_slice(&r.achieved);
        self.status.push(r.status.name());
        self.cost.push(r.cost);
        self.wrench_error.push(r.wrench_error);
        self.iterations.push(r.iterations);
        self.violations.push(r.violations);
        let flags = [
            r.thrust_limited,
            r.torque_limited,
            r.yaw_limited,
            r.saturated,
        ];
        for (column, flag) in self.flags.iter_mut().zip(flags) {
            column.push(flag);
        }
        self.speed_bound.extend_from_slice(&r.speed_bound);
        self.tilt_bound.extend_from_slice(&r.tilt_bound);
    }

    /// Fresh arrays of `shapes` (in [`TILT_FIELDS`] order) holding the columns.
    fn into_arrays(self, py: Python<'_>, shapes: &[Vec<usize>]) -> Result<[Py<PyAny>; 15]> {
        fn array<T: numpy::Element>(
            py: Python<'_>,
            data: Vec<T>,
            shape: Option<&Vec<usize>>,
        ) -> Result<Py<PyAny>> {
            let shape = shape.cloned().unwrap_or_default();
            let a = numpy::ndarray::ArrayD::from_shape_vec(shape, data)
                .map_err(|e| Error::input(e.to_string()))?;
            Ok(a.into_pyarray(py).into_any().unbind())
        }
        let names: Vec<Bound<'_, PyString>> = self
            .status
            .iter()
            .map(|s| PyString::intern(py, s))
            .collect();
        let status = crate::args::asarray(names, STATUS_DTYPE, py)?;
        let [t, q, y, sat] = self.flags;
        let at = |k: usize| shapes.get(k);
        Ok([
            array(py, self.omega, at(0))?,
            array(py, self.tilt, at(1))?,
            array(py, self.thrust, at(2))?,
            array(py, self.achieved, at(3))?,
            status.unbind(),
            array(py, self.cost, at(5))?,
            array(py, self.wrench_error, at(6))?,
            array(py, self.iterations, at(7))?,
            array(py, self.violations, at(8))?,
            array(py, t, at(9))?,
            array(py, q, at(10))?,
            array(py, y, at(11))?,
            array(py, sat, at(12))?,
            array(py, self.speed_bound, at(13))?,
            array(py, self.tilt_bound, at(14))?,
        ])
    }
}

/// The arrays of an `out=` batch, checked (dtype, shape, layout, writeable, no shared
/// memory) before any row is solved, so a bad `out` leaves the allocator as it was.
fn checked_out<'py>(
    out: &Bound<'py, PyAny>,
    input: &Bound<'py, numpy::PyArray2<f64>>,
    rows: usize,
    shapes: &[Vec<usize>],
) -> Result<Bound<'py, PyTiltBatch>> {
    let b = out.cast::<PyTiltBatch>().cloned().map_err(|_| {
        Error::input(format!(
            "out must be a TiltBatchAllocation returned by allocate_batch, got {}",
            describe(out)
        ))
    })?;
    if b.get().rows != rows {
        return Err(Error::input(format!(
            "out holds {} rows, the commands {rows}",
            b.get().rows
        )));
    }
    let py = out.py();
    let mut ranges = vec![byte_range(input)];
    for ((array, (field, dtype, _)), shape) in
        b.get().arrays().into_iter().zip(TILT_FIELDS).zip(shapes)
    {
        let array = array.bind(py);
        let range = match dtype {
            "float64" => byte_range(&out_array::<f64>(array, field, dtype, shape)?),
            "uint32" => byte_range(&out_array::<u32>(array, field, dtype, shape)?),
            "bool" => byte_range(&out_array::<bool>(array, field, dtype, shape)?),
            _ => status_range(array, field, shape)?,
        };
        ranges.push(range);
    }
    if any_overlap(&ranges) {
        return Err(Error::input(
            "out must not share memory with the commands, nor its arrays with each other",
        ));
    }
    Ok(b)
}

/// The byte range of `out.status`, checked as a writeable `<U15` array of `shape`.
fn status_range(array: &Bound<'_, PyAny>, field: &str, shape: &[usize]) -> Result<(usize, usize)> {
    let untyped = array.cast::<numpy::PyUntypedArray>().ok();
    let fits = untyped.is_some_and(|a| {
        a.shape() == shape
            && a.is_c_contiguous()
            && a.dtype()
                .str()
                .is_ok_and(|s| s.to_string_lossy() == STATUS_DTYPE)
    }) && array.getattr("flags")?.getattr("writeable")?.is_truthy()?;
    match untyped.filter(|_| fits) {
        Some(a) => {
            let start: usize = array.getattr("ctypes")?.getattr("data")?.extract()?;
            Ok((start, start + a.len() * a.dtype().itemsize()))
        }
        None => Err(Error::input(format!(
            "out.{field} must be a C-contiguous, writeable {STATUS_DTYPE} array of shape {shape:?}"
        ))),
    }
}

/// Copies fresh `arrays` into `out`'s (already checked) arrays.
fn copy_into(py: Python<'_>, out: &PyTiltBatch, arrays: [Py<PyAny>; 15]) -> Result<()> {
    for (target, source) in out.arrays().into_iter().zip(arrays) {
        target
            .bind(py)
            .call_method1("__setitem__", (py.Ellipsis(), source))?;
    }
    Ok(())
}

/// The per-call bounds keywords of `allocate` and `allocate_batch`, each None, a scalar,
/// (n,) or, for a batch, (k, n).
struct BoundsArgs<'a, 'py> {
    speed_lower: Option<&'a Bound<'py, PyAny>>,
    speed_upper: Option<&'a Bound<'py, PyAny>>,
    tilt_lower: Option<&'a Bound<'py, PyAny>>,
    tilt_upper: Option<&'a Bound<'py, PyAny>>,
}

/// Per-call bounds read and checked: none given, one set for every row, or one per row.
enum CallBounds {
    Vehicle,
    Shared(Vec<RotorBounds>),
    PerRow(Vec<RotorBounds>),
}

impl CallBounds {
    fn as_batch(&self) -> BatchBounds<'_> {
        match self {
            Self::Vehicle => BatchBounds::Vehicle,
            Self::Shared(b) => BatchBounds::Shared(b),
            Self::PerRow(b) => BatchBounds::PerRow(b),
        }
    }
}

impl BoundsArgs<'_, '_> {
    /// Reads the keywords for `vehicle` (`rows`: a batch's row count, which allows (k, n)),
    /// the vehicle's own limits where one is None, and checks them (finite, lower ≤ upper,
    /// inside the rotor's limits) before anything is solved.
    fn read(&self, vehicle: &TiltRotorVehicle, rows: Option<usize>) -> Result<CallBounds> {
        let sides = [
            (self.speed_lower, "speed_lower"),
            (self.speed_upper, "speed_upper"),
            (self.tilt_lower, "tilt_lower"),
            (self.tilt_upper, "tilt_upper"),
        ];
        if sides.iter().all(|(ob, _)| given(*ob).is_none()) {
            return Ok(CallBounds::Vehicle);
        }
        let n = vehicle.len();
        let own: Vec<[f64; 4]> = vehicle
            .rotors()
            .iter()
            .map(|r| {
                let RotorBounds { speed, tilt } = RotorBounds::of(r);
                [speed[0], speed[1], tilt[0], tilt[1]]
            })
            .collect();
        let mut values = Vec::with_capacity(4);
        for (k, (ob, name)) in sides.into_iter().enumerate() {
            values.push(match given(ob) {
                Some(ob) => per_rotor(ob, name, n, rows)?,
                None => own
                    .iter()
                    .map(|o| o.get(k).copied().unwrap_or(0.0))
                    .collect(),
            });
        }
        let per_row = values.iter().any(|v| v.len() != n);
        let k = if per_row { rows.unwrap_or(1) } else { 1 };
        let at = |side: usize, j: usize| {
            let v = values.get(side).map_or(&[][..], Vec::as_slice);
            // A shared side (n values) repeats for every row.
            v.get(if v.len() == n { j % n.max(1) } else { j })
                .copied()
                .unwrap_or(f64::NAN)
        };
        let bounds: Vec<RotorBounds> = (0..k * n)
            .map(|j| RotorBounds {
                speed: [at(0, j), at(1, j)],
                tilt: [at(2, j), at(3, j)],
            })
            .collect();
        if per_row {
            for (r, row) in bounds.chunks(n.max(1)).enumerate() {
                check_rotor_bounds(vehicle, row, Some(r))?;
            }
            Ok(CallBounds::PerRow(bounds))
        } else {
            check_rotor_bounds(vehicle, &bounds, None)?;
            Ok(CallBounds::Shared(bounds))
        }
    }
}

fn tilt_one<A: TiltAllocate + Send>(
    allocator: &Mutex<A>,
    vehicle: &TiltRotorVehicle,
    ob: &Bound<'_, PyAny>,
    bounds: &BoundsArgs<'_, '_>,
) -> Result<PyTiltAllocation> {
    guarded(|| {
        let u = command::<6>(ob, WRENCH_LAYOUT)?;
        let bounds = bounds.read(vehicle, None)?;
        let b = bounds.as_batch().row(0, vehicle.len());
        let result = ob.py().detach(|| lock(allocator).allocate_within(&u, b))?;
        Ok(PyTiltAllocation(result))
    })
}

/// Every row of a batch, in stretches of at most `STRETCH` without the GIL, each holding the
/// allocator's lock; between them a pending Ctrl-C raises `KeyboardInterrupt`, with the
/// allocator left between two rows (and another thread's call may run there). Rows that are
/// independent (no smoothing) each start from the upright command, and from `PARALLEL_ROWS`
/// rows are split over threads (`split_rows`). With `out`, the results are copied into its
/// arrays, checked before the first row is solved.
fn tilt_many<A: TiltAllocate + Send>(
    allocator: &Mutex<A>,
    vehicle: &TiltRotorVehicle,
    ob: &Bound<'_, PyAny>,
    out: Option<&Bound<'_, PyAny>>,
    bounds: &BoundsArgs<'_, '_>,
) -> Result<Py<PyTiltBatch>> {
    let n = vehicle.len();
    guarded(|| {
        let py = ob.py();
        let input = commands::<6>(ob, WRENCH_LAYOUT)?;
        let wrenches = input.as_slice().map_err(PyErr::from)?.as_chunks::<6>().0;
        let rows = wrenches.len();
        // Every row is checked before the first solve, so a bad batch leaves the allocator's
        // state (its previous solution) as it was; so is `out`.
        tilt_qp::check_wrenches(wrenches)?;
        let bounds = bounds.read(vehicle, Some(rows))?;
        let bounds = bounds.as_batch();
        let shapes: Vec<Vec<usize>> = TILT_FIELDS
            .iter()
            .map(|(_, _, tail)| field_shape(rows, n, tail))
            .collect();
        let target = out
            .filter(|o| !o.is_none())
            .map(|o| checked_out(o, &input, rows, &shapes))
            .transpose()?;
        let mut cols = TiltColumns::with_rows(rows, n)?;
        let independent = lock(allocator).rows_independent();
        if independent && rows >= PARALLEL_ROWS {
            split_rows(py, allocator, n, (wrenches, bounds), &mut cols)?;
        }
        let mut done = cols.cost.len();
        while done < rows {
            let rest = wrenches.get(done..).unwrap_or_default();
            done += py.detach(|| {
                let mut allocator = lock(allocator);
                let mut out = TiltAllocation::new(n);
                let start = Instant::now();
                let mut solved = 0;
                for (j, u) in rest.iter().enumerate() {
                    let b = bounds.row(done + j, n);
                    if independent {
                        allocator.allocate_row_within_into(u, b, &mut out)?;
                    } else {
                        allocator.allocate_within_into(u, b, &mut out)?;
                    }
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
        let arrays = cols.into_arrays(py, &shapes)?;
        match target {
            Some(b) => {
                copy_into(py, b.get(), arrays)?;
                Ok(b.unbind())
            }
            None => Ok(Py::new(py, PyTiltBatch::from_arrays(arrays, rows))?),
        }
    })
}

/// Every row of a batch whose rows are independent, split over threads: one allocator state
/// per thread (the allocator itself, last, and fresh forks built once), in stretches of
/// `PARALLEL_PIECE` rows per state without the GIL, each holding the allocator's lock;
/// between them a pending Ctrl-C raises `KeyboardInterrupt`.
fn split_rows<A: TiltAllocate + Send>(
    py: Python<'_>,
    allocator: &Mutex<A>,
    n: usize,
    (wrenches, bounds): (&[[f64; 6]], BatchBounds<'_>),
    cols: &mut TiltColumns,
) -> Result<()> {
    let pieces = rayon::current_num_threads()
        .min(wrenches.len() / PARALLEL_PIECE)
        .max(1);
    let mut forks = py.detach(|| {
        let original = lock(allocator);
        (1..pieces)
            .map(|_| original.fork())
            .collect::<std::result::Result<Vec<A>, _>>()
    })?;
    for (s, stretch) in wrenches.chunks(pieces * PARALLEL_PIECE).enumerate() {
        let bounds = bounds.from_row(s * pieces * PARALLEL_PIECE, n);
        py.detach(|| {
            let mut original = lock(allocator);
            let mut states: Vec<&mut A> = forks
                .iter_mut()
                .chain(std::iter::once(&mut *original))
                .collect();
            let mut sinks = (0..pieces)
                .map(|_| TiltColumns::with_rows(PARALLEL_PIECE, n))
                .collect::<Result<Vec<_>>>()?;
            tilt_qp::allocate_split_within(
                &mut states,
                stretch,
                bounds,
                &mut sinks,
                TiltColumns::push,
            )?;
            for sink in &mut sinks {
                cols.append(sink);
            }
            Ok::<_, Error>(())
        })?;
        py.check_signals()?;
    }
    Ok(())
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
    active_set: Option<&'a Bound<'py, PyAny>>,
}

/// Largest number of polygon facets accepted.
const MAX_FACETS: i64 = 1024;
/// Chords of the polytope when `facets` is not given: within cos(ε_max/8) of the cone, 0.5 %
/// of thrust lost at ε_max = 0.6 rad.
const DEFAULT_FACETS: usize = 8;

fn given<'a, 'py>(ob: Option<&'a Bound<'py, PyAny>>) -> Option<&'a Bound<'py, PyAny>> {
    ob.filter(|o| !o.is_none())
}

impl SettingsArgs<'_, '_> {
    fn read(&self) -> Result<TiltSettings> {
        let d = TiltSettings::default();
        let facets = match given(self.facets) {
            Some(f) => Some(usize::try_from(integer(f, "facets", 1, MAX_FACETS)?).unwrap_or(1)),
            None => None,
        };
        let polytope = match given(self.thrust_set) {
            Some(s) => choice(s, "thrust_set", &["soc", "polytope"])? == "polytope",
            None => false,
        };
        let thrust_set = match (polytope, facets) {
            (true, facets) => ThrustSet::Polytope {
                facets: facets.unwrap_or(DEFAULT_FACETS),
            },
            (false, None) => ThrustSet::Soc,
            // The cone has no facets: refuse rather than ignore them.
            (false, Some(f)) => {
                return Err(Error::parameter(format!(
                    "facets = {f} applies to thrust_set=\"polytope\" only (the thrust set is \
                     the exact cone \"soc\"): pass thrust_set=\"polytope\" or drop facets"
                )))
            }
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
            active_set: given(self.active_set)
                .map_or(Ok(d.active_set), |s| flag(s, "active_set"))?,
        })
    }
}

/// `name(TiltRotorVehicle(n=…), thrust_set=…, …)` with every setting.
fn settings_repr(name: &str, n: usize, s: &TiltSettings) -> String {
    let facets = match s.thrust_set {
        ThrustSet::Polytope { facets } => format!(", facets={facets}"),
        ThrustSet::Soc => String::new(),
    };
    let rotor_weights = if s.rotor_weights.is_empty() {
        "None".to_string()
    } else {
        format!("{:?}", s.rotor_weights)
    };
    let time_limit = if s.time_limit.is_finite() {
        format!("{:?}", s.time_limit)
    } else {
        "None".to_string()
    };
    let py_bool = |b: bool| if b { "True" } else { "False" };
    format!(
        "{name}(TiltRotorVehicle(n={n}), thrust_set={:?}{facets}, rotor_weights={rotor_weights}, \
         smoothing={:?}, wrench_weights={:?}, regularization={:?}, max_iter={}, tolerance={:?}, \
         time_limit={time_limit}, shortcut={}, refinement={}, active_set={})",
        s.thrust_set.name(),
        s.smoothing,
        s.wrench_weights,
        s.regularization,
        s.max_iter,
        s.tolerance,
        py_bool(s.shortcut),
        py_bool(s.refinement),
        py_bool(s.active_set)
    )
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
    kwargs.set_item("active_set", s.active_set)?;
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
                                shortcut = None, refinement = None, active_set = None),
                   text_signature = "(vehicle, thrust_set='soc', facets=None, *, rotor_weights=None, \
                                     smoothing=0.0, wrench_weights=None, regularization=1e-06, \
                                     max_iter=100, tolerance=1e-08, time_limit=None, \
                                     shortcut=True, refinement=False, active_set=True)")]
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
                active_set: Option<&Bound<'_, PyAny>>,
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
                    active_set,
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
            /// The polytope's chords, or None for the cone.
            #[getter]
            fn facets(&self) -> Option<usize> {
                match self.settings.thrust_set {
                    ThrustSet::Polytope { facets } => Some(facets),
                    ThrustSet::Soc => None,
                }
            }
            /// w_i of Σ w_i |f_i|², shape (n,) (all 1 unless given).
            #[getter]
            fn rotor_weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                let n = self.vehicle.len();
                let w = &self.settings.rotor_weights;
                PyArray1::from_iter(py, (0..n).map(|i| w.get(i).copied().unwrap_or(1.0)))
            }
            /// λ of λ|x − x_prev|² (0: off).
            #[getter]
            fn smoothing(&self) -> f64 {
                self.settings.smoothing
            }
            /// W of the fallback and of wrench_error, [fx, fy, fz, tx, ty, tz], shape (6,).
            #[getter]
            fn wrench_weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
                PyArray1::from_slice(py, &self.settings.wrench_weights)
            }
            /// ρ of the fallback's ρ Σ w_i |f_i|².
            #[getter]
            fn regularization(&self) -> f64 {
                self.settings.regularization
            }
            /// Clarabel's iteration limit.
            #[getter]
            fn max_iter(&self) -> u32 {
                self.settings.max_iter
            }
            /// Clarabel's gap and feasibility tolerance.
            #[getter]
            fn tolerance(&self) -> f64 {
                self.settings.tolerance
            }
            /// Time limit per solve, s, or None for none.
            #[getter]
            fn time_limit(&self) -> Option<f64> {
                self.settings.time_limit.is_finite().then_some(self.settings.time_limit)
            }
            /// Whether the closed-form optimum is tried first.
            #[getter]
            fn shortcut(&self) -> bool {
                self.settings.shortcut
            }
            /// Whether Clarabel refines each KKT solve.
            #[getter]
            fn refinement(&self) -> bool {
                self.settings.refinement
            }
            /// Whether the dense dual active-set method solves first (Clarabel only when it
            /// fails): the polytope's programs directly, the cone's by moving tangents.
            #[getter]
            fn active_set(&self) -> bool {
                self.settings.active_set
            }
            /// The limit flags' relative tolerance: max(1e-6, 100 × tolerance) of each
            /// wrench component's reach (the solver stops within `tolerance`).
            #[getter]
            fn limit_tolerance(&self) -> f64 {
                lock(&self.solver).limit_tolerance()
            }
            /// Forgets the previous command (and so the smoothing's reference): the next call
            /// gives what a fresh allocator's first call gives.
            fn reset(&self, py: Python<'_>) {
                py.detach(|| lock(&self.solver).reset());
            }
            /// The TiltRotorVehicle allocated for.
            #[getter]
            fn vehicle(&self) -> PyTiltRotorVehicle {
                PyTiltRotorVehicle(self.vehicle.clone())
            }
            /// Allocates one wrench [fx, fy, fz, tx, ty, tz] (N, N·m): a TiltAllocation. Not
            /// producible is not an error: the fallback's closest wrench, status "saturated".
            /// speed_lower, speed_upper (rad/s), tilt_lower, tilt_upper (rad): per-call bounds
            /// on each rotor's speed and tilt (None, a scalar or (n,); None: the rotor's own
            /// limit), inside the rotor's limits; the convex set C is built on them (a rate
            /// limit gives them through rate_bounds). None given: exactly as without them.
            #[pyo3(signature = (command, *, speed_lower = None, speed_upper = None,
                                tilt_lower = None, tilt_upper = None),
                   text_signature = "($self, command, *, speed_lower=None, speed_upper=None, \
                                     tilt_lower=None, tilt_upper=None)")]
            fn allocate(
                &self,
                command: &Bound<'_, PyAny>,
                speed_lower: Option<&Bound<'_, PyAny>>,
                speed_upper: Option<&Bound<'_, PyAny>>,
                tilt_lower: Option<&Bound<'_, PyAny>>,
                tilt_upper: Option<&Bound<'_, PyAny>>,
            ) -> Result<PyTiltAllocation> {
                let bounds = BoundsArgs { speed_lower, speed_upper, tilt_lower, tilt_upper };
                tilt_one(&self.solver, &self.vehicle, command, &bounds)
            }
            /// Allocates every row of `commands` (shape (k, 6)) in order, as `allocate` would
            /// one after the other: a TiltBatchAllocation. `out`: a TiltBatchAllocation of k
            /// rows (for this vehicle) to write into and return instead of a fresh one
            /// (checked before the first row: dtype, shape, layout, no shared memory).
            /// Ctrl-C interrupts it between rows; another thread sharing this allocator may
            /// run between its 20 ms stretches. speed_lower, speed_upper, tilt_lower,
            /// tilt_upper: as for allocate, or (k, n) for one set of bounds per row.
            #[pyo3(signature = (commands, out = None, *, speed_lower = None, speed_upper = None,
                                tilt_lower = None, tilt_upper = None),
                   text_signature = "($self, commands, out=None, *, speed_lower=None, \
                                     speed_upper=None, tilt_lower=None, tilt_upper=None)")]
            fn allocate_batch(
                &self,
                commands: &Bound<'_, PyAny>,
                out: Option<&Bound<'_, PyAny>>,
                speed_lower: Option<&Bound<'_, PyAny>>,
                speed_upper: Option<&Bound<'_, PyAny>>,
                tilt_lower: Option<&Bound<'_, PyAny>>,
                tilt_upper: Option<&Bound<'_, PyAny>>,
            ) -> Result<Py<PyTiltBatch>> {
                let bounds = BoundsArgs { speed_lower, speed_upper, tilt_lower, tilt_upper };
                tilt_many(&self.solver, &self.vehicle, commands, out, &bounds)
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
                settings_repr($name, self.vehicle.len(), &self.settings)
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

vehicle: a TiltRotorVehicle. thrust_set: \"soc\" (the default: the exact cone
|f| ≤ k_f ω_max², so every speed the rotors have is usable) or \"polytope\" (an inscribed
polygon of `facets` chords, default 8: conservative, it gives up a little thrust between
its vertices). facets with \"soc\" is refused (InvalidParameterError), not ignored.
rotor_weights: w_i of the cost Σ w_i |f_i|² (default all 1: every rotor's thrust costs
the same). smoothing: λ of λ|x − x_prev|² (default 0: no pull towards the previous command,
so each command is allocated on its own). wrench_weights: W of the fallback and of
wrench_error, [fx, fy, fz, tx, ty, tz] (default torques 10× forces: beyond reach, attitude
is kept before translation). regularization: ρ (1e-6: keeps the fallback strictly convex,
far too small to move a solution). max_iter (100), tolerance (1e-8), time_limit (s, None:
none): Clarabel's limits. shortcut: try the closed-form optimum first (default on: exact
when it lies in C, and then no program is solved). refinement: Clarabel's iterative
refinement (off: same accuracy here, a third faster). active_set: solve first with the
warm-started dual active-set method, Clarabel only when it fails (default on; off:
Clarabel alone, for comparison): the polytope's programs directly, the cone's by tangents
of an outer polytope moved as in sequential quadratic programming. Each setting is readable
as a property of the same name.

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
    /// Allocates one wrench [fx, fy, fz, tx, ty, tz]: a TiltAllocation, speeds and tilts
    /// clipped to the per-call bounds (as for TiltAllocator.allocate) or the rotors' limits.
    #[pyo3(signature = (command, *, speed_lower = None, speed_upper = None,
                        tilt_lower = None, tilt_upper = None),
           text_signature = "($self, command, *, speed_lower=None, speed_upper=None, \
                             tilt_lower=None, tilt_upper=None)")]
    fn allocate(
        &self,
        command: &Bound<'_, PyAny>,
        speed_lower: Option<&Bound<'_, PyAny>>,
        speed_upper: Option<&Bound<'_, PyAny>>,
        tilt_lower: Option<&Bound<'_, PyAny>>,
        tilt_upper: Option<&Bound<'_, PyAny>>,
    ) -> Result<PyTiltAllocation> {
        let bounds = BoundsArgs {
            speed_lower,
            speed_upper,
            tilt_lower,
            tilt_upper,
        };
        tilt_one(&self.solver, &self.vehicle, command, &bounds)
    }
    /// Allocates every row of `commands` (shape (k, 6)): a TiltBatchAllocation; `out` and
    /// the per-call bounds as for TiltAllocator.allocate_batch.
    #[pyo3(signature = (commands, out = None, *, speed_lower = None, speed_upper = None,
                        tilt_lower = None, tilt_upper = None),
           text_signature = "($self, commands, out=None, *, speed_lower=None, \
                             speed_upper=None, tilt_lower=None, tilt_upper=None)")]
    fn allocate_batch(
        &self,
        commands: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
        speed_lower: Option<&Bound<'_, PyAny>>,
        speed_upper: Option<&Bound<'_, PyAny>>,
        tilt_lower: Option<&Bound<'_, PyAny>>,
        tilt_upper: Option<&Bound<'_, PyAny>>,
    ) -> Result<Py<PyTiltBatch>> {
        let bounds = BoundsArgs {
            speed_lower,
            speed_upper,
            tilt_lower,
            tilt_upper,
        };
        tilt_many(&self.solver, &self.vehicle, commands, out, &bounds)
    }
    /// W of wrench_error: the solver methods' default, torques 10× forces, shape (6,).
    #[getter]
    fn wrench_weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &lock(&self.solver).wrench_weights())
    }
    /// The limit flags' relative tolerance, 1e-9 (a closed form: rounding only).
    #[getter]
    fn limit_tolerance(&self) -> f64 {
        lock(&self.solver).limit_tolerance()
    }
    /// Stateless: does nothing (for the same interface as the solver methods).
    fn reset(&self) {
        lock(&self.solver).reset();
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
