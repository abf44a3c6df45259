"""rm.identify: coefficients recovered from synthetic decays with noise and an offset, the
release, resampling, the errors, the `fit` command, and the KVLCC2 model test."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import numpy as np
import pytest

import rollmotion as rm
from conftest import shared_path
from rollmotion.cli import main

NONLINEAR_CASES = {  # coefficients, x0 (rad), duration (s), dt (s), offset (rad)
    "softening": ({"d1": 0.02, "d2": 0.1, "c1": 1.0, "c3": -0.4}, 0.3, 80.0, 0.01, 0.003),
    "kvlcc2-like": ({"d1": 0.005, "d2": 0.1, "c1": 6.06, "c3": 5.2}, 0.17, 60.0, 0.01, -0.0005),
    "paper-period": ({"d1": 0.04, "d2": 0.05, "c1": 0.3948, "c3": 0.05}, 0.5, 150.0, 0.05, 0.002),
    "strongly-softening": ({"d1": 0.05, "d2": 0.3, "c1": 2.0, "c3": -1.5}, 0.4, 40.0, 0.02, -0.004),
}
TOLERANCES = {"d1": 0.05, "d2": 0.03, "c1": 0.003, "c3": 0.12}  # the figures


def synthetic(coefficients, x0, duration, dt, offset, seed=0, noise=1e-4):
    model = rm.RollModel.from_coefficients(**coefficients)
    run = rm.simulate(model, x0, 0.0, t_end=duration, dt=dt)
    rng = np.random.default_rng(seed)
    return run.t, run.x + offset + noise * rng.standard_normal(run.x.size)


@pytest.mark.parametrize("case", NONLINEAR_CASES)
def test_nonlinear_decay_with_noise_and_offset(case):
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES[case]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    fit = rm.identify(t, x)
    for name, tolerance in TOLERANCES.items():
        assert fit.coefficients[name] == pytest.approx(coefficients[name], rel=tolerance), name
    assert fit.offset == pytest.approx(offset, abs=2e-5)
    assert fit.rms == pytest.approx(1e-4, rel=0.1)  # the residual is the noise
    assert not fit.resampled
    # The standard errors are honest here (white noise, the right model): within 4.5 of them.
    for name in ("d1", "d2", "c1", "c3", "offset"):
        true = offset if name == "offset" else coefficients[name]
        value = fit.offset if name == "offset" else fit.coefficients[name]
        assert abs(value - true) < 4.5 * fit.standard_errors[name], name
    # The start (energy method) was already near: never nonsense.
    for name in ("d1", "d2", "c1"):
        assert fit.start[name] == pytest.approx(coefficients[name], rel=0.3), name


def test_linear_model_and_other_terms():
    t, x = synthetic({"d1": 0.06, "c1": 2.0}, 0.2, 40.0, 0.01, 0.001, noise=0.0)
    fit = rm.identify(t, x, damping="linear", restoring="c1")
    assert fit.coefficients == pytest.approx({"d1": 0.06, "c1": 2.0}, rel=1e-5)
    assert fit.rms < 1e-7
    # Cubic damping and quintic restoring, noise-free.
    true = {"d1": 0.01, "d3": 0.5, "c1": 1.0, "c3": -0.3, "c5": 0.1}
    t, x = synthetic(true, 0.5, 100.0, 0.02, 0.0, noise=0.0)
    fit = rm.identify(t, x, damping=("linear", "cubic"), restoring=("c1", "c3", "c5"))
    assert fit.coefficients == pytest.approx(true, rel=1e-3)
    assert fit.model.damping.quadratic == 0.0


def test_equivalent_damping_ratio_follows_the_cycles():
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    fit = rm.identify(*synthetic(coefficients, x0, duration, dt, offset))
    a = fit.analysis
    big = a.cycle_amplitudes > 0.05
    np.testing.assert_allclose(fit.damping_ratio_at(a.cycle_amplitudes[big]),
                               a.damping_ratios[big], rtol=0.05)  # fmt: skip
    assert fit.natural_frequency_at(0.0) == pytest.approx(1.0, rel=1e-3)
    # The fitted decay, simulated again, is what the fit compared with the record.
    again = fit.simulate()
    np.testing.assert_allclose(again.x + fit.offset, fit.fitted, atol=1e-12)
    assert again.t[-1] == pytest.approx(fit.t[-1] - fit.t_start)
    summary = fit.summary()
    for name in ("d1", "d2", "c1", "c3", "x0", "v0", "offset", "rms", "damped period"):
        assert name in summary
    assert repr(fit).startswith("DecayFit(d1=")


def test_release_after_a_hold_and_explicit_window():
    coefficients, x0, _, dt, offset = NONLINEAR_CASES["softening"]
    t_decay, x_decay = synthetic(coefficients, x0, 60.0, dt, offset)
    hold = np.arange(1, 501) * -dt
    t = np.concatenate([hold[::-1], t_decay]) + 5.0
    rng = np.random.default_rng(5)
    x = np.concatenate([x0 + offset + 1e-4 * rng.standard_normal(hold.size), x_decay])
    fit = rm.identify(t, x)
    assert fit.t_start == pytest.approx(5.0, abs=10 * dt)  # the walk out of the noise band
    assert fit.coefficients["d2"] == pytest.approx(0.1, rel=0.03)
    window = rm.identify(t, x, t_start=5.0, t_end=35.0)
    assert window.t_start == pytest.approx(5.0)
    assert window.t[-1] == pytest.approx(35.0)
    assert window.coefficients["c1"] == pytest.approx(1.0, rel=3e-3)


def test_non_uniform_record_is_resampled():
    coefficients, x0, duration, _, offset = NONLINEAR_CASES["softening"]
    model = rm.RollModel.from_coefficients(**coefficients)
    run = rm.simulate(model, x0, 0.0, t_end=duration, dt=0.002)
    rng = np.random.default_rng(2)
    keep = np.sort(rng.choice(np.arange(1, run.t.size - 1), size=7000, replace=False))
    keep = np.concatenate([[0], keep, [run.t.size - 1]])
    fit = rm.identify(run.t[keep], run.x[keep] + offset)
    assert fit.resampled
    assert "not uniformly sampled" in fit.notes[0]
    assert fit.coefficients["d2"] == pytest.approx(0.1, rel=1e-2)
    assert fit.coefficients["c1"] == pytest.approx(1.0, rel=1e-3)


def test_pandas_series():
    pd = pytest.importorskip("pandas")
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    from_series = rm.identify(pd.Series(x, index=t))
    assert from_series.coefficients == pytest.approx(rm.identify(t, x).coefficients, rel=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"damping": ("linear", "viscous")}, "'viscous' is not a term"),
        ({"damping": ("linear", "linear")}, "repeated"),
        ({"damping": ()}, "at least one term"),
        ({"restoring": ("c3",)}, "must include 'c1'"),
        ({"method": "derivatives"}, "only method is 'rk4'"),
        ({"t_end": 0.0}, "t_end = 0.0: must be after the release"),
        ({"t_end": 0.15}, "too few"),
        ({"max_nfev": 0}, "max_nfev = 0"),
        ({"damping": None}, r"damping = None: must be a term name or a sequence of them"),
        ({"restoring": None}, r"restoring = None: must be a term name"),
        ({"damping": 3}, r"damping = 3: must be a term name"),
        ({"damping": ("linear", 3)}, r"damping = \('linear', 3\): 3 is not a term"),
    ],
)
def test_bad_arguments(kwargs, message):
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.identify(t, x, **kwargs)


def test_failures_are_clear():
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    with pytest.raises(rm.ConvergenceError, match="did not converge within max_nfev = 2"):
        rm.identify(t, x, max_nfev=2)
    noise = 1e-3 * np.random.default_rng(0).standard_normal(t.size)
    with pytest.raises(rm.InvalidArgumentError, match="not a decay"):
        rm.identify(t, noise)
    # A beat of two frequencies is no free decay of a one-degree-of-freedom model.
    beat = 0.2 * np.exp(-0.01 * t) * (np.cos(1.0 * t) + 0.8 * np.cos(1.6 * t))
    with pytest.raises(rm.RollMotionError, match="not"):
        rm.identify(t, beat, t_start=0.0)


# -- the `fit` command ----------------------------------------------------------------------------
def test_fit_command(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    csv = tmp_path / "decay.csv"
    np.savetxt(csv, np.column_stack([t, np.degrees(x)]), delimiter=",", header="time,phi",
               comments="")  # fmt: skip
    plot = tmp_path / "fit.png"
    status = main(["fit", str(csv), "--time", "time", "--angle", "phi", "--units", "deg",
                   "--plot", str(plot)])  # fmt: skip
    out = capsys.readouterr().out
    assert status == 0
    assert plot.stat().st_size > 10_000
    # The figure: units on every axis, the fitted ζ(A) over the measured amplitudes only.
    from rollmotion.plotting import decay_fit

    fit = rm.identify(t, x)
    top, bottom = decay_fit(fit, units="deg").axes
    assert top.get_xlabel() == "time t (s)" and top.get_ylabel() == "roll angle (deg)"
    assert bottom.get_xlabel() == "amplitude of the cycle (deg)"
    fitted = next(line for line in bottom.lines if line.get_label().startswith("fitted"))
    a = np.degrees(fit.analysis.cycle_amplitudes)
    assert fitted.get_xdata().min() == pytest.approx(a.min())
    assert fitted.get_xdata().max() == pytest.approx(a.max())
    with pytest.raises(rm.InvalidArgumentError, match="units = 'grad'"):
        decay_fit(fit, units="grad")
    d2 = float(next(line for line in out.splitlines() if "d2 =" in line).split()[2])
    assert d2 == pytest.approx(0.1, rel=0.03)
    for text in ("+-", "damped period", "natural period", "zeta against amplitude", "rms"):
        assert text in out


def test_fit_command_errors(tmp_path, capsys):
    csv = tmp_path / "decay.csv"
    csv.write_text("time,roll\n0,1\n1,2\n")
    assert main(["fit", str(csv)]) == 1
    assert "angle = 'phi': no such column" in capsys.readouterr().err
    assert main(["fit", str(tmp_path / "missing.csv")]) == 1
    assert "No such file" in capsys.readouterr().err
    assert main(["fit", str(csv), "--angle", "roll", "--damping", "viscous"]) == 1
    assert "not a term" in capsys.readouterr().err


# -- the real KVLCC2 model test (not in the repository) ------------------------------------------
def test_kvlcc2_fit_reproduces_the_decay():
    path = shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv")
    t, x = rm.io.read_decay(path, time="time", angle="phi")
    fit = rm.identify(t, x, damping=("linear", "quadratic"), restoring=("c1", "c3"))
    assert fit.t_start == pytest.approx(24.92, abs=0.05)
    assert fit.resampled  # the record's times jitter by about 1e-5 s
    window = fit.t - fit.t_start <= 60.0
    assert fit.t[window][-1] - fit.t_start == pytest.approx(60.0, abs=0.02)
    rms_60 = math.sqrt(float(np.mean(fit.residual[window] ** 2)))
    release_amplitude = abs(float(x[np.searchsorted(t, fit.t_start)]) - fit.offset)
    assert rms_60 <= 0.02 * release_amplitude
    assert fit.analysis.damped_period == pytest.approx(2.54, abs=0.01)
    # The fitted model's own decay has the same period.
    own = rm.decay.analyze(fit.t, fit.fitted)
    assert own.damped_period == pytest.approx(fit.analysis.damped_period, rel=2e-3)
    assert fit.coefficients["d2"] > 0 and fit.coefficients["d1"] > 0
    assert abs(math.degrees(fit.offset)) < 0.05


# -- scales, units, negative damping --------------------------------------------------------------
@pytest.mark.parametrize("scale", [1e-50, 1e-12, 1e12, 1e50])
def test_the_fit_is_scale_free(scale):
    # The record S·x is the exact decay of the model with d2/S and c3/S²: the fit finds it.
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    reference = rm.identify(t, x)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.RangeWarning)  # beyond π/2 at 1e12
        fit = rm.identify(t, scale * x)
    powers = {"d1": 0, "d2": 1, "c1": 0, "c3": 2}
    for name, power in powers.items():
        assert fit.coefficients[name] * scale**power == pytest.approx(
            reference.coefficients[name], rel=1e-6
        ), name
        assert fit.standard_errors[name] * scale**power == pytest.approx(
            reference.standard_errors[name], rel=1e-3
        ), name
    assert fit.offset / scale == pytest.approx(reference.offset, rel=1e-6)
    assert fit.rms / scale == pytest.approx(reference.rms, rel=1e-6)


@pytest.mark.parametrize(("scale", "side"), [(1e-300, "below"), (1e-70, "below"),
                                             (1e70, "above"), (1e200, "above")])  # fmt: skip
def test_scales_floating_point_cannot_fit_are_clear_errors(scale, side):
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning on the way, no ZeroDivisionError
        warnings.simplefilter("ignore", rm.RangeWarning)
        with pytest.raises(rm.InvalidArgumentError,
                           match=rf"x: the record's largest excursion .* rad is {side} the "
                           r"1e-60 to 1e\+60 rad a fit can take"):  # fmt: skip
            rm.identify(t, scale * x)


def test_degrees_read_as_radians_warn():
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    degrees = np.degrees(x)  # x0 = 17.2 "rad"
    for call in (lambda: rm.identify(t, degrees), lambda: rm.decay.analyze(t, degrees)):
        with pytest.warns(rm.RangeWarning, match=r"x: angles up to 17\.36 exceed π/2 .* is the "
                          r"record in degrees\? Read it with units='deg'"):  # fmt: skip
            call()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # radians that a ship can reach: no warning
        rm.identify(t, x)
        rm.decay.analyze(t, x)


def test_negative_damping_is_said_with_where_it_produces_energy():
    from rollmotion._decay_fit import check_damping

    # ζ_eq(A) = d1/(2ω) + 4/(3π)·d2·A with ω = 1: negative below A = 3π·0.005/(4·0.1).
    check = check_damping(rm.RollModel.from_coefficients(d1=-0.01, d2=0.1, c1=1.0), (0.2, 0.3))
    assert check.negative == ("d1",)
    ((lo, hi),) = check.amplitude_ranges
    assert lo == 0.0 and hi == pytest.approx(3 * math.pi * 0.005 / 0.4, rel=1e-6)
    ((lo, hi),) = check.velocity_ranges  # d1 + d2·|v| < 0 below |v| = 0.1
    assert lo == 0.0 and hi == pytest.approx(0.1, rel=1e-6)
    assert "outside the record's amplitudes" in check.message()
    # Negative d2: ζ_eq < 0 above A = 3π·0.01/(4·0.1), up to π/2; it pushes above |v| = 0.2.
    check = check_damping(rm.RollModel.from_coefficients(d1=0.02, d2=-0.1, c1=1.0), (0.1, 0.3))
    ((lo, hi),) = check.amplitude_ranges
    assert lo == pytest.approx(3 * math.pi * 0.01 / 0.4, rel=1e-6) and hi == pytest.approx(
        math.pi / 2
    )
    assert check.velocity_ranges[0][0] == pytest.approx(0.2, rel=1e-6)
    assert "within the record's amplitudes" in check.message()
    # Softening: checked up to the angle of vanishing stability, √(c1/-c3).
    check = check_damping(rm.RollModel.from_coefficients(d1=0.02, d2=-0.1, c1=1.0, c3=-4.0),
                          (0.1, 0.3))  # fmt: skip
    assert check.checked_up_to == pytest.approx(0.5)
    assert (
        check_damping(rm.RollModel.from_coefficients(d1=0.02, d2=0.1, c1=1.0), (0.1, 0.3)) is None
    )


def test_negative_damping_of_kvlcc2_six_term_fit():
    path = shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv")
    t, x = rm.io.read_decay(path, time="time", angle="phi")
    with pytest.warns(rm.NegativeDampingWarning, match=r"negative damping coefficient d2 = "
                      r"-0\.06\d+ \+- 0\.0\d+"):  # fmt: skip
        fit = rm.identify(t, x, damping=("linear", "quadratic", "cubic"),
                          restoring=("c1", "c3", "c5"))  # fmt: skip
    assert fit.coefficients["d2"] == pytest.approx(-0.066, abs=0.005)
    # d1 + d2·|v| + d3·v² has no real root: the model still dissipates at every speed and
    # amplitude; the negative d2 trades against d1 and d3.
    assert fit.damping_check.amplitude_ranges == ()
    assert fit.damping_check.velocity_ranges == ()
    assert any("negative damping coefficient d2" in note for note in fit.notes)
    summary = fit.summary()
    assert "<- negative damping" in summary
    assert "stays positive at every amplitude" in summary
    # A cubic damping fitted as linear + quadratic: d1 < 0, and the model gains energy below
    # 0.089 rad, under the record's smallest cycle.
    t2, x2 = synthetic({"d3": 2.0, "c1": 1.0}, 0.4, 60.0, 0.01, 0.0, noise=0.0)
    with pytest.warns(rm.NegativeDampingWarning, match=r"d1 = -0\.052\d+ \+- .* the equivalent "
                      r"linear damping is negative for amplitudes 0 rad \(0 deg\) to 0\.0888 rad "
                      r"\(5\.09 deg\) \(outside the record's amplitudes"):  # fmt: skip
        fit = rm.identify(t2, x2)
    ((lo, hi),) = fit.damping_check.amplitude_ranges
    assert lo == 0.0 and hi < fit.analysis.cycle_amplitudes.min()
    assert fit.damping_ratio_at(hi) == pytest.approx(0.0, abs=1e-5)


# -- the command line in subprocesses ------------------------------------------------------------
def run_fit(*args):
    return subprocess.run([sys.executable, "-m", "rollmotion", "fit", *map(str, args)],
                          capture_output=True, text=True, timeout=120)  # fmt: skip


def write_record(path, t, x):
    np.savetxt(path, np.column_stack([t, x]), delimiter=",", header="time,phi", comments="")
    return path


@pytest.mark.parametrize(("scale", "message"), [
    (1e-300, "is below the 1e-60 to 1e+60 rad a fit can take"),
    (1e200, "is above the 1e-60 to 1e+60 rad a fit can take"),
])  # fmt: skip
def test_fit_command_on_records_floating_point_cannot_fit(tmp_path, scale, message):
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    result = run_fit(write_record(tmp_path / "d.csv", t, scale * x))
    assert result.returncode == 1
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("rollmotion: error: x: the record's largest excursion")
    assert message in lines[0]


def test_fit_command_warns_of_degrees_and_negative_damping_on_one_line_each(tmp_path):
    coefficients, x0, duration, dt, offset = NONLINEAR_CASES["softening"]
    t, x = synthetic(coefficients, x0, duration, dt, offset)
    result = run_fit(write_record(tmp_path / "deg.csv", t, np.degrees(x)))
    assert result.returncode == 0, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr  # read_decay and identify say it once
    assert lines[0].startswith("rollmotion: warning: ") and "units='deg'" in lines[0]
    assert "--units deg" in lines[0]
    t2, x2 = synthetic({"d3": 2.0, "c1": 1.0}, 0.4, 60.0, 0.01, 0.0)
    result = run_fit(write_record(tmp_path / "neg.csv", t2, x2))
    assert result.returncode == 0, result.stderr
    assert "<- negative damping" in result.stdout
    assert "note: negative damping coefficient" in result.stdout
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and "rollmotion: warning: identify: negative damping" in lines[0]


# -- review 23: the fit's self-checks -------------------------------------------------------------
def dop853_decay(coefficients, x0, duration, dt):
    """A free decay of x'' + d1·x' + d2·|x'|·x' + c1·x + c3·x³ = 0 by scipy's DOP853 (rtol 1e-11),
    independent of the package's RK4.
    """
    from scipy.integrate import solve_ivp

    d1, d2, c1, c3 = (coefficients.get(k, 0.0) for k in ("d1", "d2", "c1", "c3"))

    def rhs(_, y):
        return [y[1], -(d1 * y[1] + d2 * abs(y[1]) * y[1]) - (c1 * y[0] + c3 * y[0] ** 3)]

    t = np.arange(0.0, duration + dt / 2, dt)
    run = solve_ivp(rhs, (0.0, t[-1]), [x0, 0.0], method="DOP853", rtol=1e-11, atol=1e-13,
                    dense_output=True)  # fmt: skip
    return t, run.sol(t)[0]


def test_a_negative_coefficient_within_its_noise_of_zero_is_noted_not_warned():
    # A pure quadratic damping fitted with d1 and d2: d1 comes out negative in about half the
    # records, within its standard error of zero; each of those warned before review 23.
    t, clean = dop853_decay({"d2": 0.1, "c1": 1.0, "c3": -0.4}, 0.3, 80.0, 0.05)
    negative = 0
    for seed in range(6):
        x = clean + 0.003 * np.random.default_rng(seed).standard_normal(t.size)
        with warnings.catch_warnings():
            warnings.simplefilter("error", rm.NegativeDampingWarning)
            fit = rm.identify(t, x)
        d1, error = fit.coefficients["d1"], fit.standard_errors["d1"]
        assert abs(d1) < 2.5 * error  # the truth, 0, within its noise
        assert fit.coefficients["d2"] == pytest.approx(0.1, abs=3 * fit.standard_errors["d2"])
        if d1 < 0:
            negative += 1
            assert any("indistinguishable from no such term" in n for n in fit.notes)
            assert "<- negative damping" in fit.summary()
    assert negative >= 2  # seeds 1 and 3 (and more): the case the test is about


def test_a_fit_that_misses_the_record_warns():
    # Review 23: a linear damping fitted to a strongly quadratic decay converged with an rms of
    # 2.8 % of the amplitude, 1e4 times the noise, and said nothing.
    t, x = dop853_decay({"d1": 0.005, "d2": 0.3, "c1": 1.0}, 0.4, 80.0, 0.05)
    with pytest.warns(rm.ConvergenceWarning, match=r"misses the record by more than its noise: "
                      r"rms 0\.011\d* is 2\.\d+ % of the record's amplitude"):  # fmt: skip
        fit = rm.identify(t, x, damping="linear", restoring="c1")
    assert any("lacks a term" in note for note in fit.notes)
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        right = rm.identify(t, x, damping=("linear", "quadratic"), restoring="c1")
        assert right.coefficients["d2"] == pytest.approx(0.3, rel=1e-5)
        # Noise of 10 % of the amplitude: an rms of 19 %, but no more than the noise.
        noisy = x + 0.04 * np.random.default_rng(0).standard_normal(x.size)
        rm.identify(t, noisy, damping=("linear", "quadratic"), restoring="c1")
