"""Floquet stability of periodic orbits, from the Rust core's monodromy matrices."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .. import _rollcore
from ..models import RollModel

__all__ = ["DEFAULT_STEPS", "multipliers"]

#: RK4 steps per period of the variational equation (error of the multipliers about 1e-10).
DEFAULT_STEPS: int = _rollcore.FLOQUET_DEFAULT_STEPS
#: The most a slow orbit multiplies the steps by.
MAX_FACTOR = 16


def multipliers(
    model: RollModel,
    frequency: NDArray[np.float64],
    coefficients: NDArray[np.float64],
    steps: int = DEFAULT_STEPS,
    stiffest: NDArray[np.float64] | None = None,
    parametric: tuple[float, float, float] | None = None,
) -> tuple[NDArray[np.complex128], NDArray[np.float64]]:
    """The two Floquet multipliers of each orbit, largest modulus first, and their error bound.

    ``coefficients`` are rows ``[a0, a1, b1, ..., aH, bH]`` of x(τ), τ = ω·t, ω = ``frequency``.
    ``steps`` RK4 steps per period serve an orbit as slow as its own oscillation, ω >= √R';
    with ``stiffest`` (√ of the largest R'(x) along each orbit, rad/s) a slower orbit takes
    ``steps·ceil(√R'/ω)``, so that the steps per natural period, which set RK4's error, stay.
    ``parametric = (a, q, pe)`` multiplies the restoring by 1 + a·cos(q·ω·t + pe) (the Mathieu
    form, q = We/ω). The error bound is Richardson's estimate of the monodromy matrix's error,
    which bounds the multipliers' error where they are simple (away from a double multiplier).
    A monodromy matrix that is not finite (an orbit past a GZ table's last angle, where R' is
    NaN, or RK4 unstable on an orbit far slower than its natural frequency) gives NaN
    multipliers and an infinite error bound: such an orbit is never counted stable.
    """
    frequency = np.ascontiguousarray(frequency, dtype=np.float64)
    coefficients = np.ascontiguousarray(coefficients, dtype=np.float64)
    n = len(frequency)
    values = np.zeros((n, 2), dtype=np.complex128)
    errors = np.zeros(n)
    if n == 0:
        return values, errors
    factor = np.ones(n, dtype=np.int64)
    if stiffest is not None:
        # at most 16 times the steps: an orbit far slower than its natural frequency is left to
        # its error estimate
        ratio = np.minimum(np.asarray(stiffest) / frequency, float(MAX_FACTOR))
        factor = np.maximum(1, np.ceil(ratio - 1e-9)).astype(np.int64)
    for f in np.unique(factor):
        pick = np.flatnonzero(factor == f)
        matrices, error = _rollcore.monodromy(model._core, np.ascontiguousarray(frequency[pick]),
                                              np.ascontiguousarray(coefficients[pick]),
                                              steps=int(steps * f),
                                              parametric=parametric)  # fmt: skip
        matrices = np.asarray(matrices)
        finite = np.all(np.isfinite(matrices), axis=(1, 2))
        got = np.full((len(pick), 2), np.nan, dtype=np.complex128)
        if finite.any():
            got[finite] = np.linalg.eigvals(matrices[finite])
        values[pick] = got
        errors[pick] = np.where(finite, error, np.inf)
    # NaN moduli sort last: a finite multiplier, if any, stays first
    order = np.argsort(-np.abs(values), axis=1)
    return np.take_along_axis(values, order, axis=1), errors
