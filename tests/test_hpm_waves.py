"""HPM series of the wave terms of issue 9 (item 5) against scipy's DOP853 at rtol 1e-12: N wave
components superposed in x0, the parametric term q(t)·R1(x) expanded in p with the nonlinear
terms; at order 5 as accurate as today's one-component and still-water cases, the error
estimate within its factor 2 of the true error, GZ tables refused with advice."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np
import pytest
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

import rollmotion as rm
from rollmotion.errors import ConvergenceWarning, InvalidArgumentError

Array = NDArray[np.float64]

#: The estimate is within this factor of the true error (as in test_hpm_estimate.py).
FACTOR = 2.0


def _dop853(model: rm.RollModel, x0: float, v0: float, t: Array) -> Array:
    """x(t) by DOP853 at rtol 1e-13, the model's own acceleration (every term, direct cosines).

    At rtol 1e-12 its own error (3.6e-13) exceeds the resonant case's at order 5 (9.1e-14 against
    DOP853 at rtol 2.2e-14, the least it takes).
    """

    def rhs(time: float, y: Array) -> list[float]:
        return [float(y[1]), float(model.acceleration(time, y[0], y[1]))]

    sol = solve_ivp(rhs, (0.0, float(t[-1])), [x0, v0], method="DOP853", rtol=1e-13,
                    atol=1e-16, t_eval=t)  # fmt: skip
    assert sol.success
    return np.asarray(sol.y[0])


def _errors(model: rm.RollModel, x0: float, v0: float, order: int, stage: float | None,
            t_end: float) -> tuple[float, float, rm.HpmSeries]:  # fmt: skip
    """The true max error over [0, t_end], the series' estimate of it, and the series."""
    t = np.linspace(0.0, t_end, 4001)
    series = rm.hpm(model, x0, v0, order=order, stage=stage, rtol=math.inf)
    true = float(np.max(np.abs(series.x(t) - _dop853(model, x0, v0, t))))
    return true, series.error_estimate(t_end).max_error, series


# The forced case of test_hpm_independent.py, with one and with three components.
SINGLE = rm.RollModel.from_coefficients(d1=0.1, c1=1.0, c3=-0.1, s2=0.05, amplitude=0.05,
                                        frequency=0.8, phase=0.3)  # fmt: skip
THREE = dataclasses.replace(SINGLE, forcing=rm.Harmonics([0.05, 0.03, 0.02], [0.8, 1.1, 1.7],
                                                         [0.3, -0.5, 1.2]))  # fmt: skip
# Undamped, one component at the natural frequency: secular terms t·e^(iωt).
RESONANT = rm.RollModel(rm.Damping(), rm.Restoring(1.0, 0.05),
                        rm.Harmonics([0.02, 0.01, 0.01], [1.0, 0.7, 1.6]))  # fmt: skip
EX1 = rm.paper.example1().model
MATHIEU = dataclasses.replace(EX1, parametric=rm.Parametric(0.2, 1.1, 0.4))
UNFORCED = rm.RollModel.from_coefficients(d1=0.1, c1=1.0, c3=-0.1, s2=0.05)
SEPARATE_R1 = dataclasses.replace(
    UNFORCED, parametric=rm.Parametric(0.2, 1.3, 0.4, rm.Restoring(0.8, -0.3, 0.05))
)

# name: (model, x0, v0, stage, t_end, bound on the true error at order 5). Measured (rad):
# single 8.0e-9, three 3.1e-8, resonant 1.0e-13 (3.7e-9 when terms were pruned by |c| alone,
# whatever their t^m), Example 1 alone 3.3e-9, Mathieu 2.8e-9, separate R1 1.8e-10.
CASES = {
    "one component": (SINGLE, 0.2, 0.1, None, 30.0, 3e-8),
    "three components": (THREE, 0.2, 0.1, None, 30.0, 1e-7),
    "three components, one resonant, undamped": (RESONANT, 0.1, 0.0, None, 20.0, 3e-13),
    "example 1": (EX1, 1.0, 0.0, None, 100.0, 1e-8),
    "example 1 with Mathieu a = 0.2, h = 1 s": (MATHIEU, 1.0, 0.0, 1.0, 100.0, 1e-8),
    "separate R1, h = 0.5 s": (SEPARATE_R1, 0.2, 0.1, 0.5, 30.0, 1e-9),
}  # fmt: skip


@pytest.mark.parametrize("name", sorted(CASES))
def test_order_5_against_dop853_with_an_honest_estimate(name: str) -> None:
    model, x0, v0, stage, t_end, bound = CASES[name]
    true, estimate, _ = _errors(model, x0, v0, 5, stage, t_end)
    assert true < bound, (name, true)
    assert true / FACTOR <= estimate <= FACTOR * true, (name, true, estimate)


def test_superposition_is_exact_for_a_linear_model() -> None:
    """x'' + d1·x' + c1·x = Σ M_k cos(W_k t + p_k): x0 alone is the exact solution."""
    model = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0), THREE.forcing)
    t = np.linspace(0.0, 40.0, 2001)
    got = rm.hpm(model, 0.2, 0.1, order=1).x(t)
    assert np.max(np.abs(got - _dop853(model, 0.2, 0.1, t))) < 1e-11


def test_components_of_one_frequency_merge() -> None:
    """Two components of one frequency are one: the series equals that of their sum."""
    split = dataclasses.replace(SINGLE, forcing=rm.Harmonics([0.03, 0.02], [0.8, 0.8], 0.3))
    t = np.linspace(0.0, 20.0, 501)
    a = rm.hpm(split, 0.2, 0.1, order=4)
    b = rm.hpm(SINGLE, 0.2, 0.1, order=4)
    np.testing.assert_allclose(a.x(t), b.x(t), atol=1e-15)
    assert a.term_count == b.term_count


def test_the_restoring_moment_is_r_of_x_and_t() -> None:
    s = rm.hpm(MATHIEU, 1.0, 0.0, order=3, stage=1.0)
    t = np.linspace(0.0, 5.0, 101)
    np.testing.assert_allclose(s.restoring(t), MATHIEU.restoring_moment(s.x(t), t), rtol=1e-14,
                               atol=1e-17)  # fmt: skip


def test_principal_parametric_resonance_keeps_the_estimate_honest() -> None:
    """We = 2ω: terms of exponents i(We - ωd) and iωd nearly resonate, their coefficients grow
    as 1/(We - 2ωd) and cancel in the sum; the estimate's rounding floor says so, and stays
    above the true error."""
    model = dataclasses.replace(UNFORCED, parametric=rm.Parametric(0.2, 2.0, 0.4))
    true, estimate, series = _errors(model, 0.2, 0.1, 5, 0.5, 30.0)
    assert true < 2e-9
    assert true <= estimate < 20 * true
    assert series.stage_errors()["rounding"][0] > 0.5 * estimate


def test_a_long_single_stage_parametric_series_warns() -> None:
    """q·R0 is a linear term of relative size a: one stage is a series in powers of a·t, whose
    secular terms leave it after some periods; the estimate sees it and advises stages."""
    with pytest.warns(ConvergenceWarning, match="the series does not converge there; use stages"):
        rm.hpm(MATHIEU, 1.0, 0.0, order=3).x(np.linspace(0.0, 100.0, 1001))
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        rm.hpm(MATHIEU, 1.0, 0.0, order=3, stage=1.0).x(np.linspace(0.0, 100.0, 1001))


def test_gz_tables_are_refused_with_advice() -> None:
    angle = np.linspace(0.0, 1.2, 13)
    gz = rm.Restoring.from_gz(angle, 0.5 * np.sin(angle) * np.cos(angle), natural_frequency=0.6)
    with pytest.raises(
        InvalidArgumentError,
        match=r"^model\.restoring = a GZ table of 13 angles: .*to_polynomial\(\)",
    ):
        rm.hpm(rm.RollModel(restoring=gz), 0.1, 0.0)  # fmt: skip
    in_waves = dataclasses.replace(UNFORCED, parametric=rm.Parametric(1.0, 1.2, 0.0, gz))
    with pytest.raises(
        InvalidArgumentError,
        match=r"^model\.parametric\.restoring = a GZ table"
        r" of 13 angles: .*to_polynomial\(\)",
    ):
        rm.hpm(in_waves, 0.1, 0.0)  # fmt: skip


def test_the_products_limit_holds_for_the_new_terms() -> None:
    """The running count refuses at the limit, and a build whose limit is its own cost is never
    refused. The last case is the build whose early estimate came highest (1.54 times its real
    cost, 8.57e6 products, about 6 s): the early refusal's margin of 1.5 refused it (now 1.6,
    see benchmarks/bench_hpm_checks.py)."""
    waves = rm.Harmonics([0.02, 0.015, 0.01], [0.5, 0.7, 0.9], [0.0, 0.3, 1.0])
    widest = rm.RollModel(rm.Damping(0.05), rm.Restoring(0.3948, -0.06, 0.001), waves)
    for model, x0, v0 in ((THREE, 0.2, 0.1), (MATHIEU, 1.0, 0.1), (widest, 0.1, 0.0)):
        s = rm.hpm(model, x0, v0, order=5, rtol=math.inf)
        total = int(s._core.build_cost(0)["products"].sum())
        rm.hpm(model, x0, v0, order=5, max_products=total, rtol=math.inf)
        with pytest.raises(
            InvalidArgumentError,
            match=r"^order = 5: building the HPM series "
            r"would take (about|more than)",
        ):
            rm.hpm(model, x0, v0, order=5, max_products=total // 2)  # fmt: skip
