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
amplitude limit, are each coexisting response of the first-harmonic model; near-double roots (a
frequency next to a fold) are kept from the local minima of |F|. Each root gives the first
harmonic of a guess for Newton's method on the full balance, which converges to the response
the root approximates (a few per cent off for strong nonlinearity, well inside its basin).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ._balance import Balance

__all__ = ["SEARCHED", "response_guesses"]

FloatArray = NDArray[np.float64]
#: Amplitudes on the grid of F(A, W), samples of θ in the equivalent stiffness and damping, and
#: speed amplitudes V = W·A on which the damping's is interpolated.
_AMPLITUDES, _PHASES, _SPEEDS = 240, 16, 512
#: A local minimum of |F| below this share of M is kept as a (near-double) root.
_NEAR_DOUBLE = 0.05
#: The share of the amplitude limit searched: an orbit near the angle of vanishing stability is
#: far from a sinusoid (the first-harmonic estimate fails there), and one near 10 rad no roll.
SEARCHED = 0.9


def response_guesses(
    balance: Balance, w: FloatArray, limit: float
) -> list[list[tuple[FloatArray, bool]]]:
    """For each base frequency of ``w``, a guess per root of F(A, W) with A below
    ``SEARCHED``·``limit`` (rad), smallest amplitude first (W = p·ω, p the wave moment's
    harmonic of the base frequency): the kept coefficients and whether the root is a simple one
    (a sign change of F, not a local minimum of |F|). Empty lists without a wave moment.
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
    theta = 2.0 * np.pi * (np.arange(_PHASES) + 0.5) / _PHASES
    cos, sin = np.cos(theta), np.sin(theta)
    with np.errstate(all="ignore"):  # beyond a table or overflowing: no root there
        restoring = terms.restoring(amplitude[:, None] * cos)
        stiffness = 2.0 * np.mean(restoring * cos, axis=1) / amplitude
        # the damping's first harmonic depends on the speed amplitude V = W·A alone: on a
        # grid of V, interpolated in ln V
        speed = (wave[:, None] * amplitude).ravel()
        grid = np.geomspace(float(np.min(speed)), float(np.max(speed)) * (1 + 1e-12), _SPEEDS)
        per_speed = 2.0 * np.mean(terms.damping(grid[:, None] * sin) * sin, axis=1) / grid
        damping = np.interp(np.log(speed), np.log(grid), per_speed).reshape(len(w), -1)
        impedance = stiffness - wave[:, None] ** 2 + 1j * wave[:, None] * damping  # (n_w, n_a)
        f = amplitude * np.abs(impedance) - m
    finite = np.isfinite(f)
    a, b = f[:, :-1], f[:, 1:]
    both = finite[:, :-1] & finite[:, 1:]
    crossing = both & ((a == 0.0) | (a * b < 0.0))
    # a local minimum of |F| near 0 without a sign change: a near-double root (next to a fold)
    here, before = np.abs(a[:, 1:]), np.abs(f[:, :-2])
    small = both[:, 1:] & finite[:, :-2] & (here <= _NEAR_DOUBLE * m)
    lowest = (here < before) & (here <= np.abs(b[:, 1:])) & (f[:, :-2] * a[:, 1:] > 0.0)
    minimum = np.zeros_like(crossing)
    minimum[:, 1:] = small & lowest & ~crossing[:, 1:]
    rows, cols = np.nonzero(crossing | minimum)
    with np.errstate(all="ignore"):
        s = np.where(crossing[rows, cols], a[rows, cols] / (a[rows, cols] - b[rows, cols]), 0.0)
    s = np.where(np.isfinite(s), s, 0.0)
    at_root = impedance[rows, cols] + s * (impedance[rows, cols + 1] - impedance[rows, cols])
    phase = complex(math.cos(terms.forcing_phase), math.sin(terms.forcing_phase))
    response = m * phase / at_root
    at = [j for j, k in enumerate(balance.orders) if k == p]
    out: list[list[tuple[FloatArray, bool]]] = [[] for _ in w]
    for row, r, simple in zip(rows, response, crossing[rows, cols]):
        c = np.zeros(balance.size)
        if at:
            c[at[0]] = r.real
            if len(at) > 1:
                c[at[1]] = -r.imag
        out[int(row)].append((c, bool(simple)))
    return out
