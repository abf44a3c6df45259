"""What every plot shares: pyplot on the Agg backend, atomic saving, a figure for an Axes."""

from __future__ import annotations

import io
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .._files import atomic_write_bytes
from .._optional import require
from .._validation import path_like
from ..errors import InvalidArgumentError

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "FIGURE_FORMATS",
    "figure_and_axes",
    "figure_format",
    "legend_below",
    "pyplot",
    "save_figure",
]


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
        The file; its suffix chooses PNG, PDF or SVG (no suffix: PNG; see
        ``figure_format``).
    dpi : int
        Resolution of a PNG (dots per inch).

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    InvalidArgumentError
        ``path`` is not a path, has a suffix other than .png, .pdf or .svg, is a folder, or
        its folder does not exist.
    OSError
        ``path`` cannot be written.
    """
    path = path_like("path", path)
    kind = figure_format(path)
    buffer = io.BytesIO()
    figure.savefig(buffer, dpi=dpi, format=kind, bbox_inches="tight")
    atomic_write_bytes(path, buffer.getvalue())
    pyplot().close(figure)


#: The figure formats by suffix; a file without a suffix is PNG.
FIGURE_FORMATS = ("png", "pdf", "svg")


def figure_format(path: str | os.PathLike[str]) -> str:
    """The format of a figure written to ``path``: its suffix, png, pdf or svg (any case), or png
    without one.

    Raises
    ------
    InvalidArgumentError
        Another suffix (``fig.jpg`` or ``fig.eps`` held PNG data: a viewer or LaTeX that trusts
        the suffix cannot read it).
    """
    suffix = Path(os.fspath(path)).suffix.lower().lstrip(".")
    if suffix and suffix not in FIGURE_FORMATS:
        raise InvalidArgumentError(
            f"path = {os.fspath(path)!r}: .{suffix} is not a figure format rollmotion writes; "
            "name the file .png, .pdf or .svg"
        )
    return suffix or "png"


def figure_and_axes(ax: Axes | None) -> tuple[Figure, Axes]:
    """``ax`` and its figure, or a new 6 x 4.5 in figure whose constrained layout keeps every
    label and the legends below the axes on the canvas: a plain ``figure.savefig`` (without
    save_figure's tight box) cut them off.
    """
    if ax is None:
        figure, ax = pyplot().subplots(figsize=(6.0, 4.5), layout="constrained")
        return figure, ax
    return ax.figure, ax  # type: ignore[return-value]


def legend_below(ax: Axes, **options: Any) -> None:
    """A frameless legend centred below ``ax``, under its tick labels and x label: anchored a
    fixed 3.2 font sizes of text below the axes (in axes fractions, -0.13, it fell on the x label
    once the layout shrank the axes).
    """
    from matplotlib.transforms import ScaledTranslation

    fontsize = pyplot().rcParams["font.size"]
    # points to pixels: the transform of dpi_scale_trans (a figure or a subfigure has one)
    below = ax.transAxes + ScaledTranslation(0.0, -3.2 * fontsize / 72.0, ax.figure.dpi_scale_trans)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), bbox_transform=below,
              frameon=False, **options)  # fmt: skip
