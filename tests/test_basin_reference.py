"""Capsize classification, safe basins and integrity against independent references: scipy's
DOP853 (rtol 1e-10) with an event at the capsize angle, the safe well's closed form and area,
and the Melnikov integral by quadrature (review 22, basin)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from scipy.integrate import quad, solve_ivp
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

import rollmotion as rm
from rollmotion.basin import check_grid_size, in_safe_well, melnikov_threshold

DELTA, OMEGA, PHASE = 0.1, 0.85, 0.7
SHIP = rm.RollModel(rm.Damping(linear=DELTA), rm.Restoring(c1=1.0, c3=-1.0),
                    rm.Harmonic(0.0, OMEGA, PHASE))  # fmt: skip


def _dop853(rhs, x0: float, v0: float, t_end: float, angle: float) -> float:  # type: ignore[no-untyped-def]
    """The time (s) |x| first exceeds angle, NaN if never within t_end; 0 beyond it at t = 0.

    solve_ivp's events see sign changes at its step ends only, and near the basin boundary an
    excursion past the angle can be shorter than a DOP853 step (on v0 = 0 at M = 0.06 that moved
    the boundary by 7e-6 rad): the dense output is sampled every 1e-3 s as well.
    """
    if abs(x0) > angle:
        return 0.0

    def up(t: float, y: np.ndarray) -> float:
        return float(y[0] - angle)

    def down(t: float, y: np.ndarray) -> float:
        return float(y[0] + angle)

    up.terminal = down.terminal = True  # type: ignore[attr-defined]
    up.direction, down.direction = 1.0, -1.0  # type: ignore[attr-defined]
    sol = solve_ivp(rhs, (0.0, t_end), [x0, v0], method="DOP853", rtol=1e-10, atol=1e-12,
                    events=(up, down), dense_output=True)  # fmt: skip
    times = [e[0] for e in sol.t_events if len(e)]
    stop = min(times) if times else t_end
    tt = np.linspace(0.0, stop, int(stop / 1e-3) + 2)
    beyond = np.flatnonzero(np.abs(sol.sol(tt)[0]) > angle)
    if beyond.size:
        k = beyond[0]
        return float(brentq(lambda t: abs(sol.sol(t)[0]) - angle, tt[k - 1], tt[k], xtol=1e-13))
    return min(times) if times else math.nan


def _duffing(amplitude: float):  # type: ignore[no-untyped-def]
    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [v, -DELTA * v - x + x**3 + amplitude * math.cos(OMEGA * t + PHASE)]

    return rhs


def test_capsize_status_and_time_match_dop853_for_polynomial_and_gz_softening() -> None:
    """Over 300 random states x 4 amplitudes and 200 x 3 of a GZ table (dt 0.1 to 0.0125) the
    audit found no status mismatch, and |t_capsize - DOP853| <= 1.4e-4 s at dt = 0.025 (the
    linear interpolation of |x| within the step, O(dt²), 4x smaller per halving of dt; largest
    where the ship lingers near the hilltop). Here a sample of each, with 1e-3 s."""
    rng = np.random.default_rng(7)
    x0, v0 = rng.uniform(-1.1, 1.1, 40), rng.uniform(-0.9, 0.9, 40)
    ship = SHIP.replace(amplitude=0.1)
    res = rm.sweep(ship, x0, v0, t_end=30.0, dt=0.025, capsize_angle=1.0)
    ref = np.array([_dop853(_duffing(0.1), a, b, 30.0, 1.0) for a, b in zip(x0, v0)])
    assert 5 < np.isfinite(ref).sum() < 35  # both outcomes are sampled
    np.testing.assert_array_equal(res.capsized, np.isfinite(ref))
    np.testing.assert_allclose(res.t_capsize, ref, rtol=0, atol=1e-3)  # NaN where both safe

    # a GZ table (PCHIP of its odd extension), capsize at its angle of vanishing stability
    phi = np.radians(np.arange(0.0, 81.0, 5.0))
    gm, wn, d1, d2, m, w = 1.2, 0.55, 0.03, 0.1, 0.03, 0.495
    gz = gm * phi * (1 - (phi / np.radians(60)) ** 2) * (1 + 0.8 * phi)
    odd = PchipInterpolator(np.r_[-phi[:0:-1], phi], np.r_[-gz[:0:-1], gz])
    xv = brentq(lambda x: float(odd(x)), 0.8, 1.2, xtol=1e-15)
    gship = rm.RollModel(rm.Damping(linear=d1, quadratic=d2),
                         rm.Restoring.from_gz(phi, gz, natural_frequency=wn, gm=gm),
                         rm.Harmonic(m, w))  # fmt: skip
    assert gship.angle_of_vanishing_stability == pytest.approx(xv, abs=1e-12)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        x, v = y
        return [v, -d1 * v - d2 * abs(v) * v - wn**2 * float(odd(x)) / gm + m * math.cos(w * t)]

    x0, v0 = rng.uniform(-1.1 * xv, 1.1 * xv, 25), rng.uniform(-0.6, 0.6, 25)
    res = rm.sweep(gship, x0, v0, t_end=40.0, dt=0.025, capsize_angle=xv)
    ref = np.array([_dop853(rhs, a, b, 40.0, xv) for a, b in zip(x0, v0)])
    assert 3 < np.isfinite(ref).sum() < 22
    np.testing.assert_array_equal(res.capsized, np.isfinite(ref))
    np.testing.assert_allclose(res.t_capsize, ref, rtol=0, atol=1e-3)


def test_integrity_curve_matches_dop853_on_the_closed_form_well() -> None:
    """The well of x'' + x - x³ is |v| < (1 - x²)/√2 (area 4√2/3); its grid points, each run by
    DOP853, give the integrity: the audit found the same classification of every state at
    dt = 0.1 to 0.0125 on a 31 x 31 grid over 60 s; here 15 x 15 over 30 s, within one state."""
    f_m = melnikov_threshold(DELTA, OMEGA)
    amps = [0.0, f_m, 2.0 * f_m]
    curve = rm.integrity_curve(SHIP, amps, n=(15, 15), t_end=30.0, dt=0.05)
    xx, vv = np.meshgrid(np.linspace(-1, 1, 15), np.linspace(-1, 1, 15) / math.sqrt(2))
    well = np.abs(vv) < (1 - xx**2) / math.sqrt(2)
    assert curve.points == well.sum()
    ref = [np.mean([math.isnan(_dop853(_duffing(a), x, v, 30.0, 1.0))
                    for x, v in zip(xx[well], vv[well])]) for a in amps]  # fmt: skip
    assert ref[0] == 1.0 and 0.1 < ref[2] < 0.5  # whole unforced, eroded at 2 F_M
    np.testing.assert_allclose(curve.integrity, ref, rtol=0, atol=1.0 / curve.points)
    # the well's area by counting a fine grid's points
    xx, vv = np.meshgrid(np.linspace(-1, 1, 401), np.linspace(-1, 1, 401) / math.sqrt(2))
    area = in_safe_well(SHIP, xx, vv).mean() * 2 * 2 / math.sqrt(2)
    assert area == pytest.approx(4 * math.sqrt(2) / 3, rel=1e-2)


def test_the_rk4_basin_boundary_converges_to_dop853s() -> None:
    """On v0 = 0 at M = 0.1 (above F_M) the first capsizing x0 by DOP853 bisection is
    0.8081823356 rad; RK4's was off by 3.9e-5 at dt = 0.2, 2.3e-6 at 0.05, 3.9e-7 at 0.025
    (not steadily by dt^4: the angle is tested at step ends, so an excursion past it shorter
    than a step is not seen). Here: within 1.5e-6 at dt = 0.025, and closer than at dt = 0.1."""
    m = 0.1
    ship = SHIP.replace(amplitude=m, phase=0.0)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        return [y[1], -DELTA * y[1] - y[0] + y[0] ** 3 + m * math.cos(OMEGA * t)]

    lo, hi = 0.79, 0.82
    assert math.isnan(_dop853(rhs, lo, 0.0, 60.0, 1.0))
    assert not math.isnan(_dop853(rhs, hi, 0.0, 60.0, 1.0))
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if not math.isnan(_dop853(rhs, mid, 0.0, 60.0, 1.0)) else (mid, hi)
    reference = 0.5 * (lo + hi)

    def rk4_boundary(dt: float) -> float:
        a, b = reference - 1e-3, reference + 1e-3
        for _ in range(3):
            grid = np.linspace(a, b, 1001)
            first = int(np.argmax(rm.sweep(ship, grid, 0.0, t_end=60.0, dt=dt,
                                           capsize_angle=1.0).capsized))  # fmt: skip
            assert first > 0
            a, b = grid[first - 1], grid[first]
        return 0.5 * (a + b)

    coarse, fine = abs(rk4_boundary(0.1) - reference), abs(rk4_boundary(0.025) - reference)
    assert fine < 1.5e-6 and fine < coarse


def _melnikov_by_quadrature(d1: float, w: float, c1: float, c3: float) -> float:
    """M with -d1·∫v² dt + M·max_t0 ∫v(t)cos(W(t + t0)) dt = 0 along the heteroclinic orbit
    x = x_v·tanh(ω0 t/√2) of x'' + c1 x + c3 x³ = 0."""
    omega0, xv = math.sqrt(c1), math.sqrt(-c1 / c3)
    k = omega0 / math.sqrt(2)

    def v(t: float) -> float:
        return xv * k / math.cosh(k * t) ** 2

    span = 60.0 / k
    i1 = quad(lambda t: v(t) ** 2, -span, span, epsabs=1e-15, limit=500)[0]
    i2 = quad(lambda t: v(t) * math.cos(w * t), -span, span, epsabs=1e-15, limit=500)[0]
    return d1 * i1 / i2


@pytest.mark.parametrize(
    ("d1", "w", "c1", "c3"),
    [(0.1, 0.85, 1.0, -1.0), (0.05, 0.5, 1.0, -1.0), (0.04, 0.6, 0.3948, -0.3948 / 0.7**2),
     (0.2, 1.1, 2.5, -0.8)],
)  # fmt: skip
def test_melnikov_threshold_matches_the_melnikov_integral(
    d1: float, w: float, c1: float, c3: float
) -> None:
    expected = _melnikov_by_quadrature(d1, w, c1, c3)
    assert melnikov_threshold(d1, w, c1=c1, c3=c3) == pytest.approx(expected, rel=1e-9)
    if c1 == 1.0 and c3 == -1.0:
        assert melnikov_threshold(d1, w) == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize(("name", "value"), [("c1", 0.0), ("c1", -1.0), ("c3", 0.0),
                                             ("c3", 1.0), ("c3", math.nan)])  # fmt: skip
def test_melnikov_threshold_refuses_a_model_without_hilltops(name: str, value: float) -> None:
    with pytest.raises(rm.InvalidArgumentError, match=rf"^{name} = "):
        melnikov_threshold(0.1, 0.85, **{name: value})


def test_a_basin_plot_does_not_show_runs_that_left_the_gz_table_as_safe() -> None:
    """A capsize angle beyond the table's last angle: the runs that leave the table are not
    safe and have no capsize time; they were drawn white, as the safe states."""
    plt = pytest.importorskip("matplotlib.pyplot")
    phi = np.radians(np.arange(0.0, 81.0, 5.0))
    gz = 1.2 * phi * (1 - (phi / np.radians(60)) ** 2)
    ship = rm.RollModel(rm.Damping(linear=0.03),
                        rm.Restoring.from_gz(phi, gz, natural_frequency=0.55, gm=1.2),
                        rm.Harmonic(0.05, 0.5))  # fmt: skip
    basin = rm.safe_basin(ship, (-1.3, 1.3), (-0.6, 0.6), n=(11, 7), t_end=60.0, dt=0.05,
                          capsize_angle=math.radians(90))  # fmt: skip
    stopped = ~basin.safe & np.isnan(basin.t_capsize)
    assert stopped.sum() > 10 and basin.safe.any()
    figure = basin.plot()
    figure.canvas.draw()
    ax = figure.axes[0]
    rgba = np.asarray(figure.canvas.buffer_rgba())  # type: ignore[attr-defined]
    height = rgba.shape[0]

    def pixel(i: int, k: int) -> np.ndarray:
        px, py = ax.transData.transform((basin.x[k], basin.v[i]))
        return rgba[round(height - py), round(px), :3]

    for i, k in np.argwhere(stopped)[::3]:
        assert not (pixel(i, k) > 250).all(), (basin.x[k], basin.v[i])
    for i, k in np.argwhere(basin.safe):
        if not np.isclose(abs(basin.v[i]), 0.0):  # off the well's outline at v = 0
            assert (pixel(i, k) > 250).all()
    assert "stopped" in ax.get_title()
    plt.close(figure)


@pytest.mark.parametrize("copies", [0, -5])
def test_check_grid_size_refuses_a_count_of_copies_below_one(copies: int) -> None:
    with pytest.raises(rm.InvalidArgumentError, match=rf"^copies = {copies}: must be an integer"):
        check_grid_size((3, 3), t_end=10.0, dt=0.1, copies=copies)


def test_check_grid_size_says_the_size_of_a_grid_beyond_the_cores_count() -> None:
    """Beyond 2**64 - 1 states the bytes said were those of 2**64 - 1: 33 bytes a state
    (t_capsize, max_abs_x, x_end, v_end as float64, status as uint8)."""
    with pytest.raises(rm.OutputTooLargeError) as err:
        check_grid_size((10**10, 10**10), t_end=100.0, dt=0.01, copies=100)
    said = int(re.search(r"would take (\d+) bytes", str(err.value)).group(1))  # type: ignore[union-attr]
    assert said == 10**22 * (4 * 8 + 1)


def test_basin_and_integrity_plots_state_the_units_of_the_wave() -> None:
    plt = pytest.importorskip("matplotlib.pyplot")
    ship = SHIP.replace(amplitude=0.05)
    basin = rm.safe_basin(ship, (-1.2, 1.2), (-0.9, 0.9), n=(5, 5), t_end=5.0, dt=0.1)
    figure = basin.plot()
    assert "M = 0.05 rad/s², W = 0.85 rad/s" in figure.axes[0].get_title()
    plt.close(figure)
    curve = rm.integrity_curve(ship, [0.0, 0.05], n=(5, 5), t_end=5.0, dt=0.1)
    figure = curve.plot()
    assert "(rad/s²" in figure.axes[0].get_xlabel()
    plt.close(figure)
