"""From the traced points to a :class:`FrequencyResponse`: orbits, amplitudes, phases, Floquet
multipliers, folds (refined and classified), truncation estimates; and the responses at one
frequency (``FrequencyResponse.at``).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ..models import RollModel
from ._balance import Balance, orbit_extremes
from ._continuation import Continuation, newton_at
from ._result import Fold, FrequencyResponse
from ._stability import DEFAULT_STEPS, multipliers

__all__ = ["assemble", "orientation", "responses_at", "solutions_at"]

FloatArray = NDArray[np.float64]
#: The scaled arclength from a fold to the two points that classify it (``fold_sides``).
FOLD_SIDE = 1e-3
#: How far beyond a fold (a share of its frequency) the responses a sweep lands on are sought.
LANDING = 1e-6


def assemble(
    model: RollModel,
    balance: Balance,
    branches: list[list[FloatArray]],
    folds_z: list[list[tuple[int, FloatArray]]],
    closed: bool,
    floquet_steps: int,
    bifurcations: list[float] | None = None,
) -> FrequencyResponse:
    """The result from the traced points (z = (c, ω), in branches) and their refined folds."""
    nodes: list[FloatArray] = []
    fold_index: list[int] = []
    branch: list[int] = []
    for number, (points, branch_folds) in enumerate(zip(branches, folds_z)):
        # the refined folds become points of the curve, where it turns
        offset = len(nodes)
        ordered = list(points)
        for shift, (i, zf) in enumerate(sorted(branch_folds, key=lambda f: f[0])):
            ordered.insert(i + 1 + shift, zf)
            fold_index.append(offset + i + 1 + shift)
        nodes += ordered
        branch += [number] * len(ordered)
    z = np.array(nodes).reshape(len(nodes), balance.size + 1)
    n = len(z)
    labels = np.array(branch, dtype=np.int64)
    # for each fold's kind: two points just off it along the curve, and the curve's other
    # responses just beyond it, where a sweep lands; their multipliers come in the curve's call
    sides = [fold_sides(balance, z[j]) for j in fold_index]
    landing = [[] if pair is None else solutions_at(balance, z, labels, _beyond(pair, z[j]))
               for j, pair in zip(fold_index, sides)]  # fmt: skip
    extra = [p for pair in sides if pair is not None for p in pair]
    extra += [p for points in landing for p in points]
    full, mu, error, stable = _floquet(model, balance, np.vstack([z, *extra]) if extra else z,
                                       floquet_steps)  # fmt: skip
    amplitude_all = _amplitudes(full) if len(full) else np.zeros(0)
    found: list[Side | None] = []
    k = n
    for pair in sides:
        if pair is None:
            found.append(None)
            continue
        at = slice(k, k + 2)
        found.append(Side(tuple(amplitude_all[at]), mu[at], error[at],
                          (float(pair[0][-1]), float(pair[1][-1]))))  # fmt: skip
        k += 2
    landed: list[list[float]] = []
    for points in landing:
        at = slice(k, k + len(points))
        landed.append([float(a) for a in amplitude_all[at][stable[at]]])
        k += len(points)
    w = z[:, -1]
    sweep = balance.terms.sweep
    x_max, x_min = orbit_extremes(full[:n]) if n else (np.zeros(0), np.zeros(0))
    full, mu, error, stable = full[:n], mu[:n], error[:n], stable[:n]
    a1, b1 = full[:, 1], full[:, 2]
    phase = np.mod(np.arctan2(b1, a1) + balance.terms.forcing_phase + np.pi / 2, 2 * np.pi)
    amplitude = np.maximum(np.abs(x_max), np.abs(x_min))
    folds = _folds(fold_index, w, amplitude, mu, found, landed, sweep, (stable, labels))
    return FrequencyResponse(
        frequency=w * sweep,
        amplitude=amplitude,
        x_max=x_max,
        x_min=x_min,
        first_harmonic=np.hypot(a1, b1),
        phase=phase - np.pi / 2,
        coefficients=full,
        multipliers=mu,
        stable=stable,
        floquet_error=error,
        truncation=np.array([balance.neglected(p[:-1], float(p[-1])) for p in z]),
        folds=folds,
        closed=closed,
        harmonics=balance.highest,
        forcing_amplitude=balance.terms.forcing_amplitude,
        model=model,
        base_frequency=w,
        branch=np.array(branch, dtype=np.int64),
        bifurcations=tuple(bifurcations or ()),
        balance=balance,
    )


def responses_at(curve: FrequencyResponse, frequency: float) -> FrequencyResponse:
    """The points of ``curve`` at the swept frequency, corrected there (FrequencyResponse.at)."""
    balance: Balance = curve.balance
    w = frequency / balance.terms.sweep
    z = np.column_stack([_kept(balance, curve.coefficients), curve.base_frequency])
    points = solutions_at(balance, z, curve.branch, w)
    return assemble(curve.model, balance, [points], [[]], False, DEFAULT_STEPS)


def solutions_at(
    balance: Balance, z: FloatArray, branch: NDArray[np.int64], w: float
) -> list[FloatArray]:
    """The solutions (c, w) of g(c, w) = 0 at base frequency w on the curve of points z (rows
    (c, ω), in branches ``branch``): where a segment spans w, its chord's point corrected by
    Newton's method there, each solution once.

    Next to a fold the chord's point may lie nearer the other side of the fold than its own
    (3e-5 of ω below a fold the upper response and the saddle are 0.07 % apart, the chord's
    point between them) and Newton's method lands there, so that one response is found twice
    and the other not at all. A solution is kept where det ∂g/∂c has the sign it has at both
    ends of the segment (it changes at a fold); elsewhere (a segment that ends at a fold, where
    the sign is undecided) the solution is the segment's own, found along the curve between
    its ends (``_along``).

    A point of the curve at w is itself the solution (at a fold, where ∂g/∂c is singular,
    Newton's method from it may land on another response): so at a fold's frequency the fold
    point once, for the two responses that meet there. Within FOLD_MERGE inside a fold Newton's
    method starts where the curve's quadratic turn puts w, and the fold point stands for the
    pair where neither it nor ``_along`` finds the segment's own response.
    """
    points: list[FloatArray] = []
    for i in range(len(z) - 1):
        a, b = z[i], z[i + 1]
        if branch[i] != branch[i + 1]:
            continue
        low, high = sorted((a[-1], b[-1]))
        if not low <= w <= high or low == high:
            continue
        turn = _turn(z, branch, i, w), _turn(z, branch, i + 1, w)
        if w in (a[-1], b[-1]):
            # a stored point at w is the solution itself; Newton's method from a fold, where
            # ∂g/∂c is singular, may land on another response
            c, ok = (a if w == a[-1] else b)[:-1], True
        else:
            s = (w - a[-1]) / (b[-1] - a[-1])
            if turn[0] or turn[1]:
                # next to a fold ω is quadratic along the curve: start where that puts w
                s = np.sqrt(s) if turn[0] else 1.0 - np.sqrt(1.0 - s)
            c, ok, _ = newton_at(balance.residual, balance.scale, a[:-1] + s * (b[:-1] - a[:-1]), w)
            sides = {orientation(balance, p[:-1], float(p[-1]))
                     for p, fold in zip((a, b), turn) if not fold}  # fmt: skip
            if not ok or len(sides) > 1 or orientation(balance, c, w) not in sides:
                c, ok = _along(balance, a, b, w)
                if (turn[0] or turn[1]) and (not ok or orientation(balance, c, w) not in sides):
                    # the two responses that meet at the fold are one double root to rounding
                    # here: the fold point
                    c, ok = (a if turn[0] else b)[:-1], True
        if ok and not any(np.allclose(c, p[:-1], rtol=1e-9, atol=1e-12) for p in points):
            points.append(np.append(c, w))
    return points


#: Within this share of a fold's frequency ``solutions_at`` starts Newton's method where the
#: curve's quadratic turn puts the frequency, and gives the fold point where the two responses
#: that meet there are not found apart (they are within ~1e-5 of the amplitude of it there;
#: the fold's own frequency is refined to ~1e-13).
FOLD_MERGE = 1e-11


def _turn(z: FloatArray, branch: NDArray[np.int64], j: int, w: float) -> bool:
    """Whether point j of the curve is a fold (ω turns there along its branch) within
    FOLD_MERGE (relative) of w.
    """
    if not 0 < j < len(z) - 1 or not branch[j - 1] == branch[j] == branch[j + 1]:
        return False
    wf = float(z[j, -1])
    return (z[j - 1, -1] - wf) * (z[j + 1, -1] - wf) > 0 and abs(w - wf) <= FOLD_MERGE * abs(wf)


def orientation(balance: Balance, c: FloatArray, w: float) -> float:
    """The sign of det ∂g/∂c at (c, w): it changes at a fold."""
    _, jac, _ = balance.residual(c, w)
    return float(np.linalg.slogdet(jac)[0])


def _along(balance: Balance, a: FloatArray, b: FloatArray, w: float) -> tuple[FloatArray, bool]:
    """The solution at base frequency w on the curve between its points a and b (z = (c, ω),
    ω spanning w), from the curve's points on the hyperplanes normal to the chord.

    .. math::

        g(c, ω) = 0, \\qquad t · (z - a) = s \\quad (t = (b - a)/|b - a|, scaled),

    (the continuation's corrector), with s such that ω(s) = w by the Illinois method on
    [0, |b - a|], then Newton's method at w from there (on the segment's own side of any fold
    at its end, however near w is to it). (c, False) where the corrector fails.
    """
    peak = max(float(np.max(np.abs(balance.basis @ a[:-1]))), 1e-300)
    scale = np.append(np.full(balance.size, peak), max(abs(float(a[-1])), 1e-300))
    corrector = Continuation(balance.residual, balance.scale, scale, step=FOLD_SIDE,
                             min_step=FOLD_SIDE, max_step=FOLD_SIDE)  # fmt: skip
    chord = (b - a) / scale
    length = float(np.linalg.norm(chord))
    t = chord / length
    lo, hi = 0.0, length
    f_lo, f_hi = float(a[-1]) - w, float(b[-1]) - w
    point, held = corrector.bracketed(
        a, t, (lo, hi), (f_lo, f_hi),
        lambda point, _: float(point[-1]) - w,
        lambda f, width: abs(f) <= 1e-12 * abs(w) or width <= 1e-14 * length,
    )  # fmt: skip
    best = point if point is not None else (a if abs(f_lo) < abs(f_hi) else b)
    if not held:
        return best[:-1], False
    c, ok, _ = newton_at(balance.residual, balance.scale, best[:-1], w)
    return c, ok


def _beyond(pair: tuple[FloatArray, FloatArray], zf: FloatArray) -> float:
    """The base frequency just beyond the fold zf, on the side where its branch does not reach
    (both points just off it lie on the other side).
    """
    w = float(zf[-1])
    return w * (1.0 - LANDING if pair[0][-1] + pair[1][-1] > 2.0 * w else 1.0 + LANDING)


def _kept(balance: Balance, full: FloatArray) -> FloatArray:
    columns = [0 if k == 0 else 2 * int(k) - 1 + (kind == "b")
               for k, kind in zip(balance.orders, balance.kinds)]  # fmt: skip
    return full[:, columns]


class Side(NamedTuple):
    """The two points just off a fold (``fold_sides``): max |x|, Floquet multipliers and their
    error, base frequency.
    """

    amplitude: tuple[float, ...]
    multipliers: NDArray[np.complex128]
    error: FloatArray
    frequency: tuple[float, float]


def _floquet(
    model: RollModel, balance: Balance, z: FloatArray, floquet_steps: int
) -> tuple[FloatArray, NDArray[np.complex128], FloatArray, NDArray[np.bool_]]:
    """The full coefficients, Floquet multipliers, their error and the stability of points z."""
    w = z[:, -1]
    full = balance.full_coefficients(z[:, :-1])
    samples = z[:, :-1] @ balance.basis.T
    stiffest = np.sqrt(np.max(np.abs(balance.stiffness(samples)), axis=1)) if len(z) else w
    par = balance.terms.parametric
    modulation = None if par is None else (par.amplitude, float(par.harmonic), par.phase)
    mu, error = multipliers(model, w, full, floquet_steps, stiffest, modulation)
    # asymptotically stable beyond doubt: an undamped orbit (|μ| = 1) is not
    stable = np.abs(mu[:, 0]) < 1.0 - np.maximum(error, 1e-12)
    return full, mu, error, stable


def _amplitudes(full: FloatArray) -> FloatArray:
    high, low = orbit_extremes(full)
    return np.asarray(np.maximum(np.abs(high), np.abs(low)))


def fold_sides(balance: Balance, zf: FloatArray) -> tuple[FloatArray, FloatArray] | None:
    """The solutions (c, ω) at arclength ±``FOLD_SIDE`` from the fold ``zf`` along the curve
    (c scaled by the orbit's max |x|, ω by itself): one on each side of the turn, near enough
    that nothing else happens between (the multiplier through +1 is off 1 there by about
    ``FOLD_SIDE``, far above its error), so that the fold's kind is its own, whatever the
    spacing of the traced points. None where the corrector fails there.
    """
    c, w = zf[:-1], float(zf[-1])
    peak = max(float(np.max(np.abs(balance.basis @ c))), 1e-300)
    scale = np.append(np.full(balance.size, peak), w)
    corrector = Continuation(balance.residual, balance.scale, scale, step=FOLD_SIDE,
                             min_step=FOLD_SIDE, max_step=FOLD_SIDE)  # fmt: skip
    _, jac_c, jac_w = balance.residual(c, w)
    # the curve's direction at the fold: the null vector of the scaled [∂g/∂c, ∂g/∂ω]
    _, _, vt = np.linalg.svd(np.column_stack([jac_c, jac_w]) * scale)
    t = np.asarray(vt[-1], dtype=np.float64)
    pair = [corrector.correct(zf, sign * t, FOLD_SIDE)[0] for sign in (1.0, -1.0)]
    if pair[0] is None or pair[1] is None:
        return None
    return pair[0], pair[1]


def _folds(
    index: list[int],
    w: FloatArray,
    amplitude: FloatArray,
    mu: NDArray[np.complex128],
    sides: list[Side | None],
    landed: list[list[float]],
    sweep_harmonic: int,
    points: tuple[NDArray[np.bool_], NDArray[np.int64]],
) -> tuple[Fold, ...]:
    """Each fold (a point of the curve) with its kind, the sweep that reaches it and its
    multiplier nearest +1, all from the fold itself, whatever the spacing of the points
    around it: ``sides`` gives the two points just off it (``fold_sides``), ``landed`` the
    max |x| of the curve's stable responses just beyond it.

    Through a fold one real multiplier μ passes its value at the fold (1, to the truncation and
    the Floquet error): the side where it is below is the node's, stable where the other
    multiplier is inside the unit circle too; the other side is the saddle's. Comparing μ with
    its value at the fold, not with 1, keeps a fold whose multiplier is 1 + 1e-5 (a truncation
    error) from being called "none". Where the node is stable a stable branch ends at the fold
    and a sweep leaves it: "jump-up" where it lands higher than the fold's max |x|,
    "jump-down" where lower. It lands on the curve's one stable response just beyond the fold
    where there is one; elsewhere (none, or several) the node's side decides: below the
    saddle's (the lower branch of an S) "jump-up", above it "jump-down". No stable branch
    ending there: "none". The sweep: "up" where the frequency is a maximum along the curve
    (both sides below it), else "down". Where the points just off the fold were not found
    (``sides`` None), both come from the fold's neighbouring points on its branch (``points``:
    the curve's stability and branch labels): the sweep from their frequencies, the kind from
    their stability and max |x| (the stable one's branch ends there: "jump-down" where it is
    above the unstable one, else "jump-up"). A fold met twice (``_same_fold``) is listed once.
    """
    folds: list[Fold] = []
    for j, side, lands in zip(index, sides, landed):
        nearest = int(np.argmin(np.abs(mu[j] - 1.0)))
        at_fold = float(mu[j][nearest].real)
        if side is None:
            kind, sweep = _from_neighbours(j, w, amplitude, *points)
        else:
            kind = "none"
            through = []  # (μ through the fold, the other one's modulus + its error) per side
            for values, err in zip(side.multipliers, side.error):
                k = int(np.argmin(np.abs(values - at_fold)))
                through.append((float(values[k].real), float(abs(values[1 - k])) + float(err)))
            mu_a, mu_b = through[0][0], through[1][0]
            if (mu_a - at_fold) * (mu_b - at_fold) < 0.0:
                node = 0 if mu_a < mu_b else 1
                if through[node][1] < 1.0 and through[node][0] > -1.0:
                    if len(lands) == 1:
                        higher = lands[0] > amplitude[j]
                    else:
                        higher = side.amplitude[node] < side.amplitude[1 - node]
                    kind = "jump-up" if higher else "jump-down"
            sweep = "up" if sum(side.frequency) <= 2.0 * w[j] else "down"
        fold = Fold(float(w[j] * sweep_harmonic), float(amplitude[j]), kind, sweep, at_fold)
        if not any(_same_fold(fold, other) for other in folds):
            folds.append(fold)
    return tuple(folds)


def _same_fold(a: Fold, b: Fold) -> bool:
    """Whether two folds are one (a part of the curve traced twice): frequency and max |x|
    within 1e-9 of each other, relative.
    """
    return abs(a.frequency - b.frequency) <= 1e-9 * abs(a.frequency) and abs(
        a.amplitude - b.amplitude
    ) <= 1e-9 * abs(a.amplitude)


def _from_neighbours(
    j: int,
    w: FloatArray,
    amplitude: FloatArray,
    stable: NDArray[np.bool_],
    labels: NDArray[np.int64],
) -> tuple[str, str]:
    """A fold's kind and sweep from the points before and after it on its branch (a refined
    fold lies between two points of its branch, but for one whose last point was dropped).
    """
    before = j - 1 if j > 0 and labels[j - 1] == labels[j] else j
    after = j + 1 if j + 1 < len(w) and labels[j + 1] == labels[j] else j
    sweep = "up" if w[before] + w[after] <= 2.0 * w[j] else "down"
    if stable[before] == stable[after]:
        return "none", sweep
    node, saddle = (before, after) if stable[before] else (after, before)
    return ("jump-down" if amplitude[node] > amplitude[saddle] else "jump-up"), sweep
