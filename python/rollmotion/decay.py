"""Roll-decay analysis: peaks, logarithmic decrement, damping ratio and periods of a free decay.

.. math::

    \\delta_i = \\ln\\frac{A_i}{A_{i+2}},\\qquad
    \\zeta_i = \\frac{\\delta_i}{\\sqrt{4\\pi^2 + \\delta_i^2}},\\qquad
    T_{d,i} = t_{i+2} - t_i,\\qquad T_{n,i} = T_{d,i}\\sqrt{1 - \\zeta_i^2}

for the peaks ``A_i = |x(t_i) - offset|`` of alternating sign (so ``i, i+2`` are successive peaks
of the same sign: one cycle). These are the textbook relations of a linear damped oscillator
that the paper's Eq. (24) garbles (see ERRATA). For a nonlinear decay ζ depends on the amplitude:
the equivalent linear damping of the energy method (Bass and Haddara) is, per cycle,

.. math::

    \\zeta_{eq}(A) = \\frac{d_1}{2\\omega} + \\frac{4}{3\\pi} d_2 A + \\frac{3}{8} d_3 \\omega A^2

for ``D(v) = d1·v + d2·|v|·v + d3·v³``, which :func:`rollmotion.identify` uses to start its fit.

The method (the steps are in ``rollmotion._peaks``): a rough period from crossings of a wide
band about the mean; a Savitzky–Golay smoothing over a quarter period; an AR(1) noise model
from what the smoothing removes; the release, at the largest swing between extremes; the
extremes of the smoothed record, maxima and minima alternately and at least half a period
apart (so noise makes no spurious peaks); each refined below the sampling step by a local
quartic least-squares fit on the record itself; the offset of the mean angle from successive
peaks (exact for a geometric decay); and the peaks kept down to a floor set by their own error.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._decay_analysis import DecayAnalysis
from ._decay_peaks import MIN_SAMPLES_PER_PERIOD, Peaks, Signal, peaks_after
from ._peaks import release_index
from ._validation import finite_array, finite_float
from .errors import InvalidArgumentError, RangeWarning

__all__ = ["DecayAnalysis", "analyze", "find_release"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


# -- input ---------------------------------------------------------------------------------------
def as_record(t: Any, x: Any = None) -> tuple[FloatArray, FloatArray]:
    """``(t, x)`` as float arrays, from two array-likes or from one pandas Series indexed by time.

    Checks that both are finite, of the same length, and that t increases strictly; and that a
    Series is not indexed by sample numbers (integers of step 1, pandas' default RangeIndex).
    """
    if x is None:
        index = getattr(t, "index", None)
        if index is None or not hasattr(t, "to_numpy"):
            raise InvalidArgumentError(
                "x is missing: pass (t, x), or one pandas Series indexed by time"
            )
        _check_time_index(index)
        t, x = np.asarray(index, dtype=np.float64), t.to_numpy(dtype=np.float64)
    t_array = finite_array("t", t)
    x_array = finite_array("x", x)
    if t_array.shape != x_array.shape:
        raise InvalidArgumentError(
            f"t and x: must have the same length, have {t_array.size} and {x_array.size}"
        )
    steps = np.diff(t_array)
    bad = np.flatnonzero(steps <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        raise InvalidArgumentError(
            f"t[{i}] = {t_array[i]}: times must increase strictly (t[{i - 1}] = {t_array[i - 1]})"
        )
    return t_array, x_array


def _check_time_index(index: Any) -> None:
    """An error when a Series' index holds integers of step 1: sample numbers (the RangeIndex
    that ``pandas.read_csv`` gives), which read as seconds would scale every period.
    """
    values = np.asarray(index)
    if values.dtype.kind not in "iu" or values.size < 2 or np.any(np.diff(values) != 1):
        return
    raise InvalidArgumentError(
        f"x: a pandas Series indexed by {values[0]}, {values[1]}, ..., {values[-1]} (a "
        f"{type(index).__name__} of step 1): sample numbers, not times in s; set the time "
        "column as the index (df.set_index('time')['phi']), or pass (t, x) (for a record "
        "sampled every second, t = series.index.astype(float))"
    )


#: The largest angle (rad) of a ship that stays upright; a record beyond it is not in radians.
UPRIGHT_LIMIT = 0.5 * math.pi


def warn_if_not_radians(x: FloatArray, name: str = "x", stacklevel: int = 3) -> None:
    """A :class:`~rollmotion.RangeWarning` when ``x`` holds angles beyond π/2: they cannot be
    radians of a ship that stays upright (a record in degrees read as radians, most often).
    """
    largest = float(np.max(np.abs(x))) if x.size else 0.0
    if largest > UPRIGHT_LIMIT:
        warnings.warn(
            f"{name}: angles up to {largest:.4g} exceed π/2 = 1.571 rad, which a ship that "
            f"stays upright never reaches ({math.degrees(largest):.4g} deg if they were "
            "radians): is the record in degrees? Read it with units='deg' "
            "(rm.io.read_decay(..., units='deg'), rollmotion fit --units deg) or pass "
            "np.radians(x)",
            RangeWarning,
            stacklevel=stacklevel,
        )


#: Times within this fraction of a step of a uniform grid are a uniformly sampled record.
UNIFORM_TOLERANCE = 1e-6


def uniform_record(
    t: FloatArray, x: FloatArray
) -> tuple[FloatArray, FloatArray, float, str | None]:
    """The record on a uniform grid ``t0 + i·h``, h the mean step: as it is (its own times)
    when it already is one (within 1e-6 of a step), otherwise interpolated onto it by a cubic
    spline; with a note saying so (None when not resampled). A record of fewer than two
    samples is returned as it is (its length is refused downstream, by name).
    """
    if t.size < 2:
        return t, x, 0.0, None
    h = float(t[-1] - t[0]) / (t.size - 1)
    grid = t[0] + h * np.arange(t.size)
    deviation = float(np.max(np.abs(t - grid)))
    if deviation <= UNIFORM_TOLERANCE * h:
        return t, x, h, None
    from scipy.interpolate import CubicSpline

    note = (f"the record is not uniformly sampled (times up to {deviation:.3g} s off a grid of "
            f"{h:.6g} s): interpolated onto that grid by a cubic spline")  # fmt: skip
    return grid, np.asarray(CubicSpline(t, x)(grid)), h, note


def warn_of_gaps(t: FloatArray, analysis: DecayAnalysis, stacklevel: int = 3) -> None:
    """A :class:`~rollmotion.RangeWarning` when the raw times ``t`` of a resampled record have
    a gap after the release longer than T_d/12: coarser there than the analysis accepts, so
    the spline, not the record, makes the peaks near it.
    """
    after = t[np.searchsorted(t, analysis.t_start) :]
    if after.size < 2:
        return
    steps = np.diff(after)
    i = int(np.argmax(steps))
    limit = analysis.damped_period / MIN_SAMPLES_PER_PERIOD
    if steps[i] > limit:
        warnings.warn(
            f"t: a gap of {steps[i]:.4g} s in the record after t = {after[i]:.6g} s, longer "
            f"than T_d/{MIN_SAMPLES_PER_PERIOD} = {limit:.4g} s (T_d = "
            f"{analysis.damped_period:.4g} s): the record is interpolated through it and the "
            "peaks near it are the spline's guess",
            RangeWarning,
            stacklevel=stacklevel,
        )


# -- the analysis --------------------------------------------------------------------------------
def analyze(
    t: ArrayLike,
    x: ArrayLike | None = None,
    *,
    t_start: float | str | None = "auto",
    min_amplitude: float | None = None,
) -> DecayAnalysis:
    """Peaks, logarithmic decrement, damping ratio and periods of a free roll decay.

    Parameters
    ----------
    t, x : array_like or pandas.Series
        Times (s, strictly increasing) and roll angles (rad; any unit works, but angles beyond
        π/2 warn, as a record in degrees read as radians does) of the record; or a single
        pandas Series of angles indexed by time (s, not sample numbers), as
        ``analyze(series)``. At least 12 samples per period; a record that is not uniformly
        sampled (dropped samples, jittered times) is interpolated by a cubic spline onto a
        uniform grid of its mean step (``DecayAnalysis.resampled`` then says so).
    t_start : "auto", float or None
        The release (s). "auto" (default) finds it: of the largest swing between successive
        extremes, its first extreme (or the second when that lies farther from the mean), at
        the end of a hold if there is one. A float starts the analysis there; None at the first
        sample.
    min_amplitude : float, optional
        Peaks smaller than this (after the offset is removed, in the record's unit) are
        ignored, and so is everything after the first of them. Default: the largest of five
        times the noise left in a refined peak (``DecayAnalysis.peak_error``), eight times
        the noise left in the smoothed record, and 1e-3 of the release amplitude. The peaks
        also stop at a gap (a half-cycle lost in the noise). Must be >= 0.

    Returns
    -------
    DecayAnalysis

    Raises
    ------
    InvalidArgumentError
        A bad record, or one that is too short, too noisy or not a decay; the message says what
        was found: too few peaks above the floor (with the noise against the release
        amplitude), amplitudes that grow, too few samples per period. A Series indexed by
        sample numbers (integers of step 1, such as pandas' default RangeIndex) instead of
        times.

    Warns
    -----
    RangeWarning
        Angles beyond π/2 (not radians of a ship that stays upright). A gap in the times after
        the release longer than a twelfth of the damped period (the coarsest sampling the
        analysis takes): the resampled record there is the spline's guess.

    Notes
    -----
    The noise is modelled as AR(1) (white, or the output of a first-order low-pass sensor);
    ``noise`` is its standard deviation per sample and ``noise_correlation_time`` its
    correlation time. Records were analysed with white and low-pass filtered noise of 2, 5 and
    10 % of the amplitude (tests/test_decay_noise.py states the accuracy reached).

    Examples
    --------
    >>> import numpy as np, rollmotion as rm
    >>> t = np.arange(0, 60, 0.01)
    >>> x = 0.2 * np.exp(-0.05 * t) * np.cos(2.0 * t)
    >>> decay = rm.decay.analyze(t, x)
    >>> round(decay.damped_period, 4), round(decay.damping_ratio, 4)
    (3.1416, 0.025)
    """
    t_all, x_all = as_record(t, x)
    warn_if_not_radians(x_all)
    # The smoothing, the noise model and the peak refinement work in samples: a record with
    # dropped samples or jittered times is first put on a uniform grid (2 % of samples dropped
    # put the peaks 0.7 % of a period off, and ζ and T_d 1e-3 off, when analysed as it was).
    *_, result = analyze_resampled(t_all, x_all, t_start=t_start, min_amplitude=min_amplitude)
    return result


def analyze_resampled(
    t: FloatArray,
    x: FloatArray,
    *,
    t_start: Any,
    min_amplitude: float | None,
    stacklevel: int = 3,
) -> tuple[FloatArray, FloatArray, float, str | None, DecayAnalysis]:
    """:func:`analyze_record` of the record put on a uniform grid by :func:`uniform_record`:
    the grid's times and angles, its step, the resampling note (None when the record already
    was uniform) and the analysis, marked ``resampled`` and with :func:`warn_of_gaps`'s
    warning when it was not (``stacklevel`` counted from the caller, as ``warnings.warn``).
    """
    t_grid, x_grid, h, note = uniform_record(t, x)
    analysis = analyze_record(t_grid, x_grid, t_start=t_start, min_amplitude=min_amplitude)
    if note is not None:
        warn_of_gaps(t, analysis, stacklevel=stacklevel + 1)
        analysis = dataclasses.replace(analysis, resampled=True)
    return t_grid, x_grid, h, note, analysis


def analyze_record(
    t: FloatArray, x: FloatArray, *, t_start: float | str | None, min_amplitude: float | None
) -> DecayAnalysis:
    """:func:`analyze` on a checked record, without the check of its unit."""
    if t.size < 2 * MIN_SAMPLES_PER_PERIOD:
        raise InvalidArgumentError(
            f"x: the record is too short for a decay analysis ({t.size} samples)"
        )
    signal = Signal.of(x)
    start = _start_index(t, signal, t_start)
    floor = None if min_amplitude is None else finite_float("min_amplitude", min_amplitude)
    if floor is not None and floor < 0.0:
        # a negative floor keeps the extremes that lie on the wrong side of the offset: noise
        raise InvalidArgumentError(
            f"min_amplitude = {floor}: must be >= 0 (an amplitude, in the record's unit)"
        )
    peaks = peaks_after(t, signal, start, floor, auto=t_start == "auto")
    return _summarise(t, signal, start, peaks)


def _summarise(t: FloatArray, signal: Signal, start: int, peaks: Peaks) -> DecayAnalysis:
    """The cycles' decrements, damping ratios and periods from the refined peaks."""
    t_rec = t[start:]
    scale = signal.scale
    peak_times = np.interp(peaks.positions, np.arange(t_rec.size, dtype=np.float64), t_rec)
    amplitudes = np.abs(peaks.values - peaks.level)
    a0, a1, a2 = amplitudes[:-2], amplitudes[1:-1], amplitudes[2:]
    log_decrements = np.log(a0 / a2)
    if float(np.mean(log_decrements)) <= 0.0:
        raise InvalidArgumentError(
            f"x: not a decay: the peak amplitudes grow (mean log decrement "
            f"{np.mean(log_decrements):.3g} over {log_decrements.size} cycles)"
        )
    damping_ratios = log_decrements / np.sqrt(4.0 * math.pi**2 + log_decrements**2)
    damped_periods = peak_times[2:] - peak_times[:-2]
    natural_periods = damped_periods * np.sqrt(1.0 - np.minimum(damping_ratios**2, 1.0))
    cycle_amplitudes = 0.25 * (a0 + 2.0 * a1 + a2)
    # Summaries weighted by A²: a peak's error is the noise over its amplitude.
    weights = cycle_amplitudes**2
    log_decrement = float(np.average(log_decrements, weights=weights))
    zeta = log_decrement / math.sqrt(4.0 * math.pi**2 + log_decrement**2)
    damped_period = float(np.average(damped_periods, weights=weights))
    h = float(np.median(np.diff(t_rec)))
    delta_error, period_error = _mean_errors(weights, peaks.value_error / amplitudes,
                                             h * peaks.time_error)  # fmt: skip
    level = signal.center + scale * peaks.level
    noise = signal.noise
    return DecayAnalysis(
        t_start=float(t_rec[0]),
        offset=level,
        x_release=float(scale * (signal.smoothed[start] - peaks.level)),
        noise=noise.sigma * scale,
        sample_step=h,
        peak_times=peak_times,
        peak_values=signal.center + scale * peaks.values,
        amplitudes=scale * amplitudes,
        cycle_times=0.5 * (peak_times[2:] + peak_times[:-2]),
        cycle_amplitudes=scale * cycle_amplitudes,
        log_decrements=log_decrements,
        damping_ratios=damping_ratios,
        damped_periods=damped_periods,
        natural_periods=natural_periods,
        log_decrement=log_decrement,
        damping_ratio=zeta,
        damped_period=damped_period,
        natural_period=damped_period * math.sqrt(1.0 - min(zeta**2, 1.0)),
        zeta_coefficients=_line(cycle_amplitudes, damping_ratios, scale),
        noise_correlation_time=noise.tau * h,
        peak_error=float(peaks.value_error[0]) * scale,
        damping_ratio_error=delta_error
        * 4.0
        * math.pi**2
        / (4.0 * math.pi**2 + log_decrement**2) ** 1.5,
        damped_period_error=period_error,
    )


def _mean_errors(
    weights: FloatArray, log_error: FloatArray, time_error: FloatArray
) -> tuple[float, float]:
    """Standard errors of the weighted means of δ_i = ln A_i - ln A_(i+2) and of
    T_i = t_(i+2) - t_i, from independent errors of each peak's log-amplitude and time: each
    mean is a linear combination of the peaks, Σ c_j·(ln A_j or t_j).
    """
    c = np.zeros(weights.size + 2)
    c[:-2] += weights
    c[2:] -= weights
    c /= float(np.sum(weights))
    return float(np.sqrt(np.sum((c * log_error) ** 2))), float(
        np.sqrt(np.sum((c * time_error) ** 2))
    )


def find_release(t: ArrayLike, x: ArrayLike | None = None) -> int:
    """The index of the release in a decay record: of the largest swing between successive
    extremes of the smoothed record, its first extreme (or its second when that lies farther
    from the level the decay settles to), moved to the end of a hold at that angle.

    Parameters
    ----------
    t : array_like
        Times (s), strictly increasing; or a pandas Series indexed by time (then no ``x``).
    x : array_like, optional
        Roll angles, in any unit (omitted when ``t`` is a Series).

    Returns
    -------
    int
        The index of the release in ``t`` (its position, for a Series).

    Raises
    ------
    InvalidArgumentError
        Values that are not finite, arrays of different lengths, times not strictly
        increasing, a Series indexed by sample numbers, or a record that is not a decay.
    """
    t_array, x_array = as_record(t, x)
    del t_array
    signal = Signal.of(x_array)
    return release_index(signal.y, signal.smoothed, signal.period, signal.noise)


def _start_index(t: FloatArray, signal: Signal, t_start: float | str | None) -> int:
    if t_start is None:
        return 0
    if isinstance(t_start, str):
        if t_start != "auto":
            raise InvalidArgumentError(f"t_start = {t_start!r}: must be 'auto', a time or None")
        return release_index(signal.y, signal.smoothed, signal.period, signal.noise)
    value = finite_float("t_start", t_start)
    if not t[0] <= value <= t[-1]:
        raise InvalidArgumentError(
            f"t_start = {value}: outside the record ({t[0]:g} to {t[-1]:g} s)"
        )
    return int(np.searchsorted(t, value - 1e-9 * max(1.0, abs(value))))


def _line(a: FloatArray, zeta: FloatArray, scale: float) -> tuple[float, float]:
    """Least-squares ζ0 + ζ1·A weighted by A² (a cycle's error is the noise over its
    amplitude), fitted on the normalised amplitudes ``a`` of a record of that scale; a
    constant when the amplitudes do not spread.
    """
    if a.size < 2 or float(np.ptp(a)) <= 1e-9 * float(np.max(a)):
        return float(np.mean(zeta)), 0.0
    slope, intercept = np.polyfit(a, zeta, 1, w=a)
    return float(intercept), float(slope) / scale
