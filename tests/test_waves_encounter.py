"""Spectra met by a ship under way (rm.waves.encountered, rm.waves.oblique_sea).

The references are written here from the definitions: the roots of a·ω² − ω ± ωe = 0 by
numpy's polynomial solver for the Jacobian sum, and the linear ship's mean-square roll as an
integral over the absolute wave frequency, ∫|H(|ωe(ω)|)|²·S_F(ω) dω, by Gauss–Legendre on a
refined wave grid: no change of variable, no fold, nothing of the package's transformation.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import rollmotion as rm
from rollmotion.errors import InvalidArgumentError, RangeWarning
from waves_reference import wave_grid_energy

G = 9.80665
K0, D1 = 0.4, 0.05  # 1/s², 1/s: ωn = 0.632 rad/s, ζ = 0.04
SHIP = rm.RollModel(rm.Damping(linear=D1), rm.Restoring(c1=K0))


def doppler(speed: float, heading: float) -> float:
    """a = U·cos β/g (s), ωe = ω − a·ω²."""
    return speed * math.cos(math.radians(heading)) / G


def wave_frequency_roll_variance(sea: rm.waves.Spectrum, speed: float, heading: float) -> float:
    """σx² = ∫ |H(|ωe(ω)|)|²·S_F(ω) dω over the wave frequency, S_F linear on the wave grid
    (what an Excitation on that grid means), 5-point Gauss–Legendre on every wave interval
    split in 40."""
    w = sea.frequency
    s_f = rm.waves.beam_sea(sea, SHIP).density * math.sin(math.radians(heading)) ** 2
    a = doppler(speed, heading)
    omega, energy = wave_grid_energy(w, s_f, 40)
    we = np.abs(omega - a * omega**2)
    h2 = 1.0 / ((K0 - we**2) ** 2 + (D1 * we) ** 2)
    return float(np.sum(energy * h2))


CASES = [
    # (Tp s, U m/s, β deg): bow, beam, quartering (fold e* = 0.566 rad/s near ωn), following
    (6.0, 5.0, 30.0),
    (6.0, 10.0, 60.0),
    (10.0, 5.0, 30.0),
    (10.0, 10.0, 120.0),
    (10.0, 15.0, 150.0),
    (10.0, 15.0, 170.0),
    (16.0, 10.0, 10.0),
    (16.0, 5.0, 135.0),
]


@pytest.mark.parametrize(("tp", "speed", "heading"), CASES)
def test_a_linear_ships_roll_is_the_wave_frequency_integral(
    tp: float, speed: float, heading: float
) -> None:
    """Within 5e-5 of σx (the largest of 84 cases over Tp 6-16 s, U 0-15 m/s, β 10-170° was
    3.2e-5, head seas at 15 m/s, where the resonance lies in the steep low-frequency tail)."""
    sea = rm.waves.jonswap(hs=4.0, tp=tp)
    with warnings.catch_warnings():
        warnings.simplefilter("error", RangeWarning)
        met = rm.waves.oblique_sea(sea, SHIP, heading=heading, speed=speed)
    rms = rm.waves.linear_response(SHIP, met).roll_rms
    reference = math.sqrt(wave_frequency_roll_variance(sea, speed, heading))
    assert rms == pytest.approx(reference, rel=5e-5)


def test_the_old_uniform_grid_would_have_missed_by_a_thousandth() -> None:
    """The case that chose the grid: 4000 equally spaced ωe put σx 7.6e-4 off, with the fold
    at e* = 0.566 rad/s beside ωn; the images of the wave grid, 1e-6."""
    sea = rm.waves.jonswap(hs=4.0, tp=6.0)
    reference = math.sqrt(wave_frequency_roll_variance(sea, 5.0, 30.0))
    across = rm.waves.oblique_sea(sea, SHIP, heading=30.0)  # at rest: the wave grid
    a = doppler(5.0, 30.0)
    grid = np.linspace(0.0, float(np.max(np.abs(sea.frequency - a * sea.frequency**2))), 4000)
    uniform = rm.waves.encountered(across, 5.0, 30.0, frequency=grid)
    assert abs(rm.waves.linear_response(SHIP, uniform).roll_rms / reference - 1) > 5e-4
    met = rm.waves.oblique_sea(sea, SHIP, heading=30.0, speed=5.0)
    assert rm.waves.linear_response(SHIP, met).roll_rms == pytest.approx(reference, rel=1e-5)


@pytest.mark.parametrize(("speed", "heading"), [(8.0, 150.0), (8.0, 45.0), (3.0, 10.0)])
def test_the_density_is_the_sum_over_the_frequencies_met(speed: float, heading: float) -> None:
    """S_e(ωe) = Σ S(ω)/|1 − 2aω| over the roots ω of a·ω² − ω ± ωe = 0 in the wave grid: to
    2e-3 in bow seas, and to 2e-2 from abaft the beam, at nodes further than 0.01 rad/s from
    the fold e* (where S_e is infinite) and above 1e-3 of the peak of S. A node holds the
    energy of the two cells beside it: in bow seas that shows S_e's curvature (1.4e-3 in the
    steep low-frequency tail), and where the images of three wave frequencies interleave the
    cells are unequal (1.6e-2 at 0.35 rad/s, 10°). The integrals over the grid are within
    5e-5 (the tests above)."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    met = rm.waves.encountered(sea, speed, heading)
    a = doppler(speed, heading)
    w, s = sea.frequency, sea.density
    e = met.frequency
    expect = np.zeros_like(e)
    for j, ej in enumerate(e):
        # ω − a·ω² = +ωe (met ahead) and = −ωe (overtaken, a > 0 only: no positive root else)
        for sign in (1.0, -1.0):
            for root in np.roots([a, -1.0, sign * ej]):
                if abs(root.imag) < 1e-12 and w[0] <= root.real <= w[-1]:
                    expect[j] += np.interp(root.real, w, s) / abs(1.0 - 2.0 * a * root.real)
    fold = 0.25 / a if a > 0 else -1.0
    inside = (np.abs(e - fold) > 0.01) & (expect > 1e-3 * s.max())
    assert inside.sum() > 1000
    np.testing.assert_allclose(met.density[inside], expect[inside], rtol=2e-3 if a < 0 else 2e-2)


@pytest.mark.parametrize(
    ("speed", "heading"), [(8.0, 150.0), (8.0, 45.0), (15.0, 0.0), (-4.0, 60.0)]
)
def test_the_variance_is_kept(speed: float, heading: float) -> None:
    """∫S_e dωe = ∫S dω over the grid (the trapezoid of both, to rounding); m1 and m2 of the
    grid within 1e-3 of ∫|ωe|ⁿ·S dω over the wave frequency (5-point Gauss–Legendre on every
    wave interval split in 20, and at 1/a where ωe changes sign)."""
    sea = rm.waves.pierson_moskowitz(hs=3.0, tp=9.0)
    met = rm.waves.encountered(sea, speed, heading)
    w, s = sea.frequency, sea.density
    assert met.m0 == pytest.approx(float(np.trapezoid(s, w)), rel=1e-12)
    a = doppler(speed, heading)
    sign_change = [1.0 / a] if a > 0 and w[0] < 1.0 / a < w[-1] else []
    omega, energy = wave_grid_energy(w, s, 20, sign_change)
    for n in (1, 2):
        exact = float(np.sum(energy * np.abs(omega - a * omega**2) ** n))
        assert met.moment(n) == pytest.approx(exact, rel=1e-3)


def test_at_rest_and_in_beam_seas_the_grid_is_the_waves() -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    beam = rm.waves.beam_sea(sea, SHIP)
    under_way = rm.waves.oblique_sea(sea, SHIP, heading=90.0, speed=10.0)
    assert np.array_equal(under_way.frequency, beam.frequency)
    assert np.array_equal(under_way.density, beam.density)
    assert under_way.parameters["speed"] == 10.0 and under_way.parameters["heading"] == 90.0
    at_rest = rm.waves.oblique_sea(sea, SHIP, heading=30.0)
    assert np.array_equal(at_rest.frequency, beam.frequency)
    np.testing.assert_allclose(at_rest.density, 0.25 * beam.density, rtol=1e-14)


def test_port_and_starboard_are_the_same_sea() -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    one = rm.waves.oblique_sea(sea, SHIP, heading=150.0, speed=6.0)
    for other in (-150.0, 210.0):
        two = rm.waves.oblique_sea(sea, SHIP, heading=other, speed=6.0)
        np.testing.assert_allclose(two.frequency, one.frequency, rtol=1e-14)
        np.testing.assert_allclose(two.density, one.density, rtol=1e-12, atol=1e-300)


def test_a_sweep_in_the_sea_met_rolls_as_the_spectrum_says() -> None:
    """A Monte-Carlo sweep of the linear ship in the quartering sea met (fold e* = 0.283 rad/s
    inside the spectrum): σx of 40 trajectories of 3000 s within 3 % of the linear response
    (seeds 3 to 6 gave +1.2, −0.2, +1.0, +0.5 %)."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    met = rm.waves.oblique_sea(sea, SHIP, heading=30.0, speed=10.0)
    expect = rm.waves.linear_response(SHIP, met).roll_rms
    seaway = rm.waves.Seaway(met, seed=3, warmup=200.0)
    result = rm.sweep(SHIP, np.zeros(40), 0.0, t_end=3000.0, dt=0.1, sea=seaway)
    measured = math.sqrt(float(np.mean(np.asarray(result.roll_rms) ** 2)))
    assert measured == pytest.approx(expect, rel=0.03)


def test_a_coarse_grid_of_ones_own_warns() -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    with pytest.warns(RangeWarning, match="too coarse"):
        rm.waves.encountered(sea, 8.0, 30.0, frequency=np.linspace(0.0, 0.5, 50))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"speed": math.nan}, "speed = nan"),
        ({"heading": math.inf}, "heading = inf"),
        ({"gravity": 0.0}, "gravity = 0"),
        ({"points": 1}, "points = 1"),
        ({"points": 10**9}, "points = 1000000000"),
        ({"points": 100, "frequency": [0.1, 0.2]}, "frequency and points"),
        ({"frequency": [0.3, 0.2, 0.4]}, r"frequency\[1\]"),
        ({"frequency": [-0.1, 0.2]}, r"frequency\[0\] = -0.1"),
        ({"frequency": [50.0, 60.0]}, "no energy"),
        ({"frequency": [0.1, 1e308]}, r"frequency\[-1\]"),
        ({"speed": 1e300}, "overflow"),
    ],
)
def test_bad_arguments_are_named(kwargs: dict[str, object], match: str) -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    args = {"speed": 5.0, "heading": 150.0, **kwargs}
    with pytest.raises(InvalidArgumentError, match=match):
        rm.waves.encountered(sea, **args)  # type: ignore[arg-type]


def test_a_spectrum_is_met_once_and_along_the_waves_there_is_no_slope() -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    met = rm.waves.encountered(sea, 5.0, 150.0)
    with pytest.raises(InvalidArgumentError, match="already met under way"):
        rm.waves.encountered(met, 5.0, 150.0)
    for heading in (0.0, 180.0, -180.0, 360.0):
        with pytest.raises(InvalidArgumentError, match="heading = "):
            rm.waves.oblique_sea(sea, SHIP, heading=heading, speed=5.0)
    with pytest.raises(InvalidArgumentError, match="spectrum = "):
        rm.waves.encountered([0.1, 0.2], 5.0, 150.0)  # type: ignore[arg-type]


def test_the_guides_example() -> None:
    """docs/guide/waves.rst, "Oblique seas and forward speed": the roll rms at 6 m/s."""
    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.02), rm.Restoring(c1=0.4, c3=-0.3))
    sea = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)
    with pytest.warns(RangeWarning, match=r"ωn = 0\.6325 rad/s") as caught:  # at 60° alone
        rms = [
            rm.waves.linear_response(
                ship, rm.waves.oblique_sea(sea, ship, heading=beta, speed=6.0, effective_slope=0.8)
            ).roll_rms
            for beta in (150.0, 90.0, 60.0, 30.0)
        ]
    assert len(caught) == 1
    np.testing.assert_allclose(rms, [0.030, 0.219, 0.287, 0.076], atol=5e-4)
    # and the guide's caveat: at 60° the resonance is met too by waves of 3.81 rad/s, past the
    # default grid's 6·ωp = 3.77 rad/s (review 25)
    wide = rm.waves.jonswap(
        hs=4.0, tp=10.0, frequency=np.linspace(0.3, 10.0, 4000) * 2 * math.pi / 10
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error", RangeWarning)
        met = rm.waves.oblique_sea(wide, ship, heading=60.0, speed=6.0, effective_slope=0.8)
    assert rm.waves.linear_response(ship, met).roll_rms == pytest.approx(0.296, abs=5e-4)
    a = doppler(6.0, 60.0)
    wp = 2 * math.pi / 10.0
    assert wp - a * wp**2 == pytest.approx(0.508, abs=5e-4)
    assert 0.25 / a == pytest.approx(0.817, abs=5e-4)


@pytest.mark.parametrize(("speed", "heading"), [(6.0, 45.0), (9.0, 60.0)])
def test_the_equivalent_linear_ship_in_a_quartering_sea_met(speed: float, heading: float) -> None:
    """At 6 m/s, 45° (9 m/s, 60°) the fold at 0.578 (0.545) rad/s beside the resonance makes the
    fixed point steep: under-relaxed iterations took 396 (524) to converge, a ConvergenceWarning
    at the default 200. Against the fixed point found here, σ² over the wave frequency: for
    each k, d = d1 + d2·√(8/π)·σv(d, k) by brentq; then k = c1 + 3·c3·σx² by brentq on a scan
    of k over [0.05, 0.45] 1/s², which has one root (a unique fixed point)."""
    from scipy.optimize import brentq

    d1, d2, c1, c3 = 0.05, 0.02, 0.4, -0.3
    ship = rm.RollModel(rm.Damping(linear=d1, quadratic=d2), rm.Restoring(c1=c1, c3=c3))
    sea = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        met = rm.waves.oblique_sea(sea, ship, heading=heading, speed=speed, effective_slope=0.8)
        el = rm.waves.equivalent_linearisation(ship, met)
    assert el.converged and el.iterations <= 200
    w = sea.frequency
    s_f = rm.waves.beam_sea(sea, ship, effective_slope=0.8).density
    s_f = s_f * math.sin(math.radians(heading)) ** 2
    a = doppler(speed, heading)
    omega, energy = wave_grid_energy(w, s_f, 10)
    we = np.abs(omega - a * omega**2)

    def variances(d: float, k: float) -> tuple[float, float]:
        h2 = energy / ((k - we**2) ** 2 + (d * we) ** 2)
        return float(np.sum(h2)), float(np.sum(h2 * we**2))

    def damping(k: float) -> float:
        return brentq(lambda d: d1 + d2 * math.sqrt(8 / math.pi * variances(d, k)[1]) - d, d1, 5)

    def gap(k: float) -> float:
        return c1 + 3.0 * c3 * variances(damping(k), k)[0] - k

    ks = np.linspace(0.05, 0.45, 81)
    gaps = np.array([gap(k) for k in ks])
    crossings = np.flatnonzero(np.sign(gaps[1:]) != np.sign(gaps[:-1]))
    assert len(crossings) == 1
    k = brentq(gap, ks[crossings[0]], ks[crossings[0] + 1], xtol=1e-14)
    assert el.stiffness == pytest.approx(k, rel=1e-4)
    assert el.damping == pytest.approx(damping(k), rel=1e-4)


# -- review 25 ---------------------------------------------------------------------------------


def test_an_empty_grid_is_refused_by_name() -> None:
    """Was an IndexError (grid[-1] of an empty array)."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    with pytest.raises(InvalidArgumentError, match="frequency has 0 values"):
        rm.waves.encountered(sea, 5.0, 150.0, frequency=[])


@pytest.mark.parametrize("kwargs", [{"points": 10**9}, {"frequency": [0.1, math.nan]},
                                    {"frequency": [0.5]}])  # fmt: skip
def test_a_bad_grid_is_refused_in_beam_seas_too(kwargs: dict[str, object]) -> None:
    """Beam seas (no shift) returned the spectrum before the grid or its size was checked."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    with pytest.raises(InvalidArgumentError, match=r"points|frequency"):
        rm.waves.encountered(sea, 5.0, 90.0, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize("speed", [1e-300, 1e-310, 1e-318, -1e-318])
def test_a_speed_too_small_to_shift_is_no_shift(speed: float) -> None:
    """A subnormal U·cos β/g made the fold g/(4U cos β) overflow, and every energy 0: 'no energy
    of the spectrum is met on this grid' for a grid of the package's own."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    met = rm.waves.encountered(sea, speed, 30.0)
    assert np.array_equal(met.frequency, sea.frequency)
    assert met.m0 == pytest.approx(float(np.trapezoid(sea.density, sea.frequency)), rel=1e-15)


def test_no_slope_across_the_ship_under_way_is_no_moment() -> None:
    """A heading 1e-300° off following seas: S_F underflows to 0; at rest that was a zero
    moment, under way a refusal naming a grid the caller never gave."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    for speed in (0.0, 5.0):
        met = rm.waves.oblique_sea(sea, SHIP, heading=1e-300, speed=speed)
        assert met.m0 == 0.0


def test_a_roll_spectrum_is_not_a_sea() -> None:
    """The ship's roll spectrum is in the frequency of encounter already: meeting it again was
    accepted."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    roll = rm.waves.linear_response(SHIP, rm.waves.beam_sea(sea, SHIP)).spectrum
    with pytest.raises(InvalidArgumentError, match="roll angle"):
        rm.waves.encountered(roll, 5.0, 150.0)


def test_a_heading_of_many_turns_is_its_remainder() -> None:
    """cos(radians(β)) of β = 360·2⁴⁰ + 30° kept 4e-4 of error, of 1e300° no angle at all;
    fmod(β, 360) is exact."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    turns = 360.0 * 2.0**40
    one = rm.waves.encountered(sea, 8.0, 30.0)
    many = rm.waves.encountered(sea, 8.0, turns + 30.0)
    np.testing.assert_allclose(many.frequency, one.frequency, rtol=1e-13)
    far = rm.waves.encounter_frequency(1.0, 8.0, 1e300)  # 1e300 = 0 (mod 360)
    assert far == pytest.approx(abs(1.0 - 8.0 / G), rel=1e-15)
    with pytest.raises(InvalidArgumentError, match="along the waves"):
        rm.waves.oblique_sea(sea, SHIP, heading=1e300, speed=5.0)  # sin(1e300°) = 0 exactly


def test_the_moment_check_does_not_see_a_grid_coarse_at_the_resonance() -> None:
    """The guide's caveat (review 25): 200 equally spaced ωe in bow seas keep m0, m1, m2 within
    1e-3, so no RangeWarning, yet the linear ship's roll rms is 7 % high (the resonance is met in
    the steep low-frequency flank, 0.069 rad/s a cell); the default grid is within 5e-5."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    across = rm.waves.oblique_sea(sea, SHIP, heading=150.0)
    a = doppler(8.0, 150.0)
    top = float(np.max(np.abs(sea.frequency - a * sea.frequency**2)))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RangeWarning)
        coarse = rm.waves.encountered(across, 8.0, 150.0, frequency=np.linspace(0.0, top, 200))
    reference = math.sqrt(wave_frequency_roll_variance(sea, 8.0, 150.0))
    off = rm.waves.linear_response(SHIP, coarse).roll_rms / reference - 1
    assert 0.05 < off < 0.10


def test_the_default_grid_of_a_large_spectrum_keeps_to_the_limit(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Twice the spectrum's points was taken past MAX_ENCOUNTER_POINTS (a spectrum of 6e6
    points met on 1.8e7, 1.9 GB): the limit, here lowered to 10 000, holds unless the
    spectrum's own grid is larger."""
    from rollmotion.waves import encounter

    monkeypatch.setattr(encounter, "MAX_ENCOUNTER_POINTS", 10_000)
    w = np.linspace(0.1, 4.0, 6000)
    sea = rm.waves.Spectrum(w, np.exp(-(((w - 0.7) / 0.2) ** 2)))
    met = rm.waves.encountered(sea, 8.0, 30.0)
    assert len(met.frequency) <= 10_000 + 2  # and e* and 0
    assert met.m0 == pytest.approx(float(np.trapezoid(sea.density, w)), rel=1e-12)
    w = np.linspace(0.1, 4.0, 12_001)  # larger than the limit: its own grid, not split
    sea = rm.waves.Spectrum(w, np.exp(-(((w - 0.7) / 0.2) ** 2)))
    assert len(rm.waves.encountered(sea, 8.0, 30.0).frequency) <= 12_001 + 2


def test_a_resonance_met_by_waves_beyond_the_grid_warns() -> None:
    """From abaft the beam ωn is met also by short waves (ω2, ω3 about 1/a): at 45° and 3 m/s in a
    Tp 10 s sea ω2 = 3.87 rad/s, just past the default grid's 3.77, and σx was 15 % low with no
    warning (review 25). The grid to 10·ωp reaches them: no warning, and σx within 1e-3 of the
    grid to 20·ωp; bow seas never meet ωn beyond the grid."""
    wp = 2 * math.pi / 10.0
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    with pytest.warns(RangeWarning, match=r"ωn = 0\.6325 rad/s\) is met by waves from 3\.7"):
        short = rm.waves.oblique_sea(sea, SHIP, heading=45.0, speed=3.0)
    rms = {}
    for top in (10, 20):
        wide = rm.waves.jonswap(hs=4.0, tp=10.0, frequency=np.linspace(0.3, top, 400 * top) * wp)
        with warnings.catch_warnings():
            warnings.simplefilter("error", RangeWarning)
            met = rm.waves.oblique_sea(wide, SHIP, heading=45.0, speed=3.0)
        rms[top] = rm.waves.linear_response(SHIP, met).roll_rms
    assert rms[10] == pytest.approx(rms[20], rel=1e-3)
    assert rm.waves.linear_response(SHIP, short).roll_rms / rms[20] < 0.9
    with warnings.catch_warnings():
        warnings.simplefilter("error", RangeWarning)
        rm.waves.oblique_sea(sea, SHIP, heading=150.0, speed=8.0)
