//! The error estimate of an HPM series: the defect of the series, integrated.
//!
//! ```text
//! ρ(τ)  = X'' + D(X') + R(X, t) - F(t),  t = t0 + τ        the residual (exact to evaluate)
//! e     = x - X                                              the error of the series
//! e''   = -ρ - [D(X' + e') - D(X')] - [R(X + e, t) - R(X, t)]   exactly
//! e(0)  = x(t0) - X(0),   e'(0) = x'(t0) - X'(0)              the error of the start state
//! ```
//!
//! The series X, X', X'' are known in closed form, so the residual is exact to rounding;
//! the equation for e is the model's own equation written around the series, so its solution is
//! the true error, not a bound. It is integrated by classical RK4 on a uniform grid of
//! [`STEPS_PER_PERIOD`] steps per period of the fastest motion (the operator's roots, the wave,
//! the stiffness of R at the series' amplitude): the estimate is then the true error to the RK4
//! error of e itself, plus a floor for the rounding of the series' sum, `ROUNDING_FACTOR·ε·Σ|c|`,
//! where huge coefficients cancel. Measured against DOP853 (rtol 1e-13) on the paper's examples
//! and on series that diverge, it is 0.79 to 1.03 times the true error wherever both are finite;
//! where the series itself overflows it is infinite. Its cost is that of evaluating the series
//! at 3·(2n + 1) points for n steps: 0 to 15 % of a stage's build (BENCHMARKS.md).
//!
//! A multistage series starts each stage from the end error of the one before (plus the
//! rounding of its own start), so an error made early is carried by the model's dynamics through
//! every later stage: damped where the ship damps it, grown where the motion is unstable.
//!
//! Method: defect correction (Zadunaisky 1976; Stetter 1978): the residual of an approximate
//! solution drives the equation of its error, here the full nonlinear one.

use super::eval::Compiled;
use super::model::HpmModel;
use crate::model::Restoring;
use crate::model::parametric::{mathieu_moment, separate_moment};

/// RK4 steps per period 2π/ω of the fastest rate of the model along the series (twice as many
/// with |v|·v damping, whose Fourier truncation leaves kinks in the residual): the estimate is
/// then within a few per cent of the true error on the paper's examples.
pub const STEPS_PER_PERIOD: f64 = 32.0;

/// Fewest RK4 steps per stage.
pub const MIN_STEPS: usize = 4;

/// The rounding floor of a sum of terms, as a multiple of ε·Σ|c| (the uniform recurrence of the
/// evaluation restarts every 1024 points on 8 lanes, so a term's rounding grows to ~128·ε).
pub const ROUNDING_FACTOR: f64 = 128.0;

/// What the estimate found over an interval of a series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Start and end (s, global time) of the interval checked.
    pub t_start: f64,
    pub t_end: f64,
    /// The largest |e| on the grid (rad), the rounding floor included; infinite when the series
    /// or its error is not finite.
    pub max_error: f64,
    /// Where it is (s).
    pub t_max_error: f64,
    /// The error (e, e') at `t_end` (rad, rad/s).
    pub end_error: [f64; 2],
    /// The amplitude of the estimated true motion (rad): the largest `√(x² + (x'/ω)²)` of
    /// x = X + e on the grid, ω = √c1, and at least half the size Σ|c| of the linear
    /// solution `x_0` (the scale of a motion that starts at rest).
    pub amplitude: f64,
    /// The rounding floor included in `max_error` (rad).
    pub rounding: f64,
}

impl Estimate {
    /// Nothing checked yet at `t`, with the error (e, e') there and the amplitude `amplitude`.
    #[must_use]
    pub fn start(t: f64, error: [f64; 2], amplitude: f64) -> Self {
        let magnitude = error[0].abs();
        Self {
            t_start: t,
            t_end: t,
            max_error: if error.iter().all(|e| e.is_finite()) {
                magnitude
            } else {
                f64::INFINITY
            },
            t_max_error: t,
            end_error: error,
            amplitude,
            rounding: 0.0,
        }
    }

    /// The two estimates of adjacent intervals as one (`later` starts where `self` ends).
    #[must_use]
    pub fn then(&self, later: &Self) -> Self {
        let (max_error, t_max_error) =
            if later.max_error > self.max_error || later.max_error.is_nan() {
                (later.max_error, later.t_max_error)
            } else {
                (self.max_error, self.t_max_error)
            };
        Self {
            t_start: self.t_start.min(later.t_start),
            t_end: later.t_end,
            max_error,
            t_max_error,
            end_error: later.end_error,
            amplitude: self.amplitude.max(later.amplitude),
            rounding: self.rounding.max(later.rounding),
        }
    }
}

/// The fastest rate (1/s) of the model along a series of amplitude `x_amp`, `v_amp`: the larger of
/// the operator's root moduli, the wave and parametric frequencies, √R'(x) (with the
/// parametric term at its largest) and the damping rate D'(v).
#[must_use]
pub fn fastest_rate(model: &HpmModel, roots: f64, x_amp: f64, v_amp: f64) -> f64 {
    let d = model.damping;
    let (x2, v2) = (x_amp * x_amp, v_amp * v_amp);
    let bound = |r: &Restoring| r.c1.abs() + 3.0 * r.c3.abs() * x2 + 5.0 * r.c5.abs() * x2 * x2;
    let stiffness = bound(&model.restoring)
        + model
            .parametric
            .as_ref()
            .map_or(0.0, |p| p.amplitude.abs() * bound(&p.r1));
    let damping = d.linear.abs()
        + 2.0 * (d.quadratic.abs() + d.square.abs()) * v_amp
        + 3.0 * d.cubic.abs() * v2;
    roots
        .max(stiffness.sqrt())
        .max(damping)
        .max(model.fastest_frequency())
}

/// The ω (1/s) of the amplitude `√(x² + (x'/ω)²)` of a series sampled at `x`: √|c1|, or the
/// root of the nonlinear stiffness `3·|c3|·x² + 5·|c5|·x⁴` at the largest |x| where that is
/// larger. With √|c1| alone a linear spring weak against the cubic one inflated the amplitude
/// (c1 = 1e-6, c3 = 1 from 0.1 rad: 4.16 rad), and so hid an error of 1.8 % of the motion.
fn amplitude_rate(model: &HpmModel, x: &[f64]) -> f64 {
    let r = &model.restoring;
    let largest = x
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| m.max(v.abs()));
    let x2 = largest * largest;
    let nonlinear = 3.0 * r.c3.abs() * x2 + 5.0 * r.c5.abs() * x2 * x2;
    r.c1.abs().max(nonlinear).sqrt().max(f64::MIN_POSITIVE)
}

/// `R(x + e, t) - R(x, t)` without cancellation, `q` = q(t): `ΔR0 + q·ΔR1`.
fn restoring_difference(model: &HpmModel, x: f64, e: f64, q: f64) -> f64 {
    let r0 = polynomial_difference(&model.restoring, x, e);
    match &model.parametric {
        None => r0,
        Some(p) if p.mathieu => mathieu_moment(q, r0),
        Some(p) => separate_moment(q, r0, polynomial_difference(&p.r1, x, e)),
    }
}

/// `P(x + e) - P(x)` of a polynomial restoring P without cancellation:
/// `e·(c1 + c3·(3x² + 3xe + e²) + c5·(...))`.
fn polynomial_difference(r: &Restoring, x: f64, e: f64) -> f64 {
    let cubic = (3.0 * x).mul_add(x + e, e * e);
    let quintic = e.mul_add(
        e.mul_add(
            e.mul_add(e.mul_add(1.0, 5.0 * x), 10.0 * x * x),
            10.0 * x * x * x,
        ),
        5.0 * x * x * x * x,
    );
    e * r.c5.mul_add(quintic, r.c3.mul_add(cubic, r.c1))
}

/// `D(v + w) - D(v)`, the polynomial parts without cancellation.
fn damping_difference(model: &HpmModel, v: f64, w: f64) -> f64 {
    let d = model.damping;
    let square = w * (2.0 * v + w);
    let cubic = w * (3.0 * v).mul_add(v + w, w * w);
    let abs = (v + w).abs() * (v + w) - v.abs() * v;
    d.linear * w + d.square * square + d.cubic * cubic + d.quadratic * abs
}

/// The series X, X', X'' of one stage (local time τ) and where the stage starts.
pub struct Segment<'a> {
    pub model: &'a HpmModel,
    /// The compiled x, v, a of the stage.
    pub compiled: &'a [Compiled; 3],
    /// Global time of τ = 0 (the wave's phase).
    pub t0: f64,
    /// The least amplitude reported: half of Σ|c| of the stage's linear solution `x_0` (rad).
    pub scale: f64,
}

/// The series and its residual on the grid of half steps (nodes and midpoints).
struct Samples {
    taus: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
    residual: Vec<f64>,
    /// The parametric cosine q(t0 + τ) (zeros without one).
    q: Vec<f64>,
}

impl Segment<'_> {
    fn samples(&self, tau0: f64, first: usize, dt: f64, steps: usize) -> Samples {
        let points = 2 * steps + 1;
        let taus: Vec<f64> = (0..points)
            .map(|i| ((2 * first + i) as f64).mul_add(0.5 * dt, tau0))
            .collect();
        let [x, v, a] = self.compiled.each_ref().map(|q| {
            let mut out = vec![0.0; points];
            q.add_to(&taus, &mut out);
            out
        });
        let model = self.model;
        let q: Vec<f64> = taus.iter().map(|tau| model.q(self.t0 + tau)).collect();
        let residual = (0..points)
            .map(|i| {
                let t = self.t0 + taus[i];
                a[i] + model.damping.moment(v[i]) + model.restoring_moment(x[i], t)
                    - model.forcing_moment(t)
            })
            .collect();
        Samples {
            taus,
            x,
            v,
            residual,
            q,
        }
    }

    /// The error estimate from step `first` of the grid `τ_k = tau0 + k·dt` (error `start` =
    /// (e, e') there) over `steps` RK4 steps (dt < 0: backwards), with `rounding` the floor of
    /// the series' sum over the interval; `each` sees the estimate after every step.
    #[allow(clippy::too_many_arguments)] // the grid (tau0, first, dt, steps) is one thing
    pub fn integrate(
        &self,
        tau0: f64,
        first: usize,
        start: [f64; 2],
        dt: f64,
        steps: usize,
        rounding: f64,
        each: &mut dyn FnMut(&Estimate),
    ) -> Estimate {
        let Samples {
            taus,
            x,
            v,
            residual,
            q,
        } = self.samples(tau0, first, dt, steps);
        let model = self.model;
        // e'' = g(i, e, e') at half-step point i.
        let g = |i: usize, e: f64, w: f64| {
            -residual[i]
                - damping_difference(model, v[i], w)
                - restoring_difference(model, x[i], e, q[i])
        };
        let omega = amplitude_rate(model, &x);
        let amplitude = |i: usize, e: f64, w: f64| (x[i] + e).hypot((v[i] + w) / omega);
        let mut estimate = Estimate::start(
            self.t0 + taus[0],
            start,
            amplitude(0, start[0], start[1]).max(self.scale),
        );
        estimate.max_error += rounding;
        estimate.rounding = rounding;
        let [mut e, mut w] = start;
        let half = 0.5 * dt;
        for k in 0..steps {
            let i = 2 * k;
            let (k1e, k1w) = (w, g(i, e, w));
            let (k2e, k2w) = (
                half.mul_add(k1w, w),
                g(i + 1, half.mul_add(k1e, e), half.mul_add(k1w, w)),
            );
            let (k3e, k3w) = (
                half.mul_add(k2w, w),
                g(i + 1, half.mul_add(k2e, e), half.mul_add(k2w, w)),
            );
            let (k4e, k4w) = (
                dt.mul_add(k3w, w),
                g(i + 2, dt.mul_add(k3e, e), dt.mul_add(k3w, w)),
            );
            e += dt / 6.0 * (k1e + 2.0 * (k2e + k3e) + k4e);
            w += dt / 6.0 * (k1w + 2.0 * (k2w + k3w) + k4w);
            let t = self.t0 + taus[i + 2];
            let magnitude = if e.is_finite() && x[i + 2].is_finite() {
                e.abs() + rounding
            } else {
                f64::INFINITY
            };
            if magnitude > estimate.max_error || magnitude.is_nan() {
                estimate.max_error = magnitude;
                estimate.t_max_error = t;
            }
            estimate.amplitude = estimate.amplitude.max(amplitude(i + 2, e, w));
            estimate.t_end = t;
            estimate.end_error = [e, w];
            each(&estimate);
        }
        if !estimate.max_error.is_finite() {
            estimate.max_error = f64::INFINITY;
        }
        estimate
    }
}
