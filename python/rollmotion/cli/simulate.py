"""``rollmotion simulate``: one RK4 trajectory as CSV."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ._common import RUN_OPTIONS, add_model_options, model_from, read_config


def add(sub: Any) -> None:
    """The ``simulate`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "simulate",
        help="integrate one roll trajectory with RK4 and write it as CSV",
        description="Integrates x'' + D(x') + R(x, t) = F(t) by RK4. Coefficients come from "
        "--config (a TOML file with tables [damping], [restoring] (c1, c3, c5 or gz_table = "
        '"gz.csv"), [forcing] or [[forcing]], [parametric], [initial], '
        "[run]) and/or options, options winning.",
    )
    add_model_options(p, "TOML file with the model and the run")
    for name, (_, _, default, text) in RUN_OPTIONS.items():
        kind = int if name == "keep_every" else float
        shown = f"{text} (default: {default})" if default is not None else text
        p.add_argument(f"--{name.replace('_', '-')}", dest=name, type=kind, help=shown)
    p.add_argument("--out", type=Path, help="CSV file to write (default: standard output)")
    p.add_argument("--status", action="store_true",
                   help="also write the units and how the run ended (status, t_status in s) "
                   "in '#' lines after the header, as Trajectory.to_csv(status=True) (read with "
                   "pandas.read_csv(path, comment='#'))")  # fmt: skip
    p.set_defaults(run=_simulate)


def _simulate(args: argparse.Namespace) -> int:
    from ..simulate import _STOPPED_WHY, Status, simulate

    config = read_config(args, "simulate", {name: name for name in RUN_OPTIONS}, ("t_end", "dt"))
    run: dict[str, Any] = {name: default if getattr(args, name) is None else getattr(args, name)
           for name, (_, _, default, _) in RUN_OPTIONS.items()}  # fmt: skip
    model = model_from(args, config)
    x0, v0 = run.pop("x0"), run.pop("v0")
    traj = simulate(model, x0, v0, **run)
    # the reasons of Trajectory's status line, with the options a command line sets
    why = {**_STOPPED_WHY, "non_finite": " (the state overflowed; check --dt and the model)"}
    vanishing = model.angle_of_vanishing_stability
    if traj.status is Status.NON_FINITE and vanishing and _largest(traj.x) > vanishing:
        # a ship that heeled past its angle of vanishing stability capsized: the step is not
        # to blame, and sweep and basin would have said "capsized" at that angle
        why["non_finite"] = (f" (the state overflowed after |x| passed the angle of vanishing "
                             f"stability, {vanishing:.4g} rad: the ship capsized; "
                             "--capsize-angle stops the run there)")  # fmt: skip
    status = (f"{len(traj)} points, status {traj.status.value} at t = {traj.t_status:g} s"
              f"{why.get(traj.status.value, '')}")  # fmt: skip
    if args.out is None:
        sys.stdout.write(traj.to_csv_text(status=args.status))
        if traj.status is not Status.COMPLETED:  # said on stderr too, with or without --status
            print(f"rollmotion simulate: {status}", file=sys.stderr)
    else:
        traj.to_csv(args.out, status=args.status)
        print(f"wrote {args.out}: {status}", file=sys.stderr)
    return 0


def _largest(x: Any) -> float:
    """The largest finite |x| of a trajectory (0 when none is finite)."""
    import numpy as np

    finite = np.abs(x[np.isfinite(x)])
    return float(finite.max()) if finite.size else 0.0
