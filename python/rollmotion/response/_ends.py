"""The responses at an end of the range that the first-harmonic balance misjudges: a branch
followed a short way beyond the end (or from a frequency near it) until it comes back to the end
or turns away.

Next to a fold the first-harmonic balance (``response_guesses``) is a few tenths of a per cent
(linear damping) to about 1 % (|v|·v damping) off in frequency. Where a range ends between its
fold and the true one, it has either two
responses there that the full balance has not (Newton's method fails from them: their branch
turns just beyond the end) or lacks two that it has (the branch through a response found at the
end turns just beyond it and comes back). Both are settled by following the branch in ω:

- from a response near the end, towards the end: the solution at the estimate's own amplitude
  with ω free (``at_amplitude``; Newton's method at fixed ω is slow or fails next to a fold),
  else one at ω_end·(1 ± δ) for δ in ``PROBES``. The branch crosses the end (a response there,
  which Newton's method missed) or turns back before it (none there: the estimate was the
  first-harmonic balance's own);
- from a response at the end, outwards: it comes back to the end through a fold (a response
  there, the fold's other side) or leaves ``EXCURSION`` of ω_end, reaches the amplitude limit, or
  stops.

The number of responses at a frequency off the folds is odd where every branch crosses it
(the curve runs from one side to the other and isolas cross it twice), so an even count at an
end whose branches all end at the range's ends says that one is missing.

Everything here works in the base frequency ω of the balance and, for the continuation, in
(c, ln ω) (``_trace.tracer``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator

import numpy as np
from numpy.typing import NDArray

from ._balance import Balance
from ._continuation import Arc, Continuation, newton_at
from ._describing import response_guesses

__all__ = [
    "EXCURSION",
    "PROBES",
    "at_amplitude",
    "count_at",
    "ends_at",
    "follow_to",
    "pair_ends",
    "peak",
    "probe",
    "probe_frequencies",
]

FloatArray = NDArray[np.float64]
#: Beyond an end of the range a branch is followed until ω is this factor past it.
EXCURSION = 1.25
#: The shares δ of ω_end at which a response that Newton's method missed at the end is sought,
#: on both sides (the true fold lies within about 0.5 % of the first-harmonic one with linear
#: damping, 1 % with |v|·v: 1.5629 against 1.5473 rad/s for x'' + 0.02·|x'|·x' + x + 0.5·x³).
PROBES = (1e-3, 4e-3, 1.6e-2)
#: The most points of one run beyond an end.
POINTS = 40
#: A first-harmonic estimate near an end is taken for a response within this share of its
#: max |x| (the estimate is a few per cent off for strong nonlinearity).
_SIZE = 0.25


def peak(balance: Balance, c: FloatArray) -> float:
    """The largest |x| over the balance's samples of the orbit of coefficients c (rad)."""
    return float(np.max(np.abs(balance.basis @ c)))


def probe_frequencies(w_end: float) -> FloatArray:
    """ω_end·(1 ± δ) for δ in ``PROBES``, nearest first, above before below."""
    return np.array([w_end * (1.0 + s * d) for d in PROBES for s in (1.0, -1.0)])


def follow_to(
    balance: Balance,
    trace: Continuation,
    limit: Callable[[FloatArray], str],
    c: FloatArray,
    w: float,
    w_end: float,
    heading: float,
) -> tuple[str, FloatArray | None, Arc]:
    """The branch through the solution (c, w), followed from w one way in ω.

    With ``heading`` +1 ω first increases, with -1 it decreases; the run goes on until it:

    - crosses w_end (``"crossed"``, with its solution there, by Newton's method from the chord
      to the first point or fold past it; ``"lost"`` where that fails);
    - is further from w_end on its own side than where it started (turned back), or, where it
      started at w_end, than ``EXCURSION`` (``"away"``);
    - passes a limit (``limit(c)`` names it: ``"amplitude"``, ``"table"``), or the corrector
      stalls, or ``POINTS`` are reached (``arc.end``).

    Returns (reason, the solution at w_end or None, the arc in (c, ln ω)).
    """
    u_end, u0 = math.log(w_end), math.log(w)
    # the side of w_end the run starts on (outwards where it starts at the end)
    side = heading if u0 == u_end else math.copysign(1.0, u0 - u_end)
    far = abs(u0 - u_end) if u0 != u_end else math.log(EXCURSION)

    def stop(z: FloatArray, _previous: FloatArray) -> str:
        beyond = (float(z[-1]) - u_end) * side
        if beyond < 0.0:
            return "crossed"
        if beyond > far:
            return "away"
        return limit(z[:-1])

    z0 = np.append(c, u0)
    t0 = np.zeros(balance.size + 1)
    t0[-1] = heading
    arc = trace.run(z0, trace.tangent(z0, t0), stop=stop, max_points=POINTS)
    # the first point or fold past w_end, and the one before it: a step may round a fold just
    # past the end with both of its points short of it
    turns = dict(arc.folds)
    path = [p for i, z in enumerate(arc.z) for p in (z, turns.get(i)) if p is not None]
    for a, b in itertools.pairwise(path):
        if (float(b[-1]) - u_end) * side < 0.0:
            s = (u_end - a[-1]) / (b[-1] - a[-1])
            guess = a[:-1] + s * (b[:-1] - a[:-1])
            solution, ok, _ = newton_at(balance.residual, balance.scale, guess, w_end)
            return ("crossed", solution, arc) if ok else ("lost", None, arc)
    return arc.end, None, arc


def probe(
    balance: Balance,
    outside: Continuation,
    limit: Callable[[FloatArray], str],
    w_end: float,
    failed: list[FloatArray],
    doubles: list[FloatArray],
    add: Callable[[FloatArray, float], bool],
    top: float,
    iterations: int,
) -> list[FloatArray]:
    """The estimates of ``failed`` (simple first-harmonic roots at the end w_end from which
    Newton's method failed) that nothing near the end explains; those of ``doubles``
    (near-double ones: the end lies next to the first-harmonic balance's fold, the true one may
    lie on its other side) are looked into as well. For each, the solution at its own
    amplitude with ω free (``at_amplitude``), else, at the frequencies of
    ``probe_frequencies``, the nearest root of about its size (within ``_SIZE``) solved on the
    full balance, and its branch followed towards the end (``follow_to``): where it crosses
    the end, the response there starts a branch (``add``); where it turns before, there is none.
    Either way the estimates within ``_SIZE`` of the sizes it passed are explained.
    """
    if not failed and not doubles:
        return []
    near = probe_frequencies(w_end)
    roots = list(zip(near, response_guesses(balance, near, top)))
    spans: list[tuple[float, float]] = []
    left = []
    for guess in failed + doubles:
        size = peak(balance, guess)
        if not any(low <= size <= high for low, high in spans):
            span = _settle(balance, outside, limit, w_end, guess, roots, add, iterations)
            if span is not None:
                spans.append(span)
            elif any(guess is g for g in failed):
                left.append(guess)
    return left


def _settle(
    balance: Balance,
    outside: Continuation,
    limit: Callable[[FloatArray], str],
    w_end: float,
    estimate: FloatArray,
    near: list[tuple[float, list[tuple[FloatArray, bool]]]],
    add: Callable[[FloatArray, float], bool],
    iterations: int,
) -> tuple[float, float] | None:
    """The span of max |x| (widened by ``_SIZE``) of a branch followed towards the end that
    crosses it or turns before it (``probe``), or None where none was found. The branch is
    started from the solution at the estimate's own amplitude (``at_amplitude``), else from a
    root of about its size at a frequency of ``near``, solved there by Newton's method.
    """
    size = peak(balance, estimate)

    def starts() -> Iterator[tuple[FloatArray, float]]:
        found = at_amplitude(balance, outside, estimate, w_end)
        if found is not None:
            yield found
        for w, roots in near:
            sizes = [peak(balance, g) for g, _ in roots]
            order = sorted(range(len(roots)), key=lambda k: abs(sizes[k] - size))
            if not order or abs(sizes[order[0]] - size) > _SIZE * size:
                continue
            guess = roots[order[0]][0]
            c, ok, _ = newton_at(balance.residual, balance.scale, guess, float(w), iterations)
            if ok:
                yield c, float(w)

    for c, w in starts():
        if limit(c):
            continue
        if w == w_end:
            add(c, w_end)
            return (1.0 - _SIZE) * peak(balance, c), (1.0 + _SIZE) * peak(balance, c)
        heading = 1.0 if w_end > w else -1.0
        reason, solution, arc = follow_to(balance, outside, limit, c, w, w_end, heading)
        if reason == "crossed" and solution is not None:
            add(solution, w_end)
        elif not (reason == "away" and arc.folds):
            continue
        peaks = [peak(balance, z[:-1]) for z in arc.z]
        return (1.0 - _SIZE) * min(peaks), (1.0 + _SIZE) * max(peaks)
    return None


def at_amplitude(
    balance: Balance, outside: Continuation, estimate: FloatArray, w_end: float
) -> tuple[FloatArray, float] | None:
    """The solution (c, ω) of the full balance on the hyperplane through the estimate c_e
    normal to it, with ω free.

    .. math::

        g(c, ω) = 0, \\qquad c · c_e = c_e · c_e,

    It is solved by the continuation's corrector from (c_e, ω_end) (in (c, ln ω)). Next to a
    fold Newton's method at fixed ω converges slowly or not at all from a first-harmonic
    estimate (∂g/∂c is nearly singular there, the estimate a per cent or so off in amplitude
    and frequency); at a fixed amplitude the fold is a regular point, so the corrector lands on
    the branch the estimate stands for, at a frequency near ω_end. None where it fails or lands
    further than ``EXCURSION`` from ω_end.
    """
    z0 = np.append(estimate, math.log(w_end))
    t = np.append(estimate / outside.scale[:-1], 0.0)
    norm = float(np.linalg.norm(t))
    if not norm > 0.0:
        return None
    z, _, _ = outside.correct(z0, t / norm, 0.0)
    if z is None or not abs(float(z[-1]) - z0[-1]) < math.log(EXCURSION):
        return None
    return np.asarray(z[:-1]), math.exp(float(z[-1]))


def pair_ends(
    balance: Balance,
    outside: Continuation,
    limit: Callable[[FloatArray], str],
    inward: dict[float, float],
    branches: list[list[FloatArray]],
    add: Callable[[FloatArray, float], bool],
) -> set[float]:
    """The ends (of ``inward``: end -> the direction into the range) where an even number of
    responses is left, the branches all ending at the range's ends (else the count says
    nothing: a branch that passes a limit takes a response with it). At such an end each
    branch is followed outwards (``follow_to``); one that comes back through a fold gives a
    response there, which starts a branch (``add``). An end where a branch followed outwards
    passes a limit is not counted.
    """
    ends_in_range = (b[0][-1] in inward and b[-1][-1] in inward for b in branches if b)
    if not all(ends_in_range):
        return set()
    limited: set[float] = set()
    for _ in range(2):  # a branch added at one end may pass the other
        added = False
        for w, into in inward.items():
            if count_at(branches, w) % 2 or w in limited:
                continue
            for c in _distinct(branches, w):
                reason, solution, _ = follow_to(balance, outside, limit, c, w, w, -into)
                if reason in ("amplitude", "table"):
                    limited.add(w)
                if reason == "crossed" and solution is not None and add(solution, w):
                    added = True
                    break
        if not added:
            break
    return {w for w in inward if count_at(branches, w) % 2 == 0 and w not in limited}


def count_at(branches: list[list[FloatArray]], w: float) -> int:
    """How many distinct solutions the branches start or end at, at the base frequency w."""
    return len(_distinct(branches, w))


def _distinct(branches: list[list[FloatArray]], w: float) -> list[FloatArray]:
    """The distinct solutions (c) that the branches start or end at, at the base frequency w
    (within 1e-7 of their size: a branch may land on the solution another starts from).
    """
    found: list[FloatArray] = []
    for p in (p for b in branches if b for p in (b[0], b[-1]) if p[-1] == w):
        size = float(np.max(np.abs(p[:-1])))
        if not any(float(np.max(np.abs(p[:-1] - q))) <= 1e-7 * size for q in found):
            found.append(p[:-1])
    return found


def ends_at(branches: list[list[FloatArray]], c: FloatArray, w: float) -> int | None:
    """The branch that starts or ends at the solution (c, w), or None."""
    size = float(np.max(np.abs(c)))
    for number, points in enumerate(branches):
        for p in (points[0], points[-1]) if points else ():
            if p[-1] == w and float(np.max(np.abs(p[:-1] - c))) <= 1e-7 * size + 1e-300:
                return number
    return None
