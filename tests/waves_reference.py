"""An independent numpy implementation of rm.waves' realisations (Philox4x64-10 on 32-bit
halves, the inverse of the piecewise-quadratic cumulative energy), vectorised over
trajectories: the reference the core's components are checked against, and the numpy baseline
of benchmarks/bench_seaway.py."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

SEAWAY_KEY = 0x7365617761790001
FloatArray = NDArray[np.float64]


_M32 = np.uint64(0xFFFFFFFF)
_PHILOX_M = (np.uint64(0xD2E7470EE14C6C93), np.uint64(0xCA5A826395121157))
_PHILOX_W = (np.uint64(0x9E3779B97F4A7C15), np.uint64(0xBB67AE8584CAA73B))


def _mulhilo(a: NDArray[np.uint64], b: np.uint64) -> tuple[NDArray[np.uint64], NDArray[np.uint64]]:
    """The high and low words of the 128-bit products a·b, from 32-bit halves."""
    s32 = np.uint64(32)
    a0, a1 = a & _M32, a >> s32
    b0, b1 = b & _M32, b >> s32
    p00, p01, p10, p11 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p00 >> s32) + (p01 & _M32) + (p10 & _M32)
    hi = p11 + (p01 >> s32) + (p10 >> s32) + (mid >> s32)
    return hi, a * b


def philox_words(seed: int, index: ArrayLike, n: int) -> NDArray[np.uint64]:
    """Philox4x64-10 at key (seed, SEAWAY_KEY) and counters (k + 1, j, 0, 0) for k < n and every
    j of ``index``: an array (len(index), n, 4) of 64-bit words.
    """
    j = np.asarray(index, dtype=np.uint64).reshape(-1, 1)
    shape = (len(j), n)
    c0 = np.broadcast_to(np.arange(1, n + 1, dtype=np.uint64), shape).copy()
    c1 = np.broadcast_to(j, shape).copy()
    c2 = np.zeros(shape, np.uint64)
    c3 = np.zeros(shape, np.uint64)
    k0, k1 = np.uint64(seed), np.uint64(SEAWAY_KEY)
    with np.errstate(over="ignore"):
        for _ in range(10):
            hi0, lo0 = _mulhilo(c0, _PHILOX_M[0])
            hi1, lo1 = _mulhilo(c2, _PHILOX_M[1])
            c0, c1, c2, c3 = hi1 ^ c1 ^ k0, lo1, hi0 ^ c3 ^ k1, lo0
            k0, k1 = k0 + _PHILOX_W[0], k1 + _PHILOX_W[1]
    return np.stack([c0, c1, c2, c3], axis=-1)


def philox_uniforms(seed: int, index: ArrayLike, n: int) -> FloatArray:
    """The uniforms of trajectories ``index`` (an integer or an array of them): an array
    (len(index), n, 3), row k for component k: frequency, phase, amplitude, each (w >> 11)·2⁻⁵³.
    """
    words = philox_words(seed, index, n)[..., :3]
    return np.asarray((words >> np.uint64(11)).astype(np.float64) * 2.0**-53)


def _cumulative(excitation) -> FloatArray:
    """C at the grid points, summed in grid order (as the core does)."""
    w, s = excitation.frequency, excitation.density
    return np.concatenate(([0.0], np.cumsum(0.5 * (s[:-1] + s[1:]) * np.diff(w))))


def _inverse_cdf(excitation, q: FloatArray) -> FloatArray:
    """ω with C(ω) = q, C the cumulative energy of the piecewise-linear S_F (0 <= q < m0)."""
    w, s = excitation.frequency, excitation.density
    dw = np.diff(w)
    cumulative = _cumulative(excitation)
    i = np.clip(np.searchsorted(cumulative, q, side="right") - 1, 0, len(dw) - 1)
    r = np.maximum(q - cumulative[i], 0.0)
    # within cell i: s_i·x + (s_i+1 - s_i)·x²/(2Δ) = r, the root of a·x² + b·x - r in its
    # cancellation-free form 2r / (b + √(b² + 4ar))
    a = (s[i + 1] - s[i]) / (2.0 * dw[i])
    b = s[i]
    root = np.sqrt(np.maximum(b * b + 4.0 * a * r, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(b + root > 0, 2.0 * r / (b + root), 0.0)
    return np.asarray(w[i] + np.clip(x, 0.0, dw[i]))


def components_of(
    excitation, seed: int, index: ArrayLike, n: int, amplitudes: str = "equal"
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(amplitude, frequency, phase), each (len(index), n), of the trajectories ``index``;
    arguments already checked.
    """
    m0 = _cumulative(excitation)[-1]
    u = philox_uniforms(seed, index, n)
    k = np.arange(n, dtype=np.float64)
    frequency = _inverse_cdf(excitation, m0 * ((k + u[..., 0]) / n))
    phase = 2.0 * math.pi * u[..., 1]
    mean_square = 2.0 * m0 / n
    if amplitudes == "equal":
        amplitude = np.full(frequency.shape, math.sqrt(mean_square))
    else:
        amplitude = np.sqrt(-mean_square * np.log1p(-u[..., 2]))
    return amplitude, frequency, phase


def wave_grid_energy(
    w: FloatArray, density: FloatArray, split: int, extra: ArrayLike = ()
) -> tuple[FloatArray, FloatArray]:
    """(ω, S(ω)·dω) of 5-point Gauss–Legendre on every interval of the grid ``w`` split evenly
    in ``split`` (and at the points ``extra``), S linear on ``w``: the reference quadrature over
    the wave frequency of the tests of seas met under way."""
    fine = np.interp(np.arange((len(w) - 1) * split + 1) / split, np.arange(len(w)), w)
    fine = np.union1d(fine, np.asarray(extra, dtype=float))
    x, weights = np.polynomial.legendre.leggauss(5)
    mid, half = 0.5 * (fine[1:] + fine[:-1]), 0.5 * np.diff(fine)
    omega = (mid[:, None] + half[:, None] * x).ravel()
    return omega, (half[:, None] * weights).ravel() * np.interp(omega, w, density)
