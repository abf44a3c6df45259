"""Safe basins and integrity curves: which initial states survive a given sea.

A safe basin is the set of initial states (x0, v0) from which the ship does not capsize
(|x| stays below ``capsize_angle``) within ``t_end``, here on a grid. Its erosion as the wave
grows is measured by the integrity: the fraction of the states inside the unforced safe well

.. math:: |x| < x_v,\\qquad \\tfrac12 v^2 + V(x) < V(x_v),\\qquad
          V(x) = \\tfrac12 c_1 x^2 + \\tfrac14 c_3 x^4 + \\tfrac16 c_5 x^6

(x_v the angle of vanishing stability, V the potential of the still-water restoring R0: the
polynomial's closed form, or the exact integral of a GZ table's pieces) that stay safe
(Thompson's global integrity measure;
Rainey and Thompson, "The transient capsize diagram", Trans. RINA 1991). For the softening ship
x'' + δx' + x - x³ = F·cos(Ωt) Melnikov's criterion gives the threshold where the basin starts to
erode, F_M = δ·(2/3)·sinh(πΩ/√2)/(πΩ) (≈ 0.081 for δ = 0.1, Ω = 0.85); :func:`melnikov_threshold`
scales it to c1, c3.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._sweep import sweep
from ._validation import finite_float, float_array, integer, real_number, shown
from .errors import InvalidArgumentError, OutputTooLargeError
from .models import RollModel

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "IntegrityCurve",
    "SafeBasin",
    "check_grid_size",
    "in_safe_well",
    "integrity_curve",
    "melnikov_threshold",
    "safe_basin",
    "safe_well_extent",
]

FloatArray = NDArray[np.float64]


def _potential(model: RollModel, x: FloatArray) -> FloatArray:
    # a polynomial's beyond 1e77 rad is ±inf or nan (inf·0), a table's beyond its last angle
    # nan: |x| < x_v decides those points
    with np.errstate(over="ignore", invalid="ignore"):
        return model.restoring.potential(x)


def _model(model: Any) -> RollModel:
    if not isinstance(model, RollModel):
        raise InvalidArgumentError(f"model = {shown(model)}: must be a rollmotion.RollModel")
    return model


def _vanishing_angle(model: RollModel) -> float:
    angle = _model(model).angle_of_vanishing_stability
    if angle is None or angle <= 0:
        raise InvalidArgumentError(
            f"model.restoring = {model.restoring!r}: has no finite angle of vanishing stability "
            "(R > 0 for every x > 0 or to the end of its table, or R <= 0 just past upright); "
            "give capsize_angle and the ranges explicitly"
        )
    return angle


def safe_well_extent(model: RollModel) -> tuple[float, float]:
    """(x_v, v_max) of the unforced safe well: the angle of vanishing stability and the speed
    that carries the ship from upright to the hilltop, ``v_max²/2 = V(x_v)``.

    Parameters
    ----------
    model : RollModel
        A softening model (one with an angle of vanishing stability).

    Returns
    -------
    x_v, v_max : float
        In rad and rad/s.

    Raises
    ------
    InvalidArgumentError
        The model has no angle of vanishing stability (it never capsizes).
    """
    xv = _vanishing_angle(model)
    return xv, math.sqrt(2.0 * max(float(_potential(model, np.array(xv))), 0.0))


def in_safe_well(model: RollModel, x: ArrayLike, v: ArrayLike) -> NDArray[np.bool_]:
    """Whether each (x, v) lies inside the unforced safe well: |x| < x_v and energy below the
    hilltop, ``v²/2 + V(x) < V(x_v)``.

    Parameters
    ----------
    model : RollModel
        A softening model (one with an angle of vanishing stability).
    x, v : array_like
        Roll angles (rad) and velocities (rad/s), broadcast together.

    Returns
    -------
    ndarray of bool

    Raises
    ------
    InvalidArgumentError
        The model has no angle of vanishing stability (it never capsizes).
    """
    xv = _vanishing_angle(model)
    xa = float_array("x", x, ndim=None, finite=False)
    va = float_array("v", v, ndim=None, finite=False)
    try:
        np.broadcast_shapes(xa.shape, va.shape)
    except ValueError:
        raise InvalidArgumentError(
            f"x and v: shapes {xa.shape} and {va.shape} do not broadcast together"
        ) from None
    hill = float(_potential(model, np.array(xv)))
    with np.errstate(over="ignore"):  # v beyond 1e154 rad/s: an infinite energy, not in the well
        kinetic = 0.5 * va * va
    return np.asarray((np.abs(xa) < xv) & (kinetic + _potential(model, xa) < hill))


def melnikov_threshold(
    damping: float, frequency: float, *, c1: float = 1.0, c3: float = -1.0
) -> float:
    """The wave moment amplitude above which the stable and unstable manifolds of the hilltop
    saddles first cross, and the safe basin starts to erode (Melnikov's criterion, first order
    in the damping and the forcing).

    For the normalised softening oscillator x'' + δx' + x - x³ = F·cos(Ωt) (c1 = 1, c3 = -1),
    along the heteroclinic orbit x = ±tanh(t/√2),

    .. math:: F_M = \\frac{2\\delta}{3\\pi\\Omega}\\,\\sinh\\frac{\\pi\\Omega}{\\sqrt2}

    (≈ 0.0806 for δ = 0.1, Ω = 0.85). For x'' + d1·x' + c1·x + c3·x³ = M·cos(W·t) (c1 > 0,
    c3 < 0) time scales by ω0 = √c1 and the angle by x_v = √(-c1/c3), so that
    M_M = c1·x_v·F_M(δ = d1/ω0, Ω = W/ω0). Melnikov's method on the heteroclinic orbit
    (Guckenheimer and Holmes, *Nonlinear Oscillations, Dynamical Systems, and Bifurcations of
    Vector Fields*, 1983, §4.5); the erosion it heralds as in Soliman and Thompson, "Integrity
    measures quantifying the erosion of smooth and fractal basins of attraction", J. Sound
    Vib. 135, 1989.

    Parameters
    ----------
    damping : float
        d1, the linear damping coefficient (1/s; δ when c1 = 1).
    frequency : float
        W, the wave frequency (rad/s; Ω = W/ω0 when c1 = 1).
    c1 : float
        The linear restoring coefficient (1/s², > 0); default 1 (the normalised oscillator).
    c3 : float
        The cubic restoring coefficient (1/(s²·rad²), < 0: softening); default -1.

    Returns
    -------
    float
        M_M, the amplitude of the wave moment per unit roll inertia (rad/s²); inf where sinh
        overflows (W/ω0 > 319) and the damping is not 0.

    Raises
    ------
    InvalidArgumentError
        ``damping`` not a finite number >= 0, ``frequency`` not a finite number > 0, ``c1``
        not a finite number > 0 or ``c3`` not a finite number < 0.
    """
    d1 = finite_float("damping", damping)
    w = finite_float("frequency", frequency)
    k1 = finite_float("c1", c1)
    k3 = finite_float("c3", c3)
    if d1 < 0:
        raise InvalidArgumentError(f"damping = {shown(d1)}: must be >= 0 (1/s)")
    if w <= 0:
        raise InvalidArgumentError(f"frequency = {shown(w)}: must be > 0 (rad/s)")
    if k1 <= 0:
        raise InvalidArgumentError(f"c1 = {shown(k1)}: must be > 0 (1/s², a range of stability)")
    if k3 >= 0:
        raise InvalidArgumentError(
            f"c3 = {shown(k3)}: must be < 0 (a softening restoring moment, with hilltops)"
        )
    omega0 = math.sqrt(k1)
    scale = k1 * math.sqrt(-k1 / k3)  # c1·x_v: F of the normalised oscillator -> M
    delta, omega = d1 / omega0, w / omega0
    pw = math.pi * omega
    half = pw / math.sqrt(2.0)
    if half > 709.0:  # sinh beyond the largest float
        return 0.0 if delta == 0 else math.inf
    return scale * delta * (2.0 / 3.0) * math.sinh(half) / pw


@dataclass(frozen=True, eq=False)
class SafeBasin:
    """A grid of initial states and whether each survives.

    Attributes
    ----------
    x, v : ndarray (nx,), (nv,)
        The grid's initial angles and velocities.
    safe : ndarray (nv, nx) of bool
        True where the ship stays up until t_end (row i is v[i]); False also where the run
        stopped without capsizing (its state stopped being finite, or a step went beyond a GZ
        table's last angle: a ``capsize_angle`` beyond the table).
    t_capsize : ndarray (nv, nx)
        When |x| passed ``capsize_angle`` (s); NaN where safe and where the run stopped
        otherwise.
    capsize_angle : float
        The angle (rad) past which a state counted as capsized.
    t_end : float
        The duration of every run (s).
    model : RollModel
        The model the basin is of.
    """

    x: FloatArray
    v: FloatArray
    safe: NDArray[np.bool_]
    t_capsize: FloatArray
    capsize_angle: float
    t_end: float
    model: RollModel = field(repr=False)

    @property
    def safe_fraction(self) -> float:
        """The safe share of the whole grid."""
        return float(self.safe.mean())

    def in_safe_well(self, x: ArrayLike, v: ArrayLike) -> NDArray[np.bool_] | None:
        """Whether each (x, v) lies in the unforced safe well of the model (None when the model
        has no angle of vanishing stability, hence no well).

        Parameters
        ----------
        x, v : array_like
            Roll angles (rad) and velocities (rad/s), broadcast together.

        Returns
        -------
        ndarray of bool or None
        """
        angle = self.model.angle_of_vanishing_stability
        if angle is None or angle <= 0:
            return None
        return in_safe_well(self.model, x, v)

    @property
    def integrity(self) -> float:
        """The safe share of the grid points inside the unforced safe well (0 to 1).

        NaN when there is nothing to measure: the model has no angle of vanishing stability
        (a hardening restoring moment, or a GZ table that stays positive to its end), hence no
        safe well (see :meth:`in_safe_well`), or no grid point lies inside the well.
        """
        xx, vv = np.meshgrid(self.x, self.v)
        well = self.in_safe_well(xx, vv)
        if well is None or not well.any():
            return math.nan
        return float(self.safe[well].mean())

    def __repr__(self) -> str:
        nv, nx = self.safe.shape
        return (f"SafeBasin({nx} x {nv} states, safe {self.safe_fraction:.3f}, "
                f"t_end = {self.t_end:g} s, capsize_angle = {self.capsize_angle:g})")  # fmt: skip

    def plot(self, path: str | os.PathLike[str] | None = None, ax: Axes | None = None) -> Figure:
        """The basin as an image (see :func:`rollmotion.plotting.safe_basin`).

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes instead of a new figure.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from . import plotting

        return plotting.safe_basin(self, path=path, ax=ax)


def _grid_axis(name: str, value: Any, count: int) -> FloatArray:
    try:
        pair = tuple(value)
    except TypeError:
        pair = ()
    if len(pair) != 2:
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be a pair (low, high)")
    try:
        low, high = (finite_float(f"{name}[{i}]", b) for i, b in enumerate(pair))
    except InvalidArgumentError as err:
        raise InvalidArgumentError(f"{name} = {shown(value)}: {err}") from None
    if not low < high:
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be finite with low < high")
    if not math.isfinite(high - low):  # np.linspace would give nan and inf
        raise InvalidArgumentError(
            f"{name} = {shown(value)}: the span high - low is beyond the range of a float "
            "(|span| < 1.8e308)"
        )
    return np.linspace(low, high, count)


def _sweep_options(function: str, options: dict[str, Any], taken: Mapping[str, str]) -> None:
    """Refuses, by name, options that :func:`rollmotion.sweep` does not take, or that
    ``function`` sets itself (``taken``: name -> why), rather than a bare TypeError from the call.
    """
    import inspect

    own = {"model", "x0", "v0", "t_end", "dt", "capsize_angle"}  # arguments of ``function``
    accepted = set(inspect.signature(sweep).parameters) - own - set(taken)
    for key, value in options.items():
        if key in taken:
            raise InvalidArgumentError(
                f"{key} = {shown(value)}: {function} sets {key} itself ({taken[key]})"
            )
        if key not in accepted:
            raise InvalidArgumentError(
                f"{key} = {shown(value)}: not an option of {function} (its sweep options: "
                f"{', '.join(sorted(accepted))})"
            )


def _counts(n: Any) -> tuple[int, int]:
    try:
        pair = tuple(n)
    except TypeError:
        pair = ()
    if len(pair) != 2:
        raise InvalidArgumentError(f"n = {shown(n)}: must be a pair of counts (nx, nv)")
    try:
        return integer("nx", pair[0], low=2), integer("nv", pair[1], low=2)
    except InvalidArgumentError as err:
        raise InvalidArgumentError(f"n = {shown(n)}: {err}") from None


def check_grid_size(
    n: Any,
    *,
    t_end: float,
    dt: float,
    copies: int = 1,
    keep_every: int | None = None,
    max_bytes: int | None = None,
) -> tuple[int, int]:
    """(nx, nv) of a grid of initial states, refused from its size, before anything is
    allocated, when a sweep over it (``copies`` times) would exceed ``max_bytes``.

    Parameters
    ----------
    n : (int, int)
        Points along x and along v.
    t_end, dt : float
        Duration and step (s) of the sweep.
    copies : int
        How many times the grid is swept (one per wave amplitude of an integrity curve), >= 1.
    keep_every : int, optional
        The sweep's ``keep_every`` (decimated trajectories count towards the size).
    max_bytes : int, optional
        The limit (default 2 GiB).

    Returns
    -------
    nx, nv : int

    Raises
    ------
    InvalidArgumentError
        ``n`` is not a pair of counts >= 2, ``copies`` not an integer >= 1, or a bad grid.
    OutputTooLargeError
        The sweep's outputs would exceed ``max_bytes`` (default 2 GiB).
    """
    from . import _rollcore
    from ._validation import U64_MAX, positive_int, real_number
    from .simulate import DEFAULT_MAX_BYTES

    nx, nv = _counts(n)
    states = nx * nv * positive_int("copies", copies)
    limit = positive_int("max_bytes", DEFAULT_MAX_BYTES if max_bytes is None else max_bytes)
    t, h = real_number("t_end", t_end), real_number("dt", dt)
    every = None if keep_every is None else positive_int("keep_every", keep_every)

    def size(count: int, most: int) -> int:
        return _rollcore.sweep_size(count, t_end=t, dt=h, keep_every=every, max_bytes=most)[0]

    try:
        if states > U64_MAX:  # beyond the core's count: n·(one's) + what all share
            one = size(1, U64_MAX)
            shared = 2 * one - size(2, U64_MAX)
            total = states * (one - shared) + shared
            message = (f"the output would take {total} bytes ({total / 2**30:.3f} GiB), more "
                       f"than max_bytes = {limit} ({limit / 2**30:.3f} GiB): use a larger "
                       "keep_every, a shorter t_end or raise max_bytes")  # fmt: skip
        else:
            size(states, limit)
            return nx, nv
    except OutputTooLargeError as err:
        message = str(err)
    raise OutputTooLargeError(
        f"n = ({nx}, {nv}): a grid of {states:.3g} states is too large ({message}; or a smaller "
        "grid)"
    )


def safe_basin(
    model: RollModel,
    x_range: tuple[float, float],
    v_range: tuple[float, float],
    *,
    n: tuple[int, int] = (101, 101),
    t_end: float,
    dt: float,
    capsize_angle: float | None = None,
    **sweep_options: Any,
) -> SafeBasin:
    """Safe or not, and when it capsized, for each state of an nx x nv grid.

    Parameters
    ----------
    model : RollModel
        Usually with forcing (a regular beam sea); the grid is the state at t = 0.
    x_range, v_range : (float, float)
        The grid's bounds, included: initial angles (rad) and velocities (rad/s).
    n : (int, int)
        Points along x and along v, each >= 2.
    t_end, dt : float
        Duration and step (s), as for :func:`rollmotion.sweep`.
    capsize_angle : float, optional
        The angle (rad) past which a state has capsized. Default: the angle of vanishing
        stability.
    **sweep_options
        Passed to :func:`rollmotion.sweep` (client, store, progress, threads, ...).

    Returns
    -------
    SafeBasin
        ``safe`` and ``t_capsize`` on the grid, with ``safe_fraction`` and ``integrity``.

    Raises
    ------
    InvalidArgumentError
        A bad grid (``n`` not a pair of counts >= 2, bounds not finite and increasing or
        further apart than the range of a float), a bad ``t_end``, ``dt`` or
        ``capsize_angle``; an option :func:`rollmotion.sweep` does not take, or ``x0`` / ``v0``
        (the grid gives them).
    OutputTooLargeError
        The sweep's outputs would exceed ``max_bytes`` (default 2 GiB), said before allocating.
    """
    model = _model(model)
    _sweep_options("safe_basin", sweep_options, {"x0": "the grid", "v0": "the grid"})
    nx, nv = check_grid_size(n, t_end=t_end, dt=dt, keep_every=sweep_options.get("keep_every"),
                             max_bytes=sweep_options.get("max_bytes"))  # fmt: skip
    x = _grid_axis("x_range", x_range, nx)
    v = _grid_axis("v_range", v_range, nv)
    angle = (
        _vanishing_angle(model)
        if capsize_angle is None
        else real_number("capsize_angle", capsize_angle)
    )
    xx, vv = np.meshgrid(x, v)
    result = sweep(model, xx.ravel(), vv.ravel(), t_end=t_end, dt=dt, capsize_angle=angle,
                   **sweep_options)  # fmt: skip
    safe = (result.status == 0).reshape(nv, nx)
    return SafeBasin(x=x, v=v, safe=safe, t_capsize=result.t_capsize.reshape(nv, nx),
                     capsize_angle=angle, t_end=float(t_end), model=model)  # fmt: skip


@dataclass(frozen=True, eq=False)
class IntegrityCurve:
    """Integrity (safe share of the unforced safe well) against wave amplitude.

    Attributes
    ----------
    amplitude : ndarray
        Wave moment amplitudes M (rad/s²).
    integrity : ndarray
        The safe share of the well's initial states at each amplitude (0 to 1).
    points : int
        The initial states inside the well that every amplitude runs.
    model : RollModel
        The model (its forcing's frequency and phase).
    """

    amplitude: FloatArray
    integrity: FloatArray
    points: int
    model: RollModel = field(repr=False)

    def plot(self, path: str | os.PathLike[str] | None = None, ax: Axes | None = None) -> Figure:
        """The curve (see :func:`rollmotion.plotting.integrity_curve`).

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes instead of a new figure.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from . import plotting

        return plotting.integrity_curve(self, path=path, ax=ax)


def integrity_curve(
    model: RollModel,
    amplitudes: ArrayLike,
    *,
    n: tuple[int, int] = (61, 61),
    t_end: float,
    dt: float,
    capsize_angle: float | None = None,
    **sweep_options: Any,
) -> IntegrityCurve:
    """The integrity of the safe basin for each wave amplitude, in one sweep.

    The states are the points of an nx x nv grid over ``|x| <= x_v``, ``|v| <= sqrt(2·V(x_v))``
    that lie inside the unforced safe well; every amplitude runs all of them (the sweep's
    ``params={"amplitude": ...}``). The model's forcing gives the frequency and phase.

    Parameters
    ----------
    model : RollModel
        A softening model with forcing (its amplitude is replaced by each of ``amplitudes``).
    amplitudes : array_like
        Wave moment amplitudes M (rad/s², a moment per unit roll inertia).
    n : (int, int)
        Points of the grid along x and along v, each >= 2.
    t_end, dt : float
        Duration and step (s), as for :func:`rollmotion.sweep`.
    capsize_angle : float, optional
        The angle (rad) past which a state has capsized. Default: the angle of vanishing
        stability.
    **sweep_options
        Passed to :func:`rollmotion.sweep` (client, store, progress, threads, ...).

    Returns
    -------
    IntegrityCurve
        ``amplitude`` and ``integrity`` (the safe share of the well's states, 0 to 1).

    Raises
    ------
    InvalidArgumentError
        A model without forcing, amplitudes that are not finite numbers, a bad grid, ``t_end``
        or ``dt``; an option :func:`rollmotion.sweep` does not take, or ``x0``, ``v0`` or
        ``params`` (set here: the well's states, one amplitude per copy of them).
    OutputTooLargeError
        The sweep's outputs would exceed ``max_bytes`` (default 2 GiB), said before allocating.
    """
    model = _model(model)
    if model.forcing is None or len(model.forcing) != 1:
        raise InvalidArgumentError(
            f"model.forcing = {shown(model.forcing)}: an integrity curve needs one wave "
            "component (a Harmonic: its frequency and phase); e.g. model.replace(amplitude=0.0, "
            "frequency=...)"
        )
    _sweep_options("integrity_curve", sweep_options, {
        "x0": "the grid's points inside the safe well", "v0": "the grid's points inside the "
        "safe well", "params": "{'amplitude': ...}, one amplitude per copy of the grid; vary "
        "other coefficients with one integrity_curve per model"})  # fmt: skip
    amps = float_array("amplitudes", amplitudes)
    if amps.size == 0:
        raise InvalidArgumentError("amplitudes: empty; give at least one wave amplitude")
    nx, nv = check_grid_size(n, t_end=t_end, dt=dt, copies=amps.size,
                             keep_every=sweep_options.get("keep_every"),
                             max_bytes=sweep_options.get("max_bytes"))  # fmt: skip
    xv, vmax = safe_well_extent(model)
    xx, vv = np.meshgrid(np.linspace(-xv, xv, nx), np.linspace(-vmax, vmax, nv))
    well = in_safe_well(model, xx, vv)
    x0, v0 = xx[well], vv[well]
    k = x0.size
    if k == 0:
        raise InvalidArgumentError(
            f"n = ({nx}, {nv}): no point of the grid lies inside the safe well; use a finer grid"
        )
    angle = xv if capsize_angle is None else real_number("capsize_angle", capsize_angle)
    result = sweep(model, np.tile(x0, amps.size), np.tile(v0, amps.size), t_end=t_end, dt=dt,
                   capsize_angle=angle, params={"amplitude": np.repeat(amps, k)},
                   **sweep_options)  # fmt: skip
    safe = (result.status == 0).reshape(amps.size, k)
    return IntegrityCurve(amplitude=amps, integrity=safe.mean(axis=1), points=k, model=model)
