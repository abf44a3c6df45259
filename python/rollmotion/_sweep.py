"""Monte-Carlo sweeps: RK4 over many initial states (and uncertain coefficients) at once.

.. math:: x_j'' + D_j(x_j') + R_j(x_j, t) = F_j(t), \\quad x_j(0) = x0_j,\\ x_j'(0) = v0_j

The Rust kernel (``rollcore::batch``) integrates tiles of 64 trajectories side by side with
fused multiply-adds, on every core, with the interpreter released; each trajectory is bit for
bit what :func:`rollmotion.simulate` computes from the same state, so results do not depend on
the number of threads, the chunk size, or whether the sweep runs here or on a dask cluster.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _rollcore
from ._validation import dask_client, float_array, path_like, positive_int, real_number, shown
from .errors import InvalidArgumentError, OutputTooLargeError, RangeWarning, RollMotionWarning
from .models import RollModel
from .simulate import DEFAULT_MAX_BYTES, core_output

if TYPE_CHECKING:
    from .waves import Seaway

__all__ = ["SWEEP_PARAMS", "SweepResult", "sweep", "sweep_isas"]

#: Values that may take one value per trajectory in ``params``: d1, d2, d3, s2, c1, c3, c5
#: (polynomial restoring), amplitude, frequency, phase (a single wave component),
#: parametric_amplitude, parametric_frequency, parametric_phase (a parametric term).
SWEEP_PARAMS: tuple[str, ...] = tuple(_rollcore.SWEEP_PARAMS)

#: Status codes in :attr:`SweepResult.status`.
COMPLETED: int = _rollcore.COMPLETED
CAPSIZED: int = _rollcore.CAPSIZED
NON_FINITE: int = _rollcore.NON_FINITE
OUT_OF_RANGE: int = _rollcore.OUT_OF_RANGE

#: Trajectories per parallel task by default.
DEFAULT_CHUNK_SIZE: int = _rollcore.DEFAULT_CHUNK_SIZE

FloatArray = NDArray[np.float64]
_SUMMARIES = ("max_abs_x", "t_capsize", "x_end", "v_end", "status")
# per trajectory too, in a seaway
_SEA_SUMMARIES = ("roll_rms", "velocity_rms")
# one block of a split sweep: about 0.2 s of work at 1e9 trajectory-steps/s
_BLOCK_STEPS = 2e8


def sweep_isas() -> list[str]:
    """The kernel copies this processor runs, fastest first (the first is used)."""
    return list(_rollcore.available_isas())


@dataclass(frozen=True, eq=False)
class SweepResult:
    """Per-trajectory outcome of :func:`sweep`.

    Attributes
    ----------
    max_abs_x : ndarray (n,)
        max |x| over the step ends of the run (up to the stop); the peak between two step
        ends exceeds theirs by at most dt²·max|x''|/8.
    t_capsize : ndarray (n,)
        When |x| passed ``capsize_angle`` (interpolated within the step); NaN where the ship
        stayed up.
    x_end, v_end : ndarray (n,)
        The final state: at t_end, just past the capsize angle, or the last finite state.
    status : ndarray (n,) of uint8
        0 completed, 1 capsized, 2 the state stopped being finite (see :attr:`non_finite`),
        3 a step left the range of a GZ table (see :attr:`out_of_range`).
    t, x, v : ndarray or None
        With ``keep_every``: kept times (m,) and states (n, m), NaN after a trajectory stopped.
    isa : str
        The copy of the kernel that ran ("avx512", "avx2", ...; see :func:`sweep_isas`); for
        a sweep split over machines whose copies differ, each once ("avx512, avx2"), those of
        stored blocks included (empty for blocks stored before rollmotion recorded it).
    model : RollModel or None
        The model swept.
    roll_rms, velocity_rms : ndarray (n,) or None
        In a seaway (``sea=``): the rms of x (rad) and of x' (rad/s) over the accepted states at
        the step times t >= the seaway's ``warmup``, up to the stop; NaN where none is.
    t_end, capsize_angle : float or None
        The exposure (s) and the capsize angle (rad) of the run.
    sea : rollmotion.waves.Seaway or None
        The seaway, when the sweep ran in one.
    """

    max_abs_x: FloatArray
    t_capsize: FloatArray
    x_end: FloatArray
    v_end: FloatArray
    status: NDArray[np.uint8]
    t: FloatArray | None = None
    x: FloatArray | None = None
    v: FloatArray | None = None
    isa: str = ""
    model: RollModel | None = field(default=None, repr=False)
    roll_rms: FloatArray | None = None
    velocity_rms: FloatArray | None = None
    t_end: float | None = None
    capsize_angle: float | None = None
    sea: Seaway | None = field(default=None, repr=False)

    @property
    def capsized(self) -> NDArray[np.bool_]:
        """Trajectories that capsized (|x| passed ``capsize_angle``)."""
        return np.asarray(self.status == CAPSIZED)

    @property
    def non_finite(self) -> NDArray[np.bool_]:
        """Trajectories whose state overflowed (they keep their last finite state)."""
        return np.asarray(self.status == NON_FINITE)

    @property
    def out_of_range(self) -> NDArray[np.bool_]:
        """Trajectories that left a GZ table's range (they keep the state before that step)."""
        return np.asarray(self.status == OUT_OF_RANGE)

    @property
    def capsize_fraction(self) -> float:
        """The share of trajectories that capsized (NaN for an empty sweep)."""
        return float(self.capsized.mean()) if len(self) else math.nan

    def __len__(self) -> int:
        return len(self.status)

    def __repr__(self) -> str:
        kept = "" if self.x is None else f", kept {self.x.shape[1]} points"
        beyond = int(self.out_of_range.sum())
        outside = f", {beyond} out of range" if beyond else ""
        return (
            f"SweepResult({len(self)} trajectories, {int(self.capsized.sum())} capsized, "
            f"{int(self.non_finite.sum())} non-finite{outside}{kept})"
        )

    def arrays(self) -> dict[str, NDArray[Any]]:
        """The per-trajectory arrays by name (and t, x, v when kept)."""
        out: dict[str, NDArray[Any]] = {name: getattr(self, name) for name in _SUMMARIES}
        for name in (*_SEA_SUMMARIES, "t", "x", "v"):
            value = getattr(self, name)
            if value is not None:
                out[name] = value
        return out


def sweep(
    model: RollModel,
    x0: ArrayLike,
    v0: ArrayLike,
    *,
    t_end: float,
    dt: float,
    capsize_angle: float | None = None,
    params: Mapping[str, ArrayLike] | None = None,
    keep_every: int | None = None,
    client: Any = None,
    store: str | os.PathLike[str] | None = None,
    progress: bool | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    threads: int | None = None,
    block_size: int | None = None,
    sea: Seaway | None = None,
) -> SweepResult:
    """RK4 from every ``(x0[j], v0[j])``, with one set of coefficients per trajectory if asked.

    Parameters
    ----------
    model : RollModel
        The equation; coefficients named in ``params`` are replaced per trajectory.
    x0, v0 : array_like (n,)
        Initial angles (rad) and velocities (rad/s); a scalar is repeated (as many times as the
        other has values, or, when both are scalars, as the first entry of ``params`` with one
        value per trajectory has; once when all are scalars).
    t_end, dt : float
        As for :func:`rollmotion.simulate` (same grid, same partial last step).
    capsize_angle : float, optional
        A trajectory stops when |x| exceeds it (rad) and keeps that state. It is tested at the
        step ends, as in :func:`rollmotion.simulate`: a swing past it and back within one step
        (by at most dt²·max|x''|/8) is not seen.
    params : mapping of str to array_like (n,), optional
        One value per trajectory for any of :data:`SWEEP_PARAMS`: the damping coefficients,
        c1, c3, c5 (a polynomial restoring), the amplitude, frequency (rad/s) and phase (rad)
        of a single wave component, the parametric amplitude, frequency and phase (a model
        with a parametric term). Trajectories with their own frequency or phase have their own
        signal, generated per tile: still bit for bit :func:`rollmotion.simulate` of the model
        with those values.
    keep_every : int, optional
        Also keep the state every n-th step (and at the end): arrays ``x``, ``v`` of shape (n, m).
    client : dask.distributed.Client, optional
        Split the sweep into blocks, one task each, over the cluster (extra ``[dask]``).
    store : path, optional
        A folder that keeps finished blocks (npz files written atomically): a sweep cut off
        half-way resumes with only the missing blocks. Every block carries the identity of
        what determines it (model, grid, its inputs, its range, the results' version): a folder
        or a block file of another sweep is an error that says what differs; a block file that
        cannot be read is computed again with a warning (see ``rollmotion._store``). A store
        resumes in the split it was written with (the default ``block_size``), whatever the
        cluster. Inputs the core refuses are refused before the folder is touched. A sweep
        that writes to the folder holds its lock (``.lock``) until it returns: another sweep
        writing there meanwhile is an error naming the holder; reading a complete store takes
        no lock (it works in a read-only folder).
    progress : bool, optional
        A tqdm progress bar over blocks; by default one is shown when tqdm is installed and the
        sweep should take more than a few seconds.
    max_bytes : int
        Refuse, before allocating, outputs larger than this (default 2 GiB).
    chunk_size, threads, block_size : int, optional
        Trajectories per parallel task, threads (default: all cores, or RAYON_NUM_THREADS; no
        more are started than chunks, nor than four per processor) and trajectories per block
        when the sweep is split (default: a store's own split, else about 0.2 s of work per
        block, and at least four blocks per dask worker). None of them changes a single bit.
    sea : rollmotion.waves.Seaway, optional
        Irregular seas: trajectory j meets realisation j of the seaway (fixed by its seed and j
        alone, computed in the core, block by block), and the result also gives ``roll_rms`` and
        ``velocity_rms``. The model must have no forcing of its own, ``params`` no amplitude,
        and ``t_end`` must not exceed the seaway's ``duration`` when it has one. The
        excitation is the same for every trajectory: with one from
        :func:`rollmotion.waves.beam_sea` (F = k0·r·α, built for the k0 of its model),
        ``params`` may not give c1 other than that k0. Realisation 0 is checked not to come
        back to itself within the seaway's ``duration`` (by default ``t_end``), as
        :func:`rollmotion.waves.realisation` checks it (about 5 ms for 100 components over
        3 h, under 0.5 % of a sweep of 1000 trajectories; a record longer than 2³¹ lags ×
        components, 500 h for 100, over its first lags).

    Returns
    -------
    SweepResult

    Raises
    ------
    InvalidArgumentError
        Arrays of different lengths, a non-finite value (the first bad index is named), a bad
        grid, an unknown name in ``params`` or one the model does not have; with ``sea`` a
        model with forcing, ``t_end`` beyond the seaway's duration, or ``params["c1"]`` other
        than the k0 a beam-sea excitation was built for.
    OutputTooLargeError
        Outputs beyond ``max_bytes``, with the size asked: refused from the shapes of the
        inputs, before any of them is converted or broadcast. With ``sea`` the realisations
        of the tiles run at once count too (:attr:`rollmotion.waves.Seaway.tile_bytes` per
        thread).
    MemoryError
        Outputs within a raised ``max_bytes`` that the process cannot allocate.

    Warns
    -----
    RangeWarning
        With ``sea``: realisation 0 comes back above 0.5 of itself (its largest
        autocorrelation after it first decorrelates) within the seaway's duration, the sign
        of too few components. A ``capsize_angle`` at or beyond a GZ table's last angle (the
        trajectories leave the table, status out_of_range, before they can capsize).
    """
    if not isinstance(model, RollModel):
        raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")
    if sea is not None:
        _check_sea(sea, model, real_number("t_end", t_end))
    if client is not None:
        client = dask_client("client", client)
    if store is not None:
        store = path_like("store", store)
    kwargs: dict[str, Any] = {
        "t_end": real_number("t_end", t_end),
        "dt": real_number("dt", dt),
        "capsize_angle": (
            None if capsize_angle is None else real_number("capsize_angle", capsize_angle)
        ),
        "keep_every": None if keep_every is None else positive_int("keep_every", keep_every),
        "max_bytes": positive_int("max_bytes", max_bytes),
        "chunk_size": positive_int("chunk_size", chunk_size),
        "threads": None if threads is None else positive_int("threads", threads),
    }
    _check_capsize_angle(model, kwargs["capsize_angle"])
    n = _count(x0, v0, params)
    # the size is refused here, from the shapes, before any input is copied or a block runs
    size = {k: kwargs[k] for k in ("t_end", "dt", "keep_every", "max_bytes")}
    output_bytes, _ = _rollcore.sweep_size(n, **size)
    if sea is not None:
        _check_sea_bytes(sea, n, output_bytes, kwargs)
    x0_arr, v0_arr, param_arrays = _inputs(x0, v0, params, n)
    _check_step(model, param_arrays, kwargs["dt"], kwargs["t_end"])
    if sea is not None:
        _check_sea_restoring(sea, model, param_arrays)
        _check_sea_record(sea, kwargs["t_end"])
    steps = max(1, _rollcore.grid_steps(kwargs["t_end"], kwargs["dt"]))
    show = _want_progress(progress, n * steps)
    run = {"t_end": kwargs["t_end"], "capsize_angle": kwargs["capsize_angle"], "sea": sea}
    if client is None and store is None and not show:
        out = _kernel(model, sea, 0, x0_arr, v0_arr, param_arrays, kwargs)
        return _result(out, model, run)
    # every value the core checks, checked before the store claims the folder and before any
    # block runs: a block's own check would name the index within the block (x0[1] for x0[13])
    # and, on dask, fail only after the other blocks were sent
    _check_values(model, x0_arr, v0_arr, param_arrays, kwargs, sea)
    block = _block_size(block_size, store, client, n, steps)
    blocks = [(s, min(s + block, n)) for s in range(0, n, block)]
    chunks = _Blocks(model, x0_arr, v0_arr, param_arrays, kwargs, blocks, store, sea)
    done = chunks.run(client, show)
    return _assemble(done, model, n, run)


def _block_size(
    block_size: int | None, store: os.PathLike[str] | str | None, client: Any, n: int, steps: int
) -> int:
    """The trajectories per block: ``block_size``, else the split a store was written with
    (so that it resumes whatever the cluster), else about 0.2 s of work (at least four blocks
    per dask worker).
    """
    if block_size is not None:
        return positive_int("block_size", block_size)
    if store is not None:
        from ._store import stored_block_size

        stored = stored_block_size(store)
        if stored is not None:
            return stored
    block = max(1024, int(_BLOCK_STEPS // steps))
    if client is not None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        block = min(block, max(64, -(-n // (4 * workers))))
    return block


def _check_capsize_angle(model: RollModel, angle: float | None) -> None:
    """A RangeWarning for a capsize angle at or beyond a GZ table's last angle: a trajectory
    leaves the table in a stage (out_of_range) before a step can end past the angle, so
    ``capsized`` and ``capsize_fraction`` would count none however many ships went over.
    """
    if angle is None or not math.isfinite(angle) or angle < model.max_angle:
        return
    vanishing = model.angle_of_vanishing_stability
    within = (
        "" if vanishing is None else f" (its angle of vanishing stability is {vanishing:.6g} rad)"
    )
    warnings.warn(
        f"capsize_angle = {angle:.6g} rad is at or beyond the GZ table's last angle "
        f"{model.max_angle:.6g} rad: a trajectory leaves the table (status out_of_range) before "
        f"it can capsize, so capsized and capsize_fraction count none; give an angle within the "
        f"table{within}, or count out_of_range too (rm.waves.capsize_probability does)",
        RangeWarning,
        stacklevel=3,
    )


def _check_step(
    model: RollModel, params: list[tuple[str, FloatArray]], dt: float, t_end: float
) -> None:
    """:func:`rollmotion.simulate`'s RangeWarning of a step beyond RK4's stability at upright,
    or of a wave or encounter frequency it does not resolve, for the sweep's stiffest
    trajectory: c1, the frequencies and |parametric_amplitude| of ``params`` at their largest,
    with d1 at either end (a large d1 has its own limit, |λ|·h <= 2.78 on the real axis).
    """
    from .simulate import _check_step as check

    given = {name: a for name, a in params if a.size}
    if not all(np.isfinite(a).all() for a in given.values()):
        return  # the core refuses them, by name
    worst: dict[str, float] = {}
    for name in ("c1", "frequency", "parametric_frequency"):
        if name in given:
            worst[name] = float(given[name].max())
    if "parametric_amplitude" in given:
        a = given["parametric_amplitude"]
        worst["parametric_amplitude"] = float(a[np.argmax(np.abs(a))])
    ends = [{}] if "d1" not in given else [{"d1": float(given["d1"].min())},
                                            {"d1": float(given["d1"].max())}]  # fmt: skip
    for end in ends:
        values = {**worst, **end}
        try:
            stiffest = _with_values(model, values)
        except InvalidArgumentError:
            return  # values the model does not take: the core refuses them, by name
        if check(stiffest, dt, t_end, stacklevel=4):
            return


def _with_values(model: RollModel, values: Mapping[str, float]) -> RollModel:
    """``model`` with d1, c1, the single wave frequency and the parametric amplitude and
    frequency of ``values``, as the core sets them per trajectory: c1 of R0 (and so of R1 = R0
    in the Mathieu form; a separate R1 keeps its own). Built field by field, not by
    :meth:`RollModel.replace`, which refuses a GZ table, a separate R1 or several wave
    components, models whose trajectories the warning must cover too.
    """
    from dataclasses import replace

    from .models import Harmonic, Restoring

    if "d1" in values:
        model = replace(model, damping=replace(model.damping, linear=values["d1"]))
    if "c1" in values and isinstance(model.restoring, Restoring):  # a table: the core refuses
        model = replace(model, restoring=replace(model.restoring, c1=values["c1"]))
    if "frequency" in values and isinstance(model.forcing, Harmonic):
        model = replace(model, forcing=replace(model.forcing, frequency=values["frequency"]))
    p = model.parametric
    if p is not None:
        a = values.get("parametric_amplitude", p.amplitude)
        we = values.get("parametric_frequency", p.frequency)
        model = replace(model, parametric=replace(p, amplitude=a, frequency=we))
    return model


def _check_values(
    model: RollModel,
    x0: FloatArray,
    v0: FloatArray,
    params: list[tuple[str, FloatArray]],
    kwargs: dict[str, Any],
    sea: Seaway | None,
) -> None:
    """The core's checks of every input (lengths, finite values, names the model has, ranges)
    without a step: a sweep of t_end = 0, whose outputs are the size of the summaries; in a
    seaway, also the seaway kernel's own checks (a parametric term, the params it cannot vary,
    the warm-up), on no trajectory.
    """
    check: dict[str, Any] = {**kwargs, "t_end": 0.0, "keep_every": None}
    _rollcore.sweep(model._core, x0, v0, params=params, **check)
    if sea is not None:
        none = [(name, values[:0]) for name, values in params]
        _kernel(model, sea, 0, x0[:0], v0[:0], none, kwargs)


def _check_sea(sea: Any, model: RollModel, t_end: float) -> None:
    from .waves import Seaway

    if not isinstance(sea, Seaway):
        raise InvalidArgumentError(f"sea = {sea!r}: must be a rollmotion.waves.Seaway")
    if model.forcing is not None:
        raise InvalidArgumentError(
            f"model.forcing = {model.forcing!r}: must be None with sea= (the seaway is the "
            "wave moment)"
        )
    if sea.duration is not None and t_end > sea.duration:
        raise InvalidArgumentError(
            f"t_end = {t_end}: longer than the seaway's duration ({sea.duration:g} s), the "
            "record its realisations were checked not to repeat within"
        )


def _concurrent_tiles(n: int, chunk_size: int, threads: int | None) -> int:
    """How many tiles a sweep runs at once: one per thread, no more threads than chunks (the
    core's ``batch::thread_count``; its pool is RAYON_NUM_THREADS or the cores by default).
    """
    processors = os.cpu_count() or 1
    if threads is None:
        env = os.environ.get("RAYON_NUM_THREADS", "")
        pool = int(env) if env.isdigit() and int(env) > 0 else processors
    else:
        pool = min(threads, 4 * processors)
    return max(1, min(pool, -(-n // chunk_size)))


def _check_sea_bytes(sea: Seaway, n: int, output_bytes: int, kwargs: dict[str, Any]) -> None:
    """Refuses, before anything is drawn, a seaway whose tiles and the outputs together exceed
    ``max_bytes`` (components = 10**12 aborted the interpreter in the core's allocation).
    """
    tiles = _concurrent_tiles(n, kwargs["chunk_size"], kwargs["threads"])
    seaway_bytes = tiles * sea.tile_bytes  # the realisations of one tile of 64 trajectories
    total, limit = int(output_bytes) + seaway_bytes, kwargs["max_bytes"]
    if total > limit:
        raise OutputTooLargeError(
            f"sea.components = {sea.components}: the sweep would take {total} bytes "
            f"({total / 2**30:.3f} GiB: {seaway_bytes} for the realisations of {tiles} tiles of "
            f"64 trajectories run at once, {output_bytes} for the outputs), more than "
            f"max_bytes = {limit} ({limit / 2**30:.3f} GiB): use fewer components or threads, "
            "or raise max_bytes"
        )


def _check_sea_restoring(
    sea: Seaway, model: RollModel, params: list[tuple[str, FloatArray]]
) -> None:
    """Refuses a ship whose stiffness at upright (the model's, or a c1 per trajectory) is not
    the k0 a beam-sea excitation was built for: the core draws every trajectory's moment from
    the one S_F = (k0·r·ω²/g)²·S, so it would be the moment of another ship (too weak for a
    stiffer one, too strong for a softer one).
    """
    k0 = sea.excitation.parameters.get("k0")
    if not isinstance(k0, float):  # an excitation M(ω) given directly: it does not follow the
        return  # ship (beam_sea records k0 as a float; a parameter of another kind is a label)
    from .waves import restoring_stiffness

    k = restoring_stiffness(model)
    if abs(k - k0) > 1e-12 * abs(k0):
        raise InvalidArgumentError(
            f"model: its stiffness at upright {shown(k)} 1/s² differs from the k0 = "
            f"{shown(float(k0))} 1/s² the seaway's excitation F = k0·r·α was built for "
            "by beam_sea, so the ship would meet the wave moment of another ship (build the "
            "excitation with beam_sea(spectrum, model))"
        )
    for name, values in params:
        if name != "c1":
            continue
        other = np.flatnonzero(np.isfinite(values) & (np.abs(values - k0) > 1e-12 * abs(k0)))
        if other.size:
            j = int(other[0])
            raise InvalidArgumentError(
                f"params['c1'][{j}] = {shown(float(values[j]))}: the seaway's excitation "
                f"F = k0·r·α was built by beam_sea for k0 = {shown(float(k0))} 1/s², and every "
                "trajectory meets a realisation of it, so one with another c1 would meet the "
                "wave moment of another ship (sweep each c1 with its own Seaway of "
                "beam_sea(spectrum, model.replace(c1=...)); c3 and c5 may vary)"
            )


def _check_sea_record(sea: Seaway, t_end: float) -> None:
    """A RangeWarning, as :func:`rollmotion.waves.realisation` gives, when realisation 0 comes
    back close to itself within the seaway's duration (by default t_end): too few components.
    The correlation is computed once per seaway and duration (``first_repeat_peak``); the
    warning is given by every sweep.
    """
    from .waves.realisation import REPEAT_LIMIT, first_repeat_peak

    duration = t_end if sea.duration is None else sea.duration
    # once per seaway and duration (kept); a lower bound beyond ~500 h: enough
    rho, _ = first_repeat_peak(sea.excitation, sea.seed, sea.components, sea.amplitudes, duration)
    if rho > REPEAT_LIMIT:
        warnings.warn(
            f"sea.components = {sea.components}: realisation 0 comes back to {rho:.2f} of "
            f"itself within {duration:g} s, so the sweep's statistics are those of a nearly "
            "periodic sea (use more components)",
            RangeWarning,
            stacklevel=3,
        )


def _kernel(
    model: RollModel,
    sea: Seaway | None,
    first_index: int,
    x0: FloatArray,
    v0: FloatArray,
    params: list[tuple[str, FloatArray]],
    kwargs: dict[str, Any],
) -> dict[str, Any]:
    """The core's sweep of these (checked) inputs, in a seaway or not."""
    if sea is None:
        return _arrays(core_output(_rollcore.sweep, model._core, x0, v0, params=params, **kwargs))
    out = core_output(_rollcore.seaway_sweep, model._core, sea.core, x0, v0, params=params,
                      first_index=first_index, warmup=sea.warmup,
                      direct=sea.evaluation == "direct", **kwargs)  # fmt: skip
    return dict(out)


def _shape(name: str, value: Any) -> tuple[int, ...]:
    try:
        return tuple(np.shape(value))
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{name}: cannot be read as an array of numbers") from None


def _count(x0: ArrayLike, v0: ArrayLike, params: Mapping[str, ArrayLike] | None) -> int:
    """The number of trajectories, from the shapes alone: of x0 or v0, or when both are
    scalars (repeated), of the first 1-dimensional entry of ``params`` (1 when all are scalars).
    """
    shapes = [_shape("x0", x0), _shape("v0", v0)]
    for name, shape in zip(("x0", "v0"), shapes):
        if len(shape) > 1:
            raise InvalidArgumentError(f"{name}: must be 1-dimensional, has shape {shape}")
    (nx,), (nv,) = (shape or (-1,) for shape in shapes)  # -1: a scalar, repeated
    if nx >= 0 and nv >= 0 and nx != nv:
        raise InvalidArgumentError(
            f"v0 has {nv} values: must have one per trajectory, as x0 ({nx})"
        )
    if nx >= 0 or nv >= 0:
        return max(nx, nv)
    if isinstance(params, Mapping):
        for name, values in params.items():
            shape = _shape(f"params[{name!r}]", values)
            if len(shape) == 1:  # the first with one value per trajectory; scalars repeat
                return shape[0]
    return 1


def _vector(name: str, value: Any, n: int) -> FloatArray:
    """``value`` as a contiguous float64 array of n values (a scalar repeated); the core checks
    the values and the lengths and names the argument.
    """
    array = float_array(name, value, ndim=None, finite=False)
    if array.ndim == 0:
        return np.full(n, float(array))
    if array.ndim != 1:
        raise InvalidArgumentError(f"{name}: must be 1-dimensional, has shape {array.shape}")
    return array


def _inputs(
    x0: ArrayLike, v0: ArrayLike, params: Mapping[str, ArrayLike] | None, n: int
) -> tuple[FloatArray, FloatArray, list[tuple[str, FloatArray]]]:
    arrays: list[tuple[str, FloatArray]] = []
    if params is not None:
        if not isinstance(params, Mapping):
            raise InvalidArgumentError(f"params = {params!r}: must map coefficient names to arrays")
        arrays = [(str(name), _vector(f"params[{name!r}]", values, n))
                  for name, values in params.items()]  # fmt: skip
    return _vector("x0", x0, n), _vector("v0", v0, n), arrays


def _want_progress(progress: bool | None, work: float) -> bool:
    if progress is not None:
        if progress:
            from ._optional import require

            require("tqdm", "progress")
        return bool(progress)
    if work < 5e9:  # a few seconds at about 1e9 trajectory-steps/s
        return False
    import importlib.util

    return importlib.util.find_spec("tqdm") is not None


def _arrays(out: _rollcore.SweepOutput) -> dict[str, Any]:
    """The core's output as a dict of arrays (what blocks store and dask sends)."""
    arrays: dict[str, Any] = {name: getattr(out, name) for name in _SUMMARIES}
    if out.x is not None:
        arrays.update(t=out.t, x=out.x, v=out.v)
    arrays["isa"] = out.isa
    return arrays


def _result(
    out: Mapping[str, Any], model: RollModel | None, run: Mapping[str, Any] | None = None
) -> SweepResult:
    run = run or {}
    return SweepResult(
        max_abs_x=out["max_abs_x"],
        t_capsize=out["t_capsize"],
        x_end=out["x_end"],
        v_end=out["v_end"],
        status=out["status"],
        t=out.get("t"),
        x=out.get("x"),
        v=out.get("v"),
        isa=str(out.get("isa", "")),
        model=model,
        roll_rms=out.get("roll_rms"),
        velocity_rms=out.get("velocity_rms"),
        t_end=run.get("t_end"),
        capsize_angle=run.get("capsize_angle"),
        sea=run.get("sea"),
    )


def _run_remote(*args: Any) -> dict[str, Any]:
    """:func:`_run_block` as a dask task: the block's results and the worker's core build."""
    from ._store import core_build

    out = _run_block(*args)
    out["core"] = core_build()
    return out


def _other_build(found: Any, index: int, block: tuple[int, int]) -> str | None:
    """What is wrong when a dask worker computed block ``index`` with another build of the core
    than this process's (None when it is the same): the block's bits are then not necessarily
    those of :func:`rollmotion.simulate` here, and a store, keyed by this process's build, would
    keep them for runs they do not belong to.
    """
    from ._store import core_build

    here = core_build()
    if found == here:
        return None
    return (f"client: block {index} (trajectories {block[0]} to {block[1] - 1}) was computed "
            f"by a dask worker with another build of rollmotion's core ({_describe_build(found)}) "
            f"than this process's ({_describe_build(here)})")  # fmt: skip


def _describe_build(build: Any) -> str:
    if not isinstance(build, Mapping):
        return f"unrecorded: {build!r}"
    return f"version {build.get('version')}, extension SHA-256 {str(build.get('build'))[:12]}"


def _run_block(
    model: RollModel,
    x0: FloatArray,
    v0: FloatArray,
    params: list[tuple[str, FloatArray]],
    kwargs: dict[str, Any],
    sea: Seaway | None = None,
    first_index: int = 0,
) -> dict[str, Any]:
    """One block, on whichever process runs it (a dask worker or this one)."""

    def aligned(a: FloatArray) -> FloatArray:
        # arrays unpickled from a message may sit at any offset of its buffer
        return np.require(a, dtype=np.float64, requirements=["C", "A"])

    named = [(name, aligned(a)) for name, a in params]
    return _kernel(model, sea, first_index, aligned(x0), aligned(v0), named, kwargs)


# Arguments of the kernel that change no bit of its results (the store leaves them out).
_RESULT_NEUTRAL = frozenset({"max_bytes", "chunk_size", "threads", "isa"})


class _Blocks:
    """The blocks of a split sweep, and the store that keeps the finished ones
    (:class:`rollmotion._store.BlockStore`).
    """

    def __init__(
        self,
        model: RollModel,
        x0: FloatArray,
        v0: FloatArray,
        params: list[tuple[str, FloatArray]],
        kwargs: dict[str, Any],
        blocks: list[tuple[int, int]],
        store: str | os.PathLike[str] | None,
        sea: Seaway | None = None,
    ) -> None:
        self.model = model
        self.sea = sea
        self.x0, self.v0, self.params, self.kwargs = x0, v0, params, kwargs
        self.blocks = blocks
        self.store = None
        if store is not None:
            from ._store import BlockStore

            grid = {k: v for k, v in kwargs.items() if k not in _RESULT_NEUTRAL}
            inputs = {"x0": x0, "v0": v0, **{f"params[{name}]": a for name, a in params}}
            extra = {} if sea is None else {"sea": sea}
            self.store = BlockStore(store, model=model, grid=grid, inputs=inputs, blocks=blocks,
                                    extra=extra)  # fmt: skip

    def _load(self, index: int) -> dict[str, Any] | None:
        return None if self.store is None else self.store.load(index)

    def _save(self, index: int, out: dict[str, Any]) -> None:
        if self.store is not None:
            self.store.save(index, out)

    def _args(self, index: int) -> tuple[Any, ...]:
        start, end = self.blocks[index]
        params = [(name, a[start:end]) for name, a in self.params]
        return (self.model, self.x0[start:end], self.v0[start:end], params, self.kwargs,
                self.sea, start)  # fmt: skip

    def run(self, client: Any, show: bool) -> list[dict[str, Any]]:
        try:
            done, missing = self._stored()
            self._compute(client, show, done, missing)
        finally:
            if self.store is not None:
                self.store.release()  # the write lock, taken for the manifest or the blocks
        return [done[i] for i in range(len(self.blocks))]

    def _stored(self) -> tuple[dict[int, dict[str, Any]], list[int]]:
        """The blocks the store holds, and those to compute (with the store's write lock
        taken for them, and the folder checked to take their files).
        """
        done: dict[int, dict[str, Any]] = {}
        for index in range(len(self.blocks)):
            loaded = self._load(index)
            if loaded is not None:
                done[index] = loaded
        missing = [i for i in range(len(self.blocks)) if i not in done]
        if missing and self.store is not None:
            self.store.lock()  # held until this sweep returns
            for index in missing:  # blocks another process wrote before it let the lock go
                loaded = self._load(index)
                if loaded is not None:
                    done[index] = loaded
            missing = [i for i in missing if i not in done]
            if missing:
                self.store.check_writable(len(missing))
        return done, missing

    def _compute(
        self, client: Any, show: bool, done: dict[int, dict[str, Any]], missing: list[int]
    ) -> None:
        bar = None
        if show:
            from ._optional import require

            tqdm = require("tqdm", "progress")
            bar = tqdm.tqdm(total=len(self.blocks), initial=len(done), unit="block",
                            desc="sweep", leave=False)  # fmt: skip
        try:
            if client is None:
                for index in missing:
                    out = _run_block(*self._args(index))
                    self._save(index, out)
                    done[index] = out
                    if bar is not None:
                        bar.update(1)
            else:
                from ._optional import require

                distributed = require("dask.distributed", "dask")
                futures = {client.submit(_run_remote, *self._args(i), pure=False): i
                           for i in missing}  # fmt: skip
                warned = False
                for future in distributed.as_completed(list(futures)):
                    index = futures[future]
                    out = future.result()
                    other = _other_build(out.pop("core", None), index, self.blocks[index])
                    if other and self.store is not None:
                        raise InvalidArgumentError(
                            f"{other}; the store is keyed by this process's build, so the block "
                            "is not kept: install the same rollmotion (the same wheel) on every "
                            "worker"
                        )
                    if other and not warned:  # once per sweep, not once per block
                        warnings.warn(
                            f"{other}: its results may differ from rollmotion.simulate here in "
                            "the last bits; install the same rollmotion (the same wheel) on "
                            "every worker",
                            RollMotionWarning,
                            stacklevel=4,
                        )
                        warned = True
                    self._save(index, out)
                    done[index] = out
                    if bar is not None:
                        bar.update(1)
        finally:
            if bar is not None:
                bar.close()


def _assemble(
    parts: list[dict[str, Any]], model: RollModel, n: int, run: Mapping[str, Any]
) -> SweepResult:
    out: dict[str, Any] = {}
    names = (*_SUMMARIES, *(_SEA_SUMMARIES if run.get("sea") is not None else ()))
    for name in names:
        dtype = np.uint8 if name == "status" else np.float64
        out[name] = np.concatenate([p[name] for p in parts]) if parts else np.empty(0, dtype)
    if parts and "x" in parts[0]:
        out["t"] = parts[0]["t"]
        out["x"] = np.concatenate([p["x"] for p in parts], axis=0)
        out["v"] = np.concatenate([p["v"] for p in parts], axis=0)
    # each copy once, in block order (a stored block may come from another machine)
    isas = dict.fromkeys(str(p.get("isa", "")) for p in parts)
    out["isa"] = ", ".join(isa for isa in isas if isa)
    assert len(out["status"]) == n
    return _result(out, model, run)
