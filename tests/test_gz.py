"""GZ-table restoring: against scipy's PchipInterpolator on the odd extension (1e-12), its
potential against quadrature, a decay against DOP853 of the same equation (1e-7 at dt = 0.01),
the polynomial fit, the end of a run beyond the table, and every bad table."""

from __future__ import annotations

import math
import pickle
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import PchipInterpolator

import rollmotion as rm

DEGREES = np.array([0, 5, 10, 15, 20, 30, 40, 50, 60, 75, 90.0])
GZ = np.array([0, 0.09, 0.19, 0.30, 0.42, 0.63, 0.71, 0.62, 0.41, 0.05, -0.35])
OMEGA, GM = 0.5, 1.2


def scipy_moment(angle_rad: np.ndarray, gz: np.ndarray, omega: float, gm: float):
    """R = ωn²/GM · PCHIP of the odd extension, by scipy."""
    with np.errstate(all="ignore"):  # scipy divides by zero slopes before masking them
        pchip = PchipInterpolator(np.concatenate([-angle_rad[:0:-1], angle_rad]),
                                  np.concatenate([-gz[:0:-1], gz]))  # fmt: skip
    return pchip, omega**2 / gm


def ship() -> rm.GzRestoring:
    return rm.Restoring.from_gz(DEGREES, GZ, natural_frequency=OMEGA, gm=GM, units="deg")


def test_moment_and_stiffness_match_scipy() -> None:
    gz = ship()
    pchip, scale = scipy_moment(np.deg2rad(DEGREES), GZ, OMEGA, GM)
    x = np.linspace(-gz.max_angle, gz.max_angle, 20_001)
    top = np.max(np.abs(scale * pchip(x)))
    np.testing.assert_allclose(gz.moment(x), scale * pchip(x), rtol=0, atol=1e-12 * top)
    np.testing.assert_allclose(gz.stiffness(x), scale * pchip(x, 1), rtol=0, atol=1e-11 * top)
    np.testing.assert_allclose(gz.gz_at(x), pchip(x), rtol=0, atol=1e-12)
    assert gz.moment(np.array([[0.1, -0.1]])).shape == (1, 2)
    assert float(gz.moment(0.3)) == pytest.approx(scale * pchip(0.3), rel=1e-13)


@pytest.mark.filterwarnings("ignore:angle. the table's last angle:rollmotion.RangeWarning")
@settings(max_examples=40, deadline=None)
@given(
    steps=st.lists(st.floats(0.01, 0.3), min_size=2, max_size=40),
    values=st.lists(st.floats(-1.0, 1.0), min_size=40, max_size=40),
)
def test_property_any_table_matches_scipy(steps: list[float], values: list[float]) -> None:
    angle = np.concatenate([[0.0], np.cumsum(steps)])
    gz = np.concatenate([[0.0], np.asarray(values[: len(steps)])])
    if gz[1] == 0:
        gz[1] = 0.01
    try:
        restoring = rm.Restoring.from_gz(angle, gz, natural_frequency=0.7, gm=1.0)
    except rm.InvalidArgumentError as err:  # spacing beyond the bucket limit: said so
        assert "unevenly spaced" in str(err)
        return
    pchip, scale = scipy_moment(angle, gz, 0.7, 1.0)
    x = np.linspace(-angle[-1], angle[-1], 4001)
    top = max(1.0, float(np.max(np.abs(pchip(x)))))
    np.testing.assert_allclose(restoring.moment(x), scale * pchip(x), rtol=0,
                               atol=1e-12 * scale * top)  # fmt: skip


def test_potential_is_the_integral_of_the_moment() -> None:
    gz = ship()
    for x in (0.05, 0.4, 1.0, 1.3, gz.max_angle, -0.7):
        exact, _ = quad(lambda s: float(gz.moment(s)), 0.0, x, epsabs=1e-15, epsrel=1e-13,
                        points=[a for a in gz.angle if a < abs(x)], limit=200)  # fmt: skip
        assert float(gz.potential(x)) == pytest.approx(exact, rel=1e-12, abs=1e-15)
    assert np.isnan(gz.potential(gz.max_angle * 1.01))


def test_gm_and_the_vanishing_angle() -> None:
    default = rm.Restoring.from_gz(DEGREES, GZ, natural_frequency=OMEGA, units="deg")
    pchip, _ = scipy_moment(np.deg2rad(DEGREES), GZ, OMEGA, GM)
    assert default.gm == pytest.approx(float(pchip(0.0, 1)), rel=1e-14)
    # with GM the curve's own slope, R'(0) = ωn²: the model's natural frequency is ωn
    assert rm.RollModel(restoring=default).natural_frequency == pytest.approx(OMEGA, rel=1e-13)
    angle = default.angle_of_vanishing_stability
    assert angle is not None and 75 < math.degrees(angle) < 90
    assert abs(float(default.moment(angle))) < 1e-15
    assert rm.RollModel(restoring=default).angle_of_vanishing_stability == angle
    up = rm.Restoring.from_gz([0, 0.5, 1.0], [0, 0.2, 0.3], natural_frequency=1.0)
    assert up.angle_of_vanishing_stability is None
    assert up.max_angle == 1.0


def test_period_and_degrees() -> None:
    by_period = rm.Restoring.from_gz(DEGREES, GZ, natural_period=2 * math.pi / OMEGA, gm=GM,
                                     units="deg")  # fmt: skip
    assert by_period.natural_frequency == pytest.approx(OMEGA, rel=1e-15)
    radians = rm.Restoring.from_gz(np.deg2rad(DEGREES), GZ, natural_frequency=OMEGA, gm=GM)
    assert radians == ship()


def test_a_table_in_degrees_read_as_radians_warns() -> None:
    # the audit's table (item 2): 0..80 without units="deg" was a table to 80 rad, GM 0.018 m
    gz = [0, 0.18, 0.38, 0.55, 0.60, 0.50, 0.30, 0.05, -0.2]
    with pytest.warns(rm.RangeWarning, match=r"last angle 80 rad \(4584 deg\) is beyond π .* "
                      r"Pass units='deg'; GM from the slope at 0 is 0\.018.* m, in degrees it "
                      r"would be 1\.03.* m"):  # fmt: skip
        wrong = rm.Restoring.from_gz(np.arange(0, 81, 10.0), gz, natural_period=12.0)
    right = rm.Restoring.from_gz(np.arange(0, 81, 10.0), gz, natural_period=12.0, units="deg")
    assert right.gm == pytest.approx(math.degrees(wrong.gm), rel=1e-12)
    with pytest.warns(rm.RangeWarning, match=r"last angle 80 rad .* units='deg'$"):  # gm given
        rm.Restoring.from_gz(np.arange(0, 81, 10.0), gz, natural_period=12.0, gm=1.0)


def test_a_table_in_radians_passed_as_degrees_warns_as_the_reverse_does() -> None:
    """units="deg" took a table in radians (0..1.571, "90°" as 1.571°) and one past 180°
    without a word, where units="rad" warns of the reverse (review 23)."""
    gz = [0, 0.18, 0.38, 0.55, 0.60, 0.50, 0.30, 0.05, -0.2]
    with pytest.warns(rm.RangeWarning, match=r"last angle 1\.396 deg .* below π: is the table "
                      r"in radians\? Pass units='rad'"):  # fmt: skip
        rm.Restoring.from_gz(np.deg2rad(np.arange(0, 81, 10.0)), gz, natural_period=12.0,
                             units="deg")  # fmt: skip
    with pytest.warns(rm.RangeWarning, match=r"last angle 200 deg .* beyond 180 deg"):
        rm.Restoring.from_gz(np.linspace(0, 200, 9), gz, natural_period=12.0, units="deg")
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.RangeWarning)
        for last in (3.2, 90.0, 180.0, 181.7):  # degrees a GZ table can end at
            rm.Restoring.from_gz(np.linspace(0, last, 9), gz, natural_period=12.0, units="deg")


@pytest.mark.filterwarnings("error::rollmotion.RangeWarning")
@pytest.mark.parametrize("last", [math.pi / 2, math.pi, 3.1416, 1.01 * math.pi])
def test_a_table_in_radians_to_180_degrees_does_not_warn(last: float) -> None:
    angle = np.linspace(0.0, last, 13)
    table = rm.Restoring.from_gz(angle, 0.5 * np.sin(angle), natural_frequency=0.5)
    assert table.max_angle == last
    rm.Restoring.from_gz(np.linspace(0, 180, 13), 0.5 * np.sin(angle), natural_frequency=0.5,
                         units="deg")  # fmt: skip


def test_a_curve_with_no_range_of_stability_has_no_default_polynomial_range() -> None:
    # GZ < 0 at the first angle: vanishing angle 0.0 (the fit used to take the whole table)
    table = rm.Restoring.from_gz([0, 0.3, 0.6], [0, -0.1, 0.2], natural_frequency=0.5, gm=1.0)
    assert table.angle_of_vanishing_stability == 0.0
    with pytest.raises(rm.InvalidArgumentError, match=r"max_angle = None: .* vanishing stability, "
                       r"0 here \(GZ = -0\.1 m <= 0 at the first angle 0\.3 rad"):  # fmt: skip
        table.to_polynomial()
    assert table.to_polynomial(max_angle=0.6).max_angle == 0.6


def test_to_polynomial_fits_a_quintic_table() -> None:
    c1, c3, c5 = 0.36, -0.25, 0.02
    angle = np.linspace(0, 1.4, 141)
    gm = 1.5
    gz = gm / c1 * (c1 * angle + c3 * angle**3 + c5 * angle**5)
    table = rm.Restoring.from_gz(angle, gz, natural_frequency=math.sqrt(c1), gm=gm)
    fit = table.to_polynomial(max_angle=1.4)
    restoring, error, top = fit
    assert top == 1.4 and isinstance(restoring, rm.Restoring)
    assert (restoring.c1, restoring.c3, restoring.c5) == pytest.approx((c1, c3, c5), rel=1e-4)
    check = np.linspace(0, 1.4, 100_001)
    sampled = np.max(np.abs(table.moment(check) - restoring.moment(check)))
    assert sampled <= error <= sampled * (1 + 1e-6)
    assert error < 1e-5
    linear = table.to_polynomial(max_angle=0.1, terms=("c1",)).restoring
    assert linear.c3 == linear.c5 == 0 and linear.c1 == pytest.approx(c1, rel=1e-2)
    # default range: up to the angle of vanishing stability
    assert ship().to_polynomial().max_angle == ship().angle_of_vanishing_stability


def test_a_poor_polynomial_fit_warns_with_its_true_error() -> None:
    # review 23: c1 alone over the whole curve was off by 89 % of the largest moment, silently
    table = ship()
    x = np.linspace(0.0, table.angle_of_vanishing_stability, 200_001)
    peak = float(np.max(np.abs(table.moment(x))))
    with pytest.warns(rm.ConvergenceWarning, match=r"^to_polynomial: the fit of c1 over \[0, "
                      r"1\.343\] rad is off the GZ curve by up to 0\.1319 1/s², 89\.2% of its "
                      r"largest moment 0\.1479 1/s² \(tol = 0\.1\).*add terms"):  # fmt: skip
        line = table.to_polynomial(terms=("c1",))
    # the error it states is the sampled one (to 1e-6) and the ratio is against the true peak
    sampled = float(np.max(np.abs(table.moment(x) - line.restoring.moment(x))))
    assert sampled <= line.max_error <= sampled * (1 + 1e-6)
    assert line.max_error / peak == pytest.approx(0.8917, abs=1e-4)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        quintic = table.to_polynomial()  # 8.8 % of the peak: within tol = 0.1
        table.to_polynomial(terms=("c1",), tol=0.95)
    assert 0.087 < quintic.max_error / peak < 0.089


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"max_angle": 0.0}, "max_angle = 0.0: must be in (0, "),
        ({"max_angle": 3.0}, "max_angle = 3.0: must be in (0, "),
        ({"terms": ("c2",)}, "terms = ('c2',): must be distinct names"),
        ({"terms": ("c1", "c1")}, "terms = ('c1', 'c1')"),
        ({"terms": ()}, "terms = (): must be distinct"),
        ({"tol": -0.1}, "tol = -0.1: must be finite and >= 0"),
        ({"tol": math.nan}, "tol = nan: must be finite and >= 0"),
        ({"tol": True}, "tol = True: must be a real number, not a bool"),
    ],
)  # fmt: skip
def test_bad_polynomial_fits_are_refused(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(rm.InvalidArgumentError) as info:
        ship().to_polynomial(**kwargs)  # type: ignore[arg-type]
    assert str(info.value).startswith(message)


@pytest.mark.parametrize(
    ("angle", "gz", "kwargs", "message"),
    [
        ([0, 0.3], [0, 0.1], {}, "angle = 2 points: a GZ table needs at least 3"),
        ([0, 0.3, 0.6], [0, 0.1], {}, "gz = 2 values: must have one value per angle (3)"),
        ([0, math.nan, 0.6], [0, 0.1, 0.2], {}, "angle[1] = nan: must be finite"),
        ([0, 0.3, 0.6], [0, 0.1, math.inf], {}, "gz[2] = inf: must be finite"),
        ([0.1, 0.3, 0.6], [0, 0.1, 0.2], {}, "angle[0] = 0.1: the table must start at 0"),
        ([0, 0.3, 0.2], [0, 0.1, 0.2], {}, "angle[2] = 0.2: must be greater than angle[1]"),
        ([0, 0.3, 0.6], [0.01, 0.1, 0.2], {}, "gz[0] = 0.01: must be 0 (GZ vanishes upright)"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"gm": 0.0}, "gm = 0.0: must be finite and > 0 (m)"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"gm": -1.0}, "gm = -1.0: must be finite and > 0"),
        ([0, 0.3, 0.6], [0, -0.1, 0.2], {}, "gz = a curve of slope -0.333"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"units": "grad"}, "units = 'grad': must be 'rad'"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"natural_period": 10.0}, "natural_frequency and "),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"natural_frequency": None}, "natural_frequency and "),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"natural_frequency": None, "natural_period": -2.0},
         "natural_period = -2.0: must be finite and > 0 (s)"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"natural_frequency": math.nan},
         "natural_frequency = nan: must be finite and > 0 (rad/s)"),
        ([[0, 0.3, 0.6]], [0, 0.1, 0.2], {}, "angle: must be 1-dimensional"),
        ("abc", [0, 0.1, 0.2], {}, "angle = 'abc': must be an array of numbers"),
        ([0, 1e-5, 1.0], [0, 1e-6, 0.5], {}, "angle = a smallest interval of 1/"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"gm": 5e-324}, "gm = 5e-324: too small: ωn²/gm overflows"),
        ([0, 0.3, 0.6], [0, 0.1, 0.2], {"natural_frequency": 1e200},
         "natural_frequency = 1e+200: too large: ωn² overflows"),
        ([0, 0.3, 0.6], [0, 1e308, -1e308], {"gm": 1.0}, "gz = a curve scaled by"),
    ],
)  # fmt: skip
def test_bad_tables_are_refused_naming_the_fault(angle, gz, kwargs, message) -> None:
    args = {"natural_frequency": 0.5, **kwargs}
    with pytest.raises(rm.InvalidArgumentError) as info:
        rm.Restoring.from_gz(angle, gz, **args)
    assert str(info.value).startswith(message), str(info.value)


def test_frozen_hashable_picklable() -> None:
    gz = ship()
    again = pickle.loads(pickle.dumps(gz))
    assert again == gz and hash(again) == hash(gz)
    np.testing.assert_array_equal(again.moment([0.2, 0.9]), gz.moment([0.2, 0.9]))
    with pytest.raises(AttributeError):
        gz.gm = 2.0  # type: ignore[misc]
    assert "11 angles to 90 deg" in repr(gz)
    model = rm.RollModel(rm.Damping(0.05), gz)
    assert pickle.loads(pickle.dumps(model)) == model
    assert rm.RollModel.from_dict(model.to_dict()) == model
    with pytest.raises(rm.InvalidArgumentError, match="a GZ table has no flat coefficients"):
        model.coefficients()
    # its damping has flat names all the same; its restoring's refused, as is an unknown name
    changed = model.replace(d1=0.07, s2=0.01)
    assert changed.damping == rm.Damping(linear=0.07, square=0.01) and changed.restoring is gz
    with pytest.raises(rm.InvalidArgumentError, match="a GZ table has no flat coefficients"):
        model.replace(d1=0.07, c1=0.3)
    with pytest.raises(rm.InvalidArgumentError, match=r"d9 = 1\.0: not a coefficient name"):
        model.replace(d9=1.0)
    with pytest.raises(rm.InvalidArgumentError, match="d2 = nan: must be finite"):
        model.replace(d2=float("nan"))


def dop853_decay(model: rm.RollModel, x0: float, t: np.ndarray) -> np.ndarray:
    pchip, scale = scipy_moment(np.asarray(model.restoring.angle), np.asarray(model.restoring.gz),
                                model.restoring.natural_frequency, model.restoring.gm)  # fmt: skip
    d = model.damping

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [v, -(d.linear * v + d.quadratic * abs(v) * v) - scale * float(pchip(x))]

    knots = np.asarray(model.restoring.angle)
    del knots  # DOP853 controls its step at the kinks of R'' itself
    sol = solve_ivp(rhs, (0.0, t[-1]), [x0, 0.0], method="DOP853", t_eval=t, rtol=1e-12,
                    atol=1e-14)  # fmt: skip
    return sol.y[0]


def test_decay_matches_dop853() -> None:
    model = rm.RollModel(rm.Damping(linear=0.03, quadratic=0.05), ship())
    traj = rm.simulate(model, 1.0, 0.0, t_end=120.0, dt=0.01)
    reference = dop853_decay(model, 1.0, traj.t)
    assert np.max(np.abs(traj.x - reference)) < 1e-7
    np.testing.assert_allclose(traj.restoring, model.restoring.moment(traj.x), rtol=0, atol=1e-16)


def test_leaving_the_table_ends_the_run_out_of_range() -> None:
    model = rm.RollModel(restoring=ship())
    top = ship().max_angle
    traj = rm.simulate(model, 0.0, 2.0, t_end=60.0, dt=0.01)
    assert traj.status is rm.Status.OUT_OF_RANGE and 0 < traj.t_status < 60
    assert np.all(np.abs(traj.x) <= top) and np.all(np.isfinite(traj.a))
    # a capsize angle below the last angle wins
    capsized = rm.simulate(model, 0.0, 2.0, t_end=60.0, dt=0.01, capsize_angle=1.2)
    assert capsized.status is rm.Status.CAPSIZED and capsized.t_status < traj.t_status
    r = rm.sweep(model, [0.0, 0.0, top * 1.1], [0.0, 2.0, 0.0], t_end=60.0, dt=0.01)
    assert list(r.status) == [0, 3, 3] and r.out_of_range.tolist() == [False, True, True]
    assert r.x_end[1] == traj.x[-1] and "2 out of range" in repr(r)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (
            {"gm": 2.2250738585072014e-308, "natural_frequency": 1.0},
            "gm = 2.225.*e-308 m: the moment",
        ),
        ({"gm": 1.0, "natural_frequency": 1e200}, "natural_frequency = 1e"),
    ],
)
def test_a_moment_beyond_the_range_of_a_float_is_refused_by_name(kwargs, match):
    """The randomized hostile run's find: GM = 2.2e-308 m gave a table whose potential at the
    last angle was inf."""
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.Restoring.from_gz([0.0, 0.3, 0.6, 0.9], [0.0, 0.2, 0.3, 0.25], **kwargs)
    # a small but finite scale still works, with its exact potential
    tiny = rm.Restoring.from_gz([0.0, 0.3, 0.6, 0.9], [0.0, 0.2, 0.3, 0.25], gm=1e-300,
                                natural_frequency=1.0)  # fmt: skip
    assert math.isfinite(float(tiny.potential(tiny.max_angle)))
