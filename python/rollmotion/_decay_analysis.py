"""The result of :func:`rollmotion.decay.analyze`: :class:`DecayAnalysis`."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import float_array

if TYPE_CHECKING:
    import pandas

__all__ = ["DecayAnalysis"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class DecayAnalysis:
    """What :func:`rollmotion.decay.analyze` finds in a decay record (angles in the record's
    unit, times in s).

    Attributes
    ----------
    t_start : float
        The release: the analysis starts here.
    offset : float
        The mean angle about which the record decays (subtracted from the amplitudes).
    x_release : float
        ``x(t_start) - offset``.
    noise : float
        The estimated standard deviation of the measurement noise, per sample (the noise is
        modelled as AR(1): white, or the output of a first-order low-pass sensor).
    sample_step : float
        The record's (median) sampling step; that of the uniform grid when ``resampled``.
    peak_times, peak_values : ndarray
        The extremes after the release, of alternating sign, refined below the sampling step;
        values as measured (offset included).
    amplitudes : ndarray
        ``|peak_values - offset|``.
    cycle_times, cycle_amplitudes : ndarray
        For each cycle (peaks i and i + 2): its middle time and its amplitude
        ``(A_i + 2·A_{i+1} + A_{i+2}) / 4``.
    log_decrements, damping_ratios, damped_periods, natural_periods : ndarray
        Per cycle: δ = ln(A_i / A_{i+2}), ζ = δ / √(4π² + δ²), T_d = t_{i+2} - t_i,
        T_n = T_d·√(1 - ζ²).
    log_decrement, damping_ratio, damped_period, natural_period : float
        Means over the cycles weighted by the square of their amplitude (the error of a peak is
        the noise over its amplitude); ζ from the mean δ, T_n from the mean T_d and that ζ.
    zeta_coefficients : tuple of float
        ``(ζ0, ζ1)`` of the least-squares line ζ(A) ≈ ζ0 + ζ1·A through the cycles, weighted
        by A².
    noise_correlation_time : float
        The correlation time of the noise (s): 0 for white noise.
    peak_error : float
        The standard deviation of a refined peak value: the largest of what the noise predicts
        (the local quartic fit averages it over a third of a period in a noisy record, a sixth
        otherwise), of the peaks' scatter from one to the next, and of their scatter about a
        smooth decay law (a cubic in the peak number: a beat with another mode shows there).
    resampled : bool
        True when the record was not uniformly sampled and was interpolated onto a uniform grid
        of its mean step (``sample_step``) by a cubic spline before the analysis.
    damping_ratio_error, damped_period_error : float
        Standard errors of ``damping_ratio`` and ``damped_period`` (s) from the errors of the
        peaks, taken as independent: what noise and such slow wander leave in the means, not
        the spread of ζ with amplitude. With white noise the errors of ζ over these have an
        rms of 1.1 to 1.2 (tests/test_decay_noise.py); noise correlated near the roll
        frequency adds a bias they do not hold (ζ low by 2 % at 5 % of such noise). The
        period's error is NaN with fewer than six peaks: the peaks' times are given errors by
        their own scatter, which needs six.
    """

    t_start: float
    offset: float
    x_release: float
    noise: float
    sample_step: float
    peak_times: FloatArray
    peak_values: FloatArray
    amplitudes: FloatArray
    cycle_times: FloatArray
    cycle_amplitudes: FloatArray
    log_decrements: FloatArray
    damping_ratios: FloatArray
    damped_periods: FloatArray
    natural_periods: FloatArray
    log_decrement: float
    damping_ratio: float
    damped_period: float
    natural_period: float
    zeta_coefficients: tuple[float, float]
    noise_correlation_time: float = 0.0
    peak_error: float = 0.0
    damping_ratio_error: float = 0.0
    damped_period_error: float = 0.0
    resampled: bool = False

    @property
    def natural_frequency(self) -> float:
        """ω_n = 2π / T_n (rad/s)."""
        return 2.0 * math.pi / self.natural_period

    @property
    def n_cycles(self) -> int:
        """The number of cycles (pairs of same-sign peaks) analysed."""
        return len(self.log_decrements)

    @property
    def half_cycle_decrements(self) -> FloatArray:
        """ln(A_i / A_{i+1}) between successive peaks of opposite sign, about the offset; an
        offset left in the record would make them alternate (large, small, large...).
        """
        return np.asarray(np.log(self.amplitudes[:-1] / self.amplitudes[1:]))

    def cycles(self) -> dict[str, FloatArray]:
        """The per-cycle arrays, by name, in order (one row per cycle)."""
        return {
            "t": self.cycle_times,
            "amplitude": self.cycle_amplitudes,
            "log_decrement": self.log_decrements,
            "damping_ratio": self.damping_ratios,
            "damped_period": self.damped_periods,
            "natural_period": self.natural_periods,
        }

    def to_pandas(self) -> pandas.DataFrame:
        """The cycles as a DataFrame indexed by their middle time (needs pandas)."""
        from ._optional import require

        pd = require("pandas", "pandas")
        return pd.DataFrame(self.cycles()).set_index("t")

    def damping_ratio_at(self, amplitude: ArrayLike) -> FloatArray:
        """The equivalent linear damping ratio ζ0 + ζ1·A at the given amplitudes.

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes A, in the record's unit (rad or deg).

        Returns
        -------
        ndarray
            ζ(A) (-).

        Raises
        ------
        InvalidArgumentError
            ``amplitude`` is not numeric.
        """
        zeta0, zeta1 = self.zeta_coefficients
        amplitudes = float_array("amplitude", amplitude, ndim=None, finite=False)
        with np.errstate(over="ignore"):  # ζ1·A beyond a float: ±inf, as at A = inf
            slope = (zeta1 * np.abs(amplitudes) if zeta1
                     else np.where(np.isnan(amplitudes), np.nan, 0.0))  # fmt: skip
            return np.asarray(zeta0 + slope)

    def envelope(self, t: ArrayLike) -> FloatArray:
        """The amplitude envelope through the peaks (of both signs), interpolated linearly in
        log-amplitude between them; add and subtract it from ``offset`` to draw it. Before the
        first peak it runs from ``|x_release|`` at the release; after the last it is held.

        Parameters
        ----------
        t : array_like
            Times (s), on the record's clock.

        Returns
        -------
        ndarray
            The envelope, in the record's unit.

        Raises
        ------
        InvalidArgumentError
            ``t`` is not numeric.
        """
        times = np.concatenate([[self.t_start], self.peak_times])
        logs = np.log(np.concatenate([[abs(self.x_release)], self.amplitudes]))
        times_asked = float_array("t", t, ndim=None, finite=False)
        return np.asarray(np.exp(np.interp(times_asked, times, logs)))

    def paper_envelope(self, t: ArrayLike) -> FloatArray:
        """The paper's Eq. (25), ``|x(0)|·exp(-d·(t - t_start)/2)`` with ``d = 2ζω_n`` from the
        mean ζ: exact only for a linear decay (compare with :meth:`envelope`).

        Parameters
        ----------
        t : array_like
            Times (s), on the record's clock.

        Returns
        -------
        ndarray
            The envelope, in the record's unit; inf where it overflows a float (times long
            before the release, as at t = -inf).

        Raises
        ------
        InvalidArgumentError
            ``t`` is not numeric.
        """
        d = 2.0 * self.damping_ratio * self.natural_frequency
        elapsed = float_array("t", t, ndim=None, finite=False) - self.t_start
        with np.errstate(over="ignore"):  # far before the release: inf, as at t = -inf
            return np.asarray(abs(self.x_release) * np.exp(-0.5 * d * elapsed))

    def summary(self) -> str:
        """A few lines for a person: periods, ζ and the cycles' ζ against amplitude."""
        lines = [
            f"release t_start = {self.t_start:.4f} s, x_release = {self.x_release:.6g}, "
            f"offset = {self.offset:.3g}",
            f"noise = {self.noise:.2g} ({100 * self.noise / abs(self.x_release):.2g} % of the "
            f"release amplitude, correlation time {self.noise_correlation_time:.2g} s), "
            f"error of a peak = {self.peak_error:.2g}",
            f"{len(self.peak_times)} peaks, {self.n_cycles} cycles",
            f"damped period T_d = {self.damped_period:.5f} "
            f"+- {_error(self.damped_period_error)} s, "
            f"natural period T_n = {self.natural_period:.5f} s",
            f"log decrement = {self.log_decrement:.5f}, damping ratio zeta = "
            f"{self.damping_ratio:.5f} +- {self.damping_ratio_error:.1g}  (zeta(A) ~ "
            f"{self.zeta_coefficients[0]:.5f} + {self.zeta_coefficients[1]:.5f}*A)",
        ]
        return "\n".join(lines)

    def __repr__(self) -> str:
        return (
            f"DecayAnalysis({len(self.peak_times)} peaks, T_d={self.damped_period:.6g} s, "
            f"T_n={self.natural_period:.6g} s, zeta={self.damping_ratio:.6g}, "
            f"offset={self.offset:.3g})"
        )


def _error(value: float) -> str:
    """A standard error to one significant digit, or "n/a" when it is unknown (NaN)."""
    return "n/a" if math.isnan(value) else f"{value:.1g}"
