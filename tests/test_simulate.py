"""rm.simulate: RK4 against closed forms and references, statuses, and bad input."""

from __future__ import annotations

import importlib
import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rollmotion as rm
from conftest import run_and_interrupt, shared_path


def linear_model(d1: float, c1: float) -> rm.RollModel:
    return rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=c1))


def test_linear_oscillator_closed_form():
    """x'' + 2a x' + w0² x = 0, x(0)=1, x'(0)=0: x = e^(-at)(cos wt + a/w sin wt)."""
    d1, c1 = 0.2, 2.0
    traj = rm.simulate(linear_model(d1, c1), 1.0, 0.0, t_end=30.0, dt=1e-3)
    a, w = d1 / 2, math.sqrt(c1 - d1**2 / 4)
    exact = np.exp(-a * traj.t) * (np.cos(w * traj.t) + a / w * np.sin(w * traj.t))
    np.testing.assert_allclose(traj.x, exact, atol=1e-9, rtol=0)
    np.testing.assert_allclose(traj.a, -d1 * traj.v - c1 * traj.x, atol=1e-14)
    assert traj.status is rm.Status.COMPLETED and traj.t_status == 30.0


def test_forced_linear_oscillator_steady_state():
    """x'' + d x' + x = M cos(Wt): after the transient, amplitude M / sqrt((1-W²)² + (dW)²)."""
    d, m, w = 0.5, 0.3, 1.7
    model = rm.RollModel(rm.Damping(linear=d), rm.Restoring(c1=1.0), rm.Harmonic(m, w))
    traj = rm.simulate(model, 0.0, 0.0, t_end=200.0, dt=0.005)
    late = traj.x[traj.t > 150]
    assert np.abs(late).max() == pytest.approx(m / math.hypot(1 - w**2, d * w), rel=1e-5)


@pytest.mark.parametrize(
    ("example", "reference", "dt", "tol_x", "tol_a"),
    [
        (lambda: rm.paper.example1("paper"), "example1_square.csv", 0.01, 1e-9, 1e-9),
        (lambda: rm.paper.example1("physical"), "example1_absquad.csv", 0.01, 1e-9, 1e-9),
        (lambda: rm.paper.example2("paper"), "example2_square.csv", 1e-3, 1e-9, 5e-9),
        (lambda: rm.paper.example2("physical"), "example2_absquad.csv", 1e-3, 1e-9, 5e-9),
    ],
)
def test_reference_solutions(example, reference, dt, tol_x, tol_a):
    ref = np.loadtxt(shared_path("reference", reference), delimiter=",", skiprows=1)
    ex = example()
    traj = rm.simulate(ex.model, ex.x0, ex.v0, t_end=float(ref[-1, 0]), dt=dt)
    index = np.rint(ref[:, 0] / dt).astype(int)
    np.testing.assert_allclose(traj.t[index], ref[:, 0], atol=1e-12)
    np.testing.assert_allclose(traj.x[index], ref[:, 1], atol=tol_x, rtol=0)
    np.testing.assert_allclose(traj.v[index], ref[:, 2], atol=tol_x, rtol=0)
    np.testing.assert_allclose(traj.a[index], ref[:, 3], atol=tol_a, rtol=0)


def test_fourth_order_convergence():
    ex = rm.paper.example2("paper")
    ref = rm.simulate(ex.model, ex.x0, ex.v0, t_end=2.0, dt=1e-4).x[-1]
    errors = [abs(rm.simulate(ex.model, ex.x0, ex.v0, t_end=2.0, dt=dt).x[-1] - ref)
              for dt in (0.02, 0.01)]  # fmt: skip
    assert math.log2(errors[0] / errors[1]) == pytest.approx(4.0, abs=0.15)


def test_partial_last_step_lands_on_t_end():
    traj = rm.simulate(linear_model(0.1, 1.0), 1.0, 0.0, t_end=1.05, dt=0.1)
    assert len(traj) == 12
    assert traj.t[-1] == 1.05
    np.testing.assert_allclose(np.diff(traj.t)[:-1], 0.1, atol=1e-15)
    # Ten steps, not ten and a sliver, when t_end is a multiple up to rounding.
    assert len(rm.simulate(linear_model(0.1, 1.0), 1.0, 0.0, t_end=0.3, dt=0.1)) == 4


def test_keep_every_keeps_start_multiples_and_end():
    model = linear_model(0.1, 1.0)
    full = rm.simulate(model, 1.0, 0.0, t_end=1.0, dt=0.01)
    thin = rm.simulate(model, 1.0, 0.0, t_end=1.0, dt=0.01, keep_every=30)
    np.testing.assert_allclose(thin.t, [0.0, 0.3, 0.6, 0.9, 1.0], atol=1e-12)
    np.testing.assert_array_equal(thin.x, full.x[[0, 30, 60, 90, 100]])


def test_zero_duration_is_the_initial_state():
    traj = rm.simulate(linear_model(0.1, 1.0), 0.3, -0.2, t_end=0.0, dt=0.01)
    assert (traj.t.tolist(), traj.x.tolist(), traj.v.tolist()) == ([0.0], [0.3], [-0.2])


def test_capsize_stops_and_reports_the_crossing_time():
    soft = rm.RollModel(rm.Damping(linear=0.0), rm.Restoring(c1=1.0, c3=-1.0))
    # Energy above the hilltop (1/4): it goes over.
    traj = rm.simulate(soft, 0.0, 0.8, t_end=100.0, dt=0.01, capsize_angle=1.2)
    assert traj.status is rm.Status.CAPSIZED and traj.capsized
    assert abs(traj.x[-1]) > 1.2 >= abs(traj.x[-2])
    assert traj.t[-2] <= traj.t_capsize <= traj.t[-1]
    # Below the hilltop it stays up.
    safe = rm.simulate(soft, 0.0, 0.6, t_end=100.0, dt=0.01, capsize_angle=1.2)
    assert safe.status is rm.Status.COMPLETED and math.isnan(safe.t_capsize)


def test_non_finite_state_ends_the_run_with_the_last_finite_point():
    blowup = rm.RollModel(rm.Damping(), rm.Restoring(c1=1.0, c5=-1e6))
    traj = rm.simulate(blowup, 0.0, 50.0, t_end=10.0, dt=0.01)
    assert traj.status is rm.Status.NON_FINITE
    assert np.all(np.isfinite(traj.x)) and np.all(np.isfinite(traj.v))
    assert traj.t[-1] < traj.t_status <= 10.0


@settings(max_examples=30, deadline=None)
@given(x0=st.floats(-0.5, 0.5), v0=st.floats(-0.5, 0.5), d1=st.floats(0.0, 1.0))
def test_energy_never_grows_with_dissipative_damping(x0, v0, d1):
    """E = v²/2 + c1 x²/2 + c3 x⁴/4 is non-increasing when D(v)·v >= 0 (up to RK4 error)."""
    model = rm.RollModel(rm.Damping(linear=d1, quadratic=0.1), rm.Restoring(c1=1.0, c3=0.2))
    traj = rm.simulate(model, x0, v0, t_end=20.0, dt=0.01)
    energy = traj.v**2 / 2 + traj.x**2 / 2 + 0.2 * traj.x**4 / 4
    assert np.all(np.diff(energy) <= 1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"dt": 0.0}, "dt = 0.0: the step must be finite and > 0"),
        ({"dt": -0.1}, "dt = -0.1: the step must be finite and > 0"),
        ({"dt": math.nan}, "dt = nan"),
        ({"dt": math.inf}, "dt = inf"),
        ({"t_end": -1.0}, "t_end = -1.0: the duration must be finite and >= 0"),
        ({"t_end": math.inf}, "t_end = inf"),
        ({"x0": math.nan}, "x0 = nan: must be finite"),
        ({"v0": math.inf}, "v0 = inf: must be finite"),
        ({"keep_every": 0}, "keep_every = 0: must be an integer >= 1"),
        ({"keep_every": 1.5}, "keep_every = 1.5"),
        ({"capsize_angle": -0.1}, "capsize_angle = -0.1: must be finite and > 0"),
        ({"capsize_angle": math.nan}, "capsize_angle = nan"),
        ({"dt": "fast"}, "dt = 'fast': must be a real number"),
    ],
)
def test_bad_input_names_the_argument(kwargs, message):
    args = {"x0": 1.0, "v0": 0.0, "t_end": 1.0, "dt": 0.01, **kwargs}
    x0, v0 = args.pop("x0"), args.pop("v0")
    with pytest.raises(rm.InvalidArgumentError) as info:
        rm.simulate(linear_model(0.1, 1.0), x0, v0, **args)
    assert message in str(info.value)
    assert isinstance(info.value, ValueError)


def test_output_beyond_the_memory_limit_is_refused_with_the_size():
    model = linear_model(0.1, 1.0)
    with pytest.raises(rm.OutputTooLargeError, match=r"would take 48000048 bytes.*max_bytes"):
        rm.simulate(model, 1.0, 0.0, t_end=1e4, dt=1e-2, max_bytes=10**6)
    # The default limit (2 GiB) refuses 1e9 points at once, before allocating.
    with pytest.raises(rm.OutputTooLargeError, match=r"44\.703 GiB"):
        rm.simulate(model, 1.0, 0.0, t_end=1e7, dt=1e-2)
    # A decimated output of the same run fits.
    assert len(rm.simulate(model, 1.0, 0.0, t_end=1e3, dt=1e-2, keep_every=10**4)) == 11


def test_model_must_be_a_roll_model():
    with pytest.raises(rm.InvalidArgumentError, match="model = "):
        rm.simulate("ship", 1.0, 0.0, t_end=1.0, dt=0.1)  # type: ignore[arg-type]


def test_trajectory_csv_round_trip(tmp_path):
    traj = rm.simulate(linear_model(0.1, 1.0), 1.0, 0.0, t_end=1.0, dt=0.1)
    path = tmp_path / "traj.csv"  # in a folder that exists: a missing one is not created
    traj.to_csv(path)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, 1], traj.x)
    assert path.read_text().splitlines()[0] == "t,x,v,a,restoring,damping"
    frame = traj.to_pandas()
    assert list(frame.columns) == ["x", "v", "a", "restoring", "damping"]


# x'' - x = 0 from (0.1, 0): x = 0.1·cosh t passes 1 rad at t = acosh(10) = 2.99322 s
UPSET = rm.RollModel(rm.Damping(linear=0.0), rm.Restoring(c1=-1.0))


def test_the_default_csv_is_plain_and_read_csv_reads_it(tmp_path):
    pd = pytest.importorskip("pandas")
    traj = rm.simulate(UPSET, 0.1, 0.0, t_end=10.0, dt=0.01, capsize_angle=1.0)
    path = tmp_path / "traj.csv"
    traj.to_csv(path)
    assert "#" not in path.read_text()  # unchanged: no status without status=True
    frame = pd.read_csv(path)
    assert list(frame.columns) == ["t", "x", "v", "a", "restoring", "damping"]
    np.testing.assert_array_equal(frame["x"].to_numpy(), traj.x)


def test_csv_with_status_says_how_the_run_ended(tmp_path):
    pd = pytest.importorskip("pandas")
    traj = rm.simulate(UPSET, 0.1, 0.0, t_end=10.0, dt=0.01, capsize_angle=1.0)
    assert traj.t_status == pytest.approx(math.acosh(10.0), abs=1e-4)  # RK4 and interpolation
    path = tmp_path / "traj.csv"
    traj.to_csv(path, status=True)
    lines = path.read_text().splitlines()
    # review 19, F17: a units line as rollmotion's tables write it (Table.to_csv), and t_status
    # a plain number (its unit, s, in the units line)
    units = {"t": "s", "x": "rad", "v": "rad/s", "a": "rad/s^2", "restoring": "rad/s^2",
             "damping": "rad/s^2", "t_status": "s"}  # fmt: skip
    assert lines[:4] == ["t,x,v,a,restoring,damping",
                         "# units: " + ", ".join(f"{n} {u}" for n, u in units.items()),
                         "# status: capsized (|x| passed capsize_angle)",
                         f"# t_status: {traj.t_status!r}"]  # fmt: skip
    table = rm.Table.from_columns("", {n: np.zeros(1) for n in units}, units=units).to_csv()
    assert table.splitlines()[2] == lines[1]  # the tables' convention, to the character
    assert float(lines[3].split(": ")[1]) == traj.t_status  # the shortest exact float
    frame = pd.read_csv(path, comment="#")
    assert len(frame) == len(traj) == 301
    assert list(frame.columns) == list(traj.columns()) and (frame.dtypes == np.float64).all()
    for name, column in traj.columns().items():
        np.testing.assert_array_equal(frame[name].to_numpy(), column)  # bit for bit
    data = np.genfromtxt(path, delimiter=",", names=True)  # skips the # lines too
    np.testing.assert_array_equal(data["v"], traj.v)
    assert traj.to_csv_text(status=True) == path.read_text()
    assert traj.to_pandas().attrs == {"status": "capsized", "t_status": traj.t_status,
                                      "units": units}  # fmt: skip
    assert dict(importlib.import_module("rollmotion.simulate").UNITS) == units
    done = rm.simulate(UPSET, 0.1, 0.0, t_end=1.0, dt=0.01)
    assert done.status_lines() == ["# status: completed", "# t_status: 1.0"]
    with pytest.raises(rm.InvalidArgumentError, match="status = 'yes'"):
        traj.to_csv(path, status="yes")  # type: ignore[arg-type]


def test_ctrl_c_stops_a_long_run():
    """A run of 1e10 steps (minutes) answers SIGINT within seconds, as KeyboardInterrupt."""
    code = (
        "import rollmotion as rm\n"
        "m = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0))\n"
        "print('start', flush=True)\n"
        "rm.simulate(m, 1.0, 0.0, t_end=1e8, dt=0.01, keep_every=10**12)\n"
    )
    run = run_and_interrupt(code, wait=0.5, timeout=30)
    assert run.stdout.splitlines()[0] == "start"
    assert run.returncode != 0 and "KeyboardInterrupt" in run.stderr


def test_a_start_beyond_the_gz_table_warns_and_ends_out_of_range_as_in_a_sweep():
    """Audit ikeda-identify-gz item 11: a one-point trajectory with NaN came back silently.
    A warning rather than an error: the sweep gives the same state OUT_OF_RANGE at t = 0."""
    gz = rm.Restoring.from_gz(np.radians([0, 10, 20, 30]), [0, 0.1, 0.18, 0.2],
                              natural_period=10.0)  # fmt: skip
    model = rm.RollModel(rm.Damping(0.1), gz)
    with pytest.warns(rm.RangeWarning, match=r"^x0 = 0\.6 rad \(34\.38 deg\): beyond the GZ "
                      r"table's last angle 0\.523599 rad \(30 deg\)"):  # fmt: skip
        traj = rm.simulate(model, 0.6, 0.0, t_end=10.0, dt=0.01)
    assert traj.status is rm.Status.OUT_OF_RANGE and traj.t_status == 0.0 and len(traj) == 1
    with pytest.warns(rm.RangeWarning, match=r"^x0 = -0\.6 rad"):
        rm.simulate(model, -0.6, 0.0, t_end=10.0, dt=0.01)
    swept = rm.sweep(model, [0.6, -0.6], 0.0, t_end=10.0, dt=0.01)
    assert list(swept.status) == [3, 3] and swept.x_end[0] == traj.x[-1]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        # inside the table, leaving it later: the status alone says it
        late = rm.simulate(model, 0.0, 2.0, t_end=10.0, dt=0.01)
        assert late.status is rm.Status.OUT_OF_RANGE and late.t_status > 0
        # a capsize angle below x0 wins, as in the sweep
        first = rm.simulate(model, 0.6, 0.0, t_end=10.0, dt=0.01, capsize_angle=0.4)
        assert first.status is rm.Status.CAPSIZED


def test_a_step_beyond_rk4_stability_warns_and_the_growth_it_states_is_true() -> None:
    # review 23: dt = 3 s on x'' + x = 0 (ω0·dt = 3 > 2√2) was a silent, growing answer
    undamped = rm.RollModel(rm.Damping(), rm.Restoring(c1=1.0))
    stated = r"^dt = 3\.0 s: a step of 3 s is beyond RK4's stability at upright .* grows 1\.505 "
    with pytest.warns(rm.RangeWarning, match=stated + r"times a step.*dt < 2\.828 s$"):
        traj = rm.simulate(undamped, 0.1, 0.0, t_end=30.0, dt=3.0)
    # RK4's amplification |R(3i)| = |1 - 9/2 + 81/24 + i(3 - 27/6)|: the amplitude after 10 steps
    growth = abs(complex(1 - 4.5 + 81 / 24, 3 - 4.5))
    amplitude = math.hypot(traj.x[-1], traj.v[-1])
    assert amplitude == pytest.approx(0.1 * growth**10, rel=1e-12)  # the exact solution: 0.1
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.RangeWarning)
        rm.simulate(undamped, 0.1, 0.0, t_end=30.0, dt=2.82)  # just inside 2√2 = 2.8284
    # a dt beyond t_end is one step of t_end: 10 s at ω0 = √0.3 (|λ|·h = 5.48)
    soft = rm.RollModel(rm.Damping(), rm.Restoring(c1=0.3, c3=-0.1))
    with pytest.warns(rm.RangeWarning, match=r"^dt = 1e\+300 s: a step of 10 s .*dt < 5\.16"):
        rm.simulate(soft, 0.1, 0.0, t_end=10.0, dt=1e300)
    # a stiff linear damping (real λ = -49.98 1/s): RK4's real-axis limit 2.785
    with pytest.warns(rm.RangeWarning, match=r"λ = -49\.98\+0i .*dt < 0\.05573 s$"):
        rm.simulate(rm.RollModel(rm.Damping(50.0), rm.Restoring(1.0)), 0.1, 0.0, t_end=1.0,
                    dt=0.1)  # fmt: skip
    # the stiffest instant of a Mathieu term: k = c1·(1 + |h|) = 1.5, dt < 2√2/√1.5 = 2.309 s
    mathieu = rm.RollModel(rm.Damping(), rm.Restoring(1.0), parametric=rm.Parametric(0.5, 0.2))
    with pytest.warns(rm.RangeWarning, match=r"dt < 2\.309 s$"):
        rm.simulate(mathieu, 0.1, 0.0, t_end=10.0, dt=2.4)


def test_a_wave_frequency_the_step_does_not_resolve_warns() -> None:
    forced = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0), rm.Harmonics([0.1, 0.1], [0.5, 40.0]))
    with pytest.warns(rm.RangeWarning, match=r"^dt = 0\.1 s: .* frequency 40 rad/s .*W·h = 4 > "
                      r"2\.83.*dt < 0\.07071 s$"):  # fmt: skip
        rm.simulate(forced, 0.0, 0.0, t_end=1.0, dt=0.1)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.RangeWarning)
        rm.simulate(forced, 0.0, 0.0, t_end=1.0, dt=0.07)
