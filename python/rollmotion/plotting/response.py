"""Nonlinear response curves: stable branches solid, unstable dashed, folds and jumps marked."""

from __future__ import annotations

import itertools
import os
import warnings
from typing import TYPE_CHECKING, Any

import numpy as np

from ._base import figure_and_axes, legend_below, save_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..response import Backbone, FrequencyResponse, ResponseSweep

__all__ = ["frequency_response"]

_LABELS = {
    "amplitude": "roll amplitude max |x| (rad)",
    "first_harmonic": "first-harmonic amplitude (rad)",
    "phase": "phase lag behind the wave moment (rad)",
}
# Okabe and Ito's bluish green and reddish purple, apart from each other, the curve's blue and
# the folds' orange for colour-blind readers too (tab:green and tab:red merge for deuteranopes)
_SWEEP_MARKERS = {"up": ("^", "#009E73", "sweep up (RK4)"),
                  "down": ("v", "#CC79A7", "sweep down (RK4)"),
                  "grid": (".", "0.3", "RK4 from a grid of states")}  # fmt: skip


def frequency_response(
    curve: FrequencyResponse,
    path: str | os.PathLike[str] | None = None,
    ax: Axes | None = None,
    *,
    backbone: Backbone | bool = False,
    sweep: ResponseSweep | None = None,
    quantity: str = "amplitude",
) -> Figure:
    """The response curve against wave frequency: stable solid, unstable dashed.

    Parameters
    ----------
    curve : FrequencyResponse
        The curve of :func:`rollmotion.frequency_response`.
    path : path, optional
        Write the figure there (PNG, PDF or SVG by the suffix), atomically.
    ax : matplotlib Axes, optional
        Draw into these axes instead of a new figure.
    backbone : Backbone or bool
        Draw this backbone (dotted), or with True compute one for the curve's amplitudes.
    sweep : ResponseSweep, optional
        Draw the steady amplitudes of :func:`rollmotion.response_sweep` over the curve.
    quantity : {"amplitude", "first_harmonic", "phase"}
        What the vertical axis shows.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    InvalidArgumentError
        An unknown ``quantity``.
    MissingDependencyError
        matplotlib is not installed (extra ``[plot]``).
    """
    from ..errors import InvalidArgumentError

    if quantity not in _LABELS:
        raise InvalidArgumentError(f"quantity = {quantity!r}: one of {', '.join(_LABELS)}")
    figure, ax = figure_and_axes(ax)
    parametric = curve.forcing_amplitude == 0.0 and bool(curve.bifurcations or not len(curve))
    y = np.asarray(getattr(curve, quantity))
    branch = curve.branch if len(curve.branch) == len(curve) else np.zeros(len(curve), int)
    labelled: set[bool] = set()
    for number in np.unique(branch):
        on = branch == number
        _draw_branches(ax, curve.frequency[on], y[on], curve.stable[on], labelled)
    if quantity == "amplitude":
        _draw_upright(ax, curve)
        _draw_folds(ax, curve, "We" if parametric else "W")
        if backbone is not False:
            _draw_backbone(ax, curve, backbone)
        if sweep is not None:
            _draw_sweep(ax, sweep)
        ax.set_ylim(bottom=0.0)
        ax.secondary_yaxis("right", functions=(np.degrees, np.radians)).set_ylabel("max |x| (deg)")
    name = "encounter frequency We" if parametric else "wave frequency W"
    ax.set_xlabel(f"{name} (rad/s)")
    w0 = _natural_frequency(curve)
    if w0 is not None:

        def tuning(w: Any) -> Any:
            return np.asarray(w) / w0

        def frequency(r: Any) -> Any:
            return np.asarray(r) * w0

        top = ax.secondary_xaxis("top", functions=(tuning, frequency))
        top.set_xlabel("tuning We/ω0" if parametric else "tuning W/ω0", fontsize=8)
    ax.set_ylabel(_LABELS[quantity])
    ax.grid(alpha=0.3)
    # below the axes: inside, "best" still fell on the unstable branch and the jump arrows
    legend_below(ax, fontsize=8, ncol=2)
    if parametric:
        title = f"parametric roll (at We/2), H = {curve.harmonics}"
    else:
        title = (f"roll response to M·cos(W·t), M = {curve.forcing_amplitude:g} rad/s², "
                 f"H = {curve.harmonics}")  # fmt: skip
    ax.set_title(title, fontsize=10)
    if path is not None:
        save_figure(figure, path)
    return figure


def _natural_frequency(curve: FrequencyResponse) -> float | None:
    """ω0 = √R'(0) (rad/s), or None when the model has no stiffness at upright."""
    from ..response._balance import model_terms

    slope = float(model_terms(curve.model, 1.0).restoring_slope(np.zeros(1))[0])
    return float(np.sqrt(slope)) if slope > 0 else None


def _draw_branches(ax: Any, w: Any, y: Any, stable: Any, labelled: set[bool]) -> None:
    """Runs of equal stability, each joined to the next so that the curve has no gaps."""
    start = 0
    for i in range(1, len(w) + 1):
        if i < len(w) and stable[i] == stable[start]:
            continue
        end = min(i + 1, len(w))
        kind = bool(stable[start])
        label = None if kind in labelled else ("stable" if kind else "unstable")
        labelled.add(kind)
        ax.plot(w[start:end], y[start:end], "-" if kind else "--", color="tab:blue",
                linewidth=1.6 if kind else 1.1, label=label)  # fmt: skip
        start = i


def _draw_upright(ax: Any, curve: FrequencyResponse) -> None:
    """The upright state x = 0 of a parametric curve: unstable (dashed) between its branch
    points, stable beyond them, and the branch points marked.
    """
    points = sorted(curve.bifurcations)
    if not points or not len(curve):
        return
    # drawn over the curve's span; branch points beyond it (found outside the range) set
    # which stretches are unstable
    lo, hi = float(np.min(curve.frequency)), float(np.max(curve.frequency))
    within = [p for p in points if lo <= p <= hi]
    before = sum(p < lo for p in points)
    edges = [lo, *within, hi]
    for k, (a, b) in enumerate(itertools.pairwise(edges)):
        unstable = (k + before) % 2 == 1
        ax.plot([a, b], [0.0, 0.0], "--" if unstable else "-", color="tab:blue",
                linewidth=1.1 if unstable else 1.6)  # fmt: skip
    if within:
        ax.plot(within, np.zeros(len(within)), "s", color="tab:purple", markersize=5,
                label="branch point of the upright state")  # fmt: skip


def _upright_is_stable(curve: FrequencyResponse, frequency: float) -> bool:
    """Whether x = 0 is a stable response there: outside the tongue between the branch points
    of a parametric curve (never a response where a wave moment acts).
    """
    points = sorted(curve.bifurcations)
    inside = sum(p < frequency for p in points) % 2 == 1
    return bool(points) and not inside


def _draw_folds(ax: Any, curve: FrequencyResponse, name: str) -> None:
    """Folds as markers, with the jump they cause as an arrow to the other stable response; the
    kind and frequency of each (the first four) in the legend, since text beside the arrows
    fell on the curve and, for a hardening curve whose jumps face each other, on each other.
    """
    shown = 4
    for k, fold in enumerate(curve.folds):
        what = "no jump" if fold.kind == "none" else fold.kind
        label = (f"fold, {what} at {name} = {fold.frequency:.4g} rad/s" if k < shown
                 else "further folds" if k == shown else None)  # fmt: skip
        ax.plot(fold.frequency, fold.amplitude, "o", color="tab:orange", markersize=5,
                label=label)  # fmt: skip
        if fold.kind == "none":
            continue
        targets = curve.at(fold.frequency)
        others = targets.amplitude[targets.stable]
        if _upright_is_stable(curve, fold.frequency):
            others = np.append(others, 0.0)
        others = others[np.abs(others - fold.amplitude) > 1e-6 * max(fold.amplitude, 1e-12)]
        if len(others) == 0:
            continue
        up = fold.kind == "jump-up"
        candidates = others[others > fold.amplitude] if up else others[others < fold.amplitude]
        if len(candidates) == 0:
            continue
        target = float(candidates.min() if up else candidates.max())
        ax.annotate("", xy=(fold.frequency, target), xytext=(fold.frequency, fold.amplitude),
                    arrowprops={"arrowstyle": "->", "color": "tab:orange", "lw": 1.0})  # fmt: skip


def _draw_backbone(ax: Any, curve: FrequencyResponse, backbone: Any) -> None:
    if backbone is True:
        from ..errors import ConvergenceWarning
        from ..response import backbone as compute

        top = float(np.nanmax(curve.amplitude)) if len(curve) else 1.0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ConvergenceWarning)
            backbone = compute(curve.model, np.linspace(top / 60, top, 60),
                               harmonics=curve.harmonics)  # fmt: skip
    # the response's fundamental is the swept frequency over ``sweep`` (We/2 for parametric roll)
    sweep = 1 if curve.balance is None else curve.balance.terms.sweep
    frequency = sweep * backbone.frequency
    lo, hi = ax.get_xlim()
    inside = (frequency >= lo) & (frequency <= hi)
    label = "backbone (free, undamped)" if sweep == 1 else f"backbone x {sweep} (free, undamped)"
    ax.plot(frequency[inside], backbone.amplitude[inside], ":", color="0.35", linewidth=1.2,
            label=label)  # fmt: skip


def _draw_sweep(ax: Any, sweep: ResponseSweep) -> None:
    for direction, (marker, color, label) in _SWEEP_MARKERS.items():
        pick = (sweep.direction == direction) & sweep.steady
        if pick.any():
            ax.plot(sweep.frequency[pick], sweep.amplitude[pick], marker, color=color,
                    markersize=4, linestyle="none", label=label, alpha=0.8)  # fmt: skip
