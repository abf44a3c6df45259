"""Plots (matplotlib, the optional extra ``[plot]``, imported only when a plot is asked for).

Every function takes the data it draws and a path or an Axes, and returns the matplotlib
Figure; files are written atomically. One section per capability.
"""

from __future__ import annotations

import io
import os
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ._files import atomic_write_bytes
from ._optional import require

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from numpy.typing import ArrayLike

    from .basin import IntegrityCurve, SafeBasin
    from .decay import DecayAnalysis
    from .identify import DecayFit

__all__ = [
    "decay_analysis",
    "decay_fit",
    "envelope_figure",
    "hpm_comparison_figure",
    "integrity_curve",
    "safe_basin",
    "save_figure",
]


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
def hpm_comparison_figure(
    t: ArrayLike,
    curves: Mapping[str, ArrayLike],
    reference: ArrayLike,
    *,
    ylabel: str,
    title: str,
    reference_label: str = "RK4",
) -> Figure:
    """A quantity of HPM series against a reference (the paper's Figs. 2 and 4-10): the
    curves above, their differences from the reference below (log scale)."""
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
    bottom.set_ylabel(f"|HPM - {reference_label}|")
    bottom.set_xlabel("t (s)")
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig  # type: ignore[no-any-return]


def envelope_figure(t: ArrayLike, reference: ArrayLike, series: ArrayLike, *, x0: float,
                    d1: float, title: str) -> Figure:  # fmt: skip
    """Roll decay envelopes (the paper's Fig. 11): the curve, the paper's Eq. (25)
    ±x(0)·e^(-d1·t/2) (exact for the linear part only) and the real envelope through the
    peaks of |x| of the series."""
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



# -- sweeps: safe basins and integrity curves ----------------------------------------------------
def _figure_and_axes(ax: Axes | None) -> tuple[Figure, Axes]:
    if ax is None:
        figure, ax = pyplot().subplots(figsize=(6.0, 4.5))
        return figure, ax
    return ax.figure, ax  # type: ignore[return-value]


def safe_basin(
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


def integrity_curve(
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
def decay_analysis(
    analysis: DecayAnalysis,
    t: ArrayLike,
    x: ArrayLike,
    path: str | os.PathLike[str] | None = None,
) -> Figure:
    """The record with its refined peaks, the envelope through them and the paper's Eq. (25)
    envelope, above the cycles' damping ratio against amplitude."""
    import numpy as np

    plt = pyplot()
    figure: Figure
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), constrained_layout=True)
    t = np.asarray(t, dtype=np.float64)
    x = np.asarray(x, dtype=np.float64)
    top.plot(t, x, lw=0.8, color="0.3", label="record")
    top.plot(analysis.peak_times, analysis.peak_values, "o", ms=3, color="C3", label="peaks")
    after = t[t >= analysis.t_start]
    for sign in (1.0, -1.0):
        top.plot(after, analysis.offset + sign * analysis.envelope(after), color="C0", lw=1.2,
                 label="envelope through the peaks" if sign > 0 else None)  # fmt: skip
        top.plot(after, analysis.offset + sign * analysis.paper_envelope(after), "--",
                 color="C1", lw=1.2, label="Eq. (25) envelope" if sign > 0 else None)  # fmt: skip
    top.axvline(analysis.t_start, color="0.6", lw=0.8, ls=":")
    title = (f"T_d = {analysis.damped_period:.4g} s, T_n = {analysis.natural_period:.4g} s, "
             f"zeta = {analysis.damping_ratio:.4g}")  # fmt: skip
    top.set(xlabel="t (s)", ylabel="roll angle", title=title)
    top.legend(loc="upper right", fontsize=8)
    _zeta_panel(bottom, analysis)
    if path is not None:
        save_figure(figure, path)
    return figure


def decay_fit(fit: DecayFit, path: str | os.PathLike[str] | None = None) -> Figure:
    """The measured and the fitted decays (and their difference), above ζ against amplitude:
    the cycles of the record and the fitted model's equivalent linear damping ratio."""
    import numpy as np

    plt = pyplot()
    figure: Figure
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), constrained_layout=True)
    top.plot(fit.t, fit.measured, lw=0.9, color="0.3", label="measured")
    top.plot(fit.t, fit.fitted, lw=0.9, color="C3", ls="--", label="fitted")
    top.plot(fit.t, fit.residual, lw=0.6, color="C2", label="measured - fitted")
    coefficients = ", ".join(f"{k} = {v:.4g}" for k, v in fit.coefficients.items())
    title = f"{coefficients}; rms = {100 * fit.relative_rms:.2g} % of the release"
    top.set(xlabel="t (s)", ylabel="roll angle (rad)", title=title)
    top.legend(loc="upper right", fontsize=8)
    _zeta_panel(bottom, fit.analysis)
    amplitudes = np.linspace(0.0, float(np.max(fit.analysis.cycle_amplitudes)) * 1.05, 200)
    bottom.plot(amplitudes, fit.damping_ratio_at(amplitudes), color="C3", label="fitted model")
    bottom.legend(fontsize=8)
    if path is not None:
        save_figure(figure, path)
    return figure


def _zeta_panel(ax: Any, analysis: DecayAnalysis) -> None:
    import numpy as np

    ax.plot(analysis.cycle_amplitudes, analysis.damping_ratios, "o", ms=4, color="0.3",
            label="cycles (log decrement)")  # fmt: skip
    amplitudes = np.linspace(0.0, float(np.max(analysis.cycle_amplitudes)) * 1.05, 50)
    ax.plot(amplitudes, analysis.damping_ratio_at(amplitudes), ":", color="C0",
            label="least-squares line")  # fmt: skip
    ax.set(xlabel="amplitude", ylabel="damping ratio zeta", xlim=(0, None))
    ax.legend(fontsize=8)
