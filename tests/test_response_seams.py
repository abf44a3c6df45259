"""Curves where a branch starts or ends right beside a fold, against periodic orbits of scipy's
DOP853 (rtol 1e-11) by shooting (``test_response_near_folds.shoot_orbit``) and against the
same curve over other ranges (independent review 21b: R2, R3, R4).

R2: x'' + 0.05·x' - 0.285552·|x'|·x' + 0.5·x'³ + x + 3·x³ = 0.00329802·cos(W·t) has an isola
(max |x| 0.20..0.28 rad, W 1.0454..1.0827 rad/s). Over 0.9..1.1900681377563718 rad/s its seed
lay 6.4e-6 above its left fold (1.0453997 rad/s); the isola was traced from there round to its
start and closed between the last point and the start without the fold, so the fold was
missing and ``at(1.0454)`` gave the lower response alone, silently.

R3: a range ending 1e-6..1e-4 below the jump-down fold of a hardening Duffing: the branch
followed down from the upper end rounded the fold just beyond the range in one step, came back
into the range on the upper branch and re-traced it to the lower end, and the saddle at the end
started a third branch over the lower one again: the jump-up fold listed twice, about twice the
points of the curve over 0.5..2.5 rad/s.
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest

import rollmotion as rm
from test_response_near_folds import (
    AMPLITUDE_RTOL,
    LINEAR,
    QUADRATIC,
    against_dop853,
    polynomial,
    shoot_orbit,
    written,
)

ISOLA = rm.RollModel(rm.Damping(linear=0.05, quadratic=-0.285552, cubic=0.5),
                     rm.Restoring(c1=1.0, c3=3.0),
                     forcing=rm.Harmonic(0.00329802, 1.0))  # fmt: skip
ISOLA_WRITTEN = polynomial(d1=0.05, d2=-0.285552, d3=0.5, c3=3.0, m=0.00329802)


def curve_of(model, band):
    """The curve at H = 15, every warning an error."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        return rm.frequency_response(model, band, harmonics=15)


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
    shot = against_dop853(ISOLA_WRITTEN, curve.at(1.0454), 1.0454, digits=7)
    assert [round(a, 6) for a, _ in shot] == [0.032786, 0.203737, 0.203772]
    assert [s for _, s in shot] == [True, False, True]


@pytest.mark.parametrize(
    "name, model, fold, below",
    [("linear", LINEAR, 1.5549256, 1e-5)]
    + [("quadratic", QUADRATIC, 1.5629194, d) for d in (1e-6, 1e-5, 1e-4)],
)
def test_a_range_ending_just_below_a_fold_is_not_traced_twice(name, model, fold, below):
    """Over 0.5..W_f·(1 - δ): two branches, the jump-up fold once (the jump-down fold lies
    beyond the range) at the frequency of the curve over 0.5..2.5 rad/s (to 1e-9), fewer points
    than that curve (71 and 78 against 80 and 85; before, 142 and 154-156 points, 3 branches, the
    jump-up fold twice), and at the end DOP853's three orbits, stable, unstable, stable. The
    amplitudes within 1e-5 (relative): 1e-6 below the fold the pair's max |x| moves as
    (W_f - W)^(1/2), 90 times the relative error of the fold's frequency (3e-8 at H = 15 with
    |v|·v damping)."""
    wide = curve_of(model, (0.5, 2.5))
    end = fold * (1.0 - below)
    curve = curve_of(model, (0.5, end))
    assert len(set(curve.branch.tolist())) == 2
    assert len(curve) < len(wide)
    assert [f.kind for f in curve.folds] == ["jump-up"]
    up = [f.frequency for f in wide.folds if f.kind == "jump-up"]
    assert curve.folds[0].frequency == pytest.approx(up[0], rel=1e-9)
    shot = against_dop853(written(name), curve.at(end), end, rtol=1e-5, digits=7)
    assert [s for _, s in shot] == [True, False, True]
    assert shot[0][0] < 0.11 and 1.96 < shot[1][0] < shot[2][0] < 1.99


C5 = rm.RollModel(rm.Damping(linear=0.03), rm.Restoring(c1=1.0, c3=-0.4, c5=0.1),
                  forcing=rm.Harmonic(0.05, 1.0))  # fmt: skip
C5_WRITTEN = polynomial(d1=0.03, c3=-0.4, c5=0.1, m=0.05)


@pytest.mark.parametrize("above", [1e-6, 1e-5, 1e-4])
def test_a_range_starting_just_above_a_jump_down_fold_has_the_upper_response(above):
    """x'' + 0.03·x' + x - 0.4·x³ + 0.1·x⁵ = 0.05·cos(W·t) from W_f·(1 + δ), W_f = 0.7849207
    rad/s its jump-down fold (max |x| 1.516 rad): at the start DOP853's three orbits, the lower
    (stable), the saddle and the upper (stable, 1.530951 rad at δ = 1e-4), amplitudes within
    1e-5 (relative; the pair's max |x| moves as (W - W_f)^(1/2) next to the fold). Before, the
    branch from the upper end, coming down the upper branch, passed the end of the curve from the
    lower end (the saddle at the start, 0.1 % off) and was taken to have met it, so the upper
    response at the start was missing, silently (review 21b R1, δ = 5.3e-5..3.8e-4)."""
    lo = 0.7849207 * (1.0 + above)
    curve = curve_of(C5, (lo, 1.6))
    shot = against_dop853(C5_WRITTEN, curve.at(lo), lo, rtol=1e-5, digits=7)
    assert [s for _, s in shot] == [True, False, True]
    assert shot[0][0] < 0.14 and 1.49 < shot[1][0] < shot[2][0] < 1.54
    if above == 1e-4:
        assert shot[2][0] == pytest.approx(1.530951, abs=1e-6)
    frequencies = sorted(f.frequency for f in curve.folds)
    assert all(b - a > 1e-6 for a, b in itertools.pairwise(frequencies))


SOFTENING = rm.RollModel(rm.Damping(linear=0.08), rm.Restoring(c1=1.0, c3=-1.0),
                         forcing=rm.Harmonic(0.03, 1.0))  # fmt: skip


AT_FOLDS = [(LINEAR, (0.5, 2.5)), (QUADRATIC, (0.5, 2.5)), (SOFTENING, (0.35, 1.2)),
            (ISOLA, (0.9, 1.19))]  # fmt: skip


@pytest.mark.parametrize(
    "model, band", AT_FOLDS, ids=["hardening", "quadratic", "softening", "isola"]
)
def test_at_a_fold_gives_the_fold_point_once(model, band):
    """R4: ``c.at(c.jump_up[0])`` gave one response too few (model B: 1, the lower response
    alone): Newton's method from the stored fold point, where ∂g/∂c is singular, landed on
    another response, and the segment ending there was skipped. At every fold the responses
    are those 1e-9 inside it with the pair that meets there as the fold point, once; 1e-9
    outside the pair is gone."""
    curve = curve_of(model, band)
    assert curve.folds
    for fold in curve.folds:
        w = fold.frequency
        here = curve.at(w)
        sides = sorted((curve.at(w * (1.0 + d)) for d in (-1e-9, 1e-9)), key=len)
        outside, inside = sides
        assert len(here) == len(inside) - 1 == len(outside) + 1, (w, len(here), len(inside))
        assert here.frequency == pytest.approx(w, rel=1e-15)
        at_fold = [i for i in range(len(here))
                   if here.amplitude[i] == pytest.approx(fold.amplitude, rel=1e-9)]  # fmt: skip
        assert len(at_fold) == 1, (w, here.amplitude, fold.amplitude)
        # the two inside responses nearest the fold point are the pair that meets there
        pair = sorted(inside.amplitude, key=lambda a: abs(a - fold.amplitude))[:2]
        assert pair == pytest.approx([fold.amplitude] * 2, rel=1e-3)
        rest = sorted(a for a in inside.amplitude if a not in pair)
        others = sorted(np.delete(here.amplitude, at_fold[0]))
        assert others == pytest.approx(rest, rel=1e-6), w
        assert others == pytest.approx(sorted(outside.amplitude), rel=1e-6), w


def test_the_responses_at_a_fold_beside_the_fold_point_against_dop853():
    """At the hardening Duffing's jump-down fold (1.5549256 rad/s) ``at`` gives the fold point
    and the lower response; the lower response is DOP853's orbit there (the fold point itself,
    where the period map's derivative has the multiplier 1, is not shot)."""
    curve = curve_of(LINEAR, (0.5, 2.5))
    (fold,) = [f for f in curve.folds if f.kind == "jump-down"]
    assert curve.jump_down[0] == fold.frequency
    here = curve.at(curve.jump_down[0])
    assert len(here) == 2
    assert max(here.amplitude) == pytest.approx(fold.amplitude, rel=1e-12)
    i = int(np.argmin(here.amplitude))
    x0, v0 = here.orbit(i, 0.0)
    amplitude, largest, drift = shoot_orbit(written("linear"), fold.frequency, float(x0),
                                            float(v0))  # fmt: skip
    assert drift < 1e-10
    assert here.amplitude[i] == pytest.approx(amplitude, rel=AMPLITUDE_RTOL)
    assert bool(here.stable[i]) == (largest < 1.0) and here.stable[i]
