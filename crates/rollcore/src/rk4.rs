//! Classical fixed-step fourth-order Runge-Kutta for one trajectory.
//!
//! ```text
//! k1 = f(t, y)
//! k2 = f(t + h/2, y + h/2·k1)
//! k3 = f(t + h/2, y + h/2·k2)
//! k4 = f(t + h, y + h·k3)
//! y(t + h) = y + h/6·(k1 + 2·k2 + 2·k3 + k4)
//! ```
//!
//! The stepper is generic over the state size (nalgebra's `SVector<f64, N>`), so one stepper
//! serves the roll model (N = 2) and any larger system. The right-hand side writes in place and
//! nothing is allocated per step (the shape of ode-solvers' `System`).
//! Kutta (1901); Hairer, Nørsett and Wanner, *Solving ODEs I*, §II.1.

use nalgebra::SVector;

use crate::error::{Result, RollError};
pub use crate::grid::{MAX_STEPS, TimeGrid};
use crate::model::RollModel;
use crate::model::signal::CosineSum;
use crate::step::{
    AnyTerms, FLUSH_EVERY, LaneCoefficients, Shared, Terms, Unwatched, flush, forcing_signal,
    left_the_table, moments, parametric_signal, step,
};

/// A first-order system `y' = f(t, y)` of N states.
pub trait OdeSystem<const N: usize> {
    /// Writes f(t, y) into `dy`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>);
}

impl OdeSystem<2> for RollModel {
    /// y = (x, v): y' = (v, F(t) − D(v) − R(x, t)), every cosine evaluated directly at t
    /// (continuous time; [`simulate`] uses the canonical samples of the model's signals).
    #[inline(always)]
    fn rhs(&self, t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>) {
        dy[0] = y[1];
        dy[1] = self.acceleration(t, y[0], y[1]);
    }
}

/// The RK4 stepper with its stage vectors preallocated.
#[derive(Debug, Clone)]
pub struct Rk4<const N: usize> {
    k: [SVector<f64, N>; 4],
    stage: SVector<f64, N>,
}

impl<const N: usize> Default for Rk4<N> {
    fn default() -> Self {
        Self {
            k: [SVector::zeros(); 4],
            stage: SVector::zeros(),
        }
    }
}

impl<const N: usize> Rk4<N> {
    /// Advances `y` from t to t + h in place.
    #[inline(always)]
    pub fn step<S: OdeSystem<N>>(&mut self, system: &S, t: f64, y: &mut SVector<f64, N>, h: f64) {
        let half = 0.5 * h;
        let [k1, k2, k3, k4] = &mut self.k;
        system.rhs(t, y, k1);
        axpy(&mut self.stage, y, half, k1);
        system.rhs(t + half, &self.stage, k2);
        axpy(&mut self.stage, y, half, k2);
        system.rhs(t + half, &self.stage, k3);
        axpy(&mut self.stage, y, h, k3);
        system.rhs(t + h, &self.stage, k4);
        let sixth = h / 6.0;
        for i in 0..N {
            let sum = 2.0f64.mul_add(k2[i] + k3[i], k1[i] + k4[i]);
            y[i] = sixth.mul_add(sum, y[i]);
        }
    }
}

/// out = y + a·k, with fused multiply-adds.
#[inline(always)]
fn axpy<const N: usize>(
    out: &mut SVector<f64, N>,
    y: &SVector<f64, N>,
    a: f64,
    k: &SVector<f64, N>,
) {
    for i in 0..N {
        out[i] = a.mul_add(k[i], y[i]);
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Status {
    /// Reached `t_end`.
    Completed,
    /// |x| passed the capsize angle at time `t` (interpolated within the step).
    Capsized { t: f64 },
    /// The state stopped being finite in the step that ends at `t`; the run keeps the last
    /// finite state.
    NonFinite { t: f64 },
    /// A stage of the step that ends at `t` went beyond the last angle of a GZ table, where the
    /// moment is unknown; the run keeps the state that step started from.
    OutOfRange { t: f64 },
}

/// The time at which |x| crosses `angle` in a step from (t0, x0) to (t1, x1), by linear
/// interpolation of x on the side where the step ends (s·x, s = ±1 the sign of x1: |x| when x
/// keeps its sign, and a straight line through 0 when the step swings from one side to the
/// other, where |x| is not one); the sweep kernel uses the same rule.
#[inline]
#[must_use]
pub fn crossing_time(t0: f64, x0: f64, t1: f64, x1: f64, angle: f64) -> f64 {
    let side = if x1 < 0.0 { -1.0 } else { 1.0 };
    let (a0, a1) = (side * x0, side * x1);
    if a1 <= a0 {
        return t1;
    }
    let fraction = ((angle - a0) / (a1 - a0)).clamp(0.0, 1.0);
    fraction.mul_add(t1 - t0, t0)
}

/// How a run from x0 ends before its first step: capsized at t = 0 when |x0| is already beyond
/// the capsize angle, out of range at t = 0 when it is beyond a table's last angle (the capsize
/// angle first), else `None`. The sweep kernel applies the same rule.
#[must_use]
pub fn initial_stop(x0: f64, capsize_angle: f64, limit: f64) -> Option<Status> {
    if x0.abs() > capsize_angle {
        Some(Status::Capsized { t: 0.0 })
    } else if x0.abs() > limit {
        Some(Status::OutOfRange { t: 0.0 })
    } else {
        None
    }
}

/// What a single run asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    pub t_end: f64,
    pub dt: f64,
    /// Keep every n-th step (>= 1); the start and the end are always kept.
    pub keep_every: u64,
    /// Stop when |x| exceeds this angle (finite and > 0).
    pub capsize_angle: Option<f64>,
    /// Refuse an output larger than this many bytes.
    pub max_bytes: u64,
}

/// 2 GiB, the default limit of one output.
pub const DEFAULT_MAX_BYTES: u64 = 2 * 1024 * 1024 * 1024;

/// The arrays one kept point costs in the Python output: t, x, v, a, restoring, damping.
pub const ARRAYS_PER_POINT: u128 = 6;

impl RunOptions {
    #[must_use]
    pub fn new(t_end: f64, dt: f64) -> Self {
        Self {
            t_end,
            dt,
            keep_every: 1,
            capsize_angle: None,
            max_bytes: DEFAULT_MAX_BYTES,
        }
    }

    /// The grid, after every check, with the output size refused before anything is allocated.
    pub fn validate(&self) -> Result<TimeGrid> {
        let grid = TimeGrid::new(self.t_end, self.dt)?;
        if self.keep_every == 0 {
            return Err(RollError::InvalidArgument {
                name: "keep_every",
                value: "0".into(),
                requirement: "must be an integer >= 1",
            });
        }
        if let Some(angle) = self.capsize_angle
            && !(angle.is_finite() && angle > 0.0)
        {
            return Err(crate::error::invalid(
                "capsize_angle",
                angle,
                "must be finite and > 0 (radians)",
            ));
        }
        let bytes = u128::from(grid.kept_points(self.keep_every)) * ARRAYS_PER_POINT * 8;
        if bytes > u128::from(self.max_bytes) {
            return Err(RollError::OutputTooLarge {
                bytes,
                limit: self.max_bytes,
            });
        }
        Ok(grid)
    }
}

/// A run's kept points, the moments at those points, and how it ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub v: Vec<f64>,
    /// x'' = F(t) - D(v) - R(x).
    pub a: Vec<f64>,
    /// R(x).
    pub restoring: Vec<f64>,
    /// D(v).
    pub damping: Vec<f64>,
    pub status: Status,
}

/// Caller-owned output of [`simulate_into`]: six rows t, x, v, a, R(x), D(v), each at least
/// [`TimeGrid::kept_points`] long (the Python layer passes rows of one numpy array).
pub struct TrajectoryRows<'a> {
    pub rows: [&'a mut [f64]; ARRAYS_PER_POINT as usize],
}

/// How many points a run kept, and how it ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSummary {
    pub len: usize,
    pub status: Status,
}

/// How often a long run asks whether it should stop (in steps).
const INTERRUPT_EVERY: u64 = 1 << 20;

/// Integrates the roll model from (x0, v0) at t = 0 with RK4 into new vectors.
///
/// `interrupted` is asked every 2^20 steps (a few milliseconds) and ends the run with
/// [`RollError::Interrupted`] when it answers true; pass `&|| false` where nothing can interrupt.
pub fn simulate(
    model: &RollModel,
    x0: f64,
    v0: f64,
    options: &RunOptions,
    interrupted: &dyn Fn() -> bool,
) -> Result<Trajectory> {
    let capacity = options.validate()?.kept_points(options.keep_every) as usize;
    let mut columns: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; capacity]);
    let summary = {
        let [t, x, v, a, r, d] = &mut columns;
        let mut rows = TrajectoryRows {
            rows: [t, x, v, a, r, d],
        };
        simulate_into(model, x0, v0, options, &mut rows, interrupted)?
    };
    for c in &mut columns {
        c.truncate(summary.len);
    }
    let [t, x, v, a, restoring, damping] = columns;
    Ok(Trajectory {
        t,
        x,
        v,
        a,
        restoring,
        damping,
        status: summary.status,
    })
}

/// [`simulate`] into caller-owned rows; returns how many points were written.
///
/// The loop runs in a copy compiled for FMA where the processor has it: without that target
/// feature every `mul_add` is a library call, 20 to 100 times slower. Fused and library
/// `mul_add` round identically, so the result does not depend on the copy.
pub fn simulate_into(
    model: &RollModel,
    x0: f64,
    v0: f64,
    options: &RunOptions,
    out: &mut TrajectoryRows<'_>,
    interrupted: &dyn Fn() -> bool,
) -> Result<RunSummary> {
    model.validate()?;
    crate::error::require_finite("x0", x0)?;
    crate::error::require_finite("v0", v0)?;
    let grid = options.validate()?;
    let needed = grid.kept_points(options.keep_every) as usize;
    if let Some(short) = out
        .rows
        .iter()
        .map(|row| row.len())
        .find(|&len| len < needed)
    {
        return Err(RollError::InvalidArgument {
            name: "output rows",
            value: short.to_string(),
            requirement: "each row must hold every kept point",
        });
    }
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("fma") {
        // SAFETY: the processor has the FMA instructions that this copy is compiled for.
        return unsafe { integrate_fma(model, x0, v0, options, &grid, out, interrupted) };
    }
    integrate(model, x0, v0, options, &grid, out, interrupted)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "fma")]
fn integrate_fma(
    model: &RollModel,
    x0: f64,
    v0: f64,
    options: &RunOptions,
    grid: &TimeGrid,
    out: &mut TrajectoryRows<'_>,
    interrupted: &dyn Fn() -> bool,
) -> Result<RunSummary> {
    integrate(model, x0, v0, options, grid, out, interrupted)
}

/// The signal values of the steps of one run, one step at a time.
struct Signals {
    forcing: Option<CosineSum>,
    parametric: Option<CosineSum>,
}

impl Signals {
    fn of(model: &RollModel, dt: f64) -> Self {
        let sum = |components: Vec<(f64, f64, f64)>| {
            (!components.is_empty()).then(|| CosineSum::new(&components, dt))
        };
        Self {
            forcing: sum(forcing_signal(&model.forcing)),
            parametric: sum(parametric_signal(model.parametric.as_ref())),
        }
    }

    /// The values of the next step (steps are taken in order from step 1).
    #[inline(always)]
    fn next(&mut self, grid: &TimeGrid) -> Shared {
        Shared {
            forcing: self.forcing.as_mut().map_or([0.0; 3], |s| s.step(grid)),
            parametric: self.parametric.as_mut().map_or([0.0; 3], |s| s.step(grid)),
        }
    }
}

#[inline(always)]
fn integrate(
    model: &RollModel,
    x0: f64,
    v0: f64,
    options: &RunOptions,
    grid: &TimeGrid,
    out: &mut TrajectoryRows<'_>,
    interrupted: &dyn Fn() -> bool,
) -> Result<RunSummary> {
    let terms = AnyTerms::of(model);
    let c = LaneCoefficients::of(model);
    let mut signals = Signals::of(model, grid.dt);
    let mut len = 0usize;
    // The moments of a kept point are computed as it is kept: off the step's dependency chain,
    // so they cost almost nothing in a loop whose speed is bound by that chain's latency. They
    // use the signal values of the step that ended there (its start values at t = 0).
    let mut keep = |t: f64, x: f64, v: f64, at: &Shared, stage: usize| {
        let (a, restoring, damping) = moments::<false, true, _, _>(&terms, &c, at, 0, stage, x, v);
        for (row, value) in out.rows.iter_mut().zip([t, x, v, a, restoring, damping]) {
            row[len] = value;
        }
        len += 1;
    };
    let steps = grid.steps;
    let mut current = if steps == 0 {
        // no step: the start values of a first step
        Signals::of(model, grid.dt).next(&TimeGrid::new(grid.dt, grid.dt)?)
    } else {
        signals.next(grid)
    };
    keep(0.0, x0, v0, &current, 0);
    let capsize = options.capsize_angle.unwrap_or(f64::INFINITY);
    if let Some(stop) = initial_stop(x0, capsize, terms.limit()) {
        return Ok(RunSummary { len, status: stop });
    }
    let (mut x, mut v) = (x0, v0);
    let mut previous = current;
    let mut kept_last = true;
    let mut status = Status::Completed;
    for i in 1..=steps {
        if i.is_multiple_of(INTERRUPT_EVERY) && interrupted() {
            return Err(RollError::Interrupted);
        }
        let h = grid.step_length(i);
        let (xn, vn) =
            step::<false, true, _, _, _>(&terms, &c, &current, 0, x, v, h, &mut Unwatched);
        let (t0, t1) = (grid.time(i - 1), grid.time(i));
        if !(xn.is_finite() && vn.is_finite()) {
            if !kept_last {
                keep(t0, x, v, &previous, 2);
            }
            status = if left_the_table::<false, true, _, _>(&terms, &c, &current, 0, x, v, h) {
                Status::OutOfRange { t: t1 }
            } else {
                Status::NonFinite { t: t1 }
            };
            break;
        }
        if let Some(angle) = options.capsize_angle
            && xn.abs() > angle
        {
            keep(t1, xn, vn, &current, 2);
            status = Status::Capsized {
                t: crossing_time(t0, x, t1, xn, angle),
            };
            break;
        }
        (x, v) = if i.is_multiple_of(FLUSH_EVERY) {
            (flush(xn), flush(vn))
        } else {
            (xn, vn)
        };
        kept_last = i.is_multiple_of(options.keep_every) || i == steps;
        if kept_last {
            keep(t1, x, v, &current, 2);
        }
        if i < steps {
            previous = current;
            current = signals.next(grid);
        }
    }
    Ok(RunSummary { len, status })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Damping, PolynomialModel, Restoring};

    #[test]
    fn crossing_time_follows_x_through_zero_and_abs_x_elsewhere() {
        // A swing from -0.1 to +2.92 rad in 1 s crosses +0.9 where x does, at 1.0/3.02 s;
        // |x| interpolated linearly (through its kink at 0) said 0.284 s.
        let t = crossing_time(0.0, -0.1, 1.0, 2.92, 0.9);
        assert!((t - 1.0 / 3.02).abs() < 1e-15, "{t}");
        assert!((crossing_time(0.0, 0.1, 1.0, -2.92, 0.9) - 1.0 / 3.02).abs() < 1e-15);
        // On one side it is the interpolation of |x| itself, to the bit.
        for (x0, x1) in [
            (0.3, 1.2),
            (-0.3, -1.2),
            (0.0, 1.0),
            (-0.0, -2.0),
            (0.85, 0.95),
        ] {
            let (a0, a1) = (f64::abs(x0), f64::abs(x1));
            let by_abs = ((0.9 - a0) / (a1 - a0)).clamp(0.0, 1.0).mul_add(0.05, 2.0);
            assert_eq!(
                crossing_time(2.0, x0, 2.05, x1, 0.9).to_bits(),
                by_abs.to_bits()
            );
        }
    }

    fn linear(d1: f64, c1: f64) -> RollModel {
        PolynomialModel {
            damping: Damping {
                linear: d1,
                ..Default::default()
            },
            restoring: Restoring {
                c1,
                ..Default::default()
            },
            forcing: None,
        }
        .into()
    }

    /// x'' + 2ζω x' + ω² x = 0, x(0) = 1, x'(0) = 0:
    /// x = e^(-ζωt)(cos ωd t + ζω/ωd sin ωd t), ωd = ω√(1-ζ²).
    fn closed_form(d1: f64, c1: f64, t: f64) -> f64 {
        let a = 0.5 * d1;
        let wd = (c1 - a * a).sqrt();
        (-a * t).exp() * ((wd * t).cos() + a / wd * (wd * t).sin())
    }

    #[test]
    fn linear_oscillator_matches_closed_form() {
        let model = linear(0.1, 4.0);
        let opts = RunOptions::new(20.0, 1e-3);
        let traj = simulate(&model, 1.0, 0.0, &opts, &|| false).unwrap();
        assert_eq!(traj.t.len(), 20_001);
        let worst = traj
            .t
            .iter()
            .zip(&traj.x)
            .map(|(&t, &x)| (x - closed_form(0.1, 4.0, t)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "max error {worst:e}");
    }

    #[test]
    fn fourth_order_convergence() {
        let model = linear(0.3, 2.0);
        let error = |dt: f64| {
            let traj = simulate(&model, 1.0, 0.0, &RunOptions::new(5.0, dt), &|| false).unwrap();
            (traj.x.last().unwrap() - closed_form(0.3, 2.0, 5.0)).abs()
        };
        let (e1, e2) = (error(0.04), error(0.02));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.1, "observed order {order}");
    }

    #[test]
    fn capsize_stops_the_run() {
        let soft: RollModel = PolynomialModel {
            damping: Damping::default(),
            restoring: Restoring {
                c1: 1.0,
                c3: -1.0,
                c5: 0.0,
            },
            forcing: None,
        }
        .into();
        let mut opts = RunOptions::new(50.0, 0.01);
        opts.capsize_angle = Some(1.0);
        let traj = simulate(&soft, 0.0, 1.0, &opts, &|| false).unwrap();
        let Status::Capsized { t } = traj.status else {
            panic!("{:?}", traj.status)
        };
        assert!(t > 0.0 && t < 50.0);
        assert!(traj.x.last().unwrap().abs() > 1.0);
    }

    #[test]
    fn bad_steps_are_refused() {
        let model = linear(0.1, 1.0);
        for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
            let err = simulate(&model, 1.0, 0.0, &RunOptions::new(1.0, dt), &|| false);
            assert!(matches!(err, Err(RollError::InvalidStep { .. })));
        }
        let mut opts = RunOptions::new(1e9, 1e-3);
        opts.max_bytes = 1 << 20;
        assert!(matches!(
            simulate(&model, 1.0, 0.0, &opts, &|| false),
            Err(RollError::OutputTooLarge { .. })
        ));
    }
}
