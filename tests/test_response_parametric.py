"""Parametric roll in the response curves: the restoring R0(x)·(1 + a·cos(We·t + pe)) (the
Mathieu form), with the period it implies (twice the encounter period without a wave moment),
against scipy's DOP853."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicHermiteSpline

import rollmotion as rm
from rollmotion import _rollcore

Parametric = rm.Parametric


def with_parametric(model, parametric):
    return rm.RollModel(model.damping, model.restoring, model.forcing, parametric)


LINEAR = rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0, c3=0.3))
QUADRATIC = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.1), rm.Restoring(c1=1.0, c3=0.3))


def rhs_of(model, a, we, pe, wave=None):
    d, r = model.damping, model.restoring

    def rhs(t, y):
        x, v = y
        restoring = (r.c1 * x + r.c3 * x**3 + r.c5 * x**5) * (1 + a * np.cos(we * t + pe))
        damping = d.linear * v + d.quadratic * abs(v) * v + d.cubic * v**3 + d.square * v * v
        force = 0.0 if wave is None else wave[0] * np.cos(wave[1] * t + wave[2])
        return [v, force - damping - restoring]

    return rhs


def dop853_amplitude(model, a, we, x0, v0, period, periods, wave=None):
    """max |x| over the last period of a DOP853 run (rtol 1e-11), Hermite-refined."""
    rhs = rhs_of(model, a, we, 0.0, wave)
    t_end = periods * period
    t = np.linspace(t_end - period, t_end, 2001)
    out = solve_ivp(rhs, (0.0, t_end), [x0, v0], method="DOP853", rtol=1e-11, atol=1e-13,
                    t_eval=t)  # fmt: skip
    x, v = out.y
    spline = CubicHermiteSpline(t, x, v)
    peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if t[0] <= r <= t[-1]]
    return max([*peaks, *np.abs(x)])


def test_branch_points_are_where_the_upright_state_turns_unstable():
    """Without a wave moment the rolling branches leave x = 0 where its monodromy over two
    encounter periods has a multiplier +1 (the edges of the principal Mathieu tongue),
    checked by DOP853 on the linear Mathieu equation: det(M - I) = 0 there."""
    model = with_parametric(LINEAR, Parametric(0.3, 2.0))
    curve = rm.frequency_response(model, (1.6, 2.6), harmonics=9)
    assert len(curve.bifurcations) == 2
    lo, hi = curve.bifurcations
    assert 1.8 < lo < 2.0 < hi < 2.2
    for we in curve.bifurcations:
        period = 2 * 2 * np.pi / we
        rhs = rhs_of(rm.RollModel(rm.Damping(linear=0.05), rm.Restoring(c1=1.0)), 0.3, we, 0.0)
        columns = [solve_ivp(rhs, (0, period), e, method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
                   for e in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
        m = np.array(columns).T
        assert abs(np.linalg.det(m - np.eye(2))) < 1e-8, (we, m)
    # both branches start upright and leave the range at its top (linear damping: no fold)
    assert set(curve.branch) == {0, 1} and not curve.folds
    for b, we in zip((0, 1), curve.bifurcations):
        on = curve.branch == b
        assert curve.frequency[on][0] == we and curve.amplitude[on][0] == 0.0
        assert curve.frequency[on][-1] == 2.6


def test_parametric_response_has_twice_the_encounter_period_and_matches_dop853():
    model = with_parametric(QUADRATIC, Parametric(0.3, 2.0))
    curve = rm.frequency_response(model, (1.6, 2.6), harmonics=15)
    np.testing.assert_allclose(curve.base_frequency, curve.frequency / 2, rtol=1e-15)
    # odd harmonics of We/2 only: x(t + Te) = -x(t)
    np.testing.assert_array_equal(curve.coefficients[:, 3:5], 0.0)
    # one branch from the lower tongue edge round two folds back to the upper edge
    assert set(curve.branch) == {0}
    assert [f.kind for f in curve.folds] == ["jump-down", "jump-up"]
    assert curve.frequency[0] == curve.bifurcations[0]
    assert curve.frequency[-1] == curve.bifurcations[1]
    candidates = np.flatnonzero(curve.stable & (curve.max_multiplier < 0.9))
    assert len(candidates) >= 20
    for i in candidates[np.linspace(0, len(candidates) - 1, 4).astype(int)]:
        we = float(curve.frequency[i])
        x0, v0 = curve.orbit(i, 0.0)
        a = dop853_amplitude(QUADRATIC, 0.3, we, float(x0) * 1.001, float(v0), 4 * np.pi / we,
                             250)  # fmt: skip
        assert abs(a / curve.amplitude[i] - 1) < 1e-6, (we, a, curve.amplitude[i])


@pytest.mark.parametrize(("ratio", "even"), [(1.0, True), (2.0, False), (0.5, True)])
def test_parametric_term_beside_a_wave_moment(ratio, even):
    """A wave moment at W and the restoring varying at We = ratio·W, the ratio kept along the
    sweep: with We = W (one wave) the parametric term breaks the odd symmetry (even harmonics),
    with We = 2·W it keeps it; with We = W/2 the period is two wave periods (base W/2)."""
    forced = dataclasses.replace(QUADRATIC, forcing=rm.Harmonic(0.05, 1.0))
    model = with_parametric(forced, Parametric(0.2, ratio))
    curve = rm.frequency_response(model, (0.6, 1.4), harmonics=24)
    base = 0.5 if ratio == 0.5 else 1.0
    np.testing.assert_allclose(curve.base_frequency, base * curve.frequency, rtol=1e-15)
    assert (np.abs(curve.coefficients[:, 3:5]).max() > 1e-6) == even
    candidates = np.flatnonzero(curve.stable & (curve.max_multiplier < 0.9))
    for i in candidates[np.linspace(0, len(candidates) - 1, 3).astype(int)]:
        w = float(curve.frequency[i])
        x0, v0 = curve.orbit(i, 0.0)
        a = dop853_amplitude(QUADRATIC, 0.2, ratio * w, float(x0) * 1.001, float(v0),
                             2 * np.pi / (base * w), 200, wave=(0.05, w, 0.0))  # fmt: skip
        assert abs(a / curve.amplitude[i] - 1) < 1e-6, (w, a, curve.amplitude[i])


def test_floquet_of_the_mathieu_term_against_dop853():
    model = with_parametric(QUADRATIC, Parametric(0.3, 2.0))
    curve = rm.frequency_response(model, (1.6, 2.6), harmonics=15)
    i = int(np.argmax(curve.amplitude))
    w = float(curve.base_frequency[i])
    d, r = QUADRATIC.damping, QUADRATIC.restoring

    def variational(t, y):
        x, v = curve.orbit(i, t)
        k = (r.c1 + 3 * r.c3 * float(x) ** 2) * (1 + 0.3 * np.cos(2 * w * t))
        c = d.linear + 2 * d.quadratic * abs(float(v))
        phi = y.reshape(2, 2)
        return np.array([phi[1], -k * phi[0] - c * phi[1]]).ravel()

    out = solve_ivp(variational, (0, 2 * np.pi / w), np.eye(2).ravel(), method="DOP853",
                    rtol=1e-12, atol=1e-14)  # fmt: skip
    reference = np.sort_complex(np.linalg.eigvals(out.y[:, -1].reshape(2, 2)))
    np.testing.assert_allclose(np.sort_complex(curve.multipliers[i]), reference, atol=1e-7)


def test_stable_upright_state_warns_and_gives_an_empty_curve():
    model = with_parametric(LINEAR, Parametric(0.05, 2.0))  # a/2 < d1: no tongue
    with pytest.warns(rm.ConvergenceWarning, match="no parametric roll"):
        curve = rm.frequency_response(model, (1.6, 2.6))
    assert len(curve) == 0


def test_parametric_arguments():
    model = with_parametric(LINEAR, Parametric(0.3, 2.0))
    with pytest.raises(rm.InvalidArgumentError, match="continuation = False"):
        rm.frequency_response(model, [1.9, 2.0], continuation=False)
    odd_ratio = with_parametric(dataclasses.replace(LINEAR, forcing=rm.Harmonic(0.05, 1.0)),
                                Parametric(0.2, np.sqrt(2.0)))  # fmt: skip
    with pytest.raises(rm.InvalidArgumentError, match="a ratio q/p with p <= 4"):
        rm.frequency_response(odd_ratio, (0.6, 1.4))
    with pytest.raises(rm.InvalidArgumentError, match=r"parametric\[1\] = nan"):
        _rollcore.monodromy(LINEAR._core, np.ones(1), np.zeros((1, 3)),
                            parametric=(0.1, np.nan, 0.0))  # fmt: skip


def test_a_separate_varying_restoring_r1_against_dop853():
    """R = R0(x) + a·cos(We·t)·R1(x) with its own R1 (softening where R0 hardens): the curve's
    stable points against DOP853 long runs and the Floquet multipliers against a DOP853
    monodromy of δx'' + D'·δx' + (R0' + a·cos(We·t)·R1')·δx = 0."""
    r0, d = QUADRATIC.restoring, QUADRATIC.damping
    r1 = rm.Restoring(c1=1.0, c3=-0.5)
    model = rm.RollModel(d, r0, None, rm.Parametric(0.3, 2.0, 0.0, r1))
    curve = rm.frequency_response(model, (1.6, 2.6), harmonics=15)
    assert len(curve) > 20 and curve.stable.any()

    def rhs(t, y, we):
        x, v = y
        moment = r0.c1 * x + r0.c3 * x**3 + 0.3 * np.cos(we * t) * (r1.c1 * x + r1.c3 * x**3)
        return [v, -d.linear * v - d.quadratic * abs(v) * v - moment]

    candidates = np.flatnonzero(curve.stable & (curve.max_multiplier < 0.9))
    assert len(candidates) >= 5
    for i in candidates[np.linspace(0, len(candidates) - 1, 3).astype(int)]:
        we = float(curve.frequency[i])
        x0, v0 = curve.orbit(i, 0.0)
        period = 4 * np.pi / we
        t = np.linspace(249 * period, 250 * period, 2001)
        out = solve_ivp(rhs, (0.0, t[-1]), [float(x0) * 1.001, float(v0)], args=(we,),
                        method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t)  # fmt: skip
        spline = CubicHermiteSpline(t, out.y[0], out.y[1])
        peaks = [abs(float(spline(r))) for r in spline.derivative().roots() if t[0] <= r <= t[-1]]
        a = max([*peaks, *np.abs(out.y[0])])
        assert abs(a / curve.amplitude[i] - 1) < 1e-6, (we, a, curve.amplitude[i])
    i = int(np.argmax(curve.amplitude))
    w = float(curve.base_frequency[i])

    def variational(t, y):
        x, v = (float(s) for s in curve.orbit(i, t))
        k = r0.c1 + 3 * r0.c3 * x**2 + 0.3 * np.cos(2 * w * t) * (r1.c1 + 3 * r1.c3 * x**2)
        phi = y.reshape(2, 2)
        return np.array(
            [phi[1], -k * phi[0] - (d.linear + 2 * d.quadratic * abs(v)) * phi[1]]
        ).ravel()

    out = solve_ivp(variational, (0, 2 * np.pi / w), np.eye(2).ravel(), method="DOP853",
                    rtol=1e-12, atol=1e-14)  # fmt: skip
    reference = np.sort_complex(np.linalg.eigvals(out.y[:, -1].reshape(2, 2)))
    np.testing.assert_allclose(np.sort_complex(curve.multipliers[i]), reference, atol=1e-7)


@pytest.mark.parametrize(
    ("damping", "band"),
    [(0.02, (0.1, 200.0)), (0.02, (0.01, 1000.0)), (0.0749, (0.01, 1000.0))],
)
def test_branch_points_are_found_on_wide_ranges(damping, band):
    """The upright state's branch points are scanned on a geometric grid finer than the
    principal tongue (We ≈ 2·ω0·(1 ± h/4), narrowed by damping): over 0.1..200 and 0.01..1000
    rad/s (a linear 401-point scan has a spacing wider than the tongue there) both edges are
    found, also of a tongue only 0.9 % wide just above its damping threshold (d1 = 0.0749 against
    h·ω0/2 = 0.075). The edges are checked against the chart's thresholds (a = 0.3 there, and
    unstable just inside, stable just outside) and against DOP853's monodromy of the linear
    Mathieu equation, det(M - I) = 0 over two encounter periods."""
    model = rm.RollModel(rm.Damping(linear=damping), rm.Restoring(c1=0.25, c3=0.2),
                         parametric=Parametric(0.3, 1.0))  # fmt: skip
    with warnings.catch_warnings():  # the curves reach the amplitude limit far above the tongue
        warnings.simplefilter("ignore")
        curve = rm.frequency_response(model, band)
    assert len(curve.bifurcations) == 2
    lo, hi = curve.bifurcations
    omega0 = 0.5
    if damping == 0.02:  # the tongue of the review's reproducers: 0.926..1.071 rad/s
        assert lo == pytest.approx(0.92629, abs=1e-5) and hi == pytest.approx(1.07059, abs=1e-5)
    assert 0.9 < lo < 1.0 < hi < 1.1 and hi - lo > 0.005
    chart = rm.stability_chart(model, [lo / omega0, hi / omega0], [0.0, 0.6])
    np.testing.assert_allclose(chart.threshold, 0.3, rtol=1e-6)
    ratios = np.array([lo * (1 - 1e-4), lo * (1 + 1e-4), hi * (1 - 1e-4), hi * (1 + 1e-4)])
    inside = rm.stability_chart(model, ratios / omega0, [0.3]).unstable[0]
    assert inside.tolist() == [False, True, True, False]
    linear = rm.RollModel(rm.Damping(linear=damping), rm.Restoring(c1=0.25))
    for we in (lo, hi):
        rhs = rhs_of(linear, 0.3, we, 0.0)
        columns = [solve_ivp(rhs, (0, 4 * np.pi / we), e, method="DOP853", rtol=1e-12,
                             atol=1e-14).y[:, -1] for e in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
        assert abs(np.linalg.det(np.array(columns).T - np.eye(2))) < 1e-8, we
