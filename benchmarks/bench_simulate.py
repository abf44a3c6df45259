"""rm.simulate against a plain Python RK4 loop and scipy's solve_ivp (DOP853) at equal accuracy.

Example 1 of the paper (paper damping), 0-1000 s, dt = 0.01 (1e5 RK4 steps), full output.
Two Python loops: one on plain floats with the right-hand side written out (the fastest Python),
one calling the model's moment functions.
solve_ivp's tolerance is the loosest (in steps of 10^(1/4)) whose maximum error on the same
1e5 output points, against DOP853 at rtol 1e-13, is no larger than that of our RK4.

    python benchmarks/bench_simulate.py [--quick]
"""

from __future__ import annotations

import argparse
import platform

import numpy as np
from scipy.integrate import solve_ivp

import rollmotion as rm
from _timing import best_of

T_END, DT = 1000.0, 0.01


def python_rk4(model: rm.RollModel, x0: float, v0: float, t_end: float, dt: float) -> np.ndarray:
    """The textbook loop on Python floats: what a user writes without rollmotion."""
    d, r = model.damping, model.restoring
    d1, s2, c1, c3, c5 = d.linear, d.square, r.c1, r.c3, r.c5

    def acc(x: float, v: float) -> float:
        x2 = x * x
        return -(d1 * v + s2 * v * v) - x * (c1 + x2 * (c3 + x2 * c5))

    n = round(t_end / dt)
    out = np.empty(n + 1)
    x, v = x0, v0
    out[0] = x
    h2, h6 = dt / 2, dt / 6
    for i in range(1, n + 1):
        k1x, k1v = v, acc(x, v)
        k2x, k2v = v + h2 * k1v, acc(x + h2 * k1x, v + h2 * k1v)
        k3x, k3v = v + h2 * k2v, acc(x + h2 * k2x, v + h2 * k2v)
        k4x, k4v = v + dt * k3v, acc(x + dt * k3x, v + dt * k3v)
        x += h6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += h6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        out[i] = x
    return out


def python_rk4_model(model: rm.RollModel, x0: float, v0: float, t_end: float,
                     dt: float) -> np.ndarray:  # fmt: skip
    """The same loop calling the model's own moment functions (numpy on scalars): what a user
    writes when the right-hand side comes from a model object."""
    acc = model.acceleration
    n = round(t_end / dt)
    out = np.empty(n + 1)
    x, v = x0, v0
    out[0] = x
    h2, h6 = dt / 2, dt / 6
    for i in range(1, n + 1):
        t = (i - 1) * dt
        k1x, k1v = v, acc(t, x, v)
        k2x, k2v = v + h2 * k1v, acc(t + h2, x + h2 * k1x, v + h2 * k1v)
        k3x, k3v = v + h2 * k2v, acc(t + h2, x + h2 * k2x, v + h2 * k2v)
        k4x, k4v = v + dt * k3v, acc(t + dt, x + dt * k3x, v + dt * k3v)
        x += h6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v += h6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        out[i] = x
    return out


def scipy_solve(model: rm.RollModel, x0: float, v0: float, t: np.ndarray, rtol: float):
    d, r = model.damping, model.restoring
    d1, s2, c1, c3, c5 = d.linear, d.square, r.c1, r.c3, r.c5

    def fast_rhs(_t: float, y: np.ndarray) -> list[float]:
        x, v = y[0], y[1]
        x2 = x * x
        return [v, -(d1 * v + s2 * v * v) - x * (c1 + x2 * (c3 + x2 * c5))]

    return solve_ivp(fast_rhs, (0.0, t[-1]), [x0, v0], method="DOP853", t_eval=t,
                     rtol=rtol, atol=rtol * 1e-3)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args()
    repeat = 3 if args.quick else 10

    ex = rm.paper.example1("paper")
    model, x0, v0 = ex.model, ex.x0, ex.v0
    traj = rm.simulate(model, x0, v0, t_end=T_END, dt=DT)
    t = traj.t
    reference = scipy_solve(model, x0, v0, t, 1e-13).y[0]
    rk4_error = float(np.max(np.abs(traj.x - reference)))

    rtol = 1e-3
    while True:
        error = float(np.max(np.abs(scipy_solve(model, x0, v0, t, rtol).y[0] - reference)))
        if error <= rk4_error or rtol < 1e-13:
            break
        rtol /= 10**0.25

    loop = python_rk4(model, x0, v0, T_END, DT)
    assert np.max(np.abs(loop - traj.x)) < 1e-9, "the Python loop must compute the same RK4"

    t_rm = best_of(lambda: rm.simulate(model, x0, v0, t_end=T_END, dt=DT), repeat * 10)
    t_rm_end = best_of(lambda: rm.simulate(model, x0, v0, t_end=T_END, dt=DT,
                                           keep_every=100_000), repeat * 10)  # fmt: skip
    t_loop = best_of(lambda: python_rk4(model, x0, v0, T_END, DT), max(2, repeat // 3))
    t_loop_model = best_of(lambda: python_rk4_model(model, x0, v0, T_END, DT), 1)
    t_scipy = best_of(lambda: scipy_solve(model, x0, v0, t, rtol), repeat)

    steps = round(T_END / DT)
    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    print(f"Example 1, 0-{T_END:g} s, dt = {DT}: {steps} RK4 steps, full output")
    print(f"RK4 max error vs DOP853(rtol 1e-13): {rk4_error:.2e}; "
          f"solve_ivp DOP853 at rtol {rtol:.2e}: {error:.2e}")  # fmt: skip
    print(f"rm.simulate (full output)   {t_rm * 1e3:9.3f} ms  {steps / t_rm / 1e6:7.1f} Msteps/s")
    print(f"rm.simulate (end only)      {t_rm_end * 1e3:9.3f} ms  "
          f"{steps / t_rm_end / 1e6:7.1f} Msteps/s")  # fmt: skip
    print(f"Python RK4 loop, floats     {t_loop * 1e3:9.3f} ms")
    print(f"Python RK4 loop, model      {t_loop_model * 1e3:9.3f} ms")
    print(f"scipy solve_ivp DOP853      {t_scipy * 1e3:9.3f} ms")
    print(f"ratio Python loop (floats) / rm.simulate = {t_loop / t_rm:7.1f}  (aim >= 100)")
    print(f"ratio Python loop (model)  / rm.simulate = {t_loop_model / t_rm:7.1f}")
    print(f"ratio Python loop (floats) / rm.simulate end only = {t_loop / t_rm_end:7.1f}")
    print(f"ratio solve_ivp / rm.simulate            = {t_scipy / t_rm:7.1f}  (aim >= 20)")
    ns = t_rm_end / steps * 1e9
    print(f"one RK4 step: {ns:.1f} ns; the four stages depend on each other, so one trajectory "
          "is bound by that chain's latency, not by throughput")  # fmt: skip


if __name__ == "__main__":
    main()
