//! The HPM series as an object: one stage, or stages of length h restarted from the state
//! reached, evaluated in parallel.
//!
//! ```text
//! multistage: x(t) = x^(k)(t - k·h),  k = ⌊t/h⌋,  x^(k) the series from (x, v)(k·h)
//! ```

use rayon::prelude::*;

use super::HpmOptions;
use super::check::{Estimate, MIN_STEPS, ROUNDING_FACTOR, STEPS_PER_PERIOD, Segment, fastest_rate};
use super::eval::Compiled;
use super::expand::{StageSeries, StageSpec, build_stage};
use super::model::HpmModel;
use crate::error::{Result, RollError};
use crate::model::RollModel;

/// The most terms all stages of a multistage series may hold together.
pub const MAX_TOTAL_TERMS: usize = 5_000_000;

/// Times per parallel task.
const CHUNK: usize = 8192;

/// The most RK4 steps of the error estimate of a single-stage series, each way from t = 0
/// (2^17: some 4000 periods of its fastest motion); beyond them the series is not checked.
pub const MAX_CHECK_STEPS: usize = 1 << 17;

/// RK4 steps of the estimate between two questions to `interrupted`.
const CHECK_CHUNK: usize = 4096;

/// What to evaluate: the angle and its derivatives (Eqs. (11), (12)) and the moments (Eqs.
/// (13), (14), corrected: R(x(t)) and D(x'(t)) of the model).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    X,
    V,
    A,
    Restoring,
    Damping,
}

impl Quantity {
    /// From its name: "x", "v", "a", "restoring", "damping".
    pub fn from_name(name: &str) -> Result<Self> {
        Ok(match name {
            "x" => Self::X,
            "v" => Self::V,
            "a" => Self::A,
            "restoring" => Self::Restoring,
            "damping" => Self::Damping,
            _ => {
                return Err(RollError::InvalidArgument {
                    name: "quantity",
                    value: format!("{name:?}"),
                    requirement: "must be one of x, v, a, restoring, damping",
                });
            }
        })
    }
}

/// One stage with its compiled x, v = x', a = x'', and its error estimate.
#[derive(Debug, Clone)]
pub struct Stage {
    pub series: StageSeries,
    compiled: [Compiled; 3],
    /// The error estimate over this stage (multistage), or at τ = 0 (single stage).
    pub estimate: Estimate,
    /// The estimate over every stage up to this one.
    pub cumulative: Estimate,
}

impl Stage {
    fn new(series: StageSeries) -> Self {
        let x = series.sum();
        let v = x.derivative(&series.exps);
        let a = v.derivative(&series.exps);
        let compiled = [x, v, a].map(|q| Compiled::new(&q, &series.exps));
        let estimate = Estimate::start(series.t0, [0.0; 2], 0.0);
        Self {
            series,
            compiled,
            estimate,
            cumulative: estimate,
        }
    }

    /// The number of terms of x0 ... x_(order-1).
    #[must_use]
    pub fn term_count(&self) -> usize {
        self.series.term_count()
    }

    /// The error (e, e') of the stage's own start: `state` minus the series at τ = 0.
    fn start_defect(&self, state: [f64; 2]) -> [f64; 2] {
        [
            state[0] - self.compiled[0].at(0.0),
            state[1] - self.compiled[1].at(0.0),
        ]
    }

    /// The estimate at τ = 0 alone, for the start `state` and its `defect` (the series at 0 is
    /// `state - defect`): the start error plus the rounding floor.
    fn start_estimate(&self, model: &HpmModel, state: [f64; 2], defect: [f64; 2]) -> Estimate {
        let omega = model.restoring.c1.abs().sqrt().max(f64::MIN_POSITIVE);
        let scale = self.segment(model).scale;
        let mut start = Estimate::start(
            self.series.t0,
            defect,
            state[0].hypot(state[1] / omega).max(scale),
        );
        start.rounding = self.rounding(0.0, 0.0);
        start.max_error += start.rounding;
        start
    }

    /// The RK4 step of the error estimate that gives [`STEPS_PER_PERIOD`] steps per period of
    /// the fastest motion along the stage (its amplitude bounded by the sizes of x0's terms).
    fn check_step(&self, model: &HpmModel) -> f64 {
        let x0 = &self.series.orders[0];
        let exps = &self.series.exps;
        let x_amp: f64 = x0.terms.iter().map(|t| t.c.norm()).sum();
        let v_amp: f64 = x0
            .terms
            .iter()
            .map(|t| (t.c * exps.value(t.e)).norm())
            .sum();
        let roots = self
            .series
            .op
            .roots
            .iter()
            .map(|r| r.norm())
            .fold(0.0, f64::max);
        let rate = fastest_rate(model, roots, x_amp, v_amp).max(f64::MIN_POSITIVE);
        let per_period = if model.damping.quadratic == 0.0 {
            STEPS_PER_PERIOD
        } else {
            2.0 * STEPS_PER_PERIOD
        };
        std::f64::consts::TAU / (rate * per_period)
    }

    fn segment<'a>(&'a self, model: &'a HpmModel) -> Segment<'a> {
        let linear: f64 = self.series.orders[0].terms.iter().map(|t| t.c.norm()).sum();
        Segment {
            model,
            compiled: &self.compiled,
            t0: self.series.t0,
            scale: 0.5 * linear,
        }
    }

    /// The rounding floor of the sum over τ in [lo, hi].
    fn rounding(&self, lo: f64, hi: f64) -> f64 {
        ROUNDING_FACTOR * f64::EPSILON * self.compiled[0].magnitude(lo, hi)
    }

    /// Checks the whole stage [0, h] from the error `start` at its beginning.
    fn check_whole(
        &mut self,
        model: &HpmModel,
        h: f64,
        start: [f64; 2],
        before: Option<&Estimate>,
    ) {
        let steps =
            ((h / self.check_step(model)).ceil() as usize).clamp(MIN_STEPS, MAX_CHECK_STEPS);
        let rounding = self.rounding(0.0, h);
        self.estimate = self.segment(model).integrate(
            0.0,
            0,
            start,
            h / steps as f64,
            steps,
            rounding,
            &mut |_| (),
        );
        self.cumulative = before.map_or(self.estimate, |b| b.then(&self.estimate));
    }
}

/// The error estimate of a single-stage series one way from t = 0, on a grid of fixed step,
/// extended as later (or earlier) times are evaluated: the estimate up to every node, so that
/// any span can be answered.
#[derive(Debug, Clone)]
struct SpanCheck {
    dt: f64,
    /// `nodes[k]`: the estimate over [0, k·dt].
    nodes: Vec<Estimate>,
}

impl SpanCheck {
    /// The estimate over [0, `target`] (`target`·dt >= 0), the grid extended first as far as
    /// [`MAX_CHECK_STEPS`] allow (in chunks, asking `interrupted` between them); the piece
    /// beyond the last node is integrated, not kept.
    fn reach(
        &mut self,
        stage: &Stage,
        model: &HpmModel,
        target: f64,
        interrupted: &dyn Fn() -> bool,
    ) -> Result<Estimate> {
        let dt = self.dt;
        let wanted = ((target / dt).floor().max(0.0) as usize).min(MAX_CHECK_STEPS);
        while self.nodes.len() - 1 < wanted {
            if interrupted() {
                return Err(RollError::Interrupted);
            }
            let taken = self.nodes.len() - 1;
            let steps = (wanted - taken).min(CHECK_CHUNK);
            let last = self.nodes[taken];
            let (from, to) = (taken as f64 * dt, (taken + steps) as f64 * dt);
            let rounding = stage.rounding(from.min(to), from.max(to));
            let nodes = &mut self.nodes;
            let _ = stage.segment(model).integrate(
                0.0,
                taken,
                last.end_error,
                dt,
                steps,
                rounding,
                &mut |step| nodes.push(last.then(step)),
            );
        }
        let k = wanted.min(self.nodes.len() - 1);
        let node = self.nodes[k];
        let at = k as f64 * dt;
        if k < MAX_CHECK_STEPS && (target - at) * dt > 0.0 {
            let rounding = stage.rounding(at.min(target), at.max(target));
            let mut piece = stage.segment(model).integrate(
                at,
                0,
                node.end_error,
                target - at,
                1,
                rounding,
                &mut |_| (),
            );
            piece.t_end = target;
            return Ok(node.then(&piece));
        }
        Ok(node)
    }
}

/// An HPM series of a model from (x0, v0) at t = 0.
#[derive(Debug, Clone)]
pub struct HpmSeries {
    pub model: HpmModel,
    pub options: HpmOptions,
    stages: Vec<Stage>,
    terms: usize,
    /// A single stage's estimate backwards and forwards from t = 0.
    span: Option<[SpanCheck; 2]>,
}

impl HpmSeries {
    /// Builds the first (or only) stage; further stages are built by [`Self::extend_to`].
    pub fn new(
        model: &RollModel,
        x0: f64,
        v0: f64,
        options: &HpmOptions,
        interrupted: &dyn Fn() -> bool,
    ) -> Result<Self> {
        let model = HpmModel::new(model)?;
        options.validate(&model, x0, v0)?;
        let spec = StageSpec {
            order: options.order,
            harmonics: options.harmonics,
            t0: 0.0,
            max_terms: options.max_terms,
            max_products: options.max_products,
            horizon: options.stage,
        };
        let mut first = Stage::new(build_stage(&model, x0, v0, &spec, interrupted)?);
        let defect = first.start_defect([x0, v0]);
        let span = if let Some(h) = options.stage {
            first.check_whole(&model, h, defect, None);
            None
        } else {
            let start = first.start_estimate(&model, [x0, v0], defect);
            first.estimate = start;
            first.cumulative = start;
            let dt = first.check_step(&model);
            Some([-dt, dt].map(|dt| SpanCheck {
                dt,
                nodes: vec![start],
            }))
        };
        Ok(Self {
            model,
            options: *options,
            terms: first.term_count(),
            stages: vec![first],
            span,
        })
    }

    /// The stages built so far.
    #[must_use]
    pub fn stages(&self) -> &[Stage] {
        &self.stages
    }

    /// The total number of terms of all stages built.
    #[must_use]
    pub fn term_count(&self) -> usize {
        self.terms
    }

    /// The number of stages that cover [0, t] (as a float: it may exceed any integer).
    fn stages_needed(h: f64, t: f64) -> f64 {
        (t / h).floor().max(0.0) + 1.0
    }

    /// Refuses, before any work, stages up to `t` whose terms (at the mean count of the stages
    /// built) would exceed [`MAX_TOTAL_TERMS`].
    fn check_stage_count(&self, h: f64, t: f64) -> Result<()> {
        let needed = Self::stages_needed(h, t);
        let built = self.stages.len() as f64;
        if needed <= built {
            return Ok(());
        }
        let mean = (self.terms as f64 / built).max(1.0);
        let terms = (needed - built).mul_add(mean, self.terms as f64);
        if terms > MAX_TOTAL_TERMS as f64 {
            return Err(RollError::TooManyStages {
                stage: h,
                t,
                stages: needed,
                terms,
                limit: MAX_TOTAL_TERMS,
            });
        }
        Ok(())
    }

    /// Builds stages until they cover [0, t] (nothing to do for a single stage), each checked
    /// by the error estimate from the end error of the one before.
    pub fn extend_to(&mut self, t: f64, interrupted: &dyn Fn() -> bool) -> Result<()> {
        let Some(h) = self.options.stage else {
            return Ok(());
        };
        self.check_stage_count(h, t)?;
        let needed = Self::stages_needed(h, t) as usize;
        while self.stages.len() < needed {
            if interrupted() {
                return Err(RollError::Interrupted);
            }
            let last = self.stages.last().expect("at least one stage");
            let x = last.compiled[0].at(h);
            let v = last.compiled[1].at(h);
            if !(x.is_finite() && v.is_finite()) {
                return Err(RollError::NonFinite {
                    name: "the multistage state",
                    value: if x.is_finite() { v } else { x },
                });
            }
            let spec = StageSpec {
                order: self.options.order,
                harmonics: self.options.harmonics,
                t0: self.stages.len() as f64 * h,
                max_terms: self.options.max_terms,
                max_products: self.options.max_products,
                horizon: Some(h),
            };
            let mut stage = Stage::new(build_stage(&self.model, x, v, &spec, interrupted)?);
            let [e, w] = last.estimate.end_error;
            let [de, dw] = stage.start_defect([x, v]);
            let before = last.cumulative;
            stage.check_whole(&self.model, h, [e + de, w + dw], Some(&before));
            self.terms += stage.term_count();
            if self.terms > MAX_TOTAL_TERMS {
                return Err(RollError::TooManyStages {
                    stage: h,
                    t,
                    stages: needed as f64,
                    terms: self.terms as f64,
                    limit: MAX_TOTAL_TERMS,
                });
            }
            self.stages.push(stage);
        }
        Ok(())
    }

    /// The error estimate over [`lo`, `hi`] (single stage: extended both ways from t = 0 as
    /// far as [`MAX_CHECK_STEPS`] allow; multistage: the stages that cover [0, hi], built
    /// if needed). Its `t_start`, `t_end` say how far it reaches.
    pub fn error_estimate(
        &mut self,
        lo: f64,
        hi: f64,
        interrupted: &dyn Fn() -> bool,
    ) -> Result<Estimate> {
        crate::error::require_finite("t", lo)?;
        crate::error::require_finite("t", hi)?;
        if self.options.stage.is_some() {
            self.extend_to(hi, interrupted)?;
            return Ok(self.stages[self.stage_of(hi)].cumulative);
        }
        let [backward, forward] = self.span.as_mut().expect("a single stage has a span check");
        let (stage, model) = (&self.stages[0], &self.model);
        let before = backward.reach(stage, model, lo, interrupted)?;
        let mut both = before.then(&forward.reach(stage, model, hi, interrupted)?);
        both.t_start = before.t_end;
        Ok(both)
    }

    fn stage_of(&self, t: f64) -> usize {
        match self.options.stage {
            None => 0,
            Some(h) => ((t / h).floor().max(0.0) as usize).min(self.stages.len() - 1),
        }
    }

    /// The largest time of `times`, or an error naming the first that is not finite (or,
    /// for a multistage series, negative).
    pub fn check_times(&self, times: &[f64]) -> Result<f64> {
        Ok(self.time_span(times)?[1])
    }

    /// `[min(0, t_min), max(0, t_max)]` of `times`, or an error as [`Self::check_times`].
    pub fn time_span(&self, times: &[f64]) -> Result<[f64; 2]> {
        let (mut t_min, mut t_max) = (0.0_f64, 0.0_f64);
        for &t in times {
            if !t.is_finite() {
                return Err(RollError::NonFinite {
                    name: "t",
                    value: t,
                });
            }
            if self.options.stage.is_some() && t < 0.0 {
                return Err(RollError::InvalidArgument {
                    name: "t",
                    value: t.to_string(),
                    requirement: "a multistage series starts at t = 0: times must be >= 0",
                });
            }
            t_min = t_min.min(t);
            t_max = t_max.max(t);
        }
        Ok([t_min, t_max])
    }

    /// Whether the stages built cover [0, t].
    #[must_use]
    pub fn covers(&self, t: f64) -> bool {
        match self.options.stage {
            None => true,
            Some(h) => self.stages.len() > (t / h).floor().max(0.0) as usize,
        }
    }

    /// `quantity` at `times` (any order; finite; >= 0 for a multistage series), building the
    /// stages needed first. Parallel over chunks of times.
    pub fn evaluate(
        &mut self,
        quantity: Quantity,
        times: &[f64],
        interrupted: &dyn Fn() -> bool,
    ) -> Result<Vec<f64>> {
        let t_max = self.check_times(times)?;
        self.extend_to(t_max, interrupted)?;
        Ok(self.evaluate_built(quantity, times))
    }

    /// `quantity` at `times` with the stages built so far (times checked by
    /// [`Self::check_times`]; beyond the last stage, the last stage's series is extrapolated).
    #[must_use]
    pub fn evaluate_built(&self, quantity: Quantity, times: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; times.len()];
        out.par_chunks_mut(CHUNK)
            .zip(times.par_chunks(CHUNK))
            .for_each(|(o, t)| self.evaluate_chunk(quantity, t, o));
        out
    }

    fn evaluate_chunk(&self, quantity: Quantity, times: &[f64], out: &mut [f64]) {
        let h = self.options.stage.unwrap_or(0.0);
        let mut start = 0;
        let mut taus = Vec::with_capacity(times.len());
        let mut scratch = Vec::new();
        while start < times.len() {
            let k = self.stage_of(times[start]);
            let mut end = start + 1;
            while end < times.len() && self.stage_of(times[end]) == k {
                end += 1;
            }
            let t0 = k as f64 * h;
            taus.clear();
            taus.extend(times[start..end].iter().map(|t| t - t0));
            let compiled = &self.stages[k].compiled;
            let run = &mut out[start..end];
            match quantity {
                Quantity::X => compiled[0].add_to(&taus, run),
                Quantity::V => compiled[1].add_to(&taus, run),
                Quantity::A => compiled[2].add_to(&taus, run),
                Quantity::Restoring | Quantity::Damping => {
                    // R(x(t), t) (the parametric term at the global time t) or D(x'(t)).
                    let (which, f): (usize, &dyn Fn(f64, f64) -> f64) = match quantity {
                        Quantity::Restoring => (0, &|x, t| self.model.restoring_moment(x, t)),
                        _ => (1, &|v, _| self.model.damping.moment(v)),
                    };
                    scratch.clear();
                    scratch.resize(end - start, 0.0);
                    compiled[which].add_to(&taus, &mut scratch);
                    for ((o, y), t) in run.iter_mut().zip(&scratch).zip(&times[start..end]) {
                        *o = f(*y, *t);
                    }
                }
            }
            start = end;
        }
    }
}
