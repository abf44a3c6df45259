"""Tracing the branches of parametric roll without a wave moment: from each branch point of the
upright state (an edge of an instability tongue) in the range, and from those found within a
factor ``BEYOND`` outside it, whose branches may lean into the range (a range that starts inside
a tongue has its stable branch leave from an edge below it), near the principal tongue, and
near every tongue of odd order n = 3, 5, ... (up to the balance's harmonics) where the upright
state is unstable and whose rolling may reach the range along the backbone (We ≈ 2·ω(A)/n).
Every branch is cut to the range. Then the upright state's multipliers say what the branches
may miss (``check_upright``).

Everything here works in the base frequency ω of the balance (half the encounter frequency).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..models import RollModel
from ._balance import Balance
from ._branches import branch_points, null_vector, principal_tongue
from ._continuation import Continuation, newton_at
from ._trace import (
    Issues,
    Limits,
    drop_beyond_table,
    in_frequency,
    limit_reason,
    report_end,
    tracer,
)
from ._upright import Upright, check_upright, upright

__all__ = [
    "BEYOND",
    "TONGUE_WINDOW",
    "ParametricBranches",
    "follow_parametric",
    "searched",
    "tongue_windows",
]

FloatArray = NDArray[np.float64]
Folds = list[tuple[int, FloatArray]]
#: A parametric branch is back at the upright state below this share of its amplitude scale.
_UPRIGHT = 1e-6
#: Branch points are looked for down to lo / BEYOND and up to hi·BEYOND as well.
BEYOND = 2.0
#: A branch from a branch point beyond lo / BEYOND .. hi·BEYOND is followed this factor beyond
#: its branch point as well: it may move away from the range before it turns toward it.
ROOM = 1.25
#: And within this many of the principal tongue's relative half-widths of its centre.
TONGUE_WINDOW = 4.0


@dataclass
class ParametricBranches:
    """The traced branches (points (c, ω) inside the range) with their folds, and the branch
    points found: ``points`` all of them (in and beyond the range, sorted), ``below`` and
    ``above`` whether any lies below lo or above hi.
    """

    branches: list[list[FloatArray]] = field(default_factory=list)
    folds: list[Folds] = field(default_factory=list)
    points: list[float] = field(default_factory=list)
    below: bool = False
    above: bool = False
    #: the ranges of base frequencies scanned for branch points
    windows: list[tuple[float, float]] = field(default_factory=list)


def follow_parametric(
    model: RollModel, balance: Balance, limits: Limits, max_points: int, issues: Issues
) -> ParametricBranches:
    """One branch from each branch point (unless an earlier branch ended there), each until it
    leaves lo / BEYOND .. hi·BEYOND (widened to ``ROOM`` beyond its branch point), passes the
    capsize angle or the table's end, or returns upright; cut to the range. A branch may leave
    the range and come back (around a fold beside it, or from a branch point beyond it that
    moves away first), so it is followed beyond the range, in steps of the window's scale
    outside the range and of the range's inside it. Then the warnings of ``check_upright``.
    """
    lo, hi = limits.lo, limits.hi
    sweep = balance.terms.sweep
    state = upright(model, lo * sweep, hi * sweep, min(limits.capsize, limits.table))
    windows = searched(balance, lo, hi, tongue_windows(balance, state))
    scanned = _distinct([w for a, b in windows for w in branch_points(balance, a, b)])
    inside = [w for w in scanned if lo <= w <= hi]
    below = sorted(w for w in scanned if w < lo)
    above = sorted(w for w in scanned if w > hi)
    found = ParametricBranches(points=sorted(inside + below + above), below=bool(below),
                               above=bool(above), windows=windows)  # fmt: skip
    if found.points:
        _trace_all(balance, limits, max_points, issues, found, inside, below, above)
    check_upright(state, found, sweep, lo * sweep / BEYOND, hi * sweep * BEYOND, issues)
    return found


def _trace_all(
    balance: Balance,
    limits: Limits,
    max_points: int,
    issues: Issues,
    found: ParametricBranches,
    inside: list[float],
    below: list[float],
    above: list[float],
) -> None:
    """The branches from the branch points, added to ``found``."""
    lo, hi = limits.lo, limits.hi
    reference = min(0.3, 0.5 * limits.capsize)
    near, far = lo / BEYOND, hi * BEYOND
    reached: list[float] = []
    edges: list[FloatArray] = []  # the points of the kept pieces on the range's edges
    # those in the range first, then the others nearest the range first
    for wb in inside + below[::-1] + above:
        if any(abs(wb - r) <= 1e-6 * (hi - lo) for r in reached):
            continue
        reached.append(wb)
        window = (min(near, wb / ROOM), max(far, wb * ROOM))
        trace = tracer(balance, reference, *window)
        fine = _fine_in_range(trace, lo, hi)
        z0 = np.append(np.zeros(balance.size), math.log(wb))
        t0 = np.append(null_vector(balance, wb) / trace.scale[:-1], 0.0)
        t0 /= float(np.linalg.norm(t0))
        arc = trace.run(z0, t0, stop=_stop(balance, limits, window, reference),
                        max_points=max_points, max_step_at=fine)  # fmt: skip
        in_frequency(arc, wb)
        if arc.end == "upright":
            end = min(found.points, key=lambda p: abs(p - float(arc.z[-1][-1])))
            arc.z[-1] = np.append(np.zeros(balance.size), end)
            reached.append(end)
        elif lo <= arc.z[-1][-1] <= hi or arc.end in ("points", "stalled"):
            report_end(balance, arc, limits, issues)
        drop_beyond_table(balance, arc, limits)
        for points, folds in clip(balance, arc.z, arc.folds, lo, hi):
            if lo <= wb <= hi or not _repeats(points, edges, lo, hi, reference):
                found.branches.append(points)
                found.folds.append(folds)
                edges += [p for p in (points[0], points[-1]) if p[-1] in (lo, hi)]


def _fine_in_range(
    trace: Continuation, lo: float, hi: float
) -> Callable[[FloatArray, FloatArray], float] | None:
    """The longest step (scaled) from a point (c, ln ω) of a branch traced over a window wider
    than the range [lo, hi]: inside the range, as short in ln ω as a trace scaled by the
    range's own width takes; outside it, short enough not to pass its nearer edge. (A branch
    is followed over the whole window, since it may leave the range and come back; in steps
    scaled by a narrow range's width it would need thousands to cross the window, in steps
    scaled by the window's it would step over the range.) None where the range is as wide.
    """
    window_scale = float(trace.scale[-1])
    range_scale = min(math.log(hi / lo), window_scale)
    if range_scale >= window_scale:
        return None
    fine = trace.max_step * range_scale  # in ln ω, as the range's own trace takes at most
    u_lo, u_hi = math.log(lo), math.log(hi)

    def max_step_at(z: FloatArray, t: FloatArray) -> float:
        # a step of ds along t moves ln ω by about ds·|t_ω|·window_scale
        distance = max(u_lo - float(z[-1]), float(z[-1]) - u_hi, 0.0)
        along = max(abs(float(t[-1])) * window_scale, 1e-300)
        return max(fine, distance) / along

    return max_step_at


def searched(
    balance: Balance, lo: float, hi: float, tongues: list[tuple[float, float]] | None = None
) -> list[tuple[float, float]]:
    """The ranges of base frequencies scanned for branch points: lo / BEYOND .. hi·BEYOND, the
    principal tongue's neighbourhood (``TONGUE_WINDOW`` of its relative half-width either
    side, the half-width taken >= 1/16: at least ±0.25 in ln ω) where it lies beyond that: the
    branches from its edges follow the backbone (We ≈ 2·ω(A)) and reach ranges far from the
    tongue at large amplitudes, and the windows ``tongues`` (about the other odd tongues).
    """
    near, far = lo / BEYOND, hi * BEYOND
    windows = [(near, far), *(tongues or [])]
    tongue = principal_tongue(balance)
    if tongue is None:
        return sorted(windows)
    centre, half = tongue
    spread = TONGUE_WINDOW * max(half, 1.0 / 16.0)
    a, b = centre * math.exp(-spread), centre * math.exp(spread)
    if a < near:
        windows.insert(0, (a, min(b, near)))
    if b > far:
        windows.append((max(a, far), b))
    return sorted((x, y) for x, y in windows if x < y)


def tongue_windows(balance: Balance, state: Upright) -> list[tuple[float, float]]:
    """Base frequencies about each band of an odd tongue of order 3 to the balance's highest
    harmonic (the principal one has ``TONGUE_WINDOW``) where the upright state is unstable and
    whose rolling may reach the range (``Upright.reaches``) or that lies within lo / BEYOND ..
    hi·BEYOND: the band widened by its own width either side (at least 1e-3 of itself), so
    that ``branch_points``' 401 frequencies or more resolve it however narrow it is.
    """
    sweep = balance.terms.sweep
    highest = int(np.max(balance.orders)) if balance.size else 0
    near, far = state.lo / BEYOND, state.hi * BEYOND
    windows = []
    for band in state.bands:
        if band.even or not 3 <= band.order <= highest:
            continue
        if not (state.reaches(band) or (band.hi >= near and band.lo <= far)):
            continue
        width = max(math.log(band.hi / band.lo), 1e-3)
        windows.append((band.lo * math.exp(-width) / sweep, band.hi * math.exp(width) / sweep))
    return windows


def _distinct(points: list[float]) -> list[float]:
    """The points sorted, those within 1e-9 of themselves of the previous one left out (a
    branch point found in two overlapping windows).
    """
    out: list[float] = []
    for w in sorted(points):
        if not out or w - out[-1] > 1e-9 * w:
            out.append(w)
    return out


def _stop(
    balance: Balance, limits: Limits, window: tuple[float, float], reference: float
) -> Callable[[FloatArray, FloatArray], str]:
    """A branch's stop, on points (c, ln ω): upright again, out of ``window`` (the frequencies
    it is followed over), past the table or the amplitude limit.
    """

    def stop(z: FloatArray, previous: FloatArray) -> str:
        # back upright: near it, or through it (c turned to -c: the same motion, shifted)
        near = float(np.max(np.abs(balance.basis @ z[:-1]))) < _UPRIGHT * reference
        if near or float(z[:-1] @ previous[:-1]) < 0.0:
            return "upright"
        if not window[0] <= math.exp(z[-1]) <= window[1]:
            return "range"
        return limit_reason(balance, z[:-1], limits)

    return stop


def clip(
    balance: Balance, points: list[FloatArray], folds: Folds, lo: float, hi: float
) -> list[tuple[list[FloatArray], Folds]]:
    """The runs of consecutive points (c, ω) inside [lo, hi], each with the points where it
    crosses an edge solved there (from the chord) and with its folds inside the range, indexed
    within the run.
    """
    inside = [lo <= float(p[-1]) <= hi for p in points]
    pieces = []
    i, n = 0, len(points)
    while i < n:
        if not inside[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and inside[j + 1]:
            j += 1
        run = list(points[i : j + 1])
        offset = i
        if i > 0:
            entry = _edge_point(balance, points[i - 1], points[i], lo, hi)
            if entry is not None:
                run.insert(0, entry)
                offset -= 1
        if j + 1 < n:
            leaving = _edge_point(balance, points[j], points[j + 1], lo, hi)
            if leaving is not None:
                run.append(leaving)
        kept = [(k - offset, z) for k, z in folds
                if 0 <= k - offset <= len(run) - 2 and lo <= float(z[-1]) <= hi]  # fmt: skip
        if len(run) > 1:
            pieces.append((run, kept))
        i = j + 1
    return pieces


def _edge_point(
    balance: Balance, a: FloatArray, b: FloatArray, lo: float, hi: float
) -> FloatArray | None:
    """The solution at the edge of [lo, hi] between a and b (one inside, one beyond), from
    their chord; None where Newton's method fails there.
    """
    outside = b if not lo <= float(b[-1]) <= hi else a
    edge = lo if float(outside[-1]) < lo else hi
    s = (edge - float(a[-1])) / (float(b[-1]) - float(a[-1]))
    guess = a[:-1] + s * (b[:-1] - a[:-1])
    c, ok, _ = newton_at(balance.residual, balance.scale, guess, edge)
    return np.append(c, edge) if ok else None


def _repeats(
    points: list[FloatArray], edges: list[FloatArray], lo: float, hi: float, reference: float
) -> bool:
    """Whether a piece from a branch point beyond the range enters it where a kept piece
    already crosses the edge (the same branch, traced from its other end; c and -c are the
    same motion, half a response period apart).
    """
    for p in (points[0], points[-1]):
        if p[-1] not in (lo, hi):
            continue
        for q in edges:
            if q[-1] != p[-1]:
                continue
            for sign in (1.0, -1.0):
                if np.allclose(p[:-1], sign * q[:-1], rtol=1e-6, atol=1e-9 * reference):
                    return True
    return False
