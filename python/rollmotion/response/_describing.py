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
#: Amplitudes on the grid of F(A, W) and samples of θ in the equivalent stiffness and damping.
_AMPLITUDES, _PHASES = 240, 16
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
        speed = (wave[:, None] * amplitude)[:, :, None]  # (n_w, n_a, 1)
        damping = 2.0 * np.mean(terms.damping(speed * sin) * sin, axis=2) / speed[:, :, 0]
        impedance = stiffness - wave[:, None] ** 2 + 1j * wave[:, None] * damping  # (n_w, n_a)
        f = amplitude * np.abs(impedance) - m
    out: list[list[tuple[FloatArray, bool]]] = []
    phase = complex(math.cos(terms.forcing_phase), math.sin(terms.forcing_phase))
    at = [j for j, k in enumerate(balance.orders) if k == p]
    for row, z in zip(f, impedance):
        roots: list[tuple[complex, bool]] = []
        for i in range(len(row) - 1):
            a, b = row[i], row[i + 1]
            if not (math.isfinite(a) and math.isfinite(b)):
                continue
            if a == 0.0 or a * b < 0.0:
                roots.append((_lerp(z, i, a / (a - b) if a != b else 0.0), True))
            elif (
                i > 0
                and abs(a) <= _NEAR_DOUBLE * m
                and abs(a) < abs(row[i - 1])
                and (abs(a) <= abs(b) and row[i - 1] * a > 0.0)
            ):
                roots.append((complex(z[i]), False))  # |F| has a minimum near 0: near-double
        guesses = []
        for impedance_at, simple in roots:
            response = m * phase / impedance_at
            c = np.zeros(balance.size)
            if at:
                c[at[0]] = response.real
                if len(at) > 1:
                    c[at[1]] = -response.imag
            guesses.append((c, simple))
        out.append(guesses)
    return out


def _lerp(z: NDArray[np.complex128], i: int, s: float) -> complex:
    return complex(z[i] + s * (z[i + 1] - z[i]))
