"""frequency_response without continuation (natural continuation) at the angle of vanishing
stability and with too many frequencies, against DOP853 shooting."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rollmotion as rm

# softening, |v|v damped: the response below resonance grows past the angle of vanishing
# stability 1.405 rad near W = 0.26 rad/s
SHIP = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.004), rm.Restoring(c1=0.3948, c3=-0.2),
                    rm.Harmonic(0.03, 0.6))  # fmt: skip


def shooting_amplitude(w: float, x0: float, v0: float) -> float:
    """max |x| of the W-periodic orbit of x'' + 0.04x' + 0.004|x'|x' + 0.3948x - 0.2x³ =
    0.03cos(Wt): Newton on DOP853's period map (rtol 1e-11) from (x0, v0), max |x| from 20001
    samples of the dense output."""

    def rhs(t, y):
        x, v, *p = y
        a = 0.03 * np.cos(w * t) - 0.04 * v - 0.004 * abs(v) * v - 0.3948 * x + 0.2 * x**3
        jac = np.array([[0.0, 1.0], [-0.3948 + 0.6 * x * x, -0.04 - 0.008 * abs(v)]])
        return [v, a, *(jac @ np.reshape(p, (2, 2))).ravel()]

    def escaped(t, y):  # past the hill top for good: no periodic orbit from here
        return abs(y[0]) - 3.0

    escaped.terminal = True
    period, y = 2 * np.pi / w, np.array([x0, v0])
    for _ in range(20):
        run = solve_ivp(rhs, (0, period), [*y, 1, 0, 0, 1], method="DOP853", rtol=1e-11,
                        atol=1e-13, dense_output=True, events=escaped)  # fmt: skip
        assert run.status == 0, "the shooting escaped"
        residual = run.y[:2, -1] - y
        if np.max(np.abs(residual)) < 1e-11:
            break
        y = y - np.linalg.solve(run.y[2:, -1].reshape(2, 2) - np.eye(2), residual)
    return float(np.max(np.abs(run.sol(np.linspace(0, period, 20001))[0])))


def test_natural_continuation_stops_past_the_angle_of_vanishing_stability():
    """It went on past capsize (1.406, 1.411 rad > 1.405 rad) without a word."""
    vanishing = SHIP.angle_of_vanishing_stability
    with pytest.warns(rm.RangeWarning, match="angle of vanishing stability 1.405 rad"):
        curve = rm.frequency_response(SHIP, np.linspace(0.9, 0.25, 61), continuation=False,
                                      harmonics=15)  # fmt: skip
    assert curve.amplitude[-1] > vanishing
    assert np.all(curve.amplitude[:-1] <= vanishing)
    assert curve.frequency[-1] > 0.25  # it stopped there, short of the list's end
    # the last two points are DOP853's periodic orbits, one either side of the angle
    for k in (-2, -1):
        w, c = curve.frequency[k], curve.coefficients[k]
        x0, v0 = c[0] + c[1::2].sum(), w * (np.arange(1, 16) * c[2::2]).sum()
        assert abs(shooting_amplitude(w, x0, v0) - curve.amplitude[k]) < 1e-4
    below = curve.frequency[-2]
    x0 = curve.coefficients[-2][1::2].sum()
    v0 = below * (np.arange(1, 16) * curve.coefficients[-2][2::2]).sum()
    assert shooting_amplitude(below, x0, v0) < vanishing


def test_too_many_frequencies_are_refused_before_they_run():
    with pytest.raises(rm.InvalidArgumentError, match="frequency: 100001 values, more than"):
        rm.frequency_response(SHIP, np.linspace(0.5, 0.7, 100_001), continuation=False)


def test_a_wave_moment_beyond_the_largest_restoring_moment_is_named():
    """M = 0.4 rad/s² against max R = (2/3)·c1·sqrt(c1/(-3·c3)) = 0.2135 rad/s² at 0.811 rad
    (closed form): no bounded roll below resonance; it advised a start further from resonance."""
    c1, c3 = 0.3948, -0.2
    largest = 2.0 / 3.0 * c1 * np.sqrt(c1 / (-3.0 * c3))
    ship = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.004), rm.Restoring(c1=c1, c3=c3),
                        rm.Harmonic(0.4, 0.6))  # fmt: skip
    with pytest.raises(rm.ConvergenceError, match="exceeds the largest restoring moment") as err:
        rm.frequency_response(ship, (0.2, 1.2))
    shown = float(str(err.value).split("largest restoring moment ")[1].split(" ")[0])
    assert abs(shown - largest) < 1e-4 * largest
