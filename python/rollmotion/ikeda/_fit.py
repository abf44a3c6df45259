"""From the Ikeda damping to a roll model's damping: linear plus quadratic, by equal energy.

.. math::

    B_{eq}(\\varphi_a) = B_1 + \\frac{8}{3\\pi}\\,\\omega\\,\\varphi_a\\, B_2,\\qquad
    d_1 = \\frac{B_1}{I + A},\\quad d_2 = \\frac{B_2}{I + A},\\quad
    I + A = \\frac{\\rho g \\nabla\\, GM}{\\omega_n^2}

The moment B1·φ' + B2·|φ'|·φ' dissipates per cycle of φ = φa·cos ωt what B_eq·φ' does (the
equivalent linearisation of Bass and Haddara, as in Ikeda's method itself); B1 and B2 are the
least-squares fit of that line to the Ikeda B44 over the amplitudes computed. The Ikeda friction
and wave terms are independent of φa and the eddy term proportional to it, so without bilge
keels the line is exact; the bilge-keel regression is not linear in φa, and the fit's error says
by how much.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validation import finite_float
from ..errors import ConvergenceWarning, InvalidArgumentError, NegativeDampingWarning
from ..models import Damping
from ._simplified import IkedaDamping

__all__ = ["FittedDamping", "from_ikeda"]

#: Default largest relative deviation of the fitted line from the Ikeda B44 before a warning.
FIT_TOLERANCE = 0.05


@dataclass(frozen=True)
class FittedDamping(Damping):
    """A :class:`~rollmotion.Damping` fitted to an Ikeda estimate, with the fit's error.

    ``linear`` (1/s) and ``quadratic`` (1/rad) are B1/(I + A) and B2/(I + A), the coefficients
    of ``x'' + linear·x' + quadratic·|x'|·x' + ...`` (normalised by the roll inertia).

    Attributes
    ----------
    fit_error : float
        The largest relative deviation ``|B_eq - B44| / |B44|`` of B_eq = B1 + (8/3π)·ω·φa·B2
        from the Ikeda B44 over the amplitudes fitted (-), >= 0.
    inertia : float
        The roll inertia I + A (kg·m²) used to normalise.
    frequency : float
        The roll frequency ω (rad/s) of the equivalent linearisation.
    """

    fit_error: float = 0.0
    inertia: float = 1.0
    frequency: float = 1.0

    @property
    def b1(self) -> float:
        """B1 = linear·(I + A), the linear damping (N·m·s)."""
        return self.linear * self.inertia

    @property
    def b2(self) -> float:
        """B2 = quadratic·(I + A), the quadratic damping (N·m·s²)."""
        return self.quadratic * self.inertia

    def equivalent_b44(self, amplitude: Any) -> np.ndarray[Any, np.dtype[np.float64]]:
        """B_eq(φa) = B1 + (8/3π)·ω·φa·B2 (N·m·s) at roll amplitudes φa (rad).

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes φa (rad).

        Returns
        -------
        ndarray
            B_eq (N·m·s).
        """
        phi = np.asarray(amplitude, dtype=np.float64)
        return np.asarray(self.b1 + 8.0 / (3.0 * math.pi) * self.frequency * phi * self.b2)


def from_ikeda(
    result: IkedaDamping,
    *,
    inertia: float | None = None,
    natural_frequency: float | None = None,
    gm: float | None = None,
    displacement: float | None = None,
    tol: float = FIT_TOLERANCE,
) -> FittedDamping:
    """The linear and quadratic damping of a roll model, fitted to an Ikeda estimate.

    .. math::

        B_{44}(\\varphi_a) \\approx B_1 + \\frac{8}{3\\pi}\\omega\\varphi_a B_2,\\qquad
        d_1 = \\frac{B_1}{I + A},\\quad d_2 = \\frac{B_2}{I + A}

    by linear least squares over the amplitudes of ``result`` (all at its one frequency ω).

    Parameters
    ----------
    result : IkedaDamping
        From :func:`rollmotion.ikeda.simplified`, at one frequency and at least two amplitudes
        (the range over which the model should hold: the fit is a line through them).
    inertia : float, optional
        The roll inertia I + A (kg·m²), > 0. When not given, ``ρg∇GM/ωn²``.
    natural_frequency : float, optional
        ωn (rad/s) for the inertia; default: the frequency of ``result``.
    gm : float, optional
        Metacentric height (m) for the inertia; default: the ``gm`` given to ``simplified``.
    displacement : float, optional
        Displaced volume ∇ (m³) for the inertia; default: Cb·Lpp·B·d of ``result``.
    tol : float
        The fit error above which a ConvergenceWarning is issued (-), >= 0.

    Returns
    -------
    FittedDamping
        A :class:`~rollmotion.Damping` (``linear``, ``quadratic``) with ``fit_error``,
        ``inertia``, ``frequency``, ``b1`` (N·m·s) and ``b2`` (N·m·s²).

    Raises
    ------
    InvalidArgumentError
        ``result`` is not an IkedaDamping, holds more than one frequency or fewer than two
        amplitudes, ``tol`` is not finite and >= 0, or the inertia cannot be formed (no
        ``gm``, or a value that is not finite and > 0).

    Warns
    -----
    ConvergenceWarning
        When ``fit_error > tol``: the Ikeda B44 is not close to a line in φa over that range
        (``fit_error`` is relative to |B44|, so a negative B44 counts as a deviation too).
    NegativeDampingWarning
        When B1 or B2 < 0: the message gives the amplitudes (up to π/2) at which the line is
        negative and the model gains energy (an Ikeda estimate out of its range, most often).
    """
    if not isinstance(result, IkedaDamping):
        raise InvalidArgumentError(
            f"result = {result!r}: must be the IkedaDamping of rm.ikeda.simplified"
        )
    omega_all = result.natural_frequency.ravel()
    omega = float(omega_all[0])
    if np.any(np.abs(omega_all - omega) > 1e-12 * omega):
        raise InvalidArgumentError(
            f"result.natural_frequency = {omega_all.min():.6g} to {omega_all.max():.6g} rad/s: "
            "the fit needs one frequency (compute the Ikeda damping at one natural frequency)"
        )
    shape = result.total.shape
    phi = np.broadcast_to(result.amplitude, shape).ravel()
    b44 = result.b44.ravel()
    if np.unique(phi).size < 2:
        raise InvalidArgumentError(
            f"result.amplitude = {phi[0]:.6g} rad: the fit of B1 and B2 needs at least two "
            "amplitudes (the range over which the model should hold)"
        )
    tol = finite_float("tol", tol)
    if tol < 0.0:
        raise InvalidArgumentError(f"tol = {tol}: must be >= 0 (a relative deviation)")
    design = np.column_stack([np.ones_like(phi), 8.0 / (3.0 * math.pi) * omega * phi])
    (b1, b2), *_ = np.linalg.lstsq(design, b44, rcond=None)
    # relative to |B44|: a negative B44 (an Ikeda regression out of its range) must not make
    # the error negative, and so silent
    fit_error = float(np.max(np.abs(design @ np.array([b1, b2]) - b44) / np.abs(b44)))
    if fit_error > tol:
        warnings.warn(
            f"the line B1 + (8/3pi) w phi_a B2 deviates from the Ikeda B44 by up to "
            f"{100 * fit_error:.3g} % over phi_a = {phi.min():.4g} to {phi.max():.4g} rad "
            f"(tol = {100 * tol:.3g} %): narrow the amplitude range",
            ConvergenceWarning,
            stacklevel=3,
        )
    if b1 < 0.0 or b2 < 0.0:
        _warn_negative(float(b1), float(b2), omega, phi)
    total_inertia = _inertia(result, inertia, natural_frequency, gm, displacement, omega)
    return FittedDamping(
        linear=float(b1) / total_inertia,
        quadratic=float(b2) / total_inertia,
        fit_error=fit_error,
        inertia=total_inertia,
        frequency=omega,
    )


def _warn_negative(b1: float, b2: float, omega: float, phi: np.ndarray[Any, Any]) -> None:
    """The NegativeDampingWarning of a fitted B1 or B2 < 0, with the amplitudes (up to π/2)
    where the line B_eq = B1 + (8/3π)·ω·φa·B2 is negative: there the model gains energy.
    """
    slope = 8.0 / (3.0 * math.pi) * omega * b2
    root = -b1 / slope if slope != 0.0 else math.inf
    if b1 < 0.0 and (b2 <= 0.0 or root >= 0.5 * math.pi):
        where = "at every amplitude"
    elif b1 < 0.0:
        where = f"for amplitudes below {root:.3g} rad ({math.degrees(root):.3g} deg)"
    elif root < 0.5 * math.pi:
        where = f"for amplitudes above {root:.3g} rad ({math.degrees(root):.3g} deg)"
    else:
        where = "beyond π/2 only"
    warnings.warn(
        f"from_ikeda: negative damping coefficient (B1 = {b1:.4g} N m s, B2 = {b2:.4g} N m s^2, "
        f"fitted over phi_a = {phi.min():.4g} to {phi.max():.4g} rad): the equivalent damping "
        f"B1 + (8/3pi) w phi_a B2 is negative {where}, where the model gains energy; check the "
        "Ikeda estimate's RangeWarnings (result.out_of_range)",
        NegativeDampingWarning,
        stacklevel=4,
    )


def _inertia(
    result: IkedaDamping,
    inertia: float | None,
    natural_frequency: float | None,
    gm: float | None,
    displacement: float | None,
    omega: float,
) -> float:
    if inertia is not None:
        return _positive("inertia", inertia)
    gm = result.gm if gm is None else gm
    if gm is None:
        raise InvalidArgumentError(
            "gm = None: the roll inertia (I + A) = rho g V GM / wn^2 needs the metacentric "
            "height; pass gm=... (m), or inertia=... (kg m^2)"
        )
    omega_n = (
        omega if natural_frequency is None else _positive("natural_frequency", natural_frequency)
    )
    volume = (
        result.displacement if displacement is None else _positive("displacement", displacement)
    )
    return result.rho * result.g * volume * _positive("gm", gm) / omega_n**2


def _positive(name: str, value: Any) -> float:
    number = finite_float(name, value)
    if number <= 0.0:
        raise InvalidArgumentError(f"{name} = {number}: must be > 0")
    return number
