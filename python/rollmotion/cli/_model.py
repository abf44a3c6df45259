"""The model of a command: coefficient options over the TOML file's tables.

The tables (every key optional unless said)::

    [damping]     linear, quadratic, cubic, square
    [restoring]   c1, c3, c5                           a polynomial (c1 required), or
                  gz_table = "gz.csv"                  a GZ table (path relative to the TOML file)
                  angle_column = "angle", gz_column = "gz", units = "rad" | "deg",
                  natural_frequency (rad/s) or natural_period (s), gm (m)
    [forcing]     amplitude, frequency, phase          one wave component, or
    [[forcing]]   amplitude, frequency, phase          one table per component (N >= 1)
    [parametric]  amplitude, frequency, phase          R = R0·(1 + a·cos(We·t + pe))

Options (``--c1``, ``--amplitude``, ``--parametric-amplitude``, ...) win over the file; they
describe the polynomial and one-component case, so they cannot be mixed with ``gz_table`` or
``[[forcing]]`` (a clear error says so).
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path
from typing import Any

from ..errors import InvalidArgumentError, RollMotionError

COEFFICIENT_OPTIONS = {
    # option: (TOML table, TOML key, help)
    "d1": ("damping", "linear", "linear damping d1 (1/s)"),
    "d2": ("damping", "quadratic", "quadratic damping d2 of |v|*v (1/rad)"),
    "d3": ("damping", "cubic", "cubic damping d3 of v^3 (s/rad^2)"),
    "s2": ("damping", "square", "the paper's square damping s2 of v^2 (1/rad)"),
    "c1": ("restoring", "c1", "linear restoring c1 (1/s^2)"),
    "c3": ("restoring", "c3", "cubic restoring c3 (1/(s^2 rad^2))"),
    "c5": ("restoring", "c5", "quintic restoring c5 (1/(s^2 rad^4))"),
    "amplitude": ("forcing", "amplitude", "wave moment amplitude M per unit inertia (rad/s^2)"),
    "frequency": ("forcing", "frequency", "wave frequency W (rad/s)"),
    "phase": ("forcing", "phase", "wave phase (rad)"),
    "parametric_amplitude": ("parametric", "amplitude",
                             "parametric amplitude a (dimensionless): "
                             "R = R0*(1 + a*cos(We*t + pe))"),
    "parametric_frequency": ("parametric", "frequency", "parametric (encounter) frequency We "
                             "(rad/s)"),
    "parametric_phase": ("parametric", "phase", "parametric phase pe (rad)"),
}  # fmt: skip

_COMPONENT = {"amplitude": float, "frequency": float, "phase": float}
#: The model's TOML tables (see :data:`rollmotion.cli._common.TOML_SCHEMA`).
MODEL_SCHEMA: dict[str, Any] = {
    "damping": {"linear": float, "quadratic": float, "cubic": float, "square": float},
    "restoring": {"c1": float, "c3": float, "c5": float, "gz_table": str, "angle_column": str,
                  "gz_column": str, "units": str, "natural_frequency": float,
                  "natural_period": float, "gm": float},
    "forcing": (_COMPONENT, [_COMPONENT]),  # [forcing] or [[forcing]]
    "parametric": {"amplitude": float, "frequency": float, "phase": float},
}  # fmt: skip
_GZ_KEYS = ("angle_column", "gz_column", "units", "natural_frequency", "natural_period", "gm")


class CommandError(RollMotionError):
    """A command-line error that is not a bad model value (a missing file, a bad TOML key)."""


def add_model_options(
    p: Any, config_help: str = "TOML file with [damping], [restoring], [forcing], [parametric]"
) -> None:
    """``--config`` and one option per flat coefficient, on the parser ``p``."""
    p.add_argument("--config", type=Path, help=config_help)
    for name, (_, _, text) in COEFFICIENT_OPTIONS.items():
        p.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float, help=text)


def model_from(args: argparse.Namespace, config: dict[str, Any]) -> Any:
    """The model of the options over the (checked) TOML tables ``config``."""
    import dataclasses

    from ..models import RollModel

    coefficients = {}
    for option, (table, key, _) in COEFFICIENT_OPTIONS.items():
        value = getattr(args, option, None)
        section = config.get(table, {})
        if value is None and isinstance(section, dict):
            value = section.get(key)
        if value is not None:
            coefficients[option] = value
    restoring = _gz_restoring(args, config.get("restoring", {}), coefficients)
    forcing = _components(config.get("forcing"), coefficients)
    if restoring is None and "c1" not in coefficients:
        raise CommandError("--c1 is required (or [restoring] c1, or [restoring] gz_table)")
    model = RollModel.from_coefficients(**{"c1": 1.0, **coefficients})  # c1 replaced by a table
    if restoring is not None:
        model = dataclasses.replace(model, restoring=restoring)
    if forcing is not None:
        model = dataclasses.replace(model, forcing=forcing)
    return model


def _components(forcing: Any, coefficients: dict[str, Any]) -> Any:
    """The ``[[forcing]]`` components as a Harmonics (None for a ``[forcing]`` table)."""
    if not isinstance(forcing, list):
        return None
    from ..models import Harmonics

    given = [f"--{k}" for k in ("amplitude", "frequency", "phase") if k in coefficients]
    if given:
        raise CommandError(f"{given[0]}: [[forcing]] gives {len(forcing)} components; change them "
                         "in the file (the options describe a single [forcing])")  # fmt: skip
    missing = [i for i, c in enumerate(forcing) if not {"amplitude", "frequency"} <= set(c)]
    if not forcing or missing:
        where = f"forcing[{missing[0]}]" if missing else "forcing"
        raise CommandError(f"[{where}]: every [[forcing]] component needs amplitude and frequency")
    return Harmonics(tuple(c["amplitude"] for c in forcing),
                     tuple(c["frequency"] for c in forcing),
                     tuple(c.get("phase", 0.0) for c in forcing))  # fmt: skip


def _gz_restoring(args: argparse.Namespace, table: dict[str, Any], coefficients: dict[str, Any]
                  ) -> Any:  # fmt: skip
    """The GZ restoring of ``[restoring] gz_table`` (None without one)."""
    if "gz_table" not in table:
        stray = [key for key in _GZ_KEYS if key in table]
        if stray:
            raise CommandError(f'[restoring] {stray[0]}: only with gz_table = "file.csv"')
        return None
    both = [f"c{k}" for k in (1, 3, 5) if f"c{k}" in coefficients]
    if both:
        raise CommandError(f"[restoring] gz_table and {both[0]}: give a GZ table or polynomial "
                         "coefficients, not both")  # fmt: skip
    from ..models import Restoring

    if not table["gz_table"].strip():
        raise CommandError("[restoring] gz_table = '': must name a CSV file (relative to the "
                           "TOML file)")  # fmt: skip
    base = Path(args.config).parent if getattr(args, "config", None) else Path()
    path = base / table["gz_table"]
    columns = (table.get("angle_column", "angle"), table.get("gz_column", "gz"))
    if "natural_frequency" in table and "natural_period" in table:
        raise CommandError(f"[restoring] natural_frequency = {table['natural_frequency']!r} and "
                           f"natural_period = {table['natural_period']!r}: give one of them "
                           "(rad/s, or s), not both")  # fmt: skip
    angle, gz = _read_columns(path, columns)
    try:
        return Restoring.from_gz(angle, gz, natural_frequency=table.get("natural_frequency"),
                                 natural_period=table.get("natural_period"), gm=table.get("gm"),
                                 units=table.get("units", "rad"))  # fmt: skip
    except InvalidArgumentError as err:  # said of the file's [restoring] keys or its table
        raise CommandError(f"[restoring] gz_table = {str(path)!r}: {err}") from None


def csv_rows(path: Path, where: str) -> list[tuple[int, list[str]]]:
    """The rows of the CSV file at ``path`` with their line numbers in it, without blank rows
    and ``#`` comment lines (as rollmotion's own CSV files carry their units and notes); a
    byte-order mark is dropped. A file that cannot be read is a CommandError starting with
    ``where`` (the option or setting that named it).
    """

    def kept(row: list[str]) -> bool:
        return any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")

    try:
        with path.open(newline="", encoding="utf-8-sig") as handle:
            reader = csv.reader(handle)
            return [(reader.line_num, row) for row in reader if kept(row)]
    except (OSError, UnicodeDecodeError, csv.Error) as err:
        reason = getattr(err, "strerror", None) or err
        raise CommandError(f"{where}: cannot be read ({reason})") from None


def _read_columns(path: Path, names: tuple[str, str]) -> tuple[list[float], list[float]]:
    """Two named columns of numbers from the CSV file at ``path`` (a header row first)."""
    where = f"[restoring] gz_table = {str(path)!r}"
    rows = csv_rows(path, where)
    header = [cell.strip() for cell in rows[0][1]] if rows else []
    absent = [name for name in names if name not in header]
    if absent:
        found = ", ".join(header) or "none"
        raise CommandError(f"{where}: no column {absent[0]!r} (columns: {found}; set "
                           "angle_column / gz_column)")  # fmt: skip
    twice = [name for name in names if header.count(name) > 1]
    if twice:  # which of the two was meant is not ours to guess
        raise CommandError(f"{where}: column {twice[0]!r} appears {header.count(twice[0])} "
                           f"times in the header ({', '.join(header)})")  # fmt: skip
    columns: tuple[list[float], list[float]] = ([], [])
    for line, row in rows[1:]:
        if len(row) > len(header):  # a cell with no column: a row shifted, or a stray comma
            raise CommandError(f"{where}: line {line}: {len(row)} cells, the header has "
                               f"{len(header)}")  # fmt: skip
        for index, name in enumerate(names):
            cell = row[header.index(name)].strip() if header.index(name) < len(row) else ""
            try:
                value = float(cell)
            except ValueError:
                raise CommandError(f"{where}: line {line}, {name} = {cell!r}: not a number"
                                 ) from None  # fmt: skip
            if not math.isfinite(value):
                raise CommandError(f"{where}: line {line}, {name} = {cell!r}: must be finite")
            columns[index].append(value)
    return columns
