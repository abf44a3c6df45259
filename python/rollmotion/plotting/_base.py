"""What every plot shares: pyplot on the Agg backend, atomic saving, a figure for an Axes."""

from __future__ import annotations

import io
import os
from typing import TYPE_CHECKING, Any

from .._files import atomic_write_bytes
from .._optional import require
from .._validation import path_like

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["figure_and_axes", "pyplot", "save_figure"]


def pyplot() -> Any:
    """matplotlib.pyplot on the non-interactive Agg backend (no display needed).

    Returns
    -------
    module
        ``matplotlib.pyplot``.

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    """
    matplotlib = require("matplotlib", "plot")
    matplotlib.use("Agg", force=False)
    return require("matplotlib.pyplot", "plot")


def save_figure(figure: Figure, path: str | os.PathLike[str], dpi: int = 120) -> None:
    """Writes ``figure`` as PNG (or the format of the suffix) atomically, then closes it.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : path-like
        The file; its suffix chooses PNG, PDF or SVG (anything else: PNG).
    dpi : int
        Resolution of a PNG (dots per inch).

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    InvalidArgumentError
        ``path`` is not a path, is a folder, or its folder does not exist.
    OSError
        ``path`` cannot be written.
    """
    path = path_like("path", path)
    buffer = io.BytesIO()
    suffix = os.fspath(path).rsplit(".", 1)[-1].lower()
    figure.savefig(buffer, dpi=dpi, format=suffix if suffix in {"png", "pdf", "svg"} else "png",
                   bbox_inches="tight")  # fmt: skip
    atomic_write_bytes(path, buffer.getvalue())
    pyplot().close(figure)


def figure_and_axes(ax: Axes | None) -> tuple[Figure, Axes]:
    if ax is None:
        figure, ax = pyplot().subplots(figsize=(6.0, 4.5))
        return figure, ax
    return ax.figure, ax  # type: ignore[return-value]
