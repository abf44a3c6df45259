"""Where parametric roll begins: the branch points of the upright state, and the switch onto the
branch of rolling responses that leaves each.

Without a wave moment, x = 0 solves the balance at every frequency. Its Jacobian ∂g/∂c at c = 0
is that of the linear Mathieu equation's Hill determinant; where it turns singular (a sign
change of its determinant over the frequency range, refined by Brent's method) the upright
state loses or regains stability: the edges of the instability tongue, where a branch of
periodic rolling at half the encounter frequency bifurcates (a pitchfork: x and its copy one
encounter period later, -x, are the same motion). The branch leaves along the null vector φ of
∂g/∂c, so the arclength corrector started from (0, ω_b) along (φ, 0) lands on it, never on the
upright branch, which that hyperplane does not cross (Allgower and Georg 2003, ch. 8; Nayfeh and
Mook, *Nonlinear Oscillations*, 1979, §5.7).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ._balance import Balance

__all__ = ["MAX_SCAN", "branch_points", "null_vector", "principal_tongue", "scan_grid"]

FloatArray = NDArray[np.float64]
#: Scan points per relative half-width of the principal tongue (in ln ω).
_PER_HALF_WIDTH = 4
#: The coarsest and finest spacing of the scan in ln ω.
_COARSEST, _FINEST = 0.05, 1e-4
#: The fewest frequencies scanned (the old linear scan's count: no narrow range scanned coarser).
_FEWEST = 401
#: The most frequencies scanned (the cap for a tiny variation over a wide range).
MAX_SCAN = 20000
#: The most matrix entries evaluated at once by the batched determinants.
_CHUNK_ENTRIES = 1 << 21


def _hill(balance: Balance, w: float) -> float:
    """sign(det J)·|det J|^(1/n) of ∂g/∂c at c = 0: continuous in ω, zero where J is singular,
    and free of the overflow of det itself at many harmonics.
    """
    _, jac, _ = balance.residual(np.zeros(balance.size), w)
    sign, logdet = np.linalg.slogdet(jac)
    return float(sign * np.exp(logdet / balance.size)) if sign != 0 else 0.0


def _linear_jacobian(balance: Balance) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(A, B, K) with ∂g/∂c at c = 0 equal to A + ω·B - ω²·diag(K): the stiffness R'(0, τ)
    and the damping slope D'(0) projected on the basis, and the harmonics' squares.
    """
    zeros = np.zeros(balance.n_samples)
    stiffness = balance.stiffness(zeros)
    damping = balance.terms.damping_slope(zeros)
    a = balance.projection @ (stiffness[:, None] * balance.basis)
    b = balance.projection @ (damping[:, None] * balance.basis_tau)
    return a, b, balance.k2


def _hill_on(balance: Balance, grid: FloatArray) -> FloatArray:
    """``_hill`` at every base frequency of ``grid`` (batched, in chunks of bounded memory)."""
    a, b, k2 = _linear_jacobian(balance)
    n = balance.size
    chunk = max(1, _CHUNK_ENTRIES // (n * n))
    values = np.empty(len(grid))
    for start in range(0, len(grid), chunk):
        w = grid[start : start + chunk, None, None]
        jac = a + w * b
        jac[:, np.arange(n), np.arange(n)] -= w[:, :, 0] ** 2 * k2
        sign, logdet = np.linalg.slogdet(jac)
        values[start : start + chunk] = sign * np.exp(logdet / n)
    return values


def principal_tongue(balance: Balance) -> tuple[float, float] | None:
    """(ω_c, δ): the base frequency at the centre of the principal tongue (We = 2·ω0, ω0² =
    R0'(0)) and its relative half-width in ln ω, δ ≈ √((h/4)² - ζ²) for the relative stiffness
    variation h = a·R1'(0) / R0'(0) and the damping ratio ζ = D'(0) / (2·ω0) (first-order
    Mathieu, Nayfeh and Mook 1979 §5.7), kept >= h/16 (a tongue closing under damping is
    found from its centre); None without a parametric term or where R0'(0) <= 0.
    """
    par = balance.terms.parametric
    zero = np.zeros(1)
    r0 = float(balance.terms.restoring_slope(zero)[0])
    if par is None or not r0 > 0.0:
        return None
    r1 = r0 if par.restoring_slope is None else float(par.restoring_slope(zero)[0])
    h = abs(par.amplitude * r1 / r0)
    zeta = float(balance.terms.damping_slope(zero)[0]) / (2.0 * math.sqrt(r0))
    half = math.sqrt(max((h / 4.0) ** 2 - zeta**2, 0.0))
    return 2.0 * math.sqrt(r0) / par.harmonic, max(half, h / 16.0)


def scan_grid(balance: Balance, lo: float, hi: float) -> FloatArray:
    """The base frequencies scanned over [lo, hi]: geometric, at a spacing in ln ω of a quarter
    of the principal tongue's relative half-width (``principal_tongue``; kept within
    1e-4..0.05; 401 to ``MAX_SCAN`` points), with the tongue's centre added, so that its two
    edges fall in different intervals however narrow damping makes it.
    """
    tongue = principal_tongue(balance)
    spacing = _COARSEST if tongue is None else tongue[1] / _PER_HALF_WIDTH
    spacing = min(max(spacing, _FINEST), _COARSEST)
    count = min(MAX_SCAN, max(_FEWEST, math.ceil(math.log(hi / lo) / spacing) + 1))
    grid = np.geomspace(lo, hi, count)
    if tongue is not None and lo < tongue[0] < hi:
        grid = np.union1d(grid, [tongue[0]])
    return np.asarray(grid, dtype=np.float64)


def branch_points(balance: Balance, lo: float, hi: float) -> list[float]:
    """Base frequencies in [lo, hi] where the upright state's Jacobian is singular: the sign
    changes of ``_hill`` over ``scan_grid``, refined by Brent's method.
    """
    from scipy.optimize import brentq

    grid = scan_grid(balance, lo, hi)
    values = _hill_on(balance, grid)
    roots = []
    for a, b, fa, fb in zip(grid, grid[1:], values, values[1:]):
        if fa == 0.0:
            roots.append(float(a))
        elif fa * fb < 0:
            roots.append(float(brentq(lambda w: _hill(balance, w), a, b, xtol=1e-14, rtol=1e-15)))
    if values[-1] == 0.0:
        roots.append(float(grid[-1]))
    return roots


def null_vector(balance: Balance, w: float) -> FloatArray:
    """The unit null vector of ∂g/∂c at c = 0 and base frequency w (the right singular vector of
    the smallest singular value).
    """
    _, jac, _ = balance.residual(np.zeros(balance.size), w)
    _, _, vt = np.linalg.svd(jac)
    return np.asarray(vt[-1], dtype=np.float64)
