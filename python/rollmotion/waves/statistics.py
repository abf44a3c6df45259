"""Statistics of a seaway sweep, each with its uncertainty.

- :func:`capsize_probability`: the probability of capsizing within the exposure, k of n
  trajectories, with the Clopper–Pearson interval (exact binomial: it covers at least the
  confidence asked, for every n and p);
- :func:`capsize_rate`: capsizes per hour of exposure, the exposure of each trajectory counted
  up to its capsize, with the exact Poisson (Garwood) interval;
- :func:`exceedance`: P(max |x| > θ) over the exposure for thresholds θ, each with its
  Clopper–Pearson interval (a capsized trajectory exceeds every θ);
- :func:`roll_spectrum`: the roll spectrum of the kept trajectories (Welch, averaged over them);
- :func:`significant_roll_amplitude`: 2·σx from the trajectories' roll rms, or the mean of the
  highest third of the kept records' amplitudes.
"""

from __future__ import annotations

import itertools
import math
import os
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _rollcore
from .._validation import (
    finite_array,
    finite_float,
    first_bad,
    float_array,
    index_text,
    integer,
    shown,
)
from ..errors import InvalidArgumentError, RangeWarning
from .spectra import Spectrum

if TYPE_CHECKING:
    import pandas
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "Estimate",
    "Exceedance",
    "capsize_probability",
    "capsize_rate",
    "clopper_pearson",
    "exceedance",
    "garwood",
    "roll_spectrum",
    "significant_roll_amplitude",
]

FloatArray = NDArray[np.float64]

# the largest count of events garwood takes: 2⁶³, far beyond any sweep, within a float's range
_MAX_COUNT = 2**63
# the most trials clopper_pearson takes: 2⁵³, beyond which neither the counts nor k/n and the
# interval's ends next to it are distinct floats (the ends of (n − 1)/n round to 1)
_MAX_TRIALS = 2**53
# a beta quantile whose CDF is off the level asked by more than this (relative to the smaller
# tail, q or 1 − q) is found again by bisection
_QUANTILE_TOLERANCE = 1e-10
# a Welch segment of fewer kept points than this is refused
_MIN_SEGMENT_POINTS = 8
# a Welch spectrum that peaks below its frequency of this index (fewer periods of the peak per
# segment) is flagged: too short a segment, whose removed mean takes the slow roll with it
_MIN_PEAK_BIN = 2


@dataclass(frozen=True)
class Estimate:
    """A statistic with its confidence interval.

    Attributes
    ----------
    value, low, high : float
        The estimate and its interval.
    confidence : float
        The interval's confidence level (0.95 for 95 %).
    count : int
        Events counted (capsizes), or trajectories used.
    exposure : float
        Trials (trajectories) for a probability; hours for a rate; trajectories otherwise.
    method : str
        How the interval was computed.
    """

    value: float
    low: float
    high: float
    confidence: float
    count: int
    exposure: float
    method: str

    def __str__(self) -> str:
        return (
            f"{self.value:.4g} ({self.confidence:.0%} interval {self.low:.4g} .. "
            f"{self.high:.4g}; {self.method})"
        )


def _confidence(confidence: Any) -> float:
    c = finite_float("confidence", confidence)
    if not 0 < c < 1:
        raise InvalidArgumentError(f"confidence = {c}: must be in (0, 1), e.g. 0.95")
    return c


def _whole(value: Any) -> Any:
    """A float of integral value (3.0, np.float64(7): a count summed from a float column) as
    the int it is; anything else as it is, for :func:`integer` to take or refuse by name.
    """
    if (
        isinstance(value, float | np.floating)
        and math.isfinite(value)
        and float(value).is_integer()
    ):
        return int(value)
    return value


def _trials(n: ArrayLike) -> NDArray[np.float64]:
    """``n`` as an array of integers from 1 to 2⁵³, or an error naming the first that is not."""
    try:
        scalar = np.ndim(n) == 0
    except ValueError:  # a ragged sequence: float_array names it
        scalar = False
    if scalar:
        return np.asarray(float(integer("n", _whole(n), low=1, high=_MAX_TRIALS)))
    counts = float_array("n", n, ndim=None, finite=True)
    index = first_bad((counts != np.floor(counts)) | (counts < 1) | (counts > _MAX_TRIALS))
    if index is not None:
        value = counts[index]
        limit = f" <= 2**53 = {_MAX_TRIALS}" if value > _MAX_TRIALS else " >= 1"
        raise InvalidArgumentError(
            f"n{index_text(index)} = {_count(value)}: must be an integer{limit}"
        )
    return counts


def _successes(k: ArrayLike, n: NDArray[np.float64]) -> NDArray[np.float64]:
    """``k`` as an array of integers in [0, n] (broadcast with ``n``), or an error naming the
    first that is not.
    """
    counts = float_array("k", k, ndim=None, finite=True)
    try:
        counts, trials = np.broadcast_arrays(counts, n)
    except ValueError:
        raise InvalidArgumentError(
            f"k has the shape {counts.shape} and n {n.shape}: they must broadcast"
        ) from None
    index = first_bad((counts != np.floor(counts)) | (counts < 0) | (counts > trials))
    if index is not None:
        where = index_text(index)
        raise InvalidArgumentError(
            f"k{where} = {_count(counts[index])}: must be an integer from 0 to "
            f"n{where if np.ndim(n) else ''} = {_count(trials[index])}"
        )
    return counts


def _count(value: float) -> str:
    """A count as it was given: 3 for 3.0, and other values as they are."""
    value = float(value)
    return str(int(value)) if value.is_integer() else shown(value)


def clopper_pearson(k: ArrayLike, n: ArrayLike, confidence: float = 0.95) -> tuple[Any, Any]:
    """The Clopper–Pearson interval of a binomial proportion k/n (elementwise in k and n).

    .. math:: [B(\\alpha/2;\\ k, n - k + 1),\\ B(1 - \\alpha/2;\\ k + 1, n - k)]

    B the quantile of the beta distribution, α = 1 − confidence; the low end is 0 at k = 0 and
    the high end 1 at k = n.

    Parameters
    ----------
    k : array_like of int
        Successes (capsizes, exceedances), 0 <= k <= n.
    n : int or array_like of int
        Trials (realisations), from 1 to 2⁵³; broadcast with ``k`` (one count per bin, say).
    confidence : float
        The interval's confidence level, in (0, 1).

    Returns
    -------
    low, high : ndarray or float
        The interval's ends, of the shape of ``k`` and ``n`` broadcast.

    Raises
    ------
    InvalidArgumentError
        ``n`` not integers from 1 to 2⁵³, ``k`` not integers from 0 to n, shapes that do not
        broadcast, ``confidence`` not in (0, 1).

    Notes
    -----
    The beta quantiles are scipy's, checked against the beta CDF and found again by bisection
    where scipy's inverse is off (it floors at 2⁻⁵⁶ and fails for k of hundreds against n of
    1e9 and more); the ends are then within an ulp of the exact interval (and for k = 0 equal
    the closed form 1 − (α/2)^(1/n)).
    """
    alpha = 1.0 - _confidence(confidence)
    trials = _trials(n)
    k_arr = _successes(k, trials)
    trials = np.broadcast_to(trials, k_arr.shape)
    some, short = k_arr > 0, k_arr < trials
    low, high = np.zeros(k_arr.shape), np.ones(k_arr.shape)
    low[some] = _beta_quantile(alpha / 2, k_arr[some], trials[some] - k_arr[some] + 1)
    high[short] = _beta_quantile(
        alpha / 2, k_arr[short] + 1, trials[short] - k_arr[short], upper=True
    )
    # within an ulp of k/n (n near 2⁵³) the rounded ends keep their order and stay off 0 and 1
    p = k_arr / trials
    low[some] = np.minimum(low[some], p[some])
    high[short] = np.minimum(np.maximum(high[short], p[short]), np.nextafter(1.0, 0.0))
    return (low[()], high[()]) if low.ndim == 0 else (low, high)


def _beta_quantile(
    level: float, a: FloatArray, b: FloatArray, *, upper: bool = False
) -> FloatArray:
    """The x of Beta(a, b) with I_x(a, b) = ``level`` (or, ``upper``, 1 − I_x(a, b) = ``level``:
    the upper tail, so that 1 − α/2 does not round), elementwise.

    scipy's inverse (``betaincinv``, ``betainccinv``: boost's ``ibeta_inv``) is checked
    against the CDF, which is accurate; where it is off (for b far above a it floors at 2⁻⁵⁶,
    or lands where the CDF is 1: I_x(1000, 1e10) = 0.025 at x = 9.39e-8, not its 2.38e-7), x is
    found again by bisection on the floats' bits (at most 64 CDFs of the elements concerned):
    the smallest float whose lower tail reaches ``level`` (or whose upper tail falls to it).
    """
    from scipy.special import betainc, betaincc, betainccinv, betaincinv

    tail = betaincc if upper else betainc
    with np.errstate(all="ignore"):
        x = np.asarray((betainccinv if upper else betaincinv)(a, b, level), dtype=np.float64)
        off = ~(np.abs(tail(a, b, x) - level) <= _QUANTILE_TOLERANCE * level)
    if not off.any():
        return x
    a_off, b_off = a[off], b[off]
    lo = np.zeros(a_off.shape, dtype=np.int64)  # the bits of 0.0: I = 0
    hi = np.full(a_off.shape, np.float64(1.0).view(np.int64))  # of 1.0: I = 1
    while np.any(hi - lo > 1):
        mid = lo + (hi - lo) // 2
        with np.errstate(all="ignore"):
            value = tail(a_off, b_off, mid.view(np.float64))
        below = value > level if upper else value < level  # the quantile lies above mid
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    x[off] = hi.view(np.float64)
    return x


def garwood(k: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact interval of a Poisson mean from k events (Garwood, 1936).

    .. math:: [\\chi^2(\\alpha/2;\\ 2k)/2,\\ \\chi^2(1 - \\alpha/2;\\ 2k + 2)/2]

    Parameters
    ----------
    k : int
        Events counted (capsizes), >= 0.
    confidence : float
        The interval's confidence level, in (0, 1).

    Returns
    -------
    low, high : float
        The interval of the mean number of events.

    Raises
    ------
    InvalidArgumentError
        ``k`` not an integer >= 0, ``confidence`` not in (0, 1).
    """
    from scipy.stats import chi2

    alpha = 1.0 - _confidence(confidence)
    events = float(integer("k", _whole(k), low=0, high=_MAX_COUNT))  # scipy takes floats
    low = 0.0 if events == 0 else float(chi2.ppf(alpha / 2, 2 * events)) / 2.0
    high = float(chi2.ppf(1 - alpha / 2, 2 * events + 2)) / 2.0
    return low, high


def _capsize_angle(result: Any) -> float:
    angle = getattr(result, "capsize_angle", None)
    if angle is None:
        raise InvalidArgumentError(
            "result: the sweep had no capsize_angle, so it counted no capsizes; run it with one"
        )
    return float(angle)


def _events(result: Any) -> NDArray[np.bool_]:
    """Capsized trajectories; those whose state diverged or that left a GZ table count too,
    with a warning.
    """
    if getattr(result, "status", None) is None:
        raise InvalidArgumentError(
            f"result = {shown(result)}: must be a SweepResult (from rollmotion.sweep); it has no "
            "status"
        )
    status = np.asarray(result.status)
    diverged = int(np.count_nonzero(status == _rollcore.NON_FINITE))
    if diverged:
        warnings.warn(
            f"{diverged} trajectories stopped with a non-finite state; they are counted as "
            "capsized (they left every bounded state)",
            RangeWarning,
            stacklevel=3,
        )
    beyond = int(np.count_nonzero(status == _rollcore.OUT_OF_RANGE))
    if beyond:
        warnings.warn(
            f"{beyond} trajectories heeled beyond the last angle of the GZ table before the "
            "capsize angle; they are counted as capsized (give a capsize_angle inside the "
            "table, or extend the table to the angle of vanishing stability)",
            RangeWarning,
            stacklevel=3,
        )
    return np.isin(status, (_rollcore.CAPSIZED, _rollcore.NON_FINITE, _rollcore.OUT_OF_RANGE))


def _exposure(result: Any) -> float:
    t_end = getattr(result, "t_end", None)
    if t_end is None:
        raise InvalidArgumentError("result: does not say its exposure (t_end); pass a SweepResult")
    return float(t_end)


def capsize_probability(result: Any, *, confidence: float = 0.95) -> Estimate:
    """The probability of capsizing within the sweep's exposure (0..t_end), k/n.

    Parameters
    ----------
    result : SweepResult
        A sweep run with a ``capsize_angle`` (over a seaway: each trajectory one realisation).
    confidence : float
        Of the Clopper–Pearson interval, in (0, 1).

    Returns
    -------
    Estimate
        ``value`` k/n, ``low``, ``high``, ``count`` k, ``exposure`` n.

    Warns
    -----
    RangeWarning
        Trajectories that stopped with a non-finite state or beyond the last angle of a GZ
        table: they are counted as capsized.

    Raises
    ------
    InvalidArgumentError
        A result without a capsize angle or without trajectories, a bad confidence.
    """
    _capsize_angle(result)
    events = _events(result)
    n = len(events)
    if n == 0:
        raise InvalidArgumentError("result: has no trajectories")
    k = int(np.count_nonzero(events))
    low, high = clopper_pearson(k, n, confidence)
    return Estimate(k / n, float(low), float(high), confidence, k, float(n), "Clopper-Pearson")


def capsize_rate(result: Any, *, confidence: float = 0.95, warmup: float = 0.0) -> Estimate:
    """Capsizes per hour: k events over the exposure Σ_j (min(t_capsize_j, t_end) − warmup).

    Each trajectory is exposed from ``warmup`` until it capsizes or the run ends; a capsize is a
    Poisson event of a constant rate (a stationary sea after the start-up transient), and the
    interval is Garwood's exact Poisson interval divided by the exposure.

    Parameters
    ----------
    result : SweepResult
        A sweep with a ``capsize_angle``.
    confidence : float
        Of the interval, in (0, 1).
    warmup : float
        Seconds at the start that are not counted (the transient from the initial state);
        trajectories that capsized before it are left out.

    Returns
    -------
    Estimate
        ``value`` in 1/h, ``count`` k, ``exposure`` in hours.

    Warns
    -----
    RangeWarning
        Trajectories that stopped with a non-finite state or beyond the last angle of a GZ
        table: they are counted as capsized.

    Raises
    ------
    InvalidArgumentError
        No capsize angle, ``warmup`` outside [0, t_end), a bad confidence.
    """
    _capsize_angle(result)
    t_end = _exposure(result)
    warmup = finite_float("warmup", warmup)
    if not 0 <= warmup < t_end:
        raise InvalidArgumentError(f"warmup = {warmup}: must be in [0, t_end = {t_end}) (s)")
    events = _events(result)
    t_stop = np.where(events, np.asarray(result.t_capsize, dtype=np.float64), t_end)
    # non-finite and out-of-range runs record no crossing time: exposed until t_end (the rate
    # is then low by at most their share of the exposure; _events warns of them)
    t_stop = np.where(np.isnan(t_stop), t_end, t_stop)
    exposed = t_stop > warmup
    hours = float(np.sum(t_stop[exposed] - warmup)) / 3600.0
    if hours <= 0:
        raise InvalidArgumentError("result: no exposure after the warm-up")
    k = int(np.count_nonzero(events & exposed))
    low, high = garwood(k, confidence)
    return Estimate(k / hours, low / hours, high / hours, confidence, k, hours, "Garwood (Poisson)")


@dataclass(frozen=True, eq=False)
class Exceedance:
    """P(max |x| > θ) over the exposure, for each threshold θ, with Clopper–Pearson intervals.

    Attributes
    ----------
    threshold : ndarray
        θ (rad).
    probability, low, high : ndarray
        The estimate and its interval at each θ.
    count : ndarray of int
        Trajectories that exceeded θ (capsized ones exceed every θ).
    trials : int
        Trajectories in all.
    confidence : float
    capsize_angle : float or None
    """

    threshold: FloatArray
    probability: FloatArray
    low: FloatArray
    high: FloatArray
    count: NDArray[np.int64]
    trials: int
    confidence: float
    capsize_angle: float | None = None

    def columns(self) -> dict[str, NDArray[Any]]:
        """The arrays by name, θ first."""
        return {
            "threshold": self.threshold,
            "probability": self.probability,
            "low": self.low,
            "high": self.high,
            "count": self.count,
        }

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame indexed by the threshold (needs pandas)."""
        from .._optional import require

        pd = require("pandas", "pandas")
        return pd.DataFrame(self.columns()).set_index("threshold")

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes the columns as CSV, atomically.

        Parameters
        ----------
        path : path-like
            The file to write.

        Raises
        ------
        OSError
            ``path`` cannot be written.
        """
        from .._files import atomic_write_text

        columns = self.columns()
        rows = [",".join(columns)]
        rows += [",".join(map(repr, row)) for row in zip(*(c.tolist() for c in columns.values()))]
        atomic_write_text(path, "\n".join(rows) + "\n")

    def plot(
        self, path: str | os.PathLike[str] | None = None, ax: Axes | None = None, **kwargs: Any
    ) -> Figure:
        """The exceedance curve with its band (needs matplotlib); see
        :func:`rollmotion.plotting.waves.exceedance`.

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes instead of a new figure.
        **kwargs
            Passed to the plotting function (``label``, matplotlib line keywords).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from ..plotting.waves import exceedance as plot_exceedance

        return plot_exceedance(self, path, ax, **kwargs)


def exceedance(result: Any, thresholds: ArrayLike, *, confidence: float = 0.95) -> Exceedance:
    """The probability that the largest roll of a trajectory over the exposure exceeds θ.

    The intervals are pointwise: each holds its θ's probability with the stated confidence, the
    band as a whole less often (the estimates at neighbouring θ share their trajectories).

    Parameters
    ----------
    result : SweepResult
        Its ``max_abs_x`` (and status: a capsized trajectory exceeds every θ, so above the
        capsize angle the exceedance is the capsize probability).
    thresholds : array_like
        θ (rad), finite.
    confidence : float
        Of the Clopper–Pearson intervals, in (0, 1).

    Returns
    -------
    Exceedance

    Warns
    -----
    RangeWarning
        Trajectories that stopped with a non-finite state or beyond the last angle of a GZ
        table: they are counted as capsized.

    Raises
    ------
    InvalidArgumentError
        A non-finite threshold, not a SweepResult, a result without trajectories, a bad
        confidence.
    """
    theta = finite_array("thresholds", thresholds)
    if getattr(result, "max_abs_x", None) is None:
        raise InvalidArgumentError(
            f"result = {shown(result)}: must be a SweepResult (from rollmotion.sweep); it has no "
            "max_abs_x"
        )
    max_abs = np.asarray(result.max_abs_x, dtype=np.float64)
    n = len(max_abs)
    if n == 0:
        raise InvalidArgumentError("result: has no trajectories")
    exceeded = _events(result)[:, None] | (max_abs[:, None] > theta[None, :])
    count = exceeded.sum(axis=0).astype(np.int64)
    low, high = clopper_pearson(count, n, confidence)
    return Exceedance(
        threshold=theta,
        probability=count / n,
        low=np.asarray(low, dtype=np.float64),
        high=np.asarray(high, dtype=np.float64),
        count=count,
        trials=n,
        confidence=confidence,
        capsize_angle=getattr(result, "capsize_angle", None),
    )


def _sweep_result(result: Any) -> None:
    """Refuses what is not shaped like a SweepResult: a status per trajectory and, when kept,
    x as (trajectories, times) (a Trajectory's x is one row, a LinearResponse has no status).
    """
    status, x = getattr(result, "status", None), getattr(result, "x", None)
    if status is None or np.ndim(status) != 1 or (x is not None and np.ndim(x) != 2):
        raise InvalidArgumentError(
            f"result = {shown(result)}: must be a SweepResult (from rollmotion.sweep, with "
            "sea=...): a status per trajectory, and x of (trajectories, times) when kept"
        )


def _kept(result: Any, warmup: float) -> tuple[FloatArray, FloatArray, float]:
    """The kept rows of the trajectories that ran to the end, after ``warmup``, and their step."""
    _sweep_result(result)
    if getattr(result, "x", None) is None:
        raise InvalidArgumentError(
            "result: has no kept trajectories; run the sweep with keep_every"
        )
    t = np.asarray(result.t, dtype=np.float64)
    x = np.asarray(result.x, dtype=np.float64)
    if len(t) > 2 and not np.isclose(t[-1] - t[-2], t[1] - t[0], rtol=1e-9):
        t, x = t[:-1], x[:, :-1]  # a last, shorter step
    keep = t >= warmup
    t, x = t[keep], x[:, keep]
    whole = ~np.isnan(x).any(axis=1)
    if len(t) < 16 or not whole.any():
        raise InvalidArgumentError(
            f"result: {int(whole.sum())} complete kept trajectories of {len(t)} points after the "
            f"warm-up of {warmup:g} s; need at least one of 16 points"
        )
    return t, x[whole], float(t[1] - t[0])


def roll_spectrum(result: Any, *, warmup: float = 0.0, segment: float | None = None) -> Spectrum:
    """The roll spectrum of the kept trajectories by Welch's method, averaged over them.

    Parameters
    ----------
    result : SweepResult
        A sweep with ``keep_every``; trajectories that stopped (capsized) are left out.
    warmup : float
        Seconds at the start left out (the transient from the initial state).
    segment : float, optional
        Welch segment length (s), at least 8 kept points; by default a quarter of the record
        after the warm-up. Longer segments resolve the roll resonance more finely and average
        less.

    Returns
    -------
    Spectrum
        S_x(ω) in rad²·s/rad against ω in rad/s (scipy.signal.welch's one-sided density per Hz,
        divided by 2π), Hann windows overlapping by half, the mean removed.

    Warns
    -----
    RangeWarning
        The spectrum peaks at its first or second frequency: a segment that holds fewer than
        2 periods of the roll (the mean of each segment, removed, takes the slow part of the
        roll with it, and m0 falls short of the records' variance).

    Raises
    ------
    InvalidArgumentError
        No kept trajectories, too few points, a segment longer than the record or of fewer
        than 8 kept points.
    """
    from scipy.signal import welch

    warmup = finite_float("warmup", warmup)
    t, x, step = _kept(result, warmup)
    duration = t[-1] - t[0]
    seconds = duration / 4.0 if segment is None else finite_float("segment", segment)
    if not 0 < seconds <= duration:
        raise InvalidArgumentError(
            f"segment = {seconds}: must be in (0, {duration:g}] s (the record after the warm-up)"
        )
    points = round(seconds / step)
    if segment is not None and points < _MIN_SEGMENT_POINTS:
        raise InvalidArgumentError(
            f"segment = {seconds:g}: holds {points} kept points ({step:g} s apart); needs at "
            f"least {_MIN_SEGMENT_POINTS} (>= {_MIN_SEGMENT_POINTS * step:g} s, and several roll "
            "periods to resolve the resonance)"
        )
    nperseg = max(_MIN_SEGMENT_POINTS, points)
    f, p = welch(x, fs=1.0 / step, nperseg=min(nperseg, x.shape[1]), axis=1)
    density = p.mean(axis=0) / (2.0 * math.pi)
    out = Spectrum(2.0 * math.pi * f, density, quantity="roll angle (Welch)", unit="rad²·s/rad",
                   parameters={"trajectories": float(len(x)), "segment": seconds})  # fmt: skip
    peak = int(np.argmax(density))
    if peak < _MIN_PEAK_BIN:
        variance = float(np.mean(np.var(x, axis=1)))
        warnings.warn(
            f"roll_spectrum: segments of {nperseg * step:g} s hold fewer than {_MIN_PEAK_BIN} "
            f"periods of the spectrum's peak (its frequency {peak} of {len(f)}, "
            f"{2 * math.pi * f[peak]:.4g} rad/s), which they do not resolve: its m0 = "
            f"{out.m0:.4g} rad² against the records' variance {variance:.4g} rad²; give a longer "
            "segment",
            RangeWarning,
            stacklevel=2,
        )
    return out


def _amplitudes_one_third(row: FloatArray) -> float:
    """The mean of the highest third of the zero up-crossing amplitudes (max − min)/2."""
    row = row - row.mean()
    up = np.flatnonzero((row[:-1] < 0) & (row[1:] >= 0))
    if len(up) < 4:
        return math.nan
    amplitudes = np.array(
        [(row[a:b].max() - row[a:b].min()) / 2.0 for a, b in itertools.pairwise(up)]
    )
    amplitudes.sort()
    return float(amplitudes[-max(1, len(amplitudes) // 3) :].mean())


def significant_roll_amplitude(
    result: Any,
    *,
    method: Literal["rms", "peaks"] = "rms",
    confidence: float = 0.95,
    warmup: float = 0.0,
) -> Estimate:
    """The significant roll amplitude φ1/3 (rad), with a confidence interval over trajectories.

    Parameters
    ----------
    result : SweepResult
        A seaway sweep.
    method : {"rms", "peaks"}
        "rms": 2·√(mean of roll_rms²) over the trajectories that ran to the end (the
        convention; the highest third of a narrow-band Gaussian roll's Rayleigh amplitudes
        averages 2.0022·σx, 0.11 % more; the interval by the delta method on the mean square).
        "peaks": the mean of the highest third of the zero up-crossing amplitudes of each kept
        record (after ``warmup``), averaged over trajectories, with a Student-t interval.
    confidence : float
        Of the interval, in (0, 1).
    warmup : float
        For "peaks": seconds left out at the start.

    Returns
    -------
    Estimate

    Raises
    ------
    InvalidArgumentError
        An unknown method, a result without roll_rms (not a seaway sweep) or without kept
        trajectories (for "peaks"), fewer than 2 complete trajectories.
    """
    from scipy.stats import norm
    from scipy.stats import t as student

    c = _confidence(confidence)
    _sweep_result(result)
    if method == "rms":
        rms = getattr(result, "roll_rms", None)
        if rms is None:
            raise InvalidArgumentError("result: has no roll_rms (a sweep with sea=...)")
        complete = np.asarray(result.status) == 0
        ms = np.asarray(rms, dtype=np.float64)[complete] ** 2
        n = len(ms)
        if n < 2:
            raise InvalidArgumentError(f"result: {n} complete trajectories; need at least 2")
        mean, sem = float(ms.mean()), float(ms.std(ddof=1) / math.sqrt(n))
        z = float(norm.ppf(0.5 + c / 2))
        low, high = max(mean - z * sem, 0.0), mean + z * sem
        return Estimate(2 * math.sqrt(mean), 2 * math.sqrt(low), 2 * math.sqrt(high), c, n,
                        float(n), "2·rms, delta method")  # fmt: skip
    if method != "peaks":
        raise InvalidArgumentError(f"method = {method!r}: must be 'rms' or 'peaks'")
    _, x, _ = _kept(result, finite_float("warmup", warmup))
    values = np.array([_amplitudes_one_third(row) for row in x])
    values = values[np.isfinite(values)]
    n = len(values)
    if n < 2:
        raise InvalidArgumentError(f"result: {n} records with enough cycles; need at least 2")
    mean, sem = float(values.mean()), float(values.std(ddof=1) / math.sqrt(n))
    q = float(student.ppf(0.5 + c / 2, n - 1))
    return Estimate(mean, mean - q * sem, mean + q * sem, c, n, float(n), "highest third, t")
