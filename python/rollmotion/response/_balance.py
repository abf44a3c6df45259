"""Harmonic balance by the alternating frequency-time method (AFT): the residual and its Jacobian.

A periodic response of base frequency ω is sought as a truncated Fourier series in τ = ω·t,

.. math::

    x(τ) = a_0 + \\sum_{k=1}^{H} a_k \\cos kτ + b_k \\sin kτ,

    r(τ) = ω^2 x_{ττ} + D(ω x_τ) + R(x, τ) - M \\cos(pτ + φ) = 0,

and the residual is projected on 1, cos kτ, sin kτ (Galerkin). AFT: x and its derivatives are
sampled at N equally spaced τ, the moments evaluated there, whatever their form (polynomials,
|v|·v, a GZ table), and numpy's FFT takes them back to harmonics; the Jacobian is the projection
of the sampled slopes, R'(x) on the basis and ω·D'(v) on its derivative (Cameron and Griffin,
J. Appl. Mech. 56, 1989; Krack and Gross, *Harmonic Balance for Nonlinear Vibration Problems*,
Springer 2019, ch. 3). For a model symmetric under x -> -x (odd R and D, forcing at an odd
harmonic) the odd harmonics alone are an invariant subspace and only they are kept: half the
unknowns, and the symmetric branch followed; otherwise the constant term and every harmonic are.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidArgumentError
from ..models import Damping, Harmonic, Restoring, RollModel

FloatArray = NDArray[np.float64]
Moment = Callable[[FloatArray], FloatArray]

__all__ = ["Balance", "ModelTerms", "model_terms"]

# Samples per period beyond which aliasing stops mattering for a polynomial of degree 5 (6·H + 1
# suffice, Krack and Gross §3.3); for |v|·v or a table, whose moments have harmonics of every
# order, 32 per kept harmonic put the aliased ones near harmonic 32·H, where they are < 1e-8.
_POLYNOMIAL_SAMPLES_PER_HARMONIC = 6
_GENERAL_SAMPLES_PER_HARMONIC = 32


def _central_difference(moment: Moment) -> Moment:
    """The slope of a moment law that does not give its own, to about 1e-10 relative."""

    def slope(x: FloatArray) -> FloatArray:
        h = 1e-6 * (1.0 + np.abs(x))
        return np.asarray((moment(x + h) - moment(x - h)) / (2.0 * h))

    return slope


def _restoring_slope(restoring: object) -> Moment:
    if isinstance(restoring, Restoring):
        c1, c3, c5 = restoring.c1, restoring.c3, restoring.c5

        def polynomial(x: FloatArray) -> FloatArray:
            x2 = x * x
            return np.asarray(c1 + x2 * (3.0 * c3 + x2 * 5.0 * c5))

        return polynomial
    for name in ("stiffness", "slope", "derivative"):
        method = getattr(restoring, name, None)
        if callable(method):
            return method  # type: ignore[no-any-return]
    return _central_difference(restoring.moment)  # type: ignore[attr-defined]


def _damping_slope(damping: Damping) -> Moment:
    d1, d2, d3, s2 = damping.linear, damping.quadratic, damping.cubic, damping.square

    def slope(v: FloatArray) -> FloatArray:
        return np.asarray(d1 + 2.0 * d2 * np.abs(v) + v * (2.0 * s2 + 3.0 * d3 * v))

    return slope


@dataclass(frozen=True)
class ParametricTerms:
    """The restoring's variation a·cos(q·τ + pe)·R1(x) in the orbit's time τ = ω·t: q = We/ω,
    the encounter frequency over the base frequency (2 at the principal parametric resonance);
    ``restoring``, ``restoring_slope``: R1 and R1' (None: R1 = R0, the Mathieu form).
    """

    amplitude: float
    harmonic: int
    phase: float
    restoring: Moment | None = None
    restoring_slope: Moment | None = None


@dataclass(frozen=True)
class ModelTerms:
    """The moments of a model and their slopes, as the balance evaluates them.

    ``restoring(x)``, ``restoring_slope(x)`` (R0 and dR0/dx), ``damping(v)``,
    ``damping_slope(v)`` (D and dD/dv), the forcing amplitude (rad/s²), phase (rad) and
    harmonic p (the wave moment is M·cos(p·τ + φ), τ = ω·t), the parametric term, ``sweep``:
    the harmonic of ω that the swept frequency is (p with a wave moment, q without one),
    ``odd``: whether the odd harmonics alone are an invariant subspace (R0, R1 and D odd, p odd,
    q even), and ``polynomial``: whether every moment is a polynomial of degree <= 5 (then the
    sampling is alias-free).
    """

    restoring: Moment
    restoring_slope: Moment
    damping: Moment
    damping_slope: Moment
    forcing_amplitude: float
    forcing_phase: float
    odd: bool
    polynomial: bool
    forcing_harmonic: int = 1
    parametric: ParametricTerms | None = None
    sweep: int = 1


#: The largest denominator of the ratio We/W accepted (the period is then p wave periods).
MAX_RATIO_DENOMINATOR = 4


def model_terms(model: RollModel, amplitude: float | None, *, unforced: bool = False) -> ModelTerms:
    """The terms of ``model``; ``amplitude`` replaces the forcing's (or adds one, at phase 0).

    With ``unforced`` the damping, forcing and parametric term are dropped: the free undamped
    oscillation. A parametric term at frequency We beside a wave moment at W sets the period
    of the response to p wave periods, p the smallest integer <= 4 that makes q = p·We/W whole
    (the ratio is kept as the wave frequency is swept); without a wave moment the response is
    the principal parametric resonance, at half the encounter frequency (q = 2), and the
    encounter frequency is swept.
    """
    if not isinstance(model, RollModel):
        raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")
    restoring = model.restoring
    damping = Damping() if unforced else model.damping
    # the free oscillation drops the forcing, whatever it is
    forcing = None if unforced else model.forcing
    if forcing is not None and not isinstance(forcing, Harmonic):
        raise InvalidArgumentError(
            f"model.forcing = {forcing!r}: a response curve needs one wave component (a Harmonic)"
        )
    parametric = None if unforced else getattr(model, "parametric", None)
    if unforced:
        m, phase = 0.0, 0.0
    elif amplitude is not None:
        m, phase = amplitude, (0.0 if forcing is None else forcing.phase)
    elif forcing is not None:
        m, phase = forcing.amplitude, forcing.phase
    elif parametric is not None:
        m, phase = 0.0, 0.0
    else:
        raise InvalidArgumentError(
            "model.forcing = None: a frequency response needs a wave moment; give the model a "
            "rm.Harmonic forcing or pass amplitude="
        )
    p, sweep, terms_p = 1, 1, None
    if parametric is not None:
        wave = None if forcing is None else forcing.frequency
        p, q = _harmonics_of(parametric.frequency, wave if m != 0.0 or forcing else None)
        sweep = p if (m != 0.0 or forcing is not None) else q
        r1 = getattr(parametric, "restoring", None)
        terms_p = ParametricTerms(
            amplitude=float(parametric.amplitude), harmonic=q, phase=float(parametric.phase),
            restoring=None if r1 is None else r1.moment,
            restoring_slope=None if r1 is None else _restoring_slope(r1),
        )  # fmt: skip
    odd = damping.square == 0.0 and _is_odd(restoring) and p % 2 == 1
    if terms_p is not None:
        r1 = getattr(parametric, "restoring", None)
        odd = odd and terms_p.harmonic % 2 == 0 and (r1 is None or _is_odd(r1))
    polynomial = isinstance(restoring, Restoring) and damping.quadratic == 0.0
    return ModelTerms(
        restoring=restoring.moment,
        restoring_slope=_restoring_slope(restoring),
        damping=damping.moment,
        damping_slope=_damping_slope(damping),
        forcing_amplitude=m,
        forcing_phase=phase,
        odd=odd,
        polynomial=polynomial,
        forcing_harmonic=p,
        parametric=terms_p,
        sweep=sweep,
    )


def _harmonics_of(encounter: float, wave: float | None) -> tuple[int, int]:
    """(p, q): the wave moment at harmonic p and the parametric term at harmonic q of the base
    frequency, from the encounter frequency We and the wave frequency W (None: no wave moment,
    then (1, 2): the principal parametric resonance).
    """
    if wave is None:
        return 1, 2
    if not wave > 0:
        raise InvalidArgumentError(
            f"model.forcing.frequency = {wave}: must be > 0 beside a parametric term (its ratio "
            "to the encounter frequency sets the response's period)"
        )
    ratio = encounter / wave
    for p in range(1, MAX_RATIO_DENOMINATOR + 1):
        q = round(p * ratio)
        if q >= 1 and abs(p * ratio - q) <= 1e-9 * max(1.0, p * ratio):
            return p, q
    raise InvalidArgumentError(
        f"model.parametric.frequency / model.forcing.frequency = {ratio:.12g}: a periodic "
        f"response needs a ratio q/p with p <= {MAX_RATIO_DENOMINATOR} (e.g. 1, 2, 1/2, 3/2)"
    )


def _is_odd(restoring: object) -> bool:
    if isinstance(restoring, Restoring):
        return True
    probe = np.linspace(0.05, 0.5, 7)
    moment = restoring.moment  # type: ignore[attr-defined]
    return bool(np.allclose(moment(-probe), -moment(probe), rtol=1e-12, atol=0.0))


def _samples(highest: int, polynomial: bool) -> int:
    per = _POLYNOMIAL_SAMPLES_PER_HARMONIC if polynomial else _GENERAL_SAMPLES_PER_HARMONIC
    return max(32, 1 << math.ceil(math.log2(per * highest + 2)))


class Balance:
    """The harmonic-balance residual of a model at H harmonics and its Jacobian.

    The unknowns are ``c`` (the kept coefficients: a0 when the constant term is kept, then
    (a_k, b_k) for each kept k >= 1) and ω. ``cosine_only`` keeps the a_k alone (the free
    undamped oscillation, even in τ about a turning point).
    """

    def __init__(
        self,
        terms: ModelTerms,
        harmonics: int,
        *,
        samples: int | None = None,
        cosine_only: bool = False,
    ) -> None:
        self.terms = terms
        self.highest = harmonics
        self.symmetric = terms.odd
        ks = list(range(1, harmonics + 1, 2)) if self.symmetric else list(range(harmonics + 1))
        self.harmonic_numbers = ks
        n = samples if samples is not None else _samples(harmonics, terms.polynomial)
        self.n_samples = n
        tau = 2.0 * np.pi * np.arange(n) / n
        self.tau = tau
        columns, derivative, orders, kinds = [], [], [], []
        for k in ks:
            if k == 0:
                columns.append(np.ones(n))
                derivative.append(np.zeros(n))
                orders.append(0)
                kinds.append("a")
                continue
            columns.append(np.cos(k * tau))
            derivative.append(-k * np.sin(k * tau))
            orders.append(k)
            kinds.append("a")
            if not cosine_only:
                columns.append(np.sin(k * tau))
                derivative.append(k * np.cos(k * tau))
                orders.append(k)
                kinds.append("b")
        self.basis = np.array(columns).T  # (N, n_c)
        self.basis_tau = np.array(derivative).T
        self.orders = np.array(orders, dtype=np.float64)
        self.kinds = kinds
        self.k2 = self.orders**2
        weights = np.where(self.orders == 0, 1.0 / n, 2.0 / n)
        self.projection = weights[:, None] * self.basis.T  # (n_c, N)
        m, phase = terms.forcing_amplitude, terms.forcing_phase
        self.wave = m * np.cos(terms.forcing_harmonic * tau + phase)
        self.forcing = self.projection @ self.wave
        par = terms.parametric
        #: a·cos(q·τ + pe) at the samples, or None without a parametric term
        self.modulation = (
            None if par is None else par.amplitude * np.cos(par.harmonic * tau + par.phase)
        )
        self.size = len(orders)

    def restoring(self, x: FloatArray) -> FloatArray:
        """R(x, τ) at the samples: R0(x) + a·cos(q·τ + pe)·R1(x)."""
        terms = self.terms
        r0 = terms.restoring(x)
        if self.modulation is None:
            return r0
        par = terms.parametric
        r1 = r0 if par is None or par.restoring is None else par.restoring(x)
        return np.asarray(r0 + self.modulation * r1)

    def stiffness(self, x: FloatArray) -> FloatArray:
        """∂R/∂x at the samples."""
        terms = self.terms
        k0 = terms.restoring_slope(x)
        if self.modulation is None:
            return k0
        par = terms.parametric
        k1 = k0 if par is None or par.restoring_slope is None else par.restoring_slope(x)
        return np.asarray(k0 + self.modulation * k1)

    # -- residual ------------------------------------------------------------------------------
    def residual(self, c: FloatArray, w: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """g(c, ω) (the projected residual), ∂g/∂c and ∂g/∂ω."""
        terms = self.terms
        x = self.basis @ c
        u = self.basis_tau @ c
        v = w * u
        moments = terms.damping(v) + self.restoring(x)
        inertia = -(w * w) * self.k2 * c
        g = inertia + self.projection @ moments - self.forcing
        damping_slope = terms.damping_slope(v)
        sampled = (w * damping_slope)[:, None] * self.basis_tau + self.stiffness(x)[
            :, None
        ] * self.basis
        jacobian = self.projection @ sampled
        jacobian[np.diag_indices(self.size)] -= (w * w) * self.k2
        d_w = -2.0 * w * self.k2 * c + self.projection @ (damping_slope * u)
        return g, jacobian, d_w

    def scale(self, c: FloatArray, w: float) -> float:
        """The size of the terms that balance (inertia, restoring, forcing) to judge g by."""
        x = self.basis @ c
        restoring = float(np.max(np.abs(self.restoring(x)))) if x.size else 0.0
        inertia = w * w * float(np.max(np.abs(self.k2 * c))) if c.size else 0.0
        return max(abs(self.terms.forcing_amplitude), restoring, inertia, 1e-300)

    def neglected(self, c: FloatArray, w: float) -> float:
        """The truncation error estimate: the size of the first two harmonics the series leaves
        out, relative to max |x|.

        The residual vanishes on the kept harmonics but not beyond; on a neglected harmonic k
        it is what that harmonic x_k would have to balance, (κ - k²ω² + i·k·ω·γ)·x_k ≈ -r_k
        with κ and γ the mean stiffness R'(x) and damping D'(v) over the period, so
        |x_k| ≈ |r_k| / |κ - k²ω² + i·k·ω·γ| (the divisor kept above 1e-3·k²ω², where a
        neglected harmonic of an undamped model would be resonant). Residuals at rounding level
        count as zero.
        """
        terms = self.terms
        x = self.basis @ c
        u = self.basis_tau @ c
        uu = self.basis @ (-self.k2 * c)
        r = w * w * uu + terms.damping(w * u) + self.restoring(x) - self.wave
        spectrum = np.abs(np.fft.rfft(r)) * (2.0 / self.n_samples)
        spectrum[spectrum <= 1e-13 * self.scale(c, w)] = 0.0
        step = 2 if self.symmetric else 1
        odd_top = self.symmetric and self.highest % 2 == 1
        first = self.highest + 2 if odd_top else self.highest + 1
        kappa = float(np.mean(self.stiffness(x)))
        gamma = float(np.mean(terms.damping_slope(w * u)))
        sizes = []
        for k in (first, first + step):
            if k < len(spectrum):
                inertia = k * k * w * w
                divisor = max(abs(complex(kappa - inertia, k * w * gamma)), 1e-3 * inertia)
                sizes.append(spectrum[k] / divisor)
        return max(sizes, default=0.0) / max(float(np.max(np.abs(x))), 1e-300)

    # -- the orbit -----------------------------------------------------------------------------
    def full_coefficients(self, c: FloatArray) -> FloatArray:
        """Rows (..., 2H + 1) ``[a0, a1, b1, ..., aH, bH]`` from kept coefficients (..., n_c)."""
        c = np.asarray(c, dtype=np.float64)
        out = np.zeros((*c.shape[:-1], 2 * self.highest + 1))
        for j, (k, kind) in enumerate(zip(self.orders.astype(int), self.kinds)):
            column = 0 if k == 0 else 2 * k - 1 + (kind == "b")
            out[..., column] = c[..., j]
        return out

    def linear_guess(self, w: float) -> FloatArray:
        """The linearised model's response at base frequency ω, as kept coefficients: the
        wave moment's harmonic p, at p·ω (zero without a wave moment).
        """
        stiffness = float(self.terms.restoring_slope(np.zeros(1))[0])
        damping = float(self.terms.damping_slope(np.zeros(1))[0])
        m, phase = self.terms.forcing_amplitude, self.terms.forcing_phase
        p = self.terms.forcing_harmonic
        wp = p * w
        # a little damping keeps the guess finite at an undamped resonance
        damping = max(damping, 1e-3 * math.sqrt(abs(stiffness)) if stiffness else 1e-3)
        response = (
            m
            * complex(math.cos(phase), math.sin(phase))
            / complex(stiffness - wp * wp, wp * damping)
        )
        c = np.zeros(self.size)
        at = [j for j, k in enumerate(self.orders) if k == p]
        if at:
            c[at[0]] = response.real
            if len(at) > 1:
                c[at[1]] = -response.imag
        return c


def orbit_extremes(full: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Max x and min x over the period of each row ``[a0, a1, b1, ..., aH, bH]``.

    Sampled on 16·(H + 1) points per period, then refined by Newton's method on x'(τ) = 0 from
    the best sample (converged to rounding in a few iterations: the samples are within
    π/(16·(H + 1)) of the extremum, well inside Newton's basin).
    """
    full = np.atleast_2d(full)
    highest = (full.shape[1] - 1) // 2
    k = np.arange(1, highest + 1, dtype=np.float64)
    a, b = full[:, 1::2], full[:, 2::2]
    n = 16 * (highest + 1)
    tau = 2.0 * np.pi * np.arange(n) / n
    cos, sin = np.cos(np.outer(tau, k)), np.sin(np.outer(tau, k))
    x = full[:, :1] + a @ cos.T + b @ sin.T  # (m, n)
    results = []
    for pick in (np.argmax, np.argmin):
        t = tau[pick(x, axis=1)]
        for _ in range(6):
            ckt, skt = np.cos(np.outer(t, k)), np.sin(np.outer(t, k))
            d1 = np.sum(k * (b * ckt - a * skt), axis=1)
            d2 = -np.sum(k * k * (a * ckt + b * skt), axis=1)
            safe = np.where(d2 != 0.0, d2, 1.0)
            step = np.where(d2 != 0.0, d1 / safe, 0.0)
            t = t - np.clip(step, -np.pi / n, np.pi / n)
        ckt, skt = np.cos(np.outer(t, k)), np.sin(np.outer(t, k))
        results.append(full[:, 0] + np.sum(a * ckt + b * skt, axis=1))
    return results[0], results[1]


def evaluate_orbit(full: FloatArray, tau: FloatArray) -> tuple[FloatArray, FloatArray]:
    """x(τ) and dx/dτ of one row ``[a0, a1, b1, ..., aH, bH]`` at the phases ``tau``."""
    highest = (len(full) - 1) // 2
    k = np.arange(1, highest + 1, dtype=np.float64)
    a, b = full[1::2], full[2::2]
    ckt, skt = np.cos(np.outer(tau, k)), np.sin(np.outer(tau, k))
    return full[0] + ckt @ a + skt @ b, ckt @ (k * b) - skt @ (k * a)
