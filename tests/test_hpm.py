"""rollmotion.hpm: the series object, its terms and closed form, bad input, invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rollmotion as rm
from conftest import run_and_interrupt
from rollmotion.errors import InvalidArgumentError


@pytest.fixture(scope="module")
def ex1() -> rm.paper.Example:
    return rm.paper.example1()


def test_public_api() -> None:
    from rollmotion._hpm import HpmSeries, hpm

    assert rm.hpm is hpm and rm.HpmSeries is HpmSeries
    assert "hpm" in rm.__all__ and "HpmSeries" in rm.__all__


def test_x1_terms_match_the_errata_table(ex1: rm.paper.Example) -> None:
    # ERRATA.md: Example 1, two-term HPM, x1's terms (decay, frequency, amplitude, phase).
    errata = [
        (0.10, 0.62801, 0.000245692, -1.66624),
        (0.10, 1.88404, 3.91022e-06, -0.19095),
        (0.10, 3.14006, 2.61151e-07, -0.21224),
        (0.06, 0.62801, 0.0589957, -1.63447),
        (0.06, 1.88404, 0.000313095, -0.14326),
        (0.04, 0.0, -0.00200203, 0.0),
        (0.04, 1.25603, 0.000667644, 3.09914),
        (0.02, 0.62801, 0.0598226, 1.46811),
    ]
    terms = rm.hpm(ex1.model, ex1.x0, ex1.v0).terms
    x1 = terms["order"] == 1
    assert x1.sum() == len(errata)
    for decay, frequency, amplitude, phase in errata:
        row = x1 & np.isclose(terms["decay"], decay) & np.isclose(terms["frequency"], frequency,
                                                                   atol=1e-5)  # fmt: skip
        assert row.sum() == 1, (decay, frequency)
        assert terms["amplitude"][row][0] == pytest.approx(amplitude, rel=2e-5)
        assert terms["phase"][row][0] == pytest.approx(phase, abs=1e-5)
        assert terms["power"][row][0] == 0
    # x0 = e^(-0.02t)(cos ωt + (0.02/ω) sin ωt), ω = sqrt(β1 - α1²).
    omega = math.sqrt(0.3948 - 0.02**2)
    x0 = terms["order"] == 0
    assert terms["frequency"][x0][0] == pytest.approx(omega, rel=1e-12)
    assert terms["amplitude"][x0][0] == pytest.approx(math.hypot(1, 0.02 / omega), rel=1e-12)


def test_formula_is_the_paper_eq21_corrected(ex1: rm.paper.Example) -> None:
    text = rm.hpm(ex1.model, ex1.x0, ex1.v0).formula()
    lines = text.split("\n")
    assert lines[0].startswith("x(t) = e^(-0.1t)·(0.000245692·cos(0.628013t - 1.66624)")
    # The e^(-0.04t) group the paper prints as e^(-0.01t), and x0 merged with x1's e^(-0.02t).
    assert "e^(-0.04t)·(-0.00200203 + 0.000667644·cos(1.25603t + 3.09914))" in text
    assert lines[-1].strip() == "+ e^(-0.02t)·(1.00651·cos(0.628013t + 0.0274855))"


def test_formula_evaluates_to_the_series(ex1: rm.paper.Example) -> None:
    s = rm.hpm(ex1.model, ex1.x0, ex1.v0, order=3)
    merged = s.terms_of(0, merged=True)
    t = np.linspace(0, 30, 301)
    total = np.zeros_like(t)
    for amp, lam, w, ph, m in zip(merged["amplitude"], merged["decay"], merged["frequency"],
                                  merged["phase"], merged["power"]):  # fmt: skip
        total += amp * t**m * np.exp(-lam * t) * np.cos(w * t + ph)
    np.testing.assert_allclose(total, s.x(t), atol=1e-13)


@pytest.mark.parametrize("merged", [np.array([1.0, 2.0]), 1.0, "no", None])
def test_terms_of_takes_merged_as_a_flag(ex1: rm.paper.Example, merged: object) -> None:
    # the hostile suite's find: an array was a ValueError from its truth value, 1.0 and "no"
    # were taken as True, None as False
    s = rm.hpm(ex1.model, ex1.x0, ex1.v0)
    with pytest.raises(rm.InvalidArgumentError, match=r"^merged = .*: must be True or False"):
        s.terms_of(0, merged=merged)


def test_derivatives_and_moments(ex1: rm.paper.Example) -> None:
    s = rm.hpm(ex1.model, ex1.x0, ex1.v0, order=4)
    t = np.linspace(0.0, 20.0, 2001)
    h = 1e-5
    np.testing.assert_allclose(s.v(t), (s.x(t + h) - s.x(t - h)) / (2 * h), atol=1e-9)
    np.testing.assert_allclose(s.a(t), (s.v(t + h) - s.v(t - h)) / (2 * h), atol=1e-9)
    np.testing.assert_allclose(s.restoring(t), ex1.model.restoring_moment(s.x(t)), rtol=1e-14)
    np.testing.assert_allclose(s.damping(t), ex1.model.damping_moment(s.v(t)), rtol=1e-14,
                               atol=1e-17)  # fmt: skip


def test_shapes_and_scalars(ex1: rm.paper.Example) -> None:
    s = rm.hpm(ex1.model, ex1.x0, ex1.v0)
    assert s.x(0.0).shape == ()
    assert float(s.x(0.0)) == pytest.approx(1.0, abs=1e-15)
    grid = np.linspace(0, 5, 12).reshape(3, 4)
    assert s.x(grid).shape == (3, 4)
    np.testing.assert_array_equal(s.x(grid).ravel(), s.x(grid.ravel()))
    assert s.x([]).shape == (0,)


def test_uniform_and_scattered_times_agree(ex1: rm.paper.Example) -> None:
    s = rm.hpm(ex1.model, ex1.x0, ex1.v0, order=3)
    t = np.linspace(0, 100, 100_001)
    rng = np.random.default_rng(1)
    shuffled = rng.permutation(t)
    np.testing.assert_allclose(s.x(shuffled), s.x(t)[np.searchsorted(t, shuffled)], atol=1e-13)


def test_multistage_builds_stages_on_demand() -> None:
    ex = rm.paper.example2("physical")
    s = rm.hpm(ex.model, ex.x0, ex.v0, order=3, stage=0.5)
    assert s.n_stages == 1
    s.x([0.0, 2.2])
    assert s.n_stages == 5
    assert "t0 = 1.5 s" in s.formula(stage=3)
    # Continuity at stage boundaries (the next stage starts from the state reached).
    eps = 1e-9
    for k in (1, 2, 3):
        assert float(s.x(k * 0.5 - eps)) == pytest.approx(float(s.x(k * 0.5)), abs=1e-8)
        assert float(s.v(k * 0.5 - eps)) == pytest.approx(float(s.v(k * 0.5)), abs=1e-7)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"order": 0}, "order"),
        ({"order": 13}, "order"),
        ({"order": 2.5}, "order"),
        ({"order": True}, "order"),
        ({"stage": 0.0}, "stage"),
        ({"stage": -1.0}, "stage"),
        ({"stage": math.nan}, "stage"),
        ({"harmonics": 0}, "harmonics"),
        ({"harmonics": 10_000}, "harmonics"),
    ],
)
def test_bad_options_name_the_argument(ex1: rm.paper.Example, kwargs: dict[str, float],
                                       name: str) -> None:  # fmt: skip
    with pytest.raises(InvalidArgumentError, match=f"^{name} = "):
        rm.hpm(ex1.model, ex1.x0, ex1.v0, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize("c1", [0.0, -1.0])
def test_c1_must_be_positive(c1: float) -> None:
    model = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=c1))
    with pytest.raises(InvalidArgumentError, match=r"^restoring.c1 = "):
        rm.hpm(model, 0.1, 0.0)


def test_bad_initial_state_and_times(ex1: rm.paper.Example) -> None:
    with pytest.raises(InvalidArgumentError, match=r"^x0 = "):
        rm.hpm(ex1.model, math.inf, 0.0)
    with pytest.raises(InvalidArgumentError, match=r"^v0 = "):
        rm.hpm(ex1.model, 1.0, math.nan)
    s = rm.hpm(ex1.model, ex1.x0, ex1.v0)
    for bad in (math.nan, math.inf, -math.inf):
        with pytest.raises(InvalidArgumentError, match=r"^t\[1\] = "):
            s.x([0.0, bad])
    ms = rm.hpm(ex1.model, ex1.x0, ex1.v0, stage=1.0)
    with pytest.raises(InvalidArgumentError, match=r"^t\[0\] = -1.0"):
        ms.v([-1.0])


def test_physical_damping_with_forcing_is_refused() -> None:
    model = rm.RollModel(rm.Damping(linear=0.1, quadratic=0.1), rm.Restoring(c1=1.0),
                         rm.Harmonic(0.1, 0.8))  # fmt: skip
    with pytest.raises(InvalidArgumentError, match=r"^damping.quadratic = 0.1: .*sinusoid"):
        rm.hpm(model, 0.1, 0.0)


def test_a_series_too_large_is_refused_with_advice(ex1: rm.paper.Example) -> None:
    with pytest.raises(InvalidArgumentError,
                       match=r"^order = 5: the HPM series would hold more than 100 terms .*"
                             "use a lower order, or stages"):  # fmt: skip
        rm.hpm(ex1.model, ex1.x0, ex1.v0, order=5, max_terms=100)
    ex = rm.paper.example1("physical")
    with pytest.raises(InvalidArgumentError, match="use fewer harmonics, a lower order"):
        rm.hpm(ex.model, ex.x0, ex.v0, order=6, harmonics=301, max_products=10**6)
    # The defaults are documented constants.
    from rollmotion._hpm import MAX_PRODUCTS, MAX_TERMS

    assert MAX_TERMS == 400_000 and MAX_PRODUCTS == 30_000_000


def test_a_stage_too_short_for_the_time_is_refused_before_any_work() -> None:
    """Issue 8, item 1: t/stage = 4e19 overflowed an integer and the single-stage value came
    back. The stage count is now a float, checked against MAX_TOTAL_TERMS before any stage is
    built."""
    model = rm.RollModel(rm.Damping(0.05), rm.Restoring(1.0, -0.5))
    s = rm.hpm(model, 0.6, 0, order=3, stage=1e-18)
    with pytest.raises(InvalidArgumentError,
                       match=r"^stage = 1e-18: the multistage HPM series up to t = 40.0 would take "
                             r"4\.0000e19 stages .*use a longer stage"):  # fmt: skip
        s.x(40)
    assert s.n_stages == 1
    # A legal count still builds; the same count beyond the limit is refused at once.
    ex = rm.paper.example1("physical")
    long = rm.hpm(ex.model, ex.x0, ex.v0, order=4, stage=0.05, harmonics=101)
    with pytest.raises(InvalidArgumentError, match=r"^stage = 0.05: .* t = 5000.0 would take 1"):
        long.x([5e3])
    assert long.n_stages == 1


def test_a_build_that_would_be_refused_is_refused_before_the_work() -> None:
    """Issue 8, item 10: order 12 with 1001 harmonics ran about a minute before its refusal.
    The cost estimated from x0 and x1 (a few thousand products) refuses it at once; the
    ledger shows what was spent."""
    ex = rm.paper.example1("physical")
    refused = (r"^order = 12: building the HPM series would take about .* term products "
               r"\(estimated from x0 \.\.\. x1\), more than 30000000")  # fmt: skip
    with pytest.raises(InvalidArgumentError, match=refused):
        rm.hpm(ex.model, ex.x0, ex.v0, order=12, harmonics=1001)
    # What would succeed is not refused: a build whose limit is its own cost.
    s = rm.hpm(ex.model, ex.x0, ex.v0, order=6, harmonics=31)
    cost = s._core.build_cost(0)
    total = int(cost["products"].sum())
    rm.hpm(ex.model, ex.x0, ex.v0, order=6, harmonics=31, max_products=total)
    assert np.nanmax(cost["estimates"]) <= 1.5 * total


def test_linear_model_is_exact_at_any_order() -> None:
    # x'' + 2ζω x' + ω² x = 0: x0 alone is the exact solution, higher orders add nothing.
    zeta, omega = 0.1, 2.0
    model = rm.RollModel(rm.Damping(linear=2 * zeta * omega), rm.Restoring(c1=omega**2))
    wd = omega * math.sqrt(1 - zeta**2)
    t = np.linspace(0, 10, 501)
    exact = np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))
    for order in (1, 3):
        np.testing.assert_allclose(rm.hpm(model, 1.0, 0.0, order=order).x(t), exact, atol=1e-14)


_models = st.builds(
    lambda d1, c1, c3, c5, s2, d3: rm.RollModel(
        rm.Damping(linear=d1, square=s2, cubic=d3), rm.Restoring(c1=c1, c3=c3, c5=c5)
    ),
    st.floats(0.0, 3.0), st.floats(0.2, 5.0), st.floats(-0.5, 0.5), st.floats(-0.1, 0.1),
    st.floats(-0.2, 0.2), st.floats(-0.2, 0.2),
)  # fmt: skip


def _rounding(series: rm.HpmSeries, derivative: int) -> float:
    """64·ε·Σ|c·s^derivative| over the merged terms: the rounding of evaluating the sum, which is
    all that separates x(0) from x0 when large terms cancel (near-critical damping)."""
    terms = series.terms_of(0, merged=True)
    rate = np.hypot(terms["decay"], terms["frequency"]) ** derivative
    return float(64 * np.finfo(float).eps * np.sum(np.abs(terms["amplitude"]) * rate))


@settings(max_examples=40, deadline=None)
@given(_models, st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.integers(1, 4))
def test_initial_state_and_acceleration_are_exact(model: rm.RollModel, x0: float, v0: float,
                                                   order: int) -> None:  # fmt: skip
    """x(0) = x0 and x'(0) = v0 at every order; from order 2 on, x''(0) is the model's
    acceleration (every x_n, n >= 1, starts at rest, so [p^j] N vanishes at t = 0 for j >= 1).
    Exact to the rounding of the sum of the terms."""
    s = rm.hpm(model, x0, v0, order=order, rtol=math.inf)
    assert float(s.x(0.0)) == pytest.approx(x0, abs=1e-12 + _rounding(s, 0))
    assert float(s.v(0.0)) == pytest.approx(v0, abs=1e-12 + _rounding(s, 1))
    if order >= 2:
        want = float(model.acceleration(0.0, x0, v0))
        tol = 1e-11 * (1 + abs(want)) + _rounding(s, 2)
        assert float(s.a(0.0)) == pytest.approx(want, abs=tol)


def test_threads_share_one_series() -> None:
    from concurrent.futures import ThreadPoolExecutor

    ex = rm.paper.example2("paper")
    s = rm.hpm(ex.model, ex.x0, ex.v0, order=3, stage=0.25)
    ends = [2.0, 4.0, 6.0, 8.0, 10.0, 3.0]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda end: s.x(np.linspace(0, end, 20_001)), ends))
    fresh = rm.hpm(ex.model, ex.x0, ex.v0, order=3, stage=0.25)
    for end, got in zip(ends, results):
        np.testing.assert_array_equal(got, fresh.x(np.linspace(0, end, 20_001)))
    assert s.n_stages == 41


@pytest.mark.parametrize(
    "call",
    [
        # One costly stage (|v|v with 1001 harmonics, ~a minute): Ctrl-C inside the products.
        "rm.hpm(ex.model, ex.x0, ex.v0, order=6, harmonics=1001, max_products=10**12)",
        # Many stages (2000, ~a minute; within MAX_TOTAL_TERMS): Ctrl-C between stages.
        "rm.hpm(ex.model, ex.x0, ex.v0, order=4, stage=0.05, harmonics=101).x([100.0])",
    ],
)
def test_ctrl_c_stops_a_long_build(call: str) -> None:
    code = (
        "import rollmotion as rm\n"
        "ex = rm.paper.example1('physical')\n"
        "print('start', flush=True)\n"
        f"{call}\n"
    )
    run = run_and_interrupt(code, wait=1.0, timeout=30)
    assert run.stdout.splitlines()[0] == "start"
    assert run.returncode != 0 and "KeyboardInterrupt" in run.stderr


@pytest.mark.parametrize("d1", [1e-9, 1e-6, 1e-4, 1e-3])
def test_nearly_undamped_series_converge_like_the_undamped_one(d1: float) -> None:
    """With d1 -> 0 the nonlinear terms sit within d1 of a root of the linear operator. Solved
    as they stand their particular solutions cancel catastrophically (order 4 was off by 1e5 at
    d1 = 1e-9); written on the root by a Taylor sum they converge as at d1 = 0."""
    model = rm.RollModel(rm.Damping(linear=d1, cubic=0.125), rm.Restoring(c1=1.0, c3=0.1))
    undamped = rm.RollModel(rm.Damping(cubic=0.125), rm.Restoring(c1=1.0, c3=0.1))
    t = np.linspace(0.0, 20.0, 201)
    for order in (3, 4, 6):
        errors = []
        for m in (model, undamped):
            exact = rm.simulate(m, 0.25, 0.0, t_end=20.0, dt=5e-4).x[::200]
            errors.append(np.max(np.abs(rm.hpm(m, 0.25, 0.0, order=order).x(t) - exact)))
        assert errors[0] < 3 * errors[1], (order, errors)


def test_strict_raises_on_every_evaluation_over_a_span_that_failed() -> None:
    # audit core-cli 1: the first x([20.0]) raised, the second returned the diverged series
    from scipy.integrate import solve_ivp

    model = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, -1.0))
    series = rm.hpm(model, 0.9, 0.0, order=4, strict=True)
    for evaluate in (series.x, series.x, series.v, series.a, series.restoring, series.damping,
                     series.x):  # fmt: skip
        with pytest.raises(rm.ConvergenceError, match=r"estimated error 0\.68\d rad .* does not "
                           r"converge there"):  # fmt: skip
            evaluate([20.0])
    with pytest.raises(rm.ConvergenceError):
        series.x([0.1, 20.0])  # a span that holds the failed one
    # where it converges it still evaluates (to DOP853 within its estimate, 1e-11 rad), and
    # the span that passed is the one recorded; the values it refuses are wrong: x(20) =
    # -0.0358 rad (DOP853), the series says -0.674
    exact = solve_ivp(lambda t, y: [y[1], -0.1 * y[1] - y[0] + y[0] ** 3], (0.0, 20.0),
                      [0.9, 0.0], method="DOP853", rtol=1e-12, atol=1e-14, t_eval=[0.1, 20.0],
                      ).y[0]  # fmt: skip
    assert series.x([0.1])[0] == pytest.approx(exact[0], abs=1e-10)
    assert series.error_estimate().t_end == pytest.approx(0.1)
    with pytest.warns(rm.ConvergenceWarning):
        loose = rm.hpm(model, 0.9, 0.0, order=4).x([20.0])[0]
    assert abs(loose - exact[1]) > 0.5


@pytest.mark.parametrize(("x0", "v0", "order"), [(1e308, 0.0, 1), (0.0, 1e308, 1),
                                                 (1e308, 1e307, 2)])  # fmt: skip
def test_a_series_whose_coefficients_overflow_is_refused(x0: float, v0: float,
                                                         order: int) -> None:  # fmt: skip
    # review 23: x0 = 1e308 gave x = 0 at every time, v0 = 1e308 NaN, silently with rtol = inf
    model = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=4.0, c3=0.1))
    with pytest.raises(rm.InvalidArgumentError, match=r"^x0 = .*: the HPM series overflows"):
        rm.hpm(model, x0, v0, order=order, rtol=math.inf)
    # a large state whose terms stay finite is still built, and exact at t = 0
    series = rm.hpm(model, 1e300, 0.0, order=1, rtol=math.inf)
    assert float(series.x(0.0)) == pytest.approx(1e300, rel=1e-12)
