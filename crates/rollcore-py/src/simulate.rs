//! `simulate`: one RK4 trajectory with full output, written straight into one numpy array.

use numpy::{Ix2, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use rollcore::rk4::{RunOptions, Status, TrajectoryRows, simulate_into};

use crate::arrays;
use crate::errors::{interrupted, to_pyerr};
use crate::model::CoreModel;

/// The output of [`simulate_py`].
#[pyclass(frozen, module = "rollmotion._rollcore")]
pub struct SimulateOutput {
    /// (6, capacity) float64: rows t, x, v, a, restoring, damping, the first `len` columns used.
    #[pyo3(get)]
    rows: Py<PyArray2<f64>>,
    #[pyo3(get)]
    len: usize,
    /// "completed", "capsized", "`non_finite`" or "`out_of_range`".
    #[pyo3(get)]
    status: &'static str,
    /// When the run ended: `t_end`, the capsize time, or the end of the step that stopped it.
    #[pyo3(get)]
    t_status: f64,
}

/// RK4 from (x0, v0) at t = 0 to `t_end` with step dt, the interpreter released.
///
/// One array, not six: numpy backs a large array with huge pages, which spares thousands of
/// page faults on a long output.
#[pyfunction(name = "simulate")]
#[pyo3(signature = (model, x0, v0, *, t_end, dt, keep_every=1, capsize_angle=None,
                    max_bytes=rollcore::rk4::DEFAULT_MAX_BYTES))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_py(
    py: Python<'_>,
    model: &CoreModel,
    x0: f64,
    v0: f64,
    t_end: f64,
    dt: f64,
    keep_every: u64,
    capsize_angle: Option<f64>,
    max_bytes: u64,
) -> PyResult<SimulateOutput> {
    let roll = &model.inner;
    let options = RunOptions {
        t_end,
        dt,
        keep_every,
        capsize_angle,
        max_bytes,
    };
    // Validated before allocating, so that an output too large is refused at once.
    let capacity = options
        .validate()
        .map_err(to_pyerr)?
        .kept_points(keep_every) as usize;
    let buffer = arrays::zeros::<f64, Ix2>(py, &[6, capacity])?;
    let summary = {
        let mut guard = buffer.readwrite();
        let data = guard.as_slice_mut()?;
        let mut chunks = data.chunks_exact_mut(capacity.max(1));
        let rows = std::array::from_fn(|_| chunks.next().unwrap_or_default());
        let mut rows = TrajectoryRows { rows };
        py.detach(|| simulate_into(roll, x0, v0, &options, &mut rows, &interrupted))
            .map_err(to_pyerr)?
    };
    let (status, t_status) = match summary.status {
        Status::Completed => ("completed", t_end),
        Status::Capsized { t } => ("capsized", t),
        Status::NonFinite { t } => ("non_finite", t),
        Status::OutOfRange { t } => ("out_of_range", t),
    };
    Ok(SimulateOutput {
        rows: buffer.unbind(),
        len: summary.len,
        status,
        t_status,
    })
}
