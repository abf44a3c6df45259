"""An independent check of the HPM series: x0, x1, x2 integrated as the linear ODEs that
define them, with scipy's DOP853 at rtol 1e-13, must equal the exact series to 1e-9 (a test of
the algebra, not of convergence: the series are built with ``rtol=math.inf``).

.. math::

    L[x_0] = F,\\quad L[x_1] = -N(x_0, v_0),\\quad
    L[x_2] = -(N_x(x_0, v_0)\\,x_1 + N_v(x_0, v_0)\\,v_1)
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

import rollmotion as rm

Array = NDArray[np.float64]


def _components(model: rm.RollModel, x0: float, v0: float, t: Array,
                absolute: bool = False) -> tuple[Array, Array, Array]:  # fmt: skip
    """x0, x1, x2 at ``t`` by integrating the three linear equations together."""
    c = model.coefficients()
    d1, c1 = c["d1"], c["c1"]
    s2, d3, d2, c3, c5 = c["s2"], c["d3"], c["d2"], c["c3"], c["c5"]
    f = model.forcing

    def n0(x: float, v: float) -> float:
        return s2 * v * v + d3 * v**3 + d2 * abs(v) * v + c3 * x**3 + c5 * x**5

    def n_x(x: float) -> float:
        return 3 * c3 * x**2 + 5 * c5 * x**4

    def n_v(v: float) -> float:
        return 2 * s2 * v + 3 * d3 * v * v + 2 * d2 * abs(v)

    def rhs(time: float, y: Array) -> list[float]:
        xa, va, xb, vb, xc, vc = (float(u) for u in y)
        force = 0.0 if f is None else f.amplitude * math.cos(f.frequency * time + f.phase)
        return [
            va, force - d1 * va - c1 * xa,
            vb, -d1 * vb - c1 * xb - n0(xa, va),
            vc, -d1 * vc - c1 * xc - (n_x(xa) * xb + n_v(va) * vb),
        ]  # fmt: skip

    sol = solve_ivp(rhs, (0.0, float(t[-1])), [x0, v0, 0, 0, 0, 0], method="DOP853",
                    rtol=1e-13, atol=1e-15, t_eval=t)  # fmt: skip
    assert sol.success
    return sol.y[0], sol.y[2], sol.y[4]


def _model(d1: float = 0.0, c1: float = 1.0, **terms: float) -> rm.RollModel:
    return rm.RollModel.from_coefficients(d1=d1, c1=c1, **terms)


CASES: dict[str, tuple[Callable[[], rm.RollModel], float, float, float]] = {
    # name: (model, x0, v0, t_end)
    "example1": (lambda: rm.paper.example1().model, 1.0, 0.0, 100.0),
    "example2": (lambda: rm.paper.example2().model, 0.25, 0.0, 10.0),
    "forced": (
        lambda: _model(0.1, 1.0, c3=-0.1, s2=0.05, amplitude=0.05, frequency=0.8, phase=0.3),
        0.2,
        0.1,
        30.0,
    ),
    "undamped": (lambda: _model(0.0, 2.0, c3=0.2, c5=0.01, d3=0.05), 0.3, 0.0, 20.0),
    "resonant": (lambda: _model(0.0, 1.0, c3=0.05, amplitude=0.02, frequency=1.0), 0.1, 0.0, 20.0),
    "overdamped": (lambda: _model(3.0, 1.0, c3=0.1, d3=0.2), 0.3, -0.1, 15.0),
    "critical": (lambda: _model(2.0, 1.0, s2=0.1, c3=-0.1, c5=0.02), 0.3, 0.2, 15.0),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_series_equal_the_integrated_linear_equations(name: str) -> None:
    make, x0, v0, t_end = CASES[name]
    model = make()
    t = np.linspace(0.0, t_end, 801)
    xa, xb, xc = _components(model, x0, v0, t)
    scale = max(1.0, float(np.max(np.abs(xa))))
    for order, want in ((2, xa + xb), (3, xa + xb + xc)):
        got = rm.hpm(model, x0, v0, order=order, rtol=math.inf).x(t)
        err = float(np.max(np.abs(got - want)))
        assert err < 1e-9 * scale, f"{name}, order {order}: {err:.2e}"
    # The series of the resonant case grows with t (secular terms), as the integration does.
    if name == "resonant":
        assert np.max(np.abs(xb[t > 10])) > 2 * np.max(np.abs(xb[t < 5]))


def test_physical_damping_converges_with_harmonics() -> None:
    """|v|·v by Fourier series: the gap to the integrated equations falls as 1/K²."""
    ex = rm.paper.example2("physical")
    t = np.linspace(0.0, 3.0, 601)
    xa, xb, xc = _components(ex.model, ex.x0, ex.v0, t)
    errors = []
    for k in (7, 31, 301):
        got = rm.hpm(ex.model, ex.x0, ex.v0, order=3, harmonics=k, rtol=math.inf).x(t)
        errors.append(float(np.max(np.abs(got - (xa + xb + xc)))))
    assert errors[2] < 1e-7
    assert errors[0] > errors[1] > errors[2]
    assert errors[1] / errors[2] > 20  # about (301/31)² = 94 for an O(1/K²) truncation


def _cascade(model: rm.RollModel, x0: float, v0: float, order: int, t: Array) -> Array:
    """x0 ... x_(order-1) at ``t`` (one row each), integrated together by DOP853 as the linear
    equations L[x_k] = -[p^(k-1)] N(x0 + p·x1 + ..., t) that define them, the coefficients of p
    taken numerically in the right-hand side by truncated power series (no quasi-polynomials).
    """
    damping, restoring = model.damping, model.restoring
    assert isinstance(restoring, rm.Restoring) and damping.quadratic == 0
    d1, s2, d3 = damping.linear, damping.square, damping.cubic
    c1, c3, c5 = restoring.c1, restoring.c3, restoring.c5
    f = model.forcing
    m, w, ph = (np.zeros(1) if f is None else np.atleast_1d(np.asarray(getattr(f, name), float))
                for name in ("amplitude", "frequency", "phase"))  # fmt: skip
    par = model.parametric
    r1 = None if par is None else (par.restoring or model.restoring)

    def mul(a: Array, b: Array) -> Array:  # the product of two power series in p, truncated
        return np.array([np.dot(a[: i + 1], b[i::-1]) for i in range(a.size)])

    def rhs(time: float, y: Array) -> Array:
        x, v = y[0::2], y[1::2]
        x2 = mul(x, x)
        x3, v2 = mul(x2, x), mul(v, v)
        x5 = mul(x3, x2)
        n = s2 * v2 + d3 * mul(v2, v) + c3 * x3 + c5 * x5
        if par is not None and isinstance(r1, rm.Restoring):
            n += par.amplitude * math.cos(par.frequency * time + par.phase) * (
                r1.c1 * x + r1.c3 * x3 + r1.c5 * x5)  # fmt: skip
        acc = -d1 * v - c1 * x
        acc[0] += float(np.sum(m * np.cos(w * time + ph)))
        acc[1:] -= n[:-1]
        out = np.empty_like(y)
        out[0::2], out[1::2] = v, acc
        return out

    y0 = np.zeros(2 * order)
    y0[:2] = x0, v0
    sol = solve_ivp(rhs, (0.0, float(t[-1])), y0, method="DOP853", rtol=1e-13, atol=1e-16,
                    t_eval=t)  # fmt: skip
    assert sol.success
    return np.asarray(sol.y[0::2])


HIGH_ORDER_CASES: dict[str, tuple[Callable[[], rm.RollModel], float, float, float]] = {
    "example1": (lambda: rm.paper.example1().model, 1.0, 0.0, 20.0),
    "cubic damping": (lambda: _model(0.1, 1.0, d3=0.05, c3=-0.3, c5=0.02), 0.4, 0.2, 15.0),
    "three components, two of one frequency": (
        lambda: rm.RollModel(rm.paper.example1().model.damping, rm.paper.example1().model.restoring,
                             forcing=rm.Harmonics((0.02, 0.03, 0.01), (0.7, 0.7, 1.3),
                                                  (0.1, -1.0, 2.0))),
        0.3, 0.1, 20.0),
    "Mathieu near 2·wd": (
        lambda: rm.RollModel(rm.paper.example1().model.damping, rm.paper.example1().model.restoring,
                             parametric=rm.Parametric(0.2, 1.25, 0.3)),
        0.3, 0.0, 10.0),
    "separate R1": (
        lambda: rm.RollModel(rm.paper.example1().model.damping, rm.paper.example1().model.restoring,
                             parametric=rm.Parametric(0.5, 0.9, 0.0, rm.Restoring(0.1, -0.05))),
        0.3, 0.0, 10.0),
    "critically damped, forced": (
        lambda: _model(2.0, 1.0, c3=0.5, amplitude=0.1, frequency=0.5), 0.5, 0.0, 10.0),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(HIGH_ORDER_CASES))
def test_series_to_order_5_equal_the_integrated_cascade(name: str) -> None:
    """Harmonics of three components (two of one frequency; to x3), the Mathieu term and cubic
    damping (to x4): the exact series equal the integrated equations within 1e-10 of the
    largest term.
    """
    # review 23: the independent check above stops at x2, without Harmonics or Parametric
    make, x0, v0, t_end = HIGH_ORDER_CASES[name]
    model = make()
    t = np.linspace(0.0, t_end, 201)
    top = 4 if isinstance(model.forcing, rm.Harmonics) else 5  # its order 5 takes 5 s
    xs = _cascade(model, x0, v0, top, t)
    for order in (3, top):
        series = rm.hpm(model, x0, v0, order=order, rtol=math.inf)
        # Near 2·wd the Mathieu series holds terms of 7e3 that cancel (1e-11 of rounding).
        rounding = 1e-14 * float(np.sum(np.abs(series.terms["amplitude"])))
        err = float(np.max(np.abs(series.x(t) - xs[:order].sum(axis=0))))
        assert err < 1e-10 * float(np.max(np.abs(xs))) + rounding, f"{name}, {order}: {err:.2e}"


def test_secular_series_keep_their_high_orders() -> None:
    """x'' + x + 0.1·x³ = 0.05·cos t from x = 0.1: x4 grows as t^8 with coefficients of 1e-18
    and reaches 5e-10 at t = 10 s (5e-5 at 30 s). Pruned by |c| alone (before review 23's fix)
    they were dropped and x4 was 5e-10 off at 10 s; pruned by |c|·H^m they stay.
    """
    model = _model(0.0, 1.0, c3=0.1, amplitude=0.05, frequency=1.0)
    t = np.linspace(0.0, 10.0, 101)
    xs = _cascade(model, 0.1, 0.0, 5, t)
    got = rm.hpm(model, 0.1, 0.0, order=5, rtol=math.inf).x(t)
    assert float(np.max(np.abs(got - xs.sum(axis=0)))) < 1e-12


def test_secular_series_improve_with_order_over_thirty_seconds() -> None:
    """The same model over 0-30 s against DOP853 (rtol 1e-13): each order gains, as a series
    without pruning losses must (measured 4.7e-5, 7.3e-6, 3.1e-7, 6.7e-8 rad at orders 4-7;
    with the old pruning orders 5-7 stayed at 4.9e-5), and the estimate tracks the error.
    """
    model = _model(0.0, 1.0, c3=0.1, amplitude=0.05, frequency=1.0)
    t = np.linspace(0.0, 30.0, 1501)
    sol = solve_ivp(lambda t, y: [y[1], -y[0] - 0.1 * y[0] ** 3 + 0.05 * np.cos(t)], (0.0, 30.0),
                    [0.1, 0.0], method="DOP853", rtol=1e-13, atol=1e-16, t_eval=t)  # fmt: skip
    bounds = {4: 6e-5, 5: 1e-5, 6: 4e-7, 7: 1e-7}
    for order, bound in bounds.items():
        series = rm.hpm(model, 0.1, 0.0, order=order, rtol=math.inf)
        err = float(np.max(np.abs(series.x(t) - sol.y[0])))
        assert err < bound, f"order {order}: {err:.2e}"
        estimate = series.error_estimate(30.0).max_error
        assert 0.5 * err < estimate < 2.0 * err, f"order {order}: {estimate:.2e} for {err:.2e}"
