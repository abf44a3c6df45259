//! `sweep`: batched RK4 over many initial states (and per-trajectory values), outputs written by
//! the kernel straight into numpy arrays allocated here.

use numpy::{Ix1, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use rollcore::batch::{
    DEFAULT_CHUNK_SIZE, Isa, Param, SweepInputs, SweepOptions, SweepOutputs, output_size, plan,
    sweep_into,
};
use rollcore::rk4::DEFAULT_MAX_BYTES;

use crate::arrays;
use crate::errors::{interrupted, to_pyerr};
use crate::model::CoreModel;

/// The output of [`sweep_py`]: per-trajectory summaries and, with `keep_every`, the kept states.
#[pyclass(frozen, module = "rollmotion._rollcore")]
pub struct SweepOutput {
    #[pyo3(get)]
    max_abs_x: Py<PyArray1<f64>>,
    /// NaN where the ship did not capsize.
    #[pyo3(get)]
    t_capsize: Py<PyArray1<f64>>,
    #[pyo3(get)]
    x_end: Py<PyArray1<f64>>,
    #[pyo3(get)]
    v_end: Py<PyArray1<f64>>,
    /// uint8: 0 completed, 1 capsized, 2 non-finite, 3 out of a table's range.
    #[pyo3(get)]
    status: Py<PyArray1<u8>>,
    /// The kept times (m,), with `keep_every`.
    #[pyo3(get)]
    t: Option<Py<PyArray1<f64>>>,
    /// The kept angles (n, m), NaN after a trajectory stopped.
    #[pyo3(get)]
    x: Option<Py<PyArray2<f64>>>,
    /// The kept velocities (n, m).
    #[pyo3(get)]
    v: Option<Py<PyArray2<f64>>>,
    /// The kernel copy that ran.
    #[pyo3(get)]
    isa: &'static str,
}

/// RK4 for every (x0[j], v0[j]) from t = 0 to `t_end`, the interpreter released.
#[pyfunction(name = "sweep")]
#[pyo3(signature = (model, x0, v0, *, t_end, dt, capsize_angle=None, params=None,
                    keep_every=None, max_bytes=DEFAULT_MAX_BYTES,
                    chunk_size=DEFAULT_CHUNK_SIZE, threads=None, isa=None, general_kernel=false))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_py<'py>(
    py: Python<'py>,
    model: &CoreModel,
    x0: PyReadonlyArray1<'py, f64>,
    v0: PyReadonlyArray1<'py, f64>,
    t_end: f64,
    dt: f64,
    capsize_angle: Option<f64>,
    params: Option<Vec<(String, PyReadonlyArray1<'py, f64>)>>,
    keep_every: Option<u64>,
    max_bytes: u64,
    chunk_size: usize,
    threads: Option<usize>,
    isa: Option<&str>,
    general_kernel: bool,
) -> PyResult<SweepOutput> {
    let roll = &model.inner;
    let options = SweepOptions {
        t_end,
        dt,
        capsize_angle,
        keep_every,
        max_bytes,
        chunk_size,
        threads,
        isa: isa.map(Isa::from_name).transpose().map_err(to_pyerr)?,
        general_kernel,
    };
    let params = params.unwrap_or_default();
    let mut named = Vec::with_capacity(params.len());
    for (name, values) in &params {
        named.push((
            Param::from_name(name).map_err(to_pyerr)?,
            values.as_slice()?,
        ));
    }
    let inputs = SweepInputs {
        x0: x0.as_slice()?,
        v0: v0.as_slice()?,
        params: &named,
    };
    // every check, and the size refused, before anything is allocated
    let plan = plan(roll, &inputs, &options).map_err(to_pyerr)?;
    let (n, m) = (plan.n, plan.kept_points);
    // Uninitialised (numpy.empty): the kernel writes every element of every output.
    let summary = || arrays::empty::<f64, Ix1>(py, &[n]);
    let summaries: [Bound<'py, PyArray1<f64>>; 4] =
        [summary()?, summary()?, summary()?, summary()?];
    let status = arrays::empty::<u8, Ix1>(py, &[n])?;
    let kept = arrays::kept(py, n, m)?;
    {
        let mut guards: Vec<_> = summaries.iter().map(PyArrayMethods::readwrite).collect();
        let mut status_guard = status.readwrite();
        let mut kept_guards = kept
            .as_ref()
            .map(|(_, x, v)| (x.readwrite(), v.readwrite()));
        let [max_abs_x, t_capsize, x_end, v_end] = &mut guards[..] else {
            unreachable!()
        };
        let (kept_x, kept_v) = match kept_guards.as_mut() {
            Some((x, v)) => (Some(x.as_slice_mut()?), Some(v.as_slice_mut()?)),
            None => (None, None),
        };
        let outputs = SweepOutputs {
            max_abs_x: max_abs_x.as_slice_mut()?,
            t_capsize: t_capsize.as_slice_mut()?,
            x_end: x_end.as_slice_mut()?,
            v_end: v_end.as_slice_mut()?,
            status: status_guard.as_slice_mut()?,
            kept_x,
            kept_v,
        };
        py.detach(|| sweep_into(roll, &inputs, &options, outputs, &interrupted))
            .map_err(to_pyerr)?;
    }
    let [max_abs_x, t_capsize, x_end, v_end] = summaries.map(Bound::unbind);
    let (t, x, v) = match kept {
        Some((t, x, v)) => {
            plan.grid
                .write_kept_times(keep_every.unwrap_or(1), t.readwrite().as_slice_mut()?);
            (Some(t.unbind()), Some(x.unbind()), Some(v.unbind()))
        }
        None => (None, None, None),
    };
    Ok(SweepOutput {
        max_abs_x,
        t_capsize,
        x_end,
        v_end,
        status: status.unbind(),
        t,
        x,
        v,
        isa: plan.isa.name(),
    })
}

/// The kernel copies this processor can run, fastest first.
#[pyfunction]
pub fn available_isas() -> Vec<&'static str> {
    Isa::available().into_iter().map(Isa::name).collect()
}

/// (bytes, kept points per trajectory) of a sweep of n trajectories; raises as `sweep` would
/// for a bad grid or an output beyond `max_bytes`.
#[pyfunction]
#[pyo3(signature = (n, *, t_end, dt, keep_every=None, max_bytes=DEFAULT_MAX_BYTES))]
pub fn sweep_size(
    n: usize,
    t_end: f64,
    dt: f64,
    keep_every: Option<u64>,
    max_bytes: u64,
) -> PyResult<(u128, usize)> {
    let mut options = SweepOptions::new(t_end, dt);
    options.keep_every = keep_every;
    options.max_bytes = max_bytes;
    let (_, kept, bytes) = output_size(n, &options).map_err(to_pyerr)?;
    Ok((bytes, kept))
}

/// The number of steps of the grid of `t_end` and `dt` (the last one ends on `t_end`).
#[pyfunction]
pub fn grid_steps(t_end: f64, dt: f64) -> PyResult<u64> {
    Ok(rollcore::TimeGrid::new(t_end, dt).map_err(to_pyerr)?.steps)
}
