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

from .._validation import finite_float, first_bad, float_array, index_text, shown
from ..errors import InvalidArgumentError
from .spectra import Spectrum, variance_overflow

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

    Raises
    ------
    InvalidArgumentError
        What :class:`Spectrum` refuses, or a ``wave`` that is not a Spectrum (or None).
    """

    quantity: str = "roll moment"
    unit: str = MOMENT_UNIT
    wave: Spectrum | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.wave is not None and not isinstance(self.wave, Spectrum):
            raise InvalidArgumentError(
                f"wave = {shown(self.wave)}: must be the rollmotion.waves.Spectrum of the waves "
                "(or None)"
            )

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
    array = values(w) if callable(values) else values
    try:
        kind = np.asarray(array).dtype.kind
    except (TypeError, ValueError, OverflowError):  # ragged lists, a value beyond int64
        kind = "O"
    if kind == "c":
        array = np.asarray(array).astype(np.complex128)
    elif kind == "O" and _has_complex(array):
        # Python numbers, complex ones among them: as complex (float_array names the element
        # that is not a number, or is beyond a float)
        try:
            with np.errstate(over="ignore", invalid="ignore"):
                array = np.asarray(array, dtype=np.complex128)
        except (TypeError, ValueError, OverflowError):
            array = float_array(name, array, ndim=None, finite=False)
    elif kind == "O":
        array = float_array(name, array, ndim=None, finite=False)
    elif kind in "iuf":
        # in double precision: |M|² of an int64 wraps (2**32 squared is 0), a float32 rounds
        array = float_array(name, array, ndim=None, finite=False)
    else:
        raise InvalidArgumentError(
            f"{name}: must be numbers (real or complex), got {shown(np.asarray(array).dtype)}"
        )
    array = np.broadcast_to(array, w.shape) if array.ndim == 0 else array
    if array.shape != w.shape:
        raise InvalidArgumentError(
            f"{name} has shape {array.shape}: must have one value per frequency ({len(w)})"
        )
    index = first_bad(~np.isfinite(array))
    if index is not None:
        raise InvalidArgumentError(
            f"{name}{index_text(index)} = {shown(array[index])}: must be finite"
        )
    return array


def _has_complex(values: Any) -> bool:
    """Whether an object array (or what numpy reads as one) holds a complex number."""
    try:
        items = np.asarray(values, dtype=object)
    except (TypeError, ValueError):
        return False
    return any(isinstance(v, (complex, np.complexfloating)) for v in items.flat)


def _wave_spectrum(spectrum: Any) -> None:
    """Refuses what is not a wave elevation spectrum S(ω): not a Spectrum, or one of the
    package's moment (an :class:`Excitation`) or roll spectra (quantity "roll ..."), whose
    (k0·r·ω²/g)²-weighted density would be a moment spectrum of other units and size.
    """
    if not isinstance(spectrum, Spectrum):
        raise InvalidArgumentError(f"spectrum = {spectrum!r}: must be a rollmotion.waves.Spectrum")
    if isinstance(spectrum, Excitation) or spectrum.quantity.startswith("roll"):
        raise InvalidArgumentError(
            f"spectrum = {spectrum!r}: a spectrum of the {spectrum.quantity} "
            f"({spectrum.unit}), not of the wave elevation (m²·s/rad): give the waves' S(ω) "
            "(rm.waves.jonswap, pierson_moskowitz or Spectrum.from_arrays)"
        )


def _moment_density(what: str, m: NDArray[Any], spectrum: Spectrum) -> FloatArray:
    """S_F = |M|²·S, or an error starting with ``what`` where it overflows a float."""
    w = spectrum.frequency
    with np.errstate(over="ignore", under="ignore"):
        density = np.asarray(np.abs(m) ** 2 * spectrum.density, dtype=np.float64)
    index = first_bad(~np.isfinite(density))
    if index is not None:
        raise InvalidArgumentError(
            f"{what}: the moment spectrum |M|²·S overflows a float at ω = {shown(w[index])} rad/s"
        )
    variance_overflow(what, w, density)
    return density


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
        Not a Spectrum, or the spectrum of a moment (an :class:`Excitation`) or of the roll
        (quantity "roll ...") instead of the waves, a moment of the wrong shape, not numbers
        or not finite, or one whose spectrum |M|²·S overflows a float.
    """
    _wave_spectrum(spectrum)
    w = spectrum.frequency
    m = _on_grid("moment", moment, w)
    density = _moment_density("moment", m, spectrum)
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
        r or g not finite and > 0, k0 <= 0, not a Spectrum or a model, the spectrum of a
        moment (an :class:`Excitation`) or of the roll instead of the waves, or r and g that
        make the moment or its spectrum overflow a float.
    """
    _wave_spectrum(spectrum)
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
    what = f"effective_slope = {shown(r)}, gravity = {shown(g)} (k0 = {shown(k0)} 1/s²)"
    with np.errstate(over="ignore", under="ignore"):
        moment = k0 * r * w**2 / g
    index = first_bad(~np.isfinite(moment))
    if index is not None:
        raise InvalidArgumentError(
            f"{what}: the moment per metre k0·r·ω²/g overflows a float at ω = "
            f"{shown(w[index])} rad/s"
        )
    density = _moment_density(what, moment, spectrum)
    params = {**spectrum.parameters, "k0": k0, "effective_slope": r}
    return Excitation(w, density, wave=spectrum, parameters=params)
