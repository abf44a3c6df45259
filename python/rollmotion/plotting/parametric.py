"""Parametric roll: the Ince–Strutt chart and the nonlinear amplitude map."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, cast

import numpy as np

from ._base import figure_and_axes, pyplot, save_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..parametric import ParametricRollMap, StabilityChart

__all__ = ["parametric_roll", "stability_chart"]

_RATIO = "frequency ratio ωe/ω0 (-)"


def _amplitude_label(k1_per_amplitude: float, k0: float) -> str:
    if k1_per_amplitude == k0:
        return "parametric amplitude h = k1/k0 (-)"
    return "parametric amplitude a, scale of R1 (-)"


def stability_chart(chart: StabilityChart, path: str | os.PathLike[str] | None = None, *,
                    ax: Axes | None = None, threshold: bool = True) -> Figure:  # fmt: skip
    """The Ince–Strutt chart: the growth rate ln|μ|/T shaded where the upright ship is unstable,
    the threshold drawn, the principal tongue (ωe = 2ω0) labelled.

    Parameters
    ----------
    chart : rollmotion.StabilityChart
        The chart.
    path : path-like, optional
        Also write the figure there (PNG, PDF or SVG by suffix).
    ax : matplotlib.axes.Axes, optional
        Draw into these axes.
    threshold : bool
        Draw the threshold amplitude (:attr:`~rollmotion.StabilityChart.threshold`).

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed.
    """
    figure, ax = figure_and_axes(ax)
    r, a = chart.frequency_ratio, chart.amplitude
    growth = np.where(chart.unstable, chart.exponent, np.nan)
    if np.any(np.isfinite(growth)):
        mesh = ax.pcolormesh(r, a, growth, shading="nearest", cmap="Reds", vmin=0.0)
        figure.colorbar(mesh, ax=ax, label="growth rate ln|μ|/T (1/s)")
    if r.size > 1 and a.size > 1:
        ax.contour(r, a, chart.unstable.astype(float), levels=[0.5], colors="k",
                   linewidths=0.8)  # fmt: skip
    if threshold:
        ax.plot(r, chart.threshold, color="tab:blue", lw=1.6, label="threshold (Floquet)")
        ax.legend(loc="upper right", fontsize="small")
    if r[0] <= 2.0 <= r[-1]:
        j = int(np.argmin(np.abs(r - 2.0)))
        h = float(chart.threshold[j]) if threshold else float("nan")
        tip = min(h if np.isfinite(h) else a[0], a[-1])
        # beside the tip and below it where there is room (no tongue reaches below its tip),
        # pointing at it: centred above it the text lay on the threshold line and the cells
        below = tip - a[0] > 0.15 * (a[-1] - a[0])
        ax.annotate("principal tongue\nωe = 2ω0", (2.0, tip), xytext=(24, -4 if below else 8),
                    textcoords="offset points", ha="left", va="top" if below else "bottom",
                    fontsize="small",
                    arrowprops={"arrowstyle": "-", "color": "0.3", "lw": 0.8})  # fmt: skip
    ax.set_xlabel(_RATIO)
    ax.set_ylabel(_amplitude_label(chart.k1_per_amplitude, chart.natural_frequency**2))
    ax.set_title(f"Stability of upright (d1 = {chart.damping:g} 1/s, ω0 = "
                 f"{chart.natural_frequency:.4g} rad/s)", fontsize="medium")  # fmt: skip
    ax.set_xlim(r[0], r[-1])
    ax.set_ylim(a[0], a[-1])
    if path is not None:
        save_figure(figure, path)
    return figure


def parametric_roll(result: ParametricRollMap, path: str | os.PathLike[str] | None = None, *,
                    chart: bool = True, units: str = "deg") -> Figure:  # fmt: skip
    """Heat maps of the steady roll amplitude, one panel per initial disturbance, capsized cells
    in black, runs that left the GZ table or overflowed in grey, cells that did not settle
    (``ParametricRollMap.steady`` False) marked (still growing: a red cross, still decaying: a
    white dot), with the boundary of the linear chart's unstable set drawn over them.

    Parameters
    ----------
    result : rollmotion.ParametricRollMap
        The map.
    path : path-like, optional
        Also write the figure there.
    chart : bool
        Draw the linear tongue's boundary (computes the chart of the same grid).
    units : {"deg", "rad"}
        The unit of the roll amplitude.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed.
    InvalidArgumentError
        Unknown ``units``.
    """
    from .._validation import choice

    choice("units", units, ("deg", "rad"))
    plt = pyplot()
    amplitude = result.steady_amplitude.reshape(
        (result.x0.size, result.amplitude.size, result.frequency_ratio.size)
    )
    capsized = result.capsized.reshape(amplitude.shape)
    # overflowed, or left the GZ table: no amplitude either, but no capsize (blank before)
    stopped = ((result.status != 0) & ~result.capsized).reshape(amplitude.shape)
    unsettled = (~result.steady & (result.status == 0)).reshape(amplitude.shape)
    growing = unsettled & (result.amplitude_change > 0).reshape(amplitude.shape)
    if units == "deg":
        amplitude = np.degrees(amplitude)
    panels = result.x0.size
    # constrained: the notes' lines above each panel stay on the canvas of a plain savefig
    figure, axes = plt.subplots(1, panels, figsize=(5.2 * panels + 1.0, 4.3), squeeze=False,
                                sharey=True, layout="constrained")  # fmt: skip
    r, a = result.frequency_ratio, result.amplitude
    top = float(np.nanmax(amplitude)) if np.any(np.isfinite(amplitude)) else 1.0
    linear: Any = result.chart() if chart and r.size > 1 and a.size > 1 else None
    mesh = None
    for k, ax in enumerate(axes[0]):
        mesh = ax.pcolormesh(r, a, amplitude[k], shading="nearest", cmap="viridis", vmin=0.0,
                             vmax=top)  # fmt: skip
        if capsized[k].any():
            ax.pcolormesh(r, a, np.where(capsized[k], 1.0, np.nan), shading="nearest",
                          cmap="Greys", vmin=0.0, vmax=1.0)  # fmt: skip
        if stopped[k].any():
            ax.pcolormesh(r, a, np.where(stopped[k], 0.5, np.nan), shading="nearest",
                          cmap="Greys", vmin=0.0, vmax=1.0)  # fmt: skip
        notes = ["capsized: black"] if capsized[k].any() else []
        if stopped[k].any():  # the words of what happened there
            left = (result.out_of_range.reshape(amplitude.shape)[k] & stopped[k]).any()
            ran = (result.non_finite.reshape(amplitude.shape)[k] & stopped[k]).any()
            what = " or ".join(["left the GZ table"] * bool(left) + ["overflowed"] * bool(ran))
            notes.append(f"{what or 'stopped'}: grey")
        marks = []
        for cells, marker, colour, note in (
            (growing[k], "x", "tab:red", "× growing"),
            (unsettled[k] & ~growing[k], ".", "w", "· decaying"),
        ):
            rows, columns = np.nonzero(cells)
            if rows.size:
                ax.plot(r[columns], a[rows], marker, color=colour, markersize=5,
                        markeredgewidth=1.0)  # fmt: skip
                marks.append(note)
        if marks:
            notes.append("not settled: " + ", ".join(marks))
        if linear is not None:
            ax.contour(r, a, linear.unstable.astype(float), levels=[0.5], colors="w",
                       linewidths=1.0, linestyles="--")  # fmt: skip
        x0 = result.x0[k] if units == "rad" else np.degrees(result.x0[k])
        # a note a line: on one line the notes of two panels ran into each other
        title = "\n".join([f"x0 = {x0:.3g} {units}", *notes])
        ax.set_title(title, fontsize="medium")
        ax.set_xlabel(_RATIO)
    # the chart's name for the amplitude (h = k1/k0 in the Mathieu form), as beside it
    axes[0][0].set_ylabel("parametric amplitude a (-)" if linear is None else
                          _amplitude_label(linear.k1_per_amplitude,
                                           linear.natural_frequency**2))  # fmt: skip
    if mesh is not None:
        figure.colorbar(mesh, ax=list(axes[0]), label=f"steady roll amplitude ({units})")
    if linear is not None:
        axes[0][-1].plot([], [], "w--", label="linear tongue (Floquet)")
        axes[0][-1].legend(loc="upper right", fontsize="small", facecolor="0.6")
    if path is not None:
        save_figure(figure, path)
    return cast("Figure", figure)  # pyplot is imported lazily, as Any
