"""Short-crested seas (rm.waves.short_crested_sea, rm.waves.cos_power_spreading).

The references are written here: DNV-RP-C205's normalisation and the moments of cos^n θ by
scipy quad, E[cos 2θ] = n/(n + 2) in closed form, and a linear ship's mean-square roll as a
double integral over wave frequency and direction (5-point Gauss–Legendre on the refined wave
grid, 2000 midpoint directions) of |H(|ωe(ω, θ)|)|²·S_F(ω)·sin²(β + θ)·D(θ).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import gamma

import rollmotion as rm
from rollmotion.errors import InvalidArgumentError, RangeWarning
from waves_reference import wave_grid_energy

G = 9.80665
K0, D1 = 0.4, 0.05
SHIP = rm.RollModel(rm.Damping(linear=D1), rm.Restoring(c1=K0))


def dnv(theta: float, n: float) -> float:
    """D(θ) of DNV-RP-C205 (3.5.8), θ in rad."""
    return gamma(1 + n / 2) / (math.sqrt(math.pi) * gamma(0.5 + n / 2)) * math.cos(theta) ** n


@pytest.mark.parametrize("n", [1.0, 2.0, 4.0, 10.0])
def test_the_spreading_is_dnvs(n: float) -> None:
    assert quad(dnv, -math.pi / 2, math.pi / 2, args=(n,))[0] == pytest.approx(1.0, abs=1e-12)
    theta, weight = rm.waves.cos_power_spreading(n)
    assert weight.sum() == pytest.approx(1.0, abs=1e-14)
    assert np.all(np.abs(theta) < 90.0) and np.all(weight > 0)
    variance = quad(lambda t: t * t * dnv(t, n), -math.pi / 2, math.pi / 2)[0]
    assert float(np.sum(weight * np.radians(theta) ** 2)) == pytest.approx(variance, rel=1e-6)


@pytest.mark.parametrize(("n", "heading"), [(2.0, 90.0), (2.0, 180.0), (6.0, 45.0)])
def test_at_rest_the_roll_is_the_long_crested_one_times_the_mean_slope(
    n: float, heading: float
) -> None:
    """U = 0: σx² scales by E[sin²(β + θ)] = (1 − cos 2β·n/(n + 2))/2."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    beam = rm.waves.linear_response(SHIP, rm.waves.beam_sea(sea, SHIP)).roll_rms
    short = rm.waves.short_crested_sea(sea, SHIP, heading=heading, spreading=n)
    factor = 0.5 * (1.0 - math.cos(math.radians(2 * heading)) * n / (n + 2))
    rms = rm.waves.linear_response(SHIP, short).roll_rms
    assert rms == pytest.approx(beam * math.sqrt(factor), rel=1e-5)
    assert short.m0 == pytest.approx(rm.waves.beam_sea(sea, SHIP).m0 * factor, rel=1e-12)


def double_integral(sea: rm.waves.Spectrum, speed: float, heading: float, n: float) -> float:
    w = sea.frequency
    s_f = rm.waves.beam_sea(sea, SHIP).density
    omega, energy = wave_grid_energy(w, s_f, 10)
    directions = 2000
    total = 0.0
    for theta in (np.arange(directions) + 0.5) / directions * math.pi - math.pi / 2:
        beta = math.radians(heading) + theta
        we = np.abs(omega - speed * math.cos(beta) / G * omega**2)
        h2 = 1.0 / ((K0 - we**2) ** 2 + (D1 * we) ** 2)
        total += dnv(theta, n) * math.pi / directions * math.sin(beta) ** 2 * np.sum(energy * h2)
    return math.sqrt(total)


@pytest.mark.parametrize(
    ("speed", "heading", "n", "rel"),
    [
        (5.0, 180.0, 2.0, 1e-4),  # head seas: the long-crested sea has no roll moment
        (5.0, 45.0, 2.0, 5e-4),
        (10.0, 0.0, 8.0, 5e-4),
        (10.0, 90.0, 2.0, 2e-3),  # the worst of 20 cases (1.0e-3; 2.5e-4 with 512 directions)
        (10.0, 135.0, 8.0, 5e-4),
    ],
)
def test_a_linear_ships_roll_is_the_double_integral(
    speed: float, heading: float, n: float, rel: float
) -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=8.0)
    with warnings.catch_warnings():
        # the grid must resolve the sea met; the short waves beyond it that meet the resonance
        # from the following directions (warned of) are left out of the reference too
        warnings.filterwarnings("error", message=".*too coarse", category=RangeWarning)
        warnings.filterwarnings("ignore", message=".*resonance", category=RangeWarning)
        short = rm.waves.short_crested_sea(sea, SHIP, heading=heading, speed=speed, spreading=n)
    rms = rm.waves.linear_response(SHIP, short).roll_rms
    assert rms == pytest.approx(double_integral(sea, speed, heading, n), rel=rel)


def test_spreading_smooths_the_fold() -> None:
    """Long-crested at 45° and 6 m/s the density met is infinite at e* = g/(4·U·cos β); spread
    (n = 2) its largest value is finite and within 20 times the beam sea's peak."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    beam = rm.waves.beam_sea(sea, SHIP)
    long = rm.waves.oblique_sea(sea, SHIP, heading=45.0, speed=6.0)
    short = rm.waves.short_crested_sea(sea, SHIP, heading=45.0, speed=6.0)
    assert long.density.max() > 100 * beam.density.max()
    assert short.density.max() < 20 * beam.density.max()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"spreading": 0.0}, "spreading = 0"),
        ({"spreading": math.nan}, "spreading = nan"),
        ({"directions": 0}, "directions = 0"),
        ({"directions": 10**7}, "directions = 10000000"),
        ({"heading": math.inf}, "heading = inf"),
        ({"speed": math.nan}, "speed = nan"),
        ({"effective_slope": -1.0}, "effective_slope = -1"),
        ({"gravity": 0.0}, "gravity = 0"),
    ],
)
def test_bad_arguments_are_named(kwargs: dict[str, object], match: str) -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    args = {"heading": 150.0, "speed": 5.0, **kwargs}
    with pytest.raises(InvalidArgumentError, match=match):
        rm.waves.short_crested_sea(sea, SHIP, **args)  # type: ignore[arg-type]


def test_the_guides_example() -> None:
    """docs/guide/waves.rst: the short-crested roll rms at 6 m/s."""
    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.02), rm.Restoring(c1=0.4, c3=-0.3))
    sea = rm.waves.jonswap(hs=4.0, tp=10.0, gamma=3.3)
    rms = [
        rm.waves.linear_response(
            ship,
            rm.waves.short_crested_sea(sea, ship, heading=b, speed=6.0, effective_slope=0.8),
        ).roll_rms
        for b in (150.0, 90.0, 60.0, 30.0, 180.0)
    ]
    np.testing.assert_allclose(rms, [0.076, 0.192, 0.202, 0.169, 0.042], atol=5e-4)


def test_a_sweep_in_the_short_crested_sea_rolls_as_the_spectrum_says() -> None:
    """Head seas at 6 m/s, cos² spreading: σx of 40 trajectories of 3000 s within 2 % of the
    linear response to the spectrum met (seeds 5, 6, 7 gave −0.35, −0.12, −0.42 %)."""
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    met = rm.waves.short_crested_sea(sea, SHIP, heading=180.0, speed=6.0, spreading=2.0)
    expect = rm.waves.linear_response(SHIP, met).roll_rms
    result = rm.sweep(SHIP, np.zeros(40), 0.0, t_end=3000.0, dt=0.1,
                      sea=rm.waves.Seaway(met, seed=5, warmup=200.0))  # fmt: skip
    measured = math.sqrt(float(np.mean(np.asarray(result.roll_rms) ** 2)))
    assert measured == pytest.approx(expect, rel=0.02)


def test_a_calm_sea_is_no_moment_and_a_speed_beyond_a_float_is_refused() -> None:
    sea = rm.waves.jonswap(hs=4.0, tp=10.0)
    calm = rm.waves.Spectrum(sea.frequency, np.zeros(len(sea)))
    for call in (rm.waves.short_crested_sea, rm.waves.oblique_sea):
        assert call(calm, SHIP, heading=150.0, speed=5.0).m0 == 0.0  # as at rest (review 25)
    with pytest.raises(InvalidArgumentError, match="speed = 1e"):
        rm.waves.short_crested_sea(sea, SHIP, heading=150.0, speed=1e300)


def test_the_resonance_met_beyond_the_grid_warns_as_in_a_long_crested_sea() -> None:
    """Stern-quartering at 3 m/s: short waves past the grid's 6·ωp meet ωn (review 25's check,
    summed over directions). The wave-slope moment spectrum falls only as 1/ω, and directions
    near the beam meet ωn at ω ≈ g/(U·cos(β + θ)), however far: a wider grid holds less of it
    beyond (5.4 % of the density met at 6·ωp, less at 12·ωp), never none."""
    import re

    wp = 2 * math.pi / 10.0
    fractions = []
    for top in (6.0, 12.0):
        sea = rm.waves.jonswap(hs=4.0, tp=10.0, frequency=np.linspace(0.3 * wp, top * wp, 4000))
        with pytest.warns(RangeWarning, match="short_crested_sea: the ship's resonance") as got:
            rm.waves.short_crested_sea(sea, SHIP, heading=45.0, speed=3.0, directions=64)
        message = next(str(w.message) for w in got if "resonance" in str(w.message))
        fractions.append(float(re.search(r"tail holds ([0-9.e-]+)", message).group(1)))
    assert fractions[1] < fractions[0]
