"""The simplified Ikeda method: its components against amplitude, and beside a measured decay."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any, cast

from ._base import figure_and_axes, pyplot, save_figure

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..ikeda import DecayComparison, IkedaDamping

__all__ = ["ikeda_components", "ikeda_decay"]

_LABELS = {
    "friction": "friction $\\hat B_F$",
    "wave": "wave making $\\hat B_W$",
    "eddy": "eddy making $\\hat B_E$",
    "bilge_keel": "bilge keels $\\hat B_{BK}$",
}
#: Okabe and Ito's colour-blind-safe blue, orange, bluish green and reddish purple, one a
#: component: tab10's adjacent bands (orange and green, green and red) merge for protanopes
#: and deuteranopes.
_COLOURS = ("#0072B2", "#E69F00", "#009E73", "#CC79A7")


def ikeda_components(
    result: IkedaDamping,
    path: str | os.PathLike[str] | None = None,
    ax: Axes | None = None,
) -> Figure:
    """The components of B̂44 stacked against the roll amplitude (deg), or against ω̂ when the
    amplitude is one value and the frequency varies; B44 (N·m·s) on the right-hand axis.

    When a component is negative somewhere (a regression out of its range) the components are
    drawn as lines about zero instead of a stack, which would hide them. When both the
    amplitude and the frequency vary (a 2-D result) the total B̂44 is drawn against the
    amplitude, one curve per frequency. A note in a box names what is outside the
    regression's range.

    Parameters
    ----------
    result : IkedaDamping
        From :func:`rollmotion.ikeda.simplified`.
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

    figure, ax = figure_and_axes(ax)
    columns = result.columns()
    frequencies = np.unique(columns["natural_frequency"])
    per_frequency = frequencies.size > 1 and frequencies.size < columns["amplitude"].size
    by_frequency = np.unique(columns["amplitude"]).size == 1 and columns["omega_hat"].size > 1
    if per_frequency and not by_frequency:
        x = _totals_per_frequency(ax, columns, frequencies)
    else:
        x = _components(ax, columns, "omega_hat" if by_frequency else "amplitude_deg")
    xlabel = (
        "$\\hat\\omega = \\omega\\sqrt{B/2g}$ (-)"
        if by_frequency
        else "roll amplitude $\\varphi_a$ (deg)"
    )
    ax.set(
        xlabel=xlabel,
        ylabel="$\\hat B_{44} = B_{44}/(\\rho\\nabla B^2)\\sqrt{B/2g}$ (-)",
        xlim=(float(np.min(x)), float(np.max(x))),
    )
    ax.set_title("Roll damping components, simplified Ikeda method", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    note = _range_note(result.out_of_range)
    if note:  # headroom for the note (top right), so that it covers no curve
        low, high = ax.get_ylim()
        ax.set_ylim(low, high + (0.12 + 0.08 * note.count("\n")) * (high - low))
    right = ax.twinx()
    low, high = ax.get_ylim()
    right.set_ylim(low * result.b44_scale, high * result.b44_scale)
    right.set_ylabel("$B_{44}$ (N m s)")
    if note:
        ax.text(0.99, 0.98, note, transform=ax.transAxes, ha="right", va="top", fontsize=7,
                color="C3", wrap=True, zorder=5,
                bbox={"facecolor": "white", "edgecolor": "C3", "alpha": 0.9})  # fmt: skip
    if path is not None:
        save_figure(figure, path)
    return figure


def _components(ax: Axes, columns: dict[str, Any], key: str) -> Any:
    """The components against ``key``: stacked when all are >= 0, else lines about zero."""
    import numpy as np

    order = np.argsort(columns[key], kind="stable")
    x = columns[key][order]
    parts = [columns[name][order] for name in _LABELS]
    if all(np.all(part >= 0.0) for part in parts):
        ax.stackplot(x, parts, labels=list(_LABELS.values()), colors=_COLOURS, alpha=0.85)
        ax.set_ylim(0.0, None)
    else:  # a stack of a negative band hides the others: lines, and zero marked
        for part, label, colour in zip(parts, _LABELS.values(), _COLOURS):
            ax.plot(x, part, lw=1.4, label=label, color=colour)
        ax.axhline(0.0, color="0.4", lw=0.8)
    ax.plot(x, columns["total"][order], color="k", lw=1.2, label="total $\\hat B_{44}$")
    return x


def _totals_per_frequency(ax: Axes, columns: dict[str, Any], frequencies: Any) -> Any:
    """B̂44 against the amplitude, one curve per frequency (a 2-D result)."""
    import numpy as np

    colours = pyplot().get_cmap("viridis")(np.linspace(0.0, 0.9, frequencies.size))
    for i, (omega, colour) in enumerate(zip(frequencies, colours)):
        rows = np.flatnonzero(columns["natural_frequency"] == omega)
        rows = rows[np.argsort(columns["amplitude_deg"][rows], kind="stable")]
        labelled = frequencies.size <= 10 or i in (0, frequencies.size - 1)
        label = (f"total $\\hat B_{{44}}$, $\\omega$ = {omega:.4g} rad/s "
                 f"($\\hat\\omega$ = {columns['omega_hat'][rows[0]]:.3g})")  # fmt: skip
        ax.plot(columns["amplitude_deg"][rows], columns["total"][rows], color=colour, lw=1.4,
                marker="." if rows.size < 3 else None,
                label=label if labelled else None)  # fmt: skip
    total = columns["total"]
    if np.all(total >= 0.0):
        ax.set_ylim(0.0, None)
    else:
        ax.axhline(0.0, color="0.4", lw=0.8)
    return columns["amplitude_deg"]


def _range_note(messages: tuple[str, ...]) -> str:
    """One line per kind: the quantities outside the range, the negative components."""
    outside = [m.split(" = ")[0] for m in messages if " is outside the range" in m]
    negative = [m.removeprefix("the ").split(" component is negative")[0]
                for m in messages if " component is negative" in m]  # fmt: skip
    lines = []
    if outside:
        lines.append("outside the regression's range: " + ", ".join(outside))
    if negative:
        lines.append("negative, not physical: " + ", ".join(negative))
    return "\n".join(lines)


def ikeda_decay(comparison: DecayComparison, path: str | os.PathLike[str] | None = None) -> Figure:
    """Three panels: ζ against amplitude (measured cycles; Ikeda at model and full scale), the
    components at model scale, and the measured decay beside the one simulated with the Ikeda
    damping.

    Parameters
    ----------
    comparison : DecayComparison
        From :func:`rollmotion.ikeda.compare_decay`.
    path : path-like, optional
        Where to write the figure (PNG, PDF or SVG by its suffix), atomically.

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

    plt = pyplot()
    figure = plt.figure(figsize=(10, 8.5), constrained_layout=True)
    grid = figure.add_gridspec(2, 2)
    zeta_ax = figure.add_subplot(grid[0, 0])
    parts_ax = figure.add_subplot(grid[0, 1])
    decay_ax = figure.add_subplot(grid[1, :])
    degrees = np.degrees(comparison.amplitude)
    zeta_ax.plot(
        degrees,
        comparison.zeta_measured,
        "o",
        ms=4,
        color="0.25",
        label="measured (log decrement per cycle)",
    )
    zeta_ax.plot(
        degrees,
        comparison.zeta_ikeda,
        "-",
        color="C3",
        label=f"simplified Ikeda, model scale 1:{comparison.scale:g}",
    )
    zeta_ax.plot(
        degrees, comparison.zeta_ikeda_ship, "--", color="C0", label="simplified Ikeda, full scale"
    )
    zeta_ax.set(
        xlabel="roll amplitude $\\varphi_a$ (deg)",
        ylabel="damping ratio $\\zeta$ (-)",
        ylim=(0, None),
    )
    zeta_ax.set_title("Equivalent linear damping ratio against amplitude", fontsize=10)
    zeta_ax.grid(alpha=0.3)
    zeta_ax.legend(fontsize=8)
    ikeda_components(comparison.model, ax=parts_ax)
    parts_ax.set_title(f"Components at model scale 1:{comparison.scale:g}", fontsize=10)
    decay_ax.plot(
        comparison.t, np.degrees(comparison.measured), lw=0.9, color="0.25", label="measured"
    )
    decay_ax.plot(
        comparison.t,
        np.degrees(comparison.simulated),
        lw=0.9,
        color="C3",
        ls="--",
        label="simulated with the Ikeda damping (d1, d2) and c1 = $\\omega_n^2$",
    )
    d = comparison.damping
    decay_ax.set(xlabel="t (s, model scale)", ylabel="roll angle $\\varphi$ (deg)")
    decay_ax.set_title(
        f"Free decay: d1 = {d.linear:.4g} 1/s, d2 = {d.quadratic:.4g} 1/rad "
        f"(fit error {100 * d.fit_error:.2g} %)",
        fontsize=10,
    )
    decay_ax.grid(alpha=0.3)
    decay_ax.legend(loc="upper right", fontsize=8)
    if path is not None:
        save_figure(figure, path)
    return cast("Figure", figure)  # pyplot is imported lazily, as Any
