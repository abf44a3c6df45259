"""``rollmotion sweep``: many initial states at once, per-trajectory summaries as CSV."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from . import _common
from ._common import add_grid_options, add_model_options, grid_states, model_from, read_initial


def add(sub: Any) -> None:
    """The ``sweep`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "sweep",
        help="integrate many initial states at once and write per-trajectory summaries",
        description="RK4 from every initial state of a grid (--x-range, --v-range, --n) or of a "
        "CSV file (--initial, columns x0, v0 and optionally coefficients d1, d2, d3, s2, c1, c3, "
        "c5, amplitude varying per trajectory); writes max |x|, status, capsize time and final "
        "state per trajectory as CSV. --config gives the model and [run] t_end, dt, "
        "capsize_angle (options winning).",
    )
    add_model_options(p)
    p.add_argument("--initial", type=Path, help="CSV file of initial states (and coefficients)")
    add_grid_options(p, 101)
    p.add_argument("--store", type=Path, help="folder keeping finished blocks (resumable)")
    p.add_argument("--out", type=Path, help="CSV file to write (default: summary only)")
    p.set_defaults(run=_sweep)


def _sweep(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from .._sweep import SWEEP_PARAMS, sweep

    config = _common.read_config(args, "sweep", _common.GRID_READS, ("t_end", "dt"))
    model = model_from(args, config)
    if args.initial is not None:
        columns = read_initial(args.initial, SWEEP_PARAMS)
        x0, v0 = columns.pop("x0"), columns.pop("v0")
        params = columns or None
    else:
        x0, v0 = grid_states(args, model)
        params = None
    angle = args.capsize_angle
    if angle is None:
        angle = model.angle_of_vanishing_stability or None
    start = time.perf_counter()
    r = sweep(model, x0, v0, t_end=args.t_end, dt=args.dt, capsize_angle=angle, params=params,
              store=args.store)  # fmt: skip
    seconds = time.perf_counter() - start
    steps = len(r) * max(1.0, np.ceil(args.t_end / args.dt))
    print(f"{len(r)} trajectories, {int(r.capsized.sum())} capsized "
          f"({r.capsize_fraction:.1%}), {int(r.non_finite.sum())} non-finite; "
          f"{seconds:.2f} s, {steps / max(seconds, 1e-9) / 1e9:.2f}e9 trajectory-steps/s "
          f"({r.isa})", file=sys.stderr)  # fmt: skip
    if args.out is not None:
        from .._files import atomic_write_text

        rows = [("x0", "v0", "status", "max_abs_x", "t_capsize", "x_end", "v_end")]
        rows += zip(x0.tolist(), v0.tolist(), r.status.tolist(), r.max_abs_x.tolist(),
                    r.t_capsize.tolist(), r.x_end.tolist(), r.v_end.tolist())  # fmt: skip
        atomic_write_text(args.out, "\n".join(",".join(map(str, row)) for row in rows) + "\n")
        print(f"wrote {args.out}", file=sys.stderr)
    return 0
