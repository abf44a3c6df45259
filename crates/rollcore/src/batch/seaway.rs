//! Sweeps in a seaway: every trajectory meets its own realisation of the sea.
//!
//! ```text
//! x_j'' + D(x_j') + R(x_j) = F_j(t),   F_j the realisation of index first_index + j
//! roll_rms_j = √(mean of x_j(t_i)² over the accepted states with t_i >= warmup), velocity alike
//! ```
//!
//! The tiles are those of [`super::kernel`], with the stage values of the wave moment read per
//! lane from a [`SeawayLanes`] block of eight steps at a time; each lane evaluates the
//! expressions of the free kernel with its own F, so a trajectory's results depend on its index
//! and the seaway alone (not on its lane, tile, chunk, thread, block, dask task or kernel copy).
//! Memory per tile is the realisations' state (a few hundred KiB for 100 components), whatever
//! the number of trajectories: nothing is kept per trajectory beyond its summaries. The
//! restoring is the model's polynomial or its GZ table (a lane that steps beyond the table's
//! last angle stops `OUT_OF_RANGE`, as in `simulate`).

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;

use super::kernel::{StageWork, TileOut, step_by_stages};
use super::{
    CAPSIZED, COMPLETED, Isa, LANES, NON_FINITE, OUT_OF_RANGE, Param, Role, SweepInputs,
    SweepOptions, SweepOutputs, plan, thread_count,
};
use crate::error::{PyFloat, Result, RollError};
use crate::model::gz::GzView;
use crate::model::{RestoringCurve, RollModel};
use crate::rk4::{Status, TimeGrid, crossing_time, initial_stop};
use crate::seaway::Seaway;
use crate::seaway::interpolation::Plan;
use crate::seaway::lanes::SeawayLanes;
use crate::step::{
    FLUSH_EVERY, LaneCoefficients, LanePolynomial, PerLane, Still, Table, Terms, Unwatched, flush,
    left_the_table, step,
};

/// Steps whose wave moments are filled at once.
const BLOCK: usize = 8;
/// How often (in steps) a tile asks whether the sweep was stopped.
const STOP_EVERY: u64 = 256;

/// The seaway of a sweep: its realisations, how they are evaluated, the index of the first
/// trajectory, and the warm-up left out of the rms.
#[derive(Debug, Clone, Copy)]
pub struct SeawayRun<'a> {
    pub sea: &'a Seaway,
    pub plan: &'a Plan,
    pub first_index: u64,
    /// Seconds at the start left out of `roll_rms` and `velocity_rms`.
    pub warmup: f64,
}

/// The per-trajectory rms outputs of a seaway sweep.
pub struct RmsOutputs<'a> {
    pub roll_rms: &'a mut [f64],
    pub velocity_rms: &'a mut [f64],
}

/// What every tile shares.
struct Setup<'a> {
    grid: TimeGrid,
    steps: u64,
    angle: f64,
    keep_every: u64,
    kept_points: usize,
    run: SeawayRun<'a>,
    /// The first step whose end state counts in the rms (0: the initial state too).
    first_counted: u64,
    /// The model's GZ table, when its restoring is one.
    table: Option<GzView<'a>>,
}

/// Checks what a seaway adds to a sweep: no forcing of the model's own, no per-trajectory wave
/// amplitude, a warm-up inside the run.
pub fn check(
    model: &RollModel,
    inputs: &SweepInputs<'_>,
    options: &SweepOptions,
    run: &SeawayRun<'_>,
) -> Result<()> {
    if !model.forcing.is_empty() {
        return Err(RollError::InvalidArgument {
            name: "model.forcing",
            value: format!("{} wave components", model.forcing.len()),
            requirement: "must be None in a seaway: the seaway is the wave moment",
        });
    }
    if model.parametric.is_some() {
        return Err(RollError::InvalidArgument {
            name: "model.parametric",
            value: "a parametric term".into(),
            requirement: "must be None in a seaway sweep (a restoring that varies with the \
                          waves of a seaway is not modelled yet)",
        });
    }
    if let Some((p, _)) = inputs
        .params
        .iter()
        .find(|(p, _)| p.role() != Role::Coefficient)
    {
        return Err(RollError::InvalidArgument {
            name: p.argument(),
            value: "given".into(),
            requirement: "cannot vary in a seaway (its realisations are the wave moment)",
        });
    }
    if inputs.params.iter().any(|(c, _)| *c == Param::Amplitude) {
        return Err(RollError::InvalidArgument {
            name: "params['amplitude']",
            value: "given".into(),
            requirement: "cannot vary in a seaway (scale the spectrum instead)",
        });
    }
    if !(run.warmup.is_finite()
        && run.warmup >= 0.0
        && run.warmup < options.t_end.max(f64::MIN_POSITIVE))
    {
        return Err(RollError::InvalidArgument {
            name: "warmup",
            value: PyFloat(run.warmup).to_string(),
            requirement: "must be finite, >= 0 and below t_end (s)",
        });
    }
    Ok(())
}

/// The first step index i with `t_i >= warmup`.
fn first_counted(grid: &TimeGrid, warmup: f64) -> u64 {
    if warmup <= 0.0 {
        return 0;
    }
    let mut i = (warmup / grid.dt).ceil().max(0.0) as u64;
    while i > 0 && grid.time(i - 1) >= warmup {
        i -= 1;
    }
    while i < grid.steps && grid.time(i) < warmup {
        i += 1;
    }
    i
}

/// Runs a sweep in a seaway into `outputs` and `rms` (sized by [`plan`]).
pub fn sweep_into(
    model: &RollModel,
    inputs: &SweepInputs<'_>,
    options: &SweepOptions,
    run: &SeawayRun<'_>,
    outputs: SweepOutputs<'_>,
    rms: RmsOutputs<'_>,
    interrupted: &dyn Fn() -> bool,
) -> Result<()> {
    let checked = plan(model, inputs, options)?;
    check(model, inputs, options, run)?;
    let n = checked.n;
    if rms.roll_rms.len() != n || rms.velocity_rms.len() != n {
        return Err(RollError::InvalidArgument {
            name: "outputs",
            value: format!("for {n} trajectories"),
            requirement: "rms slices must have one value per trajectory",
        });
    }
    if n == 0 {
        return Ok(());
    }
    let grid = checked.grid;
    let setup = Setup {
        grid,
        steps: grid.steps,
        angle: options.capsize_angle.unwrap_or(f64::MAX),
        keep_every: options.keep_every.unwrap_or(1),
        kept_points: checked.kept_points,
        run: *run,
        first_counted: first_counted(&grid, run.warmup),
        table: match &model.restoring {
            RestoringCurve::Table(table) => Some(table.view()),
            RestoringCurve::Polynomial(_) => None,
        },
    };
    let tile = tile_fn(
        checked.isa,
        checked.shape.per_lane,
        checked.shape.general,
        setup.table.is_some(),
    );
    let chunks = super::split(inputs, outputs, options.chunk_size, checked.kept_points);
    let mut rms_chunks = Vec::with_capacity(chunks.len());
    let (mut roll, mut velocity) = (rms.roll_rms, rms.velocity_rms);
    for chunk in &chunks {
        let len = chunk.x0.len();
        let (r, rest) = std::mem::take(&mut roll).split_at_mut(len);
        let (v, rest_v) = std::mem::take(&mut velocity).split_at_mut(len);
        (roll, velocity) = (rest, rest_v);
        rms_chunks.push(RmsOutputs {
            roll_rms: r,
            velocity_rms: v,
        });
    }
    let stop = AtomicBool::new(false);
    let threads = options.threads.map(|k| thread_count(k, chunks.len()));
    let work = || {
        let mut starts = Vec::with_capacity(chunks.len());
        let mut start = 0;
        for chunk in &chunks {
            starts.push(start);
            start += chunk.x0.len();
        }
        chunks
            .into_par_iter()
            .zip(rms_chunks)
            .zip(starts)
            .try_for_each(|((chunk, rms), start)| {
                run_chunk(model, &setup, tile, chunk, rms, start, &stop)
            })
    };
    super::run_interruptible(threads, &stop, interrupted, work)
}

/// One chunk, tile by tile; padding lanes repeat the tile's first trajectory.
fn run_chunk(
    model: &RollModel,
    setup: &Setup<'_>,
    tile: TileFn,
    chunk: super::Chunk<'_>,
    rms: RmsOutputs<'_>,
    chunk_start: usize,
    stop: &AtomicBool,
) -> Result<()> {
    // the realisations carry their amplitudes: the forcing's scale is 1, exactly
    let mut base = LaneCoefficients::of(model);
    base.forcing = [1.0; LANES];
    let m = setup.kept_points;
    let super::Chunk {
        x0,
        v0,
        params,
        mut out,
    } = chunk;
    let RmsOutputs {
        roll_rms,
        velocity_rms,
    } = rms;
    let n = x0.len();
    let mut start = 0;
    while start < n {
        let len = LANES.min(n - start);
        let range = start..start + len;
        let mut coefficients = base;
        for (c, values) in &params {
            if let Some(lanes) = c.lanes(&mut coefficients) {
                lanes.fill(values[start]);
                lanes[..len].copy_from_slice(&values[range.clone()]);
            }
        }
        let mut x = [x0[start]; LANES];
        let mut v = [v0[start]; LANES];
        x[..len].copy_from_slice(&x0[range.clone()]);
        v[..len].copy_from_slice(&v0[range.clone()]);
        let first_index = setup.run.first_index + (chunk_start + start) as u64;
        let tile_out = TileOut {
            max_abs_x: &mut out.max_abs_x[range.clone()],
            t_capsize: &mut out.t_capsize[range.clone()],
            x_end: &mut out.x_end[range.clone()],
            v_end: &mut out.v_end[range.clone()],
            status: &mut out.status[range.clone()],
            kept: out.kept.as_mut().map(|(kx, kv)| {
                (
                    &mut kx[start * m..(start + len) * m],
                    &mut kv[start * m..(start + len) * m],
                )
            }),
        };
        let tile_rms = RmsOutputs {
            roll_rms: &mut roll_rms[range.clone()],
            velocity_rms: &mut velocity_rms[range.clone()],
        };
        // SAFETY: `plan` accepted this isa only if the processor runs it.
        unsafe {
            tile(
                setup,
                &coefficients,
                x,
                v,
                len,
                first_index,
                tile_out,
                tile_rms,
                stop,
            )?;
        }
        start += len;
    }
    Ok(())
}

/// The signals of one step: the lanes' own stage values of F, with a scale of 1 (so the bits
/// of F itself), and no parametric term.
#[inline(always)]
fn lane_signals(f: &[[f64; LANES]; 3]) -> PerLane<'_> {
    PerLane {
        forcing: f,
        parametric: &ZERO,
    }
}

/// The parametric signal of a seaway sweep (there is none).
static ZERO: [[f64; LANES]; 3] = [[0.0; LANES]; 3];

/// A tile's running state.
struct Lanes {
    x: [f64; LANES],
    v: [f64; LANES],
    max_abs: [f64; LANES],
    live: [bool; LANES],
    n_live: usize,
    sum_x2: [f64; LANES],
    sum_v2: [f64; LANES],
}

/// Integrates one tile in its realisations, writing its outputs and rms.
#[inline(always)]
// the free kernel's tile loop with per-lane forcing and the rms sums: one straight loop, as there
#[allow(clippy::too_many_arguments, clippy::too_many_lines)]
fn run_tile<const PER_LANE: bool, const GENERAL: bool, T: Terms>(
    terms: &T,
    setup: &Setup<'_>,
    c: &LaneCoefficients,
    x0: [f64; LANES],
    v0: [f64; LANES],
    len: usize,
    first_index: u64,
    mut out: TileOut<'_>,
    rms: RmsOutputs<'_>,
    stop: &AtomicBool,
) -> Result<()> {
    let mut sea = SeawayLanes::new(setup.run.sea, setup.run.plan, first_index, len);
    let RmsOutputs {
        roll_rms,
        velocity_rms,
    } = rms;
    let grid = &setup.grid;
    let m = setup.kept_points;
    let angle = setup.angle;
    let mut s = Lanes {
        x: x0,
        v: v0,
        max_abs: x0.map(f64::abs),
        live: std::array::from_fn(|l| l < len),
        n_live: len,
        sum_x2: [0.0; LANES],
        sum_v2: [0.0; LANES],
    };
    if setup.first_counted == 0 {
        for l in 0..LANES {
            s.sum_x2[l] = s.x[l] * s.x[l];
            s.sum_v2[l] = s.v[l] * s.v[l];
        }
    }
    if let Some((kx, kv)) = out.kept.as_mut() {
        for l in 0..len {
            kx[l * m] = s.x[l];
            kv[l * m] = s.v[l];
        }
    }
    stop_at_start(&mut s, len, setup, &mut out, roll_rms, velocity_rms);
    let mut block = [[[0.0f64; LANES]; 3]; BLOCK];
    let (mut xn_all, mut vn_all) = ([0.0f64; LANES], [0.0f64; LANES]);
    // a table's lanes step stage by stage, through the cubics they keep (see `kernel`)
    let mut work = StageWork::<T::Pieces>::default();
    let mut first = 1;
    'steps: while first <= setup.steps {
        let count = BLOCK.min((setup.steps - first + 1) as usize);
        sea.fill(grid, first, &mut block[..count]);
        for (k, f) in block[..count].iter().enumerate() {
            let i = first + k as u64;
            if i.is_multiple_of(STOP_EVERY) && stop.load(Ordering::Relaxed) {
                return Err(RollError::Interrupted);
            }
            let t0 = grid.time(i - 1);
            let h = grid.step_length(i);
            let mut events = false;
            let signals = lane_signals(f);
            if T::STAGEWISE {
                let (x, v) = (&s.x, &s.v);
                step_by_stages::<PER_LANE, GENERAL, T, _>(
                    terms,
                    &mut work,
                    c,
                    &signals,
                    h,
                    (x, v),
                    (&mut xn_all, &mut vn_all),
                );
            }
            for l in 0..LANES {
                let (xn, vn) = if T::STAGEWISE {
                    (xn_all[l], vn_all[l])
                } else {
                    step::<PER_LANE, GENERAL, T, _, _>(
                        terms,
                        c,
                        &signals,
                        l,
                        s.x[l],
                        s.v[l],
                        h,
                        &mut Unwatched,
                    )
                };
                let a = s.x[l].abs();
                s.max_abs[l] = if a > s.max_abs[l] { a } else { s.max_abs[l] };
                let test = vn.mul_add(0.0, xn.abs());
                let ok = test <= angle; // false for NaN
                events |= !ok;
                xn_all[l] = xn;
                vn_all[l] = vn;
            }
            let column = kept_column(setup, i);
            if events {
                let t1 = grid.time(i);
                for l in 0..LANES {
                    let (xn, vn) = (xn_all[l], vn_all[l]);
                    if xn.abs() <= angle && vn.abs() <= f64::MAX {
                        s.x[l] = xn;
                        s.v[l] = vn;
                        continue;
                    }
                    if s.live[l] {
                        s.live[l] = false;
                        s.n_live -= 1;
                        // the sums so far, over the accepted states 0..i − 1: after the stop the
                        // lane is parked and driven on from the origin, and its sums mean nothing
                        (roll_rms[l], velocity_rms[l]) =
                            root_means(&s, l, i - 1, setup.first_counted);
                        let finite = xn.is_finite() && vn.is_finite();
                        out.status[l] = if finite {
                            CAPSIZED
                        } else if left_the_table::<PER_LANE, GENERAL, T, _>(
                            terms, c, &signals, l, s.x[l], s.v[l], h,
                        ) {
                            OUT_OF_RANGE
                        } else {
                            NON_FINITE
                        };
                        out.t_capsize[l] = if finite {
                            crossing_time(t0, s.x[l], t1, xn, angle)
                        } else {
                            f64::NAN
                        };
                        out.max_abs_x[l] = if finite {
                            s.max_abs[l].max(xn.abs())
                        } else {
                            s.max_abs[l]
                        };
                        (out.x_end[l], out.v_end[l]) =
                            if finite { (xn, vn) } else { (s.x[l], s.v[l]) };
                        if let Some((kx, kv)) = out.kept.as_mut() {
                            let row = l * m;
                            let first_nan = match column {
                                Some(col) if finite => {
                                    kx[row + col] = xn;
                                    kv[row + col] = vn;
                                    col + 1
                                }
                                Some(col) => col,
                                None => (i / setup.keep_every) as usize + 1,
                            };
                            kx[row + first_nan..row + m].fill(f64::NAN);
                            kv[row + first_nan..row + m].fill(f64::NAN);
                        }
                    }
                    s.x[l] = 0.0;
                    s.v[l] = 0.0;
                }
            } else {
                s.x = xn_all;
                s.v = vn_all;
            }
            // the flush rule of `crate::step`, as `simulate` applies it
            if i.is_multiple_of(FLUSH_EVERY) {
                for l in 0..LANES {
                    s.x[l] = flush(s.x[l]);
                    s.v[l] = flush(s.v[l]);
                }
            }
            if i >= setup.first_counted {
                for l in 0..LANES {
                    s.sum_x2[l] = s.x[l].mul_add(s.x[l], s.sum_x2[l]);
                    s.sum_v2[l] = s.v[l].mul_add(s.v[l], s.sum_v2[l]);
                }
            }
            if let (Some(col), Some((kx, kv))) = (column, out.kept.as_mut()) {
                for l in (0..len).filter(|&l| s.live[l]) {
                    kx[l * m + col] = s.x[l];
                    kv[l * m + col] = s.v[l];
                }
            }
            if s.n_live == 0 {
                break 'steps;
            }
        }
        first += count as u64;
    }
    for l in 0..len {
        if s.live[l] {
            out.status[l] = COMPLETED;
            out.t_capsize[l] = f64::NAN;
            out.max_abs_x[l] = s.max_abs[l].max(s.x[l].abs());
            out.x_end[l] = s.x[l];
            out.v_end[l] = s.v[l];
            (roll_rms[l], velocity_rms[l]) = root_means(&s, l, setup.steps, setup.first_counted);
        }
    }
    Ok(())
}

/// Lanes whose initial state is beyond the capsize angle or the table stop at t = 0, as in
/// `simulate`
/// ([`initial_stop`]); their rms is that of the initial state (when it counts).
fn stop_at_start(
    s: &mut Lanes,
    len: usize,
    setup: &Setup<'_>,
    out: &mut TileOut<'_>,
    roll_rms: &mut [f64],
    velocity_rms: &mut [f64],
) {
    let m = setup.kept_points;
    let limit = setup.table.map_or(f64::INFINITY, |table| table.max_angle());
    for l in 0..len {
        let Some(stop) = initial_stop(s.x[l], setup.angle, limit) else {
            continue;
        };
        s.live[l] = false;
        s.n_live -= 1;
        let capsized = matches!(stop, Status::Capsized { .. });
        out.status[l] = if capsized { CAPSIZED } else { OUT_OF_RANGE };
        out.t_capsize[l] = if capsized { 0.0 } else { f64::NAN };
        out.max_abs_x[l] = s.x[l].abs();
        (out.x_end[l], out.v_end[l]) = (s.x[l], s.v[l]);
        (roll_rms[l], velocity_rms[l]) = root_means(s, l, 0, setup.first_counted);
        if let Some((kx, kv)) = out.kept.as_mut() {
            kx[l * m + 1..(l + 1) * m].fill(f64::NAN);
            kv[l * m + 1..(l + 1) * m].fill(f64::NAN);
        }
        s.x[l] = 0.0;
        s.v[l] = 0.0;
    }
}

/// The rms of lane l's x and v over the accepted states `first..=last` (NaN when none is).
fn root_means(s: &Lanes, l: usize, last: u64, first: u64) -> (f64, f64) {
    let counted = (last + 1).saturating_sub(first);
    let mean = |sum: f64| {
        if counted == 0 {
            f64::NAN
        } else {
            (sum / counted as f64).sqrt()
        }
    };
    (mean(s.sum_x2[l]), mean(s.sum_v2[l]))
}

/// The kept column of step i: every keep_every-th step, and the last.
#[inline(always)]
fn kept_column(setup: &Setup<'_>, i: u64) -> Option<usize> {
    if setup.kept_points == 0 {
        None
    } else if i.is_multiple_of(setup.keep_every) {
        Some((i / setup.keep_every) as usize)
    } else if i == setup.steps {
        Some(setup.kept_points - 1)
    } else {
        None
    }
}

/// A compiled copy of the seaway tile kernel. Unsafe to call unless its instruction set is
/// available.
type TileFn = unsafe fn(
    &Setup<'_>,
    &LaneCoefficients,
    [f64; LANES],
    [f64; LANES],
    usize,
    u64,
    TileOut<'_>,
    RmsOutputs<'_>,
    &AtomicBool,
) -> Result<()>;

macro_rules! seaway_copy {
    ($(#[$attr:meta])* $name:ident) => {
        $(#[$attr])*
        #[allow(clippy::too_many_arguments)]
        unsafe fn $name<const P: bool, const G: bool, const TABLE: bool>(
            setup: &Setup<'_>,
            c: &LaneCoefficients,
            x: [f64; LANES],
            v: [f64; LANES],
            len: usize,
            first_index: u64,
            out: TileOut<'_>,
            rms: RmsOutputs<'_>,
            stop: &AtomicBool,
        ) -> Result<()> {
            debug_assert_eq!(TABLE, setup.table.is_some(), "a copy for another restoring");
            match setup.table {
                Some(table) if TABLE => {
                    let terms = Still(Table(table));
                    run_tile::<P, G, _>(&terms, setup, c, x, v, len, first_index, out, rms, stop)
                }
                _ => {
                    let terms = Still(LanePolynomial);
                    run_tile::<P, G, _>(&terms, setup, c, x, v, len, first_index, out, rms, stop)
                }
            }
        }
    };
}

seaway_copy!(
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    tile_avx512
);
seaway_copy!(
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    tile_avx2
);
seaway_copy!(
    #[cfg(target_arch = "aarch64")]
    #[target_feature(enable = "neon")]
    tile_neon
);
seaway_copy!(tile_baseline);

fn pick<const P: bool, const G: bool, const TABLE: bool>(isa: Isa) -> TileFn {
    match isa {
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => tile_avx512::<P, G, TABLE>,
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2Fma => tile_avx2::<P, G, TABLE>,
        #[cfg(target_arch = "aarch64")]
        Isa::Neon => tile_neon::<P, G, TABLE>,
        _ => tile_baseline::<P, G, TABLE>,
    }
}

/// The copy for the model's shape: coefficients per lane, the general damping, a GZ table.
fn tile_fn(isa: Isa, per_lane: bool, general: bool, table: bool) -> TileFn {
    match (per_lane, general, table) {
        (false, false, false) => pick::<false, false, false>(isa),
        (false, true, false) => pick::<false, true, false>(isa),
        (true, false, false) => pick::<true, false, false>(isa),
        (true, true, false) => pick::<true, true, false>(isa),
        (false, false, true) => pick::<false, false, true>(isa),
        (false, true, true) => pick::<false, true, true>(isa),
        (true, false, true) => pick::<true, false, true>(isa),
        (true, true, true) => pick::<true, true, true>(isa),
    }
}
