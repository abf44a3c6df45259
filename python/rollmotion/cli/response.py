"""``rollmotion response``: the nonlinear frequency response curve of a ship in a regular sea."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ._common import CommandError, add_model_options, model_from, read_config


def add(sub: Any) -> None:
    """The ``response`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "response",
        help="compute the roll response curve against wave frequency (harmonic balance)",
        description="Periodic roll responses to the wave moment M*cos(W*t) over a range of W, "
        "by harmonic balance with continuation through the folds; Floquet stability, jump "
        "frequencies. Prints the folds, writes the curve as CSV and plots it. The model comes "
        "from --config (TOML tables [damping], [restoring], [forcing], [parametric]; "
        "[restoring] gz_table = 'gz.csv' for a GZ-table ship) and/or options.",
    )
    add_model_options(p)
    p.add_argument("--range", dest="range", nargs=2, type=float, required=True,
                   metavar=("LOW", "HIGH"), help="wave frequencies W to cover (rad/s)")  # fmt: skip
    p.add_argument("--harmonics", type=int, default=7, help="highest harmonic H (default: 7)")
    p.add_argument("--start", nargs=3, type=float, metavar=("W", "X0", "V0"),
                   help="follow the curve through the response near this state at wave phase 0 "
                   "(an isola)")  # fmt: skip
    p.add_argument("--out", type=Path, help="CSV file of the curve, one row per point")
    p.add_argument("--plot", type=Path, help="image file of the curve (PNG, PDF or SVG)")
    p.add_argument("--backbone", action="store_true", help="draw the backbone on the plot")
    p.add_argument("--sweep", type=int, metavar="N",
                   help="also sweep N frequencies up and down by RK4 (needs --t-end, --dt, or "
                   "[run] t_end, dt in --config) and draw them on the plot")  # fmt: skip
    p.add_argument("--sweep-out", type=Path, help="CSV file of the RK4 sweep")
    p.add_argument("--t-end", dest="t_end", type=float, help="duration of each RK4 run (s)")
    p.add_argument("--dt", type=float, help="largest RK4 step (s)")
    p.set_defaults(run=_response)


def _response(args: argparse.Namespace) -> int:
    import numpy as np

    from ..response import frequency_response, response_sweep

    lo, hi = args.range
    config = read_config(args, "response", {"t_end": "t_end", "dt": "dt"})
    forcing = config.get("forcing", {})
    has_amplitude = args.amplitude is not None or "amplitude" in forcing
    if has_amplitude and args.frequency is None and "frequency" not in forcing:
        # the wave frequency is what the curve sweeps: a model needs one, any will do
        args.frequency = lo
    model = model_from(args, config)
    if args.sweep is not None:  # said before the curve is computed, not after
        if args.t_end is None or args.dt is None:
            raise CommandError("--sweep needs --t-end and --dt (or [run] t_end, dt in --config)")
        if args.sweep < 2:
            raise CommandError(f"--sweep {args.sweep}: needs at least 2 frequencies")
    start = tuple(args.start) if args.start is not None else None
    curve = frequency_response(model, (lo, hi), harmonics=args.harmonics, start=start)
    print(repr(curve))
    for fold in curve.folds:
        print(f"fold at W = {fold.frequency:.6g} rad/s, amplitude {fold.amplitude:.6g} rad: "
              f"{fold.kind} (reached sweeping {fold.sweep})")  # fmt: skip
    sweep = None
    if args.sweep is not None:
        sweep = response_sweep(model, np.linspace(lo, hi, args.sweep), t_end=args.t_end,
                               dt=args.dt)  # fmt: skip
        print(repr(sweep))
        if args.sweep_out is not None:
            sweep.to_csv(args.sweep_out)
            print(f"wrote {args.sweep_out}", file=sys.stderr)
    if args.out is not None:
        curve.to_csv(args.out)
        print(f"wrote {args.out}: {len(curve)} points", file=sys.stderr)
    if args.plot is not None:
        curve.plot(args.plot, backbone=args.backbone, sweep=sweep)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
