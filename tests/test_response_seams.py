"""Curves where a branch starts or ends right beside a fold, against periodic orbits of scipy's
DOP853 (rtol 1e-11) by shooting (``test_response_near_folds.shoot_orbit``) and against the
same curve over other ranges (independent review 21b: R2, R3, R4).

R2: x'' + 0.05·x' - 0.285552·|x'|·x' + 0.5·x'³ + x + 3·x³ = 0.00329802·cos(W·t) has an isola
(max |x| 0.20..0.28 rad, W 1.0454..1.0827 rad/s). Over 0.9..1.1900681377563718 rad/s its seed
lay 6.4e-6 above its left fold (1.0453997 rad/s); the isola was traced from there round to its
start and closed between the last point and the start without the fold, so the fold was
missing and ``at(1.0454)`` gave the lower response alone, silently.
"""

from __future__ import annotations

import warnings

import pytest

import rollmotion as rm
from test_response_near_folds import AMPLITUDE_RTOL, polynomial, shoot_orbit

ISOLA = rm.RollModel(rm.Damping(linear=0.05, quadratic=-0.285552, cubic=0.5),
                     rm.Restoring(c1=1.0, c3=3.0),
                     forcing=rm.Harmonic(0.00329802, 1.0))  # fmt: skip
ISOLA_WRITTEN = polynomial(d1=0.05, d2=-0.285552, d3=0.5, c3=3.0, m=0.00329802)


def curve_of(model, band):
    """The curve at H = 15, every warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return rm.frequency_response(model, band, harmonics=15)


def against_dop853(written, here, w):
    """Each response at w shot from its own state at t = 0 onto a DOP853 orbit: max |x| within
    ``AMPLITUDE_RTOL``, the stability DOP853's, the orbits distinct. Returns (max |x|, stable)
    sorted by max |x|."""
    shot = []
    for i in range(len(here)):
        x0, v0 = here.orbit(i, 0.0)
        amplitude, largest, drift = shoot_orbit(written, w, float(x0), float(v0))
        assert drift < 1e-10, (w, i, drift)
        assert here.amplitude[i] == pytest.approx(amplitude, rel=AMPLITUDE_RTOL), (w, i)
        assert bool(here.stable[i]) == (largest < 1.0), (w, i, largest)
        shot.append((amplitude, largest < 1.0))
    assert len({round(a, 7) for a, _ in shot}) == len(shot), shot
    return sorted(shot)


def test_an_isola_seeded_beside_its_fold_keeps_the_fold():
    """Over 0.9..1.1900681377563718 rad/s the isola's left fold (1.0453997 rad/s, max |x|
    0.2038 rad) is one of the curve's folds, at the frequency the range 0.9..1.19 gives (to
    1e-9), and ``at(1.0454)`` has DOP853's three orbits: 0.032786 (stable), 0.203737 (unstable)
    and 0.203772 rad (stable); before, 3 folds and the lower response alone."""
    curve = curve_of(ISOLA, (0.9, 1.1900681377563718))
    other = curve_of(ISOLA, (0.9, 1.19))
    assert len(curve.folds) == len(other.folds) == 4
    for mine, theirs in zip(sorted(curve.folds), sorted(other.folds)):
        assert mine.frequency == pytest.approx(theirs.frequency, rel=1e-9)
        assert mine.kind == theirs.kind
    left = min((f for f in curve.folds if f.amplitude > 0.2), key=lambda f: f.frequency)
    assert left.frequency == pytest.approx(1.0453997, abs=1e-7)
    assert left.amplitude == pytest.approx(0.2038, abs=1e-4)
    assert abs(left.multiplier - 1.0) < 1e-3
    shot = against_dop853(ISOLA_WRITTEN, curve.at(1.0454), 1.0454)
    assert [round(a, 6) for a, _ in shot] == [0.032786, 0.203737, 0.203772]
    assert [s for _, s in shot] == [True, False, True]
