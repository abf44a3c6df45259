"""The stability chart (Ince–Strutt) of x'' + d1·x' + k0·(1 + h·cos(ωe·t + φe))·x = 0: the
undamped tongues against scipy's Mathieu characteristic values, the multipliers against DOP853
monodromies, Liouville's formula, the damped threshold 4ζ, the kernel against rm.simulate, and
bad input."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

import rollmotion as rm

K0 = 0.36  # ω0 = 0.6 rad/s
N_MAX = 6  # the tongues checked: a_0, and b_n < α < a_n for n = 1..6


def undamped(phase: float = 0.0) -> rm.RollModel:
    return rm.RollModel(
        rm.Damping(), rm.Restoring(c1=K0), parametric=rm.Parametric(0.0, 1.0, phase)
    )


def boundaries(q: float) -> list[tuple[str, int]]:
    return [("a", 0)] + [(kind, n) for n in range(1, N_MAX + 1) for kind in ("b", "a")]


def characteristic(kind: str, n: int, q: float) -> float:
    return float((mathieu_a if kind == "a" else mathieu_b)(n, q))


def mathieu_unstable(alpha: float, q: float) -> tuple[bool, float]:
    """(unstable by scipy's characteristic values, distance in α to the nearest boundary)."""
    a = [characteristic("a", n, q) for n in range(N_MAX + 1)]
    b = [math.nan] + [characteristic("b", n, q) for n in range(1, N_MAX + 1)]
    unstable = alpha < a[0] or any(b[n] < alpha < a[n] for n in range(1, N_MAX + 1))
    distance = min(abs(alpha - v) for v in a + b[1:])
    return unstable, distance


def mathieu_threshold(r: float, h_max: float) -> float:
    """The smallest h <= h_max at which (α, q) = (4/r², 2h/r²) is unstable, from scipy alone."""
    alpha = 4.0 / r**2
    qs = np.linspace(0.0, 2.0 * h_max / r**2, 4001)
    flags = [mathieu_unstable(alpha, q)[0] for q in qs]
    if not any(flags):
        return math.nan
    k = flags.index(True)
    lo, hi = qs[k - 1], qs[k]
    for kind, n in boundaries(hi):
        f = lambda q, kind=kind, n=n: characteristic(kind, n, q) - alpha  # noqa: E731
        if f(lo) * f(hi) < 0:
            return brentq(f, lo, hi, xtol=1e-14) * r**2 / 2.0
    raise AssertionError("no boundary crosses the bracket")


RATIOS = np.array([0.83, 0.9, 1.1, 1.3, 1.55, 1.8, 1.93, 2.07, 2.3, 2.7, 3.1])


def test_threshold_lies_on_scipy_mathieu_boundaries_to_1e_6() -> None:
    chart = rm.stability_chart(undamped(0.7), RATIOS, np.linspace(0.0, 1.0, 101))
    expected = np.array([mathieu_threshold(r, 1.0) for r in RATIOS])
    found = chart.threshold
    assert np.array_equal(np.isnan(found), np.isnan(expected))
    assert np.count_nonzero(~np.isnan(expected)) >= 6
    np.testing.assert_allclose(found, expected, atol=1e-6, rtol=0)
    # and the threshold lies on a characteristic value: α = a_n(q*) or b_n(q*)
    for r, h in zip(RATIOS, found):
        if not math.isnan(h):
            q, alpha = 2 * h / r**2, 4 / r**2
            gap = min(abs(characteristic(k, n, q) - alpha) for k, n in boundaries(q))
            assert gap < 1e-6


def test_unstable_cells_agree_with_scipy_away_from_the_boundaries() -> None:
    ratio = np.linspace(0.6, 3.0, 49)
    amplitude = np.linspace(0.0, 1.2, 25)
    chart = rm.stability_chart(undamped(), ratio, amplitude)
    checked = 0
    for i, h in enumerate(amplitude):
        for j, r in enumerate(ratio):
            unstable, distance = mathieu_unstable(4 / r**2, 2 * h / r**2)
            if distance > 1e-3:
                assert chart.unstable[i, j] == unstable, (r, h)
                checked += 1
    assert checked > 0.9 * chart.unstable.size
    assert 0.1 * chart.unstable.size < chart.unstable.sum() < 0.9 * chart.unstable.size


def dop853_monodromy(d1: float, k0: float, h: float, we: float, pe: float) -> np.ndarray:
    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -d1 * y[1] - k0 * (1 + h * math.cos(we * t + pe)) * y[0]]

    period = 2 * math.pi / we
    cols = [solve_ivp(rhs, (0, period), y0, method="DOP853", rtol=1e-13, atol=1e-15).y[:, -1]
            for y0 in ([1.0, 0.0], [0.0, 1.0])]  # fmt: skip
    return np.column_stack(cols)


def test_multipliers_match_dop853_monodromies_with_damping_to_1e_9() -> None:
    rng = np.random.default_rng(11)
    ratio = np.sort(rng.uniform(0.7, 3.0, 6))
    amplitude = np.sort(rng.uniform(0.0, 0.9, 5))
    d1, pe = 0.03, 0.4
    model = rm.RollModel(rm.Damping(linear=d1, quadratic=0.2), rm.Restoring(c1=K0, c3=-0.1),
                         parametric=rm.Parametric(0.0, 1.0, pe))  # fmt: skip
    chart = rm.stability_chart(model, ratio, amplitude)
    worst = 0.0
    for i, h in enumerate(amplitude):
        for j, r in enumerate(ratio):
            m = dop853_monodromy(d1, K0, h, r * math.sqrt(K0), pe)
            tr, det = np.trace(m), np.linalg.det(m)
            disc = np.sqrt(complex(tr * tr / 4 - det))
            exact = sorted([tr / 2 + disc, tr / 2 - disc], key=abs, reverse=True)
            got = chart.multipliers[i, j]
            scale = max(1.0, abs(exact[0]))
            worst = max(worst, abs(got[0] - exact[0]) / scale, abs(got[1] - exact[1]) / scale)
            # Liouville: μ1·μ2 = det M = e^(-d1·T)
            liouville = math.exp(-d1 * 2 * math.pi / (r * math.sqrt(K0)))
            assert abs(got[0] * got[1] - liouville) < 1e-12
    assert worst < 1e-9
    assert chart.error_estimate <= 1e-11


def test_liouville_over_a_whole_chart() -> None:
    d1 = 0.05
    model = rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=K0))
    chart = rm.stability_chart(model, np.linspace(0.8, 3.0, 23), np.linspace(0.0, 1.0, 11))
    product = chart.multipliers[..., 0] * chart.multipliers[..., 1]
    np.testing.assert_allclose(
        product, np.broadcast_to(np.exp(-d1 * chart.period), product.shape), rtol=0, atol=1e-12
    )


def test_undamped_threshold_is_0_at_ratio_2_over_n() -> None:
    # audit parametric-response 9: the margin at a = 0 is -3e-14 (rounding), and Brent from
    # there returned 2.8e-7 at r = 2 and 5.5e-4 at r = 1. The tongues b_n < α < a_n start at
    # q = 0 from α = n² (scipy: a_n(0) = b_n(0) = n²), i.e. at r = 2/n: threshold 0.
    for n in (1, 2):
        assert characteristic("a", n, 0.0) == characteristic("b", n, 0.0) == n**2
        assert characteristic("b", n, 1e-3) < n**2 < characteristic("a", n, 1e-3)
    chart = rm.stability_chart(undamped(), [1.0, 1.5, 2.0], [0.0, 0.1])
    assert chart.threshold[0] == 0.0 and chart.threshold[2] == 0.0
    assert math.isnan(chart.threshold[1])
    assert not chart.unstable[0].any() and chart.unstable[1, [0, 2]].all()
    # as the docstring says: damping ratios near the rounding at r = 2
    w0 = math.sqrt(K0)
    for zeta, rtol in ((1e-6, 5e-3), (3e-7, 0.03), (1e-7, 0.25)):
        model = rm.RollModel(rm.Damping(linear=2 * zeta * w0), rm.Restoring(c1=K0))
        h = rm.stability_chart(model, [2.0], [0.0, 0.1]).threshold[0]
        assert h == pytest.approx(4 * zeta, rel=rtol, abs=0.0)


def test_lightly_damped_threshold_is_not_taken_for_zero() -> None:
    # review of the fix above: with the rounding shortcut taken for any damping, ζ = 1e-7 gave
    # threshold 0 at r = 1 and 2 (before: 1.06e-3 and 4.9e-7). A damped column is stable at
    # a = 0 (margin < 0), so Brent brackets it from there; on another grid, the same threshold
    model = rm.RollModel(rm.Damping(linear=1e-7), rm.Restoring(c1=0.25))
    coarse = rm.stability_chart(model, [1.0, 2.0], [0.0, 0.01, 0.1]).threshold
    fine = rm.stability_chart(model, [1.0, 2.0], [0.0, 5e-4, 2e-3]).threshold
    assert np.all(coarse > 0) and np.all(fine > 0)
    np.testing.assert_allclose(coarse, fine, rtol=0.01)
    assert coarse[1] == pytest.approx(4 * 1e-7, rel=0.25)  # 4ζ, ζ = d1/(2ω0) = 1e-7


@pytest.mark.parametrize("zeta", [1e-2, 1e-3, 1e-4])
def test_damped_threshold_at_ratio_2_approaches_4_zeta(zeta: float) -> None:
    w0 = math.sqrt(K0)
    model = rm.RollModel(rm.Damping(linear=2 * zeta * w0), rm.Restoring(c1=K0))
    chart = rm.stability_chart(model, [2.0], np.linspace(0.0, 10 * zeta, 11))
    h = float(chart.threshold[0])
    assert abs(h / (4 * zeta) - 1) < 2 * zeta


def test_exponent_and_period() -> None:
    model = rm.RollModel(rm.Damping(linear=0.01), rm.Restoring(c1=K0))
    chart = rm.stability_chart(model, [1.0, 2.0], [0.0, 0.5])
    np.testing.assert_allclose(chart.period, 2 * np.pi / (np.array([1.0, 2.0]) * 0.6))
    # h = 0: |μ| = e^(-d1·T/2), the exponent -d1/2
    np.testing.assert_allclose(chart.exponent[0], -0.005, rtol=1e-8)
    assert chart.exponent[1, 1] > 0 and chart.unstable[1, 1]


def test_monodromies_are_what_rm_simulate_and_rm_sweep_compute_to_rounding() -> None:
    # The chart's kernel against the general integrators on the same RK4 grid in τ = ωe·t:
    # two unit initial states per cell with c1 = 1/r², d1 = d1/ωe, parametric amplitude h.
    d1, pe, steps = 0.04, 0.3, 400
    model = rm.RollModel(rm.Damping(linear=d1), rm.Restoring(c1=K0),
                         parametric=rm.Parametric(0.0, 1.0, pe))  # fmt: skip
    ratio, amplitude = np.array([0.9, 1.7, 2.1, 2.9]), np.array([0.0, 0.2, 0.45, 0.9])
    chart = rm.stability_chart(model, ratio, amplitude, steps_per_period=steps)
    r, h = (g.ravel() for g in np.meshgrid(ratio, amplitude))
    we = r * math.sqrt(K0)
    tau = rm.RollModel(rm.Damping(), rm.Restoring(c1=1.0), parametric=rm.Parametric(0.0, 1.0, pe))
    params = {"c1": np.tile(1 / r**2, 2), "d1": np.tile(d1 / we, 2),
              "parametric_amplitude": np.tile(h, 2)}  # fmt: skip
    x0 = np.repeat([1.0, 0.0], r.size)
    out = rm.sweep(tau, x0, 1 - x0, t_end=2 * math.pi, dt=2 * math.pi / steps, params=params)
    m = chart.monodromy.reshape(-1, 2, 2)
    scale = np.abs(m).max(axis=(1, 2))
    for col in (0, 1):
        got = out.x_end[col * r.size : (col + 1) * r.size], out.v_end[col * r.size :][: r.size]
        assert np.all(np.abs(m[:, 0, col] - got[0]) <= 1e-12 * scale)
        assert np.all(np.abs(m[:, 1, col] - got[1]) <= 1e-12 * scale)
    # and one cell by rm.simulate
    cell = rm.RollModel(rm.Damping(linear=float(d1 / we[5])), rm.Restoring(c1=float(1 / r[5] ** 2)),
                        parametric=rm.Parametric(float(h[5]), 1.0, pe))  # fmt: skip
    traj = rm.simulate(cell, 0.0, 1.0, t_end=2 * math.pi, dt=2 * math.pi / steps)
    assert abs(traj.x[-1] - m[5, 0, 1]) <= 1e-12 * scale[5]
    assert abs(traj.v[-1] - m[5, 1, 1]) <= 1e-12 * scale[5]


def test_kernel_copies_agree_bit_for_bit() -> None:
    from rollmotion import _rollcore

    rng = np.random.default_rng(5)
    k, c, q = rng.uniform(0.1, 4, 77), rng.uniform(0, 0.1, 77), rng.uniform(0, 1, 77)
    runs = [_rollcore.hill_monodromies(k, c, q, phase=0.2, steps=256, isa=isa)
            for isa in rm.sweep_isas()]  # fmt: skip
    for other in runs[1:]:
        assert np.array_equal(other, runs[0])


def test_separate_r1_scales_the_amplitude() -> None:
    # R1 with R1'(0) = 0.5·k0: amplitude a is h = a/2 of the Mathieu form
    r1 = rm.Restoring(c1=0.5 * K0, c3=3.0)
    model = rm.RollModel(rm.Damping(linear=0.01), rm.Restoring(c1=K0, c3=-1.0),
                         parametric=rm.Parametric(1.0, 1.0, restoring=r1))  # fmt: skip
    mathieu = rm.RollModel(rm.Damping(linear=0.01), rm.Restoring(c1=K0))
    ratio = np.array([1.9, 2.0, 2.2])
    a = rm.stability_chart(model, ratio, np.linspace(0, 0.8, 9), steps_per_period=512)
    b = rm.stability_chart(mathieu, ratio, np.linspace(0, 0.4, 9), steps_per_period=512)
    np.testing.assert_allclose(a.multiplier, b.multiplier, rtol=1e-13)
    np.testing.assert_allclose(a.threshold, 2 * b.threshold, rtol=1e-9)


def test_default_steps_and_the_warning_for_too_few() -> None:
    assert rm.parametric.default_steps_per_period([2.0], 0.5) % 2 == 0
    assert rm.parametric.default_steps_per_period(
        [0.5], 1.0
    ) > rm.parametric.default_steps_per_period([2.0], 1.0)
    with pytest.warns(rm.ConvergenceWarning, match="steps_per_period = 16"):
        rm.stability_chart(undamped(), [0.6], [0.1], steps_per_period=16)


def test_tables_and_repr(tmp_path) -> None:
    chart = rm.stability_chart(undamped(), [1.5, 2.0, 2.5], [0.0, 0.3])
    frame = chart.to_pandas()
    assert list(frame.columns) == [
        "frequency_ratio",
        "amplitude",
        "multiplier",
        "exponent",
        "unstable",
    ]
    assert len(frame) == 6
    chart.to_csv(tmp_path / "chart.csv")
    lines = (tmp_path / "chart.csv").read_text().splitlines()
    assert lines[0] == "frequency_ratio,amplitude,multiplier,exponent,unstable" and len(lines) == 7
    assert "2 amplitudes x 3 ratios" in repr(chart)


def test_plot(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    model = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=K0))
    chart = rm.stability_chart(model, np.linspace(0.5, 3.0, 41), np.linspace(0.0, 1.0, 21))
    figure = chart.plot(tmp_path / "chart.png")
    assert (tmp_path / "chart.png").stat().st_size > 10_000
    ax = figure.axes[0]
    assert "ω" in ax.get_xlabel() and "amplitude" in ax.get_ylabel()
    assert any("principal" in t.get_text() for t in ax.texts)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"frequency_ratio": [0.0, 1.0]}, r"frequency_ratio\[0\] = 0.0: must be > 0"),
        (
            {"frequency_ratio": [2.0, 1.0]},
            r"frequency_ratio\[1\] = 1.0: must be strictly increasing",
        ),
        ({"frequency_ratio": [1.0, math.nan]}, r"frequency_ratio\[1\] = nan: must be finite"),
        ({"frequency_ratio": []}, "frequency_ratio: must hold at least one value"),
        ({"amplitude": [-0.1, 0.2]}, r"amplitude\[0\] = -0.1: must be >= 0"),
        ({"steps_per_period": 15}, "steps_per_period"),
        ({"steps_per_period": 101}, "steps_per_period = 101: must be even"),
        ({"steps_per_period": 2.5}, "steps_per_period"),
    ],
)
def test_bad_input_is_named(kwargs: dict, match: str) -> None:
    args = {"frequency_ratio": [1.0, 2.0], "amplitude": [0.0, 0.1], **kwargs}
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.stability_chart(undamped(), **args)


def test_bad_model() -> None:
    with pytest.raises(rm.InvalidArgumentError, match=r"must be a rollmotion\.RollModel"):
        rm.stability_chart("ship", [2.0], [0.1])  # type: ignore[arg-type]
    with pytest.raises(rm.InvalidArgumentError, match=r"R0'\(0\) = -1.0: must be > 0"):
        rm.stability_chart(rm.RollModel(restoring=rm.Restoring(c1=-1.0)), [2.0], [0.1])


def test_a_tongue_between_two_stable_columns_is_warned_of() -> None:
    # ζ = 0.01, r from 0.3 in steps of 0.1: at h = 1 the 4th tongue (r = 0.426..0.481) and the
    # 5th (0.344..0.379) fall between columns that are both stable; the chart showed nothing
    model = rm.RollModel(rm.Damping(linear=2 * 0.01 * 0.6), rm.Restoring(c1=K0))
    ratio, h = np.linspace(0.3, 3.0, 28), np.linspace(0.0, 1.0, 11)
    with pytest.warns(rm.ConvergenceWarning, match=r"neighbouring columns .* r = 0\.3\.\.0\.4 "
                      r"\(max\|μ\| = 1\.9\d* at 0\.3\d*\); r = 0\.4\.\.0\.5 \(max\|μ\| = "
                      r"2\.0\d* at 0\.4\d*\) \(refine frequency_ratio there\)"):  # fmt: skip
        chart = rm.stability_chart(model, ratio, h)
    assert chart.unstable[-1, 0] and not chart.unstable[:, 1:3].any()  # 0.3: the 6th tongue
    # DOP853: upright is unstable between the columns r = 0.4 and 0.5 (|μ| = 2.05 at 0.455)
    m = dop853_monodromy(0.012, K0, 1.0, 0.455 * 0.6, 0.0)
    assert max(abs(np.linalg.eigvals(m))) == pytest.approx(2.05, abs=0.01)
    # ten times finer, every tongue has a column: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", rm.ConvergenceWarning)
        fine = rm.stability_chart(model, np.linspace(0.3, 3.0, 271), h)
    assert fine.unstable[-1, (fine.frequency_ratio > 0.42) & (fine.frequency_ratio < 0.49)].any()


def test_a_grid_of_more_than_2_to_the_26_cells_is_refused_at_once() -> None:
    # 1e5 x 1e5 cells: a Python loop over the columns (3 s), then numpy's MemoryError for
    # 298 GiB; with 1e9 columns (the CLI's --ratio 0.5 3 1e9) the loop ran for hours
    ratio = np.linspace(0.5, 3.0, 100_000)
    with pytest.raises(rm.InvalidArgumentError, match=r"amplitude x frequency_ratio = 100000 x "
                       r"100000 = 10000000000 cells: more than 67108864 \(2\^26"):  # fmt: skip
        rm.stability_chart(undamped(), ratio, np.linspace(0.0, 1.0, 100_000))
    # one column per ratio is fine: the steps of 1e5 columns in one pass
    chart = rm.stability_chart(undamped(), ratio, [0.5])
    assert chart.steps_per_period.shape == (100_000,)
    # each column's default, rounded up by at most 12.5 % (8 levels per octave)
    for j in (0, 50_000, 99_999):
        default = rm.parametric.default_steps_per_period([ratio[j]], 0.5)
        assert default <= chart.steps_per_period[j] <= 1.125 * default
