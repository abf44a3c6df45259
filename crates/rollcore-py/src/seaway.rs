//! `CoreSeaway`: a seaway's moment spectrum, seed and component law, and its realisations.

use numpy::{Ix1, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rollcore::batch::seaway::{RmsOutputs, SeawayRun, check, sweep_into};
use rollcore::batch::{
    DEFAULT_CHUNK_SIZE, Isa, Param, SweepInputs, SweepOptions, SweepOutputs, plan,
};
use rollcore::rk4::DEFAULT_MAX_BYTES;
use rollcore::seaway::interpolation::Plan;
use rollcore::seaway::{Amplitudes, Seaway};

use crate::arrays;
use crate::errors::{interrupted, to_pyerr};
use crate::model::CoreModel;

/// A seaway (`rollcore::seaway::Seaway`): `S_F` on a grid, the seed, N components per realisation,
/// equal or Rayleigh amplitudes.
#[pyclass(frozen, module = "rollmotion._rollcore")]
#[derive(Debug, Clone)]
pub struct CoreSeaway {
    pub inner: Seaway,
}

/// Components drawn between two checks for Ctrl-C in [`CoreSeaway::components`].
const COMPONENTS_PER_BLOCK: usize = 1 << 20;

/// (amplitude, frequency, phase), each an array of shape (count, N).
type ComponentArrays<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

#[pymethods]
impl CoreSeaway {
    #[new]
    #[pyo3(signature = (frequency, density, *, seed, components, rayleigh=false))]
    fn new(
        frequency: PyReadonlyArray1<'_, f64>,
        density: PyReadonlyArray1<'_, f64>,
        seed: u64,
        components: usize,
        rayleigh: bool,
    ) -> PyResult<Self> {
        let amplitudes = if rayleigh {
            Amplitudes::Rayleigh
        } else {
            Amplitudes::Equal
        };
        let inner = Seaway::new(
            frequency.as_slice()?,
            density.as_slice()?,
            seed,
            components,
            amplitudes,
        )
        .map_err(to_pyerr)?;
        Ok(Self { inner })
    }

    /// The components of realisations `first..first + count`: arrays (count, N) of amplitude,
    /// frequency and phase, drawn with the interpreter released and interruptible between blocks.
    fn components<'py>(
        &self,
        py: Python<'py>,
        first: u64,
        count: usize,
    ) -> PyResult<ComponentArrays<'py>> {
        let n = self.inner.components();
        // All three arrays are reserved before any is written: a refusal then costs no memory.
        let mut a = reserved(count, n)?;
        let mut w = reserved(count, n)?;
        let mut p = reserved(count, n)?;
        let mut one = Vec::new();
        one.try_reserve_exact(n).map_err(|_| out_of_memory(1, n))?;
        one.resize(n, rollcore::seaway::Component::default());
        let block = (COMPONENTS_PER_BLOCK / n.max(1)).max(1);
        let mut j = 0;
        while j < count {
            let rows = block.min(count - j);
            py.detach(|| {
                for row in j..j + rows {
                    self.inner.realisation_into(first + row as u64, &mut one);
                    a.extend(one.iter().map(|c| c.amplitude));
                    w.extend(one.iter().map(|c| c.frequency));
                    p.extend(one.iter().map(|c| c.phase));
                }
            });
            py.check_signals()?;
            j += rows;
        }
        let shape = |v: Vec<f64>| -> PyResult<Bound<'py, PyArray2<f64>>> {
            numpy::PyArray1::from_vec(py, v).reshape([count, n])
        };
        Ok((shape(a)?, shape(w)?, shape(p)?))
    }

    /// `m0 = ∫S_F dω`.
    fn variance(&self) -> f64 {
        self.inner.variance()
    }

    /// The highest frequency a component can take (rad/s).
    fn max_frequency(&self) -> f64 {
        self.inner.max_frequency()
    }

    /// How a sweep at step `dt` evaluates the realisations: (R, W, bound), the stage values per
    /// coarse step, the filter's taps and its error bound relative to Σ|a|.
    fn plan(&self, dt: f64) -> (usize, usize, f64) {
        let plan = Plan::new(self.inner.max_frequency(), dt, self.inner.components());
        (plan.ratio, plan.taps, plan.bound)
    }

    fn __repr__(&self) -> String {
        format!(
            "CoreSeaway(seed={}, components={}, variance={})",
            self.inner.seed(),
            self.inner.components(),
            self.inner.variance()
        )
    }
}

/// RK4 of every (x0[j], v0[j]) in realisation `first_index + j` of `sea`, the interpreter
/// released: the outputs of `sweep` and `roll_rms`, `velocity_rms` (over t >= `warmup`).
/// `direct` rotates every component at every stage time instead of interpolating.
#[pyfunction(name = "seaway_sweep")]
#[pyo3(signature = (model, sea, x0, v0, *, t_end, dt, first_index=0, warmup=0.0, direct=false,
                    capsize_angle=None, params=None, keep_every=None,
                    max_bytes=DEFAULT_MAX_BYTES, chunk_size=DEFAULT_CHUNK_SIZE, threads=None,
                    isa=None))]
#[allow(clippy::too_many_arguments, clippy::too_many_lines)]
pub fn seaway_sweep_py<'py>(
    py: Python<'py>,
    model: &CoreModel,
    sea: &CoreSeaway,
    x0: PyReadonlyArray1<'py, f64>,
    v0: PyReadonlyArray1<'py, f64>,
    t_end: f64,
    dt: f64,
    first_index: u64,
    warmup: f64,
    direct: bool,
    capsize_angle: Option<f64>,
    params: Option<Vec<(String, PyReadonlyArray1<'py, f64>)>>,
    keep_every: Option<u64>,
    max_bytes: u64,
    chunk_size: usize,
    threads: Option<usize>,
    isa: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let roll = model.inner.clone();
    let options = SweepOptions {
        t_end,
        dt,
        capsize_angle,
        keep_every,
        max_bytes,
        chunk_size,
        threads,
        isa: isa.map(Isa::from_name).transpose().map_err(to_pyerr)?,
        general_kernel: false,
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
    let checked = plan(&roll, &inputs, &options).map_err(to_pyerr)?;
    let evaluation = if direct {
        Plan::direct(dt)
    } else {
        Plan::new(sea.inner.max_frequency(), dt, sea.inner.components())
    };
    let run = SeawayRun {
        sea: &sea.inner,
        plan: &evaluation,
        first_index,
        warmup,
    };
    check(&roll, &inputs, &options, &run).map_err(to_pyerr)?;
    let (n, m) = (checked.n, checked.kept_points);
    // Uninitialised (numpy.empty): the kernel writes every element of every output.
    let summary = || arrays::empty::<f64, Ix1>(py, &[n]);
    let summaries: [Bound<'py, PyArray1<f64>>; 6] = [
        summary()?,
        summary()?,
        summary()?,
        summary()?,
        summary()?,
        summary()?,
    ];
    let status = arrays::empty::<u8, Ix1>(py, &[n])?;
    let kept = arrays::kept(py, n, m)?;
    {
        let mut guards: Vec<_> = summaries.iter().map(PyArrayMethods::readwrite).collect();
        let mut status_guard = status.readwrite();
        let mut kept_guards = kept
            .as_ref()
            .map(|(_, x, v)| (x.readwrite(), v.readwrite()));
        let [max_abs_x, t_capsize, x_end, v_end, roll_rms, velocity_rms] = &mut guards[..] else {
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
        let rms = RmsOutputs {
            roll_rms: roll_rms.as_slice_mut()?,
            velocity_rms: velocity_rms.as_slice_mut()?,
        };
        py.detach(|| sweep_into(&roll, &inputs, &options, &run, outputs, rms, &interrupted))
            .map_err(to_pyerr)?;
    }
    let out = PyDict::new(py);
    let names = [
        "max_abs_x",
        "t_capsize",
        "x_end",
        "v_end",
        "roll_rms",
        "velocity_rms",
    ];
    for (name, array) in names.into_iter().zip(summaries) {
        out.set_item(name, array)?;
    }
    out.set_item("status", status)?;
    if let Some((t, x, v)) = kept {
        checked
            .grid
            .write_kept_times(keep_every.unwrap_or(1), t.readwrite().as_slice_mut()?);
        out.set_item("t", t)?;
        out.set_item("x", x)?;
        out.set_item("v", v)?;
    }
    out.set_item("isa", checked.isa.name())?;
    Ok(out)
}

/// An empty vector with room for `count · n` values, or a `MemoryError` naming the sizes when the
/// allocator refuses them (a plain `vec!` would abort the interpreter). Under the operating
/// system's overcommit a granted reservation can still fail when written; the caller's
/// `max_bytes` is the bound that holds everywhere.
fn reserved(count: usize, n: usize) -> PyResult<Vec<f64>> {
    let len = count
        .checked_mul(n)
        .ok_or_else(|| out_of_memory(count, n))?;
    let mut values = Vec::new();
    values
        .try_reserve_exact(len)
        .map_err(|_| out_of_memory(count, n))?;
    Ok(values)
}

fn out_of_memory(count: usize, n: usize) -> PyErr {
    let bytes = 8.0 * count as f64 * n as f64;
    pyo3::exceptions::PyMemoryError::new_err(format!(
        "count = {count}, components = {n}: the components ({bytes:.4e} bytes per array) could \
         not be allocated: ask for fewer trajectories or components"
    ))
}
