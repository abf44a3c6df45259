"""Parametric roll over narrow ranges of encounter frequency, against DOP853.

The branches of parametric roll start at the upright state's branch points (the tongues'
edges), often beyond a narrow range, and may leave the range and come back into it. Before,
they were followed in steps scaled by the range's width (thousands of steps to reach it from a
branch point beyond it: "max_points reached", or a corrector that failed at its first step)
and only until they moved away from the range, so that curves over ranges of 0.02 % to 3 %
came out empty or lacking responses, some with a warning that none entered the range.

Each response found at a frequency of the range is shot onto a DOP853 orbit (rtol 1e-11) of
twice the encounter period, with its variational equations for the stability.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

import rollmotion as rm
from rollmotion.errors import ConvergenceWarning

C1 = 0.36  # 1/s²: ω0 = 0.6 rad/s


def model(d1: float, d2: float, d3: float, c3: float, h: float) -> rm.RollModel:
    return rm.RollModel(rm.Damping(linear=d1, quadratic=d2, cubic=d3),
                        rm.Restoring(c1=C1, c3=c3), parametric=rm.Parametric(h, 1.0))  # fmt: skip


def shot(
    parameters: tuple[float, float, float, float, float], we: float, x0: float, v0: float
) -> tuple[float, float]:
    """The orbit of x'' + d1·v + d2·|v|·v + d3·v³ + (c1·x + c3·x³)·(1 + h·cos(We·t)) = 0 of
    period 4π/We through a state near (x0, v0) at t = 0, by Newton's method on DOP853's return
    map: its max |x| (rad, spline refined) and its largest Floquet multiplier's modulus."""
    d1, d2, d3, c3, h = parameters

    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v, a, b, c, d = y
        q = 1.0 + h * math.cos(we * t)
        damping = d1 + 2.0 * d2 * abs(v) + 3.0 * d3 * v * v
        slope = (C1 + 3.0 * c3 * x * x) * q
        return [v, -(d1 * v + d2 * abs(v) * v + d3 * v**3) - (C1 * x + c3 * x**3) * q,
                c, d, -slope * a - damping * c, -slope * b - damping * d]  # fmt: skip

    period = 4.0 * math.pi / we
    t = np.linspace(0.0, period, 2001)
    y = np.array([x0, v0])
    for _ in range(10):
        out = solve_ivp(rhs, (0.0, period), [*y, 1.0, 0.0, 0.0, 1.0], method="DOP853",
                        rtol=1e-11, atol=1e-13, t_eval=t)  # fmt: skip
        end = out.y[:2, -1]
        monodromy = np.array([[out.y[2, -1], out.y[3, -1]], [out.y[4, -1], out.y[5, -1]]])
        if np.max(np.abs(end - y)) < 1e-10:
            break
        y = y - np.linalg.solve(monodromy - np.eye(2), end - y)
    assert np.max(np.abs(end - y)) < 1e-10
    spline = CubicHermiteSpline(t, out.y[0], out.y[1])
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if 0.0 <= r <= period]
    largest = float(np.max(np.abs(np.linalg.eigvals(monodromy))))
    return max([*peaks, *np.abs(out.y[0])]), largest


@pytest.mark.parametrize(
    ("parameters", "frequency", "we", "amplitudes"),
    [
        # the third tongue's branch, both ends beyond the range (before: an empty curve and
        # "the continuation corrector failed at We = 0.389972 rad/s" at its first step)
        ((0.01, 0.1, 0.05, 0.3, 0.5), (0.389, 0.396), 0.3926, [0.0499894]),
        ((0.01, 0.1, 0.05, 0.3, 0.5), (0.3925, 0.3927), 0.3926, [0.0499894]),
        # softening, 0.1 % wide, 14 % below the principal tongue, whose branch from its lower
        # edge first moves away from the range and folds back into it (before: empty, the
        # corrector failing at the first step from 1.0469 and 1.34452 rad/s, and "no branch
        # of rolling from a tongue edge ... enters it")
        ((0.01, 0.2, 0.0, -0.1, 0.5), (0.89955, 0.90045), 0.9, [1.309196, 1.451076]),
        # hardening, 0.1 % wide above the tongue (before: empty, "max_points reached")
        ((0.01, 0.2, 0.0, 0.3, 0.5), (1.5992, 1.6008), 1.6, [0.939770, 1.294851]),
        ((0.01, 0.2, 0.0, -0.1, 0.3), (1.1068, 1.1080), 1.1074, [0.262836, 0.803591]),
        # 0.9 % wide: before, an empty curve without any warning
        ((0.01, 0.2, 0.0, -0.1, 0.3), (1.10, 1.11), 1.105, [0.353278, 0.803032]),
    ],
)
def test_a_narrow_range_has_the_responses_of_dop853(parameters, frequency, we, amplitudes):
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(model(*parameters), frequency, harmonics=15)
    said = [str(w.message) for w in record if issubclass(w.category, ConvergenceWarning)]
    assert not any("corrector failed" in s or "max_points" in s for s in said), said
    here = curve.at(we)
    assert sorted(here.amplitude) == pytest.approx(amplitudes, rel=1e-5)
    for k in range(len(here)):
        x0, v0 = here.orbit(k, 0.0)
        amplitude, largest = shot(parameters, we, float(x0), float(v0))
        # H = 15: the harmonic balance is within 1.5e-6 of DOP853 here
        assert here.amplitude[k] == pytest.approx(amplitude, rel=1e-5)
        assert bool(here.stable[k]) == (largest < 1.0), (k, largest)


def test_a_narrow_range_is_resolved_as_finely_as_its_width_asks():
    """Inside the range, steps as short in ln We as a trace scaled by the range's own width
    takes (5 % of ln(hi/lo)): 0.1 % wide, the two branches have tens of points each."""
    curve = rm.frequency_response(
        model(0.01, 0.2, 0.0, -0.1, 0.5), (0.89955, 0.90045), harmonics=15
    )
    branches = np.unique(curve.branch)
    assert len(branches) == 2  # the two responses at 0.9 rad/s above
    for branch in branches:
        w = curve.frequency[curve.branch == branch]
        assert len(w) >= 20
        assert np.max(np.abs(np.diff(np.log(w)))) <= 0.05 * math.log(0.90045 / 0.89955) * 1.001


def test_a_narrow_range_of_a_gz_table_model_has_the_responses_of_dop853():
    """A softening GZ curve (0 to 80 deg), h = 0.5: over 0.59..0.62 rad/s the branch from the
    principal tongue's upper edge (1.3436 rad/s) first moves away from the range, then turns
    and comes down through it (before: an empty curve, "corrector failed" at 0.389694 rad/s;
    then, followed only to its branch point's side of the range, the 1.2236 rad response was
    missing). DOP853 on scipy's PchipInterpolator of the odd-extended table."""
    from scipy.interpolate import PchipInterpolator

    angle = np.radians(np.arange(0.0, 81.0, 2.5))
    gz = np.sin(angle) * (1.0 - (angle / 1.3) ** 2)
    ship = rm.RollModel(rm.Damping(linear=0.01, quadratic=0.1),
                        rm.Restoring.from_gz(angle, gz, natural_frequency=0.6, gm=1.0),
                        parametric=rm.Parametric(0.5, 1.0))  # fmt: skip
    curve = rm.frequency_response(ship, (0.59, 0.62), harmonics=15)
    we = 0.6018
    here = curve.at(we)
    assert sorted(here.amplitude) == pytest.approx([1.170210, 1.223582], rel=1e-5)
    table = PchipInterpolator(np.concatenate([-angle[:0:-1], angle]),
                              np.concatenate([-gz[:0:-1], gz]))  # fmt: skip

    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [
            v,
            -(0.01 * v + 0.1 * abs(v) * v)
            - 0.36 * float(table(x)) * (1.0 + 0.5 * math.cos(we * t)),
        ]

    period = 4.0 * math.pi / we
    for k in range(len(here)):
        y = np.array(here.orbit(k, 0.0), dtype=float)
        for _ in range(12):
            end = solve_ivp(rhs, (0.0, period), y, method="DOP853", rtol=1e-11, atol=1e-13).y[:, -1]
            if np.max(np.abs(end - y)) < 1e-9:
                break
            jac = np.empty((2, 2))
            for j in range(2):
                step = np.zeros(2)
                step[j] = 1e-7
                moved = solve_ivp(rhs, (0.0, period), y + step, method="DOP853", rtol=1e-11,
                                  atol=1e-13).y[:, -1]  # fmt: skip
                jac[:, j] = (moved - end) / 1e-7
            y = y - np.linalg.solve(jac - np.eye(2), end - y)
        orbit = solve_ivp(rhs, (0.0, period), y, method="DOP853", rtol=1e-11, atol=1e-13,
                          dense_output=True)  # fmt: skip
        # multipliers of 178 and 1388 magnify DOP853's own error in the return
        assert np.max(np.abs(orbit.y[:, -1] - y)) < 1e-6
        peak = float(np.max(np.abs(orbit.sol(np.linspace(0.0, period, 4001))[0])))
        # H = 15, the truncation estimate 1.6e-6 here
        assert here.amplitude[k] == pytest.approx(peak, rel=1e-5)
        assert not here.stable[k]  # both unstable: DOP853's largest |multiplier| 178 and 1388
