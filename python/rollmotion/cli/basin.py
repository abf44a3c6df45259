"""``rollmotion basin``: the safe basin of a (forced) ship on a grid of initial states."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from . import _common
from ._common import add_grid_options, add_model_options, grid_ranges, model_from


def add(sub: Any) -> None:
    """The ``basin`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "basin",
        help="compute the safe basin of a (forced) ship on a grid of initial states",
        description="Safe or not for each initial state of an NX x NV grid; prints the safe "
        "share and the integrity (safe share of the unforced safe well; n/a for a model without "
        "one, which needs --capsize-angle, --x-range and --v-range) and plots the basin. "
        "--config gives the model and [run] t_end, dt, capsize_angle (options winning).",
    )
    add_model_options(p)
    add_grid_options(p, 201)
    p.add_argument("--plot", type=Path, help="image file of the basin (PNG, PDF or SVG)")
    p.set_defaults(run=_basin)


def _basin(args: argparse.Namespace) -> int:
    from ..basin import safe_basin

    config = _common.read_config(args, "basin", _common.GRID_READS, ("t_end", "dt"))
    model = model_from(args, config)
    x_range, v_range = grid_ranges(args, model)
    basin = safe_basin(model, x_range, v_range, n=tuple(args.n), t_end=args.t_end, dt=args.dt,
                       capsize_angle=args.capsize_angle)  # fmt: skip
    if basin.in_safe_well(0.0, 0.0) is None:  # no angle of vanishing stability: integrity NaN
        integrity = "integrity n/a (no safe well: the model has no angle of vanishing stability)"
    elif math.isnan(basin.integrity):
        integrity = ("integrity n/a (no grid point lies in the safe well: widen --x-range and "
                     "--v-range or raise --n)")  # fmt: skip
    else:
        integrity = f"integrity {basin.integrity:.4f}"
    print(f"{basin!r}; {integrity}")
    if args.plot is not None:
        basin.plot(args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
