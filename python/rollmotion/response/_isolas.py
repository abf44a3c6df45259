"""Isolated branches of the forced curve inside the range: where the first-harmonic balance has
more responses at a frequency than the traced branches cross there, a response they do not
explain is solved on the full balance and, where it is new, the branch through it is followed
(an isola, which continuation from the range's ends never reaches: damping weak at
intermediate speeds, or an asymmetric restoring, make them).

The frequencies looked at are a geometric grid over the range and the frequencies where the
first-harmonic balance's ridge dips below zero away from the main resonance. With the
equivalent stiffness k(A) and damping d(A, W) of ``_describing``, the balance

.. math::

    F(A, W) = A\\,\\bigl|k(A) - W^2 + i\\,W\\,d(A, W)\\bigr| - M

is smallest over W near W_r(A)^2 = k(A) - d^2/2 (exactly there for a d independent of W). A
closed curve F = 0 (a first-harmonic isola) encloses amplitudes where F(A, W_r(A)) < 0 apart
from the small ones of the main resonance, so each local minimum of F(A, W_r(A)) along A that
is below zero gives the frequency W_r of a response the grid may step over, however narrow the
isola is in W (it is found where its amplitudes span about one step of the amplitude grid).

Everything here works in the base frequency ω of the balance.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from ._assemble import solutions_at
from ._balance import Balance
from ._continuation import newton_at
from ._describing import _PHASES, SEARCHED, parabola_vertex, response_guesses

__all__ = ["GRID", "find_isolas", "ridge_frequencies"]

FloatArray = NDArray[np.float64]
Branches = list[list[FloatArray]]
Folds = list[list[tuple[int, FloatArray]]]
#: Frequencies of the range where the first-harmonic responses are counted (geometric).
GRID = 96
#: A first-harmonic response within this share of a traced one's max |x| is taken as that one.
_EXPLAINED = 0.15
#: Newton iterations from a first-harmonic guess.
_ITERATIONS = 10
#: The share of a fold's frequency within which the first-harmonic balance's fold may lie
#: (about 1 % off for |v|·v damping, a few tenths of a per cent for linear).
_NEAR_FOLD = 0.02
#: Amplitudes (geometric, up to the searched limit) on which the ridge F(A, W_r(A)) is sampled.
_RIDGE = 480


def ridge_frequencies(balance: Balance, lo: float, hi: float, top: float) -> FloatArray:
    """The base frequencies ω in (lo, hi) (rad/s) of the local minima along A of the
    first-harmonic ridge F(A, W_r(A)) that are below zero, at amplitudes A up to
    ``SEARCHED``·``top`` rad (W = p·ω, p the wave moment's harmonic); the minimum's position
    is refined by a parabola through its neighbours. Empty without a wave moment.
    """
    terms = balance.terms
    m = abs(terms.forcing_amplitude)
    p = terms.forcing_harmonic
    if m == 0.0 or not top > 0:
        return np.empty(0)
    c1 = abs(float(terms.restoring_slope(np.zeros(1))[0]))
    wave = p * hi
    d1 = abs(float(terms.damping_slope(np.zeros(1))[0]))
    smallest = 0.05 * m / (c1 + wave * wave + d1 * wave + 1e-300)
    amplitude = np.geomspace(min(smallest, 0.5 * SEARCHED * top), SEARCHED * top, _RIDGE)
    theta = 2.0 * np.pi * (np.arange(_PHASES) + 0.5) / _PHASES
    cos, sin = np.cos(theta), np.sin(theta)

    def damping(w: FloatArray) -> FloatArray:
        speed = (amplitude * w)[:, None]
        return np.asarray(2.0 * np.mean(terms.damping(speed * sin) * sin, axis=1) / speed[:, 0])

    with np.errstate(all="ignore"):  # beyond a table, overflowing or k <= 0: no ridge there
        stiffness = 2.0 * np.mean(terms.restoring(amplitude[:, None] * cos) * cos, axis=1)
        stiffness /= amplitude
        w = np.sqrt(stiffness)
        w = np.sqrt(stiffness - 0.5 * damping(w) ** 2)
        f = amplitude * np.abs(stiffness - w * w + 1j * w * damping(w)) - m
    j = np.arange(1, len(f) - 1)
    before, here, after = f[j - 1], f[j], f[j + 1]
    with np.errstate(invalid="ignore"):
        local = (here <= before) & (here < after) & np.isfinite(before + here + after)
    j, before, here, after = j[local], before[local], here[local], after[local]
    shift, lowest = parabola_vertex(before, here, after)
    at = np.interp(j[lowest < 0.0] + shift[lowest < 0.0], np.arange(len(w)), w) / p
    return np.asarray(at[np.isfinite(at) & (at > lo) & (at < hi)])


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
    and at its ``ridge_frequencies``, that the first-harmonic balance has and the traced
    branches do not explain
    (``along(c, ω)`` follows the branch through a solution). Where Newton's method does not
    converge from such a response nothing is said: the first-harmonic balance is a few per
    cent off near the folds, where it has responses the full balance has not. For the same
    reason a response within ``_NEAR_FOLD`` in frequency and ``_EXPLAINED`` in size of a traced
    fold is taken for the first-harmonic balance's own pair beyond that fold and not solved.
    """
    branches, folds = found
    lo, hi, top = band
    w = np.unique(np.concatenate([np.geomspace(lo, hi, GRID + 2)[1:-1],
                                  ridge_frequencies(balance, lo, hi, top)]))  # fmt: skip
    guesses = response_guesses(balance, w, top)
    crossed = _crossings(balance, branches, w)
    for k, (wk, roots) in enumerate(zip(w, guesses)):
        simple = [g for g, is_simple in roots if is_simple]
        if len(simple) <= len(crossed[k]):
            continue
        fold_points = [(float(z[-1]), float(np.max(np.abs(balance.basis @ z[:-1]))))
                 for branch_folds in folds for _, z in branch_folds]  # fmt: skip
        for guess in simple:
            size = float(np.max(np.abs(balance.basis @ guess)))
            if any(abs(size - a) <= _EXPLAINED * max(size, a) for a in crossed[k]):
                continue
            if any(abs(wk - wf) <= _NEAR_FOLD * wf and abs(size - a) <= _EXPLAINED * max(size, a)
                   for wf, a in fold_points):  # fmt: skip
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
