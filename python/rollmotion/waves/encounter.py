"""The frequency of encounter of a ship with regular deep-water waves.

.. math::

    \\omega_e = \\left|\\omega - \\frac{\\omega^2 U \\cos\\beta}{g}\\right|

β is the heading of the waves relative to the ship: 180° head seas (the ship meets the waves,
ωe > ω), 90° beam seas (ωe = ω), 0° following seas (the waves overtake the ship, ωe < ω); the
convention of ITTC and of the IMO's second-generation intact stability criteria.

:func:`encountered` carries a spectrum into the frequency of encounter (S_e dωe = S dω, every
wave frequency met at ωe counted), and :func:`oblique_sea` is the wave-slope roll moment of a
ship under way at a heading, met there.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import (
    finite_float,
    first_bad,
    flag,
    float_array,
    index_text,
    positive_int,
    real_number,
    shown,
)
from ..errors import InvalidArgumentError, RangeWarning
from .excitation import GRAVITY, Excitation, beam_sea, restoring_stiffness
from .spectra import Spectrum

__all__ = ["ENCOUNTER_POINTS", "encounter_frequency", "encountered", "oblique_sea"]

FloatArray = NDArray[np.float64]


def encounter_frequency(
    wave_frequency: ArrayLike,
    speed: ArrayLike,
    heading: ArrayLike,
    *,
    gravity: float = GRAVITY,
    signed: bool = False,
) -> NDArray[np.float64] | float:
    """ωe = |ω - ω²·U·cos β/g| of deep-water waves (β = 180°: head seas).

    Parameters
    ----------
    wave_frequency : float or array_like
        ω, the waves' (absolute) frequency (rad/s), >= 0.
    speed : float or array_like
        U, the ship's forward speed (m/s; 1 kn = 0.514444 m/s).
    heading : float or array_like
        β, the waves' heading relative to the ship (deg): 180 head, 90 beam, 0 following seas.
    gravity : float
        g (m/s²).
    signed : bool
        Return ω - ω²·U·cos β/g itself, negative when a ship in following seas overtakes the
        waves (the default is its absolute value, the frequency at which it meets them).

    Returns
    -------
    float or ndarray
        ωe (rad/s), broadcast over the arguments (a float when all are scalars).

    Raises
    ------
    InvalidArgumentError
        A value that is not finite, a negative wave frequency, g <= 0, arguments that do not
        broadcast together, or an ωe beyond the range of a float (g of 1e-320 m/s²).

    Examples
    --------
    >>> import math, rollmotion as rm
    >>> w = math.sqrt(2 * math.pi * 9.80665 / 200.0)   # λ = 200 m
    >>> round(rm.waves.encounter_frequency(w, 5.0, 180.0), 4)
    0.7121
    """
    w = float_array("wave_frequency", wave_frequency, ndim=None)
    u = float_array("speed", speed, ndim=None)
    beta = float_array("heading", heading, ndim=None)
    g = real_number("gravity", gravity)
    if not (np.isfinite(g) and g > 0):
        raise InvalidArgumentError(f"gravity = {g!r}: must be finite and > 0 (m/s²)")
    if bool(np.any(w < 0)):
        raise InvalidArgumentError(
            f"wave_frequency = {float(w[w < 0].flat[0])!r}: must be >= 0 (rad/s)"
        )
    signed = flag("signed", signed)
    try:
        w, u, beta = np.broadcast_arrays(w, u, beta)
    except ValueError:
        raise InvalidArgumentError(
            f"wave_frequency {w.shape}, speed {u.shape}, heading {beta.shape}: shapes that do "
            "not broadcast together"
        ) from None
    along = u * np.cos(np.radians(np.fmod(beta, 360.0)))  # fmod is exact; radians() is not
    with np.errstate(over="ignore", invalid="ignore"):
        we = np.asarray(w - w * w * along / g)
        bad = ~np.isfinite(we)
        if bad.any():  # ω² overflowed (ω > 1e154 rad/s): ω·(1 − ω·U·cos β/g), inf only if ωe is
            we[bad] = w[bad] * (1.0 - w[bad] * along[bad] / g)
    index = first_bad(~np.isfinite(we))
    if index is not None:
        at = index_text(index) if we.ndim else ""
        raise InvalidArgumentError(
            f"wave_frequency{at} = {shown(w[index])}, speed{at} = {shown(u[index])}, "
            f"gravity = {shown(g)}: the Doppler shift ω²·U·cos β/g overflows a float"
        )
    out = we if signed else np.abs(we)
    return float(out) if out.ndim == 0 else out


#: The least number of wave frequencies whose frequencies of encounter make the grid of
#: :func:`encountered` when none is given (and at least twice the spectrum's own).
ENCOUNTER_POINTS = 4000
#: The most wave frequencies the default grid of :func:`encountered` takes, unless the
#: spectrum's own grid has more (80 MB an array; about 1 GB at the peak, measured).
MAX_ENCOUNTER_POINTS = 10_000_000
#: The part of the density met over the ship's resonance (weighted by |H|²) that may come from
#: waves beyond the wave spectrum's grid (its closed-form tail) before :func:`oblique_sea` warns.
RESONANCE_TAIL_TOLERANCE = 1e-2
#: The relative difference of m1 or m2 (the grid's against their exact values) above which
#: :func:`encountered` warns that its grid does not resolve the spectrum it met.
MOMENT_TOLERANCE = 1e-3


def exact_cos_sin(heading: float) -> tuple[float, float]:
    """(cos β, sin β) of β in degrees, exact at multiples of 90° (cos 90° is 6e-17 in radians,
    which would turn beam seas under way into a transformation of the spectrum).
    """
    heading = math.fmod(heading, 360.0)  # exact: radians() of 1e17° would keep no angle
    quarter, rest = divmod(heading, 90.0)
    if rest == 0.0:
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(quarter) % 4]
    beta = math.radians(heading)
    return math.cos(beta), math.sin(beta)


def doppler(speed: Any, heading: Any, gravity: Any) -> tuple[float, float, float, float]:
    """(U, β, g, a = U·cos β/g) checked: ωe = ω − a·ω² (rad/s)."""
    u = finite_float("speed", speed)
    beta = finite_float("heading", heading)
    g = finite_float("gravity", gravity)
    if g <= 0:
        raise InvalidArgumentError(f"gravity = {shown(g)}: must be > 0 (m/s²)")
    with np.errstate(over="ignore", under="ignore"):
        a = u * exact_cos_sin(beta)[0] / g
    if not math.isfinite(a):
        raise InvalidArgumentError(
            f"speed = {shown(u)}, gravity = {shown(g)}: U·cos β/g overflows a float"
        )
    return u, beta, g, a


class _Branches:
    """The frequencies ω (rad/s) met at |ωe| = e, one monotone branch of ωe = ω − a·ω² each.

    a < 0 (the waves come from ahead of the beam): one branch, ω = 2e/(1 + √(1 − 4ae)).
    a > 0 (from abaft the beam): ωe rises to e* = 1/(4a) at ω* = 1/(2a), falls to 0 at 1/a and
    is negative beyond (the ship overtakes the waves), so |ωe| = e < e* is met at three ω:
    ω1 = 2e/(1 + √(1 − 4ae)) < ω* < ω2 = (1 + √(1 − 4ae))/(2a) < 1/a < ω3 = (1 + √(1 + 4ae))/(2a),
    and e > e* at ω3 alone (ω1 and ω2 are held at ω* there, which adds nothing).
    """

    def __init__(self, a: float) -> None:
        self.a = a

    def frequencies(self, e: FloatArray) -> list[FloatArray]:
        a = self.a
        with np.errstate(over="ignore", under="ignore"):  # 4·|a|·e is finite (the caller)
            if a == 0.0:
                return [e]
            if a < 0.0:
                return [2.0 * e / (1.0 + np.sqrt(1.0 - 4.0 * a * e))]
            # 1 − 4a·e as 4a·(e* − e): exactly 0 at and above the fold, where ω1 = ω2 = ω*
            fold = 0.25 / a
            root = np.sqrt(4.0 * a * (fold - np.minimum(e, fold)))
            below = np.minimum(e, fold)
            return [
                2.0 * below / (1.0 + root),
                (1.0 + root) / (2.0 * a),
                (1.0 + np.sqrt(1.0 + 4.0 * a * e)) / (2.0 * a),
            ]

    def turning_points(self, w: FloatArray) -> FloatArray:
        """ω* and 1/a where they lie inside the grid ``w``: |ωe| is monotone between them."""
        if self.a <= 0.0:
            return np.empty(0)
        points = np.array([0.5 / self.a, 1.0 / self.a])
        return np.asarray(points[(points > w[0]) & (points < w[-1])])


def _cumulative(w: FloatArray, s: FloatArray, omega: FloatArray) -> FloatArray:
    """C(ω) = ∫_{w0}^{ω} S dω of the piecewise-linear S on ``w`` (0 below the grid, all of it
    above), exactly: a quadratic on each interval.
    """
    h = np.diff(w)
    at_nodes = np.concatenate(([0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * h)))
    x = np.clip(omega, w[0], w[-1])
    i = np.clip(np.searchsorted(w, x, side="right") - 1, 0, len(w) - 2)
    dx = x - w[i]
    slope = (s[i + 1] - s[i]) / h[i]
    return np.asarray(at_nodes[i] + dx * (s[i] + 0.5 * slope * dx))


def _default_grid(w: FloatArray, branches: _Branches, points: int) -> FloatArray:
    """The |ωe| of a grid of ``points`` wave frequencies spaced as ``w`` (its intervals split
    evenly), with e* = 1/(4a) and 0 where they are met: spaced where the energy is as the
    spectrum is, at dωe = |1 − 2aω|·dω.
    """
    inner = branches.turning_points(w)
    # never past MAX_ENCOUNTER_POINTS by splitting: twice a spectrum of 6e6 points was 1.8e7
    split = max(1, min(-(-points // (len(w) - 1)), MAX_ENCOUNTER_POINTS // (len(w) - 1)))
    fine = np.interp(np.arange((len(w) - 1) * split + 1) / split, np.arange(len(w)), w)
    images = np.abs(_signed(np.concatenate((fine, inner)), branches.a))
    return distinct(images)


def distinct(values: FloatArray) -> FloatArray:
    """The sorted values without points closer than rounding (1e-12 of the largest), which
    would make cells of no width; never the ends (a grid must reach every ωe met, e* above
    all).
    """
    grid = np.unique(values)
    close = 1e-12 * grid[-1]
    keep = np.concatenate(([True], np.diff(grid) > close))
    kept = np.flatnonzero(keep)
    if len(kept) > 2 and grid[-1] - grid[kept[-1]] <= close:
        keep[kept[-1]] = False
    keep[-1] = True
    return np.asarray(grid[keep])


def _signed(w: FloatArray, a: float) -> FloatArray:
    with np.errstate(over="ignore", under="ignore"):
        return np.asarray(w - a * w * w)


def _exact_moments(w: FloatArray, s: FloatArray, branches: _Branches) -> tuple[float, float]:
    """(m1, m2) = ∫|ωe|ⁿ·S dω over the wave grid: |ωe|·S is a cubic and ωe²·S a quintic on
    each interval between ``w``'s points and the point 1/a where ωe changes sign, which
    3-point Gauss–Legendre integrates exactly.
    """
    edges = np.union1d(w, branches.turning_points(w))
    density = np.interp(edges, w, s)
    x, weights = np.polynomial.legendre.leggauss(3)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    omega = mid[:, None] + half[:, None] * x[None, :]
    # S is linear on each interval: interpolate from its ends, not from w (1/a splits one)
    t = (omega - edges[:-1, None]) / (2.0 * half[:, None])
    value = density[:-1, None] + t * (density[1:, None] - density[:-1, None])
    with np.errstate(over="ignore", invalid="ignore"):
        we = np.abs(_signed(omega, branches.a))
        weight = half[:, None] * weights[None, :] * value
        return float(np.sum(weight * we)), float(np.sum(weight * we * we))


def encountered(
    spectrum: Spectrum,
    speed: float,
    heading: float,
    *,
    frequency: ArrayLike | None = None,
    points: int | None = None,
    gravity: float = GRAVITY,
) -> Spectrum:
    """The spectrum met by a ship under way, as a density in the frequency of encounter.

    .. math::

        S_e(\\omega_e) = \\sum_{\\omega:\\ |\\omega - \\omega^2 U\\cos\\beta/g| = \\omega_e}
        \\frac{S(\\omega)}{\\left|1 - 2\\,\\omega\\, U\\cos\\beta/g\\right|}

    Each wave component of frequency ω is met at ωe = |ω − ω²·U·cos β/g| with the variance it
    has (S_e dωe = S dω): β = 180° head seas, 90° beam, 0° following (see
    :func:`encounter_frequency`). In waves from abaft the beam (cos β > 0) three wave
    frequencies are met at every ωe below e* = g/(4·U·cos β), where the density has an
    integrable singularity, and those beyond g/(U·cos β) are overtaken. The grid's density is
    therefore built from the exact energy of each of its intervals (the integral of the
    piecewise-linear S over every branch ω of the interval's ωe, by the quadratic cumulative
    energy): node j holds (V_{j−1} + V_j)/(Δ_{j−1} + Δ_j), which keeps the variance to
    rounding and is never negative. On the default grid a linear ship's roll rms from the
    result is within 5e-5 of the exact ∫|H(ωe(ω))|²·S(ω) dω over the wave frequency (84
    cases of JONSWAP seas, Tp 6 to 16 s, U 0 to 15 m/s, β 10° to 170°; ``tests``).

    A linear ship's roll in the result is its roll in the seaway met (the phases of the
    components are uniform, so an overtaken component's reversed sign is the same ensemble),
    and a :class:`Seaway` of it realises the moment in the ship's own time.

    Parameters
    ----------
    spectrum : Spectrum or Excitation
        S(ω) in absolute (earth-fixed) wave frequency ω (rad/s): waves, or a roll moment
        spectrum of :func:`excitation` with the RAO of the same heading. Its grid alone: a
        :func:`jonswap`'s ω⁻⁵ tail beyond the grid is not carried over.
    speed : float
        U, the ship's forward speed (m/s; 1 kn = 0.514444 m/s); negative going astern.
    heading : float
        β, the waves' heading relative to the ship (deg): 180 head, 90 beam, 0 following seas.
    frequency : array_like, optional
        The grid of ωe (rad/s), strictly increasing, >= 0. Default: the ωe of at least
        ``points`` wave frequencies (the spectrum's grid, each interval split evenly), with e*
        and 0 where they are met, so that the grid is fine where the energy is.
    points : int, optional
        Wave frequencies of the default grid: twice the spectrum's, and at least
        :data:`ENCOUNTER_POINTS`; at most ``MAX_ENCOUNTER_POINTS``, 10⁷ (about 1 GB at the
        peak), or the spectrum's own where it has more. Not with ``frequency``.
    gravity : float
        g (m/s²).

    Returns
    -------
    Spectrum or Excitation
        Of the same type, quantity and unit, on the grid of ωe, with ``speed`` (m/s) and
        ``heading`` (deg) among its parameters. With U·cos β = 0 (at rest, or beam seas; or a
        shift U·cos β·ω²/g below rounding against ω) it is the spectrum itself, on its own
        grid; a spectrum of no energy is met as none.

    Warns
    -----
    RangeWarning
        When the grid's variance, m1 or m2 differs from the exact ∫|ωe|ⁿ·S dω of the
        spectrum (n = 0, 1, 2) by more than ``MOMENT_TOLERANCE`` (1e-3) relative: a grid that
        misses part of the spectrum met, or is too coarse for it (give more ``points``). A
        grid coarse only where a ship's resonance is met is not seen by these moments (200
        equally spaced ωe in bow seas put a linear ship's roll rms 7 % off, unwarned): the
        default grid resolves the wave grid's own spacing everywhere.

    Raises
    ------
    InvalidArgumentError
        Not a Spectrum, a spectrum of the roll (the ship's response, quantity "roll ...", not an
        :class:`Excitation`), one already met under way (``speed`` among its parameters), a speed,
        heading or g that is not finite (g <= 0), both ``frequency`` and ``points``, or a grid
        that :class:`Spectrum` refuses, or one on which no energy is met.

    Examples
    --------
    >>> import rollmotion as rm
    >>> sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    >>> met = rm.waves.encountered(sea, speed=5.0, heading=150.0)
    >>> round(met.peak_frequency / sea.peak_frequency, 2)   # met sooner in bow seas
    1.28
    """
    _check_spectrum(spectrum)
    u, beta, g, a = doppler(speed, heading, gravity)
    if frequency is not None and points is not None:
        raise InvalidArgumentError("frequency and points: give the grid or its size, not both")
    parameters = {**spectrum.parameters, "speed": u, "heading": beta}
    w, s = spectrum.frequency, spectrum.density
    count, grid = _grid_arguments(frequency, points, len(w))
    # a·ω² below rounding against ω over the whole grid is no shift (a subnormal a would
    # also make the fold 1/(4a) overflow)
    if abs(a) * w[-1] < 1e-17:
        return dataclasses.replace(spectrum, parameters=parameters, tail=None)
    branches = _Branches(a)
    if grid is None:
        grid = _default_grid(w, branches, count)
    with np.errstate(over="ignore"):
        finite = bool(np.all(np.isfinite(grid))) and math.isfinite(4.0 * abs(a) * grid[-1])
    if not finite:
        if frequency is not None:
            raise InvalidArgumentError(
                f"frequency[-1] = {shown(grid[-1])}: 4·ωe·U·cos β/g overflows a float "
                f"(speed = {shown(u)} m/s)"
            )
        raise InvalidArgumentError(
            f"speed = {shown(u)}, gravity = {shown(g)}: the frequencies of encounter of "
            f"the spectrum's grid (up to {shown(w[-1])} rad/s) overflow a float"
        )
    density = _density(w, s, branches, grid)
    met = dataclasses.replace(spectrum, frequency=grid, density=density,
                              parameters=parameters, tail=None)  # fmt: skip
    _check_moments(met, w, s, branches)
    return met


def _check_spectrum(spectrum: Any) -> None:
    """Refuses what is not a spectrum in the wave frequency (see :func:`encountered`)."""
    if not isinstance(spectrum, Spectrum):
        raise InvalidArgumentError(f"spectrum = {spectrum!r}: must be a rollmotion.waves.Spectrum")
    if spectrum.quantity.startswith("roll") and not isinstance(spectrum, Excitation):
        raise InvalidArgumentError(
            f"spectrum = {spectrum!r}: a spectrum of the {spectrum.quantity}, the ship's "
            "response, is met in the frequency of encounter already: give the waves' S(ω) or a "
            "roll moment (rm.waves.excitation) in the wave frequency"
        )
    if _met_under_way(spectrum.parameters):
        raise InvalidArgumentError(
            f"spectrum = {spectrum!r}: already met under way (speed = "
            f"{spectrum.parameters['speed']} m/s): give the spectrum in the wave frequency"
        )


def _grid_arguments(frequency: Any, points: Any, size: int) -> tuple[int, FloatArray | None]:
    """(wave frequencies of the default grid, the grid given or None), checked: before the
    case of no shift returns, so that a bad grid or size is always refused.
    """
    count = max(2 * size, ENCOUNTER_POINTS)
    if points is not None:
        count = positive_int("points", points)
        if not 2 <= count <= MAX_ENCOUNTER_POINTS:
            raise InvalidArgumentError(f"points = {count}: must be in [2, {MAX_ENCOUNTER_POINTS}]")
    grid = None
    if frequency is not None:
        grid = float_array("frequency", frequency)
        if grid.size < 2:
            raise InvalidArgumentError(f"frequency has {grid.size} values: needs at least 2")
        if grid[0] < 0:
            raise InvalidArgumentError(f"frequency[0] = {shown(grid[0])}: must be >= 0 (rad/s)")
    return count, grid


def _met_under_way(parameters: dict[str, float | str | bool]) -> bool:
    """Whether ``parameters`` are those of a spectrum :func:`encountered` carried into ωe."""
    speed, heading = parameters.get("speed"), parameters.get("heading")
    if not isinstance(speed, float) or not isinstance(heading, float):
        return False
    return speed * exact_cos_sin(heading)[0] != 0.0


def _density(w: FloatArray, s: FloatArray, branches: _Branches, grid: FloatArray) -> FloatArray:
    """Node values whose trapezoidal cells hold, two by two, the exact energy of the cells."""
    if len(grid) < 2:
        return np.zeros(len(grid))  # Spectrum names the grid's fault
    energy = np.zeros(len(grid) - 1)
    for omega in branches.frequencies(grid):
        energy += np.abs(np.diff(_cumulative(w, s, omega)))
    width = np.diff(grid)
    if not np.all(width > 0):
        return np.zeros(len(grid))  # not increasing: Spectrum names the index
    both = np.concatenate(([0.0], energy)) + np.concatenate((energy, [0.0]))
    span = np.concatenate(([0.0], width)) + np.concatenate((width, [0.0]))
    return np.asarray(both / span)


def _check_moments(met: Spectrum, w: FloatArray, s: FloatArray, branches: _Branches) -> None:
    exact = (float(np.trapezoid(s, w)), *_exact_moments(w, s, branches))
    if exact[0] == 0.0:
        return  # no energy to meet (a calm sea, or no slope across the ship): zero, as at rest
    if met.m0 == 0.0:
        raise InvalidArgumentError(
            f"frequency = {shown(met.frequency)}: no energy of the spectrum is met on this grid"
        )
    try:
        grid = (met.moment(0), met.moment(1), met.moment(2))
    except InvalidArgumentError as error:
        raise InvalidArgumentError(
            f"frequency[-1] = {shown(met.frequency[-1])}: the moments of the spectrum met on "
            f"this grid overflow a float ({error})"
        ) from None
    worst = max(
        (abs(g - e) / e for g, e in zip(grid, exact, strict=True) if math.isfinite(e) and e > 0),
        default=0.0,
    )
    if worst > MOMENT_TOLERANCE:
        warnings.warn(
            f"encountered: the grid of ωe gives m0, m1, m2 of {grid[0]:.6g}, {grid[1]:.6g}, "
            f"{grid[2]:.6g} against the exact {exact[0]:.6g}, {exact[1]:.6g}, {exact[2]:.6g} "
            f"({worst:.2g} relative): it misses part of the spectrum met or is too coarse for "
            "it; give a finer or wider frequency grid, or more points",
            RangeWarning,
            stacklevel=3,
        )


def oblique_sea(
    spectrum: Spectrum,
    model: Any,
    *,
    heading: float,
    speed: float = 0.0,
    effective_slope: float = 1.0,
    points: int | None = None,
    gravity: float = GRAVITY,
) -> Excitation:
    """The wave-slope roll moment of a ship under way at a heading to the waves, in the
    frequency of encounter.

    .. math::

        F(t) = k_0\\, r\\, |\\sin\\beta|\\, \\alpha(t), \\qquad
        S_F(\\omega) = \\left(k_0\\, r\\, |\\sin\\beta|\\, \\frac{\\omega^2}{g}\\right)^2
        S(\\omega), \\quad \\text{then met at } \\omega_e = |\\omega - \\omega^2 U\\cos\\beta/g|

    :func:`beam_sea`'s moment with the slope of the waves across the ship, k·ζ·|sin β| (the
    classical one-degree-of-freedom model: a ship short against the waves' length along it,
    no coupling with sway, yaw or pitch), carried into the frequency of encounter by
    :func:`encountered`. For a roll moment RAO of a seakeeping code at that heading, use
    ``encountered(excitation(sea, rao), speed, heading)`` instead.

    Parameters
    ----------
    spectrum : Spectrum
        The wave spectrum S(ω) (m²·s/rad) in absolute wave frequency.
    model : RollModel
        The ship; only k0 = R0'(0) is used.
    heading : float
        β (deg): 180 head, 90 beam, 0 following seas; not a multiple of 180 (no slope across
        the ship).
    speed : float
        U (m/s), forward; 0 by default (then the grid stays the wave spectrum's).
    effective_slope : float
        r, finite and > 0 (see :func:`beam_sea`).
    points : int, optional
        Of :func:`encountered`'s grid.
    gravity : float
        g (m/s²).

    Returns
    -------
    Excitation
        S_F(ωe); at 90° (or at rest) :func:`beam_sea`'s moment times sin²β on the wave grid.
        Its parameters hold ``effective_slope`` r, ``heading`` and ``speed``.

    Warns
    -----
    RangeWarning
        From :func:`encountered`, for a grid too coarse for the spectrum met; and where the
        ship's resonance (√k0) is met also by short waves beyond the spectrum's grid (from
        abaft the beam, ω2 < 1/a < ω3) whose closed-form tail holds more than
        ``RESONANCE_TAIL_TOLERANCE`` (1e-2) of |H|²·S_e over the resonance: that roll is left out
        (at 60° and 6 m/s in a Tp 10 s JONSWAP, waves of 3.81 rad/s past the default 3.77:
        σx 0.287 rad, 0.296 with the grid to 10·ωp). In 384 cases (4 ships, Tp 6 to 16 s, U −5
        to 15 m/s, β 10° to 390°) it warned on the 68 whose σx moved by more than 0.5 % with
        the grid to 40·ωp (2 % to 94 %), on none of the others, and missed 2 of 0.6 %.

    Raises
    ------
    InvalidArgumentError
        What :func:`beam_sea` and :func:`encountered` refuse, or a heading along the waves.

    Examples
    --------
    >>> import rollmotion as rm
    >>> ship = rm.RollModel(damping=rm.Damping(linear=0.05), restoring=rm.Restoring(c1=0.4))
    >>> sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    >>> beam = rm.waves.linear_response(ship, rm.waves.beam_sea(sea, ship)).roll_rms
    >>> bow = rm.waves.oblique_sea(sea, ship, heading=135.0, speed=5.0)
    >>> round(rm.waves.linear_response(ship, bow).roll_rms / beam, 3)
    0.274
    """
    _, beta, g, _ = doppler(speed, heading, gravity)
    sin_beta = abs(exact_cos_sin(beta)[1])
    if sin_beta == 0.0:
        raise InvalidArgumentError(
            f"heading = {shown(beta)}: along the waves (head or following seas) their slope "
            "has no part across the ship, and this model no roll moment"
        )
    r = finite_float("effective_slope", effective_slope)
    if r <= 0:
        raise InvalidArgumentError(f"effective_slope = {shown(r)}: must be > 0")
    across = beam_sea(spectrum, model, effective_slope=r * sin_beta, gravity=g)
    across = dataclasses.replace(across, parameters={**across.parameters, "effective_slope": r})
    met = encountered(across, speed, beta, points=points, gravity=g)
    if not isinstance(met, Excitation):  # pragma: no cover - replace keeps the class
        raise TypeError(type(met))
    _check_resonance_on_grid(spectrum, across, model, met.parameters["speed"], beta, g)
    return met


def _check_resonance_on_grid(
    spectrum: Spectrum, across: Excitation, model: Any, speed: Any, beta: float, g: float
) -> None:
    """Warns where the ship's resonance is met by waves beyond the spectrum's grid whose
    closed-form tail holds more than RESONANCE_TAIL_TOLERANCE of Σ|H(e)|²·S_e(e) over the
    resonance (see :func:`resonance_tail`).

    From abaft the beam ωn is met also by short waves, ω2 in (1/(2a), 1/a) and ω3 > 1/a,
    which the grid (6·ωp by default) may not reach: at 3 m/s and 45° in a Tp 10 s sea ω2 =
    3.87 rad/s lies just past 3.77, and the roll rms of the grid is 15 % below that of a grid
    to 10·ωp, unwarned.
    """
    a = float(speed) * exact_cos_sin(beta)[0] / g
    beyond, within, far = resonance_tail(spectrum, across, model, a)
    warn_resonance_tail("oblique_sea", spectrum, model, (beyond, within, far), g)


def resonance_tail(
    spectrum: Spectrum, across: Excitation, model: Any, a: float
) -> tuple[float, float, float]:
    """(beyond, within, far): Σ|H(e)|²·S_e(e) over the resonance e = ωn·(1 + ζ·t), |t| <= 6
    (ωn = √k0, ζ = d1/(2ωn), at least 0.02) of the waves met beyond the spectrum's grid (its
    closed-form tail) and within it, for the moment spectrum ``across`` met with a = U·cos β/g,
    and the shortest wave frequency beyond the grid met there (inf where none).
    """
    if a <= 0.0 or spectrum.tail is None or abs(a) * spectrum.frequency[-1] < 1e-17:
        return 0.0, 0.0, math.inf
    wn = math.sqrt(restoring_stiffness(model))
    d1 = getattr(getattr(model, "damping", None), "linear", 0.0)
    zeta = max(float(d1) / (2.0 * wn), 0.02) if math.isfinite(float(d1)) else 0.02
    e = wn * (1.0 + zeta * np.linspace(-6.0, 6.0, 49))
    e = e[e > 0]
    w, s_f = across.frequency, across.density
    c, b = spectrum.tail
    # S_F/S = (k0·r·|sin β|·ω²/g)²: the grid's last ratio times (ω/ω_c)⁴
    ratio = float(s_f[-1] / spectrum.density[-1]) if spectrum.density[-1] > 0 else 0.0
    weight = 1.0 / ((wn * wn - e * e) ** 2 + (2.0 * zeta * wn * e) ** 2)
    within = beyond = 0.0
    far = math.inf  # the shortest of the waves beyond the grid met there, for the message
    with np.errstate(all="ignore"):  # non-finite parts (hostile grids) tell nothing: dropped
        for i, omega in enumerate(_Branches(a).frequencies(e)):
            jacobian = np.abs(1.0 - 2.0 * a * omega)
            valid = np.isfinite(omega) & (jacobian > 0)
            if i < 2:
                valid &= e < 0.25 / a  # ω1 = ω2 = ω* at and above the fold: not met
            out = valid & (omega > w[-1])
            tail = ratio * (omega / w[-1]) ** 4 * c * omega**-5.0 * np.exp(-b * omega**-4.0)
            part = np.where(out, weight * tail / jacobian, 0.0)
            beyond += float(np.sum(np.where(np.isfinite(part), part, 0.0)))
            inside = valid & (omega >= w[0]) & (omega <= w[-1])
            within += float(
                np.sum(np.where(inside, weight * np.interp(omega, w, s_f) / jacobian, 0.0))
            )
            if np.any(out & (part > 0)):
                far = min(far, float(np.min(omega[out & (part > 0)])))
    return beyond, within, far


def warn_resonance_tail(
    who: str,
    spectrum: Spectrum,
    model: Any,
    tail: tuple[float, float, float],
    g: float,
    stacklevel: int = 4,
) -> None:
    """The RangeWarning of :func:`resonance_tail`'s (beyond, within, far), if beyond is more
    than RESONANCE_TAIL_TOLERANCE of within.
    """
    beyond, within, far = tail
    if not beyond > RESONANCE_TAIL_TOLERANCE * within:
        return
    wn = math.sqrt(restoring_stiffness(model))
    length = 2.0 * math.pi * g / far**2
    warnings.warn(
        f"{who}: the ship's resonance (ωn = {wn:.4g} rad/s) is met by waves from "
        f"{far:.4g} rad/s ({length:.3g} m long), beyond the spectrum's grid (to "
        f"{spectrum.frequency[-1]:.4g} rad/s), whose tail holds {beyond / (beyond + within):.2g} "
        "of the density met there: that roll is left out. Extend the grid (jonswap(..., "
        "frequency=...)) to count it; the slope model gives such short waves their full "
        "slope k·ζ·|sin β|, more than a ship of their length's beam feels",
        RangeWarning,
        stacklevel=stacklevel,
    )


# -- for the seas of many directions (directional.py), one direction at a time ---------------
def met_grid(w: FloatArray, a: float, points: int) -> FloatArray:
    """The default grid of ωe of :func:`encountered` for the wave grid ``w`` met with
    a = U·cos β/g (s), from ``points`` wave frequencies.
    """
    return _default_grid(w, _Branches(a), points)


def met_density(w: FloatArray, s: FloatArray, a: float, grid: FloatArray) -> FloatArray:
    """S_e on ``grid`` (increasing, spanning every ωe met) of the piecewise-linear S on ``w``
    met with a = U·cos β/g: the node values of :func:`encountered`.
    """
    return _density(w, s, _Branches(a), grid)


def met_moments(w: FloatArray, s: FloatArray, a: float) -> tuple[float, float]:
    """The exact (m1, m2) = ∫|ωe|ⁿ·S dω of the piecewise-linear S on ``w`` met with a (m0 is
    the trapezoid of S on ``w``, whatever a).
    """
    return _exact_moments(w, s, _Branches(a))
