"""Seaway sweeps: throughput against the free-decay sweep and a numpy implementation, and memory.

Side by side in one run (the fastest of a few rounds of each, taken in turns): the free-decay
sweep of ``x'' + d1·x' + d2·|x'|·x' + c1·x + c3·x³ = 0``, the same ship in a seaway of 100
components per trajectory (the coarse-grid phasors and the interpolating filter the core
chooses), the same with the components rotated at every stage time (the direct evaluation, for
comparison), the same ship described by a GZ table of 61 points (0 to 90 deg, its own curve),
and a numpy RK4 vectorised over the trajectories (a phasor recurrence per
component at every stage time, the cheapest form in numpy). Prints trajectory-steps per second
and the ratios the issue asks for, with the load. ``--memory`` also runs 1e6 realisations of a
3-hour exposure at dt = 0.05 s in a child process and reports its peak resident memory.

    python benchmarks/bench_seaway.py            # 1e4 trajectories x 2e4 steps (1000 s)
    python benchmarks/bench_seaway.py --quick    # 2e3 x 2000
    python benchmarks/bench_seaway.py --memory   # and the 1e6 x 3 h run (about an hour)
    python benchmarks/bench_seaway.py --memory-only --memory-exposure 120   # 1e6 x 2 min
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import rollmotion as rm

D1, D2, C1, C3 = 0.05, 0.1, 0.4, -0.3
DT = 0.05
SHIP = rm.RollModel(rm.Damping(linear=D1, quadratic=D2), rm.Restoring(c1=C1, c3=C3))
_ANGLE = np.linspace(0.0, np.pi / 2, 61)
#: The same ship by its GZ curve (GM = 1 m, ωn² = c1): the polynomial's own moment, tabled.
GZ_SHIP = rm.RollModel(SHIP.damping, rm.Restoring.from_gz(
    _ANGLE, SHIP.restoring.moment(_ANGLE) / C1, natural_frequency=np.sqrt(C1), gm=1.0))  # fmt: skip


def excitation() -> rm.waves.Excitation:
    return rm.waves.beam_sea(rm.waves.jonswap(4.0, 10.0), SHIP, effective_slope=0.8)


def best_times(
    runs: dict[str, Callable[[], Any]], repeats: int
) -> tuple[dict[str, float], dict[str, float]]:
    """The fastest of ``repeats`` runs of each, taken in turns (round-robin) so that a change of
    load on a shared machine falls on all of them alike: wall time and the process's CPU time
    (every thread's, so the same on a busy machine as on a quiet one)."""
    wall = dict.fromkeys(runs, float("inf"))
    cpu = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start, start_cpu = time.perf_counter(), time.process_time()
            run()
            wall[name] = min(wall[name], time.perf_counter() - start)
            cpu[name] = min(cpu[name], time.process_time() - start_cpu)
    return wall, cpu


def numpy_seaway(a: np.ndarray, w: np.ndarray, p: np.ndarray, steps: int) -> np.ndarray:
    """RK4 of every trajectory in its own realisation, vectorised over trajectories: the
    components' phasors rotated by e^(iω·dt/2) at every stage time, summed per trajectory."""
    z = a * np.exp(1j * p)
    rotation = np.exp(0.5j * w * DT)

    def acc(f: np.ndarray, x: np.ndarray, v: np.ndarray) -> np.ndarray:
        return f - (D1 * v + D2 * np.abs(v) * v) - x * (C1 + C3 * x * x)

    n = len(a)
    x, v = np.zeros(n), np.zeros(n)
    max_abs = np.zeros(n)
    h, half = DT, 0.5 * DT
    f0 = z.real.sum(axis=1)
    for _ in range(steps):
        z *= rotation
        fh = z.real.sum(axis=1)
        z *= rotation
        f1 = z.real.sum(axis=1)
        k1x, k1v = v, acc(f0, x, v)
        k2x = v + half * k1v
        k2v = acc(fh, x + half * k1x, k2x)
        k3x = v + half * k2v
        k3v = acc(fh, x + half * k2x, k3x)
        k4x = v + h * k3v
        k4v = acc(f1, x + h * k3x, k4x)
        x = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
        v = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        np.maximum(max_abs, np.abs(x), out=max_abs)
        f0 = f1
    return max_abs


def memory_run(n: int, exposure: float) -> None:
    """``n`` realisations of ``exposure`` s at dt = 0.05 s, summaries only (in a child process,
    so that its peak resident memory is the sweep's alone)."""
    import resource

    sea = rm.waves.Seaway(excitation(), seed=1, warmup=60.0)
    start = time.perf_counter()
    r = rm.sweep(SHIP, np.zeros(n), 0.0, t_end=exposure, dt=DT, capsize_angle=0.9, sea=sea,
                 progress=False)  # fmt: skip
    seconds = time.perf_counter() - start
    steps = round(exposure / DT)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20  # KiB -> GiB
    print(f"{n:.0e} x {exposure:.0f} s: {seconds:.0f} s, "
          f"{n * steps / seconds / 1e9:.3f}e9 trajectory-steps/s, "
          f"peak resident memory {peak:.3f} GiB, {int(r.capsized.sum())} capsized; "
          f"load {os.getloadavg()}")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--memory", action="store_true")
    parser.add_argument("--memory-only", action="store_true", help="skip the throughput runs")
    parser.add_argument("--memory-trajectories", type=float, default=1e6)
    parser.add_argument("--memory-exposure", type=float, default=10_800.0, help="seconds")
    parser.add_argument("--memory-child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.memory_child:
        memory_run(int(args.memory_trajectories), args.memory_exposure)
        return
    if args.memory_only:
        memory_child(args)
        return
    sizes = (2000, 2000, 500, 200) if args.quick else (10_000, 20_000, 2000, 400)
    n, steps, n_numpy, steps_numpy = sizes
    t_end = steps * DT
    sea = rm.waves.Seaway(excitation(), seed=1)
    direct = rm.waves.Seaway(sea.excitation, seed=1, evaluation="direct")
    x0 = np.zeros(n)
    print(f"load before: {os.getloadavg()}; isa {rm.sweep_isas()[0]}; plan (R, W, bound) "
          f"{sea.plan(DT)}")  # fmt: skip
    runs = {
        "free decay": lambda: rm.sweep(SHIP, x0 + 0.3, 0.0, t_end=t_end, dt=DT, progress=False),
        "seaway, 100 components": lambda: rm.sweep(
            SHIP, x0, 0.0, t_end=t_end, dt=DT, sea=sea, progress=False
        ),
        "seaway, GZ table of 61 points": lambda: rm.sweep(
            GZ_SHIP, x0, 0.0, t_end=t_end, dt=DT, sea=sea, progress=False
        ),
        "seaway, direct": lambda: rm.sweep(
            SHIP, x0, 0.0, t_end=t_end, dt=DT, sea=direct, progress=False
        ),
        "seaway, 1 thread": lambda: rm.sweep(
            SHIP, x0, 0.0, t_end=t_end, dt=DT, sea=sea, progress=False, threads=1
        ),
        "free decay, 1 thread": lambda: rm.sweep(
            SHIP, x0 + 0.3, 0.0, t_end=t_end, dt=DT, progress=False, threads=1
        ),
    }
    wall, cpu = best_times(runs, 2 if args.quick else 3)
    a, w, p = rm.waves.realisations(sea.excitation, seed=1, first=0, count=n_numpy)
    start, start_cpu = time.perf_counter(), time.process_time()
    numpy_seaway(a, w, p, steps_numpy)
    numpy_wall, numpy_cpu = time.perf_counter() - start, time.process_time() - start_cpu
    print(f"{n} trajectories x {steps} steps (numpy {n_numpy} x {steps_numpy}); "
          f"load after: {os.getloadavg()}")  # fmt: skip
    print(f"  {'':40s} {'wall':>12s} {'per CPU s':>12s}  (1e9 trajectory-steps/s)")
    rate, rate_cpu = {}, {}
    for name in runs:
        rate[name], rate_cpu[name] = n * steps / wall[name], n * steps / cpu[name]
    name = "numpy, vectorised over trajectories"
    rate[name] = n_numpy * steps_numpy / numpy_wall
    rate_cpu[name] = n_numpy * steps_numpy / numpy_cpu
    for name, value in rate.items():
        print(f"  {name:40s} {value / 1e9:12.4f} {rate_cpu[name] / 1e9:12.4f}")
    for label, r in (("wall", rate), ("CPU", rate_cpu)):
        free, seaway = r["free decay"], r["seaway, 100 components"]
        numpy = r["numpy, vectorised over trajectories"]
        one = r["seaway, 1 thread"] / r["free decay, 1 thread"]
        print(f"{label}: seaway / free decay = {seaway / free:.3f} (aim >= 0.15); direct / free "
              f"= {r['seaway, direct'] / free:.3f}; seaway / numpy = {seaway / numpy:.0f} "
              f"(aim >= 50); 1 thread: seaway / free = {one:.3f}; GZ table / polynomial "
              f"= {r['seaway, GZ table of 61 points'] / seaway:.3f}")  # fmt: skip
    if args.memory:
        memory_child(args)


def memory_child(args: argparse.Namespace) -> None:
    """The memory run in a child process."""
    subprocess.run(
        [sys.executable, __file__, "--memory-child",
         f"--memory-trajectories={args.memory_trajectories}",
         f"--memory-exposure={args.memory_exposure}"],
        check=True,
    )  # fmt: skip


if __name__ == "__main__":
    main()
