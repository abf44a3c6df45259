"""The nonlinear parametric-roll map: cells bit for bit rm.simulate, the subcritical region that
only a large disturbance shows, capsizes, the tables and the plot, bad input."""

from __future__ import annotations

import dataclasses
import math
import re
import warnings

import numpy as np
import pytest

import rollmotion as rm

SHIP = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.01), rm.Restoring(c1=0.25, c3=-0.1))
RATIO = np.array([1.6, 1.8, 2.0, 2.3])
AMPLITUDE = np.array([0.0, 0.2, 0.35])


def cell_model(model: rm.RollModel, r: float, a: float, phase: float = 0.0) -> rm.RollModel:
    we = float((np.array([r]) * model.natural_frequency)[0])
    p = model.parametric or rm.Parametric(0.0, 0.0)
    return dataclasses.replace(
        model, parametric=rm.Parametric(a, we, phase or p.phase, p.restoring)
    )


def simulate_legs(cell: rm.RollModel, x0: float, legs: list[tuple[float, float]]) -> list:
    """rm.simulate of each leg (start, duration), from the state the last one reached, with the
    phases of the parametric term and of the wave moment advanced to the leg's start."""
    p = cell.parametric
    assert p is not None
    out, x, v = [], x0, 0.0
    for start, duration in legs:
        later = dataclasses.replace(
            cell,
            parametric=rm.Parametric(
                p.amplitude,
                p.frequency,
                float(np.fmod(p.phase + np.array([p.frequency]) * start, 2 * math.pi)[0]),
            ),
        )
        f = cell.forcing
        if f is not None and start > 0:
            later = dataclasses.replace(
                later,
                forcing=rm.Harmonic(
                    f.amplitude, f.frequency, math.fmod(f.phase + f.frequency * start, 2 * math.pi)
                ),
            )
        traj = rm.simulate(later if start > 0 else cell, x, v, t_end=duration, dt=0.1)
        out.append(traj)
        x, v = traj.x[-1], traj.v[-1]
    return out  # fmt: skip


@pytest.mark.filterwarnings("ignore::rollmotion.ConvergenceWarning")  # 150 s: not all settled
def test_cells_are_two_rm_simulate_halves_bit_for_bit_without_settle() -> None:
    m = rm.parametric_roll(SHIP, RATIO, AMPLITUDE, x0=0.05, t_end=150.0, dt=0.1)
    assert m.steady_amplitude.shape == (3, 4)
    for i, a in enumerate(AMPLITUDE):
        for j, r in enumerate(RATIO):
            cell = cell_model(SHIP, r, a)
            first, second = simulate_legs(cell, 0.05, [(0.0, 75.0), (75.0, 75.0)])
            assert m.steady_amplitude[i, j] == max(np.max(np.abs(first.x)),
                                                   np.max(np.abs(second.x)))  # fmt: skip
            assert m.x_end[i, j] == second.x[-1] and m.v_end[i, j] == second.v[-1]
            # and within rounding of one run over the whole time
            whole = rm.simulate(cell, 0.05, 0.0, t_end=150.0, dt=0.1)
            peak = np.max(np.abs(whole.x))
            assert abs(m.steady_amplitude[i, j] - peak) <= 1e-12 * peak
            assert abs(m.x_end[i, j] - whole.x[-1]) <= 1e-12


@pytest.mark.filterwarnings("ignore::rollmotion.ConvergenceWarning")  # 150 s: not all settled
def test_cells_are_three_rm_simulate_legs_bit_for_bit_with_settle() -> None:
    pe = 0.3
    ship = dataclasses.replace(SHIP, parametric=rm.Parametric(0.0, 0.0, pe),
                               forcing=rm.Harmonic(0.001, 0.4, 0.2))  # fmt: skip
    m = rm.parametric_roll(ship, RATIO, AMPLITUDE, x0=[0.05, 0.5], t_end=150.0, dt=0.1,
                           settle=100.04)  # fmt: skip
    assert m.settle == pytest.approx(100.0)
    assert m.steady_amplitude.shape == (2, 3, 4)
    for k, x0 in enumerate((0.05, 0.5)):
        for i, a in enumerate(AMPLITUDE):
            for j, r in enumerate(RATIO):
                cell = dataclasses.replace(cell_model(ship, r, a), parametric=rm.Parametric(
                    a, cell_model(ship, r, a).parametric.frequency, pe))  # type: ignore[union-attr]  # fmt: skip
                _, first, second = simulate_legs(cell, x0, [(0.0, m.settle), (m.settle, 25.0),
                                                            (m.settle + 25.0, 25.0)])  # fmt: skip
                assert m.steady_amplitude[k, i, j] == max(np.max(np.abs(first.x)),
                                                          np.max(np.abs(second.x)))  # fmt: skip
                assert m.x_end[k, i, j] == second.x[-1]
                # and within rounding of one run over the whole time
                whole = rm.simulate(cell, x0, 0.0, t_end=150.0, dt=0.1)
                tail = np.max(np.abs(whole.x[whole.t >= m.settle - 1e-9]))
                assert abs(m.steady_amplitude[k, i, j] - tail) <= 1e-9 * max(tail, 1e-3)


@pytest.mark.filterwarnings(
    "ignore::rollmotion.ConvergenceWarning"
)  # the small disturbances still decay
def test_tongue_grows_and_a_large_disturbance_shows_the_subcritical_region() -> None:
    ship = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))
    m = rm.parametric_roll(ship, [1.5, 1.7, 2.0], [0.25], x0=[0.01, 0.6], t_end=600.0, dt=0.1,
                           settle=400.0, capsize_angle=1.5)  # fmt: skip
    small, large = np.degrees(m.steady_amplitude[:, 0, :])
    chart = m.chart()
    # r = 2: inside the linear tongue, both grow to the same steady roll (tens of degrees)
    assert chart.unstable[0, 2] and small[2] > 20 and abs(small[2] - large[2]) < 2.0
    # r = 1.7: outside the tongue; the small disturbance decays, the large one is sustained
    assert not chart.unstable[0, 1] and small[1] < 0.1 and large[1] > 20
    # r = 1.5: both decay
    assert small[0] < 0.1 and large[0] < 1.0


@pytest.mark.filterwarnings(
    "ignore::rollmotion.ConvergenceWarning"
)  # no settle: the decay is measured
def test_capsizes_are_flagged_and_have_no_amplitude() -> None:
    m = rm.parametric_roll(SHIP, [2.0], [0.0, 0.8], x0=0.3, t_end=300.0, dt=0.1,
                           capsize_angle=1.2)  # fmt: skip
    assert not m.capsized[0, 0] and m.capsized[1, 0]
    assert math.isnan(m.steady_amplitude[1, 0]) and m.status[1, 0] == 1


@pytest.mark.filterwarnings("ignore::rollmotion.ConvergenceWarning")  # 400 s: not all settled
def test_gz_in_waves_model_runs_through_the_map_and_the_chart() -> None:
    angle = np.arange(0, 71, 10.0)
    crest = [0, 0.05, 0.12, 0.18, 0.2, 0.15, 0.05, -0.08]
    trough = [0, 0.2, 0.42, 0.62, 0.72, 0.7, 0.58, 0.38]
    gz = rm.Restoring.gz_in_waves(angle, crest, trough, natural_period=16.0, gm=1.2, units="deg")
    ship = rm.RollModel(rm.Damping(linear=0.01), gz.restoring, parametric=gz.parametric(0.8))
    m = rm.parametric_roll(ship, [1.8, 2.0, 2.2], [0.5, 1.0], x0=0.05, t_end=400.0, dt=0.1,
                           settle=300.0, capsize_angle=1.1)  # fmt: skip
    assert m.steady_amplitude.shape == (2, 3)
    chart = m.chart()
    assert chart.unstable[1, 1]  # the tabulated wave at r = 2 is beyond the threshold
    assert m.capsized[1, 1] or m.steady_amplitude[1, 1] > 0.1


@pytest.mark.filterwarnings("ignore::rollmotion.ConvergenceWarning")  # 60 s: not settled
def test_tables_and_plot(tmp_path) -> None:
    m = rm.parametric_roll(SHIP, RATIO, AMPLITUDE, x0=[0.01, 0.4], t_end=60.0, dt=0.1)
    frame = m.to_pandas()
    assert len(frame) == 24 and {"x0", "frequency_ratio", "amplitude", "steady_amplitude",
                                 "steady", "capsized"} <= set(frame.columns)  # fmt: skip
    assert frame["steady"].tolist() == m.steady.ravel().tolist()
    m.to_csv(tmp_path / "map.csv")
    lines = (tmp_path / "map.csv").read_text().splitlines()
    assert len(lines) == 25 and "steady_amplitude,steady," in lines[0]
    pytest.importorskip("matplotlib")
    figure = m.plot(tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 10_000
    assert len(figure.axes) == 3  # two panels and the colour bar
    assert "ωe/ω0" in figure.axes[0].get_xlabel()
    assert "not settled: × growing, · decaying" in figure.axes[0].get_title()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"frequency_ratio": [2.0, 2.0]}, "must be strictly increasing"),
        ({"amplitude": [math.inf]}, r"amplitude\[0\] = inf: must be finite"),
        ({"x0": [0.1, 0.2], "v0": [0.0, 0.0, 0.0]}, "v0 has 3 values: must have one per x0"),
        ({"settle": 100.0}, r"settle = 100.0: must be >= 0 and < t_end \(50.0\)"),
        ({"settle": -1.0}, "settle = -1.0"),
        (
            {"settle": 49.96},
            r"settle = 49.96: rounded to a multiple of dt = 0.1 it is 50.0, not "
            r"< t_end \(50.0\)",
        ),
        ({"steady_rtol": 0.0}, r"steady_rtol = 0.0: must be > 0"),
        ({"steady_rtol": math.nan}, r"steady_rtol = nan: must be finite"),
        ({"t_end": math.inf}, r"t_end = inf: the duration must be finite and >= 0"),
        ({"dt": 0.0}, "dt = 0.0: must be finite and > 0"),
        ({"capsize_angle": math.nan}, "capsize_angle"),
        ({"x0": []}, r"^x0: must hold at least one initial angle$"),  # was named as v0's fault
        (
            {"x0": [0.01, 0.1], "frequency_ratio": np.linspace(1, 3, 6000)},
            r"x0 x amplitude x frequency_ratio = 2 x 6000 x 6000 = 72000000 runs: more than",
        ),
    ],
)
def test_bad_input_is_named(kwargs: dict, match: str) -> None:
    args = {"frequency_ratio": [1.5, 2.0], "amplitude": [0.1], "t_end": 50.0, "dt": 0.1, **kwargs}
    if "runs: more than" in match:
        args["amplitude"] = np.linspace(0, 1, 6000)
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.parametric_roll(SHIP, **args)


# --- the steadiness self-check (audit parametric-response item 5) and settle's rounding (6) ---
GROWING_SHIP = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))


@pytest.fixture(scope="module")
def dop853_steady_amplitude() -> float:
    """max |x| over 1400..1500 s of x'' + 0.02x' + (0.25x - 0.1x³)(1 + 0.15 cos t) = 0 from
    (0.01, 0), at the extremes (events x' = 0) of a DOP853 run at rtol 1e-12."""
    from scipy.integrate import solve_ivp

    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [v, -0.02 * v - (0.25 * x - 0.1 * x**3) * (1 + 0.15 * math.cos(t))]

    def extreme(t: float, y: np.ndarray) -> float:
        return float(y[1])

    opts = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}
    early = solve_ivp(rhs, (0.0, 1400.0), [0.01, 0.0], **opts)
    late = solve_ivp(rhs, (1400.0, 1500.0), early.y[:, -1], events=extreme, **opts)
    return float(np.max(np.abs(late.y_events[0][:, 0])))


def test_a_run_still_growing_is_not_steady_and_warns(dop853_steady_amplitude: float) -> None:
    # the audit's case: at t = 150 s the roll is still growing towards 0.44 rad
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs did not settle \(max\|x\| over "
                      r"t = 100\.\.125 s and 125\.\.150 s .* r = 2, a = 0\.15, x0 = 0\.01 rad: "
                      r"0\.0205\d -> 0\.0256\d rad"):  # fmt: skip
        m = rm.parametric_roll(GROWING_SHIP, [2.0], [0.15], t_end=150.0, dt=0.05, settle=100.0)
    assert not m.steady[0, 0] and m.steady.shape == (1, 1)
    assert m.steady_amplitude[0, 0] < 0.1 * dop853_steady_amplitude  # the transient it reports
    assert "1 not settled" in repr(m)


def test_a_settled_run_is_steady_and_matches_dop853(dop853_steady_amplitude: float) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        m = rm.parametric_roll(GROWING_SHIP, [2.0], [0.15], t_end=1500.0, dt=0.05, settle=1400.0)
    assert m.steady[0, 0]
    # RK4 states at the step times: max |x| within (ω·dt)²/8·A = 3e-5 rad of the extremes
    assert m.steady_amplitude[0, 0] == pytest.approx(dop853_steady_amplitude, abs=3e-5)


def test_growing_and_decaying_runs_are_named_apart() -> None:
    # at 300..400 s: r = 2 from 0.01 rad still grows; r = 1.5 still decays (by more than 1 % of
    # the disturbance); r = 2 from 0.44 rad is on its steady roll
    with pytest.warns(rm.ConvergenceWarning, match=r"3 of 4 runs did not settle .*: 1 still "
                      r"growing \(steady_amplitude too small\): r = 2, a = 0\.15, x0 = 0\.01 rad: "
                      r"0\.145 -> 0\.2165 rad; 2 still decaying \(steady_amplitude too large\): "
                      r"r = 1\.5, a = 0\.15, x0 = 0\.44 rad") as record:  # fmt: skip
        m = rm.parametric_roll(GROWING_SHIP, [1.5, 2.0], [0.15], x0=[0.01, 0.44], t_end=400.0,
                               dt=0.05, settle=300.0)  # fmt: skip
    assert len(record) == 1
    assert m.steady[:, 0, :].tolist() == [[False, False], [False, True]]
    # decayed to upright, and steady, once the change is below 1 % of the disturbance
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        late = rm.parametric_roll(GROWING_SHIP, [1.5], [0.15], x0=0.01, t_end=900.0, dt=0.05,
                                  settle=800.0)  # fmt: skip
    assert late.steady[0, 0] and late.steady_amplitude[0, 0] < 1e-4


def test_halves_shorter_than_the_period_are_not_checked() -> None:
    # each half of 0..10 s lasts 5 s, the natural period 2π/0.5 = 12.6 s
    message = r"1 of 1 runs were not checked: each half of t = 0\.\.10 s lasts 5 s, less than"
    with pytest.warns(rm.ConvergenceWarning, match=message + r" their period \(up to 12\.57 s"):
        m = rm.parametric_roll(GROWING_SHIP, [2.0], [0.15], t_end=10.0, dt=0.05)
    assert not m.steady[0, 0] and np.isfinite(m.steady_amplitude[0, 0])


@pytest.mark.parametrize(("dt", "settle"), [(0.6, 0.9), (0.5, 0.99)])
def test_settle_is_checked_after_its_rounding(dt: float, settle: float) -> None:
    # 0.9 rounds to 1.2 and 0.99 to 1.0: neither is < t_end = 1.0 (an amplitude over no time)
    with pytest.raises(rm.InvalidArgumentError, match=rf"settle = {settle}: rounded to a "
                       rf"multiple of dt = {dt} it is 1\.\d+, not < t_end \(1\.0\)"):  # fmt: skip
        rm.parametric_roll(GROWING_SHIP, [2.0], [0.3], t_end=1.0, dt=dt, settle=settle)


def test_a_run_at_rest_beside_an_unsettled_one_gives_no_runtime_warning():
    # review: x0 = 0 (max|x| 0 in both halves) made the ranking of the named runs 0/0
    ship = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        with pytest.warns(rm.ConvergenceWarning, match="1 of 2 runs did not settle"):
            rm.parametric_roll(ship, [2.0], [0.15], x0=[0.0, 0.01], t_end=150.0, dt=0.05,
                               settle=100.0)  # fmt: skip


# --- slow growth just above the threshold (review: a = 0.0805 reported "steady" at 0.0076 rad) ---
def _mathieu_rhs(a: float):
    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [v, -0.02 * v - (0.25 * x - 0.1 * x**3) * (1 + a * math.cos(t))]

    return rhs


def _dop853_extremes(a: float, y0: list[float], t0: float, t1: float) -> tuple[np.ndarray, ...]:
    """The times and |x| of the extremes (events x' = 0) of a DOP853 run at rtol 1e-10."""
    from scipy.integrate import solve_ivp

    run = solve_ivp(_mathieu_rhs(a), (t0, t1), y0, method="DOP853", rtol=1e-10, atol=1e-13,
                    events=lambda t, y: float(y[1]))  # fmt: skip
    return run.t_events[0], np.abs(run.y_events[0][:, 0]), run.y[:, -1]


def _dop853_exponent(a: float) -> float:
    """ln(max|μ|)/T of x'' + 0.02x' + 0.25(1 + a cos t)x = 0, T = 2π, from a DOP853 monodromy
    (rtol 1e-12)."""
    from scipy.integrate import solve_ivp

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -0.02 * y[1] - 0.25 * (1 + a * math.cos(t)) * y[0]]

    cols = [solve_ivp(rhs, (0.0, 2 * math.pi), y0, method="DOP853", rtol=1e-12,
                      atol=1e-15).y[:, -1] for y0 in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
    return math.log(float(np.max(np.abs(np.linalg.eigvals(np.column_stack(cols)))))) / (2 * math.pi)


def test_slow_growth_just_above_the_threshold_is_not_steady() -> None:
    a = 0.0805  # the threshold at r = 2 is 0.080007
    lam = _dop853_exponent(a)
    assert 5.9e-5 < lam < 6.4e-5  # upright unstable, e-folding in 16000 s
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs changed by less than "
                      r"steady_rtol between the halves, but near the threshold .*: "
                      r"r = 2, a = 0\.0805, x0 = 0\.01 rad: 0\.007556 -> 0\.007577 rad, "
                      r"σ = 5\.5\de-05 1/s, λ = 6\.16e-05 1/s \(σ/λ = 0\.89\d\)"
                      ) as record:  # fmt: skip
        m = rm.parametric_roll(GROWING_SHIP, [2.0], [a], t_end=1500.0, dt=0.05, settle=1400.0)
    assert len(record) == 1
    assert not m.steady[0, 0]
    # the halves alone passed: a change of 0.3 % of max|x| (< steady_rtol = 1 %)
    assert 0 < m.amplitude_change[0, 0] < 0.01 * m.steady_amplitude[0, 0]
    # DOP853: the same transient at 1400..1500 s (RK4 at the step times: within 3e-5 rad) ...
    t, peaks, state = _dop853_extremes(a, [0.01, 0.0], 0.0, 1500.0)
    early = float(np.max(peaks[t >= 1400.0]))
    assert m.steady_amplitude[0, 0] == pytest.approx(early, abs=3e-5)
    # ... which goes on growing at the upright's Floquet exponent (within 5 %: the cubic
    # restoring slows it by (A/A*)² < 1 %) ...
    t, peaks, state = _dop853_extremes(a, list(state), 1500.0, 10000.0)
    late = float(np.max(peaks[t >= 9900.0]))
    assert late > 1.6 * early
    assert math.log(late / early) / 8500.0 == pytest.approx(lam, rel=0.05)
    # ... to a steady roll 14 times larger, which a long map finds steady (both tests), and
    # DOP853 from the map's final state stays on (max|x| of both halves of 2000 s within 1e-6)
    long = rm.parametric_roll(GROWING_SHIP, [2.0], [a], t_end=100000.0, dt=0.05, settle=99000.0)
    assert long.steady[0, 0] and long.steady_amplitude[0, 0] > 14 * m.steady_amplitude[0, 0]
    t, peaks, _ = _dop853_extremes(a, [float(long.x_end[0, 0]), float(long.v_end[0, 0])],
                                   100000.0, 102000.0)  # fmt: skip
    first, second = np.max(peaks[t < 101000.0]), np.max(peaks[t >= 101000.0])
    assert abs(second - first) < 1e-6
    assert long.steady_amplitude[0, 0] == pytest.approx(second, abs=3e-5)


def test_a_settled_roll_near_the_threshold_is_steady_and_matches_dop853() -> None:
    # a = 0.09 (upright unstable, λ = 1.2e-3 1/s): grown from 0.01 rad and settled by 5800 s
    a = 0.09
    assert rm.stability_chart(GROWING_SHIP, [2.0], [a]).unstable[0, 0]
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        m = rm.parametric_roll(GROWING_SHIP, [2.0], [a], t_end=6000.0, dt=0.05, settle=5800.0)
    assert m.steady[0, 0]
    t, peaks, _ = _dop853_extremes(a, [0.01, 0.0], 0.0, 6000.0)
    assert m.steady_amplitude[0, 0] == pytest.approx(float(np.max(peaks[t >= 5800.0])), abs=3e-5)


def test_slow_decay_just_below_the_threshold_is_not_steady() -> None:
    # the mirror of the case above (the review's F7): upright stable, λ = -6.3e-5 1/s, and a
    # roll decaying at λ changes by 0.3 % over the window, so that the halves alone pass it
    a = 0.0795
    lam = _dop853_exponent(a)
    assert -6.6e-5 < lam < -6.0e-5
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs changed by less than "
                      r"steady_rtol between the halves, but near the threshold .*: "
                      r"r = 2, a = 0\.0795, x0 = 0\.01 rad: 0\.006321 -> 0\.006301 rad, "
                      r"σ = -6\.3\de-05 1/s, λ = -6\.3\de-05 1/s"):  # fmt: skip
        m = rm.parametric_roll(GROWING_SHIP, [2.0], [a], t_end=1500.0, dt=0.05, settle=1400.0)
    assert not m.steady[0, 0]
    assert 0 < -m.amplitude_change[0, 0] < 0.01 * m.steady_amplitude[0, 0]
    # DOP853: the same transient at 1400..1500 s, decaying on at λ (within 5 %) towards upright
    t, peaks, state = _dop853_extremes(a, [0.01, 0.0], 0.0, 1500.0)
    early = float(np.max(peaks[t >= 1400.0]))
    assert m.steady_amplitude[0, 0] == pytest.approx(early, abs=3e-5)
    t, peaks, _ = _dop853_extremes(a, list(state), 1500.0, 10000.0)
    late = float(np.max(peaks[t >= 9900.0]))
    assert late < 0.65 * early
    assert math.log(late / early) / 8500.0 == pytest.approx(lam, rel=0.05)
    # a run decayed to within steady_rtol of upright is steady at rest (no Landau test)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        rest = rm.parametric_roll(GROWING_SHIP, [2.0], [0.02], t_end=1500.0, dt=0.05,
                                  settle=1400.0)  # fmt: skip
    assert rest.steady[0, 0] and rest.steady_amplitude[0, 0] < 1e-4


# --- Landau's test with quadratic damping (review 19, F6): A/A* = 1 - σ/λ, not √(1 - σ/λ) ---
QUADRATIC_SHIP = rm.RollModel(rm.Damping(linear=0.005, quadratic=0.1), rm.Restoring(c1=0.25))


def _dop853_periodic_roll(a: float, we: float, y0: list[float], t_settle: float) -> float:
    """max |x| (rad) of the stable roll at two encounter periods of
    x'' + 0.005x' + 0.1|x'|x' + 0.25(1 + a cos(we·t))x = 0: DOP853 (rtol 1e-10) from y0 to
    t_settle, then the fixed point of the period map (DOP853 at rtol 1e-12, scipy's fsolve),
    its extremes at the events x' = 0."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import fsolve

    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [v, -0.005 * v - 0.1 * abs(v) * v - 0.25 * x * (1 + a * math.cos(we * t))]

    opts = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}
    period = 4 * math.pi / we
    t0 = math.ceil(t_settle / period) * period
    start = solve_ivp(rhs, (0.0, t0), y0, method="DOP853", rtol=1e-10, atol=1e-13).y[:, -1]

    def gap(y: np.ndarray) -> np.ndarray:
        return solve_ivp(rhs, (0.0, period), y, **opts).y[:, -1] - y

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "not making good progress" at 1e-14
        orbit = fsolve(gap, start, xtol=1e-12)
    assert np.max(np.abs(gap(orbit))) < 1e-12
    extremes = solve_ivp(rhs, (0.0, period), orbit, events=lambda t, y: float(y[1]), **opts)
    return float(np.max(np.abs(extremes.y_events[0][:, 0])))


def test_landau_with_quadratic_damping_refuses_a_roll_still_growing_beyond_rtol() -> None:
    # λ = 1.25e-3 1/s; at 4400..4900 s the roll grows at σ = 0.017·λ: 1.6 % below A*, which the
    # cubic law's √(1 - σ/λ) put at 0.8 % (passed, without a warning)
    star = _dop853_periodic_roll(0.03, 1.0, [0.01, 0.0], 3000.0)
    assert star == pytest.approx(0.058903, abs=1e-6)
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs changed by less than "
                      r"steady_rtol between the halves, but near the threshold .*: "
                      r"r = 2, a = 0\.03, x0 = 0\.01 rad: .*σ/λ = 0\.01\d"):  # fmt: skip
        m = rm.parametric_roll(QUADRATIC_SHIP, [2.0], [0.03], x0=0.01, t_end=4900.0, dt=0.05,
                               settle=4400.0)  # fmt: skip
    assert not m.steady[0, 0]
    assert m.steady_amplitude[0, 0] < 0.99 * star  # more than steady_rtol off: rightly refused
    # a long map settles on it (RK4 at the step times: within (ω·dt)²/8·A* = 2e-5 rad)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        long = rm.parametric_roll(QUADRATIC_SHIP, [2.0], [0.03], x0=0.01, t_end=30000.0,
                                  dt=0.05, settle=29500.0)  # fmt: skip
    assert long.steady[0, 0]
    assert long.steady_amplitude[0, 0] == pytest.approx(star, abs=2e-5)


def test_landau_refuses_a_decay_towards_the_steady_roll_beyond_rtol() -> None:
    # from 0.3 rad the roll decays towards A*; max|x| is at the start of the first half, where
    # it is 1.33 % above A*, while |σ/λ| = 0.8 % (the mean rate over a half of λh = 1.1)
    star = _dop853_periodic_roll(0.088, 0.98, [0.3, 0.0], 1000.0)
    assert star == pytest.approx(0.108157, abs=1e-6)
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs changed by less than "
                      r"steady_rtol between the halves, but near the threshold .*: "
                      r"r = 1\.96, a = 0\.088, x0 = 0\.3 rad: .*σ/λ = -0\.008\d"):  # fmt: skip
        m = rm.parametric_roll(QUADRATIC_SHIP, [1.96], [0.088], x0=0.3, t_end=3000.0, dt=0.05,
                               settle=2000.0)  # fmt: skip
    assert not m.steady[0, 0]
    assert m.steady_amplitude[0, 0] > 1.01 * star


# --- where upright is stable, a roll relaxes at its own Floquet exponent, not at λ -----------
HARDENING_SHIP = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=0.1))
SOFTENING_SHIP = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))


def _dop853_cubic_orbit(c3: float, a: float, y0: list[float], t0: float) -> tuple[float, ...]:
    """The periodic roll (period 4π) of x'' + 0.02x' + (0.25x + c3·x³)(1 + a cos t) = 0 that
    scipy's fsolve finds from y0 at t0 (DOP853 at rtol 1e-12 over the period): |y*| (rad),
    max|x| over it (rad, at the events x' = 0) and ln(max|μ|)/4π (1/s) of its monodromy (the
    variational equations, DOP853 at rtol 1e-12)."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import fsolve

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -0.02 * y[1] - (0.25 * y[0] + c3 * y[0] ** 3) * (1 + a * math.cos(t))]

    def variational(t: float, y: np.ndarray) -> np.ndarray:
        k = -(0.25 + 3 * c3 * y[0] ** 2) * (1 + a * math.cos(t))
        phi = y[2:].reshape(2, 2)
        return np.concatenate([rhs(t, y), (np.array([[0.0, 1.0], [k, -0.02]]) @ phi).ravel()])

    opts = {"method": "DOP853", "rtol": 1e-12, "atol": 1e-14}
    span = (t0, t0 + 4 * math.pi)

    def gap(y: np.ndarray) -> np.ndarray:
        return solve_ivp(rhs, span, y, **opts).y[:, -1] - y

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "not making good progress" at 1e-13
        orbit = fsolve(gap, y0, xtol=1e-13)
    assert np.max(np.abs(gap(orbit))) < 1e-12
    extremes = solve_ivp(rhs, span, orbit, events=lambda t, y: float(y[1]), **opts)
    start = np.concatenate([orbit, np.eye(2).ravel()])
    monodromy = solve_ivp(variational, span, start, **opts).y[2:, -1].reshape(2, 2)
    rate = math.log(float(np.max(np.abs(np.linalg.eigvals(monodromy))))) / (4 * math.pi)
    return float(np.hypot(*orbit)), float(np.max(np.abs(extremes.y_events[0][:, 0]))), rate


def test_a_roll_beside_a_stable_upright_is_judged_by_its_own_exponent_not_by_lambda() -> None:
    # r = 2, a = 0.08, just below the threshold 0.080007: upright stable, λ = -8.7e-7 1/s;
    # from 0.3 rad the hardening roll relaxes to a steady roll of its own at that roll's
    # slowest multiplier, 22 times faster than λ, so that |σ/λ| = 0.08 refused it at 200000 s,
    # 0.3 % from its steady amplitude
    lam = _dop853_exponent(0.08)
    assert -9e-7 < lam < -8.4e-7
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        m = rm.parametric_roll(HARDENING_SHIP, [2.0], [0.08], x0=0.3, t_end=200000.0, dt=0.2,
                               settle=198000.0)  # fmt: skip
    size, star, rate = _dop853_cubic_orbit(0.1, 0.08, [float(m.x_end[0, 0]),
                                                       float(m.v_end[0, 0])], 200000.0)  # fmt: skip
    assert size > 0.05 and star == pytest.approx(0.078597, abs=1e-6)
    assert rate == pytest.approx(-1.9608e-5, rel=1e-4) and rate / lam > 20
    assert m.steady[0, 0]
    assert abs(m.steady_amplitude[0, 0] / star - 1) < 0.004  # steady to steady_rtol = 1 %
    # still refused, by the same test, where it is more than steady_rtol off: 2.8 % at
    # 100000 s (the roll's own μ printed, that of the steady roll within 3 %), 12 % at 40000 s
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs changed by less than "
                      r"steady_rtol between the halves, but near the threshold .*: "
                      r"r = 2, a = 0\.08, x0 = 0\.3 rad: .*, λ = -8\.7\de-07 1/s and the "
                      r"roll's own μ = (-\d\.\d+e-05) 1/s \(σ/μ = 0\.0[23]\d*\)"
                      ) as record:  # fmt: skip
        later = rm.parametric_roll(HARDENING_SHIP, [2.0], [0.08], x0=0.3, t_end=100000.0,
                                   dt=0.2, settle=98000.0)  # fmt: skip
    own = float(re.search(r"own μ = (\S+) 1/s", str(record[0].message)).group(1))
    assert own == pytest.approx(rate, rel=0.03)
    assert not later.steady[0, 0] and later.steady_amplitude[0, 0] > 1.02 * star
    with pytest.warns(rm.ConvergenceWarning, match=r"σ/μ = 0\.1\d"):
        early = rm.parametric_roll(HARDENING_SHIP, [2.0], [0.08], x0=0.3, t_end=40000.0,
                                   dt=0.2, settle=38000.0)  # fmt: skip
    assert not early.steady[0, 0] and early.steady_amplitude[0, 0] > 1.1 * star


def test_a_roll_decaying_towards_a_stable_upright_far_from_it_is_not_steady() -> None:
    # the same cell softening (c3 = -0.1): from 0.3 rad the roll decays towards upright at
    # 11 times λ (0.9 % between the halves at 40000 s): refused (σ/μ = 0.8, and Newton's second
    # step of shooting is more than half its first: no roll near 0.054 rad); the only periodic
    # roll shooting finds from its final state is upright, at λ
    with pytest.warns(rm.ConvergenceWarning, match=r"r = 2, a = 0\.08, x0 = 0\.3 rad: "
                      r"0\.05492 -> 0\.05443 rad, .* and no roll near"):  # fmt: skip
        m = rm.parametric_roll(SOFTENING_SHIP, [2.0], [0.08], x0=0.3, t_end=40000.0, dt=0.2,
                               settle=38000.0)  # fmt: skip
    assert not m.steady[0, 0]
    assert -0.01 < m.amplitude_change[0, 0] / m.steady_amplitude[0, 0] < 0  # the halves pass
    size, star, rate = _dop853_cubic_orbit(-0.1, 0.08, [float(m.x_end[0, 0]),
                                                        float(m.v_end[0, 0])], 40000.0)  # fmt: skip
    assert size < 1e-9 and star < 1e-9
    assert rate == pytest.approx(_dop853_exponent(0.08), rel=1e-3)


def test_a_quadratically_damped_decay_is_judged_by_its_own_rate_not_by_lambda() -> None:
    # r = 2, a = 0.08 with d2 = 0.1 (|v|v): from 0.01 rad at 40000 s the roll (1e-3 rad) still
    # decays towards upright, at the rate d2·|v| adds (25 times |λ|), 2.2 % between the halves but
    # 0.23 % of the disturbance (the halves pass): its own μ is that rate (σ/μ = 1.06: refused;
    # |σ/λ| = 26 refused it as well)
    ship = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.1), rm.Restoring(c1=0.25))
    with pytest.warns(rm.ConvergenceWarning, match=r"1 of 1 runs changed by less than "
                      r"steady_rtol between the halves, but near the threshold .*: "
                      r"r = 2, a = 0\.08, x0 = 0\.01 rad: .*, λ = -8\.7\de-07 1/s and the "
                      r"roll's own μ = (-\d\.\d+e-05) 1/s \(σ/μ = 1\.\d+\)"
                      ) as record:  # fmt: skip
        m = rm.parametric_roll(ship, [2.0], [0.08], x0=0.01, t_end=40000.0, dt=0.2,
                               settle=38000.0)  # fmt: skip
    assert not m.steady[0, 0]
    assert 0 < -m.amplitude_change[0, 0] < 0.01 * 0.01  # the halves pass
    own = float(re.search(r"own μ = (\S+) 1/s", str(record[0].message)).group(1))
    # DOP853 from the map's final state: max|x| goes on decaying, at the roll's own rate
    from scipy.integrate import solve_ivp

    def rhs(t: float, y: np.ndarray) -> list[float]:
        damping = 0.02 * y[1] + 0.1 * abs(y[1]) * y[1]
        return [y[1], -damping - 0.25 * (1 + 0.08 * math.cos(t)) * y[0]]

    y0 = [float(m.x_end[0, 0]), float(m.v_end[0, 0])]
    run = solve_ivp(rhs, (40000.0, 42000.0), y0, method="DOP853", rtol=1e-11, atol=1e-14,
                    events=lambda t, y: float(y[1]))  # fmt: skip
    t, peaks = run.t_events[0], np.abs(run.y_events[0][:, 0])
    first, second = float(np.max(peaks[t < 41000.0])), float(np.max(peaks[t >= 41000.0]))
    rate = math.log(second / first) / 1000.0
    assert rate == pytest.approx(-2.15e-5, rel=0.02) and rate / _dop853_exponent(0.08) > 20
    assert own == pytest.approx(rate, rel=0.05)
    assert m.steady_amplitude[0, 0] > 1.04 * second  # and it is no steady roll


def test_a_roll_lingering_by_the_ghost_of_a_fold_is_not_steady() -> None:
    # review 21 F1: the hardening |v|v branch folds at r = 2.20515 (a = 0.15; DOP853 shooting).
    # Just past it, at r = 2.2052, a run from the last periodic roll (r = 2.205) lingers at
    # 0.8436 rad for thousands of seconds and then falls to upright, yet over 100..300 s its
    # halves and σ/μ = 0.007 passed: "steady" at 0.8436 rad. Newton's steps of shooting from
    # its final state do not shrink there (no periodic roll is near): now refused.
    ship = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.05), rm.Restoring(c1=0.25, c3=0.1))
    start = [0.6030064133294171, -0.3390365132785912]
    with pytest.warns(rm.ConvergenceWarning, match=r"r = 2\.205, a = 0\.15, x0 = 0\.603 rad: "
                      r"0\.8436 -> 0\.8435 rad, .* and no roll near"):  # fmt: skip
        m = rm.parametric_roll(ship, [2.2052], [0.15], x0=start[0], v0=start[1], t_end=300.0,
                               dt=0.1, settle=100.0)  # fmt: skip
    assert not m.steady[0, 0]
    # DOP853 from the same state: no roll stays, it falls to upright
    from scipy.integrate import solve_ivp

    we = 2.2052 * 0.5

    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        restoring = (0.25 * x + 0.1 * x**3) * (1 + 0.15 * math.cos(we * t))
        return [v, -0.02 * v - 0.05 * abs(v) * v - restoring]

    run = solve_ivp(rhs, (0.0, 12000.0), start, method="DOP853", rtol=1e-9, atol=1e-12,
                    dense_output=True)  # fmt: skip
    early, late = (np.abs(run.sol(np.arange(t0, t0 + 200.0, 0.05))[0]).max()
                   for t0 in (100.0, 11800.0))  # fmt: skip
    assert early == pytest.approx(0.8436, abs=5e-4) and late < 0.01
    # a control just before the fold (r = 2.204, a periodic roll by DOP853 shooting): steady
    m = rm.parametric_roll(ship, [2.204], [0.15], x0=start[0], v0=start[1], t_end=300.0, dt=0.1,
                           settle=100.0)  # fmt: skip
    assert m.steady[0, 0]


def test_runs_that_leave_the_gz_table_are_warned_of_counted_and_drawn(tmp_path) -> None:
    # GZ = x·(1 - (x/60°)²) m to 70°, GM 1 m, Tn 14 s; at r = 1.8, a = 0.6 the roll passes the
    # table's 70° at t = 62.6 s (DOP853 below); the map said "0 capsized" and drew a blank cell
    from scipy.integrate import solve_ivp
    from scipy.interpolate import PchipInterpolator

    deg = np.arange(0, 71, 5.0)
    x = np.radians(deg)
    gz = x * (1 - (x / math.radians(60)) ** 2)
    wn = 2 * math.pi / 14
    ship = rm.RollModel(
        rm.Damping(linear=0.01, quadratic=0.1),
        rm.Restoring.from_gz(deg, gz, natural_frequency=wn, gm=1.0, units="deg"),
    )
    with pytest.warns(rm.RangeWarning, match=r"1 of 2 runs left the GZ table's range at 1\.222 "
                      r"rad \(70 deg\), short of any capsize_angle \(r = 1\.8, a = 0\.6, x0 = "
                      r"0\.05 rad\): no amplitude"):  # fmt: skip
        m = rm.parametric_roll(ship, [1.8, 2.0], [0.6], x0=0.05, t_end=600.0, dt=0.05,
                               settle=400.0)  # fmt: skip
    assert m.status.tolist() == [[3, 0]] and m.out_of_range.tolist() == [[True, False]]
    assert math.isnan(m.steady_amplitude[0, 0]) and not m.capsized.any()
    assert "0 capsized, 1 left the GZ table" in repr(m)
    odd = PchipInterpolator(np.concatenate([-x[:0:-1], x]), np.concatenate([-gz[:0:-1], gz]))
    we = 1.8 * wn

    def rhs(t: float, y: np.ndarray) -> list[float]:
        r0 = wn**2 * float(odd(np.clip(y[0], -x[-1], x[-1])))
        return [y[1], -0.01 * y[1] - 0.1 * abs(y[1]) * y[1] - r0 * (1 + 0.6 * math.cos(we * t))]

    def beyond(t: float, y: np.ndarray) -> float:
        return abs(y[0]) - x[-1]

    beyond.terminal = True  # type: ignore[attr-defined]
    run = solve_ivp(rhs, (0, 600), [0.05, 0.0], method="DOP853", rtol=1e-11, atol=1e-13,
                    events=beyond)  # fmt: skip
    assert run.status == 1 and 60 < run.t_events[0][0] < 65  # 62.6 s
    pytest.importorskip("matplotlib")
    figure = m.plot(tmp_path / "map.png")
    title = figure.axes[0].get_title()  # what happened there, not "or overflowed" as well
    assert "left the GZ table: grey" in title and "overflowed" not in title
