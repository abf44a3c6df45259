"""The upright state's bands of instability do not depend on where the scan's grid points fall
(review 22): a crest of Hill's discriminant whose top lies between the range's end and the
grid's next point, below the end's |Δ| there, was taken for a maximum at the end and not
climbed, and a narrow tongue beside a range's end was missed (10 of 1600 ranges over 8 models;
end to end, rm.frequency_response said "the upright state is stable" over a band of the
fourteenth tongue). Against scipy's DOP853: monodromies of the linear Hill equation
x'' + d1·x' + (k0 + k1·cos(We·t))·x = 0 (rtol 1e-12), the edges by brentq on their margin."""

from __future__ import annotations

import math
import warnings
from functools import cache

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

import rollmotion as rm
from rollmotion.response import _upright

#: The edges are DOP853's to this (the scan's regula falsi stops at 1e-10 of them; measured:
#: 3e-10 at most over the 1600 ranges).
EDGES = 1e-6


def margin(we, d1, k0, k1):
    """|Δ| - cosh(d1·T/2) of the linear Hill equation over T = 2π/We (DOP853, rtol 1e-12):
    > 0 exactly where the upright state is unstable (|tr M| > 1 + det M)."""

    def rhs(t, y):
        s = k0 + k1 * math.cos(we * t)
        return [y[1], -d1 * y[1] - s * y[0], y[3], -d1 * y[3] - s * y[2]]

    period = 2 * math.pi / we
    end = solve_ivp(rhs, (0, period), [1.0, 0.0, 0.0, 1.0], method="DOP853", rtol=1e-12,
                    atol=1e-14).y[:, -1]  # fmt: skip
    trace = end[0] + end[3]
    return abs(trace) / (2 * math.exp(-d1 * period / 2)) - math.cosh(d1 * period / 2)


@cache
def edges(d1, k0, k1, outer_lo, inside, outer_hi):
    """DOP853's edges of the band about ``inside`` (unstable), between two stable frequencies."""
    assert margin(inside, d1, k0, k1) > 0 > max(margin(outer_lo, d1, k0, k1),
                                                margin(outer_hi, d1, k0, k1))  # fmt: skip
    return tuple(brentq(lambda we: margin(we, d1, k0, k1), a, b, xtol=1e-15, rtol=1e-15)
                 for a, b in ((outer_lo, inside), (inside, outer_hi)))  # fmt: skip


def polynomial(d1, h):
    """x'' + d1·x' + (0.36·x - 0.3·x³)·(1 + h·cos(We·t)) = 0: ω0 = 0.6 rad/s, softening."""
    return rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=0.36, c3=-0.3),
                        parametric=rm.Parametric(h, 1.0))  # fmt: skip


ANGLE = np.radians(np.arange(0, 81, 10.0))
GZ = np.array([0, 0.18, 0.38, 0.55, 0.60, 0.50, 0.30, 0.05, -0.2])  # m, the mean in waves
GZ1 = np.array([0, 0.05, 0.11, 0.15, 0.16, 0.14, 0.10, 0.05, 0.0])  # half crest - trough


def slope(gz):
    """GZ'(0) of scipy's PCHIP of the table's odd extension."""
    odd = PchipInterpolator(np.concatenate([-ANGLE[:0:-1], ANGLE]),
                            np.concatenate([-gz[:0:-1], gz]))  # fmt: skip
    return float(odd.derivative()(0.0))


def tables(d1):
    """A ship by its GZ tables in longitudinal waves, R0 the mean, R1 half the difference
    (ωn = 0.6 rad/s, GM = 1 m): k0 = ωn²·GZ'(0), k1 = ωn²·GZ1'(0)."""
    r0 = rm.Restoring.from_gz(ANGLE, GZ, natural_frequency=0.6, gm=1.0)
    r1 = rm.Restoring.from_gz(ANGLE, GZ1, natural_frequency=0.6, gm=1.0)
    return rm.RollModel(rm.Damping(linear=d1), r0, parametric=rm.Parametric(1.0, 1.0, restoring=r1))


K0 = 0.36 * slope(GZ)
# (model, its d1, k0, k1, the range, and the band: outer stable, inside, outer stable)
MISSED = [
    (polynomial(0.0005, 0.3), 0.0005, 0.36, 0.108, (0.39119, 2.8865), (0.39, 0.39738, 0.41)),
    (polynomial(0.002, 0.5), 0.002, 0.36, 0.18, (0.29141, 1.7976), (0.29, 0.29456, 0.3)),
    (polynomial(0.0003, 0.2), 0.0003, 0.36, 0.072, (0.33210, 0.61015), (0.59, 0.598, 0.61)),
    (tables(0.0004), 0.0004, K0, 0.36 * slope(GZ1), (0.24378, 0.61704), (0.59, 0.6053, 0.62)),
]  # fmt: skip


@pytest.mark.parametrize(("model", "d1", "k0", "k1", "band", "tongue"), MISSED)
def test_a_crest_between_the_ranges_end_and_the_next_point_is_climbed(
    model, d1, k0, k1, band, tongue
):
    """Four of the ranges that missed a band (its crest between the range's end and the grid's
    next point): each band is found, with DOP853's edges."""
    expected = edges(d1, k0, k1, *tongue)
    found, _, _ = _upright.unstable_bands(model, *band)
    near = [b for b in found if b.hi >= expected[0] and b.lo <= expected[1]]
    assert len(near) == 1, (found, expected)
    np.testing.assert_allclose([near[0].lo, near[0].hi], expected, rtol=EDGES)


F5 = polynomial(0.0005, 0.3)
# DOP853's bands of F5 (tongues 1 to 4; the fifth and beyond are stable): outer, inside, outer
F5_TONGUES = [(1.0, 1.19, 1.4), (0.58, 0.5954, 0.61), (0.39, 0.39738, 0.41),
              (0.2975, 0.298149, 0.2987)]  # fmt: skip


def f5_bands():
    return [edges(0.0005, 0.36, 0.108, *t) for t in F5_TONGUES]


def check(found, truth, lo, hi):
    """Every DOP853 band that overlaps [lo, hi] by more than ``EDGES`` is found once, cut to
    the range, with DOP853's edges; no band is found that DOP853 does not have."""
    left = list(found)
    for edge_lo, edge_hi in truth:
        a, b = max(edge_lo, lo), min(edge_hi, hi)
        near = [f for f in left if f.hi >= a * (1 - EDGES) and f.lo <= b * (1 + EDGES)]
        if b - a <= EDGES * a:  # touching the range's end: within the edges' tolerance
            left = [f for f in left if f not in near]
            continue
        assert len(near) == 1, (lo, hi, (a, b), found)
        np.testing.assert_allclose([max(near[0].lo, lo), min(near[0].hi, hi)], [a, b],
                                   rtol=EDGES, err_msg=f"range {lo!r}..{hi!r}")  # fmt: skip
        left.remove(near[0])
    assert not left, (lo, hi, left)


@pytest.mark.parametrize("n", [2, 3, 4])
def test_the_bands_do_not_depend_on_where_the_grid_falls(n):
    """Ranges whose lower end (then upper end) moves across the crest of tongue n in 24 steps
    of 0.25 % (the grid's points about it move with it, ~1 % apart): every band DOP853 has
    over the range is found, with its edges; 4 (n = 2), 6 (n = 3) and 4 (n = 4) of these 48
    missed one."""
    truth = f5_bands()
    crest = F5_TONGUES[n - 1][1]
    for s in np.linspace(-0.03, 0.03, 24):
        lo = crest * math.exp(s)
        found, _, _ = _upright.unstable_bands(F5, lo, 2.0)
        check(found, truth, lo, 2.0)
        hi = crest * math.exp(s)
        found, _, _ = _upright.unstable_bands(F5, 0.27, hi)
        check(found, truth, 0.27, hi)


LIGHT = rm.RollModel(rm.Damping(linear=1e-4), rm.Restoring(c1=1.0, c3=0.3),
                     parametric=rm.Parametric(0.8, 1.0))  # fmt: skip


def test_frequency_response_names_a_high_order_band_beside_the_ranges_start():
    """LIGHT (d1 = 1e-4, h = 0.8, ω0 = 1 rad/s) over 0.1355..0.1457 rad/s: below the
    neighbourhoods of the tongues of order up to 8 the scan is the range's own, and DOP853's
    band 0.135727..0.135892 rad/s (the tongue of order 14) lies 0.2 % above its start. The
    curve said "the upright state is stable over We = 0.1355..0.1457 rad/s"; now it names the
    band, to DOP853's edges (6 digits printed)."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(LIGHT, (0.1355, 0.1457), harmonics=9)
    said = [str(w.message) for w in record]
    assert len(curve) == 0
    assert not [m for m in said if "state is stable over" in m], said
    named = [m for m in said if "the upright state is unstable over We = " in m]
    assert len(named) == 1, said
    band = named[0].split("unstable over We = ")[1].split(" rad/s")[0].split("..")
    expected = edges(1e-4, 1.0, 0.8, 0.1355, 0.13581, 0.1362)
    np.testing.assert_allclose([float(b) for b in band], expected, rtol=1e-5)
