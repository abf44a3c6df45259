//! The one-degree-of-freedom roll model family, normalised by the roll inertia (I + A):
//!
//! ```text
//! x'' + D(x') + R(x, t) = F(t)
//! D(v)    = d1·v + d2·|v|·v + d3·v³ + s2·v²            (s2: the paper's non-dissipative v²)
//! R(x, t) = R0(x) + a·cos(We·t + pe)·R1(x)              (R1 = R0 by default; none in still water)
//! R0, R1  = c1·x + c3·x³ + c5·x⁵, or (ωn²/GM)·GZ(x)     (PCHIP of a table, odd extension)
//! F(t)    = Σ_k M_k·cos(W_k·t + p_k)                    (0, 1 or N components)
//! ```
//!
//! Angles in radians, time in seconds. Every formula lives in one function ([`damping::general`],
//! [`restoring::polynomial`], [`GzTable::moment`], the signals of [`signal`]), inlined into the
//! single-trajectory integrator and into every copy of the batch kernel, so that a sweep equals
//! `simulate` bit for bit.

pub mod damping;
pub mod forcing;
pub mod gz;
pub mod parametric;
pub mod restoring;
pub mod signal;

pub use damping::Damping;
pub use forcing::{Forcing, Harmonic};
pub use gz::GzTable;
pub use parametric::Parametric;
pub use restoring::{Restoring, RestoringCurve};

use crate::error::{Result, RollError};
use restoring::Prefix;

/// `x'' + D(x') + R(x, t) = F(t)`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RollModel {
    pub damping: Damping,
    pub restoring: RestoringCurve,
    pub parametric: Option<Parametric>,
    pub forcing: Forcing,
}

/// The polynomial members of the family: polynomial restoring, no parametric term, at most one
/// wave component (the models the HPM series is built for).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PolynomialModel {
    pub damping: Damping,
    pub restoring: Restoring,
    pub forcing: Option<Harmonic>,
}

impl From<PolynomialModel> for RollModel {
    fn from(m: PolynomialModel) -> Self {
        RollModel {
            damping: m.damping,
            restoring: RestoringCurve::Polynomial(m.restoring),
            parametric: None,
            forcing: m.forcing.map_or_else(Forcing::none, Forcing::single),
        }
    }
}

impl PolynomialModel {
    /// The wave moment F(t), evaluated directly (zero without forcing).
    #[inline(always)]
    #[must_use]
    pub fn forcing_moment(&self, t: f64) -> f64 {
        self.forcing.map_or(0.0, |h| h.moment(t))
    }

    /// `x'' = F(t) - D(v) - R(x)`, in continuous time.
    #[inline(always)]
    #[must_use]
    pub fn acceleration(&self, t: f64, x: f64, v: f64) -> f64 {
        self.forcing_moment(t) - self.damping.moment(v) - self.restoring.moment(x)
    }

    /// Every coefficient finite, or the first one that is not, by name.
    pub fn validate(&self) -> Result<()> {
        RollModel::from(*self).validate()
    }
}

impl RollModel {
    /// `R(x, t)` for a parametric cosine value `q = a·cos(We·t + pe)` (`q` ignored without a
    /// parametric term): `R0 + q·R1`, or `R0·(1 + q)` in the Mathieu form (one rounding).
    #[inline(always)]
    #[must_use]
    pub fn restoring_moment(&self, x: f64, q: f64) -> f64 {
        let r0 = self.restoring.moment(x);
        match &self.parametric {
            None => r0,
            Some(Parametric {
                restoring: None, ..
            }) => parametric::mathieu_moment(q, r0),
            Some(Parametric {
                restoring: Some(r1),
                ..
            }) => parametric::separate_moment(q, r0, r1.moment(x)),
        }
    }

    /// `x'' = F(t) − D(v) − R(x, t)` in continuous time, every cosine evaluated directly (the
    /// integrators use the canonical samples of [`signal`]; the two agree to about 1e-13).
    #[must_use]
    pub fn acceleration(&self, t: f64, x: f64, v: f64) -> f64 {
        let q = self
            .parametric
            .as_ref()
            .map_or(0.0, |p| p.amplitude * p.frequency.mul_add(t, p.phase).cos());
        self.forcing.moment(t) - self.damping.moment(v) - self.restoring_moment(x, q)
    }

    /// The largest |x| at which R is defined: the smallest last angle of the model's tables, or
    /// infinity.
    #[must_use]
    pub fn max_angle(&self) -> f64 {
        let r1 = self
            .parametric
            .as_ref()
            .and_then(|p| p.restoring.as_ref())
            .map_or(f64::INFINITY, RestoringCurve::max_angle);
        self.restoring.max_angle().min(r1)
    }

    /// The angle of vanishing stability of the still-water restoring R0.
    #[must_use]
    pub fn vanishing_stability_angle(&self) -> Option<f64> {
        self.restoring.vanishing_stability_angle()
    }

    /// Every coefficient finite and in its domain, or the first one that is not, by name.
    pub fn validate(&self) -> Result<()> {
        let d = &self.damping;
        for (name, value) in [
            ("damping.linear", d.linear),
            ("damping.quadratic", d.quadratic),
            ("damping.cubic", d.cubic),
            ("damping.square", d.square),
        ] {
            if !value.is_finite() {
                return Err(RollError::NonFiniteCoefficient { name, value });
            }
        }
        self.restoring.validate(Prefix::Still)?;
        if let Some(p) = &self.parametric {
            p.validate()?;
        }
        self.forcing.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validate_names_the_coefficient() {
        let m = RollModel {
            restoring: Restoring {
                c1: 1.0,
                c3: f64::NAN,
                c5: 0.0,
            }
            .into(),
            ..Default::default()
        };
        let err = m.validate().unwrap_err();
        assert_eq!(err.to_string(), "restoring.c3 = nan: must be finite");
        let m = RollModel {
            forcing: Forcing::new(vec![
                Harmonic::default(),
                Harmonic {
                    frequency: -1.0,
                    ..Default::default()
                },
            ]),
            ..Default::default()
        };
        assert_eq!(
            m.validate().unwrap_err().to_string(),
            "forcing.frequency[1] = -1.0: must be >= 0 (rad/s)"
        );
    }

    #[test]
    fn mathieu_restoring_is_r0_times_one_plus_q() {
        let mut m = RollModel::from(PolynomialModel {
            restoring: Restoring {
                c1: 2.0,
                c3: -0.5,
                c5: 0.0,
            },
            ..Default::default()
        });
        m.parametric = Some(Parametric::mathieu(0.4, 1.0, 0.0));
        let r0 = m.restoring.moment(0.3);
        assert!((m.restoring_moment(0.3, 0.25) - 1.25 * r0).abs() < 1e-15);
    }
}
