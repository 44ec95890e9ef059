//! Hexacopter batches: the `BatchAllocation` result (with only the outputs asked for), the
//! re-validation of an `out=` result, and the run of a core allocator over every row with the
//! GIL released, in stretches between which Ctrl-C is honoured.

use numpy::ndarray::Dimension;
use numpy::{Element, PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use wca_core::{Allocator, BatchOutput};

use crate::args::{any_overlap, byte_range, choice, commands, describe, out_array};
use crate::buffers::zeros;
use crate::errors::{guarded, Error, Result};

const COMMAND_LAYOUT: &str = "[T, L, M, N]";
/// The outputs of a batch, in order, with their columns (0: one value per row).
const FIELDS: [(&str, usize); OUTPUTS] = [
    ("omega", 6),
    ("omega_sq", 6),
    ("achieved", 4),
    ("weights", 3),
    ("thrust_limited", 0),
    ("torque_limited", 0),
    ("yaw_limited", 0),
    ("saturated", 0),
];
/// Number of outputs; the first `FLOATS` are float64, the others bool.
const OUTPUTS: usize = 8;
const FLOATS: usize = 4;
/// Rows per stretch run without the GIL; signals are checked between stretches
/// (about 5 ms of work each on one core).
const CHUNK_ROWS: usize = 1 << 18;
/// Stretches from this many rows are split over threads, in pieces of at most
/// `PARALLEL_PIECE` (see BENCHMARKS.md for where the split starts to pay).
const PARALLEL_ROWS: usize = 1 << 14;
const PARALLEL_PIECE: usize = 1 << 13;

/// A batch of allocations, one row per command: omega (k, 6), omega_sq (k, 6), achieved
/// (k, 4), weights (k, 3) as float64 and thrust_limited, torque_limited, yaw_limited,
/// saturated (k,) as bool, with the meanings of Allocation; an output not asked for
/// (`fields=`) is None. Pass it back as `out=` to reuse its arrays. Picklable.
#[pyclass(frozen, name = "BatchAllocation", module = "alloc._alloc")]
pub(crate) struct PyBatchAllocation {
    /// Rotor speeds ω, rad/s, shape (k, 6), or None.
    #[pyo3(get)]
    omega: Option<Py<PyAny>>,
    /// Ω = ω², shape (k, 6), or None.
    #[pyo3(get)]
    omega_sq: Option<Py<PyAny>>,
    /// The wrenches A Ω produced, shape (k, 4), or None.
    #[pyo3(get)]
    achieved: Option<Py<PyAny>>,
    /// The weights [a, b, c], shape (k, 3), or None.
    #[pyo3(get)]
    weights: Option<Py<PyAny>>,
    /// Whether each command's thrust was not delivered, shape (k,), or None.
    #[pyo3(get)]
    thrust_limited: Option<Py<PyAny>>,
    /// Whether each command's roll/pitch torque was not delivered, shape (k,), or None.
    #[pyo3(get)]
    torque_limited: Option<Py<PyAny>>,
    /// Whether each command's yaw torque was not delivered, shape (k,), or None.
    #[pyo3(get)]
    yaw_limited: Option<Py<PyAny>>,
    /// The union of the three flags, shape (k,), or None.
    #[pyo3(get)]
    saturated: Option<Py<PyAny>>,
    rows: usize,
}

impl PyBatchAllocation {
    fn arrays(&self) -> [&Option<Py<PyAny>>; OUTPUTS] {
        [
            &self.omega,
            &self.omega_sq,
            &self.achieved,
            &self.weights,
            &self.thrust_limited,
            &self.torque_limited,
            &self.yaw_limited,
            &self.saturated,
        ]
    }

    /// Which outputs this result holds, in [`FIELDS`] order.
    fn held(&self) -> [bool; OUTPUTS] {
        self.arrays().map(Option::is_some)
    }
}

#[pymethods]
impl PyBatchAllocation {
    fn __len__(&self) -> usize {
        self.rows
    }
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let rebuild = crate::values::unpickler(py, "_batch_allocation")?;
        let state = self.arrays().map(|a| a.as_ref().map(|a| a.clone_ref(py)));
        Ok((rebuild, (state, self.rows).into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        format!(
            "BatchAllocation(rows={}, fields={:?})",
            self.rows,
            field_names(self.held())
        )
    }
}

/// The typed arrays of a `BatchAllocation` (those it holds), checked for `rows`.
#[derive(Default)]
struct Outputs<'py> {
    omega: Option<Bound<'py, PyArrayDyn<f64>>>,
    omega_sq: Option<Bound<'py, PyArrayDyn<f64>>>,
    achieved: Option<Bound<'py, PyArrayDyn<f64>>>,
    weights: Option<Bound<'py, PyArrayDyn<f64>>>,
    /// `thrust_limited`, `torque_limited`, `yaw_limited`, `saturated`.
    flags: [Option<Bound<'py, PyArrayDyn<bool>>>; 4],
}

fn shape(rows: usize, columns: usize) -> Vec<usize> {
    if columns == 0 {
        vec![rows]
    } else {
        vec![rows, columns]
    }
}

fn fresh<'py, T: Element>(
    py: Python<'py>,
    wanted: bool,
    rows: usize,
    columns: usize,
) -> Result<Option<Bound<'py, PyArrayDyn<T>>>> {
    wanted.then(|| zeros(py, &shape(rows, columns))).transpose()
}

fn checked<'py, T: Element>(
    py: Python<'py>,
    array: &Option<Py<PyAny>>,
    field: (&str, usize),
    dtype: &str,
    rows: usize,
) -> Result<Option<Bound<'py, PyArrayDyn<T>>>> {
    array
        .as_ref()
        .map(|a| out_array(a.bind(py), field.0, dtype, &shape(rows, field.1)))
        .transpose()
}

impl<'py> Outputs<'py> {
    fn fresh(py: Python<'py>, wanted: [bool; OUTPUTS], rows: usize) -> Result<Self> {
        let [o, osq, ach, w, t, q, y, sat] = wanted;
        Ok(Self {
            omega: fresh(py, o, rows, 6)?,
            omega_sq: fresh(py, osq, rows, 6)?,
            achieved: fresh(py, ach, rows, 4)?,
            weights: fresh(py, w, rows, 3)?,
            flags: [
                fresh(py, t, rows, 0)?,
                fresh(py, q, rows, 0)?,
                fresh(py, y, rows, 0)?,
                fresh(py, sat, rows, 0)?,
            ],
        })
    }

    /// The arrays of `b`, re-checked: Python may have re-typed, resized or locked them.
    fn of(py: Python<'py>, b: &PyBatchAllocation, rows: usize) -> Result<Self> {
        let [o, osq, ach, w, t, q, y, sat] = FIELDS;
        Ok(Self {
            omega: checked(py, &b.omega, o, "float64", rows)?,
            omega_sq: checked(py, &b.omega_sq, osq, "float64", rows)?,
            achieved: checked(py, &b.achieved, ach, "float64", rows)?,
            weights: checked(py, &b.weights, w, "float64", rows)?,
            flags: [
                checked(py, &b.thrust_limited, t, "bool", rows)?,
                checked(py, &b.torque_limited, q, "bool", rows)?,
                checked(py, &b.yaw_limited, y, "bool", rows)?,
                checked(py, &b.saturated, sat, "bool", rows)?,
            ],
        })
    }

    fn to_result(&self, rows: usize) -> PyBatchAllocation {
        fn keep<T: Element>(a: &Option<Bound<'_, PyArrayDyn<T>>>) -> Option<Py<PyAny>> {
            a.as_ref().map(|a| a.clone().into_any().unbind())
        }
        let [thrust_limited, torque_limited, yaw_limited, saturated] =
            self.flags.each_ref().map(keep);
        PyBatchAllocation {
            omega: keep(&self.omega),
            omega_sq: keep(&self.omega_sq),
            achieved: keep(&self.achieved),
            weights: keep(&self.weights),
            thrust_limited,
            torque_limited,
            yaw_limited,
            saturated,
            rows,
        }
    }

    fn ranges(&self) -> Vec<(usize, usize)> {
        [
            self.omega.as_ref().map(byte_range),
            self.omega_sq.as_ref().map(byte_range),
            self.achieved.as_ref().map(byte_range),
            self.weights.as_ref().map(byte_range),
        ]
        .into_iter()
        .chain(self.flags.iter().map(|f| f.as_ref().map(byte_range)))
        .flatten()
        .collect()
    }
}

/// Unpickles a `BatchAllocation`: each array of its dtype and shape (an unpickled array
/// may be read-only; `out=` checks the rest when it is used), at least one of them.
#[pyfunction]
fn _batch_allocation(
    py: Python<'_>,
    arrays: [Option<Py<PyAny>>; OUTPUTS],
    rows: usize,
) -> Result<PyBatchAllocation> {
    for (k, (array, (field, columns))) in arrays.iter().zip(FIELDS).enumerate() {
        if let Some(array) = array {
            let expected = shape(rows, columns);
            let fits = if k >= FLOATS {
                array
                    .bind(py)
                    .cast::<PyArrayDyn<bool>>()
                    .is_ok_and(|a| a.shape() == expected)
            } else {
                array
                    .bind(py)
                    .cast::<PyArrayDyn<f64>>()
                    .is_ok_and(|a| a.shape() == expected)
            };
            if !fits {
                return Err(Error::input(format!(
                    "a pickled BatchAllocation's {field} is not of shape {expected:?}"
                )));
            }
        }
    }
    if arrays.iter().all(Option::is_none) {
        return Err(Error::input("a pickled BatchAllocation holds no array"));
    }
    let [omega, omega_sq, achieved, weights, thrust_limited, torque_limited, yaw_limited, saturated] =
        arrays;
    Ok(PyBatchAllocation {
        omega,
        omega_sq,
        achieved,
        weights,
        thrust_limited,
        torque_limited,
        yaw_limited,
        saturated,
        rows,
    })
}

/// The names of the outputs `held` marks.
fn field_names(held: [bool; OUTPUTS]) -> Vec<&'static str> {
    FIELDS
        .iter()
        .zip(held)
        .filter(|(_, h)| *h)
        .map(|((name, _), _)| *name)
        .collect()
}

/// Which outputs `fields` asks for: None for all, else a sequence of their names.
fn wanted_fields(fields: Option<&Bound<'_, PyAny>>) -> Result<[bool; OUTPUTS]> {
    let Some(fields) = fields.filter(|f| !f.is_none()) else {
        return Ok([true; OUTPUTS]);
    };
    let names: [&'static str; OUTPUTS] = FIELDS.map(|(name, _)| name);
    let mut wanted = [false; OUTPUTS];
    let items = fields
        .try_iter()
        .ok()
        .filter(|_| !fields.is_instance_of::<pyo3::types::PyString>());
    let Some(items) = items else {
        return Err(Error::parameter(format!(
            "fields must be a sequence of names among {names:?}, got {}",
            describe(fields)
        )));
    };
    for item in items {
        let name = choice(&item?, "fields", &names)?;
        for (slot, candidate) in wanted.iter_mut().zip(names) {
            *slot |= candidate == name;
        }
    }
    if wanted == [false; OUTPUTS] {
        return Err(Error::parameter(format!(
            "fields must name at least one of {names:?}"
        )));
    }
    Ok(wanted)
}

fn borrow<'py, T: Element>(
    array: &Option<Bound<'py, PyArrayDyn<T>>>,
    field: &str,
) -> Result<Option<PyReadwriteArrayDyn<'py, T>>> {
    array
        .as_ref()
        .map(|a| {
            a.try_readwrite()
                .map_err(|_| Error::input(format!("out.{field} is in use by another call")))
        })
        .transpose()
}

fn rows_of<'a, T: Element, const N: usize>(
    view: &'a mut Option<PyReadwriteArrayDyn<'_, T>>,
) -> Result<Option<&'a mut [[T; N]]>> {
    view.as_mut()
        .map(|v| Ok(v.as_slice_mut().map_err(PyErr::from)?.as_chunks_mut().0))
        .transpose()
}

/// The bool outputs' slices.
fn flag_slices<'a>(
    views: &'a mut [Option<PyReadwriteArrayDyn<'_, bool>>; 4],
) -> Result<[Option<&'a mut [bool]>; 4]> {
    let [t, q, y, s] = views;
    let slice = |v: &'a mut Option<PyReadwriteArrayDyn<'_, bool>>| {
        v.as_mut()
            .map(|s| s.as_slice_mut().map_err(PyErr::from))
            .transpose()
    };
    Ok([slice(t)?, slice(q)?, slice(y)?, slice(s)?])
}

/// Allocates every row of `commands` into a fresh `BatchAllocation` holding the outputs
/// `fields` asks for, or into `out`.
///
/// Every row is checked before any is written. The rows are then computed with the GIL
/// released, as NumPy does; the arrays stay referenced (and borrowed, for rust-numpy) for
/// the call, so Python can only resize them underneath with `refcheck=False`, which is
/// NumPy's own documented hazard.
pub(crate) fn allocate_batch(
    allocator: &(impl Allocator + Sync),
    commands_ob: &Bound<'_, PyAny>,
    out: Option<&Bound<'_, PyAny>>,
    fields: Option<&Bound<'_, PyAny>>,
) -> Result<Py<PyBatchAllocation>> {
    guarded(|| {
        let py = commands_ob.py();
        let wanted = wanted_fields(fields)?;
        let input = commands::<4>(commands_ob, COMMAND_LAYOUT)?;
        let (rows, _) = input.dims().into_pattern();
        let cmds = input.as_slice().map_err(PyErr::from)?.as_chunks::<4>().0;
        // Nothing may be written when a row is bad: one stretch checks all its rows itself
        // before writing, several need every row checked first.
        if cmds.len() > CHUNK_ROWS {
            wca_core::check_commands(cmds)?;
        }
        let (target, outputs) = match out.filter(|o| !o.is_none()) {
            None => {
                let outputs = Outputs::fresh(py, wanted, rows)?;
                (Py::new(py, outputs.to_result(rows))?, outputs)
            }
            Some(ob) => {
                let b = ob.cast::<PyBatchAllocation>().cloned().map_err(|_| {
                    Error::input(format!(
                        "out must be a BatchAllocation returned by allocate_batch, got {}",
                        describe(ob)
                    ))
                })?;
                let held = b.get().held();
                if b.get().rows != rows {
                    return Err(Error::input(format!(
                        "out holds {} rows, the commands {rows}",
                        b.get().rows
                    )));
                }
                if fields.is_some_and(|f| !f.is_none()) && held != wanted {
                    return Err(Error::input(format!(
                        "out holds the fields {:?}, the call asks for {:?}",
                        field_names(held),
                        field_names(wanted)
                    )));
                }
                let outputs = Outputs::of(py, b.get(), rows)?;
                (b.unbind(), outputs)
            }
        };
        let mut ranges = outputs.ranges();
        ranges.push(byte_range(&input));
        if any_overlap(&ranges) {
            return Err(Error::input(
                "out must not share memory with the commands, nor its arrays with each other",
            ));
        }
        let mut omega = borrow(&outputs.omega, "omega")?;
        let mut omega_sq = borrow(&outputs.omega_sq, "omega_sq")?;
        let mut achieved = borrow(&outputs.achieved, "achieved")?;
        let mut weights = borrow(&outputs.weights, "weights")?;
        let [t, q, y, sat] = &outputs.flags;
        let [_, _, _, _, t_name, q_name, y_name, sat_name] = FIELDS.map(|(name, _)| name);
        let mut flags = [
            borrow(t, t_name)?,
            borrow(q, q_name)?,
            borrow(y, y_name)?,
            borrow(sat, sat_name)?,
        ];
        let [thrust_limited, torque_limited, yaw_limited, saturated] = flag_slices(&mut flags)?;
        let out = BatchOutput {
            omega: rows_of::<_, 6>(&mut omega)?,
            omega_sq: rows_of::<_, 6>(&mut omega_sq)?,
            achieved: rows_of::<_, 4>(&mut achieved)?,
            weights: rows_of::<_, 3>(&mut weights)?,
            thrust_limited,
            torque_limited,
            yaw_limited,
            saturated,
        };
        run_in_stretches(py, allocator, cmds, out)?;
        Ok(target)
    })
}

/// Runs `allocator` over `cmds` into `out`, `CHUNK_ROWS` rows per GIL-free stretch.
fn run_in_stretches(
    py: Python<'_>,
    allocator: &(impl Allocator + Sync),
    mut cmds: &[[f64; 4]],
    mut out: BatchOutput<'_>,
) -> Result<()> {
    while !cmds.is_empty() {
        let mid = cmds.len().min(CHUNK_ROWS);
        let (stretch, rest) = cmds.split_at(mid);
        let (stretch_out, rest_out) = out.split_at(mid)?;
        py.detach(|| {
            if stretch.len() >= PARALLEL_ROWS {
                wca_core::allocate_batch_parallel(allocator, stretch, stretch_out, PARALLEL_PIECE)
            } else {
                allocator.allocate_batch(stretch, stretch_out)
            }
        })?;
        py.check_signals()?;
        (cmds, out) = (rest, rest_out);
    }
    Ok(())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBatchAllocation>()?;
    m.add_function(wrap_pyfunction!(_batch_allocation, m)?)?;
    Ok(())
}
