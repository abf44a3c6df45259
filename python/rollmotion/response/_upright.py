"""The upright state's stability over a range of encounter frequencies, from its Floquet
multipliers on a grid: where parametric roll may grow that the response curve has no branch for.

The upright state x = 0 of ``x'' + D(x') + R0(x)·(1 + a·cos(We·t + pe)) = 0`` (or R0 + a·cos·R1)
is unstable where the linear Mathieu equation ``x'' + d1·x' + (k0 + k1·cos(We·t))·x = 0`` has a
Floquet multiplier ρ over one encounter period outside the unit circle (the instability
tongues, at We ≈ 2·ω0/n). ρ < -1 in the tongues of odd order n, where the growing motion has
twice the encounter period (the principal one, n = 1, at We ≈ 2·ω0), which the odd-harmonic
balance represents; ρ > +1 in those of even order (n = 2 at We ≈ ω0), where it has the
encounter period, which the balance in harmonics of We/2 leaves out.

With x = e^(-d1·t/2)·y the equation is Hill's, whose discriminant Δ = tr M / (2·e^(-d1·T/2)),
T = 2π/We, is smooth in We and swings between the tongues from +1 to -1 (for h = k1/k0 < 1
the rotation number grows monotonically as We falls, by Sturm's comparison): each tongue is a
crest of |Δ|, unstable where |Δ| > cosh(d1·T/2) (|tr M| > 1 + det M, det M = e^(-d1·T) by
Liouville). A tongue of order n is of width ~h^n and may be far narrower than any grid, but its
crest is as wide as the spacing of the tongues, ln(1 + 1/n) in ln We: the multipliers come from
rm.stability_chart's batch kernel (RK4 steps for an error of 1e-9) on a grid of 8 points to
that spacing, and each local maximum of |Δ| that may top the threshold is climbed to its top
(to 1e-8 in ln We) within a bracket that holds it (parabolic steps, halving where they stall;
at a range's end, the end and the grid's next point, between which a crest's top may lie
whatever the end's |Δ|), so that a band is found however narrow it is and wherever the grid's
points fall (d1 = 0.0005, h = 0.3: the fourth tongue, 0.08 % wide); its edges are the roots
of the margin |Δ| - cosh(d1·T/2), by regula falsi (Magnus and Winkler, *Hill's Equation*,
1966, §2.3; Nayfeh and Mook, *Nonlinear Oscillations*, 1979, §5.7; Kovacic, Rand and Sah,
Appl. Mech. Rev. 70, 2018).

The rolling that grows in tongue n follows the backbone, We ≈ 2·ω(A)/n (ω(A) the frequency of
the free undamped roll of amplitude A, by quadrature of the potential of R0): with a hardening
restoring it bends to higher We, softening to lower, and may reach a range far from the tongue.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..errors import ConvergenceWarning
from ..models import Parametric, RollModel

if TYPE_CHECKING:
    from ._trace import Issues
    from ._trace_parametric import ParametricBranches

__all__ = [
    "HIGHEST",
    "LOWEST",
    "TONGUE_ORDERS",
    "Band",
    "Upright",
    "check_upright",
    "unstable_bands",
    "upright",
]

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
#: The encounter frequencies looked at, in ω0: below, the tongues are of order above 20 (and
#: their multipliers cost RK4 ~10^5 steps a period); above, there are none (and
#: rm.stability_chart's ratios end at 1000).
LOWEST, HIGHEST = 0.1, 1000.0
#: Tongues beyond the range whose rolling may reach it along the backbone are looked at up to
#: this order (We ≈ 2·ω0/8 = 0.25·ω0).
TONGUE_ORDERS = 8
#: The grid's points per spacing of the tongues in ln We (each tongue's crest of |Δ| spans
#: it, ln(1 + 1/n) about We = 2·ω0/n), and its largest spacing.
_PER_CREST, _SPACING = 8, 0.1
#: The most frequencies on the grid (a coarser one over a wider range).
_MOST = 1000
#: The most steps of regula falsi to a band's edge.
_EDGE_STEPS = 30
#: The most steps up a crest (one frequency each), the finest bracket (in ln We) and the
#: flatness (in |Δ|) at which a crest's top is reached.
_CREST_STEPS, _FINEST, _FLAT = 48, 1e-8, 1e-13
#: The relative error of the multipliers that RK4's steps aim at (the chart's is 1e-11).
_TARGET = 1e-9
#: The error allowed for the parabola's top of a crest over a bracket of twice the grid's
#: spacing (as the square of the bracket's width below that).
_SLACK = 0.02
#: |ρ| above 1 by more than the multipliers' error (~1e-9): unstable.
_UNSTABLE = 1e-8
#: The half-width (in ln We) of tongue n's neighbourhood, about 2·ω0/n, beyond h/2.
_NEIGHBOURHOOD = 0.1
#: A backbone bends where ω(A) leaves ω0 by this share; a branch strays ``_STILL`` (in ln We)
#: beyond its tongue's edge on the side it does not bend to.
_BENDS, _STILL = 1e-6, 0.02
#: Amplitudes of the backbone sampled, and the quadrature's nodes.
_AMPLITUDES, _NODES = 24, 24
#: The safety factor on a tongue's closing damping in bounding its rolling's amplitude: no
#: rolling above the amplitude where the equivalent damping's bound is this many times the
#: closing damping (see ``_damped_bound``; the linearisation alone is 1.1-1.3 times short).
_CLOSING = 3.0


@dataclass(frozen=True)
class Band:
    """Encounter frequencies (rad/s) where the upright state is unstable: from ``lo`` to
    ``hi`` (its edges), between ``outer`` (the stable frequencies looked at next to them, or
    the range's ends), the largest |ρ| and whether the growing motion has the encounter period
    (``even``: a tongue of even order, ρ > 1); ``order``: the tongue's n (We ≈ 2·ω0/n, the
    nearest n of its parity), 0 where not known.
    """

    lo: float
    hi: float
    outer: tuple[float, float]
    largest: float
    even: bool
    order: int = 0
    #: The encounter frequencies (rad/s) its rolling may reach where the damping that grows
    #: with the amplitude bounds it (``_damped_bound``); None: not bounded.
    bound: tuple[float, float] | None = None


@dataclass(frozen=True)
class Upright:
    """What the upright state's multipliers say about the range ``lo``..``hi`` (rad/s): the
    ``bands`` found over ``region`` (the range and the neighbourhoods of the tongues whose
    rolling may reach it; (0, 0): none looked at), the number of frequencies ``looked`` at, the
    largest |ρ| within the range (``top``), ω0 (rad/s), the least and greatest backbone
    frequency (rad/s) for amplitudes up to ``amplitude`` (rad), and the ``margin`` (in ln We)
    by which a rolling branch may stray from the backbone (a tongue's width at that amplitude).
    """

    lo: float
    hi: float
    bands: list[Band]
    looked: int
    top: float
    region: tuple[float, float]
    natural_frequency: float
    backbone: tuple[float, float]
    amplitude: float
    margin: float

    def within(self) -> list[Band]:
        """The bands that overlap the range, cut to it."""
        return [
            replace(b, lo=max(b.lo, self.lo), hi=min(b.hi, self.hi))
            for b in self.bands
            if b.hi >= self.lo and b.lo <= self.hi
        ]

    def reach(self, band: Band) -> tuple[float, float]:
        """The encounter frequencies (rad/s) the rolling from ``band`` may reach: its edges
        moved along the backbone (by ω(A)/ω0 for A up to the amplitude limit), and by the
        margin on the side it bends to (``_STILL`` on the other); within ``band.bound`` where
        the damping bounds the rolling's amplitude.
        """
        low, high = self.backbone
        w0 = self.natural_frequency
        down = self.margin if low < w0 * (1 - _BENDS) else _STILL
        up = self.margin if high > w0 * (1 + _BENDS) else _STILL
        a, b = band.lo * low / w0 * math.exp(-down), band.hi * high / w0 * math.exp(up)
        if band.bound is not None:  # both hold: the rolling is within each
            a, b = max(a, band.bound[0]), min(b, band.bound[1])
        return a, b

    def reaches(self, band: Band) -> bool:
        """Whether the rolling from ``band`` may reach the range."""
        a, b = self.reach(band)
        return a <= self.hi and b >= self.lo

    @property
    def unchecked(self) -> tuple[float, float] | None:
        """The part of the range below ``LOWEST``·ω0 (rad/s), not looked at; None if none."""
        w0 = self.natural_frequency
        if not w0 > 0 or self.lo >= LOWEST * w0:
            return None
        return self.lo, min(self.hi, LOWEST * w0)


def upright(model: RollModel, lo: float, hi: float, amplitude: float) -> Upright:
    """The upright state's stability over [lo, hi] (encounter frequencies, rad/s) and over the
    neighbourhoods of the tongues of order up to ``TONGUE_ORDERS`` whose rolling may reach it
    along the backbone of amplitudes up to ``amplitude`` (rad); only the part within
    ``LOWEST``..``HIGHEST``·ω0 is looked at.
    """
    w0 = float(model.natural_frequency)
    if not w0 > 0:  # R0'(0) <= 0: no tongues about an upright state that is not stable
        return Upright(lo, hi, [], 0, 0.0, (0.0, 0.0), w0, (w0, w0), amplitude, 0.0)
    h = _relative_variation(model)
    low, high, h_large = _backbone(model, amplitude)
    margin = 0.5 * min(max(h, h_large), 1.0) + 0.05
    spread = _NEIGHBOURHOOD + 0.5 * min(h, 1.0)
    a, b = lo, hi
    for n in range(1, TONGUE_ORDERS + 1):
        centre = 2.0 * w0 / n
        if centre * low / w0 * math.exp(-margin - spread) <= hi and \
                centre * high / w0 * math.exp(margin + spread) >= lo:  # fmt: skip
            a, b = min(a, centre * math.exp(-spread)), max(b, centre * math.exp(spread))
    a, b = max(a, LOWEST * w0), min(b, HIGHEST * w0)
    if not a < b:
        return Upright(lo, hi, [], 0, 0.0, (0.0, 0.0), w0, (low, high), amplitude, margin)
    evaluate = _evaluator(model)
    grid, rho, looked = _scan(model, a, b, evaluate)
    inside = (grid >= lo) & (grid <= hi)
    if inside.any():
        top = float(np.max(np.abs(rho[inside])))
    else:  # a range narrower than the grid's spacing: its own ends and middle (it said 0)
        top = float(np.max(np.abs(evaluate(np.array([lo, math.sqrt(lo * hi), hi]))[0])))
        looked += 3
    bands, more = _edges(_bands(grid, rho, w0), evaluate, _damping(model))
    state = Upright(lo, hi, bands, looked + more, top, (a, b), w0, (low, high), amplitude, margin)
    bounded, extra = _damped_bound(model, state)
    return replace(state, bands=bounded, looked=state.looked + extra)


def unstable_bands(model: RollModel, lo: float, hi: float) -> tuple[list[Band], int, float]:
    """The bands of [lo, hi] (encounter frequencies, rad/s) where the upright state is unstable,
    the number of frequencies looked at, and the largest |ρ| found (at most 1 where none);
    only the part within ``LOWEST``..``HIGHEST``·ω0 is looked at (none: ([], 0, 0.0)).
    """
    w0 = float(model.natural_frequency)
    if not w0 > 0:
        return [], 0, 0.0
    lo, hi = max(lo, LOWEST * w0), min(hi, HIGHEST * w0)
    if not lo < hi:
        return [], 0, 0.0
    evaluate = _evaluator(model)
    grid, rho, looked = _scan(model, lo, hi, evaluate)
    bands, more = _edges(_bands(grid, rho, w0), evaluate, _damping(model))
    return bands, looked + more, float(np.max(np.abs(rho)))


Evaluator = Callable[[FloatArray], tuple[ComplexArray, FloatArray]]


def _evaluator(model: RollModel) -> Evaluator:
    """(ρ, Δ) at encounter frequencies: the multiplier of largest modulus and Hill's
    discriminant tr M / (2·e^(-d1·T/2)), from the monodromies of rm.stability_chart's kernel
    (``rollcore::hill``) with each frequency's RK4 steps per period from RK4's error estimate
    θ⁵/(120·N⁴) at ``_TARGET`` (see rm.parametric.default_steps_per_period), rounded up to one
    of 8 levels per octave, one kernel run per level.
    """
    from ..parametric._chart import (
        _MAX_STEPS,
        _MIN_STEPS,
        _Monodromies,
        _multipliers,
        _quantised,
        linearisation,
    )

    par = model.parametric
    assert par is not None
    lin = linearisation(model)
    w0 = lin.natural_frequency
    amplitude = abs(float(par.amplitude))
    relative = amplitude * abs(lin.k1_per_amplitude / lin.k0)
    stiff = 0.5 * math.log1p(min(relative, 1e300))
    damp = math.log(abs(lin.d1) / w0) if lin.d1 != 0 else -math.inf

    def evaluate(we: FloatArray) -> tuple[ComplexArray, FloatArray]:
        ratio = we / w0
        log_theta = math.log(2 * math.pi) + max(stiff, damp) - np.log(ratio)
        log_steps = (5.0 * log_theta - math.log(120.0 * _TARGET)) / 4.0
        raw = np.ceil(np.exp(np.minimum(log_steps, math.log(_MAX_STEPS))))
        levels, which = np.unique(np.clip(raw, _MIN_STEPS, _MAX_STEPS).astype(np.int64),
                                  return_inverse=True)  # fmt: skip
        steps = np.array([_quantised(int(s) + int(s) % 2) for s in levels])[which.ravel()]
        rho = np.empty(we.size, dtype=np.complex128)
        disc = np.empty(we.size)
        for level in np.unique(steps):
            cells = np.flatnonzero(steps == level)
            cell_amplitude = np.full(cells.size, amplitude)
            _, tr, det = _Monodromies(lin, int(level)).trace_det(ratio[cells], cell_amplitude)
            with np.errstate(all="ignore"):
                rho[cells] = _multipliers(tr, det)[:, 0]
                disc[cells] = tr / (2.0 * np.exp(-lin.d1 * np.pi / we[cells]))
        rho[~np.isfinite(rho)] = np.inf
        return rho, disc

    return evaluate


def _damping(model: RollModel) -> float:
    """d1 (1/s), the chart's linear damping."""
    from ..parametric import linearisation

    return linearisation(model).d1


def _relative_variation(model: RollModel) -> float:
    """The relative variation of the stiffness about upright, h = |a·R1'(0)/R0'(0)|."""
    from ..parametric import linearisation

    par = model.parametric
    assert par is not None
    lin = linearisation(model)
    return abs(float(par.amplitude) * lin.k1_per_amplitude / lin.k0)


def _scan(
    model: RollModel, lo: float, hi: float, evaluate: Evaluator
) -> tuple[FloatArray, ComplexArray, int]:
    """ρ (by ``evaluate``, see ``_evaluator``) on ``_grid`` over [lo, hi] with each crest of
    |Δ| climbed (``_climb``): the frequencies (sorted), their ρ and their count.
    """
    grid = _grid(lo, hi, float(model.natural_frequency))
    count = grid.size
    rho, disc = evaluate(grid)
    extra_w, extra_rho = _climb(grid, rho, disc, evaluate, _damping(model))
    if not extra_w.size:
        return grid, rho, count
    w, where = np.unique(np.concatenate([grid, extra_w]), return_index=True)
    return w, np.concatenate([rho, extra_rho])[where], count + extra_w.size


def _grid(lo: float, hi: float, w0: float) -> FloatArray:
    """Encounter frequencies from lo to hi, ``_PER_CREST`` to the spacing of the tongues in
    ln We about each, ln(1 + 1/n) at We = 2·ω0/n (at most ``_SPACING``; at least 16 points,
    at most ``_MOST``, evenly spread in that measure).
    """
    u, end = math.log(lo), math.log(hi)
    points = [u]
    while u < end:
        u += min(_SPACING, math.log1p(math.exp(u) / (2.0 * w0)) / _PER_CREST)
        points.append(u)
    count = min(_MOST, max(16, len(points)))
    # evenly spread in the measure ∫du/spacing(u): the points found, stretched to end at hi
    measure = np.linspace(0.0, 1.0, len(points))
    where = (np.asarray(points) - points[0]) / (points[-1] - points[0])
    spread = np.interp(np.linspace(0.0, 1.0, count), measure, where)
    return np.asarray(np.exp(math.log(lo) + (end - math.log(lo)) * spread), dtype=np.float64)


def _climb(
    grid: FloatArray, rho: ComplexArray, disc: FloatArray, evaluate: Evaluator, d1: float
) -> tuple[FloatArray, ComplexArray]:
    """The frequencies looked at (and their ρ) in climbing each local maximum of |Δ| on the
    grid to its top, within a bracket that holds it: about a maximum inside the grid, the
    grid's points either side; at an end of the grid (the range's end), the end and its
    neighbour, the top of |Δ| over the range being there or between them (wherever the grid's
    points fall: a crest whose top lies between the end and its neighbour, below the end's
    value there, is a maximum at the end and is climbed all the same). Each step looks at one
    frequency a crest (``_next``) and keeps the bracket about the largest |Δ| found, until it
    is narrower than ``_FINEST``, |Δ| is flat to ``_FLAT`` over it (past the edge of a narrow
    band as well: its largest |ρ| is then its top's), or ``_bound`` over it is below the
    threshold cosh(d1·T/2). All crests climb together, one kernel run per step.
    """
    magnitude = np.abs(disc)
    u = np.log(grid)
    n = len(grid)
    crests: list[_Crest] = []
    for i in range(n):
        left, right = max(i - 1, 0), min(i + 1, n - 1)
        if not np.isfinite(magnitude[i]):
            continue
        if magnitude[i] >= magnitude[left] and magnitude[i] >= magnitude[right]:
            first = min(max(i - 1, 0), n - 3)
            nodes = slice(first, first + 3)
            if not np.all(np.isfinite(magnitude[nodes])):
                continue
            spacing = max(u[right] - u[i], u[i] - u[left])
            crests.append(_Crest(u[nodes].tolist(), magnitude[nodes].tolist(), spacing))
    extra_w: list[float] = []
    extra_rho: list[complex] = []
    for _ in range(_CREST_STEPS):
        crests = [crest for crest in crests if _going(crest, d1)]
        if not crests:
            break
        steps = np.array([_next(crest) for crest in crests])
        we, where = np.unique(np.exp(steps), return_inverse=True)
        values, discs = evaluate(we)
        extra_w += we.tolist()
        extra_rho += values.tolist()
        f = np.abs(discs)[where.ravel()]
        going = []
        for crest, step, value in zip(crests, steps.tolist(), f.tolist()):
            if not math.isfinite(value):  # lost: climb no further
                continue
            k = bisect.bisect(crest.u, step)
            crest.u.insert(k, step)
            crest.f.insert(k, value)
            going.append(crest)
        crests = going
    return np.asarray(extra_w, dtype=np.float64), np.asarray(extra_rho, dtype=np.complex128)


@dataclass
class _Crest:
    """A crest of |Δ| being climbed: the frequencies looked at about it (ln We, sorted) and
    their |Δ|; the grid's spacing there (ln We); the widths of its bracket so far.
    """

    u: list[float]
    f: list[float]
    spacing: float
    widths: list[float] = field(default_factory=list)

    def bracket(self) -> tuple[int, float, float]:
        """The largest |Δ| looked at (its index) and the bracket about it that holds the top:
        its neighbours (at an end of those looked at: that end and its neighbour).
        """
        k = int(np.argmax(self.f))
        return k, self.u[max(k - 1, 0)], self.u[min(k + 1, len(self.u) - 1)]

    def around(self) -> tuple[list[float], list[float]]:
        """The three frequencies looked at about the largest |Δ| (at an end: the end's three),
        and their |Δ|.
        """
        k, _, _ = self.bracket()
        j = min(max(k - 1, 0), len(self.u) - 3)
        return self.u[j : j + 3], self.f[j : j + 3]

    def parabola(self) -> tuple[list[float], list[float], float, float] | None:
        """The three frequencies about the largest |Δ|, their |Δ|, and the top (ln We, |Δ|) of
        the parabola through them; None where it is not concave.
        """
        u, f = self.around()
        d01 = (f[1] - f[0]) / (u[1] - u[0])
        d12 = (f[2] - f[1]) / (u[2] - u[1])
        second = (d12 - d01) / (u[2] - u[0])
        if not second < 0.0:
            return None
        vertex = 0.5 * (u[0] + u[1]) - d01 / (2.0 * second)
        value = f[0] + d01 * (vertex - u[0]) + second * (vertex - u[0]) * (vertex - u[1])
        return u, f, vertex, value


def _bound(crest: _Crest) -> float:
    """An upper bound on |Δ| over the crest's bracket: the largest |Δ| looked at or the top
    of the parabola through the three about it where that lies in the bracket, and
    ``_SLACK``·(w/(2·e0))² for the parabola's error (w the bracket's width, e0 the grid's
    spacing: with ``_PER_CREST`` points to the tongues' spacing, |Δ| ≈ cos θ differs from the
    parabola through three grid points by ~(π/8)⁴/24 = 1e-3, and by less as w³ in a narrower
    bracket whose points are no more than 2·w apart).
    """
    k, a, b = crest.bracket()
    top = crest.f[k]
    fit = crest.parabola()
    if fit is not None and a <= fit[2] <= b:
        top = max(top, fit[3])
    return top + _SLACK * ((b - a) / (2.0 * crest.spacing)) ** 2


def _going(crest: _Crest, d1: float) -> bool:
    """Whether the crest is climbed further: its bracket no narrower than ``_FINEST``, |Δ| not
    flat to ``_FLAT`` about its top, and ``_bound`` at or above the threshold of instability
    (at the bracket's higher frequency, where it is least).
    """
    _, a, b = crest.bracket()
    if b - a < _FINEST or np.ptp(crest.around()[1]) < _FLAT:
        return False
    return _bound(crest) >= math.cosh(min(d1 * math.pi / math.exp(b), 700.0))


def _next(crest: _Crest) -> float:
    """The next frequency (ln We) to look at in the crest's bracket: the parabola's top where
    it lies inside, no nearer than 1 % of the bracket to the largest |Δ| looked at (where it is
    nearer: that far on the wider side, to shrink the bracket about the top); the middle of the
    wider side where the parabola is not concave, or its top is outside, or the bracket has
    not halved in the last two steps (the bracket shrinks by at least half every other step).
    At an end (the largest |Δ| at an end of those looked at): the bracket's middle (so that the
    three points about the end are no more than twice the bracket's width apart).
    """
    k, a, b = crest.bracket()
    width = b - a
    crest.widths.append(width)
    c = crest.u[k]
    if not a < c < b:  # the largest at an end of those looked at
        return 0.5 * (a + b)
    stalled = len(crest.widths) > 2 and width > 0.5 * crest.widths[-3]
    fit = crest.parabola()
    near = 0.01 * width
    if fit is not None and not stalled and a + near < fit[2] < b - near:
        if abs(fit[2] - c) >= near:
            return fit[2]
        return c + near if b - c > c - a else c - near
    return 0.5 * (c + b) if b - c > c - a else 0.5 * (a + c)


def _backbone(model: RollModel, amplitude: float) -> tuple[float, float, float]:
    """The least and greatest frequency ω(A) (rad/s) of the free undamped roll x'' + R0(x) = 0
    over amplitudes 0 < A < ``amplitude`` (and ω0), and the largest relative variation
    |a·R1(A)/R0(A)| of a separate R1 there (0 for the Mathieu form).

    T(A) = 4·∫ A·cos φ dφ / √(2·(V(A) - V(A·sin φ))) over 0..π/2, V' = R0, with
    V(A) - V(x) = ∫ R0 from x to A, both by Gauss-Legendre quadrature (the integrand is smooth
    where R0 > 0 on (0, A]); amplitudes past the angle of vanishing stability are left out.
    """
    w0 = float(model.natural_frequency)
    if not (math.isfinite(amplitude) and amplitude > 0):
        return w0, w0, 0.0
    nodes, weights = np.polynomial.legendre.leggauss(_NODES)
    phi = 0.25 * np.pi * (nodes + 1.0)  # on (0, π/2)
    s = 0.5 * (nodes + 1.0)  # on (0, 1)
    big_a = amplitude * np.arange(1, _AMPLITUDES + 1) / _AMPLITUDES * 0.99
    x = big_a[:, None] * np.sin(phi)[None, :]  # (A, φ)
    span = big_a[:, None] - x
    inner = x[:, :, None] + span[:, :, None] * s[None, None, :]  # (A, φ, s)
    moment = np.asarray(model.restoring.moment(inner.ravel()), dtype=np.float64)
    moment = moment.reshape(inner.shape)
    with np.errstate(all="ignore"):
        drop = span * 0.5 * np.tensordot(moment, weights, axes=([2], [0]))  # V(A) - V(x)
        integrand = big_a[:, None] * np.cos(phi)[None, :] / np.sqrt(2.0 * drop)
        period = 4.0 * 0.25 * np.pi * (integrand @ weights)
        omega = 2.0 * np.pi / period
    positive = np.all(moment > 0.0, axis=(1, 2)) & np.isfinite(omega)
    omega = omega[positive]
    low = min(w0, float(np.min(omega))) if omega.size else w0
    high = max(w0, float(np.max(omega))) if omega.size else w0
    par = model.parametric
    variation = 0.0
    if par is not None and par.restoring is not None and positive.any():
        edge = big_a[positive]
        with np.errstate(all="ignore"):
            ratio = np.abs(float(par.amplitude) * np.asarray(par.restoring.moment(edge))
                           / np.asarray(model.restoring.moment(edge)))  # fmt: skip
        variation = float(np.nanmax(ratio)) if np.any(np.isfinite(ratio)) else 0.0
    return low, high, variation


def _damped_bound(model: RollModel, state: Upright) -> tuple[list[Band], int]:
    """For x'' + d1·x' + d2·|x'|·x' + d3·x'³ + R0(x)·(1 + h·cos(We·t)) = 0: the bands beyond
    the range, of even order n, whose rolling ``Upright.reach`` would bring into it, each with
    the frequencies its rolling may reach (``Band.bound``) where the damping that grows with
    the amplitude bounds that amplitude; and the number of frequencies looked at.

    The rolling of amplitude A in tongue n is, by equivalent linearisation, the neutral motion of
    x'' + d_eq(A)·x' + ω(A)²·(1 + h·cos(We·t))·x = 0 (the Mathieu form: the modulation stays h
    at any amplitude), d_eq = d1 + (8/(3π))·d2·ω·A + (3/4)·d3·ω²·A². In τ = ω(A)·t that is the
    equation about upright with the relative damping ζ(A) = d_eq/ω(A) and We/ω(A): its tongue
    n closes where ζ(A) reaches the upright state's ζc = dc/ω0, cosh(dc·T/2) = |Δ| at the crest:
    dc = d1 + (We/π)·ln|ρ| (We at most the band's upper edge, |ρ| the crest's top). As
    ζ(A) >= (8/(3π))·d2·A + (3/4)·d3·ω_min·A² (d1/ω >= 0 left out, ω_min the backbone's least),
    no rolling is of an amplitude above A*, where that bound is ζ* = ``_CLOSING``·ζc: the
    factor for what the linearisation leaves out (in the second tongue, h = 0.4..1, |v|·v:
    DOP853's largest roll is 1.1-1.3 times the amplitude where ζ(A) = ζc, and 0.18-0.39 of A*).

    Up to A*, the rolling lies in the tongue of the frozen equation moved by ω(A)/ω0: with
    y = e^(ζτ/2)·x, y'' + (1 - ζ²/4)·(1 + h'·cos(ν·τ))·y = 0, h' = h/(1 - ζ²/4), unstable only
    where that undamped equation is (|Δ| > 1), which for ζ <= ζ* lies within the undamped
    tongue of h/(1 - ζ*²/4) (tongues widen with h) scaled by √(1 - ζ²/4), down to at most
    √(1 - ζ*²/4); widened by ``_STILL`` either side for the rest.

    Not bounded: a separate R1 (the modulation's share changes with the amplitude), damping
    that is negative or not dissipative (square), ζ* >= 1, an undamped tongue not bracketed by
    the midpoints (in ln We) to its neighbours' centres, or A* beyond the amplitude limit.
    """
    w0 = state.natural_frequency
    damping, par = model.damping, model.parametric
    d1, d2, d3 = float(damping.linear), float(damping.quadratic), float(damping.cubic)
    if (
        par is None
        or par.restoring is not None
        or min(d1, d2, d3) < 0.0
        or float(damping.square) != 0.0
        or not (d2 > 0.0 or d3 > 0.0)
    ):
        return state.bands, 0
    p, q = 8.0 / (3.0 * math.pi) * d2, 0.75 * d3 * state.backbone[0]
    tops = {}  # band -> (A*, ζ*)
    for k, b in enumerate(state.bands):
        # Even tongues only: the factor _CLOSING is measured on the second tongue, and an odd
        # tongue's rolling is looked for by tracing its branches, where a bound saves time only.
        if not b.even or not (b.hi < state.lo or b.lo > state.hi) or not state.reaches(b):
            continue
        target = _CLOSING * (d1 + b.hi / math.pi * math.log(max(b.largest, 1.0))) / w0
        # A*: p·A + q·A² = ζ*
        if q > 0.0:
            top = (-p + math.sqrt(p * p + 4.0 * q * target)) / (2.0 * q)
        else:  # v³ damping with ω_min = 0 (a backbone to the angle of vanishing stability)
            top = target / p if p > 0.0 else math.inf
        if math.isfinite(top) and top < state.amplitude and target < 1.0:
            tops[k] = (top, target)
    if not tops:
        return state.bands, 0
    bands = list(state.bands)
    looked = 0
    for k, (top, target) in tops.items():
        band = bands[k]
        frozen = RollModel(
            restoring=model.restoring,
            parametric=Parametric(float(par.amplitude) / (1.0 - 0.25 * target**2), par.frequency),
        )
        evaluate = _evaluator(frozen)
        # the undamped tongue of h/(1 - ζ*²/4): the roots of |Δ| - 1 about the band's centre,
        # between the midpoints (in ln We) to its neighbours' centres 2·ω0/(n ± 1)
        n = band.order
        centre = math.sqrt(band.lo * band.hi)
        below, above = 2.0 * w0 / math.sqrt(n * (n + 1.0)), 2.0 * w0 / math.sqrt(n * (n - 1.0))
        _, disc = evaluate(np.array([below, centre, above]))
        looked += 3
        fa, fc, fb = np.abs(disc)
        if not (below < band.lo and above > band.hi and fa < 1.0 < fc and fb < 1.0):
            continue
        guess = Band(centre, centre, (below, above), 0.0, False)
        (tongue,), more = _edges([guess], evaluate, 0.0)
        looked += more
        # an edge regula falsi did not move off the centre: the midpoint beyond it
        edge_lo = min(tongue.lo if tongue.lo < centre else below, band.lo)
        edge_hi = max(tongue.hi if tongue.hi > centre else above, band.hi)
        low, high, _ = _backbone(model, top / 0.99)  # sampled up to 0.99 of what it is given
        shift = math.sqrt(1.0 - 0.25 * target * target)
        bound = (edge_lo * low / w0 * shift * math.exp(-_STILL),
                 edge_hi * high / w0 * math.exp(_STILL))  # fmt: skip
        bands[k] = replace(band, bound=bound)
    return bands, looked


def _edges(bands: list[Band], evaluate: Evaluator, d1: float) -> tuple[list[Band], int]:
    """The bands with their ends moved onto the edges of instability between the stable and
    unstable frequencies looked at: the root of the smooth margin |Δ| - cosh(d1·T/2) (> 0
    where |ρ| > 1) by the Illinois variant of regula falsi, all ends at once (to 1e-10 of
    themselves, ``_EDGE_STEPS`` at most), and the number of frequencies looked at.
    """
    pairs = [
        pair for band in bands for pair in ((band.outer[0], band.lo), (band.hi, band.outer[1]))
    ]
    live = [k for k, (a, b) in enumerate(pairs) if a < b]
    edges = [b if k % 2 == 0 else a for k, (a, b) in enumerate(pairs)]  # the unstable end
    looked = 0

    def margin(we: FloatArray) -> FloatArray:
        nonlocal looked
        looked += we.size
        _, disc = evaluate(we)
        with np.errstate(all="ignore"):
            return np.asarray(np.abs(disc) - np.cosh(d1 * np.pi / we))

    if live:
        x = np.array([pairs[k] for k in live], dtype=np.float64)  # (ends, 2): a < b
        g = margin(x.ravel()).reshape(x.shape)
        ok = np.isfinite(g).all(axis=1) & (g[:, 0] * g[:, 1] < 0.0)
        side = np.zeros(len(live), dtype=np.int64)  # the end kept last time (Illinois)
        for _ in range(_EDGE_STEPS):
            going = ok & (x[:, 1] - x[:, 0] > 1e-10 * x[:, 1])
            if not going.any():
                break
            ga, gb = g[going, 0], g[going, 1]
            xa, xb = x[going, 0], x[going, 1]
            new = xb - gb * (xb - xa) / (gb - ga)
            new = np.clip(new, xa, xb)
            gn = margin(new)
            for i, e in enumerate(np.flatnonzero(going).tolist()):
                if not np.isfinite(gn[i]) or gn[i] == 0.0:  # on the edge (or lost): stop there
                    x[e] = new[i]
                    ok[e] = False
                    continue
                keep = 0 if gn[i] * g[e, 1] > 0 else 1  # the end that stays
                x[e, 1 - keep], g[e, 1 - keep] = new[i], gn[i]
                if side[e] == keep + 1:
                    g[e, keep] *= 0.5  # kept twice: halve it (Illinois)
                side[e] = keep + 1
        for j, k in enumerate(live):
            (a, b), (ga, gb) = x[j], g[j]
            if a == b:
                edges[k] = float(a)
            elif ok[j]:  # the secant's root within the last bracket
                edges[k] = float(min(max(a - ga * (b - a) / (gb - ga), a), b))
    out = [replace(b, lo=edges[2 * i], hi=edges[2 * i + 1]) for i, b in enumerate(bands)]
    return out, looked


def _order(lo: float, hi: float, even: bool, w0: float) -> int:
    """The tongue's n: the nearest of its parity to 2·ω0 over its centre frequency."""
    n = 2.0 * w0 / math.sqrt(lo * hi)
    if even:
        return max(2, 2 * round(n / 2.0))
    return max(1, 2 * round((n - 1.0) / 2.0) + 1)


def _bands(grid: FloatArray, rho: ComplexArray, w0: float) -> list[Band]:
    """The runs of the grid where |ρ| > 1 (by more than the multipliers' error, ~1e-9)."""
    unstable = np.abs(rho) > 1.0 + _UNSTABLE
    bands: list[Band] = []
    i = 0
    while i < len(grid):
        if not unstable[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(grid) and unstable[j + 1]:
            j += 1
        part = rho[i : j + 1]
        k = int(np.argmax(np.abs(part)))
        outer = (float(grid[max(i - 1, 0)]), float(grid[min(j + 1, len(grid) - 1)]))
        even = bool(part[k].real > 0.0)
        bands.append(Band(float(grid[i]), float(grid[j]), outer, float(abs(part[k])), even,
                          _order(float(grid[i]), float(grid[j]), even, w0)))  # fmt: skip
        i = j + 1
    return bands


def check_upright(
    state: Upright,
    found: ParametricBranches,
    sweep: int,
    near: float,
    far: float,
    issues: Issues,
) -> None:
    """What parametric branches may be missing, from the upright state's multipliers (``state``)
    and the branches ``found`` (base frequencies: the encounter frequency over ``sweep``): none
    in the range at all, the range starting (ending) inside an instability tongue whose edge
    beyond it (within We = ``near``..``far``) was not found, a band where the upright state is
    unstable that no branch point found accounts for (a tongue of even order, whose rolling the
    odd-harmonic balance does not represent, or one too narrow for the scan of branch points),
    a tongue of even order beyond the range whose rolling may reach it along the backbone, and
    the part of the range below ``LOWEST``·ω0, not looked at.
    """
    lo, hi = state.lo, state.hi
    w0 = state.natural_frequency
    bands = state.within()
    grid = f"{state.looked} frequencies"
    scanned = _joined([(a * sweep, b * sweep) for a, b in found.windows])
    beyond = [b for b in state.bands
              if b.even and (b.hi < lo or b.lo > hi) and state.reaches(b)]  # fmt: skip
    unchecked = state.unchecked
    checked_lo = lo if unchecked is None else unchecked[1]
    if not found.branches:
        if not checked_lo < hi or not state.looked:
            issues.append((ConvergenceWarning,
                           f"no branch of rolling from a tongue edge within We = {scanned} "
                           f"rad/s enters We = {lo:.6g}..{hi:.6g} rad/s, and the upright "
                           "state's stability is not checked there (only within "
                           f"{LOWEST:g}..{HIGHEST:g}·ω0, where R0'(0) > 0): an empty "
                           "curve"))  # fmt: skip
        elif not bands and beyond:
            issues.append((ConvergenceWarning,
                           f"the upright state is stable over We = {checked_lo:.6g}..{hi:.6g} "
                           f"rad/s (|μ| <= {state.top:.6g} < 1 over an encounter period at "
                           f"{grid}) and no branch of rolling from a tongue edge within We = "
                           f"{scanned} rad/s enters it, but {_beyond(state, beyond)}"
                           ": the curve is empty, yet parametric roll at the encounter "
                           "period may be there; simulate it (e.g. rm.parametric_roll, or "
                           "rm.simulate from a large roll)"))  # fmt: skip
        elif not bands:
            issues.append((ConvergenceWarning,
                           f"the upright state is stable over We = {checked_lo:.6g}..{hi:.6g} "
                           f"rad/s (|μ| <= {state.top:.6g} < 1 over an encounter period at "
                           f"{grid}) and no branch of rolling from a tongue edge within We = "
                           f"{scanned} rad/s enters it: no parametric roll found in this "
                           "range (an empty curve)"))  # fmt: skip
        else:
            named = ", ".join(f"{b.lo:.6g}..{b.hi:.6g}" for b in bands)
            issues.append((ConvergenceWarning,
                           f"the upright state is unstable over We = {named} rad/s (|μ| = "
                           f"{max(b.largest for b in bands):.6g} > 1: inside an instability "
                           "tongue), but no branch of rolling from its edges (looked for within "
                           f"We = {scanned} rad/s) enters the range: an empty "
                           "curve; widen the range, or give start=(We, x0, v0) near a rolling "
                           "state (e.g. from rm.parametric_roll)" + _even_note(bands)))  # fmt: skip
    else:
        _check_bands(bands, found, sweep, lo, hi, near, far, grid, issues)
        if beyond:
            issues.append((ConvergenceWarning,
                           f"{_beyond(state, beyond)}: such rolling is missing from the curve; "
                           "simulate it (e.g. rm.parametric_roll, or rm.simulate from a large "
                           "roll)"))  # fmt: skip
    # With no branch and nothing checked, the empty-curve warning above already says so.
    if unchecked is not None and (checked_lo < hi or found.branches):
        part = "the whole range, all" if not checked_lo < hi else "the part of the range"
        issues.append((ConvergenceWarning,
                       f"the upright state's stability is not checked over We = "
                       f"{unchecked[0]:.6g}..{unchecked[1]:.6g} rad/s, {part} "
                       f"below {LOWEST:g}·ω0 = {LOWEST * w0:.6g} rad/s (tongues of order above "
                       f"{round(2.0 / LOWEST)}): a band of parametric roll there that the "
                       "balance does not represent (a tongue of even order, or one of order "
                       "above its harmonics) is not named"))  # fmt: skip


def _check_bands(
    bands: list[Band],
    found: ParametricBranches,
    sweep: int,
    lo: float,
    hi: float,
    near: float,
    far: float,
    grid: str,
    issues: Issues,
) -> None:
    """The warnings for the bands within the range beside the branches found: a range end
    inside a tongue whose edge beyond it was not found, or a band no branch point accounts for.
    """
    points = [p * sweep for p in found.points]
    for band in bands:
        at_lo, at_hi = band.lo <= lo, band.hi >= hi
        for end, at, beyond, side in ((lo, at_lo, found.below, "below"),
                                      (hi, at_hi, found.above, "above")):  # fmt: skip
            if at and not beyond and not band.even:
                edge = f"{near:.6g}..{lo:.6g}" if side == "below" else f"{hi:.6g}..{far:.6g}"
                issues.append((ConvergenceWarning,
                               f"the upright state is unstable at We = {end:.6g} rad/s (|μ| = "
                               f"{band.largest:.6g}: the range's end lies inside an instability "
                               f"tongue) and no tongue edge was found {side} it (within We = "
                               f"{edge} rad/s): rolling branches that leave from there were not "
                               "traced; widen the range, or give start=(We, x0, v0) near a "
                               "rolling state"))  # fmt: skip
        inside = any(band.outer[0] <= p <= band.outer[1] for p in points)
        if band.even or not (inside or (at_lo and found.below) or (at_hi and found.above)):
            issues.append((ConvergenceWarning,
                           f"the upright state is unstable over We = {band.lo:.6g}..{band.hi:.6g}"
                           f" rad/s (|μ| up to {band.largest:.6g} over an encounter period, at "
                           f"{grid}), where no branch point of the balance was found: its "
                           "rolling is missing from the curve" + _even_note([band])))  # fmt: skip


def _beyond(state: Upright, bands: list[Band]) -> str:
    """The tongues of even order beyond the range whose rolling may reach it, described."""
    low, high = state.backbone
    w0 = state.natural_frequency
    if high > w0 * (1 + _BENDS) and low < w0 * (1 - _BENDS):
        bending = "the restoring hardens and softens: it bends both ways"
    elif high > w0 * (1 + _BENDS):
        bending = "hardening: it bends to higher We"
    else:
        bending = "softening: it bends to lower We"
    tongues = ", ".join(
        f"We = {b.lo:.6g}..{b.hi:.6g} rad/s (|μ| up to {b.largest:.6g}: the tongue of order "
        f"n = {b.order}, near 2·ω0/{b.order} = {2.0 * w0 / b.order:.6g} rad/s; its rolling may "
        f"reach about We = {state.reach(b)[0]:.4g}..{state.reach(b)[1]:.4g} rad/s)"
        for b in bands
    )
    return (
        f"the upright state is unstable beyond the range over {tongues}, of even order: the "
        "rolling that grows there has the encounter period, which the balance in odd harmonics "
        "of We/2 does not represent, and follows the backbone We ≈ 2·ω(A)/n "
        f"({bending}; ω(A) = {low:.4g}..{high:.4g} rad/s for A up to {state.amplitude:.4g} "
        "rad) into the range"
    )


def _even_note(bands: list[Band]) -> str:
    """What the warning adds for a tongue of even order (ρ > 1)."""
    even = sorted({b.order for b in bands if b.even})
    if not even:
        return ""
    orders = ", ".join(str(n) for n in even)
    return (
        f" (a tongue of even order, n = {orders}, near We = 2·ω0/n: the motion that grows "
        "there has the encounter period, which the balance in odd harmonics of We/2 does not "
        "represent; simulate it, e.g. with rm.parametric_roll)"
    )


def _joined(windows: list[tuple[float, float]]) -> str:
    """Frequency windows (rad/s), overlapping ones merged, as text."""
    merged: list[list[float]] = []
    for a, b in sorted(windows):
        if merged and a <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], b)
        else:
            merged.append([a, b])
    return ", ".join(f"{a:.6g}..{b:.6g}" for a, b in merged)
