//! The members of the model family the HPM series is built for.
//!
//! ```text
//! x'' + D(x') + R0(x) + q(t)·R1(x) = Σ_k M_k·cos(W_k·t + p_k),   q(t) = a·cos(We·t + pe)
//! R0, R1 = c1·x + c3·x³ + c5·x⁵   (R1 = R0: the Mathieu form R0·(1 + q))
//! ```
//!
//! Every wave component and the parametric cosine are quasi-polynomials, so the series stays
//! exact: F enters `L[x0] = F` by superposition, and q·R1(X) is expanded in p with the other
//! nonlinear terms (the zeroth-order operator stays the linear `x'' + d1·x' + c1·x`).

use crate::error::{Result, RollError};
use crate::model::parametric::{mathieu_moment, separate_moment};
use crate::model::{Damping, Harmonic, Parametric, Restoring, RestoringCurve, RollModel};

/// `q(t)·R1(x)`, `q = amplitude·cos(frequency·t + phase)`, R1 a polynomial (R0 itself in the
/// Mathieu form).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolynomialParametric {
    pub amplitude: f64,
    pub frequency: f64,
    pub phase: f64,
    pub r1: Restoring,
    /// Whether R1 is R0 (the Mathieu form, evaluated as R0·(1 + q)).
    pub mathieu: bool,
}

impl PolynomialParametric {
    /// `q(t) = a·cos(We·t + pe)`.
    #[inline]
    #[must_use]
    pub fn q(&self, t: f64) -> f64 {
        self.amplitude * self.frequency.mul_add(t, self.phase).cos()
    }
}

/// A polynomial model with any number of wave components and an optional polynomial parametric
/// term.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HpmModel {
    pub damping: Damping,
    pub restoring: Restoring,
    pub forcing: Vec<Harmonic>,
    pub parametric: Option<PolynomialParametric>,
}

fn table_refused(name: &str, points: usize) -> RollError {
    RollError::Invalid {
        name: name.into(),
        value: format!("a GZ table of {points} angles"),
        requirement: "the HPM series needs a polynomial restoring moment: fit one with \
                      GzRestoring.to_polynomial(), or use RK4 (simulate)"
            .into(),
    }
}

impl HpmModel {
    /// The HPM view of `model` (validated), or an error naming the term it cannot take (a GZ
    /// table, as R0 or R1) with what to do instead.
    pub fn new(model: &RollModel) -> Result<Self> {
        model.validate()?;
        let restoring = match &model.restoring {
            RestoringCurve::Polynomial(r) => *r,
            RestoringCurve::Table(t) => {
                return Err(table_refused("model.restoring", t.angle().len()));
            }
        };
        let parametric = match &model.parametric {
            None => None,
            Some(p) => Some(Self::parametric(p, restoring)?),
        };
        Ok(Self {
            damping: model.damping,
            restoring,
            forcing: model.forcing.components().to_vec(),
            parametric,
        })
    }

    fn parametric(p: &Parametric, r0: Restoring) -> Result<PolynomialParametric> {
        let (r1, mathieu) = match &p.restoring {
            None => (r0, true),
            Some(RestoringCurve::Polynomial(r1)) => (*r1, false),
            Some(RestoringCurve::Table(t)) => {
                return Err(table_refused("model.parametric.restoring", t.angle().len()));
            }
        };
        Ok(PolynomialParametric {
            amplitude: p.amplitude,
            frequency: p.frequency,
            phase: p.phase,
            r1,
            mathieu,
        })
    }

    /// The parametric cosine `q(t)` (0 without a parametric term).
    #[inline]
    #[must_use]
    pub fn q(&self, t: f64) -> f64 {
        self.parametric.as_ref().map_or(0.0, |p| p.q(t))
    }

    /// `F(t)`, each cosine evaluated directly.
    #[must_use]
    pub fn forcing_moment(&self, t: f64) -> f64 {
        self.forcing.iter().map(|h| h.moment(t)).sum()
    }

    /// `R(x, t) = R0(x) + q(t)·R1(x)` (Mathieu: `R0·(1 + q)`, one rounding).
    #[must_use]
    pub fn restoring_moment(&self, x: f64, t: f64) -> f64 {
        let r0 = self.restoring.moment(x);
        match &self.parametric {
            None => r0,
            Some(p) if p.mathieu => mathieu_moment(p.q(t), r0),
            Some(p) => separate_moment(p.q(t), r0, p.r1.moment(x)),
        }
    }

    /// The largest frequency (rad/s) of the wave components and of the parametric term.
    #[must_use]
    pub fn fastest_frequency(&self) -> f64 {
        let waves = self.forcing.iter().map(|h| h.frequency.abs());
        let parametric = self.parametric.iter().map(|p| p.frequency.abs());
        waves.chain(parametric).fold(0.0, f64::max)
    }
}

impl From<crate::model::PolynomialModel> for HpmModel {
    fn from(m: crate::model::PolynomialModel) -> Self {
        Self {
            damping: m.damping,
            restoring: m.restoring,
            forcing: m.forcing.into_iter().collect(),
            parametric: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Forcing, GzTable};

    fn table() -> RestoringCurve {
        let angle = vec![0.0, 0.3, 0.6, 0.9];
        let gz = vec![0.0, 0.1, 0.15, 0.1];
        GzTable::new(&angle, &gz, 1.0, None).unwrap().into()
    }

    #[test]
    fn gz_tables_are_refused_with_advice_and_mathieu_is_r0_times_one_plus_q() {
        let r0 = Restoring {
            c1: 1.0,
            c3: -0.2,
            c5: 0.0,
        };
        let mut model = RollModel {
            restoring: r0.into(),
            forcing: Forcing::new(vec![Harmonic::default(); 3]),
            parametric: Some(Parametric::mathieu(0.3, 2.0, 0.1)),
            ..Default::default()
        };
        let hpm = HpmModel::new(&model).unwrap();
        assert_eq!(hpm.forcing.len(), 3);
        let q = 0.3 * (2.0_f64 * 0.7 + 0.1).cos();
        let want = (1.0 + q) * r0.moment(0.4);
        assert!((hpm.restoring_moment(0.4, 0.7) - want).abs() < 1e-15);
        model.parametric.as_mut().unwrap().restoring = Some(table());
        let err = HpmModel::new(&model).unwrap_err().to_string();
        assert!(
            err.starts_with("model.parametric.restoring = a GZ table of 4 angles")
                && err.contains("to_polynomial()"),
            "{err}"
        );
        model.restoring = table();
        let err = HpmModel::new(&model).unwrap_err().to_string();
        assert!(err.starts_with("model.restoring = a GZ table"), "{err}");
    }
}
