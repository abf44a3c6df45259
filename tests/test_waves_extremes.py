"""Extremes of the spectral roll response: Rice's crossing rates, Vanmarcke's first passage.

References: the roll spectrum's moments by scipy quad of |H|²·S_F (S_F linear between the
excitation's points, as the package takes it), and Monte-Carlo of the same linear ship,
simulated by rm.simulate in realisations of the same sea (5 records of 20000 s).
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import integrate

import rollmotion as rm

SHIP = rm.RollModel.from_coefficients(d1=0.05, c1=0.4)  # ζ = 0.040, Tn = 9.93 s
SEA = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)
EXC = rm.waves.beam_sea(SEA, SHIP, effective_slope=0.8)
LINEAR = rm.waves.linear_response(SHIP, EXC)
SIGMA = LINEAR.roll_rms

RECORDS, DURATION, WARMUP, DT = 5, 20000.0, 500.0, 0.1


def _moment(n: int) -> float:
    """m_n = ∫ ωⁿ·|H|²·S_F dω by quad, in pieces between the excitation's points."""
    w, s = EXC.frequency, EXC.density
    d, k = SHIP.damping.linear, SHIP.restoring.c1

    def f(x: float) -> float:
        return x**n * float(np.interp(x, w, s)) / ((k - x * x) ** 2 + (d * x) ** 2)

    edges = np.union1d(w, [math.sqrt(k)])  # S_F linear on each piece: quad converges
    return sum(
        integrate.quad(f, a, b, limit=200, epsabs=1e-15, epsrel=1e-11)[0]
        for a, b in itertools.pairwise(edges)
    )


@pytest.fixture(scope="module")
def records() -> list[np.ndarray]:
    """Roll records of the linear ship, after a warm-up, one per realisation."""
    out = []
    for index in range(RECORDS):
        r = rm.waves.realisation(EXC, seed=7, index=index, duration=DURATION, components=400)
        model = rm.RollModel(SHIP.damping, SHIP.restoring,
                             rm.Harmonics(r.amplitude, r.frequency, r.phase))  # fmt: skip
        x = np.asarray(rm.simulate(model, 0.0, 0.0, t_end=DURATION + WARMUP, dt=DT).x)
        out.append(x[int(WARMUP / DT) :])
    return out


def test_period_and_bandwidth_against_quadrature() -> None:
    m0, m1, m2 = (_moment(n) for n in (0, 1, 2))
    assert LINEAR.zero_crossing_period == pytest.approx(2 * math.pi * math.sqrt(m0 / m2), rel=1e-6)
    assert LINEAR.bandwidth == pytest.approx(math.sqrt(1 - m1 * m1 / (m0 * m2)), rel=1e-5)
    theta = np.array([0.0, 0.1, 0.5])
    rice = np.exp(-(theta**2) / (2 * m0)) * math.sqrt(m2 / m0) / (2 * math.pi)
    np.testing.assert_allclose(LINEAR.upcrossing_rate(theta), rice, rtol=1e-6)


def test_bandwidth_under_white_noise_is_vanmarckes() -> None:
    """q → √(4ζ/π) as ζ → 0 for a flat S_F (within 4 % at ζ = 0.02, 5 % at 0.05)."""
    w = np.linspace(0.0, 20.0, 4001)
    flat = rm.waves.Excitation(w, np.full(w.size, 1e-3))
    for zeta, tol in ((0.02, 0.04), (0.05, 0.06)):
        ship = rm.RollModel.from_coefficients(d1=2 * zeta, c1=1.0)
        q = rm.waves.linear_response(ship, flat).bandwidth
        assert q == pytest.approx(math.sqrt(4 * zeta / math.pi), rel=tol)


def test_upcrossing_rates_against_monte_carlo(records: list[np.ndarray]) -> None:
    """Rice's rate is exact for a Gaussian roll: measured 0.998, 1.004, 1.019, 1.001 of it at
    θ = 0, 1, 2, 2.5σx over 1e5 s (some 10000 to 450 crossings).
    """
    total = sum(len(x) - 1 for x in records) * DT
    for level, tol in ((0.0, 0.03), (1.0, 0.05), (2.0, 0.08), (2.5, 0.15)):
        theta = level * SIGMA
        count = sum(int(np.sum((x[:-1] < theta) & (x[1:] >= theta))) for x in records)
        assert count / total == pytest.approx(LINEAR.upcrossing_rate(theta), rel=tol), level


def _window_maxima(records: list[np.ndarray], window: float) -> np.ndarray:
    m = int(window / DT)
    return np.array(
        [np.abs(x[j * m : (j + 1) * m]).max() for x in records for j in range(len(x) // m)]
    )


def test_exceedance_and_expected_maximum_against_monte_carlo(records: list[np.ndarray]) -> None:
    """330 windows of 300 s: P(max |x| > θ) measured 0.815, 0.488, 0.158 at 2, 2.5, 3σx, where
    Vanmarcke's formula gives 0.792, 0.428, 0.147 and Poisson crossings 1.000, 0.934, 0.497;
    E[max |x|] 2.50σx measured (standard error 0.03σx), 2.44σx by the formula.
    """
    maxima = _window_maxima(records, 300.0)
    assert len(maxima) == 330
    levels = np.array([2.0, 2.5, 3.0])
    measured = np.array([np.mean(maxima > r * SIGMA) for r in levels])
    formula = LINEAR.exceedance_probability(levels * SIGMA, 300.0)
    poisson = 1 - np.exp(-2 * LINEAR.upcrossing_rate(levels * SIGMA) * 300.0)
    assert np.all(np.abs(formula - measured) < 0.08), (formula, measured)
    assert np.all(np.abs(poisson - measured) > 0.15), (poisson, measured)  # why not Poisson
    assert LINEAR.expected_maximum(300.0) == pytest.approx(float(np.mean(maxima)), rel=0.05)


def test_limits_and_bad_input() -> None:
    assert LINEAR.exceedance_probability(0.0, 100.0) == 1.0
    assert LINEAR.exceedance_probability(1e300, 100.0) == 0.0
    assert LINEAR.exceedance_probability(3 * SIGMA, 1e308) == 1.0
    assert math.isfinite(LINEAR.expected_maximum(1e308))
    quiet = rm.waves.linear_response(SHIP, rm.waves.Excitation(EXC.frequency, 0.0 * EXC.density))
    assert quiet.exceedance_probability([0.0, 0.1], 100.0).tolist() == [1.0, 0.0]
    assert quiet.expected_maximum(100.0) == 0.0
    assert math.isnan(quiet.bandwidth) and math.isnan(quiet.zero_crossing_period)
    for bad, name in ((-0.1, "angle = -0.1"), (math.nan, "angle"), ([0.1, -1.0], "angle[1]")):
        with pytest.raises(rm.InvalidArgumentError, match=name.replace("[", r"\[")):
            LINEAR.exceedance_probability(bad, 100.0)
    for duration in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(rm.InvalidArgumentError, match="duration"):
            LINEAR.exceedance_probability(0.1, duration)
        with pytest.raises(rm.InvalidArgumentError, match="duration"):
            LINEAR.expected_maximum(duration)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 5.0), st.floats(0.0, 5.0), st.floats(1.0, 1e5), st.floats(1.0, 1e5))
def test_exceedance_falls_with_the_angle_and_grows_with_the_exposure(
    r1: float, r2: float, t1: float, t2: float
) -> None:
    (ra, rb), (ta, tb) = sorted((r1, r2)), sorted((t1, t2))
    p = LINEAR.exceedance_probability
    assert 0.0 <= p(rb * SIGMA, ta) <= p(ra * SIGMA, ta) <= 1.0
    assert p(ra * SIGMA, ta) <= p(ra * SIGMA, tb)


def test_expected_maximum_is_the_integral_of_the_exceedance() -> None:
    """E[max |x|] = ∫ P(max |x| > θ) dθ: against scipy quad (1e-11) from 5 min to 1e308 s,
    where P falls from 1 to 0 within an ever narrower band of θ."""
    for duration in (300.0, 1800.0, 1e7, 1e100, 1e308):
        crest = SIGMA * math.sqrt(2 * math.log(2 * duration / LINEAR.zero_crossing_period))
        quad = integrate.quad(LINEAR.exceedance_probability, 0.0, 60.0 * SIGMA, args=(duration,),
                              points=[crest], limit=500)[0]  # fmt: skip
        assert LINEAR.expected_maximum(duration) == pytest.approx(quad, rel=1e-11), duration
