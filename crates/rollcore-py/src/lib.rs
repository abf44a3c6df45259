//! `rollmotion._rollcore`: the pyo3 bindings of rollcore. Argument conversion, the release of
//! the interpreter and error conversion live here; every computation lives in rollcore.

// pyo3 hands arguments over by value (owned array views, errors): that is its calling convention.
#![allow(clippy::needless_pass_by_value)]

use pyo3::prelude::*;

mod arrays;
mod errors;
mod floquet;
mod hill;
mod hpm;
mod model;
mod seaway;
mod simulate;
mod sweep;

#[pymodule]
fn _rollcore(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<model::CoreDamping>()?;
    m.add_class::<model::CorePolynomial>()?;
    m.add_class::<model::CoreGzTable>()?;
    m.add_class::<model::CoreParametric>()?;
    m.add_class::<model::CoreForcing>()?;
    m.add_class::<model::CoreModel>()?;
    m.add_class::<simulate::SimulateOutput>()?;
    m.add_function(wrap_pyfunction!(simulate::simulate_py, m)?)?;
    m.add_class::<hpm::HpmCore>()?;
    m.add_class::<seaway::CoreSeaway>()?;
    m.add("SEAWAY_KEY", rollcore::seaway::SEAWAY_KEY)?;
    m.add("HPM_DEFAULT_HARMONICS", rollcore::hpm::DEFAULT_HARMONICS)?;
    m.add("HPM_MAX_ORDER", rollcore::hpm::MAX_ORDER)?;
    m.add(
        "HPM_MAX_CHECK_STEPS",
        rollcore::hpm::series::MAX_CHECK_STEPS,
    )?;
    m.add("HPM_MAX_HARMONICS", rollcore::hpm::MAX_HARMONICS)?;
    m.add("HPM_MAX_TERMS", rollcore::hpm::MAX_TERMS)?;
    m.add("HPM_MAX_PRODUCTS", rollcore::hpm::MAX_PRODUCTS)?;
    m.add(
        "HPM_MAX_TOTAL_TERMS",
        rollcore::hpm::series::MAX_TOTAL_TERMS,
    )?;
    m.add_function(wrap_pyfunction!(floquet::monodromy_py, m)?)?;
    m.add_function(wrap_pyfunction!(hill::hill_monodromies_py, m)?)?;
    m.add("FLOQUET_DEFAULT_STEPS", rollcore::floquet::DEFAULT_STEPS)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_py, m)?)?;
    m.add_function(wrap_pyfunction!(seaway::seaway_sweep_py, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::available_isas, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_size, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::grid_steps, m)?)?;
    m.add_class::<sweep::SweepOutput>()?;
    constants(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// The constants the Python layer would otherwise repeat.
fn constants(m: &Bound<'_, PyModule>) -> PyResult<()> {
    use rollcore::batch;
    m.add("DEFAULT_MAX_BYTES", rollcore::rk4::DEFAULT_MAX_BYTES)?;
    m.add("DEFAULT_CHUNK_SIZE", batch::DEFAULT_CHUNK_SIZE)?;
    m.add("LANES", batch::LANES)?;
    m.add("MAX_STEPS", rollcore::grid::MAX_STEPS)?;
    let names: Vec<&str> = batch::Param::ALL.iter().map(|p| p.name()).collect();
    m.add("SWEEP_PARAMS", pyo3::types::PyTuple::new(m.py(), names)?)?;
    m.add(
        "STATUS_NAMES",
        pyo3::types::PyTuple::new(m.py(), batch::STATUS_NAMES)?,
    )?;
    m.add("COMPLETED", batch::COMPLETED)?;
    m.add("CAPSIZED", batch::CAPSIZED)?;
    m.add("NON_FINITE", batch::NON_FINITE)?;
    m.add("OUT_OF_RANGE", batch::OUT_OF_RANGE)?;
    m.add("GZ_MAX_BUCKETS", rollcore::model::gz::MAX_BUCKETS)?;
    m.add("FLUSH_BELOW", rollcore::step::FLUSH_BELOW)?;
    m.add("FLUSH_EVERY", rollcore::step::FLUSH_EVERY)?;
    m.add("SIGNAL_ANCHOR_EVERY", rollcore::model::signal::ANCHOR_EVERY)?;
    Ok(())
}
