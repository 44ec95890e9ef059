//! Vectoring-rotor multicopters: `Rotor`, `TiltRotorVehicle` and their pickling.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use tilt_qp::{Rotor, TiltRotorVehicle};

use crate::args::{describe, instance, integer, matrix, real, vector};
use crate::errors::{guarded, Error, Result};
use crate::values::hash_floats;

/// One vectoring rotor (docs/conventions.md, section 2).
///
/// position: (x, y, z) of the rotor centre in body axes, m. kf: thrust coefficient,
/// N/(rad/s)²; kt: reaction-torque coefficient, N·m/(rad/s)²; omega_min < omega_max: speed
/// limits, rad/s; tilt_max: tilt limit ε_max in [0, π/2), rad; spin: +1 or −1, the sign of
/// the reaction torque spin·(kt/kf)·F. orientation: the 3×3 matrix whose rows are the rotor
/// axes x_r (the tilt axis), y_r, z_r (the thrust axis at zero tilt) in body coordinates;
/// default: the radial frame (x_r towards the centre, z_r = z_b). Immutable, hashable,
/// picklable; values are checked when a vehicle is built from it.
#[pyclass(frozen, eq, name = "Rotor", module = "alloc._alloc")]
#[derive(Clone, PartialEq)]
pub(crate) struct PyRotor(pub(crate) Rotor);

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
    ) -> Result<Self> {
        let position = vector::<3>(position, "position")?;
        let orientation = match orientation {
            Some(ob) if !ob.is_none() => matrix::<3, 3>(ob, "orientation")?,
            _ if !position.iter().all(|x| x.is_finite()) => {
                return Err(Error::parameter(format!(
                    "position must be finite, got {position:?}"
                )))
            }
            _ => Rotor::radial_orientation(position).ok_or_else(|| {
                Error::parameter(format!(
                    "a rotor on the z axis (position {position:?}) needs an explicit orientation"
                ))
            })?,
        };
        let rotor = Rotor {
            position,
            orientation,
            spin: real(spin, "spin")?,
            kf: real(kf, "kf")?,
            kt: real(kt, "kt")?,
            omega_min: real(omega_min, "omega_min")?,
            omega_max: real(omega_max, "omega_max")?,
            tilt_max: real(tilt_max, "tilt_max")?,
        };
        rotor.check()?;
        Ok(Self(rotor))
    }

    /// Position of the rotor centre in body axes, m, shape (3,).
    #[getter]
    fn position<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.0.position)
    }
    /// Rows x_r, y_r, z_r of the rotor frame in body coordinates, shape (3, 3).
    #[getter]
    fn orientation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let d = &self.0.orientation;
        Array2::from_shape_fn((3, 3), |(r, c)| {
            d.get(r).and_then(|row| row.get(c)).copied().unwrap_or(0.0)
        })
        .into_pyarray(py)
    }
    /// +1 or −1: the sign of the reaction torque.
    #[getter]
    fn spin(&self) -> f64 {
        self.0.spin
    }
    /// Thrust coefficient, N/(rad/s)².
    #[getter]
    fn kf(&self) -> f64 {
        self.0.kf
    }
    /// Reaction-torque coefficient, N·m/(rad/s)².
    #[getter]
    fn kt(&self) -> f64 {
        self.0.kt
    }
    /// Least rotor speed, rad/s.
    #[getter]
    fn omega_min(&self) -> f64 {
        self.0.omega_min
    }
    /// Largest rotor speed, rad/s.
    #[getter]
    fn omega_max(&self) -> f64 {
        self.0.omega_max
    }
    /// Tilt limit ε_max, rad.
    #[getter]
    fn tilt_max(&self) -> f64 {
        self.0.tilt_max
    }

    fn __hash__(&self) -> u64 {
        let r = &self.0;
        let mut values = r.position.to_vec();
        values.extend(r.orientation.as_flattened());
        values.extend([r.spin, r.kf, r.kt, r.omega_min, r.omega_max, r.tilt_max]);
        hash_floats(&values)
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let r = &self.0;
        let kwargs = PyDict::new(py);
        kwargs.set_item("kf", r.kf)?;
        kwargs.set_item("kt", r.kt)?;
        kwargs.set_item("omega_min", r.omega_min)?;
        kwargs.set_item("omega_max", r.omega_max)?;
        kwargs.set_item("tilt_max", r.tilt_max)?;
        kwargs.set_item("spin", r.spin)?;
        kwargs.set_item(
            "orientation",
            r.orientation.map(|row| row.to_vec()).to_vec(),
        )?;
        Ok((PyTuple::new(py, [r.position.to_vec()])?, kwargs))
    }

    fn __repr__(&self) -> String {
        let r = &self.0;
        format!(
            "Rotor(position={:?}, kf={:?}, kt={:?}, omega_min={:?}, omega_max={:?}, tilt_max={:?}, spin={:?})",
            r.position, r.kf, r.kt, r.omega_min, r.omega_max, r.tilt_max, r.spin
        )
    }
}

/// A fully actuated multicopter with n ≥ 2 one-axis vectoring rotors: the rotors and the
/// effectiveness matrix Γ (6 × 2n), [f; τ] = Γ x with x = (f_y1, f_z1, …) in rotor axes.
///
/// rotors: a sequence of Rotor. Refused (InvalidParameterError, naming the quantity) when a
/// rotor is invalid, when a derived quantity (kt/kf, k_f ω², Γ, the largest wrench) is not
/// finite, or when Γ does not have rank 6. Immutable, comparable, picklable.
///
/// >>> veh = TiltRotorVehicle.nery_bezerra_santos()
/// >>> veh.n, veh.effectiveness_matrix.shape
/// (6, (6, 12))
#[pyclass(frozen, eq, name = "TiltRotorVehicle", module = "alloc._alloc")]
#[derive(PartialEq)]
pub(crate) struct PyTiltRotorVehicle(pub(crate) TiltRotorVehicle);

#[pymethods]
impl PyTiltRotorVehicle {
    #[new]
    fn new(rotors: &Bound<'_, PyAny>) -> Result<Self> {
        let items = rotors
            .try_iter()
            .map_err(|_| {
                Error::parameter(format!(
                    "rotors must be a sequence of Rotor, got {}",
                    describe(rotors)
                ))
            })?
            .take(tilt_qp::MAX_ROTORS + 1)
            .map(|item| {
                let item = item?;
                Ok(instance::<PyRotor>(&item, "rotors[i]", "a Rotor")?
                    .get()
                    .0
                    .clone())
            })
            .collect::<Result<Vec<Rotor>>>()?;
        guarded(|| Ok(Self(TiltRotorVehicle::new(items)?)))
    }

    /// The regular layout of the conventions: rotor i (1-based) at azimuth 2π(i−1)/n on a
    /// circle of radius `arm` (m), radial rotor frame, spin (−1)^(i+1), identical limits.
    /// n: an integer in [2, MAX_ROTORS].
    #[staticmethod]
    #[pyo3(signature = (n, arm, kf, kt, omega_min, omega_max, tilt_max))]
    #[allow(clippy::too_many_arguments)]
    fn regular(
        n: &Bound<'_, PyAny>,
        arm: &Bound<'_, PyAny>,
        kf: &Bound<'_, PyAny>,
        kt: &Bound<'_, PyAny>,
        omega_min: &Bound<'_, PyAny>,
        omega_max: &Bound<'_, PyAny>,
        tilt_max: &Bound<'_, PyAny>,
    ) -> Result<Self> {
        let max = i64::try_from(tilt_qp::MAX_ROTORS).unwrap_or(i64::MAX);
        let n = usize::try_from(integer(n, "n", 2, max)?).unwrap_or(0);
        let (arm, kf, kt) = (real(arm, "arm")?, real(kf, "kf")?, real(kt, "kt")?);
        let (omega_min, omega_max) = (real(omega_min, "omega_min")?, real(omega_max, "omega_max")?);
        let tilt_max = real(tilt_max, "tilt_max")?;
        guarded(|| {
            Ok(Self(TiltRotorVehicle::regular(
                n, arm, kf, kt, omega_min, omega_max, tilt_max,
            )?))
        })
    }

    /// The hexacopter of Section 4 of the tilt paper (n = 6, arm 0.25 m).
    #[staticmethod]
    fn nery_bezerra_santos() -> Result<Self> {
        Ok(Self(TiltRotorVehicle::nery_bezerra_santos()?))
    }

    /// Number of rotors n.
    #[getter]
    fn n(&self) -> usize {
        self.0.len()
    }
    /// The rotors, as Rotor objects.
    #[getter]
    fn rotors(&self) -> Vec<PyRotor> {
        self.0.rotors().iter().cloned().map(PyRotor).collect()
    }
    /// Γ, shape (6, 2n): [fx, fy, fz, tx, ty, tz] = Γ x, x = (f_y1, f_z1, …, f_yn, f_zn).
    #[getter]
    fn effectiveness_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let g = self.0.effectiveness();
        Array2::from_shape_fn((6, g.ncols()), |(r, c)| {
            g.get((r, c)).copied().unwrap_or(0.0)
        })
        .into_pyarray(py)
    }
    /// |Γ| T_max, shape (6,): per wrench component, a bound on what any thrusts within the
    /// rotors' limits produce; the scale of the tilt allocators' limit flags.
    #[getter]
    fn max_wrench<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        numpy::PyArray1::from_slice(py, self.0.max_wrench())
    }
    fn __len__(&self) -> usize {
        self.0.len()
    }
    fn __getnewargs__(&self) -> (Vec<PyRotor>,) {
        (self.rotors(),)
    }
    fn __repr__(&self) -> String {
        format!("TiltRotorVehicle(n={})", self.0.len())
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRotor>()?;
    m.add_class::<PyTiltRotorVehicle>()?;
    m.add("MAX_ROTORS", tilt_qp::MAX_ROTORS)?;
    Ok(())
}
