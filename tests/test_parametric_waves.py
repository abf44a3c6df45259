"""GZ in longitudinal waves (R0, R1 from the crest and trough curves) and the encounter
frequency (deep water, heading 180° = head seas)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

import rollmotion as rm

G = 9.80665
ANGLE = np.arange(0, 71, 10.0)
CREST = np.array([0, 0.05, 0.12, 0.18, 0.2, 0.15, 0.05, -0.08])
TROUGH = np.array([0, 0.2, 0.42, 0.62, 0.72, 0.7, 0.58, 0.38])


def odd_pchip(angle: np.ndarray, gz: np.ndarray) -> PchipInterpolator:
    return PchipInterpolator(
        np.concatenate([-angle[:0:-1], angle]), np.concatenate([-gz[:0:-1], gz])
    )


def test_mean_and_swing_scaled_by_the_calm_water_pair() -> None:
    wn, gm = 2 * math.pi / 16.0, 1.2
    w = rm.Restoring.gz_in_waves(ANGLE, CREST, TROUGH, natural_frequency=wn, gm=gm, units="deg")
    x = np.radians(np.linspace(-69.0, 69.0, 277))
    rad = np.radians(ANGLE)
    mean = odd_pchip(rad, (CREST + TROUGH) / 2)(x) * wn**2 / gm
    swing = odd_pchip(rad, (CREST - TROUGH) / 2)(x) * wn**2 / gm
    np.testing.assert_allclose(w.restoring.moment(x), mean, rtol=0, atol=1e-12)
    np.testing.assert_allclose(w.variation.moment(x), swing, rtol=0, atol=1e-12)
    assert w.restoring.gm == gm and w.variation.gm == gm
    # R(x, t) at the table's angles: the crest's GZ at t = 0, the trough's half a period on
    # (between them the interpolants are those of the mean and the swing)
    model = rm.RollModel(rm.Damping(), w.restoring, parametric=w.parametric(0.5))
    np.testing.assert_allclose(model.restoring_moment(rad, 0.0), CREST * wn**2 / gm, atol=1e-12)
    np.testing.assert_allclose(model.restoring_moment(rad, math.pi / 0.5), TROUGH * wn**2 / gm,
                               atol=1e-12)  # fmt: skip


def test_default_gm_is_the_mean_curves_slope() -> None:
    w = rm.Restoring.gz_in_waves(ANGLE, CREST, TROUGH, natural_period=16.0, units="deg")
    assert w.restoring.stiffness(0.0) == pytest.approx((2 * math.pi / 16.0) ** 2, rel=1e-12)
    assert w.variation.gm == w.restoring.gm


def test_bad_curves_are_named() -> None:
    with pytest.raises(
        rm.InvalidArgumentError, match="trough has 3 values: must have one per angle"
    ):
        rm.Restoring.gz_in_waves(ANGLE, CREST, [0, 0.1, 0.2], natural_period=16.0, units="deg")
    with pytest.raises(rm.InvalidArgumentError, match=r"crest\[1\] = nan"):
        rm.Restoring.gz_in_waves(ANGLE, [0, math.nan, *CREST[2:]], TROUGH, natural_period=16.0,
                                 units="deg")  # fmt: skip
    with pytest.raises(rm.InvalidArgumentError, match="units"):
        rm.Restoring.gz_in_waves(ANGLE, CREST, TROUGH, natural_period=16.0, units="grad")


def test_bad_curves_name_the_arguments_of_gz_in_waves() -> None:
    # audit parametric-response 13: the messages named `gz`, which gz_in_waves does not take,
    # and a bad angle was reported as a length mismatch of crest
    zero_mean = [-v for v in CREST]
    with pytest.raises(rm.InvalidArgumentError, match=r"^\(crest \+ trough\)/2 = a curve of "
                       r"slope 0\.0 m/rad at 0: .* give gm"):  # fmt: skip
        rm.Restoring.gz_in_waves(ANGLE, CREST, zero_mean, natural_period=16.0, units="deg")
    with pytest.raises(rm.InvalidArgumentError, match=r"^angle = 'abc': must be"):
        rm.Restoring.gz_in_waves("abc", CREST, TROUGH, natural_period=16.0, units="deg")
    with pytest.raises(rm.InvalidArgumentError, match=r"^crest\[0\] = 0\.1: must be 0"):
        rm.Restoring.gz_in_waves(ANGLE, [0.1, *CREST[1:]], [-0.1, *TROUGH[1:]],
                                 natural_period=16.0, units="deg")  # fmt: skip
    with pytest.raises(rm.InvalidArgumentError, match=r"^trough\[0\] = -0\.1: must be 0"):
        rm.Restoring.gz_in_waves(ANGLE, CREST, [-0.1, *TROUGH[1:]], natural_period=16.0,
                                 units="deg")  # fmt: skip
    # the given gm still goes to both curves
    w = rm.Restoring.gz_in_waves(ANGLE, CREST, zero_mean, natural_period=16.0, gm=1.0,
                                 units="deg")  # fmt: skip
    assert w.restoring.gm == w.variation.gm == 1.0


def test_encounter_frequency_conventions() -> None:
    w, u = 0.6, 8.0
    head = rm.waves.encounter_frequency(w, u, 180.0)
    assert head == pytest.approx(w + w * w * u / G, rel=1e-15)
    assert rm.waves.encounter_frequency(w, u, 90.0) == pytest.approx(w, rel=1e-15)
    assert rm.waves.encounter_frequency(w, u, 0.0) == pytest.approx(w - w * w * u / G, rel=1e-15)
    # overtaking following waves: the absolute value, or the signed one on request
    fast = rm.waves.encounter_frequency(w, 30.0, 0.0, signed=True)
    assert fast < 0 and rm.waves.encounter_frequency(w, 30.0, 0.0) == pytest.approx(-fast)
    out = rm.waves.encounter_frequency(np.array([0.4, 0.6]), np.array([[0.0], [5.0]]), 180.0)
    assert out.shape == (2, 2) and out[0, 1] == 0.6


def test_encounter_frequency_bad_input() -> None:
    with pytest.raises(rm.InvalidArgumentError, match=r"wave_frequency = -0\.1: must be >= 0"):
        rm.waves.encounter_frequency(-0.1, 5.0, 180.0)
    with pytest.raises(rm.InvalidArgumentError, match="speed = nan: must be finite"):
        rm.waves.encounter_frequency(0.5, math.nan, 180.0)
    with pytest.raises(rm.InvalidArgumentError, match="do not broadcast"):
        rm.waves.encounter_frequency([0.4, 0.5, 0.6], [1.0, 2.0], 180.0)
    with pytest.raises(rm.InvalidArgumentError, match="gravity"):
        rm.waves.encounter_frequency(0.5, 1.0, 180.0, gravity=0.0)


def test_head_seas_with_wavelength_equal_to_length_reach_the_principal_resonance() -> None:
    # L = 200 m, λ = L; Tn = 20 s: ωe = 2·ω0 at one speed, found from the formula
    length, w0 = 200.0, 2 * math.pi / 20.0
    w = math.sqrt(2 * math.pi * G / length)
    speeds = np.linspace(0.0, 6.0, 7)
    ratio = rm.waves.encounter_frequency(w, speeds, 180.0) / w0
    assert np.all(np.diff(ratio) > 0) and ratio[0] == pytest.approx(w / w0)


def test_a_reversed_table_names_the_angle_first():
    # review: crest[0] was checked before angle, so a reversed table was told "crest[0] = 0.05"
    angle = np.arange(0, 61, 10.0)[::-1]  # deg, from 60 down to 0
    crest = [0.05, 0.08, 0.15, 0.18, 0.15, 0.08, 0.0]  # GZ (m) at those angles
    trough = [0.5, 0.7, 0.78, 0.7, 0.5, 0.25, 0.0]
    with pytest.raises(rm.InvalidArgumentError, match=r"angle\[0\] = 60.0: must be 0"):
        rm.Restoring.gz_in_waves(angle, crest, trough, natural_period=20.0, units="deg")
