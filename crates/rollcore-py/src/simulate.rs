//! `simulate`: one RK4 trajectory with full output.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rollcore::rk4::{RunOptions, Status, simulate};

use crate::errors::{interrupted, to_pyerr};
use crate::model::CoreModel;

/// RK4 from (x0, v0) at t = 0 to t_end with step dt, the interpreter released.
///
/// Returns a dict of numpy arrays t, x, v, a, restoring, damping and the status
/// ("completed", "capsized" or "non_finite") with the time at which it ended.
#[pyfunction(name = "simulate")]
#[pyo3(signature = (model, x0, v0, *, t_end, dt, keep_every=1, capsize_angle=None,
                    max_bytes=rollcore::rk4::DEFAULT_MAX_BYTES))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_py<'py>(
    py: Python<'py>,
    model: &CoreModel,
    x0: f64,
    v0: f64,
    t_end: f64,
    dt: f64,
    keep_every: u64,
    capsize_angle: Option<f64>,
    max_bytes: u64,
) -> PyResult<Bound<'py, PyDict>> {
    let roll = model.inner;
    let options = RunOptions {
        t_end,
        dt,
        keep_every,
        capsize_angle,
        max_bytes,
    };
    let (traj, derived) = py
        .detach(|| {
            simulate(&roll, x0, v0, &options, &interrupted).map(|traj| {
                let n = traj.t.len();
                let mut derived = [
                    Vec::with_capacity(n),
                    Vec::with_capacity(n),
                    Vec::with_capacity(n),
                ];
                for i in 0..n {
                    let (t, x, v) = (traj.t[i], traj.x[i], traj.v[i]);
                    derived[0].push(roll.acceleration(t, x, v));
                    derived[1].push(roll.restoring.moment(x));
                    derived[2].push(roll.damping.moment(v));
                }
                (traj, derived)
            })
        })
        .map_err(to_pyerr)?;
    let (status, t_status) = match traj.status {
        Status::Completed => ("completed", traj.t.last().copied().unwrap_or(0.0)),
        Status::Capsized { t } => ("capsized", t),
        Status::NonFinite { t } => ("non_finite", t),
    };
    let out = PyDict::new(py);
    let [a, restoring, damping] = derived;
    out.set_item("t", traj.t.into_pyarray(py))?;
    out.set_item("x", traj.x.into_pyarray(py))?;
    out.set_item("v", traj.v.into_pyarray(py))?;
    out.set_item("a", a.into_pyarray(py))?;
    out.set_item("restoring", restoring.into_pyarray(py))?;
    out.set_item("damping", damping.into_pyarray(py))?;
    out.set_item("status", status)?;
    out.set_item("t_status", t_status)?;
    Ok(out)
}
