"""The hostile suite: every public name of rollmotion called with hostile values (issue 8, item 18).

Each call must return a result that passes a cheap check of its own, or raise a
:class:`rm.RollMotionError` whose message names an argument; never anything else: no TypeError,
OverflowError, ZeroDivisionError, no RuntimeWarning or DeprecationWarning (they are errors here),
no hang (a watchdog fails a call after HANG_SECONDS), no crash. The values
(tests/hostile_values.py): nan, ±inf, -0.0, 1e308, subnormals, huge integers (2**64, 10**400),
wrong types (None, strings, bools, complex, lists, dicts), 0-d and 2-d arrays, float32,
non-contiguous, big-endian and read-only arrays, pandas Series, object arrays of huge integers,
empty arrays, bad paths.

How to add a public function (a few lines)
------------------------------------------
Add an entry to ``REGISTRY``: the public name (as in ``rm.__all__``, or ``"module.function"``, or
``"Class.method"``) -> ``Case(call, args, check)``. ``args`` maps each argument of ``call`` to
``Arg(sane, hostile)``: ``sane`` draws values that work and keep the call to milliseconds,
``hostile`` the values to refuse. Each example makes none, one or two arguments hostile and the
others sane. ``check(result, kwargs)`` asserts what a result must satisfy (cheap: x(0) = x0, a
status consistent with the values, a sweep equal to simulate on a sample). ``names`` lists other
words an error may name (a model's fields); ``weight`` scales the examples of a costly call.
Names that are not callables (exceptions, constants, plain records) go into ``EXEMPT`` with a
reason; test_every_public_name_is_registered fails for a public name in neither.

A bug of another area that is not fixed yet goes into ``KNOWN`` (the entry, the exception or
warning, a pattern of its message, and who fixes it): the suite tolerates exactly that, and says
so; remove the line with the fix.

Running
-------
``pytest tests/test_hostile.py``: the hypothesis profile "hostile-ci", derandomized, 6760
examples over 79 entries in about half a minute. ``pytest -m hostile_long tests/test_hostile.py``
(or ``ROLLMOTION_HOSTILE=long pytest tests/test_hostile.py``) runs 1e5 examples, randomized
(profile "hostile-long"). RuntimeWarnings are errors inside every call whatever ``-W`` says.
"""

from __future__ import annotations

import math
import os
import re
import resource
import signal
import tempfile
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import rollmotion as rm
from hostile_values import (
    hostile_array,
    hostile_components,
    hostile_count,
    hostile_duration,
    hostile_flag,
    hostile_int,
    hostile_max_bytes,
    hostile_model,
    hostile_path,
    hostile_real,
    hostile_step,
    hostile_text,
    sane_array,
    sane_grid,
    sane_model,
    sane_wave_model,
)
from rollmotion.models import COEFFICIENTS

# what -W error::RuntimeWarning would do, for the module's own set-up and checks too
pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

_MODES = set(os.environ.get("ROLLMOTION_HOSTILE", "").split(","))
LONG = "long" in _MODES
# ROLLMOTION_HOSTILE=triage (or long,triage): no shrinking, the first failure of each entry, fast
TRIAGE = "triage" in _MODES
CI_EXAMPLES = 100  # per entry of weight 1: about 3000 in all
LONG_EXAMPLES = 100_000  # in all, shared by the entries by weight
HANG_SECONDS = 30.0  # a call this long is a hang (the sane values take milliseconds)
# A call may take this much more address space; beyond it an allocation raises MemoryError (a
# finding: a request that is not refused from its size) instead of exhausting the machine.
MEMORY_HEADROOM = 4 << 30
N = 6  # trajectories of a sane sweep

SANE_FLOAT = st.floats(-1.0, 1.0)
MODEL_NAMES = ("model", "damping", "restoring", "forcing", *COEFFICIENTS, "linear", "quadratic",
               "cubic", "square")  # fmt: skip
_SCRATCH = Path(tempfile.mkdtemp(prefix="rollmotion-hostile-"))
_counter = iter(range(10**9))


@dataclass(frozen=True)
class Arg:
    """Values of one argument: those that work, and the hostile ones."""

    sane: st.SearchStrategy[Any]
    hostile: st.SearchStrategy[Any]


@dataclass(frozen=True)
class Case:
    """How to call one public name with hostile values, and what its result must satisfy."""

    call: Callable[..., Any]
    args: Mapping[str, Arg]
    check: Callable[[Any, dict[str, Any]], None] = lambda result, kwargs: None
    names: tuple[str, ...] = ()
    weight: float = 1.0
    min_hostile: int = 0
    #: Other exceptions that are a clear answer here (OSError for a file that cannot be read).
    allowed: tuple[type[BaseException], ...] = ()


def expect(ok: object, what: object = "") -> None:
    """An AssertionError (which ``KNOWN`` can match) unless ``ok``."""
    if not ok:
        raise AssertionError(str(what))


def fresh_path(suffix: str = "") -> Path:
    return _SCRATCH / f"{next(_counter)}{suffix}"


def optional(strategy: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    return st.one_of(st.none(), strategy)


# -- checks of results ---------------------------------------------------------------------------
def check_trajectory(traj: rm.Trajectory, kw: dict[str, Any]) -> None:
    n = len(traj.t)
    assert n >= 1 and all(len(c) == n for c in traj.columns().values())
    assert traj.t[0] == 0.0 and traj.x[0] == float(kw["x0"]) and traj.v[0] == float(kw["v0"])
    assert np.all(np.diff(traj.t) > 0)
    t_end, angle = float(kw["t_end"]), kw.get("capsize_angle")
    if traj.status is rm.Status.COMPLETED:
        assert np.isfinite(traj.x).all() and np.isfinite(traj.v).all()
        assert abs(traj.t[-1] - t_end) <= 1e-9 * max(1.0, t_end), f"ends at {traj.t[-1]!r}"
        assert traj.t_status == traj.t[-1], f"t_status {traj.t_status!r} != t[-1] {traj.t[-1]!r}"
        if angle is not None:
            top = float(np.max(np.abs(traj.x)))
            assert top <= float(angle), f"completed beyond the capsize angle: max |x| = {top!r}"
    elif traj.status is rm.Status.CAPSIZED:
        assert angle is not None and abs(traj.x[-1]) > float(angle)
        assert 0.0 <= traj.t_status <= t_end
        assert np.isfinite(traj.t_capsize)
    else:
        assert traj.status is rm.Status.NON_FINITE
    model = traj.model
    finite = np.isfinite(traj.x) & np.isfinite(traj.v)
    with np.errstate(all="ignore"):
        np.testing.assert_allclose(traj.restoring[finite], model.restoring_moment(traj.x[finite]),
                                   rtol=1e-12, atol=1e-300)  # fmt: skip


def _model_of(model: rm.RollModel, params: Mapping[str, Any] | None, j: int) -> rm.RollModel:
    if not params:
        return model
    return model.replace(  # a 0-d array is one value for every trajectory
        **{name: float(np.asarray(a, dtype=float).reshape(-1)[j if np.ndim(a) else 0])
           for name, a in params.items()}
    )  # fmt: skip


def check_sweep(result: rm.SweepResult, kw: dict[str, Any]) -> None:
    n = len(result)
    assert all(
        len(a) == n for a in (result.max_abs_x, result.t_capsize, result.x_end, result.v_end)
    )
    assert set(np.unique(result.status).tolist()) <= {0, 1, 2}
    assert np.array_equal(np.isfinite(result.t_capsize), result.capsized)
    if n == 0:
        return
    x0 = np.broadcast_to(np.asarray(kw["x0"], dtype=float).ravel(), (n,))
    v0 = np.broadcast_to(np.asarray(kw["v0"], dtype=float).ravel(), (n,))
    for j in sorted({0, n - 1}):  # the sweep is simulate, bit for bit, on a sample
        model = _model_of(kw["model"], kw.get("params"), j)
        one = rm.simulate(model, x0[j], v0[j], t_end=kw["t_end"], dt=kw["dt"],
                          capsize_angle=kw.get("capsize_angle"))  # fmt: skip
        status = {"completed": 0, "capsized": 1, "non_finite": 2}[one.status.value]
        assert result.status[j] == status, (j, result.status[j], one.status)
        assert result.x_end[j] == one.x[-1] and result.v_end[j] == one.v[-1]
        if status != 2:
            assert result.max_abs_x[j] == np.max(np.abs(one.x))


def check_series(series: rm.HpmSeries, kw: dict[str, Any]) -> None:
    """x(0) = x0 and x'(0) = v0, to 1e-9 or to what the series accepts of its own error without
    a ConvergenceWarning (rtol of the amplitude: a series whose huge terms cancel at t = 0 says
    so when it is built, and the caller above then skips this check)."""
    x0, v0 = float(kw["x0"]), float(kw["v0"])
    x, v = float(series.x(0.0)), float(series.v(0.0))
    own = series.error_estimate(0.0)
    accepted = own.rtol * own.amplitude
    assert abs(x - x0) <= max(1e-9 * max(1.0, abs(x0)), accepted), f"x(0) = {x!r} for x0 = {x0!r}"
    omega = math.sqrt(series.model.restoring.c1)
    assert abs(v - v0) <= max(1e-9 * max(1.0, abs(v0), abs(x0)), omega * accepted), (
        f"v(0) = {v!r} for v0 = {v0!r}"
    )


def check_model(model: rm.RollModel, kw: dict[str, Any]) -> None:
    values = model.coefficients()
    assert all(type(v) is float and math.isfinite(v) for v in values.values())
    assert rm.RollModel.from_coefficients(**values) == model


def check_fields_finite(obj: Any, kw: dict[str, Any]) -> None:
    assert all(type(getattr(obj, k)) is float and math.isfinite(getattr(obj, k)) for k in kw)


def check_decay(decay: Any, kw: dict[str, Any]) -> None:
    t = np.asarray(kw["t"], dtype=float)
    assert t[0] <= decay.t_start <= t[-1]
    assert np.all((decay.peak_times >= t[0]) & (decay.peak_times <= t[-1]))
    assert np.all(np.diff(decay.peak_times) > 0)
    assert decay.damped_period > 0 and math.isfinite(decay.damping_ratio)


def check_fit(fit: rm.DecayFit, kw: dict[str, Any]) -> None:
    assert all(math.isfinite(v) for v in fit.coefficients.values())
    assert math.isfinite(fit.rms) and fit.rms >= 0 and fit.model.restoring.c1 > 0


def check_basin(basin: rm.SafeBasin, kw: dict[str, Any]) -> None:
    nx, nv = (int(k) for k in kw["n"])
    assert basin.safe.shape == (nv, nx) and 0.0 <= basin.safe_fraction <= 1.0
    one = rm.simulate(kw["model"], basin.x[0], basin.v[0], t_end=kw["t_end"], dt=kw["dt"],
                      capsize_angle=basin.capsize_angle)  # fmt: skip
    assert basin.safe[0, 0] == (one.status is rm.Status.COMPLETED)


def check_moment(result: Any, kw: dict[str, Any]) -> None:
    assert isinstance(result, np.ndarray) and result.dtype == np.float64


# -- sane values that are reused -----------------------------------------------------------------
def _record(noise: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    true = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.1), rm.Restoring(c1=1.0, c3=-0.3))
    decay = rm.simulate(true, 0.3, 0.0, t_end=40.0, dt=0.05)
    x = decay.x + noise * np.random.default_rng(1).standard_normal(decay.x.size)
    return decay.t, x


T_REC, X_REC = _record()
SERIES = rm.hpm(rm.paper.example1().model, 1.0, 0.0, order=2)
DECAY = rm.decay.analyze(T_REC, X_REC)
FIT = rm.identify(T_REC, X_REC)
FORCED_SOFT = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, -1.0), rm.Harmonic(0.05, 0.85))
BASIN = rm.safe_basin(FORCED_SOFT, (-1, 1), (-1, 1), n=(3, 3), t_end=2.0, dt=0.1)
_DUFFING = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, 0.3), rm.Harmonic(0.3, 1.0))
CURVE = rm.frequency_response(_DUFFING, (0.5, 2.0), harmonics=5, tol=1.0)
RESPONSE_SWEEP = rm.response_sweep(_DUFFING, [0.8, 1.3, 1.6], t_end=300.0, dt=0.1)
CSV = _SCRATCH / "decay.csv"
CSV.write_text("time,phi\n" + "".join(f"{t!r},{x!r}\n" for t, x in zip(T_REC, X_REC)))
IKEDA_SHIP = {"lpp": 230.0, "beam": 32.2, "draft": 10.8, "cb": 0.651, "cmid": 0.985, "kg": 14.37,
              "natural_frequency": 2 * math.pi / 29.0, "amplitude": 0.1,
              "bilge_keel_length": 36.0, "bilge_keel_breadth": 0.6}  # fmt: skip
IKEDA_HULL = {"beam_draft": 2.98, "cb": 0.651, "cmid": 0.985, "og_draft": -0.33,
              "omega_hat": 0.27, "amplitude": 0.1}  # fmt: skip


# -- waves: sane seas, seaways and sweeps, built once (a few ms) ---------------------------------
W = rm.waves
GRID = np.linspace(0.2, 2.5, 40)  # rad/s: Tp = 10 s has ωp = 0.63; every sane spectrum has it
SHIP = rm.RollModel(rm.Damping(0.03, 0.1), rm.Restoring(0.4, -0.5))
GZ_SHIP = rm.RollModel(
    rm.Damping(0.05),
    rm.Restoring.from_gz([0.0, 0.3, 0.6, 0.9], [0.0, 0.2, 0.3, 0.25], natural_frequency=0.6),
)
SPECTRA = (
    W.jonswap(9.0, 10.0, frequency=GRID),
    W.pierson_moskowitz(4.0, 8.0, frequency=GRID),
    W.Spectrum.from_arrays(GRID, np.exp(-((GRID - 0.7) ** 2) / 0.02)),  # m²·s/rad
)
EXCITATIONS = (
    W.beam_sea(SPECTRA[0], SHIP, effective_slope=0.8),
    W.beam_sea(SPECTRA[1], GZ_SHIP),
    W.excitation(SPECTRA[2], 0.05 * (1.0 + 0.5j * GRID)),  # M(ω) given: no k0
)
_EXC = EXCITATIONS[0]
SEAWAYS = (
    W.Seaway(_EXC, seed=1, components=20),
    W.Seaway(_EXC, seed=2**64 - 1, components=20, duration=80.0, amplitudes="rayleigh",
             warmup=2.0, evaluation="direct"),
    W.Seaway(EXCITATIONS[2], seed=0, components=1),
)  # fmt: skip
REALISATION = SEAWAYS[0].realisation(3, duration=100.0)
LINEAR = W.linear_response(SHIP, _EXC)
#: Excitations that are not one: a wave spectrum, one without energy, other objects.
NOT_EXCITATIONS = st.one_of(
    hostile_model, st.sampled_from([SPECTRA[0], W.Excitation(GRID, np.zeros(40)), LINEAR, GRID])
)


def _sea_sweep(model: rm.RollModel, seaway: Any, n: int, **kw: Any) -> rm.SweepResult:
    x0 = np.linspace(-0.2, 0.2, n)
    return rm.sweep(model, x0, 0.0, dt=0.1, sea=seaway, **kw)


# small SweepResults, each a few ms: the inputs of the statistics of rm.waves
SWEEPS = {
    "sea": _sea_sweep(SHIP, SEAWAYS[0], 8, t_end=120.0, capsize_angle=0.7, keep_every=5),
    "sea, no capsize angle": _sea_sweep(SHIP, SEAWAYS[0], 6, t_end=60.0, keep_every=3),
    "sea, not kept": _sea_sweep(SHIP, SEAWAYS[1], 5, t_end=80.0, capsize_angle=0.7),
    "sea, GZ": _sea_sweep(GZ_SHIP, W.Seaway(EXCITATIONS[1], seed=5, components=10), 4,
                          t_end=50.0, capsize_angle=0.85, keep_every=2),
    "no sea": rm.sweep(FORCED_SOFT, np.linspace(-1.2, 1.2, 7), 0.0, t_end=30.0, dt=0.1,
                       capsize_angle=1.0, keep_every=4),
    "diverging": rm.sweep(rm.RollModel(rm.Damping(-2.0), rm.Restoring(1.0, 5.0)),
                          np.array([0.5, 1.0, 0.0]), 0.0, t_end=200.0, dt=0.1,
                          capsize_angle=1e100, keep_every=10),  # overflows first
    "out of range": rm.sweep(GZ_SHIP, np.array([0.1, 0.8, 0.95]), 0.0, t_end=50.0, dt=0.1,
                             capsize_angle=1.2, keep_every=5),
    "all capsized": rm.sweep(SHIP, np.array([0.95, -0.99]), 0.0, t_end=20.0, dt=0.1,
                             capsize_angle=0.9, keep_every=1),
    "uneven last step": _sea_sweep(SHIP, SEAWAYS[0], 3, t_end=20.05, keep_every=7),
}  # fmt: skip
#: What the statistics must refuse: no trajectories, too short, other results, not results.
NOT_SWEEPS = st.sampled_from([
    rm.sweep(SHIP, np.zeros(0), 0.0, t_end=10.0, dt=0.1, capsize_angle=0.7, keep_every=2,
             sea=SEAWAYS[0]),
    rm.sweep(SHIP, np.zeros(3), 0.0, t_end=0.5, dt=0.1, capsize_angle=0.7, keep_every=1,
             sea=SEAWAYS[0]),
    rm.sweep(SHIP, np.zeros(2), 0.0, t_end=0.0, dt=0.1, sea=SEAWAYS[0]),
    rm.sweep(SHIP, np.zeros(2), 0.0, t_end=10.0, dt=0.1),
    rm.simulate(SHIP, 0.1, 0.0, t_end=20.0, dt=0.1, capsize_angle=0.7),
    rm.simulate(SHIP, 0.95, 0.0, t_end=20.0, dt=0.1, capsize_angle=0.9),
    DECAY, LINEAR, REALISATION, SEAWAYS[0], None, 3, "result", [0.1, 0.2], {"status": [0]},
    np.zeros(4), object(),
])  # fmt: skip


# -- waves: checks of results --------------------------------------------------------------------
def _is_flag(value: object) -> bool:
    return isinstance(value, (bool, np.bool_))


def _keyable(obj: Any) -> None:
    """A sweep store can key on ``obj`` (its description by the store's ``canonical``)."""
    from rollmotion._store import canonical

    try:
        canonical(obj)
    except TypeError as err:
        raise AssertionError(f"a sweep store cannot key on it: TypeError: {err}") from None


def _shown(obj: Any) -> None:
    """``repr(obj)`` is a string, and raises nothing."""
    try:
        text = repr(obj)
    except Exception as err:
        raise AssertionError(f"repr: {type(err).__name__}: {err}") from None
    expect(isinstance(text, str), type(text))


def check_spectrum(s: Any, kw: dict[str, Any] | None = None) -> None:
    """A valid density on a valid grid, whose moments and periods are what they say."""
    expect(isinstance(s, W.Spectrum), type(s).__name__)
    w, d = s.frequency, s.density
    expect(w.dtype == d.dtype == np.float64 and w.ndim == d.ndim == 1, (w.dtype, d.dtype))
    expect(len(w) == len(d) >= 2 and not w.flags.writeable and not d.flags.writeable, len(w))
    expect(np.all(np.isfinite(w)) and np.all(np.isfinite(d)), "not finite")
    expect(w[0] >= 0 and np.all(np.diff(w) > 0) and np.all(d >= 0), "grid or density")
    m0 = s.m0
    expect(math.isfinite(m0) and m0 >= 0, f"m0 = {m0!r}")
    expect(isinstance(s.quantity, str) and isinstance(s.unit, str),
           f"quantity = {s.quantity!r}, unit = {s.unit!r}: not strings")  # fmt: skip
    _keyable(s)
    _shown(s)
    if m0 > 0:
        expect(s.hs == 4.0 * math.sqrt(m0), f"hs = {s.hs!r}")
        for name in ("tp", "tz", "t1"):
            value = getattr(s, name)
            # inf: the energy at ω = 0 (or at a frequency so small that 2π/ω overflows)
            expect(value > 0 and (math.isfinite(value) or w[0] < 1e-300), f"{name} = {value!r}")


def check_parametric_spectrum(s: Any, kw: dict[str, Any], shape: str) -> None:
    """A spectrum of jonswap or pierson_moskowitz: its parameters, its grid, a RangeWarning iff
    the grid's own Hs is more than 1 % off, and on the default grid DNV's closed forms."""
    check_spectrum(s)
    hs, tp = float(kw["hs"]), float(kw["tp"])
    expect(s.parameters["hs"] == hs and s.parameters["tp"] == tp, s.parameters)
    if kw["frequency"] is None:
        expect(np.array_equal(s.frequency, W.default_frequencies(tp)), "not the default grid")
    grid_hs = 4.0 * math.sqrt(float(np.trapezoid(s.density, s.frequency)))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        getattr(W, shape)(**kw)
    warned = any(issubclass(c.category, rm.RangeWarning) for c in caught)
    off = abs(grid_hs / hs - 1.0) > 0.01
    expect(warned == off, f"Hs over the grid {grid_hs!r} for hs = {hs!r}: warned {warned}")
    if kw["frequency"] is None and (shape == "pierson_moskowitz" or kw["gamma"] == 1.0):
        # Tz = Tp·(5π/4)^(-1/4) of the closed form, with the tail the moments add
        expect(abs(s.tz / tp / (1.25 * math.pi) ** -0.25 - 1.0) < 1e-3, f"tz = {s.tz!r}")


def check_excitation(e: Any, kw: dict[str, Any]) -> None:
    check_spectrum(e)
    expect(isinstance(e, W.Excitation), repr(e))
    expect(e.wave is None or isinstance(e.wave, W.Spectrum), f"wave = {e.wave!r}")


def check_beam_sea(e: Any, kw: dict[str, Any]) -> None:
    check_excitation(e, kw)
    w, k0 = kw["spectrum"].frequency, W.restoring_stiffness(kw["model"])
    r, g = float(kw["effective_slope"]), float(kw["gravity"])
    expect(np.array_equal(e.frequency, w) and e.parameters["k0"] == k0, e.parameters)
    # S_F = (k0·r·ω²/g)²·S (DNV's beam sea of one degree of freedom)
    np.testing.assert_allclose(
        e.density, (k0 * r * w**2 / g) ** 2 * kw["spectrum"].density, rtol=1e-12, atol=0
    )


def check_moment_spectrum(e: Any, kw: dict[str, Any]) -> None:
    check_excitation(e, kw)
    w = kw["spectrum"].frequency
    m = kw["moment"](w) if callable(kw["moment"]) else kw["moment"]
    expect(np.array_equal(e.frequency, w), "grid")
    m = np.asarray(m, dtype=np.complex128)  # as floats: |M|² of an int64 wraps
    np.testing.assert_allclose(e.density, np.abs(m) ** 2 * kw["spectrum"].density, rtol=1e-12)


def check_encounter(we: Any, kw: dict[str, Any]) -> None:
    expect(_is_flag(kw["signed"]), f"accepted signed = {kw['signed']!r}")
    arrays = [np.asarray(kw[k], dtype=float) for k in ("wave_frequency", "speed", "heading")]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    expect(np.shape(we) == shape and (shape or isinstance(we, float)), f"shape {np.shape(we)}")
    we = np.asarray(we)
    expect(np.all(np.isfinite(we)) and (kw["signed"] or np.all(we >= 0)), repr(we))
    w, u, _ = np.broadcast_arrays(*arrays)
    expect(np.all(we[u == 0] == w[u == 0]), "at zero speed ωe = ω")  # no speed, no Doppler


def check_encountered(met: Any, kw: dict[str, Any]) -> None:
    check_spectrum(met)
    source = kw["spectrum"]
    expect(type(met) is type(source), f"{type(met)} from {type(source)}")
    expect(met.parameters["speed"] == float(kw["speed"]), repr(met.parameters))
    if kw["frequency"] is None:  # the default grid holds all the energy met
        variance = float(np.trapezoid(source.density, source.frequency))
        np.testing.assert_allclose(met.m0, variance, rtol=1e-9)


def check_oblique_sea(met: Any, kw: dict[str, Any]) -> None:
    check_excitation(met, kw)
    sin2 = math.sin(math.radians(math.fmod(kw["heading"], 360.0))) ** 2  # exact turns
    beam = W.beam_sea(kw["spectrum"], kw["model"], effective_slope=kw["effective_slope"],
                      gravity=kw["gravity"])  # fmt: skip
    np.testing.assert_allclose(met.m0, beam.m0 * sin2, rtol=1e-9)  # S_e dωe = S dω


def check_spreading(r: Any, kw: dict[str, Any]) -> None:
    theta, weight = r
    expect(len(theta) == len(weight) == int(kw["directions"]), f"{len(theta)} directions")
    expect(np.all(np.abs(theta) < 90.0) and np.all(weight >= 0), repr(theta))
    np.testing.assert_allclose(weight.sum(), 1.0, rtol=1e-12)


def check_short_crested(met: Any, kw: dict[str, Any]) -> None:
    check_excitation(met, kw)
    expect(met.parameters["spreading"] == float(kw["spreading"]), repr(met.parameters))


def check_seaway(sea: Any, kw: dict[str, Any]) -> None:
    n = sea.n_components
    expect(type(n) is int and 1 <= n <= 10**6 and type(sea.seed) is int, (n, sea.seed))
    expect(n == (100 if kw["components"] is None else int(kw["components"])), n)
    expect(sea.tile_bytes > 0, sea.tile_bytes)
    _shown(sea)
    expect(sea.duration is None or (type(sea.duration) is float and sea.duration > 0))
    expect(type(sea.warmup) is float and sea.warmup >= 0, sea.warmup)
    _keyable(sea)


def check_plan(plan: Any, kw: dict[str, Any]) -> None:
    ratio, taps, bound = plan["ratio"], plan["taps"], plan["bound"]
    expect(ratio >= 1 and ratio == int(ratio) and taps >= 0 and taps == int(taps), plan)
    expect(math.isfinite(bound) and bound >= 0, plan)


def check_components(a: Any, w: Any, p: Any, excitation: Any, n: int, kind: str) -> None:
    """N components drawn from S_F: amplitudes of mean square 2·m0/N, frequencies on the grid
    and increasing (one per bin of equal energy), phases in [0, 2π)."""
    expect(a.shape[-1] == w.shape[-1] == p.shape[-1] == n, (a.shape, w.shape, p.shape))
    expect(np.all(np.isfinite(a)) and np.all(a >= 0), "amplitude")
    grid = excitation.frequency
    expect(np.all((w >= grid[0]) & (w <= grid[-1])), "frequency off the grid")
    expect(np.all(np.diff(w, axis=-1) >= 0), "frequencies not one per bin")
    expect(np.all((p >= 0) & (p < 2 * math.pi)), "phase")
    if kind == "equal":
        np.testing.assert_allclose(a, math.sqrt(2.0 * excitation.m0 / n), rtol=1e-12)


def _n(kw: dict[str, Any]) -> int:
    return 100 if kw.get("components") is None else int(kw["components"])


def check_draw(result: Any, kw: dict[str, Any]) -> None:
    check_components(*result, kw["excitation"], _n(kw), kw["amplitudes"])


def check_realisations(result: Any, kw: dict[str, Any]) -> None:
    a, w, p = result
    count = int(kw["count"])
    expect(a.shape == w.shape == p.shape == (count, _n(kw)), a.shape)
    check_components(a, w, p, kw["excitation"], _n(kw), kw["amplitudes"])
    one = W.draw_components(
        kw["excitation"],
        seed=kw["seed"],
        index=int(kw["first"]) + count - 1,
        components=kw["components"],
        amplitudes=kw["amplitudes"],
    )
    expect(all(np.array_equal(x[-1], y) for x, y in zip(result, one)), "the last row")


def check_realisation(real: Any, kw: dict[str, Any]) -> None:
    expect(isinstance(real, W.Realisation), repr(real))
    expect(real.index == int(kw["index"]) and real.duration == float(kw["duration"]))
    check_components(
        real.amplitude, real.frequency, real.phase, kw["excitation"], _n(kw), kw["amplitudes"]
    )
    expect(_is_flag(kw["check"]), f"accepted check = {kw['check']!r}")


def check_seaway_realisation(real: Any, kw: dict[str, Any]) -> None:
    sea = kw["seaway"]
    duration = sea.duration if kw["duration"] is None else kw["duration"]
    check_realisation(
        real,
        {
            "excitation": sea.excitation,
            "components": sea.components,
            "amplitudes": sea.amplitudes,
            "index": kw["index"],
            "duration": duration,
            "check": kw["kwargs"].get("check", True),
        },
    )


def check_linear(r: Any, kw: dict[str, Any]) -> None:
    expect(isinstance(r, W.LinearResponse), repr(r))
    for name in ("damping", "stiffness", "roll_rms", "velocity_rms"):
        value = getattr(r, name)
        expect(type(value) is float and math.isfinite(value) and value >= 0, f"{name} {value!r}")
    expect(r.damping > 0 and r.stiffness > 0, repr(r))  # rms 0 in a sea without energy
    expect(math.isfinite(r.integration_error) and r.integration_error >= 0, r.integration_error)
    check_spectrum(r.spectrum)


def check_equivalent(r: Any, kw: dict[str, Any]) -> None:
    check_linear(r, kw)
    expect(1 <= r.iterations <= int(kw["max_iter"]), r.iterations)
    expect(r.converged == (r.change < float(kw["tol"])), (r.converged, r.change))
    expect(_is_flag(kw["strict"]), f"accepted strict = {kw['strict']!r}")


def check_estimate(e: Any, kw: dict[str, Any], probability: bool = False) -> None:
    expect(isinstance(e, W.Estimate), repr(e))
    values = (e.low, e.value, e.high, e.exposure)
    expect(all(math.isfinite(v) for v in values), repr(e))
    expect(0.0 <= e.low <= e.value <= e.high and e.exposure > 0, repr(e))
    expect(not probability or e.high <= 1.0, repr(e))
    expect(e.confidence == float(kw["confidence"]), e.confidence)


def _events(result: Any) -> int:
    return int(np.count_nonzero(np.asarray(result.status) != 0))


def check_capsize_probability(e: Any, kw: dict[str, Any]) -> None:
    check_estimate(e, kw, probability=True)
    n = len(kw["result"])
    expect(e.count == _events(kw["result"]) and e.exposure == n, repr(e))
    expect(e.value == e.count / n and (e.count > 0) == (e.low > 0), repr(e))


def check_exceedance(e: Any, kw: dict[str, Any]) -> None:
    theta = np.asarray(kw["thresholds"], dtype=float).ravel()
    expect(isinstance(e, W.Exceedance) and e.trials == len(kw["result"]), repr(e))
    arrays = (e.threshold, e.probability, e.low, e.high, e.count)
    expect(all(a.shape == theta.shape for a in arrays), [a.shape for a in arrays])
    expect(np.all(np.isfinite(e.low)) and np.all(np.isfinite(e.high)), repr(e))
    expect(
        np.all((e.low >= 0) & (e.low <= e.probability) & (e.probability <= e.high) & (e.high <= 1)),
        repr(e),
    )
    order = np.argsort(theta, kind="stable")
    expect(np.all(np.diff(e.count[order]) <= 0), "more exceedances of a higher threshold")
    expect(np.all(e.count >= _events(kw["result"])), "a capsize exceeds every threshold")


def check_interval(result: Any, kw: dict[str, Any]) -> None:
    low, high = (np.asarray(x, dtype=float) for x in result)
    k = np.asarray(kw["k"], dtype=float)
    n = np.asarray(kw["n"], dtype=float)
    shape = np.broadcast_shapes(k.shape, n.shape)
    expect(low.shape == high.shape == shape, (low.shape, high.shape, shape))
    expect(np.all(np.isfinite(low)) and np.all(np.isfinite(high)), f"{low}, {high}: not finite")
    with np.errstate(all="ignore"):
        p = k / n
    expect(np.all((low >= 0) & (high <= 1)), f"low {low}, high {high}: not in [0, 1]")
    expect(np.all((low <= p) & (p <= high)), f"k/n = {p} outside [{low}, {high}]")
    expect(np.all((low == 0) == (k == 0)) and np.all((high == 1) == (k == n)), (low, high))


def check_garwood(result: Any, kw: dict[str, Any]) -> None:
    low, high = result
    k = float(kw["k"])
    expect(type(low) is float and type(high) is float, result)
    expect(math.isfinite(high) and 0 <= low <= k <= high and (low == 0) == (k == 0), result)


def check_roll_spectrum(s: Any, kw: dict[str, Any]) -> None:
    check_spectrum(s)
    expect(s.frequency[0] == 0 and s.parameters["trajectories"] >= 1, s.parameters)


def check_significant(e: Any, kw: dict[str, Any]) -> None:
    expect(isinstance(e, W.Estimate) and e.count >= 2, repr(e))
    expect(all(math.isfinite(v) for v in (e.low, e.value, e.high)), repr(e))
    expect(e.value >= 0 and e.low <= e.value <= e.high, repr(e))


def check_sea_sweep(result: rm.SweepResult, kw: dict[str, Any]) -> None:
    """Lengths and statuses; trajectory j (first and last) is simulate of realisation j's
    harmonics: bit for bit with evaluation="direct", within 1e-9 with "interpolated"."""
    import dataclasses

    if kw["sea"] is None:  # a sweep without a seaway
        check_sweep(result, kw)
        return
    n = len(result)
    expect(result.roll_rms is not None and len(result.roll_rms) == n, "roll_rms")
    expect(set(np.unique(result.status).tolist()) <= {0, 1, 2}, result.status)
    sea, t_end = kw["sea"], float(kw["t_end"])
    x0 = np.broadcast_to(np.asarray(kw["x0"], dtype=float).ravel(), (n,))
    v0 = np.broadcast_to(np.asarray(kw["v0"], dtype=float).ravel(), (n,))
    direct = sea.evaluation == "direct"
    for j in sorted({0, n - 1} if n else set()):
        real = sea.realisation(j, duration=max(t_end, 1.0), check=False)
        params = {k: np.broadcast_to(np.asarray(v, dtype=float), (n,))
                  for k, v in (kw["params"] or {}).items()}  # fmt: skip
        model = _model_of(kw["model"], params, j)
        one = rm.simulate(
            dataclasses.replace(model, forcing=real.harmonics),
            x0[j],
            v0[j],
            t_end=t_end,
            dt=kw["dt"],
            capsize_angle=kw["capsize_angle"],
        )
        status = {"completed": 0, "capsized": 1, "non_finite": 2}[one.status.value]
        if not direct and status != result.status[j]:
            continue  # a trajectory that grazes the capsize angle may go either way
        expect(result.status[j] == status, (j, result.status[j], one.status))
        if status != 0:
            continue
        kept = one.x[one.t >= sea.warmup]
        rms = math.sqrt(float(np.mean(kept**2))) if kept.size else math.nan
        if direct:
            expect(result.x_end[j] == one.x[-1] and result.v_end[j] == one.v[-1], j)
        else:
            scale = 1e-9 * max(1.0, float(np.max(np.abs(one.x))))
            expect(abs(result.x_end[j] - one.x[-1]) <= scale, (result.x_end[j], one.x[-1]))
        if kept.size:
            expect(abs(result.roll_rms[j] - rms) <= 1e-9 * max(rms, 1e-12), (result.roll_rms, rms))
    if kw["store"] is not None:  # a second run resumes from the store: the same numbers
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", rm.RangeWarning)  # it warned the first time
            again = rm.sweep(**kw)
        expect(
            all(
                np.array_equal(a, b, equal_nan=True)
                for a, b in zip(result.arrays().values(), again.arrays().values())
            ),
            "store",
        )


t_end = Arg(st.floats(0.0, 20.0), hostile_duration)
dt = Arg(st.floats(0.02, 0.5), hostile_step)
capsize_angle = Arg(optional(st.floats(0.1, 3.0)), hostile_real)
max_bytes = Arg(st.integers(10**6, 2**31), hostile_int)
keep_every = Arg(st.integers(1, 50), hostile_int)
state = Arg(SANE_FLOAT, hostile_real)
terms = st.sampled_from(["", "linear", "quadratic", "cubic", "c1", "c3", "c5", "linear,quadratic"])


def _sweep_params() -> st.SearchStrategy[Any]:
    values = sane_array(N, 0.0, 0.3)
    return optional(st.dictionaries(st.sampled_from(["d1", "d2", "c3"]), values, max_size=2))


_hostile_params = st.one_of(
    st.dictionaries(st.sampled_from(["d1", "frequency", "phase", "x0", "", "D1"]),
                    hostile_array(N), min_size=1, max_size=2),
    st.sampled_from([3, "d1", ["d1"], {"d1": None}, {3: [0.1] * N}]),
)  # fmt: skip


def _written(text: str) -> Path:
    path = fresh_path(".csv")
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return path


# -- waves: the entries (rm.waves.__all__, and sweep with sea=) ---------------------------------
def _touched(s: Any) -> Any:
    """``s`` after its moments, periods and repr were evaluated, so that what they raise or warn
    is judged as part of the call."""
    repr(s)
    if s.m0 > 0:
        _ = (s.hs, s.tp, s.tz, s.t1)
    return s


_confidence = Arg(st.floats(0.5, 0.999), hostile_real)
_seed = Arg(st.integers(0, 2**64 - 1), hostile_int)
_index = Arg(st.integers(0, 2**64 - 1), hostile_int)
_components = Arg(optional(st.integers(1, 30)), hostile_components)
_amplitudes = Arg(st.sampled_from(["equal", "rayleigh"]), hostile_text)
_excitation = Arg(st.sampled_from(EXCITATIONS), NOT_EXCITATIONS)
_wave_model = Arg(st.one_of(sane_model(), st.just(GZ_SHIP)), hostile_model)
_spectrum = Arg(
    st.sampled_from(SPECTRA),
    st.one_of(hostile_model, st.sampled_from([LINEAR, GRID, REALISATION, SEAWAYS[0]])),
)
_tail = Arg(
    st.one_of(st.none(), st.tuples(st.floats(0.0, 10.0), st.floats(0.1, 10.0))),
    st.one_of(hostile_real, hostile_array(2), st.tuples(hostile_real, hostile_real)),
)
_parameters = Arg(
    st.one_of(
        st.just({}), st.dictionaries(st.sampled_from(["hs", "tp", "k0"]), st.floats(0.1, 20))
    ),
    st.one_of(
        st.sampled_from([None, 3, "hs", [("hs", 1.0)], {"source": object()}, {1: 2.0, "a": 3.0}]),
        st.dictionaries(
            st.one_of(st.text(max_size=4), st.sampled_from([None, 3, b"hs", 1.5])),
            hostile_real,
            min_size=1,
            max_size=2,
        ),
    ),
)
_sea_sweep_args = {
    "model": Arg(
        st.one_of(st.just(SHIP), sane_model(forced=False)),
        st.one_of(hostile_model, st.just(FORCED_SOFT)),
    ),
    "x0": Arg(st.one_of(sane_array(4, -0.3, 0.3), SANE_FLOAT), hostile_array(4)),
    "v0": Arg(sane_array(4, -0.3, 0.3), hostile_array(4)),
    "t_end": t_end,
    "dt": Arg(st.floats(0.05, 0.5), hostile_step),
    "capsize_angle": capsize_angle,
    "params": Arg(
        optional(
            st.dictionaries(st.sampled_from(["d1", "c3"]), sane_array(4, 0.0, 0.3), max_size=2)
        ),
        st.one_of(_hostile_params, st.just({"c1": np.full(4, 0.5)})),
    ),
    "keep_every": Arg(optional(st.integers(1, 50)), hostile_int),
    "store": Arg(st.one_of(st.none(), st.builds(fresh_path)), hostile_path),
    "max_bytes": Arg(st.integers(10**6, 2**31), hostile_max_bytes),
    "sea": Arg(
        st.sampled_from(SEAWAYS),
        st.one_of(hostile_model, st.sampled_from([W.Seaway(_EXC, seed=1, duration=1.0), _EXC])),
    ),
}
_WAVES: dict[str, Case] = {
    "waves.jonswap": Case(
        lambda hs, tp, gamma, frequency: _touched(W.jonswap(hs, tp, gamma, frequency=frequency)),
        {
            "hs": Arg(st.floats(0.5, 10.0), hostile_real),
            "tp": Arg(st.floats(4.0, 20.0), hostile_real),
            "gamma": Arg(st.one_of(st.just(1.0), st.floats(1.0, 7.0)), hostile_real),
            "frequency": Arg(optional(sane_grid(0.1, 3.0)), hostile_array(5)),
        },
        lambda s, kw: check_parametric_spectrum(s, kw, "jonswap"),
    ),
    "waves.dnv_gamma": Case(
        W.dnv_gamma,
        {
            "hs": Arg(st.floats(0.5, 10.0), hostile_real),
            "tp": Arg(st.floats(1.0, 30.0), hostile_real),
        },
        lambda g, kw: expect(isinstance(g, float) and 1.0 <= g <= 5.0, g),
    ),
    "waves.pierson_moskowitz": Case(
        lambda hs, tp, frequency: _touched(W.pierson_moskowitz(hs, tp, frequency=frequency)),
        {
            "hs": Arg(st.floats(0.5, 10.0), hostile_real),
            "tp": Arg(st.floats(4.0, 20.0), hostile_real),
            "frequency": Arg(optional(sane_grid(0.1, 3.0)), hostile_array(5)),
        },
        lambda s, kw: check_parametric_spectrum(s, kw, "pierson_moskowitz"),
    ),
    "waves.default_frequencies": Case(
        W.default_frequencies,
        {
            "tp": Arg(st.floats(1.0, 30.0), hostile_real),
            "points": Arg(st.integers(2, 3000), hostile_components),
        },
        lambda w, kw: expect(
            len(w) == int(kw["points"])
            and np.all(np.diff(w) > 0)
            and math.isclose(w[0], 0.3 * 2 * math.pi / float(kw["tp"]), rel_tol=1e-12)
            and math.isclose(w[-1], 6.0 * 2 * math.pi / float(kw["tp"]), rel_tol=1e-12),
            repr(w),
        ),
    ),
    "waves.Spectrum": Case(
        lambda **kw: _touched(W.Spectrum(**kw)),
        {
            "frequency": Arg(sane_grid(0.0, 5.0, size=12), hostile_array(12)),
            "density": Arg(sane_array(12, 0.0, 10.0), hostile_array(12)),
            "quantity": Arg(st.just("wave elevation"), hostile_text),
            "unit": Arg(st.just("m²·s/rad"), hostile_text),
            "parameters": _parameters,
            "tail": _tail,
        },
        check_spectrum,
    ),
    "waves.Spectrum.from_arrays": Case(
        lambda frequency, density, units: _touched(
            W.Spectrum.from_arrays(frequency, density, units=units)
        ),
        {
            "frequency": Arg(sane_grid(0.0, 5.0, size=12), hostile_array(12)),
            "density": Arg(sane_array(12, 0.0, 10.0), hostile_array(12)),
            "units": Arg(st.sampled_from(["rad/s", "Hz"]), hostile_text),
        },
        check_spectrum,
    ),
    "waves.Spectrum.moment": Case(
        lambda spectrum, n: spectrum.moment(n),
        {
            "spectrum": Arg(
                st.sampled_from(
                    [
                        *SPECTRA,
                        *EXCITATIONS,
                        W.pierson_moskowitz(4.0, 8.0),
                        W.Spectrum([0.0, 1.0, 2.0], [0.0, 1.0, 0.5]),
                    ]
                ),
                st.nothing(),
            ),
            "n": Arg(st.one_of(st.integers(0, 3), st.floats(-2.0, 3.0)), hostile_real),
        },
        lambda m, kw: expect(type(m) is float and m >= 0 and (math.isfinite(m) or kw["n"] >= 4), m),
    ),
    "waves.Spectrum.to_arrays": Case(
        lambda spectrum, units: (spectrum, units, spectrum.to_arrays(units)),
        {
            "spectrum": Arg(st.sampled_from([*SPECTRA, *EXCITATIONS]), st.nothing()),
            "units": Arg(st.sampled_from(["rad/s", "Hz"]), hostile_text),
        },
        lambda r, kw: np.testing.assert_allclose(
            W.Spectrum.from_arrays(*r[2], units=r[1]).density, r[0].density, rtol=1e-14
        ),
    ),
    "waves.Excitation": Case(
        lambda **kw: _touched(W.Excitation(**kw)),
        {
            "frequency": Arg(st.just(GRID), hostile_array(40)),
            "density": Arg(sane_array(40, 0.0, 1e-3), hostile_array(40)),
            "wave": Arg(st.sampled_from([None, *SPECTRA]), hostile_model),
            "parameters": _parameters,
        },
        check_excitation,
    ),
    "waves.encounter_frequency": Case(
        W.encounter_frequency,
        {
            "wave_frequency": Arg(
                st.one_of(st.floats(0, 3), sane_array(3, 0, 3)), hostile_array(3)
            ),
            "speed": Arg(st.one_of(st.floats(-10, 15), sane_array(3, -10, 15)), hostile_array(3)),
            "heading": Arg(
                st.one_of(st.floats(-360, 360), sane_array(3, -360, 360)), hostile_array(3)
            ),
            "gravity": Arg(st.floats(9.0, 10.0), hostile_real),
            "signed": Arg(st.booleans(), hostile_flag),
        },
        check_encounter,
    ),
    "waves.encountered": Case(
        lambda **kw: _touched(W.encountered(**kw)),
        {
            "spectrum": Arg(
                st.sampled_from([*SPECTRA, *EXCITATIONS]),
                st.one_of(hostile_model, st.sampled_from([LINEAR, GRID, REALISATION])),
            ),
            "speed": Arg(st.floats(-10, 15), hostile_real),
            "heading": Arg(st.floats(-360, 360), hostile_real),
            "frequency": Arg(st.none(), hostile_array(40)),
            "points": Arg(st.one_of(st.none(), st.integers(2, 3000)), hostile_count),
            "gravity": Arg(st.floats(9.0, 10.0), hostile_real),
        },
        check_encountered,
    ),
    "waves.oblique_sea": Case(
        lambda **kw: _touched(W.oblique_sea(**kw)),
        {
            "spectrum": _spectrum,
            "model": _wave_model,
            "heading": Arg(st.floats(5, 175), hostile_real),
            "speed": Arg(st.floats(-10, 15), hostile_real),
            "effective_slope": Arg(st.floats(0.1, 1.5), hostile_real),
            "points": Arg(st.one_of(st.none(), st.integers(2, 3000)), hostile_count),
            "gravity": Arg(st.floats(9.0, 10.0), hostile_real),
        },
        check_oblique_sea,
        MODEL_NAMES,
    ),
    "waves.cos_power_spreading": Case(
        W.cos_power_spreading,
        {
            "spreading": Arg(st.floats(0.5, 40.0), hostile_real),
            "directions": Arg(st.integers(1, 300), hostile_count),
        },
        check_spreading,
    ),
    "waves.short_crested_sea": Case(
        lambda **kw: _touched(W.short_crested_sea(**kw)),
        {
            "spectrum": _spectrum,
            "model": _wave_model,
            "heading": Arg(st.floats(-360, 360), hostile_real),
            "speed": Arg(st.floats(-10, 15), hostile_real),
            "spreading": Arg(st.floats(0.5, 20.0), hostile_real),
            "directions": Arg(st.integers(1, 40), hostile_count),
            "effective_slope": Arg(st.floats(0.1, 1.5), hostile_real),
            "gravity": Arg(st.floats(9.0, 10.0), hostile_real),
        },
        check_short_crested,
        MODEL_NAMES,
    ),
    "waves.restoring_stiffness": Case(
        W.restoring_stiffness,
        {"model": _wave_model},
        lambda k, kw: expect(type(k) is float and math.isfinite(k), repr(k)),
        MODEL_NAMES,
    ),
    "waves.beam_sea": Case(
        lambda **kw: _touched(W.beam_sea(**kw)),
        {
            "spectrum": _spectrum,
            "model": _wave_model,
            "effective_slope": Arg(st.floats(0.1, 1.5), hostile_real),
            "gravity": Arg(st.floats(9.0, 10.0), hostile_real),
        },
        check_beam_sea,
        MODEL_NAMES,
    ),
    "waves.excitation": Case(
        lambda spectrum, moment: _touched(W.excitation(spectrum, moment)),
        {
            "spectrum": _spectrum,
            "moment": Arg(
                st.one_of(
                    st.floats(-2.0, 2.0),
                    sane_array(40, -2.0, 2.0),
                    sane_array(40, -1.0, 1.0).map(lambda a: a + 0.5j * a[::-1]),
                    st.sampled_from([lambda w: 0.1 * w**2, lambda w: 0.3 + 0.1j * w]),
                ),
                st.one_of(
                    hostile_array(40),
                    hostile_real,
                    st.sampled_from(
                        [
                            lambda w: None,
                            lambda w: "M",
                            lambda w: w[:3],
                            lambda w: np.full_like(w, math.nan),
                            lambda w: 1e300 * w,
                        ]
                    ),
                ),
            ),
        },
        check_moment_spectrum,
    ),
    "waves.Seaway": Case(
        W.Seaway,
        {
            "excitation": _excitation,
            "seed": _seed,
            # and one more than MAX_COMPONENTS, which a seaway refuses
            "components": Arg(_components.sane, st.one_of(hostile_components, st.just(10**6 + 1))),
            "duration": Arg(optional(st.floats(1.0, 1e4)), hostile_real),
            "amplitudes": _amplitudes,
            "warmup": Arg(st.floats(0.0, 100.0), hostile_real),
            "evaluation": Arg(st.sampled_from(["interpolated", "direct"]), hostile_text),
        },
        check_seaway,
    ),
    "waves.Seaway.plan": Case(
        lambda seaway, dt: seaway.plan(dt),
        {
            "seaway": Arg(st.sampled_from(SEAWAYS), st.nothing()),
            "dt": Arg(st.floats(0.01, 1.0), hostile_step),
        },
        check_plan,
    ),
    "waves.Seaway.realisation": Case(
        lambda seaway, index, duration, kwargs: seaway.realisation(index, duration, **kwargs),
        {
            "seaway": Arg(st.sampled_from(SEAWAYS), st.nothing()),
            "index": _index,
            "duration": Arg(optional(st.floats(1.0, 300.0)), hostile_duration),
            "kwargs": Arg(
                st.sampled_from([{}, {"check": True}, {"check": False}]),
                st.sampled_from(
                    [
                        {"seed": 3},
                        {"components": 5},
                        {"amplitudes": "equal"},
                        {"excitation": _EXC},
                        {"bogus": 1},
                        {"check": "no"},
                        {"check": None},
                        {"check": np.array([True])},
                    ]
                ),
            ),
        },
        check_seaway_realisation,
        ("check", "seed", "components", "amplitudes", "excitation", "bogus"),
    ),
    "waves.realisation": Case(
        W.realisation,
        {
            "excitation": _excitation,
            "seed": _seed,
            "index": _index,
            "duration": Arg(st.floats(1.0, 300.0), hostile_duration),
            "components": _components,
            "amplitudes": _amplitudes,
            "check": Arg(st.booleans(), hostile_flag),
        },
        check_realisation,
    ),
    "waves.realisations": Case(
        W.realisations,
        {
            "excitation": _excitation,
            "seed": _seed,
            "first": Arg(st.integers(0, 2**64 - 6), hostile_int),
            "count": Arg(st.integers(1, 5), hostile_components),
            "components": _components,
            "amplitudes": _amplitudes,
            "max_bytes": Arg(st.integers(10**5, 2**31), hostile_max_bytes),
        },
        check_realisations,
    ),
    "waves.draw_components": Case(
        W.draw_components,
        {
            "excitation": _excitation,
            "seed": _seed,
            "index": _index,
            "components": _components,
            "amplitudes": _amplitudes,
            "max_bytes": Arg(st.integers(10**5, 2**31), hostile_max_bytes),
        },
        check_draw,
    ),
    "waves.Realisation.moment": Case(
        REALISATION.moment,
        {"t": Arg(st.one_of(st.floats(0.0, 100.0), sane_array(5, 0.0, 100.0)), hostile_array(5))},
        lambda f, kw: expect(
            np.shape(f) == np.shape(np.asarray(kw["t"], dtype=float))
            and np.all(np.abs(f) <= np.sum(REALISATION.amplitude) * (1 + 1e-12)),
            repr(f),
        ),
    ),
    "waves.Realisation.repeat_correlation": Case(
        REALISATION.repeat_correlation,
        {"duration": Arg(optional(st.floats(1.0, 1e4)), hostile_duration)},
        lambda rho, kw: expect(type(rho) is float and 0.0 <= rho <= 1.0, repr(rho)),
    ),
    "waves.linear_response": Case(
        W.linear_response,
        {"model": _wave_model, "excitation": _excitation},
        check_linear,
        MODEL_NAMES,
    ),
    "waves.LinearResponse.transfer": Case(
        LINEAR.transfer,
        {
            "frequency": Arg(
                st.one_of(st.floats(0.0, 3.0), sane_array(5, 0.0, 3.0)), hostile_array(5)
            )
        },
        lambda h, kw: expect(
            h.dtype == np.complex128
            and h.shape == np.shape(np.asarray(kw["frequency"], dtype=float))
            and np.all(np.isfinite(h)),
            repr(h),
        ),
    ),
    "waves.LinearResponse.upcrossing_rate": Case(
        LINEAR.upcrossing_rate,
        {"angle": Arg(st.one_of(st.floats(-2.0, 2.0), sane_array(5, -2.0, 2.0)), hostile_array(5))},
        lambda nu, kw: expect(
            np.shape(nu) == np.shape(np.asarray(kw["angle"], dtype=float))
            and np.all(
                (np.asarray(nu) >= 0) & (np.asarray(nu) <= 1.0 / LINEAR.zero_crossing_period)
            ),
            repr(nu),
        ),
    ),
    "waves.LinearResponse.exceedance_probability": Case(
        LINEAR.exceedance_probability,
        {
            "angle": Arg(st.one_of(st.floats(0.0, 2.0), sane_array(5, 0.0, 2.0)), hostile_array(5)),
            "duration": Arg(st.floats(1.0, 1e5), hostile_duration),
        },
        lambda p, kw: expect(
            np.shape(p) == np.shape(np.asarray(kw["angle"], dtype=float))
            and np.all((np.asarray(p) >= 0) & (np.asarray(p) <= 1)),
            repr(p),
        ),
    ),
    "waves.LinearResponse.expected_maximum": Case(
        LINEAR.expected_maximum,
        {"duration": Arg(st.floats(1.0, 1e6), hostile_duration)},
        # E[max |x|] <= σx·(√(2·ln(2T/Tz)) + 8), the end of its quadrature, for any T
        lambda m, kw: expect(
            type(m) is float
            and 0.0
            <= m
            <= LINEAR.roll_rms
            * (
                8.0
                + math.sqrt(
                    2.0 * max(0.0, math.log(2.0 * kw["duration"] / LINEAR.zero_crossing_period))
                )
            ),
            repr(m),
        ),
    ),
    "waves.equivalent_linearisation": Case(
        W.equivalent_linearisation,
        {
            "model": _wave_model,
            "excitation": _excitation,
            "tol": Arg(st.floats(1e-10, 1e-3), hostile_real),
            "max_iter": Arg(st.integers(1, 200), hostile_count),
            "strict": Arg(st.booleans(), hostile_flag),
        },
        check_equivalent,
        # a ConvergenceError names the quantity that has no fixed point
        (*MODEL_NAMES, "d_eq", "k_eq", "σx"),
        weight=0.5,
    ),
    "waves.capsize_probability": Case(
        W.capsize_probability,
        {
            "result": Arg(st.sampled_from(list(SWEEPS.values())), NOT_SWEEPS),
            "confidence": _confidence,
        },
        check_capsize_probability,
    ),
    "waves.capsize_rate": Case(
        W.capsize_rate,
        {
            "result": Arg(st.sampled_from(list(SWEEPS.values())), NOT_SWEEPS),
            "confidence": _confidence,
            "warmup": Arg(st.floats(0.0, 10.0), hostile_real),
        },
        check_estimate,
    ),
    "waves.exceedance": Case(
        W.exceedance,
        {
            "result": Arg(st.sampled_from(list(SWEEPS.values())), NOT_SWEEPS),
            "thresholds": Arg(
                st.one_of(sane_array(4, 0.0, 1.5), st.floats(0.0, 1.5)), hostile_array(4)
            ),
            "confidence": _confidence,
        },
        check_exceedance,
    ),
    "waves.clopper_pearson": Case(
        W.clopper_pearson,
        {
            "k": Arg(
                st.one_of(st.integers(0, 10), hnp.arrays(np.int64, 3, elements=st.integers(0, 10))),
                st.one_of(hostile_int, hostile_array(3)),
            ),
            "n": Arg(
                st.one_of(
                    st.integers(10, 100), hnp.arrays(np.int64, 3, elements=st.integers(10, 100))
                ),
                st.one_of(hostile_int, hostile_array(3)),
            ),
            "confidence": _confidence,
        },
        check_interval,
    ),
    "waves.garwood": Case(
        W.garwood,
        {"k": Arg(st.integers(0, 100), hostile_int), "confidence": _confidence},
        check_garwood,
    ),
    "waves.roll_spectrum": Case(
        W.roll_spectrum,
        {
            "result": Arg(st.sampled_from(list(SWEEPS.values())), NOT_SWEEPS),
            "warmup": Arg(st.floats(0.0, 5.0), hostile_real),
            "segment": Arg(optional(st.floats(2.0, 15.0)), hostile_real),
        },
        check_roll_spectrum,
    ),
    "waves.significant_roll_amplitude": Case(
        W.significant_roll_amplitude,
        {
            "result": Arg(st.sampled_from(list(SWEEPS.values())), NOT_SWEEPS),
            "method": Arg(st.sampled_from(["rms", "peaks"]), hostile_text),
            "confidence": _confidence,
            "warmup": Arg(st.floats(0.0, 5.0), hostile_real),
        },
        check_significant,
    ),
    "waves.sweep_with_sea": Case(
        rm.sweep,
        _sea_sweep_args,
        check_sea_sweep,
        (*MODEL_NAMES, "params", "sea", "components"),
        weight=0.5,
    ),
}


# -- the registry --------------------------------------------------------------------------------
REGISTRY: dict[str, Case] = {
    "simulate": Case(
        rm.simulate,
        {
            "model": Arg(sane_model(), hostile_model),
            "x0": state,
            "v0": state,
            "t_end": t_end,
            "dt": dt,
            "keep_every": keep_every,
            "capsize_angle": capsize_angle,
            "max_bytes": max_bytes,
        },
        check_trajectory,
        MODEL_NAMES,
    ),
    "sweep": Case(
        rm.sweep,
        {
            "model": Arg(sane_model(), hostile_model),
            "x0": Arg(st.one_of(sane_array(N, -1, 1), SANE_FLOAT), hostile_array(N)),
            "v0": Arg(sane_array(N, -1, 1), hostile_array(N)),
            "t_end": t_end,
            "dt": dt,
            "capsize_angle": capsize_angle,
            "params": Arg(_sweep_params(), _hostile_params),
            "keep_every": Arg(optional(st.integers(1, 50)), hostile_int),
            "client": Arg(st.none(), st.sampled_from([3, "tcp://x", object(), [1]])),
            "store": Arg(st.one_of(st.none(), st.builds(fresh_path)), hostile_path),
            "max_bytes": max_bytes,
            "chunk_size": Arg(st.integers(1, 512), hostile_int),
            # threads: not the valid but huge counts (10000 runs 72 s: issue 8 item 8, "core")
            "threads": Arg(
                st.sampled_from([None, 1, 2]),
                st.sampled_from([0, -1, 2**64, 10**400, 1.5, "2", True, None]),
            ),
            "block_size": Arg(optional(st.integers(1, 8)), hostile_int),
        },
        check_sweep,
        (*MODEL_NAMES, "params"),
    ),
    "sweep_isas": Case(
        rm.sweep_isas,
        {},
        lambda r, kw: expect(r and set(r) <= {"avx512", "avx2", "x86-64", "neon"}, repr(r)),
    ),
    "hpm": Case(
        rm.hpm,
        {
            "model": Arg(st.one_of(sane_model(forced=False), sane_wave_model()), hostile_model),
            "x0": state,
            "v0": state,
            "order": Arg(st.integers(1, 4), hostile_int),
            "stage": Arg(optional(st.floats(0.2, 2.0)), hostile_real),
            "harmonics": Arg(optional(st.integers(1, 9)), hostile_int),
            "max_terms": Arg(optional(st.integers(10**4, 10**6)), hostile_int),
            "max_products": Arg(optional(st.integers(10**5, 10**7)), hostile_int),
        },
        check_series,
        MODEL_NAMES,
        weight=0.5,
    ),
    "HpmSeries.evaluate": Case(
        lambda t, quantity: getattr(SERIES, quantity)(t),
        {
            "t": Arg(st.one_of(sane_array(5, 0, 50), st.floats(0, 50)), hostile_array(5)),
            "quantity": Arg(st.sampled_from(["x", "v", "a", "restoring", "damping"]), st.nothing()),
        },
        lambda r, kw: expect(
            np.shape(r) == np.shape(np.asarray(kw["t"], dtype=float)), f"shape {np.shape(r)}"
        ),
    ),
    "HpmSeries.formula": Case(
        lambda digits, stage: SERIES.formula(digits=digits, stage=stage),
        {"digits": Arg(st.integers(1, 12), hostile_int), "stage": Arg(st.just(0), hostile_int)},
        lambda r, kw: expect(isinstance(r, str) and r, repr(r)),
    ),
    "HpmSeries.error_estimate": Case(
        SERIES.error_estimate,
        {"t_end": Arg(optional(st.floats(-50, 50)), hostile_real)},
        lambda r, kw: expect(
            isinstance(r, rm.HpmErrorEstimate) and r.max_error >= 0 and r.t_start <= r.t_end,
            repr(r),
        ),
    ),
    "HpmSeries.terms_of": Case(
        lambda stage, merged: SERIES.terms_of(stage=stage, merged=merged),
        {"stage": Arg(st.just(0), hostile_int), "merged": Arg(st.booleans(), hostile_real)},
    ),
    "identify": Case(
        rm.identify,
        {
            "t": Arg(st.just(T_REC), hostile_array(8)),
            "x": Arg(st.sampled_from([X_REC, _record(0.002)[1]]), hostile_array(8)),
            "damping": Arg(
                st.sampled_from([("linear",), ("linear", "quadratic")]),
                st.one_of(hostile_text, st.lists(hostile_text, max_size=3)),
            ),
            "restoring": Arg(
                st.sampled_from([("c1",), ("c1", "c3")]),
                st.one_of(hostile_text, st.lists(hostile_text, max_size=3)),
            ),
            "t_start": Arg(st.sampled_from(["auto", 0.0]), st.one_of(hostile_real, hostile_text)),
            "t_end": Arg(optional(st.floats(25.0, 40.0)), hostile_real),
            "method": Arg(st.just("rk4"), hostile_text),
            "max_nfev": Arg(st.integers(100, 400), hostile_int),
        },
        check_fit,
        weight=0.3,
    ),
    "decay.analyze": Case(
        rm.decay.analyze,
        {
            "t": Arg(st.just(T_REC), hostile_array(8)),
            "x": Arg(
                st.tuples(
                    st.sampled_from([X_REC, _record(0.003)[1]]), st.sampled_from([1.0, 0.1, 10.0])
                ).map(lambda p: p[0] * p[1]),
                st.one_of(
                    hostile_array(8),
                    st.sampled_from([1e-300, 1e-200, 1e200, 1e300, 1e-320]).map(
                        lambda s: X_REC * s
                    ),
                ),
            ),
            "t_start": Arg(
                st.sampled_from(["auto", None, 0.0, 1.0]), st.one_of(hostile_real, hostile_text)
            ),
            "min_amplitude": Arg(optional(st.floats(1e-4, 1e-2)), hostile_real),
        },
        check_decay,
    ),
    "decay.find_release": Case(
        rm.decay.find_release,
        {"t": Arg(st.just(T_REC), hostile_array(8)), "x": Arg(st.just(X_REC), hostile_array(8))},
        lambda r, kw: expect(isinstance(r, int) and 0 <= r < len(T_REC), repr(r)),
    ),
    "DecayAnalysis.methods": Case(
        lambda method, value: getattr(DECAY, method)(value),
        {
            "method": Arg(
                st.sampled_from(["damping_ratio_at", "envelope", "paper_envelope"]), st.nothing()
            ),
            "value": Arg(st.one_of(st.floats(0.0, 0.3), sane_array(4, 0.0, 0.3)), hostile_array(4)),
        },
        names=("amplitude", "t"),
    ),
    "DecayFit.methods": Case(
        lambda method, value: getattr(FIT, method)(value),
        {
            "method": Arg(
                st.sampled_from(["damping_ratio_at", "natural_frequency_at", "simulate"]),
                st.nothing(),
            ),
            "value": Arg(st.floats(0.0, 0.3), st.one_of(hostile_real, hostile_array(4))),
        },
        names=("amplitude", "t_end"),
    ),
    "io.read_decay": Case(
        rm.io.read_decay,
        {
            "path": Arg(st.just(CSV), st.one_of(hostile_path, st.text(max_size=200).map(_written))),
            "time": Arg(st.just("time"), hostile_text),
            "angle": Arg(st.just("phi"), hostile_text),
            "units": Arg(st.sampled_from(["rad", "deg"]), hostile_text),
            "delimiter": Arg(st.just(","), hostile_text),
        },
        lambda r, kw: expect(len(r.t) == len(r.x) > 1, "short"),
        allowed=(OSError,),
    ),
    "safe_basin": Case(
        rm.safe_basin,
        {
            "model": Arg(sane_model(forced=True, softening=True), hostile_model),
            "x_range": Arg(
                st.just((-1.0, 1.0)), st.one_of(hostile_real, st.tuples(hostile_real, hostile_real))
            ),
            "v_range": Arg(st.just((-0.5, 0.5)), hostile_array(2)),
            "n": Arg(
                st.tuples(st.integers(2, 5), st.integers(2, 5)),
                st.one_of(hostile_int, st.tuples(hostile_int, hostile_int)),
            ),
            "t_end": Arg(st.floats(0.0, 10.0), hostile_duration),
            "dt": dt,
            "capsize_angle": capsize_angle,
        },
        check_basin,
        (*MODEL_NAMES, "x_range", "v_range", "n"),
        weight=0.5,
    ),
    "SafeBasin.in_safe_well": Case(
        BASIN.in_safe_well,
        {
            "x": Arg(sane_array(4, -1, 1), hostile_array(4)),
            "v": Arg(sane_array(4, -1, 1), hostile_array(4)),
        },
    ),
    "integrity_curve": Case(
        rm.integrity_curve,
        {
            "model": Arg(sane_model(forced=True, softening=True), hostile_model),
            "amplitudes": Arg(sane_array(2, 0.0, 0.2), hostile_array(3)),
            "n": Arg(
                st.tuples(st.integers(2, 5), st.integers(2, 5)), st.tuples(hostile_int, hostile_int)
            ),
            "t_end": Arg(st.floats(0.0, 10.0), hostile_duration),
            "dt": dt,
            "capsize_angle": capsize_angle,
        },
        lambda r, kw: expect(np.all((r.integrity >= 0) & (r.integrity <= 1)), r.integrity),
        (*MODEL_NAMES, "amplitudes", "n"),
        weight=0.5,
    ),
    "Damping": Case(
        rm.Damping,
        {k: Arg(st.floats(0, 1), hostile_real) for k in ("linear", "quadratic", "cubic", "square")},
        check_fields_finite,
        ("damping",),
    ),
    "Restoring": Case(
        rm.Restoring,
        {k: Arg(st.floats(-2, 2), hostile_real) for k in ("c1", "c3", "c5")},
        check_fields_finite,
        ("restoring",),
    ),
    "Harmonic": Case(
        rm.Harmonic,
        {
            "amplitude": Arg(st.floats(0, 1), hostile_real),
            "frequency": Arg(st.floats(0, 2), hostile_real),
            "phase": Arg(st.floats(-3, 3), hostile_real),
        },
        check_fields_finite,
        ("forcing",),
    ),
    "Harmonics": Case(
        rm.Harmonics,
        {
            "amplitude": Arg(sane_array(3, 0, 1), hostile_array(3)),
            "frequency": Arg(sane_array(3, 0, 2), hostile_array(3)),
            "phase": Arg(optional(sane_array(3, -3, 3)), hostile_array(3)),
        },
        # a hostile amplitude of another length sets N; a 0-d frequency or phase is broadcast
        lambda h, kw: expect(
            len(h) >= 1
            and len(h.frequency) == len(h.phase) == len(h)
            and all(map(math.isfinite, h.amplitude + h.frequency + h.phase))
            and min(h.frequency) >= 0
        ),
        ("forcing",),
    ),
    "Parametric": Case(
        rm.Parametric,
        {
            "amplitude": Arg(st.floats(0, 1), hostile_real),
            "frequency": Arg(st.floats(0, 3), hostile_real),
            "phase": Arg(st.floats(-3, 3), hostile_real),
            "restoring": Arg(st.sampled_from([None, rm.Restoring(0.5)]), hostile_model),
        },
        lambda p, kw: check_fields_finite(p, dict.fromkeys(("amplitude", "frequency", "phase"), 0)),
        ("parametric", "restoring"),
    ),
    "Restoring.from_gz": Case(
        lambda angle, gz, natural_frequency, gm, units: rm.Restoring.from_gz(
            angle, gz, natural_frequency=natural_frequency, gm=gm, units=units
        ),
        {
            "angle": Arg(st.just(np.array([0.0, 0.3, 0.6, 0.9])), hostile_array(4)),
            "gz": Arg(st.just(np.array([0.0, 0.2, 0.3, 0.25])), hostile_array(4)),
            "natural_frequency": Arg(st.floats(0.1, 2.0), hostile_real),
            "gm": Arg(optional(st.floats(0.1, 3.0)), hostile_real),
            "units": Arg(st.just("rad"), st.sampled_from(["deg ", "", None, 3, "RAD"])),
        },
        lambda r, kw: expect(
            r.moment(0.0) == 0
            and math.isfinite(r.gm)
            and r.gm > 0
            and math.isfinite(float(r.potential(r.max_angle))),
            r,
        ),
        ("angle", "gz", "natural_frequency", "natural_period", "gm", "units"),
    ),
    "GzRestoring": Case(
        rm.GzRestoring,
        {
            "angle": Arg(st.just((0.0, 0.3, 0.6, 0.9)), hostile_array(4)),
            "gz": Arg(st.just((0.0, 0.2, 0.3, 0.25)), hostile_array(4)),
            "natural_frequency": Arg(st.floats(0.1, 2.0), hostile_real),
            "gm": Arg(st.floats(0.1, 3.0), hostile_real),
        },
        lambda r, kw: expect(r.moment(0.0) == 0 and math.isfinite(float(r.moment(0.5))), r),
        ("angle", "gz", "natural_frequency", "gm"),
    ),
    "RollModel": Case(
        rm.RollModel,
        {
            "damping": Arg(st.just(rm.Damping(0.1)), hostile_model),
            "restoring": Arg(st.just(rm.Restoring(1.0)), hostile_model),
            "forcing": Arg(st.sampled_from([None, rm.Harmonic(0.1, 1.0)]), hostile_model),
        },
        check_model,
    ),
    "RollModel.replace": Case(
        lambda model, name, value: model.replace(**{name: value}),
        {
            "model": Arg(sane_model(), st.nothing()),
            "name": Arg(
                st.sampled_from(COEFFICIENTS), st.sampled_from(["", "D1", "dd", "c2", "x0"])
            ),
            "value": Arg(st.floats(0.1, 1.0), hostile_real),
        },
        check_model,
        (*MODEL_NAMES, "D1", "dd", "c2", "x0"),
    ),
    "RollModel.from_coefficients": Case(
        lambda values: rm.RollModel.from_coefficients(**values),
        {
            "values": Arg(
                st.fixed_dictionaries(
                    {"c1": st.floats(0.1, 2)},
                    optional={k: st.floats(-1, 1) for k in COEFFICIENTS if k != "c1"},
                ),
                st.dictionaries(st.sampled_from([*COEFFICIENTS, "zz"]), hostile_real, min_size=1),
            )
        },
        check_model,
        (*MODEL_NAMES, "zz"),
    ),
    "RollModel.moments": Case(
        lambda model, method, value: getattr(model, method)(value),
        {
            "model": Arg(sane_model(), st.nothing()),
            "method": Arg(
                st.sampled_from(["restoring_moment", "damping_moment", "forcing_moment"]),
                st.nothing(),
            ),
            "value": Arg(
                st.one_of(sane_array(4, -2, 2), st.floats(-2, 2)),
                st.one_of(hostile_array(4), hostile_real),
            ),
        },
        check_moment,
        ("x", "v", "t"),
    ),
    "Table": Case(
        rm.Table.from_columns,
        {
            "title": Arg(st.text(max_size=10), hostile_text),
            "columns": Arg(
                st.dictionaries(st.sampled_from(["t", "x"]), sane_array(3, -1, 1), min_size=1),
                st.one_of(
                    st.dictionaries(st.text(max_size=3), hostile_array(3), min_size=1),
                    st.sampled_from([None, 3, [], "t", {"t": None}]),
                ),
            ),
        },
        lambda r, kw: expect(r.to_csv() and r.to_text(), r),
        ("columns", "title"),
    ),
    "Trajectory.to_csv": Case(
        lambda path, status=False: rm.simulate(FORCED_SOFT, 0.1, 0.0, t_end=1.0, dt=0.5).to_csv(
            path, status=status
        ),
        {
            "path": Arg(st.builds(fresh_path, st.just(".csv")), hostile_path),
            "status": Arg(st.booleans(), hostile_flag),
        },
        names=("path", "status"),
        allowed=(OSError,),
    ),
    "paper.example": Case(
        lambda number, damping: (rm.paper.example1 if number == 1 else rm.paper.example2)(damping),
        {
            "number": Arg(st.sampled_from([1, 2]), st.nothing()),
            "damping": Arg(st.sampled_from(["paper", "physical"]), hostile_text),
        },
    ),
    "paper.tables": Case(
        lambda number, dt: (rm.paper.table1 if number == 1 else rm.paper.table2)(dt),
        {
            "number": Arg(st.sampled_from([1, 2]), st.nothing()),
            "dt": Arg(st.sampled_from([0.01, 0.005]), hostile_step),
        },
        weight=0.1,
    ),
    "paper.closed_form": Case(
        rm.paper.closed_form,
        {
            "number": Arg(st.sampled_from([1, 2]), hostile_int),
            "digits": Arg(st.integers(1, 10), hostile_int),
        },
        weight=0.3,
    ),
    "paper.published_table": Case(
        rm.paper.published_table,
        {
            "number": Arg(st.sampled_from([1, 2]), hostile_int),
            "corrected": Arg(st.booleans(), hostile_real),
        },
    ),
    "paper.hpm_series": Case(
        rm.paper.hpm_series,
        {
            "example": Arg(
                st.sampled_from([rm.paper.example1(), rm.paper.example2()]), hostile_model
            ),
            "order": Arg(st.integers(1, 3), hostile_int),
            "stage": Arg(optional(st.floats(0.25, 2.0)), hostile_real),
            "harmonics": Arg(optional(st.integers(1, 9)), hostile_int),
        },
        check=lambda r, kw: check_series(r, {"x0": kw["example"].x0, "v0": kw["example"].v0}),
        names=("example",),
        weight=0.3,
    ),
    "paper.reference_solution": Case(
        rm.paper.reference_solution,
        {
            "example": Arg(
                st.sampled_from([rm.paper.example1(), rm.paper.example2()]), hostile_model
            ),
            "t": Arg(
                st.lists(st.floats(0.0, 2.0), min_size=1, max_size=4, unique=True).map(
                    lambda ts: np.sort(np.array(ts))
                ),
                hostile_array(3),
            ),
        },
        names=("example", "t"),
        weight=0.3,
    ),
    "paper.order_error_table": Case(
        rm.paper.order_error_table,
        {
            "orders": Arg(st.just((1, 2)), st.one_of(hostile_int, st.tuples(hostile_int))),
            "points": Arg(st.integers(3, 21), hostile_int),
        },
        weight=0.05,
        min_hostile=1,
    ),
    "paper.figures": Case(
        rm.paper.figures,
        {
            "out": Arg(st.builds(fresh_path), hostile_path),
            "orders": Arg(st.just((2,)), st.one_of(hostile_int, st.tuples(hostile_int))),
        },
        weight=0.05,
        min_hostile=1,
        allowed=(OSError,),
    ),
    "ikeda.simplified": Case(
        lambda **kw: rm.ikeda.simplified(**{**IKEDA_SHIP, **kw}),
        {
            name: Arg(st.just(IKEDA_SHIP[name]), st.one_of(hostile_real, hostile_array(3)))
            for name in (
                "lpp",
                "beam",
                "draft",
                "cb",
                "kg",
                "natural_frequency",
                "amplitude",
                "bilge_keel_length",
            )
        },
        lambda r, kw: expect(np.all(np.isfinite(r.total)), repr(r.total)),
        ("Cb", "B/d", "OG/d", "Cm", "L/B", "particulars", "beam_draft", "og_draft", "omega_hat"),
        min_hostile=1,
    ),
    "ikeda.components": Case(
        lambda component, **kw: getattr(rm.ikeda, component)(
            **{k: v for k, v in {**IKEDA_HULL, **kw}.items() if k in _IKEDA_ARGS[component]}
        ),
        {
            "component": Arg(st.sampled_from(["wave", "eddy"]), st.nothing()),
            **{
                name: Arg(st.just(IKEDA_HULL[name]), st.one_of(hostile_real, hostile_array(3)))
                for name in IKEDA_HULL
            },
        },
        lambda r, kw: expect(np.all(np.isfinite(r)), repr(r)),
        min_hostile=1,
    ),
    "frequency_response": Case(
        rm.frequency_response,
        {
            "model": Arg(sane_model(forced=True, quadratic=False), hostile_model),
            "frequency": Arg(st.tuples(st.floats(0.3, 0.8), st.floats(1.0, 1.6)), hostile_array(2)),
            "amplitude": Arg(optional(st.floats(0.01, 0.1)), hostile_real),
            "harmonics": Arg(st.integers(1, 5), hostile_count),
            "continuation": Arg(st.booleans(), st.nothing()),
            "tol": Arg(st.floats(1e-8, 1e-4), hostile_real),
            "max_points": Arg(st.integers(10, 200), hostile_int),
            "floquet_steps": Arg(st.integers(8, 128).map(lambda k: 2 * k), hostile_int),
        },
        names=MODEL_NAMES,
        weight=0.2,
    ),
    "backbone": Case(
        rm.backbone,
        {
            "model": Arg(sane_model(), hostile_model),
            "amplitudes": Arg(sane_array(3, 0.01, 0.5), hostile_array(3)),
            "harmonics": Arg(st.integers(1, 9), hostile_count),
            "tol": Arg(st.floats(1e-8, 1e-4), hostile_real),
        },
        names=MODEL_NAMES,
        weight=0.3,
    ),
    "response_sweep": Case(
        rm.response_sweep,
        {
            "model": Arg(sane_model(forced=True), hostile_model),
            "frequency": Arg(sane_array(2, 0.5, 1.5), hostile_array(2)),
            "t_end": Arg(st.floats(5.0, 20.0), hostile_duration),
            "dt": Arg(st.floats(0.05, 0.2), hostile_step),
            "direction": Arg(st.sampled_from(["both", "up", "down", None]), hostile_text),
            "amplitude": Arg(optional(st.floats(0.0, 0.1)), hostile_real),
            "measure": Arg(st.integers(1, 4), hostile_count),
            "capsize_angle": capsize_angle,
            "steady_rtol": Arg(st.floats(1e-6, 1e-2), hostile_real),
        },
        names=MODEL_NAMES,
        weight=0.2,
    ),
    "FrequencyResponse.at": Case(
        CURVE.at,
        {"frequency": Arg(st.floats(0.5, 2.0), hostile_real)},
        lambda r, kw: expect(np.all(r.frequency == float(kw["frequency"])), repr(r.frequency)),
    ),
    "FrequencyResponse.orbit": Case(
        CURVE.orbit,
        {
            "index": Arg(st.integers(0, 5), hostile_int),
            "t": Arg(st.one_of(sane_array(5, 0.0, 20.0), st.floats(0.0, 20.0)), hostile_array(5)),
        },
        lambda r, kw: expect(
            np.all(np.isfinite(r[0])) and np.shape(r[0]) == np.shape(r[1]), repr(r)
        ),
    ),
    "ResponseSweep.jumps": Case(
        RESPONSE_SWEEP.jumps,
        {
            "direction": Arg(st.sampled_from(["up", "down"]), hostile_text),
            "start": Arg(st.just(0), hostile_int),
            "factor": Arg(st.floats(1.0, 10.0), hostile_real),
        },
        lambda r, kw: expect(isinstance(r, list), repr(r)),
    ),
    "stability_chart": Case(
        rm.stability_chart,
        {
            "model": Arg(sane_model(), hostile_model),
            "frequency_ratio": Arg(sane_array(3, 0.5, 3.0).map(np.sort), hostile_array(3)),
            "amplitude": Arg(sane_array(3, 0.0, 0.8).map(np.sort), hostile_array(3)),
            "steps_per_period": Arg(
                optional(st.integers(8, 512).map(lambda k: 2 * k)), hostile_int
            ),
        },
        lambda r, kw: expect(
            r.multiplier.shape == (np.size(kw["amplitude"]), np.size(kw["frequency_ratio"]))
            and np.all(r.multiplier[np.isfinite(r.multiplier)] >= 0),
            repr(r),
        ),
        names=MODEL_NAMES,
        weight=0.5,
    ),
    "parametric_roll": Case(
        rm.parametric_roll,
        {
            "model": Arg(sane_model(), hostile_model),
            "frequency_ratio": Arg(sane_array(2, 0.5, 3.0).map(np.sort), hostile_array(2)),
            "amplitude": Arg(sane_array(2, 0.0, 0.8).map(np.sort), hostile_array(2)),
            "x0": Arg(st.one_of(SANE_FLOAT, sane_array(2, -1, 1)), hostile_array(2)),
            "v0": Arg(SANE_FLOAT, hostile_real),
            "t_end": Arg(st.floats(0.5, 20.0), hostile_duration),
            "dt": dt,
            "settle": Arg(optional(st.floats(0.0, 10.0)), hostile_real),
            "capsize_angle": capsize_angle,
        },
        lambda r, kw: expect(np.all((r.status != 0) | (r.steady_amplitude >= 0)), repr(r)),
        names=MODEL_NAMES,
        weight=0.5,
    ),
    **_WAVES,
}
_IKEDA_ARGS = {
    "wave": ("beam_draft", "cb", "cmid", "og_draft", "omega_hat"),
    "eddy": ("beam_draft", "cb", "cmid", "og_draft", "omega_hat", "amplitude"),
}


#: Public names that are not callables to fuzz, with the reason.
EXEMPT = {
    "__version__": "a string",
    "SWEEP_PARAMS": "a tuple of names (sweep's params are fuzzed in sweep)",
    "Status": "an enum of the run's outcomes, built by simulate",
    "DecayRecord": "a NamedTuple (t, x) that read_decay returns; not validated input",
    "Trajectory": "a result: built by simulate and checked by check_trajectory",
    "SweepResult": "a result: built by sweep and checked by check_sweep",
    "IntegrityCurve": "a result of integrity_curve (its plot is a figure)",
    "SafeBasin": "a result of safe_basin; its method in_safe_well is fuzzed",
    "HpmSeries": "a result of hpm; its methods are fuzzed (HpmSeries.*)",
    "HpmErrorEstimate": "a result of HpmSeries.error_estimate (fuzzed there)",
    "DecayAnalysis": "a result of decay.analyze; its methods are fuzzed",
    "DecayFit": "a result of identify; its methods are fuzzed",
    "PolynomialFit": "a NamedTuple that GzRestoring.to_polynomial returns",
    "paper": "a module: its functions are fuzzed (paper.*)",
    "decay": "a module: its functions are fuzzed (decay.*)",
    "io": "a module: its functions are fuzzed (io.*)",
    "ikeda": "a module: its functions are fuzzed (ikeda.*)",
    "response": "a module: its functions are fuzzed (frequency_response, backbone, response_sweep)",
    "response.Fold": "a NamedTuple of one fold, built by frequency_response",
    "Backbone": "a result of backbone (arrays and tables)",
    "FrequencyResponse": "a result of frequency_response; its methods at and orbit are fuzzed",
    "ResponseSweep": "a result of response_sweep; its methods branch and jumps are fuzzed",
    "StabilityChart": "a result of stability_chart (arrays, tables, plot)",
    "ParametricRollMap": "a result of parametric_roll (arrays, tables, plot)",
    "parametric": "a module: stability_chart and parametric_roll are fuzzed",
    "waves.Estimate": "a record (value, low, high) that the statistics of rm.waves return",
    "waves.Exceedance": "a result of waves.exceedance (arrays, CSV, plot)",
    "waves.LinearResponse": "a result of waves.linear_response; its transfer is fuzzed",
    "waves.EquivalentLinear": "a result of waves.equivalent_linearisation (a LinearResponse)",
    "waves.Realisation": "a result of waves.realisation; moment and repeat_correlation are fuzzed",
    **{
        name: "an exception or warning class"
        for name in rm.__all__
        if isinstance(getattr(rm, name), type)
        and issubclass(getattr(rm, name), Warning | Exception)
    },
}

#: Public names of areas that landed after the suite, to be registered by their owners: the
#: completeness test lists them, and does not fail for them.
PENDING: dict[str, str] = {}

#: Bugs of other areas not fixed yet: (entry, exception or warning class, message pattern) ->
#: who fixes it. The suite tolerates exactly these; remove a line with its fix.
KNOWN: dict[tuple[str, type[BaseException], str], str] = {}


#: What the suite found in rm.waves (stop 18, fixed: each stays a regression case).
_PM = W.pierson_moskowitz(4.0, 8.0)
_ARRAYS = {
    "frequency": GRID[:12],
    "density": np.ones(12),
    "quantity": "wave elevation",
    "unit": "m²·s/rad",
    "parameters": {},
}
_SHIP_SEA = {"model": SHIP, "excitation": _EXC}
_DRAW = {"excitation": _EXC, "seed": 1, "components": 20, "amplitudes": "equal"}
_WAVES_FOUND: list[tuple[str, dict[str, Any], str]] = [
    ("waves.Spectrum", {**_ARRAYS, "parameters": {1: 2.0, "a": 3.0}}, "store TypeError"),
    ("waves.Spectrum", {**_ARRAYS, "parameters": {"hs": 10**400}}, "repr OverflowError"),
    ("waves.Spectrum", {**_ARRAYS, "quantity": None}, "a label of None"),
    ("waves.Excitation", {"frequency": GRID, "density": np.ones(40), "wave": 3,
                          "parameters": {}}, "a wave of 3"),
    ("waves.Spectrum.moment", {"spectrum": _PM, "n": -1729}, "RuntimeWarning: overflow"),
    ("waves.Spectrum.from_arrays", {"frequency": [1.0, 2.9e307], "density": [0.0, 0.0],
                                    "units": "Hz"}, "RuntimeWarning: overflow"),
    ("waves.pierson_moskowitz", {"hs": 4.0, "tp": 8.0, "frequency": [1.0, 0.0]},
     "RuntimeWarning: divide by zero"),
    ("waves.pierson_moskowitz", {"hs": 1.0, "tp": 1e-200, "frequency": None}, "OverflowError"),
    ("waves.pierson_moskowitz", {"hs": 1.0, "tp": 4.0,
                                 "frequency": [2**64, np.complex128(1j)]}, "ComplexWarning"),
    ("waves.jonswap", {"hs": 1.0, "tp": 1e300, "gamma": 1.0, "frequency": None}, "tz = inf"),
    ("waves.pierson_moskowitz", {"hs": 8.0, "tp": 1e308, "frequency": None},
     "RuntimeWarning: overflow in the grid's Hs (densities of 1e308)"),
    ("waves.LinearResponse.transfer", {"frequency": None}, "RuntimeWarning: invalid"),
    ("waves.realisation", {**_DRAW, "index": 0, "duration": 50.0, "check": "no"},
     "check = 'no' taken as True"),
    ("waves.encounter_frequency", {"wave_frequency": 1.0, "speed": 5.0, "heading": 0.0,
                                   "gravity": 9.81, "signed": "no"}, "signed = 'no'"),
    ("waves.encounter_frequency", {"wave_frequency": 1.0, "speed": 1.0, "heading": 0.0,
                                   "gravity": 5e-324, "signed": False}, "RuntimeWarning"),
    ("waves.equivalent_linearisation", {**_SHIP_SEA, "tol": 1e-6, "max_iter": 50,
                                        "strict": "no"}, "strict = 'no'"),
    ("waves.equivalent_linearisation",
     {"model": rm.RollModel(rm.Damping(0.0, 2.2e-311), rm.Restoring(1.0)), "excitation": _EXC,
      "tol": 1e-3, "max_iter": 2, "strict": False}, "ZeroDivisionError"),
    ("waves.equivalent_linearisation",
     {"model": GZ_SHIP, "excitation": W.Excitation(GRID, np.zeros(40)), "tol": 1e-3,
      "max_iter": 1, "strict": False}, "ZeroDivisionError (no energy)"),
    ("waves.clopper_pearson", {"k": [1, 2, 3], "n": [np.array(10.0), np.array([1.0]), 20],
                               "confidence": 0.9}, "ValueError from np.ndim"),
    ("waves.clopper_pearson", {"k": 129, "n": 2**63 - 1, "confidence": 0.5},
     "high < k/n (scipy's beta quantile floors at 2**-56)"),
    ("waves.default_frequencies", {"tp": 1.0, "points": 2**63}, "IndexError"),
    ("waves.linear_response", {"model": rm.RollModel(rm.Damping(1e-280), rm.Restoring(0.4)),
                               "excitation": _EXC}, "RuntimeWarning: divide by zero"),
    ("waves.realisations", {**_DRAW, "first": -39, "count": 2, "max_bytes": 2**31},
     "an error naming index"),
    ("waves.roll_spectrum", {"result": rm.simulate(SHIP, 0.1, 0.0, t_end=20.0, dt=0.1),
                             "warmup": 0.0, "segment": None}, "IndexError"),
    ("waves.significant_roll_amplitude", {"result": LINEAR, "method": "rms",
                                          "confidence": 0.9, "warmup": 0.0}, "AttributeError"),
    ("waves.beam_sea", {"spectrum": SPECTRA[0], "model": SHIP, "effective_slope": 1e308,
                        "gravity": 9.81}, "RuntimeWarning: overflow"),
    ("waves.excitation", {"spectrum": SPECTRA[0], "moment": [math.nan, []]}, "ValueError"),
    ("waves.Realisation.moment", {"t": [1e308]}, "RuntimeWarning: overflow"),
    ("waves.excitation", {"spectrum": SPECTRA[0], "moment": np.int64(48878834789102)},
     "|M|² wraps in int64: density < 0 (2**32 gives 0 silently)"),
    ("waves.clopper_pearson", {"k": 2**63 - 1, "n": np.array([10**30], dtype=object),
                               "confidence": 0.5}, "nan (n per bin unbounded)"),
    ("waves.Excitation", {"frequency": GRID[:2], "density": [2**64, np.complex128(1j)],
                          "wave": None, "parameters": {}}, "ComplexWarning, 1j taken as 0"),
]  # fmt: skip


#: What the suite found, kept as plain cases so that they run whatever hypothesis draws.
_SOFT = rm.RollModel(rm.Damping(0.05), rm.Restoring(1.0, -0.5))
_HUGE = np.array([0.5, 2**64, 10**400], dtype=object)
REGRESSIONS: list[tuple[str, dict[str, Any], str]] = [
    ("io.read_decay", {"path": 3, "time": "time", "angle": "phi", "units": "rad",
                       "delimiter": ","}, "read (and closed) file descriptor 3"),
    ("io.read_decay", {"path": CSV, "time": "time", "angle": "phi", "units": "rad",
                       "delimiter": ""}, "TypeError from csv"),
    ("HpmSeries.evaluate", {"t": _HUGE, "quantity": "x"}, "OverflowError"),
    ("HpmSeries.terms_of", {"stage": math.nan, "merged": False}, "ValueError from int(nan)"),
    ("HpmSeries.terms_of", {"stage": 0, "merged": np.array([1.0, 2.0])},
     "ValueError: the truth value of an array"),
    ("HpmSeries.formula", {"digits": 6, "stage": 1.5}, "stage 1 silently"),
    ("SafeBasin.in_safe_well", {"x": np.empty(0), "v": np.zeros(4)}, "numpy broadcast error"),
    ("Table", {"title": "", "columns": {"": np.array(0.0)}}, "TypeError: len() of unsized"),
    ("Trajectory.to_csv", {"path": 3}, "TypeError from os.fspath"),
    ("decay.find_release", {"t": T_REC, "x": np.array(0.0)}, "IndexError"),
    ("integrity_curve", {"model": FORCED_SOFT, "amplitudes": [0.0], "n": (2, 2), "t_end": 1.0,
                         "dt": 0.1, "capsize_angle": None}, "RuntimeWarning: mean of empty"),
    ("paper.closed_form", {"number": 2, "digits": 2**64 - 1}, "ValueError from format"),
    ("paper.figures", {"out": _SCRATCH / "figures", "orders": 0}, "TypeError: not iterable"),
    ("paper.hpm_series", {"example": None, "order": 2, "stage": None, "harmonics": None},
     "AttributeError"),
    ("paper.order_error_table", {"orders": 0, "points": 3}, "TypeError: not iterable"),
    ("paper.reference_solution", {"example": rm.paper.example1(), "t": np.zeros(3)},
     "IndexError from solve_ivp"),
    ("paper.reference_solution", {"example": rm.paper.example1(), "t": np.array([1e308])},
     "a hang: DOP853 to 1e308 s"),
    ("paper.published_table", {"number": np.array([1.0]), "corrected": True},
     "FileNotFoundError for table[1.]_published.csv"),
    ("safe_basin", {"model": [1.0], "x_range": (-1, 1), "v_range": (-1, 1), "n": (3, 3),
                    "t_end": 1.0, "dt": 0.1, "capsize_angle": None}, "AttributeError"),
    ("DecayAnalysis.methods", {"method": "damping_ratio_at", "value": _HUGE}, "OverflowError"),
    ("RollModel.moments", {"model": _SOFT, "method": "restoring_moment", "value": "abc"},
     "ValueError from numpy"),
    ("RollModel.replace", {"model": _SOFT, "name": "phase", "value": math.inf},
     "inf dropped (issue 8 item 5)"),
    ("sweep", {"model": _SOFT, "x0": np.zeros(2), "v0": np.zeros(2), "t_end": 1.0, "dt": 0.1,
               "capsize_angle": None, "params": None, "keep_every": None, "client": None,
               "store": 3, "max_bytes": 2**31, "chunk_size": 256, "threads": None,
               "block_size": None}, "TypeError (issue 8 item 7)"),
    ("simulate", {"model": _SOFT, "x0": 0.1, "v0": 0.0, "t_end": 1.0, "dt": 0.1,
                  "keep_every": 99999999999999999999999, "capsize_angle": None,
                  "max_bytes": 2**31}, "OverflowError (issue 8 item 7)"),
    ("decay.find_release", {"t": np.empty(0), "x": np.empty(0)}, "RuntimeWarning: empty slice"),
    ("decay.find_release", {"t": [-1e308, -5e-324], "x": [-1e308, -1e308]},
     "RuntimeWarning: overflow in the median"),
    ("DecayAnalysis.methods", {"method": "paper_envelope", "value": [-1.6e16, 0.0]},
     "RuntimeWarning: overflow in exp"),
    ("DecayFit.methods", {"method": "natural_frequency_at",
                          "value": np.array([-np.inf, -5.1e16, 1e200])}, "0·inf: invalid"),
    ("DecayFit.methods", {"method": "damping_ratio_at", "value": np.array([np.inf, 1e200])},
     "0·inf: invalid"),
    ("ikeda.simplified", {"natural_frequency": np.array([-(10**400), 1], dtype=object)},
     "OverflowError"),
    *_WAVES_FOUND,
]  # fmt: skip


class Hang(Exception):
    """Raised by the watchdog when a call takes longer than HANG_SECONDS."""


def _watchdog(signum: int, frame: Any) -> None:
    raise Hang


def _known(entry: str, err: BaseException) -> str | None:
    for (name, kind, pattern), owner in KNOWN.items():
        if name == entry and isinstance(err, kind) and re.search(pattern, str(err)):
            return owner
    return None


def _names_an_argument(message: str, names: tuple[str, ...]) -> bool:
    return any(re.search(rf"(?<![A-Za-z0-9_]){re.escape(n)}(?![A-Za-z0-9_])", message)
               for n in names if n)  # fmt: skip


_AS_ERRORS = (RuntimeWarning, DeprecationWarning, FutureWarning, np.exceptions.ComplexWarning)


def call_hostile(entry: str, case: Case, kwargs: dict[str, Any]) -> None:
    """One call: a valid result that passes the check, or a RollMotionError naming an argument."""
    fired: list[bool] = []

    def alarm(signum: int, frame: Any) -> None:
        fired.append(True)
        raise Hang

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
    limits = _limit_memory()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            for kind in _AS_ERRORS:
                warnings.simplefilter("error", kind)
            try:
                result = case.call(**kwargs)
            except (Hang, KeyboardInterrupt):
                if fired:
                    pytest.fail(f"{entry}: hangs (> {HANG_SECONDS} s) with {kwargs!r}")
                raise
            except Exception as err:
                _judge_error(entry, case, kwargs, err)
                return
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
        if limits is not None:
            resource.setrlimit(resource.RLIMIT_AS, limits)
    for w in caught:
        if not issubclass(w.category, (rm.RollMotionWarning, ResourceWarning)):
            pytest.fail(f"{entry}: warns {w.category.__name__}: {w.message} with {kwargs!r}")
    if any(issubclass(w.category, rm.ConvergenceWarning) for w in caught):
        return  # the result says itself that it is not to be trusted
    try:
        case.check(result, kwargs)
    except AssertionError as err:
        if _known(entry, err) is None:
            raise


def _limit_memory() -> tuple[int, int] | None:
    """Caps the address space at its current size plus MEMORY_HEADROOM; the old limits."""
    try:
        with open("/proc/self/statm") as handle:
            pages = int(handle.read().split()[0])
    except OSError:
        return None
    old = resource.getrlimit(resource.RLIMIT_AS)
    cap = pages * resource.getpagesize() + MEMORY_HEADROOM
    if old[0] != resource.RLIM_INFINITY and old[0] <= cap:
        return None
    resource.setrlimit(resource.RLIMIT_AS, (cap, old[1]))
    return old


def _judge_error(entry: str, case: Case, kwargs: dict[str, Any], err: Exception) -> None:
    """A RollMotionError naming an argument, an allowed error or a KNOWN one; else a failure."""
    if isinstance(err, rm.RollMotionError):
        names = (*case.args, *case.names)
        if not _names_an_argument(str(err), names) and _known(entry, err) is None:
            joined = ", ".join(names)
            pytest.fail(f"{entry}: the error names no argument ({joined}): {err} with {kwargs!r}")
    elif isinstance(err, MemoryError) and _known(entry, err) is None:
        pytest.fail(f"{entry}: MemoryError beyond {MEMORY_HEADROOM >> 30} GiB: a request not "
                    f"refused from its size, with {kwargs!r}")  # fmt: skip
    elif not isinstance(err, case.allowed) and _known(entry, err) is None:
        pytest.fail(f"{entry}: {type(err).__name__}: {err} with {kwargs!r}")


def draw_kwargs(data: st.DataObject, case: Case) -> dict[str, Any]:
    names = sorted(case.args)
    hostile: set[str] = set()
    if names:
        hostile = data.draw(st.sets(st.sampled_from(names), min_size=case.min_hostile,
                                    max_size=min(2, len(names))), label="hostile")  # fmt: skip
    return {name: data.draw(case.args[name].hostile if name in hostile else case.args[name].sane,
                            label=name) for name in names}  # fmt: skip


def examples(case: Case, long: bool) -> int:
    if long:
        total = sum(c.weight for c in REGISTRY.values())
        return max(10, round(LONG_EXAMPLES * case.weight / total))
    return max(5, round(CI_EXAMPLES * case.weight))


# The hypothesis profiles: "hostile-ci" derandomized (the same examples on every run, so that CI
# is reproducible), "hostile-long" random; "hostile-triage" without shrinking (the first
# failure of each entry, fast: ROLLMOTION_HOSTILE=triage). The number of examples of an entry
# is set by examples().
_COMMON: dict[str, Any] = {
    "deadline": None,
    "database": None,
    "print_blob": True,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large,
                              HealthCheck.filter_too_much],
}  # fmt: skip
settings.register_profile("hostile-ci", derandomize=True, **_COMMON)
settings.register_profile("hostile-long", derandomize=False, **_COMMON)
_NO_SHRINKING = [Phase.explicit, Phase.reuse, Phase.generate]
settings.register_profile("hostile-triage", derandomize=True, phases=_NO_SHRINKING, **_COMMON)


def exercise(entry: str, long: bool) -> None:
    case = REGISTRY[entry]
    profile = "hostile-triage" if TRIAGE else ("hostile-long" if long else "hostile-ci")

    phases = _NO_SHRINKING if TRIAGE else list(Phase)

    @settings(settings.get_profile(profile), max_examples=examples(case, long),
              derandomize=not long, phases=phases)  # fmt: skip
    @given(data=st.data())
    def run(data: st.DataObject) -> None:
        call_hostile(entry, case, draw_kwargs(data, case))

    run()


# -- the tests -----------------------------------------------------------------------------------
def _public_callables() -> set[str]:
    """Every public name, and every public function of the public modules."""
    names = set(rm.__all__)
    for module in ("paper", "decay", "io", "ikeda", "response", "waves"):
        for name in getattr(rm, module).__all__:
            if callable(getattr(getattr(rm, module), name)) and name not in rm.__all__:
                names.add(f"{module}.{name}")
    return names


def test_every_public_name_is_registered() -> None:
    covered = {name.split(".")[0] for name in REGISTRY} | set(REGISTRY) | set(EXEMPT)
    covered |= {f"paper.{n}" for n in ("example1", "example2", "table1", "table2", "Example")}
    covered |= {"ikeda." + n for n in _IKEDA_COVERED}
    missing = sorted(_public_callables() - covered - set(PENDING))
    assert not missing, f"add these to REGISTRY or EXEMPT in tests/test_hostile.py: {missing}"
    stale = sorted(name for name in PENDING if name in REGISTRY or name not in _public_callables())
    assert not stale, f"registered or gone: remove from PENDING: {stale}"


# ikeda names covered by the two ikeda entries or exempt, with the reason.
_IKEDA_COVERED = {
    "wave": "ikeda.components", "eddy": "ikeda.components",
    "friction": "same validation as wave and eddy (ikeda._components)",
    "bilge_keel": "same validation as wave and eddy (ikeda._components)",
    "from_ikeda": "takes an IkedaDamping built by simplified",
    "froude_scale": "a mapping of particulars, scaled",
    "compare_decay": "a decay record and particulars: both fuzzed in decay.analyze and simplified",
    "DecayComparison": "a result", "FittedDamping": "a result", "IkedaDamping": "a result",
}  # fmt: skip


@pytest.mark.parametrize("entry", sorted(REGISTRY))
def test_hostile_values_give_a_result_or_a_clear_error(entry: str) -> None:
    exercise(entry, LONG)


@pytest.mark.parametrize(("entry", "kwargs", "was"), REGRESSIONS,
                         ids=[f"{e}-{w}" for e, _, w in REGRESSIONS])  # fmt: skip
def test_what_the_suite_found_stays_fixed(entry: str, kwargs: dict[str, Any], was: str) -> None:
    call_hostile(entry, REGISTRY[entry], kwargs)


@pytest.mark.hostile_long
@pytest.mark.skipif(LONG, reason="ROLLMOTION_HOSTILE=long already runs the long profile")
def test_hostile_long(request: pytest.FixtureRequest) -> None:
    """1e5 examples over all entries, randomized (``pytest -m hostile_long``)."""
    if "hostile_long" not in (request.config.option.markexpr or ""):
        pytest.skip("runs with -m hostile_long (1e5 examples)")
    failures = [f for f in map(_long_failure, sorted(REGISTRY)) if f]
    assert not failures, "\n".join(failures)


def _long_failure(entry: str) -> str | None:
    try:
        exercise(entry, long=True)
    except (AssertionError, pytest.fail.Exception) as err:
        return f"{entry}: {str(err).splitlines()[0]}"
    return None


def test_the_suite_catches_what_it_must() -> None:
    # A test that cannot fail is a defect: each kind of failure is caught.
    def raises(kind: type[BaseException], message: str = "x") -> Callable[..., Any]:
        def call(**kw: Any) -> Any:
            raise kind(message)

        return call

    for call in (raises(TypeError), raises(OverflowError), raises(ZeroDivisionError),
                 raises(rm.InvalidArgumentError, "something is wrong")):  # fmt: skip
        with pytest.raises(pytest.fail.Exception):
            call_hostile("probe", Case(call, {"x0": Arg(st.just(0), st.just(0))}), {"x0": 0})

    def warns(**kw: Any) -> float:
        return float(np.float64(1e308) * 10)  # RuntimeWarning: overflow

    with pytest.raises(pytest.fail.Exception, match="RuntimeWarning"):
        call_hostile("probe", Case(warns, {}), {})
    call_hostile("probe", Case(raises(rm.InvalidArgumentError, "x0 = nan: must be finite"),
                               {"x0": Arg(st.just(0), st.just(0))}), {"x0": 0})  # fmt: skip
