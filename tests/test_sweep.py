"""rm.sweep: each trajectory equals rm.simulate bit for bit; capsizing, non-finite states,
per-trajectory coefficients, determinism, bad input."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import rollmotion as rm
from conftest import run_and_interrupt
from rollmotion import _rollcore

SOFT = rm.RollModel(rm.Damping(linear=0.1, quadratic=0.05), rm.Restoring(c1=1.0, c3=-1.0))
WAVE = SOFT.replace(amplitude=0.12, frequency=0.85, phase=0.3)


def grid(n: int = 12) -> tuple[np.ndarray, np.ndarray]:
    xx, vv = np.meshgrid(np.linspace(-1.1, 1.1, n), np.linspace(-0.8, 0.8, n))
    return xx.ravel(), vv.ravel()


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and bool(np.all(a.view(np.uint64) == b.view(np.uint64)))


def assert_identical(a: rm.SweepResult, b: rm.SweepResult) -> None:
    for name, value in a.arrays().items():
        other = b.arrays()[name]
        if value.dtype == np.uint8:
            assert np.array_equal(value, other), name
        else:
            assert same_bits(value, other), name


@pytest.mark.parametrize("model", [SOFT, WAVE, WAVE.replace(d3=0.02, s2=0.004)],
                         ids=["free", "forced", "general damping"])  # fmt: skip
def test_each_trajectory_is_simulate_bit_for_bit(model: rm.RollModel) -> None:
    x0, v0 = grid(9)
    # t_end not a multiple of dt: the partial last step too
    r = rm.sweep(model, x0, v0, t_end=25.03, dt=0.02, capsize_angle=1.0, keep_every=5)
    assert r.capsized.sum() > 5 and (r.status == 0).sum() > 5
    for j in range(len(x0)):
        traj = rm.simulate(model, x0[j], v0[j], t_end=25.03, dt=0.02, capsize_angle=1.0)
        assert r.x_end[j] == traj.x[-1] and r.v_end[j] == traj.v[-1]
        assert r.max_abs_x[j] == np.abs(traj.x).max()
        if traj.capsized:
            assert r.capsized[j] and r.t_capsize[j] == traj.t_capsize
            assert np.isnan(r.x[j, -1])
        else:
            assert not r.capsized[j] and np.isnan(r.t_capsize[j])
            kept = rm.simulate(model, x0[j], v0[j], t_end=25.03, dt=0.02, keep_every=5)
            assert same_bits(r.x[j], kept.x) and same_bits(r.v[j], kept.v)
            assert same_bits(r.t, kept.t)


def test_capsized_trajectory_keeps_its_state_and_time() -> None:
    # from rest at x0 = 0.5 with F = 0 the softening ship stays up; from v0 = 1 it goes over
    r = rm.sweep(SOFT.replace(d2=0.0, d1=0.0), [0.5, 0.0], [0.0, 1.0], t_end=50.0, dt=0.01,
                 capsize_angle=1.0)  # fmt: skip
    assert list(r.status) == [0, 1]
    assert 0 < r.t_capsize[1] < 50 and np.isnan(r.t_capsize[0])
    assert 1.0 < abs(r.x_end[1]) < 1.1
    # energy is conserved: max |x| from rest is the turning point 0.5 (to RK4 accuracy 1e-8)
    assert abs(r.max_abs_x[0] - 0.5) < 1e-8


def test_non_finite_trajectory_is_flagged_and_harms_no_other() -> None:
    hard = rm.RollModel(restoring=rm.Restoring(c1=1.0, c3=1.0))
    r = rm.sweep(hard, [0.3, 1e100, 0.2], [0.0, 0.0, 0.0], t_end=5.0, dt=0.01)
    assert list(r.status) == [0, 2, 0]
    assert r.non_finite.tolist() == [False, True, False]
    assert r.x_end[1] == 1e100
    alone = rm.sweep(hard, [0.3, 0.2], [0.0, 0.0], t_end=5.0, dt=0.01)
    assert same_bits(r.x_end[[0, 2]], alone.x_end)


def test_params_vary_per_trajectory() -> None:
    x0, v0 = grid(6)
    rng = np.random.default_rng(3)
    d1 = rng.uniform(0.05, 0.2, x0.size)
    amp = rng.uniform(0.0, 0.2, x0.size)
    c3 = rng.uniform(-1.2, -0.8, x0.size)
    r = rm.sweep(WAVE, x0, v0, t_end=20.0, dt=0.02, capsize_angle=1.0,
                 params={"d1": d1, "amplitude": amp, "c3": c3})  # fmt: skip
    for j in range(0, x0.size, 5):
        m = WAVE.replace(d1=d1[j], amplitude=amp[j], c3=c3[j])
        one = rm.simulate(m, x0[j], v0[j], t_end=20.0, dt=0.02, capsize_angle=1.0)
        assert r.x_end[j] == one.x[-1] and r.capsized[j] == one.capsized


def test_results_do_not_depend_on_threads_chunks_or_kernel_copy() -> None:
    x0, v0 = grid(20)
    ref = rm.sweep(WAVE, x0, v0, t_end=30.0, dt=0.05, capsize_angle=1.0, keep_every=20)
    for threads, chunk in [(1, 1), (2, 7), (3, 64), (None, 10_000)]:
        r = rm.sweep(WAVE, x0, v0, t_end=30.0, dt=0.05, capsize_angle=1.0, keep_every=20,
                     threads=threads, chunk_size=chunk)  # fmt: skip
        assert_identical(r, ref)
    for block in (1, 33, 400):
        assert_identical(rm.sweep(WAVE, x0, v0, t_end=30.0, dt=0.05, capsize_angle=1.0,
                                  keep_every=20, block_size=block, progress=True), ref)  # fmt: skip
    for isa in rm.sweep_isas():  # AVX-512, AVX2 + FMA, baseline (libm fma): the same bits
        out = _rollcore.sweep(WAVE._core, x0[:130], v0[:130], t_end=30.0, dt=0.05,
                              capsize_angle=1.0, isa=isa)  # fmt: skip
        assert out.isa == isa
        assert same_bits(out.x_end, ref.x_end[:130]), isa
        assert same_bits(out.t_capsize, ref.t_capsize[:130]), isa


def test_rayon_num_threads_does_not_change_a_bit(tmp_path: os.PathLike[str]) -> None:
    code = (
        "import numpy as np, rollmotion as rm, sys\n"
        "m = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1, c3=-1),\n"
        "                 rm.Harmonic(0.1, 0.85))\n"
        "x = np.linspace(-1, 1, 999)\n"
        "r = rm.sweep(m, x, -x, t_end=20, dt=0.05, capsize_angle=1.0)\n"
        "sys.stdout.write(r.x_end.tobytes().hex() + r.t_capsize.tobytes().hex())\n"
    )  # fmt: skip
    outputs = set()
    for threads in ("1", "2", "5"):
        env = {**os.environ, "RAYON_NUM_THREADS": threads}
        done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                              text=True, check=True)  # fmt: skip
        outputs.add(done.stdout)
    assert len(outputs) == 1


@settings(max_examples=25, deadline=None)
@given(
    x0=st.floats(-1.5, 1.5), v0=st.floats(-1.5, 1.5), d1=st.floats(0.0, 0.5),
    amplitude=st.floats(0.0, 0.5), dt=st.floats(0.005, 0.2), t_end=st.floats(0.0, 15.0),
)  # fmt: skip
def test_property_single_trajectory_equals_simulate(
    x0: float, v0: float, d1: float, amplitude: float, dt: float, t_end: float
) -> None:
    model = WAVE.replace(d1=d1, amplitude=amplitude)
    r = rm.sweep(model, [x0], [v0], t_end=t_end, dt=dt, capsize_angle=1.0)
    traj = rm.simulate(model, x0, v0, t_end=t_end, dt=dt, capsize_angle=1.0)
    assert r.x_end[0] == traj.x[-1] and r.v_end[0] == traj.v[-1]
    assert r.capsized[0] == traj.capsized
    assert r.max_abs_x[0] == np.abs(traj.x).max()


def test_empty_batch_gives_an_empty_result() -> None:
    r = rm.sweep(SOFT, [], [], t_end=1.0, dt=0.1, keep_every=2)
    assert len(r) == 0 and r.x_end.shape == (0,) and r.x is not None and r.x.shape == (0, 6)
    assert "0 trajectories" in repr(r)


def test_scalar_state_is_repeated() -> None:
    r = rm.sweep(SOFT, 0.2, [0.0, 0.1, 0.2], t_end=1.0, dt=0.1)
    assert len(r) == 3


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"x0": [0.0, 1.0], "v0": [0.0]}, "v0 has 1 values: must have one per"),
        ({"x0": [0.0, 0.1, np.nan], "v0": [0, 0, 0]}, "x0[2] = nan: must be finite"),
        ({"v0": [0.0, np.inf]}, "v0[1] = inf: must be finite"),
        ({"params": {"d1": [0.1]}}, "params['d1'] has 1 values: must"),
        ({"params": {"c3": [0.1, np.nan]}}, "params['c3'][1] = nan: must be finite"),
        ({"params": {"frequency": [1.0, 1.0]}}, "params['frequency'] = 2 values: needs a model "
                                                "with forcing"),
        ({"params": {"gm": [1.0, 1.0]}}, 'params = "gm": not a value that can vary'),
        ({"params": {"amplitude": [1.0, 1.0]}}, "params['amplitude'] = 2 values: needs"),
        ({"dt": 0.0}, "dt = 0.0: the step must be finite and > 0"),
        ({"dt": float("nan")}, "dt = nan: the step must be finite and > 0"),
        ({"t_end": -1.0}, "t_end = -1.0: the duration must be finite and >= 0"),
        ({"capsize_angle": -0.5}, "capsize_angle = -0.5: must be finite and > 0"),
        ({"keep_every": 0}, "keep_every = 0: must be an integer >= 1"),
        ({"threads": 0}, "threads = 0: must be an integer >= 1"),
    ],
)  # fmt: skip
def test_bad_input_is_refused_with_its_name(kwargs: dict[str, object], message: str) -> None:
    args: dict[str, object] = {"x0": [0.0, 0.1], "v0": [0.0, 0.0], "t_end": 1.0, "dt": 0.1}
    args.update(kwargs)
    with pytest.raises(rm.InvalidArgumentError) as info:
        rm.sweep(SOFT, **args)  # type: ignore[arg-type]
    assert str(info.value).startswith(message)


def test_output_beyond_max_bytes_is_refused_before_allocating() -> None:
    n = 1_000_000
    x0 = np.zeros(n)
    with pytest.raises(rm.OutputTooLargeError, match=r"would take 1600049000000 bytes"):
        # 2 * 1e6 * 100001 * 8 + 33e6 bytes: refused at once, nothing is integrated
        rm.sweep(SOFT, x0, x0, t_end=1e4, dt=0.1, keep_every=1)
    with pytest.raises(rm.OutputTooLargeError, match="max_bytes = 1000"):
        rm.sweep(SOFT, x0[:100], x0[:100], t_end=1.0, dt=0.1, max_bytes=1000)


def test_ctrl_c_stops_a_long_sweep_within_a_second() -> None:
    code = (
        "import numpy as np, rollmotion as rm, sys\n"
        "m = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1, c3=-1))\n"
        "x = np.linspace(-0.5, 0.5, 10_000)\n"
        "print('started', flush=True)\n"
        "try:\n"
        "    rm.sweep(m, x, 0 * x, t_end=1e6, dt=0.01)  # hours of work\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True)\n"
    )
    run = run_and_interrupt(code, wait=0.5, timeout=10)
    assert run.stdout.splitlines()[0] == "started"
    assert run.stdout.splitlines()[1:] == ["interrupted"]
    elapsed = run.elapsed
    assert elapsed < 2.0, f"took {elapsed:.2f} s"  # typically 0.1 s; slack for a loaded machine


ANGLE = np.linspace(0, 70, 36)
GZ_SHIP = rm.Restoring.from_gz(ANGLE, 0.55 * np.sin(np.deg2rad(2.4 * ANGLE)), units="deg",
                               natural_frequency=1.0, gm=1.0)  # fmt: skip
UNEVEN = rm.Restoring.from_gz([0, 5, 10, 20, 30, 45, 60, 75], [0, 0.08, 0.17, 0.36, 0.5, 0.45,
                              0.2, -0.15], units="deg", natural_frequency=0.9)  # fmt: skip
NEW_TERMS = {
    "gz table": rm.RollModel(rm.Damping(0.05, 0.08), GZ_SHIP, rm.Harmonic(0.15, 0.9, 0.3)),
    "uneven table, mathieu": rm.RollModel(rm.Damping(0.05), UNEVEN, rm.Harmonic(0.1, 0.8),
                                          rm.Parametric(0.3, 1.8)),
    "mathieu": WAVE.replace(parametric_amplitude=0.3, parametric_frequency=1.9),
    "separate r1": rm.RollModel(rm.Damping(0.05), GZ_SHIP, None,
                                rm.Parametric(1.0, 1.7, 0.2, restoring=rm.Restoring(0.2, 0.1))),
    "three waves": rm.RollModel(rm.Damping(0.1, 0.05), rm.Restoring(1.0, -1.0),
                                rm.Harmonics([0.06, 0.05, 0.04], [0.7, 1.1, 0.3], [0, 1, 2])),
}  # fmt: skip


@pytest.mark.parametrize("name", NEW_TERMS)
def test_every_new_term_is_simulate_bit_for_bit(name: str) -> None:
    model = NEW_TERMS[name]
    x0, v0 = grid(9)
    r = rm.sweep(model, x0, v0, t_end=25.03, dt=0.02, capsize_angle=1.0, keep_every=5)
    assert r.capsized.sum() > 3 and (r.status == 0).sum() > 3
    for j in range(len(x0)):
        traj = rm.simulate(model, x0[j], v0[j], t_end=25.03, dt=0.02, capsize_angle=1.0)
        assert r.x_end[j] == traj.x[-1] and r.v_end[j] == traj.v[-1]
        assert r.max_abs_x[j] == np.abs(traj.x).max()
        assert r.status[j] == _rollcore.STATUS_NAMES.index(traj.status.value)
        if not traj.capsized:
            kept = rm.simulate(model, x0[j], v0[j], t_end=25.03, dt=0.02, keep_every=5)
            assert same_bits(r.x[j], kept.x) and same_bits(r.v[j], kept.v)
    for isa in rm.sweep_isas():
        for general in (False, True):
            out = _rollcore.sweep(
                model._core,
                x0,
                v0,
                t_end=25.03,
                dt=0.02,
                capsize_angle=1.0,
                isa=isa,
                general_kernel=general,
                threads=2,
                chunk_size=7,
            )
            assert same_bits(out.x_end, r.x_end) and same_bits(out.t_capsize, r.t_capsize)


@pytest.mark.parametrize(
    "names",
    [("frequency",), ("phase", "amplitude"), ("parametric_amplitude", "parametric_frequency",
     "parametric_phase"), ("d1", "c3", "frequency", "parametric_frequency")],
)  # fmt: skip
def test_values_per_trajectory_are_their_models_bit_for_bit(names: tuple[str, ...]) -> None:
    model = WAVE.replace(parametric_amplitude=0.2, parametric_frequency=1.8)
    x0, v0 = grid(7)
    rng = np.random.default_rng(11)
    ranges = {"frequency": (0.5, 1.3), "phase": (-3, 3), "amplitude": (0.0, 0.2),
              "parametric_amplitude": (0.0, 0.4), "parametric_frequency": (1.0, 2.6),
              "parametric_phase": (-1, 1), "d1": (0.05, 0.2), "c3": (-1.1, -0.8)}  # fmt: skip
    params = {n: rng.uniform(*ranges[n], x0.size) for n in names}
    r = rm.sweep(model, x0, v0, t_end=20.0, dt=0.02, capsize_angle=1.0, params=params)
    for j in range(x0.size):
        own = model.replace(**{n: float(params[n][j]) for n in names})
        traj = rm.simulate(own, x0[j], v0[j], t_end=20.0, dt=0.02, capsize_angle=1.0)
        assert r.x_end[j] == traj.x[-1] and r.capsized[j] == traj.capsized


def test_the_last_point_is_t_end_within_one_step() -> None:
    """Issue 8, item 4: the grid lands on t_end exactly, the tolerance relative to one step."""
    model = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0))
    traj = rm.simulate(model, 0.1, 0.0, t_end=1e6, dt=0.99999, keep_every=10**9)
    assert traj.t[-1] == 1e6 and traj.t_status == 1e6 and len(traj) == 2
    traj = rm.simulate(model, 0.1, 0.0, t_end=10_000.000995, dt=1e-3, keep_every=10**9)
    assert traj.t[-1] == 10_000.000995
    r = rm.sweep(model, [0.1], [0.0], t_end=10.000995, dt=1e-3, keep_every=1000)
    assert r.t is not None and r.t[-1] == 10.000995 and r.t[-2] == 10.0
    assert np.all(np.diff(r.t) > 0)


def test_a_long_decay_ends_at_zero_not_in_subnormals() -> None:
    """Issue 8, item 6: a decay that would end near 1e-320 ends at exactly 0 (the flush rule),
    so the kernel never computes with subnormal numbers."""
    model = rm.RollModel(rm.Damping(linear=0.5), rm.Restoring(c1=1.0, c3=-0.5))
    r = rm.sweep(model, np.full(200, 0.3), 0.0, t_end=3500.0, dt=0.05)
    assert np.all(r.x_end == 0) and np.all(np.signbit(r.x_end) == 0)
    traj = rm.simulate(model, 0.3, 0.0, t_end=3500.0, dt=0.05)
    assert traj.x[-1] == 0 and np.all((traj.x == 0) | (np.abs(traj.x) >= 2.2e-308))
    assert _rollcore.FLUSH_BELOW == 2.0**-256


def test_the_memory_guard_counts_from_shapes_before_any_copy() -> None:
    """Issue 8, item 9: a scalar x0 with a broadcast v0 of 1e9 states is refused at once from
    the shapes (converting it first would take 8 GB)."""
    huge = np.broadcast_to(np.float64(0.0), (10**9,))
    with pytest.raises(rm.OutputTooLargeError, match="33000000000 bytes"):
        rm.sweep(SOFT, 0.0, huge, t_end=1.0, dt=0.1)
    with pytest.raises(rm.OutputTooLargeError):
        rm.safe_basin(WAVE, (-1, 1), (-1, 1), n=(100_000, 100_000), t_end=1.0, dt=0.1)


def test_more_threads_than_chunks_change_nothing() -> None:
    """Issue 8, item 8: threads beyond the chunks (or 4 per processor) are not started."""
    x0, v0 = grid(10)
    assert_identical(rm.sweep(WAVE, x0, v0, t_end=5.0, dt=0.05, threads=10_000),
                     rm.sweep(WAVE, x0, v0, t_end=5.0, dt=0.05))  # fmt: skip


def test_constants_come_from_the_core() -> None:
    assert rm.SWEEP_PARAMS == rm._sweep.SWEEP_PARAMS == _rollcore.SWEEP_PARAMS
    assert "parametric_frequency" in rm.SWEEP_PARAMS
    assert tuple(s.value for s in rm.Status) == _rollcore.STATUS_NAMES
    assert rm._sweep.OUT_OF_RANGE == 3


def test_the_count_of_scalar_states_does_not_depend_on_the_order_of_params() -> None:
    """Audit core-cli item 9: only the first entry of params was looked at."""
    d2 = [0.1, 0.2, 0.3]
    first = rm.sweep(SOFT, 0.1, 0.0, t_end=1.0, dt=0.1, params={"d2": d2, "d1": 0.1})
    second = rm.sweep(SOFT, 0.1, 0.0, t_end=1.0, dt=0.1, params={"d1": 0.1, "d2": d2})
    assert len(first) == len(second) == 3
    assert_identical(first, second)
    for j, value in enumerate(d2):
        one = rm.simulate(SOFT.replace(d1=0.1, d2=value), 0.1, 0.0, t_end=1.0, dt=0.1)
        assert second.x_end[j] == one.x[-1]
    # all scalars: one trajectory
    assert len(rm.sweep(SOFT, 0.1, 0.0, t_end=1.0, dt=0.1, params={"d1": 0.1, "d2": 0.2})) == 1


# -- a step RK4 does not take (review 23: simulate warned, sweep did not) -------------------------
def _told(call):
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = call()
    told = [w for w in caught if issubclass(w.category, rm.RangeWarning)]
    assert all(w.filename == __file__ for w in told), [w.filename for w in told]
    return result, [str(w.message) for w in told]


def test_a_step_beyond_rk4s_stability_is_warned_of_for_the_stiffest_trajectory():
    """x'' + c1·x = 0 grows under RK4 for √c1·h > 2√2 (|R(iy)|² = 1 − y⁶/72 + y⁸/576), and an
    overdamped roll for d1·h beyond 2.785 on the real axis; the sweep is told as simulate is."""
    free = rm.RollModel(rm.Damping(linear=0.0), rm.Restoring(c1=1.0))
    x0 = np.full(3, 0.1)
    r, told = _told(lambda: rm.sweep(free, x0, 0.0, t_end=30.0, dt=3.0))
    assert len(told) == 1 and "beyond RK4's stability" in told[0]
    assert r.max_abs_x.max() > 1.0, "the growth the warning names"  # 0.1 rad grew
    # per trajectory: c1 up to 9 (ω0·h = 3 > 2.83) warns, up to 7.8 (2.79) does not
    for top, warned in ((9.0, 1), (7.8, 0)):
        params = {"c1": np.linspace(0.5, top, 3)}
        _, told = _told(lambda p=params: rm.sweep(free, x0, 0.0, t_end=10.0, dt=1.0, params=p))
        assert len(told) == warned, (top, told)
    # an overdamped roll: d1 = 10, k = 1, λ = −9.899 1/s, |λ|·h = 2.97 at h = 0.3 s
    params = {"d1": np.array([0.1, 1.0, 10.0])}
    _, told = _told(lambda: rm.sweep(free, x0, 0.0, t_end=3.0, dt=0.3, params=params))
    assert len(told) == 1 and "λ = -9.899" in told[0], told
    _, told = _told(lambda: rm.sweep(free, x0, 0.0, t_end=3.0, dt=0.25, params=params))
    assert told == []


def test_a_wave_frequency_the_step_does_not_resolve_is_warned_of():
    ship = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0), rm.Harmonic(0.1, 0.8))
    params = {"frequency": np.array([0.5, 6.0])}  # 6 rad/s at dt = 0.5 s: W·h = 3 > 2.83
    _, told = _told(lambda: rm.sweep(ship, np.zeros(2), 0.0, t_end=5.0, dt=0.5, params=params))
    assert len(told) == 1 and "does not resolve the frequency 6 rad/s" in told[0], told
    _, told = _told(lambda: rm.sweep(ship, np.zeros(2), 0.0, t_end=5.0, dt=0.4, params=params))
    assert told == []


# -- review 24: models RollModel.replace cannot rebuild, and split sweeps ------------------------
_ANGLE = np.linspace(0.0, 1.0, 8)
_GZ = rm.Restoring.from_gz(_ANGLE, np.sin(_ANGLE) * (1 - _ANGLE), natural_frequency=0.7)


@pytest.mark.parametrize(
    ("model", "params", "said"),
    [
        # a GZ table: W·h = 40·0.1 = 4 > 2.83
        (rm.RollModel(rm.Damping(linear=0.05), _GZ, rm.Harmonic(0.01, 0.5)),
         {"frequency": np.array([0.5, 40.0])}, "does not resolve the frequency 40 rad/s"),
        (rm.RollModel(rm.Damping(linear=0.05), _GZ, parametric=rm.Parametric(0.1, 0.5)),
         {"parametric_frequency": np.array([0.5, 40.0])}, "does not resolve the frequency 40"),
        # a separate R1, several wave components: √900·0.1 = 3 > 2.83
        (rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.5),
                      parametric=rm.Parametric(0.1, 0.5, 0.0, rm.Restoring(c1=0.2))),
         {"c1": np.array([0.5, 900.0])}, "beyond RK4's stability"),
        (rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.5),
                      rm.Harmonics((0.01, 0.01), (0.5, 0.7))),
         {"c1": np.array([0.5, 900.0])}, "beyond RK4's stability"),
    ],
)  # fmt: skip
def test_the_step_warning_covers_models_replace_cannot_rebuild(model, params, said):
    """Before review 24 the sweep built its stiffest trajectory with RollModel.replace, which
    refuses a GZ table, a separate R1 and several wave components, and so said nothing where
    simulate of that trajectory warns."""
    _, told = _told(lambda: rm.sweep(model, [0.01, 0.01], 0.0, t_end=1.0, dt=0.1, params=params))
    assert len(told) == 1 and said in told[0], told
    # the same dt for the softer trajectory alone: no warning
    first = {name: values[:1] for name, values in params.items()}
    _, told = _told(lambda: rm.sweep(model, [0.01], 0.0, t_end=1.0, dt=0.1, params=first))
    assert told == []


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        ({"x0": np.r_[np.zeros(13), np.nan, np.zeros(6)]}, "x0[13] = nan: must be finite"),
        ({"params": {"frequency": np.r_[np.ones(17), -2.0, np.ones(2)]}},
         "params['frequency'][17] = -2.0: a frequency must be >= 0"),
    ],
)  # fmt: skip
def test_a_split_sweep_names_the_callers_index(arguments, message):
    """A sweep split into blocks (a progress bar, a dask client) without a store let each block
    check its own slice, so trajectory 13 in blocks of 4 was named x0[1] (review 24)."""
    import re

    pytest.importorskip("tqdm")
    kwargs = {"x0": np.zeros(20), "v0": np.zeros(20), **arguments}
    with pytest.raises(rm.InvalidArgumentError, match="^" + re.escape(message)):
        rm.sweep(WAVE, t_end=1.0, dt=0.1, block_size=4, progress=True, **kwargs)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS caps memory on Linux")
@pytest.mark.parametrize("call", ["simulate", "sweep"])
def test_an_output_max_bytes_allows_but_memory_does_not_is_a_memory_error(call):
    """With max_bytes raised to 2**62, an output of 48 GB (simulate) or 16 GB (sweep's kept
    points) in a process capped at 3 GiB was a pyo3 PanicException, a BaseException that
    ``except Exception`` misses (rust-numpy panicked on numpy's NULL; review 24); the core now
    allocates through numpy, whose MemoryError is reworded with max_bytes."""
    script = (
        "import resource, rollmotion as rm, numpy as np\n"
        "resource.setrlimit(resource.RLIMIT_AS, (3 * 2**30, 3 * 2**30))\n"
        "ship = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=0.5))\n"
        "try:\n"
        + ("    rm.simulate(ship, 0.1, 0.0, t_end=1e6, dt=1e-3, max_bytes=2**62)\n"
           if call == "simulate" else
           "    rm.sweep(ship, np.zeros(1000), 0.0, t_end=1e3, dt=1e-3, keep_every=1,"
           " max_bytes=2**62)\n")
        + "except Exception as error:\n"
        "    print(type(error).__name__, str(error))\n"
    )  # fmt: skip
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120, env={**os.environ, "RAYON_NUM_THREADS": "1"})  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.startswith("MemoryError max_bytes = 4611686018427387904: the output is")


def test_a_capsize_angle_beyond_the_gz_table_is_warned_of():
    """The table ends at 60°: with capsize_angle 70° every ship that went over ended
    out_of_range and capsize_fraction said 0 without a word (review 24)."""
    angle = np.radians(np.arange(0.0, 61.0, 5.0))
    gz = 0.8 * np.sin(angle) * (1 - (angle / np.radians(50.0)) ** 2)
    ship = rm.RollModel(
        rm.Damping(linear=0.05), rm.Restoring.from_gz(angle, gz, natural_period=10.0)
    )
    x0 = np.radians([10.0, 55.0])
    with pytest.warns(
        rm.RangeWarning,
        match=r"capsize_angle = 1.22173 rad is at or beyond the GZ table's last angle 1.0472 rad",
    ):
        r = rm.sweep(ship, x0, 0.0, t_end=60.0, dt=0.05, capsize_angle=np.radians(70.0))
    assert r.capsize_fraction == 0.0 and r.status.tolist().count(3) == 1  # the warned case
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.RangeWarning)
        r = rm.sweep(ship, x0, 0.0, t_end=60.0, dt=0.05, capsize_angle=np.radians(50.0))
    assert r.capsize_fraction == 0.5
