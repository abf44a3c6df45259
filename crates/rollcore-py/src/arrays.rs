//! Output arrays allocated by numpy itself (`numpy.empty`, `numpy.zeros`), so that an
//! allocation it cannot make reaches Python as numpy's `MemoryError`. rust-numpy's
//! `PyArray::new` and `PyArray::zeros` panic on it instead, and the panic arrives as a
//! `PanicException`, which `except Exception` does not catch.

use numpy::ndarray::Dimension;
use numpy::{Element, PyArray};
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
