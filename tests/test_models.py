"""The model family: validation, moments, angle of vanishing stability."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import rollmotion as rm

finite = st.floats(-1e3, 1e3, allow_nan=False)


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda v: rm.Damping(linear=v), "damping.linear"),
        (lambda v: rm.Damping(quadratic=v), "damping.quadratic"),
        (lambda v: rm.Damping(cubic=v), "damping.cubic"),
        (lambda v: rm.Damping(square=v), "damping.square"),
        (lambda v: rm.Restoring(c1=v), "restoring.c1"),
        (lambda v: rm.Restoring(c1=1.0, c3=v), "restoring.c3"),
        (lambda v: rm.Restoring(c1=1.0, c5=v), "restoring.c5"),
        (lambda v: rm.Harmonic(amplitude=v, frequency=1.0), "forcing.amplitude"),
        (lambda v: rm.Harmonic(amplitude=1.0, frequency=v), "forcing.frequency"),
        (lambda v: rm.Harmonic(1.0, 1.0, phase=v), "forcing.phase"),
    ],
)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_coefficient_names_field_and_value(build, field, bad):
    with pytest.raises(ValueError, match=rf"^{field.replace('.', '[.]')} = -?(nan|inf)"):
        build(bad)


def test_errors_belong_to_the_package_tree():
    with pytest.raises(rm.InvalidArgumentError) as info:
        rm.Damping(linear="abc")  # type: ignore[arg-type]
    assert isinstance(info.value, rm.RollMotionError)
    assert "damping.linear = 'abc'" in str(info.value)


def test_negative_frequency_refused():
    with pytest.raises(ValueError, match=r"forcing\.frequency = -1\.0"):
        rm.Harmonic(1.0, -1.0)


def test_wrong_component_types_refused():
    with pytest.raises(ValueError, match="damping = "):
        rm.RollModel(damping=0.1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="forcing = "):
        rm.RollModel(forcing=(1.0, 2.0))  # type: ignore[arg-type]


def test_models_are_frozen_and_hashable():
    model = rm.paper.example1().model
    with pytest.raises(AttributeError):
        model.damping = rm.Damping()  # type: ignore[misc]
    assert hash(model) == hash(rm.paper.example1().model)


@given(d1=finite, d2=finite, d3=finite, s2=finite, v=st.floats(-10, 10))
def test_damping_moment_is_the_sum_of_its_terms(d1, d2, d3, s2, v):
    d = rm.Damping(d1, d2, d3, s2)
    expected = d1 * v + d2 * abs(v) * v + d3 * v**3 + s2 * v**2
    assert d.moment(v) == pytest.approx(expected, rel=1e-12, abs=1e-9)


@given(c1=finite, c3=finite, c5=finite, x=st.floats(-3, 3))
def test_restoring_moment_is_odd(c1, c3, c5, x):
    r = rm.Restoring(c1, c3, c5)
    assert r.moment(-x) == -r.moment(x)
    assert r.moment(x) == pytest.approx(c1 * x + c3 * x**3 + c5 * x**5, rel=1e-12, abs=1e-9)


def test_acceleration_balances_the_moments():
    model = rm.RollModel(rm.Damping(0.1, 0.2), rm.Restoring(1.0, -0.5), rm.Harmonic(0.3, 0.8, 0.1))
    t, x, v = np.array([0.0, 1.5]), np.array([0.2, -0.4]), np.array([0.5, 0.1])
    expected = 0.3 * np.cos(0.8 * t + 0.1) - (0.1 * v + 0.2 * np.abs(v) * v) - (x - 0.5 * x**3)
    np.testing.assert_allclose(model.acceleration(t, x, v), expected, rtol=1e-14)


@pytest.mark.parametrize(
    ("restoring", "angle"),
    [
        (rm.Restoring(1.0, -1.0), 1.0),
        (rm.Restoring(0.3948, -0.2), math.sqrt(0.3948 / 0.2)),
        (rm.Restoring(4.0, -5.0, 1.0), 1.0),  # c1 + c3·y + c5·y² = (1 - y)(4 - y)
        (rm.Restoring(1.0, 0.5), None),  # hardening: stable everywhere
        (rm.Restoring(1.0, 1.0, -1.0), math.sqrt((1 + math.sqrt(5)) / 2)),
        (rm.Restoring(-1.0), 0.0),
    ],
)
def test_angle_of_vanishing_stability(restoring, angle):
    got = rm.RollModel(restoring=restoring).angle_of_vanishing_stability
    if angle is None:
        assert got is None
    else:
        assert got == pytest.approx(angle, rel=1e-14)
        if angle > 0:
            assert abs(restoring.moment(angle)) < 1e-12


@given(c1=st.floats(0.01, 10), c3=st.floats(-10, 10), c5=st.floats(-10, 10))
def test_restoring_is_positive_below_the_vanishing_angle(c1, c3, c5):
    r = rm.Restoring(c1, c3, c5)
    angle = rm.RollModel(restoring=r).angle_of_vanishing_stability
    top = 10.0 if angle is None else min(angle, 10.0)
    x = np.linspace(top * 1e-3, top * (1 - 1e-6), 200)
    assert np.all(r.moment(x) > 0)


def test_flat_coefficients_round_trip():
    model = rm.RollModel(rm.Damping(0.1, 0.2, 0.3, 0.4), rm.Restoring(1, 2, 3),
                         rm.Harmonic(5, 6, 7))  # fmt: skip
    assert rm.RollModel.from_coefficients(**model.coefficients()) == model
    assert model.replace(d2=9.0).damping.quadratic == 9.0
    with pytest.raises(ValueError, match="d7 = 1"):
        rm.RollModel.from_coefficients(d7=1)


UNFORCED = rm.RollModel(rm.Damping(0.05), rm.Restoring(1.0, -0.5))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"phase": math.inf}, r"^phase = inf: must be finite"),
        ({"phase": ""}, r"^phase = '': must be a real number, not a string"),
        ({"d2": math.nan}, r"^d2 = nan: must be finite"),
        ({"c3": 10**400}, r"^c3 = 1\.000000e\+400 \(an integer of 401 digits\): beyond"),
        ({"c1": "1.0"}, r"^c1 = '1\.0': must be a real number, not a string"),
        ({"d1": True}, r"^d1 = True: must be a real number, not a bool"),
        (
            {"phase": 0.3},
            r"^phase = 0\.3: the model has no forcing to change; add one with "
            r"model\.replace\(amplitude=\.\.\., frequency=\.\.\.",
        ),
        ({"amplitude": 0.1}, r"^amplitude = 0\.1: the model has no forcing"),
        ({"frequency": 0.8, "phase": 1.0}, r"^frequency = 0\.8: the model has no forcing"),
    ],
)
def test_replace_validates_every_field_and_refuses_a_forcing_field_without_forcing(change, message):
    # replace(phase=inf) and replace(phase='') on an unforced model used to return the model
    # unchanged, the value dropped
    with pytest.raises(rm.InvalidArgumentError, match=message):
        UNFORCED.replace(**change)


def test_replace_adds_a_forcing_given_amplitude_and_frequency_and_changes_one():
    forced = UNFORCED.replace(amplitude=0.1, frequency=0.8)
    assert forced.forcing == rm.Harmonic(0.1, 0.8, 0.0)
    assert forced.replace(phase=0.5).forcing == rm.Harmonic(0.1, 0.8, 0.5)
    with pytest.raises(rm.InvalidArgumentError, match=r"^phase = inf: must be finite"):
        forced.replace(phase=math.inf)


def test_from_coefficients_refuses_an_incomplete_forcing():
    with pytest.raises(rm.InvalidArgumentError, match="frequency missing"):
        rm.RollModel.from_coefficients(c1=1.0, amplitude=0.1)  # not a silent heeling moment
    with pytest.raises(rm.InvalidArgumentError, match="amplitude and frequency missing"):
        rm.RollModel.from_coefficients(c1=1.0, phase=0.3)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            lambda d: d["damping"].update(lnear=0.1),
            r"description\['damping'\]: unknown key 'lnear'",
        ),
        (lambda d: d.update(forcings=None), r"description: unknown key 'forcings'"),
        (lambda d: d.pop("restoring"), r"description: the key 'restoring' is missing"),
        (
            lambda d: d["restoring"].pop("c1"),
            r"description\['restoring'\]: the key 'c1' is missing",
        ),
        (lambda d: d["restoring"].update(kind="table"), r"\['kind'\] = 'table': 'polynomial' or"),
        (lambda d: d["forcing"].pop("phase"), r"description\['forcing'\]: the key 'phase'"),
        (lambda d: d.update(damping=[0.1]), r"description\['damping'\] = \[0.1\]: must be a dict"),
        (lambda d: d["parametric"].update(restoring={"c1": 1.0, "c7": 2.0}), r"unknown key 'c7'"),
    ],
)
def test_from_dict_names_a_misspelt_missing_or_unknown_key(change, message):
    """RollModel.from_dict raised a bare TypeError for a misspelt damping key and KeyError
    for a missing part (review 23); every fault is now an InvalidArgumentError naming it."""
    model = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, -1.0), rm.Harmonic(0.1, 0.8),
                         parametric=rm.Parametric(0.2, 1.9))  # fmt: skip
    d = model.to_dict()
    assert rm.RollModel.from_dict(d) == model
    change(d)
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.RollModel.from_dict(d)
