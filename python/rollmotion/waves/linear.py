"""Spectral methods: the linear response to a seaway and stochastic equivalent linearisation.

.. math::

    S_x(\\omega) = |H(\\omega)|^2 S_F(\\omega), \\qquad
    H(\\omega) = \\frac{1}{k - \\omega^2 + i\\, d\\, \\omega}, \\qquad
    \\sigma_x^2 = \\int S_x\\, d\\omega, \\quad \\sigma_v^2 = \\int \\omega^2 S_x\\, d\\omega

For :func:`linear_response` d = d1 and k = k0 = R0'(0). :func:`equivalent_linearisation`
replaces the nonlinear damping and restoring by the linear ones that are closest in mean square
under a Gaussian response (Roberts and Spanos, *Random Vibration and Statistical
Linearization*, 1990, ch. 5):

.. math::

    d_{eq} = \\frac{E[v\\,D(v)]}{\\sigma_v^2}
           = d_1 + \\sqrt{8/\\pi}\\; d_2\\, \\sigma_v + 3\\, d_3\\, \\sigma_v^2, \\qquad
    k_{eq} = \\frac{E[x\\,R(x)]}{\\sigma_x^2}
           = c_1 + 3\\, c_3\\, \\sigma_x^2 + 15\\, c_5\\, \\sigma_x^4

iterated with σx, σv of the linear response until they no longer change.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validation import (
    finite_float,
    first_bad,
    flag,
    float_array,
    index_text,
    positive_int,
    shown,
)
from ..errors import ConvergenceError, ConvergenceWarning, InvalidArgumentError, RangeWarning
from .excitation import Excitation, restoring_stiffness
from .spectra import Spectrum

__all__ = [
    "MIN_DAMPING_RATIO",
    "EquivalentLinear",
    "LinearResponse",
    "equivalent_linearisation",
    "linear_response",
]

FloatArray = NDArray[np.float64]

# the resonance of |H|² (half-power width about d around √k) is cut into intervals of a quarter
# width over this many widths on each side, whatever the excitation's own grid; the spectrum
# returned for plots has ten times as many points there
_WIDTHS = 40
_PER_WIDTH = 4
_PLOT_PER_WIDTH = 40
# beyond 1e100 rad/s, H is taken over ω² (which overflows beyond 1e154)
_FAR = 1e100
# beyond them, the distances of the points from the resonance grow by this factor
_GRADING = 1.25
# Gauss–Legendre nodes per interval, and the check with fewer
_NODES, _CHECK_NODES = 6, 4
# the integrals with 6 and with 4 nodes per interval differ by less than this, or a warning
_INTEGRAL_TOLERANCE = 1e-6


@dataclass(frozen=True, eq=False)
class LinearResponse:
    """The stationary response of ``x'' + d·x' + k·x = F(t)`` to a Gaussian F of spectrum S_F.

    Attributes
    ----------
    damping, stiffness : float
        d (1/s) and k (1/s²) of the linear equation.
    spectrum : Spectrum
        S_x(ω) = |H|²·S_F in rad²·s/rad, for plots: on the excitation's grid refined around
        the resonance (40 points per half-power width).
    roll_rms, velocity_rms : float
        σx (rad) and σv (rad/s): 6-point Gauss–Legendre on every interval of the excitation's
        grid (S_F linear on each), the intervals cut to a quarter of the resonance's half-power
        width within 40 widths of it.
    excitation : Excitation
        S_F.
    integration_error : float
        The relative change of σx² or σv² with 4 nodes instead of 6: an estimate of the
        quadrature error, far above that of 6 nodes (a ConvergenceWarning is issued above 1e-6).
    """

    damping: float
    stiffness: float
    spectrum: Spectrum
    roll_rms: float
    velocity_rms: float
    excitation: Excitation
    integration_error: float

    @property
    def natural_frequency(self) -> float:
        """√k (rad/s)."""
        return math.sqrt(self.stiffness)

    @property
    def significant_amplitude(self) -> float:
        """The significant roll amplitude 2·σx (rad), the convention of the literature: the
        mean of the highest third of the Rayleigh amplitudes of a narrow-band Gaussian roll is
        2.0022·σx (3·∫ r·p(r) dr above the 2/3 quantile).
        """
        return 2.0 * self.roll_rms

    @property
    def zero_crossing_period(self) -> float:
        """Tz = 2π·σx/σv (s): the mean time between zero up-crossings of the roll (Rice); nan
        without roll (σx = 0).
        """
        if self.velocity_rms == 0:
            return math.nan
        return 2.0 * math.pi * self.roll_rms / self.velocity_rms

    @functools.cached_property
    def bandwidth(self) -> float:
        """Vanmarcke's q = √(1 − m1²/(m0·m2)) of the roll spectrum, m_n = ∫ ωⁿ·S_x dω: 0 for
        a roll at one frequency, about √(4ζ/π) under white noise (ζ = 0.05: 0.240, the formula
        0.252), less in a sea that peaks near the natural frequency; nan without roll. m1 is
        taken by the quadrature of σx² and σv².
        """
        var_x, var_v = self.roll_rms**2, self.velocity_rms**2
        if not (var_x > 0 and var_v > 0):
            return math.nan
        grid = _grid(self.excitation, self.damping, self.stiffness, _PER_WIDTH)
        first = _first_moment(self.excitation, grid, self.damping, self.stiffness, _NODES)
        return math.sqrt(max(0.0, 1.0 - first * first / (var_x * var_v)))

    def upcrossing_rate(self, angle: Any) -> Any:
        """ν(θ) = exp(−θ²/(2σx²))/Tz (1/s): the mean rate at which the roll up-crosses θ.

        Rice's formula, exact for a stationary Gaussian roll; the rate of down-crossings of −θ
        is the same, so |x| crosses θ outwards at 2·ν(θ).

        Parameters
        ----------
        angle : float or array_like
            θ (rad), finite.

        Returns
        -------
        float or ndarray
            ν (crossings per second), of the shape of ``angle``; 0 without roll.
        """
        theta = float_array("angle", angle, ndim=None)
        if self.roll_rms == 0:
            return _shaped(np.zeros(theta.shape))
        with np.errstate(over="ignore"):  # r² of θ = 1e300: a rate of 0
            r = theta / self.roll_rms
            return _shaped(np.exp(-0.5 * r * r) / self.zero_crossing_period)

    def exceedance_probability(self, angle: Any, duration: float) -> Any:
        """P(max |x| > θ within T): Vanmarcke's first passage of a stationary Gaussian roll.

        .. math::

            P = 1 - \\left(1 - e^{-r^2/2}\\right)
                \\exp\\left(-\\frac{2T}{T_z}\\, e^{-r^2/2}\\,
                \\frac{1 - e^{-\\sqrt{\\pi/2}\\, q^{1.2}\\, r}}{1 - e^{-r^2/2}}\\right),
            \\qquad r = \\theta/\\sigma_x

        (Vanmarcke, J. Appl. Mech. 42, 1975: the double barrier ±θ, q the :attr:`bandwidth`
        with his empirical exponent 1.2). A lightly damped roll crosses a high level in
        clumps, several cycles of one wave group in a row, which the factor of q accounts for:
        counting the 2·ν(θ) crossings per second as independent (a Poisson stream) makes P
        two to three times too large at high levels. Against Monte-Carlo of a linear ship
        (ζ = 0.04 in a JONSWAP beam sea, 330 records of 300 s) it is 0.01 to 0.06 low at
        θ = 2, 2.5, 3σx, where the Poisson count is 0.18 to 0.45 too high. For a nonlinear
        ship use the equivalent linear response (:func:`equivalent_linearisation`) as an
        estimate, and ``rm.sweep`` to know.

        Parameters
        ----------
        angle : float or array_like
            θ (rad), finite and >= 0.
        duration : float
            T (s), finite and > 0: the exposure, in the stationary sea.

        Returns
        -------
        float or ndarray
            P, of the shape of ``angle`` (1 at θ = 0; 0 without roll, for θ > 0).

        Raises
        ------
        InvalidArgumentError
            A negative or non-finite angle, or a duration that is not finite and > 0.
        """
        theta = _angles(angle)
        exposure = finite_float("duration", duration)
        if not exposure > 0:
            raise InvalidArgumentError(f"duration = {exposure}: must be > 0 (s)")
        if self.roll_rms == 0:
            return _shaped((theta == 0).astype(np.float64))
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # r² of θ = 1e300
            r = theta / self.roll_rms
            inside = -np.expm1(-0.5 * r * r)  # 1 − e^(−r²/2): the envelope starts below θ
            clumps = -np.expm1(-math.sqrt(0.5 * math.pi) * self.bandwidth**1.2 * r)
            rate = 2.0 / self.zero_crossing_period * np.exp(-0.5 * r * r) * clumps / inside
            survive = np.where(inside > 0, inside * np.exp(-rate * exposure), 0.0)
        return _shaped(1.0 - survive)

    def expected_maximum(self, duration: float) -> float:
        """E[max |x|] over T (rad): ∫ P(max |x| > θ) dθ of :meth:`exceedance_probability`.

        Parameters
        ----------
        duration : float
            T (s), finite and > 0.

        Returns
        -------
        float
            The expected largest |x| within T (rad); 0 without roll.

        Raises
        ------
        InvalidArgumentError
            A duration that is not finite and > 0.
        """
        exposure = finite_float("duration", duration)
        if not exposure > 0:
            raise InvalidArgumentError(f"duration = {exposure}: must be > 0 (s)")
        if self.roll_rms == 0:
            return 0.0
        # P falls from 1 to e^(−r²/2)·(2T/Tz) within r of √(2·ln(2T/Tz)) + 8 (in logarithms:
        # T of 1e308 s is a finite answer)
        crossings = math.log(2.0) + math.log(exposure) - math.log(self.zero_crossing_period)
        top = math.sqrt(2.0 * max(crossings, 0.0)) + 8.0
        # P falls from 1 to 0 over about 1/√(2·ln(2T/Tz)) in r: panels of 0.05 at most
        panels = max(64, math.ceil(top / 0.05))
        r, weights = _gauss_legendre(np.linspace(0.0, top, panels + 1), 8)
        p = self.exceedance_probability(r * self.roll_rms, exposure)
        return float(np.sum(weights * p) * self.roll_rms)

    def transfer(self, frequency: Any) -> NDArray[np.complex128]:
        """H(ω) = 1/(k − ω² + i·d·ω) at ``frequency`` (rad/s).

        Parameters
        ----------
        frequency : array_like
            Angular frequencies ω (rad/s).

        Returns
        -------
        ndarray of complex
            H(ω) (s²: roll angle per unit moment, rad per rad/s²), of the shape of
            ``frequency``; where ω² overflows (|ω| > 1e154 rad/s) it is taken as
            (1/ω²)/(k/ω² − 1 + i·d/ω) (above 1e100 rad/s), which tends to 0.

        Raises
        ------
        InvalidArgumentError
            ``frequency`` not an array of finite real numbers.
        """
        w = float_array("frequency", frequency, ndim=None, finite=True)
        far = np.abs(w) > _FAR
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):  # far: replaced
            h = np.asarray(
                1.0 / (self.stiffness - w * w + 1j * self.damping * w), dtype=np.complex128
            )
            if far.any():  # ω² overflows or nearly: over ω², which tends to 0
                u = w[far]
                h[far] = (1.0 / u / u) / (self.stiffness / u / u - 1.0 + 1j * self.damping / u)
        return h

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}(roll_rms={self.roll_rms:.6g} rad, "
            f"velocity_rms={self.velocity_rms:.6g} rad/s, d={self.damping:.6g} 1/s, "
            f"k={self.stiffness:.6g} 1/s²)"
        )


@dataclass(frozen=True, eq=False, repr=False)
class EquivalentLinear(LinearResponse):
    """A :class:`LinearResponse` with equivalent coefficients, and how the iteration went.

    Attributes
    ----------
    iterations : int
        Fixed-point iterations taken.
    converged : bool
        Whether the relative change of d_eq and k_eq fell below ``tol``.
    change : float
        That relative change at the last iteration.
    """

    iterations: int = 0
    converged: bool = False
    change: float = math.nan


#: The lightest damping the response is computed for: d >= this times √k (a damping ratio
#: ζ = d/(2√k) of 5e-11). Below, the resonance is narrower than double precision resolves k − ω²
#: near ω = √k, and σx² = π·S_F(√k)/(2·d·k) is lost (no ship is damped so little).
MIN_DAMPING_RATIO = 1e-10


def _light(d: float, k: float) -> bool:
    """Whether d is below what the quadrature resolves (see MIN_DAMPING_RATIO)."""
    return d < MIN_DAMPING_RATIO * math.sqrt(k)


def _excitation(excitation: Any) -> Excitation:
    if not isinstance(excitation, Excitation):
        raise InvalidArgumentError(
            f"excitation = {excitation!r}: must be a rollmotion.waves.Excitation "
            "(from rm.waves.beam_sea or rm.waves.excitation)"
        )
    return excitation


def _model(model: Any) -> Any:
    """``model``, or an error naming it when it has no damping (with a linear term) or
    restoring: a RollModel, or anything shaped like one.
    """
    damping = getattr(model, "damping", None)
    if getattr(damping, "linear", None) is None or getattr(model, "restoring", None) is None:
        raise InvalidArgumentError(
            f"model = {shown(model)}: must be a rollmotion.RollModel (with damping and restoring)"
        )
    return model


def _grid(excitation: Excitation, d: float, k: float, per_width: int) -> FloatArray:
    """The excitation's grid with ``per_width`` points per half-power width d of the resonance
    within 40 widths of it, and beyond, points whose distance from it grows by 1.25 from one
    to the next, so that every interval is at most a quarter of its distance from the
    resonance (where |H|² is smooth on the scale of the interval) however light the damping.
    """
    w = excitation.frequency
    centre, width = math.sqrt(k), d
    if not math.isfinite(_WIDTHS * _GRADING * width):
        return w  # |H|² is smooth over any grid
    near = centre + _WIDTHS * width * np.linspace(-1.0, 1.0, 2 * _WIDTHS * per_width + 1)
    reach = max(centre - float(w[0]), float(w[-1]) - centre) / (_WIDTHS * width)
    steps = np.arange(1, max(1, math.ceil(math.log(max(reach, 1.0)) / math.log(_GRADING))) + 1)
    far = _WIDTHS * width * _GRADING**steps
    points = np.concatenate((near, centre - far, centre + far))
    points = points[(points > w[0]) & (points < w[-1])]
    return np.union1d(w, points)


def _gauss_legendre(edges: FloatArray, nodes: int) -> tuple[FloatArray, FloatArray]:
    """The points and weights of ``nodes``-point Gauss–Legendre on every interval of ``edges``."""
    x, weights = np.polynomial.legendre.leggauss(nodes)
    mid, half = 0.5 * (edges[1:] + edges[:-1]), 0.5 * np.diff(edges)
    points = (mid[:, None] + half[:, None] * x[None, :]).ravel()
    return points, (half[:, None] * weights[None, :]).ravel()


def _integrals(
    excitation: Excitation, grid: FloatArray, d: float, k: float, nodes: int
) -> tuple[float, float]:
    """σx² and σv²: Gauss–Legendre on every interval of ``grid`` (which holds the excitation's
    points, so that S_F is linear on each interval and |H|² smooth).
    """
    w, scale = _gauss_legendre(grid, nodes)
    s_f = np.interp(w, excitation.frequency, excitation.density)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):  # |H|² = 1/inf far out
        s_x = s_f / _denominator(w, d, k)
        s_v = w * w * s_x
        far = ~np.isfinite(s_v)  # ω² overflowed: ω²·|H|² = 1/((k/ω − ω)² + d²), 0 out there
        if far.any():
            u = w[far]
            s_v[far] = s_f[far] / ((k / u - u) ** 2 + d * d)
    return float(np.sum(scale * s_x)), float(np.sum(scale * s_v))


def _first_moment(
    excitation: Excitation, grid: FloatArray, d: float, k: float, nodes: int
) -> float:
    """m1 = ∫ ω·S_x dω by the quadrature of :func:`_integrals`."""
    w, scale = _gauss_legendre(grid, nodes)
    s_f = np.interp(w, excitation.frequency, excitation.density)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        s_w = w * s_f / _denominator(w, d, k)
    return float(np.sum(scale * np.where(np.isfinite(s_w), s_w, 0.0)))


def _angles(angle: Any) -> FloatArray:
    """``angle`` as a float array of finite values >= 0 (rad), or an error naming the first."""
    theta = float_array("angle", angle, ndim=None)
    index = first_bad(theta < 0)
    if index is not None:
        at = index_text(index) if theta.ndim else ""
        raise InvalidArgumentError(f"angle{at} = {shown(theta[index])}: must be >= 0 (rad)")
    return theta


def _shaped(values: FloatArray) -> Any:
    """A float for a 0-d array, else the array."""
    return float(values) if values.ndim == 0 else values


def _denominator(w: FloatArray, d: float, k: float) -> FloatArray:
    """1/|H(ω)|² = (k − ω²)² + (d·ω)²."""
    return np.asarray((k - w * w) ** 2 + (d * w) ** 2)


def _response(excitation: Excitation, d: float, k: float) -> tuple[float, float, float]:
    """σx², σv² and the relative change of either with fewer nodes (the quadrature error)."""
    grid = _grid(excitation, d, k, _PER_WIDTH)
    var_x, var_v = _integrals(excitation, grid, d, k, _NODES)
    if not (math.isfinite(var_x) and math.isfinite(var_v)):
        raise InvalidArgumentError(
            f"excitation: the roll variance σx² = {var_x:.3g} rad² or σv² = {var_v:.3g} "
            f"(rad/s)² of d = {d:.4g} 1/s, k = {k:.4g} 1/s² is beyond the range of a float (a "
            "moment spectrum in other units than (rad/s²)²·s/rad?)"
        )
    check_x, check_v = _integrals(excitation, grid, d, k, _CHECK_NODES)
    error = max(abs(check_x - var_x) / var_x if var_x > 0 else 0.0,
                abs(check_v - var_v) / var_v if var_v > 0 else 0.0)  # fmt: skip
    return var_x, var_v, error


def _spectrum(excitation: Excitation, d: float, k: float, what: str) -> Spectrum:
    grid = _grid(excitation, d, k, _PLOT_PER_WIDTH)
    s_f = np.interp(grid, excitation.frequency, excitation.density)
    with np.errstate(over="ignore", under="ignore"):
        s_x = s_f / _denominator(grid, d, k)
    return Spectrum(grid, s_x, quantity=f"roll angle ({what})", unit="rad²·s/rad")


def _warn_integration(error: float) -> None:
    if error > _INTEGRAL_TOLERANCE:
        warnings.warn(
            f"linear response: the roll variance changes by {error:.1e} (relative) between 6- "
            "and 4-point Gauss-Legendre on each interval; give the spectrum a finer grid",
            ConvergenceWarning,
            stacklevel=3,
        )


def linear_response(model: Any, excitation: Excitation) -> LinearResponse:
    """The spectral response of the model's linear part, ``x'' + d1·x' + k0·x = F(t)``.

    .. math:: S_x = |H|^2 S_F, \\qquad H(\\omega) = 1/(k_0 - \\omega^2 + i\\, d_1 \\omega)

    Parameters
    ----------
    model : RollModel
        Only d1 and k0 = R0'(0) (c1) are used; for nonlinear damping or restoring see
        :func:`equivalent_linearisation`.
    excitation : Excitation
        S_F(ω), linear between its grid points.

    Returns
    -------
    LinearResponse
        ``roll_rms``, ``velocity_rms``, ``spectrum``. The integrals are Gauss–Legendre on the
        excitation's grid refined around the resonance, so a lightly damped ship is
        integrated accurately on any grid (``integration_error`` estimates the error).

    Raises
    ------
    InvalidArgumentError
        d1 <= 0 or k0 <= 0 (no stationary response), d1 < 1e-10·√k0 (a resonance too narrow
        for double precision: ``waves.linear.MIN_DAMPING_RATIO``), not a RollModel, not an
        Excitation, or a roll variance beyond the range of a float.
    """
    model = _model(model)
    excitation = _excitation(excitation)
    d = float(model.damping.linear)
    k = restoring_stiffness(model)
    if not d > 0:
        raise InvalidArgumentError(
            f"damping.linear = {d}: the linear response needs d1 > 0 (without linear damping "
            "use rm.waves.equivalent_linearisation)"
        )
    if not k > 0:
        raise InvalidArgumentError(f"restoring c1 = {k}: the linear response needs k0 > 0")
    if _light(d, k):
        raise InvalidArgumentError(
            f"damping.linear = {shown(d)}: below {MIN_DAMPING_RATIO:g}·√k0 = "
            f"{MIN_DAMPING_RATIO * math.sqrt(k):.3g} 1/s (a damping ratio under "
            f"{MIN_DAMPING_RATIO / 2:g}), whose resonance double precision does not resolve "
            "(for a ship with nonlinear damping use rm.waves.equivalent_linearisation)"
        )
    var_x, var_v, error = _response(excitation, d, k)
    _warn_integration(error)
    return LinearResponse(
        damping=d,
        stiffness=k,
        spectrum=_spectrum(excitation, d, k, "linear"),
        roll_rms=math.sqrt(var_x),
        velocity_rms=math.sqrt(var_v),
        excitation=excitation,
        integration_error=error,
    )


def _equivalent_damping(damping: Any, sigma_v: float) -> float:
    # E[v·D(v)]/σv² for Gaussian v: E[|v|³] = 2·√(2/π)·σ³, E[v⁴] = 3σ⁴
    return float(
        damping.linear
        + math.sqrt(8.0 / math.pi) * damping.quadratic * sigma_v
        + 3.0 * damping.cubic * (sigma_v * sigma_v)
    )  # products, not **, which raises OverflowError: an overflow is inf, refused by the caller


def _equivalent_stiffness(restoring: Any, sigma_x: float, k0: float) -> float:
    # E[x·R(x)]/σx² for Gaussian x: E[x⁴] = 3σ⁴, E[x⁶] = 15σ⁶
    if all(hasattr(restoring, c) for c in ("c1", "c3", "c5")):
        square = sigma_x * sigma_x  # and no c5·σx⁴ of c5 = 0 (0·inf where σx⁴ overflows)
        quartic = 15.0 * restoring.c5 * (square * square) if restoring.c5 else 0.0
        return float(restoring.c1 + 3.0 * restoring.c3 * square + quartic)
    if sigma_x < _SMALL_ROLL:
        return k0  # E[x·R(x)]/σx² → R'(0) as σx → 0 (no excitation: no roll)
    # any other restoring (a GZ table): probabilists' Gauss–Hermite quadrature of E[x·R(x)]
    nodes, weights = np.polynomial.hermite_e.hermegauss(160)
    x = sigma_x * nodes
    # a table defines R up to its last angle only: the nodes beyond carry a Gaussian mass of
    # at most _TABLE_TAIL (the caller checks it) and are left out
    inside = np.abs(x) <= getattr(restoring, "max_angle", math.inf)
    moment = np.asarray(restoring.moment(x[inside]), dtype=np.float64)
    total = np.sum(weights[inside] * x[inside] * moment)
    return float(total / (math.sqrt(2.0 * math.pi) * sigma_x**2))


#: The Gaussian mass beyond a GZ table's last angle aₙ that E[x·R(x)] may leave out (aₙ beyond
#: 4.9 σx): it is worth about this times aₙ·R(aₙ)/(k_eq·σx²) of k_eq, under 1e-4 while R grows
#: no faster than linearly out there.
_TABLE_TAIL = 1e-6


# a roll below this (rad) is no roll: a table's E[x·R(x)]/σx² is its slope at 0 (to 1e-200)
_SMALL_ROLL = 1e-100


def _table_tail(restoring: Any, sigma_x: float) -> float:
    """P(|x| > aₙ) for a Gaussian roll of σx, aₙ a GZ table's last angle (0 without one)."""
    last = getattr(restoring, "max_angle", math.inf)
    if sigma_x < _SMALL_ROLL:
        return 0.0
    return math.erfc(last / (sigma_x * math.sqrt(2.0)))


def _check_range(model: Any, sigma_x: float) -> None:
    angle = getattr(model, "angle_of_vanishing_stability", None)
    if angle is not None and angle > 0 and 3.0 * sigma_x > angle:
        warnings.warn(
            f"equivalent linearisation: σx = {sigma_x:.4g} rad, so a 3σ roll ({3 * sigma_x:.4g} "
            f"rad) passes the angle of vanishing stability ({angle:.4g} rad); the Gaussian "
            "response it assumes does not hold there (capsizes are likely: use rm.sweep)",
            RangeWarning,
            stacklevel=3,
        )


#: The fewest evaluations worth giving the root polish of a slow fixed point.
_POLISH_LEAST = 8


def _fixed_point(
    excitation: Excitation,
    damping: Any,
    restoring: Any,
    d: float,
    k: float,
    tol: float,
    max_iter: int,
) -> tuple[float, float, int, float]:
    """(d_eq, k_eq, iterations, last relative change) from the first guess (d, k)."""
    k_first = k
    relax, change, previous = 1.0, math.inf, math.inf
    iterations, tail = 0, 0.0
    while iterations < max_iter:
        iterations += 1
        var_x, var_v, _ = _response(excitation, d, k)
        d_new = _equivalent_damping(damping, math.sqrt(var_v))
        tail = _table_tail(restoring, math.sqrt(var_x))
        # beyond a table R is not known: hold k while the damping brings σx back inside
        k_new = (k if tail > _TABLE_TAIL
                 else _equivalent_stiffness(restoring, math.sqrt(var_x), k_first))  # fmt: skip
        if not (d_new > 0 and math.isfinite(d_new) and math.isfinite(k_new)):
            raise ConvergenceError(
                f"equivalent linearisation: d_eq = {d_new:.4g}, k_eq = {k_new:.4g} at σx = "
                f"{math.sqrt(var_x):.4g} rad: no positive damping"
            )
        change = max(abs(d_new - d) / d, abs(k_new - k) / k)
        if change > previous:
            relax = max(0.05, 0.5 * relax)  # oscillating: move less of the way
        else:
            relax = min(1.0, 1.1 * relax)  # settling: take back some of the way
        previous = change
        d += relax * (d_new - d)
        step = k + relax * (k_new - k)
        # a softening ship's first guess may overshoot to k_eq <= 0: halve k instead, and give
        # up only when it has collapsed (every smaller k rolls the ship further)
        k = step if step > 0.5 * k else 0.5 * k
        if k < 1e-6 * k_first:
            raise ConvergenceError(
                f"equivalent linearisation: k_eq = {k_new:.4g} <= 0 at σx = "
                f"{math.sqrt(var_x):.4g} rad: no stationary Gaussian roll (the softening "
                "restoring gives way: the ship capsizes in this sea; use rm.sweep)"
            )
        if _light(d, k):
            raise ConvergenceError(
                f"equivalent linearisation: d_eq = {d_new:.4g} 1/s at σv = "
                f"{math.sqrt(var_v):.4g} rad/s, below {MIN_DAMPING_RATIO:g}·√k_eq: a resonance "
                "too narrow for double precision (a ship almost without damping: give d1, or "
                "d2 and d3 of a ship)"
            )
        if change < tol:
            break
        if iterations == max_iter // 2 and tail <= _TABLE_TAIL:
            polished = _polish(excitation, (damping, restoring), (d, k), k_first,
                               (tol, max_iter - iterations))  # fmt: skip
            if polished is not None:
                d, k, change, evaluations = polished
                iterations += evaluations
                break
    if tail > _TABLE_TAIL:
        raise ConvergenceError(
            f"equivalent linearisation: a Gaussian roll of σx = {math.sqrt(var_x):.4g} rad "
            f"passes the GZ table's last angle ({restoring.max_angle:.4g} rad) with probability "
            f"{tail:.2g}, where R is not known: extend the table (to the angle of vanishing "
            "stability and beyond) or use rm.sweep"
        )
    return d, k, iterations, change


def _polish(
    excitation: Excitation,
    terms: tuple[Any, Any],
    start: tuple[float, float],
    k_first: float,
    budget: tuple[float, int],
) -> tuple[float, float, float, int] | None:
    """(d_eq, k_eq, relative change, evaluations) where under-relaxed iterations approach the
    fixed point too slowly (a sea met under way, whose density peaks at the fold beside the
    resonance, makes the map steep): scipy's hybrid Powell root of (d_new − d)/d =
    (k_new − k)/k = 0 from their iterate halfway through ``max_iter``, with the other half of
    it as its evaluations; None unless it converges to ``tol`` inside the GZ table.
    """
    from scipy.optimize import root

    damping, restoring = terms
    d0, k0 = start
    tol, evaluations = budget
    if evaluations < _POLISH_LEAST:
        return None

    def residual(z: NDArray[np.float64]) -> NDArray[np.float64]:
        d, k = d0 * math.exp(z[0]), k0 * math.exp(z[1])  # logarithms keep both positive
        var_x, var_v, _ = _response(excitation, d, k)
        d_new = _equivalent_damping(damping, math.sqrt(var_v))
        k_new = _equivalent_stiffness(restoring, math.sqrt(var_x), k_first)
        return np.array([(d_new - d) / d, (k_new - k) / k])

    try:
        with np.errstate(all="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")
            found = root(residual, np.zeros(2), method="hybr",
                         options={"xtol": 1e-14, "maxfev": evaluations - 1})  # fmt: skip
            d, k = d0 * math.exp(found.x[0]), k0 * math.exp(found.x[1])
            change = float(np.max(np.abs(residual(found.x))))
            tail = _table_tail(restoring, math.sqrt(_response(excitation, d, k)[0]))
    except (ArithmeticError, ValueError, ConvergenceError):
        return None
    if not change < tol or tail > _TABLE_TAIL or _light(d, k):
        return None
    return d, k, change, int(found.nfev) + 1


def equivalent_linearisation(
    model: Any,
    excitation: Excitation,
    *,
    tol: float = 1e-10,
    max_iter: int = 200,
    strict: bool = False,
) -> EquivalentLinear:
    """Stochastic equivalent linearisation of the damping and restoring, to a fixed point.

    The model's D(v) = d1·v + d2·|v|·v + d3·v³ and R(x) = c1·x + c3·x³ + c5·x⁵ (or any
    restoring with a ``moment``, by Gauss–Hermite quadrature) are replaced by d_eq·v and
    k_eq·x, the linear terms closest in mean square under a Gaussian response (see the module);
    σx and σv come from the linear response with (d_eq, k_eq), and the two are iterated (with
    under-relaxation when they oscillate) until d_eq and k_eq change by less than ``tol``;
    iterations that have not converged halfway through ``max_iter`` hand their last iterate to
    scipy's hybrid Powell root of the fixed point, with the other half as its evaluations.

    Parameters
    ----------
    model : RollModel
        The ship. The paper's non-dissipative v² damping (s2) has no equivalent linear damping
        and is refused.
    excitation : Excitation
        S_F(ω).
    tol : float
        Relative change of d_eq and k_eq that ends the iteration.
    max_iter : int
        Iterations allowed.
    strict : bool
        Raise :class:`~rollmotion.ConvergenceError` instead of a ConvergenceWarning when the
        iteration has not converged.

    Returns
    -------
    EquivalentLinear
        ``damping`` (d_eq), ``stiffness`` (k_eq), ``roll_rms``, ``velocity_rms``,
        ``spectrum``, ``iterations``, ``converged``, ``change``. A RangeWarning says when
        3σx passes the angle of vanishing stability.

    Raises
    ------
    ConvergenceError
        k_eq <= 0 (the softening restoring has no stationary Gaussian response: the ship
        capsizes in this sea), d_eq <= 0 or below 1e-10·√k_eq
        (``waves.linear.MIN_DAMPING_RATIO``), a
        Gaussian roll that passes a GZ table's last angle with a probability above 1e-6 (R is
        not known there), or (with ``strict``) no convergence.
    InvalidArgumentError
        s2 != 0, a bad ``tol`` or ``max_iter``, not a RollModel, not an Excitation.
    """
    model = _model(model)
    excitation = _excitation(excitation)
    tol = finite_float("tol", tol)
    if tol <= 0:
        raise InvalidArgumentError(f"tol = {tol}: must be > 0")
    max_iter = positive_int("max_iter", max_iter)
    strict = flag("strict", strict)
    damping, restoring = model.damping, model.restoring
    if damping.square != 0:
        raise InvalidArgumentError(
            f"damping.square = {damping.square}: the paper's v² term is not dissipative and has "
            "no equivalent linear damping; use the quadratic |v|·v term"
        )
    d = float(damping.linear)
    k = restoring_stiffness(model)
    if not k > 0:
        raise InvalidArgumentError(f"restoring c1 = {k}: needs k0 > 0")
    if _light(d, k):
        # a first guess for a ship with nonlinear damping only: ζ = 5 %
        d = 0.1 * math.sqrt(k)
    d, k, iterations, change = _fixed_point(excitation, damping, restoring, d, k, tol, max_iter)
    converged = change < tol
    if not converged:
        message = (
            f"equivalent linearisation: not converged after {iterations} iterations "
            f"(relative change {change:.2e} > tol = {tol:g})"
        )
        if strict:
            raise ConvergenceError(message)
        warnings.warn(message, ConvergenceWarning, stacklevel=2)
    var_x, var_v, error = _response(excitation, d, k)
    _warn_integration(error)
    _check_range(model, math.sqrt(var_x))
    return EquivalentLinear(
        damping=d,
        stiffness=k,
        spectrum=_spectrum(excitation, d, k, "equivalent linear"),
        roll_rms=math.sqrt(var_x),
        velocity_rms=math.sqrt(var_v),
        excitation=excitation,
        integration_error=error,
        iterations=iterations,
        converged=converged,
        change=change,
    )
