//! Planar hexacopter: `Hexacopter`, `WCA`, `CCA`, their results and `reachable`.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods, ToPyArray};
use pyo3::prelude::*;
use wca_core::{Allocation, Allocator, BatchOutput, Cca, Hexacopter, Reachable, Wca, WcaMode};

use crate::convert::{command, commands, real};
use crate::errors::{to_py, InvalidInputError, InvalidParameterError};

const COMMAND_LAYOUT: &str = "[T, L, M, N]";
/// Batches from this many rows are split over threads, in chunks of `PARALLEL_CHUNK`
/// (see BENCHMARKS.md for where the split starts to pay).
const PARALLEL_ROWS: usize = 1 << 14;
const PARALLEL_CHUNK: usize = 1 << 13;

#[pyclass(frozen, eq, name = "Hexacopter", module = "alloc._alloc")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyHexacopter(Hexacopter);

#[pymethods]
impl PyHexacopter {
    #[new]
    #[pyo3(signature = (*, mu, kappa, arm, omega_min, omega_max))]
    fn new(
        mu: &Bound<'_, PyAny>,
        kappa: &Bound<'_, PyAny>,
        arm: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        Hexacopter::new(
            real(mu, "mu")?,
            real(kappa, "kappa")?,
            real(arm, "arm")?,
            real(omega_min, "omega_min")?,
            real(omega_max, "omega_max")?,
        )
        .map(Self)
        .map_err(to_py)
    }

    #[staticmethod]
    fn ducard_hua_2023() -> Self {
        Self(Hexacopter::ducard_hua_2023())
    }

    #[getter]
    fn mu(&self) -> f64 {
        self.0.mu()
    }
    #[getter]
    fn kappa(&self) -> f64 {
        self.0.kappa()
    }
    #[getter]
    fn arm(&self) -> f64 {
        self.0.arm()
    }
    #[getter]
    fn omega_min(&self) -> f64 {
        self.0.omega_min()
    }
    #[getter]
    fn omega_max(&self) -> f64 {
        self.0.omega_max()
    }
    #[getter]
    fn thrust_min(&self) -> f64 {
        self.0.thrust_min()
    }
    #[getter]
    fn thrust_max(&self) -> f64 {
        self.0.thrust_max()
    }
    #[getter]
    fn yaw_torque_max(&self) -> f64 {
        self.0.yaw_torque_max()
    }
    #[getter]
    fn allocation_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let a = self.0.allocation_matrix();
        PyArray2::from_owned_array(
            py,
            numpy::ndarray::Array2::from_shape_fn((4, 6), |(r, c)| a[r][c]),
        )
    }

    fn __repr__(&self) -> String {
        let h = &self.0;
        format!(
            "Hexacopter(mu={:?}, kappa={:?}, arm={:?}, omega_min={:?}, omega_max={:?})",
            h.mu(),
            h.kappa(),
            h.arm(),
            h.omega_min(),
            h.omega_max()
        )
    }
}

/// One allocation; arrays are made on access.
#[pyclass(frozen, name = "Allocation", module = "alloc._alloc")]
pub(crate) struct PyAllocation(Allocation);

#[pymethods]
impl PyAllocation {
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.omega.to_pyarray(py)
    }
    #[getter]
    fn omega_sq<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.omega_sq.to_pyarray(py)
    }
    #[getter]
    fn achieved<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.achieved.to_pyarray(py)
    }
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.weights.to_pyarray(py)
    }
    #[getter]
    fn saturated(&self) -> bool {
        self.0.saturated
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "Allocation(omega={:?}, achieved={:?}, weights={:?}, saturated={})",
            r.omega,
            r.achieved,
            r.weights,
            if r.saturated { "True" } else { "False" }
        )
    }
}

/// A batch of allocations, one row per command.
#[pyclass(frozen, name = "BatchAllocation", module = "alloc._alloc")]
pub(crate) struct PyBatchAllocation {
    #[pyo3(get)]
    omega: Py<PyArray2<f64>>,
    #[pyo3(get)]
    omega_sq: Py<PyArray2<f64>>,
    #[pyo3(get)]
    achieved: Py<PyArray2<f64>>,
    #[pyo3(get)]
    weights: Py<PyArray2<f64>>,
    #[pyo3(get)]
    saturated: Py<PyArray1<bool>>,
    rows: usize,
}

#[pymethods]
impl PyBatchAllocation {
    fn __len__(&self) -> usize {
        self.rows
    }
    fn __repr__(&self) -> String {
        format!("BatchAllocation(rows={})", self.rows)
    }
}

fn allocate_one(allocator: &impl Allocator, ob: &Bound<'_, PyAny>) -> PyResult<PyAllocation> {
    let v = command::<4>(ob, COMMAND_LAYOUT)?;
    allocator.allocate(v).map(PyAllocation).map_err(to_py)
}

impl PyBatchAllocation {
    fn zeros(py: Python<'_>, rows: usize) -> Self {
        Self {
            omega: PyArray2::<f64>::zeros(py, [rows, 6], false).unbind(),
            omega_sq: PyArray2::<f64>::zeros(py, [rows, 6], false).unbind(),
            achieved: PyArray2::<f64>::zeros(py, [rows, 4], false).unbind(),
            weights: PyArray2::<f64>::zeros(py, [rows, 3], false).unbind(),
            saturated: PyArray1::<bool>::from_vec(py, vec![false; rows]).unbind(),
            rows,
        }
    }
}

fn allocate_many(
    allocator: &(impl Allocator + Sync),
    ob: &Bound<'_, PyAny>,
    out: Option<&Bound<'_, PyAny>>,
) -> PyResult<Py<PyBatchAllocation>> {
    let py = ob.py();
    let input = commands::<4>(ob, COMMAND_LAYOUT)?;
    let rows = input.shape()[0];
    let out = out
        .map(|o| {
            o.cast::<PyBatchAllocation>().cloned().map_err(|_| {
                InvalidInputError::new_err(
                    "out must be a BatchAllocation returned by allocate_batch",
                )
            })
        })
        .transpose()?;
    let target = match out {
        None => Py::new(py, PyBatchAllocation::zeros(py, rows))?,
        Some(o) if o.get().rows == rows => o.unbind(),
        Some(o) => {
            return Err(InvalidInputError::new_err(format!(
                "out holds {} rows, the commands {rows}",
                o.get().rows
            )))
        }
    };
    let b = target.get();
    let shared = |_| InvalidInputError::new_err("out must not share memory with the commands");
    let (omega, omega_sq, achieved, weights, saturated) = (
        b.omega.bind(py),
        b.omega_sq.bind(py),
        b.achieved.bind(py),
        b.weights.bind(py),
        b.saturated.bind(py),
    );
    let (mut w_omega, mut w_omega_sq, mut w_achieved, mut w_weights, mut w_saturated) = (
        omega.try_readwrite().map_err(shared)?,
        omega_sq.try_readwrite().map_err(shared)?,
        achieved.try_readwrite().map_err(shared)?,
        weights.try_readwrite().map_err(shared)?,
        saturated.try_readwrite().map_err(shared)?,
    );
    let slices = (
        input.as_slice()?,
        w_omega.as_slice_mut()?,
        w_omega_sq.as_slice_mut()?,
        w_achieved.as_slice_mut()?,
        w_weights.as_slice_mut()?,
        w_saturated.as_slice_mut()?,
    );
    py.detach(|| {
        let (cmds, o, osq, ach, w, sat) = slices;
        let out = BatchOutput {
            omega: o.as_chunks_mut().0,
            omega_sq: osq.as_chunks_mut().0,
            achieved: ach.as_chunks_mut().0,
            weights: w.as_chunks_mut().0,
            saturated: sat,
        };
        let cmds = cmds.as_chunks().0;
        if cmds.len() >= PARALLEL_ROWS {
            wca_core::allocate_batch_parallel(allocator, cmds, out, PARALLEL_CHUNK)
        } else {
            allocator.allocate_batch(cmds, out)
        }
    })
    .map_err(to_py)?;
    Ok(target)
}

#[pyclass(frozen, name = "WCA", module = "alloc._alloc")]
pub(crate) struct PyWca(Wca);

#[pymethods]
impl PyWca {
    #[new]
    #[pyo3(signature = (vehicle, yaw_reserve = None, mode = None))]
    fn new(
        vehicle: PyRef<'_, PyHexacopter>,
        yaw_reserve: Option<&Bound<'_, PyAny>>,
        mode: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let yaw_reserve = yaw_reserve
            .map(|y| real(y, "yaw_reserve"))
            .transpose()?
            .unwrap_or(0.0);
        let mode = match mode {
            None => WcaMode::default(),
            Some(m) => {
                let name: String = m.extract().map_err(|_| {
                    InvalidParameterError::new_err(
                        "mode must be a str: \"interpolated\" or \"edge\"",
                    )
                })?;
                name.parse()
                    .map_err(|e| InvalidParameterError::new_err(format!("{e}, got {name:?}")))?
            }
        };
        Wca::new(vehicle.0, yaw_reserve, mode)
            .map(Self)
            .map_err(to_py)
    }

    #[getter]
    fn vehicle(&self) -> PyHexacopter {
        PyHexacopter(*self.0.vehicle())
    }
    #[getter]
    fn yaw_reserve(&self) -> f64 {
        self.0.envelope().yaw_max()
    }
    #[getter]
    fn mode(&self) -> &'static str {
        self.0.mode().name()
    }
    /// `T̄_min`: the least thrust WCA produces, N.
    #[getter]
    fn thrust_min(&self) -> f64 {
        self.0.envelope().thrust_min()
    }
    /// `T̄_max`: the most thrust WCA produces, N.
    #[getter]
    fn thrust_max(&self) -> f64 {
        self.0.envelope().thrust_max()
    }

    fn allocate(&self, command: &Bound<'_, PyAny>) -> PyResult<PyAllocation> {
        allocate_one(&self.0, command)
    }
    #[pyo3(signature = (commands, out = None))]
    fn allocate_batch(
        &self,
        commands: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyBatchAllocation>> {
        allocate_many(&self.0, commands, out)
    }
    fn __repr__(&self) -> String {
        format!(
            "WCA({}, yaw_reserve={:?}, mode={:?})",
            self.vehicle().__repr__(),
            self.yaw_reserve(),
            self.mode()
        )
    }
}

#[pyclass(frozen, name = "CCA", module = "alloc._alloc")]
pub(crate) struct PyCca(Cca);

#[pymethods]
impl PyCca {
    #[new]
    fn new(vehicle: PyRef<'_, PyHexacopter>) -> Self {
        Self(Cca::new(vehicle.0))
    }
    #[getter]
    fn vehicle(&self) -> PyHexacopter {
        PyHexacopter(*self.0.vehicle())
    }
    fn allocate(&self, command: &Bound<'_, PyAny>) -> PyResult<PyAllocation> {
        allocate_one(&self.0, command)
    }
    #[pyo3(signature = (commands, out = None))]
    fn allocate_batch(
        &self,
        commands: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyBatchAllocation>> {
        allocate_many(&self.0, commands, out)
    }
    fn __repr__(&self) -> String {
        format!("CCA({})", self.vehicle().__repr__())
    }
}

#[pyclass(frozen, name = "Reachable", module = "alloc._alloc")]
pub(crate) struct PyReachable(Reachable);

fn vertices(py: Python<'_>, v: [[f64; 2]; 6]) -> Bound<'_, PyArray2<f64>> {
    PyArray2::from_owned_array(
        py,
        numpy::ndarray::Array2::from_shape_fn((6, 2), |(r, c)| v[r][c]),
    )
}

#[pymethods]
impl PyReachable {
    #[getter]
    fn thrust(&self) -> f64 {
        self.0.thrust
    }
    #[getter]
    fn alpha(&self) -> f64 {
        self.0.alpha
    }
    #[getter]
    fn beta(&self) -> f64 {
        self.0.beta
    }
    #[getter]
    fn wca_l_max(&self) -> f64 {
        self.0.wca_l_max
    }
    #[getter]
    fn wca_m_max(&self) -> f64 {
        self.0.wca_m_max
    }
    #[getter]
    fn cca_l_max(&self) -> f64 {
        self.0.cca_l_max
    }
    #[getter]
    fn cca_m_max(&self) -> f64 {
        self.0.cca_m_max
    }
    #[getter]
    fn wca_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vertices(py, self.0.wca_vertices())
    }
    #[getter]
    fn cca_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vertices(py, self.0.cca_vertices())
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "Reachable(thrust={:?}, alpha={:?}, beta={:?}, wca_l_max={:?}, wca_m_max={:?}, cca_l_max={:?}, cca_m_max={:?})",
            r.thrust, r.alpha, r.beta, r.wca_l_max, r.wca_m_max, r.cca_l_max, r.cca_m_max
        )
    }
}

#[pyfunction]
#[pyo3(signature = (vehicle, thrust, yaw_reserve = None))]
fn reachable(
    vehicle: PyRef<'_, PyHexacopter>,
    thrust: &Bound<'_, PyAny>,
    yaw_reserve: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyReachable> {
    let yaw_reserve = yaw_reserve
        .map(|y| real(y, "yaw_reserve"))
        .transpose()?
        .unwrap_or(0.0);
    wca_core::reachable(&vehicle.0, real(thrust, "thrust")?, yaw_reserve)
        .map(PyReachable)
        .map_err(to_py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyHexacopter>()?;
    m.add_class::<PyWca>()?;
    m.add_class::<PyCca>()?;
    m.add_class::<PyAllocation>()?;
    m.add_class::<PyBatchAllocation>()?;
    m.add_class::<PyReachable>()?;
    m.add_function(wrap_pyfunction!(reachable, m)?)?;
    Ok(())
}
