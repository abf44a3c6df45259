"""The error estimate of HPM series against the true error (scipy DOP853 at rtol 1e-13): within
a factor 2 on converging and diverging series alike, no warning where the series converges (the
paper's examples and tables), a ConvergenceWarning (or, strict, a ConvergenceError) on every
series of issue 8 that diverges, errors carried sensibly through the stages."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

import rollmotion as rm
from rollmotion.errors import ConvergenceError, ConvergenceWarning, InvalidArgumentError

Array = NDArray[np.float64]

#: The estimate is within this factor of the true error (measured: 0.79 to 1.03 where finite).
FACTOR = 2.0


def _dop853(model: rm.RollModel, x0: float, v0: float, t: Array) -> Array:
    """x(t) of the model by DOP853 at rtol 1e-13 (NaN after a blow-up)."""
    c = model.coefficients()
    d1, d2, d3, s2 = c["d1"], c["d2"], c["d3"], c["s2"]
    c1, c3, c5 = c["c1"], c["c3"], c["c5"]
    f = model.forcing

    def rhs(time: float, y: Array) -> list[float]:
        x, v = float(y[0]), float(y[1])
        force = 0.0 if f is None else f.amplitude * math.cos(f.frequency * time + f.phase)
        damping = d1 * v + d2 * abs(v) * v + d3 * v**3 + s2 * v * v
        return [v, force - damping - c1 * x - c3 * x**3 - c5 * x**5]

    sol = solve_ivp(rhs, (0.0, float(t[-1])), [x0, v0], method="DOP853", rtol=1e-13,
                    atol=1e-15, t_eval=t)  # fmt: skip
    out = np.full(t.shape, np.nan)
    out[: sol.y.shape[1]] = sol.y[0]
    return out


def _model(d1: float = 0.0, c1: float = 1.0, **terms: float) -> rm.RollModel:
    return rm.RollModel.from_coefficients(d1=d1, c1=c1, **terms)


Case = tuple[Callable[[], rm.RollModel], float, float, int, float | None, float]

# name: (model, x0, v0, order, stage, t_end)
CONVERGING: dict[str, Case] = {
    "example1 order 5": (lambda: rm.paper.example1().model, 1.0, 0.0, 5, None, 100.0),
    "example1 order 3, h = 2.5 s": (lambda: rm.paper.example1().model, 1.0, 0.0, 3, 2.5, 100.0),
    "example1 physical order 4, h = 2.5 s": (
        lambda: rm.paper.example1("physical").model, 1.0, 0.0, 4, 2.5, 100.0),
    "example2 order 5": (lambda: rm.paper.example2().model, 0.25, 0.0, 5, None, 10.0),
    "example2 order 4, h = 0.25 s": (lambda: rm.paper.example2().model, 0.25, 0.0, 4, 0.25, 10.0),
    "example2 order 5, h = 0.25 s": (lambda: rm.paper.example2().model, 0.25, 0.0, 5, 0.25, 10.0),
    "example2 physical order 4, h = 0.25 s": (
        lambda: rm.paper.example2("physical").model, 0.25, 0.0, 4, 0.25, 10.0),
    "example2 physical order 5, h = 0.25 s": (
        lambda: rm.paper.example2("physical").model, 0.25, 0.0, 5, 0.25, 10.0),
    "resonant": (lambda: _model(0.0, 1.0, c3=0.05, amplitude=0.02, frequency=1.0), 0.1, 0.0, 3,
                 None, 20.0),
    "overdamped": (lambda: _model(3.0, 1.0, c3=0.1, d3=0.2), 0.3, -0.1, 3, None, 15.0),
    "critical": (lambda: _model(2.0, 1.0, s2=0.1, c3=-0.1, c5=0.02), 0.3, 0.2, 3, None, 15.0),
    "negative damping, h = 0.5 s": (lambda: _model(-0.05, 1.0, c3=-0.5), 0.3, 0.0, 4, 0.5, 40.0),
}  # fmt: skip

# The series of issue 8 that do not converge, and others like them.
DIVERGING: dict[str, Case] = {
    # x(0) = -6288 at order 12: huge terms that cancel only in exact arithmetic.
    "c3 = 10, order 12": (lambda: _model(0.05, 1.0, c3=10.0), 1.0, 0.0, 12, None, 2.0),
    "c3 = 10, order 4": (lambda: _model(0.05, 1.0, c3=10.0), 1.0, 0.0, 4, None, 2.0),
    # x(1) = -1e269 (RK4: -0.497).
    "c3 = 100, order 6, h = 0.05 s": (lambda: _model(0.05, 1.0, c3=100.0), 1.0, 0.0, 6, 0.05, 1.0),
    "forced softening, order 6": (
        lambda: _model(0.1, 1.0, c3=-1.0, amplitude=0.1, frequency=0.85), 0.2, 0.0, 6, None, 30.0),
    "forced softening from rest, order 8": (
        lambda: _model(0.1, 1.0, c3=-1.0, amplitude=0.1, frequency=0.85), 0.0, 0.0, 8, None, 30.0),
    "example2 physical, one stage, order 4": (
        lambda: rm.paper.example2("physical").model, 0.25, 0.0, 4, None, 10.0),
}  # fmt: skip


def _run(case: Case) -> tuple[rm.HpmSeries, float, rm.HpmErrorEstimate]:
    """The series (built without warning), its true max error over [0, t_end] and its
    estimate over the same span."""
    make, x0, v0, order, stage, t_end = case
    model = make()
    t = np.linspace(0.0, t_end, 8001)
    series = rm.hpm(model, x0, v0, order=order, stage=stage, rtol=math.inf)
    with np.errstate(all="ignore"):
        true = float(np.nanmax(np.abs(series.x(t) - _dop853(model, x0, v0, t))))
    return series, true, series.error_estimate(t_end)


@pytest.mark.parametrize("name", sorted(CONVERGING) + sorted(DIVERGING))
def test_the_estimate_is_within_a_factor_2_of_the_true_error(name: str) -> None:
    case = {**CONVERGING, **DIVERGING}[name]
    _, true, estimate = _run(case)
    if math.isinf(estimate.max_error):  # the series itself blows up, far beyond the motion
        assert true > 1e3 * abs(case[1])
        return
    assert true / FACTOR <= estimate.max_error <= FACTOR * true, (name, true, estimate)


@pytest.mark.parametrize("name", sorted(CONVERGING))
def test_no_warning_where_the_series_converges(name: str) -> None:
    make, x0, v0, order, stage, t_end = CONVERGING[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        series = rm.hpm(make(), x0, v0, order=order, stage=stage, strict=True)
        series.x(np.linspace(0.0, t_end, 2001))
    assert series.error_estimate().acceptable


def test_no_warning_on_the_papers_tables() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        rm.paper.table1()
        rm.paper.table2()


@pytest.mark.parametrize("name", sorted(DIVERGING))
def test_a_warning_or_an_error_where_it_does_not(name: str) -> None:
    make, x0, v0, order, stage, t_end = DIVERGING[name]
    t = np.linspace(0.0, t_end, 2001)
    with pytest.warns(ConvergenceWarning, match="the series does not converge there; .*use"):
        rm.hpm(make(), x0, v0, order=order, stage=stage).x(t)
    with pytest.raises(ConvergenceError, match=r"estimated error .* above rtol = 0.01"):
        rm.hpm(make(), x0, v0, order=order, stage=stage, strict=True).x(t)


def test_x0_missed_by_cancellation_is_caught_at_once() -> None:
    """At order 12 the terms of c3 = 10 reach 1e22 and cancel at t = 0 only in exact arithmetic:
    x(0) comes out as -6288. The start error alone flags it, before any time is evaluated."""
    model = _model(0.05, 1.0, c3=10.0)
    with pytest.warns(ConvergenceWarning, match="its terms cancel in floating point"):
        series = rm.hpm(model, 1.0, 0.0, order=12)
    missed = abs(float(series.x(0.0)) - 1.0)
    assert missed > 1.0
    estimate = series.error_estimate(0.0)
    assert estimate.max_error >= missed
    assert estimate.rounding > 1e3
    with pytest.raises(ConvergenceError, match="use a lower order"):
        rm.hpm(model, 1.0, 0.0, order=12, strict=True)


def test_warned_once_per_series() -> None:
    model = _model(0.05, 1.0, c3=10.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        series = rm.hpm(model, 1.0, 0.0, order=4)
        for end in (0.5, 1.0, 2.0):
            series.x(np.linspace(0.0, end, 11))
    assert [type(w.message) for w in caught] == [ConvergenceWarning]


def test_stages_carry_their_errors() -> None:
    """Example 2 with physical damping at order 3 and h = 0.5 s: each stage starts from the end
    error of the one before, so the accumulated estimate follows the true error stage by
    stage."""
    ex = rm.paper.example2("physical")
    series = rm.hpm(ex.model, ex.x0, ex.v0, order=3, stage=0.5, rtol=math.inf)
    t = np.linspace(0.0, 10.0, 20001)
    error = np.abs(series.x(t) - _dop853(ex.model, ex.x0, ex.v0, t))
    table = series.stage_errors()
    assert len(table["stage"]) == 21  # [0, 10] takes stages 0 ... 20
    accumulated = table["accumulated"]
    assert np.all(np.diff(accumulated) >= 0)
    for k in (1, 4, 10, 19):
        true = float(np.max(error[t <= table["t_end"][k]]))
        assert true / FACTOR <= accumulated[k] <= FACTOR * true, (k, true, accumulated[k])


def test_the_estimate_answers_any_span() -> None:
    """A single stage evaluated to 100 s still answers [0, 1] s exactly: the paper's Table 1."""
    ex = rm.paper.example1()
    series = rm.hpm(ex.model, ex.x0, ex.v0, order=2, rtol=math.inf)
    series.x(np.linspace(0.0, 100.0, 11))
    t = np.linspace(0.0, 1.0, 1001)
    true = float(np.max(np.abs(series.x(t) - _dop853(ex.model, ex.x0, ex.v0, t))))
    short = series.error_estimate(1.0)
    assert (short.t_start, short.t_end) == (0.0, 1.0)
    assert true / FACTOR <= short.max_error <= FACTOR * true
    assert series.error_estimate().t_end == 100.0
    assert series.error_estimate(-2.0).t_start == -2.0


def test_a_single_stage_is_checked_as_far_as_the_limit() -> None:
    ex = rm.paper.example1()
    series = rm.hpm(ex.model, ex.x0, ex.v0, order=2)
    with pytest.warns(rm.RangeWarning, match="the series is not checked beyond; use stages"):
        x = series.x([0.0, 1e9])
    assert np.all(np.isfinite(x))
    reach = series.error_estimate().t_end
    assert 1e4 < reach < 1e9


@pytest.mark.parametrize("rtol", [0.0, -1.0, math.nan, "0.1", None, True])
def test_bad_rtol_is_named(rtol: object) -> None:
    ex = rm.paper.example1()
    with pytest.raises(InvalidArgumentError, match=r"^rtol = "):
        rm.hpm(ex.model, ex.x0, ex.v0, rtol=rtol)  # type: ignore[arg-type]


def test_bad_strict_and_t_end_are_named() -> None:
    ex = rm.paper.example1()
    with pytest.raises(InvalidArgumentError, match=r"^strict = 1"):
        rm.hpm(ex.model, ex.x0, ex.v0, strict=1)  # type: ignore[arg-type]
    multistage = rm.hpm(ex.model, ex.x0, ex.v0, stage=1.0)
    with pytest.raises(InvalidArgumentError, match=r"^t_end = -1\.0"):
        multistage.error_estimate(-1.0)
    with pytest.raises(InvalidArgumentError, match=r"^t_end = nan"):
        multistage.error_estimate(math.nan)


def test_an_overflowing_estimate_is_inf_relative_to_an_overflowing_amplitude() -> None:
    # review 23: x0 = v0 = 1e308 gave "estimated error inf rad ... (nan of the amplitude inf rad)"
    # (such a state is now refused; an estimate can still overflow with its amplitude)
    estimate = rm.HpmErrorEstimate(max_error=math.inf, t_max_error=0.5, amplitude=math.inf,
                                   rounding=0.0, t_start=0.0, t_end=1.0, rtol=1e-2)  # fmt: skip
    assert estimate.relative == math.inf and not estimate.acceptable
    assert "(inf of the amplitude inf rad)" in str(estimate)


def test_a_weak_linear_spring_does_not_hide_the_error_in_an_inflated_amplitude() -> None:
    """The relative error was taken of √(x² + (x'/ω)²) with ω = √c1: with c1 = 1e-6 and c3 = 1
    the "amplitude" of a decay from 0.1 rad was 4.16 rad, and an error of 1.8 % of the motion
    gave no warning (review 23). ω is now the larger of √|c1| and the nonlinear stiffness's
    root at the largest |x|."""
    model = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1e-6, c3=1.0))
    t = np.linspace(0.0, 10.0, 201)
    rhs = lambda _, y: [y[1], -0.1 * y[1] - 1e-6 * y[0] - y[0] ** 3]  # noqa: E731
    exact = solve_ivp(rhs, (0.0, 10.0), [0.1, 0.0], method="DOP853", rtol=1e-12, atol=1e-14,
                      t_eval=t).y[0]  # fmt: skip
    with pytest.warns(ConvergenceWarning, match=r"of the amplitude 0\.1 rad"):
        series = rm.hpm(model, 0.1, 0.0, order=3)
        x = series.x(t)
    true = float(np.max(np.abs(x - exact)))
    assert true == pytest.approx(1.77e-3, rel=0.01)  # 1.8 % of the motion's 0.1 rad
    estimate = series.error_estimate()
    assert estimate.amplitude == pytest.approx(0.1, rel=0.01)
    assert estimate.relative == pytest.approx(true / 0.1, rel=0.05)
