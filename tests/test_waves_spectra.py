"""rm.waves spectra and excitation: DNV-RP-C205's JONSWAP and Pierson-Moskowitz against the
formulas written out here and scipy quadrature, their Hs, Tp and Tz, units, bad input."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

import rollmotion as rm
from rollmotion.waves import jonswap, pierson_moskowitz

SHIP = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.02), rm.Restoring(c1=0.4, c3=-0.3))


def dnv_pm(w, hs, tp):
    """DNV-RP-C205 (3.5.5.1), as printed."""
    wp = 2 * math.pi / tp
    return 5 / 16 * hs**2 * wp**4 * w**-5 * np.exp(-5 / 4 * (w / wp) ** -4)


def dnv_jonswap(w, hs, tp, gamma):
    """DNV-RP-C205 (3.5.5.2)-(3.5.5.4), as printed."""
    wp = 2 * math.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    return (
        (1 - 0.287 * np.log(gamma))
        * dnv_pm(w, hs, tp)
        * gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    )


# DNV-RP-C205 (2010) 3.5.5.5, as printed: γ = 5 for Tp/√Hs <= 3.6, exp(5.75 − 1.15·Tp/√Hs)
# below 5, 1 from 5 on (Tp in s, Hs in m)
@pytest.mark.parametrize(
    ("hs", "tp", "gamma"),
    [
        (4.0, 6.0, 5.0),  # Tp/√Hs = 3
        (4.0, 7.2, 5.0),  # 3.6: the last of γ = 5
        (4.0, 8.6, math.exp(5.75 - 1.15 * 4.3)),  # 2.237
        (9.0, 12.0, math.exp(5.75 - 1.15 * 4.0)),  # 3.158
        (1.0, 4.9, math.exp(5.75 - 1.15 * 4.9)),  # 1.122
        (4.0, 10.0, 1.0),  # 5: the first of γ = 1
        (0.5, 16.0, 1.0),
    ],
)
def test_dnv_gamma_is_dnv_rp_c205s_rule(hs, tp, gamma):
    assert rm.waves.dnv_gamma(hs, tp) == pytest.approx(gamma, rel=1e-14)
    s = jonswap(hs, tp, "dnv")
    assert s.parameters["gamma"] == pytest.approx(gamma, rel=1e-14)
    np.testing.assert_allclose(s.density, dnv_jonswap(s.frequency, hs, tp, gamma), rtol=1e-13)


def test_dnv_gamma_refuses_what_is_not_a_sea_state_or_the_rule():
    with pytest.raises(rm.InvalidArgumentError, match=r"hs = -1\.0"):
        rm.waves.dnv_gamma(-1.0, 10.0)
    with pytest.raises(rm.InvalidArgumentError, match="tp = nan"):
        rm.waves.dnv_gamma(4.0, math.nan)
    with pytest.raises(rm.InvalidArgumentError, match="gamma = 'DNV': a number >= 1, or 'dnv'"):
        jonswap(4.0, 10.0, "DNV")  # type: ignore[arg-type]


@pytest.mark.parametrize(("hs", "tp"), [(4.0, 10.0), (1.5, 6.0), (12.0, 16.0), (0.08, 1.4)])
def test_hs_from_the_moments_within_half_a_percent(hs, tp):
    for s in (jonswap(hs, tp), pierson_moskowitz(hs, tp)):
        assert abs(s.hs / hs - 1) < 0.005, s
        assert s.hs == pytest.approx(4 * math.sqrt(s.moment(0)), rel=1e-15)
    # over a grid that holds all of it (0.05..30 ωp): the PM is exact, the JONSWAP within A_γ's
    wp = 2 * math.pi / tp
    wide = np.linspace(0.05 * wp, 30 * wp, 200_001)
    assert pierson_moskowitz(hs, tp, frequency=wide).hs == pytest.approx(hs, rel=1e-4)
    assert jonswap(hs, tp, frequency=wide).hs == pytest.approx(hs, rel=0.002)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_density_is_the_dnv_formula_and_moments_match_quadrature(gamma):
    hs, tp = 3.0, 9.0
    s = jonswap(hs, tp, gamma)
    np.testing.assert_allclose(s.density, dnv_jonswap(s.frequency, hs, tp, gamma), rtol=1e-13)
    wp = 2 * math.pi / tp
    lo, hi = s.frequency[0], s.frequency[-1]
    for n in (0, 1, 2):
        on_grid = quad(lambda w, n=n: w**n * dnv_jonswap(w, hs, tp, gamma), lo, hi, points=[wp],
                       limit=400, epsabs=0, epsrel=1e-12)[0]  # fmt: skip
        grid = np.trapezoid(s.frequency**n * s.density, s.frequency)
        assert grid == pytest.approx(on_grid, rel=2e-6), n
        # the moments add the closed form's tail beyond the grid (below it: < 1e-40 of m0)
        beyond = quad(lambda w, n=n: w**n * dnv_jonswap(w, hs, tp, gamma), hi, np.inf,
                      epsabs=0, epsrel=1e-12)[0]  # fmt: skip
        assert s.moment(n) == pytest.approx(on_grid + beyond, rel=2e-6), n
    assert s.tz == pytest.approx(2 * math.pi * math.sqrt(s.moment(0) / s.moment(2)), rel=1e-15)
    assert s.t1 == pytest.approx(2 * math.pi * s.moment(0) / s.moment(1), rel=1e-15)


def test_jonswap_peak_is_at_two_pi_over_tp():
    for tp in (5.0, 10.0, 14.0):
        for gamma in (1.0, 3.3, 6.0):
            s = jonswap(2.0, tp, gamma)
            step = s.frequency[1] - s.frequency[0]
            assert abs(s.frequency[np.argmax(s.density)] - 2 * math.pi / tp) <= step
            assert s.tp == pytest.approx(tp, rel=1e-3)
            # on a grid through ωp the maximum is there, with both neighbours lower
            wp = 2 * math.pi / tp
            on = jonswap(2.0, tp, gamma, frequency=wp * np.linspace(0.3, 6.0, 5701))
            i = int(np.argmax(on.density))
            assert on.frequency[i] == pytest.approx(wp, rel=1e-15)
            assert on.density[i - 1] < on.density[i] > on.density[i + 1]


def test_gamma_one_is_pierson_moskowitz_exactly():
    j, p = jonswap(4.0, 10.0, gamma=1.0), pierson_moskowitz(4.0, 10.0)
    assert np.array_equal(j.frequency, p.frequency)
    assert np.array_equal(j.density, p.density)


def test_from_arrays_in_hertz_both_ways():
    hs, tp = 4.0, 10.0
    fp = 1 / tp
    f = np.linspace(0.03, 0.6, 4001)
    # the PM written in Hz: S(f) = 5/16·Hs²·fp⁴·f⁻⁵·exp(-5/4 (f/fp)⁻⁴), m²/Hz
    s_hz = 5 / 16 * hs**2 * fp**4 * f**-5 * np.exp(-1.25 * (f / fp) ** -4)
    s = rm.waves.Spectrum.from_arrays(f, s_hz, units="Hz")
    np.testing.assert_allclose(s.frequency, 2 * math.pi * f, rtol=1e-15)
    np.testing.assert_allclose(s.density, dnv_pm(2 * math.pi * f, hs, tp), rtol=1e-12)
    assert s.m0 == pytest.approx(np.trapezoid(s_hz, f), rel=1e-12)
    back_f, back_s = s.to_arrays("Hz")
    np.testing.assert_allclose(back_f, f, rtol=1e-15)
    np.testing.assert_allclose(back_s, s_hz, rtol=1e-15)
    w, d = pierson_moskowitz(hs, tp).to_arrays("Hz")
    again = rm.waves.Spectrum.from_arrays(w, d, units="Hz")
    np.testing.assert_allclose(again.density, pierson_moskowitz(hs, tp).density, rtol=1e-15)
    same = rm.waves.Spectrum.from_arrays(s.frequency, s.density)
    assert np.array_equal(same.density, s.density)


@settings(max_examples=40, deadline=None)
@given(hs=st.floats(0.1, 20.0), tp=st.floats(2.0, 25.0), gamma=st.floats(1.0, 7.0),
       scale=st.floats(0.1, 10.0))  # fmt: skip
def test_scaling_of_hs_and_periods(hs, tp, gamma, scale):
    base = jonswap(hs, tp, gamma)
    taller = jonswap(hs * scale, tp, gamma)
    np.testing.assert_allclose(taller.density, scale**2 * base.density, rtol=1e-12)
    # Froude-similar sea states: periods scale with √λ when heights scale with λ
    similar = jonswap(hs * scale, tp * math.sqrt(scale), gamma)
    assert similar.tz / tp / math.sqrt(scale) == pytest.approx(base.tz / tp, rel=1e-9)
    assert similar.hs / scale == pytest.approx(base.hs, rel=1e-9)


def test_a_grid_that_cuts_the_spectrum_is_flagged():
    with pytest.warns(rm.RangeWarning, match="does not hold the spectrum"):
        jonswap(4.0, 10.0, frequency=np.linspace(0.5, 0.8, 100))
    with pytest.warns(rm.RangeWarning, match="γ outside 1..7"):
        jonswap(4.0, 10.0, gamma=10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        jonswap(4.0, 10.0, gamma=7.0)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: jonswap(0.0, 10.0), "hs = 0.0: must be > 0"),
        (lambda: jonswap(4.0, float("nan")), "tp = nan: must be finite"),
        (lambda: jonswap(4.0, 10.0, gamma=0.5), "gamma = 0.5: must be >= 1"),
        (lambda: pierson_moskowitz(4.0, -1.0), "tp = -1.0: must be > 0"),
        (lambda: jonswap(4.0, 10.0, frequency=[0.0, 1.0]), r"frequency\[0\] = 0.0: must be > 0"),
        (lambda: rm.waves.Spectrum([0.1, 0.2], [1.0]), "density has 1 values"),
        (lambda: rm.waves.Spectrum([0.1, 0.1], [1.0, 1.0]), "strictly increasing"),
        (lambda: rm.waves.Spectrum([0.1, 0.2], [1.0, -1.0]), r"density\[1\] = -1.0: must be >= 0"),
        (lambda: rm.waves.Spectrum([0.1], [1.0]), "needs at least 2"),
        (lambda: rm.waves.Spectrum([0.1, np.inf], [1.0, 1.0]), r"frequency\[1\] = inf"),
        (lambda: rm.waves.Spectrum.from_arrays([1, 2], [1, 1], units="rad"), "units = 'rad'"),
        (lambda: jonswap(4.0, 10.0).moment(float("nan")), "n = nan"),
    ],
)
def test_bad_input_is_named(call, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        call()


def test_beam_sea_is_k0_r_times_the_slope_spectrum():
    s = jonswap(4.0, 10.0)
    e = rm.waves.beam_sea(s, SHIP, effective_slope=0.8)
    k = s.frequency**2 / 9.80665
    np.testing.assert_allclose(e.density, (0.4 * 0.8 * k) ** 2 * s.density, rtol=1e-14)
    assert e.wave is s and e.variance == e.moment(0)
    assert e.parameters["k0"] == 0.4 and e.parameters["effective_slope"] == 0.8
    # the general form with the same moment, given as an array, a callable or complex
    m = 0.4 * 0.8 * k
    for moment in (m, lambda w: 0.4 * 0.8 * w**2 / 9.80665, m * np.exp(1j * s.frequency)):
        np.testing.assert_allclose(rm.waves.excitation(s, moment).density, e.density, rtol=1e-13)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda s: rm.waves.beam_sea(s, SHIP, effective_slope=0.0), "effective_slope = 0.0"),
        (lambda s: rm.waves.beam_sea(s, SHIP.replace(c1=-1.0)), "needs k0 > 0"),
        (lambda s: rm.waves.beam_sea(s.density, SHIP), "must be a rollmotion.waves.Spectrum"),
        (lambda s: rm.waves.beam_sea(s, "ship"), "must be a rollmotion.RollModel"),
        (lambda s: rm.waves.excitation(s, np.ones(3)), "moment has shape"),
        (lambda s: rm.waves.excitation(s, lambda w: w * np.nan), r"moment\[0\] = nan"),
        (lambda s: rm.waves.excitation(s, "x"), "must be numbers"),
    ],
)
def test_bad_excitation_input_is_named(call, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        call(jonswap(4.0, 10.0))


def test_outputs(tmp_path):
    s = jonswap(4.0, 10.0)
    s.to_csv(tmp_path / "s.csv")
    data = np.loadtxt(tmp_path / "s.csv", delimiter=",", skiprows=1)
    assert np.array_equal(data[:, 0], s.frequency) and np.array_equal(data[:, 1], s.density)
    assert s.to_pandas()["density"].to_numpy().tolist() == s.density.tolist()
    figure = s.plot(tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 1000
    assert figure.axes[0].get_xlabel() == "angular frequency ω (rad/s)"
    assert "Hs 4 m" in repr(s) or "hs=4" in repr(s)


@pytest.mark.parametrize(
    ("tp", "points", "match"),
    [
        (0.0, 10, r"^tp = 0.0: must be a finite period > 0"),
        (-1.0, 10, r"^tp = -1.0: must be a finite period > 0"),
        (5e-324, 10, r"^tp = 5e-324: must be a finite period > 0"),
        (math.inf, 10, r"^tp = inf: must be finite"),
        (10.0, 1, r"^points = 1: must be an integer >= 2"),
        (10.0, 2.5, r"^points = 2.5: must be an integer"),
    ],
)
def test_default_frequencies_refuses_bad_periods_and_counts(
    tp: float, points: object, match: str
) -> None:
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.waves.default_frequencies(tp, points)  # type: ignore[arg-type]


def test_default_frequencies_span_the_peak() -> None:
    w = rm.waves.default_frequencies(10.0, 5)
    wp = 2 * math.pi / 10.0
    np.testing.assert_allclose(w, np.linspace(0.3 * wp, 6 * wp, 5), rtol=1e-15)


@pytest.mark.parametrize("frequency", [[], np.array([])])
def test_an_empty_grid_is_named_as_the_grid(frequency):
    """An empty ``frequency`` was reported as "hs = 4.0, tp = 10.0: the spectral density
    underflows to 0 on the grid", naming the sea state, not the grid (review 22)."""
    for make in (lambda: jonswap(4.0, 10.0, frequency=frequency),
                 lambda: pierson_moskowitz(4.0, 10.0, frequency=frequency)):  # fmt: skip
        with pytest.raises(rm.InvalidArgumentError, match=r"^frequency has 0 values: needs at"):
            make()


def test_a_moment_or_roll_spectrum_is_not_taken_for_the_waves():
    """beam_sea and excitation take the wave elevation spectrum S(ω) (m²·s/rad). Given an
    Excitation (S_F, rad²·s⁻³) or a roll spectrum (rad²·s/rad), they returned
    (k0·r·ω²/g)²·S_F without a word, a moment spectrum of the wrong units and size: std
    0.008215 rad/s² for the beam sea of S_F instead of S (review 22)."""
    sea = jonswap(4.0, 10.0)
    exc = rm.waves.beam_sea(sea, SHIP, effective_slope=0.8)
    ship = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.4))
    roll = rm.waves.linear_response(ship, exc).spectrum
    for spectrum, what in ((exc, "roll moment"), (roll, r"roll angle \(linear\)")):
        with pytest.raises(rm.InvalidArgumentError, match=rf"^spectrum = .*{what}.*wave elev"):
            rm.waves.beam_sea(spectrum, SHIP)
        with pytest.raises(rm.InvalidArgumentError, match=rf"^spectrum = .*{what}.*wave elev"):
            rm.waves.excitation(spectrum, 1.0)
    # a wave spectrum built from arrays (a buoy's, say) is still taken
    w, s = sea.to_arrays()
    assert rm.waves.beam_sea(rm.waves.Spectrum(w, s), SHIP, effective_slope=0.8).m0 == exc.m0
