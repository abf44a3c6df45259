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
    (one iteration allowed here), the end is named rather than the missing branches passed over
    in silence."""
    from rollmotion.response import _trace

    monkeypatch.setattr(_trace, "_GUESS_ITERATIONS", 1)
    with pytest.warns(rm.ConvergenceWarning, match=r"at W = 1\.4 rad/s \(an end of the range\) "
                      r"the first-harmonic balance has 3 responses but 1 were found"):  # fmt: skip
        rm.frequency_response(HARDENING, (0.5, 1.4))
