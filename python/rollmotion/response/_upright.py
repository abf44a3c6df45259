"""The upright state's stability over a range of encounter frequencies, from its Floquet
multipliers on a grid: where parametric roll may grow that the response curve has no branch for.

The upright state x = 0 of ``x'' + D(x') + R0(x)·(1 + a·cos(We·t + pe)) = 0`` (or R0 + a·cos·R1)
is unstable where the linear Mathieu equation ``x'' + d1·x' + (k0 + k1·cos(We·t))·x = 0`` has a
Floquet multiplier ρ over one encounter period outside the unit circle (the instability
tongues, at We ≈ 2·ω0/n). ρ < -1 in the tongues of odd order n, where the growing motion has
twice the encounter period (the principal one, n = 1, at We ≈ 2·ω0), which the odd-harmonic
balance represents; ρ > +1 in those of even order (n = 2 at We ≈ ω0), where it has the
encounter period, which the balance in harmonics of We/2 leaves out. Outside the tongues the
multipliers are a complex pair of modulus e^(-d1·T/2), T = 2π/We (Liouville); inside, or near, a
tongue they are real, one larger. The multipliers come from rm.stability_chart's batch kernel
on a geometric grid, refined around each local maximum of |ρ|·e^(d1·T/2) among the real ones,
so that a band narrower than the grid's spacing is still found (Nayfeh and Mook, *Nonlinear
Oscillations*, 1979, §5.7; Kovacic, Rand and Sah, Appl. Mech. Rev. 70, 2018).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..models import RollModel

__all__ = ["HIGHEST", "LOWEST", "Band", "unstable_bands"]

FloatArray = NDArray[np.float64]
#: The grid's spacing in ln We, from the relative stiffness variation h: h²/8 (the second
#: tongue's width is about h²/4), kept within these bounds.
_FINEST, _COARSEST = 5e-4, 0.01
#: The encounter frequencies looked at, in ω0: below, the tongues are of order above 8 (of
#: width ~h^8); above, there are none (and rm.stability_chart's ratios end at 1000).
LOWEST, HIGHEST = 0.25, 1000.0
#: The most frequencies on the grid.
_MOST = 800
#: Sub-grid points and rounds of the refinement around a local maximum.
_SUB, _ROUNDS = 16, 3
#: |ρ| above e^(-d1·T/2) by this share: a real pair (near or inside a tongue).
_REAL = 1e-6


@dataclass(frozen=True)
class Band:
    """Encounter frequencies (rad/s) where the upright state is unstable: from ``lo`` to
    ``hi`` (the grid's first and last unstable frequencies), between ``outer`` (the stable
    frequencies of the grid next to them, or the range's ends), the largest |ρ| and whether
    the growing motion has the encounter period (``even``: a tongue of even order, ρ > 1).
    """

    lo: float
    hi: float
    outer: tuple[float, float]
    largest: float
    even: bool


def unstable_bands(model: RollModel, lo: float, hi: float) -> tuple[list[Band], int, float]:
    """The bands of [lo, hi] (encounter frequencies, rad/s) where the upright state is unstable,
    the number of frequencies looked at, and the largest |ρ| found (at most 1 where none);
    only the part within ``LOWEST``..``HIGHEST``·ω0 is looked at (none: ([], 0, 0.0)).
    """
    from ..parametric import linearisation, stability_chart

    par = model.parametric
    assert par is not None
    w0 = float(model.natural_frequency)
    if not w0 > 0:  # R0'(0) <= 0: no tongues about an upright state that is not stable
        return [], 0, 0.0
    amplitude = abs(float(par.amplitude))
    lin = linearisation(model)  # the chart's own k0, k1 and d1
    h = amplitude * abs(lin.k1_per_amplitude) / lin.k0
    lo, hi = max(lo, LOWEST * w0), min(hi, HIGHEST * w0)
    if not lo < hi:
        return [], 0, 0.0
    spacing = min(max(h * h / 8.0, _FINEST), _COARSEST)
    count = min(_MOST, max(16, math.ceil(math.log(hi / lo) / spacing) + 1))
    grid = np.geomspace(lo, hi, count)

    def largest(we: FloatArray) -> NDArray[np.complex128]:
        chart = stability_chart(model, we / w0, [amplitude])
        return np.asarray(chart.multipliers[0, :, 0])

    rho = largest(grid)
    grid, rho, refined = _refine(grid, rho, lin.d1, largest)
    bands = [_edges(band, largest) for band in _bands(grid, rho)]
    return bands, count + refined + _SUB * _ROUNDS * 2 * len(bands), float(np.max(np.abs(rho)))


def _edges(band: Band, largest: Callable[[FloatArray], NDArray[np.complex128]]) -> Band:
    """The band with its ends moved onto the edges of instability between the grid's stable
    and unstable frequencies (``_ROUNDS`` sub-grids of ``_SUB`` points each: to ~1e-7 of the
    spacing).
    """
    ends = []
    for side, pair in enumerate(((band.outer[0], band.lo), (band.hi, band.outer[1]))):
        a, b = pair  # a < b; at the lower end a is stable, at the upper end b
        for _ in range(_ROUNDS if a < b else 0):
            sub = np.geomspace(a, b, _SUB)
            inside = np.abs(largest(sub)) > 1.0 + 1e-8
            if side == 0:
                k = int(np.argmax(inside))  # the first unstable one
                a, b = float(sub[max(k - 1, 0)]), float(sub[k])
            else:
                k = len(sub) - 1 - int(np.argmax(inside[::-1]))  # the last unstable one
                a, b = float(sub[k]), float(sub[min(k + 1, _SUB - 1)])
        ends.append(b if side == 0 else a)
    return Band(ends[0], ends[1], band.outer, band.largest, band.even)


def _refine(
    grid: FloatArray,
    rho: NDArray[np.complex128],
    d1: float,
    largest: Callable[[FloatArray], NDArray[np.complex128]],
) -> tuple[FloatArray, NDArray[np.complex128], int]:
    """The grid with sub-grids around each local maximum of |ρ|·e^(d1·T/2) among the real
    pairs that are still stable (``_ROUNDS`` rounds of ``_SUB`` points each, narrowing to the
    best one's neighbours, until one is unstable), and the number of frequencies added.
    """
    excess = np.abs(rho) / np.exp(-d1 * np.pi / grid)  # |ρ| of a complex pair: e^(-d1·T/2)
    extra_w: list[float] = []
    extra_rho: list[complex] = []
    for i in range(len(grid)):
        if not excess[i] > 1.0 + _REAL or abs(rho[i]) > 1.0:
            continue
        left = i > 0 and excess[i - 1] > excess[i]
        if left or (i + 1 < len(grid) and excess[i + 1] > excess[i]):
            continue
        a, b = grid[max(i - 1, 0)], grid[min(i + 1, len(grid) - 1)]
        for _ in range(_ROUNDS):
            sub = np.geomspace(a, b, _SUB)
            values = largest(sub)
            k = int(np.argmax(np.abs(values) / np.exp(-d1 * np.pi / sub)))
            extra_w += sub.tolist()
            extra_rho += values.tolist()
            if abs(values[k]) > 1.0:
                break
            a, b = sub[max(k - 1, 0)], sub[min(k + 1, _SUB - 1)]
    if not extra_w:
        return grid, rho, 0
    w = np.concatenate([grid, extra_w])
    order = np.argsort(w)
    return w[order], np.concatenate([rho, extra_rho])[order], len(extra_w)


def _bands(grid: FloatArray, rho: NDArray[np.complex128]) -> list[Band]:
    """The runs of the grid where |ρ| > 1 (by more than the multipliers' error, ~1e-9)."""
    unstable = np.abs(rho) > 1.0 + 1e-8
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
        bands.append(Band(float(grid[i]), float(grid[j]), outer, float(abs(part[k])),
                          bool(part[k].real > 0.0)))  # fmt: skip
        i = j + 1
    return bands
