"""``response_sweep``: steady amplitudes of time integration against the wave frequency.

The check that users trust: RK4 runs on the batch kernel (:func:`rollmotion.sweep`), long enough
for the transient to die out, then the amplitude measured over the last periods. Up and down
sweeps start each frequency from the previous one's final state, as a slow sweep in a towing tank
would, and so reveal the jumps; a grid of initial states at every frequency finds every
coexisting attractor.

Each run at wave frequency W takes m = ceil(T/dt) steps per period T = 2π/W (so the step is
T/m <= dt and every run ends at a whole number of periods, where the wave phase is 0 again and
the next frequency can take over the state without a phase jump) and K = max(ceil(t_end/T),
measure + 1) periods, the last ``measure`` of them kept at every step.
A grid of a model other than a polynomial (a GZ table) runs every lane at once with a common
step and its own frequency and measures each over its last whole periods (``_grid_lanes``). A
model with a parametric term is refused: which encounter frequency goes with each wave frequency
is the user's choice (rm.sweep takes both per trajectory).
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Iterable, Mapping, Set
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _rollcore
from .._sweep import CAPSIZED, NON_FINITE, OUT_OF_RANGE, sweep
from .._validation import finite_array, finite_float, path_like, positive_int, shown
from ..errors import ConvergenceWarning, InvalidArgumentError, OutputTooLargeError, RangeWarning
from ..models import Damping, Harmonic, Restoring, RollModel
from ..simulate import DEFAULT_MAX_BYTES
from ._curve import FREQUENCY_LIMITS, positive_tolerance
from ._measure import Steady, measure_steady

if TYPE_CHECKING:
    import pandas

__all__ = ["ResponseSweep", "response_sweep"]

FloatArray = NDArray[np.float64]
_DIRECTIONS = ("up", "down", "both", None)
#: The most periods measured at the end of a run.
MAX_MEASURE = 100
#: The most RK4 steps of one run (its transient and its measured periods; in a grid of a
#: polynomial model, of the lowest frequency's steps per period times the highest's periods):
#: hours.
MAX_STEPS = 1e12
#: The run statuses that end a run: the ship capsized (or, without a capsize angle, its state
#: overflowed), or a step left a GZ table's range (reported apart, as ``out_of_range``).
_CAPSIZED = (CAPSIZED, NON_FINITE)


@dataclass(frozen=True, eq=False)
class ResponseSweep:
    """Steady responses of :func:`rollmotion.response_sweep`, one row per run.

    Attributes
    ----------
    frequency : ndarray (r,)
        Wave frequency of the run (rad/s).
    direction : ndarray (r,) of str
        ``"up"``, ``"down"`` (continuation sweeps, in the order run) or ``"grid"``.
    start : ndarray (r,) of int
        Index of the initial state the run (or its chain) started from.
    x0, v0 : ndarray (r,)
        The state the run started from (rad, rad/s), at wave phase 0.
    amplitude : ndarray (r,)
        max |x| over the last ``measure`` periods (rad), peaks refined between steps by cubic
        Hermite interpolation of (x, x'); NaN where the ship capsized or the run left a GZ
        table.
    x_max, x_min : ndarray (r,)
        Largest and smallest angle over those periods (rad).
    period_multiple : ndarray (r,) of int
        The smallest k <= 3 with state(t_end) = state(t_end - k·T) within ``steady_rtol`` (1: a
        response at the wave period; 2, 3: subharmonic), 0 when none (still transient,
        quasi-periodic or chaotic).
    steady : ndarray (r,) of bool
        ``period_multiple >= 1``: the measured amplitude is that of a periodic response.
    capsized : ndarray (r,) of bool
        |x| passed the capsize angle (or, without one, the state overflowed).
    x_end, v_end : ndarray (r,)
        The final state (at wave phase 0).
    out_of_range : ndarray (r,) of bool
        The run left the range of the model's GZ table (|x| passed its last angle, short of
        any capsize angle): no amplitude (NaN), and not counted as capsized.
    """

    frequency: FloatArray
    direction: NDArray[np.str_]
    start: NDArray[np.int64]
    x0: FloatArray
    v0: FloatArray
    amplitude: FloatArray
    x_max: FloatArray
    x_min: FloatArray
    period_multiple: NDArray[np.int64]
    steady: NDArray[np.bool_]
    capsized: NDArray[np.bool_]
    x_end: FloatArray
    v_end: FloatArray
    model: RollModel = field(repr=False)
    out_of_range: NDArray[np.bool_] = field(default_factory=lambda: np.zeros(0, dtype=bool))

    def __len__(self) -> int:
        return len(self.frequency)

    def __repr__(self) -> str:
        counts = {d: int((self.direction == d).sum()) for d in ("up", "down", "grid")}
        kinds = ", ".join(f"{count} {d}" for d, count in counts.items() if count)
        beyond = int(self.out_of_range.sum())
        table = f", {beyond} left the GZ table" if beyond else ""
        return (f"ResponseSweep({len(self)} runs: {kinds}; {int((~self.steady).sum())} not "
                f"steady, {int(self.capsized.sum())} capsized{table})")  # fmt: skip

    def branch(self, direction: str, start: int = 0) -> tuple[FloatArray, FloatArray]:
        """(frequency, amplitude) of one sweep, in the order it ran.

        Parameters
        ----------
        direction : {"up", "down", "grid"}
            The sweep's direction, or "grid" for the runs from a grid of initial states.
        start : int
            The sweep's starting state (0 for the first), >= 0.

        Returns
        -------
        frequency, amplitude : ndarray
            W (rad/s) and the steady max |x| (rad).

        Raises
        ------
        InvalidArgumentError
            A direction other than "up", "down" or "grid", a negative start, or no sweep of
            that direction and start in the result.
        """
        from .._validation import choice, integer

        direction = choice("direction", direction, ("up", "down", "grid"))
        start = integer("start", start, low=0)
        pick = (self.direction == direction) & (self.start == start)
        if not pick.any():
            raise InvalidArgumentError(
                f"direction = {direction!r}, start = {start}: no such sweep in this result"
            )
        return self.frequency[pick], self.amplitude[pick]

    def jumps(
        self, direction: str, start: int = 0, factor: float = 3.0
    ) -> list[tuple[float, float]]:
        """The frequency steps (W before, W after) of a sweep across which the amplitude jumps:
        it changes by more than 20 % and by more than ``factor`` times the change across either
        neighbouring step (a branch that only steepens does not qualify), or the ship capsized.

        Parameters
        ----------
        direction : {"up", "down", "grid"}
            The sweep.
        start : int
            The sweep's starting state (0 for the first).
        factor : float
            How many times the neighbouring steps' change a jump must exceed, > 0.

        Returns
        -------
        list of (float, float)
            Each jump's frequency step (rad/s).

        Raises
        ------
        InvalidArgumentError
            A bad direction, start or factor, or no sweep of that direction and start in the
            result.
        """
        factor = finite_float("factor", factor)
        if factor <= 0:
            raise InvalidArgumentError(f"factor = {factor}: must be > 0")
        w, a = self.branch(direction, start)
        change = np.abs(np.diff(a))
        out = []
        for i, step in enumerate(change):
            lo, hi = sorted((a[i], a[i + 1]))
            if not (np.isfinite(lo) and np.isfinite(hi)):
                out.append((float(w[i]), float(w[i + 1])))
                continue
            neighbours = [change[j] for j in (i - 1, i + 1) if 0 <= j < len(change)]
            neighbours = [c for c in neighbours if np.isfinite(c)]
            if hi > 1.2 * lo and all(step > factor * c for c in neighbours):
                out.append((float(w[i]), float(w[i + 1])))
        return out

    def columns(self) -> dict[str, NDArray[Any]]:
        """The per-run arrays by name."""
        names = ("frequency", "direction", "start", "x0", "v0", "amplitude", "x_max", "x_min",
                 "period_multiple", "steady", "capsized", "out_of_range", "x_end",
                 "v_end")  # fmt: skip
        return {name: getattr(self, name) for name in names}

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame of :meth:`columns`, one row per run (needs pandas)."""
        from .._optional import require

        return require("pandas", "pandas").DataFrame(self.columns())

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """The runs as CSV, written atomically.

        Parameters
        ----------
        path : path-like
            The file to write.

        Raises
        ------
        InvalidArgumentError
            ``path`` is not a path (a str or os.PathLike).
        OSError
            ``path`` cannot be written.
        """
        from .._files import atomic_write_text

        path = path_like("path", path)
        columns = self.columns()
        lines = [",".join(columns)]
        values = [c.tolist() for c in columns.values()]
        lines += [",".join(map(str, row)) for row in zip(*values)]
        atomic_write_text(path, "\n".join(lines) + "\n")


def response_sweep(
    model: RollModel,
    frequency: ArrayLike,
    *,
    t_end: float,
    dt: float,
    direction: str | None = "both",
    initial: tuple[ArrayLike, ArrayLike] = (0.0, 0.0),
    amplitude: float | None = None,
    measure: int = 4,
    capsize_angle: float | None = None,
    steady_rtol: float = 1e-4,
    progress: bool | None = None,
) -> ResponseSweep:
    """Steady roll amplitudes of RK4 runs at each wave frequency, swept or from a grid of states.

    Parameters
    ----------
    model : RollModel
        The equation; its forcing gives the wave moment's amplitude M and phase.
    frequency : array_like (n,)
        Wave frequencies W (rad/s, > 0), sorted ascending here.
    t_end : float
        Duration of each run (s): at least this, rounded up to whole periods (and to
        ``measure + 1`` periods at least).
    dt : float
        Largest RK4 step (s); each run takes the step T/ceil(T/dt).
    direction : {"up", "down", "both"} or None
        ``"up"``: from the lowest frequency up, each run from the previous run's final state;
        ``"down"``: from the highest down; ``"both"``: the two (run side by side on two
        threads). None: every frequency from every state of ``initial``, all frequencies in one
        frequency set (a polynomial model in the time τ = W·t that makes every period 2π; any
        other, a GZ table, with a frequency per trajectory and the measured periods resampled
        by cubic Hermite interpolation, O(dt⁴)).
    initial : (x0, v0)
        Initial state(s) in rad, rad/s at wave phase 0: one state or arrays of them (a sequence
        of two items, or an array of two rows; not a mapping or a set); each starts one up
        and/or down sweep, or, with ``direction=None``, one run at every frequency.
    amplitude : float, optional
        M (rad/s²) instead of the model's forcing amplitude; required when it has none.
    measure : int
        Periods at the end over which the amplitude is measured (3 to 100: the subharmonic check
        needs 3).
    capsize_angle : float, optional
        A run stops when |x| passes it (rad); by default the model's angle of vanishing
        stability, when it has one. A chain that capsizes restarts from its initial state.
    steady_rtol : float
        Relative tolerance of the periodicity check (state after k periods against the state
        now, relative to the amplitude and W times it), > 0.
    progress : bool, optional
        A tqdm bar over frequencies (extra ``[progress]``); by default shown for long sweeps.

    Returns
    -------
    ResponseSweep

    Raises
    ------
    InvalidArgumentError
        A bad argument (named with its value: ``initial`` not a pair, ``steady_rtol`` <= 0,
        ...), a model without forcing and no ``amplitude``, or runs longer than
        ``MAX_STEPS`` RK4 steps (each takes at least ``measure`` + 1 periods).
    OutputTooLargeError
        The measured periods of a run would keep more states than 2 GiB (a frequency so low
        that ``measure`` of its periods take too many steps of ``dt``).

    Warns
    -----
    ConvergenceWarning
        Some runs are not steady at the end (raise ``t_end``): their amplitudes are transient.
    RangeWarning
        Some runs left the model's GZ table (``out_of_range``): no amplitude there.
    """
    runs = _Setup(model, frequency, t_end, dt, direction, initial, amplitude, measure,
                  capsize_angle, steady_rtol)  # fmt: skip
    if direction is None:
        rows = runs.grid(progress)
    else:
        orders = {"up": [runs.frequency], "down": [runs.frequency[::-1]]}
        orders["both"] = orders["up"] + orders["down"]
        names = ["up", "down"] if direction == "both" else [direction]
        sequences = orders[direction]
        with ThreadPoolExecutor(max_workers=len(sequences)) as pool:
            parts = list(pool.map(runs.chain, sequences, names, [progress] * len(names)))
        rows = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    result = ResponseSweep(model=model, **rows)
    if result.out_of_range.any():
        table = float(model.max_angle)
        bad = result.frequency[result.out_of_range]
        listed = ", ".join(f"{w:.4g}" for w in bad[:5]) + ("..." if len(bad) > 5 else "")
        warnings.warn(f"{len(bad)} of {len(result)} runs left the GZ table's range at "
                      f"{table:.4g} rad ({math.degrees(table):.4g} deg) (W = {listed} rad/s), "
                      "short of any capsize angle: no amplitude (NaN), not counted as capsized; "
                      "extend the table", RangeWarning, stacklevel=2)  # fmt: skip
    unsteady = ~result.steady & ~result.capsized & ~result.out_of_range
    if unsteady.any():
        bad = result.frequency[unsteady]
        listed = ", ".join(f"{w:.4g}" for w in bad[:5]) + ("..." if len(bad) > 5 else "")
        warnings.warn(f"{int(unsteady.sum())} of {len(result)} runs are not periodic after t_end "
                      f"(W = {listed} rad/s): raise t_end, or they are quasi-periodic or chaotic",
                      ConvergenceWarning, stacklevel=2)  # fmt: skip
    return result


def _pair(initial: object) -> tuple[ArrayLike, ArrayLike] | None:
    """``initial`` as the pair (x0, v0), or None where it is not a sequence of two items (a
    string, a mapping or a set, whose items are not x0 and v0, or an object of another length
    or none).
    """
    if isinstance(initial, (str, bytes, Mapping, Set)) or not isinstance(initial, Iterable):
        return None
    try:
        items = tuple(initial)
    except (TypeError, KeyError, IndexError):
        return None
    return (items[0], items[1]) if len(items) == 2 else None


class _Setup:
    """The checked arguments of a response sweep and the runs it is made of."""

    def __init__(self, model: RollModel, frequency: ArrayLike, t_end: float, dt: float,
                 direction: str | None, initial: tuple[ArrayLike, ArrayLike],
                 amplitude: float | None, measure: int, capsize_angle: float | None,
                 steady_rtol: float) -> None:  # fmt: skip
        if not isinstance(model, RollModel):
            raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")
        if direction not in _DIRECTIONS:
            raise InvalidArgumentError(
                f"direction = {direction!r}: must be 'up', 'down', 'both' or None"
            )
        w = np.sort(finite_array("frequency", frequency))
        low, high = FREQUENCY_LIMITS
        if len(w) == 0 or np.any((w < low) | (w > high)):
            listed = w.tolist() if len(w) <= 8 else f"{len(w)} values from {w[0]} to {w[-1]}"
            raise InvalidArgumentError(
                f"frequency = {listed}: must be values > 0 within {low:g}..{high:g} rad/s"
            )
        self.frequency = w
        self.t_end = finite_float("t_end", t_end)
        self.dt = finite_float("dt", dt)
        if self.t_end <= 0 or self.dt <= 0:
            name, value = ("t_end", self.t_end) if self.t_end <= 0 else ("dt", self.dt)
            raise InvalidArgumentError(f"{name} = {value}: must be > 0 (s)")
        self.measure = positive_int("measure", measure)
        if not 3 <= self.measure <= MAX_MEASURE:
            raise InvalidArgumentError(
                f"measure = {measure}: must be from 3 to {MAX_MEASURE} periods"
            )
        self.rtol = positive_tolerance("steady_rtol", steady_rtol)
        pair = _pair(initial)
        if pair is None:
            raise InvalidArgumentError(
                f"initial = {shown(initial)}: must be (x0, v0), two numbers or two arrays (rad, "
                "rad/s)"
            )
        x0 = finite_array("initial[0]", pair[0])
        v0 = finite_array("initial[1]", pair[1])
        if len(x0) != len(v0):
            raise InvalidArgumentError(
                f"initial[1] has {len(v0)} values: must have one per initial angle ({len(x0)})"
            )
        self.x0, self.v0 = x0, v0
        forcing = model.forcing
        if forcing is not None and not isinstance(forcing, Harmonic):  # Harmonics of several
            raise InvalidArgumentError(
                f"model.forcing = {forcing!r}: a response curve needs one wave component (a "
                "Harmonic)"
            )
        if model.parametric is not None:
            raise InvalidArgumentError(
                f"model.parametric = {model.parametric!r}: a response sweep varies the wave "
                "frequency alone, and which encounter frequency goes with each is the user's "
                "choice: run rm.sweep with params={'frequency': ..., 'parametric_frequency': "
                "...}, or rm.frequency_response (which keeps their ratio)"
            )
        if amplitude is None and forcing is None:
            raise InvalidArgumentError(
                "model.forcing = None: a response sweep needs a wave moment; give the model a "
                "rm.Harmonic forcing or pass amplitude="
            )
        m = finite_float("amplitude", amplitude) if amplitude is not None else forcing.amplitude  # type: ignore[union-attr]
        self.m = m
        self.phase = 0.0 if forcing is None else forcing.phase
        self.model = model
        if capsize_angle is None:
            angle = model.angle_of_vanishing_stability
            capsize_angle = angle if angle is not None and angle > 0 else None
        else:
            capsize_angle = finite_float("capsize_angle", capsize_angle)
        self.capsize = capsize_angle
        self._check_work(direction)

    def _check_work(self, direction: str | None) -> None:
        """Refuses, before any run, a run of more than ``MAX_STEPS`` steps or whose measured
        periods keep more states than ``DEFAULT_MAX_BYTES``: each run takes at least
        ``measure`` + 1 periods of ceil(T/dt) steps, whatever ``t_end``.
        """
        w = self.frequency
        lanes = len(self.x0)
        if direction is not None:
            plan = [(float(f), *self._periods(float(f), float(f))) for f in (w[0], w[-1])]
            runs = [(f, m * k, 2 * math.pi / f / m, self.measure * m, lanes) for f, m, k in plan]
        elif isinstance(self.model.restoring, Restoring):
            m, k = self._periods(float(w[0]), float(w[-1]))
            runs = [(float(w[0]), m * k, 2 * math.pi / m, self.measure * m, lanes * len(w))]
        else:
            h = min(self.dt, 2 * math.pi / float(w[-1]) / 8)
            kept = math.ceil((self.measure + 1) * 2 * math.pi / float(w[0]) / h - 1e-9)
            steps = max(math.ceil(self.t_end / h - 1e-9), kept)
            runs = [(float(w[0]), steps, h, kept, lanes * len(w))]
        for f, steps, h, kept, n in runs:
            if steps > MAX_STEPS:
                raise InvalidArgumentError(
                    f"frequency = {f:g}: a run there takes {steps:.3g} RK4 steps of dt = "
                    f"{self.dt:g} s (at least measure + 1 = {self.measure + 1} periods), more "
                    f"than a response sweep takes ({MAX_STEPS:.0e}): raise the lowest frequency "
                    "or dt"
                )
            size, _ = _rollcore.sweep_size(n, t_end=kept * h, dt=h, keep_every=1,
                                           max_bytes=2**62)  # fmt: skip
            if size > DEFAULT_MAX_BYTES:
                raise OutputTooLargeError(
                    f"frequency = {f:g}: the {self.measure} measured periods of a run there keep "
                    f"{kept + 1:.3g} states per run ({n} runs at once) at dt = {self.dt:g} s, "
                    f"{size / 2**30:.3g} GiB (more than {DEFAULT_MAX_BYTES / 2**30:.3g} GiB): "
                    "raise the lowest frequency or dt, or measure fewer periods"
                )

    def _periods(self, w_min: float, w_max: float) -> tuple[int, int]:
        """(steps per period, periods) covering t_end and dt at every frequency in range."""
        m = math.ceil(2 * math.pi / (w_min * self.dt) - 1e-9)
        k = max(math.ceil(self.t_end * w_max / (2 * math.pi) - 1e-9), self.measure + 1)
        return max(m, 8), k

    def _run(self, model: RollModel, x0: FloatArray, v0: FloatArray, period: float,
             m: int, k: int, params: dict[str, FloatArray] | None = None) -> Steady:  # fmt: skip
        """K periods of m steps from (x0, v0): transient, then ``measure`` kept periods."""
        h = period / m
        common: dict[str, Any] = {"dt": h, "capsize_angle": self.capsize, "progress": False,
                                  "params": params}  # fmt: skip
        first = sweep(model, x0, v0, t_end=(k - self.measure) * period, **common)
        last = sweep(model, first.x_end, first.v_end, t_end=self.measure * period,
                     keep_every=1, **common)  # fmt: skip
        # a state that overflowed (no capsize angle to stop it) left the well as surely
        capsized = np.isin(first.status, _CAPSIZED) | np.isin(last.status, _CAPSIZED)
        beyond = (first.status == OUT_OF_RANGE) | (last.status == OUT_OF_RANGE)
        assert last.x is not None and last.v is not None
        return measure_steady(last.x, last.v, h, m, self.rtol, capsized, last.x_end, last.v_end,
                              out_of_range=beyond)  # fmt: skip

    def _model_at(self, w: float) -> RollModel:
        return RollModel(self.model.damping, self.model.restoring, Harmonic(self.m, w, self.phase))

    def chain(self, frequencies: FloatArray, name: str, progress: bool | None) -> dict[str, Any]:
        """One up or down sweep of every initial state (one chain each)."""
        n = len(self.x0)
        x, v = self.x0.copy(), self.v0.copy()
        rows: list[dict[str, Any]] = []
        bar = _bar(progress, len(frequencies), name, self._work(frequencies, n))
        try:
            for w in frequencies:
                m, k = self._periods(w, w)
                got = self._run(self._model_at(float(w)), x, v, 2 * math.pi / w, m, k)
                rows.append(_rows(got, np.full(n, w), name, x, v))
                ended = got.capsized | got.out_of_range
                x = np.where(ended, self.x0, got.x_end)
                v = np.where(ended, self.v0, got.v_end)
                if bar is not None:
                    bar.update(1)
        finally:
            if bar is not None:
                bar.close()
        return {key: np.concatenate([r[key] for r in rows]) for key in rows[0]}

    def _work(self, frequencies: FloatArray, lanes: int) -> float:
        steps = sum(np.prod(self._periods(w, w)) for w in frequencies)
        return float(steps) * max(lanes, 64)

    def grid(self, progress: bool | None) -> dict[str, Any]:
        """Every frequency from every initial state, all in one frequency set: a polynomial
        model in the time τ = W·t (every period 2π, exact), any other (a GZ table) with one
        frequency and phase per lane (:meth:`_grid_lanes`).
        """
        del progress  # two sweep calls in all: their own progress bars serve
        w = self.frequency
        if isinstance(self.model.restoring, Restoring):
            return self._grid_scaled(w)
        return self._grid_lanes(w)

    def _grid_lanes(self, w: FloatArray) -> dict[str, Any]:
        """All frequencies in two sweep calls with a frequency (and phase) per lane, for a model
        that cannot be scaled into τ = W·t (a GZ table).

        Every lane steps with the common h <= dt, the transient up to t1 = n1·h, then the last
        S·h >= (measure + 1)·T_max kept at every step (the second call's wave phase per lane
        is φ + W·t1, so that the forcing runs on). A lane's measured periods end at its last
        whole period t* <= t1 + S·h (wave phase 0 again), resampled at m = ceil(T/dt) points a
        period by cubic Hermite interpolation with the slopes v and the model's acceleration:
        O(h⁴), about (W·h)⁴/384 relative, below 1e-8 at W·h <= 0.1.
        """
        n = len(self.x0)
        lanes_w = np.repeat(w, n)
        x0, v0 = np.tile(self.x0, len(w)), np.tile(self.v0, len(w))
        periods = 2 * math.pi / w
        h = min(self.dt, float(periods.min()) / 8)
        kept = math.ceil((self.measure + 1) * float(periods.max()) / h - 1e-9)
        first = max(math.ceil(max(self.t_end - kept * h, 0.0) / h - 1e-9), 0)
        t1 = first * h
        common: dict[str, Any] = {"dt": h, "capsize_angle": self.capsize, "progress": False}
        model = self._model_at(float(w[0]))  # the wave moment M; W and its phase per lane
        x1, v1 = x0, v0
        stopped = np.zeros(len(lanes_w), dtype=bool)
        beyond = np.zeros(len(lanes_w), dtype=bool)
        if first:
            run = sweep(model, x0, v0, t_end=t1,
                        params={"frequency": lanes_w, "phase": np.full_like(lanes_w, self.phase)},
                        **common)  # fmt: skip
            x1, v1 = run.x_end, run.v_end
            stopped, beyond = np.isin(run.status, _CAPSIZED), run.status == OUT_OF_RANGE
        phase = np.mod(self.phase + lanes_w * t1, 2 * math.pi)
        last = sweep(model, x1, v1, t_end=kept * h, keep_every=1,
                     params={"frequency": lanes_w, "phase": phase}, **common)  # fmt: skip
        stopped |= np.isin(last.status, _CAPSIZED)
        beyond |= last.status == OUT_OF_RANGE
        assert last.x is not None and last.v is not None
        parts = []
        for j, wj in enumerate(w):
            lanes = slice(j * n, (j + 1) * n)
            m = max(math.ceil(periods[j] / self.dt - 1e-9), 8)
            # the last whole period, measured from the start of the kept part
            end = math.floor((t1 + kept * h) / periods[j] + 1e-12) * periods[j] - t1
            s = end - periods[j] * (self.measure - np.arange(self.measure * m + 1) / m)
            x, v = self._resample(last.x[lanes], last.v[lanes], h, s, float(wj), phase[j * n])
            got = measure_steady(x, v, periods[j] / m, m, self.rtol, stopped[lanes],
                                 x[:, -1], v[:, -1], out_of_range=beyond[lanes])  # fmt: skip
            parts.append(_rows(got, np.full(n, wj), "grid", self.x0, self.v0))
        return {key: np.concatenate([p[key] for p in parts]) for key in parts[0]}

    def _resample(self, x: FloatArray, v: FloatArray, h: float, s: FloatArray, w: float,
                  phase: float) -> tuple[FloatArray, FloatArray]:  # fmt: skip
        """The states (x, v) at times s of the kept part (sampled every h): cubic Hermite
        interpolation of x with slopes v and of v with slopes x'' from the model (wave phase
        ``phase`` at time 0).
        """
        t = np.arange(x.shape[1]) * h
        with np.errstate(invalid="ignore", over="ignore"):
            a = (self.m * np.cos(w * t + phase) - self.model.damping.moment(v)
                 - self.model.restoring.moment(x))  # fmt: skip
        k = np.clip(np.floor(s / h + 1e-12).astype(np.int64), 0, x.shape[1] - 2)
        u = (s - t[k]) / h
        h00, h10 = (1 + 2 * u) * (1 - u) ** 2, u * (1 - u) ** 2
        h01, h11 = u * u * (3 - 2 * u), u * u * (u - 1)

        def hermite(y: FloatArray, dy: FloatArray) -> FloatArray:
            return np.asarray(h00 * y[:, k] + h10 * h * dy[:, k] + h01 * y[:, k + 1]
                              + h11 * h * dy[:, k + 1])  # fmt: skip

        return hermite(x, v), hermite(v, a)

    def _grid_scaled(self, w: FloatArray) -> dict[str, Any]:
        """All frequencies in one call, in τ = W·t: x_ττ + D(W·x_τ)/W² + R(x)/W² = M/W²·cos(τ + φ),
        i.e. per lane d1/W, d3·W, c_k/W², M/W² (d2 and s2 unchanged) and velocity v/W.
        """
        n = len(self.x0)
        lanes_w = np.repeat(w, n)
        x0, v0 = np.tile(self.x0, len(w)), np.tile(self.v0, len(w)) / lanes_w
        d, r = self.model.damping, self.model.restoring
        assert isinstance(r, Restoring)
        scaled = {"d1": d.linear / lanes_w, "d3": d.cubic * lanes_w, "c1": r.c1 / lanes_w**2,
                  "c3": r.c3 / lanes_w**2, "c5": r.c5 / lanes_w**2,
                  "amplitude": self.m / lanes_w**2}  # fmt: skip
        base = {"d1": d.linear, "d3": d.cubic, "c1": r.c1, "c3": r.c3, "c5": r.c5}
        params = {k: v for k, v in scaled.items() if k == "amplitude" or base[k] != 0.0}
        model = RollModel(Damping(d.linear, d.quadratic, d.cubic, d.square), r,
                          Harmonic(self.m, 1.0, self.phase))  # fmt: skip
        # in τ: m steps per 2π serve every lane's dt; k periods every lane's t_end
        m, k = self._periods(float(w.min()), float(w.max()))
        got = self._run(model, x0, v0, 2 * math.pi, m, k, params)
        got = got.with_velocity_scale(lanes_w)
        return _rows(got, lanes_w, "grid", np.tile(self.x0, len(w)), np.tile(self.v0, len(w)),
                     start=np.tile(np.arange(n), len(w)))  # fmt: skip


def _rows(got: Steady, w: FloatArray, name: str, x0: FloatArray, v0: FloatArray,
          start: NDArray[np.int64] | None = None) -> dict[str, Any]:  # fmt: skip
    n = len(w)
    return {
        "frequency": np.asarray(w, dtype=np.float64),
        "direction": np.full(n, name),
        "start": np.arange(n) if start is None else start,
        "x0": np.array(x0, dtype=np.float64),
        "v0": np.array(v0, dtype=np.float64),
        "amplitude": got.amplitude,
        "x_max": got.x_max,
        "x_min": got.x_min,
        "period_multiple": got.period_multiple,
        "steady": got.period_multiple > 0,
        "capsized": got.capsized,
        "x_end": got.x_end,
        "v_end": got.v_end,
        "out_of_range": got.out_of_range,
    }


def _bar(progress: bool | None, total: int, name: str, work: float) -> Any:
    from .._sweep import _want_progress

    if not _want_progress(progress, work):
        return None
    from .._optional import require

    tqdm = require("tqdm", "progress")
    return tqdm.tqdm(total=total, unit="frequency", desc=f"response sweep {name}", leave=False)
