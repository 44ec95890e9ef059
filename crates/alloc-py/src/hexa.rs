//! Planar hexacopter: `Hexacopter`, `WCA`, `CCA`, `ClampedCCA`, their results and `reachable`.

use numpy::{PyArray1, PyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use wca_core::{
    AllocError, Allocation, Allocator, Cca, ClampedCca, Hexacopter, Reachable, Wca, WcaMode,
    WcaPlan,
};

use crate::args::{choice, command, describe, real, real_or};
use crate::batch::{allocate_batch, PyBatchAllocation};
use crate::errors::{guarded, Error, Result};
use crate::multirotor::PyMultirotor;
use crate::values::hash_floats;

const COMMAND_LAYOUT: &str = "[T, L, M, N]";

/// A planar hexacopter (Fig. 1 of the WCA paper): six rotors on a circle of radius `arm`,
/// rotor 1 on the nose (+x) arm, spins alternating (docs/conventions.md).
///
/// mu: thrust coefficient, N/(rad/s)²; kappa: reactive-torque coefficient, N·m/(rad/s)²;
/// arm: m; omega_min < omega_max: rotor speed limits, rad/s. Every value must be finite and
/// positive, and the derived quantities (ω², T_min, T_max, μ/κ, T·arm) within
/// [1e-150, 1e150]; otherwise InvalidParameterError names the offending one.
/// Immutable, hashable, picklable.
///
/// >>> hexa = Hexacopter(mu=1.55899e-5, kappa=2.62212e-7, arm=0.277,
/// ...                   omega_min=209.4395, omega_max=837.758)
/// >>> hexa == Hexacopter.ducard_hua_2023()
/// True
#[pyclass(frozen, eq, name = "Hexacopter", module = "alloc._alloc")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyHexacopter(pub(crate) Hexacopter);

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
    ) -> Result<Self> {
        Ok(Self(Hexacopter::new(
            real(mu, "mu")?,
            real(kappa, "kappa")?,
            real(arm, "arm")?,
            real(omega_min, "omega_min")?,
            real(omega_max, "omega_max")?,
        )?))
    }

    /// The vehicle of Table 1 of the WCA paper (2.8 kg, arm 0.277 m).
    #[staticmethod]
    fn ducard_hua_2023() -> Self {
        Self(Hexacopter::ducard_hua_2023())
    }

    /// Thrust coefficient μ, N/(rad/s)².
    #[getter]
    fn mu(&self) -> f64 {
        self.0.mu()
    }
    /// Reactive-torque coefficient κ, N·m/(rad/s)².
    #[getter]
    fn kappa(&self) -> f64 {
        self.0.kappa()
    }
    /// Arm length l, m.
    #[getter]
    fn arm(&self) -> f64 {
        self.0.arm()
    }
    /// Least rotor speed, rad/s.
    #[getter]
    fn omega_min(&self) -> f64 {
        self.0.omega_min()
    }
    /// Largest rotor speed, rad/s.
    #[getter]
    fn omega_max(&self) -> f64 {
        self.0.omega_max()
    }
    /// T_min = 6 μ ω_min², N.
    #[getter]
    fn thrust_min(&self) -> f64 {
        self.0.thrust_min()
    }
    /// T_max = 6 μ ω_max², N.
    #[getter]
    fn thrust_max(&self) -> f64 {
        self.0.thrust_max()
    }
    /// The largest producible yaw torque, eq. (8): κ/(2μ) (T_max − T_min), N·m.
    #[getter]
    fn yaw_torque_max(&self) -> f64 {
        self.0.yaw_torque_max()
    }
    /// The WCA paper's yaw reserve as this project reads it, N·m: γ = 5 % "of the total
    /// thrust" (Section VII-A2) read as the thrust margin T_N = γ T_max, so
    /// N_max = (κ/μ) γ T_max (0.0552 N·m on Table 1). The default yaw_reserve of WCA,
    /// reachable and the simulator.
    #[getter]
    fn paper_yaw_reserve(&self) -> f64 {
        self.0.paper_yaw_reserve()
    }
    /// The largest magnitude of each axis [T, L, M, N] the rotors produce, one axis at a
    /// time: [T_max, √3 μ l Δ, 2 μ l Δ, 3 κ Δ], Δ = ω_max² − ω_min², shape (4,). The scale
    /// of the limit flags' tolerance (LIMIT_TOLERANCE times it, per axis).
    #[getter]
    fn axis_reach<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.axis_reach().to_pyarray(py)
    }
    /// The allocation matrix A, shape (4, 6): [T, L, M, N] = A Ω, Ω = ω² (eq. 6).
    #[getter]
    fn allocation_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let a = self.0.allocation_matrix();
        PyArray2::from_owned_array(
            py,
            numpy::ndarray::Array2::from_shape_fn((4, 6), |(r, c)| {
                a.get(r).and_then(|row| row.get(c)).copied().unwrap_or(0.0)
            }),
        )
    }

    fn __hash__(&self) -> u64 {
        let h = &self.0;
        hash_floats(&[h.mu(), h.kappa(), h.arm(), h.omega_min(), h.omega_max()])
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let h = &self.0;
        let kwargs = PyDict::new(py);
        kwargs.set_item("mu", h.mu())?;
        kwargs.set_item("kappa", h.kappa())?;
        kwargs.set_item("arm", h.arm())?;
        kwargs.set_item("omega_min", h.omega_min())?;
        kwargs.set_item("omega_max", h.omega_max())?;
        Ok((PyTuple::empty(py), kwargs))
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

/// The planar hexacopter `ob` is: a Hexacopter, or a Multirotor made by
/// `Multirotor.from_hexacopter` (and not faulted since); any other Multirotor, or anything
/// else, is an InvalidParameterError naming `name` and saying why.
fn hexacopter_arg(ob: &Bound<'_, PyAny>, name: &str) -> Result<Hexacopter> {
    if let Ok(h) = ob.cast::<PyHexacopter>() {
        return Ok(h.get().0);
    }
    if let Ok(m) = ob.cast::<PyMultirotor>() {
        return m.get().0.hexacopter().copied().ok_or_else(|| {
            Error::parameter(format!(
                "{name} must be a Hexacopter or a Multirotor made by \
                 Multirotor.from_hexacopter, got {}: this method's laws are those of the planar \
                 hexacopter (docs/choosing.md), which a general Multirotor (or one faulted by \
                 with_effectiveness) is not; PseudoInverse is CCA for any vehicle",
                describe(ob)
            ))
        });
    }
    Err(Error::parameter(format!(
        "{name} must be a Hexacopter or a Multirotor made by Multirotor.from_hexacopter, got {}",
        describe(ob)
    )))
}

/// One allocation (WCA or CCA); arrays are made on access. Picklable.
///
/// omega: rotor speeds ω, rad/s, within [omega_min, omega_max]; omega_sq: Ω = ω²;
/// achieved: the wrench [T, L, M, N] = A Ω these speeds produce; weights: [a, b, c] of
/// eq. (18) (1/3 each for CCA).
///
/// Which limit acted: thrust_limited (T), torque_limited (L or M), yaw_limited (N): the
/// wrench delivered misses the command on that axis by more than LIMIT_TOLERANCE (1e-9)
/// times the axis's reach (Hexacopter.axis_reach), so rounding never counts. WCA delivers its
/// planned command (thrust clamped to [T̄_min, T̄_max], torque scaled onto its hexagon, |N|
/// limited to N_max), CCA the achieved A Ω after clipping the rotor speeds.
/// saturated = thrust_limited or torque_limited or yaw_limited.
#[pyclass(frozen, name = "Allocation", module = "alloc._alloc")]
pub(crate) struct PyAllocation(Allocation);

#[pymethods]
impl PyAllocation {
    /// Rotor speeds ω, rad/s, shape (6,).
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.omega.to_pyarray(py)
    }
    /// Squared rotor speeds Ω = ω², shape (6,).
    #[getter]
    fn omega_sq<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.omega_sq.to_pyarray(py)
    }
    /// The wrench [T, L, M, N] = A Ω produced, shape (4,).
    #[getter]
    fn achieved<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.achieved.to_pyarray(py)
    }
    /// The weights [a, b, c] of eq. (18), shape (3,).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.weights.to_pyarray(py)
    }
    /// The thrust T was not delivered (see the class docstring).
    #[getter]
    fn thrust_limited(&self) -> bool {
        self.0.thrust_limited
    }
    /// The roll/pitch torque (L, M) was not delivered (see the class docstring).
    #[getter]
    fn torque_limited(&self) -> bool {
        self.0.torque_limited
    }
    /// The yaw torque N was not delivered (see the class docstring).
    #[getter]
    fn yaw_limited(&self) -> bool {
        self.0.yaw_limited
    }
    /// thrust_limited or torque_limited or yaw_limited.
    #[getter]
    fn saturated(&self) -> bool {
        self.0.saturated
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let r = &self.0;
        let rebuild = crate::values::unpickler(py, "_allocation")?;
        let flags = [r.thrust_limited, r.torque_limited, r.yaw_limited];
        let state = (r.omega, r.omega_sq, r.achieved, r.weights, flags);
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "Allocation(omega={:?}, achieved={:?}, weights={:?}, thrust_limited={}, \
             torque_limited={}, yaw_limited={}, saturated={})",
            r.omega,
            r.achieved,
            r.weights,
            py_bool(r.thrust_limited),
            py_bool(r.torque_limited),
            py_bool(r.yaw_limited),
            py_bool(r.saturated)
        )
    }
}

/// What WCA decides for a command before mixing (`WCA.plan`).
#[pyclass(frozen, name = "WcaPlan", module = "alloc._alloc")]
pub(crate) struct PyWcaPlan(WcaPlan);

#[pymethods]
impl PyWcaPlan {
    /// The weights [a, b, c], shape (3,).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.weights.to_pyarray(py)
    }
    /// The command [T, L, M, N] WCA produces, shape (4,).
    #[getter]
    fn command<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.command.to_pyarray(py)
    }
    /// Whether thrust clamping, torque scaling or yaw limiting changed the command (by more
    /// than the limit flags' tolerance): the `saturated` of the Allocation.
    #[getter]
    fn reduced(&self) -> bool {
        self.0.reduced
    }
    fn __repr__(&self) -> String {
        let p = &self.0;
        format!(
            "WcaPlan(weights={:?}, command={:?}, reduced={})",
            p.weights,
            p.command,
            py_bool(p.reduced)
        )
    }
}

fn py_bool(b: bool) -> &'static str {
    if b {
        "True"
    } else {
        "False"
    }
}

/// Unpickles an `Allocation`; `flags` are `[thrust_limited, torque_limited, yaw_limited]`
/// (`saturated` is their union).
#[pyfunction]
fn _allocation(
    omega: [f64; 6],
    omega_sq: [f64; 6],
    achieved: [f64; 4],
    weights: [f64; 3],
    flags: [bool; 3],
) -> PyAllocation {
    let [thrust_limited, torque_limited, yaw_limited] = flags;
    PyAllocation(Allocation {
        omega,
        omega_sq,
        achieved,
        weights,
        thrust_limited,
        torque_limited,
        yaw_limited,
        saturated: thrust_limited || torque_limited || yaw_limited,
    })
}

fn allocate_one(allocator: &impl Allocator, ob: &Bound<'_, PyAny>) -> Result<PyAllocation> {
    guarded(|| {
        let v = command::<4>(ob, COMMAND_LAYOUT)?;
        Ok(PyAllocation(allocator.allocate(v)?))
    })
}

fn parse_mode(mode: Option<&Bound<'_, PyAny>>) -> Result<WcaMode> {
    match mode {
        None => Ok(WcaMode::default()),
        Some(m) => {
            let name = choice(m, "mode", &["interpolated", "edge"])?;
            Ok(name.parse()?)
        }
    }
}

/// WCA, the weighted pseudo-inverse allocator of Ducard & Hua (Sections IV–VI).
///
/// vehicle: a Hexacopter, or a Multirotor made by Multirotor.from_hexacopter (the same
/// vehicle: identical results; `vehicle` then returns its Hexacopter). yaw_reserve: N_max, N·m, the yaw torque kept producible
/// (Section VI; the thrust range shrinks by T_N = (μ/κ) N_max at each end and |N| is limited
/// to N_max). Default (None): the paper's reserve, vehicle.paper_yaw_reserve (γ = 5 % of
/// T_max as thrust margin: 0.0552 N·m on Table 1, so yaw stays controllable); 0.0 is an
/// explicit choice that gives the widest thrust and torque range and no yaw at all (every
/// N is discarded, yaw_limited). mode: "interpolated" (the default: Approach 2 of Section
/// V-E2, 1/3 inside the CCA hexagon, eq. (48) beyond) or "edge" (Approach 1).
/// Immutable: one WCA may be shared between threads and called concurrently. Picklable.
///
/// >>> wca = WCA(Hexacopter.ducard_hua_2023())
/// >>> round(wca.yaw_reserve, 4)
/// 0.0552
/// >>> r = wca.allocate([30.0, 1.0, 0.5, 0.02])
/// >>> bool(r.saturated), r.achieved.round(6).tolist()
/// (False, [30.0, 1.0, 0.5, 0.02])
/// >>> r = wca.allocate([30.0, 0.0, 0.0, 1.0])
/// >>> bool(r.thrust_limited), bool(r.torque_limited), bool(r.yaw_limited)
/// (False, False, True)
#[pyclass(frozen, name = "WCA", module = "alloc._alloc")]
pub(crate) struct PyWca(Wca);

#[pymethods]
impl PyWca {
    #[new]
    #[pyo3(signature = (vehicle, yaw_reserve = None, mode = None),
           text_signature = "(vehicle, yaw_reserve=None, mode='interpolated')")]
    fn new(
        vehicle: &Bound<'_, PyAny>,
        yaw_reserve: Option<&Bound<'_, PyAny>>,
        mode: Option<&Bound<'_, PyAny>>,
    ) -> Result<Self> {
        let hexa = hexacopter_arg(vehicle, "vehicle")?;
        let (yaw_reserve, default) = yaw_reserve_arg(yaw_reserve, &hexa)?;
        let mode = parse_mode(mode)?;
        Wca::new(hexa, yaw_reserve, mode)
            .map(Self)
            .map_err(|e| explain_default(e, default))
    }

    /// The Hexacopter allocated for.
    #[getter]
    fn vehicle(&self) -> PyHexacopter {
        PyHexacopter(*self.0.vehicle())
    }
    /// N_max, N·m: the largest |N| produced.
    #[getter]
    fn yaw_reserve(&self) -> f64 {
        self.0.envelope().yaw_max()
    }
    /// "interpolated" or "edge".
    #[getter]
    fn mode(&self) -> &'static str {
        self.0.mode().name()
    }
    /// T̄_min = T_min + T_N: the least thrust WCA produces, N.
    #[getter]
    fn thrust_min(&self) -> f64 {
        self.0.envelope().thrust_min()
    }
    /// T̄_max = T_max − T_N: the most thrust WCA produces, N.
    #[getter]
    fn thrust_max(&self) -> f64 {
        self.0.envelope().thrust_max()
    }

    /// What WCA decides for one command before mixing: a WcaPlan with the weights, the
    /// command it produces (thrust clamped, torque scaled, yaw limited) and whether any of
    /// these reductions acted. Ω = A_W⁺ plan.command (eq. 20) is then within the rotor
    /// limits by construction, before any clip.
    fn plan(&self, command: &Bound<'_, PyAny>) -> Result<PyWcaPlan> {
        guarded(|| {
            let v = crate::args::command::<4>(command, COMMAND_LAYOUT)?;
            wca_core::check_commands(core::slice::from_ref(&v))?;
            Ok(PyWcaPlan(self.0.plan(v)))
        })
    }

    /// Allocates one command [T, L, M, N] (N, N·m): an Allocation. A command beyond reach is
    /// not an error: thrust is clamped, the torque scaled along its direction onto the WCA
    /// hexagon and the yaw limited, and thrust_limited, torque_limited, yaw_limited say which.
    fn allocate(&self, command: &Bound<'_, PyAny>) -> Result<PyAllocation> {
        allocate_one(&self.0, command)
    }
    /// Allocates every row of `commands` (shape (k, 4)): a BatchAllocation, row i as
    /// `allocate(commands[i])`. `out`: a BatchAllocation of k rows to write into instead of a
    /// fresh one (checked again: dtype, shape, layout, and no memory shared with `commands`).
    /// `fields`: the outputs to compute, e.g. ("omega",) (default all; the others are None).
    /// Nothing is written when a row is invalid.
    #[pyo3(signature = (commands, out = None, fields = None))]
    fn allocate_batch(
        &self,
        commands: &Bound<'_, PyAny>,
        out: Option<&Bound<'_, PyAny>>,
        fields: Option<&Bound<'_, PyAny>>,
    ) -> Result<Py<PyBatchAllocation>> {
        allocate_batch(&self.0, commands, out, fields)
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("yaw_reserve", self.yaw_reserve())?;
        kwargs.set_item("mode", self.mode())?;
        Ok((PyTuple::new(py, [self.vehicle()])?, kwargs))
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

/// The `#[pymethods]` of a pseudo-inverse allocator class (CCA and its clamped ablation):
/// `vehicle`, `allocate`, `allocate_batch` and `__repr__` shared, then the class's own.
macro_rules! pseudo_inverse_methods {
    ($class:ident, $label:literal, { $($own:tt)* }) => {
        #[pymethods]
        impl $class {
            /// The Hexacopter allocated for.
            #[getter]
            fn vehicle(&self) -> PyHexacopter {
                PyHexacopter(*self.0.vehicle())
            }
            /// Allocates one command [T, L, M, N]: an Allocation. A command beyond reach is
            /// not an error: the rotor speeds are clipped, and the limit flags say which axes
            /// of the achieved wrench then miss the command.
            fn allocate(&self, command: &Bound<'_, PyAny>) -> Result<PyAllocation> {
                allocate_one(&self.0, command)
            }
            /// Allocates every row of `commands` (shape (k, 4)), as WCA.allocate_batch.
            #[pyo3(signature = (commands, out = None, fields = None))]
            fn allocate_batch(
                &self,
                commands: &Bound<'_, PyAny>,
                out: Option<&Bound<'_, PyAny>>,
                fields: Option<&Bound<'_, PyAny>>,
            ) -> Result<Py<PyBatchAllocation>> {
                allocate_batch(&self.0, commands, out, fields)
            }
            fn __repr__(&self) -> String {
                format!(concat!($label, "({}{})"), self.vehicle().__repr__(), self.repr_settings())
            }
            $($own)*
        }
    };
}

/// CCA, the classical allocator: Ω = A⁺ v (eqs. 9–10), then clipped to [ω_min², ω_max²]
/// (Section III-G). vehicle: as for WCA (a Hexacopter or a from_hexacopter Multirotor).
/// Immutable and thread-safe like WCA. Picklable.
///
/// >>> r = CCA(Hexacopter.ducard_hua_2023()).allocate([30.0, 0.0, 0.0, 0.0])
/// >>> r.weights.round(6).tolist()
/// [0.333333, 0.333333, 0.333333]
#[pyclass(frozen, name = "CCA", module = "alloc._alloc")]
pub(crate) struct PyCca(Cca);

impl PyCca {
    fn repr_settings(&self) -> String {
        String::new()
    }
}

pseudo_inverse_methods!(PyCca, "CCA", {
    #[new]
    fn new(vehicle: &Bound<'_, PyAny>) -> Result<Self> {
        Ok(Self(Cca::new(hexacopter_arg(vehicle, "vehicle")?)))
    }
    fn __getnewargs__(&self) -> (PyHexacopter,) {
        (self.vehicle(),)
    }
});

/// ClampedCCA, the ablation of WCA's weight laws: WCA's thrust clamp to [T̄_min, T̄_max] and
/// yaw limit |N| ≤ yaw_reserve (Section VI), then CCA's Ω = A⁺ v clipped to the rotor limits.
/// Inside the CCA hexagon it equals WCA (whose weights are 1/3 there); beyond it, what
/// differs from WCA is what the weight laws contribute. vehicle and yaw_reserve are as for
/// WCA, with the same default (None: vehicle.paper_yaw_reserve; 0.0 discards every N).
/// Immutable and thread-safe. Picklable.
///
/// >>> c = ClampedCCA(Hexacopter.ducard_hua_2023(), yaw_reserve=0.05)
/// >>> r = c.allocate([100.0, 0.0, 0.0, 1.0])
/// >>> bool(r.saturated), round(float(r.achieved[0]), 3) == round(c.thrust_max, 3)
/// (True, True)
#[pyclass(frozen, name = "ClampedCCA", module = "alloc._alloc")]
pub(crate) struct PyClampedCca(ClampedCca);

impl PyClampedCca {
    fn repr_settings(&self) -> String {
        format!(", yaw_reserve={:?}", self.yaw_reserve())
    }
}

pseudo_inverse_methods!(PyClampedCca, "ClampedCCA", {
    #[new]
    #[pyo3(signature = (vehicle, yaw_reserve = None),
           text_signature = "(vehicle, yaw_reserve=None)")]
    fn new(vehicle: &Bound<'_, PyAny>, yaw_reserve: Option<&Bound<'_, PyAny>>) -> Result<Self> {
        let hexa = hexacopter_arg(vehicle, "vehicle")?;
        let (yaw_reserve, default) = yaw_reserve_arg(yaw_reserve, &hexa)?;
        ClampedCca::new(hexa, yaw_reserve)
            .map(Self)
            .map_err(|e| explain_default(e, default))
    }
    /// N_max, N·m: the largest |N| requested of the pseudo-inverse.
    #[getter]
    fn yaw_reserve(&self) -> f64 {
        self.0.envelope().yaw_max()
    }
    /// T̄_min = T_min + T_N, N: the least thrust requested of the pseudo-inverse.
    #[getter]
    fn thrust_min(&self) -> f64 {
        self.0.envelope().thrust_min()
    }
    /// T̄_max = T_max − T_N, N: the most thrust requested of the pseudo-inverse.
    #[getter]
    fn thrust_max(&self) -> f64 {
        self.0.envelope().thrust_max()
    }
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("yaw_reserve", self.yaw_reserve())?;
        Ok((PyTuple::new(py, [self.vehicle()])?, kwargs))
    }
});

/// The WCA- and CCA-reachable (L, M) sets at one thrust (Sections IV–VI): in normalised
/// torques both are the flat-topped hexagon max(2|M̄|, √3|L̄| + |M̄|) ≤ r, with r = 3α/2 for
/// WCA (Fig. 19) and r = β for CCA (eqs. 24–26). Picklable.
#[pyclass(frozen, name = "Reachable", module = "alloc._alloc")]
pub(crate) struct PyReachable(Reachable);

fn vertices(py: Python<'_>, v: [[f64; 2]; 6]) -> Bound<'_, PyArray2<f64>> {
    PyArray2::from_owned_array(
        py,
        numpy::ndarray::Array2::from_shape_fn((6, 2), |(r, c)| {
            v.get(r).and_then(|p| p.get(c)).copied().unwrap_or(0.0)
        }),
    )
}

#[pymethods]
impl PyReachable {
    /// The thrust queried, N.
    #[getter]
    fn thrust(&self) -> f64 {
        self.0.thrust
    }
    /// The size of the WCA hexagon, dimensionless: α = min(1 − 3e, E − e, 3E − 1) of eq. (40),
    /// e = T̄_min/(3T), E = T̄_max/(3T). In normalised torque (L̄, M̄) = (L, M)/(T l) the WCA
    /// set is max(2|M̄|, √3|L̄| + |M̄|) ≤ 3α/2, so wca_l_max = (√3/2) α T l and
    /// wca_m_max = (3/4) α T l. 0 outside [T̄_min, T̄_max].
    #[getter]
    fn alpha(&self) -> f64 {
        self.0.alpha
    }
    /// The size of the CCA hexagon, dimensionless: β = min(1 − 3e, 3E − 1) of eqs. (24)–(26)
    /// (our name; e, E as for alpha). The CCA set is max(2|M̄|, √3|L̄| + |M̄|) ≤ β, so
    /// cca_l_max = β T l/√3 and cca_m_max = β T l/2. 0 outside [T̄_min, T̄_max].
    #[getter]
    fn beta(&self) -> f64 {
        self.0.beta
    }
    /// Largest |L| WCA reaches at M = 0, N·m.
    #[getter]
    fn wca_l_max(&self) -> f64 {
        self.0.wca_l_max
    }
    /// Largest |M| WCA reaches at L = 0, N·m.
    #[getter]
    fn wca_m_max(&self) -> f64 {
        self.0.wca_m_max
    }
    /// Largest |L| CCA reaches at M = 0, N·m.
    #[getter]
    fn cca_l_max(&self) -> f64 {
        self.0.cca_l_max
    }
    /// Largest |M| CCA reaches at L = 0, N·m.
    #[getter]
    fn cca_m_max(&self) -> f64 {
        self.0.cca_m_max
    }
    /// Vertices of the WCA hexagon in (L, M), N·m, shape (6, 2), counter-clockwise from +L.
    #[getter]
    fn wca_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vertices(py, self.0.wca_vertices())
    }
    /// Vertices of the CCA hexagon in (L, M), N·m, shape (6, 2), counter-clockwise from +L.
    #[getter]
    fn cca_vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vertices(py, self.0.cca_vertices())
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let r = &self.0;
        let rebuild = crate::values::unpickler(py, "_reachable")?;
        let state = (
            r.thrust,
            r.alpha,
            r.beta,
            r.wca_l_max,
            r.wca_m_max,
            r.cca_l_max,
            r.cca_m_max,
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "Reachable(thrust={:?}, alpha={:?}, beta={:?}, wca_l_max={:?}, wca_m_max={:?}, cca_l_max={:?}, cca_m_max={:?})",
            r.thrust, r.alpha, r.beta, r.wca_l_max, r.wca_m_max, r.cca_l_max, r.cca_m_max
        )
    }
}

/// Unpickles a `Reachable`.
#[pyfunction]
fn _reachable(
    thrust: f64,
    alpha: f64,
    beta: f64,
    wca_l_max: f64,
    wca_m_max: f64,
    cca_l_max: f64,
    cca_m_max: f64,
) -> PyReachable {
    PyReachable(Reachable {
        thrust,
        alpha,
        beta,
        wca_l_max,
        wca_m_max,
        cca_l_max,
        cca_m_max,
    })
}

/// The WCA- and CCA-reachable (L, M) sets of `vehicle` (as for WCA) at `thrust` (N), keeping
/// `yaw_reserve` (N_max, N·m, as for WCA; default None: vehicle.paper_yaw_reserve, WCA's
/// default; 0.0 for the sets without any yaw) producible: a Reachable. A thrust outside
/// [T̄_min, T̄_max] reaches no torque (every size 0).
///
/// >>> r = reachable(Hexacopter.ducard_hua_2023(), 30.0)
/// >>> bool(r.wca_l_max > r.cca_l_max > 0)
/// True
#[pyfunction]
#[pyo3(signature = (vehicle, thrust, yaw_reserve = None),
       text_signature = "(vehicle, thrust, yaw_reserve=None)")]
fn reachable(
    vehicle: &Bound<'_, PyAny>,
    thrust: &Bound<'_, PyAny>,
    yaw_reserve: Option<&Bound<'_, PyAny>>,
) -> Result<PyReachable> {
    let hexa = hexacopter_arg(vehicle, "vehicle")?;
    let (yaw_reserve, default) = yaw_reserve_arg(yaw_reserve, &hexa)?;
    let thrust = real(thrust, "thrust")?;
    wca_core::reachable(&hexa, thrust, yaw_reserve)
        .map(PyReachable)
        .map_err(|e| explain_default(e, default))
}

/// `yaw_reserve`, or the paper's when not given (then `true`).
fn yaw_reserve_arg(ob: Option<&Bound<'_, PyAny>>, hexa: &Hexacopter) -> Result<(f64, bool)> {
    let default = ob.is_none_or(|o| o.is_none());
    Ok((
        real_or(ob, "yaw_reserve", hexa.paper_yaw_reserve())?,
        default,
    ))
}

/// A reserve too large for the vehicle, when it is the default: says so, and what to pass.
fn explain_default(e: AllocError, default: bool) -> Error {
    match e {
        AllocError::YawReserveTooLarge { .. } if default => Error::parameter(format!(
            "the default yaw_reserve, the paper's (vehicle.paper_yaw_reserve): {e}; pass \
             yaw_reserve explicitly (0.0 for none)"
        )),
        e => e.into(),
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyHexacopter>()?;
    m.add_class::<PyWca>()?;
    m.add_class::<PyCca>()?;
    m.add_class::<PyClampedCca>()?;
    m.add_class::<PyAllocation>()?;
    m.add_class::<PyWcaPlan>()?;
    m.add_class::<PyReachable>()?;
    m.add_function(wrap_pyfunction!(reachable, m)?)?;
    m.add("LIMIT_TOLERANCE", wca_core::LIMIT_TOLERANCE)?;
    m.add_function(wrap_pyfunction!(_allocation, m)?)?;
    m.add_function(wrap_pyfunction!(_reachable, m)?)?;
    crate::batch::register(m)?;
    Ok(())
}
