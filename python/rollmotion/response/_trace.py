"""Tracing the forced response curve: its start, natural and arclength continuation (in ln ω),
the second branch from the upper end, and what is reported where a branch ends or leaves part of
the range uncovered.

Everything here works in the base frequency ω of the balance (the response's fundamental);
messages give the swept frequency W = sweep·ω (``balance.terms.sweep``).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._validation import finite_float
from ..errors import ConvergenceError, ConvergenceWarning, InvalidArgumentError, RangeWarning
from ._assemble import orientation
from ._balance import Balance, orbit_extremes
from ._continuation import Arc, Continuation, newton_at
from ._describing import response_guesses
from ._ends import count_at, ends_at, pair_ends, probe
from ._isolas import find_isolas

__all__ = [
    "Issues",
    "Limits",
    "drop_beyond_table",
    "extreme",
    "follow",
    "in_frequency",
    "land",
    "limit_reason",
    "natural",
    "report_end",
    "start_argument",
    "tracer",
]

FloatArray = NDArray[np.float64]
Issues = list[tuple[type[Warning], str]]
#: The most ln ω changes in one unit of scaled arclength (a step is at most 0.05 of one: ω
#: changes by at most about 5 % a step, however wide the range).
_LOG_SCALE = 1.0
#: Newton iterations from a first-harmonic guess (from a good one it converges in about 6).
_GUESS_ITERATIONS = 15
#: A corrector that fails with the orbit beyond this share of a GZ table's last angle failed
#: because the orbit's samples left the table.
_NEAR_TABLE_END = 0.99


def _swept(balance: Balance, w: float) -> float:
    return w * balance.terms.sweep


def _named(balance: Balance) -> str:
    """The swept frequency's name: We for parametric roll without a wave moment, else W."""
    terms = balance.terms
    return "We" if terms.parametric is not None and terms.forcing_amplitude == 0.0 else "W"


def _start_solution(balance: Balance, w: float, guess: FloatArray | None) -> FloatArray:
    c0 = balance.linear_guess(w) if guess is None else guess
    c, ok, _ = newton_at(balance.residual, balance.scale, c0, w)
    if not ok:
        raise ConvergenceError(
            f"no periodic response found at W = {_swept(balance, w):.6g} rad/s from "
            f"{'the linear response' if guess is None else 'the start state'}: start the range "
            "further from resonance, or give start=(W, x0, v0) near a steady state"
        )
    return c


def _first_solution(balance: Balance, limits: Limits) -> FloatArray:
    """The response at the range's lower end from the linear one, or, where Newton's method
    fails from it (the end lies just past a fold, where the linear response is far from any),
    from the roots of the first-harmonic balance there (``response_guesses``), simple ones
    first, smallest first.
    """
    w = limits.lo
    c, ok, _ = newton_at(balance.residual, balance.scale, balance.linear_guess(w), w)
    if ok:
        return c
    roots = response_guesses(balance, np.array([w]), min(limits.capsize, limits.table))[0]
    for guess, _ in sorted(roots, key=lambda root: not root[1]):
        c, ok, _ = newton_at(balance.residual, balance.scale, guess, w)
        if ok and not limit_reason(balance, c, limits):
            return c
    raise ConvergenceError(
        f"no periodic response found at W = {_swept(balance, w):.6g} rad/s from the linear "
        "response or the first-harmonic balance's: start the range further from resonance, "
        f"or give start=(W, x0, v0) near a steady state{_overturned(balance, w, limits)}"
    )


def _overturned(balance: Balance, w: float, limits: Limits) -> str:
    """Why, below resonance, there may be no response at all: a wave moment M larger than the
    largest restoring moment max R(x) up to the amplitude limit heels her past it quasi-statically.
    """
    terms = balance.terms
    top = min(limits.capsize, limits.table)
    x = np.linspace(0.0, top, 4097)
    moment = np.abs(terms.restoring(x))
    m = abs(terms.forcing_amplitude)
    stiffness = float(terms.restoring_slope(np.zeros(1))[0])
    if not (stiffness > 0 and w * w < stiffness and m > float(np.max(moment))):
        return ""
    at = float(x[int(np.argmax(moment))])
    return (f" (the wave moment M = {m:g} rad/s² exceeds the largest restoring moment "
            f"{float(np.max(moment)):.4g} rad/s², at {at:.4g} rad: below resonance she heels "
            "past it, and no periodic roll exists there)")  # fmt: skip


def _guess_from_state(balance: Balance, w: float, x0: float, v0: float) -> FloatArray:
    """The first harmonic through (x0, v0) at τ = 0: a1 = x0, b1 = v0 / W."""
    c = np.zeros(balance.size)
    first = [j for j, k in enumerate(balance.orders) if k == 1]
    c[first[0]] = x0
    if len(first) > 1:
        c[first[1]] = v0 / w
    return c


def natural(
    balance: Balance,
    frequencies: FloatArray,
    issues: list[tuple[type[Warning], str]],
    limits: Limits | None = None,
) -> list[FloatArray]:
    """Each frequency from the previous solution, by way of sub-steps short enough that max |x|
    changes by less than 5 % in each; where it still jumps at a step of 1e-7 of the frequency
    (Newton landed on another branch past a fold) or Newton fails, it is reported. A response
    past ``limits``' amplitude (the angle of vanishing stability) or a GZ table's last angle
    ends the curve there, with the continuation's RangeWarning.
    """
    points: list[FloatArray] = []
    c: FloatArray | None = None
    for w in frequencies:
        if c is None:
            c = _start_solution(balance, float(w), None)
        else:
            c, message = _march(balance, c, float(points[-1][-1]), float(w))
            if message:
                issues.append((ConvergenceWarning, message))
                if c is None:
                    break
        points.append(np.append(c, w))
        # a response past capsize is no ship's: kept as the last point, as the arc keeps it
        reason = limit_reason(balance, c, limits) if limits is not None else ""
        if limits is not None and reason:
            report_end(balance, Arc(z=[points[-1]], end=reason), limits, issues)
            break
    return points


def _march(balance: Balance, c: FloatArray, w0: float, w1: float) -> tuple[Any, str]:
    """C at w1 from c at w0 (see _natural): (solution or None, message or '')."""
    stack = [w1]
    w, message = w0, ""
    smallest = 1e-7 * max(abs(w0), abs(w1))
    while stack:
        target = stack[-1]
        new, ok, _ = newton_at(balance.residual, balance.scale, c, target)
        before = _peak(balance, c)
        change = abs(_peak(balance, new) - before) if ok else math.inf
        if change <= 0.05 * before or abs(target - w) <= smallest:
            if not ok:
                return None, (f"no periodic response at W = {_swept(balance, target):.6g} rad/s "
                              "from the previous "
                              "one (a fold?): use continuation=True")  # fmt: skip
            if change > 0.05 * before and not message:
                message = (f"the response jumped from {before:.4g} to {_peak(balance, new):.4g} "
                           f"rad at W = {_swept(balance, target):.6g} rad/s (a fold): from there "
                           "on it is another branch; use continuation=True")  # fmt: skip
            c, w = new, target
            stack.pop()
        else:
            stack.append(0.5 * (w + target))
    return c, message


@dataclass(frozen=True)
class Limits:
    """Where a branch is followed to: the range [lo, hi] of base frequencies, the amplitude
    limit (the angle of vanishing stability, or ``MAX_AMPLITUDE``) and the last angle of a GZ
    table (inf for a polynomial), all in rad/s and rad.
    """

    lo: float
    hi: float
    capsize: float
    table: float = math.inf


class LogFrequency:
    """The balance in u = ln ω: g(c, e^u), with ∂g/∂u = ω·∂g/∂ω. Continuation in u bounds each
    step's change of ω by a share of ω itself (``_LOG_SCALE``·``max_step``, about 5 %), at
    1e-8 rad/s as at 1e8, where steps in ω scaled by the width of a wide range would leap over
    the resonance and onto another branch.
    """

    def __init__(self, balance: Balance) -> None:
        self.balance = balance

    def residual(self, c: FloatArray, u: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """g, ∂g/∂c and ∂g/∂u at (c, u)."""
        w = math.exp(u)
        g, jac_c, jac_w = self.balance.residual(c, w)
        return g, jac_c, jac_w * w

    def scale(self, c: FloatArray, u: float) -> float:
        """The size of the balancing terms at ω = e^u."""
        return self.balance.scale(c, math.exp(u))


def tracer(balance: Balance, reference: float, lo: float, hi: float) -> Continuation:
    """Arclength continuation of the balance in (c, ln ω), c scaled by the amplitude scale
    ``reference`` and ln ω by ln(hi/lo) (at most ``_LOG_SCALE``).
    """
    log_scale = min(math.log(hi / lo), _LOG_SCALE)
    scale = np.append(np.full(balance.size, reference), log_scale)
    log = LogFrequency(balance)
    return Continuation(log.residual, log.scale, scale, step=0.01, min_step=1e-7,
                        max_step=0.05)  # fmt: skip


def in_frequency(arc: Arc, w0: float) -> None:
    """The arc's points and folds from (c, ln ω) to (c, ω), its first at exactly w0."""
    arc.z = [np.append(z[:-1], math.exp(z[-1])) for z in arc.z]
    arc.z[0][-1] = w0
    arc.folds = [(i, np.append(z[:-1], math.exp(z[-1]))) for i, z in arc.folds]


def extreme(balance: Balance, c: FloatArray) -> float:
    """The largest |x| of the orbit, refined between the samples (``orbit_extremes``)."""
    high, low = orbit_extremes(balance.full_coefficients(c))
    return float(max(abs(high[0]), abs(low[0])))


def beyond(balance: Balance, c: FloatArray, angle: float) -> bool:
    """Whether the orbit's largest |x| exceeds ``angle``: refined (``extreme``) only where the
    cheap bound max |x| <= Σ|c_k| does not already settle it.
    """
    return float(np.sum(np.abs(c))) > angle and extreme(balance, c) > angle


def limit_reason(balance: Balance, c: FloatArray, limits: Limits) -> str:
    """'table' past a GZ table's last angle, 'amplitude' past the amplitude limit, else ''."""
    peak = _peak(balance, c)
    if math.isfinite(limits.table) and (peak > limits.table or beyond(balance, c, limits.table)):
        return "table"
    return "amplitude" if peak > limits.capsize else ""


def _stop(balance: Balance, limits: Limits) -> Callable[[FloatArray, FloatArray], str]:
    """The forced curve's stop, on points (c, ln ω): out of the range, past the table or the
    amplitude limit.
    """

    def stop(z: FloatArray, _previous: FloatArray) -> str:
        if not limits.lo <= math.exp(z[-1]) <= limits.hi:
            return "range"
        return limit_reason(balance, z[:-1], limits)

    return stop


def follow(
    balance: Balance,
    limits: Limits,
    start: tuple[float, float, float] | None,
    max_points: int,
    issues: Issues,
) -> tuple[list[list[FloatArray]], list[list[tuple[int, FloatArray]]], bool]:
    """The forced curve: from the lower end of the range up, and, where that does not reach the
    upper end, from the upper end down as a second branch; or through ``start`` both ways.
    Returns (branches of points (c, ω), their folds, whether the curve closed). Wherever the
    branches leave part of the range uncovered, a ``ConvergenceWarning`` names it.
    """
    lo, hi = limits.lo, limits.hi
    if start is None:
        w0, c0 = lo, _first_solution(balance, limits)
    else:
        w0, x0, v0 = start
        c0 = _start_solution(balance, w0, _guess_from_state(balance, w0, x0, v0))
    reference = max(_peak(balance, c0), _resonant_amplitude(balance, limits.capsize))
    trace = tracer(balance, max(reference, 1e-9), lo, hi)
    stop = _stop(balance, limits)
    z0 = np.append(c0, math.log(w0))
    t0 = np.zeros(balance.size + 1)
    t0[-1] = 1.0
    t0 = trace.tangent(z0, t0)
    forward = trace.run(z0, t0, stop=stop, max_points=max_points,
                        closes_at=z0 if start is not None else None)  # fmt: skip
    last = forward.z[-1]
    _finish(balance, forward, w0, limits, issues)
    if forward.end == "closed":
        forward.z.append(np.append(c0, w0))
        return [forward.z], [forward.folds], True
    if start is None:
        branches, folds = [forward.z], [forward.folds]
        # left through the upper end (landed there or not): the whole range is crossed
        top = forward.end == "range" and math.exp(last[-1]) > hi
        if not top and forward.end != "points":
            # the curve from the lower end that came back out through it is not met from the
            # top (meeting its end there is passing it on a fold's other side, 1e-4 apart)
            met = None if forward.end == "range" else last
            down = _from_top(balance, trace, stop, limits, met, max_points, issues)
            if down is not None and len(down.z) > 1:
                branches.append(down.z)
                folds.append(down.folds)
        if forward.end != "points":
            _cover_ends(balance, trace, stop, limits, (branches, folds), max_points, issues)

            def along(
                c: FloatArray, w: float
            ) -> tuple[list[FloatArray], list[tuple[int, FloatArray]]]:
                points, found, _ = through(balance, trace, stop, limits, c, w, max_points, issues)
                return points, found

            largest = min(limits.capsize, limits.table)
            find_isolas(balance, (lo, hi, largest), (branches, folds), along)
        _report_coverage(balance, branches, lo, hi, issues)
        return branches, folds, False
    points, merged = _both_ways(balance, trace, stop, limits, forward, z0, t0, max_points,
                                issues)  # fmt: skip
    _report_coverage(balance, [points], lo, hi, issues)
    return [points], [merged], False


def _both_ways(
    balance: Balance,
    trace: Continuation,
    stop: Callable[[FloatArray, FloatArray], str],
    limits: Limits,
    forward: Arc,
    z0: FloatArray,
    t0: FloatArray,
    max_points: int,
    issues: Issues,
) -> tuple[list[FloatArray], list[tuple[int, FloatArray]]]:
    """The arc ``forward`` from z0 (in ω, finished) joined to the one from z0 the other way:
    the points in order and the folds indexed in them.
    """
    w0 = float(forward.z[0][-1])
    backward = trace.run(z0, -t0, stop=stop, max_points=max_points)
    _finish(balance, backward, w0, limits, issues)
    n_back = len(backward.z)
    points = backward.z[:0:-1] + forward.z
    merged = [(n_back - 2 - i, z) for i, z in backward.folds] + [
        (i + n_back - 1, z) for i, z in forward.folds
    ]
    return points, sorted(merged, key=lambda f: f[0])


def through(
    balance: Balance,
    trace: Continuation,
    stop: Callable[[FloatArray, FloatArray], str],
    limits: Limits,
    c0: FloatArray,
    w0: float,
    max_points: int,
    issues: Issues,
) -> tuple[list[FloatArray], list[tuple[int, FloatArray]], bool]:
    """The branch through the solution (c0, w0), both ways until it closes or leaves: its
    points, folds and whether it closed (an isola).
    """
    z0 = np.append(c0, math.log(w0))
    t0 = np.zeros(balance.size + 1)
    t0[-1] = 1.0
    t0 = trace.tangent(z0, t0)
    forward = trace.run(z0, t0, stop=stop, max_points=max_points, closes_at=z0)
    _finish(balance, forward, w0, limits, issues)
    if forward.end == "closed":
        forward.z.append(np.append(c0, w0))
        return forward.z, forward.folds, True
    points, folds = _both_ways(balance, trace, stop, limits, forward, z0, t0, max_points,
                                issues)  # fmt: skip
    return points, folds, False


def _finish(balance: Balance, arc: Arc, w0: float, limits: Limits, issues: Issues) -> None:
    """The arc in ω, its end reported, a last point beyond the range landed on its edge and one
    past a GZ table's last angle dropped.
    """
    in_frequency(arc, w0)
    report_end(balance, arc, limits, issues)
    drop_beyond_table(balance, arc, limits)
    land(balance, arc, limits.lo, limits.hi)


def drop_beyond_table(balance: Balance, arc: Arc, limits: Limits) -> None:
    """Drops the last point of an arc that ended past a GZ table's last angle (its orbit
    leaves the table, where the model is not defined).
    """
    last = arc.z[-1][:-1]
    if arc.end == "table" and len(arc.z) > 1 and beyond(balance, last, limits.table):
        arc.z.pop()


def _from_top(
    balance: Balance,
    trace: Continuation,
    stop: Callable[[FloatArray, FloatArray], str],
    limits: Limits,
    met: FloatArray | None,
    max_points: int,
    issues: Issues,
) -> Arc | None:
    """The curve from the upper end of the range down (None where no periodic response is found
    there from the linear one), until it leaves the range or meets ``met`` (the end, in
    (c, ln ω), of the curve from the lower end: the same curve, past where that one stopped;
    None where that one left the range through its lower end, which this one cannot meet).
    """
    hi = limits.hi
    c, ok, _ = newton_at(balance.residual, balance.scale, balance.linear_guess(hi), hi)
    if not ok or limit_reason(balance, c, limits):
        return None
    z0 = np.append(c, math.log(hi))
    t0 = np.zeros(balance.size + 1)
    t0[-1] = -1.0
    t0 = trace.tangent(z0, t0)
    arc = trace.run(z0, t0, stop=stop, max_points=max_points, closes_at=met)
    _finish(balance, arc, hi, limits, issues)
    return arc


def _cover_ends(
    balance: Balance,
    trace: Continuation,
    stop: Callable[[FloatArray, FloatArray], str],
    limits: Limits,
    found: tuple[list[list[FloatArray]], list[list[tuple[int, FloatArray]]]],
    max_points: int,
    issues: Issues,
) -> None:
    """Every response at each end of the range on a branch: from each root of the
    first-harmonic balance there (``response_guesses``) Newton's method on the full balance,
    and from each solution that no branch ends at, a branch followed into the range (added to
    ``found``). A range that ends inside a hysteresis band has two or three responses there,
    of which the curve from the other end reaches one.

    Next to a fold the first-harmonic balance misjudges the count (``_ends``): where Newton's
    method fails from one of its roots, the branch through a response near the end of about
    that size is followed towards the end (it crosses the end: a response there; it turns
    before it: the estimate was the first-harmonic balance's alone); where an even number of
    responses was found at an end whose branches all end at the range's ends, each is followed
    outwards, and one that comes back through a fold gives the missing response. A
    ``ConvergenceWarning`` names an end where neither settles it.
    """
    branches, folds = found
    ends = (limits.lo, limits.hi)
    top = min(limits.capsize, limits.table)
    inward = {limits.lo: 1.0, limits.hi: -1.0}

    def add(c: FloatArray, w: float) -> bool:
        """A branch into the range from the solution (c, w) at an end, unless it lies past a
        limit or a branch ends there already; whether one was added.
        """
        if limit_reason(balance, c, limits) or ends_at(branches, c, w) is not None:
            return False
        z0 = np.append(c, math.log(w))
        t0 = np.zeros(balance.size + 1)
        t0[-1] = inward[w]
        arc = trace.run(z0, trace.tangent(z0, t0), stop=stop, max_points=max_points)
        _finish(balance, arc, w, limits, issues)
        if len(arc.z) < 2:
            return False
        branches.append(arc.z)
        folds.append(arc.folds)
        return True

    # beyond the range: ln ω on its own scale, whatever the range's width
    outside = tracer(balance, float(trace.scale[0]), 1.0, math.e)

    def limit(c: FloatArray) -> str:
        return limit_reason(balance, c, limits)

    missed = []
    for w in ends:
        # each end on its own grid of amplitudes (it depends on the frequencies given), which
        # resolves a near-double root as the probes' grids do
        roots = response_guesses(balance, np.array([w]), top)[0]
        failed: list[FloatArray] = []
        doubles: list[FloatArray] = []  # near-double roots: a fold of the first-harmonic balance
        for guess, simple in roots:
            c, ok, _ = newton_at(balance.residual, balance.scale, guess, w, _GUESS_ITERATIONS)
            if ok:
                add(c, w)
            else:
                (failed if simple else doubles).append(guess)
        simple_roots = sum(1 for _, simple in roots if simple)
        if not (failed and count_at(branches, w) < simple_roots):
            failed = []
        failed = probe(balance, outside, limit, w, failed, doubles, add, top, _GUESS_ITERATIONS)
        missed.append((w, simple_roots, failed))
    even = pair_ends(balance, outside, limit, inward, branches, add)
    for w, simple_roots, failed in missed:
        known = count_at(branches, w)
        at = f"at {_named(balance)} = {_swept(balance, w):.6g} rad/s (an end of the range)"
        if failed and known < simple_roots:
            sizes = ", ".join(f"{_peak(balance, g):.3g}" for g in failed)
            issues.append((ConvergenceWarning,
                           f"{at} the first-harmonic balance has {simple_roots} responses but "
                           f"{known} were found: Newton's method failed from the estimate of "
                           f"about {sizes} rad; give start=(W, x0, v0) near that response to "
                           "follow its branch"))  # fmt: skip
        elif w in even:
            issues.append((ConvergenceWarning,
                           f"{at} {known} responses were found, an even number where the "
                           "branches that cross a frequency are odd in number: one is missing "
                           "(its branch turns beyond the end); widen the range past the turn, "
                           "or give start=(W, x0, v0) near that response"))  # fmt: skip


def _report_coverage(
    balance: Balance, branches: list[list[FloatArray]], lo: float, hi: float, issues: Issues
) -> None:
    """A ``ConvergenceWarning`` naming the parts of [lo, hi] that no branch reaches."""
    spans = sorted((float(min(p[-1] for p in b)), float(max(p[-1] for p in b)))
                   for b in branches if b)  # fmt: skip
    gaps, reached = [], lo
    for a, b in spans:
        if a > reached:
            gaps.append((reached, a))
        reached = max(reached, b)
    if reached < hi:
        gaps.append((reached, hi))
    gaps = [(a, b) for a, b in gaps if b - a > 1e-9 * hi]
    if not gaps:
        return
    shown = ", ".join(f"{_swept(balance, a):.6g}..{_swept(balance, b):.6g}" for a, b in gaps)
    message = (
        f"the curve does not reach W = {shown} rad/s of the range (it turned back, stopped, or "
        "another branch lies there): give start=(W, x0, v0) in that part, e.g. a steady state "
        "of rm.response_sweep, to follow the branch there"
    )
    issues.append((ConvergenceWarning, message))


def start_argument(start: Any, lo: float, hi: float) -> tuple[float, float, float]:
    """(W, x0, v0) checked: finite, W in the swept range [lo, hi]."""
    if not isinstance(start, Sequence) or len(start) != 3:
        raise InvalidArgumentError(f"start = {start!r}: must be (W, x0, v0)")
    w0, x0, v0 = (finite_float(f"start[{i}]", value) for i, value in enumerate(start))
    if not lo <= w0 <= hi:
        raise InvalidArgumentError(f"start[0] = {w0}: must lie in the range [{lo}, {hi}] rad/s")
    return w0, x0, v0


def _resonant_amplitude(balance: Balance, capsize: float) -> float:
    """The amplitude scale of the curve: the resonant amplitude A of the equivalently linearised
    model, A·ω0·c_eq(A·ω0) = M with c_eq(V) = (2/V)·mean(D(V·sin θ)·sin θ) the damping that
    dissipates as much per cycle; at least the static heel M/c1, at most the capsize angle.
    """
    terms = balance.terms
    m = abs(terms.forcing_amplitude)
    if m == 0.0:
        return min(0.3, capsize)
    c1 = max(abs(float(terms.restoring_slope(np.zeros(1))[0])), 1e-12)
    w0 = math.sqrt(c1)
    sin = np.sin(2.0 * np.pi * (np.arange(64) + 0.5) / 64)

    def dissipated(a: float) -> float:
        # A·ω0·c_eq(A·ω0) - M, with c_eq(V) = (2/V)·mean(D(V·sin θ)·sin θ) and V = A·ω0
        return 2.0 * float(np.mean(terms.damping(a * w0 * sin) * sin)) - m

    upper = capsize
    if dissipated(upper) < 0:
        return upper
    lo, hi = max(m / c1 * 1e-6, 1e-300), upper
    for _ in range(80):
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if dissipated(mid) < 0 else (lo, mid)
    return max(hi, m / c1)


def _peak(balance: Balance, c: FloatArray) -> float:
    return float(np.max(np.abs(balance.basis @ c)))


def report_end(balance: Balance, arc: Arc, limits: Limits, issues: Issues) -> None:
    """The warning for how an arc (in ω) ended, where it ended other than at the range's edge."""
    w = _swept(balance, float(arc.z[-1][-1]))
    at = f"{_named(balance)} = {w:.6g} rad/s"
    capsize = limits.capsize
    # a corrector that fails at the end of a table: its samples left it
    near_end = math.isfinite(limits.table) and arc.end == "stalled"
    if near_end and beyond(balance, arc.z[-1][:-1], _NEAR_TABLE_END * limits.table):
        arc.end = "table"
    if arc.end == "stalled":
        issues.append((ConvergenceWarning,
                       f"the continuation corrector failed at {at} even at the "
                       "smallest step: the curve stops there"))  # fmt: skip
    elif arc.end == "points":
        issues.append((ConvergenceWarning, f"max_points reached at {at}: the curve stops there"))
    elif arc.end == "table":
        issues.append((RangeWarning,
                       f"the response reached the GZ table's last angle {limits.table:.4g} rad "
                       f"({math.degrees(limits.table):.4g} deg) at {at}, where the "
                       "restoring moment is not defined: the curve stops there (extend the "
                       "table)"))  # fmt: skip
    elif arc.end == "amplitude":
        what = ("the angle of vanishing stability" if capsize < 10.0 else "the largest amplitude "
                "followed (an undamped resonance?)")  # fmt: skip
        issues.append((RangeWarning,
                       f"the response passed {what} {capsize:.4g} rad at {at}: the "
                       "curve stops there"))  # fmt: skip


def land(balance: Balance, arc: Arc, lo: float, hi: float) -> None:
    """Moves a last point beyond the range onto its end: solved there from the chord (from
    the fold where the last step rounds one inside the range). Where the solution lies across
    a fold from where the chord starts (the sign of det ∂g/∂c changed: the step rounded a fold
    just beyond the end, and Newton's method landed on its other side), it is solved again
    from the last point inside by natural continuation in eight steps.
    """
    if arc.end != "range" or len(arc.z) < 2:
        return
    a, b = arc.z[-2], arc.z[-1]
    inside_fold = bool(arc.folds) and arc.folds[-1][0] == len(arc.z) - 2
    if inside_fold:
        a = arc.folds[-1][1]
    edge = lo if b[-1] < lo else hi
    s = (edge - a[-1]) / (b[-1] - a[-1])
    guess = a[:-1] + s * (b[:-1] - a[:-1])
    c, ok, _ = newton_at(balance.residual, balance.scale, guess, edge)
    # the side of the fold the end lies on: b's past a fold inside the range, else a's
    side = b if inside_fold else a
    if ok and orientation(balance, c, edge) != orientation(balance, side[:-1], float(side[-1])):
        c = a[:-1]
        for w in np.geomspace(float(a[-1]), edge, 9)[1:]:
            c, ok, _ = newton_at(balance.residual, balance.scale, c, float(w))
            if not ok:
                break
    if ok:
        arc.z[-1] = np.append(c, edge)
    else:
        arc.z.pop()
