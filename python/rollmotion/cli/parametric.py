"""``rollmotion parametric``: the nonlinear parametric-roll map (steady amplitude, capsizes)."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import add_model_options, model_from, read_config
from .chart import add_grid, grid


def add(sub: Any) -> None:
    """The ``parametric`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "parametric",
        help="map the steady parametric roll amplitude over frequency ratio and amplitude",
        description="One RK4 sweep over a grid of frequency ratios We/w0 and parametric "
        "amplitudes h of the nonlinear model, from one or more small disturbances: the steady "
        "roll amplitude (max |x| after --settle) and capsizes. The model comes from --config "
        "(TOML) and/or options; the file's [initial] x0, v0 and [run] t_end, dt, capsize_angle "
        "are used too, options winning.",
    )
    add_model_options(p)
    add_grid(p)
    p.add_argument("--x0", nargs="+", type=float,
                   help="initial roll angles (rad), one map each (default: 0.01)")  # fmt: skip
    p.add_argument("--v0", type=float, help="initial roll velocity (rad/s; default: 0)")
    p.add_argument("--t-end", dest="t_end", type=float,
                   help="duration (s); required here or as [run] t_end in --config")  # fmt: skip
    p.add_argument("--dt", type=float,
                   help="RK4 step (s); required here or as [run] dt in --config")  # fmt: skip
    p.add_argument("--settle", type=float, help="measure the amplitude from this time on (s)")
    p.add_argument("--capsize-angle", dest="capsize_angle", type=float,
                   help="a run capsizes when |x| exceeds this angle (rad)")  # fmt: skip
    p.add_argument("--no-chart", dest="chart", action="store_false",
                   help="do not draw the linear tongue on the plot")  # fmt: skip
    p.set_defaults(run=_parametric)


def _parametric(args: argparse.Namespace) -> int:
    from ..parametric import parametric_roll

    reads = {name: name for name in ("x0", "v0", "t_end", "dt", "capsize_angle")}
    config = read_config(args, "parametric", reads, ("t_end", "dt"))
    ratio, amplitude = grid(args)
    angles = args.x0 if isinstance(args.x0, list) else [0.01 if args.x0 is None else args.x0]
    # the model's parametric term, if any, gives R1 and the phase; the grid its amplitude and
    # frequency
    result = parametric_roll(model_from(args, config), ratio, amplitude,
                             x0=angles[0] if len(angles) == 1 else angles,
                             v0=0.0 if args.v0 is None else args.v0, t_end=args.t_end,
                             dt=args.dt, settle=args.settle,
                             capsize_angle=args.capsize_angle)  # fmt: skip
    print(repr(result))
    if args.out is not None:
        result.to_csv(args.out)
        print(f"wrote {args.out}", file=sys.stderr)
    if args.plot is not None:
        result.plot(args.plot, chart=args.chart)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
