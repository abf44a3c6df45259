"""The roll excitation of a seaway: the spectrum S_F(ω) of the wave moment F(t).

.. math::

    S_F(\\omega) = |M(\\omega)|^2\\, S(\\omega)

M(ω) the moment per unit wave amplitude (in the model's units: the moment divided by the roll
inertia, 1/s² per metre) and S(ω) the wave spectrum. For the classical beam sea on one degree
of freedom (:func:`beam_sea`) M(ω) = k0·r·ω²/g: the wave slope α = k·ζ of a deep-water wave
(k = ω²/g) times the effective wave-slope coefficient r, times the restoring stiffness k0.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import finite_float
from ..errors import InvalidArgumentError
from .spectra import Spectrum

__all__ = ["GRAVITY", "Excitation", "beam_sea", "excitation", "restoring_stiffness"]

#: Standard gravity (m/s²), as in DNV-RP-C205 and ISO 80000-3.
GRAVITY = 9.80665
#: The unit of S_F(ω) for the normalised model: (rad/s²)² per rad/s.
MOMENT_UNIT = "rad²·s⁻³"

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Excitation(Spectrum):
    """The spectrum of the roll moment F(t) (per unit roll inertia), on the wave's grid.

    ``frequency`` in rad/s, ``density`` S_F(ω) in (rad/s²)²·s/rad; ``wave`` is the wave
    spectrum it comes from. The moments, :meth:`plot`, ``to_csv`` are those of a
    :class:`Spectrum`; ``variance`` (m0) is the variance of F(t).

    Attributes
    ----------
    wave : Spectrum or None
        The wave spectrum (m²·s/rad) the moment comes from.
    """

    quantity: str = "roll moment"
    unit: str = MOMENT_UNIT
    wave: Spectrum | None = None

    @property
    def variance(self) -> float:
        """Var F = ∫S_F(ω)dω ((rad/s²)²)."""
        return self.m0

    def __repr__(self) -> str:
        return (
            f"Excitation({len(self)} points over {self.frequency[0]:.4g}.."
            f"{self.frequency[-1]:.4g} rad/s, std {self.std:.4g} rad/s², "
            f"peak {self.peak_frequency:.4g} rad/s)"
        )


def restoring_stiffness(model: Any) -> float:
    """k0 = R0'(0), the slope of the model's restoring moment at upright (1/s²).

    Parameters
    ----------
    model : RollModel
        The ship.

    Returns
    -------
    float
        k0 (1/s²): c1 for a polynomial restoring moment.

    Raises
    ------
    InvalidArgumentError
        A model without a restoring moment whose slope at 0 is known.
    """
    restoring = getattr(model, "restoring", None)
    for name in ("stiffness", "c1"):
        value = getattr(restoring, name, None)
        if callable(value):  # Restoring.stiffness(x) and GzRestoring.stiffness(x): R'(x)
            value = value(0.0)
        if value is not None:
            return float(value)
    raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")


def _on_grid(name: str, values: Any, w: FloatArray) -> NDArray[Any]:
    array = np.asarray(values(w) if callable(values) else values)
    if array.dtype.kind not in "iufc":
        raise InvalidArgumentError(f"{name}: must be numbers (real or complex), got {array.dtype}")
    # in double precision: |M|² of an int64 wraps (2**32 squared is 0), a float32 rounds
    array = array.astype(np.complex128 if array.dtype.kind == "c" else np.float64)
    array = np.broadcast_to(array, w.shape) if array.ndim == 0 else array
    if array.shape != w.shape:
        raise InvalidArgumentError(
            f"{name} has shape {array.shape}: must have one value per frequency ({len(w)})"
        )
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        i = int(bad[0])
        raise InvalidArgumentError(f"{name}[{i}] = {array[i]}: must be finite")
    return array


def excitation(
    spectrum: Spectrum,
    moment: ArrayLike | Callable[[FloatArray], ArrayLike],
) -> Excitation:
    """The moment spectrum S_F(ω) = |M(ω)|²·S(ω) of a moment given per unit wave amplitude.

    Parameters
    ----------
    spectrum : Spectrum
        The wave spectrum S(ω) (m²·s/rad).
    moment : array_like or callable
        M(ω), the roll moment per unit roll inertia per metre of wave amplitude (1/s² per m),
        real or complex (only |M| counts), at ``spectrum.frequency``; or a function of ω
        (rad/s, an array) that returns it, e.g. from a seakeeping code's roll moment RAO
        divided by (I + A).

    Returns
    -------
    Excitation
        On the wave spectrum's grid, with moments of that grid alone: the ω⁻⁵ tail beyond it
        that the moments of a :func:`jonswap` or :func:`pierson_moskowitz` add is not part of
        S_F, nor of the realisations drawn from it.

    Raises
    ------
    InvalidArgumentError
        Not a Spectrum, or a moment of the wrong shape or not finite.
    """
    if not isinstance(spectrum, Spectrum):
        raise InvalidArgumentError(f"spectrum = {spectrum!r}: must be a rollmotion.waves.Spectrum")
    w = spectrum.frequency
    m = _on_grid("moment", moment, w)
    density = np.abs(m) ** 2 * spectrum.density
    return Excitation(w, density, wave=spectrum, parameters=dict(spectrum.parameters))


def beam_sea(
    spectrum: Spectrum, model: Any, *, effective_slope: float = 1.0, gravity: float = GRAVITY
) -> Excitation:
    """The classical beam-sea roll moment F(t) = k0·r·α(t) of one degree of freedom.

    .. math:: S_F(\\omega) = \\left(k_0\\, r\\, \\frac{\\omega^2}{g}\\right)^2 S(\\omega)

    α(t) the slope of the deep-water wave surface (slope amplitude k·ζ, k = ω²/g), r the
    effective wave-slope coefficient, k0 = R0'(0) the model's restoring stiffness (c1 for a
    polynomial, ωn² for a GZ curve). The slope spectrum falls only as 1/ω at high frequency,
    so Var F grows with the grid's upper end; the roll, filtered by the ship, does not. S_F is
    on the wave spectrum's grid (see :func:`excitation`).

    Parameters
    ----------
    spectrum : Spectrum
        The wave spectrum (m²·s/rad).
    model : RollModel
        The ship; only k0 is used.
    effective_slope : float
        r, finite and > 0 (1: the ship follows the full wave slope; about 0.6 to 1 for ships,
        smaller for beamy ones and short waves).
    gravity : float
        g (m/s²), 9.80665 by default.

    Returns
    -------
    Excitation

    Raises
    ------
    InvalidArgumentError
        r or g not finite and > 0, k0 <= 0, not a Spectrum or a model.
    """
    if not isinstance(spectrum, Spectrum):
        raise InvalidArgumentError(f"spectrum = {spectrum!r}: must be a rollmotion.waves.Spectrum")
    r = finite_float("effective_slope", effective_slope)
    if r <= 0:
        raise InvalidArgumentError(f"effective_slope = {r}: must be > 0")
    g = finite_float("gravity", gravity)
    if g <= 0:
        raise InvalidArgumentError(f"gravity = {g}: must be > 0 (m/s²)")
    k0 = restoring_stiffness(model)
    if not (math.isfinite(k0) and k0 > 0):
        raise InvalidArgumentError(f"restoring c1 = {k0}: the beam-sea moment needs k0 > 0")
    w = spectrum.frequency
    out = excitation(spectrum, k0 * r * w**2 / g)
    params = {**spectrum.parameters, "k0": k0, "effective_slope": r}
    object.__setattr__(out, "parameters", params)
    return out
