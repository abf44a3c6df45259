"""``rollmotion sweep``: many initial states at once, per-trajectory summaries as CSV."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from . import _common
from ._common import (
    CommandError,
    add_grid_options,
    add_model_options,
    grid_states,
    model_from,
    read_initial,
)


def add(sub: Any) -> None:
    """The ``sweep`` command, added to the subparsers ``sub``."""
    from .._sweep import SWEEP_PARAMS

    p = sub.add_parser(
        "sweep",
        help="integrate many initial states at once and write per-trajectory summaries",
        description="RK4 from every initial state of a grid (--x-range, --v-range, --n) or of a "
        "CSV file (--initial, columns x0, v0 and optionally coefficients varying per trajectory: "
        f"{', '.join(SWEEP_PARAMS)}); writes per trajectory x0, v0, status (0 completed, 1 "
        "capsized, 2 non-finite, 3 out of the GZ table), max_abs_x (rad), t_capsize (s, nan "
        "where it stayed up), x_end (rad) and v_end (rad/s) as CSV. --config gives the model "
        "and [run] t_end, dt, capsize_angle (options winning); rows with their own c1, c3 or "
        "c5 need --capsize-angle unless their angles of vanishing stability agree.",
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
        angle = _vanishing_angle(model, params)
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


#: Rows of --initial whose own angle of vanishing stability is computed, at most.
_MAX_RESTORING_ROWS = 100_000


def _vanishing_angle(model: Any, params: dict[str, Any] | None) -> float | None:
    """The default capsize angle: the model's angle of vanishing stability, or, where the
    ``--initial`` rows give their own c1, c3 or c5, the one angle they all share.

    Raises
    ------
    CommandError
        The rows' angles differ (or are too many to compute): one angle for all would count a
        ship inside its own range of stability as capsized (c3 = -0.25 of c1 = 1 vanishes at
        2 rad, not at the 1 rad of the options' c3 = -1), or miss one beyond it.
    """
    import numpy as np

    from ..models import Restoring

    varied = [name for name in ("c1", "c3", "c5") if params and name in params]
    if not varied or not isinstance(model.restoring, Restoring):  # a table: the sweep refuses
        return model.angle_of_vanishing_stability or None
    assert params is not None
    base = model.restoring
    columns = [np.broadcast_to(params.get(k, getattr(base, k)), params[varied[0]].shape)
               for k in ("c1", "c3", "c5")]  # fmt: skip
    triples = np.unique(np.stack(columns, axis=1), axis=0)
    if len(triples) > _MAX_RESTORING_ROWS:
        raise CommandError(f"--initial gives {len(triples)} different restoring curves "
                           f"({', '.join(varied)}): give --capsize-angle (rad), the angle "
                           "beyond which a trajectory counts as capsized")  # fmt: skip
    angles = {Restoring(*map(float, t)).angle_of_vanishing_stability or None for t in triples}
    if len(angles) == 1:
        return angles.pop()
    finite = sorted(a for a in angles if a is not None)
    span = f"{finite[0]:.4g} to {finite[-1]:.4g} rad" if finite else "none"
    none = ", some rows none" if None in angles else ""
    raise CommandError(f"--initial varies {', '.join(varied)}: the rows' angles of vanishing "
                       f"stability differ ({span}{none}); give --capsize-angle (rad), the "
                       "angle beyond which a trajectory counts as capsized")  # fmt: skip
