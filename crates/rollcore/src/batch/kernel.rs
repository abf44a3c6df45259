//! The tile kernel: one RK4 step of `LANES` trajectories at a time, held in local arrays.
//!
//! ```text
//! for each block of steps:   fill the block's signal values (shared, or per lane)
//!   for each step i (time outside):
//!     for each lane l (innermost, vectorised):  (x, v)[l] <- step::step(...)
//!     rare: lanes whose new state is not finite or beyond the capsize angle are settled
//!     every FLUSH_EVERY steps: the flush rule;   on kept steps: the state into a buffer
//! ```
//!
//! Every lane runs [`crate::step::step`], the function `simulate` runs, with the same signal
//! values, so a lane is bit for bit the trajectory `simulate` computes. Lanes never interact, so
//! where a trajectory sits (which lane, tile, chunk, thread or dask task) cannot change its
//! result. The hot loop carries no per-lane mask: it writes each new state beside the old one and
//! only notes whether any lane stopped; if none did, the new states are copied over, else the few
//! that did are settled one by one (written out at once and parked at the origin).

use std::sync::atomic::{AtomicBool, Ordering};

use super::signals::{BLOCK, LaneCosines, LaneSignal, SharedReader, SharedSignal};
use super::{CAPSIZED, COMPLETED, NON_FINITE, OUT_OF_RANGE};
use crate::error::{Result, RollError};
use crate::grid::TimeGrid;
use crate::rk4::{Status, crossing_time, initial_stop};
use crate::step::{
    FLUSH_EVERY, LANES, LaneCoefficients, PerLane, Shared, Signals, Terms, Unwatched, acceleration,
    combine, flush, left_the_table, parametric_value, stage_state, step,
};

/// Lanes advanced side by side in one iteration of the lane loop: after vectorisation, as many
/// independent dependency chains, so that the FMA units are not left waiting on latency.
const INTERLEAVE: usize = 2;

/// How often (in steps) a tile asks whether the sweep was stopped: a few microseconds of work.
const STOP_EVERY: u64 = 256;

/// Kept points buffered per lane before they are written out, so that each row of the output
/// receives whole cache lines rather than one value per step.
const KEPT_BUFFER: usize = 8;

/// What every tile of a sweep shares: the grid, the capsize test, the kept points and the
/// shared signals.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    pub grid: TimeGrid,
    /// The capsize angle, or `f64::MAX` without one (then only non-finite states stop a lane).
    pub angle: f64,
    /// The largest |x| the model's restoring is defined at (a table's last angle, else inf).
    pub limit: f64,
    pub keep_every: u64,
    /// Kept points per trajectory (0 without `keep_every`).
    pub kept_points: usize,
    pub forcing: &'a SharedSignal,
    pub parametric: &'a SharedSignal,
}

/// One tile's trajectories: their initial states, coefficients and, when they have their own,
/// the frequencies and phases of their signals.
pub struct TileInputs {
    pub coefficients: LaneCoefficients,
    pub x: [f64; LANES],
    pub v: [f64; LANES],
    /// Lanes `len..LANES` are padding: integrated, never written.
    pub len: usize,
    pub forcing_cosines: Option<Box<LaneCosines>>,
    pub parametric_cosines: Option<Box<LaneCosines>>,
}

/// The outputs of one tile: `len` trajectories, kept rows `len × kept_points`, row-major.
pub struct TileOut<'a> {
    pub max_abs_x: &'a mut [f64],
    pub t_capsize: &'a mut [f64],
    pub x_end: &'a mut [f64],
    pub v_end: &'a mut [f64],
    pub status: &'a mut [u8],
    pub kept: Option<(&'a mut [f64], &'a mut [f64])>,
}

/// The last few kept columns of every lane, columns `start..start + count`.
struct KeptBuffer {
    x: [[f64; KEPT_BUFFER]; LANES],
    v: [[f64; KEPT_BUFFER]; LANES],
    start: usize,
    count: usize,
}

impl KeptBuffer {
    /// Writes lane l's buffered columns into its rows of `kx`, `kv` (m columns a row).
    #[inline(always)]
    fn flush_lane(&self, l: usize, kx: &mut [f64], kv: &mut [f64], m: usize) {
        let at = l * m + self.start;
        if self.count == KEPT_BUFFER {
            // a fixed length: one vector store each, no memcpy call
            kx[at..at + KEPT_BUFFER].copy_from_slice(&self.x[l]);
            kv[at..at + KEPT_BUFFER].copy_from_slice(&self.v[l]);
        } else {
            kx[at..at + self.count].copy_from_slice(&self.x[l][..self.count]);
            kv[at..at + self.count].copy_from_slice(&self.v[l][..self.count]);
        }
    }
}

/// A tile in flight: its lanes' states and what has been found about them.
///
/// `repr(C, align(64))` with the lane arrays first: every array starts on a cache line, so no
/// 64-byte vector load or store of the hot loop is split across two cache lines or two pages.
/// Left to the default layout, the arrays sat 8 bytes past a 16-byte boundary, and where a
/// page boundary fell inside one of them each step paid a page-split load and store: 1.22 times
/// the free-decay time of the kernel before issue 9 with AVX-512 (the same instructions).
#[repr(C, align(64))]
struct Tile<'s, 'o> {
    x: [f64; LANES],
    v: [f64; LANES],
    /// The new states of the step, beside the old ones.
    xn: [f64; LANES],
    vn: [f64; LANES],
    /// max |x| over the accepted states.
    max_abs: [f64; LANES],
    live: [bool; LANES],
    setup: &'s Setup<'s>,
    n_live: usize,
    len: usize,
    out: TileOut<'o>,
    buffer: KeptBuffer,
}

/// The signal values one step reads: shared scalars or per-lane rows.
enum StepSignals<'a> {
    Shared(Shared),
    Lanes(PerLane<'a>),
}

impl<'s, 'o> Tile<'s, 'o> {
    /// The tile at t = 0, its first kept column written.
    fn new(setup: &'s Setup<'s>, inputs: &TileInputs, mut out: TileOut<'o>) -> Self {
        let (x, v, len) = (inputs.x, inputs.v, inputs.len);
        let m = setup.kept_points;
        if let Some((kx, kv)) = out.kept.as_mut() {
            for l in 0..len {
                kx[l * m] = x[l];
                kv[l * m] = v[l];
            }
        }
        let mut tile = Self {
            x,
            v,
            xn: [0.0; LANES],
            vn: [0.0; LANES],
            max_abs: x.map(f64::abs),
            live: std::array::from_fn(|l| l < len),
            setup,
            n_live: len,
            len,
            out,
            buffer: KeptBuffer {
                x: [[0.0; KEPT_BUFFER]; LANES],
                v: [[0.0; KEPT_BUFFER]; LANES],
                start: 1,
                count: 0,
            },
        };
        tile.stop_at_start();
        tile
    }

    /// Lanes whose initial state is already beyond the capsize angle or the table stop at
    /// t = 0, by [`initial_stop`], as `simulate` does.
    fn stop_at_start(&mut self) {
        let setup = self.setup;
        for l in 0..self.len {
            let Some(stop) = initial_stop(self.x[l], setup.angle, setup.limit) else {
                continue;
            };
            self.live[l] = false;
            self.n_live -= 1;
            let out = &mut self.out;
            out.status[l] = if matches!(stop, Status::Capsized { .. }) {
                CAPSIZED
            } else {
                OUT_OF_RANGE
            };
            out.t_capsize[l] = if out.status[l] == CAPSIZED {
                0.0
            } else {
                f64::NAN
            };
            out.max_abs_x[l] = self.x[l].abs();
            out.x_end[l] = self.x[l];
            out.v_end[l] = self.v[l];
            let m = setup.kept_points;
            if let Some((kx, kv)) = out.kept.as_mut() {
                kx[l * m + 1..(l + 1) * m].fill(f64::NAN);
                kv[l * m + 1..(l + 1) * m].fill(f64::NAN);
            }
            self.x[l] = 0.0;
            self.v[l] = 0.0;
        }
    }

    /// One step of every lane into (xn, vn); whether any lane's new state is non-finite or
    /// beyond the capsize angle.
    #[inline(always)]
    fn advance<const P: bool, const G: bool, T: Terms, S: Signals>(
        &mut self,
        terms: &T,
        work: &mut StageWork<T::Pieces>,
        c: &LaneCoefficients,
        signals: &S,
        h: f64,
    ) -> bool {
        if T::STAGEWISE {
            return self.advance_by_stages::<P, G, T, S>(terms, work, c, signals, h);
        }
        let mut events = false;
        for l in 0..LANES / INTERLEAVE {
            for k in 0..INTERLEAVE {
                events |=
                    self.lane::<P, G, T, S>(terms, c, signals, h, l + k * (LANES / INTERLEAVE));
            }
        }
        events
    }

    /// One step of lane l; whether its new state stops it. A method, not a closure: a closure
    /// that is not inlined would be compiled without the kernel copy's target features.
    #[inline(always)]
    fn lane<const P: bool, const G: bool, T: Terms, S: Signals>(
        &mut self,
        terms: &T,
        c: &LaneCoefficients,
        signals: &S,
        h: f64,
        l: usize,
    ) -> bool {
        let (xn, vn) = step::<P, G, T, S, _>(
            terms,
            c,
            signals,
            l,
            self.x[l],
            self.v[l],
            h,
            &mut Unwatched,
        );
        self.accept_lane(l, xn, vn)
    }

    /// [`Self::advance`] one RK4 stage at a time over all lanes ([`step_by_stages`]).
    #[inline(always)]
    fn advance_by_stages<const P: bool, const G: bool, T: Terms, S: Signals>(
        &mut self,
        terms: &T,
        work: &mut StageWork<T::Pieces>,
        c: &LaneCoefficients,
        signals: &S,
        h: f64,
    ) -> bool {
        let (x, v) = (&self.x, &self.v);
        step_by_stages::<P, G, T, S>(
            terms,
            work,
            c,
            signals,
            h,
            (x, v),
            (&mut self.xn, &mut self.vn),
        );
        let mut events = false;
        for l in 0..LANES {
            events |= self.accept_lane(l, self.xn[l], self.vn[l]);
        }
        events
    }

    /// Notes lane l's new state beside its old one; whether it stops the lane.
    #[inline(always)]
    fn accept_lane(&mut self, l: usize, xn: f64, vn: f64) -> bool {
        // max |x| over accepted states: the one this step starts from (always finite)
        let a = self.x[l].abs();
        self.max_abs[l] = if a > self.max_abs[l] {
            a
        } else {
            self.max_abs[l]
        };
        self.xn[l] = xn;
        self.vn[l] = vn;
        // |xn| + 0·vn: NaN unless vn is finite, so one test covers a non-finite state
        // (angle <= f64::MAX) and the capsize angle
        let test = vn.mul_add(0.0, xn.abs());
        // false for NaN: the lane stops
        let goes_on = test <= self.setup.angle;
        !goes_on
    }

    /// Accepts the new states of the lanes that may go on and stops the others: a capsize keeps
    /// the state past the angle and its crossing time; a non-finite state keeps the last finite
    /// one, as `OUT_OF_RANGE` when a stage left a table, else `NON_FINITE`.
    #[inline(never)]
    #[allow(clippy::too_many_arguments)] // the step's place, length and signals
    fn settle<const P: bool, const G: bool, T: Terms, S: Signals>(
        &mut self,
        terms: &T,
        c: &LaneCoefficients,
        signals: &S,
        i: u64,
        h: f64,
        column: Option<usize>,
    ) {
        let grid = &self.setup.grid;
        let (t0, t1) = (grid.time(i - 1), grid.time(i));
        let angle = self.setup.angle;
        for l in 0..LANES {
            let (xn, vn) = (self.xn[l], self.vn[l]);
            if xn.abs() <= angle && vn.abs() <= f64::MAX {
                self.x[l] = xn;
                self.v[l] = vn;
                continue;
            }
            if self.live[l] {
                self.live[l] = false;
                self.n_live -= 1;
                let finite = xn.is_finite() && vn.is_finite();
                let out = &mut self.out;
                out.status[l] = if finite {
                    CAPSIZED
                } else if left_the_table::<P, G, T, S>(
                    terms, c, signals, l, self.x[l], self.v[l], h,
                ) {
                    OUT_OF_RANGE
                } else {
                    NON_FINITE
                };
                out.t_capsize[l] = if finite {
                    crossing_time(t0, self.x[l], t1, xn, angle)
                } else {
                    f64::NAN
                };
                out.max_abs_x[l] = if finite {
                    self.max_abs[l].max(xn.abs())
                } else {
                    self.max_abs[l]
                };
                (out.x_end[l], out.v_end[l]) = if finite {
                    (xn, vn)
                } else {
                    (self.x[l], self.v[l])
                };
                self.write_stop_row(l, i, column, finite.then_some((xn, vn)));
            }
            // parked: harmless work until the tile ends
            self.x[l] = 0.0;
            self.v[l] = 0.0;
        }
    }

    /// A stopped lane's kept row: what was kept so far, the capsize state where it falls on a
    /// kept point, NaN after the stop.
    fn write_stop_row(
        &mut self,
        l: usize,
        i: u64,
        column: Option<usize>,
        last: Option<(f64, f64)>,
    ) {
        let m = self.setup.kept_points;
        let keep_every = self.setup.keep_every;
        let Some((kx, kv)) = self.out.kept.as_mut() else {
            return;
        };
        self.buffer.flush_lane(l, kx, kv, m);
        let row = l * m;
        let first_nan = match (column, last) {
            (Some(col), Some((xn, vn))) => {
                kx[row + col] = xn;
                kv[row + col] = vn;
                col + 1
            }
            (Some(col), None) => col,
            (None, _) => (i / keep_every) as usize + 1,
        };
        kx[row + first_nan..row + m].fill(f64::NAN);
        kv[row + first_nan..row + m].fill(f64::NAN);
    }

    /// Copies the new states over the old (no lane stopped).
    #[inline(always)]
    fn accept(&mut self) {
        self.x = self.xn;
        self.v = self.vn;
    }

    /// The flush rule of [`crate::step::FLUSH_BELOW`], after step i.
    #[inline(always)]
    fn flush_tiny(&mut self, i: u64) {
        if i.is_multiple_of(FLUSH_EVERY) {
            for l in 0..LANES {
                self.x[l] = flush(self.x[l]);
                self.v[l] = flush(self.v[l]);
            }
        }
    }

    /// The kept column of step i, if it is kept: every keep_every-th step, and the last.
    #[inline(always)]
    fn kept_column(&self, i: u64) -> Option<usize> {
        let setup = self.setup;
        if setup.kept_points == 0 {
            None
        } else if i.is_multiple_of(setup.keep_every) {
            Some((i / setup.keep_every) as usize)
        } else if i == setup.grid.steps {
            Some(setup.kept_points - 1)
        } else {
            None
        }
    }

    /// Buffers the state of every lane as kept column `column`, writing out full buffers.
    #[inline(always)]
    fn keep(&mut self, column: usize) {
        let m = self.setup.kept_points;
        let Some((kx, kv)) = self.out.kept.as_mut() else {
            return;
        };
        debug_assert_eq!(column, self.buffer.start + self.buffer.count);
        let k = self.buffer.count;
        for l in 0..self.len {
            self.buffer.x[l][k] = self.x[l];
            self.buffer.v[l][k] = self.v[l];
        }
        self.buffer.count += 1;
        if self.buffer.count == KEPT_BUFFER {
            for l in (0..self.len).filter(|&l| self.live[l]) {
                self.buffer.flush_lane(l, kx, kv, m);
            }
            self.buffer.start += KEPT_BUFFER;
            self.buffer.count = 0;
        }
    }

    /// Writes the lanes that reached `t_end`.
    fn finish(mut self) {
        for l in 0..self.len {
            if self.live[l] {
                if let Some((kx, kv)) = self.out.kept.as_mut() {
                    self.buffer.flush_lane(l, kx, kv, self.setup.kept_points);
                }
                self.out.status[l] = COMPLETED;
                self.out.t_capsize[l] = f64::NAN;
                self.out.max_abs_x[l] = self.max_abs[l].max(self.x[l].abs());
                self.out.x_end[l] = self.x[l];
                self.out.v_end[l] = self.v[l];
            }
        }
    }
}

/// One RK4 step of every lane from `(x, v)`, one stage at a time over all lanes: each stage is
/// a few simple loops that vectorise, and a table is read through the cubics its lanes keep
/// (`work.pieces`: most stages look nothing up); every lane computes what [`step`] computes.
/// The new states go to `(xn, vn)`.
#[inline(always)]
pub(super) fn step_by_stages<const P: bool, const G: bool, T: Terms, S: Signals>(
    terms: &T,
    work: &mut StageWork<T::Pieces>,
    c: &LaneCoefficients,
    signals: &S,
    h: f64,
    (x, v): (&[f64; LANES], &[f64; LANES]),
    (xn, vn): (&mut [f64; LANES], &mut [f64; LANES]),
) {
    let half = 0.5 * h;
    let k = &mut work.stages;
    let pieces = &mut work.pieces;
    k.sx = *x;
    k.sv = *v;
    for (stage, (signal, a)) in [(0, half), (1, half), (1, h)].into_iter().enumerate() {
        k.restoring_at::<P, T, S>(terms, pieces, c, signals, signal);
        for l in 0..LANES {
            let kv = acceleration::<P, G, S>(c, signals, l, signal, k.sv[l], k.r[l]).0;
            k.x[stage][l] = k.sv[l];
            k.v[stage][l] = kv;
            (k.sx[l], k.sv[l]) = stage_state(x[l], v[l], a, k.sv[l], kv);
        }
    }
    k.restoring_at::<P, T, S>(terms, pieces, c, signals, 2);
    for l in 0..LANES {
        let k4v = acceleration::<P, G, S>(c, signals, l, 2, k.sv[l], k.r[l]).0;
        xn[l] = combine(x[l], h, k.x[0][l], k.x[1][l], k.x[2][l], k.sv[l]);
        vn[l] = combine(v[l], h, k.v[0][l], k.v[1][l], k.v[2][l], k4v);
    }
}

/// What the stagewise step keeps for a tile: the table pieces of its lanes and its stages.
pub(super) struct StageWork<P> {
    pieces: P,
    stages: Stages,
}

impl<P: Default> Default for StageWork<P> {
    fn default() -> Self {
        Self {
            pieces: P::default(),
            stages: Stages::new(),
        }
    }
}

/// The stagewise step's slopes k1..k3 of every lane (x and v), each array on a cache line.
#[repr(C, align(64))]
struct Stages {
    x: [[f64; LANES]; 3],
    v: [[f64; LANES]; 3],
    /// The state a stage is evaluated at.
    sx: [f64; LANES],
    sv: [f64; LANES],
    /// The parametric value q and the restoring moment R there.
    q: [f64; LANES],
    r: [f64; LANES],
}

impl Stages {
    fn new() -> Self {
        Self {
            x: [[0.0; LANES]; 3],
            v: [[0.0; LANES]; 3],
            sx: [0.0; LANES],
            sv: [0.0; LANES],
            q: [0.0; LANES],
            r: [0.0; LANES],
        }
    }

    /// R at stage `signal` of every lane at the angles `sx`, into `r`.
    #[inline(always)]
    fn restoring_at<const P: bool, T: Terms, S: Signals>(
        &mut self,
        terms: &T,
        pieces: &mut T::Pieces,
        c: &LaneCoefficients,
        signals: &S,
        signal: usize,
    ) {
        if T::PARAMETRIC {
            for l in 0..LANES {
                self.q[l] = parametric_value::<P, T, S>(c, signals, l, signal);
            }
        }
        terms.restoring_all::<P>(c, pieces, &self.sx, &self.q, &mut self.r);
    }
}

/// Signal buffers a chunk reuses for all its tiles.
pub struct Scratch {
    forcing: Box<[[[f64; LANES]; 3]; BLOCK]>,
    parametric: Box<[[[f64; LANES]; 3]; BLOCK]>,
}

impl Default for Scratch {
    fn default() -> Self {
        Self {
            forcing: Box::new([[[0.0; LANES]; 3]; BLOCK]),
            parametric: Box::new([[[0.0; LANES]; 3]; BLOCK]),
        }
    }
}

/// Integrates one tile from its initial state to `t_end` or to each lane's stop, and writes its
/// outputs. `LANE_SIGNALS`: the tile reads per-lane signal rows (some lane has a signal of its
/// own), else shared scalars.
#[inline(always)]
pub fn run_tile<const P: bool, const G: bool, T: Terms, const LANE_SIGNALS: bool>(
    setup: &Setup<'_>,
    terms: &T,
    inputs: TileInputs,
    out: TileOut<'_>,
    stop: &AtomicBool,
    scratch: &mut Scratch,
) -> Result<()> {
    let grid = setup.grid;
    let c = &inputs.coefficients;
    let mut tile = Tile::new(setup, &inputs, out);
    let mut work = StageWork::<T::Pieces>::default();
    let mut forcing = SharedReader::new(setup.forcing, grid.dt);
    let mut parametric = SharedReader::new(setup.parametric, grid.dt);
    let mut lane_forcing = inputs.forcing_cosines.map_or_else(
        || LaneSignal::Shared(Box::new(SharedReader::new(setup.forcing, grid.dt))),
        LaneSignal::Cosines,
    );
    let mut lane_parametric = inputs.parametric_cosines.map_or_else(
        || LaneSignal::Shared(Box::new(SharedReader::new(setup.parametric, grid.dt))),
        LaneSignal::Cosines,
    );
    if tile.n_live == 0 {
        return Ok(());
    }
    let mut first = 1;
    while first <= grid.steps {
        let count = BLOCK.min((grid.steps - first + 1) as usize);
        if LANE_SIGNALS {
            lane_forcing.fill(&grid, first, &mut scratch.forcing[..count]);
            lane_parametric.fill(&grid, first, &mut scratch.parametric[..count]);
        }
        let shared = if LANE_SIGNALS {
            None
        } else {
            Some((
                forcing.block(&grid, first, count),
                parametric.block(&grid, first, count),
            ))
        };
        for k in 0..count {
            let i = first + k as u64;
            if i.is_multiple_of(STOP_EVERY) && stop.load(Ordering::Relaxed) {
                return Err(RollError::Interrupted);
            }
            let signals = match shared {
                Some((f, p)) => StepSignals::Shared(Shared {
                    forcing: f[k],
                    parametric: p[k],
                }),
                None => StepSignals::Lanes(PerLane {
                    forcing: &scratch.forcing[k],
                    parametric: &scratch.parametric[k],
                }),
            };
            let running = match &signals {
                StepSignals::Shared(s) => {
                    one_step::<P, G, T, _>(&mut tile, terms, &mut work, c, s, i)
                }
                StepSignals::Lanes(s) => {
                    one_step::<P, G, T, _>(&mut tile, terms, &mut work, c, s, i)
                }
            };
            if !running {
                return Ok(());
            }
        }
        first += count as u64;
    }
    tile.finish();
    Ok(())
}

/// Step i of a tile: advance, settle or accept, flush, keep. False when every lane has stopped.
#[inline(always)]
fn one_step<const P: bool, const G: bool, T: Terms, S: Signals>(
    tile: &mut Tile<'_, '_>,
    terms: &T,
    work: &mut StageWork<T::Pieces>,
    c: &LaneCoefficients,
    signals: &S,
    i: u64,
) -> bool {
    let h = tile.setup.grid.step_length(i);
    let events = tile.advance::<P, G, T, S>(terms, work, c, signals, h);
    let column = tile.kept_column(i);
    if events {
        tile.settle::<P, G, T, S>(terms, c, signals, i, h, column);
        if tile.n_live == 0 {
            return false;
        }
    } else {
        tile.accept();
    }
    tile.flush_tiny(i);
    if let Some(column) = column {
        tile.keep(column);
    }
    true
}
