"""Responses of frequency_response next to a fold against periodic orbits of scipy's DOP853
(rtol 1e-11) found by shooting, with right-hand sides of our own (review 21 F1, F4).

The hardening Duffing x'' + 0.05·x' + x + 0.5·x³ = 0.15·cos(W·t) jumps down at 1.5549256 rad/s;
a range that started 0.6–1.3 % below the fold had only the lower response at its start (the
first-harmonic roots of the upper response and the saddle, 1.1 % apart, fell between two points
of the amplitude grid, 3.6 % apart), and so no upper branch and no fold, silently. The same
with |v|·v damping (x'' + 0.02·|x'|·x' + x + 0.5·x³ = 0.15·cos(W·t), fold at 1.5629194 rad/s).
``FrequencyResponse.at`` 3e-5 below the fold dropped the stable upper response (the chord's
point between the last point before the fold and the fold lay nearer the saddle)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rollmotion as rm

#: max |x| of the harmonic balance (H = 15) against DOP853's orbit, relative: the truncation
#: estimate is below 1e-8 there, the DOP853 orbit's error about 1e-10
AMPLITUDE_RTOL = 1e-6

LINEAR = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0, c3=0.5),
                      forcing=rm.Harmonic(0.15, 1.0))  # fmt: skip
QUADRATIC = rm.RollModel(rm.Damping(quadratic=0.02), rm.Restoring(c1=1.0, c3=0.5),
                         forcing=rm.Harmonic(0.15, 1.0))  # fmt: skip
#: the jump-down folds (rad/s), from curves over 1.0..2.5 rad/s (far from any end)
FOLD = {"linear": 1.5549256, "quadratic": 1.5629194}


def damping(name: str):
    """D(v) and D'(v) of the model, written out here."""
    if name == "linear":
        return (lambda v: 0.05 * v), (lambda v: 0.05)
    return (lambda v: 0.02 * abs(v) * v), (lambda v: 0.04 * abs(v))


def written(name: str) -> Written:
    """The model ``name`` written out here (``Written``)."""
    d, slope = damping(name)
    return Written(d, slope, lambda x: x + 0.5 * x**3, lambda x: 1.0 + 1.5 * x * x, 0.15)


class Written:
    """x'' + D(x') + R(x) = M·cos(W·t) written out here: D, D', R, R' and M."""

    def __init__(self, d, slope, r, stiffness, m):
        self.d, self.slope, self.r, self.stiffness, self.m = d, slope, r, stiffness, m


def polynomial(d1=0.0, d2=0.0, d3=0.0, c1=1.0, c3=0.0, c5=0.0, m=0.0) -> Written:
    """x'' + d1·x' + d2·|x'|·x' + d3·x'³ + c1·x + c3·x³ + c5·x⁵ = m·cos(W·t), written out."""
    return Written(lambda v: d1 * v + d2 * abs(v) * v + d3 * v**3,
                   lambda v: d1 + 2.0 * d2 * abs(v) + 3.0 * d3 * v * v,
                   lambda x: c1 * x + c3 * x**3 + c5 * x**5,
                   lambda x: c1 + 3.0 * c3 * x * x + 5.0 * c5 * x**4, m)  # fmt: skip


def shoot_orbit(model: Written, w: float, x0: float, v0: float):
    """The periodic orbit of period 2π/W through a state near (x0, v0): Newton's method on the
    DOP853 period map (rtol 1e-11), y <- y - (M - I)⁻¹·(φ(y) - y), M the monodromy from the
    variational equations, to a return below 1e-10 rad. Returns (max |x|, the largest
    |multiplier|, the return)."""

    def rhs(t, y):
        x, v, a, b, c, e = y
        k = model.stiffness(x)
        s = model.slope(v)
        return [v, model.m * math.cos(w * t) - model.d(v) - model.r(x),
                c, e, -k * a - s * c, -k * b - s * e]  # fmt: skip

    period = 2.0 * math.pi / w
    y = np.array([x0, v0])
    for _ in range(12):
        out = solve_ivp(rhs, (0.0, period), [*y, 1.0, 0.0, 0.0, 1.0], method="DOP853",
                        rtol=1e-11, atol=1e-13)  # fmt: skip
        end = out.y[:2, -1]
        monodromy = out.y[2:, -1].reshape(2, 2)  # [[δx, δx], [δv, δv]] of the two unit states
        drift = float(np.max(np.abs(end - y)))
        if drift < 1e-10:
            break
        y = y - np.linalg.solve(monodromy - np.eye(2), end - y)
    # max |x| over the period: the extremes are where x' = 0 (events, located to rounding)

    def turning(t, z):
        return z[1]

    run = solve_ivp(lambda t, z: rhs(t, [*z, 0, 0, 0, 0])[:2], (0.0, period), list(y),
                    method="DOP853", rtol=1e-11, atol=1e-13, events=turning)  # fmt: skip
    extremes = [abs(float(z[0])) for z in run.y_events[0]] + [abs(y[0])]
    mu = np.linalg.eigvals(monodromy)
    return max(extremes), float(np.max(np.abs(mu))), drift


def curve_of(model, band):
    """The curve at H = 15, every warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return rm.frequency_response(model, band, harmonics=15)


def against_dop853(
    model: Written,
    here: rm.FrequencyResponse,
    w: float,
    rtol: float = AMPLITUDE_RTOL,
    digits: int = 6,
) -> list[tuple[float, bool]]:
    """Each response at w shot from its own state at t = 0 onto a DOP853 orbit (``shoot_orbit``):
    max |x| within ``rtol`` and the stability that of DOP853's multipliers; the orbits distinct
    (none found twice, to ``digits``). Returns (max |x|, stable), smallest first."""
    shot = []
    for i in range(len(here)):
        x0, v0 = here.orbit(i, 0.0)
        amplitude, largest, drift = shoot_orbit(model, w, float(x0), float(v0))
        assert drift < 1e-10, (w, i, drift)
        assert here.amplitude[i] == pytest.approx(amplitude, rel=rtol), (w, i)
        assert bool(here.stable[i]) == (largest < 1.0), (w, i, largest)
        shot.append((amplitude, largest < 1.0))
    assert len({round(a, digits) for a, _ in shot}) == len(shot), shot
    return sorted(shot)


def check_against_dop853(name: str, here: rm.FrequencyResponse, w: float) -> list[float]:
    """``against_dop853`` for the model ``name``: the amplitudes, smallest first."""
    return [amplitude for amplitude, _ in against_dop853(written(name), here, w)]


@pytest.mark.parametrize(
    "name, model, lo",
    [("linear", LINEAR, lo) for lo in (1.535, 1.538, 1.54, 1.542, 1.545)]
    + [("quadratic", QUADRATIC, lo) for lo in (1.535, 1.54, 1.545, 1.55, 1.555, 1.56, 1.5629)],
)
def test_a_range_that_starts_just_below_the_jump_down_fold_has_the_upper_branch(name, model, lo):
    """The start of the range has three responses (the lower, the saddle, the upper) and the
    curve the fold where the upper branch ends; before, only the lower response (linear
    damping at every lo here, |v|·v at 1.54..1.55, 1.56 and 1.5629, 1.3e-5 below its fold;
    |v|·v at 1.535 and 1.555 were right before, and stay so)."""
    curve = curve_of(model, (lo, 2.5))
    here = curve.at(lo)
    assert len(here) == 3
    lower, saddle, upper = check_against_dop853(name, here, lo)
    assert lower < 0.12 and 1.85 < saddle < upper < 2.0
    # stable, unstable, stable from the lowest up
    assert here.stable[np.argsort(here.amplitude)].tolist() == [True, False, True]
    down = [f for f in curve.folds if f.kind == "jump-down"]
    assert len(down) == 1 and down[0].sweep == "up"
    assert down[0].frequency == pytest.approx(FOLD[name], abs=1e-7)
    assert abs(down[0].multiplier - 1.0) < 1e-3


def test_the_fold_frequency_does_not_depend_on_the_range():
    """The jump-down fold of a range starting 1 % below it is the one of a range far from it,
    to rounding (the fold is refined where the tangent's ω component vanishes)."""
    for model in (LINEAR, QUADRATIC):
        far = [f.frequency for f in curve_of(model, (1.0, 2.5)).folds if f.kind == "jump-down"]
        near = [f.frequency for f in curve_of(model, (1.54, 2.5)).folds if f.kind == "jump-down"]
        assert len(far) == len(near) == 1
        assert near[0] == pytest.approx(far[0], rel=1e-10)


@pytest.mark.parametrize("band", [(0.5, 2.5), (0.5, 2.0), (1.0, 2.5)])
def test_at_just_below_a_fold_has_all_three_responses(band):
    """``at(1.5548789)``, 3e-5 below the fold at 1.5549256 rad/s: the lower response, the saddle
    and the stable upper response of 1.9682138 rad (the review's DOP853 value); before, over
    0.5..2.5 and 0.5..2.0 rad/s, the upper one was missing (Newton's method from the chord
    between the last point before the fold and the fold landed on the saddle); 1.0..2.5 was
    right before and stays so."""
    curve = curve_of(LINEAR, band)
    here = curve.at(1.5548789)
    assert len(here) == 3
    lower, saddle, upper = check_against_dop853("linear", here, 1.5548789)
    assert upper == pytest.approx(1.9682138, rel=1e-7)  # quoted to 8 digits
    assert 1.96 < saddle < upper and lower < 0.11
    assert here.stable[np.argsort(here.amplitude)].tolist() == [True, False, True]
