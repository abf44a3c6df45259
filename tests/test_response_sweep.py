"""rm.response_sweep: steady amplitudes of RK4 runs swept in frequency, against the balance."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import rollmotion as rm
from rollmotion.response._measure import hermite_extremes, measure_steady

HARDENING = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=0.3),
                         rm.Harmonic(0.3, 1.0))  # fmt: skip
SOFTENING = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.004),
                         rm.Restoring(c1=0.3948, c3=-0.2), rm.Harmonic(0.02, 0.6))  # fmt: skip


@pytest.mark.parametrize("model", [HARDENING, SOFTENING], ids=["hardening", "softening"])
def test_up_and_down_sweeps_jump_within_one_step_of_the_folds(model):
    w0 = model.natural_frequency
    curve = rm.frequency_response(model, (0.5 * w0, 1.6 * w0), harmonics=15)
    frequencies = np.linspace(0.5, 1.6, 56) * w0  # steps of 0.02·ω0
    sweep = rm.response_sweep(model, frequencies, t_end=1500.0, dt=0.02)
    assert sweep.steady.all()
    up_folds = [f.frequency for f in curve.folds if f.sweep == "up" and f.kind != "none"]
    down_folds = [f.frequency for f in curve.folds if f.sweep == "down" and f.kind != "none"]
    assert len(up_folds) == len(down_folds) == 1
    (up_jump,) = sweep.jumps("up")
    (down_jump,) = sweep.jumps("down")
    assert up_jump[0] <= up_folds[0] <= up_jump[1]
    assert down_jump[1] <= down_folds[0] <= down_jump[0]
    # every steady amplitude is one of the curve's stable responses there
    for w, a in zip(sweep.frequency, sweep.amplitude):
        at = curve.at(w)
        assert np.min(np.abs(at.amplitude[at.stable] - a)) < 1e-7 * a, (w, a)


def test_grid_finds_both_coexisting_attractors():
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=15)
    frequencies = np.array([1.25, 1.3, 1.35])  # between the folds, 1.222 and 1.422
    states = np.linspace(-2.0, 2.0, 9)
    grid = rm.response_sweep(HARDENING, frequencies, t_end=800.0, dt=0.05, direction=None,
                             initial=(states, np.zeros(9)))  # fmt: skip
    assert len(grid) == 27 and set(grid.direction) == {"grid"}
    for w in frequencies:
        found = np.sort(grid.amplitude[grid.frequency == w])
        clusters = np.split(found, np.flatnonzero(np.diff(found) > 1e-3) + 1)
        stable = np.sort(curve.at(w).amplitude[curve.at(w).stable])
        assert len(clusters) == 2 and len(stable) == 2
        for members, expected in zip(clusters, stable):
            np.testing.assert_allclose(members, expected, rtol=1e-6)


def test_grid_in_scaled_time_equals_the_runs_in_seconds():
    """The grid of a polynomial model runs every frequency in one sweep in τ = W·t; a chain runs
    each in seconds: the same attractors to RK4's accuracy."""
    frequencies = np.array([0.7, 1.0, 1.6])
    grid = rm.response_sweep(HARDENING, frequencies, t_end=600.0, dt=0.02, direction=None)
    chain = rm.response_sweep(HARDENING, frequencies, t_end=600.0, dt=0.02, direction="up")
    np.testing.assert_allclose(grid.amplitude, chain.amplitude, rtol=1e-8)
    np.testing.assert_allclose(grid.v_end, chain.v_end, rtol=1e-6, atol=1e-9)


def test_a_capsizing_chain_restarts_from_its_initial_state():
    ship = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0),
                        rm.Harmonic(0.12, 0.85))  # fmt: skip
    sweep = rm.response_sweep(ship, [0.5, 0.8, 0.85, 1.2], t_end=300.0, dt=0.05, direction="up",
                              initial=(0.9, 0.0))  # fmt: skip
    assert sweep.capsized.any() and np.isnan(sweep.amplitude[sweep.capsized]).all()
    after = np.flatnonzero(sweep.capsized)[0] + 1
    assert sweep.x0[after] == 0.9 and sweep.v0[after] == 0.0
    with pytest.raises(rm.InvalidArgumentError, match="capsize_angle = -1"):
        rm.response_sweep(ship, [0.5], t_end=10.0, dt=0.05, capsize_angle=-1.0)


def test_a_run_too_short_is_not_steady_and_warns():
    with pytest.warns(rm.ConvergenceWarning, match="not periodic after t_end"):
        sweep = rm.response_sweep(HARDENING, [1.0], t_end=20.0, dt=0.05, direction="up")
    assert not sweep.steady[0] and sweep.period_multiple[0] == 0


def test_hermite_peaks_are_fourth_order():
    """The largest error over every placement of the samples against the peak."""
    errors = []
    for steps in (20, 40):
        h = 2 * np.pi / steps
        worst = 0.0
        for offset in np.linspace(0.0, h, 17):
            t = offset + h * np.arange(steps + 1)
            x_max, x_min = hermite_extremes(np.cos(t)[None, :], -np.sin(t)[None, :], h)
            worst = max(worst, abs(x_max[0] - 1.0), abs(x_min[0] + 1.0))
        errors.append(worst)
    assert errors[1] < 3e-6 and errors[0] / errors[1] > 14, errors


def test_period_multiple_of_synthetic_signals():
    m = 50
    h = 2 * np.pi / m
    t = h * np.arange(4 * m + 1)
    signals = [np.cos(t), np.cos(t / 2), np.cos(t / 3), np.cos(np.sqrt(2) * t)]
    slopes = [
        -np.sin(t),
        -np.sin(t / 2) / 2,
        -np.sin(t / 3) / 3,
        -np.sqrt(2) * np.sin(np.sqrt(2) * t),
    ]
    x, v = np.array(signals), np.array(slopes)
    got = measure_steady(x, v, h, m, 1e-6, np.zeros(4, bool), x[:, -1], v[:, -1])
    assert got.period_multiple.tolist() == [1, 2, 3, 0]


def test_progress_bar_and_tables(tmp_path):
    pytest.importorskip("tqdm")
    sweep = rm.response_sweep(HARDENING, [0.8, 1.6], t_end=300.0, dt=0.05, progress=True)
    frame = sweep.to_pandas()
    assert list(frame["direction"]) == ["up", "up", "down", "down"]
    sweep.to_csv(tmp_path / "s.csv")
    data = np.genfromtxt(tmp_path / "s.csv", delimiter=",", names=True, dtype=None,
                         encoding="utf-8")  # fmt: skip
    np.testing.assert_allclose(data["amplitude"], sweep.amplitude, rtol=1e-15)
    w, _a = sweep.branch("down")
    np.testing.assert_array_equal(w, [1.6, 0.8])
    with pytest.raises(rm.InvalidArgumentError, match="no such sweep"):
        sweep.branch("grid")
    assert "2 up, 2 down" in repr(sweep)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"frequency": [0.5, -1.0]}, "must be values > 0"),
        ({"frequency": []}, "must be values > 0"),
        ({"direction": "sideways"}, "direction = 'sideways'"),
        ({"t_end": 0.0}, "t_end = 0.0"),
        ({"dt": -0.1}, "dt = -0.1"),
        ({"measure": 2}, "measure = 2"),
        ({"initial": ([0.1, 0.2], [0.0])}, r"initial\[1\] has 1 values"),
        ({"initial": {"a": 1, "b": 2}}, r"initial = \{'a': 1, 'b': 2\}: must be \(x0, v0\)"),
        ({"initial": {0.1, 0.0}}, r"(?s)initial = .*: must be \(x0, v0\)"),
        ({"initial": 0.1}, r"initial = 0.1: must be \(x0, v0\)"),
        ({"initial": (0.1, 0.0, 0.0)}, r"(?s)initial = .*: must be \(x0, v0\)"),
        ({"initial": np.zeros((3, 2))}, r"(?s)initial = .*: must be \(x0, v0\)"),
        ({"amplitude": np.inf}, "amplitude = inf"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    arguments = {"frequency": [0.8, 1.0], "t_end": 100.0, "dt": 0.05, **kwargs}
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.response_sweep(HARDENING, **arguments)


def test_a_model_without_a_wave_moment_needs_an_amplitude():
    free = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=0.3))
    with pytest.raises(rm.InvalidArgumentError, match="needs a wave moment"):
        rm.response_sweep(free, [1.0], t_end=100.0, dt=0.05)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        forced = rm.response_sweep(free, [0.6], t_end=400.0, dt=0.05, amplitude=0.3)
    reference = rm.response_sweep(HARDENING, [0.6], t_end=400.0, dt=0.05)
    np.testing.assert_array_equal(forced.amplitude, reference.amplitude)
