"""Parametric roll without a wave moment beyond the principal tongue: the upright state's bands
found however narrow (the crests of Hill's discriminant), even-order tongues whose rolling may
reach the range along the backbone named, odd ones of order 3, 5, ... traced from far below the
range, and the part of a range below the lowest frequency looked at said. Against scipy's
DOP853: monodromies of the linear Mathieu equation (rtol 1e-12) and periodic orbits of the
nonlinear one with their variational equations (review 19, F1, F2, F5 and F14)."""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import brentq
from scipy.special import ellipk

import rollmotion as rm
from rollmotion.response import _upright


def mathieu(d1, c3, h):
    """x'' + d1·x' + (x + c3·x³)·(1 + h·cos(We·t)) = 0 as a RollModel (ω0 = 1 rad/s)."""
    return rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=1.0, c3=c3),
                        parametric=rm.Parametric(h, 1.0))  # fmt: skip


def margin(we, d1, h):
    """|tr M| - (1 + e^(-d1·T)) of the linear Mathieu equation over T = 2π/We (DOP853, rtol
    1e-12): > 0 exactly where the upright state is unstable; and M's largest multiplier."""

    def rhs(t, y):
        return [y[1], -d1 * y[1] - (1.0 + h * math.cos(we * t)) * y[0]]

    period = 2 * math.pi / we
    columns = [solve_ivp(rhs, (0, period), e, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
               for e in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
    m = np.array(columns).T
    rho = np.linalg.eigvals(m)
    return abs(np.trace(m)) - (1 + math.exp(-d1 * period)), rho[int(np.argmax(np.abs(rho)))]


def dop853_edges(d1, h, outer_lo, inside, outer_hi):
    """The edges of the band about ``inside`` (unstable), between two stable frequencies."""
    assert margin(inside, d1, h)[0] > 0 > max(margin(outer_lo, d1, h)[0],
                                               margin(outer_hi, d1, h)[0])  # fmt: skip
    return [brentq(lambda we: margin(we, d1, h)[0], a, b, xtol=1e-13)
            for a, b in ((outer_lo, inside), (inside, outer_hi))]  # fmt: skip


def periodic_orbit(d1, c3, h, we, x0, v0, periods):
    """DOP853 (rtol 1e-12) from (x0, v0) at t = 0 over ``periods`` encounter periods of the
    nonlinear equation with its variational equations: the return |Δ(x, v)|, max |x| (spline
    refined), the Floquet multipliers of the orbit, the monodromy and the end state."""

    def rhs(t, y):
        x, v, a, b, c, d = y
        mod = 1.0 + h * math.cos(we * t)
        slope = (1.0 + 3.0 * c3 * x * x) * mod
        return [v, -d1 * v - (x + c3 * x**3) * mod,
                c, d, -d1 * c - slope * a, -d1 * d - slope * b]  # fmt: skip

    period = periods * 2 * math.pi / we
    t = np.linspace(0.0, period, 4001)
    out = solve_ivp(rhs, (0.0, period), [x0, v0, 1.0, 0.0, 0.0, 1.0], method="DOP853",
                    rtol=1e-12, atol=1e-14, t_eval=t)  # fmt: skip
    x, v = out.y[0], out.y[1]
    spline = CubicHermiteSpline(t, x, v)
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if 0 <= r <= period]
    monodromy = np.array([[out.y[2, -1], out.y[3, -1]], [out.y[4, -1], out.y[5, -1]]])
    drift = float(np.max(np.abs([x[-1] - x0, v[-1] - v0])))
    return drift, max([*peaks, *np.abs(x)]), np.linalg.eigvals(monodromy), monodromy, out.y[:2, -1]


def shot_orbit(d1, c3, h, we, x0, v0, periods):
    """``periodic_orbit`` after Newton's method on the DOP853 return map from (x0, v0)
    (shooting: y <- y - (M - I)⁻¹·(φ(y) - y)), to a return below 1e-10."""
    y = np.array([x0, v0])
    for _ in range(8):
        drift, amplitude, mu, m, end = periodic_orbit(d1, c3, h, we, *y, periods)
        if drift < 1e-10:
            break
        y = y - np.linalg.solve(m - np.eye(2), end - y)
    return drift, amplitude, mu


def recorded(call):
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        result = call()
    return result, [str(w.message) for w in record]


# the suite's MATHIEU: the second tongue (even order) at We = 0.969..1.004 rad/s
MATHIEU = mathieu(0.02, 0.3, 0.4)


def test_an_even_tongue_beside_the_range_is_named_not_no_roll_found():
    """Over 1.02..1.1 rad/s the curve is empty, and it used to say 'the upright state is
    stable ... no parametric roll found'. The upright state is stable there, but DOP853 has a
    stable rolling at the encounter period beside it (0.977143 rad at 1.05 rad/s), grown in the
    second tongue below the range and bent up by the hardening: now the tongue is named, with
    its edges (DOP853's to 1e-5) and the backbone that brings its rolling into the range."""
    curve, said = recorded(lambda: rm.frequency_response(MATHIEU, (1.02, 1.1), harmonics=9))
    assert len(curve) == 0
    assert not [m for m in said if "no parametric roll found" in m], said
    named = [m for m in said if "tongue of order n = 2" in m]
    assert len(named) == 1 and "upright state is stable over We = 1.02..1.1 rad/s" in named[0]
    assert "encounter period" in named[0] and "hardening" in named[0]
    band = named[0].split("beyond the range over We = ")[1].split(" rad/s")[0].split("..")
    edges = dop853_edges(0.02, 0.4, 0.95, 0.985, 1.02)
    np.testing.assert_allclose([float(b) for b in band], edges, rtol=1e-5)  # 6 digits printed
    assert margin(1.02, 0.02, 0.4)[0] < 0 and margin(1.1, 0.02, 0.4)[0] < 0  # upright stable
    # the rolling: a DOP853 periodic orbit of one encounter period, linearly stable
    drift, amplitude, mu = shot_orbit(0.02, 0.3, 0.4, 1.05, 0.7447551892781525,
                                      0.2628204296254134, 1)  # fmt: skip
    assert drift < 1e-8 and np.max(np.abs(mu)) < 1
    assert amplitude == pytest.approx(0.977143, rel=1e-6)  # the review's DOP853 value


def test_an_even_tongue_far_below_the_range_is_named_beside_the_branches():
    """HARD_MATHIEU over 4.4..4.8 rad/s: the curve has the principal tongue's roll (2.7547 rad
    at 4.6 rad/s), and DOP853 has a second stable roll there, of 5.7551 rad at the encounter
    period, from the second tongue at 0.987..0.998 rad/s that the hardening bends up. It is
    named; its period the balance in harmonics of We/2 cannot hold."""
    hard = mathieu(0.02, 1.0, 0.3)
    curve, said = recorded(lambda: rm.frequency_response(hard, (4.4, 4.8), harmonics=15))
    assert curve.at(4.6).stable.sum() == 1
    named = [m for m in said if "tongue of order n = 2" in m]
    assert len(said) == 1 and len(named) == 1, said
    assert "missing from the curve" in named[0]
    drift, amplitude, mu = shot_orbit(0.02, 1.0, 0.3, 4.6, 4.985494981599553,
                                      5.184217666466977, 1)  # fmt: skip
    assert drift < 1e-8 and np.max(np.abs(mu)) < 1
    assert amplitude == pytest.approx(5.75511, rel=1e-5)
    edges = dop853_edges(0.02, 0.3, 0.98, 0.992, 1.005)
    band = named[0].split("beyond the range over We = ")[1].split(" rad/s")[0].split("..")
    np.testing.assert_allclose([float(b) for b in band], edges, rtol=1e-5)


F2 = mathieu(0.005, 1.0, 0.4)


def test_a_third_order_tongue_reaches_the_range_from_far_below():
    """The third tongue (We ≈ 2/3 rad/s, below lo/2 = 0.7) used to be left out of the scan for
    branch points: 1.4..1.6 rad/s was empty ('no parametric roll found'), where DOP853 has a
    stable roll of 2.668291 rad at 1.5 rad/s with twice the encounter period. Now its branch is
    traced up the backbone into the range: at H = 15 within its truncation estimate (4.5e-4),
    at H = 25 to DOP853's periodic orbit through the curve's state, to 1e-5. The second
    tongue's roll at the encounter period beside it is named."""
    curve, said = recorded(lambda: rm.frequency_response(F2, (1.4, 1.6), harmonics=15))
    assert not [m for m in said if "no parametric roll found" in m], said
    low = [b for b in curve.bifurcations if b < 0.7]
    assert len(low) == 2 and all(0.655 < b < 0.662 for b in low)
    edges = dop853_edges(0.005, 0.4, 0.65, 0.6587, 0.667)
    np.testing.assert_allclose(low, edges, rtol=1e-3)  # the balance's H = 15 tongue
    here = curve.at(1.5)
    assert here.stable.sum() == 1
    rough = float(here.amplitude[here.stable][0])
    assert abs(rough / 2.668291 - 1) < 2 * float(here.truncation[here.stable][0])
    curve, _ = recorded(lambda: rm.frequency_response(F2, (1.4, 1.6), harmonics=25))
    here = curve.at(1.5)
    assert here.stable.sum() == 1
    x0, v0 = here.orbit(int(np.flatnonzero(here.stable)[0]), 0.0)
    drift, amplitude, mu = shot_orbit(0.005, 1.0, 0.4, 1.5, float(x0), float(v0), 2)
    assert drift < 1e-10 and np.max(np.abs(mu)) < 1
    stable = float(here.amplitude[here.stable][0])
    assert stable == pytest.approx(amplitude, rel=1e-5)
    assert stable == pytest.approx(2.668291, rel=1e-5)  # the review's DOP853 value
    # beside it a stable roll at the encounter period, from the second tongue, which the
    # balance cannot hold: named (DOP853: 1.529148 rad, |μ| = 0.990)
    named = [m for m in said if "tongue of order n = 2" in m and "missing from the curve" in m]
    assert len(named) == 1, said
    drift, amplitude, mu = shot_orbit(0.005, 1.0, 0.4, 1.5, 1.246169, 0.132327, 1)
    assert drift < 1e-10 and np.max(np.abs(mu)) < 1
    assert amplitude == pytest.approx(1.529148, rel=1e-6)


F5 = mathieu(0.0005, 0.3, 0.3)


F5_RANGES = [(0.45, 0.55), (0.4, 0.6), (0.48, 0.52), (0.3, 0.9), (0.3, 3.0), (0.4, 3.0),
             (0.3, 0.6), (0.26, 2.6)]  # fmt: skip


@pytest.mark.parametrize("band", F5_RANGES)
def test_a_tongue_far_narrower_than_the_grid_is_found(band):
    """With d1 = 0.0005 the fourth tongue is unstable over 0.08 % of We (DOP853's ρ up to
    +1.0026), against a grid of 1 %: 5 of these 8 ranges used to miss it. Each crest of Hill's
    discriminant is now climbed to its top, and the band's edges are DOP853's to 2e-5."""
    bands, looked, _ = _upright.unstable_bands(F5, *band)
    fourth = [b for b in bands if 0.49 < b.lo < 0.5]
    assert len(fourth) == 1 and fourth[0].even and fourth[0].order == 4
    edges = dop853_edges(0.0005, 0.3, 0.4965, 0.4969, 0.4973)
    np.testing.assert_allclose([fourth[0].lo, fourth[0].hi], edges, rtol=2e-5)
    top = margin(0.4969, 0.0005, 0.3)[1]
    assert top.real > 0 and fourth[0].largest == pytest.approx(abs(top), abs=1e-4)
    assert looked < 1000  # the cost stays bounded (measured: 60 to 360 frequencies)


def test_the_third_tongue_is_found_over_every_range_from_0_5():
    """The third tongue (0.66088..0.66373 rad/s) was missed by 10 of 40 ranges 0.5..hi."""
    edges = dop853_edges(0.0005, 0.3, 0.66, 0.662, 0.665)
    for hi in np.linspace(0.7, 3.0, 40):
        bands, _, _ = _upright.unstable_bands(F5, 0.5, float(hi))
        third = [b for b in bands if 0.65 < b.lo < 0.67]
        assert len(third) == 1 and not third[0].even and third[0].order == 3, hi
        np.testing.assert_allclose([third[0].lo, third[0].hi], edges, rtol=2e-5)


def test_the_narrow_tongue_is_named_by_the_curve():
    curve, said = recorded(lambda: rm.frequency_response(F5, (0.45, 0.55), harmonics=9))
    assert len(curve) == 0 and not [m for m in said if "state is stable over" in m], said
    assert [m for m in said if "unstable over We = 0.49672" in m and "n = 4" in m], said


LIGHT = mathieu(1e-4, 0.3, 0.8)  # tongues unstable down to n = 19 and beyond


def test_tongues_of_high_order_are_named_and_the_part_not_looked_at_is_said():
    """With d1 = 1e-4 and h = 0.8 the tongues of order 8 (We = 0.23616..0.23849, DOP853's
    ρ = +1.13135) and 9 are unstable; below 0.25·ω0 nothing was looked at, silently. Now the
    check goes down to LOWEST·ω0 = 0.1 rad/s and says which part of a range lies below."""
    assert _upright.LOWEST == 0.1
    bands, _, _ = _upright.unstable_bands(LIGHT, 0.2, 0.26)
    assert [(b.order, b.even) for b in bands] == [(9, False), (8, True)]
    for b, guess in zip(bands, (0.2111, 0.2373)):
        edges = dop853_edges(1e-4, 0.8, b.outer[0], guess, b.outer[1])
        np.testing.assert_allclose([b.lo, b.hi], edges, rtol=2e-5)
    assert bands[1].largest == pytest.approx(1.13135, abs=1e-5)
    _, said = recorded(lambda: rm.frequency_response(LIGHT, (0.2, 0.26), harmonics=9))
    assert [m for m in said if "unstable over We = 0.236158..0.238498" in m and "n = 8" in m]
    # a range reaching below 0.1·ω0: that part is said not to be looked at
    _, said = recorded(lambda: rm.frequency_response(MATHIEU, (0.05, 0.12), harmonics=7))
    below = [m for m in said if "not checked over We = 0.05..0.1 rad/s" in m]
    assert len(below) == 1 and "below 0.1·ω0 = 0.1 rad/s" in below[0], said
    assert not [m for m in said if "stable over We = 0.05" in m], said


def test_a_range_wholly_below_the_checked_part_says_so_when_branches_are_found():
    """review 20 F2: over 0.06..0.095 rad/s (all below 0.1·ω0) with h = 1.5 the curve has
    branches, and it said nothing about the upright state not being checked there."""
    curve, said = recorded(
        lambda: rm.frequency_response(mathieu(0.02, 0.3, 1.5), (0.06, 0.095), harmonics=25)
    )
    assert len(curve) > 0
    below = [m for m in said if "not checked over We = 0.06..0.095 rad/s, the whole range" in m]
    assert len(below) == 1 and "below 0.1·ω0 = 0.1 rad/s" in below[0], said


def test_the_backbone_is_the_exact_duffing_frequency():
    """ω(A) of x'' + x + ε·x³ = 0: π·√(1 + ε·A²) / (2·K(m)), m = ε·A² / (2·(1 + ε·A²)), over
    0 < A < 2.5 rad; the least is ω0 = 1 (hardening)."""
    model = mathieu(0.02, 0.3, 0.4)
    low, high, variation = _upright._backbone(model, 2.5)
    a = 2.5 * 0.99
    m = 0.3 * a * a / (2 * (1 + 0.3 * a * a))
    exact = math.pi * math.sqrt(1 + 0.3 * a * a) / (2 * ellipk(m))
    assert low == 1.0 and high == pytest.approx(exact, rel=1e-8) and variation == 0.0
    softening = mathieu(0.02, -1.0, 0.4)  # vanishing stability at 1 rad
    low, high, _ = _upright._backbone(softening, 0.9)
    a = 0.9 * 0.99
    m = -a * a / (2 * (1 - a * a))
    exact = math.pi * math.sqrt(1 - a * a) / (2 * ellipk(m))
    assert high == 1.0 and low == pytest.approx(exact, rel=1e-6)


def damped(d1, d2, c3, h):
    """``mathieu`` with |v|·v damping d2 (1/rad)."""
    return rm.RollModel(rm.Damping(linear=d1, quadratic=d2), rm.Restoring(c1=1.0, c3=c3),
                        parametric=rm.Parametric(h, 1.0))  # fmt: skip


def settled(d1, d2, c3, h, frequencies, rolls, periods):
    """DOP853 (rtol 1e-9) of x'' + d1·x' + d2·|x'|·x' + (x + c3·x³)·(1 + h·cos(We·t)) = 0 from
    every (We, x0) pair at once, from (x0, 0): max |x| over the last 4 encounter periods, one
    row a frequency (time in encounter periods s = We·t/2π)."""
    we = np.repeat(np.asarray(frequencies, dtype=float), len(rolls))
    x0 = np.tile(np.asarray(rolls, dtype=float), len(frequencies))
    scale = 2 * math.pi / we

    def rhs(s, y):
        x, v = y[: we.size], y[we.size :]
        mod = 1 + h * np.cos(2 * math.pi * s)
        acceleration = -d1 * v - d2 * np.abs(v) * v - (x + c3 * x**3) * mod
        return np.concatenate([scale * v, scale * acceleration])

    end = np.linspace(periods - 4, periods, 401)
    out = solve_ivp(rhs, (0, periods), np.concatenate([x0, np.zeros_like(x0)]), method="DOP853",
                    rtol=1e-9, atol=1e-12, t_eval=end)  # fmt: skip
    return np.max(np.abs(out.y[: we.size]), axis=1).reshape(len(frequencies), len(rolls))


def followed(d1, d2, c3, h, start, step, x0, periods=150):
    """DOP853 continuation of a tongue's rolling at the encounter period from We = ``start`` by
    ``step`` (each run from the last one's end state), until it dies (max |x| < 0.01 over the
    last 2 periods): the largest amplitude held and the frequency where it died."""
    y, we, largest = np.array([x0, 0.0]), start, 0.0
    while True:
        period = 2 * math.pi / we

        def rhs(t, s, we=we):
            x, v = s
            return [v, -d1 * v - d2 * abs(v) * v - (x + c3 * x**3) * (1 + h * math.cos(we * t))]

        end = np.linspace((periods - 2) * period, periods * period, 201)
        out = solve_ivp(rhs, (0, periods * period), y, method="DOP853", rtol=1e-9, atol=1e-12,
                        t_eval=end)  # fmt: skip
        amplitude = float(np.max(np.abs(out.y[0])))
        if amplitude < 1e-2:
            return largest, we
        largest, y, we = max(largest, amplitude), out.y[:, -1], we + step


def reaching(said):
    return [m for m in said if "may reach" in m or "such rolling is missing" in m]


BOUNDED = [(0.3, 0.4, (1.2, 1.4)), (0.3, 0.4, (1.5, 2.5)), (0.3, 0.8, (1.5, 2.5)),
           (-0.3, 0.4, (0.6, 0.8))]  # fmt: skip


@pytest.mark.parametrize(("c3", "h", "band"), BOUNDED)
def test_quadratic_damping_bounds_an_even_tongues_reach(c3, h, band):
    """review (false warning): with |v|·v damping 0.3 the second tongue's rolling cannot grow
    to the amplitudes where the backbone would bring it into the range, and the curve said
    it 'may reach' the range (or 'such rolling is missing from the curve'). Now the backbone is
    followed only up to the amplitude where the equivalent damping closes the tongue (3 times
    over): no such warning, and no other one about the upright state."""
    _, said = recorded(lambda: rm.frequency_response(damped(0.02, 0.3, c3, h), band, harmonics=9))
    assert not reaching(said), said
    state = _upright.upright(damped(0.02, 0.3, c3, h), *band, 10.0)
    second = [b for b in state.bands if b.order == 2]
    assert len(second) == 1 and second[0].bound is not None
    assert not state.reaches(second[0])


def test_the_bounded_tongues_have_no_rolling_in_the_range():
    """DOP853 of the cases above: the second tongue's rolling, followed up (hardening) or down
    (softening) from the tongue, dies at 1.005 (h = 0.4), 1.03 (h = 0.8) and 0.965 rad/s
    (softening), outside 1.2..1.4, 1.5..2.5 and 0.6..0.8, at no more than 0.09, 0.71 and 0.09
    rad; and from rolls of 0.5 to 4 rad (softening: 0.3 to 1.4, below the angle of vanishing
    stability 1.83 rad) at the upright state's stable frequencies of the ranges every motion
    decays to upright (the encounter-period rolling of the unfixed warning is not there)."""
    largest, end = followed(0.02, 0.3, 0.3, 0.4, 0.985, 0.005, 0.1)
    assert end < 1.02 and 0.08 < largest < 0.1
    largest, end = followed(0.02, 0.3, 0.3, 0.8, 0.95, 0.01, 0.3)
    assert end < 1.05 and 0.6 < largest < 0.75
    largest, end = followed(0.02, 0.3, -0.3, 0.4, 0.995, -0.005, 0.1)
    assert end > 0.95 and 0.08 < largest < 0.1
    hard = settled(0.02, 0.3, 0.3, 0.4, [1.2, 1.3, 1.4, 1.55], [0.5, 1.0, 2.0, 4.0], 150)
    assert np.all(hard < 1e-3), hard
    soft = settled(0.02, 0.3, -0.3, 0.4, [0.6, 0.7, 0.8], [0.3, 0.6, 1.0, 1.4], 150)
    assert np.all(soft < 1e-3), soft


def test_light_quadratic_damping_still_names_the_tongue_whose_rolling_reaches_the_range():
    """With d2 = 0.02 the bound holds the second tongue's rolling below 7.2 rad, and the
    hardening still carries it into 1.02..1.1: still named, and DOP853 rolls there at the
    encounter period (0.9214 rad at 1.05 rad/s from 0.6 and 0.9 rad; followed up from the
    tongue it holds to 1.11 rad/s, up to 1.185 rad)."""
    model = damped(0.02, 0.02, 0.3, 0.4)
    curve, said = recorded(lambda: rm.frequency_response(model, (1.02, 1.1), harmonics=9))
    assert len(curve) == 0
    named = [m for m in reaching(said) if "tongue of order n = 2" in m]
    assert len(named) == 1, said
    rolls = settled(0.02, 0.02, 0.3, 0.4, [1.05], [0.6, 0.9], 300)
    np.testing.assert_allclose(rolls, 0.9214, rtol=1e-3)


def test_the_light_damping_bound_is_taken_and_still_reaches():
    """The case above is bounded (not left unbounded by chance), and the bound reaches the
    range; with linear damping alone (the suite's MATHIEU) there is no bound."""
    state = _upright.upright(damped(0.02, 0.02, 0.3, 0.4), 1.02, 1.1, 10.0)
    second = [b for b in state.bands if b.order == 2]
    assert len(second) == 1 and second[0].bound is not None and state.reaches(second[0])
    assert second[0].bound[1] < state.reach(replace(second[0], bound=None))[1]
    state = _upright.upright(MATHIEU, 1.02, 1.1, 10.0)
    assert [b.bound for b in state.bands if b.order == 2] == [None]


def test_a_range_narrower_than_the_grid_is_judged_by_its_own_multipliers():
    """review 21 F2: over 1.01173..1.01423 rad/s no grid point fell inside the range and the
    warning said the upright state is stable with |μ| <= 0 < 1. Now the ends and the middle
    are looked at: the largest |ρ| there, by DOP853 monodromies of the upright linearisation
    (the |v|·v and v³ terms vanish there)."""
    model = rm.RollModel(
        rm.Damping(linear=0.01, quadratic=0.1, cubic=0.05),
        rm.Restoring(c1=1.0, c3=0.3),
        parametric=rm.Parametric(0.5, 1.0),
    )
    lo, hi = 1.01173, 1.01423
    _, said = recorded(lambda: rm.frequency_response(model, (lo, hi)))
    stable = [m for m in said if "the upright state is stable over We = 1.01173..1.01423" in m]
    assert len(stable) == 1, said
    top = float(re.search(r"\|μ\| <= ([0-9.]+) < 1", stable[0]).group(1))
    expected = max(abs(margin(we, 0.01, 0.5)[1]) for we in (lo, math.sqrt(lo * hi), hi))
    assert top == pytest.approx(expected, abs=1e-4)  # printed to 4 digits
    assert 0.9 < expected < 1
