"""``rollmotion chart``: the linear stability chart of parametric roll (Ince–Strutt)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ._common import CommandError, add_model_options, model_from, read_config


def add_grid(p: Any) -> None:
    """The options of the (ratio, amplitude) grid, shared with ``rollmotion parametric``."""
    p.add_argument("--ratio", nargs=3, type=float, metavar=("LOW", "HIGH", "N"),
                   default=(0.5, 3.0, 101.0),
                   help="frequency ratios We/w0 of the grid (default: 0.5 3 101)")  # fmt: skip
    p.add_argument("--amplitude-range", dest="amplitude_range", nargs=3, type=float,
                   metavar=("LOW", "HIGH", "N"), default=(0.0, 1.0, 51.0),
                   help="parametric amplitudes h of the grid (default: 0 1 51)")  # fmt: skip
    p.add_argument("--out", type=Path, help="CSV file, one row per cell")
    p.add_argument("--plot", type=Path, help="image file (PNG, PDF or SVG)")


def grid(args: argparse.Namespace) -> tuple[Any, Any]:
    """The ratio and amplitude arrays of the options."""
    import numpy as np

    from ..parametric._chart import MAX_CELLS

    out = []
    for option, (low, high, n) in (("--ratio", args.ratio),
                                   ("--amplitude-range", args.amplitude_range)):  # fmt: skip
        if n != int(n) or not 1 <= n <= MAX_CELLS:  # before linspace allocates N values
            raise CommandError(
                f"{option} {low:g} {high:g} {n:g}: N must be an integer from 1 to {MAX_CELLS}"
            )
        out.append(np.linspace(low, high, int(n)))
    return out[0], out[1]


def ship(args: argparse.Namespace) -> Any:
    """The model of the options and TOML file; its parametric term, if any (``[parametric]`` or
    ``--parametric-*``), gives R1 and the phase, the grid its amplitude and frequency. The chart
    runs no trajectory: a file with ``[initial]`` or ``[run]`` keys is refused.
    """
    return model_from(args, read_config(args, "chart", {}))


def add(sub: Any) -> None:
    """The ``chart`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "chart",
        help="compute the stability chart of parametric roll (Floquet multipliers)",
        description="The Ince-Strutt chart of x'' + d1*x' + c1*(1 + h*cos(We*t))*x = 0: the "
        "largest |Floquet multiplier| over a grid of frequency ratios We/w0 and amplitudes h, "
        "and the threshold amplitude at each ratio. The model comes from --config (TOML) and/or "
        "options; its linear damping and R'(0) are what count.",
    )
    add_model_options(p)
    add_grid(p)
    p.add_argument("--steps", type=int, help="RK4 steps per period (default: for 1e-9)")
    p.set_defaults(run=_chart)


def _chart(args: argparse.Namespace) -> int:
    from ..parametric import stability_chart

    ratio, amplitude = grid(args)
    chart = stability_chart(ship(args), ratio, amplitude, steps_per_period=args.steps)
    print(repr(chart))
    threshold = chart.threshold
    print("ratio,threshold")
    for r, h in zip(ratio.tolist(), threshold.tolist()):
        print(f"{r!r},{h!r}")
    if args.out is not None:
        chart.to_csv(args.out)
        print(f"wrote {args.out}: {chart.multiplier.size} cells", file=sys.stderr)
    if args.plot is not None:
        chart.plot(args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
