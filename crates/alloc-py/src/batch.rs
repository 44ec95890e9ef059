//! Hexacopter batches: the `BatchAllocation` result, the re-validation of an `out=` result,
//! and the run of a core allocator over every row with the GIL released, in chunks between
//! which Ctrl-C is honoured.

use numpy::ndarray::Dimension;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use wca_core::{Allocator, BatchOutput};

use crate::args::{any_overlap, byte_range, commands, instance, out_array};
use crate::buffers::zeros;
use crate::errors::{guarded, Error, Result};

const COMMAND_LAYOUT: &str = "[T, L, M, N]";
/// Rows per stretch run without the GIL; signals are checked between stretches
/// (about 5 ms of work each on one core).
const CHUNK_ROWS: usize = 1 << 18;
/// Stretches from this many rows are split over threads, in pieces of `PARALLEL_PIECE`
/// (see BENCHMARKS.md for where the split starts to pay).
const PARALLEL_ROWS: usize = 1 << 14;
const PARALLEL_PIECE: usize = 1 << 13;

/// A batch of allocations, one row per command: omega (k, 6), omega_sq (k, 6), achieved
/// (k, 4), weights (k, 3) as float64 and saturated (k,) as bool, with the meanings of
/// Allocation. Pass it back as `out=` to reuse its arrays. Picklable.
#[pyclass(frozen, name = "BatchAllocation", module = "alloc._alloc")]
pub(crate) struct PyBatchAllocation {
    /// Rotor speeds ω, rad/s, shape (k, 6).
    #[pyo3(get)]
    omega: Py<PyAny>,
    /// Ω = ω², shape (k, 6).
    #[pyo3(get)]
    omega_sq: Py<PyAny>,
    /// The wrenches A Ω produced, shape (k, 4).
    #[pyo3(get)]
    achieved: Py<PyAny>,
    /// The weights [a, b, c], shape (k, 3).
    #[pyo3(get)]
    weights: Py<PyAny>,
    /// Whether each command was reduced, shape (k,).
    #[pyo3(get)]
    saturated: Py<PyAny>,
    rows: usize,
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
        let rebuild = py.import("alloc._alloc")?.getattr("_batch_allocation")?;
        let state = (
            self.omega.clone_ref(py),
            self.omega_sq.clone_ref(py),
            self.achieved.clone_ref(py),
            self.weights.clone_ref(py),
            self.saturated.clone_ref(py),
        );
        Ok((rebuild, state.into_pyobject(py)?))
    }
    fn __repr__(&self) -> String {
        format!("BatchAllocation(rows={})", self.rows)
    }
}

/// The five typed arrays of a `BatchAllocation`, checked for `rows`.
struct Outputs<'py> {
    omega: Bound<'py, PyArrayDyn<f64>>,
    omega_sq: Bound<'py, PyArrayDyn<f64>>,
    achieved: Bound<'py, PyArrayDyn<f64>>,
    weights: Bound<'py, PyArrayDyn<f64>>,
    saturated: Bound<'py, PyArrayDyn<bool>>,
}

impl<'py> Outputs<'py> {
    fn fresh(py: Python<'py>, rows: usize) -> Result<Self> {
        Ok(Self {
            omega: zeros(py, &[rows, 6])?,
            omega_sq: zeros(py, &[rows, 6])?,
            achieved: zeros(py, &[rows, 4])?,
            weights: zeros(py, &[rows, 3])?,
            saturated: zeros(py, &[rows])?,
        })
    }

    /// The arrays of `b`, re-checked: Python may have re-typed, resized or locked them.
    fn of(py: Python<'py>, b: &PyBatchAllocation, rows: usize) -> Result<Self> {
        Ok(Self {
            omega: out_array(b.omega.bind(py), "omega", "float64", &[rows, 6])?,
            omega_sq: out_array(b.omega_sq.bind(py), "omega_sq", "float64", &[rows, 6])?,
            achieved: out_array(b.achieved.bind(py), "achieved", "float64", &[rows, 4])?,
            weights: out_array(b.weights.bind(py), "weights", "float64", &[rows, 3])?,
            saturated: out_array(b.saturated.bind(py), "saturated", "bool", &[rows])?,
        })
    }

    fn to_result(&self, rows: usize) -> PyBatchAllocation {
        PyBatchAllocation {
            omega: self.omega.clone().into_any().unbind(),
            omega_sq: self.omega_sq.clone().into_any().unbind(),
            achieved: self.achieved.clone().into_any().unbind(),
            weights: self.weights.clone().into_any().unbind(),
            saturated: self.saturated.clone().into_any().unbind(),
            rows,
        }
    }

    fn ranges(&self) -> [(usize, usize); 5] {
        [
            byte_range(&self.omega),
            byte_range(&self.omega_sq),
            byte_range(&self.achieved),
            byte_range(&self.weights),
            byte_range(&self.saturated),
        ]
    }
}

/// Unpickles a `BatchAllocation`, checking its arrays as `out=` would.
#[pyfunction]
fn _batch_allocation(
    py: Python<'_>,
    omega: &Bound<'_, PyAny>,
    omega_sq: &Bound<'_, PyAny>,
    achieved: &Bound<'_, PyAny>,
    weights: &Bound<'_, PyAny>,
    saturated: &Bound<'_, PyAny>,
) -> Result<PyBatchAllocation> {
    let rows = saturated
        .cast::<numpy::PyUntypedArray>()
        .ok()
        .and_then(|a| a.shape().first().copied())
        .ok_or_else(|| Error::input("saturated must be a 1-D bool array"))?;
    let b = PyBatchAllocation {
        omega: omega.clone().unbind(),
        omega_sq: omega_sq.clone().unbind(),
        achieved: achieved.clone().unbind(),
        weights: weights.clone().unbind(),
        saturated: saturated.clone().unbind(),
        rows,
    };
    Outputs::of(py, &b, rows)?;
    Ok(b)
}

fn borrow<'py, T: numpy::Element>(
    array: &Bound<'py, PyArrayDyn<T>>,
    field: &str,
) -> Result<PyReadwriteArrayDyn<'py, T>> {
    array
        .try_readwrite()
        .map_err(|_| Error::input(format!("out.{field} is in use by another call")))
}

fn rows_of<'a, T, const N: usize>(
    view: &'a mut PyReadwriteArrayDyn<'_, T>,
) -> Result<&'a mut [[T; N]]>
where
    T: numpy::Element,
{
    Ok(view.as_slice_mut().map_err(PyErr::from)?.as_chunks_mut().0)
}

/// Allocates every row of `commands` into a fresh `BatchAllocation` or into `out`.
///
/// Every row is checked before any is written. The rows are then computed with the GIL
/// released, as NumPy does; the arrays stay referenced (and borrowed, for rust-numpy) for
/// the call, so Python can only resize them underneath with `refcheck=False`, which is
/// NumPy's own documented hazard.
pub(crate) fn allocate_batch(
    allocator: &(impl Allocator + Sync),
    commands_ob: &Bound<'_, PyAny>,
    out: Option<&Bound<'_, PyAny>>,
) -> Result<Py<PyBatchAllocation>> {
    guarded(|| {
        let py = commands_ob.py();
        let input = commands::<4>(commands_ob, COMMAND_LAYOUT)?;
        let (rows, _) = input.dims().into_pattern();
        let cmds = input.as_slice().map_err(PyErr::from)?.as_chunks::<4>().0;
        wca_core::check_commands(cmds)?;
        let (target, outputs) = match out {
            None => {
                let outputs = Outputs::fresh(py, rows)?;
                (Py::new(py, outputs.to_result(rows))?, outputs)
            }
            Some(ob) => {
                let b = instance::<PyBatchAllocation>(
                    ob,
                    "out",
                    "a BatchAllocation returned by allocate_batch",
                )
                .map_err(|e| Error::input(PyErr::from(e).to_string()))?;
                if b.get().rows != rows {
                    return Err(Error::input(format!(
                        "out holds {} rows, the commands {rows}",
                        b.get().rows
                    )));
                }
                let outputs = Outputs::of(py, b.get(), rows)?;
                (b.unbind(), outputs)
            }
        };
        let mut ranges = outputs.ranges().to_vec();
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
        let mut saturated = borrow(&outputs.saturated, "saturated")?;
        let out = BatchOutput {
            omega: rows_of::<_, 6>(&mut omega)?,
            omega_sq: rows_of::<_, 6>(&mut omega_sq)?,
            achieved: rows_of::<_, 4>(&mut achieved)?,
            weights: rows_of::<_, 3>(&mut weights)?,
            saturated: saturated.as_slice_mut().map_err(PyErr::from)?,
        };
        run_in_stretches(py, allocator, cmds, out)?;
        Ok(target)
    })
}

/// Runs `allocator` over `cmds` into `out`, `CHUNK_ROWS` rows per GIL-free stretch.
fn run_in_stretches(
    py: Python<'_>,
    allocator: &(impl Allocator + Sync),
    cmds: &[[f64; 4]],
    out: BatchOutput<'_>,
) -> Result<()> {
    let BatchOutput {
        omega,
        omega_sq,
        achieved,
        weights,
        saturated,
    } = out;
    let stretches = cmds
        .chunks(CHUNK_ROWS)
        .zip(omega.chunks_mut(CHUNK_ROWS))
        .zip(omega_sq.chunks_mut(CHUNK_ROWS))
        .zip(achieved.chunks_mut(CHUNK_ROWS))
        .zip(weights.chunks_mut(CHUNK_ROWS))
        .zip(saturated.chunks_mut(CHUNK_ROWS));
    for (((((c, omega), omega_sq), achieved), weights), saturated) in stretches {
        let out = BatchOutput {
            omega,
            omega_sq,
            achieved,
            weights,
            saturated,
        };
        py.detach(|| {
            if c.len() >= PARALLEL_ROWS {
                wca_core::allocate_batch_parallel(allocator, c, out, PARALLEL_PIECE)
            } else {
                allocator.allocate_batch(c, out)
            }
        })?;
        py.check_signals()?;
    }
    Ok(())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyBatchAllocation>()?;
    m.add_function(wrap_pyfunction!(_batch_allocation, m)?)?;
    Ok(())
}
