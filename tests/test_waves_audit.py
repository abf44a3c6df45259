"""rm.waves, fixes of the waves audit: sizes refused before the core allocates, Tz and T1 of the
closed-form spectra (DNV-RP-C205) against quadrature to infinity, named errors for γ, k, n and
objects that are not what they should be, spectra that own their arrays, the repeat check of
short and long records against its definition, Welch segments too short."""

from __future__ import annotations

import dataclasses
import importlib
import math
import pickle
import re
import warnings
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import gamma as gamma_function
from scipy.stats import binomtest, chi2

import rollmotion as rm

W = rm.waves
realisation_module = importlib.import_module("rollmotion.waves.realisation")
SHIP = rm.RollModel(rm.Damping(linear=0.03, quadratic=0.1), rm.Restoring(c1=0.4, c3=-0.5))
EXC = W.beam_sea(W.jonswap(6.0, 10.0), SHIP, effective_slope=0.8)


def dnv_jonswap(w, hs, tp, gamma):
    """DNV-RP-C205 (3.5.5): A_γ·S_PM·γ^exp(−(ω − ωp)²/(2σ²ωp²)), written out independently."""
    wp = 2 * math.pi / tp
    pm = 5 / 16 * hs**2 * wp**4 * w**-5 * math.exp(-5 / 4 * (w / wp) ** -4)
    sigma = 0.07 if w <= wp else 0.09
    return (
        (1 - 0.287 * math.log(gamma))
        * pm
        * gamma ** math.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    )


def closed_form_moment(n, hs, tp, gamma):
    """∫_0^∞ ωⁿ·S_J(ω) dω by adaptive quadrature, split at ωp."""
    wp = 2 * math.pi / tp
    f = lambda w: w**n * dnv_jonswap(w, hs, tp, gamma)  # noqa: E731
    low = quad(f, 0.0, wp, limit=400, epsabs=0, epsrel=1e-12)[0]
    return low + quad(f, wp, np.inf, limit=400, epsabs=0, epsrel=1e-12)[0]


# -- 1: sizes ---------------------------------------------------------------------------------


def test_draw_components_refuses_a_huge_component_count_before_allocating():
    # used to abort the interpreter ("memory allocation of 8000000000000 bytes failed")
    with pytest.raises(rm.OutputTooLargeError, match=r"^components = 1000000000000: .* max_bytes"):
        W.draw_components(EXC, seed=1, index=0, components=10**12)
    with pytest.raises(rm.OutputTooLargeError, match=r"^count = 100000000000, components = 100:"):
        W.realisations(EXC, seed=1, first=0, count=10**11)


def test_realisations_size_is_three_doubles_per_component_against_max_bytes():
    limit = 24 * 1000 * (100 + 1)  # (amplitude, frequency, phase) of 1000 × 100, and a scratch row
    a, w, p = W.realisations(EXC, seed=1, first=0, count=1000, components=100, max_bytes=limit)
    assert a.shape == w.shape == p.shape == (1000, 100)
    with pytest.raises(rm.OutputTooLargeError, match=f"more than max_bytes = {limit - 1} "):
        W.realisations(EXC, seed=1, first=0, count=1000, components=100, max_bytes=limit - 1)
    with pytest.raises(rm.InvalidArgumentError, match="max_bytes = 0: must be an integer >= 1"):
        W.draw_components(EXC, seed=1, index=0, max_bytes=0)


@pytest.mark.parametrize("n", [10**6 + 1, 10**12, 2**62])
def test_seaway_refuses_absurd_component_counts(n):
    # 2**62 used to panic in the sweep ("capacity overflow"), 10**12 to abort it
    with pytest.raises(rm.InvalidArgumentError, match=f"^components = {n}: must be <= 1000000"):
        W.Seaway(EXC, seed=1, components=n)


def test_seaway_tile_bytes_count_the_core_tile_state():
    # rollcore seaway/lanes.rs SeawayLanes: per component 64 lanes of 3 (the components) + 9
    # (y0, y1, c2, rot re/im, hop re/im, z re/im) f64, one drawn realisation (3 f64); "direct"
    # adds canonical.rs's amplitude and LaneCosines (frequency, phase, rotation, carried: 6)
    assert rm._rollcore.LANES == 64
    assert W.Seaway(EXC, seed=1, components=100).tile_bytes == 100 * (64 * 12 * 8 + 24)
    direct = W.Seaway(EXC, seed=1, components=1000, evaluation="direct")
    assert direct.tile_bytes == 1000 * (64 * 19 * 8 + 24)
    assert W.Seaway(EXC, seed=1, components=10**6).tile_bytes == 10**6 * 6168  # the largest


# -- 4: Tz and T1 of the closed form --------------------------------------------------------


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
@pytest.mark.parametrize(("hs", "tp"), [(4.0, 10.0), (1.5, 6.0), (12.0, 16.0)])
def test_tz_and_t1_are_those_of_the_closed_form_to_infinity(hs, tp, gamma):
    s = W.jonswap(hs, tp, gamma)
    m0, m1, m2 = (closed_form_moment(n, hs, tp, gamma) for n in (0, 1, 2))
    # used to be +1.4 % (Tz, γ = 3.3) and +1.7 % (PM): the tail beyond 6·ωp holds 3.5 % of m2
    assert s.tz == pytest.approx(2 * math.pi * math.sqrt(m0 / m2), rel=1e-5)
    assert s.t1 == pytest.approx(2 * math.pi * m0 / m1, rel=1e-5)
    assert s.hs == pytest.approx(4 * math.sqrt(m0), rel=1e-6)
    assert s.moment(4) == math.inf  # ∫ω⁴·ω⁻⁵ diverges


def test_pierson_moskowitz_periods_are_the_textbook_ratios():
    # m_n = C/4·B^((n−4)/4)·Γ(1 − n/4) for S = C·ω⁻⁵·exp(−B/ω⁴), B = 5/4·ωp⁴:
    # Tz/Tp = (5π/4)^(−1/4) = 0.7104, T1/Tp = (5/4)^(−1/4)/Γ(3/4) = 0.7718 (DNV-RP-C205 3.5.5)
    for tp in (5.0, 10.0, 20.0):
        s = W.pierson_moskowitz(3.0, tp)
        assert s.tz / tp == pytest.approx((1.25 * math.pi) ** -0.25, rel=1e-6)
        assert s.t1 / tp == pytest.approx(1.25**-0.25 / gamma_function(0.75), rel=1e-6)
        assert round(s.tz / tp, 4) == 0.7104 and round(s.t1 / tp, 4) == 0.7718


def test_the_grid_and_what_is_realised_are_unchanged():
    s = W.jonswap(4.0, 10.0, 3.3)
    wp = 2 * math.pi / 10.0
    assert s.frequency[0] == pytest.approx(0.3 * wp) and s.frequency[-1] == pytest.approx(6 * wp)
    grid_m0 = np.trapezoid(s.density, s.frequency)
    # the tail beyond ωc = 6·ωp: ∫ C·ω⁻⁵·exp(−B/ω⁴) dω = C/(4B)·(1 − exp(−B/ωc⁴)), C = A_γ·5/16·
    # Hs²·ωp⁴, B = 5/4·ωp⁴; 0.06 % of m0 at γ = 3.3
    c, b = (1 - 0.287 * math.log(3.3)) * 5 / 16 * 16.0 * wp**4, 1.25 * wp**4
    tail = c / (4 * b) * -math.expm1(-b / s.frequency[-1] ** 4)
    assert s.m0 - grid_m0 == pytest.approx(tail, rel=1e-9)
    assert tail / s.m0 == pytest.approx(6.3e-4, rel=0.01)
    # the excitation is the grid's, with no tail; equal amplitudes give Σa²/2 = its m0 exactly
    exc = W.beam_sea(s, SHIP)
    assert exc.m0 == pytest.approx(float(np.trapezoid(exc.density, exc.frequency)), rel=1e-15)
    a, _, _ = W.draw_components(exc, seed=3, index=0)
    assert 0.5 * np.sum(a**2) == pytest.approx(exc.m0, rel=1e-12)
    # arrays alone (no closed form) have the grid's moments; a pickle (dask) keeps the tail
    bare = W.Spectrum(s.frequency, s.density)
    assert bare.m0 == pytest.approx(grid_m0, rel=1e-15) and bare.tz > 1.01 * s.tz
    assert pickle.loads(pickle.dumps(s)).tz == s.tz


def test_a_jonswap_grid_ending_near_the_peak_gets_no_tail():
    wp = 2 * math.pi / 10.0
    with pytest.warns(rm.RangeWarning, match=r"Hs over the grid .* -16.2% off hs = 4 m"):
        short = W.jonswap(4.0, 10.0, 3.3, frequency=np.linspace(0.3 * wp, 1.2 * wp, 500))
    with pytest.warns(rm.RangeWarning, match="Hs over the grid"):
        cut = W.jonswap(4.0, 10.0, 3.3, frequency=np.linspace(0.3 * wp, 0.9 * wp, 500))
    for s in (short, cut):  # the peak factor is not 1 beyond: nothing is added
        assert s.m0 == pytest.approx(float(np.trapezoid(s.density, s.frequency)), rel=1e-15)


# -- 5, 6: named errors for γ, k and n --------------------------------------------------------


@pytest.mark.parametrize("gamma", [32.7, 33.0, 1e3])
def test_jonswap_refuses_gamma_where_a_gamma_is_not_positive(gamma):
    with pytest.raises(rm.InvalidArgumentError, match=rf"^gamma = {gamma}: DNV's A_γ .* <= 0"):
        W.jonswap(4.0, 10.0, gamma)


def test_jonswap_below_the_limit_still_warns_of_its_drift():
    with pytest.warns(rm.RangeWarning, match="off hs = 4 m"):
        W.jonswap(4.0, 10.0, 32.0)


@pytest.mark.parametrize(
    ("k", "n", "match"),
    [
        (5, 3, "k = 5: must be an integer from 0 to n = 3"),
        (-1, 3, "k = -1: must be an integer from 0 to n = 3"),
        (np.array([0, 2, 7]), 4, r"k\[2\] = 7: must be an integer from 0 to n = 4"),
        (1.5, 3, "k = 1.5: must be an integer"),
        (np.nan, 3, "k = nan: must be finite"),
        ("1", 3, "k = '1'"),
        (0, 0, "n = 0: must be an integer >= 1"),
        (1, 3.5, "n = 3.5: must be an integer"),
        (1, "3", "n = '3': must be an integer, not a string"),
    ],
)
def test_clopper_pearson_names_bad_k_and_n(k, n, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        W.clopper_pearson(k, n)


@pytest.mark.parametrize(
    ("k", "n", "match"),
    [
        (
            np.array([1, 2]),
            np.array([3, 1]),
            r"k\[1\] = 2: must be an integer from 0 to n\[1\] = 1",
        ),
        (np.array([1, 2]), np.array([3, 4, 5]), r"k has the shape \(2,\) and n \(3,\)"),
        (1, np.array([4, 0]), r"n\[1\] = 0: must be an integer >= 1"),
        (1, np.array([4, 2.5]), r"n\[1\] = 2.5: must be an integer >= 1"),
    ],
)
def test_clopper_pearson_names_bad_counts_per_bin(k, n, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        W.clopper_pearson(k, n)


def test_clopper_pearson_per_bin_is_scipys_exact_interval():
    """One count of trials per bin (as the dask gallery example bins by amplitude)."""
    k, n = np.array([0, 3, 5, 2]), np.array([10, 10, 5, 2027])
    low, high = W.clopper_pearson(k, n)
    for i in range(k.size):
        ci = binomtest(int(k[i]), int(n[i])).proportion_ci(confidence_level=0.95, method="exact")
        assert low[i] == pytest.approx(ci.low, abs=5e-13)
        assert high[i] == pytest.approx(ci.high, abs=5e-13)


def test_clopper_pearson_of_valid_arrays_is_scipys_exact_interval():
    low, high = W.clopper_pearson(np.array([[0, 3], [7, 10]]), 10)
    for (i, j), k in np.ndenumerate(np.array([[0, 3], [7, 10]])):
        ci = binomtest(int(k), 10).proportion_ci(confidence_level=0.95, method="exact")
        assert low[i, j] == pytest.approx(ci.low, abs=5e-13)
        assert high[i, j] == pytest.approx(ci.high, abs=5e-13)


@pytest.mark.parametrize(
    ("k", "match"),
    [
        (-1, "k = -1: must be an integer >= 0"),
        (np.array([1, 2]), r"k = array\(\[1, 2\]\): must be an integer, not an array"),
        (10**20, "k = 100000000000000000000: must be an integer <="),
        (2.5, "k = 2.5: must be an integer"),
    ],
)
def test_garwood_names_a_bad_k(k, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        W.garwood(k)


def test_garwood_takes_large_counts():
    # scipy's gammaincinv takes no Python int beyond int64: k is passed as a float
    low, high = W.garwood(10**18)
    assert low == chi2.ppf(0.025, 2e18) / 2 and high == chi2.ppf(0.975, 2e18 + 2) / 2
    assert low < 1e18 < high


# -- 7, 8: spectra without energy, spectra that own their arrays ------------------------------


def test_periods_of_spectra_without_energy_or_peaked_at_zero():
    at_zero = W.Spectrum([0.0, 0.2], [1.0, 0.0])
    assert at_zero.tp == math.inf and at_zero.t1 == math.inf and at_zero.tz == math.inf
    assert "Tp inf s" in repr(at_zero)
    for empty in (W.Spectrum([0.1, 0.2], [0.0, 0.0]), W.Spectrum([0.0, 0.2], [0.0, 0.0])):
        assert "no energy" in repr(empty)  # used to raise ZeroDivisionError
        for period in ("tp", "tz", "t1"):
            with pytest.raises(rm.InvalidArgumentError, match=r"has no energy \(m0 = 0\)"):
                getattr(empty, period)
    assert "source='buoy'" in repr(
        W.Spectrum([0.1, 0.2], [1.0, 1.0], parameters={"source": "buoy"})
    )


def test_a_spectrum_copies_the_arrays_it_is_given():
    f, s = np.linspace(0.3, 3, 200), np.ones(200)
    spectrum = W.Spectrum(f, s)
    s[0] = 2.0  # used to be "assignment destination is read-only"
    W.jonswap(4.0, 10.0, frequency=f)
    assert f.flags.writeable
    base = np.linspace(0.3, 3, 200)
    through_view = W.Spectrum(base[:], np.ones(200))
    base[:] = 0.0
    assert through_view.frequency[0] == 0.3 and through_view.m0 == pytest.approx(2.7, rel=1e-12)
    assert spectrum.density[0] == 1.0 and not spectrum.density.flags.writeable


# -- 9: the repeat check ------------------------------------------------------------------------


def brute_force_repeat(r, duration):
    """The documented definition, on the same lags: max ρ(τ) for τ from twice the first lag where
    ρ < 1/2 (0 when there is none)."""
    weights = r.amplitude**2 / np.sum(r.amplitude**2)
    dtau = math.pi / (8 * np.max(r.frequency))
    tau = np.arange(int(duration / dtau) + 1) * dtau
    rho = np.cos(np.multiply.outer(tau, r.frequency)) @ weights
    below = np.flatnonzero(rho < 0.5)
    if not below.size:
        return 0.0
    rest = rho[2 * below[0] :]
    return max(0.0, float(rest.max())) if rest.size else 0.0


@pytest.mark.parametrize(("components", "duration"), [(1, 200.0), (3, 2000.0), (100, 3000.0)])
def test_repeat_correlation_is_its_definition(components, duration, monkeypatch):
    r = W.realisation(EXC, seed=2, index=5, duration=duration, components=components, check=False)
    expected = brute_force_repeat(r, duration)
    assert r.repeat_correlation() == pytest.approx(expected, abs=1e-11)
    # the same through blocks and groups of every size (the crossing in a later group)
    monkeypatch.setattr(realisation_module, "_LAG_BLOCK", 7)
    monkeypatch.setattr(realisation_module, "_PRODUCT_VALUES", 20)
    assert r.repeat_correlation() == pytest.approx(expected, abs=1e-11)


@pytest.mark.parametrize(("components", "duration"), [(100, 3000.0), (400, 5000.0)])
def test_the_repeat_check_in_component_chunks_and_passes_is_its_definition(
    components, duration, monkeypatch
):
    # many components (1e5 took 74 s as one lag block per product): chunks of components
    # whose sums add up, and ρ held a few blocks at a time, the crossing in a later pass
    r = W.realisation(EXC, seed=4, index=2, duration=duration, components=components, check=False)
    expected = brute_force_repeat(r, duration)
    for offset_values, rho_values, product_values in [(50, 30, 100), (333, 7, 2000)]:
        monkeypatch.setattr(realisation_module, "_OFFSET_VALUES", offset_values)
        monkeypatch.setattr(realisation_module, "_RHO_VALUES", rho_values)
        monkeypatch.setattr(realisation_module, "_PRODUCT_VALUES", product_values)
        assert r.repeat_correlation() == pytest.approx(expected, abs=1e-11)


def test_a_record_shorter_than_its_correlation_time_does_not_repeat():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # used to warn "comes back to 1.00 of itself within 0.5 s"
        r = W.realisation(EXC, seed=1, index=0, duration=0.5)
    assert r.repeat_correlation() == 0.0
    # a slow record decorrelates late: 0 before, its true repeats after
    slow = realisation_module.Realisation(
        np.ones(2), np.array([1e-3, 1.3e-3]), np.zeros(2), 0, 0, 100.0
    )
    assert slow.repeat_correlation() == 0.0
    assert slow.repeat_correlation(2e5) == pytest.approx(brute_force_repeat(slow, 2e5), abs=1e-11)
    with pytest.warns(rm.RangeWarning, match="comes back to 1.00 of itself"):
        W.realisation(EXC, seed=1, index=0, duration=2000.0, components=2)


@pytest.mark.parametrize("duration", [-5.0, 0.0, math.nan])
def test_repeat_correlation_refuses_a_duration_not_positive(duration):
    r = W.realisation(EXC, seed=1, index=0, duration=100.0)
    with pytest.raises(rm.InvalidArgumentError, match="duration = "):
        r.repeat_correlation(duration)


def test_a_record_too_long_to_search_is_searched_in_part_with_a_warning(monkeypatch):
    monkeypatch.setattr(realisation_module, "REPEAT_WORK", 2**20)
    r = W.realisation(EXC, seed=1, index=0, duration=100.0)
    with pytest.warns(rm.RangeWarning, match=r"searched lags up to .* of the duration 1e\+12 s"):
        rho = r.repeat_correlation(1e12)  # used to be a MemoryError (69.6 TiB)
    dtau = math.pi / (8 * np.max(r.frequency))
    assert rho == pytest.approx(brute_force_repeat(r, (2**20 // 100 - 1) * dtau), abs=1e-11)


# -- 10: Welch segments -----------------------------------------------------------------------


@pytest.fixture(scope="module")
def kept_sweep():
    sea = W.Seaway(EXC, seed=1)
    return rm.sweep(SHIP, np.zeros(4), 0.0, t_end=600.0, dt=0.1, keep_every=5, sea=sea)


def test_roll_spectrum_refuses_a_segment_under_eight_points(kept_sweep):
    with pytest.raises(rm.InvalidArgumentError, match=r"segment = 0.01: holds 0 kept points"):
        W.roll_spectrum(kept_sweep, segment=0.01)
    with pytest.raises(rm.InvalidArgumentError, match=r"segment = 3.5: holds 7 kept points"):
        W.roll_spectrum(kept_sweep, segment=3.5)


def test_roll_spectrum_warns_of_a_segment_shorter_than_two_roll_periods(kept_sweep):
    x = np.asarray(kept_sweep.x)
    variance = float(np.mean(np.var(x, axis=1)))
    # ωn = √0.4: a period of 9.9 s; 10 s segments lose 14 % of the variance
    with pytest.warns(rm.RangeWarning, match="hold fewer than 2 periods of the spectrum's peak"):
        short = W.roll_spectrum(kept_sweep, segment=10.0)
    assert short.m0 < 0.9 * variance
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fine = W.roll_spectrum(kept_sweep, segment=40.0)
    assert fine.m0 == pytest.approx(variance, rel=0.05)


# -- 11, 12: objects that are not what they should be ---------------------------------------


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: W.linear_response(None, EXC), r"^model = None: must be a rollmotion.RollModel"),
        (lambda: W.equivalent_linearisation(None, EXC), r"^model = None: must be a rollmotion"),
        (lambda: W.exceedance({"max_abs_x": [1]}, [0.3]), r"SweepResult .*it has no max_abs_x"),
        (lambda: W.exceedance(SimpleNamespace(max_abs_x=[1]), [0.3]), r"it has no status"),
        (lambda: W.exceedance(None, [0.3]), r"^result = None: must be a SweepResult"),
        (
            lambda: W.jonswap(1e200, 10),
            r"^hs = 1e\+200, tp = 10.0: the spectral density .*overflows",
        ),
        (lambda: W.pierson_moskowitz(1e-200, 10), r"^hs = 1e-200, tp = 10.0: .* underflows to 0"),
        (lambda: W.Spectrum([0.1, 0.2], [1, 1], parameters=None), r"^parameters = None: must be"),
        (lambda: W.realisation(EXC, seed=1, index=0, duration=9.0).moment("abc"), r"^t = 'abc'"),
        (lambda: W.realisation(EXC, seed=1, index=0, duration=9.0).moment([0, np.nan]), r"t\[1\]"),
        (
            lambda: W.Seaway(EXC, seed=1).realisation(0, duration=10.0, seed=3),
            r"^seed = 3: fixed by the seaway \(seed=1\)",
        ),
        (
            lambda: W.Seaway(EXC, seed=1).realisation(0, duration=10.0, cheque=False),
            r"^cheque = False: not an argument",
        ),
        (lambda: W.Seaway(EXC, seed=1).plan(-0.1), r"^dt = -0.1: the step must be finite and > 0"),
        (lambda: W.Seaway(EXC, seed=1).plan(0.0), r"^dt = 0.0: the step must be finite and > 0"),
        (lambda: W.Seaway(EXC, seed=1, evaluation="direct").plan(0.0), r"^dt = 0.0: the step"),
        (lambda: W.Seaway(EXC, seed=1).plan(math.inf), r"^dt = inf: must be finite"),
    ],
)
def test_bad_objects_and_values_are_named(call, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        call()


def test_seaway_realisation_still_takes_check():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = W.Seaway(EXC, seed=1, components=2).realisation(0, duration=2000.0, check=False)
    assert len(r) == 2


def test_counts_given_as_integral_floats_are_counts():
    # review: clopper_pearson(1, 3.0) and garwood(3.0) worked before the audit fix, and an
    # array of floats is accepted; 3.5 is still refused
    assert W.clopper_pearson(1, 3.0) == W.clopper_pearson(1, 3)
    assert W.clopper_pearson(1, np.float64(7)) == W.clopper_pearson(1, 7)
    assert W.garwood(3.0) == W.garwood(3)
    with pytest.raises(rm.InvalidArgumentError, match=r"n = 3\.5"):
        W.clopper_pearson(1, 3.5)
    with pytest.raises(rm.InvalidArgumentError, match=r"k = 2\.5"):
        W.garwood(2.5)


def test_an_integer_moment_is_not_squared_in_int64():
    # the hostile suite's find: |M|² of np.int64(2**32) wrapped to 0, a zero excitation
    spectrum = W.jonswap(4.0, 10.0)
    wide = W.excitation(spectrum, np.int64(2**32))
    exact = W.excitation(spectrum, float(2**32))
    np.testing.assert_array_equal(wide.density, exact.density)
    assert wide.m0 > 0


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda v: W.encounter_frequency(1.0, 1.0, 180.0, signed=v), "signed"),
        (lambda v: W.realisation(EXC, seed=1, index=0, duration=100.0, check=v), "check"),
        (lambda v: W.equivalent_linearisation(SHIP, EXC, strict=v), "strict"),
    ],
)
@pytest.mark.parametrize("value", ["no", None, np.array([True, False])])
def test_flags_must_be_true_or_false(call, name, value):
    with pytest.raises(rm.InvalidArgumentError, match=rf"{name} = .*: must be True or False"):
        call(value)


def test_the_statistics_of_a_trajectory_or_a_linear_response_are_refused_by_name():
    # the hostile suite's finds: an IndexError (a Trajectory's x is one row) and an
    # AttributeError (a LinearResponse has no status)
    trajectory = rm.simulate(SHIP, 0.1, 0.0, t_end=20.0, dt=0.1)
    linear = W.linear_response(SHIP, EXC)
    for call in (W.roll_spectrum, W.significant_roll_amplitude,
                 lambda r: W.significant_roll_amplitude(r, method="peaks")):  # fmt: skip
        for result in (trajectory, linear):
            with pytest.raises(rm.InvalidArgumentError, match="must be a SweepResult"):
                call(result)


# -- stop 18: the hostile suite's finds (tests/test_hostile.py, _WAVES_FOUND) ------------------
GRID = np.linspace(0.2, 2.5, 40)
GZ_SHIP = rm.RollModel(
    rm.Damping(0.05),
    rm.Restoring.from_gz([0.0, 0.3, 0.6, 0.9], [0.0, 0.2, 0.3, 0.25], natural_frequency=0.6),
)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        # Spectrum: labels and parameters a sweep store keys on and a repr shows
        (lambda: W.Spectrum(GRID, np.ones(40), quantity=None), r"^quantity = None: must be a str"),
        (lambda: W.Spectrum(GRID, np.ones(40), unit=["rad"]), r"^unit = \['rad'\]: must be a str"),
        (lambda: W.Spectrum(GRID, np.ones(40), parameters={1: 2.0, "a": 3.0}),
         r"^parameters: the key 1 must be a string"),
        (lambda: W.Spectrum(GRID, np.ones(40), parameters={"hs": 10**400}),
         r"^parameters\['hs'\] = 1\.000000e\+400 \(an integer of 401 digits\): beyond"),
        (lambda: W.Spectrum(GRID, np.ones(40), parameters={"hs": math.nan}),
         r"^parameters\['hs'\] = nan: must be finite"),
        (lambda: W.Spectrum(GRID, np.ones(40), parameters={"source": object()}),
         r"^parameters\['source'\] = <object"),
        (lambda: W.Spectrum([0.0, 2.0], [1e308, 1e308]), r"^density: the variance ∫S dω over"),
        (lambda: W.Excitation(GRID, np.ones(40), wave=3), r"^wave = 3: must be the .*Spectrum"),
        # an object array with a complex number: its imaginary part was dropped with a warning
        (lambda: W.Excitation(GRID[:2], [2**64, np.complex128(1j)]),
         r"^density\[1\] = .*1j\)?: must be a real number, not complex"),
        (lambda: W.pierson_moskowitz(1.0, 4.0, frequency=[2**64, np.complex128(1j)]),
         r"^frequency\[1\] = .*not complex"),
        # moments and grids
        (lambda: W.pierson_moskowitz(4.0, 8.0).moment(-1729), r"^n = -1729\.0: m_n = .*beyond"),
        (lambda: W.Spectrum.from_arrays([1.0, 2.9e307], [0.0, 0.0], units="Hz"),
         r"^frequency\[1\] = 2\.9e\+307 Hz: ω = 2π·f overflows"),
        (lambda: W.pierson_moskowitz(4.0, 8.0, frequency=[1.0, 0.0]),
         r"^frequency\[1\] = 0\.0: must be > 0"),
        (lambda: W.pierson_moskowitz(4.0, 1e-308, frequency=[1.0, 2.0]), r"^tp = 1e-308: so small"),
        (lambda: W.default_frequencies(1e-307), r"^tp = 1e-307: must be a finite period"),
        # densities next to the largest float, whose trapezoidal sums overflowed
        (lambda: W.pierson_moskowitz(8.0, 1e308), r"^hs = 8\.0, tp = 1e\+308: .* overflows"),
        # the moment of a sea, and the ship in it
        (lambda: W.excitation(EXC.wave, [math.nan, []]), r"^moment: cannot be read as an array"),
        (lambda: W.excitation(EXC.wave, lambda w: None), r"^moment = None: must be an array"),
        (lambda: W.excitation(EXC.wave, lambda w: 1e300 * w),
         r"^moment: the moment spectrum \|M\|²·S overflows a float"),
        (lambda: W.beam_sea(EXC.wave, SHIP, effective_slope=1e308),
         r"^effective_slope = 1e\+308, gravity = 9\.80665 .*overflows a float"),
        (lambda: W.beam_sea(EXC.wave, SHIP, gravity=5e-324), r"gravity = 5e-324 .*overflows"),
        (lambda: W.encounter_frequency(1.0, 1.0, 0.0, gravity=5e-324),
         r"^wave_frequency = 1\.0, speed = 1\.0, gravity = 5e-324: the Doppler shift"),
        (lambda: W.linear_response(rm.RollModel(rm.Damping(1e-280), rm.Restoring(0.4)), EXC),
         r"^damping\.linear = 1e-280: below 1e-10·√k0"),
        (lambda: W.linear_response(SHIP, EXC).transfer(None), r"^frequency = None: must be"),
        (lambda: W.linear_response(SHIP, EXC).transfer([0.5, 10**400]),
         r"^frequency\[1\] = 1\.000000e\+400 \(an integer of 401 digits\): beyond"),
        # the statistics' counts
        (lambda: W.clopper_pearson([1, 2, 3], [np.array(10.0), np.array([1.0]), 20], 0.9),
         r"^n: cannot be read as an array of numbers"),
        (lambda: W.clopper_pearson(129, 2**63 - 1, 0.5),
         r"^n = 9223372036854775807: must be an integer <= 9007199254740992"),
        (lambda: W.clopper_pearson(2**63 - 1, np.array([10**30], dtype=object), 0.5),
         r"^n\[0\] = 1000000000000000019884624838656: must be an integer <= 2\*\*53"),
        # realisations
        (lambda: W.realisations(EXC, seed=1, first=-39, count=2), r"^first = -39: must be"),
        (lambda: W.draw_components(EXC, seed=1, index=-1), r"^index = -1: must be"),
        (lambda: W.realisation(EXC, seed=1, index=0, duration=9.0).moment([0.0, 1e308]),
         r"^t\[1\] = 1e\+308: the phase ω·t .* beyond 2\*\*40 rad"),
    ],
)  # fmt: skip
def test_what_the_hostile_suite_found_is_refused_by_name(call, match):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # and no RuntimeWarning or ComplexWarning on the way
        with pytest.raises(rm.InvalidArgumentError, match=match):
            call()


def test_default_frequencies_refuses_a_grid_no_memory_holds():
    # points = 2**63 was an IndexError from numpy, 10**12 a MemoryError
    for points in (2**63, 10**12, 10**7 + 1):
        with pytest.raises(rm.OutputTooLargeError, match=rf"^points = {points}: a grid of"):
            W.default_frequencies(1.0, points=points)
    assert len(W.default_frequencies(1.0, points=10**5)) == 10**5


def test_spectrum_parameters_are_what_a_sweep_store_keys_on():
    from rollmotion._store import canonical

    s = W.Spectrum(GRID, np.ones(40), parameters={"hs": np.float32(2.0), "n": 3, "buoy": "B1",
                                                  "calibrated": np.bool_(True)})  # fmt: skip
    assert s.parameters == {"hs": 2.0, "n": 3.0, "buoy": "B1", "calibrated": True}
    assert [type(v) for v in s.parameters.values()] == [float, float, str, bool]
    assert canonical(s)["fields"]["parameters"]["hs"] == 2.0  # a TypeError for the key 1
    assert "hs=2, n=3, buoy='B1', calibrated=True" in repr(s)  # an OverflowError for 10**400


def test_periods_of_seas_whose_moments_leave_the_range_of_a_float():
    # Tp = 1e300 s: m2 = 1e-600 underflowed and Tz was inf; Tp = 1e-200 s: ωp⁴ raised
    # OverflowError. The closed form's tail C·ω⁻⁵·exp(−B·ω⁻⁴), B = 5/4·ωp⁴, is a float for Tp
    # from 6e-77 to 5e77 s: beyond, refused by name; within, the PM's Tz/Tp = √(4/5·√(5/4)/√π)
    # = 0.71037 (DNV, from m_n = 5/64·Hs²·ωp⁴·B^((n-4)/4)·Γ(1 − n/4)), and the periods scale
    # with Tp exactly on the default grid, which is proportional to 1/Tp
    closed = math.sqrt(0.8 * math.sqrt(1.25) / math.sqrt(math.pi))
    reference = W.pierson_moskowitz(1.0, 10.0)
    for tp in (1e300, 1e-200, 1e78, 1e-77):
        with pytest.raises(
            rm.InvalidArgumentError, match=rf"^hs = 1\.0, tp = {re.escape(repr(tp))}: "
        ):
            W.pierson_moskowitz(1.0, tp)
    for tp in (1e70, 1e-70):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            s = W.jonswap(1.0, tp, 1.0)
            tz, t1, hs = s.tz, s.t1, s.hs
        assert tz / tp == pytest.approx(closed, rel=2e-5)
        assert tz / tp == pytest.approx(reference.tz / 10.0, rel=1e-12)
        assert t1 / tp == pytest.approx(reference.t1 / 10.0, rel=1e-12)
        assert hs == pytest.approx(reference.hs, rel=1e-12)
    # the grid of a spectrum moved by 2**±990 (exactly: powers of 2), where m2 is 2**∓1980
    # times its value, beyond a float: the periods in logarithms against plain numpy's
    # trapezoids at the original scale, times 2**∓990
    w, d = reference.frequency, reference.density
    plain_tz = 2 * math.pi * math.sqrt(np.trapezoid(d, w) / np.trapezoid(w**2 * d, w))
    plain_t1 = 2 * math.pi * np.trapezoid(d, w) / np.trapezoid(w * d, w)
    for e in (990, -990):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            moved = W.Spectrum(np.ldexp(w, e), np.ldexp(d, -e))
            tz, t1 = moved.tz, moved.t1
        assert tz == pytest.approx(math.ldexp(plain_tz, -e), rel=1e-12)
        assert t1 == pytest.approx(math.ldexp(plain_t1, -e), rel=1e-12)
        if e > 0:  # m2 = 2**1980 times a float is beyond the range
            with pytest.raises(rm.InvalidArgumentError, match=r"^n = 2\.0: m_n = .*beyond"):
                moved.moment(2)
        else:  # and 2**-1980 times it below the smallest
            assert moved.moment(2) == 0.0
    # a grid at 1e-200 rad/s: m0 = 1e-400 underflows, and still has periods (the trapezoid of
    # a constant S over [w, 2w]: m1/m0 = 3w/2, m2/m0 = 5w²/2)
    tiny = W.Spectrum([1e-200, 2e-200], [1e-200, 1e-200])
    assert tiny.m0 == 0.0
    assert tiny.t1 == pytest.approx(2 * math.pi / 1.5e-200, rel=1e-13)
    assert tiny.tz == pytest.approx(2 * math.pi / (math.sqrt(2.5) * 1e-200), rel=1e-13)


def test_the_peak_of_a_grid_near_the_largest_float():
    # (x1 − x0)² overflowed: nan with a RuntimeWarning; the vertex of the parabola through
    # the three points, by exact rational arithmetic
    from fractions import Fraction as F

    x, y = (1e307, 5e307, 1.2e308), (0.5, 1.0, 0.25)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        peak = W.Spectrum(list(x), list(y)).peak_frequency
    (x0, x1, x2), (y0, y1, y2) = map(F, x), map(F, y)
    num = (x1 - x0) ** 2 * (y1 - y2) - (x1 - x2) ** 2 * (y1 - y0)
    den = (x1 - x0) * (y1 - y2) - (x1 - x2) * (y1 - y0)
    assert peak == pytest.approx(float(x1 - num / (2 * den)), rel=1e-14)


def test_encounter_frequency_of_frequencies_whose_square_overflows():
    # ω = 1e200 at zero speed: ω² = inf times 0 was nan; ωe = ω exactly, and at a small speed
    # ω·(1 − ω·U/g)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert W.encounter_frequency(1e200, 0.0, 0.0) == 1e200
        slow = W.encounter_frequency(1e200, 1e-300, 0.0, gravity=9.81)
    assert slow == pytest.approx(1e200 * (1 - 1e200 * 1e-300 / 9.81), rel=1e-15)


def test_transfer_far_above_the_resonance_is_finite():
    # ω = 1e155: ω² overflows, and 1/(k − inf + i·inf) was nan; H by exact rationals
    from fractions import Fraction as F

    linear = W.linear_response(SHIP, EXC)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        h = linear.transfer([1e155, -1e155, 0.5])
    k, d = F(linear.stiffness), F(linear.damping)
    for value, w in zip(h, (F(1e155), F(-1e155), F(0.5))):
        denominator = (k - w * w) ** 2 + (d * w) ** 2
        expected = complex(float((k - w * w) / denominator), float(-d * w / denominator))
        assert value == pytest.approx(expected, rel=1e-9, abs=0)


def test_equivalent_linearisation_without_damping_or_excitation():
    # d2 = 2.2e-311 and no d1: the fixed point's d_eq is below what double precision resolves
    # (a ZeroDivisionError); an excitation without energy: no roll, and the linearisation is the
    # linear part at upright, d1 and k0 = ωn² (a ZeroDivisionError in the GZ table's E[x·R(x)])
    faint = rm.RollModel(rm.Damping(0.0, 2.2e-311), rm.Restoring(1.0))
    with pytest.raises(rm.ConvergenceError, match=r"d_eq = .* below 1e-10·√k_eq"):
        W.equivalent_linearisation(faint, EXC, tol=1e-3, max_iter=2)
    calm = W.Excitation(GRID, np.zeros(40))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = W.equivalent_linearisation(GZ_SHIP, calm, tol=1e-3, max_iter=1)
    assert (r.roll_rms, r.velocity_rms, r.damping) == (0.0, 0.0, 0.05)
    assert r.stiffness == pytest.approx(0.6**2, rel=1e-12) and r.converged


def test_clopper_pearson_where_scipys_beta_quantile_is_off():
    """The ends solve their defining equations, P(X >= k | low) = α/2 = P(X <= k | high) with
    X ~ Binomial(n, ·) (scipy's binomial tails, the forward function); for k = 0 and k = n the
    closed forms 1 − (α/2)^(1/n) and (α/2)^(1/n); for n far above k the Poisson limit
    (the gamma quantile over n, exact to k/n)."""
    from scipy.special import gammaincinv
    from scipy.stats import binom

    # scipy's beta.ppf: 2.38e-7 for 9.39e-8 (k = 999, n = 1e10), and its floor 2**-56
    for k, n in ((999, 10**10), (999, 10**9), (1000, 10**7), (2, 2**53)):
        low, high = W.clopper_pearson(k, n, 0.95)
        assert binom.sf(k - 1, n, low) == pytest.approx(0.025, rel=1e-9)
        assert binom.cdf(k, n, high) == pytest.approx(0.025, rel=1e-9)
    low, high = W.clopper_pearson(2, 2**53, 0.95)
    assert low == pytest.approx(gammaincinv(2, 0.025) / 2**53, rel=1e-12)
    assert high == pytest.approx(gammaincinv(3, 0.975) / 2**53, rel=1e-12)
    for n in (10, 10**6, 10**15, 2**53):
        _, high = W.clopper_pearson(0, n, 0.95)
        assert high == pytest.approx(-math.expm1(math.log(0.025) / n), rel=1e-12)
        low, _ = W.clopper_pearson(n, n, 0.95)
        assert low == pytest.approx(math.exp(math.log(0.025) / n), rel=1e-15)
    # at n = 2**53 the ends next to k/n stay off 1 and in order
    low, high = W.clopper_pearson(2**53 - 1, 2**53, 0.95)
    p = (2**53 - 1) / 2**53
    assert low <= p <= high < 1.0


def test_a_realisation_is_summed_at_any_time_whose_phase_is_resolved():
    real = W.realisation(EXC, seed=1, index=0, duration=9.0, check=False)
    t = 1e9  # ω·t up to 4e9 rad: resolved to 5e-7 rad
    direct = math.fsum(a * math.cos(w * t + p)
                       for a, w, p in zip(real.amplitude, real.frequency, real.phase))  # fmt: skip
    assert float(real.moment(t)) == pytest.approx(direct, abs=1e-12 * np.sum(real.amplitude))


# -- the tail is a field: dataclasses.replace keeps it (review) ------------------------------


def _grid_and_tail_moment(s, n, hs, tp, gamma):
    """The trapezoid of ωⁿ·S over the grid plus ∫ ωⁿ·S_J beyond it by adaptive quadrature."""
    f = lambda w: w**n * dnv_jonswap(w, hs, tp, gamma)  # noqa: E731
    beyond = quad(f, s.frequency[-1], np.inf, limit=400, epsabs=0, epsrel=1e-13)[0]
    return float(np.trapezoid(s.frequency**n * s.density, s.frequency)) + beyond


@pytest.mark.parametrize("gamma", [1.0, 3.3])
def test_dataclasses_replace_keeps_the_tail_and_the_moments(gamma):
    hs, tp = 4.0, 10.0
    s = W.jonswap(hs, tp, gamma)
    m0, m1, m2 = (_grid_and_tail_moment(s, n, hs, tp, gamma) for n in (0, 1, 2))
    tz, t1 = 2 * math.pi * math.sqrt(m0 / m2), 2 * math.pi * m0 / m1
    for new in (dataclasses.replace(s, quantity="sea", parameters={}), dataclasses.replace(s)):
        assert new.tail == s.tail is not None
        # used to drop the tail: Tz +1.4 % (γ = 3.3), +1.7 % (PM)
        assert new.tz == pytest.approx(tz, rel=2e-9) and new.t1 == pytest.approx(t1, rel=2e-9)
    # on a finer grid of the same closed form the tail still applies beyond it: the moments are
    # those of the closed form from 0 to infinity (the grid's trapezoid error: 4e-11 here)
    wp = 2 * math.pi / tp
    fine = np.linspace(0.2 * wp, 5 * wp, 400_001)
    finer = dataclasses.replace(s, frequency=fine, density=dnv_jonswap_array(fine, hs, tp, gamma))
    m0, m1, m2 = (closed_form_moment(n, hs, tp, gamma) for n in (0, 1, 2))
    assert finer.tz == pytest.approx(2 * math.pi * math.sqrt(m0 / m2), rel=2e-9)
    assert finer.t1 == pytest.approx(2 * math.pi * m0 / m1, rel=2e-9)
    # and tail=None drops it: the grid alone
    bare = dataclasses.replace(s, tail=None)
    assert bare.m0 == pytest.approx(float(np.trapezoid(s.density, s.frequency)), rel=1e-15)


def dnv_jonswap_array(w, hs, tp, gamma):
    """:func:`dnv_jonswap` over an array of ω."""
    wp = 2 * math.pi / tp
    pm = 5 / 16 * hs**2 * wp**4 * w**-5 * np.exp(-5 / 4 * (w / wp) ** -4)
    sigma = np.where(w <= wp, 0.07, 0.09)
    return (
        (1 - 0.287 * math.log(gamma)) * pm * gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    )


@pytest.mark.parametrize(
    ("tail", "match"),
    [
        (3.0, r"^tail = 3\.0: must be None or \(C, B\)"),
        ((1.0,), r"^tail = \(1\.0,\): must be None or \(C, B\)"),
        ((math.nan, 1.0), r"^tail\[0\] = nan: must be finite"),
        ((1.0, 0.0), r"^tail = \(1\.0, 0\.0\): C must be >= 0 and B > 0"),
        ((-1.0, 1.0), r"^tail = \(-1\.0, 1\.0\): C must be >= 0 and B > 0"),
    ],
)
def test_a_bad_tail_is_named(tail, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        W.Spectrum([0.0, 1.0], [0.0, 1.0], tail=tail)


def test_the_tail_is_not_part_of_a_sweep_stores_identity():
    from rollmotion._store import canonical

    s = W.jonswap(4.0, 10.0, 3.3)
    assert canonical(s) == canonical(dataclasses.replace(s, tail=None))
    assert "tail" not in canonical(s)["fields"]


def test_excitation_keeps_its_positional_order():
    # the spectrum's tail is keyword-only: Excitation(w, s, quantity, unit, parameters, wave)
    # set wave before the tail field was added, and still does
    wave = W.pierson_moskowitz(4.0, 8.0)
    grid = np.linspace(0.2, 2.0, 10)
    e = W.Excitation(grid, np.ones(10), "roll moment", "(rad/s²)²·s/rad", {}, wave)
    assert e.wave is wave and e.tail is None
    with pytest.raises(TypeError):
        W.Spectrum(grid, np.ones(10), "wave elevation", "m²·s/rad", {}, (1.0, 2.0))  # positional


def test_repeat_correlation_of_an_exact_repeat_is_one_at_most():
    """Equally spaced frequencies repeat exactly at τ = 2π/Δω, where Σa²·cos(ωτ)/Σa² summed in
    floats came to 1.0000000000000002 (at 5 of 24 such sets); the docstring promises [0, 1].
    """
    from rollmotion.waves.realisation import repeat_peak

    for n, dw in ((50, 0.01), (100, 0.01), (200, 0.02), (333, 0.02), (500, 0.02)):
        w = 0.3 + dw * np.arange(1, n + 1)
        a = np.random.default_rng(n).random(n)
        rho, _ = repeat_peak(a, w, 2.5 * 2 * np.pi / dw)
        assert 1.0 - 1e-12 < rho <= 1.0, (n, dw, rho)
