//! One RK4 step of the roll model, the one place it is written: `simulate` runs it on lane 0 of
//! uniform coefficients, every copy of the batch kernel on 64 lanes at once.
//!
//! ```text
//! a(x, v, stage) = Mf·F(stage) − D(v) − R(x, q),      q = Mp·P(stage)
//! R(x, q)        = R0(x)  |  R0(x)·(1 + q) (Mathieu)  |  R0(x) + q·R1(x)
//! k1 = a(x, v, start), k2 = a(x + h/2·k1, …, middle), k3 = a(x + h/2·k2, …, middle),
//! k4 = a(x + h·k3, …, end),     (x, v) += h/6·(k1 + 2·k2 + 2·k3 + k4)
//! ```
//!
//! F and P are the canonical signal values of the step ([`crate::model::signal`]), Mf and Mp
//! their scales (the wave amplitude of one component or 1, and the parametric amplitude). The
//! terms a model has are type parameters ([`Terms`], [`Curve`], [`Signals`]), so a kernel is
//! compiled for exactly the terms of its model; [`AnyTerms`] decides at run time and gives the
//! same bits, because every variant calls the same formula functions in the same order.
//! Kutta (1901); Hairer, Nørsett and Wanner, *Solving ODEs I*, §II.1.

use crate::model::damping;
use crate::model::gz::GzView;
use crate::model::gz::lanes::LanePieces;
use crate::model::parametric::{mathieu_moment, separate_moment};
use crate::model::restoring::polynomial;
use crate::model::{Forcing, Parametric, Restoring, RestoringCurve, RollModel};

/// Trajectories per tile of the batch kernel: 8 AVX-512 vectors, enough independent work to
/// hide FMA latency, small enough (a few KiB) to stay in L1.
pub const LANES: usize = 64;

/// Every `FLUSH_EVERY` steps a state component below [`FLUSH_BELOW`] in magnitude is set to +0.
pub const FLUSH_EVERY: u64 = 256;

/// 2^-256 ≈ 8.6e-78: far below any physical roll angle or velocity, and far enough above the
/// subnormal range (2.2e-308) that a decaying state never computes with subnormal numbers (a
/// square of it stays normal), which run some 50 times slower on x86. Both `simulate` and the
/// kernel apply the same rule at the same steps, so they stay bit for bit equal; a decay then
/// ends at exactly 0.
pub const FLUSH_BELOW: f64 = 8.636_168_555_094_445e-78;

/// The flush rule: `value`, or +0 when |value| < [`FLUSH_BELOW`].
#[inline(always)]
#[must_use]
pub fn flush(value: f64) -> f64 {
    if value.abs() < FLUSH_BELOW {
        0.0
    } else {
        value
    }
}

/// The coefficients of a tile, one value per lane. When none varies per trajectory the kernel
/// reads lane 0 only (`PER_LANE = false`) and keeps the values in registers. Each array starts
/// on a cache line (`repr(C, align(64))`), so that per-lane reads are never split loads.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
pub struct LaneCoefficients {
    pub d1: [f64; LANES],
    pub d2: [f64; LANES],
    pub d3: [f64; LANES],
    pub s2: [f64; LANES],
    pub c1: [f64; LANES],
    pub c3: [f64; LANES],
    pub c5: [f64; LANES],
    /// Mf: the scale of the forcing signal.
    pub forcing: [f64; LANES],
    /// Mp: the parametric amplitude a.
    pub parametric: [f64; LANES],
}

impl LaneCoefficients {
    /// The model's values in every lane (c1, c3, c5 are 0 for a table).
    #[must_use]
    pub fn of(model: &RollModel) -> Self {
        let d = &model.damping;
        let r = match model.restoring {
            RestoringCurve::Polynomial(r) => r,
            RestoringCurve::Table(_) => Restoring::default(),
        };
        let p = model.parametric.as_ref().map_or(0.0, |p| p.amplitude);
        Self {
            d1: [d.linear; LANES],
            d2: [d.quadratic; LANES],
            d3: [d.cubic; LANES],
            s2: [d.square; LANES],
            c1: [r.c1; LANES],
            c3: [r.c3; LANES],
            c5: [r.c5; LANES],
            forcing: [forcing_scale(&model.forcing); LANES],
            parametric: [p; LANES],
        }
    }
}

/// Mf: the amplitude of a single component (its signal is the unit cosine, so that a sweep may
/// vary the amplitude per trajectory), 1 for a sum of components (the signal carries the
/// amplitudes), 0 without forcing.
#[must_use]
pub fn forcing_scale(forcing: &Forcing) -> f64 {
    match forcing.components() {
        [] => 0.0,
        [h] => h.amplitude,
        _ => 1.0,
    }
}

/// The components (M, W, p) of the forcing signal that goes with [`forcing_scale`].
#[must_use]
pub fn forcing_signal(forcing: &Forcing) -> Vec<(f64, f64, f64)> {
    match forcing.components() {
        [h] => vec![(1.0, h.frequency, h.phase)],
        many => many
            .iter()
            .map(|h| (h.amplitude, h.frequency, h.phase))
            .collect(),
    }
}

/// The unit cosine (1, We, pe) of a parametric term.
#[must_use]
pub fn parametric_signal(parametric: Option<&Parametric>) -> Vec<(f64, f64, f64)> {
    parametric
        .map(|p| vec![(1.0, p.frequency, p.phase)])
        .unwrap_or_default()
}

/// A restoring curve as a lane sees it.
pub trait Curve: Copy + Send + Sync {
    /// Whether it is looked up in a table.
    const TABLE: bool = false;
    /// R(x) in lane `l`.
    fn moment<const PER_LANE: bool>(&self, c: &LaneCoefficients, l: usize, x: f64) -> f64;
    /// What the stagewise kernel keeps between stages: nothing, or a table's [`LanePieces`].
    type Pieces: Default;
    /// R(x[l]) of every lane into `out`, the same bits as [`Self::moment`]; a table reuses the
    /// pieces of `pieces` where they still hold.
    #[inline(always)]
    fn moments<const PER_LANE: bool>(
        &self,
        c: &LaneCoefficients,
        _pieces: &mut Self::Pieces,
        x: &[f64; LANES],
        out: &mut [f64; LANES],
    ) {
        for l in 0..LANES {
            out[l] = self.moment::<PER_LANE>(c, l, x[l]);
        }
    }
    /// The largest |x| at which it is defined.
    fn limit(&self) -> f64;
}

/// The polynomial of the lane coefficients c1, c3, c5.
#[derive(Debug, Clone, Copy)]
pub struct LanePolynomial;

/// A fixed polynomial (a separate R1).
#[derive(Debug, Clone, Copy)]
pub struct FixedPolynomial(pub Restoring);

/// A GZ table, shared by every lane (its lookup by value: see [`GzTable::view`]).
#[derive(Debug, Clone, Copy)]
pub struct Table<'a>(pub GzView<'a>);

/// Any curve, decided at run time.
#[derive(Debug, Clone, Copy)]
pub enum AnyCurve<'a> {
    Lane,
    Fixed(Restoring),
    Table(GzView<'a>),
}

#[inline(always)]
fn lane<const PER_LANE: bool>(a: &[f64; LANES], l: usize) -> f64 {
    if PER_LANE { a[l] } else { a[0] }
}

impl Curve for LanePolynomial {
    type Pieces = ();
    #[inline(always)]
    fn moment<const P: bool>(&self, c: &LaneCoefficients, l: usize, x: f64) -> f64 {
        polynomial(
            lane::<P>(&c.c1, l),
            lane::<P>(&c.c3, l),
            lane::<P>(&c.c5, l),
            x,
        )
    }
    fn limit(&self) -> f64 {
        f64::INFINITY
    }
}

impl Curve for FixedPolynomial {
    type Pieces = ();
    #[inline(always)]
    fn moment<const P: bool>(&self, _: &LaneCoefficients, _: usize, x: f64) -> f64 {
        self.0.moment(x)
    }
    fn limit(&self) -> f64 {
        f64::INFINITY
    }
}

impl Curve for Table<'_> {
    const TABLE: bool = true;
    type Pieces = LanePieces;
    #[inline(always)]
    fn moment<const P: bool>(&self, _: &LaneCoefficients, _: usize, x: f64) -> f64 {
        self.0.moment(x)
    }
    #[inline(always)]
    fn moments<const P: bool>(
        &self,
        _: &LaneCoefficients,
        pieces: &mut LanePieces,
        x: &[f64; LANES],
        out: &mut [f64; LANES],
    ) {
        pieces.moments(&self.0, x, out);
    }
    fn limit(&self) -> f64 {
        self.0.max_angle()
    }
}

impl Curve for AnyCurve<'_> {
    type Pieces = ();
    #[inline(always)]
    fn moment<const P: bool>(&self, c: &LaneCoefficients, l: usize, x: f64) -> f64 {
        match self {
            AnyCurve::Lane => LanePolynomial.moment::<P>(c, l, x),
            AnyCurve::Fixed(r) => r.moment(x),
            AnyCurve::Table(t) => t.moment(x),
        }
    }
    fn limit(&self) -> f64 {
        match self {
            AnyCurve::Table(t) => t.max_angle(),
            _ => f64::INFINITY,
        }
    }
}

impl<'a> AnyCurve<'a> {
    /// R0 of a model: the lane polynomial (the model's c1, c3, c5 are the lane values) or the
    /// table.
    #[must_use]
    pub fn still(curve: &'a RestoringCurve) -> Self {
        match curve {
            RestoringCurve::Polynomial(_) => AnyCurve::Lane,
            RestoringCurve::Table(t) => AnyCurve::Table(t.view()),
        }
    }

    /// A separate R1.
    #[must_use]
    pub fn separate(curve: &'a RestoringCurve) -> Self {
        match curve {
            RestoringCurve::Polynomial(r) => AnyCurve::Fixed(*r),
            RestoringCurve::Table(t) => AnyCurve::Table(t.view()),
        }
    }
}

/// The restoring terms R(x, q) of a model as a lane sees them.
pub trait Terms: Copy + Send + Sync {
    /// Whether R depends on the parametric cosine.
    const PARAMETRIC: bool;
    /// Whether the batch kernel runs the step stage by stage over all lanes (each stage loops of
    /// its own, where a table is read through the cubics the lanes keep, see
    /// [`LanePieces`]) rather than lane by lane; the arithmetic of each lane is the same
    /// either way.
    const STAGEWISE: bool = false;
    /// R(x, q) in lane `l`.
    fn restoring<const PER_LANE: bool>(
        &self,
        c: &LaneCoefficients,
        l: usize,
        x: f64,
        q: f64,
    ) -> f64;
    /// What the stagewise kernel keeps between stages (the table pieces of each lane).
    type Pieces: Default;
    /// R(x[l], q[l]) of every lane into `out`, the same bits as [`Self::restoring`].
    #[inline(always)]
    fn restoring_all<const PER_LANE: bool>(
        &self,
        c: &LaneCoefficients,
        _pieces: &mut Self::Pieces,
        x: &[f64; LANES],
        q: &[f64; LANES],
        out: &mut [f64; LANES],
    ) {
        for l in 0..LANES {
            out[l] = self.restoring::<PER_LANE>(c, l, x[l], q[l]);
        }
    }
    /// The largest |x| at which the terms are defined.
    fn limit(&self) -> f64;
}

/// R = R0 (still water).
#[derive(Debug, Clone, Copy)]
pub struct Still<R>(pub R);

/// R = R0·(1 + q), as q·R0 + R0 with one rounding.
#[derive(Debug, Clone, Copy)]
pub struct Mathieu<R>(pub R);

/// R = R0 + q·R1, as one fused multiply-add.
#[derive(Debug, Clone, Copy)]
pub struct Separate<R0, R1>(pub R0, pub R1);

/// Any terms, decided at run time.
#[derive(Debug, Clone, Copy)]
pub struct AnyTerms<'a> {
    pub r0: AnyCurve<'a>,
    pub r1: AnyR1<'a>,
}

/// The parametric part of [`AnyTerms`].
#[derive(Debug, Clone, Copy)]
pub enum AnyR1<'a> {
    None,
    Mathieu,
    Separate(AnyCurve<'a>),
}

impl<'a> AnyTerms<'a> {
    /// The terms of a model.
    #[must_use]
    pub fn of(model: &'a RollModel) -> Self {
        let r1 = match &model.parametric {
            None => AnyR1::None,
            Some(Parametric {
                restoring: None, ..
            }) => AnyR1::Mathieu,
            Some(Parametric {
                restoring: Some(r1),
                ..
            }) => AnyR1::Separate(AnyCurve::separate(r1)),
        };
        Self {
            r0: AnyCurve::still(&model.restoring),
            r1,
        }
    }
}

impl<R: Curve> Terms for Still<R> {
    const PARAMETRIC: bool = false;
    const STAGEWISE: bool = R::TABLE;
    type Pieces = R::Pieces;
    #[inline(always)]
    fn restoring<const P: bool>(&self, c: &LaneCoefficients, l: usize, x: f64, _: f64) -> f64 {
        self.0.moment::<P>(c, l, x)
    }
    #[inline(always)]
    fn restoring_all<const P: bool>(
        &self,
        c: &LaneCoefficients,
        pieces: &mut R::Pieces,
        x: &[f64; LANES],
        _: &[f64; LANES],
        out: &mut [f64; LANES],
    ) {
        self.0.moments::<P>(c, pieces, x, out);
    }
    fn limit(&self) -> f64 {
        self.0.limit()
    }
}

impl<R: Curve> Terms for Mathieu<R> {
    const PARAMETRIC: bool = true;
    const STAGEWISE: bool = R::TABLE;
    type Pieces = R::Pieces;
    #[inline(always)]
    fn restoring<const P: bool>(&self, c: &LaneCoefficients, l: usize, x: f64, q: f64) -> f64 {
        mathieu_moment(q, self.0.moment::<P>(c, l, x))
    }
    #[inline(always)]
    fn restoring_all<const P: bool>(
        &self,
        c: &LaneCoefficients,
        pieces: &mut R::Pieces,
        x: &[f64; LANES],
        q: &[f64; LANES],
        out: &mut [f64; LANES],
    ) {
        self.0.moments::<P>(c, pieces, x, out);
        for l in 0..LANES {
            out[l] = mathieu_moment(q[l], out[l]);
        }
    }
    fn limit(&self) -> f64 {
        self.0.limit()
    }
}

impl<R0: Curve, R1: Curve> Terms for Separate<R0, R1> {
    const PARAMETRIC: bool = true;
    const STAGEWISE: bool = R0::TABLE || R1::TABLE;
    type Pieces = (R0::Pieces, R1::Pieces);
    #[inline(always)]
    fn restoring<const P: bool>(&self, c: &LaneCoefficients, l: usize, x: f64, q: f64) -> f64 {
        separate_moment(q, self.0.moment::<P>(c, l, x), self.1.moment::<P>(c, l, x))
    }
    #[inline(always)]
    fn restoring_all<const P: bool>(
        &self,
        c: &LaneCoefficients,
        pieces: &mut Self::Pieces,
        x: &[f64; LANES],
        q: &[f64; LANES],
        out: &mut [f64; LANES],
    ) {
        let mut r1 = [0.0; LANES];
        self.0.moments::<P>(c, &mut pieces.0, x, out);
        self.1.moments::<P>(c, &mut pieces.1, x, &mut r1);
        for l in 0..LANES {
            out[l] = separate_moment(q[l], out[l], r1[l]);
        }
    }
    fn limit(&self) -> f64 {
        self.0.limit().min(self.1.limit())
    }
}

impl Terms for AnyTerms<'_> {
    const PARAMETRIC: bool = true;
    type Pieces = ();
    #[inline(always)]
    fn restoring<const P: bool>(&self, c: &LaneCoefficients, l: usize, x: f64, q: f64) -> f64 {
        match self.r1 {
            AnyR1::None => Still(self.r0).restoring::<P>(c, l, x, q),
            AnyR1::Mathieu => Mathieu(self.r0).restoring::<P>(c, l, x, q),
            AnyR1::Separate(r1) => Separate(self.r0, r1).restoring::<P>(c, l, x, q),
        }
    }
    fn limit(&self) -> f64 {
        match self.r1 {
            AnyR1::Separate(r1) => self.r0.limit().min(r1.limit()),
            _ => self.r0.limit(),
        }
    }
}

/// The signal values of one step: stage 0 the start, 1 the middle, 2 the end.
pub trait Signals {
    /// F at `stage` in lane `l`.
    fn forcing(&self, stage: usize, l: usize) -> f64;
    /// P at `stage` in lane `l`.
    fn parametric(&self, stage: usize, l: usize) -> f64;
}

/// Signals shared by every lane.
#[derive(Debug, Clone, Copy, Default)]
pub struct Shared {
    pub forcing: [f64; 3],
    pub parametric: [f64; 3],
}

/// Signals of their own in every lane.
#[derive(Debug, Clone, Copy)]
pub struct PerLane<'a> {
    pub forcing: &'a [[f64; LANES]; 3],
    pub parametric: &'a [[f64; LANES]; 3],
}

impl Signals for Shared {
    #[inline(always)]
    fn forcing(&self, stage: usize, _: usize) -> f64 {
        self.forcing[stage]
    }
    #[inline(always)]
    fn parametric(&self, stage: usize, _: usize) -> f64 {
        self.parametric[stage]
    }
}

impl Signals for PerLane<'_> {
    #[inline(always)]
    fn forcing(&self, stage: usize, l: usize) -> f64 {
        self.forcing[stage][l]
    }
    #[inline(always)]
    fn parametric(&self, stage: usize, l: usize) -> f64 {
        self.parametric[stage][l]
    }
}

/// Watches the angles at which the restoring moment is evaluated.
pub trait Probe {
    fn angle(&mut self, x: f64);
}

/// Watches nothing (the hot loop).
#[derive(Debug, Clone, Copy, Default)]
pub struct Unwatched;

impl Probe for Unwatched {
    #[inline(always)]
    fn angle(&mut self, _: f64) {}
}

/// The largest |x| at which R was evaluated (NaN-free states only).
#[derive(Debug, Clone, Copy, Default)]
pub struct Reach(pub f64);

impl Probe for Reach {
    #[inline(always)]
    fn angle(&mut self, x: f64) {
        if x.abs() > self.0 {
            self.0 = x.abs();
        }
    }
}

/// The moments at one stage: (x'', R(x, q), D(v)).
#[inline(always)]
#[must_use]
pub fn moments<const P: bool, const G: bool, T: Terms, S: Signals>(
    terms: &T,
    c: &LaneCoefficients,
    signals: &S,
    l: usize,
    stage: usize,
    x: f64,
    v: f64,
) -> (f64, f64, f64) {
    let q = parametric_value::<P, T, S>(c, signals, l, stage);
    let restoring = terms.restoring::<P>(c, l, x, q);
    let (a, damping) = acceleration::<P, G, S>(c, signals, l, stage, v, restoring);
    (a, restoring, damping)
}

/// q = Mp·P(stage) in lane `l` (0 without a parametric term).
#[inline(always)]
#[must_use]
pub fn parametric_value<const P: bool, T: Terms, S: Signals>(
    c: &LaneCoefficients,
    signals: &S,
    l: usize,
    stage: usize,
) -> f64 {
    if T::PARAMETRIC {
        lane::<P>(&c.parametric, l) * signals.parametric(stage, l)
    } else {
        0.0
    }
}

/// (x'', D(v)) at one stage of lane `l`, given R there: x'' = Mf·F(stage) − D(v) − R.
#[inline(always)]
#[must_use]
pub fn acceleration<const P: bool, const G: bool, S: Signals>(
    c: &LaneCoefficients,
    signals: &S,
    l: usize,
    stage: usize,
    v: f64,
    restoring: f64,
) -> (f64, f64) {
    let damping = if G {
        damping::general(
            lane::<P>(&c.d1, l),
            lane::<P>(&c.d2, l),
            lane::<P>(&c.d3, l),
            lane::<P>(&c.s2, l),
            v,
        )
    } else {
        damping::simple(lane::<P>(&c.d1, l), lane::<P>(&c.d2, l), v)
    };
    let f = lane::<P>(&c.forcing, l) * signals.forcing(stage, l);
    (f - damping - restoring, damping)
}

/// One RK4 step of lane `l` from (x, v) with step h.
///
/// `P`: coefficients per lane; `G`: the general damping (else d1·v + d2·|v|·v, bit for bit the
/// same when [`crate::model::Damping::is_simple`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // the lane, its state, its step and what it steps with
#[must_use]
pub fn step<const P: bool, const G: bool, T: Terms, S: Signals, W: Probe>(
    terms: &T,
    c: &LaneCoefficients,
    signals: &S,
    l: usize,
    x: f64,
    v: f64,
    h: f64,
    probe: &mut W,
) -> (f64, f64) {
    // no closure here: a closure that is not inlined would be compiled without the kernel
    // copy's target features (and turn every mul_add into a library call)
    let half = 0.5 * h;
    probe.angle(x);
    let (k1x, k1v) = (v, moments::<P, G, T, S>(terms, c, signals, l, 0, x, v).0);
    let (sx, sv) = stage_state(x, v, half, k1x, k1v);
    probe.angle(sx);
    let (k2x, k2v) = (sv, moments::<P, G, T, S>(terms, c, signals, l, 1, sx, sv).0);
    let (sx, sv) = stage_state(x, v, half, k2x, k2v);
    probe.angle(sx);
    let (k3x, k3v) = (sv, moments::<P, G, T, S>(terms, c, signals, l, 1, sx, sv).0);
    let (sx, sv) = stage_state(x, v, h, k3x, k3v);
    probe.angle(sx);
    let (k4x, k4v) = (sv, moments::<P, G, T, S>(terms, c, signals, l, 2, sx, sv).0);
    (
        combine(x, h, k1x, k2x, k3x, k4x),
        combine(v, h, k1v, k2v, k3v, k4v),
    )
}

/// The state a stage is evaluated at: (x + a·kx, v + a·kv).
#[inline(always)]
#[must_use]
pub fn stage_state(x: f64, v: f64, a: f64, kx: f64, kv: f64) -> (f64, f64) {
    (a.mul_add(kx, x), a.mul_add(kv, v))
}

/// The RK4 update y + h/6·(k1 + 2·(k2 + k3) + k4), of one component.
#[inline(always)]
#[must_use]
pub fn combine(y: f64, h: f64, k1: f64, k2: f64, k3: f64, k4: f64) -> f64 {
    let sixth = h / 6.0;
    sixth.mul_add(2.0f64.mul_add(k2 + k3, k1 + k4), y)
}

/// Why a step from a finite state gave a non-finite one: whether one of its stages went beyond
/// the terms' last angle (a table's), replaying the step with its angles watched.
#[inline(never)]
#[allow(clippy::too_many_arguments)]
#[must_use]
pub fn left_the_table<const P: bool, const G: bool, T: Terms, S: Signals>(
    terms: &T,
    c: &LaneCoefficients,
    signals: &S,
    l: usize,
    x: f64,
    v: f64,
    h: f64,
) -> bool {
    let limit = terms.limit();
    if limit == f64::INFINITY {
        return false;
    }
    let mut reach = Reach::default();
    let _ = step::<P, G, T, S, Reach>(terms, c, signals, l, x, v, h, &mut reach);
    reach.0 > limit
}
