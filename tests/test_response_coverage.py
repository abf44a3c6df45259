"""Every response branch in the range, or a warning: ranges that end inside a hysteresis band,
parametric branches from tongue edges far from the range, even-order tongues that the
odd-harmonic balance cannot see, and fold kinds that do not depend on the point spacing; against
scipy's DOP853 (rtol 1e-10) and rm.stability_chart."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

import rollmotion as rm

# x'' + 0.1·x' + x + x³ = 0.3·cos(W·t): folds at 1.3242 and 1.7797 rad/s (three responses
# between them)
HARDENING = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=1.0),
                         rm.Harmonic(0.3, 1.0))  # fmt: skip


def steady(rhs, x0, v0, period, t_end):
    """(max |x| over the last period, |Δx| over it) of a DOP853 run (rtol 1e-10) to a whole
    number of periods >= t_end, the peaks refined by a cubic Hermite spline through (t, x, x')."""
    t_end = math.ceil(t_end / period) * period
    t = np.linspace(t_end - period, t_end, 2001)
    out = solve_ivp(rhs, (0.0, t_end), [x0, v0], method="DOP853", rtol=1e-10, atol=1e-12,
                    t_eval=t)  # fmt: skip
    x, v = out.y
    spline = CubicHermiteSpline(t, x, v)
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if t[0] <= r <= t[-1]]
    return max([*peaks, *np.abs(x)]), abs(x[-1] - x[0])


def hardening_rhs(w):
    def rhs(t, y):
        return [y[1], 0.3 * np.cos(w * t) - 0.1 * y[1] - y[0] - y[0] ** 3]

    return rhs


def attractors(rhs, period, starts, t_end):
    """The distinct steady amplitudes reached by DOP853 from the initial states."""
    found: list[float] = []
    for x0, v0 in starts:
        amplitude, drift = steady(rhs, x0, v0, period, t_end)
        assert drift < 1e-8, (x0, v0, drift)
        if not any(abs(amplitude - a) <= 1e-6 * a for a in found):
            found.append(amplitude)
    return sorted(found)


def one_period_return(rhs, x0, v0, period):
    """|(x, v)(T) - (x, v)(0)| of one DOP853 period from (x0, v0): ~0 on a periodic orbit."""
    out = solve_ivp(rhs, (0.0, period), [x0, v0], method="DOP853", rtol=1e-12, atol=1e-14)
    return float(np.max(np.abs(out.y[:, -1] - [x0, v0])))


@pytest.mark.parametrize("band, end", [((0.5, 1.4), 1.4), ((1.4, 2.5), 1.4), ((1.4, 1.6), 1.6)])
def test_a_range_that_ends_inside_the_hysteresis_band_has_every_response_there(band, end):
    """The curve from the lower end used to leave through the upper one on one branch, and the
    other two responses at that end (and, from 1.4 rad/s up, the upper and middle ones) were
    missing without a warning: DOP853 from several initial states settles on two attractors
    at 1.4 rad/s (0.33966 and 1.25975 rad) and at 1.6 rad/s, and the unstable orbit between
    them is a periodic orbit of DOP853."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        curve = rm.frequency_response(HARDENING, band, harmonics=15)
    assert curve.frequency.min() == band[0] and curve.frequency.max() == band[1]
    here = curve.at(end)
    assert len(here) == 3 and here.stable.sum() == 2, here
    rhs = hardening_rhs(end)
    period = 2 * np.pi / end
    reference = attractors(rhs, period, [(0.0, 0.0), (1.5, 0.0), (0.5, 0.0), (-1.2, 0.5)], 800.0)
    assert len(reference) == 2
    np.testing.assert_allclose(np.sort(here.amplitude[here.stable]), reference, rtol=1e-6)
    middle = int(np.flatnonzero(~here.stable)[0])
    x0, v0 = here.orbit(middle, 0.0)
    assert one_period_return(rhs, float(x0), float(v0), period) < 1e-6 * here.amplitude[middle]
    assert reference[0] < here.amplitude[middle] < reference[1]


def test_an_end_whose_responses_are_not_all_found_is_named(monkeypatch):
    """Where Newton's method fails from the first-harmonic estimates of the responses at an end
    (one iteration allowed here) and the corrector at the estimate's amplitude fails too
    (made to here), the end is named rather than the missing branches passed over in silence."""
    from rollmotion.response import _ends, _trace

    monkeypatch.setattr(_trace, "_GUESS_ITERATIONS", 1)
    monkeypatch.setattr(_ends, "at_amplitude", lambda *args: None)
    with pytest.warns(rm.ConvergenceWarning, match=r"at W = 1\.4 rad/s \(an end of the range\) "
                      r"the first-harmonic balance has 3 responses but 1 were found"):  # fmt: skip
        rm.frequency_response(HARDENING, (0.5, 1.4))


# light damping, strong forcing: small loops of the superharmonic resonance of order 3 near
# 0.27 and 0.46 rad/s below the main one
LIGHT = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=1.0, c3=1.0),
                     rm.Harmonic(1.0, 1.0))  # fmt: skip


def light_rhs(w):
    def rhs(t, y):
        return [y[1], np.cos(w * t) - 0.02 * y[1] - y[0] - y[0] ** 3]

    return rhs


def wider_steps(monkeypatch, factor):
    """The continuation with its steps (and so the spacing of the points) scaled by factor."""
    from rollmotion.response import _trace

    original = _trace.tracer

    def tracer(balance, reference, lo, hi):
        trace = original(balance, reference, lo, hi)
        trace.step *= factor
        trace.max_step *= factor
        return trace

    monkeypatch.setattr(_trace, "tracer", tracer)


@pytest.fixture(scope="module")
def light_curves():
    with pytest.MonkeyPatch.context() as patch, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the loops' truncation estimate
        default = rm.frequency_response(LIGHT, (0.2, 2.5), harmonics=25)
        wider_steps(patch, 2.0)
        wide = rm.frequency_response(LIGHT, (0.2, 2.5), harmonics=25)
    return default, wide


def test_fold_kinds_do_not_depend_on_the_point_spacing(light_curves):
    """The kind came from the stability of the fold's neighbouring points: at the default
    spacing a point 2e-7 past the fold at 0.26884 rad/s, whose multiplier 1.00001 (the fold's
    own is 1.000012, a truncation error) read as unstable, made it 'none', and twice the
    spacing 'jump-up'. Now it is the fold's own, the same at both spacings."""
    default, wide = light_curves
    assert len(default) != len(wide)
    assert len(default.folds) == len(wide.folds) == 5
    for a, b in zip(default.folds, wide.folds):
        assert abs(a.frequency / b.frequency - 1) < 1e-9
        assert (a.kind, a.sweep) == (b.kind, b.sweep), (a, b)
    assert all(f.kind != "none" for f in default.folds)


@pytest.mark.parametrize("near", [0.2701, 0.26884, 1.6497])
def test_fold_kinds_say_where_a_sweep_lands_as_dop853_does(light_curves, near):
    """Past a fold (2e-3 of its frequency beyond it, in the sweep's direction) DOP853 from the
    fold's orbit lands on the other stable response: above the fold's max |x| for 'jump-up',
    below for 'jump-down'. The superharmonic loops' folds used to be 'jump-up' (their stable
    side lies below the saddle's) where the sweep lands lower, on the main curve."""
    curve = light_curves[0]
    fold = min(curve.folds, key=lambda f: abs(f.frequency - near))
    assert abs(fold.frequency - near) < 1e-4
    j = int(np.flatnonzero(curve.frequency == fold.frequency)[0])
    x0, v0 = curve.orbit(j, 0.0)
    w = fold.frequency * (1 + 2e-3 if fold.sweep == "up" else 1 - 2e-3)
    landed, drift = steady(light_rhs(w), float(x0), float(v0), 2 * np.pi / w, 3000.0)
    assert drift < 1e-8
    assert fold.kind == ("jump-up" if landed > fold.amplitude else "jump-down"), (fold, landed)
    here = curve.at(w)
    assert np.min(np.abs(here.amplitude[here.stable] / landed - 1)) < 1e-4


# parametric roll alone, h = 0.4: the principal tongue near We = 2 rad/s and the second one
# (even order) near We = ω0 = 1 rad/s
MATHIEU = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=1.0, c3=0.3),
                       parametric=rm.Parametric(0.4, 1.0))  # fmt: skip


def mathieu_rho(we):
    """The largest |multiplier| over one encounter period of x'' + 0.02·x' + (1 + 0.4·cos(We·t))·x
    = 0 (DOP853, rtol 1e-12), and its sign."""

    def rhs(t, y):
        return [y[1], -0.02 * y[1] - (1 + 0.4 * np.cos(we * t)) * y[0]]

    period = 2 * np.pi / we
    columns = [solve_ivp(rhs, (0, period), e, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
               for e in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
    rho = np.linalg.eigvals(np.array(columns).T)
    top = rho[int(np.argmax(np.abs(rho)))]
    return float(abs(top)), float(np.sign(top.real))


def test_an_even_order_tongue_is_named_not_called_stable():
    """Over 0.9..1.3 rad/s the curve used to be empty with 'the upright state is stable' (from
    one multiplier at 1.08 rad/s), where DOP853's Mathieu multiplier is +1.065 at 0.985 rad/s:
    the second tongue, whose rolling (at the encounter period) the balance in odd harmonics of
    We/2 cannot represent. Now the band is named, its edges those of DOP853 to 1e-5, and a
    small roll there grows in DOP853 (of the nonlinear equation) to a steady rolling."""
    from scipy.optimize import brentq

    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(MATHIEU, (0.9, 1.3))
    assert len(curve) == 0
    said = [str(w.message) for w in record]
    assert not [m for m in said if "upright state is stable" in m], said
    named = [m for m in said if "unstable over We = " in m and "even order" in m]
    assert len(named) == 1, said
    lo, hi = (float(v) for v in named[0].split("unstable over We = ")[1].split(" rad/s")[0]
              .split(".."))  # fmt: skip
    edges = [brentq(lambda we: mathieu_rho(we)[0] - 1.0, a, b, xtol=1e-12)
             for a, b in ((0.95, 0.985), (0.985, 1.02))]  # fmt: skip
    np.testing.assert_allclose([lo, hi], edges, rtol=1e-5)  # printed to 6 digits
    top, sign = mathieu_rho(0.985)
    assert top > 1.06 and sign > 0  # ρ > +1: the encounter period
    assert mathieu_rho(0.95)[0] < 1 and mathieu_rho(1.02)[0] < 1

    def rhs(t, y):
        return [y[1], -0.02 * y[1] - (y[0] + 0.3 * y[0] ** 3) * (1 + 0.4 * np.cos(0.985 * t))]

    amplitude, drift = steady(rhs, 1e-3, 0.0, 2 * np.pi / 0.985, 3000.0)
    assert amplitude > 0.05 and drift < 1e-6 * amplitude  # steady rolling at the encounter period


def test_an_even_order_tongue_beside_the_branches_is_named():
    """Over 0.9..2.4 rad/s the principal tongue's branches were traced and nothing said of the
    second tongue at 0.969..1.004 rad/s."""
    match = r"unstable over We = 0\.9693\d*\.\.1\.0038\d* rad/s .* no branch point .*even order"
    with pytest.warns(rm.ConvergenceWarning, match=match):
        curve = rm.frequency_response(MATHIEU, (0.9, 2.4), harmonics=9)
    assert len(curve) > 0 and curve.frequency.min() > 1.7


# hardening parametric roll: the principal tongue at We = 1.849..2.146 rad/s, its branches
# bending up along the backbone (We ≈ 2·ω(A)) to We = 4.4..4.8 rad/s at A ≈ 2.2..2.9 rad
HARD_MATHIEU = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=1.0, c3=1.0),
                            parametric=rm.Parametric(0.3, 2.0))  # fmt: skip


def test_a_branch_from_a_tongue_far_below_the_range_is_found():
    """The scan for tongue edges covered lo/2..2·hi = 2.2..9.6 rad/s only: the curve over
    4.4..4.8 rad/s was empty, said 'no parametric roll found', where DOP853 at 4.6 rad/s has
    two attractors, upright and a roll of 2.7547 rad at twice the encounter period. (A third,
    of 5.7551 rad at the encounter period, grows in the second tongue: it is named, not traced;
    see tests/test_response_tongues.py.)"""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(HARD_MATHIEU, (4.4, 4.8), harmonics=15)
    said = [str(w.message) for w in record]
    assert len(said) == 1 and "the tongue of order n = 2" in said[0], said
    assert 1.84 < curve.bifurcations[0] < 1.85 and 2.14 < curve.bifurcations[1] < 2.15
    assert curve.frequency.min() == 4.4 and curve.frequency.max() == 4.8
    here = curve.at(4.6)
    assert here.stable.sum() == 1

    def rhs(t, y):
        return [y[1], -0.02 * y[1] - (y[0] + y[0] ** 3) * (1 + 0.3 * np.cos(4.6 * t))]

    period = 2 * (2 * np.pi / 4.6)
    reference = attractors(rhs, period, [(1e-3, 0.0), (2.7, 0.0), (-2.5, 1.0)], 2000.0)
    assert len(reference) == 2 and reference[0] < 1e-9
    np.testing.assert_allclose(here.amplitude[here.stable], reference[1], rtol=1e-6)


# damping weak at intermediate speeds: an isola of large responses above the main peak
ISOLA = rm.RollModel(rm.Damping(linear=0.05, quadratic=-0.3, cubic=0.5),
                     rm.Restoring(c1=1.0, c3=0.1), rm.Harmonic(0.0026, 1.0))  # fmt: skip


def test_an_isola_inside_the_range_is_found_without_a_start():
    """Over 0.95..1.05 rad/s the curve had the main peak only (< 0.1 rad), silently: DOP853 at
    1.005 rad/s settles on 0.0758 rad from rest and on 0.3665 rad from a large roll. The
    first-harmonic balance has three responses there; the two the main curve does not explain
    start the isola, followed round until it closes."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        curve = rm.frequency_response(ISOLA, (0.95, 1.05), harmonics=15)
    isola = curve.branch == 1
    assert set(curve.branch) == {0, 1} and curve.amplitude[isola].min() > 0.2
    np.testing.assert_allclose(curve.coefficients[isola][0], curve.coefficients[isola][-1],
                               atol=1e-12)  # fmt: skip
    assert [f.kind for f in curve.folds] == ["jump-down", "jump-down"]
    here = curve.at(1.005)
    assert len(here) == 3

    def rhs(t, y):
        v = y[1]
        damping = 0.05 * v - 0.3 * abs(v) * v + 0.5 * v**3
        return [v, 0.0026 * np.cos(1.005 * t) - damping - y[0] - 0.1 * y[0] ** 3]

    reference = attractors(rhs, 2 * np.pi / 1.005, [(0.0, 0.0), (0.0, 0.37)], 4000.0)
    assert len(reference) == 2
    np.testing.assert_allclose(np.sort(here.amplitude[here.stable]), reference, rtol=1e-6)
