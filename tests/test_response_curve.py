"""rm.frequency_response: harmonic balance and continuation against time integration, the textbook
formula and the structure of the curve (folds, isolas, stability)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

import rollmotion as rm

HARDENING = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=0.3),
                         rm.Harmonic(0.3, 1.0))  # fmt: skip
# a softening ship with physical quadratic damping (the README's), forced below capsize
SOFTENING = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.004),
                         rm.Restoring(c1=0.3948, c3=-0.2), rm.Harmonic(0.02, 0.6))  # fmt: skip
# damping that is weak at intermediate speeds (d2 < 0 < d3, still d2² < 4·d1·d3: dissipative):
# an isolated branch of large responses above the main resonance peak
ISOLA = rm.RollModel(rm.Damping(linear=0.05, quadratic=-0.3, cubic=0.5),
                     rm.Restoring(c1=1.0, c3=0.1), rm.Harmonic(0.0026, 1.0))  # fmt: skip


def steady_amplitude(model, w, x0, v0, periods=600, steps=1000):
    """max |x| over the last period of an RK4 run at wave frequency w (rm.simulate), the peak
    refined with scipy's cubic Hermite spline through (t, x, x'): independent of rollmotion's
    own peak search. Returns (amplitude, the change of the state over the last period)."""
    period = 2 * np.pi / w
    wave = model.forcing  # the model at frequency w (a GZ table has no flat coefficients)
    at_w = rm.RollModel(model.damping, model.restoring, rm.Harmonic(wave.amplitude, w, wave.phase))
    run = rm.simulate(at_w, x0, v0, t_end=periods * period,
                      dt=period / steps)  # fmt: skip
    t, x, v = run.t[-steps - 1 :], run.x[-steps - 1 :], run.v[-steps - 1 :]
    peaks = []
    for sign in (1, -1):
        spline = CubicHermiteSpline(t, sign * x, sign * v)
        i = int(np.argmax(sign * x))
        lo, hi = t[max(i - 2, 0)], t[min(i + 2, steps)]
        roots = [r for r in spline.derivative().roots() if lo <= r <= hi]
        peaks.append(max([sign * x[i], *(float(spline(r)) for r in roots)]))
    drift = max(abs(x[-1] - x[0]), abs(v[-1] - v[0]) / w)
    return max(peaks), drift


def check_stable_points(curve, model, rtol, perturbation=1e-3, slowest=0.97, periods=600):
    """Every stable point whose slowest multiplier is below ``slowest`` (the others lie within a
    few points of a fold, where the approach is too slow for a run of fixed length), run from a
    state 0.1 % off the orbit (the basins are narrow near a fold): time integration must settle
    on the balance's orbit."""
    checked = 0
    for i in np.flatnonzero(curve.stable & (curve.max_multiplier < slowest)):
        w = float(curve.frequency[i])
        x0, v0 = curve.orbit(i, 0.0)
        amplitude, drift = steady_amplitude(model, w, float(x0) * (1 + perturbation),
                                            float(v0) * (1 - perturbation), periods)  # fmt: skip
        assert drift < 1e-9 * curve.amplitude[i], (w, drift)
        assert abs(amplitude / curve.amplitude[i] - 1) < rtol, (w, amplitude, curve.amplitude[i])
        checked += 1
    return checked


def test_hardening_duffing_stable_points_match_long_simulations_to_1e6():
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=15)
    assert curve.truncation.max() < 1e-9
    checked = check_stable_points(curve, HARDENING, rtol=1e-6)
    assert checked >= 0.7 * curve.stable.sum()


def test_quadratic_damping_softening_ship_matches_simulations_to_1e6():
    """|v|·v damping (AFT samples it; its harmonics fall slowly) and a softening restoring."""
    curve = rm.frequency_response(SOFTENING, (0.3, 0.95), harmonics=21)
    assert curve.truncation.max() < 1e-8
    assert check_stable_points(curve, SOFTENING, rtol=1e-6) >= 20


def dop853_orbit_error(curve, rhs, samples=33):
    """The largest gap, relative to max |x|, between each point's orbit and scipy's DOP853
    (rtol 1e-12) started on it at t = 0 and run one wave period: stable and unstable points
    alike, since one period does not let an unstable orbit's error grow far (|μ| < 3 here)."""
    worst = 0.0
    for i in range(len(curve)):
        w = float(curve.frequency[i])
        t = np.linspace(0.0, 2 * np.pi / w, samples)
        x0, v0 = curve.orbit(i, 0.0)
        run = solve_ivp(rhs, (0.0, t[-1]), [float(x0), float(v0)], args=(w,), method="DOP853",
                        rtol=1e-12, atol=1e-14, t_eval=t)  # fmt: skip
        x, v = curve.orbit(i, t)
        gap = max(np.abs(run.y[0] - x).max(), np.abs(run.y[1] - v).max() / w)
        worst = max(worst, gap / curve.amplitude[i])
    return worst


def test_every_point_of_the_quadratic_damping_curve_is_an_orbit_of_dop853():
    """An independent integrator on every point, the unstable ones included (measured 1.2e-7
    at H = 21, where the truncation estimate is 1e-9; the issue asks 1e-5)."""

    def rhs(t, y, w):
        x, v = y
        return [v, 0.02 * np.cos(w * t) - 0.04 * v - 0.004 * abs(v) * v - 0.3948 * x + 0.2 * x**3]

    curve = rm.frequency_response(SOFTENING, (0.3, 0.95), harmonics=21)
    assert (~curve.stable).sum() >= 10 and len(curve.folds) == 2
    assert dop853_orbit_error(curve, rhs) < 1e-6


def test_unstable_points_leave_their_orbit():
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=15)
    i = int(np.flatnonzero(~curve.stable)[len(np.flatnonzero(~curve.stable)) // 2])
    x0, v0 = curve.orbit(i, 0.0)
    amplitude, _ = steady_amplitude(HARDENING, float(curve.frequency[i]), float(x0) + 1e-6,
                                    float(v0), periods=300)  # fmt: skip
    assert abs(amplitude / curve.amplitude[i] - 1) > 0.1
    assert curve.max_multiplier[i] > 1.0


def test_continuation_passes_both_folds_without_restarting():
    w0 = SOFTENING.natural_frequency
    curve = rm.frequency_response(SOFTENING, (0.5 * w0, 1.5 * w0))
    assert curve.frequency[0] == 0.5 * w0 and curve.frequency[-1] == 1.5 * w0
    assert len(curve.folds) == 2 and not curve.closed
    up, down = curve.folds  # in the order of the curve: the lower branch ends first
    assert (up.kind, up.sweep) == ("jump-up", "up")
    assert (down.kind, down.sweep) == ("jump-down", "down")
    assert down.frequency < up.frequency  # softening: the resonance leans to low frequencies
    # between the folds the curve runs backwards: three responses at one frequency
    mid = 0.5 * (up.frequency + down.frequency)
    three = curve.at(mid)
    assert len(three) == 3 and three.stable.tolist() == [True, False, True]
    # a fold is where a multiplier passes +1 (to the harmonic truncation, ~1e-7 here)
    for fold in curve.folds:
        assert abs(fold.multiplier - 1.0) < 1e-5
    np.testing.assert_array_equal(curve.jump_up, [up.frequency])
    np.testing.assert_array_equal(curve.jump_down, [down.frequency])


def test_folds_are_refined_to_where_the_curve_turns():
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=15)
    for fold in curve.folds:
        for dw in (1e-7, -1e-7):
            n = len(curve.at(fold.frequency + dw))
            beyond = dw > 0 if fold.sweep == "up" else dw < 0
            assert n == (1 if beyond else 3), (fold, dw, n)
        assert abs(fold.multiplier - 1.0) < 1e-8


def test_an_isola_is_followed_round_and_closes():
    main = rm.frequency_response(ISOLA, (0.95, 1.05), harmonics=15)
    # the main curve: one small peak (the isola inside the range is found too, as another branch:
    # test_response_coverage)
    assert main.amplitude[main.branch == 0].max() < 0.1
    # a state on the isola's upper branch, at wave phase 0 (x ≈ A·sin(Wt): x0 = 0, v0 = A·W)
    isola = rm.frequency_response(ISOLA, (0.95, 1.05), harmonics=15, start=(1.005, 0.0, 0.37))
    assert isola.closed
    np.testing.assert_allclose(isola.coefficients[0], isola.coefficients[-1], atol=1e-12)
    assert isola.amplitude.min() > 0.2 and isola.amplitude.max() > 0.36
    assert [f.kind for f in isola.folds] == ["jump-down", "jump-down"]  # both ends drop
    assert {f.sweep for f in isola.folds} == {"up", "down"}
    assert isola.stable.any() and (~isola.stable).any()
    # weakly damped up there (multipliers up to 0.99): longer runs
    assert check_stable_points(isola, ISOLA, rtol=1e-6, slowest=0.99, periods=3000) >= 10


def test_single_harmonic_balance_is_the_textbook_formula():
    """With H = 1 the balance is the classical frequency-response equation of the Duffing
    oscillator, [(ω0² - W² + 3/4·ε·A²)² + (d1·W)²]·A² = M² (cubic terms project exactly)."""
    with pytest.warns(rm.ConvergenceWarning, match="truncation estimate 2.2"):  # ε·A²/32 ~ 0.04
        curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=1)
    a, w = curve.first_harmonic, curve.frequency
    lhs = ((1.0 - w**2 + 0.75 * 0.3 * a**2) ** 2 + (0.1 * w) ** 2) * a**2
    # each point solves the balance to 1e-10 of its terms; the squared form doubles that
    np.testing.assert_allclose(lhs, 0.3**2, rtol=1e-9)
    np.testing.assert_allclose(curve.amplitude, curve.first_harmonic, rtol=1e-12)


def textbook_amplitude(eps, d1, m, w):
    """The first-harmonic amplitude of the textbook formula (one real root here)."""
    # y = A²: (9/16 ε²) y³ + (3/2 ε (1 - w²)) y² + ((1 - w²)² + d1² w²) y - m² = 0
    roots = np.roots([9 / 16 * eps**2, 1.5 * eps * (1 - w**2), (1 - w**2) ** 2 + (d1 * w) ** 2,
                      -(m**2)])  # fmt: skip
    real = [r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 0]
    assert len(real) == 1
    return np.sqrt(real[0])


def test_textbook_formula_error_for_small_eps_is_of_order_eps_squared():
    """The formula neglects the third harmonic a3 ~ ε·A³/32, which shifts the first by
    O((ε·A²)²): so its error is below (ε·A²)² and falls at least fourfold when ε halves
    (measured: 3.6 to 4.5 off the peak, 6 at the peak W = 1, where it is smaller still)."""
    frequencies = np.array([0.8, 0.95, 1.0, 1.05, 1.2])
    errors = {}
    for eps in (0.02, 0.01):
        model = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=eps),
                             rm.Harmonic(0.1, 1.0))  # fmt: skip
        curve = rm.frequency_response(model, frequencies, harmonics=9, continuation=False)
        formula = np.array([textbook_amplitude(eps, 0.1, 0.1, w) for w in frequencies])
        relative = np.abs(curve.first_harmonic / formula - 1)
        assert np.all(relative < (eps * curve.amplitude**2) ** 2), relative
        errors[eps] = relative
    ratio = errors[0.02] / errors[0.01]
    assert np.all(ratio > 3.5), ratio


def test_even_harmonics_where_the_model_is_not_symmetric():
    """The paper's v² damping is not odd: the orbit has a mean heel and even harmonics."""
    model = rm.RollModel(rm.Damping(linear=0.1, square=0.05), rm.Restoring(c1=1.0, c3=0.3),
                         rm.Harmonic(0.3, 1.0))  # fmt: skip
    curve = rm.frequency_response(model, (0.6, 1.1), harmonics=12)
    assert np.abs(curve.coefficients[:, 0]).max() > 1e-3  # a0, the mean heel
    assert np.abs(curve.coefficients[:, 3:5]).max() > 1e-4  # the second harmonic
    assert not np.allclose(curve.x_max, -curve.x_min)
    assert check_stable_points(curve, model, rtol=1e-6) >= 10


def test_natural_continuation_solves_at_the_given_frequencies():
    frequencies = np.linspace(0.5, 1.2, 8)
    natural = rm.frequency_response(HARDENING, frequencies, harmonics=15, continuation=False)
    np.testing.assert_array_equal(natural.frequency, frequencies)
    curve = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=15)
    for w, a in zip(natural.frequency, natural.amplitude):
        assert np.min(np.abs(curve.at(w).amplitude - a)) < 1e-10 * a


def test_natural_continuation_warns_at_a_fold():
    frequencies = np.linspace(0.5, 1.5, 101)  # passes the upper branch's end at 1.4216
    with pytest.warns(rm.ConvergenceWarning, match=r"W = 1\.4216\d rad/s.*a fold"):
        natural = rm.frequency_response(HARDENING, frequencies, harmonics=15, continuation=False)
    assert natural.frequency.max() == 1.42  # it stops at the last frequency before the fold


def test_truncation_warning_and_strict():
    with pytest.warns(rm.ConvergenceWarning, match="raise harmonics"):
        rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=3)
    with pytest.raises(rm.ConvergenceError, match="raise harmonics"):
        rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=3, strict=True)


def test_a_response_past_the_angle_of_vanishing_stability_stops_the_curve():
    ship = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0),
                        rm.Harmonic(0.12, 0.85))  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.ConvergenceWarning)
        with pytest.warns(rm.RangeWarning, match="angle of vanishing stability 1 rad"):
            curve = rm.frequency_response(ship, (0.05, 1.5))
    assert curve.frequency[-1] > 0.05 and curve.amplitude[-1] > 1.0


def test_amplitude_replaces_the_models_forcing():
    free = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=0.3))
    a = rm.frequency_response(free, (0.5, 2.0), amplitude=0.3, harmonics=9)
    b = rm.frequency_response(HARDENING, (0.5, 2.0), harmonics=9)
    np.testing.assert_allclose(a.amplitude, b.amplitude, rtol=1e-12)
    with pytest.raises(rm.InvalidArgumentError, match="needs a wave moment"):
        rm.frequency_response(free, (0.5, 2.0))


def test_phase_of_the_first_harmonic():
    """Below resonance in phase, at the linear resonance a quarter period behind, above in
    antiphase (the forcing's own phase is taken out)."""
    model = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0), rm.Harmonic(0.01, 1, 0.7))
    curve = rm.frequency_response(model, [0.2, 1.0, 5.0], harmonics=1, continuation=False)
    expected = np.arctan2(0.1 * curve.frequency, 1 - curve.frequency**2)
    np.testing.assert_allclose(curve.phase, expected, atol=1e-12)
    x, _v = curve.orbit(1, np.array([0.0, 1.0]))
    lag = expected[1]
    np.testing.assert_allclose(x, 0.1 * np.cos(np.array([0.0, 1.0]) + 0.7 - lag), rtol=1e-10)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"frequency": (1.0, 1.0)}, "low < high"),
        ({"frequency": (-1.0, 1.0)}, "frequency = -1.0"),
        ({"frequency": (0.5, np.inf)}, r"frequency\[1\] = inf"),
        ({"frequency": (0.5, 1.0), "harmonics": 0}, "harmonics = 0"),
        ({"frequency": (0.5, 1.0), "harmonics": 201}, "harmonics = 201"),
        ({"frequency": (0.5, 1.0), "amplitude": np.nan}, "amplitude = nan"),
        ({"frequency": (0.5, 1.0), "start": (2.0, 0.1, 0.0)}, r"start\[0\] = 2.0"),
        ({"frequency": (0.5, 1.0), "start": (0.7, 0.1)}, "must be \\(W, x0, v0\\)"),
        ({"frequency": (0.5, 1.0), "max_points": 0}, "max_points = 0"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.frequency_response(HARDENING, **kwargs)


def test_tables_and_plot(tmp_path):
    pytest.importorskip("matplotlib")
    curve = rm.frequency_response(HARDENING, (0.5, 2.0))
    frame = curve.to_pandas()
    assert len(frame) == len(curve) and {"frequency", "amplitude", "stable", "b7"} <= set(frame)
    curve.to_csv(tmp_path / "c.csv")
    data = np.genfromtxt(tmp_path / "c.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["amplitude"], curve.amplitude)
    assert list(curve.folds_table()["kind"]) == ["jump-down", "jump-up"]
    sweep = rm.response_sweep(HARDENING, np.linspace(0.6, 1.9, 6), t_end=400.0, dt=0.05)
    curve.plot(tmp_path / "c.png", backbone=True, sweep=sweep)
    assert (tmp_path / "c.png").stat().st_size > 10_000
    curve.plot(tmp_path / "phase.png", quantity="phase")
    with pytest.raises(rm.InvalidArgumentError, match="quantity = 'x'"):
        curve.plot(quantity="x")
    assert "2 folds" in repr(curve)
