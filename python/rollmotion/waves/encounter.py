"""The frequency of encounter of a ship with regular deep-water waves.

.. math::

    \\omega_e = \\left|\\omega - \\frac{\\omega^2 U \\cos\\beta}{g}\\right|

β is the heading of the waves relative to the ship: 180° head seas (the ship meets the waves,
ωe > ω), 90° beam seas (ωe = ω), 0° following seas (the waves overtake the ship, ωe < ω); the
convention of ITTC and of the IMO's second-generation intact stability criteria.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import first_bad, flag, float_array, index_text, real_number, shown
from ..errors import InvalidArgumentError
from .excitation import GRAVITY

__all__ = ["encounter_frequency"]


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
    along = u * np.cos(np.radians(beta))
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
