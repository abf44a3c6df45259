"""``rollmotion fit``: damping and restoring identified from a roll-decay CSV."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray

    from .._decay_fit import DecayFit


def add(sub: Any) -> None:
    """The ``fit`` command, added to the subparsers ``sub``."""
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
    p.add_argument("--delimiter", default=",",
                   help="the column separator (default: ','; ';', or '\\t' for a tab, as some "
                   "spreadsheets export)")  # fmt: skip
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
    p.add_argument(
        "--plot",
        type=Path,
        help="write a figure of the fit (PNG, PDF or SVG), its angles in --units",
    )
    p.set_defaults(run=_fit)


def _fit(args: argparse.Namespace) -> int:
    import sys
    import warnings

    # Warnings are kept until the fit is done: a run that fails prints its one error line
    # only; one that succeeds prints each warning once, on one line, after its report.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        fit, t = _identify(args)
        _report(args, fit, len(t))
    # The same warning about the file and about the record it holds is said once.
    said: dict[tuple[type, str], str] = {}
    for w in caught:
        said.setdefault((w.category, str(w.message).split(": ", 1)[-1]), str(w.message))
    for message in said.values():
        print(f"rollmotion: warning: {message}", file=sys.stderr)
    return 0


def _identify(args: argparse.Namespace) -> tuple[DecayFit, NDArray[np.float64]]:
    from .._identify import identify
    from ..io import read_decay

    t, x = read_decay(args.csv, time=args.time, angle=args.angle, units=args.units,
                      delimiter="\t" if args.delimiter == "\\t" else args.delimiter)  # fmt: skip
    fit = identify(
        t, x,
        damping=[term.strip() for term in args.damping.split(",") if term.strip()],
        restoring=[term.strip() for term in args.restoring.split(",") if term.strip()],
        t_start="auto" if args.t_start is None else args.t_start,
        t_end=args.t_end,
    )  # fmt: skip
    return fit, t


def _report(args: argparse.Namespace, fit: DecayFit, samples: int) -> None:
    import math

    a = fit.analysis
    print(f"{args.csv}: {samples} samples; release at t = {fit.t_start:.4f} s, "
          f"x0 = {fit.x0:.6g} rad ({math.degrees(fit.x0):.4g} deg)")  # fmt: skip
    print("\ncoefficients (x'' + D(x') + R(x) = 0, angles in rad):")
    for name in fit.parameter_names:
        value = fit.coefficients.get(name, getattr(fit, name, math.nan))
        error = fit.standard_errors[name]
        flag = "  <- negative damping" if name[0] == "d" and value < 0 else ""
        print(f"  {name:>6} = {value: .6e}  +- {error:.2e}{flag}")
    print(f"  (standard errors: HAC, residuals correlated over "
          f"{fit.residual_correlation_time:.2g} s)")  # fmt: skip
    print("\nperiods (from the peaks):")
    period_error = "n/a" if math.isnan(a.damped_period_error) else f"{a.damped_period_error:.1g}"
    print(f"  damped period  T_d = {a.damped_period:.5f} +- {period_error} s")
    print(f"  natural period T_n = {a.natural_period:.5f} s")
    print(f"  damping ratio  zeta = {a.damping_ratio:.5f} +- {a.damping_ratio_error:.1g} "
          f"(log decrement {a.log_decrement:.5f})")  # fmt: skip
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
        from ..plotting import decay_fit

        decay_fit(fit, args.plot, units=args.units)  # in the record's unit, as it was given
        print(f"wrote {args.plot}")
