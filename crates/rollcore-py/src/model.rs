//! `CoreModel`: the validated model description that Python hands to every core function.

use pyo3::prelude::*;
use rollcore::{Damping, Harmonic, Restoring, RollModel};

use crate::errors::to_pyerr;

/// `x'' + D(x') + R(x) = F(t)` with
/// `D(v) = d1·v + d2·|v|·v + d3·v³ + s2·v²`, `R(x) = c1·x + c3·x³ + c5·x⁵`,
/// `F(t) = amplitude·cos(frequency·t + phase)`.
#[pyclass(frozen, module = "rollmotion._rollcore")]
#[derive(Debug, Clone)]
pub struct CoreModel {
    pub inner: RollModel,
}

#[pymethods]
impl CoreModel {
    #[new]
    #[pyo3(signature = (*, d1=0.0, d2=0.0, d3=0.0, s2=0.0, c1=0.0, c3=0.0, c5=0.0,
                        amplitude=None, frequency=None, phase=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        d1: f64,
        d2: f64,
        d3: f64,
        s2: f64,
        c1: f64,
        c3: f64,
        c5: f64,
        amplitude: Option<f64>,
        frequency: Option<f64>,
        phase: f64,
    ) -> PyResult<Self> {
        let forcing = match (amplitude, frequency) {
            (None, None) => None,
            (a, w) => Some(Harmonic {
                amplitude: a.unwrap_or(0.0),
                frequency: w.unwrap_or(0.0),
                phase,
            }),
        };
        let inner = RollModel {
            damping: Damping {
                linear: d1,
                quadratic: d2,
                cubic: d3,
                square: s2,
            },
            restoring: Restoring { c1, c3, c5 },
            forcing,
        };
        inner.validate().map_err(to_pyerr)?;
        Ok(Self { inner })
    }

    /// The angle of vanishing stability (first positive root of R), or None.
    fn vanishing_stability_angle(&self) -> Option<f64> {
        self.inner.restoring.vanishing_stability_angle()
    }

    fn __repr__(&self) -> String {
        format!("CoreModel({:?})", self.inner)
    }
}
