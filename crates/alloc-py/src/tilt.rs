//! Vectoring-rotor multicopters: `Rotor`, `TiltRotorVehicle`, the three allocators and
//! their results.

use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyString;
use tilt_qp::{
    Rotor, ThrustSet, TiltAllocate, TiltAllocation, TiltAllocator, TiltPseudoInverse, TiltRelaxed,
    TiltRotorVehicle, TiltSettings,
};

use crate::convert::{command, commands, real};
use crate::errors::{tilt_to_py, InvalidInputError, InvalidParameterError};

const WRENCH_LAYOUT: &str = "[fx, fy, fz, tx, ty, tz]";

#[pyclass(frozen, eq, name = "Rotor", module = "alloc._alloc")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyRotor(Rotor);

#[pymethods]
impl PyRotor {
    #[new]
    #[pyo3(signature = (position, *, kf, kt, omega_min, omega_max, tilt_max, spin, orientation = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        position: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        kt: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
        tilt_max: &Bound<'_, PyAny>,
        spin: &Bound<'_, PyAny>,
        orientation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let position = command::<3>(position, "[x, y, z]")?;
        let orientation = match orientation {
            Some(ob) => {
                let rows = commands::<3>(ob, "x_r, y_r, z_r")?;
                let flat = rows.as_slice()?;
                if flat.len() != 9 {
                    return Err(InvalidInputError::new_err(
                        "orientation must have shape (3, 3)",
                    ));
                }
                [
                    [flat[0], flat[1], flat[2]],
                    [flat[3], flat[4], flat[5]],
                    [flat[6], flat[7], flat[8]],
                ]
            }
            None => Rotor::radial_orientation(position).ok_or_else(|| {
                InvalidParameterError::new_err(
                    "a rotor on the z axis needs an explicit orientation",
                )
            })?,
        };
        Ok(Self(Rotor {
            position,
            orientation,
            spin: real(spin, "spin")?,
            kf: real(kf, "kf")?,
            kt: real(kt, "kt")?,
            omega_min: real(omega_min, "omega_min")?,
            omega_max: real(omega_max, "omega_max")?,
            tilt_max: real(tilt_max, "tilt_max")?,
        }))
    }

    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.position)
    }
    #[getter]
    fn orientation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_fn((3, 3), |(r, c)| self.0.orientation[r][c]).into_pyarray(py)
    }
    #[getter]
    fn spin(&self) -> f64 {
        self.0.spin
    }
    #[getter]
    fn kf(&self) -> f64 {
        self.0.kf
    }
    #[getter]
    fn kt(&self) -> f64 {
        self.0.kt
    }
    #[getter]
    fn omega_min(&self) -> f64 {
        self.0.omega_min
    }
    #[getter]
    fn omega_max(&self) -> f64 {
        self.0.omega_max
    }
    #[getter]
    fn tilt_max(&self) -> f64 {
        self.0.tilt_max
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "Rotor(position={:?}, kf={:?}, kt={:?}, omega_min={:?}, omega_max={:?}, tilt_max={:?}, spin={:?})",
            r.position, r.kf, r.kt, r.omega_min, r.omega_max, r.tilt_max, r.spin
        )
    }
}

#[pyclass(frozen, name = "TiltRotorVehicle", module = "alloc._alloc")]
pub(crate) struct PyTiltRotorVehicle(TiltRotorVehicle);

#[pymethods]
impl PyTiltRotorVehicle {
    #[new]
    fn new(rotors: Vec<PyRef<'_, PyRotor>>) -> PyResult<Self> {
        TiltRotorVehicle::new(rotors.iter().map(|r| r.0.clone()).collect())
            .map(Self)
            .map_err(tilt_to_py)
    }

    #[staticmethod]
    #[pyo3(signature = (n, arm, kf, kt, omega_min, omega_max, tilt_max))]
    #[allow(clippy::too_many_arguments)]
    fn regular(
        n: usize,
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        kt: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
        tilt_max: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        TiltRotorVehicle::regular(
            n,
            real(arm, "arm")?,
            real(kf, "kf")?,
            real(kt, "kt")?,
            real(omega_min, "omega_min")?,
            real(omega_max, "omega_max")?,
            real(tilt_max, "tilt_max")?,
        )
        .map(Self)
        .map_err(tilt_to_py)
    }

    #[staticmethod]
    fn nery_bezerra_santos() -> Self {
        Self(TiltRotorVehicle::nery_bezerra_santos())
    }

    #[getter]
    fn n(&self) -> usize {
        self.0.len()
    }
    #[getter]
    fn rotors(&self) -> Vec<PyRotor> {
        self.0.rotors().iter().cloned().map(PyRotor).collect()
    }
    #[getter]
    fn effectiveness_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let g = self.0.effectiveness();
        Array2::from_shape_fn((6, g.ncols()), |(r, c)| g[(r, c)]).into_pyarray(py)
    }
    fn __len__(&self) -> usize {
        self.0.len()
    }
    fn __repr__(&self) -> String {
        format!("TiltRotorVehicle(n={})", self.0.len())
    }
}

/// One vectoring-rotor allocation.
#[pyclass(frozen, name = "TiltAllocation", module = "alloc._alloc")]
pub(crate) struct PyTiltAllocation(TiltAllocation);

#[pymethods]
impl PyTiltAllocation {
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.omega)
    }
    #[getter]
    fn tilt<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.tilt)
    }
    #[getter]
    fn thrust<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_fn((self.0.thrust.len(), 2), |(i, k)| self.0.thrust[i][k])
            .into_pyarray(py)
    }
    #[getter]
    fn achieved<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.achieved)
    }
    #[getter]
    fn status(&self) -> &'static str {
        self.0.status.name()
    }
    #[getter]
    fn cost(&self) -> f64 {
        self.0.cost
    }
    #[getter]
    fn iterations(&self) -> u32 {
        self.0.iterations
    }
    #[getter]
    fn violations(&self) -> u32 {
        self.0.violations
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

/// Vectoring-rotor allocations of a batch, one row per command.
#[pyclass(frozen, name = "TiltBatchAllocation", module = "alloc._alloc")]
pub(crate) struct PyTiltBatch {
    #[pyo3(get)]
    omega: Py<PyArray2<f64>>,
    #[pyo3(get)]
    tilt: Py<PyArray2<f64>>,
    #[pyo3(get)]
    thrust: Py<PyArray3<f64>>,
    #[pyo3(get)]
    achieved: Py<PyArray2<f64>>,
    #[pyo3(get)]
    status: Py<PyAny>,
    #[pyo3(get)]
    cost: Py<PyArray1<f64>>,
    #[pyo3(get)]
    iterations: Py<PyArray1<u32>>,
    #[pyo3(get)]
    violations: Py<PyArray1<u32>>,
    rows: usize,
}

#[pymethods]
impl PyTiltBatch {
    fn __len__(&self) -> usize {
        self.rows
    }
    fn __repr__(&self) -> String {
        format!("TiltBatchAllocation(rows={})", self.rows)
    }
}

fn tilt_one(
    allocator: &mut impl TiltAllocate,
    ob: &Bound<'_, PyAny>,
) -> PyResult<PyTiltAllocation> {
    let u = command::<6>(ob, WRENCH_LAYOUT)?;
    allocator
        .allocate(&u)
        .map(PyTiltAllocation)
        .map_err(tilt_to_py)
}

fn tilt_many(
    allocator: &mut (impl TiltAllocate + Send),
    ob: &Bound<'_, PyAny>,
) -> PyResult<PyTiltBatch> {
    let py = ob.py();
    let input = commands::<6>(ob, WRENCH_LAYOUT)?;
    let rows = input.shape()[0];
    let n = allocator.vehicle().len();
    let wrenches = input.as_slice()?.as_chunks::<6>().0;
    // Every row is checked before the first solve, so a bad batch leaves the allocator's
    // state (its previous solution) as it was.
    tilt_qp::check_wrenches(wrenches).map_err(tilt_to_py)?;
    // Solved with the GIL released into buffers sized once for the whole batch (nothing is
    // allocated per row), then handed to NumPy without a copy.
    let mut cols = TiltColumns::with_rows(rows, n);
    py.detach(|| {
        let mut out = TiltAllocation::new(n);
        for u in wrenches {
            allocator.allocate_into(u, &mut out)?;
            cols.push(&out);
        }
        Ok(())
    })
    .map_err(tilt_to_py)?;
    let names: Vec<Bound<'_, PyString>> = cols
        .status
        .iter()
        .map(|s| PyString::intern(py, s))
        .collect();
    let status = py
        .import("numpy")?
        .getattr("asarray")?
        .call1((names, "U"))?;
    let shape_err = |e: numpy::ndarray::ShapeError| InvalidInputError::new_err(e.to_string());
    Ok(PyTiltBatch {
        omega: Array2::from_shape_vec((rows, n), cols.omega)
            .map_err(shape_err)?
            .into_pyarray(py)
            .unbind(),
        tilt: Array2::from_shape_vec((rows, n), cols.tilt)
            .map_err(shape_err)?
            .into_pyarray(py)
            .unbind(),
        thrust: Array3::from_shape_vec((rows, n, 2), cols.thrust)
            .map_err(shape_err)?
            .into_pyarray(py)
            .unbind(),
        achieved: Array2::from_shape_vec((rows, 6), cols.achieved)
            .map_err(shape_err)?
            .into_pyarray(py)
            .unbind(),
        status: status.unbind(),
        cost: Array1::from_vec(cols.cost).into_pyarray(py).unbind(),
        iterations: Array1::from_vec(cols.iterations).into_pyarray(py).unbind(),
        violations: Array1::from_vec(cols.violations).into_pyarray(py).unbind(),
        rows,
    })
}

/// A batch's results, column by column, row-major.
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
    fn with_rows(rows: usize, n: usize) -> Self {
        Self {
            omega: Vec::with_capacity(rows * n),
            tilt: Vec::with_capacity(rows * n),
            thrust: Vec::with_capacity(rows * n * 2),
            achieved: Vec::with_capacity(rows * 6),
            status: Vec::with_capacity(rows),
            cost: Vec::with_capacity(rows),
            iterations: Vec::with_capacity(rows),
            violations: Vec::with_capacity(rows),
        }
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
}

/// Solver and fallback settings shared by `TiltAllocator` and `TiltRelaxed`.
#[allow(clippy::too_many_arguments)]
fn settings(
    thrust_set: &str,
    facets: usize,
    rotor_weights: Option<Vec<f64>>,
    smoothing: f64,
    wrench_weights: Option<[f64; 6]>,
    regularization: f64,
    max_iter: u32,
    tolerance: f64,
    time_limit: Option<f64>,
    shortcut: bool,
    refinement: bool,
) -> PyResult<TiltSettings> {
    let thrust_set = match thrust_set {
        "soc" => ThrustSet::Soc,
        "polytope" => ThrustSet::Polytope { facets },
        other => {
            return Err(InvalidParameterError::new_err(format!(
                "thrust_set must be \"soc\" or \"polytope\", got {other:?}"
            )))
        }
    };
    let defaults = TiltSettings::default();
    Ok(TiltSettings {
        thrust_set,
        rotor_weights: rotor_weights.unwrap_or_default(),
        smoothing,
        wrench_weights: wrench_weights.unwrap_or(defaults.wrench_weights),
        regularization,
        max_iter,
        tolerance,
        time_limit: time_limit.unwrap_or(f64::INFINITY),
        shortcut,
        refinement,
    })
}

/// A solver-backed allocator class: the same constructor (settings) and methods.
macro_rules! solver_allocator {
    ($class:ident, $name:literal, $inner:ident) => {
        #[pyclass(name = $name, module = "alloc._alloc")]
        pub(crate) struct $class($inner);

        #[pymethods]
        impl $class {
            #[new]
            #[pyo3(signature = (vehicle, thrust_set = "soc", facets = 8, *, rotor_weights = None,
                                smoothing = 0.0, wrench_weights = None, regularization = 1e-6,
                                max_iter = 100, tolerance = 1e-8, time_limit = None, shortcut = true,
                                refinement = false))]
            #[allow(clippy::too_many_arguments)]
            fn new(
                vehicle: PyRef<'_, PyTiltRotorVehicle>,
                thrust_set: &str,
                facets: usize,
                rotor_weights: Option<Vec<f64>>,
                smoothing: f64,
                wrench_weights: Option<[f64; 6]>,
                regularization: f64,
                max_iter: u32,
                tolerance: f64,
                time_limit: Option<f64>,
                shortcut: bool,
                refinement: bool,
            ) -> PyResult<Self> {
                let s = settings(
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
                )?;
                $inner::new(vehicle.0.clone(), s).map(Self).map_err(tilt_to_py)
            }
            #[getter]
            fn thrust_set(&self) -> &'static str {
                self.0.settings().thrust_set.name()
            }
            #[getter]
            fn vehicle(&self) -> PyTiltRotorVehicle {
                PyTiltRotorVehicle(self.0.vehicle().clone())
            }
            fn allocate(&mut self, command: &Bound<'_, PyAny>) -> PyResult<PyTiltAllocation> {
                tilt_one(&mut self.0, command)
            }
            fn allocate_batch(&mut self, commands: &Bound<'_, PyAny>) -> PyResult<PyTiltBatch> {
                tilt_many(&mut self.0, commands)
            }
        }
    };
}

solver_allocator!(PyTiltAllocator, "TiltAllocator", TiltAllocator);
solver_allocator!(PyTiltRelaxed, "TiltRelaxed", TiltRelaxed);

#[pyclass(name = "TiltPseudoInverse", module = "alloc._alloc")]
pub(crate) struct PyTiltPseudoInverse(TiltPseudoInverse);

#[pymethods]
impl PyTiltPseudoInverse {
    #[new]
    fn new(vehicle: PyRef<'_, PyTiltRotorVehicle>) -> Self {
        Self(TiltPseudoInverse::new(vehicle.0.clone()))
    }
    #[getter]
    fn vehicle(&self) -> PyTiltRotorVehicle {
        PyTiltRotorVehicle(self.0.vehicle().clone())
    }
    fn allocate(&mut self, command: &Bound<'_, PyAny>) -> PyResult<PyTiltAllocation> {
        tilt_one(&mut self.0, command)
    }
    fn allocate_batch(&mut self, commands: &Bound<'_, PyAny>) -> PyResult<PyTiltBatch> {
        tilt_many(&mut self.0, commands)
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRotor>()?;
    m.add_class::<PyTiltRotorVehicle>()?;
    m.add_class::<PyTiltAllocation>()?;
    m.add_class::<PyTiltBatch>()?;
    m.add_class::<PyTiltAllocator>()?;
    m.add_class::<PyTiltRelaxed>()?;
    m.add_class::<PyTiltPseudoInverse>()?;
    Ok(())
}
