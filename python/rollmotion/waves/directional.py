"""Short-crested seas: the waves spread over directions about a mean heading.

.. math::

    S(\\omega, \\theta) = S(\\omega)\\,D(\\theta), \\qquad
    D(\\theta) = \\frac{\\Gamma(1 + n/2)}{\\sqrt{\\pi}\\,\\Gamma(1/2 + n/2)} \\cos^n\\theta,
    \\quad |\\theta| \\le 90°

DNV-RP-C205's cos-power spreading (§3.5.8; n = 2 to 4 for wind seas, 6 and more for swell), θ
the direction of a component relative to the mean direction of the waves. A ship at heading β
to the mean direction meets the component from β + θ at ωe = |ω − ω²·U·cos(β + θ)/g|, with the
slope k·ζ·|sin(β + θ)| across it: the moment spectrum met is the sum over directions of the
long-crested ones of :func:`~rollmotion.waves.oblique_sea`, weighted by D(θ)·dθ.
"""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validation import finite_float, positive_int, shown
from ..errors import InvalidArgumentError, RangeWarning
from .encounter import (
    MOMENT_TOLERANCE,
    distinct,
    doppler,
    exact_cos_sin,
    met_density,
    met_grid,
    met_moments,
    resonance_tail,
    warn_resonance_tail,
)
from .excitation import GRAVITY, Excitation, beam_sea
from .spectra import Spectrum

__all__ = ["DEFAULT_DIRECTIONS", "cos_power_spreading", "short_crested_sea"]

FloatArray = NDArray[np.float64]

#: Directions of the Gauss–Legendre rule over θ when none is given.
DEFAULT_DIRECTIONS = 256
#: The most directions :func:`short_crested_sea` takes.
MAX_DIRECTIONS = 2000
# wave frequencies of the grids of ωe of _GRID_DIRECTIONS directions, whose union is the
# result's grid
_POINTS_PER_DIRECTION = 1000
_GRID_DIRECTIONS = 8
_EVEN_POINTS = 4000


def cos_power_spreading(spreading: float, directions: int = DEFAULT_DIRECTIONS) -> tuple[
        FloatArray, FloatArray]:  # fmt: skip
    """Directions θ (deg) and weights of D(θ) = Γ(1 + n/2)/(√π·Γ(1/2 + n/2))·cos^n θ.

    Gauss–Legendre over [−90°, 90°]: the weights are D(θ_j)·dθ_j, scaled to sum to 1 exactly
    (the rule integrates D to 1e-12 for n = 2 with 32 directions) so that the sea keeps its
    variance.

    Parameters
    ----------
    spreading : float
        n, finite and > 0 (DNV-RP-C205: 2 to 4 for wind seas, 6 and more for swell; large n
        is a long-crested sea).
    directions : int
        The number of directions, 1 to ``MAX_DIRECTIONS`` (2000).

    Returns
    -------
    theta, weight : ndarray
        Directions (deg, relative to the mean direction of the waves) and their weights.

    Raises
    ------
    InvalidArgumentError
        n not finite and > 0, or a number of directions out of range.

    Examples
    --------
    >>> import rollmotion as rm
    >>> theta, weight = rm.waves.cos_power_spreading(2.0)
    >>> round(float(weight.sum()), 12), round(float((weight * theta**2).sum()) ** 0.5, 2)
    (1.0, 32.54)
    """
    n = finite_float("spreading", spreading)
    if not n > 0:
        raise InvalidArgumentError(f"spreading = {shown(n)}: must be > 0 (DNV's cos^n power)")
    count = positive_int("directions", directions)
    if count > MAX_DIRECTIONS:
        raise InvalidArgumentError(f"directions = {count}: must be at most {MAX_DIRECTIONS}")
    x, w = np.polynomial.legendre.leggauss(count)
    theta = 0.5 * math.pi * x
    with np.errstate(under="ignore"):
        density = np.cos(theta) ** n
    weight = density * w
    if not weight.sum() > 0:
        raise InvalidArgumentError(
            f"spreading = {shown(n)}: with {count} directions every weight underflows: give "
            "more directions or a smaller n"
        )
    return np.degrees(theta), weight / weight.sum()


def short_crested_sea(
    spectrum: Spectrum,
    model: Any,
    *,
    heading: float,
    speed: float = 0.0,
    spreading: float = 2.0,
    directions: int = DEFAULT_DIRECTIONS,
    effective_slope: float = 1.0,
    gravity: float = GRAVITY,
) -> Excitation:
    """The wave-slope roll moment met by a ship under way in a short-crested sea.

    .. math::

        S_F(\\omega_e) = \\sum_j w_j\\, S_{F,\\,\\beta + \\theta_j}(\\omega_e), \\qquad
        S_{F,\\,\\beta}(\\omega) = \\left(k_0\\, r\\, |\\sin\\beta|\\, \\frac{\\omega^2}{g}
        \\right)^2 S(\\omega) \\text{ met at } \\omega_e = |\\omega - \\omega^2 U \\cos\\beta/g|

    with (θ_j, w_j) of :func:`cos_power_spreading` and every direction's spectrum met exactly
    on one grid of ωe (the union of the grids that :func:`encountered` makes for eight of the
    directions, and of an even grid of 4000 points over every ωe met), so that the variance is
    kept to rounding. Spreading smooths the folds of the long-crested sea met
    from abaft the beam (each direction has its own), and gives head and following seas a roll
    moment from their oblique components.

    Parameters
    ----------
    spectrum : Spectrum
        S(ω) of the waves (m²·s/rad), all directions together.
    model : RollModel
        The ship; only k0 = R0'(0) is used.
    heading : float
        β, the mean direction of the waves relative to the ship (deg): 180 head seas, 90 beam,
        0 following.
    speed : float
        U (m/s).
    spreading : float
        n of DNV's cos^n θ, > 0 (default 2).
    directions : int
        Directions of the Gauss–Legendre rule (default ``DEFAULT_DIRECTIONS``, 256).
    effective_slope : float
        r, finite and > 0 (see :func:`beam_sea`).
    gravity : float
        g (m/s²).

    Returns
    -------
    Excitation
        S_F(ωe), with ``heading``, ``speed``, ``spreading`` and ``directions`` among its
        parameters.

    Warns
    -----
    RangeWarning
        When the grid's m0, m1 or m2 differs from the exact ∫|ωe|ⁿ·S dω of the sea met (the
        sum over directions) by more than ``MOMENT_TOLERANCE`` (1e-3) relative, or, as
        :func:`oblique_sea`, where the ship's resonance is met by short waves beyond the
        spectrum's grid (their roll is left out).

    Raises
    ------
    InvalidArgumentError
        What :func:`beam_sea`, :func:`encountered` and :func:`cos_power_spreading` refuse.

    Examples
    --------
    >>> import rollmotion as rm
    >>> ship = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.4))
    >>> sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    >>> short = rm.waves.short_crested_sea(sea, ship, heading=180.0, speed=5.0)
    >>> round(rm.waves.linear_response(ship, short).roll_rms, 3)   # head seas roll too (rad)
    0.06
    """
    beta = finite_float("heading", heading)
    u, _, g, _ = doppler(speed, beta, gravity)
    r = finite_float("effective_slope", effective_slope)
    if r <= 0:
        raise InvalidArgumentError(f"effective_slope = {shown(r)}: must be > 0")
    theta, weight = cos_power_spreading(spreading, directions)
    across = beam_sea(spectrum, model, effective_slope=r, gravity=g)
    w, s_f = across.frequency, across.density
    with np.errstate(over="ignore"):
        reach = 4.0 * (u / g * w[-1]) ** 2  # 4·|a|·ωe at the grid's end, as encountered asks
    if not math.isfinite(reach):
        raise InvalidArgumentError(
            f"speed = {shown(u)}, gravity = {shown(g)}: the frequencies of encounter of the "
            f"spectrum's grid (up to {shown(w[-1])} rad/s) overflow a float"
        )
    # direction j: beam_sea's moment times sin²(β + θj), met with aj = U·cos(β + θj)/g
    parts = []
    for t, wt in zip(theta, weight, strict=True):
        cos_j, sin_j = exact_cos_sin(beta + float(t))
        if wt * sin_j * sin_j > 0:
            parts.append((u * cos_j / g, wt * sin_j * sin_j))
    if not parts:
        raise InvalidArgumentError(
            f"heading = {shown(beta)}, spreading = {spreading}: no direction has a slope "
            "across the ship"
        )
    share = sum(c for _, c in parts)  # E[sin²(β + θ)]
    if all(a == 0.0 for a, _ in parts):  # at rest: every direction is met on the wave grid
        grid, density = w, s_f * share
    else:
        grid = _grid(w, [a for a, _ in parts])
        density = np.zeros(len(grid))
        for a, c in parts:
            density += c * met_density(w, s_f, a, grid)
    # m0 is the same in every direction; m1, m2 are each direction's own
    exact = np.array([float(np.trapezoid(s_f, w)) * share, 0.0, 0.0])
    beyond = within = 0.0
    far = math.inf
    for a, c in parts:
        exact[1:] += c * np.array(met_moments(w, s_f, a))
        # the waves beyond the grid that meet the resonance, as oblique_sea warns of them
        out, inside, shortest = resonance_tail(spectrum, across, model, a)
        beyond, within, far = beyond + c * out, within + c * inside, min(far, shortest)
    warn_resonance_tail("short_crested_sea", spectrum, model, (beyond, within, far), g, 3)
    parameters = {**across.parameters, "heading": beta, "speed": u,
                  "spreading": float(spreading), "directions": len(theta)}  # fmt: skip
    met = Excitation(grid, density, wave=spectrum, parameters=parameters)
    on_grid = np.array([met.moment(0), met.moment(1), met.moment(2)])
    worst = float(np.max(np.abs(on_grid - exact) / exact)) if exact[0] > 0 else 0.0
    if worst > MOMENT_TOLERANCE:
        warnings.warn(
            f"short_crested_sea: the grid of ωe ({len(grid)} points) gives m0, m1, m2 "
            f"{worst:.2g} from their exact values over the wave frequency: it is too coarse "
            "for the sea met",
            RangeWarning,
            stacklevel=2,
        )
    return met


def _grid(w: FloatArray, doppler_factors: list[float]) -> FloatArray:
    """The union of the grids of ωe of a few of the directions (fine where their energy is)
    and of an even grid over every ωe met: any grid keeps each cell's energy exact.
    """
    step = max(1, len(doppler_factors) // _GRID_DIRECTIONS)
    grids = [met_grid(w, a, _POINTS_PER_DIRECTION) for a in doppler_factors[::step]]
    ends = [met_grid(w, a, 2)[[0, -1]] for a in doppler_factors]
    lo, hi = float(min(e[0] for e in ends)), float(max(e[-1] for e in ends))
    return distinct(np.concatenate([*grids, *ends, np.linspace(lo, hi, _EVEN_POINTS)]))
