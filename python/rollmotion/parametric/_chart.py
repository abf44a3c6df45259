"""The linear stability chart of parametric roll (Ince–Strutt): Floquet multipliers over a grid.

.. math::

    x'' + d_1 x' + (k_0 + k_1 \\cos(\\omega_e t + \\varphi_e))\\, x = 0, \\qquad
    k_0 = R_0'(0),\\ k_1 = a\\, R_1'(0)

In the time τ = ωe·t every cell has the period 2π:
``x_ττ + (d1/ωe)·x_τ + (1/r²)·(1 + (k1/k0)·cos(τ + φe))·x = 0``, r = ωe/ω0, ω0 = √k0. The
whole chart is then one batch of the Rust kernel ``rollcore::hill`` (RK4 on both unit initial
states of every cell, cells in lanes, fused multiply-adds, all cores, the interpreter released),
whose end states are the columns of the monodromy matrix M. It computes what one
:func:`rollmotion.sweep` of the cells would (two trajectories per cell with the per-trajectory
coefficients c1 = 1/r², d1 = d1/ωe, parametric amplitude k1/k0, t_end = 2π; tested to agree to
rounding), four times faster: the linear equation needs no capsize checks, nonlinear terms or
per-lane cosines.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _rollcore
from .._validation import float_array, integer, real_number, shown
from ..errors import ConvergenceWarning, InvalidArgumentError
from ..models import RollModel

if TYPE_CHECKING:
    import pandas
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["StabilityChart", "default_steps_per_period", "linearisation", "stability_chart"]

FloatArray = NDArray[np.float64]

#: The error of the multipliers the default steps aim at, relative to max(1, |μ|): a hundred
#: times below the 1e-9 promised, for the terms of RK4's error that the estimate leaves out and
#: so that det M (Liouville) holds to 1e-12 with damping ratios up to about 0.05.
_TARGET = 1e-11
_MIN_STEPS = 64
#: The largest frequency ratio ωe/ω0 of a grid (far beyond any tongue of interest).
MAX_RATIO = 1e3
#: The most cells (amplitudes x ratios, times disturbances for a map) of one grid: 2^26, about
#: 10 GiB at the peak (150 B a cell measured for the chart, 145 B a run for the map).
MAX_CELLS = 1 << 26
_MAX_STEPS = 1 << 20


@dataclass(frozen=True)
class Linearisation:
    """The model linearised about upright: ``x'' + d1·x' + (k0 + a·k1_unit·cos(ωe·t + φe))·x``.

    Attributes
    ----------
    k0 : float
        R0'(0) (1/s²), ω0².
    k1_per_amplitude : float
        R1'(0) (1/s²) per unit of the parametric amplitude: k0 in the Mathieu form (R1 = R0,
        so that k1 = h·k0), a separate R1's slope at 0 otherwise.
    d1 : float
        The linear damping (1/s); the other damping terms have no slope at v = 0.
    phase : float
        φe (rad) of the model's parametric term (0 without one); it does not change |μ|.
    """

    k0: float
    k1_per_amplitude: float
    d1: float
    phase: float

    @property
    def natural_frequency(self) -> float:
        """ω0 = √k0 (rad/s)."""
        return math.sqrt(self.k0)


def linearisation(model: RollModel) -> Linearisation:
    """The linear Hill equation of ``model`` about upright (see :class:`Linearisation`).

    Parameters
    ----------
    model : RollModel
        The model; its forcing is ignored (the chart is the stability of upright).

    Returns
    -------
    Linearisation

    Raises
    ------
    InvalidArgumentError
        Not a RollModel, or R0'(0) <= 0 (no natural frequency to scale the chart by).
    """
    if not isinstance(model, RollModel):
        raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")
    k0 = float(model.restoring.stiffness(0.0))
    if not k0 > 0:
        raise InvalidArgumentError(
            f"model.restoring: R0'(0) = {k0!r}: must be > 0 (the chart is scaled by ω0 = √R0'(0))"
        )
    p = model.parametric
    k1 = k0
    if p is not None and p.restoring is not None:
        k1 = float(p.restoring.stiffness(0.0))
    return Linearisation(k0, k1, model.damping.linear, 0.0 if p is None else p.phase)


def default_steps_per_period(frequency_ratio: ArrayLike, relative_amplitude: float,
                             damping: float = 0.0) -> int:  # fmt: skip
    """RK4 steps per period 2π/ωe for multipliers within 1e-9 of exact (relative to
    max(1, |μ|)).

    RK4 advances a mode e^(λτ) by R(λh) = e^(λh)·(1 - (λh)⁵/120 + O(h⁶)), so over one period of
    N steps the multiplier's relative error is about θ⁵/(120·N⁴), θ = 2π·max|λ| in the time
    τ = ωe·t. With stiffness at most (1 + |k1/k0|)/r² and damping c = d1/ωe in τ,
    |λ| <= max(√((1 + |k1/k0|)/r²), |c|); N is the smallest even number with
    θ⁵/(120·N⁴) <= 1e-11, at least 64: a factor 100 of margin for the terms the estimate leaves
    out (the coefficient's own variation), and enough for μ1·μ2 = det M = e^(-d1·T) to hold to
    1e-12 (RK4's determinant errs by about 5·(c/ω)·θ⁵/(120·N⁴) per period, c/ω = 2ζ).
    Checked against DOP853 monodromies at rtol 1e-13 (multipliers to 1e-9) and Liouville's
    formula (1e-12) in tests/test_parametric_chart.py.

    Parameters
    ----------
    frequency_ratio : array_like
        r = ωe/ω0 of the cells (> 0).
    relative_amplitude : float
        The largest |k1/k0| of the cells.
    damping : float
        The largest |d1|/ω0 of the cells (d1 in 1/s, ω0 in rad/s).

    Returns
    -------
    int
        N, even, from 64 to 2^20.

    Raises
    ------
    InvalidArgumentError
        A ratio that is not finite and > 0.
    """
    ratio = float_array("frequency_ratio", frequency_ratio)
    if ratio.size == 0 or not bool(np.all(ratio > 0)):
        raise InvalidArgumentError("frequency_ratio: must hold values > 0")
    amplitude = real_number("relative_amplitude", relative_amplitude)
    damping_ratio = real_number("damping", damping)
    for name, value in (("relative_amplitude", amplitude), ("damping", damping_ratio)):
        if not math.isfinite(value):
            raise InvalidArgumentError(f"{name} = {shown(value)}: must be finite")
    log_theta = _log_theta(float(ratio.min()), abs(amplitude), abs(damping_ratio))
    # N = (θ⁵/(120·target))^(1/4), in logarithms (θ may be huge for an absurd grid)
    log_steps = (5.0 * log_theta - math.log(120.0 * _TARGET)) / 4.0
    if log_steps > math.log(_MAX_STEPS):
        raise InvalidArgumentError(
            f"frequency_ratio = {shown(float(ratio.min()))}, amplitude {shown(amplitude)}: a "
            "chart this stiff needs more than 2^20 RK4 steps per period (a ratio too small, or "
            "an amplitude or damping too large)"
        )
    steps = math.ceil(math.exp(log_steps))
    steps += steps % 2
    return int(min(max(steps, _MIN_STEPS), _MAX_STEPS))


def _log_theta(ratio: float, relative: float, damping: float) -> float:
    """Ln θ, θ = 2π·max(√(1 + |k1/k0|)/r, |d1|/(ω0·r)), without overflow."""
    stiff = 0.5 * math.log1p(relative) if relative < 1e300 else 0.5 * math.log(relative)
    damp = math.log(damping) if damping > 0 else -math.inf
    return math.log(2 * math.pi) + max(stiff, damp) - math.log(ratio)


def _error_estimate(theta: float, steps: int) -> float:
    return theta**5 / (120.0 * steps**4)


def _grid(name: str, value: ArrayLike, *, low: float, strict: bool,
          high: float = 1e300) -> FloatArray:  # fmt: skip
    array = float_array(name, value)
    if array.size == 0:
        raise InvalidArgumentError(f"{name}: must hold at least one value")
    below = np.flatnonzero(array <= low) if strict else np.flatnonzero(array < low)
    if below.size:
        i = int(below[0])
        relation = ">" if strict else ">="
        raise InvalidArgumentError(f"{name}[{i}] = {shown(array[i])}: must be {relation} {low:g}")
    above = np.flatnonzero(array > high)
    if above.size:
        i = int(above[0])
        raise InvalidArgumentError(f"{name}[{i}] = {shown(array[i])}: must be <= {high:g}")
    steps = np.flatnonzero(np.diff(array) <= 0)
    if steps.size:
        i = int(steps[0]) + 1
        before = shown(array[i - 1])
        raise InvalidArgumentError(
            f"{name}[{i}] = {shown(array[i])}: must be strictly increasing (after {before})"
        )
    return array


class _Monodromies:
    """Monodromy matrices of the linear Hill equation in τ, from the Rust kernel
    ``rollcore::hill`` (RK4, both columns of M in lanes of cells, AVX-512/AVX2 copies, rayon).
    """

    def __init__(self, lin: Linearisation, steps: int) -> None:
        self.lin = lin
        self.steps = steps

    def trace_det(
        self, ratio: FloatArray, amplitude: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """M (n, 2, 2) in (x, dx/dτ) for cells (ratio[j], amplitude[j]), and tr M, det M (inf
        where M overflowed).
        """
        we = ratio * self.lin.natural_frequency
        m = _rollcore.hill_monodromies(
            np.ascontiguousarray(1.0 / ratio**2),
            np.ascontiguousarray(self.lin.d1 / we),
            np.ascontiguousarray(amplitude * (self.lin.k1_per_amplitude / self.lin.k0)),
            phase=self.lin.phase,
            steps=self.steps,
        )
        with np.errstate(all="ignore"):
            tr = m[:, 0, 0] + m[:, 1, 1]
            det = m[:, 0, 0] * m[:, 1, 1] - m[:, 0, 1] * m[:, 1, 0]
        bad = ~np.isfinite(tr) | ~np.isfinite(det)
        tr[bad], det[bad] = np.inf, np.inf
        return m, tr, det


#: The a-priori relative error of max|μ| per period that :func:`upright_exponents` aims at
#: (RK4's estimate θ⁵/(120·N⁴)): an error of about 1e-8/T in the exponent (measured up to
#: 1e-7/T), for ten times fewer steps than the chart's 1e-11.
_EXPONENT_TARGET = 1e-8


def upright_exponents(lin: Linearisation, ratio: FloatArray, amplitude: FloatArray,
                      dt: float | None = None) -> tuple[FloatArray, NDArray[np.bool_]]:  # fmt: skip
    """The Floquet exponent of upright, λ = ln(max|μ|)/T (1/s), and whether upright is
    unstable, for cells given as pairs (ratio[k], amplitude[k]).

    .. math::

        x'' + d_1 x' + (k_0 + a k_1 \\cos(\\omega_e t + \\varphi_e))\\, x = 0,
        \\qquad x(t + T) = \\mu\\, x(t),\\ T = 2\\pi/\\omega_e

    The monodromies of :func:`stability_chart` (the Rust kernel ``rollcore::hill``), with each
    cell's steps per period from RK4's error estimate θ⁵/(120·N⁴) (see
    :func:`default_steps_per_period`) at 1e-8 rather than 1e-11 (about ten times fewer steps),
    at least 64, with ``dt`` at most four times the steps of a run at dt over the period (an
    error 256 times below that run's own), rounded up to one of 8 levels per octave, one kernel
    run per level. Measured on 201 x 201 cells (d1 = 0.02 1/s, c1 = 0.36, r = 0.5..3,
    h = 0..1): λ within 9e-8 1/s (2e-8 where |λ| < 1e-3 1/s) and 1e-3 of itself of
    :attr:`StabilityChart.exponent`, and the same cells unstable.
    "Unstable" is :attr:`StabilityChart.unstable`: |tr M| > 1 + e^(-d1·T), every cell when
    d1 < 0.

    Parameters
    ----------
    lin : Linearisation
        The model about upright.
    ratio, amplitude : ndarray (n,)
        r = ωe/ω0 (> 0) and the parametric amplitude a (>= 0) of each cell.
    dt : float, optional
        The step (s) of the runs the exponents are for.

    Returns
    -------
    exponent : ndarray (n,)
        λ (1/s); inf where M overflowed over one period.
    unstable : ndarray (n,) of bool
    """
    n = ratio.size
    exponent, unstable = np.full(n, np.nan), np.zeros(n, dtype=bool)
    if n == 0:
        return exponent, unstable
    relative = np.abs(amplitude * (lin.k1_per_amplitude / lin.k0))
    damping = abs(lin.d1) / lin.natural_frequency
    stiff = 0.5 * np.log1p(np.minimum(relative, 1e300))
    damp = math.log(damping) if damping > 0 else -math.inf
    log_theta = math.log(2 * math.pi) + np.maximum(stiff, damp) - np.log(ratio)
    log_steps = (5.0 * log_theta - math.log(120.0 * _EXPONENT_TARGET)) / 4.0
    raw = np.ceil(np.exp(np.minimum(log_steps, math.log(_MAX_STEPS))))
    if dt is not None:  # no finer than four times a run's steps over the period
        raw = np.minimum(raw, np.ceil(8 * math.pi / (ratio * lin.natural_frequency * dt)))
    raw = np.clip(raw, _MIN_STEPS, _MAX_STEPS)
    levels, which = np.unique(raw.astype(np.int64), return_inverse=True)
    steps = np.array([_quantised(int(s) + int(s) % 2) for s in levels])[which.ravel()]
    for level in np.unique(steps):
        cells = np.flatnonzero(steps == level)
        _, tr, det = _Monodromies(lin, int(level)).trace_det(ratio[cells], amplitude[cells])
        period = 2.0 * math.pi / (ratio[cells] * lin.natural_frequency)
        with np.errstate(all="ignore"):
            modulus = np.abs(_multipliers(tr, det)[:, 0])
            exponent[cells] = np.where(np.isfinite(tr), np.log(modulus) / period, np.inf)
            margin = _margin(tr, np.exp(-lin.d1 * period))
        unstable[cells] = (margin > 0) | (lin.d1 < 0)
    return exponent, unstable


def _multipliers(tr: FloatArray, det: FloatArray) -> NDArray[np.complex128]:
    """The roots of μ² - tr·μ + det = 0, (..., 2), the larger in modulus first."""
    half = tr.astype(np.complex128) / 2
    root = np.sqrt(half * half - det)
    # the root of larger modulus without cancellation; the other from the product (det)
    big = np.where(half.real >= 0, half + root, half - root)
    with np.errstate(divide="ignore", invalid="ignore"):
        small = np.where(big != 0, det / big, 0.0)
    return np.stack([big, small], axis=-1)


def _margin(tr: FloatArray, liouville: FloatArray) -> FloatArray:
    """|tr M| - (1 + det M), det M = e^(-d1·T) (Liouville): > 0 exactly where max|μ| > 1 for
    d1 >= 0 (a real multiplier beyond ±1); smooth in the amplitude, so a root finder's function.
    """
    return np.abs(tr) - (1.0 + liouville)


@dataclass(frozen=True, eq=False)
class StabilityChart:
    """The Floquet multipliers of the linearised model over a grid (see :func:`stability_chart`).

    Arrays are of shape (len(amplitude), len(frequency_ratio)): a row per amplitude.

    Attributes
    ----------
    frequency_ratio : ndarray (nr,)
        r = ωe/ω0 (-).
    amplitude : ndarray (na,)
        The parametric amplitude a: h of the Mathieu form (k1 = h·k0), or the scale of a
        separate R1 (k1 = a·R1'(0)).
    multipliers : ndarray (na, nr, 2) of complex
        The two Floquet multipliers of each cell, the larger in modulus first.
    monodromy : ndarray (na, nr, 2, 2)
        M over one period in the state (x, dx/dτ), τ = ωe·t.
    steps_per_period : ndarray (nr,) of int
        RK4 steps per period of each column (the default: :func:`default_steps_per_period` of
        the column, rounded up to one of 8 levels per octave).
    error_estimate : float
        The a-priori relative error of the multipliers, the largest θ⁵/(120·N⁴) of the columns
        (see :func:`default_steps_per_period`).
    natural_frequency : float
        ω0 = √R0'(0) (rad/s).
    damping : float
        d1 (1/s).
    k1_per_amplitude : float
        R1'(0) per unit amplitude (1/s²).
    """

    frequency_ratio: FloatArray
    amplitude: FloatArray
    multipliers: NDArray[np.complex128] = field(repr=False)
    monodromy: FloatArray = field(repr=False)
    steps_per_period: NDArray[np.int64]
    error_estimate: float
    natural_frequency: float
    damping: float
    k1_per_amplitude: float
    _lin: Linearisation = field(repr=False)

    @property
    def multiplier(self) -> FloatArray:
        """max|μ| of each cell (-)."""
        return np.asarray(np.abs(self.multipliers[..., 0]))

    @property
    def period(self) -> FloatArray:
        """T = 2π/ωe of each column (s), shape (nr,)."""
        return np.asarray(2.0 * math.pi / (self.frequency_ratio * self.natural_frequency))

    @property
    def exponent(self) -> FloatArray:
        """The growth rate ln(max|μ|)/T (1/s): > 0 where the upright ship is unstable."""
        with np.errstate(divide="ignore", over="ignore"):
            return np.asarray(np.log(self.multiplier) / self.period)

    @property
    def margin(self) -> FloatArray:
        """|tr M| - (1 + e^(-d1·T)) (-): > 0 exactly where max|μ| > 1 (for d1 >= 0); inf where
        the growth over one period overflowed (|μ| beyond 1e308).
        """
        with np.errstate(all="ignore"):
            tr = self.monodromy[..., 0, 0] + self.monodromy[..., 1, 1]
            margin = _margin(tr, np.exp(-self.damping * self.period))
        return np.where(np.isinf(self.multiplier), np.inf, margin)

    @property
    def unstable(self) -> NDArray[np.bool_]:
        """Cells where the upright ship is unstable: max|μ| > 1, read as |tr M| > 1 + det M with
        det M = e^(-d1·T) (so that the undamped stable cells, |μ| = 1, are not decided by
        rounding); every cell when d1 < 0.
        """
        if self.damping < 0:
            return np.ones(self.multiplier.shape, dtype=bool)
        return np.asarray(self.margin > 0)

    @property
    def threshold(self) -> FloatArray:
        """The smallest unstable amplitude at each ratio, shape (nr,); NaN where no amplitude of
        the grid is unstable.

        Found by Brent's method on the margin |tr M| - (1 + e^(-d1·T)) (zero where
        max|μ| = 1, and smooth there) in the amplitude, bracketed by the first unstable row of
        the grid and the row below it (or 0), to 1e-12 in the amplitude where the margin
        crosses zero with a slope; each evaluation is a run of the Rust kernel. A column
        unstable at amplitude 0 (d1 < 0, or a margin >= 0 there), or an undamped one whose
        margin at amplitude 0 is zero to within its rounding, 1e-12·(1 + e^(-d1·T)) (exactly
        at r = 2/n, where the tongue touches a = 0), has threshold 0. Near a = 0 the margin of
        the n-th tongue is flat (of order a^(2n) less a term in d1²), so there its rounding
        (about 5e-14), not Brent, limits the threshold: undamped, Brent from a = 0 would
        return 3e-7 at r = 2 and 6e-4 at r = 1 instead of 0; damped at r = 2, a damping ratio
        ζ of 1e-6 gives a threshold within 0.5 % of 4ζ, 3e-7 within 3 %, 1e-7 within 25 %,
        and below that the rounding dominates (ζ = 1e-8: 7 times 4ζ).
        """
        cached = self.__dict__.get("_threshold_cache")
        if cached is None:
            cached = _thresholds(self)
            object.__setattr__(self, "_threshold_cache", cached)
        return np.asarray(cached)

    def to_pandas(self) -> pandas.DataFrame:
        """One row per cell: frequency_ratio, amplitude, multiplier, exponent (1/s), unstable
        (needs pandas).
        """
        from .._optional import require

        pd = require("pandas", "pandas")
        return pd.DataFrame(self.columns())

    def columns(self) -> dict[str, NDArray[Any]]:
        """The cells as flat columns (amplitude-major), as :meth:`to_pandas` and :meth:`to_csv`
        write them.
        """
        ratio, amplitude = np.meshgrid(self.frequency_ratio, self.amplitude)
        return {"frequency_ratio": ratio.ravel(), "amplitude": amplitude.ravel(),
                "multiplier": self.multiplier.ravel(), "exponent": self.exponent.ravel(),
                "unstable": self.unstable.ravel()}  # fmt: skip

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes :meth:`columns` as CSV (shortest exact floats) to ``path``, atomically.

        Parameters
        ----------
        path : path-like
            The file to write.

        Raises
        ------
        OSError
            ``path`` cannot be written.
        """
        from .._files import atomic_write_text
        from .._validation import path_like

        atomic_write_text(path_like("path", path), _csv_text(self.columns()))

    def plot(self, path: str | os.PathLike[str] | None = None, *, ax: Axes | None = None,
             threshold: bool = True) -> Figure:  # fmt: skip
        """The Ince–Strutt chart (see :func:`rollmotion.plotting.stability_chart`).

        Parameters
        ----------
        path : path-like, optional
            Also write the figure there (PNG, PDF or SVG by suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes.
        threshold : bool
            Draw :attr:`threshold`.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plotting.parametric import stability_chart as draw

        return draw(self, path, ax=ax, threshold=threshold)

    def __repr__(self) -> str:
        r, a = self.frequency_ratio, self.amplitude
        return (f"StabilityChart({a.size} amplitudes x {r.size} ratios, r = {r[0]:g}..{r[-1]:g}, "
                f"{int(self.unstable.sum())} unstable cells, {int(self.steps_per_period.min())}.."
                f"{int(self.steps_per_period.max())} steps per period)")  # fmt: skip


def _csv_text(columns: dict[str, NDArray[Any]]) -> str:
    lines = [",".join(columns)]
    values = [c.astype(int).tolist() if c.dtype == bool else c.tolist() for c in columns.values()]
    lines += [",".join(map(repr, row)) for row in zip(*values)]
    return "\n".join(lines) + "\n"


def stability_chart(
    model: RollModel,
    frequency_ratio: ArrayLike,
    amplitude: ArrayLike,
    *,
    steps_per_period: int | None = None,
) -> StabilityChart:
    """The Ince–Strutt chart of parametric roll: Floquet multipliers of the linearised model.

    .. math::

        x'' + d_1 x' + (k_0 + k_1 \\cos(\\omega_e t + \\varphi_e))\\, x = 0

    with k0 = R0'(0), k1 = a·R1'(0) (the Mathieu form R1 = R0: k1 = h·k0), d1 the linear damping,
    ωe = r·ω0, ω0 = √k0; over one period T = 2π/ωe for every pair (r, a) of the grid. The
    monodromy matrices come from a Rust batch kernel (RK4, two unit initial states per cell,
    all cells at once, the interpreter released), in the time τ = ωe·t where every cell has
    the period 2π.

    In the time s = τ/2 - π/2 the undamped equation is Mathieu's
    ``x'' + (α - 2q·cos 2s)·x = 0`` with α = 4/r² and q = 2·(k1/k0)/r², i.e. h = q·r²/2 in
    the Mathieu form: the boundaries of the tongues are scipy's characteristic values
    ``mathieu_a(n, q)``, ``mathieu_b(n, q)`` (tested to 1e-6).

    Parameters
    ----------
    model : RollModel
        The ship; its forcing is ignored, its parametric term (if any) gives R1 and φe; the
        frequency and amplitude of that term are replaced by the grid's.
    frequency_ratio : array_like (nr,)
        r = ωe/ω0 (-), > 0 and <= 1000, strictly increasing; the principal tongue is at r = 2.
    amplitude : array_like (na,)
        The parametric amplitude a (-), >= 0, strictly increasing.
    steps_per_period : int, optional
        RK4 steps per period (even, 16 to 2^20) for every column; by default each column's
        :func:`default_steps_per_period` (multipliers within 1e-9), rounded up to one of 8
        levels per octave (one kernel run per level).

    Returns
    -------
    StabilityChart

    Raises
    ------
    InvalidArgumentError
        Not a RollModel, R0'(0) <= 0, an empty, non-finite, non-positive (ratio), negative
        (amplitude) or unsorted grid, one of more than 2^26 cells, or a bad
        ``steps_per_period``.

    Warns
    -----
    ConvergenceWarning
        ``steps_per_period`` too few for an error estimate below 1e-6; or a tongue the grid's
        columns miss: at the top amplitude, upright unstable at some of 7 ratios probed between
        two neighbouring columns, in a run that reaches neither column's unstable cell (the
        n-th tongue is O(a^n) wide, so a coarse ratio grid can step over a high one entirely).

    Examples
    --------
    >>> import numpy as np, rollmotion as rm
    >>> ship = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25))
    >>> chart = rm.stability_chart(ship, np.linspace(1.5, 2.5, 11), np.linspace(0, 0.5, 11))
    >>> round(float(chart.threshold[5]), 4)   # at r = 2: about 4ζ = 4·0.02/(2·0.5)
    0.08
    """
    lin = linearisation(model)
    ratio = _grid("frequency_ratio", frequency_ratio, low=0.0, strict=True, high=MAX_RATIO)
    amp = _grid("amplitude", amplitude, low=0.0, strict=False)
    if amp.size * ratio.size > MAX_CELLS:  # about 150 B a cell at the peak
        raise InvalidArgumentError(
            f"amplitude x frequency_ratio = {amp.size} x {ratio.size} = "
            f"{amp.size * ratio.size} cells: more than {MAX_CELLS} (2^26, about 10 GiB at the "
            "peak); split the grid"
        )
    relative = float(amp[-1]) * abs(lin.k1_per_amplitude / lin.k0)
    damping = abs(lin.d1) / lin.natural_frequency
    default_steps_per_period(ratio, relative, damping)  # refuses a grid too stiff for RK4
    # ln θ of every column at once (a loop over the columns took hours for 1e9 of them)
    log_theta = _log_theta(1.0, relative, damping) - np.log(ratio)
    if steps_per_period is None:  # default_steps_per_period of each column, quantised
        log_steps = (5.0 * log_theta - math.log(120.0 * _TARGET)) / 4.0
        raw = np.ceil(np.exp(np.minimum(log_steps, math.log(_MAX_STEPS)))).astype(np.int64)
        raw = np.clip(raw + raw % 2, _MIN_STEPS, _MAX_STEPS)
        levels, which = np.unique(raw, return_inverse=True)
        steps = np.array([_quantised(int(n)) for n in levels], dtype=np.int64)[which.ravel()]
    else:
        given = integer("steps_per_period", steps_per_period, low=16, high=_MAX_STEPS)
        if given % 2:
            raise InvalidArgumentError(f"steps_per_period = {given}: must be even")
        steps = np.full(ratio.size, given)
    errors = np.exp(np.minimum(5 * log_theta - np.log(120.0 * steps.astype(float) ** 4), 700.0))
    if errors.max() > 1e-6:
        j = int(np.argmax(errors))
        warnings.warn(
            f"steps_per_period = {int(steps[j])}: the multipliers' error may reach "
            f"{errors[j]:.2g} (RK4's estimate at r = {ratio[j]:g}); the default would be "
            f"{default_steps_per_period([ratio[j]], relative, damping)}",
            ConvergenceWarning,
            stacklevel=2,
        )
    shape = (amp.size, ratio.size)
    monodromy = np.empty((*shape, 2, 2))
    for n in np.unique(steps):
        columns = np.flatnonzero(steps == n)
        grid_r, grid_a = np.meshgrid(ratio[columns], amp)
        m, _, _ = _Monodromies(lin, int(n)).trace_det(grid_r.ravel(), grid_a.ravel())
        monodromy[:, columns] = m.reshape((amp.size, columns.size, 2, 2))
    with np.errstate(all="ignore"):  # a growth beyond 1e308 over one period: inf, see below
        tr = monodromy[..., 0, 0] + monodromy[..., 1, 1]
        det = (
            monodromy[..., 0, 0] * monodromy[..., 1, 1]
            - monodromy[..., 0, 1] * monodromy[..., 1, 0]
        )
        mult = _multipliers(tr, det)
    overflow = ~np.isfinite(monodromy).all(axis=(-2, -1)) | ~np.isfinite(mult).all(axis=-1)
    mult[overflow] = (np.inf, np.nan)
    chart = StabilityChart(ratio, amp, mult, monodromy, steps, float(errors.max()),
                           lin.natural_frequency, lin.d1, lin.k1_per_amplitude, lin)  # fmt: skip
    _warn_missed_tongues(chart)
    return chart


#: Ratios probed inside each interval of the ratio grid, at the top amplitude, for a tongue
#: that falls between two columns (the n-th tongue is O(a^n) wide).
_PROBES = 8


def _warn_missed_tongues(chart: StabilityChart) -> None:
    """A ConvergenceWarning where the top row of the chart is unstable at ratios between two
    neighbouring columns, in a run of ratios that reaches neither column's own unstable cell: a
    tongue (widest at the top amplitude) that the grid's columns miss, absent from the chart
    (r = 0.3..3 in steps of 0.1, h <= 1, ζ = 0.01: the 4th and 5th tongues, |μ| = 2.05 and
    1.99, between columns).
    """
    ratio, top = chart.frequency_ratio, float(chart.amplitude[-1])
    if ratio.size < 2 or top <= 0.0 or chart.damping < 0:
        return
    fraction = np.arange(1, _PROBES) / _PROBES
    probe = ratio[:-1, None] + np.diff(ratio)[:, None] * fraction  # (intervals, probes)
    largest = np.zeros(probe.shape)
    margin = np.full(probe.shape, -np.inf)
    # the left column's steps: RK4's error only falls with the ratio (θ ∝ 1/r)
    levels = chart.steps_per_period[:-1]
    for n in np.unique(levels):
        rows = np.flatnonzero(levels == n)
        cells = probe[rows].ravel()
        _, tr, det = _Monodromies(chart._lin, int(n)).trace_det(cells, np.full(cells.size, top))
        period = 2.0 * math.pi / (cells * chart.natural_frequency)
        with np.errstate(all="ignore"):
            margin[rows] = _margin(tr, np.exp(-chart.damping * period)).reshape(rows.size, -1)
            largest[rows] = np.abs(_multipliers(tr, det)[:, 0]).reshape(rows.size, -1)
    column = chart.unstable[-1]
    missed: list[tuple[int, NDArray[np.bool_]]] = []
    for j in np.flatnonzero((margin > 0).any(axis=1)):
        # the probes' unstable runs; a run touching an unstable column is that column's tongue
        flags = margin[j] > 0
        alone = flags.copy()
        if column[j]:  # the run from the left column on
            alone[: _run_length(flags)] = False
        if column[j + 1]:
            alone[flags.size - _run_length(flags[::-1]) :] = False
        if alone.any():
            missed.append((int(j), alone))
    if not missed:
        return
    named = []
    for i, lone in missed[:5]:
        k = int(np.argmax(np.where(lone, largest[i], -1.0)))
        named.append(f"r = {ratio[i]:.6g}..{ratio[i + 1]:.6g} (max|μ| = {largest[i, k]:.4g} at "
                     f"{probe[i, k]:.6g})")  # fmt: skip
    more = f"; and {len(missed) - 5} more" if len(missed) > 5 else ""
    warnings.warn(
        f"stability_chart: at the top amplitude a = {top:g} upright is unstable between "
        "neighbouring columns of frequency_ratio, in a tongue narrower than the grid's step "
        f"that the chart misses: {'; '.join(named)}{more} (refine frequency_ratio there)",
        ConvergenceWarning,
        stacklevel=3,
    )


def _run_length(flags: NDArray[np.bool_]) -> int:
    """The number of leading True values of ``flags``."""
    false = np.flatnonzero(~flags)
    return int(false[0]) if false.size else int(flags.size)


def _quantised(steps: int) -> int:
    """``steps`` rounded up to one of 8 levels per octave (at most 12.5 % more), so that the
    columns of a chart fall into a few groups of equal steps, one kernel run each.
    """
    grain = max(2, 2 ** (int(steps).bit_length() - 4))
    return int(min(-(-steps // grain) * grain, _MAX_STEPS))


def _unstable_at_zero(margin: float, damping: float, liouville: float) -> bool:
    """Whether the upright state is unstable (or neutral) already at a = 0: the margin there is
    >= 0; for an undamped model at r = 2/n it is 0 up to RK4's rounding (-3e-14 to -5e-14
    measured), which is no bracket end for Brent. A damped one, however lightly, is stable at 0
    (margin < 0) and has its threshold above (ζ = 1e-7: about 4ζ at r = 2, 1e-3 at r = 1).
    """
    rounding = 1e-12 * (1.0 + float(liouville))
    return margin >= 0.0 or (damping == 0.0 and margin >= -rounding)


def _thresholds(chart: StabilityChart) -> FloatArray:
    """:attr:`StabilityChart.threshold`: Brent's method per column, on the Rust monodromy."""
    from scipy.optimize import brentq

    unstable = chart.unstable
    amp = chart.amplitude
    out = np.full(chart.frequency_ratio.size, np.nan)
    if chart.damping < 0:
        out[:] = 0.0
        return out
    liouville = np.exp(-chart.damping * chart.period)

    for j, r in enumerate(chart.frequency_ratio):
        rows = np.flatnonzero(unstable[:, j])
        if rows.size == 0:
            continue
        i = int(rows[0])
        ratio = np.array([r])
        engine = _Monodromies(chart._lin, int(chart.steps_per_period[j]))

        def margin(
            a: float, ratio: FloatArray = ratio, j: int = j, engine: _Monodromies = engine
        ) -> float:
            _, tr, _ = engine.trace_det(ratio, np.array([a]))
            return min(float(_margin(tr, liouville[j : j + 1])[0]), 1e300)

        hi = float(amp[i])
        lo = float(amp[i - 1]) if i > 0 else 0.0
        if hi == 0.0 or (lo == 0.0 and _unstable_at_zero(margin(0.0), chart.damping, liouville[j])):
            out[j] = 0.0
            continue
        out[j] = brentq(margin, lo, hi, xtol=1e-13, rtol=4 * np.finfo(float).eps, maxiter=200)
    return out
