"""Pseudo-arclength continuation of the harmonic-balance solutions g(c, ω) = 0 in ω.

Keller's method (Keller 1977; Allgower and Georg, *Introduction to Numerical Continuation
Methods*, SIAM 2003, ch. 2): with the unknowns z = (c, ω) scaled to z_s = z / scale,

.. math::

    \\text{predictor } z_s^{(0)} = z_{s,i} + Δs\\, t_i, \\qquad
    \\text{corrector } g(z) = 0,\\quad t_i·(z_s - z_{s,i}) = Δs \\ \\text{(Newton)},

    \\text{tangent } [\\,∂g/∂z_s;\\ t_i^T\\,]\\, t_{i+1} = [0; 1],\\ \\text{normalised},

so the curve is followed through its folds (where ∂g/∂c is singular but the bordered matrix is
not) without a restart. The step grows after corrections of few iterations and shrinks after
slow or failed ones, when the tangent turns by more than ``MAX_TURN``, or when the corrector
moves the point further than ``MAX_DRIFT`` of the step from the predictor (it would land on
another branch: a jump, not the curve followed). A fold lies where the
ω component of the tangent changes sign; it is refined by the secant method on that component
along the arc, to ~1e-12 in the tangent (so the fold frequency to rounding).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
#: g, ∂g/∂c, ∂g/∂ω at (c, ω)
Residual = Callable[[FloatArray, float], tuple[FloatArray, FloatArray, FloatArray]]

__all__ = ["Arc", "Continuation", "newton_at"]

MAX_TURN = 0.25  # rad between successive tangents: resolves folds, avoids branch jumps
#: The farthest the corrector may move a point from its predictor, in steps: on a smooth curve
#: it moves ~MAX_TURN/2 of one; much further and it has converged onto another branch.
MAX_DRIFT = 0.5
MAX_ITERATIONS = 10
STEP_TOL = 1e-11  # largest Newton update accepted as converged, in scaled units
RESIDUAL_TOL = 1e-10  # largest |g| accepted, relative to the size of the balancing terms


@dataclass
class Arc:
    """Accepted points of the continuation, in order, with what happened at the end."""

    z: list[FloatArray] = field(default_factory=list)
    tangent: list[FloatArray] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)
    #: 'range' (left the frequency range), 'amplitude' (passed the amplitude limit), 'table'
    #: (passed the last angle of a GZ table), 'closed' (returned to its start: an isola),
    #: 'points' (max_points reached), 'stalled' (the corrector failed at the smallest step),
    #: or another reason the caller's ``stop`` names
    end: str = ""
    #: (index i, fold z, tangent there): a fold between points i and i + 1
    folds: list[tuple[int, FloatArray]] = field(default_factory=list)


def newton_at(
    residual: Residual,
    scale_of: Callable[[FloatArray, float], float],
    c: FloatArray,
    w: float,
    max_iterations: int = 40,
) -> tuple[FloatArray, bool, int]:
    """Solves g(c, ω) = 0 for c at fixed ω by Newton's method with backtracking."""
    c = np.array(c, dtype=np.float64)
    g, jac, _ = residual(c, w)
    norm = float(np.max(np.abs(g)))
    for iteration in range(1, max_iterations + 1):
        try:
            step = np.linalg.solve(jac, -g)
        except np.linalg.LinAlgError:
            return c, False, iteration
        factor = 1.0
        while True:
            trial = c + factor * step
            g_trial, jac_trial, _ = residual(trial, w)
            trial_norm = float(np.max(np.abs(g_trial)))
            if np.isfinite(trial_norm) and (trial_norm < norm or factor < 1e-3):
                break
            factor *= 0.5
        c, g, jac, norm = trial, g_trial, jac_trial, trial_norm
        size = max(float(np.max(np.abs(c))), 1e-300)
        if float(
            np.max(np.abs(factor * step))
        ) <= STEP_TOL * size and norm <= RESIDUAL_TOL * scale_of(c, w):
            return c, True, iteration
    return c, False, max_iterations


class Continuation:
    """Follows g(c, ω) = 0 from a solution, in the scaled coordinates ``z / scale``."""

    def __init__(
        self,
        residual: Residual,
        scale_of: Callable[[FloatArray, float], float],
        scale: FloatArray,
        *,
        step: float,
        min_step: float,
        max_step: float,
    ) -> None:
        self.residual = residual
        self.scale_of = scale_of
        self.scale = np.asarray(scale, dtype=np.float64)
        self.step = step
        self.min_step = min_step
        self.max_step = max_step
        self.evaluations = 0

    # -- pieces --------------------------------------------------------------------------------
    def _jacobian(self, z: FloatArray) -> tuple[FloatArray, FloatArray]:
        self.evaluations += 1
        g, jac_c, jac_w = self.residual(z[:-1], float(z[-1]))
        return g, np.column_stack([jac_c, jac_w]) * self.scale

    def tangent(
        self, z: FloatArray, previous: FloatArray, jac: FloatArray | None = None
    ) -> FloatArray:
        """The unit tangent at z (scaled), oriented along ``previous`` (``jac``: the scaled
        Jacobian at z, when the corrector has it already).
        """
        if jac is None:
            _, jac = self._jacobian(z)
        bordered = np.vstack([jac, previous])
        rhs = np.zeros(len(previous))
        rhs[-1] = 1.0
        t = np.linalg.solve(bordered, rhs)
        return np.asarray(t / float(np.linalg.norm(t)), dtype=np.float64)

    def correct(
        self, z_from: FloatArray, t: FloatArray, ds: float
    ) -> tuple[FloatArray | None, FloatArray | None, int]:
        """The solution at arclength ds from ``z_from`` along ``t`` (pseudo-arclength Newton),
        the scaled Jacobian there and the iterations taken (None, None, n where it failed).

        Converged when the update, or the error left after it as quadratic convergence
        predicts it (|Δk|³ / |Δk-1|²), is below ``STEP_TOL`` and the residual at the point is
        below ``RESIDUAL_TOL`` of the balancing terms.
        """
        zs_from = z_from / self.scale
        zs = zs_from + ds * t
        previous, done = math.inf, False
        for iteration in range(1, MAX_ITERATIONS + 2):
            z = zs * self.scale
            g, jac = self._jacobian(z)
            if done:
                if float(np.max(np.abs(g))) <= RESIDUAL_TOL * self.scale_of(z[:-1], z[-1]):
                    return z, jac, iteration - 1
                done = False
            if iteration > MAX_ITERATIONS:
                break
            arc = float(t @ (zs - zs_from)) - ds
            try:
                delta = np.linalg.solve(np.vstack([jac, t]), -np.append(g, arc))
            except np.linalg.LinAlgError:
                return None, None, iteration
            if not np.all(np.isfinite(delta)):
                return None, None, iteration
            zs = zs + delta
            size = float(np.max(np.abs(delta)))
            limit = STEP_TOL * max(1.0, float(np.max(np.abs(zs))))
            done = size <= limit or size**3 <= limit * previous**2
            previous = size
        return None, None, MAX_ITERATIONS

    # -- the curve -----------------------------------------------------------------------------
    def run(
        self,
        z0: FloatArray,
        t0: FloatArray,
        *,
        stop: Callable[[FloatArray, FloatArray], str],
        max_points: int,
        closes_at: FloatArray | None = None,
        max_step_at: Callable[[FloatArray, FloatArray], float] | None = None,
    ) -> Arc:
        """Accepted points from (z0, t0) until ``stop(z, previous)`` names a reason (non-empty)
        or the curve returns to ``closes_at`` (then ``end == 'closed'``). A stop named
        ``'upright'`` or ``'table'`` ends the arc before the fold test of its last step (a
        branch that returns to the upright state turns there in ω without a fold; an orbit past
        a GZ table's last angle is not one of the model). A fold in the last step of an arc
        that left the range (``'range'``) is kept only where ``stop`` finds it inside; a step
        that rounds a fold beyond the range and comes back into it ends the arc (``'range'``)
        with the fold as its last point. ``max_step_at(z, t)``: the longest step from z along
        the tangent t, where it is shorter than ``max_step`` (finer steps in one part of the
        curve). An arc that
        closes on its own start (z0) with the tangent's ω component of the other sign there than
        at its last point turned at a fold between the two: it is refined and recorded as
        between the last point and the start (``_seam_fold``).
        """
        arc = Arc(z=[np.asarray(z0, dtype=np.float64)], tangent=[t0], iterations=[0])
        ds = self._capped(self.step, arc.z[0], t0, max_step_at)
        travelled = 0.0
        while True:
            z, t = arc.z[-1], arc.tangent[-1]
            new, t_new, iterations = self._step(z, t, ds)
            if new is None or t_new is None:
                if ds <= self.min_step:
                    arc.end = "stalled"
                    return arc
                ds = max(0.5 * ds, self.min_step)
                continue
            travelled += ds
            if closes_at is not None and travelled > 4.0 * ds and self._passes(z, new, closes_at):
                arc.end = "closed"
                if np.array_equal(closes_at, arc.z[0]):
                    self._seam_fold(arc, ds, new, t_new)
                return arc
            arc.z.append(new)
            arc.tangent.append(t_new)
            arc.iterations.append(iterations)
            reason = stop(new, z)
            if reason in ("upright", "table"):
                arc.end = reason
                return arc
            if np.sign(t_new[-1]) != np.sign(t[-1]) and t[-1] != 0.0:
                fold = self.refine_fold(z, t, ds)
                outside = stop(fold, z) == "range"
                if outside and not reason:
                    # the step rounded a fold just beyond the range and came back into it, on
                    # the fold's other side: the arc left the range at the fold, which ends it
                    # in place of the point (else it would follow the other side back through
                    # the range, a branch traced already or to be traced from the end)
                    arc.z[-1] = fold
                    reason = "range"
                # a corrected point beyond the range ends the arc; a fold found on the way
                # there counts only where it lies inside the range
                elif reason != "range" or not outside:
                    arc.folds.append((len(arc.z) - 2, fold))
            if reason:
                arc.end = reason
                return arc
            if len(arc.z) >= max_points:
                arc.end = "points"
                return arc
            growth = {1: 1.6, 2: 1.6, 3: 1.3, 4: 1.0}.get(iterations, 0.6)
            ds = self._capped(min(ds * growth, self.max_step), new, t_new, max_step_at)

    def _capped(
        self,
        ds: float,
        z: FloatArray,
        t: FloatArray,
        max_step_at: Callable[[FloatArray, FloatArray], float] | None,
    ) -> float:
        """The step ds from z along t, no longer than ``max_step_at`` says, no shorter than
        ``min_step``.
        """
        if max_step_at is not None:
            ds = min(ds, max_step_at(z, t))
        return max(ds, self.min_step)

    def _step(
        self, z: FloatArray, t: FloatArray, ds: float
    ) -> tuple[FloatArray | None, FloatArray | None, int]:
        """One predictor-corrector step of length ds: the new point and tangent, or None where
        the corrector failed, the tangent turned by more than ``MAX_TURN`` (accepted at the
        smallest step) or the point landed further than ``MAX_DRIFT·ds`` from its predictor
        (never accepted: a jump to another branch).
        """
        new, jac, iterations = self.correct(z, t, ds)
        if new is None:
            return None, None, iterations
        predicted = z / self.scale + ds * t
        if float(np.linalg.norm(new / self.scale - predicted)) > MAX_DRIFT * ds:
            return None, None, iterations
        t_new = self.tangent(new, t, jac)
        if float(t_new @ t) < math.cos(MAX_TURN) and ds > self.min_step:
            return None, None, iterations
        return new, t_new, iterations

    def _seam_fold(self, arc: Arc, ds: float, new: FloatArray, t_new: FloatArray) -> None:
        """The fold where an arc that closed on its start turned between its last point and the
        start (the ω components of the tangents there differ in sign: an isola seeded just
        beside its own fold), refined and recorded between the last point and the start, which
        the caller appends. The bracket's far end is the closing step's point where its tangent
        has turned, else the point along the last tangent nearest the start.
        """
        z, t, start = arc.z[-1], arc.tangent[-1], arc.z[0]
        if float(t[-1]) * float(arc.tangent[0][-1]) >= 0.0:
            return
        reach = ds
        if np.sign(t_new[-1]) == np.sign(t[-1]):
            reach = float(t @ ((start - z) / self.scale))
            point, jac, _ = self.correct(z, t, reach) if reach > 0.0 else (None, None, 0)
            if point is None or np.sign(self.tangent(point, t, jac)[-1]) == np.sign(t[-1]):
                return
        arc.folds.append((len(arc.z) - 1, self.refine_fold(z, t, reach)))

    def _passes(self, a: FloatArray, b: FloatArray, target: FloatArray) -> bool:
        """Whether the segment a-b passes within a tenth of its length of ``target``."""
        a_s, b_s, p = a / self.scale, b / self.scale, target / self.scale
        segment = b_s - a_s
        length2 = float(segment @ segment)
        if length2 == 0.0:
            return False
        s = min(max(float((p - a_s) @ segment) / length2, 0.0), 1.0)
        return float(np.linalg.norm(a_s + s * segment - p)) <= 0.1 * math.sqrt(length2)

    def refine_fold(self, z: FloatArray, t: FloatArray, ds: float) -> FloatArray:
        """The point between z and the next accepted one (arclength ds along t) where the ω
        component of the tangent vanishes: secant steps on it, bracketed (Illinois).
        """
        lo, hi = 0.0, ds
        f_lo, f_hi = float(t[-1]), None
        point_hi, jac, _ = self.correct(z, t, hi)
        if point_hi is None:
            return z
        f_hi = float(self.tangent(point_hi, t, jac)[-1])
        point, _ = self.bracketed(
            z, t, (lo, hi), (f_lo, f_hi),
            lambda point, jac: float(self.tangent(point, t, jac)[-1]),
            lambda f, width: abs(f) <= 1e-13 or width <= 1e-14 * ds,
        )  # fmt: skip
        return point_hi if point is None else point

    def bracketed(
        self,
        z: FloatArray,
        t: FloatArray,
        bracket: tuple[float, float],
        values: tuple[float, float],
        value: Callable[[FloatArray, FloatArray], float],
        done: Callable[[float, float], bool],
    ) -> tuple[FloatArray | None, bool]:
        """The point at arclength s from z along t, s in ``bracket`` = (lo, hi), where
        f = ``value``(point, its Jacobian) = 0, f(lo), f(hi) = ``values`` of opposite signs:
        secant steps, bracketed (Illinois), until ``done``(f, hi - lo). Returns the last point
        corrected (None if none) and whether the corrector held throughout.
        """
        (lo, hi), (f_lo, f_hi) = bracket, values
        best, side = None, 0
        for _ in range(60):
            s = hi - f_hi * (hi - lo) / (f_hi - f_lo) if f_hi != f_lo else 0.5 * (lo + hi)
            if not lo < s < hi:
                s = 0.5 * (lo + hi)
            point, jac, _ = self.correct(z, t, s)
            if point is None or jac is None:
                return best, False
            f, best = value(point, jac), point
            if done(f, hi - lo):
                break
            # the end that stays twice in a row has its value halved (Illinois), so it moves
            if np.sign(f) == np.sign(f_lo):
                lo, f_lo = s, f
                if side == -1:
                    f_hi *= 0.5
                side = -1
            else:
                hi, f_hi = s, f
                if side == 1:
                    f_lo *= 0.5
                side = 1
        return best, True
