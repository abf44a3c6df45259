"""Isolated branches of the forced curve inside the range: where the first-harmonic balance has
more responses at a frequency than the traced branches cross there, a response they do not
explain is solved on the full balance and, where it is new, the branch through it is followed
(an isola, which continuation from the range's ends never reaches: damping weak at
intermediate speeds, or an asymmetric restoring, make them).

Everything here works in the base frequency ω of the balance.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from ._assemble import solutions_at
from ._balance import Balance
from ._continuation import newton_at
from ._describing import response_guesses

__all__ = ["GRID", "find_isolas"]

FloatArray = NDArray[np.float64]
Branches = list[list[FloatArray]]
Folds = list[list[tuple[int, FloatArray]]]
#: Frequencies of the range where the first-harmonic responses are counted (geometric).
GRID = 96
#: A first-harmonic response within this share of a traced one's max |x| is taken as that one.
_EXPLAINED = 0.15
#: Newton iterations from a first-harmonic guess.
_ITERATIONS = 10


def _crossings(balance: Balance, branches: Branches, w: FloatArray) -> list[list[float]]:
    """For each frequency of ``w``, the max |x| where the branches cross it (interpolated
    along each segment that spans it).
    """
    out: list[list[float]] = [[] for _ in w]
    for points in branches:
        if len(points) < 2:
            continue
        z = np.array(points)
        peak = np.max(np.abs(z[:, :-1] @ balance.basis.T), axis=1)
        omega = z[:, -1]
        a, b = omega[:-1, None], omega[1:, None]
        spans = ((a - w) * (b - w) <= 0.0) & (a != b)
        for i, k in zip(*np.nonzero(spans)):
            s = (w[k] - omega[i]) / (omega[i + 1] - omega[i])
            out[int(k)].append(float(peak[i] + s * (peak[i + 1] - peak[i])))
    return out


def find_isolas(
    balance: Balance,
    band: tuple[float, float, float],
    found: tuple[Branches, Folds],
    along: Callable[[FloatArray, float], tuple[list[FloatArray], list[tuple[int, FloatArray]]]],
) -> None:
    """Adds to ``found`` the branches through the responses at ``GRID`` frequencies inside the
    range ``band = (lo, hi, top)`` (base frequencies, rad/s; responses up to max |x| = top rad)
    that the first-harmonic balance has and the traced branches do not explain
    (``along(c, ω)`` follows the branch through a solution). Where Newton's method does not
    converge from such a response nothing is said: the first-harmonic balance is a few per
    cent off near the folds, where it has responses the full balance has not.
    """
    branches, folds = found
    lo, hi, top = band
    w = np.geomspace(lo, hi, GRID + 2)[1:-1]
    guesses = response_guesses(balance, w, top)
    crossed = _crossings(balance, branches, w)
    for k, (wk, roots) in enumerate(zip(w, guesses)):
        simple = [g for g, is_simple in roots if is_simple]
        if len(simple) <= len(crossed[k]):
            continue
        for guess in simple:
            size = float(np.max(np.abs(balance.basis @ guess)))
            if any(abs(size - a) <= _EXPLAINED * max(size, a) for a in crossed[k]):
                continue
            c, ok, _ = newton_at(balance.residual, balance.scale, guess, float(wk), _ITERATIONS)
            peak = float(np.max(np.abs(balance.basis @ c))) if ok else np.inf
            if not ok or peak > top or _on_branches(balance, branches, c, float(wk)):
                continue
            points, turns = along(c, float(wk))
            if len(points) > 1:
                branches.append(points)
                folds.append(turns)
                crossed = _crossings(balance, branches, w)
                break


def _on_branches(balance: Balance, branches: Branches, c: FloatArray, w: float) -> bool:
    """Whether the solution (c, w) lies on a traced branch (solved there from its chords)."""
    z = np.array([p for points in branches for p in points])
    labels = np.array([i for i, points in enumerate(branches) for _ in points], dtype=np.int64)
    size = float(np.max(np.abs(c)))
    return any(float(np.max(np.abs(p[:-1] - c))) <= 1e-6 * size
               for p in solutions_at(balance, z, labels, w))  # fmt: skip
