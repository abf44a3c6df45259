"""identify with a fixed restoring: a GZ table (or a polynomial) held, the damping fitted.

The records are independent of rollmotion's integrators: scipy's DOP853 (rtol 1e-12) of
``x'' + d1·x' + d2·|x'|·x' + ωn²/GM·GZ(x) = 0`` with GZ scipy's PchipInterpolator on the odd
extension of the table.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.interpolate import PchipInterpolator

import rollmotion as rm
from rollmotion._decay_fit import natural_frequency

ANGLE = np.radians(np.arange(0.0, 81.0, 5.0))
GZ = 1.2 * np.sin(ANGLE) * (1.0 - (ANGLE / np.radians(70.0)) ** 2)
D1, D2 = 0.02, 0.1


def dop853_decay(x0: float, moment, t_end: float = 80.0, h: float = 0.05):
    def rhs(_t, y):
        return [y[1], -(D1 * y[1] + D2 * abs(y[1]) * y[1]) - moment(y[0])]

    t = np.arange(0.0, t_end + h / 2, h)
    sol = solve_ivp(rhs, (0.0, t[-1]), [x0, 0.0], method="DOP853", t_eval=t, rtol=1e-12,
                    atol=1e-14)  # fmt: skip
    return sol.t, sol.y[0]


def scipy_gz_moment(omega: float, gm: float):
    odd = PchipInterpolator(np.concatenate([-ANGLE[:0:-1], ANGLE]),
                            np.concatenate([-GZ[:0:-1], GZ]))  # fmt: skip
    return lambda x: omega**2 / gm * float(odd(x))


@pytest.mark.parametrize("x0", [0.5, 0.02])  # 0.02 rad: the fit's scaling of the table
def test_damping_fitted_with_a_fixed_gz_table(x0: float) -> None:
    omega, gm = 2 * np.pi / 10.0, 1.0
    table = rm.Restoring.from_gz(ANGLE, GZ, natural_frequency=omega, gm=gm)
    t, x = dop853_decay(x0, scipy_gz_moment(omega, gm))
    fit = rm.identify(t, x, restoring=table, t_start=0.0)
    assert fit.model.restoring is table
    assert fit.fitted_names == ("d1", "d2")
    assert fit.coefficients["d1"] == pytest.approx(D1, rel=1e-4)
    assert fit.coefficients["d2"] == pytest.approx(D2, rel=1e-4 if x0 > 0.1 else 1e-2)
    assert fit.rms < 1e-6 * x0
    assert "d2" in fit.summary()
    # the polynomial family cannot follow this curve as closely
    assert rm.identify(t, x, t_start=0.0).rms > 10 * fit.rms


def test_damping_fitted_with_a_fixed_polynomial() -> None:
    restoring = rm.Restoring(1.0, -0.4)
    t, x = dop853_decay(0.05, lambda x: restoring.c1 * x + restoring.c3 * x**3)
    fit = rm.identify(t, x, restoring=restoring, damping=("linear", "quadratic"))
    assert fit.model.restoring == restoring
    assert fit.coefficients == pytest.approx({"d1": D1, "d2": D2}, rel=1e-3)


def test_backbone_of_a_gz_table() -> None:
    # a linear GZ (PCHIP is exact on it): ω(A) = ωn at every amplitude within the table
    angle = np.linspace(0.0, 1.0, 11)
    linear = rm.RollModel(restoring=rm.Restoring.from_gz(angle, 0.8 * angle,
                                                         natural_frequency=0.6))  # fmt: skip
    np.testing.assert_allclose(natural_frequency(linear, [0.0, 0.1, 0.5, 1.0]), 0.6, rtol=1e-13)
    assert np.isnan(natural_frequency(linear, 1.5))  # beyond the table
    # a curve: ω²(A) = (1/πA)∫R(A cos θ) cos θ dθ over a period, by a fine trapezoid
    model = rm.RollModel(restoring=rm.Restoring.from_gz(ANGLE, GZ, natural_frequency=0.6))
    theta = np.linspace(0.0, 2 * np.pi, 200_001)
    for a in (0.2, 0.8):
        integrand = model.restoring.moment(a * np.cos(theta)) * np.cos(theta)
        expected = np.sqrt(np.trapezoid(integrand, theta) / (np.pi * a))
        assert natural_frequency(model, a) == pytest.approx(expected, rel=1e-9)


def test_a_bad_restoring_is_refused() -> None:
    t, x = dop853_decay(0.3, lambda x: x)
    with pytest.raises(rm.InvalidArgumentError, match="restoring = 3"):
        rm.identify(t, x, restoring=3)


# -- a fixed restoring that cannot follow the record (audit ikeda-identify-gz, item 1) -------------
#: The audit's table: GZ = 0.9·sin(2.2φ)·(1 - 0.3φ) every 5° to 80°, T_n = 12 s.
WIDE_ANGLE = np.radians(np.arange(0.0, 81.0, 5.0))
WIDE_GZ = 0.9 * np.sin(2.2 * WIDE_ANGLE) * (1.0 - 0.3 * WIDE_ANGLE)


def audit_decay(restoring: rm.GzRestoring) -> tuple[np.ndarray, np.ndarray]:
    """DOP853 (rtol 1e-12) of the decay from 0.4 rad (22.9°) with d1 = 0.01, d2 = 0.2."""

    def rhs(_t, y):
        return [y[1], -(0.01 * y[1] + 0.2 * abs(y[1]) * y[1]) - float(restoring.moment(y[0]))]

    t = np.arange(0.0, 200.0, 0.1)
    sol = solve_ivp(rhs, (0.0, t[-1]), [0.4, 0.0], method="DOP853", t_eval=t, rtol=1e-12,
                    atol=1e-14)  # fmt: skip
    return t, sol.y[0]


def test_a_gz_table_short_of_the_record_is_refused() -> None:
    full = rm.Restoring.from_gz(WIDE_ANGLE, WIDE_GZ, natural_period=12.0)
    t, x = audit_decay(full)
    # to 20°: the release at 22.9° is beyond it (it gave x0 = 20 rad, d1, d2 = the start, silently)
    short = rm.Restoring.from_gz(WIDE_ANGLE[:5], WIDE_GZ[:5], natural_period=12.0, gm=full.gm)
    with pytest.raises(rm.InvalidArgumentError, match=r"excursion 0\.39.* rad .* beyond the GZ "
                       r"table's last angle 0\.3491 rad \(20 deg\)"):  # fmt: skip
        rm.identify(t, x, restoring=short)
    # a table to 25° covers the record: the damping comes back
    covering = rm.Restoring.from_gz(WIDE_ANGLE[:6], WIDE_GZ[:6], natural_period=12.0, gm=full.gm)
    fit = rm.identify(t, x, restoring=covering)
    assert fit.coefficients == pytest.approx({"d1": 0.01, "d2": 0.2}, rel=1e-4)
    # (within 1e-4 rad: PCHIP ends the 25° table with another slope than the full one)
    assert fit.x0 == pytest.approx(x[np.searchsorted(t, fit.t_start)], abs=1e-4)
    assert fit.simulate().status is rm.Status.COMPLETED
    # the short table with the fit started where the decay is inside it (below 18°)
    late = t[np.flatnonzero(np.abs(x) > np.radians(18.0))[-1] + 1]
    fit = rm.identify(t, x, restoring=short, t_start=float(late))
    assert fit.coefficients == pytest.approx({"d1": 0.01, "d2": 0.2}, rel=1e-3)


def test_a_fit_whose_decay_does_not_complete_is_an_error() -> None:
    # a fixed restoring with no restoring moment: every simulated decay diverges; the fit used
    # to return x0 = 15 rad and an offset cancelling it, with only a NegativeDampingWarning
    t, x = audit_decay(rm.Restoring.from_gz(WIDE_ANGLE, WIDE_GZ, natural_period=12.0))
    with pytest.raises(rm.ConvergenceError, match="the fitted decay does not complete: its "
                       "simulation ended capsized at t = 0 s"):  # fmt: skip
        rm.identify(t, x, restoring=rm.Restoring(c1=-1.0))
