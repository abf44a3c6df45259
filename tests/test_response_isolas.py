"""Isolas of the forced curve that no grid frequency falls in: found from the ridge of the
first-harmonic balance, for ranges of any width; against scipy's DOP853 (rtol 1e-10) and the
closed-form describing function of a polynomial model."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

import rollmotion as rm
from rollmotion.response._balance import Balance, model_terms
from rollmotion.response._isolas import ridge_frequencies

# x'' + 0.05·x' - 0.3·|x'|·x' + 0.5·x'^3 + x + 0.1·x^3 = 0.0026·cos(W·t): the damping is weak at
# speeds near 0.34 rad/s, where the first-harmonic balance has an isola only 0.55 % wide in W
ISOLA = rm.RollModel(rm.Damping(linear=0.05, quadratic=-0.3, cubic=0.5),
                     rm.Restoring(c1=1.0, c3=0.1), rm.Harmonic(0.0026, 1.0))  # fmt: skip


def first_harmonic_isola() -> tuple[float, float]:
    """The span of W (rad/s) where the closed-form first-harmonic balance of ISOLA,
    F = A·|1 + 0.075·A² - W² + i·W·d(A·W)| - M, d(V) = 0.05 - 0.8·V/π + 0.375·V², has three
    roots in A (counted on a fine grid)."""
    a = np.geomspace(1e-3, 1.0, 4000)
    w = np.linspace(0.99, 1.02, 3001)[:, None]
    d = 0.05 - 0.8 * a * w / math.pi + 0.375 * (a * w) ** 2
    f = a * np.abs(1.0 + 0.075 * a**2 - w**2 + 1j * w * d) - 0.0026
    roots = np.sum(f[:, :-1] * f[:, 1:] < 0.0, axis=1)
    three = w[roots >= 3, 0]
    return float(three.min()), float(three.max())


def upper_response(frequency: float) -> float:
    """max |x| (rad) of DOP853's steady roll at W from a large initial roll rate (0.35 rad/s),
    over the last period of a run to >= 4000 s (the peaks refined by a cubic Hermite spline)."""

    def rhs(t, y):
        v = y[1]
        damping = 0.05 * v - 0.3 * abs(v) * v + 0.5 * v**3
        return [v, 0.0026 * np.cos(frequency * t) - damping - y[0] - 0.1 * y[0] ** 3]

    period = 2.0 * math.pi / frequency
    t_end = math.ceil(4000.0 / period) * period
    t = np.linspace(t_end - period, t_end, 2001)
    out = solve_ivp(rhs, (0.0, t_end), [0.0, 0.35], method="DOP853", rtol=1e-10, atol=1e-12,
                    t_eval=t)  # fmt: skip
    x, v = out.y
    assert abs(x[-1] - x[0]) < 1e-8
    spline = CubicHermiteSpline(t, x, v)
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if t[0] <= r <= t[-1]]
    return max([*peaks, *np.abs(x)])


@pytest.fixture(scope="module")
def dop853_upper() -> float:
    return upper_response(1.003)


def test_the_ridge_frequency_lies_inside_the_first_harmonic_isola():
    """The ridge's local minimum below zero gives a frequency inside the closed-form
    first-harmonic isola (1.00054..1.00602 rad/s), whatever the range around it."""
    low, high = first_harmonic_isola()
    assert 1.0004 < low < 1.0007 and 1.0059 < high < 1.0062
    balance = Balance(model_terms(ISOLA, None), 15)
    for band in [(0.5, 1.5), (0.1, 10.0), (0.999, 1.01)]:
        found = ridge_frequencies(balance, *band, 10.0)
        assert len(found) == 1 and low < found[0] < high
    assert len(ridge_frequencies(balance, 1.01, 2.0, 10.0)) == 0


def test_a_model_without_an_isola_has_no_ridge_frequency():
    """With damping that grows with the speed, F(A, W_r(A)) = A·W_r·d - M rises with A: no
    minimum below zero, so no frequency is added to the grid (no Newton solve is spent)."""
    ship = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.004),
                        rm.Restoring(c1=0.3948, c3=-0.2), rm.Harmonic(0.02, 0.6))  # fmt: skip
    duffing = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0, c3=0.5),
                           rm.Harmonic(0.15, 1.0))  # fmt: skip
    for model in (ship, duffing):
        balance = Balance(model_terms(model, None), 7)
        assert len(ridge_frequencies(balance, 0.01, 100.0, 10.0)) == 0


@pytest.mark.parametrize("band", [(0.5, 1.5), (0.5, 2.0), (0.3, 3.0), (0.1, 10.0)])
def test_an_isola_narrower_than_the_grid_is_found(band, dop853_upper):
    """Review 19, F4: over these ranges no frequency of the 96-frequency grid falls inside the
    isola (0.55 % wide), and the curve had the main branch only, silently. DOP853 at 1.003 rad/s
    settles on 0.348120 rad from a large roll (and on 0.079752 rad from rest)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        curve = rm.frequency_response(ISOLA, band, harmonics=15)
    assert set(curve.branch) == {0, 1}
    here = curve.at(1.003)
    assert len(here) == 3
    stable = np.sort(here.amplitude[here.stable])
    assert len(stable) == 2
    np.testing.assert_allclose(stable[1], dop853_upper, rtol=1e-5)
    np.testing.assert_allclose(dop853_upper, 0.348120, rtol=2e-6)
