"""The responses at the ends of a frequency_response range next to a fold, where the
first-harmonic balance miscounts them (it is a few tenths of a per cent off in frequency there):
no false warning where it has responses the full balance has not, the responses it lacks found,
a range that starts just past a fold, and fold sweeps where the points just off a fold are not
found; against scipy's DOP853 (rtol 1e-10) with right-hand sides of our own."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

import rollmotion as rm


def settle(rhs, x0, v0, period, t_end, capsize=None):
    """(max |x| over the last period, |Δx| over it) of a DOP853 run (rtol 1e-10) to a whole
    number of periods >= t_end, the peaks refined by a cubic Hermite spline through (t, x, x');
    None where |x| passes capsize."""
    t_end = math.ceil(t_end / period) * period
    event = None
    if capsize is not None:

        def event(t, y):
            return abs(y[0]) - capsize

        event.terminal = True
    out = solve_ivp(rhs, (0.0, t_end - period), [x0, v0], method="DOP853", rtol=1e-10,
                    atol=1e-12, events=event)  # fmt: skip
    if out.status == 1:
        return None
    t = np.linspace(t_end - period, t_end, 2001)
    out = solve_ivp(rhs, (t[0], t_end), out.y[:, -1], method="DOP853", rtol=1e-10, atol=1e-12,
                    t_eval=t)  # fmt: skip
    x, v = out.y
    spline = CubicHermiteSpline(t, x, v)
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if t[0] <= r <= t[-1]]
    return max([*peaks, *np.abs(x)]), abs(x[-1] - x[0])


def attractors(rhs, period, starts, t_end, capsize=None):
    """The distinct steady amplitudes DOP853 settles on from the initial states (capsizes
    left out)."""
    found: list[float] = []
    for x0, v0 in starts:
        result = settle(rhs, x0, v0, period, t_end, capsize)
        if result is None:
            continue
        amplitude, drift = result
        assert drift < 1e-7 * amplitude, (x0, v0, drift)
        if not any(abs(amplitude - a) <= 1e-6 * a for a in found):
            found.append(amplitude)
    return sorted(found)


def one_period_return(rhs, x0, v0, period):
    """|(x, v)(T) - (x, v)(0)| of one DOP853 period (rtol 1e-12): ~0 on a periodic orbit."""
    out = solve_ivp(rhs, (0.0, period), [x0, v0], method="DOP853", rtol=1e-12, atol=1e-14)
    return float(np.max(np.abs(out.y[:, -1] - [x0, v0])))


def quiet(model, band, harmonics=15):
    """The curve, every warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return rm.frequency_response(model, band, harmonics=harmonics)


# softening: x'' + 0.08·x' + x - x³ = 0.04·cos(W·t), folds at 0.86514 and 0.90647 rad/s
SOFT = rm.RollModel(rm.Damping(linear=0.08), rm.Restoring(c1=1.0, c3=-1.0),
                    rm.Harmonic(0.04, 1.0))  # fmt: skip


def soft_rhs(w):
    return lambda t, y: [y[1], 0.04 * np.cos(w * t) - 0.08 * y[1] - y[0] + y[0] ** 3]


# a GZ ship (hardening below 20°, vanishing at 70°), folds at 0.46173 and 0.47091 rad/s
ANGLE = np.radians(np.arange(0.0, 81.0, 5.0))
GZ = np.sin(ANGLE) * (1 + 0.8 * np.sin(ANGLE) ** 2) * (1 - (ANGLE / np.radians(70.0)) ** 2)
GZ[0] = 0.0
GZ_SHIP = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.05),
                       rm.Restoring.from_gz(ANGLE, GZ, natural_frequency=0.5, gm=1.0),
                       rm.Harmonic(0.012, 1.0))  # fmt: skip
PCHIP = PchipInterpolator(np.concatenate([-ANGLE[:0:-1], ANGLE]),
                          np.concatenate([-GZ[:0:-1], GZ]))  # fmt: skip


def gz_rhs(w):
    def rhs(t, y):
        v = y[1]
        return [v, 0.012 * np.cos(w * t) - 0.02 * v - 0.05 * abs(v) * v - 0.25 * float(PCHIP(y[0]))]

    return rhs


@pytest.mark.parametrize(
    "model, band, end, rhs, starts, t_end, capsize",
    [
        (SOFT, (0.5, 0.8646), 0.8646, soft_rhs, [(0, 0), (0.3, 0), (0.56, 0), (-0.5, 0.3)],
         1000.0, 1.0),
        (GZ_SHIP, (0.3, 0.461), 0.461, gz_rhs, [(0.0, 0.0), (0.72, 0.0)], 1500.0, 1.2),
    ],
)  # fmt: skip
def test_no_false_warning_between_the_first_harmonic_fold_and_the_true_one(
    model, band, end, rhs, starts, t_end, capsize
):
    """The first-harmonic balance has three responses at the end (its fold lies outside the
    true one, 0.86514 and 0.46173 rad/s), the full balance one; Newton's method failed from the
    two extra estimates (0.56, 0.58 rad; 0.725, 0.75 rad) and 'has 3 responses but 1 were
    found' was said. Their branch, followed from 0.1 % past the end, turns before it: silent
    now, and the one response is DOP853's one attractor (0.165019 and 0.319618 rad)."""
    curve = quiet(model, band)
    here = curve.at(end)
    reference = attractors(rhs(end), 2 * np.pi / end, starts, t_end, capsize)
    assert len(reference) == 1 and len(here) == 1
    np.testing.assert_allclose(here.amplitude, reference, rtol=1e-6)


# x'' + 0.02·x' + 0.2·|x'|·x' + 0.5·x + 0.3·x³ + 0.05·x⁵ = 0.3·cos(W·t): three responses over
# 0.99559..1.00684 rad/s, the first-harmonic balance three over 0.992..1.000 only
NARROW = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.2),
                      rm.Restoring(c1=0.5, c3=0.3, c5=0.05), rm.Harmonic(0.3, 1.0))  # fmt: skip


def narrow_rhs(w):
    def rhs(t, y):
        x, v = y
        return [v, 0.3 * np.cos(w * t) - 0.02 * v - 0.2 * abs(v) * v - 0.5 * x - 0.3 * x**3
                - 0.05 * x**5]  # fmt: skip

    return rhs


def test_a_range_inside_the_band_where_the_first_harmonic_balance_has_one_response():
    """Over 1.001..1.005 rad/s the curve had the lower response and the saddle only, silently:
    DOP853 at 1.001 settles on 0.787773 and 1.310783 rad, at 1.005 on 0.748481 and 1.284920.
    The saddle's branch, followed beyond the upper end, turns at 1.00684 and comes back as the
    upper response, which starts a branch across the range."""
    curve = quiet(NARROW, (1.001, 1.005))
    for end in (1.001, 1.005):
        here = curve.at(end)
        assert len(here) == 3 and here.stable.sum() == 2, (end, here)
        rhs, period = narrow_rhs(end), 2 * np.pi / end
        starts = [(0.0, 0.0), (1.3, 0.0), (0.5, 0.0)]
        reference = attractors(rhs, period, starts, 1500.0)
        assert len(reference) == 2
        np.testing.assert_allclose(np.sort(here.amplitude[here.stable]), reference, rtol=1e-6)
        # a periodic orbit to the truncation at H = 15 (|v|·v: 3e-6 of max |x|)
        saddle = int(np.flatnonzero(~here.stable)[0])
        x0, v0 = here.orbit(saddle, 0.0)
        assert one_period_return(rhs, float(x0), float(v0), period) < 1e-5 * here.amplitude[saddle]


def test_an_end_whose_count_stays_even_is_named(monkeypatch):
    """Where the branches followed beyond the ends do not come back (here they are stopped
    at once), the even count (two responses at each end) is named, not passed over."""
    from rollmotion.response import _ends
    from rollmotion.response._continuation import Arc

    def nowhere(balance, trace, limit, c, w, w_end, heading):
        return "points", None, Arc(z=[np.append(c, math.log(w))])

    monkeypatch.setattr(_ends, "follow_to", nowhere)
    with pytest.warns(rm.ConvergenceWarning) as record:
        rm.frequency_response(NARROW, (1.001, 1.005), harmonics=15)
    said = [str(w.message) for w in record]
    for end in ("1.001", "1.005"):
        assert any(f"at W = {end} rad/s (an end of the range) 2 responses were found, an even "
                   "number" in m for m in said), said  # fmt: skip


# hardening: x'' + 0.05·x' + x + 0.5·x³ = 0.15·cos(W·t), three responses over
# 1.17406..1.55493 rad/s
HARD = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0, c3=0.5),
                    rm.Harmonic(0.15, 1.0))  # fmt: skip


def hard_rhs(w):
    return lambda t, y: [y[1], 0.15 * np.cos(w * t) - 0.05 * y[1] - y[0] - 0.5 * y[0] ** 3]


def test_a_range_that_starts_just_below_the_lower_fold():
    """At 1.1735 rad/s (0.05 % below the fold) the lower response is gone and Newton's method
    from the linear one failed: ConvergenceError. The first-harmonic root of the upper response
    starts the curve now; it is DOP853's one attractor there, 1.157661 rad."""
    curve = quiet(HARD, (1.1735, 2.0))
    here = curve.at(1.1735)
    reference = attractors(hard_rhs(1.1735), 2 * np.pi / 1.1735,
                           [(0.0, 0.0), (1.2, 0.0), (0.5, 0.0)], 1500.0)  # fmt: skip
    assert len(reference) == 1 and len(here) == 1
    np.testing.assert_allclose(here.amplitude, reference, rtol=1e-6)
    assert [round(f.frequency, 4) for f in curve.folds] == [1.5549, 1.1741]


@pytest.mark.parametrize("band, inside", [((1.54, 1.55), (1.54, 1.55)),
                                          ((1.5549, 1.6), (1.5549,)),
                                          ((1.5549209 / 1.03, 1.5549209),
                                           (1.5549209 / 1.03, 1.5549209))])  # fmt: skip
def test_the_middle_response_next_to_the_upper_fold(band, inside):
    """0.6 % to 3e-6 below the fold at 1.554926 rad/s: (1.54, 1.55) had the two stable
    responses without the saddle between them, silently; (1.5549, 1.6) had the lower one only;
    a range ending 3e-6 below the fold landed its upper branch on the saddle (the step rounded
    the fold beyond the end) and missed the upper response at the other end. Now each end
    inside the band has the three, periodic orbits of DOP853 (one period returns within 1e-6)."""
    curve = quiet(HARD, band)
    for w in inside:
        here = curve.at(w)
        assert len(here) == 3 and here.stable.sum() == 2, (w, here)
        for j in range(len(here)):
            x0, v0 = (float(s) for s in here.orbit(j, 0.0))
            assert one_period_return(hard_rhs(w), x0, v0, 2 * np.pi / w) < 1e-6


def test_the_stable_responses_next_to_the_upper_fold_are_dop853_attractors():
    """At 1.55 rad/s (0.3 % below the fold) the two stable responses of the curve over
    1.54..1.55 are those DOP853 settles on: from rest, and from the upper one's own orbit
    0.1 % off (its basin is narrow there)."""
    here = quiet(HARD, (1.54, 1.55)).at(1.55)
    upper = int(np.argmax(np.where(here.stable, here.amplitude, 0.0)))
    x0, v0 = (float(s) * 1.001 for s in here.orbit(upper, 0.0))
    found = attractors(hard_rhs(1.55), 2 * np.pi / 1.55, [(0.0, 0.0), (x0, v0)], 1500.0)
    assert len(found) == 2
    np.testing.assert_allclose(np.sort(here.amplitude[here.stable]), found, rtol=1e-6)


# x'' + 0.1·x' + x + x³ = 0.3·cos(W·t): folds at 1.3242 (reached sweeping down, jump-up) and
# 1.7797 rad/s (sweeping up, jump-down)
DUFFING = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=1.0),
                       rm.Harmonic(0.3, 1.0))  # fmt: skip


def duffing_rhs(w):
    return lambda t, y: [y[1], 0.3 * np.cos(w * t) - 0.1 * y[1] - y[0] - y[0] ** 3]


def test_fold_sweeps_where_the_points_off_a_fold_are_not_found(monkeypatch):
    """Where the corrector 1e-3 off a fold failed, its sweep was 'up' whatever the geometry
    (and its kind 'none'). It comes from its neighbouring points now: DOP853 from the fold's
    orbit 2e-3 beyond it in its sweep's direction jumps (up for 'jump-up', down for
    'jump-down'), and 2e-3 before it stays within 10 % of the fold's max |x|."""
    from rollmotion.response import _assemble

    monkeypatch.setattr(_assemble, "fold_sides", lambda balance, zf: None)
    curve = rm.frequency_response(DUFFING, (0.5, 2.5), harmonics=15)
    assert [round(f.frequency, 4) for f in curve.folds] == [1.7797, 1.3242]
    for fold in curve.folds:
        j = int(np.flatnonzero(curve.frequency == fold.frequency)[0])
        x0, v0 = (float(s) for s in curve.orbit(j, 0.0))
        ahead = 1 + 2e-3 if fold.sweep == "up" else 1 - 2e-3
        w = fold.frequency * ahead
        landed, drift = settle(duffing_rhs(w), x0, v0, 2 * np.pi / w, 2000.0)
        assert drift < 1e-7
        assert fold.kind == ("jump-up" if landed > 1.1 * fold.amplitude else "jump-down")
        assert landed < 0.9 * fold.amplitude or fold.kind == "jump-up", (fold, landed)
        w = fold.frequency / ahead
        stayed, drift = settle(duffing_rhs(w), x0, v0, 2 * np.pi / w, 2000.0)
        assert drift < 1e-7 and abs(stayed / fold.amplitude - 1) < 0.1, (fold, stayed)
