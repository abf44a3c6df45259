"""Irregular seas: spectra, exceedance of the largest roll with its confidence band."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any

from ._base import figure_and_axes, save_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..waves import Exceedance, Spectrum

__all__ = ["exceedance", "spectrum"]


def spectrum(
    s: Spectrum,
    path: str | os.PathLike[str] | None = None,
    ax: Axes | None = None,
    *,
    label: str | None = None,
    **style: Any,
) -> Figure:
    """A spectral density against angular frequency, with its std and peak period in the
    legend; call again with the same ``ax`` to overlay another (``label=``, matplotlib style
    keywords).

    Parameters
    ----------
    s : Spectrum
        A wave, excitation or roll spectrum (its unit labels the axis).
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix), atomically.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes instead of a new figure.
    label : str, optional
        The legend label; by default the quantity with Hs, Tp and Tz (waves; those of the
        closed form for :func:`~rollmotion.waves.jonswap` and
        :func:`~rollmotion.waves.pierson_moskowitz`, tail included) or std and peak.
    **style
        matplotlib line keywords (color, ls, lw, ...).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    OSError
        ``path`` cannot be written.
    """
    figure, ax = figure_and_axes(ax)
    if label is None:
        label = s.quantity
        if not s.m0 > 0:
            label += ": no energy"
        elif s.quantity == "wave elevation":
            label += f": Hs {s.hs:.3g} m, Tp {s.tp:.3g} s, Tz {s.tz:.3g} s"
        else:
            unit = _std_unit(s.unit)
            label += f": std {s.std:.3g}{' ' + unit if unit else ''}, "
            label += f"peak {s.peak_frequency:.3g} rad/s"
    overlay = bool(ax.lines)
    ax.plot(s.frequency, s.density, label=label, **style)
    ax.set_xlabel("angular frequency ω (rad/s)")
    ax.set_ylabel(f"spectral density S(ω) ({s.unit})")
    if not overlay and not ax.get_title():  # an overlay keeps the first title
        ax.set_title(f"{s.quantity} spectrum", fontsize=10)
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if path is not None:
        save_figure(figure, path)
    return figure


def exceedance(
    e: Exceedance,
    path: str | os.PathLike[str] | None = None,
    ax: Axes | None = None,
    *,
    units: str = "deg",
    label: str | None = None,
    **style: Any,
) -> Figure:
    """P(max |x| > θ) against θ on a log scale, with its confidence band shaded and the capsize
    angle marked; thresholds in degrees (``units="deg"``) or radians (``"rad"``).

    Parameters
    ----------
    e : Exceedance
        From :func:`rollmotion.waves.exceedance`.
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix), atomically.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes instead of a new figure.
    units : {"deg", "rad"}
        The unit of the threshold axis.
    label : str, optional
        The legend label; by default the number of realisations.
    **style
        matplotlib line keywords (color, ls, lw, ...).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    InvalidArgumentError
        ``units`` other than "deg" or "rad".
    OSError
        ``path`` cannot be written.
    """
    import numpy as np

    from .._validation import choice

    choice("units", units, ("deg", "rad"))  # anything else was drawn in rad, labelled rad
    figure, ax = figure_and_axes(ax)
    overlay = bool(ax.lines)
    scale = 180.0 / math.pi if units == "deg" else 1.0
    theta = e.threshold * scale
    # zero estimates cannot sit on a log axis: the band's top still shows what is known
    floor = 0.5 / e.trials
    shown = np.where(e.probability > 0, e.probability, np.nan)
    label = label or f"{e.trials} realisations"
    (line,) = ax.plot(theta, shown, "o-", markersize=3, label=label, **style)
    ax.fill_between(theta, np.maximum(e.low, floor), e.high, color=line.get_color(), alpha=0.25,
                    label=f"{e.confidence:.0%} Clopper-Pearson band")  # fmt: skip
    if e.capsize_angle is not None:
        # overlaid curves of one capsize angle share its line and legend entry
        marked = any(getattr(m, "_rollmotion_capsize", None) == e.capsize_angle for m in ax.lines)
        if not marked:
            mark = ax.axvline(e.capsize_angle * scale, color="tab:red", linestyle="--",
                              linewidth=1.0, label="capsize angle")  # fmt: skip
            mark._rollmotion_capsize = e.capsize_angle  # type: ignore[attr-defined]
    ax.set_yscale("log")
    ax.set_ylim(bottom=min(floor, ax.get_ylim()[0]) if overlay else floor)
    ax.set_xlabel(f"roll angle θ ({'deg' if units == 'deg' else 'rad'})")
    ax.set_ylabel("P(largest |roll| over the exposure > θ)")
    if not ax.get_title():
        ax.set_title("exceedance of the largest roll angle", fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    if path is not None:
        save_figure(figure, path)
    return figure


def _std_unit(unit: str) -> str:
    """The unit of √m0 for a density in ``unit``: X of "X²·s/rad" (m, rad), rad/s² for the
    roll moment's (rad/s²)²·s/rad, or "" when it is not one of those.
    """
    from ..waves.excitation import MOMENT_UNIT

    if unit == MOMENT_UNIT:
        return "rad/s²"
    tail = "²·s/rad"
    return unit[: -len(tail)] if unit.endswith(tail) and len(unit) > len(tail) else ""
