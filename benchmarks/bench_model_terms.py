"""The cost of each model term in a sweep, and of the general model against the old kernel.

Part 1 (always): sweeps of 1e5 trajectories x 2000 steps (summaries only, one thread, timed in
CPU time so that other work on a shared machine disturbs the ratios less), taken in turns
(round-robin, the best of each), of the quintic polynomial free decay and forced by one
harmonic, against the same with

- a GZ table of 61 points (0 to 90 deg, the polynomial's own curve, uniform angles),
- the Mathieu term ``R0·(1 + 0.1·cos(1.0·t))``,
- 100 shared wave components (``rm.Harmonics``),
- one wave frequency per trajectory (``params={"frequency": ...}``).

Part 2 (``--builds NAME=DIR ...``): the free-decay and forced sweeps and ``rm.simulate`` (1e5
steps, full output) of other builds of the package, each a folder a wheel was installed into
(``pip install --no-deps --target DIR wheel``), run in subprocesses in turns with this one:
the general model against the polynomial-only kernel it replaced (the issue's ±3 %), and the
abi3 wheel against the version-specific one.

    python benchmarks/bench_model_terms.py                    # part 1
    python benchmarks/bench_model_terms.py --quick            # 2e4 x 500, a few seconds
    python benchmarks/bench_model_terms.py --builds old=/tmp/old-site abi3=/tmp/abi3-site
"""

from __future__ import annotations

import argparse
import json
import os

# numpy's BLAS threads spin for a while after each call and count in the process's CPU time
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import subprocess
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import rollmotion as rm
from rollmotion import _rollcore

D1, D2, C1, C3, C5 = 0.04, 0.02, 0.3948, -0.06, 0.001
DT = 0.05


#: The clock: CPU time of the process (one thread, see ``THREADS``), which other processes on a
#: loaded machine disturb far less than wall time does.
CLOCK = time.process_time
THREADS = 1


def best_times(runs: dict[str, Callable[[], Any]], repeats: int) -> dict[str, float]:
    """The fastest of ``repeats`` runs of each, taken in turns, in CPU seconds."""
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(repeats):
        for name, run in runs.items():
            start = CLOCK()
            run()
            best[name] = min(best[name], CLOCK() - start)
    return best


def models() -> dict[str, Any]:
    """The models of part 1, by the name of the row."""
    free = rm.RollModel(rm.Damping(linear=D1, quadratic=D2), rm.Restoring(c1=C1, c3=C3, c5=C5))
    angle = np.linspace(0.0, np.pi / 2, 61)
    gz = free.restoring.moment(angle) / C1  # GM = 1 m, ωn² = c1: the polynomial's curve
    table = rm.Restoring.from_gz(angle, gz, natural_frequency=np.sqrt(C1), gm=1.0)
    rng = np.random.default_rng(7)
    k = 100
    components = rm.Harmonics(np.full(k, 0.05 / np.sqrt(k)), np.linspace(0.3, 1.2, k),
                              rng.uniform(-np.pi, np.pi, k))  # fmt: skip
    return {
        "quintic, free": free,
        "quintic, 1 harmonic": rm.RollModel(free.damping, free.restoring, rm.Harmonic(0.05, 0.6)),
        "GZ table 61 points, free": rm.RollModel(free.damping, table),
        "quintic + Mathieu term, free": rm.RollModel(free.damping, free.restoring,
                                                     parametric=rm.Parametric(0.1, 1.0)),
        "quintic, 100 shared components": rm.RollModel(free.damping, free.restoring, components),
        "quintic, 1 frequency per trajectory": rm.RollModel(free.damping, free.restoring,
                                                            rm.Harmonic(0.05, 0.6)),
    }  # fmt: skip


def part1(n: int, steps: int, repeats: int, isa: str | None) -> None:
    rng = np.random.default_rng(1)
    x0, v0 = rng.uniform(-0.5, 0.5, n), rng.uniform(-0.3, 0.3, n)
    lane_frequency = [("frequency", rng.uniform(0.4, 1.0, n))]  # as the core takes them
    t_end = steps * DT
    runs = {}
    for name, model in models().items():
        params = lane_frequency if "per trajectory" in name else None
        runs[name] = (lambda m=model, p=params:
                      _rollcore.sweep(m._core, x0, v0, params=p, t_end=t_end, dt=DT,
                                      threads=THREADS, isa=isa))  # fmt: skip
    for run in runs.values():  # warm: the tables, the threads
        run()
    print(f"part 1: {n} trajectories x {steps} steps, dt = {DT}, isa {isa or rm.sweep_isas()[0]}, "
          f"{THREADS} thread, CPU time; "
          f"load average before: {os.getloadavg()[0]:.2f}")  # fmt: skip
    rates = {name: n * steps / s for name, s in best_times(runs, repeats).items()}
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    free, forced = rates["quintic, free"], rates["quintic, 1 harmonic"]
    goals = {
        "GZ table 61 points, free": (free, 0.5),
        "quintic + Mathieu term, free": (free, 0.8),
        "quintic, 100 shared components": (forced, 0.9),
        "quintic, 1 frequency per trajectory": (forced, 0.5),
    }
    for name, rate in rates.items():
        line = f"  {name:<38} {rate / 1e9:7.3f} e9 trajectory-steps/s"
        line += f"   / free {rate / free:5.2f}   / 1 harmonic {rate / forced:5.2f}"
        if name in goals:
            base, goal = goals[name]
            line += f"   goal {rate / base:.2f} >= {goal}"
        print(line)


CHILD = r"""
import json, sys, time
import numpy as np
import rollmotion as rm
n, steps, repeats = map(int, sys.argv[1:4])
m = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.02),
                 rm.Restoring(c1=0.3948, c3=-0.06, c5=0.001))
f = rm.RollModel(m.damping, m.restoring, rm.Harmonic(0.05, 0.6))
rng = np.random.default_rng(1)
x0, v0 = rng.uniform(-0.5, 0.5, n), rng.uniform(-0.3, 0.3, n)
runs = {
    "sweep, free": lambda: rm.sweep(m, x0, v0, t_end=steps * 0.05, dt=0.05, threads=1),
    "sweep, forced": lambda: rm.sweep(f, x0, v0, t_end=steps * 0.05, dt=0.05, threads=1),
    "simulate, 1e5 steps": lambda: rm.simulate(f, 0.3, 0.0, t_end=1000.0, dt=0.01),
}
best = dict.fromkeys(runs, float("inf"))
for run in runs.values():
    run()
for _ in range(repeats):
    for name, run in runs.items():
        start = time.process_time()
        run()
        best[name] = min(best[name], time.process_time() - start)
print(json.dumps({"file": rm.__file__, "best": best}))
"""


def part2(builds: dict[str, str], n: int, steps: int, rounds: int) -> None:
    print(f"\npart 2: builds in subprocesses, {rounds} rounds in turns; load average before: "
          f"{os.getloadavg()[0]:.2f}")  # fmt: skip
    best: dict[str, dict[str, float]] = {}
    where: dict[str, str] = {}
    for _ in range(rounds):
        for name, folder in {"this": "", **builds}.items():
            env = dict(os.environ)
            if folder:
                env["PYTHONPATH"] = folder + os.pathsep + env.get("PYTHONPATH", "")
            out = subprocess.run([sys.executable, "-c", CHILD, str(n), str(steps), "3"],
                                 capture_output=True, text=True, env=env, check=True)  # fmt: skip
            result = json.loads(out.stdout)
            where[name] = result["file"]
            for key, seconds in result["best"].items():
                row = best.setdefault(name, {})
                row[key] = min(row.get(key, float("inf")), seconds)
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    for name, row in best.items():
        print(f"  {name}: {where[name]}")
        for key, seconds in row.items():
            ratio = best["this"][key] / seconds
            print(f"    {key:<22} {seconds * 1e3:9.2f} ms   this build's time / its: {ratio:.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="a small batch, a few seconds")
    parser.add_argument("--builds", nargs="*", default=[], metavar="NAME=DIR",
                        help="other builds to time against this one (part 2)")  # fmt: skip
    parser.add_argument("--skip-terms", action="store_true", help="part 2 only")
    parser.add_argument("--rounds", type=int, default=None,
                        help="part 2 rounds (default 5, 2 with --quick)")  # fmt: skip
    parser.add_argument("--isa", choices=rm.sweep_isas(), default=None,
                        help="the kernel copy of part 1 (default: the fastest here)")  # fmt: skip
    args = parser.parse_args()
    n, steps = (20_000, 500) if args.quick else (100_000, 2000)
    if not args.skip_terms:
        part1(n, steps, 3 if args.quick else 7, args.isa)
    if args.builds:
        builds = dict(item.split("=", 1) for item in args.builds)
        part2(builds, n, steps, args.rounds or (2 if args.quick else 5))


if __name__ == "__main__":
    main()
