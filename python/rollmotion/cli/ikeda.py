"""``rollmotion ikeda``: roll damping from hull particulars (the simplified Ikeda method), and
its comparison with a measured roll decay.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from ._common import CommandError

# Option name -> help, by TOML table (see _TABLES); every value is a float.
_SHIP = {
    "lpp": "length between perpendiculars Lpp (m)",
    "beam": "beam B (m)",
    "draft": "draft d (m)",
    "cb": "block coefficient Cb (-); or give --displacement (both: they must agree)",
    "displacement": "displaced volume (m^3), for Cb = V/(Lpp B d)",
    "cmid": "midship-section coefficient Cm (-)",
    "kg": "height of G above the keel (m); OG = d - KG, positive downwards",
    "gm": "metacentric height GM (m), for the damping ratio and the roll model",
    "bilge_keel_length": "length of each bilge keel (m; default: none)",
    "bilge_keel_breadth": "breadth of each bilge keel (m; default: none)",
}
_ROLL = {
    "natural_period": "natural roll period Tn (s)",
    "natural_frequency": "natural roll frequency wn (rad/s); or give --natural-period (both: "
    "they must agree)",
}
_WATER = {
    "rho": "water density (kg/m^3; default 1025, or 1000 with --decay)",
    "nu": "kinematic viscosity (m^2/s; default 1.14e-6)",
    "g": "gravity (m/s^2; default 9.81)",
}
#: Every setting by TOML table (the option names, underscores for dashes).
_TABLES = {
    "ship": tuple(_SHIP),
    "roll": (*_ROLL, "amplitude", "units"),
    "water": tuple(_WATER),
    "model_test": ("scale", "decay", "time", "angle", "units"),
}


def add(sub: Any) -> None:
    """The ``ikeda`` command, added to the subparsers ``sub``."""
    p = sub.add_parser(
        "ikeda",
        help="roll damping from hull particulars (simplified Ikeda method), optionally beside "
        "a measured decay",
        description="Estimates the roll damping of a conventional cargo ship at zero speed "
        "from its main particulars by the simplified Ikeda method (Kawahara, Maekawa and "
        "Ikeda 2009) and prints its components (friction, wave, eddy, bilge keels) against "
        "the roll amplitude, warning for every quantity outside the regression's range. With "
        "--decay, sets it beside a measured free decay (a model test at --scale, particulars "
        "at full scale): damping ratio against amplitude and the decay simulated with the "
        "Ikeda damping. Particulars come from options and/or --config (TOML tables [ship], "
        "[roll], [water], [model_test] with the option names, underscores for dashes; "
        "[model_test] decay relative to the TOML file); options win.",
    )
    p.add_argument("--config", type=Path, help="TOML file with the particulars")
    for name, text in {**_SHIP, **_ROLL, **_WATER}.items():
        p.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float, help=text)
    p.add_argument(
        "--amplitude",
        type=float,
        nargs="+",
        metavar="A",
        help="roll amplitudes (default: 2 4 ... 20 deg; with --decay, the cycles')",
    )
    p.add_argument("--units", choices=("deg", "rad"), help="unit of --amplitude (default: deg)")
    p.add_argument("--decay", type=Path, help="a measured free roll decay (CSV), at model scale")
    p.add_argument("--scale", type=float, help="model scale factor lambda (default: 1)")
    p.add_argument("--time", help="time column of --decay, in s (default: time)")
    p.add_argument("--angle", help="roll angle column of --decay (default: phi)")
    p.add_argument(
        "--decay-units",
        dest="decay_units",
        choices=("rad", "deg"),
        help="unit of the angle column (default: rad)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="fail instead of warning when a quantity is outside the range",
    )
    p.add_argument("--csv", type=Path, help="write the table as CSV")
    p.add_argument("--plot", type=Path, help="write a figure (PNG, PDF or SVG)")
    p.set_defaults(run=_ikeda)


def _ikeda(args: argparse.Namespace) -> int:
    config = _read_config(args.config) if args.config else {}
    values = _values(args, config)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        status = _compare(args, values) if values.get("decay") else _estimate(args, values)
    seen: set[str] = set()
    for warning in caught:
        message = str(warning.message)
        if message not in seen:
            seen.add(message)
            print(f"rollmotion: warning: {message}", file=sys.stderr)
    return status


def _read_config(path: Path) -> dict[str, Any]:
    from ._common import read_toml

    schema = {
        "ship": dict.fromkeys(_SHIP, float),
        "roll": {**dict.fromkeys(_ROLL, float), "amplitude": (float, [float]), "units": str},
        "water": dict.fromkeys(_WATER, float),
        "model_test": {"scale": float, "decay": str, "time": str, "angle": str, "units": str},
    }
    return read_toml(path, schema)


def _values(args: argparse.Namespace, config: dict[str, Any]) -> dict[str, Any]:
    """Every setting, from the options first and the TOML tables second."""
    out: dict[str, Any] = {}
    options = {
        "decay_units": ("model_test", "units"),
        "units": ("roll", "units"),
        "amplitude": ("roll", "amplitude"),
    }
    for table, names in _TABLES.items():
        for name in names:
            if name != "units":
                options.setdefault(name, (table, name))
    for option, (table, key) in options.items():
        value = getattr(args, option, None)
        out[option] = value if value is not None else config.get(table, {}).get(key)
    return out


def _particulars(values: dict[str, Any], with_roll: bool) -> dict[str, Any]:
    ship = {name: values[name] for name in _SHIP if values[name] is not None}
    missing = [f"--{name}" for name in ("lpp", "beam", "draft", "cmid", "kg") if name not in ship]
    if "cb" not in ship and "displacement" not in ship:
        missing.append("--cb (or --displacement)")
    if missing:
        raise CommandError(f"missing particulars: {', '.join(missing)} (or [ship] in --config)")
    volume = ship.pop("displacement", None)
    if volume is not None:
        if not (math.isfinite(volume) and volume > 0):
            raise CommandError(f"--displacement = {volume}: must be finite and > 0 (m^3)")
        cb = float(volume) / (ship["lpp"] * ship["beam"] * ship["draft"])
        if "cb" in ship and not _agree(ship["cb"], cb):
            raise CommandError(
                f"--cb = {ship['cb']} and --displacement = {volume} m^3 disagree: the "
                f"displacement gives Cb = V/(Lpp B d) = {cb:.6g}; give one of them"
            )
        ship.setdefault("cb", cb)
    if with_roll:
        period, frequency = values["natural_period"], values["natural_frequency"]
        if period is None and frequency is None:
            raise CommandError(
                "--natural-period or --natural-frequency is required "
                "(or [roll] of --config, or --decay to measure it)"
            )
        if period is not None:
            if not (math.isfinite(period) and period > 0):
                raise CommandError(f"--natural-period = {period}: must be > 0 (s)")
            if frequency is not None and not _agree(frequency, 2.0 * math.pi / period):
                raise CommandError(
                    f"--natural-period = {period} s and --natural-frequency = {frequency} "
                    f"rad/s disagree: the period gives 2 pi/T = {2.0 * math.pi / period:.6g} "
                    "rad/s; give one of them"
                )
            frequency = 2.0 * math.pi / period if frequency is None else frequency
        ship["natural_frequency"] = frequency
    return ship


def _agree(given: float, implied: float) -> bool:
    """Two ways of giving one quantity agree to 1e-6 relative (decimals printed to 7 digits)."""
    return abs(given - implied) <= 1e-6 * abs(implied)


def _water(values: dict[str, Any], default_rho: float) -> dict[str, float]:
    water = {"rho": default_rho, "nu": 1.14e-6, "g": 9.81}
    water.update({k: float(values[k]) for k in water if values[k] is not None})
    return water


def _amplitudes(values: dict[str, Any]) -> np.ndarray[Any, np.dtype[np.float64]]:
    amplitude = values["amplitude"]
    if amplitude is None:
        return np.asarray(np.radians(np.arange(2.0, 20.5, 2.0)), dtype=np.float64)
    if isinstance(amplitude, (int, float)):
        amplitude = [amplitude]
    array = np.asarray(amplitude, dtype=np.float64)
    units = values["units"] or "deg"
    if units not in ("deg", "rad"):
        raise CommandError(f"units = {units!r}: must be 'deg' or 'rad'")
    bad = [a for a in array.tolist() if not (math.isfinite(a) and a > 0)]
    if bad:  # said in the unit given (it was said in rad of an amplitude given in deg)
        raise CommandError(f"--amplitude {bad[0]:g}: must be finite and > 0 ({units})")
    return np.asarray(np.radians(array), dtype=np.float64) if units == "deg" else array


def _estimate(args: argparse.Namespace, values: dict[str, Any]) -> int:
    from ..ikeda import simplified

    ship = _particulars(values, with_roll=True)
    result = simplified(
        **ship, amplitude=_amplitudes(values), **_water(values, 1025.0), strict=args.strict
    )
    print(result.table().to_text())
    if result.gm is not None and np.unique(result.amplitude).size >= 2:
        from ..models import Damping

        damping = Damping.from_ikeda(result)
        print(
            f"\nroll model (x'' + d1 x' + d2 |x'| x' + ... = 0, (I + A) = rho g V GM / wn^2 = "
            f"{damping.inertia:.6g} kg m^2):"
        )
        print(f"  d1 = {damping.linear:.6e} 1/s   (B1 = {damping.b1:.6e} N m s)")
        print(f"  d2 = {damping.quadratic:.6e} 1/rad (B2 = {damping.b2:.6e} N m s^2)")
        print(f"  fit error of B1 + (8/3pi) w phi_a B2: {100 * damping.fit_error:.3g} %")
    _write(args, result.table(), result.plot)
    return 0


def _compare(args: argparse.Namespace, values: dict[str, Any]) -> int:
    from ..ikeda import compare_decay
    from ..io import read_decay

    ship = _particulars(values, with_roll=False)
    if ship.get("gm") is None:
        raise CommandError("--gm is required with --decay (or [ship] gm)")
    decay = Path(values["decay"])
    if args.decay is None and args.config is not None:  # as gz_table: relative to the TOML file
        decay = args.config.parent / decay
    t, x = read_decay(
        decay,
        time=values["time"] or "time",
        angle=values["angle"] or "phi",
        units=values["decay_units"] or "rad",
    )
    water = _water(values, 1000.0)
    comparison = compare_decay(t, x, particulars=ship, scale=values["scale"] or 1.0, **water)
    a = comparison.analysis
    print(
        f"{values['decay']}: release at t = {a.t_start:.3f} s, x0 = "
        f"{math.degrees(a.x_release):.4g} deg; T_n = {a.natural_period:.5f} s "
        f"({a.n_cycles} cycles); model scale 1:{comparison.scale:g}\n"
    )
    table = comparison.table()
    step = max(1, len(table) // 12)
    rows = {k: v[::step] for k, v in table.columns.items()}
    print(type(table).from_columns(table.title, rows, table.formats, table.notes).to_text())
    ratio = comparison.ratio
    rms = float(np.sqrt(np.mean((comparison.simulated - comparison.measured) ** 2)))
    print(
        f"\nzeta_ikeda / zeta_measured: mean {np.mean(ratio):.3f} (from {np.min(ratio):.3f} "
        f"to {np.max(ratio):.3f}) over {np.degrees(comparison.amplitude.min()):.3g} to "
        f"{np.degrees(comparison.amplitude.max()):.3g} deg"
    )
    print(
        f"simulated decay - measured: rms {math.degrees(rms):.3g} deg, max "
        f"{math.degrees(float(np.max(np.abs(comparison.simulated - comparison.measured)))):.3g}"
        " deg"
    )
    _write(args, table, comparison.plot)
    return 0


def _write(args: argparse.Namespace, table: Any, plot: Any) -> None:
    if args.csv is not None:
        table.to_csv(args.csv)
        print(f"wrote {args.csv}")
    if args.plot is not None:
        plot(args.plot)
        print(f"wrote {args.plot}")
