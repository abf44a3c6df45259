"""The command line: ``rollmotion <command> ...`` (also ``python -m rollmotion``).

Each command is a function ``_<name>(args) -> int`` with a parser built in ``_add_<name>``;
:func:`main` turns every expected error into one line on stderr and a non-zero exit.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn

from .errors import RollMotionError

__all__ = ["main"]


class _Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line, without the usage block."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


class CommandError(RollMotionError):
    """A command-line error that is not a bad model value (a missing file, a bad TOML key)."""


# -- reproduce ------------------------------------------------------------------------------------
def _add_reproduce(sub: Any) -> None:
    p = sub.add_parser(
        "reproduce",
        help="rebuild the paper's tables (and more) and write them to a folder",
        description="Prints the paper's Tables 1 and 2, rebuilt with rollmotion (with our "
        "exact HPM column), the corrected closed forms of Eqs. (21) and (23) and the HPM error "
        "by order over a whole decay, and writes them as CSV into --out, with the paper's "
        "figures as PNG when matplotlib is installed.",
    )
    p.add_argument("--out", type=Path, default=Path("rollmotion-output"),
                   help="output folder (default: ./rollmotion-output)")  # fmt: skip
    p.set_defaults(run=_reproduce)


def _reproduce(args: argparse.Namespace) -> int:
    from . import paper

    out: Path = args.out
    for name, table in (("table1", paper.table1()), ("table2", paper.table2())):
        print(table.to_text(), end="\n\n")
        table.to_csv(out / f"{name}.csv")
    print(f"wrote {out}/table1.csv, {out}/table2.csv")
    _reproduce_hpm(out)
    return 0


def _reproduce_hpm(out: Path) -> None:
    """The HPM part of ``reproduce``: closed forms, the order table, the figures."""
    from . import paper
    from .errors import MissingDependencyError

    for number, equation in ((1, 21), (2, 23)):
        print(f"Eq. ({equation}) corrected, Example {number}, two-term HPM x0 + x1:")
        print(paper.closed_form(number), end="\n\n")  # type: ignore[arg-type]
    orders = paper.order_error_table()
    print(orders.to_text(), end="\n\n")
    orders.to_csv(out / "hpm_order_errors.csv")
    print(f"wrote {out}/hpm_order_errors.csv")
    try:
        written = paper.figures(out)
    except MissingDependencyError:
        print("figures skipped: matplotlib is not installed (pip install 'rollmotion[plot]')")
    else:
        print(f"wrote {len(written)} figures: {', '.join(p.name for p in written)}")


# -- simulate -------------------------------------------------------------------------------------
_COEFFICIENT_OPTIONS = {
    # option: (TOML table, TOML key, help)
    "d1": ("damping", "linear", "linear damping d1 (1/s)"),
    "d2": ("damping", "quadratic", "quadratic damping d2 of |v|*v"),
    "d3": ("damping", "cubic", "cubic damping d3 of v^3"),
    "s2": ("damping", "square", "the paper's square damping s2 of v^2"),
    "c1": ("restoring", "c1", "linear restoring c1 (1/s^2)"),
    "c3": ("restoring", "c3", "cubic restoring c3"),
    "c5": ("restoring", "c5", "quintic restoring c5"),
    "amplitude": ("forcing", "amplitude", "wave moment amplitude M"),
    "frequency": ("forcing", "frequency", "wave frequency W (rad/s)"),
    "phase": ("forcing", "phase", "wave phase (rad)"),
}
_RUN_OPTIONS = {
    "x0": ("initial", "x0", 0.0, "initial roll angle (rad)"),
    "v0": ("initial", "v0", 0.0, "initial roll velocity (rad/s)"),
    "t_end": ("run", "t_end", None, "end time (s)"),
    "dt": ("run", "dt", None, "RK4 step (s)"),
    "keep_every": ("run", "keep_every", 1, "keep every n-th step"),
    "capsize_angle": ("run", "capsize_angle", None, "stop when |x| exceeds this angle (rad)"),
}


def _add_simulate(sub: Any) -> None:
    p = sub.add_parser(
        "simulate",
        help="integrate one roll trajectory with RK4 and write it as CSV",
        description="Integrates x'' + D(x') + R(x) = F(t) by RK4. Coefficients come from "
        "--config (a TOML file with tables [damping], [restoring], [forcing], [initial], "
        "[run]) and/or options, options winning.",
    )
    _add_model_options(p, "TOML file with the model and the run")
    for name, (_, _, default, text) in _RUN_OPTIONS.items():
        kind = int if name == "keep_every" else float
        shown = f"{text} (default: {default})" if default is not None else text
        p.add_argument(f"--{name.replace('_', '-')}", dest=name, type=kind, help=shown)
    p.add_argument("--out", type=Path, help="CSV file to write (default: standard output)")
    p.set_defaults(run=_simulate)


def _read_toml(path: Path) -> dict[str, Any]:
    import tomllib

    try:
        with path.open("rb") as handle:
            data = tomllib.load(handle)
    except OSError as err:
        raise CommandError(f"--config {path}: {err.strerror}") from None
    except tomllib.TOMLDecodeError as err:
        raise CommandError(f"--config {path}: not valid TOML: {err}") from None
    known = {"damping", "restoring", "forcing", "initial", "run"}
    for table, values in data.items():
        if table not in known or not isinstance(values, dict):
            raise CommandError(f"--config {path}: unknown table [{table}] "
                               f"(expected {', '.join(sorted(known))})")  # fmt: skip
    return data


def _simulate(args: argparse.Namespace) -> int:
    from .simulate import simulate

    config = _read_toml(args.config) if args.config else {}
    run = {}
    for option, (table, key, default, _) in _RUN_OPTIONS.items():
        value = getattr(args, option)
        run[option] = value if value is not None else config.get(table, {}).get(key, default)
    for required in ("t_end", "dt"):
        if run[required] is None:
            raise CommandError(f"--{required.replace('_', '-')} is required (or [run] {required})")
    model = _model_from(args, config)
    x0, v0 = run.pop("x0"), run.pop("v0")
    traj = simulate(model, x0, v0, **run)
    if args.out is None:
        sys.stdout.write(traj.to_csv_text())
    else:
        traj.to_csv(args.out)
        print(f"wrote {args.out}: {len(traj)} points, status {traj.status.value} "
              f"at t = {traj.t_status:g} s", file=sys.stderr)  # fmt: skip
    return 0


# -- sweep and basin ------------------------------------------------------------------------------
def _add_model_options(
    p: Any, config_help: str = "TOML file with [damping], [restoring], [forcing]"
) -> None:
    p.add_argument("--config", type=Path, help=config_help)
    for name, (_, _, text) in _COEFFICIENT_OPTIONS.items():
        p.add_argument(f"--{name}", type=float, help=text)


def _model_from(args: argparse.Namespace, config: dict[str, Any] | None = None) -> Any:
    """The model from the coefficient options, falling back on the TOML file's tables."""
    from .models import RollModel

    if config is None:
        config = _read_toml(args.config) if args.config else {}
    coefficients = {}
    for option, (table, key, _) in _COEFFICIENT_OPTIONS.items():
        value = getattr(args, option)
        value = value if value is not None else config.get(table, {}).get(key)
        if value is not None:
            coefficients[option] = value
    if "c1" not in coefficients:
        raise CommandError("--c1 is required (or [restoring] c1)")
    return RollModel.from_coefficients(**coefficients)


def _add_grid_options(p: Any, default_n: int) -> None:
    p.add_argument("--x-range", nargs=2, type=float, metavar=("LOW", "HIGH"),
                   help="initial angles of the grid (rad; default: +-1.2 x the angle of "
                   "vanishing stability)")  # fmt: skip
    p.add_argument("--v-range", nargs=2, type=float, metavar=("LOW", "HIGH"),
                   help="initial velocities of the grid (rad/s; default: +-1.2 x the well's)")
    p.add_argument("--n", nargs=2, type=int, default=(default_n, default_n), metavar=("NX", "NV"),
                   help=f"grid points along x and v (default: {default_n} {default_n})")
    p.add_argument("--t-end", dest="t_end", type=float, required=True, help="end time (s)")
    p.add_argument("--dt", type=float, required=True, help="RK4 step (s)")
    p.add_argument("--capsize-angle", dest="capsize_angle", type=float,
                   help="capsize when |x| exceeds this (rad; default: angle of vanishing "
                   "stability)")  # fmt: skip


def _grid_ranges(args: argparse.Namespace, model: Any) -> tuple[Any, Any]:
    from .basin import safe_well_extent

    if args.x_range is not None and args.v_range is not None:
        return tuple(args.x_range), tuple(args.v_range)
    try:
        angle, vmax = safe_well_extent(model)
    except ValueError:
        raise CommandError("--x-range and --v-range are required: the model has no angle of "
                           "vanishing stability") from None  # fmt: skip
    vmax = vmax or angle
    x_range = tuple(args.x_range) if args.x_range else (-1.2 * angle, 1.2 * angle)
    v_range = tuple(args.v_range) if args.v_range else (-1.2 * vmax, 1.2 * vmax)
    return x_range, v_range


def _add_sweep(sub: Any) -> None:
    p = sub.add_parser(
        "sweep",
        help="integrate many initial states at once and write per-trajectory summaries",
        description="RK4 from every initial state of a grid (--x-range, --v-range, --n) or of a "
        "CSV file (--initial, columns x0, v0 and optionally coefficients d1, d2, d3, s2, c1, c3, "
        "c5, amplitude varying per trajectory); writes max |x|, status, capsize time and final "
        "state per trajectory as CSV.",
    )
    _add_model_options(p)
    p.add_argument("--initial", type=Path, help="CSV file of initial states (and coefficients)")
    _add_grid_options(p, 101)
    p.add_argument("--store", type=Path, help="folder keeping finished blocks (resumable)")
    p.add_argument("--out", type=Path, help="CSV file to write (default: summary only)")
    p.set_defaults(run=_sweep)


def _read_initial(path: Path) -> dict[str, Any]:
    import numpy as np

    try:
        data = np.genfromtxt(path, delimiter=",", names=True, dtype=np.float64)
    except (OSError, ValueError) as err:
        raise CommandError(f"--initial {path}: {err}") from None
    names: tuple[str, ...] = data.dtype.names or ()
    if "x0" not in names or "v0" not in names:
        raise CommandError(f"--initial {path}: needs columns x0 and v0 (has {', '.join(names)})")
    table: Any = data
    return {name: np.atleast_1d(table[name]) for name in names}


def _sweep(args: argparse.Namespace) -> int:
    import time

    import numpy as np

    from .sweep import sweep

    model = _model_from(args)
    if args.initial is not None:
        columns = _read_initial(args.initial)
        x0, v0 = columns.pop("x0"), columns.pop("v0")
        params = columns or None
    else:
        x_range, v_range = _grid_ranges(args, model)
        (x_low, x_high), (v_low, v_high) = x_range, v_range
        xx, vv = np.meshgrid(np.linspace(x_low, x_high, args.n[0]),
                             np.linspace(v_low, v_high, args.n[1]))  # fmt: skip
        x0, v0, params = xx.ravel(), vv.ravel(), None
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
        from ._files import atomic_write_text

        rows = [("x0", "v0", "status", "max_abs_x", "t_capsize", "x_end", "v_end")]
        rows += zip(x0.tolist(), v0.tolist(), r.status.tolist(), r.max_abs_x.tolist(),
                    r.t_capsize.tolist(), r.x_end.tolist(), r.v_end.tolist())  # fmt: skip
        atomic_write_text(args.out, "\n".join(",".join(map(str, row)) for row in rows) + "\n")
        print(f"wrote {args.out}", file=sys.stderr)
    return 0


def _add_basin(sub: Any) -> None:
    p = sub.add_parser(
        "basin",
        help="compute the safe basin of a (forced) ship on a grid of initial states",
        description="Safe or not for each initial state of an NX x NV grid; prints the safe "
        "share and the integrity (safe share of the unforced safe well) and plots the basin.",
    )
    _add_model_options(p)
    _add_grid_options(p, 201)
    p.add_argument("--plot", type=Path, help="image file of the basin (PNG, PDF or SVG)")
    p.set_defaults(run=_basin)


def _basin(args: argparse.Namespace) -> int:
    from .basin import safe_basin

    model = _model_from(args)
    x_range, v_range = _grid_ranges(args, model)
    basin = safe_basin(model, x_range, v_range, n=tuple(args.n), t_end=args.t_end, dt=args.dt,
                       capsize_angle=args.capsize_angle)  # fmt: skip
    print(f"{basin!r}; integrity {basin.integrity:.4f}")
    if args.plot is not None:
        basin.plot(args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


# -- fit ------------------------------------------------------------------------------------------
def _add_fit(sub: Any) -> None:
    p = sub.add_parser(
        "fit",
        help="identify damping and restoring coefficients from a roll decay CSV",
        description="Reads a roll decay test from a CSV file, analyses its peaks (periods, "
        "damping ratio against amplitude) and fits x'' + D(x') + R(x) = 0 to it by least "
        "squares on the RK4-simulated decay.",
    )
    p.add_argument("csv", type=Path, help="the decay record (CSV with a header row)")
    p.add_argument("--time", default="time", help="time column, in s (default: time)")
    p.add_argument("--angle", default="phi", help="roll angle column (default: phi)")
    p.add_argument("--units", choices=("rad", "deg"), default="rad",
                   help="unit of the angle column (default: rad)")  # fmt: skip
    p.add_argument("--damping", default="linear,quadratic",
                   help="damping terms, comma-separated: linear, quadratic, cubic "
                   "(default: linear,quadratic)")  # fmt: skip
    p.add_argument("--restoring", default="c1,c3",
                   help="restoring terms, comma-separated: c1, c3, c5 "
                   "(default: c1,c3)")  # fmt: skip
    p.add_argument("--t-start", dest="t_start", type=float,
                   help="the release (s); found automatically by default")  # fmt: skip
    p.add_argument("--t-end", dest="t_end", type=float, help="end of the fit window (s)")
    p.add_argument("--plot", type=Path, help="write a figure of the fit (PNG, PDF or SVG)")
    p.set_defaults(run=_fit)


def _fit(args: argparse.Namespace) -> int:
    import math

    from .identify import identify
    from .io import read_decay

    t, x = read_decay(args.csv, time=args.time, angle=args.angle, units=args.units)
    fit = identify(
        t, x,
        damping=[term.strip() for term in args.damping.split(",") if term.strip()],
        restoring=[term.strip() for term in args.restoring.split(",") if term.strip()],
        t_start="auto" if args.t_start is None else args.t_start,
        t_end=args.t_end,
    )  # fmt: skip
    a = fit.analysis
    print(f"{args.csv}: {len(t)} samples; release at t = {fit.t_start:.4f} s, "
          f"x0 = {fit.x0:.6g} rad ({math.degrees(fit.x0):.4g} deg)")  # fmt: skip
    print("\ncoefficients (x'' + D(x') + R(x) = 0, angles in rad):")
    for name in (*fit.fitted_names, "x0", "v0", "offset"):
        value = fit.coefficients.get(name, getattr(fit, name, math.nan))
        error = fit.standard_errors[name]
        print(f"  {name:>6} = {value: .6e}  +- {error:.2e}")
    print("\nperiods (from the peaks):")
    print(f"  damped period  T_d = {a.damped_period:.5f} s")
    print(f"  natural period T_n = {a.natural_period:.5f} s")
    print(f"  damping ratio  zeta = {a.damping_ratio:.5f} (log decrement {a.log_decrement:.5f})")
    print("\nzeta against amplitude:")
    print(f"  {'amplitude (rad)':>16} {'(deg)':>8} {'zeta measured':>14} {'zeta fitted':>12}")
    fitted = fit.damping_ratio_at(a.cycle_amplitudes)
    step = max(1, len(a.cycle_amplitudes) // 12)
    for amplitude, zeta, model in list(zip(a.cycle_amplitudes, a.damping_ratios, fitted))[::step]:
        print(f"  {amplitude:16.5f} {math.degrees(amplitude):8.3f} {zeta:14.5f} {model:12.5f}")
    print(f"\nrms of the residual = {fit.rms:.3e} rad ({100 * fit.relative_rms:.3g} % of the "
          f"release amplitude) over {fit.t[-1] - fit.t[0]:.4g} s")  # fmt: skip
    for note in fit.notes:
        print(f"note: {note}")
    if args.plot is not None:
        from .plotting import decay_fit

        decay_fit(fit, args.plot)
        print(f"wrote {args.plot}")
    return 0


# -- entry point ----------------------------------------------------------------------------------
_COMMANDS: tuple[Callable[[Any], None], ...] = (
    _add_reproduce,
    _add_simulate,
    _add_fit,
    _add_sweep,
    _add_basin,
)


def build_parser() -> argparse.ArgumentParser:
    from ._rollcore import __version__

    parser = _Parser(
        prog="rollmotion",
        description="Nonlinear ship roll motion: RK4, HPM series, sweeps, decay analysis.",
    )
    parser.add_argument("--version", action="version", version=f"rollmotion {__version__}")
    sub = parser.add_subparsers(title="commands", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for add in _COMMANDS:
        add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the command line; returns the exit status (0 on success, 1 on a bad value or a
    failed run, 2 on a usage error, 130 on Ctrl-C)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status: int = args.run(args)
        return status
    except (RollMotionError, ValueError, OSError) as err:
        print(f"rollmotion: error: {err}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("rollmotion: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
