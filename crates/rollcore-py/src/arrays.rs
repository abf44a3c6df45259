//! Output arrays allocated by numpy itself (`numpy.empty`, `numpy.zeros`), so that an
//! allocation it cannot make reaches Python as numpy's `MemoryError`. rust-numpy's
//! `PyArray::new` and `PyArray::zeros` panic on it instead, and the panic arrives as a
//! `PanicException`, which `except Exception` does not catch.

use numpy::ndarray::Dimension;
use numpy::{Element, Ix1, Ix2, PyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// `numpy.empty(shape, dtype=T)`: uninitialised, for outputs the kernel writes in full.
pub fn empty<'py, T: Element, D: Dimension>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArray<T, D>>> {
    allocate(py, "empty", shape)
}

/// `numpy.zeros(shape, dtype=T)`.
pub fn zeros<'py, T: Element, D: Dimension>(
    py: Python<'py>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArray<T, D>>> {
    allocate(py, "zeros", shape)
}

/// The kept times t (m) and states x, v (n × m) of a sweep, uninitialised; None when no point
/// is kept (m = 0).
pub type Kept<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray2<f64>>,
);

/// [`Kept`] arrays for n trajectories and m kept points.
pub fn kept(py: Python<'_>, n: usize, m: usize) -> PyResult<Option<Kept<'_>>> {
    if m == 0 {
        return Ok(None);
    }
    Ok(Some((
        empty::<f64, Ix1>(py, &[m])?,
        empty::<f64, Ix2>(py, &[n, m])?,
        empty::<f64, Ix2>(py, &[n, m])?,
    )))
}

fn allocate<'py, T: Element, D: Dimension>(
    py: Python<'py>,
    function: &str,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArray<T, D>>> {
    let array = py
        .import("numpy")?
        .getattr(function)?
        .call1((PyTuple::new(py, shape)?, numpy::dtype::<T>(py)))?;
    Ok(array.cast_into::<PyArray<T, D>>()?)
}
