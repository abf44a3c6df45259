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
    from matplotlib.figure import Figure

__all__ = ["save_figure"]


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


# -- decay analysis and identification ------------------------------------------------------------
