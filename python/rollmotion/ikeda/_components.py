"""The four components of the simplified Ikeda method, each a regression of Ikeda's method.

Every function returns the non-dimensional roll damping of its component,

.. math::

    \\hat B = \\frac{B}{\\rho \\nabla B^2} \\sqrt{\\frac{B}{2g}},\\qquad
    \\hat\\omega = \\omega \\sqrt{\\frac{B}{2g}},

of the equivalent linear damping moment B·φ' at the roll amplitude φa and frequency ω, for a
ship of length Lpp, beam B, draft d, block coefficient Cb = ∇/(Lpp·B·d) and midship coefficient
Cm. OG is Ikeda's: the depth of the centre of gravity G below the still waterline O, **positive
downwards** (OG = d - KG; G above the waterline gives OG < 0).

Source: Y. Kawahara, K. Maekawa and Y. Ikeda, "A simple prediction formula of roll damping of
conventional cargo ships on the basis of Ikeda's method and its limitation", 10th International
Conference on Stability of Ships and Ocean Vehicles (STAB 2009), and J. Shipping and Ocean
Engineering 2 (2012); the regression coefficients are the paper's, as printed in its companion
program Roll_Damping.for (Osaka Prefecture University, 2009-07-08), which rolldecay-estimators and
pciuh/roll-damping also follow. That program takes π = 3.14159, which moves the friction term by
2e-6 relative; here π is exact. The bilge-keel regression takes the amplitude in degrees, the
others in radians: that is how they were fitted.

Each function takes numpy arrays (or floats) that broadcast together. Each checks that its
arguments are in their domain (lengths, frequencies and ratios > 0, Cb and Cm in (0, 1], the
amplitude in (0, π/2] rad, the bilge keel's ratios >= 0; OG any), where the formulas give NaN or
±inf otherwise; none checks the regression's range: :func:`rollmotion.ikeda.simplified` does,
and warns.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import first_bad, float_array, index_text, shown
from ..errors import InvalidArgumentError

__all__ = ["bilge_keel", "eddy", "friction", "wave"]

FloatArray = NDArray[np.float64]


def _positive(a: FloatArray) -> NDArray[np.bool_]:
    return np.asarray(a > 0.0)


def _fraction(a: FloatArray) -> NDArray[np.bool_]:
    return np.asarray((a > 0.0) & (a <= 1.0))


def _non_negative(a: FloatArray) -> NDArray[np.bool_]:
    return np.asarray(a >= 0.0)


def _amplitude(a: FloatArray) -> NDArray[np.bool_]:
    return np.asarray((a > 0.0) & (a <= 0.5 * math.pi))


#: The domain of each argument: where the formulas are defined (NaN or ±inf outside), with the
#: rule said in an error. OG and OG/d take any value.
_DOMAINS: dict[str, tuple[Callable[[FloatArray], NDArray[np.bool_]], str]] = {
    **dict.fromkeys(("lpp", "beam", "draft"), (_positive, "must be > 0 (m)")),
    "frequency": (_positive, "must be > 0 (rad/s)"),
    "nu": (_positive, "must be > 0 (m²/s)"),
    "g": (_positive, "must be > 0 (m/s²)"),
    **dict.fromkeys(("beam_draft", "omega_hat"), (_positive, "must be > 0")),
    **dict.fromkeys(("cb", "cmid"), (_fraction, "must be in (0, 1]")),
    "amplitude": (_amplitude, "must be in (0, π/2] (rad; degrees given as radians?)"),
    **dict.fromkeys(("breadth_beam", "length_lpp"), (_non_negative, "must be >= 0")),
}


def _inputs(**named: ArrayLike) -> list[FloatArray]:
    """The arguments as finite float arrays in their domain (:data:`_DOMAINS`) whose shapes
    broadcast together (an error names the argument otherwise).
    """
    arrays = [float_array(name, value, ndim=None) for name, value in named.items()]
    for name, array in zip(named, arrays):
        if name not in _DOMAINS:
            continue
        inside, rule = _DOMAINS[name]
        index = first_bad(~inside(array))
        if index is not None:
            raise InvalidArgumentError(
                f"{name}{index_text(index)} = {float(array[index])!r}: {rule}"
            )
    try:
        np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError:
        shapes = ", ".join(f"{name} {a.shape}" for name, a in zip(named, arrays))
        raise InvalidArgumentError(f"shapes that do not broadcast together: {shapes}") from None
    return arrays


class NonFiniteComponent(InvalidArgumentError):
    """A component regression that gives inf or NaN (its arguments far outside any hull's)."""

    def __init__(self, component: str, message: str) -> None:
        super().__init__(message)
        self.component = component


def _finite(component: Callable[..., FloatArray]) -> Callable[..., FloatArray]:
    """``component`` whose value, non-finite for arguments far outside any hull's (cb = 1e-300:
    eddy = -inf; og_draft = -1e300: wave = inf), is an error naming them instead.
    """

    @functools.wraps(component)
    def checked(**named: ArrayLike) -> FloatArray:
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            value = component(**named)
        if np.all(np.isfinite(value)):
            return value
        given = ", ".join(f"{name} = {shown(arg)}" for name, arg in named.items())
        raise NonFiniteComponent(
            component.__name__,
            f"{component.__name__}: the regression gives non-finite values for {given}: they "
            "are far outside any hull's",
        )

    return checked


def _poly(coefficients: Sequence[float], x: ArrayLike) -> FloatArray:
    """Σ c_k·x^(n-k) for coefficients c_0..c_n from the highest power down (Horner)."""
    x = np.asarray(x, dtype=np.float64)
    result = np.zeros_like(x)
    for c in coefficients:
        result = result * x + c
    return result


def _poly_rows(rows: Sequence[Sequence[float]], inner: ArrayLike, outer: ArrayLike) -> FloatArray:
    """Σ_k p_k(inner)·outer^(n-k): a polynomial in ``outer`` whose coefficients are polynomials
    in ``inner`` (rows from the highest power of ``outer`` down, each from its highest down).
    """
    outer = np.asarray(outer, dtype=np.float64)
    result = np.zeros(np.broadcast_shapes(np.shape(inner), outer.shape))
    for row in rows:
        result = result * outer + _poly(row, inner)
    return result


# -- friction ----------------------------------------------------------------------------------
@_finite
def friction(
    *,
    lpp: ArrayLike,
    beam: ArrayLike,
    draft: ArrayLike,
    cb: ArrayLike,
    og: ArrayLike,
    amplitude: ArrayLike,
    frequency: ArrayLike,
    nu: ArrayLike = 1.14e-6,
    g: ArrayLike = 9.81,
) -> FloatArray:
    """Frictional component B̂_F: Kato's skin friction on the hull, as Ikeda simplified it.

    .. math::

        r_f &= \\frac{d}{\\pi}\\left[(0.887 + 0.145 C_b)\\left(1.7 + C_b\\frac{B}{d}\\right)
               - 2\\frac{OG}{d}\\right],\\qquad
        S_f = L_{pp}(1.75 d + C_b B),\\\\
        C_f &= 1.328\\left(\\frac{3.22\\, r_f^2 \\varphi_a^2}{T \\nu}\\right)^{-1/2},\\qquad
        T = \\frac{2\\pi}{\\omega},\\\\
        B_F &= \\frac{4}{3\\pi}\\rho S_f r_f^3 \\varphi_a \\omega C_f,\\qquad
        \\hat B_F = \\frac{B_F}{\\rho \\nabla B^2}\\sqrt{\\frac{B}{2g}}

    r_f is the mean distance of the wetted hull from the roll axis, S_f the wetted surface and
    C_f Kato's laminar friction coefficient, so B̂_F scales as √ν and does not depend on φa;
    it matters at model scale and little at full scale (where the method ignores turbulence).
    Kawahara et al. (2009), frictional component (as in Ikeda, Himeno and Tanaka, 1978).

    Parameters
    ----------
    lpp, beam, draft : array_like
        Length between perpendiculars, beam and draft (m), > 0.
    cb : array_like
        Block coefficient ∇/(Lpp·B·d) (-), in (0, 1].
    og : array_like
        OG = d - KG (m), positive when G is below the waterline.
    amplitude : array_like
        Roll amplitude φa (rad), in (0, π/2].
    frequency : array_like
        Roll frequency ω (rad/s), > 0.
    nu : array_like
        Kinematic viscosity of the water (m²/s), > 0.
    g : array_like
        Acceleration of gravity (m/s²), > 0.

    Returns
    -------
    ndarray
        B̂_F (-).

    Raises
    ------
    InvalidArgumentError
        An argument that is not finite or outside its domain (module doc; the message names
        it), or shapes that do not broadcast together.
    """
    lpp, beam, draft, cb, og, phi, omega, nu, g = _inputs(
        lpp=lpp,
        beam=beam,
        draft=draft,
        cb=cb,
        og=og,
        amplitude=amplitude,
        frequency=frequency,
        nu=nu,
        g=g,
    )
    rf = draft * ((0.887 + 0.145 * cb) * (1.7 + cb * beam / draft) - 2.0 * og / draft) / math.pi
    sf = lpp * (1.75 * draft + cb * beam)
    period = 2.0 * math.pi / omega
    cf = 1.328 * np.sqrt(period * nu / (3.22 * rf**2 * phi**2))
    bf_over_rho = 4.0 / (3.0 * math.pi) * sf * rf**3 * phi * omega * cf
    volume = lpp * beam * draft * cb
    return np.asarray(bf_over_rho / (volume * beam**2) * np.sqrt(beam / (2.0 * g)))


# -- wave --------------------------------------------------------------------------------------
# A1 = (A11·x4² + A12·x4 + A13)·AA1: each A1k a polynomial in Cb whose coefficients are
# polynomials in B/d (rows from the highest power of Cb down; each row from the highest power
# of B/d down).
_A11 = (
    (-0.002222, 0.040871, -0.286866, 0.599424),
    (0.010185, -0.161176, 0.904989, -1.641389),
    (-0.015422, 0.220371, -1.084987, 1.834167),
)
_A12 = (
    (-0.0628667, 0.4989259, 0.52735, -10.7918672, 16.616327),
    (0.1140667, -0.8108963, -2.2186833, 25.1269741, -37.7729778),
    (-0.0589333, 0.2639704, 3.1949667, -21.8126569, 31.4113508),
    (0.0107667, 0.0018704, -1.2494083, 6.9427931, -10.2018992),
)
_A13 = (
    (0.192207, -2.787462, 12.507855, -14.764856),
    (-0.350563, 5.222348, -23.974852, 29.007851),
    (0.237096, -3.535062, 16.368376, -20.539908),
    (-0.067119, 0.966362, -4.407535, 5.894703),
)
# AA1 = (AA11·Cm + AA12)·(1 - x4) + 1, AA11 and AA12 polynomials in Cb of polynomials in B/d.
_AA11 = (
    (17.945, -166.294, 489.799, -493.142),
    (-25.507, 236.275, -698.683, 701.494),
    (9.077, -84.332, 249.983, -250.787),
)
_AA12 = (
    (-16.872, 156.399, -460.689, 463.848),
    (24.015, -222.507, 658.027, -660.665),
    (-8.56, 79.549, -235.827, 236.579),
)
_A2 = (-1.402, 7.189, -10.993, 9.45)  # in x4
# A3 = Σ A3k(Cb)·x4^(7-k) + AA3: rows A31..A37, each a sextic in Cb.
_A3 = (
    (-7686.0287, 30131.5678, -49048.9664, 42480.7709, -20665.147, 5355.2035, -577.8827),
    (61639.9103, -241201.0598, 392579.5937, -340629.4699, 166348.6917, -43358.7938, 4714.7918),
    (-130677.4903, 507996.2604, -826728.7127, 722677.104, -358360.7392, 95501.4948, -10682.8619),
    (-110034.6584, 446051.22, -724186.4643, 599411.9264, -264294.7189, 58039.7328, -4774.6414),
    (709672.0656, -2803850.2395, 4553780.5017, -3888378.9905, 1839829.259, -457313.6939, 46600.823),
    (
        -822735.9289,
        3238899.7308,
        -5256636.5472,
        4500543.147,
        -2143487.3508,
        538548.1194,
        -55751.1528,
    ),
    (
        299122.8727,
        -1175773.1606,
        1907356.1357,
        -1634256.8172,
        780020.9393,
        -196679.7143,
        20467.0904,
    ),
)
# AA3 = AA31·(P9(x4 - AA32) + Q(B/d)), AA31 = R(B/d)·(S(Cb)·x4 + U(Cb)).
_AA311_SLOPE = (-17.102, 41.495, -33.234, 8.8007)  # S, in Cb
_AA311_CONSTANT = (36.566, -89.203, 71.8, -18.108)  # U, in Cb
_AA31_FACTOR = (-0.3767, 3.39, -10.356, 11.588)  # R, in B/d
_AA32 = (-0.0727, 0.7, -1.2818)  # in B/d
_AA3_NONIC = (-1.05584, 12.688, -63.70534, 172.84571, -274.05701, 257.68705, -141.40915,
              44.13177, -7.1654, 0.0)  # fmt: skip  # P9, no constant term
_AA3_CONSTANT = (-0.0495, 0.4518, -0.61655)  # Q, in B/d


@_finite
def wave(
    *,
    beam_draft: ArrayLike,
    cb: ArrayLike,
    cmid: ArrayLike,
    og_draft: ArrayLike,
    omega_hat: ArrayLike,
) -> FloatArray:
    """Wave-making component B̂_W: the radiation damping of Ikeda's method, as a regression.

    .. math::

        \\hat B_W = \\frac{A_1}{\\hat\\omega}
                   \\exp\\left[-\\frac{A_2 (\\ln\\hat\\omega - A_3)^2}{1.44}\\right]

    with A1, A2 and A3 polynomials in x1 = B/d, x2 = Cb, x3 = Cm and x4 = 1 - OG/d (the
    regression's coefficient tables, nested polynomials up to sextic in Cb and nonic in x4).
    A log-normal hump in ω̂; it does not depend on the amplitude. Kawahara et al. (2009),
    wave component. The regression is ill-conditioned: its sextics in Cb have coefficients of
    order 10⁶ that cancel to A3 = O(1), so in double precision B̂_W carries a rounding error
    of about 1e-9 relative (up to 4e-8 far in the tails of the hump), whatever the order of
    evaluation; implementations differ from each other by that much.

    Parameters
    ----------
    beam_draft : array_like
        B/d (-), > 0.
    cb, cmid : array_like
        Block and midship coefficients (-), in (0, 1].
    og_draft : array_like
        OG/d (-), OG positive downwards.
    omega_hat : array_like
        ω̂ = ω·√(B/(2g)) (-), > 0.

    Returns
    -------
    ndarray
        B̂_W (-).

    Raises
    ------
    InvalidArgumentError
        An argument that is not finite or outside its domain (module doc; the message names
        it), or shapes that do not broadcast together.
    """
    x1, x2, x3, x5, og = _inputs(
        beam_draft=beam_draft, cb=cb, cmid=cmid, omega_hat=omega_hat, og_draft=og_draft
    )
    x4 = 1.0 - og
    a11, a12, a13 = (_poly_rows(rows, x1, x2) for rows in (_A11, _A12, _A13))
    aa11, aa12 = (_poly_rows(rows, x1, x2) for rows in (_AA11, _AA12))
    aa1 = (aa11 * x3 + aa12) * (1.0 - x4) + 1.0
    a1 = (a11 * x4**2 + a12 * x4 + a13) * aa1
    a2 = _poly(_A2, x4)
    aa31 = _poly(_AA31_FACTOR, x1) * (_poly(_AA311_SLOPE, x2) * x4 + _poly(_AA311_CONSTANT, x2))
    xx4 = x4 - _poly(_AA32, x1)
    aa3 = aa31 * (_poly(_AA3_NONIC, xx4) + _poly(_AA3_CONSTANT, x1))
    a3 = _poly_rows(_A3, x2, x4) + aa3
    return np.asarray(a1 / x5 * np.exp(-a2 * (np.log(x5) - a3) ** 2 / 1.44))


# -- eddy --------------------------------------------------------------------------------------
@_finite
def eddy(
    *,
    beam_draft: ArrayLike,
    cb: ArrayLike,
    cmid: ArrayLike,
    og_draft: ArrayLike,
    omega_hat: ArrayLike,
    amplitude: ArrayLike,
) -> FloatArray:
    """Eddy-making component B̂_E of the naked hull (flow separation at the bilges).

    .. math::

        \\hat B_E &= \\frac{4 \\hat\\omega \\varphi_a}{3\\pi C_b (B/d)^3} C_R,\\qquad
        C_R = A_E \\exp\\left(B_{E1} + B_{E2} C_m^{B_{E3}}\\right),\\\\
        A_E &= (-0.0182 C_b + 0.0155)(B/d - 1.8)^3
              - 79.414 C_b^4 + 215.695 C_b^3 - 215.883 C_b^2 + 93.894 C_b - 14.848,\\\\
        B_{E1} &= (3.98 C_b - 5.1525)(-0.2 B/d + 1.6)\\,\\frac{OG}{d}
                 \\left[(0.9717 C_b^2 - 1.55 C_b + 0.723)\\frac{OG}{d} + 0.04567 C_b
                 + 0.9408\\right],\\\\
        B_{E2} &= \\left(0.25\\frac{OG}{d} + 0.95\\right)\\frac{OG}{d}
                 - 219.2 C_b^3 + 443.7 C_b^2 - 283.3 C_b + 59.6,\\\\
        B_{E3} &= -15 C_b B/d + 46.5 C_b + 11.2 B/d - 28.6

    Proportional to φa: this is the quadratic part of the damping. Kawahara et al. (2009),
    eddy component.

    Parameters
    ----------
    beam_draft : array_like
        B/d (-), > 0.
    cb, cmid : array_like
        Block and midship coefficients (-), in (0, 1].
    og_draft : array_like
        OG/d (-), OG positive downwards.
    omega_hat : array_like
        ω̂ = ω·√(B/(2g)) (-), > 0.
    amplitude : array_like
        Roll amplitude φa (rad), in (0, π/2].

    Returns
    -------
    ndarray
        B̂_E (-).

    Raises
    ------
    InvalidArgumentError
        An argument that is not finite or outside its domain (module doc; the message names
        it), or shapes that do not broadcast together.
    """
    bd, cb, cm, ogd, omega_hat, phi = _inputs(
        beam_draft=beam_draft,
        cb=cb,
        cmid=cmid,
        og_draft=og_draft,
        omega_hat=omega_hat,
        amplitude=amplitude,
    )
    ae = (-0.0182 * cb + 0.0155) * (bd - 1.8) ** 3 + _poly(
        (-79.414, 215.695, -215.883, 93.894, -14.848), cb
    )
    be1 = (
        (3.98 * cb - 5.1525)
        * (-0.2 * bd + 1.6)
        * ogd
        * (_poly((0.9717, -1.55, 0.723), cb) * ogd + 0.04567 * cb + 0.9408)
    )
    be2 = (0.25 * ogd + 0.95) * ogd + _poly((-219.2, 443.7, -283.3, 59.6), cb)
    be3 = -15.0 * cb * bd + 46.5 * cb + 11.2 * bd - 28.6
    cr = ae * np.exp(be1 + be2 * cm**be3)
    return np.asarray(4.0 * omega_hat * phi / (3.0 * math.pi * cb * bd**3) * cr)


# -- bilge keel --------------------------------------------------------------------------------
@_finite
def bilge_keel(
    *,
    beam_draft: ArrayLike,
    cb: ArrayLike,
    cmid: ArrayLike,
    og_draft: ArrayLike,
    omega_hat: ArrayLike,
    amplitude: ArrayLike,
    breadth_beam: ArrayLike,
    length_lpp: ArrayLike,
) -> FloatArray:
    """Bilge-keel component B̂_BK (the keels' normal force and the pressure they cause on the
    hull), for bilge keels of breadth b_BK and length l_BK.

    .. math::

        \\hat B_{BK} &= A_{BK} \\exp\\left(B_{BK1} + B_{BK2} C_m^{B_{BK3}}\\right)\\hat\\omega,
        \\qquad A_{BK} = f_1 f_2 f_3,\\\\
        f_1 &= (-0.3651 C_b + 0.3907)(B/d - 2.83)^2 - 2.21 C_b + 2.632,\\\\
        f_2 &= 0.00255 \\phi^2 + 0.122 \\phi + 0.4794,\\\\
        f_3 &= (-0.8913 b^2 - 0.0733 b)\\, l^2 + (5.2857 b^2 - 0.01185 b + 0.00189)\\, l,\\\\
        B_{BK1} &= (5 b + 0.3 B/d - 0.2 l + 0.00125 \\phi^2 - 0.0425 \\phi - 1.86)
                  \\frac{OG}{d},\\\\
        B_{BK2} &= -15 b + 1.2 C_b - 0.1 B/d - 0.0657 (OG/d)^2 + 0.0586\\, OG/d + 1.6164,\\\\
        B_{BK3} &= 2.5\\, OG/d + 15.75

    with b = b_BK/B, l = l_BK/Lpp and **φ the amplitude in degrees** (the regression's unit;
    this function takes radians and converts). f3 vanishes with l, so the term goes to zero
    continuously as the keels get shorter. Kawahara et al. (2009), bilge-keel component.

    Parameters
    ----------
    beam_draft : array_like
        B/d (-), > 0.
    cb, cmid : array_like
        Block and midship coefficients (-), in (0, 1].
    og_draft : array_like
        OG/d (-), OG positive downwards.
    omega_hat : array_like
        ω̂ = ω·√(B/(2g)) (-), > 0.
    amplitude : array_like
        Roll amplitude φa (rad), in (0, π/2].
    breadth_beam : array_like
        b_BK/B, the bilge keel's breadth over the beam (-), >= 0.
    length_lpp : array_like
        l_BK/Lpp, the bilge keel's length over the ship's (-), >= 0 (0: no term).

    Returns
    -------
    ndarray
        B̂_BK (-).

    Raises
    ------
    InvalidArgumentError
        An argument that is not finite or outside its domain (module doc; the message names
        it), or shapes that do not broadcast together.
    """
    bd, cb, cm, ogd, omega_hat, b, ll, amplitude = _inputs(
        beam_draft=beam_draft,
        cb=cb,
        cmid=cmid,
        og_draft=og_draft,
        omega_hat=omega_hat,
        breadth_beam=breadth_beam,
        length_lpp=length_lpp,
        amplitude=amplitude,
    )
    phi = np.degrees(amplitude)
    f1 = (-0.3651 * cb + 0.3907) * (bd - 2.83) ** 2 - 2.21 * cb + 2.632
    f2 = _poly((0.00255, 0.122, 0.4794), phi)
    f3 = (-0.8913 * b**2 - 0.0733 * b) * ll**2 + (5.2857 * b**2 - 0.01185 * b + 0.00189) * ll
    bbk1 = (5.0 * b + 0.3 * bd - 0.2 * ll + 0.00125 * phi**2 - 0.0425 * phi - 1.86) * ogd
    bbk2 = -15.0 * b + 1.2 * cb - 0.1 * bd - 0.0657 * ogd**2 + 0.0586 * ogd + 1.6164
    bbk3 = 2.5 * ogd + 15.75
    return np.asarray(f1 * f2 * f3 * np.exp(bbk1 + bbk2 * cm**bbk3) * omega_hat)
