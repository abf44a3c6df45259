"""Sweeps: safe basins and integrity curves."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from ._base import figure_and_axes, legend_below, pyplot, save_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..basin import IntegrityCurve, SafeBasin

__all__ = ["integrity_curve", "safe_basin"]


def safe_basin(
    basin: SafeBasin, path: str | os.PathLike[str] | None = None, ax: Axes | None = None
) -> Figure:
    """The safe basin in the (x0, v0) plane: safe states white, the others shaded by the time
    they took to capsize (early capsizes dark), or grey where the run stopped without a
    capsize time (a non-finite state, or a step beyond a GZ table's last angle: not safe either),
    with the unforced safe well outlined; one cell per grid state, centred on it, and a legend
    below the axes.

    Parameters
    ----------
    basin : SafeBasin
        From :func:`rollmotion.safe_basin`.
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix), atomically.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes instead of a new figure.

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
    import numpy as np
    from matplotlib.artist import Artist
    from matplotlib.colors import ListedColormap
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    figure, ax = figure_and_axes(ax)
    # each pixel centred on its grid point: the image reaches half a cell beyond the first and
    # the last (an extent of x[0]..x[-1] drew cell k at x[0] + (k + 1/2)·span/n, up to half a
    # cell away from x[k])
    dx = (basin.x[-1] - basin.x[0]) / (basin.x.size - 1)
    dv = (basin.v[-1] - basin.v[0]) / (basin.v.size - 1)
    extent = (basin.x[0] - dx / 2, basin.x[-1] + dx / 2, basin.v[0] - dv / 2, basin.v[-1] + dv / 2)
    shown = np.where(basin.safe, np.nan, basin.t_capsize)
    latest = float(np.nanmax(shown)) if np.isfinite(shown).any() else basin.t_end
    # magma without its top, which is almost white: the late capsizes stay apart from the
    # safe states (white)
    colours = ListedColormap(pyplot().get_cmap("magma")(np.linspace(0.0, 0.85, 256)))
    image = ax.imshow(shown, origin="lower", extent=extent, aspect="auto", cmap=colours,
                      vmin=0.0, vmax=max(latest, 1e-9), interpolation="nearest")  # fmt: skip
    # not safe, yet no capsize time: the state stopped being finite or left a GZ table
    stopped = ~basin.safe & np.isnan(basin.t_capsize)
    if stopped.any():
        ax.imshow(np.where(stopped, 1.0, np.nan), origin="lower", extent=extent, aspect="auto",
                  cmap=ListedColormap(["tab:gray"]), vmin=0.0, vmax=1.0,
                  interpolation="nearest")  # fmt: skip
    xx, vv = np.meshgrid(np.linspace(*extent[:2], 400), np.linspace(*extent[2:], 400))
    well = basin.in_safe_well(xx, vv)
    handles: list[Artist] = [Patch(facecolor="white", edgecolor="0.4", label="safe")]
    if well is not None:  # None: the model has no angle of vanishing stability
        ax.contour(xx, vv, well.astype(float), levels=[0.5], colors="tab:blue", linewidths=1.0)
        handles.append(Line2D([], [], color="tab:blue", lw=1.0, label="unforced safe well"))
    if stopped.any():
        handles.append(Patch(facecolor="tab:gray", label="stopped, no capsize time"))
    figure.colorbar(image, ax=ax, label="time to capsize (s)")
    ax.set_xlabel("initial roll angle x0 (rad)")
    ax.set_ylabel("initial roll velocity v0 (rad/s)")
    forcing = basin.model.forcing
    wave = ("" if forcing is None else f", M = {forcing.amplitude:g} rad/s², "
            f"W = {forcing.frequency:g} rad/s")  # fmt: skip
    grey = (f"; grey: {int(stopped.sum())} stopped otherwise (non-finite or beyond the table)"
            if stopped.any() else "")  # fmt: skip
    ax.set_title(f"safe basin (white){wave}: {basin.safe_fraction:.1%} safe, "
                 f"integrity {basin.integrity:.3f}{grey}", fontsize=10)  # fmt: skip
    # below the axes, where it covers no cell
    legend_below(ax, handles=handles, ncol=3, fontsize=8)
    if path is not None:
        save_figure(figure, path)
    return figure


def integrity_curve(
    curve: IntegrityCurve, path: str | os.PathLike[str] | None = None, ax: Axes | None = None
) -> Figure:
    """Integrity (safe share of the unforced safe well) against wave amplitude.

    Parameters
    ----------
    curve : IntegrityCurve
        From :func:`rollmotion.integrity_curve`.
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix), atomically.
    ax : matplotlib.axes.Axes, optional
        Draw into these axes instead of a new figure.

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
    ax.plot(curve.amplitude, curve.integrity, "o-", color="tab:blue")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("wave moment amplitude M (rad/s², per unit roll inertia)")
    ax.set_ylabel("integrity (safe share of the well)")
    ax.grid(alpha=0.3)
    ax.set_title(f"integrity curve, {curve.points} initial states", fontsize=10)
    if path is not None:
        save_figure(figure, path)
    return figure
