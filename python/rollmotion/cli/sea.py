"""``rollmotion sea``: a ship in irregular seas (beam seas, or a heading and a speed), by
Monte-Carlo over realisations.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path
from typing import Any

from ._common import CommandError, add_model_options, model_from, read_config
from ._model import csv_rows


def add(sub: Any) -> None:
    """The ``sea`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "sea",
        help="roll in irregular seas: capsize probability, exceedance, roll statistics",
        description="Integrates the ship (--config TOML with [damping], [restoring], and/or "
        "coefficient options) in a JONSWAP or Pierson-Moskowitz sea (DNV-RP-C205) or a "
        "spectrum from a CSV file, one realisation per trajectory (rm.sweep with "
        "sea=rm.waves.Seaway) in beam seas or, with --heading and --speed, in the sea met under "
        "way (rm.waves.oblique_sea; short-crested with --spreading, rm.waves.short_crested_sea), "
        "and prints the capsize probability and rate with their 95 % "
        "intervals, the significant roll amplitude and the spectral (linear and equivalent "
        "linear) estimates. Angles in rad, times in s. The file's [initial] x0, v0 and [run] "
        "t_end (the exposure), dt, capsize_angle are used too, options winning.",
    )
    add_model_options(p, "TOML file with [damping] and [restoring] (no [forcing]: the sea is)")
    sea = p.add_argument_group("the sea")
    sea.add_argument("--spectrum", choices=("jonswap", "pm"),
                     help="wave spectrum of --hs and --tp (default: jonswap)")  # fmt: skip
    sea.add_argument("--hs", type=float, help="significant wave height Hs (m)")
    sea.add_argument("--tp", type=float, help="peak period Tp (s)")
    sea.add_argument("--gamma", type=_gamma, metavar="GAMMA|dnv",
                     help="JONSWAP peak factor, or dnv for DNV-RP-C205's γ of Hs and Tp "
                     "(default 3.3; not with pm)")  # fmt: skip
    sea.add_argument("--spectrum-file", type=Path,
                     help="CSV file, columns frequency,density (a header row and # comment "
                     "lines optional), instead of --hs/--tp")  # fmt: skip
    sea.add_argument("--units", choices=("rad/s", "Hz"),
                     help="of --spectrum-file: rad/s and m^2 s/rad (default), or Hz and "
                     "m^2/Hz")  # fmt: skip
    sea.add_argument("--effective-slope", type=float, default=1.0,
                     help="effective wave-slope coefficient r (default 1)")  # fmt: skip
    sea.add_argument("--heading", type=float, default=90.0,
                     help="heading of the waves relative to the ship (deg): 180 head, 90 beam "
                     "(default), 0 following seas; the slope across the ship is "
                     "k·ζ·|sin β|")  # fmt: skip
    sea.add_argument("--speed", type=float, default=0.0,
                     help="forward speed (m/s; default 0): the sea is met at the frequency of "
                     "encounter")  # fmt: skip
    sea.add_argument("--spreading", type=float,
                     help="short-crested sea: n of DNV-RP-C205's cos^n spreading about the "
                     "heading (2 to 4 wind sea, 6+ swell; default: long-crested)")  # fmt: skip
    run = p.add_argument_group("the run")
    run.add_argument("--exposure", type=float,
                     help="exposure per realisation (s); required here or as [run] t_end in "
                     "--config")  # fmt: skip
    run.add_argument("--dt", type=float,
                     help="RK4 step (s); required here or as [run] dt in --config")  # fmt: skip
    run.add_argument("--realisations", type=int, required=True, help="number of realisations")
    run.add_argument("--seed", type=int, default=1, help="seed of the seaway (default 1)")
    run.add_argument("--components", type=int, help="harmonics per realisation (default 100)")
    run.add_argument("--rayleigh", action="store_true", help="Rayleigh amplitudes")
    run.add_argument("--capsize-angle", type=float,
                     help="capsize when |x| exceeds this (rad; default: [run] capsize_angle "
                     "of --config, else the angle of vanishing stability)")  # fmt: skip
    run.add_argument(
        "--warmup",
        type=float,
        default=0.0,
        help="seconds left out of the roll rms and capsize rate (default 0)",
    )
    run.add_argument("--x0", type=float, help="initial roll angle (rad; default: 0)")
    run.add_argument("--v0", type=float, help="initial roll velocity (rad/s; default: 0)")
    run.add_argument("--store", type=Path, help="folder keeping finished blocks (resumable)")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    out = p.add_argument_group("output")
    out.add_argument("--out", type=Path, help="CSV file of every realisation's summary")
    out.add_argument("--plot", type=Path, help="PNG of the exceedance of the largest roll")
    p.set_defaults(run=_sea)


def _spectrum(args: argparse.Namespace) -> Any:
    from .. import waves

    if args.spectrum_file is not None:
        if args.hs is not None or args.tp is not None:
            raise CommandError("--spectrum-file replaces --hs and --tp: give one or the other")
        for option, value in (("--spectrum", args.spectrum), ("--gamma", args.gamma)):
            if value is not None:
                raise CommandError(f"{option} {value}: not used with --spectrum-file (the file "
                                   "is the spectrum)")  # fmt: skip
        frequency, density = _read_spectrum(args.spectrum_file)
        return waves.Spectrum.from_arrays(frequency, density, units=args.units or "rad/s")
    if args.units is not None:
        raise CommandError(f"--units {args.units}: of --spectrum-file only (--hs in m, --tp in s)")
    if args.hs is None or args.tp is None:
        raise CommandError("--hs and --tp are required (or --spectrum-file)")
    if args.spectrum == "pm":
        if args.gamma is not None:
            raise CommandError(f"--gamma {args.gamma}: JONSWAP's peak factor, not used with "
                               "--spectrum pm (a JONSWAP of γ = 1 is the PM)")  # fmt: skip
        return waves.pierson_moskowitz(args.hs, args.tp)
    return waves.jonswap(args.hs, args.tp, 3.3 if args.gamma is None else args.gamma)


def _gamma(text: str) -> float | str:
    """--gamma: a number, or "dnv" (the rule of rm.waves.dnv_gamma)."""
    if text.strip().lower() == "dnv":
        return "dnv"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: a number, or dnv") from None


def _numbers(row: list[str]) -> bool:
    """Whether every cell of a CSV row is a number (a data row, not a header)."""
    try:
        [float(cell) for cell in row]
    except ValueError:
        return False
    return True


def _read_spectrum(path: Path) -> tuple[list[float], list[float]]:
    """The (frequency, density) rows of ``path``: two columns, after an optional header row
    (the first row that is not numbers), blank and ``#`` comment lines skipped.
    """
    where = f"--spectrum-file {path}"
    rows = csv_rows(path, where)
    if rows and not _numbers(rows[0][1]):
        rows = rows[1:]  # the header (frequency,density); a file of numbers has none
    frequency: list[float] = []
    density: list[float] = []
    for line, row in rows:
        cells = [cell.strip() for cell in row]
        while cells and not cells[-1]:  # a trailing comma
            cells.pop()
        if len(cells) != 2:
            raise CommandError(f"{where}: line {line} has {len(cells)} columns: needs two, "
                               "frequency,density")  # fmt: skip
        try:
            w, s = float(cells[0]), float(cells[1])
        except ValueError:
            raise CommandError(f"{where}: line {line}, {','.join(cells)!r}: not numbers"
                               ) from None  # fmt: skip
        frequency.append(w)
        density.append(s)
    if not frequency:
        raise CommandError(f"{where}: no rows of numbers (frequency,density)")
    return frequency, density


def _spectral_estimates(model: Any, excitation: Any) -> list[str]:
    from .. import waves
    from ..errors import ConvergenceError, InvalidArgumentError

    lines = []
    try:
        lr = waves.linear_response(model, excitation)
        lines.append(f"linear response (d1, c1): roll rms {lr.roll_rms:.4g} rad, "
                     f"velocity rms {lr.velocity_rms:.4g} rad/s")  # fmt: skip
    except InvalidArgumentError as err:
        lines.append(f"linear response: not available ({err})")
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            el = waves.equivalent_linearisation(model, excitation)
        note = "".join(f"; {w.message}" for w in caught)
        lines.append(
            f"equivalent linearisation: roll rms {el.roll_rms:.4g} rad "
            f"(d_eq {el.damping:.4g} 1/s, k_eq {el.stiffness:.4g} 1/s^2){note}"
        )
    except (ConvergenceError, InvalidArgumentError) as err:
        reason = str(err).removeprefix("equivalent linearisation: ")
        lines.append(f"equivalent linearisation: not available ({reason})")
    return lines


def _sea(args: argparse.Namespace) -> int:
    from .. import waves
    from .._sweep import sweep

    reads = {"x0": "x0", "v0": "v0", "t_end": "exposure", "dt": "dt",
             "capsize_angle": "capsize_angle"}  # fmt: skip
    config = read_config(args, "sea", reads, ("t_end", "dt"))
    args.x0 = 0.0 if args.x0 is None else args.x0
    args.v0 = 0.0 if args.v0 is None else args.v0
    model = model_from(args, config)
    if model.forcing is not None:
        raise CommandError("the sea is the wave moment: remove [forcing] and --amplitude, "
                           "--frequency, --phase")  # fmt: skip
    if args.realisations < 1:
        raise CommandError(f"--realisations {args.realisations}: must be >= 1")
    spectrum = _spectrum(args)
    if args.spreading is not None:
        excitation = waves.short_crested_sea(spectrum, model, heading=args.heading,
                                             speed=args.speed, spreading=args.spreading,
                                             effective_slope=args.effective_slope)  # fmt: skip
    elif args.heading == 90.0 and args.speed == 0.0:
        excitation = waves.beam_sea(spectrum, model, effective_slope=args.effective_slope)
    else:
        excitation = waves.oblique_sea(spectrum, model, heading=args.heading, speed=args.speed,
                                       effective_slope=args.effective_slope)  # fmt: skip
    seaway = waves.Seaway(excitation, seed=args.seed, components=args.components,
                          amplitudes="rayleigh" if args.rayleigh else "equal",
                          warmup=args.warmup)  # fmt: skip
    angle = args.capsize_angle
    if angle is None:
        angle = model.angle_of_vanishing_stability or None
    if angle is None:
        raise CommandError("--capsize-angle is required: the model has no angle of vanishing "
                           "stability")  # fmt: skip
    import numpy as np

    x0 = np.full(args.realisations, args.x0)
    progress = False if args.no_progress else None
    r = sweep(model, x0, args.v0, t_end=args.exposure, dt=args.dt, capsize_angle=angle,
              sea=seaway, store=args.store, progress=progress)  # fmt: skip
    _report(args, spectrum, excitation, model, r)
    if args.out is not None:
        _write_csv(args.out, r)
    if args.plot is not None:
        thresholds = np.linspace(0.0, angle, 41)[1:]
        waves.exceedance(r, thresholds).plot(args.plot)
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0


def _report(args: argparse.Namespace, spectrum: Any, excitation: Any, model: Any, r: Any) -> None:
    from .. import waves

    hours = args.exposure / 3600.0
    peak_factor = spectrum.parameters.get("gamma")
    gamma = "" if peak_factor is None else f", JONSWAP gamma {peak_factor:.4g}"
    lines = [
        f"sea: Hs {spectrum.hs:.4g} m, Tp {spectrum.tp:.4g} s, Tz {spectrum.tz:.4g} s{gamma}; "
        f"roll moment std {math.sqrt(excitation.variance):.4g} rad/s^2",
        *_encounter(args, excitation),
        *_spectral_estimates(model, excitation),
        f"{len(r)} realisations of {args.exposure:g} s ({hours:.3g} h), "
        f"{int(r.capsized.sum())} capsized",
        f"capsize probability within the exposure: {waves.capsize_probability(r)}",
    ]
    if args.warmup < args.exposure:
        lines.append(f"capsize rate per hour: {waves.capsize_rate(r, warmup=args.warmup)}")
    if int((r.status == 0).sum()) >= 2:
        lines.append(f"significant roll amplitude: {waves.significant_roll_amplitude(r)} rad")
    print("\n".join(lines))


def _encounter(args: argparse.Namespace, excitation: Any) -> list[str]:
    spread = "" if args.spreading is None else f", short-crested (cos^{args.spreading:g})"
    if args.heading == 90.0 and args.speed == 0.0 and not spread:
        return []
    return [
        f"heading {args.heading:g} deg, speed {args.speed:g} m/s{spread}: the roll moment is met "
        f"at the frequency of encounter (its density is largest at "
        f"{excitation.peak_frequency:.4g} rad/s)"
    ]


def _write_csv(path: Path, r: Any) -> None:
    from .._files import atomic_write_text

    names = ("status", "max_abs_x", "t_capsize", "roll_rms", "velocity_rms", "x_end", "v_end")
    columns = [getattr(r, name).tolist() for name in names]
    rows = ["index," + ",".join(names)]
    rows += [f"{j}," + ",".join(map(repr, row)) for j, row in enumerate(zip(*columns))]
    atomic_write_text(path, "\n".join(rows) + "\n")
    print(f"wrote {path}: {len(r)} realisations", file=sys.stderr)
