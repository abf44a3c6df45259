"""Import cost of rollmotion against numpy's: ``python benchmarks/bench_import.py [--runs N]``.

Each import runs in a fresh interpreter; the cost is the best wall time over N runs minus that
of an interpreter that imports nothing, so the ratio compares what each import adds.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time


def best_time(code: str, runs: int) -> float:
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        best = min(best, time.perf_counter() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--quick", action="store_true", help="10 runs")
    args = parser.parse_args()
    runs = 10 if args.quick else args.runs
    empty = best_time("pass", runs)
    numpy = best_time("import numpy", runs) - empty
    rollmotion = best_time("import rollmotion", runs) - empty
    print(f"interpreter start  {empty * 1e3:7.1f} ms")
    print(f"import numpy       {numpy * 1e3:7.1f} ms")
    print(f"import rollmotion  {rollmotion * 1e3:7.1f} ms (numpy included)")
    print(f"ratio rollmotion / numpy = {rollmotion / numpy:.3f} (aim: <= 1.3)")


if __name__ == "__main__":
    main()
