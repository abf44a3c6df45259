"""The parametric-response audit's response items: continuation over wide frequency ranges,
curves that turn back or start inside an instability tongue, GZ tables that end, and the
arguments of frequency_response, backbone and response_sweep; against scipy's DOP853 and closed
forms."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import brentq
from scipy.special import ellipk

import rollmotion as rm
from rollmotion.response import _trace_parametric

# the audit's hardening Duffing: resonance near 1.4 rad/s, folds at 1.2616 and 1.5556 rad/s
DUFFING = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=0.5),
                       forcing=rm.Harmonic(0.3, 1.0))  # fmt: skip
# softening, forced hard: the curve from the lower end turns back at a fold (0.647 rad/s)
SOFTENING = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0, c3=-1.0),
                         forcing=rm.Harmonic(0.2, 1.0))  # fmt: skip
# parametric roll alone: the principal tongue spans We = 0.926..1.071 rad/s
PARAMETRIC = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=0.2),
                          parametric=rm.Parametric(0.3, 1.0))  # fmt: skip
# a GZ table that ends at 40 deg with GZ still rising (no angle of vanishing stability)
TABLE = rm.Restoring.from_gz(np.arange(0, 41, 10.0), [0, 0.17, 0.33, 0.45, 0.5],
                             natural_period=12.0, units="deg")  # fmt: skip
TABLE_FORCED = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.05), TABLE,
                            forcing=rm.Harmonic(0.05, 0.5))  # fmt: skip


def dop853_amplitude(rhs, x0, v0, period, t_end):
    """max |x| over the last period of a DOP853 run (rtol 1e-12) to a whole number of periods
    >= t_end, the peaks refined by a cubic Hermite spline through (t, x, x')."""
    t_end = math.ceil(t_end / period) * period
    t = np.linspace(t_end - period, t_end, 2001)
    out = solve_ivp(rhs, (0.0, t_end), [x0, v0], method="DOP853", rtol=1e-12, atol=1e-15,
                    t_eval=t)  # fmt: skip
    x, v = out.y
    spline = CubicHermiteSpline(t, x, v)
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if t[0] <= r <= t[-1]]
    return max([*peaks, *np.abs(x)])


def duffing_rhs(w):
    def rhs(t, y):
        return [y[1], 0.3 * np.cos(w * t) - 0.1 * y[1] - y[0] - 0.5 * y[0] ** 3]

    return rhs


def messages(record, category=Warning):
    return [str(w.message) for w in record if issubclass(w.category, category)]


@pytest.fixture(scope="module")
def wide():
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(DUFFING, (0.3, 700.0))
    return curve, messages(record)


def test_a_wide_range_is_followed_end_to_end_without_jumping_branches(wide):
    """0.3..700 rad/s used to run from the lower branch at 2.39 rad/s onto the upper one at
    1.55 (a spurious fold of multiplier 0.80) and drop everything above 2.39 rad/s."""
    curve, record = wide
    assert [m for m in record if "truncation" not in m] == []
    assert curve.frequency[0] == 0.3 and curve.frequency[-1] == 700.0 and set(curve.branch) == {0}
    # each step changes W by at most ~5 % (7.5 % with the corrector's drift)
    assert np.max(np.abs(np.diff(np.log(curve.frequency)))) < 0.075
    assert [(f.kind, f.sweep) for f in curve.folds] == [("jump-down", "up"), ("jump-up", "down")]
    for fold in curve.folds:
        assert 0.3 <= fold.frequency <= 700.0 and abs(fold.multiplier - 1.0) < 1e-5
    # between the folds: three responses, the outer two stable, as DOP853 runs settle on them
    three = curve.at(1.4)
    assert three.stable.tolist() == [True, False, True]
    for i in (0, 2):
        x0, v0 = three.orbit(i, 0.0)
        reference = dop853_amplitude(duffing_rhs(1.4), float(x0) * 1.001, float(v0),
                                     2 * np.pi / 1.4, 600.0)  # fmt: skip
        assert abs(three.amplitude[i] / reference - 1) < 1e-6, (i, three.amplitude[i], reference)


@pytest.mark.parametrize("w", [5.0, 50.0])
def test_the_small_responses_above_resonance_match_dop853(wide, w):
    """A DOP853 run from the linear steady state, whose transient (the nonlinear correction,
    ~c3·A² of A) has died out by 150 s."""
    curve, _ = wide
    here = curve.at(w)
    assert len(here) == 1 and here.stable[0]
    linear = 0.3 / complex(1.0 - w * w, 0.1 * w)
    reference = dop853_amplitude(duffing_rhs(w), linear.real, -w * linear.imag, 2 * np.pi / w,
                                 150.0)  # fmt: skip
    assert abs(here.amplitude[0] / reference - 1) < 1e-6, (w, here.amplitude[0], reference)


@pytest.mark.parametrize("band", [(0.1, 300.0), (1e-8, 1e8)])
def test_ranges_that_failed_follow_the_same_curve(wide, band):
    """(0.1, 300) corrected a point to W = -1.56 rad/s and refined a fold there (an error naming
    a frequency never given); (1e-8, 1e8) raised numpy's LinAlgError on NaN monodromies."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(DUFFING, band)
    assert curve.frequency[0] == band[0] and curve.frequency[-1] == band[1]
    folds = [f.frequency for f in curve.folds]
    np.testing.assert_allclose(folds, [f.frequency for f in wide[0].folds], rtol=1e-9)
    for w in (5.0, 50.0):
        np.testing.assert_allclose(curve.at(w).amplitude, wide[0].at(w).amplitude, rtol=1e-9)
    # RK4 at floquet_steps may or may not resolve orbits 1e8 times slower than their natural
    # frequency: whichever it does, a point whose multipliers are not finite is not reported
    # stable, and then (only then) one warning says so
    finite = np.all(np.isfinite(curve.multipliers), axis=1)
    assert not np.any(curve.stable[~finite])
    unknown = [m for m in messages(record) if "are not finite" in m]
    assert len(unknown) == (0 if finite.all() else 1)
    if not finite.all():
        w = curve.frequency[~finite]
        assert f"W = {w.min():.6g}..{w.max():.6g} rad/s" in unknown[0]
    # the ends against closed forms: far above resonance the linear response M/|1 - W² + i·d·W|
    # (the cubic's share ~0.4·A² < 1e-11), at W = 1e-8 the static heel x + 0.5·x³ = M
    top = band[1]
    np.testing.assert_allclose(curve.amplitude[-1], 0.3 / abs(complex(1.0 - top * top, 0.1 * top)),
                               rtol=1e-9)  # fmt: skip
    if band[0] == 1e-8:
        static = brentq(lambda x: x + 0.5 * x**3 - 0.3, 0.0, 1.0)
        assert abs(curve.amplitude[0] / static - 1) < 3 * curve.truncation[0] + 1e-12


def test_a_fold_whose_multiplier_is_not_one_warns():
    """At H = 1 the folds' orbits are too coarse for their multipliers to be 1 (0.72 here)."""
    hardening = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=0.3),
                             rm.Harmonic(0.3, 1.0))  # fmt: skip
    with pytest.warns(rm.ConvergenceWarning, match=r"fold at W = 1\.418\d* rad/s has the "
                      r"multiplier 0\.718\d* nearest \+1"):  # fmt: skip
        rm.frequency_response(hardening, (0.5, 2.0), harmonics=1)


def test_a_curve_that_turns_back_is_followed_from_the_upper_end_as_well():
    """From 0.3 rad/s the curve turns at the fold at 0.647 rad/s and runs back to 0.3; the
    responses above (0.636 rad at 1.0 rad/s, 0.268 at 1.3, by DOP853) used to be missing."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(SOFTENING, (0.3, 1.5))
    assert not [m for m in messages(record) if "does not reach" in m]
    assert set(curve.branch) == {0, 1} and curve.frequency.max() == 1.5
    for w in (1.0, 1.3):
        here = curve.at(w)
        assert len(here) == 1 and here.stable[0]
        x0, v0 = here.orbit(0, 0.0)

        def rhs(t, y, w=w):
            return [y[1], 0.2 * np.cos(w * t) - 0.05 * y[1] - y[0] + y[0] ** 3]

        reference = dop853_amplitude(rhs, float(x0) * 1.001, float(v0), 2 * np.pi / w, 800.0)
        assert abs(here.amplitude[0] / reference - 1) < 1e-6, (w, here.amplitude[0], reference)


def test_a_part_of_the_range_not_reached_is_named():
    with pytest.warns(rm.ConvergenceWarning, match=r"does not reach W = 0\.\d+\.\.1\.5 rad/s of "
                      r"the range .*give start=\(W, x0, v0\)"):  # fmt: skip
        rm.frequency_response(SOFTENING, (0.3, 1.5), max_points=20)


def mathieu_det(we):
    """det(M - I) of the linear Mathieu equation's monodromy over two encounter periods (DOP853):
    zero at an edge of the principal tongue."""

    def rhs(t, y):
        return [y[1], -0.02 * y[1] - 0.25 * y[0] * (1 + 0.3 * np.cos(we * t))]

    period = 4 * np.pi / we
    columns = [solve_ivp(rhs, (0, period), e, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
               for e in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
    return float(np.linalg.det(np.array(columns).T - np.eye(2)))


def test_a_range_that_starts_inside_the_tongue_has_its_stable_branch():
    """From 0.95 rad/s (inside the tongue) only the unstable branch from the upper edge used to
    be traced: the stable roll at We = 1.0 (DOP853: 0.5393 rad) was missing, silently."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(PARAMETRIC, (0.95, 1.3))
    assert not [m for m in messages(record) if "upright" in m]
    assert curve.frequency.min() == 0.95 and curve.frequency.max() == 1.3
    # the lower edge, below the range, where the branch that reaches 1.0 rad/s leaves upright
    lower = [b for b in curve.bifurcations if b < 0.95]
    assert len(lower) == 1 and 0.92 < lower[0] < 0.93
    assert abs(mathieu_det(lower[0])) < 1e-8
    here = curve.at(1.0)
    assert here.stable.tolist() == [True]
    x0, v0 = here.orbit(0, 0.0)

    def rhs(t, y):
        return [y[1], -0.02 * y[1] - (0.25 * y[0] + 0.2 * y[0] ** 3) * (1 + 0.3 * np.cos(t))]

    reference = dop853_amplitude(rhs, float(x0) * 1.001, float(v0), 4 * np.pi, 2500.0)
    assert abs(here.amplitude[0] / reference - 1) < 1e-6, (here.amplitude[0], reference)


def test_a_range_inside_the_tongue_is_not_said_to_be_stable():
    """0.95..1.05 rad/s has no tongue edge: it used to warn 'the upright state is stable' and
    return nothing, where it is unstable and the stable roll is 0.54 rad at 1.0 rad/s."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(PARAMETRIC, (0.95, 1.05))
    assert not [m for m in messages(record) if "stable over" in m]
    assert len(curve) > 0 and curve.at(1.0).stable.tolist() == [True]
    np.testing.assert_allclose(curve.at(1.0).amplitude,
                               rm.frequency_response(PARAMETRIC, (0.6, 1.4)).at(1.0).amplitude,
                               rtol=1e-9)  # fmt: skip


def test_without_the_search_beyond_the_range_the_warnings_say_unstable(monkeypatch):
    """Where the tongue edges beyond the range are not found, the warning says what the upright
    state's Floquet multipliers say: unstable (and that the rolling branches were missed)."""
    monkeypatch.setattr(_trace_parametric, "BEYOND", 1.0 + 1e-12)
    monkeypatch.setattr(_trace_parametric, "TONGUE_WINDOW", 0.0)  # nor the tongue's own
    with pytest.warns(rm.ConvergenceWarning, match=r"upright state is unstable over We = "
                      r"0\.95\.\.1\.05 rad/s \(\|μ\| = 1\.\d+ > 1"):  # fmt: skip
        assert len(rm.frequency_response(PARAMETRIC, (0.95, 1.05))) == 0
    with pytest.warns(rm.ConvergenceWarning, match=r"unstable at We = 0\.95 rad/s .* no tongue "
                      r"edge was found below it"):  # fmt: skip
        rm.frequency_response(PARAMETRIC, (0.95, 1.3))


def test_the_end_of_a_gz_table_stops_the_curve_with_a_range_warning():
    """The orbits used to pass the table's last angle between the balance's samples, with NaN
    monodromies and a bare numpy LinAlgError."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        curve = rm.frequency_response(TABLE_FORCED, (0.3, 0.8))
    ends = messages(record, rm.RangeWarning)
    assert ends and all("GZ table's last angle 0.6981 rad (40 deg)" in m for m in ends)
    assert any("does not reach W = " in m for m in messages(record, rm.ConvergenceWarning))
    assert np.all(np.isfinite(curve.multipliers))
    assert curve.amplitude.max() <= TABLE.max_angle
    parametric = rm.RollModel(rm.Damping(linear=0.02), TABLE, parametric=rm.Parametric(0.5, 1.0))
    with pytest.warns(rm.RangeWarning, match=r"last angle 0\.6981 rad \(40 deg\) at We = "):
        curve = rm.frequency_response(parametric, (0.8, 1.4))
    assert np.all(np.isfinite(curve.multipliers))
    assert curve.amplitude.max() <= TABLE.max_angle


def test_a_sweep_that_leaves_the_gz_table_is_not_a_capsize():
    for direction in ("both", None):
        with pytest.warns(rm.RangeWarning, match=r"left the GZ table's range at 0\.6981 rad "
                          r"\(40 deg\)"):  # fmt: skip
            runs = rm.response_sweep(TABLE_FORCED, [0.5, 0.52], t_end=200.0, dt=0.1,
                                     direction=direction)  # fmt: skip
        assert runs.out_of_range.all() and not runs.capsized.any()
        assert np.isnan(runs.amplitude).all()
        assert runs.columns()["out_of_range"].all()
    with pytest.warns(rm.RangeWarning, match=r"0\.75 rad is beyond the GZ table's last angle"):
        bone = rm.backbone(TABLE_FORCED, [0.3, 0.75])
    assert np.isfinite(bone.frequency[0]) and np.isnan(bone.frequency[1])


def test_backbone_ignores_any_forcing():
    """A two-component wave moment used to be refused; the frequency is the exact Duffing one,
    π·√(c1(1 + εA²)) / (2K(m)), m = εA²/(2(1 + εA²)), ε = c3/c1."""
    forced = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=0.25, c3=0.3),
                          forcing=rm.Harmonics([0.1, 0.1], [0.5, 0.6], [0, 0]))  # fmt: skip
    bone = rm.backbone(forced, [0.5], harmonics=15)
    e = 0.3 / 0.25 * 0.25
    exact = math.pi * math.sqrt(0.25 * (1 + e)) / (2 * ellipk(e / (2 * (1 + e))))
    np.testing.assert_allclose(bone.frequency, [exact], rtol=1e-10)


def test_response_sweep_initial_must_be_a_pair():
    for initial in (0.0, (0.0,), (0.0, 0.0, 0.0), "ab"):
        with pytest.raises(rm.InvalidArgumentError, match=r"initial = .*: must be \(x0, v0\)"):
            rm.response_sweep(DUFFING, [1.0], t_end=10.0, dt=0.05, initial=initial)


def test_a_sweep_too_slow_for_its_step_is_refused_before_it_runs():
    """At 1e-6 rad/s the 4 measured periods keep 5e8 states (7.5 GiB): refused up front, where
    it used to run 14 s of RK4 first (and at 1e-8 rad/s, some 25 minutes)."""
    with pytest.raises(rm.OutputTooLargeError, match=r"frequency = 1e-06: the 4 measured periods"):
        rm.response_sweep(DUFFING, [1e-6], t_end=10.0, dt=0.05)
    with pytest.raises(rm.InvalidArgumentError, match=r"frequency = 1e-06: a run there takes "):
        rm.response_sweep(DUFFING, [1e-6], t_end=10.0, dt=1e-6)


def test_to_csv_names_a_path_that_is_not_one():
    results = [rm.backbone(DUFFING, [0.1]), rm.frequency_response(DUFFING, (0.5, 1.0)),
               rm.response_sweep(DUFFING, [1.0], t_end=60.0, dt=0.05)]  # fmt: skip
    for result in results:
        with pytest.raises(rm.InvalidArgumentError, match="path = None: must be a path"):
            result.to_csv(None)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: rm.backbone(DUFFING, [0.1], tol=-1), r"tol = -1\.0: a tolerance must be > 0"),
        (lambda: rm.backbone(DUFFING, [0.1], strict="no"), "strict = 'no': must be True or False"),
        (lambda: rm.frequency_response(DUFFING, (0.5, 1.0), tol=0.0), r"tol = 0\.0: a tolerance"),
        (lambda: rm.frequency_response(DUFFING, (0.5, 1.0), strict=1), "strict = 1: must be True"),
        (
            lambda: rm.response_sweep(DUFFING, [1.0], t_end=10.0, dt=0.05, steady_rtol=0),
            r"steady_rtol = 0\.0: a tolerance must be > 0",
        ),
        (
            lambda: rm.response_sweep(DUFFING, [1.0], t_end=10.0, dt=0.05, steady_rtol=-1),
            r"steady_rtol = -1\.0",
        ),
    ],
)
def test_meaningless_tolerances_and_flags_are_refused(call, match):
    with pytest.raises(rm.InvalidArgumentError, match=match):
        call()


def test_the_plot_draws_the_upright_state_unstable_inside_the_tongue():
    """From 0.95 rad/s to the upper edge (1.0706 rad/s) x = 0 is unstable: dashed, solid beyond."""
    pytest.importorskip("matplotlib")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rm.ConvergenceWarning)
        curve = rm.frequency_response(PARAMETRIC, (0.95, 1.3))
    figure = curve.plot()
    upright = [line for line in figure.axes[0].get_lines()
               if len(line.get_xdata()) == 2 and not np.any(line.get_ydata())]  # fmt: skip
    spans = sorted((tuple(line.get_xdata()), line.get_linestyle()) for line in upright)
    assert [style for _, style in spans] == ["--", "-"]
    (a, b), (c, d) = (span for span, _ in spans)
    assert a == 0.95 and b == c and 1.07 < b < 1.071 and d == 1.3
