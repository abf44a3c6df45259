"""rm.backbone: the free undamped oscillation's frequency against the exact elliptic period."""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pytest
from scipy.special import ellipk

import rollmotion as rm


def duffing(eps: float) -> rm.RollModel:
    return rm.RollModel(restoring=rm.Restoring(c1=1.0, c3=eps))


def exact_period(eps: float, amplitude: np.ndarray) -> np.ndarray:
    """x'' + x + eps·x³ = 0 from x(0) = A, x'(0) = 0: T = 4K(m)/√(1 + εA²), m = εA²/(2(1 + εA²))
    (m < 0 for a softening spring, where scipy's ellipk is still exact)."""
    stiff = 1.0 + eps * amplitude**2
    return 4.0 * ellipk(eps * amplitude**2 / (2.0 * stiff)) / np.sqrt(stiff)


@pytest.mark.parametrize("eps", [0.5, -0.5])
def test_backbone_matches_the_elliptic_period_to_1e8(eps):
    amplitude = np.array([0.05, 0.2, 0.5, 0.8, 1.0, 1.2, 1.3])  # softening: x_v = 1.414
    curve = rm.backbone(duffing(eps), amplitude, harmonics=15)
    error = np.abs(curve.period / exact_period(eps, amplitude) - 1.0)
    assert error.max() < 1e-8, error
    np.testing.assert_allclose(curve.frequency, 2 * np.pi / curve.period, rtol=1e-15)
    np.testing.assert_allclose(curve.coefficients[:, 1::2].sum(axis=1), amplitude, rtol=1e-13)
    np.testing.assert_array_equal(curve.coefficients[:, 2::2], 0.0)  # even about x(0) = A


@pytest.mark.parametrize("eps", [0.5, -0.5])
def test_backbone_error_falls_geometrically_with_the_harmonics(eps):
    """The harmonics of an elliptic function fall like the powers of its nome q, so each two
    more harmonics divide the error by about 1/q² (q ≈ m/16): here by at least 15 per step,
    down to rounding (measured: 1.6e-3, 3.5e-5, 4.1e-7, 4.6e-9, 5.2e-11 ... at ε = 0.5)."""
    amplitude = np.array([1.0])
    errors = []
    for harmonics in (1, 3, 5, 7, 9, 11):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rm.ConvergenceWarning)  # the low H are meant to fail
            curve = rm.backbone(duffing(eps), amplitude, harmonics=harmonics)
        errors.append(float(abs(curve.period[0] / exact_period(eps, amplitude)[0] - 1)))
    for coarse, fine in itertools.pairwise(errors):
        if coarse > 1e-13:
            assert fine < coarse / 15.0, errors
    assert errors[0] > 1e-4 and errors[-1] < 1e-9, errors


def test_backbone_starts_at_the_natural_frequency():
    curve = rm.backbone(rm.RollModel(restoring=rm.Restoring(c1=0.3948, c3=-0.2)), [1e-4, 1e-3])
    np.testing.assert_allclose(curve.frequency, np.sqrt(0.3948), rtol=1e-6)
    # the first correction: ω ≈ ω0·(1 + 3·c3·A²/(8·c1))
    expected = np.sqrt(0.3948) * (1 + 3 * -0.2 * 1e-6 / (8 * 0.3948))
    assert abs(curve.frequency[1] / expected - 1) < 1e-11


def test_backbone_keeps_the_order_given_and_ignores_damping_and_forcing():
    damped = rm.RollModel(rm.Damping(linear=0.3, quadratic=0.2), rm.Restoring(c1=1.0, c3=0.5),
                          rm.Harmonic(1.0, 2.0))  # fmt: skip
    a = np.array([0.9, 0.1, 0.5])
    np.testing.assert_allclose(rm.backbone(damped, a).period, exact_period(0.5, a), rtol=1e-6)


def test_no_oscillation_beyond_the_angle_of_vanishing_stability():
    softening = rm.RollModel(restoring=rm.Restoring(c1=1.0, c3=-1.0))  # x_v = 1
    with pytest.warns(rm.ConvergenceWarning, match="amplitude 1.2 rad"):
        curve = rm.backbone(softening, [0.5, 1.2])
    assert np.isfinite(curve.frequency[0]) and np.isnan(curve.frequency[1])
    with pytest.raises(rm.ConvergenceError):
        rm.backbone(softening, [0.5, 1.2], strict=True)


def test_truncation_estimate_warns_when_too_few_harmonics():
    with pytest.warns(rm.ConvergenceWarning, match="raise harmonics"):
        rm.backbone(duffing(-0.5), [1.3], harmonics=3)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"amplitudes": [0.1, -0.2]}, "amplitudes = -0.2"),
        ({"amplitudes": [0.1, np.nan]}, r"amplitudes\[1\] = nan"),
        ({"amplitudes": [0.1], "harmonics": 0}, "harmonics = 0"),
        ({"amplitudes": [0.1], "harmonics": 2.5}, "harmonics = 2.5"),
        # refused at once: 5000 harmonics ran for minutes, 10⁶ amplitudes for a quarter hour
        ({"amplitudes": [0.1], "harmonics": 5001}, "harmonics = 5001: must be <= 200"),
        ({"amplitudes": np.full(100_001, 0.1)}, "amplitudes: 100001 values"),
        # x³ overflows: said as such (it leaked numpy's RuntimeWarnings and blamed the spacing)
        ({"amplitudes": [0.1, 1e300]}, "amplitudes = 1e[+]300: the restoring moment"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.backbone(duffing(0.1), **kwargs)


def test_a_model_without_stiffness_is_refused():
    with pytest.raises(rm.InvalidArgumentError, match=r"R'\(0\) = -1.0"):
        rm.backbone(rm.RollModel(restoring=rm.Restoring(c1=-1.0, c3=1.0)), [0.5])
    with pytest.raises(rm.InvalidArgumentError, match="model = 3"):
        rm.backbone(3, [0.5])  # type: ignore[arg-type]


def test_tables(tmp_path):
    curve = rm.backbone(duffing(0.5), [0.2, 0.4])
    frame = curve.to_pandas()
    assert list(frame.columns) == ["amplitude", "frequency", "period", "truncation"]
    curve.to_csv(tmp_path / "b.csv")
    data = np.genfromtxt(tmp_path / "b.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["frequency"], curve.frequency)
