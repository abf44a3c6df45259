"""rm.hpm's self-checks: the error estimate against the true error, its cost against the build,
and the cost estimate that refuses a build before the work against the real cost of builds.

1. Error estimate: for converging and diverging series (the paper's examples; issue 8's cases),
   the true max |x_HPM - x| over the span against scipy DOP853 (rtol 1e-13), the estimate, their
   ratio; and the time of the estimate against the time of the build (best of several runs).
2. Cost estimate: builds of every kind run to completion; their real term products, the largest
   estimate made on the way (a build is refused early when an estimate exceeds 1.6 x the limit,
   so a ratio <= 1.5 means that a limit equal to the real cost is never refused early), and,
   for a limit a tenth of the real cost, the work spent before the early refusal (from the
   ledger) and the time of the refused build against the full one.

    python benchmarks/bench_hpm_checks.py [--quick]
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import re
import time
import warnings

import numpy as np
from scipy.integrate import solve_ivp

import rollmotion as rm
from _timing import best_of

M, D, R, H = rm.RollModel, rm.Damping, rm.Restoring, rm.Harmonic


def dop853(model: rm.RollModel, x0: float, v0: float, t: np.ndarray) -> np.ndarray:
    """x(t) by DOP853 at rtol 1e-13 (NaN after a blow-up)."""
    c = model.coefficients()
    f = model.forcing

    def rhs(time_: float, y: np.ndarray) -> list[float]:
        x, v = float(y[0]), float(y[1])
        force = 0.0 if f is None else f.amplitude * math.cos(f.frequency * time_ + f.phase)
        damping = c["d1"] * v + c["d2"] * abs(v) * v + c["d3"] * v**3 + c["s2"] * v * v
        return [v, force - damping - c["c1"] * x - c["c3"] * x**3 - c["c5"] * x**5]

    sol = solve_ivp(rhs, (0.0, float(t[-1])), [x0, v0], method="DOP853", rtol=1e-13,
                    atol=1e-15, t_eval=t)  # fmt: skip
    out = np.full(t.shape, np.nan)
    out[: sol.y.shape[1]] = sol.y[0]
    return out


ex1, ex2 = rm.paper.example1().model, rm.paper.example2().model
ex1q, ex2q = rm.paper.example1("physical").model, rm.paper.example2("physical").model
FORCED = M(D(0.1), R(1.0, -1.0), H(0.1, 0.85))
WAVES3 = rm.Harmonics([0.02, 0.015, 0.01], [0.5, 0.7, 0.9], [0.0, 0.3, 1.0])
WAVES2 = rm.Harmonics([0.03, 0.02], [0.55, 0.8], [0.0, 1.0])
MATHIEU = rm.Parametric(0.2, 1.2)

# name, model, x0, v0, order, stage, t_end
ESTIMATE_CASES = [
    ("Example 1, order 2", ex1, 1.0, 0.0, 2, None, 100.0),
    ("Example 1, order 5", ex1, 1.0, 0.0, 5, None, 100.0),
    ("Example 1, order 2, 0-1 s (Table 1)", ex1, 1.0, 0.0, 2, None, 1.0),
    ("Example 2, order 2, 0-1 s (Table 2)", ex2, 0.25, 0.0, 2, None, 1.0),
    ("Example 2, order 5", ex2, 0.25, 0.0, 5, None, 10.0),
    ("Example 2, order 4, h = 0.25 s", ex2, 0.25, 0.0, 4, 0.25, 10.0),
    ("Example 2 physical, order 4, h = 0.25 s", ex2q, 0.25, 0.0, 4, 0.25, 10.0),
    ("Example 2 physical, order 5, h = 0.25 s", ex2q, 0.25, 0.0, 5, 0.25, 10.0),
    ("Example 2 physical, order 4, one stage", ex2q, 0.25, 0.0, 4, None, 10.0),
    ("Example 1 physical, order 4, h = 2.5 s", ex1q, 1.0, 0.0, 4, 2.5, 100.0),
    ("c3 = 10, x0 = 1, order 4", M(D(0.05), R(1.0, 10.0)), 1.0, 0.0, 4, None, 2.0),
    ("c3 = 10, x0 = 1, order 12 (x(0) = -6288)", M(D(0.05), R(1.0, 10.0)), 1.0, 0.0, 12, None,
     2.0),
    ("c3 = 100, order 6, h = 0.05 s (x(1) = -1e269)", M(D(0.05), R(1.0, 100.0)), 1.0, 0.0, 6,
     0.05, 1.0),
    ("forced softening, x0 = 0.2, order 6", FORCED, 0.2, 0.0, 6, None, 30.0),
    ("forced softening, x0 = 0.2, order 4, h = 1 s", FORCED, 0.2, 0.0, 4, 1.0, 60.0),
    ("negative damping, order 4, h = 0.5 s", M(D(-0.05), R(1.0, -0.5)), 0.3, 0.0, 4, 0.5, 40.0),
]  # fmt: skip

# name, model, x0, order, harmonics
COST_CASES = [
    ("Example 1 (square damping, c3, c5)", ex1, 1.0, 12, 31),
    ("Example 2 (square damping, c3)", ex2, 0.25, 12, 31),
    ("cubic restoring", M(D(0.05), R(1.0, -0.5)), 0.6, 12, 31),
    ("overdamped, cubic damping, c3, c5", M(D(3.0, cubic=0.2), R(1.0, 0.1, 0.01)), 0.3, 12, 31),
    ("forced, c3", M(D(0.05), R(1.0, 0.3), H(0.1, 0.8)), 0.3, 10, 31),
    ("forced, square damping, c3", M(D(0.1, square=0.05), R(1.0, -1.0), H(0.1, 0.85)), 0.2, 7,
     31),
    ("Example 2 physical (quadratic damping, c3)", ex2q, 0.25, 8, 31),
    ("Example 2 physical", ex2q, 0.25, 5, 101),
    ("Example 1 physical (quadratic damping, c3, c5)", ex1q, 1.0, 6, 31),
    ("Example 1 physical", ex1q, 1.0, 4, 301),
    ("quadratic damping only", M(D(0.05, quadratic=0.1), R(1.0)), 0.3, 8, 101),
    # with waves (issue 9); the costliest ones (3 components to order 6, 4.1e7 products, 51 s;
    # Mathieu + 1 component to order 8, 25 s; 1 component to order 10, 38 s) are left out
    ("3 components, c3, c5", M(D(0.05), R(0.3948, -0.06, 0.001), WAVES3), 0.1, 5, None),
    ("2 components, c3", M(D(0.04), R(0.4, -0.2), WAVES2), 0.2, 7, None),
    ("Mathieu, c3, c5", M(D(0.05), R(0.3948, -0.06, 0.001), parametric=MATHIEU), 0.1, 8, None),
    ("Mathieu + 1 component", M(D(0.05), R(0.3948, -0.06, 0.001), H(0.02, 0.6),
                                parametric=MATHIEU), 0.1, 7, None),
    ("separate R1", M(D(0.05), R(0.3948, -0.06, 0.001),
                      parametric=rm.Parametric(0.2, 1.2, restoring=R(0.1, -0.02))), 0.1, 9, None),
]  # fmt: skip


def estimates(repeat: int) -> None:
    """The estimate against the true error, and its time against the build's: for one stage,
    the estimate over [0, t_end] against the build; for stages, the estimate of one stage (a
    single-stage series of the same order over [0, h]) against the build of one stage."""
    print("| series | true error | estimate | ratio | build | estimate | estimate / build |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, model, x0, v0, order, stage, t_end in ESTIMATE_CASES:
        t = np.linspace(0.0, t_end, 8001)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            series = rm.hpm(model, x0, v0, order=order, stage=stage, rtol=math.inf)
            with np.errstate(all="ignore"):
                true = float(np.nanmax(np.abs(series.x(t) - dop853(model, x0, v0, t))))
            est = series.error_estimate(t_end).max_error
            stages = series.n_stages
            span = t_end if stage is None else stage

            def build(model=model, x0=x0, v0=v0, order=order, stage=stage, t_end=t_end) -> None:
                s = rm.hpm(model, x0, v0, order=order, stage=stage, rtol=math.inf)
                s._core.extend_to(t_end)

            own = math.inf
            for _ in range(repeat):  # the estimate alone, on a fresh series each time
                fresh = rm.hpm(model, x0, v0, order=order, rtol=math.inf)
                start = time.perf_counter()
                fresh._core.error_estimate(0.0, span)
                own = min(own, time.perf_counter() - start)
            built = best_of(build, repeat) / stages
        what = "" if stage is None else " per stage"
        ratio = est / true if math.isfinite(est) and true > 0 else math.inf
        print(f"| {name} | {true:.3g} | {est:.3g} | {ratio:.3f} | {built * 1e3:.3g} ms{what} | "
              f"{own * 1e3:.3g} ms | {own / built:.2f} |")  # fmt: skip


def refusals() -> None:
    """The time of the refusals of issue 8 (items 1 and 10)."""
    ex = rm.paper.example1("physical")
    soft = M(D(0.05), R(1.0, -0.5))
    calls = [
        ("stage = 1e-18, x(40) (item 1)",
         lambda: rm.hpm(soft, 0.6, 0.0, order=3, stage=1e-18).x(40.0)),
        ("Example 1 physical, order 4, h = 0.05 s, K = 101, x(5000): 1e5 stages",
         lambda: rm.hpm(ex.model, ex.x0, ex.v0, order=4, stage=0.05, harmonics=101).x(5e3)),
        ("Example 1 physical, order 12, K = 1001 (item 10)",
         lambda: rm.hpm(ex.model, ex.x0, ex.v0, order=12, harmonics=1001)),
        ("Example 1 physical, order 6, K = 1001",
         lambda: rm.hpm(ex.model, ex.x0, ex.v0, order=6, harmonics=1001)),
    ]  # fmt: skip
    print("| call | refused in | by |")
    print("|---|---:|---|")
    for name, call in calls:
        start = time.perf_counter()
        try:
            call()
        except rm.InvalidArgumentError as err:
            took = time.perf_counter() - start
            print(f"| {name} | {took:.3g} s | {str(err).split(':')[1].strip()[:60]}... |")
        else:
            raise AssertionError(f"{name}: not refused")


def costs() -> None:
    print(
        "| build | order | K | real products | build time | max estimate / real | "
        "limit = real/10: refused after | work spent / limit | time of the refusal |"
    )
    print("|---|---:|---:|---:|---:|---:|---|---:|---:|")
    for name, model, x0, order, harmonics in COST_CASES:
        start = time.perf_counter()
        series = rm.hpm(model, x0, 0.0, order=order, harmonics=harmonics,
                        max_products=2**63, rtol=math.inf)  # fmt: skip
        full = time.perf_counter() - start
        ledger = series._core.build_cost(0)
        products = ledger["products"]
        real = float(products.sum())
        worst = float(np.nanmax(ledger["estimates"])) / real
        limit = int(real // 10)
        start = time.perf_counter()
        try:
            rm.hpm(model, x0, 0.0, order=order, harmonics=harmonics, max_products=limit,
                   rtol=math.inf)  # fmt: skip
        except rm.InvalidArgumentError as err:
            refused = time.perf_counter() - start
            found = re.search(r"estimated from x0 \.\.\. x(\d+)", str(err))
            if found:
                built = int(found.group(1))
                where, spent = f"x{built} (estimate)", float(products[:built].sum())
            else:
                where, spent = "the limit (running count)", float(limit)
        else:
            raise AssertionError(f"{name}: a tenth of its cost was not refused")
        print(f"| {name} | {order} | {harmonics} | {real:.3g} | {full:.3g} s | {worst:.2f} | "
              f"{where} | {spent / limit:.3g} | {refused:.3g} s |")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cpus, "
          f"Python {platform.python_version()}, load average {load}\n")  # fmt: skip
    estimates(3 if args.quick else 10)
    print()
    costs()
    print()
    refusals()
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"\nload average at the end {load}")


if __name__ == "__main__":
    main()
