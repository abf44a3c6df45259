//! Restoring that varies in time: the parametric term of roll in longitudinal waves.
//!
//! ```text
//! R(x, t) = R0(x) + a·cos(We·t + pe)·R1(x)        R1 = R0 by default: R0(x)·(1 + a·cos(We·t + pe))
//! ```
//!
//! With R1 = R0 this is the Mathieu form of parametric roll (a: the relative change of the
//! restoring as a wave crest passes along the hull, We the encounter frequency). A separate R1
//! (a polynomial or a GZ table) carries GZ in waves: R0 the mean of crest and trough curves, R1
//! half their difference, a = 1.

use super::restoring::{Prefix, RestoringCurve};
use crate::error::{Result, RollError};

/// R0·(1 + q), the Mathieu form, with one rounding: the one formula of every integrator.
#[inline(always)]
#[must_use]
pub fn mathieu_moment(q: f64, r0: f64) -> f64 {
    q.mul_add(r0, r0)
}

/// R0 + q·R1, a separate R1, with one rounding: the one formula of every integrator.
#[inline(always)]
#[must_use]
pub fn separate_moment(q: f64, r0: f64, r1: f64) -> f64 {
    q.mul_add(r1, r0)
}

/// `a·cos(We·t + pe)·R1(x)`: `amplitude` a (dimensionless with R1 = R0), `frequency` We >= 0
/// (rad/s), `phase` pe (rad), `restoring` R1 (`None`: R1 = R0).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parametric {
    pub amplitude: f64,
    pub frequency: f64,
    pub phase: f64,
    pub restoring: Option<RestoringCurve>,
}

impl Parametric {
    /// The Mathieu form R0·(1 + a·cos(We·t + pe)).
    #[must_use]
    pub fn mathieu(amplitude: f64, frequency: f64, phase: f64) -> Self {
        Self {
            amplitude,
            frequency,
            phase,
            restoring: None,
        }
    }

    pub(crate) fn validate(&self) -> Result<()> {
        for (name, value) in [
            ("parametric.amplitude", self.amplitude),
            ("parametric.frequency", self.frequency),
            ("parametric.phase", self.phase),
        ] {
            if !value.is_finite() {
                return Err(RollError::NonFiniteCoefficient { name, value });
            }
        }
        if self.frequency < 0.0 {
            return Err(crate::error::invalid(
                "parametric.frequency",
                self.frequency,
                "must be >= 0 (rad/s)",
            ));
        }
        match &self.restoring {
            Some(r1) => r1.validate(Prefix::Parametric),
            None => Ok(()),
        }
    }
}
