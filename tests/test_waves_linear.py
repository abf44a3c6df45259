"""rm.waves.linear_response and equivalent_linearisation: against quadrature, the closed form of
white noise, the exact stationary density of a Duffing oscillator under white noise (Fokker-
Planck), the fixed point's own equations; bad input and self-checks."""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np
import pytest
from scipy.integrate import quad

import rollmotion as rm
from rollmotion.waves import equivalent_linearisation, linear_response

SHIP = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.4))


def beam(gamma=3.3, hs=4.0, tp=10.0, ship=SHIP):
    return rm.waves.beam_sea(rm.waves.jonswap(hs, tp, gamma), ship, effective_slope=0.8)


def white(level=1e-3, top=60.0, points=6001):
    w = np.linspace(0.0, top, points)
    return rm.waves.excitation(rm.waves.Spectrum(w, np.ones_like(w)), math.sqrt(level))


@pytest.mark.parametrize(("gamma", "d1"), [(3.3, 0.05), (1.0, 0.2), (3.3, 0.005)])
def test_linear_response_against_quadrature(gamma, d1):
    ship = SHIP.replace(d1=d1)
    e = beam(gamma)
    lr = linear_response(ship, e)
    w, s = e.frequency, e.density

    def s_x(x, n):
        return x**n * np.interp(x, w, s) / ((0.4 - x * x) ** 2 + (d1 * x) ** 2)

    cells = sorted({math.sqrt(0.4), *w})  # S_F is linear on each cell: quad cell by cell
    for n, value in ((0, lr.roll_rms**2), (2, lr.velocity_rms**2)):
        exact = math.fsum(quad(s_x, a, b, args=(n,), epsabs=0, epsrel=1e-13)[0]
                          for a, b in itertools.pairwise(cells))  # fmt: skip
        assert value == pytest.approx(exact, rel=1e-10), n
    assert lr.spectrum.m0 == pytest.approx(lr.roll_rms**2, rel=1e-4)
    assert lr.integration_error < 1e-6
    assert lr.significant_amplitude == 2 * lr.roll_rms


@pytest.mark.parametrize("d", [1e-3, 1e-6, 1e-9])
def test_a_lightly_damped_ship_against_the_closed_form_of_white_noise(d):
    """∫ S0/((k − ω²)² + d²ω²) dω = π·S0/(2dk): the grid is graded beyond the resonance's 40
    half-power widths (before, the coarse grid's interval next to them lost 0.4 % of σx² at
    d = 1e-6 with a warning, and 0.8 % at 1e-9 and 1e-11 without one)."""
    ship = rm.RollModel(rm.Damping(linear=d), rm.Restoring(c1=0.4))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lr = linear_response(ship, white(points=3001))
    tail = 1e-3 / (3 * 60.0**3)  # ∫60^∞ S0·ω⁻⁴
    assert lr.roll_rms**2 == pytest.approx(math.pi * 1e-3 / (2 * d * 0.4) - tail, rel=1e-7)
    assert lr.integration_error < 1e-7


def test_a_grid_far_above_the_resonance():
    """White noise S0 = 1 from 0.1 to 1e200 rad/s: ω² overflows there (inf·0 was nan, with a
    RuntimeWarning), and the integrals are the closed forms π/(2dk) − ∫0^0.1 dω/k² (the
    low end, to 2e-3 of it) and π/(2d)."""
    w = np.linspace(0.1, 1e200, 50)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lr = linear_response(SHIP, rm.waves.Excitation(w, np.ones(50)))
    low = quad(lambda x: 1 / ((0.4 - x * x) ** 2 + (0.05 * x) ** 2), 0.0, 0.1)[0]
    assert lr.roll_rms**2 == pytest.approx(math.pi / (2 * 0.05 * 0.4) - low, rel=1e-6)
    assert lr.velocity_rms**2 == pytest.approx(math.pi / (2 * 0.05), rel=1e-4)


def test_white_noise_closed_form():
    """∫0^∞ S0/((k − ω²)² + d²ω²) dω = π·S0/(2dk) and ∫ω²·... = π·S0/(2d)."""
    for d, k in ((0.05, 0.4), (0.3, 1.5), (0.01, 0.25)):
        ship = rm.RollModel(rm.Damping(linear=d), rm.Restoring(c1=k))
        lr = linear_response(ship, white())
        tail = 1e-3 / (3 * 60.0**3)  # ∫60^∞ S0·ω⁻⁴
        assert lr.roll_rms**2 == pytest.approx(math.pi * 1e-3 / (2 * d * k) - tail, rel=1e-6)
        tail_v = 1e-3 / 60.0  # ∫60^∞ S0·ω⁻², to leading order
        assert lr.velocity_rms**2 == pytest.approx(math.pi * 1e-3 / (2 * d) - tail_v, rel=2e-5)


def fpk_variance(c1, c3, c5, d, level):
    """Exact σx² of x'' + d·x' + R(x) = w under white noise of one-sided density S0:
    p(x) ∝ exp(−β·U(x)), β = 2d/(π·S0), U = c1·x²/2 + c3·x⁴/4 + c5·x⁶/6."""
    beta = 2 * d / (math.pi * level)

    def weight(x):
        return math.exp(-beta * (c1 * x**2 / 2 + c3 * x**4 / 4 + c5 * x**6 / 6))

    z = quad(weight, -np.inf, np.inf)[0]
    return quad(lambda x: x * x * weight(x), -np.inf, np.inf)[0] / z


def test_equivalent_duffing_under_white_noise_has_its_closed_form():
    """With white noise σx² = π·S0/(2·d·k_eq) and k_eq = c1 + 3·c3·σx²: a quadratic in σx²."""
    d, c1, level = 0.1, 1.0, 0.05
    for c3 in (0.02, 1.0, 4.0):
        ship = rm.RollModel(rm.Damping(linear=d), rm.Restoring(c1=c1, c3=c3))
        el = equivalent_linearisation(ship, white(level), tol=1e-13)
        q = math.pi * level / (2 * d)
        closed = (-c1 + math.sqrt(c1 * c1 + 12 * c3 * q)) / (6 * c3)
        assert el.roll_rms**2 == pytest.approx(closed, rel=2e-5)  # the grid's tail above 60 rad/s
        assert el.stiffness == pytest.approx(c1 + 3 * c3 * el.roll_rms**2, rel=1e-12)


@pytest.mark.parametrize(
    ("c3", "c5", "level", "low", "high"),
    [(0.02, 0.0, 2e-3, -1e-5, 1e-5), (0.5, 0.0, 2e-3, -2e-3, -5e-4),
     (1.0, 0.0, 0.05, -0.075, -0.055), (0.0, 1.0, 0.05, -0.2, -0.16)],
)  # fmt: skip
def test_equivalent_linearisation_against_the_exact_density(c3, c5, level, low, high):
    """For white noise the exact stationary density is known: σv² = π·S0/(2d) whatever R, and
    σx² from exp(−β·U). Statistical linearisation is exact for σv and, for σx², errs by the
    second order of the nonlinearity: -0.1 % for c3·σ² = 0.015, -6.5 % for the Duffing with
    c3·σ² = 0.4 (Crandall's figure for Gaussian closure), -18 % for a quintic spring."""
    d, c1 = 0.1, 1.0
    ship = rm.RollModel(rm.Damping(linear=d), rm.Restoring(c1=c1, c3=c3, c5=c5))
    el = equivalent_linearisation(ship, white(level))
    assert el.converged and el.iterations < 50
    error = el.roll_rms**2 / fpk_variance(c1, c3, c5, d, level) - 1
    assert low < error < high
    assert el.velocity_rms**2 == pytest.approx(math.pi * level / (2 * d) - level / 60.0, rel=1e-5)


def test_fixed_point_satisfies_its_equations():
    ship = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.3, cubic=0.5),
                        rm.Restoring(c1=0.4, c3=-0.2, c5=0.05))  # fmt: skip
    e = beam()
    el = equivalent_linearisation(ship, e, tol=1e-13)
    sx, sv = el.roll_rms, el.velocity_rms
    assert el.damping == pytest.approx(0.02 + math.sqrt(8 / math.pi) * 0.3 * sv + 3 * 0.5 * sv**2,
                                       rel=1e-11)  # fmt: skip
    assert el.stiffness == pytest.approx(0.4 - 3 * 0.2 * sx**2 + 15 * 0.05 * sx**4, rel=1e-11)
    again = linear_response(ship.replace(d1=el.damping, d2=0.0, d3=0.0, c1=el.stiffness), e)
    assert again.roll_rms == pytest.approx(sx, rel=1e-8)
    # a purely linear model is its own equivalent
    plain = equivalent_linearisation(SHIP, e)
    lr = linear_response(SHIP, e)
    assert plain.iterations <= 2 and plain.roll_rms == pytest.approx(lr.roll_rms, rel=1e-14)


def test_gauss_hermite_path_for_other_restoring():
    class Tabled:  # any restoring with a moment: the polynomial again, by quadrature
        def __init__(self, r):
            self.r = r
            self.stiffness = r.c1

        def moment(self, x):
            return self.r.moment(x)

    class Ship:
        damping = rm.Damping(linear=0.05, quadratic=0.1)
        restoring = Tabled(rm.Restoring(c1=0.4, c3=-0.2, c5=0.03))
        angle_of_vanishing_stability = None

    ship = rm.RollModel(Ship.damping, Ship.restoring.r)
    e = beam(ship=ship)
    a = equivalent_linearisation(ship, e, tol=1e-13)
    b = equivalent_linearisation(Ship(), e, tol=1e-13)
    assert b.stiffness == pytest.approx(a.stiffness, rel=1e-12)
    assert b.roll_rms == pytest.approx(a.roll_rms, rel=1e-11)


def test_a_sea_that_capsizes_the_softening_ship_is_an_error():
    soft = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0))
    with pytest.raises(rm.ConvergenceError, match=r"k_eq = .* <= 0"):
        equivalent_linearisation(soft, white(1e-2))
    assert equivalent_linearisation(soft, white(1e-3)).converged
    # beam seas move a softening ship's resonance below the waves: a fixed point exists, but
    # with 3σ beyond the angle of vanishing stability, and the result says so
    softer = rm.RollModel(rm.Damping(linear=0.03, quadratic=0.05), rm.Restoring(c1=0.4, c3=-3.0))
    with pytest.warns(rm.RangeWarning, match="passes the angle of vanishing stability"):
        el = equivalent_linearisation(softer, beam(hs=20.0, ship=softer))
    assert el.converged and 3 * el.roll_rms > softer.angle_of_vanishing_stability


def test_non_convergence_is_reported():
    ship = rm.RollModel(rm.Damping(linear=0.01, quadratic=0.5), rm.Restoring(c1=0.4))
    with pytest.warns(rm.ConvergenceWarning, match="not converged after 2 iterations"):
        el = equivalent_linearisation(ship, beam(), max_iter=2)
    assert not el.converged
    with pytest.raises(rm.ConvergenceError, match="not converged"):
        equivalent_linearisation(ship, beam(), max_iter=2, strict=True)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert equivalent_linearisation(ship, beam()).converged


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda e: linear_response(SHIP.replace(d1=0.0), e), "damping.linear = 0.0: the linear"),
        (lambda e: linear_response(SHIP.replace(c1=0.0), e), "needs k0 > 0"),
        (lambda e: linear_response(SHIP, e.wave), "must be a rollmotion.waves.Excitation"),
        (lambda e: equivalent_linearisation(SHIP.replace(s2=0.1), e), "damping.square = 0.1"),
        (lambda e: equivalent_linearisation(SHIP, e, tol=0.0), "tol = 0.0"),
        (lambda e: equivalent_linearisation(SHIP, e, max_iter=0), "max_iter = 0"),
    ],
)
def test_bad_input_is_named(call, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        call(beam())


def test_a_coarse_grid_still_resolves_the_resonance():
    with pytest.warns(rm.RangeWarning, match="does not hold"):
        coarse = rm.waves.jonswap(4.0, 10.0, frequency=np.linspace(0.2, 3.0, 30))
    ship = SHIP.replace(d1=0.002)
    e = rm.waves.beam_sea(coarse, ship)
    lr = linear_response(ship, e)
    w, s = e.frequency, e.density
    cells = np.union1d(w, math.sqrt(0.4) + 0.002 * np.linspace(-50, 50, 401))
    cells = cells[(cells >= w[0]) & (cells <= w[-1])]
    exact = math.fsum(quad(lambda x: np.interp(x, w, s) / ((0.4 - x * x) ** 2 + (0.002 * x) ** 2),
                           a, b, epsabs=0, epsrel=1e-13)[0]
                      for a, b in itertools.pairwise(cells))  # fmt: skip
    assert lr.roll_rms**2 == pytest.approx(exact, rel=1e-10)


def _tabled(ship, top_deg, points):
    """The ship with its restoring as a GZ table of its own curve (GM = 1 m, ωn² = c1)."""
    angle = np.radians(np.linspace(0.0, top_deg, points))
    c1 = ship.restoring.c1
    gz = rm.Restoring.from_gz(angle, ship.restoring.moment(angle) / c1,
                              natural_frequency=math.sqrt(c1), gm=1.0)  # fmt: skip
    return rm.RollModel(ship.damping, gz)


@pytest.mark.parametrize("hs", [2.0, 4.0, 8.0])
def test_a_gz_table_is_linearised_as_its_polynomial(hs):
    """The GZ path (Gauss–Hermite quadrature of E[x·R(x)] on the table, the nodes beyond its
    last angle left out) against the closed form of the polynomial it tables (181 points to
    90 deg: PCHIP within 6e-8 of k_eq, measured). The first iterate (d1 alone) rolls far past
    the table (σx 0.4 to 1.6 rad): k is held until the damping brings the roll back inside."""
    poly = rm.RollModel(rm.Damping(linear=0.005, quadratic=0.5), rm.Restoring(c1=0.4, c3=-0.2))
    e = beam(hs=hs, ship=poly)
    assert linear_response(poly, e).roll_rms > 0.35  # the first iterate
    exact = equivalent_linearisation(poly, e, tol=1e-13)
    tabled = equivalent_linearisation(_tabled(poly, 90.0, 181), e, tol=1e-13)
    assert tabled.converged
    assert tabled.stiffness == pytest.approx(exact.stiffness, rel=2e-7)
    assert tabled.roll_rms == pytest.approx(exact.roll_rms, rel=2e-7)


def test_a_gaussian_roll_past_the_gz_table_is_refused_with_its_reason():
    """A table to 30 deg and σx = 0.15 rad: P(|x| > 30 deg) = 6.5e-4, where R is not known."""
    poly = rm.RollModel(rm.Damping(linear=0.005, quadratic=0.5), rm.Restoring(c1=0.4, c3=-0.2))
    with pytest.raises(rm.ConvergenceError, match=r"passes the GZ table's last angle \(0\.5236"):
        equivalent_linearisation(_tabled(poly, 30.0, 61), beam(hs=4.0, ship=poly))
