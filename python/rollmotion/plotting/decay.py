"""Decay analysis and identification: the record, its peaks and envelopes, ζ against amplitude.

Curves of ζ against amplitude are drawn over the amplitudes the record measured, never beyond:
an equivalent linear damping fitted over 5 to 10 degrees says nothing about 0 or 30.
"""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any, Literal, cast

from ._base import pyplot, save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from .._decay_fit import DecayFit
    from ..decay import DecayAnalysis

__all__ = ["decay_analysis", "decay_fit"]

#: The units of the coefficients of x'' + d1·x' + d2·|x'|·x' + d3·x'³ + s2·x'² + c1·x + c3·x³
#: + c5·x⁵ = 0 (x in rad, t in s): each term is in rad/s².
_COEFFICIENT_UNITS = {
    "d1": "1/s",
    "d2": "1/rad",
    "d3": "s/rad²",
    "s2": "1/rad",
    "c1": "1/s²",
    "c3": "1/(rad²·s²)",
    "c5": "1/(rad⁴·s²)",
}


def decay_analysis(
    analysis: DecayAnalysis,
    t: ArrayLike,
    x: ArrayLike,
    path: str | os.PathLike[str] | None = None,
    *,
    units: Literal["rad", "deg"] = "rad",
) -> Figure:
    """The record with its refined peaks, the envelope through them and the paper's Eq. (25)
    envelope, above the cycles' damping ratio against amplitude.

    Parameters
    ----------
    analysis : DecayAnalysis
        What :func:`rollmotion.decay.analyze` found in the record (angles in rad).
    t, x : array_like
        The record the analysis was made of: times (s) and roll angles (rad).
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix).
    units : "rad" or "deg"
        The unit the angles are drawn in (the analysis and the record are in rad).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InvalidArgumentError
        An unknown unit; a record ``x`` whose values at the analysis' peak times are not its
        peaks (another record, or one in degrees); an analysis of amplitudes beyond π/2 rad
        (of a record in degrees).
    MissingDependencyError
        matplotlib is not installed.
    """
    import numpy as np

    from ..errors import InvalidArgumentError

    if units not in ("rad", "deg"):
        raise InvalidArgumentError(f"units = {units!r}: must be 'rad' or 'deg'")
    t = np.asarray(t, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    _check_record(analysis, t, x)
    # the analysis is in rad: drawing it in degrees scales every angle, not only the labels
    scale = math.degrees(1.0) if units == "deg" else 1.0
    plt = pyplot()
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), constrained_layout=True)
    top.plot(t, scale * x, lw=0.8, color="0.3", label="record")
    top.plot(analysis.peak_times, scale * analysis.peak_values, "o", ms=3, color="C3",
             label="peaks")  # fmt: skip
    after = t[t >= analysis.t_start]
    for sign in (1.0, -1.0):
        top.plot(after, scale * (analysis.offset + sign * analysis.envelope(after)), color="C0",
                 lw=1.2, label="envelope through the peaks" if sign > 0 else None)  # fmt: skip
        top.plot(after, scale * (analysis.offset + sign * analysis.paper_envelope(after)), "--",
                 color="C1", lw=1.2, label="Eq. (25) envelope" if sign > 0 else None)  # fmt: skip
    top.axvline(analysis.t_start, color="0.6", lw=0.8, ls=":")
    title = (f"roll decay, {analysis.n_cycles} cycles: T_d = {analysis.damped_period:.4g} s, "
             f"T_n = {analysis.natural_period:.4g} s, ζ = {analysis.damping_ratio:.4g} "
             "(means weighted by A²)")  # fmt: skip
    top.set(xlabel="time t (s)", ylabel=f"roll angle ({units})", title=title)
    top.legend(loc="upper right", fontsize=8)
    _zeta_panel(bottom, analysis, units, scale)
    if path is not None:
        save_figure(figure, path)
    return cast("Figure", figure)  # pyplot is imported lazily, as Any


def decay_fit(
    fit: DecayFit,
    path: str | os.PathLike[str] | None = None,
    *,
    units: Literal["rad", "deg"] = "rad",
) -> Figure:
    """The measured and the fitted decays (and their difference), above ζ against amplitude:
    the cycles of the record and the fitted model's equivalent linear damping ratio, over the
    amplitudes the record measured.

    Parameters
    ----------
    fit : DecayFit
        What :func:`rollmotion.identify` returned.
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix).
    units : "rad" or "deg"
        The unit the angles are drawn in (the fit itself is in rad).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InvalidArgumentError
        An unknown unit.
    MissingDependencyError
        matplotlib is not installed.
    """
    import numpy as np

    from ..errors import InvalidArgumentError

    if units not in ("rad", "deg"):
        raise InvalidArgumentError(f"units = {units!r}: must be 'rad' or 'deg'")
    scale = math.degrees(1.0) if units == "deg" else 1.0
    plt = pyplot()
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), constrained_layout=True)
    top.plot(fit.t, scale * fit.measured, lw=0.9, color="0.3", label="measured")
    top.plot(fit.t, scale * fit.fitted, lw=0.9, color="C3", ls="--", label="fitted")
    top.plot(fit.t, scale * fit.residual, lw=0.6, color="C2", label="measured - fitted")
    coefficients = ", ".join(f"{k} = {v:.4g} {_COEFFICIENT_UNITS.get(k, '')}".rstrip()
                             for k, v in fit.coefficients.items())  # fmt: skip
    title = (f"measured and fitted decay, rms {100 * fit.relative_rms:.2g} % of the release\n"
             f"{coefficients}")  # fmt: skip
    top.set(xlabel="time t (s)", ylabel=f"roll angle ({units})")
    top.set_title(title, fontsize=9)  # six coefficients with units fit the width at 9 points
    top.legend(loc="upper right", fontsize=8)
    _zeta_panel(bottom, fit.analysis, units, scale)
    amplitudes = _measured_range(fit.analysis, 200)
    bottom.plot(scale * amplitudes, fit.damping_ratio_at(amplitudes), color="C3",
                label="fitted model (equivalent linear)")  # fmt: skip
    if np.any(fit.damping_ratio_at(amplitudes) < 0):
        bottom.axhline(0.0, color="0.5", lw=0.8)
    bottom.legend(fontsize=8)
    if path is not None:
        save_figure(figure, path)
    return cast("Figure", figure)  # pyplot is imported lazily, as Any


def _check_record(analysis: DecayAnalysis, t: Any, x: Any) -> None:
    """Refuses a record that is not the analysed one in rad: at the peak times the record is
    within a quarter of the largest amplitude of the peaks (refined peaks lie between samples;
    a record in degrees beside an analysis in rad is 57 times off), and no amplitude is beyond
    π/2 rad (an analysis of a record in degrees, which ``analyze`` warned about).
    """
    import numpy as np

    from ..errors import InvalidArgumentError

    peaks = np.asarray(analysis.peak_values, dtype=np.float64)
    largest = float(np.max(np.abs(peaks - analysis.offset))) if peaks.size else 0.0
    if largest > 0.5 * math.pi:
        raise InvalidArgumentError(
            f"analysis: amplitudes up to {largest:.4g} are beyond π/2 rad, so the record was "
            "in degrees; analyse np.radians(x) and draw it with units='deg'"
        )
    if x.shape != t.shape or not peaks.size:
        return  # the length and the time checks are matplotlib's and analyze's
    drawn = np.interp(analysis.peak_times, t, x)
    worst = int(np.argmax(np.abs(drawn - peaks)))
    if abs(drawn[worst] - peaks[worst]) > 0.25 * largest:
        raise InvalidArgumentError(
            f"x: the record is {drawn[worst]:.4g} at t = {analysis.peak_times[worst]:.4g} s "
            f"where the analysis has a peak of {peaks[worst]:.4g} rad; give the record the "
            "analysis was made of, in rad (units='deg' draws it in degrees)"
        )


def _measured_range(analysis: DecayAnalysis, n: int) -> Any:
    """``n`` amplitudes from the smallest to the largest cycle amplitude of the record."""
    import numpy as np

    a = analysis.cycle_amplitudes
    return np.linspace(float(np.min(a)), float(np.max(a)), n)


def _zeta_panel(ax: Any, analysis: DecayAnalysis, units: str, scale: float) -> None:
    ax.plot(scale * analysis.cycle_amplitudes, analysis.damping_ratios, "o", ms=4, color="0.3",
            label="cycles (log decrement)")  # fmt: skip
    amplitudes = _measured_range(analysis, 50)
    ax.plot(scale * amplitudes, analysis.damping_ratio_at(amplitudes), ":", color="C0",
            label="least-squares line")  # fmt: skip
    ax.set(xlabel=f"amplitude of the cycle ({units})", ylabel="damping ratio zeta (-)")
    ax.legend(fontsize=8)
