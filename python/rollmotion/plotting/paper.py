"""The paper's figures: HPM series against RK4, and the decay envelopes."""

from __future__ import annotations

import re
from collections.abc import Mapping
from typing import TYPE_CHECKING

from ._base import pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

__all__ = ["envelope_figure", "hpm_comparison_figure"]


def hpm_comparison_figure(
    t: ArrayLike,
    curves: Mapping[str, ArrayLike],
    reference: ArrayLike,
    *,
    ylabel: str,
    title: str,
    reference_label: str = "RK4",
    unit: str | None = None,
) -> Figure:
    """A quantity of HPM series against a reference (the paper's Figs. 2 and 4-10): the
    curves above, their differences from the reference below (log scale).

    Parameters
    ----------
    t : array_like
        Times (s).
    curves : mapping of str to array_like
        Each series' values at ``t``, by legend label.
    reference : array_like
        The reference's values at ``t``, in the unit of ``ylabel``.
    ylabel : str
        The quantity and its unit, e.g. "roll angle x (rad)".
    title : str
        The figure's title.
    reference_label : str
        The reference's legend label.
    unit : str, optional
        The unit of the differences (the lower panel's label); default: the unit in
        parentheses at the end of ``ylabel`` ("rad" from "roll angle x (rad)").

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    """
    import numpy as np

    plt = pyplot()
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 2]})  # fmt: skip
    t = np.asarray(t, dtype=float)
    ref = np.asarray(reference, dtype=float)
    top.plot(t, ref, color="black", lw=1.6, label=reference_label)
    for name, values in curves.items():
        y = np.asarray(values, dtype=float)
        top.plot(t, y, lw=1.0, ls="--", label=name)
        bottom.semilogy(t, np.maximum(np.abs(y - ref), 1e-17), lw=0.8, label=name)
    top.set_ylabel(ylabel)
    top.set_title(title)
    top.legend(loc="upper right", fontsize="small")
    if unit is None:
        found = re.search(r"\(([^()]*)\)\s*$", ylabel)
        unit = found.group(1) if found else None
    bottom.set_ylabel(f"|HPM - {reference_label}|" + (f" ({unit})" if unit else ""))
    bottom.set_xlabel("t (s)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig  # type: ignore[no-any-return]


def envelope_figure(t: ArrayLike, reference: ArrayLike, series: ArrayLike, *, x0: float,
                    d1: float, title: str) -> Figure:  # fmt: skip
    """Roll decay envelopes (the paper's Fig. 11): the curve, the paper's Eq. (25)
    ±x(0)·e^(-d1·t/2) (exact for the linear part only) and the real envelope through the
    peaks of |x| of the series.

    Parameters
    ----------
    t : array_like
        Times (s).
    reference : array_like
        The reference decay x(t) (rad), e.g. RK4.
    series : array_like
        The series' x(t) (rad), whose peaks make the real envelope.
    x0 : float
        x(0) (rad) of Eq. (25).
    d1 : float
        The linear damping (1/s) of Eq. (25).
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    MissingDependencyError
        matplotlib is not installed (the extra ``[plot]``).
    """
    import numpy as np

    plt = pyplot()
    t = np.asarray(t, dtype=float)
    x = np.asarray(series, dtype=float)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, np.asarray(reference, dtype=float), color="0.6", lw=0.8, label="RK4")
    linear = x0 * np.exp(-0.5 * d1 * t)
    ax.plot(t, linear, color="tab:red", lw=1.2, label="Eq. (25): ±x(0)·e^(-d1·t/2)")
    ax.plot(t, -linear, color="tab:red", lw=1.2)
    # The real envelope: the crests through the crests, the troughs through the troughs (the
    # start counts as a crest or a trough, since the decay is released at rest).
    padded = np.concatenate(([-np.inf if x[0] > 0 else np.inf], x, [x[-1]]))
    middle = padded[1:-1]
    crests = np.flatnonzero((middle > padded[:-2]) & (middle >= padded[2:]))
    troughs = np.flatnonzero((middle < padded[:-2]) & (middle <= padded[2:]))
    crests, troughs = crests[crests < len(x) - 1], troughs[troughs < len(x) - 1]  # not the end
    ax.plot(t[crests], x[crests], "o-", color="tab:blue", ms=3, lw=1.0,
            label="crests and troughs of the HPM series")  # fmt: skip
    ax.plot(t[troughs], x[troughs], "o-", color="tab:blue", ms=3, lw=1.0)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("roll angle x (rad)")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    fig.tight_layout()
    return fig  # type: ignore[no-any-return]
