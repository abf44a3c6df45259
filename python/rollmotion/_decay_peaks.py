"""The peaks of a decay record after its release, on the record normalised to its largest
excursion: the steps of :func:`rollmotion.decay.analyze` between the signal processing of
:mod:`rollmotion._peaks` and the cycles' decrements and periods.

A peak is kept down to a floor set by its own error (the larger of what the noise predicts and
what the peaks' scatter shows), and up to the first gap (a half-cycle lost in the noise).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ._peaks import (
    NoiseModel,
    extremes,
    noise_model,
    offset_from_peaks,
    quartic_projector,
    refine_extreme,
    rough_period,
    smooth,
    smoothing_window,
)
from .errors import InvalidArgumentError

__all__ = ["MIN_SAMPLES_PER_PERIOD", "SMALLEST_SCALE", "Peaks", "Signal", "peaks_after"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

#: Fewest samples per period for which the peak refinement is trusted.
MIN_SAMPLES_PER_PERIOD = 12
#: Half the window of a peak's quartic refinement, as a fraction of the period: narrow where
#: the quartic's misfit of a decaying cosine (about 1e-5 of the period over ±30°) limits the
#: accuracy, wide where the noise does (±60° averages twice the samples; ζ is then about 30 %
#: better, T_d twice, against 3e-5 of the period of misfit).
REFINEMENT_FRACTIONS = (1.0 / 12.0, 1.0 / 6.0)
#: The noise (standard deviation over the release amplitude) from which the wide window is used.
WIDE_REFINEMENT_NOISE = 1e-3
#: The smallest record scale analysed: below it a float keeps fewer than 53 bits (subnormal).
SMALLEST_SCALE = float(np.finfo(np.float64).tiny / np.finfo(np.float64).eps)


@dataclass(frozen=True)
class Signal:
    """The record normalised, ``y = (x - center) / scale``, with its rough period (samples),
    its smoothing and the noise model.
    """

    y: FloatArray
    center: float
    scale: float
    period: float
    window: int
    smoothed: FloatArray
    noise: NoiseModel

    @classmethod
    def of(cls, x: FloatArray) -> Signal:
        if x.size == 0:
            raise InvalidArgumentError("x: an empty record (no samples)")
        with np.errstate(over="ignore"):
            center = float(np.median(x))
            if not math.isfinite(center):  # the mean of the middle two overflowed (1e308 each)
                center = 2.0 * float(np.median(0.5 * x))
            scale = float(np.max(np.abs(x - center)))
        if not math.isfinite(scale):
            raise InvalidArgumentError(
                f"x: the record's excursions from its median {center:.6g} are beyond the range "
                "of a float (angles of 1e308 in no unit)"
            )
        if scale == 0.0:
            raise InvalidArgumentError(f"x: not a decay: the record is constant ({center:.6g})")
        if scale < SMALLEST_SCALE:
            raise InvalidArgumentError(
                f"x: the record's excursions ({scale:.3g}) are below {SMALLEST_SCALE:.3g}, "
                "where floating point loses its precision: scale the angles"
            )
        y = (x - center) / scale
        period = rough_period(y)
        if period is None:
            raise InvalidArgumentError(
                "x: too short or not a decay: no oscillation found (no complete half-cycle "
                "between crossings of ±15 % of the largest excursion)"
            )
        if period < MIN_SAMPLES_PER_PERIOD:
            raise InvalidArgumentError(
                f"t: sampled too coarsely for a decay analysis: {period:.3g} samples per "
                f"period (need at least {MIN_SAMPLES_PER_PERIOD})"
            )
        window = smoothing_window(period, y.size)
        smoothed = smooth(y, window)
        return cls(y, center, scale, period, window, smoothed, noise_model(y, smoothed, window))


class Peaks(NamedTuple):
    """Refined extremes after the release, in samples from it and in normalised units, with
    the level they decay about and the standard deviation of a peak's value and time.
    """

    positions: FloatArray
    values: FloatArray
    level: float
    value_error: FloatArray
    time_error: FloatArray


def peaks_after(
    t: FloatArray, signal: Signal, start: int, floor: float | None, *, auto: bool
) -> Peaks:
    """The peaks after the release down to the floor (``min_amplitude``, or one set by their
    own error), with their errors.
    """
    _check_length(t, signal, start, auto=auto)
    y, smoothed = signal.y[start:], signal.smoothed[start:]
    fractional, values, kind, level, half_width = _refined_extremes(y, smoothed, signal)
    amplitude = kind * (values - level)  # negative on the wrong side of the level
    excursion = abs(float(smoothed[0]) - level)
    modelled = signal.noise.after(quartic_projector(half_width)[0])
    fixed = floor is not None
    floor = floor / signal.scale if floor is not None else _floor(modelled, signal, excursion)
    n_kept = _n_above(fractional, amplitude, floor)
    # The noise the peaks show themselves (correlated noise is smoothed less than white).
    value_scale, time_scale = _scatter(fractional[:n_kept], amplitude[:n_kept])
    value_scale = max(value_scale, modelled)
    if not fixed and _floor(value_scale, signal, excursion) > floor:
        floor = _floor(value_scale, signal, excursion)
        n_kept = _n_above(fractional, amplitude, floor)
    if n_kept < 3:
        raise InvalidArgumentError(_too_few_peaks(t[start], n_kept, floor, excursion, signal))
    # The errors also hold what a smooth decay law leaves (a beat with another mode, physics
    # the peaks share over several cycles): more than the noise, less than a model's misfit.
    slow_value, slow_time = _slow_scatter(fractional[:n_kept], amplitude[:n_kept])
    a = np.abs(amplitude[:n_kept])
    # the times' errors come from their scatter alone, which needs six peaks: fewer, unknown
    # (NaN, not the 0 that would claim an exact period)
    time_scale = max(time_scale, slow_time) if n_kept >= MIN_SCATTER_PEAKS else math.nan
    return Peaks(fractional[:n_kept], values[:n_kept], level,
                 np.full(n_kept, max(value_scale, slow_value)),
                 time_scale * a[0] / a)  # fmt: skip


def _check_length(t: FloatArray, signal: Signal, start: int, *, auto: bool) -> None:
    size = signal.y.size - start
    if size < 2 * MIN_SAMPLES_PER_PERIOD:
        ending = auto and start >= signal.y.size - 2 * MIN_SAMPLES_PER_PERIOD
        raise InvalidArgumentError(
            f"x: too short after the release at t = {t[start]:g} s ({size} samples) "
            "for a decay analysis"
            + (" (the largest excursion comes at the end of the record: is it a decay?)"
               if ending else "")
        )  # fmt: skip


def _refined_extremes(
    y: FloatArray, smoothed: FloatArray, signal: Signal
) -> tuple[FloatArray, FloatArray, IntArray, float, int]:
    """The extremes of the smoothed record refined on the record: fractional indices, values,
    types, the level they decay about and the half-width of the refinement (a twelfth of the
    period, or a sixth in a noisy record). Three passes: the median level finds the
    half-cycles, the peaks then give the level and the period.
    """
    noisy = signal.noise.sigma > WIDE_REFINEMENT_NOISE * abs(float(smoothed[0]))
    fraction = REFINEMENT_FRACTIONS[1 if noisy else 0]
    half_width = max(2, round(signal.period * fraction))
    level = float(np.median(smoothed))
    band = max(4.0 * signal.noise.smoothed, 1e-3 * abs(float(smoothed[0]) - level))
    for _ in range(3):
        index, kind = extremes(smoothed, level, band, signal.period)
        # The release itself, and extremes too near either end to be refined, are no peaks.
        inside = (index - half_width >= 0) & (index + half_width < y.size)
        index, kind = index[inside], kind[inside]
        refined = [refine_extreme(y, int(i), half_width) for i in index]
        fractional = np.asarray([r[0] for r in refined], dtype=np.float64)
        values = np.asarray([r[1] for r in refined], dtype=np.float64)
        if fractional.size < 3:
            break
        half_width = max(2, round(2.0 * float(np.median(np.diff(fractional))) * fraction))
        offset = offset_from_peaks(values)
        level = level if offset is None else offset
    return fractional, values, kind, level, half_width


def _floor(peak_error: float, signal: Signal, excursion: float) -> float:
    """The smallest amplitude kept: five times a peak's error (20 % at most on it; a higher
    floor loses cycles and gains no accuracy, since the means weigh the cycles by A²), eight
    times the noise left in the smoothed record (twice the band of the half-cycles, so that
    none is missed above the floor), and 1e-3 of the release amplitude.
    """
    return max(5.0 * peak_error, 8.0 * signal.noise.smoothed, 1e-3 * excursion)


def _n_above(index: FloatArray, amplitude: FloatArray, floor: float) -> int:
    """How many peaks come before the first below the floor, or the first after a gap (a
    half-cycle lost in the noise: more than 1.5 times the median half-period since the last):
    later ones are in the noise.
    """
    bad = amplitude < floor
    if index.size >= 3:
        half = np.diff(index)
        bad[1:] |= half > 1.5 * float(np.median(half))
    below = np.flatnonzero(bad)
    return int(below[0]) if below.size else amplitude.size


#: The fewest peaks whose scatter (third differences) gives their errors.
MIN_SCATTER_PEAKS = 6


def _scatter(index: FloatArray, amplitude: FloatArray) -> tuple[float, float]:
    """The standard deviation of a peak's value, and that of its time (in samples) scaled to
    the first peak's amplitude, from the peaks' own scatter: third differences of the
    log-amplitudes and of the times, which a smooth decay makes nearly zero and independent
    errors of each peak make 20 times their variance (medians: robust to the odd outlier).
    """
    if index.size < MIN_SCATTER_PEAKS:
        return 0.0, 0.0
    a = np.abs(amplitude)
    middle = np.minimum(a[1:-2], a[2:-1])
    value = np.abs(np.diff(np.log(a), 3)) * middle
    time = np.abs(np.diff(index, 3)) * middle / a[0]
    robust = 1.4826 / math.sqrt(20.0)
    return robust * float(np.median(value)), robust * float(np.median(time))


def _slow_scatter(index: FloatArray, amplitude: FloatArray) -> tuple[float, float]:
    """As :func:`_scatter`, from the residuals of the log-amplitudes and of the times about
    cubics in the peak number (least squares, weighted by the amplitude squared): what varies
    slowly from peak to peak and third differences do not see.
    """
    n = index.size
    if n < 8:
        return 0.0, 0.0
    a = np.abs(amplitude)
    k = np.arange(n, dtype=np.float64)
    log_fit = np.polynomial.Polynomial.fit(k, np.log(a), 3, w=a)
    time_fit = np.polynomial.Polynomial.fit(k, index, 3, w=a)
    robust = 1.4826 * math.sqrt(n / (n - 4.0))  # four coefficients fitted
    value = robust * float(np.median(np.abs(np.log(a) - log_fit(k)) * a))
    time = robust * float(np.median(np.abs(index - time_fit(k)) * a / a[0]))
    return value, time


def _too_few_peaks(t0: float, found: int, floor: float, excursion: float, signal: Signal) -> str:
    scale = signal.scale
    sigma = signal.noise.sigma
    return (
        f"x: too short, too noisy or not a decay: {found} peak(s) above {floor * scale:.3g} "
        f"after the release at t = {t0:g} s; a decay analysis needs at least 3 (one cycle). "
        f"The noise (standard deviation {sigma * scale:.3g}, {100 * sigma / excursion:.3g} % "
        f"of the release amplitude {excursion * scale:.3g}) leaves "
        f"{signal.noise.smoothed * scale:.3g} in the smoothed record"
    )
