"""Plots (matplotlib, the optional extra ``[plot]``, imported only when a plot is asked for).

Every function takes the data it draws and a path or an Axes, and returns the matplotlib
Figure; files are written atomically. One section per capability.
"""

from __future__ import annotations

import io
import os
from typing import TYPE_CHECKING, Any

from ._files import atomic_write_bytes
from ._optional import require

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .basin import IntegrityCurve, SafeBasin

__all__ = ["plot_integrity_curve", "plot_safe_basin", "save_figure"]


def pyplot() -> Any:
    """matplotlib.pyplot on the non-interactive Agg backend (no display needed)."""
    matplotlib = require("matplotlib", "plot")
    matplotlib.use("Agg", force=False)
    return require("matplotlib.pyplot", "plot")


def save_figure(figure: Figure, path: str | os.PathLike[str], dpi: int = 120) -> None:
    """Writes ``figure`` as PNG (or the format of the suffix) atomically, then closes it."""
    buffer = io.BytesIO()
    suffix = os.fspath(path).rsplit(".", 1)[-1].lower()
    figure.savefig(buffer, dpi=dpi, format=suffix if suffix in {"png", "pdf", "svg"} else "png",
                   bbox_inches="tight")  # fmt: skip
    atomic_write_bytes(path, buffer.getvalue())
    pyplot().close(figure)


# -- the paper's figures (HPM against RK4) -------------------------------------------------------


# -- sweeps: safe basins and integrity curves ----------------------------------------------------
def _figure_and_axes(ax: Axes | None) -> tuple[Figure, Axes]:
    if ax is None:
        figure, ax = pyplot().subplots(figsize=(6.0, 4.5))
        return figure, ax
    return ax.figure, ax  # type: ignore[return-value]


def plot_safe_basin(
    basin: SafeBasin, path: str | os.PathLike[str] | None = None, ax: Axes | None = None
) -> Figure:
    """The safe basin in the (x0, v0) plane: safe states white, the others shaded by the time
    they took to capsize (early capsizes dark), with the unforced safe well outlined."""
    import numpy as np

    figure, ax = _figure_and_axes(ax)
    extent = (basin.x[0], basin.x[-1], basin.v[0], basin.v[-1])
    shown = np.where(basin.safe, np.nan, basin.t_capsize)
    latest = float(np.nanmax(shown)) if np.isfinite(shown).any() else basin.t_end
    image = ax.imshow(shown, origin="lower", extent=extent, aspect="auto", cmap="magma",
                      vmin=0.0, vmax=max(latest, 1e-9), interpolation="nearest")  # fmt: skip
    try:
        from .basin import in_safe_well

        xx, vv = np.meshgrid(np.linspace(*extent[:2], 400), np.linspace(*extent[2:], 400))
        well = in_safe_well(basin.model, xx, vv).astype(float)
        ax.contour(xx, vv, well, levels=[0.5], colors="tab:blue", linewidths=1.0)
    except ValueError:
        pass  # no safe well (no angle of vanishing stability)
    figure.colorbar(image, ax=ax, label="time to capsize (s)")
    ax.set_xlabel("initial roll angle x0 (rad)")
    ax.set_ylabel("initial roll velocity v0 (rad/s)")
    forcing = basin.model.forcing
    wave = "" if forcing is None else f", F = {forcing.amplitude:g}, W = {forcing.frequency:g}"
    ax.set_title(f"safe basin (white){wave}: {basin.safe_fraction:.1%} safe, "
                 f"integrity {basin.integrity:.3f}", fontsize=10)  # fmt: skip
    if path is not None:
        save_figure(figure, path)
    return figure


def plot_integrity_curve(
    curve: IntegrityCurve, path: str | os.PathLike[str] | None = None, ax: Axes | None = None
) -> Figure:
    """Integrity (safe share of the unforced safe well) against wave amplitude."""
    figure, ax = _figure_and_axes(ax)
    ax.plot(curve.amplitude, curve.integrity, "o-", color="tab:blue")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("wave moment amplitude F")
    ax.set_ylabel("integrity (safe share of the well)")
    ax.grid(alpha=0.3)
    ax.set_title(f"integrity curve, {curve.points} initial states", fontsize=10)
    if path is not None:
        save_figure(figure, path)
    return figure



# -- decay analysis and identification ------------------------------------------------------------
