//! General multirotor: `Multirotor`, its single and batch results, and `rate_bounds`.

use multirotor_alloc::{rate_bounds, Allocation, Frame, Multirotor, AXES, MAX_ROTORS};
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::args::{instance, per_rotor, real, real_values, shape_tuple};
use crate::errors::{guarded, Error, Result};
use crate::hexa::PyHexacopter;

/// A multirotor with n fixed rotors (4 ≤ n ≤ 16): v = [T, L, M, N] = A u with
/// lower ≤ u ≤ upper (docs/conventions.md, "General multirotor").
///
/// effectiveness: A, shape (4, n), rows T, L, M, N; lower, upper: bounds on u, scalars or
/// shape (n,); squared_speeds: whether u is squared rotor speed (then results carry
/// omega = √u and lower must be ≥ 0). Every entry finite, lower ≤ upper; otherwise
/// InvalidParameterError names the entry. Immutable, picklable. One made by from_hexacopter
/// remembers its Hexacopter (`hexacopter`), so WCA and CCA take it too; `==` compares that
/// too (the same A and bounds given by hand make a vehicle that is not equal to it).
///
/// >>> quad = Multirotor.quad_x(arm=0.25, kf=1e-5, km=2e-7, omega_min=100.0, omega_max=900.0)
/// >>> quad.n, quad.lost_axes()
/// (4, ())
#[pyclass(frozen, eq, name = "Multirotor", module = "alloc._alloc")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyMultirotor(pub(crate) Multirotor);

/// The names of the axes marked in `lost`.
pub(crate) fn axis_names(lost: [bool; 4]) -> Vec<&'static str> {
    AXES.iter()
        .zip(lost)
        .filter(|(_, l)| *l)
        .map(|(a, _)| *a)
        .collect()
}

fn preset(frame: Frame, args: [&Bound<'_, PyAny>; 5]) -> Result<PyMultirotor> {
    let [arm, kf, km, lo, hi] = args;
    Ok(PyMultirotor(Multirotor::preset(
        frame,
        real(arm, "arm")?,
        real(kf, "kf")?,
        real(km, "km")?,
        real(lo, "omega_min")?,
        real(hi, "omega_max")?,
    )?))
}

#[pymethods]
impl PyMultirotor {
    #[new]
    #[pyo3(signature = (effectiveness, lower, upper, *, squared_speeds = false))]
    fn new(
        effectiveness: &Bound<'_, PyAny>,
        lower: &Bound<'_, PyAny>,
        upper: &Bound<'_, PyAny>,
        squared_speeds: bool,
    ) -> Result<Self> {
        let (shape, a) = real_values(effectiveness, "effectiveness")?;
        let n = match shape.as_slice() {
            [4, n] => *n,
            _ => {
                return Err(Error::parameter(format!(
                    "effectiveness must have shape (4, n), got shape {}",
                    shape_tuple(&shape)
                )))
            }
        };
        let lo = per_rotor(lower, "lower", n, None)?;
        let hi = per_rotor(upper, "upper", n, None)?;
        let rows: Vec<&[f64]> = a.chunks(n.max(1)).collect();
        let rows = [0, 1, 2, 3].map(|i| rows.get(i).copied().unwrap_or(&[]));
        Ok(Self(Multirotor::from_parts(
            rows,
            &lo,
            &hi,
            squared_speeds,
        )?))
    }

    /// Quadrotor × (PX4 4x): arm in m (centre to rotor), kf N/(rad/s)², km N·m/(rad/s)², omega_min, omega_max rad/s; u = ω².
    #[staticmethod]
    #[pyo3(signature = (*, arm, kf, km, omega_min, omega_max))]
    fn quad_x(
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        preset(Frame::QuadX, [arm, kf, km, omega_min, omega_max])
    }
    /// Quadrotor + (PX4 4+); arguments as quad_x.
    #[staticmethod]
    #[pyo3(signature = (*, arm, kf, km, omega_min, omega_max))]
    fn quad_plus(
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        preset(Frame::QuadPlus, [arm, kf, km, omega_min, omega_max])
    }
    /// Hexarotor × (PX4 6x); arguments as quad_x.
    #[staticmethod]
    #[pyo3(signature = (*, arm, kf, km, omega_min, omega_max))]
    fn hex_x(
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        preset(Frame::HexX, [arm, kf, km, omega_min, omega_max])
    }
    /// Hexarotor + (PX4 6+); arguments as quad_x.
    #[staticmethod]
    #[pyo3(signature = (*, arm, kf, km, omega_min, omega_max))]
    fn hex_plus(
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        preset(Frame::HexPlus, [arm, kf, km, omega_min, omega_max])
    }
    /// Octorotor × (PX4 8x); arguments as quad_x.
    #[staticmethod]
    #[pyo3(signature = (*, arm, kf, km, omega_min, omega_max))]
    fn octo_x(
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        preset(Frame::OctoX, [arm, kf, km, omega_min, omega_max])
    }
    /// Coaxial X8 (PX4 octo coax 8c), rotors 1-4 on top; arguments as quad_x.
    #[staticmethod]
    #[pyo3(signature = (*, arm, kf, km, omega_min, omega_max))]
    fn coaxial_x8(
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        preset(Frame::CoaxialX8, [arm, kf, km, omega_min, omega_max])
    }
    /// A vehicle from its rotors: positions (n, 3) in m (FRD), spins (n,) of ±1 (+1:
    /// counter-clockwise seen from above), kf N/(rad/s)², km N·m/(rad/s)², omega_min,
    /// omega_max rad/s; u = ω².
    #[staticmethod]
    #[pyo3(signature = (positions, spins, kf, km, omega_min, omega_max))]
    fn from_rotors(
        positions: &Bound<'_, PyAny>,
        spins: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        km: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        let (shape, p) = real_values(positions, "positions")?;
        if !matches!(shape.as_slice(), [_, 3]) {
            return Err(Error::parameter(format!(
                "positions must have shape (n, 3), got shape {}",
                shape_tuple(&shape)
            )));
        }
        let points: Vec<[f64; 3]> = p.as_chunks::<3>().0.to_vec();
        let (spin_shape, s) = real_values(spins, "spins")?;
        if spin_shape.len() != 1 {
            return Err(Error::parameter(format!(
                "spins must have shape (n,), got shape {}",
                shape_tuple(&spin_shape)
            )));
        }
        Ok(Self(Multirotor::from_rotors(
            &points,
            &s,
            real(kf, "kf")?,
            real(km, "km")?,
            real(omega_min, "omega_min")?,
            real(omega_max, "omega_max")?,
        )?))
    }

    /// The hexacopter's allocation matrix and bounds [ω_min², ω_max²] (u = Ω).
    #[staticmethod]
    fn from_hexacopter(hexa: &Bound<'_, PyAny>) -> Result<Self> {
        let h = instance::<PyHexacopter>(hexa, "hexa", "a Hexacopter")?;
        Ok(Self(Multirotor::from_hexacopter(&h.get().0)))
    }

    /// Number of rotors.
    #[getter]
    fn n(&self) -> usize {
        self.0.n()
    }
    /// A, shape (4, n).
    #[getter]
    fn effectiveness<'py>(&self, py: Python<'py>) -> Result<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<Vec<f64>> = (0..4).map(|i| self.0.row(i).to_vec()).collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| Error::input(e.to_string()))
    }
    /// Lower bounds on u, shape (n,).
    #[getter]
    fn lower<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.0.lower())
    }
    /// Upper bounds on u, shape (n,).
    #[getter]
    fn upper<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.0.upper())
    }
    /// Whether u is squared rotor speed.
    #[getter]
    fn squared_speeds(&self) -> bool {
        self.0.squared_speeds()
    }
    /// The same vehicle with column i of A scaled by eta[i] in [0, 1] (0: rotor failed).
    #[pyo3(text_signature = "($self, eta)")]
    fn with_effectiveness(&self, eta: &Bound<'_, PyAny>) -> Result<Self> {
        let eta = per_rotor(eta, "eta", self.0.n(), None)?;
        Ok(Self(self.0.with_effectiveness(&eta)?))
    }
    /// The axes ("T", "L", "M", "N") this A cannot produce (rank test, priority T > L > M > N,
    /// relative tolerance 0.25; docs/conventions.md).
    fn lost_axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, axis_names(self.0.lost_axes()))
    }
    /// The Hexacopter this vehicle was made from by from_hexacopter (and not faulted since),
    /// else None. WCA, CCA, ClampedCCA and reachable take such a vehicle as its Hexacopter.
    #[getter]
    fn hexacopter(&self) -> Option<PyHexacopter> {
        self.0.hexacopter().copied().map(PyHexacopter)
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let rebuild = crate::values::unpickler(py, "_multirotor")?;
        let state = (
            self.effectiveness(py).map_err(PyErr::from)?,
            self.lower(py),
            self.upper(py),
            self.0.squared_speeds(),
            self.hexacopter(),
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        format!(
            "Multirotor(n={}, squared_speeds={}, lost_axes={:?})",
            self.0.n(),
            if self.0.squared_speeds() {
                "True"
            } else {
                "False"
            },
            axis_names(self.0.lost_axes())
        )
    }
}

/// One allocation on a Multirotor; arrays are made on access. Picklable.
///
/// u: the actuator command (n,), within the bounds in force; omega: √u in rad/s where u is
/// squared rotor speed, else None; achieved: A u; thrust_limited, torque_limited (L or M),
/// yaw_limited: that axis differs from the command by more than 1e-9 of its reach;
/// saturated: any of them; lost_axes: the axes the vehicle's A cannot produce.
#[pyclass(frozen, name = "MultirotorAllocation", module = "alloc._alloc")]
pub(crate) struct PyMultirotorAllocation {
    pub(crate) result: Allocation,
    pub(crate) squared_speeds: bool,
}

#[pymethods]
impl PyMultirotorAllocation {
    /// The actuator command u, shape (n,).
    #[getter]
    fn u<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.result.u())
    }
    /// Rotor speeds √u, rad/s, shape (n,), or None when u is not squared speed.
    #[getter]
    fn omega<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        let omega = self.result.omega();
        self.squared_speeds
            .then(|| PyArray1::from_slice(py, omega.get(..self.result.n).unwrap_or(&[])))
    }
    /// The wrench [T, L, M, N] = A u, shape (4,).
    #[getter]
    fn achieved<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.result.achieved)
    }
    /// Whether the command was not produced (any axis limited).
    #[getter]
    fn saturated(&self) -> bool {
        self.result.saturated
    }
    /// Whether the thrust differs from the command.
    #[getter]
    fn thrust_limited(&self) -> bool {
        self.result.thrust_limited
    }
    /// Whether L or M differs from the command.
    #[getter]
    fn torque_limited(&self) -> bool {
        self.result.torque_limited
    }
    /// Whether N differs from the command.
    #[getter]
    fn yaw_limited(&self) -> bool {
        self.result.yaw_limited
    }
    /// The axes the vehicle cannot produce, e.g. ("N",).
    #[getter]
    fn lost_axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, axis_names(self.result.lost_axes))
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let r = &self.result;
        let rebuild = crate::values::unpickler(py, "_multirotor_allocation")?;
        let flags = [
            r.saturated,
            r.thrust_limited,
            r.torque_limited,
            r.yaw_limited,
        ];
        let state = (
            r.u().to_vec(),
            r.achieved,
            flags,
            r.lost_axes,
            self.squared_speeds,
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        let r = &self.result;
        format!(
            "MultirotorAllocation(u={:?}, achieved={:?}, saturated={}, lost_axes={:?})",
            r.u(),
            r.achieved,
            if r.saturated { "True" } else { "False" },
            axis_names(r.lost_axes)
        )
    }
}

/// Unpickles a `Multirotor`: `from_hexacopter(hexacopter)` when it came from one (the same
/// `A` and bounds, rebuilt exactly), else the constructor.
#[pyfunction]
fn _multirotor(
    effectiveness: &Bound<'_, PyAny>,
    lower: &Bound<'_, PyAny>,
    upper: &Bound<'_, PyAny>,
    squared_speeds: bool,
    hexacopter: &Bound<'_, PyAny>,
) -> Result<PyMultirotor> {
    if hexacopter.is_none() {
        PyMultirotor::new(effectiveness, lower, upper, squared_speeds)
    } else {
        PyMultirotor::from_hexacopter(hexacopter)
    }
}

/// Unpickles a `MultirotorAllocation`.
#[pyfunction]
fn _multirotor_allocation(
    u: Vec<f64>,
    achieved: [f64; 4],
    flags: [bool; 4],
    lost_axes: [bool; 4],
    squared_speeds: bool,
) -> Result<PyMultirotorAllocation> {
    if !(4..=MAX_ROTORS).contains(&u.len()) {
        return Err(Error::input(
            "a pickled MultirotorAllocation has 4 to 16 entries of u",
        ));
    }
    let mut result = Allocation {
        n: u.len(),
        achieved,
        saturated: flags[0],
        thrust_limited: flags[1],
        torque_limited: flags[2],
        yaw_limited: flags[3],
        lost_axes,
        ..Allocation::default()
    };
    result.u.iter_mut().zip(&u).for_each(|(d, s)| *d = *s);
    Ok(PyMultirotorAllocation {
        result,
        squared_speeds,
    })
}

/// `(lower, upper)` arrays.
type BoundsPair<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Per-call bounds from rate limits: ([u⁻ − r dt, u⁻ + r dt] ∩ [lower, upper]) per rotor, as
/// (lower, upper) arrays of shape (n,). previous: u⁻ (n,); rate: per second, scalar or (n,);
/// dt: s; lower, upper: the box, scalars or (n,). A previous command outside the box by
/// more than r dt is pinned to the nearest box edge (the box wins; never empty). The same
/// for the tilt allocators' per-call bounds: previous speeds with (omega_min, omega_max)
/// give speed_lower/speed_upper, previous tilts with (-tilt_max, tilt_max) tilt_lower/upper.
#[pyfunction]
#[pyo3(name = "rate_bounds", signature = (previous, rate, dt, lower, upper))]
fn rate_bounds_py<'py>(
    py: Python<'py>,
    previous: &Bound<'py, PyAny>,
    rate: &Bound<'py, PyAny>,
    dt: &Bound<'py, PyAny>,
    lower: &Bound<'py, PyAny>,
    upper: &Bound<'py, PyAny>,
) -> Result<BoundsPair<'py>> {
    guarded(|| {
        let (shape, prev) = real_values(previous, "previous")?;
        if shape.len() != 1 {
            return Err(Error::parameter(format!(
                "previous must have shape (n,), got shape {}",
                shape_tuple(&shape)
            )));
        }
        let n = prev.len();
        let rate = per_rotor(rate, "rate", n, None)?;
        let lo = per_rotor(lower, "lower", n, None)?;
        let hi = per_rotor(upper, "upper", n, None)?;
        let b = rate_bounds(&prev, &rate, real(dt, "dt")?, &lo, &hi)?;
        let bounds = b.as_bounds();
        Ok((
            PyArray1::from_slice(py, bounds.lower),
            PyArray1::from_slice(py, bounds.upper),
        ))
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMultirotor>()?;
    m.add_class::<PyMultirotorAllocation>()?;
    m.add_function(wrap_pyfunction!(_multirotor, m)?)?;
    m.add_function(wrap_pyfunction!(_multirotor_allocation, m)?)?;
    m.add_function(wrap_pyfunction!(rate_bounds_py, m)?)?;
    Ok(())
}
