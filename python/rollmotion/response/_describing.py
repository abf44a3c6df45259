"""Guesses for every periodic response at a frequency, from the first-harmonic (describing
function) balance of the forced model.

With x ≈ A·cos(W·t + φ - δ) the restoring and damping moments are replaced by their first
harmonics, the equivalent stiffness and damping

.. math::

    k(A) = \\frac{2}{A}\\,\\overline{R_0(A\\cos θ)\\cos θ}, \\qquad
    d(A, W) = \\frac{2}{A W}\\,\\overline{D(A W \\sin θ)\\sin θ},

and the forced response balances when

.. math::

    F(A, W) = A\\,\\bigl|k(A) - W^2 + i\\,W\\,d(A, W)\\bigr| - M = 0

(Krylov and Bogoliubov's equivalent linearisation; Nayfeh and Mook, *Nonlinear Oscillations*,
1979, §4.1 for the Duffing oscillator, where it is the classical frequency-response equation).
Its roots in A, bracketed on a geometric grid from far below the smallest response to the
amplitude limit, are each coexisting response of the first-harmonic model. Next to a fold two
roots lie closer than the grid's step (about 1 % apart 1 % of W from a fold, the step 3-4 %):
F keeps one sign at the grid points around them and has a local minimum of |F| there. Such a
minimum is refined between its neighbours (successive parabolic interpolation on F itself,
``parabola_vertex``); where F changes sign at the refined point, the two roots are bracketed
on either side of it and solved (Illinois), else a minimum of |F| below ``_NEAR_DOUBLE`` of M
is kept as a near-double root (the frequency lies just beyond the first-harmonic fold, the
true one may lie on its other side). Each root gives the first
harmonic of a guess for Newton's method on the full balance, which converges to the response
the root approximates (a few per cent off for strong nonlinearity, well inside its basin).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ._balance import Balance

__all__ = ["SEARCHED", "parabola_vertex", "response_guesses"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
#: Amplitudes on the grid of F(A, W), samples of θ in the equivalent stiffness and damping, and
#: speed amplitudes V = W·A on which the damping's is interpolated.
_AMPLITUDES, _PHASES, _SPEEDS = 240, 16, 512
#: A local minimum of |F| below this share of M is kept as a (near-double) root.
_NEAR_DOUBLE = 0.1
#: A local minimum of |F| between grid points is refined where the parabola through the grid
#: points predicts it below this share of M (a pair of roots closer than the grid).
_REFINED = 0.5
#: Successive parabolic steps refining such a minimum, and Illinois steps on each root of a pair.
_VERTEX_STEPS, _ROOT_STEPS = 4, 30
#: The share of the amplitude limit searched: an orbit near the angle of vanishing stability is
#: far from a sinusoid (the first-harmonic estimate fails there), and one near 10 rad no roll.
SEARCHED = 0.9


def parabola_vertex(
    before: FloatArray, here: FloatArray, after: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The vertex (s, f(s)) of the parabola through (-1, ``before``), (0, ``here``),
    (1, ``after``), elementwise.

    .. math::

        s = \\frac{f_{-1} - f_1}{2\\,(f_{-1} - 2 f_0 + f_1)}, \\qquad
        f(s) = f_0 - \\frac{(f_1 - f_{-1})^2}{8\\,(f_{-1} - 2 f_0 + f_1)},

    (0, f_0) where the curvature is not positive. At a discrete local minimum
    (f_0 <= f_{-1}, f_0 <= f_1) |s| <= 1/2.
    """
    curvature = before - 2.0 * here + after
    with np.errstate(all="ignore"):
        positive = curvature > 0
        shift = np.where(positive, 0.5 * (before - after) / np.where(positive, curvature, 1.0), 0.0)
        lowest = here - 0.125 * (after - before) ** 2 / np.where(positive, curvature, np.inf)
    return np.asarray(shift), np.asarray(lowest)


class _FirstHarmonic:
    """The impedance k(A) - W^2 + i·W·d(A, W) of the first-harmonic balance, on the amplitude
    grid and between its points: k(A) by ``_PHASES`` samples of θ, the damping's first
    harmonic, which depends on the speed amplitude V = W·A alone, on a grid of ``_SPEEDS``
    speed amplitudes over ``speeds`` and interpolated in ln V.
    """

    def __init__(self, balance: Balance, speeds: FloatArray) -> None:
        terms = balance.terms
        theta = 2.0 * np.pi * (np.arange(_PHASES) + 0.5) / _PHASES
        self.cos, sin = np.cos(theta), np.sin(theta)
        self.restoring = terms.restoring
        grid = np.geomspace(float(np.min(speeds)), float(np.max(speeds)) * (1 + 1e-12), _SPEEDS)
        with np.errstate(all="ignore"):  # beyond a table or overflowing: no root there
            self.per_speed = 2.0 * np.mean(terms.damping(grid[:, None] * sin) * sin, axis=1) / grid
        self.log_grid = np.log(grid)

    def stiffness(self, amplitude: FloatArray) -> FloatArray:
        """k(A) = (2/A)·mean(R(A·cos θ)·cos θ) at each amplitude."""
        with np.errstate(all="ignore"):
            restoring = self.restoring(amplitude[:, None] * self.cos)
            return np.asarray(2.0 * np.mean(restoring * self.cos, axis=1) / amplitude)

    def damping(self, speed: FloatArray) -> FloatArray:
        """d(V) = (2/V)·mean(D(V·sin θ)·sin θ) at each speed amplitude V, interpolated."""
        with np.errstate(all="ignore"):
            return np.asarray(np.interp(np.log(speed), self.log_grid, self.per_speed))

    def impedance(self, amplitude: FloatArray, wave: FloatArray) -> NDArray[np.complex128]:
        """k(A) - W^2 + i·W·d(A, W) at each pair (A, W)."""
        with np.errstate(all="ignore"):
            damping = self.damping(wave * amplitude)
            return np.asarray(self.stiffness(amplitude) - wave**2 + 1j * wave * damping)

    def residual(self, amplitude: FloatArray, wave: FloatArray, m: float) -> FloatArray:
        """F(A, W) = A·|k(A) - W^2 + i·W·d(A, W)| - M at each pair (A, W)."""
        with np.errstate(all="ignore"):
            return np.asarray(amplitude * np.abs(self.impedance(amplitude, wave)) - m)


def _close_pairs(
    f: FloatArray, amplitude: FloatArray, wave: FloatArray, m: float, model: _FirstHarmonic
) -> tuple[IntArray, FloatArray, IntArray, FloatArray]:
    """The roots of F(A, W) that lie between three grid points where F keeps its sign: the
    pairs (their rows and amplitudes, (k, 2)) and the near-double roots (rows and the amplitude
    of the least |F|, below ``_NEAR_DOUBLE``·M, where no sign change was found).

    At a discrete local minimum of g = sign(F)·F (g_{j-1} >= g_j <= g_{j+1}, all > 0) whose
    parabola (``parabola_vertex``) dips below ``_REFINED``·M, the minimum is refined by
    successive parabolic interpolation in ln A on g itself, evaluated exactly at each vertex,
    the three points bracketing the minimum throughout; where g <= 0 at a vertex the roots are
    those of F on either side of it, by the Illinois method.
    """
    empty = np.zeros(0, np.int64)
    if f.shape[1] < 3:
        return empty, np.zeros((0, 2)), empty, np.zeros(0)
    sign = np.sign(f[:, 1:-1])
    with np.errstate(invalid="ignore"):
        g0, g1, g2 = sign * f[:, :-2], sign * f[:, 1:-1], sign * f[:, 2:]
        local = (g0 > 0) & (g1 > 0) & (g2 > 0) & (g1 <= g0) & (g1 <= g2)
    _, lowest = parabola_vertex(g0, g1, g2)
    rows, cols = np.nonzero(local & np.isfinite(lowest) & (lowest < _REFINED * m))
    if len(rows) == 0:
        return empty, np.zeros((0, 2)), empty, np.zeros(0)
    s, w = sign[rows, cols], wave[rows]
    log_a = np.log(amplitude)
    x0, x1, x2 = log_a[cols], log_a[cols + 1], log_a[cols + 2]
    y0, y1, y2 = g0[rows, cols], g1[rows, cols], g2[rows, cols]
    left, right = x0.copy(), x2.copy()
    crossed = np.zeros(len(rows), dtype=bool)
    at = x1.copy()
    for _ in range(_VERTEX_STEPS):
        with np.errstate(all="ignore"):
            p, q = (x1 - x0) * (y1 - y2), (x1 - x2) * (y1 - y0)
            vertex = x1 - 0.5 * ((x1 - x0) * p - (x1 - x2) * q) / (p - q)
        active = ~crossed & np.isfinite(vertex) & (vertex > x0) & (vertex < x2) & (vertex != x1)
        if not active.any():
            break
        vertex = np.where(active, vertex, x1)
        value = s * model.residual(np.exp(vertex), w, m)
        active &= np.isfinite(value)
        dipped = active & (value <= 0.0)
        crossed |= dipped
        at = np.where(dipped, vertex, at)
        # the bracketing triple (x0 < x1 < x2, y1 the lowest) narrowed around the new point
        keep = active & ~dipped
        on_left, lower = vertex < x1, value < y1
        new_x0 = np.where(on_left, np.where(lower, x0, vertex), np.where(lower, x1, x0))
        new_x2 = np.where(on_left, np.where(lower, x1, x2), np.where(lower, x2, vertex))
        new_y0 = np.where(on_left, np.where(lower, y0, value), np.where(lower, y1, y0))
        new_y2 = np.where(on_left, np.where(lower, y1, y2), np.where(lower, y2, value))
        x1, y1 = np.where(keep & lower, vertex, x1), np.where(keep & lower, value, y1)
        x0, x2 = np.where(keep, new_x0, x0), np.where(keep, new_x2, x2)
        y0, y2 = np.where(keep, new_y0, y0), np.where(keep, new_y2, y2)
    double = ~crossed & (y1 <= _NEAR_DOUBLE * m)
    double_rows, double_at = rows[double], np.exp(x1[double])
    rows, w = rows[crossed], w[crossed]
    left, right, at = left[crossed], right[crossed], at[crossed]
    # both roots of each pair in one call: (left, at) and (at, right)
    roots = _illinois(model, np.tile(w, 2), m, np.concatenate([left, at]),
                      np.concatenate([at, right]))  # fmt: skip
    return rows, np.exp(roots.reshape(2, -1).T), double_rows, double_at


def _illinois(
    model: _FirstHarmonic, w: FloatArray, m: float, a: FloatArray, b: FloatArray
) -> FloatArray:
    """The root in ln A of F(·, w) on each bracket [a, b] (F of opposite signs at its ends, or
    0 at one), by the Illinois variant of regula falsi, to 1e-10 in ln A (the first-harmonic
    balance itself is a few per cent off the response).
    """
    fa = model.residual(np.exp(a), w, m)
    fb = model.residual(np.exp(b), w, m)
    for _ in range(_ROOT_STEPS):
        with np.errstate(all="ignore"):
            c = b - fb * (b - a) / (fb - fa)
        c = np.where(np.isfinite(c) & (c >= np.minimum(a, b)) & (c <= np.maximum(a, b)), c,
                     0.5 * (a + b))  # fmt: skip
        fc = model.residual(np.exp(c), w, m)
        # the root between b and c: a takes b's place; else a stays, its value halved
        # (Illinois), so that it moves too
        across = fc * fb < 0.0
        a, fa = np.where(across, b, a), np.where(across, fb, 0.5 * fa)
        b, fb = c, fc
        if np.all((np.abs(b - a) <= 1e-10) | (fb == 0.0)):
            break
    return np.asarray(b)


def _sign_changes(
    f: FloatArray, impedance: NDArray[np.complex128]
) -> tuple[IntArray, FloatArray, NDArray[np.complex128]]:
    """The roots of F bracketed by grid points (F = 0 at one, or of opposite signs at two
    neighbours): their rows, positions on the grid (index + the share s of the step, by
    linear interpolation of F) and impedances interpolated there.
    """
    finite = np.isfinite(f)
    a, b = f[:, :-1], f[:, 1:]
    crossing = finite[:, :-1] & finite[:, 1:] & ((a == 0.0) | (a * b < 0.0))
    rows, cols = np.nonzero(crossing)
    with np.errstate(all="ignore"):
        s = a[rows, cols] / (a[rows, cols] - b[rows, cols])
    s = np.where(np.isfinite(s), s, 0.0)
    at_root = impedance[rows, cols] + s * (impedance[rows, cols + 1] - impedance[rows, cols])
    return rows, cols + s, np.asarray(at_root)


def response_guesses(
    balance: Balance, w: FloatArray, limit: float
) -> list[list[tuple[FloatArray, bool]]]:
    """For each base frequency of ``w``, a guess per root of F(A, W) with A below
    ``SEARCHED``·``limit`` (rad), smallest amplitude first (W = p·ω, p the wave moment's
    harmonic of the base frequency): the kept coefficients and whether the root is a simple one
    (a sign change of F, also between grid points, not a local minimum of |F|). Empty lists
    without a wave moment.
    """
    terms = balance.terms
    m = abs(terms.forcing_amplitude)
    w = np.atleast_1d(np.asarray(w, dtype=np.float64))
    if m == 0.0 or not limit > 0:
        return [[] for _ in w]
    p = terms.forcing_harmonic
    wave = p * w
    c1 = abs(float(terms.restoring_slope(np.zeros(1))[0]))
    d1 = abs(float(terms.damping_slope(np.zeros(1))[0]))
    smallest = 0.05 * m / (c1 + float(np.max(wave)) ** 2 + d1 * float(np.max(wave)) + 1e-300)
    top = SEARCHED * limit
    amplitude = np.geomspace(min(smallest, 0.5 * top), top, _AMPLITUDES)
    speed = (wave[:, None] * amplitude).ravel()
    model = _FirstHarmonic(balance, speed)
    with np.errstate(all="ignore"):  # beyond a table or overflowing: no root there
        damping = model.damping(speed).reshape(len(w), -1)
        impedance: NDArray[np.complex128] = np.asarray(
            model.stiffness(amplitude) - wave[:, None] ** 2 + 1j * wave[:, None] * damping
        )  # (n_w, n_a)
        f = amplitude * np.abs(impedance) - m
    rows, position, at_root = _sign_changes(f, impedance)
    # the roots between grid points where F keeps its sign (next to a fold): a pair of simple
    # ones, or a near-double one, each with its impedance there
    pair_rows, pairs, double_rows, doubles = _close_pairs(f, amplitude, wave, m, model)
    close = np.concatenate([pairs.ravel(), doubles])
    close_rows = np.concatenate([np.repeat(pair_rows, 2), double_rows])
    every_row = np.concatenate([rows, close_rows])
    every_impedance = np.concatenate([at_root, model.impedance(close, wave[close_rows])])
    every_simple = np.concatenate([np.ones(len(rows) + 2 * len(pair_rows), bool),
                                   np.zeros(len(double_rows), bool)])  # fmt: skip
    # smallest amplitude first (the position on the grid, in steps of ln A)
    step = math.log(amplitude[1] / amplitude[0])
    order = np.lexsort((np.concatenate([position, np.log(close / amplitude[0]) / step]),
                        every_row))  # fmt: skip
    phase = complex(math.cos(terms.forcing_phase), math.sin(terms.forcing_phase))
    response = m * phase / every_impedance[order]
    at = [j for j, k in enumerate(balance.orders) if k == p]
    out: list[list[tuple[FloatArray, bool]]] = [[] for _ in w]
    for row, r, simple in zip(every_row[order], response, every_simple[order]):
        c = np.zeros(balance.size)
        if at:
            c[at[0]] = r.real
            if len(at) > 1:
                c[at[1]] = -r.imag
        out[int(row)].append((c, bool(simple)))
    return out
