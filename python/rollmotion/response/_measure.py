"""The steady amplitude of kept RK4 states over the last periods, and whether it is steady."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

__all__ = ["Steady", "hermite_extremes", "measure_steady"]

FloatArray = NDArray[np.float64]
_MULTIPLES = (1, 2, 3)


@dataclass(frozen=True)
class Steady:
    """Per run: extremes over the measured periods, the period multiple, the final state, and
    whether it capsized or left a GZ table's range (``out_of_range``; not a capsize).
    """

    amplitude: FloatArray
    x_max: FloatArray
    x_min: FloatArray
    period_multiple: NDArray[np.int64]
    capsized: NDArray[np.bool_]
    x_end: FloatArray
    v_end: FloatArray
    out_of_range: NDArray[np.bool_]

    def with_velocity_scale(self, factor: FloatArray) -> Steady:
        """The same with v_end multiplied by ``factor`` (from τ = W·t back to t)."""
        return replace(self, v_end=self.v_end * factor)


def _hermite_max(p0: FloatArray, p1: FloatArray, m0: FloatArray, m1: FloatArray) -> FloatArray:
    """Max over s in [0, 1] of the cubic Hermite interpolant with values p and slopes m (per
    unit s): the ends and the roots of its derivative A·s² + B·s + C.
    """
    a = 6 * p0 + 3 * m0 - 6 * p1 + 3 * m1
    b = -6 * p0 - 4 * m0 + 6 * p1 - 2 * m1
    c = m0
    disc = np.maximum(b * b - 4 * a * c, 0.0)
    root = np.sqrt(disc)
    safe_a = np.where(np.abs(a) > 1e-300, a, 1.0)
    linear = np.where(np.abs(b) > 1e-300, -c / np.where(b != 0, b, 1.0), 0.0)
    candidates = [np.zeros_like(p0), np.ones_like(p0)]
    for sign in (-1.0, 1.0):
        s = np.where(np.abs(a) > 1e-300, (-b + sign * root) / (2 * safe_a), linear)
        candidates.append(np.clip(s, 0.0, 1.0))
    best = np.full_like(p0, -np.inf)
    for s in candidates:
        s2, s3 = s * s, s * s * s
        value = ((2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1
                 + (s3 - s2) * m1)  # fmt: skip
        best = np.maximum(best, value)
    return best


def hermite_extremes(x: FloatArray, v: FloatArray, h: float) -> tuple[FloatArray, FloatArray]:
    """The largest and smallest x of each row of samples (step h, slopes v = dx/dt), refined
    between samples by cubic Hermite interpolation on every step where the slope changes sign (the
    local extremes, one or two a period: error O(h⁴) against the smooth trajectory, where the
    plain sample maximum has O(h²)).
    """
    out = []
    for sign in (1.0, -1.0):
        y, dy = sign * x, sign * v * h
        best = np.max(y, axis=1)
        rows, cols = np.nonzero((dy[:, :-1] >= 0.0) & (dy[:, 1:] <= 0.0))
        if len(rows):
            peaks = _hermite_max(y[rows, cols], y[rows, cols + 1], dy[rows, cols],
                                 dy[rows, cols + 1])  # fmt: skip
            np.maximum.at(best, rows, peaks)
        out.append(sign * best)
    return out[0], out[1]


def measure_steady(
    x: FloatArray,
    v: FloatArray,
    h: float,
    steps_per_period: int,
    rtol: float,
    capsized: NDArray[np.bool_],
    x_end: FloatArray,
    v_end: FloatArray,
    out_of_range: NDArray[np.bool_] | None = None,
) -> Steady:
    """Extremes of the kept states (n, P·m + 1) and the smallest k <= 3 (k <= P) for which the
    final state returns within ``rtol`` after k periods: |Δx| <= rtol·A and |Δv| <= rtol·V, A and
    V the largest |x| and |v| measured. ``out_of_range``: the lanes that left a GZ table's
    range (reported as such, not as capsized).
    """
    n = len(x)
    beyond = np.zeros(n, dtype=bool) if out_of_range is None else np.asarray(out_of_range, bool)
    # a lane that stopped holds NaN after its stop and is reported as such below; the others
    # are finite (a capsize angle or an overflow stops a lane before its states grow unbounded)
    usable = np.all(np.isfinite(x), axis=1) & np.all(np.isfinite(v), axis=1)
    failed = np.asarray(capsized, dtype=bool) | beyond | ~usable
    capsized = failed & ~beyond
    filled_x = np.where(usable[:, None], x, 0.0)
    filled_v = np.where(usable[:, None], v, 0.0)
    x_max, x_min = hermite_extremes(filled_x, filled_v, h)
    amplitude = np.maximum(np.abs(x_max), np.abs(x_min))
    velocity = np.max(np.abs(filled_v), axis=1)
    periods = (x.shape[1] - 1) // steps_per_period
    multiple = np.zeros(n, dtype=np.int64)
    end = x.shape[1] - 1
    for k in reversed([k for k in _MULTIPLES if k <= periods]):
        back = end - k * steps_per_period
        dx = np.abs(filled_x[:, end] - filled_x[:, back]) <= rtol * np.maximum(amplitude, 1e-300)
        dv = np.abs(filled_v[:, end] - filled_v[:, back]) <= rtol * np.maximum(velocity, 1e-300)
        multiple = np.where(dx & dv, k, multiple)
    nan = np.full(n, np.nan)
    return Steady(
        amplitude=np.where(failed, nan, amplitude),
        x_max=np.where(failed, nan, x_max),
        x_min=np.where(failed, nan, x_min),
        period_multiple=np.where(failed, 0, multiple),
        capsized=capsized,
        x_end=np.asarray(x_end, dtype=np.float64),
        v_end=np.asarray(v_end, dtype=np.float64),
        out_of_range=beyond,
    )
