"""What the commands share: the one-line-error parser, the model options and TOML tables, the
grid of initial states.
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any, NoReturn

from . import _model
from ._model import COEFFICIENT_OPTIONS, MODEL_SCHEMA, CommandError, add_model_options, csv_rows

__all__ = ["COEFFICIENT_OPTIONS", "RUN_OPTIONS", "TOML_SCHEMA", "CommandError", "Parser",
           "add_model_options", "model_from", "read_config", "read_toml"]  # fmt: skip


#: A negative number, as a value and not an option: -1, -0.5, -.5, -5., -1e-3, -0.3948E-2, -inf,
#: -nan (argparse's own pattern, before Python 3.13, takes neither exponents nor "-5.").
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(?i:inf|infinity|nan)$")


class Parser(argparse.ArgumentParser):
    """argparse that reports a usage error as one line, without the usage block, and reads a
    negative number in any float notation as a value (``--c3 -0.3948e-2``).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


#: The [initial] and [run] keys, with simulate's default and help: name -> (table, key,
#: default, help). A command reads those it has options for (see :func:`read_config`).
RUN_OPTIONS = {
    "x0": ("initial", "x0", 0.0, "initial roll angle (rad)"),
    "v0": ("initial", "v0", 0.0, "initial roll velocity (rad/s)"),
    "t_end": ("run", "t_end", None, "end time (s)"),
    "dt": ("run", "dt", None, "RK4 step (s)"),
    "keep_every": ("run", "keep_every", 1, "keep every n-th step"),
    "capsize_angle": ("run", "capsize_angle", None, "stop when |x| exceeds this angle (rad)"),
}

#: The TOML file's tables and keys, and the type of each value: table -> key -> type.
#: A type is ``float`` (an integer is taken too), ``int``, ``str`` or ``bool``; a dict is a
#: sub-table; a one-element list is an array of what it holds (``[float]`` numbers, ``[{...}]``
#: tables, as TOML's ``[[forcing]]``); a tuple gives alternatives (a table or an array of
#: them). A new table or key is one line here: every key is checked against this, an unknown one
#: is an error that suggests the nearest.
TOML_SCHEMA: dict[str, Any] = {
    **MODEL_SCHEMA,  # [damping], [restoring] (polynomial or gz_table), [[forcing]], [parametric]
    "initial": {"x0": float, "v0": float},
    "run": {"t_end": float, "dt": float, "keep_every": int, "capsize_angle": float},
}


def read_toml(path: Path, schema: dict[str, Any] | None = None) -> dict[str, Any]:
    """The TOML file at ``path``, checked against ``schema`` (default :data:`TOML_SCHEMA`).

    Raises
    ------
    CommandError
        The file cannot be read, is not UTF-8 text, is not TOML, or holds a table, key or value
        the schema does not know (with the nearest valid name).
    """
    import tomllib

    try:
        with path.open("rb") as handle:
            data = tomllib.load(handle)
    except OSError as err:
        raise CommandError(f"--config {path}: {err.strerror or err}") from None
    except tomllib.TOMLDecodeError as err:
        raise CommandError(f"--config {path}: not valid TOML: {err}") from None
    except UnicodeDecodeError as err:
        raise CommandError(f"--config {path}: not UTF-8 text (byte {err.object[err.start]:#04x} "
                           f"at position {err.start}); save the file as UTF-8, as TOML "
                           "requires") from None  # fmt: skip
    problem = _check_table(data, TOML_SCHEMA if schema is None else schema, "")
    if problem:
        raise CommandError(f"--config {path}: {problem}")
    return data


def read_config(
    args: argparse.Namespace,
    command: str,
    reads: Mapping[str, str],
    required: tuple[str, ...] = (),
) -> dict[str, Any]:
    """The checked TOML file of ``--config`` (``{}`` without one), its ``[initial]`` and
    ``[run]`` keys put on ``args`` as simulate does: an option given on the command line wins
    over the file.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options; an option left out must be None there.
    command : str
        The command's name, for the messages.
    reads : mapping of str to str
        The :data:`RUN_OPTIONS` keys the command uses -> the attribute of ``args`` that the
        file's value fills (``{"t_end": "exposure"}``).
    required : tuple of str
        The keys of ``reads`` that the options or the file must give.

    Returns
    -------
    dict
        The file's tables (for :func:`model_from`).

    Raises
    ------
    CommandError
        The file cannot be read or is wrong (see :func:`read_toml`); it holds an ``[initial]``
        or ``[run]`` key that the command does not use (it would be dropped without a word);
        a required value is in neither the options nor the file.
    """
    config = read_toml(args.config) if args.config else {}
    from_file: set[str] = set()
    for name, (table, key, _, _) in RUN_OPTIONS.items():
        section = config.get(table, {})
        if key not in section:
            continue
        if name not in reads:
            raise CommandError(f"--config {args.config}: [{table}] {key} = {section[key]!r}: "
                               f"rollmotion {command} does not use it ({_uses(reads)}; remove it "
                               "or use another file)")  # fmt: skip
        if getattr(args, reads[name]) is None:
            value = section[key]
            setattr(args, reads[name], float(value) if TOML_SCHEMA[table][key] is float else value)
            from_file.add(name)
    for name in required:
        if getattr(args, reads[name]) is None:
            table, key, _, _ = RUN_OPTIONS[name]
            option = f"--{reads[name].replace('_', '-')}"
            raise CommandError(f"{option} is required (or [{table}] {key} in --config)")
    if "capsize_angle" in reads:
        where = "[run] capsize_angle =" if "capsize_angle" in from_file else "--capsize-angle"
        warn_if_degrees(where, getattr(args, reads["capsize_angle"]))
    return config


def warn_if_degrees(option: str, *angles: float | None) -> None:
    """A RangeWarning when an angle given in radians is beyond π (180 deg, a ship upside down):
    most likely degrees (``--capsize-angle 40`` counted no capsize below 40 rad).
    """
    import warnings

    from ..errors import RangeWarning

    beyond = [a for a in angles if a is not None and math.isfinite(a) and abs(a) > math.pi]
    if beyond:
        a = beyond[0]
        warnings.warn(f"{option} {a:g}: beyond π rad (180 deg), where a ship is upside down: is "
                      f"it in degrees? Angles are in radians ({a:g} deg = "
                      f"{math.radians(a):.4g} rad)", RangeWarning, stacklevel=2)  # fmt: skip


def _uses(reads: Mapping[str, str]) -> str:
    """'it reads [run] t_end, dt from the file', for a refused key."""
    tables: dict[str, list[str]] = {}
    for name in reads:
        table, key, _, _ = RUN_OPTIONS[name]
        tables.setdefault(table, []).append(key)
    if not tables:
        return "it reads no [initial] or [run] key"
    keys = " and ".join(f"[{table}] {', '.join(keys)}" for table, keys in tables.items())
    return f"it reads {keys} from the file"


def _suggest(name: str, valid: Any) -> str:
    import difflib

    close = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.6)
    return f"; did you mean {close[0]}?" if close else ""


def _check_table(data: dict[str, Any], schema: dict[str, Any], where: str) -> str | None:
    """What is wrong with ``data`` against ``schema`` (None when nothing): the first problem."""
    for key, value in data.items():
        if key not in schema:
            return _unknown(key, value, schema, where)
        problem = _check_value(value, schema[key], f"{where}.{key}" if where else key)
        if problem:
            return problem
    return None


def _unknown(key: str, value: Any, schema: dict[str, Any], where: str) -> str:
    elsewhere = [t for t, keys in TOML_SCHEMA.items() if key in _keys(keys)]
    hint = f"; {key} belongs in [{elsewhere[0]}]" if elsewhere else ""
    if not where:
        if isinstance(value, dict) or not hint:
            hint = hint or _suggest(key, schema)
            return f"unknown table [{key}]{hint} (tables: {', '.join(schema)})"
        return f"{key} = {value!r} is outside any table{hint}"
    hint = hint or _suggest(key, schema)
    return f"unknown key {key!r} in [{where}]{hint} (keys: {', '.join(schema)})"


def _keys(spec: Any) -> Any:
    """The keys of a table's spec (of its table alternative, for ``(table, [table])``)."""
    if isinstance(spec, tuple):
        return next((a for a in spec if isinstance(a, dict)), {})
    return spec if isinstance(spec, dict) else {}


def _check_value(value: Any, spec: Any, where: str) -> str | None:
    if isinstance(spec, tuple):
        problems = [_check_value(value, alternative, where) for alternative in spec]
        if None in problems:
            return None
        # the problem of the alternative of the value's shape (a table, an array, a value)
        same = [p for a, p in zip(spec, problems) if _shape(a) == _shape(value)]
        return (same or problems)[0]
    if isinstance(spec, dict):
        if not isinstance(value, dict):
            return f"[{where}] must be a table, is {value!r}"
        return _check_table(value, spec, where)
    if isinstance(spec, list):
        return _check_array(value, spec[0], where)
    return _check_scalar(value, spec, where)


def _shape(spec_or_value: Any) -> type:
    return next((k for k in (dict, list) if isinstance(spec_or_value, k)), object)


def _check_array(value: Any, spec: Any, where: str) -> str | None:
    if not isinstance(value, list):
        return f"{_key(where)} = {value!r}: must be an array"
    problems = (_check_value(item, spec, f"{where}[{i}]") for i, item in enumerate(value))
    return next((p for p in problems if p), None)


_KINDS = {float: "a number", int: "an integer", str: "a string", bool: "true or false"}


def _check_scalar(value: Any, spec: type, where: str) -> str | None:
    if isinstance(value, bool) and spec is not bool:
        ok = False
    elif spec is float:
        ok = isinstance(value, (int, float))
        # TOML writes nan, inf and integers of any size: refused here by the key that holds
        # them, not later by a flat name ("d1 = nan") the file does not use
        if ok and not _finite(value):
            return f"{_key(where)} = {_shown(value)}: must be a finite number"
    else:
        ok = isinstance(value, spec)
    return None if ok else f"{_key(where)} = {value!r}: must be {_KINDS.get(spec, spec)}"


def _finite(value: float) -> bool:
    try:
        return math.isfinite(float(value))
    except OverflowError:  # an integer beyond the range of a float
        return False


def _shown(value: Any) -> str:
    from .._validation import shown

    return shown(value)


def _key(where: str) -> str:
    """'run.keep_every' as '[run] keep_every'."""
    table, _, key = where.rpartition(".")
    return f"[{table}] {key}" if table else where


def model_from(args: argparse.Namespace, config: dict[str, Any] | None = None) -> Any:
    """The model from the coefficient options, falling back on the TOML file's tables (see
    :mod:`rollmotion.cli._model`).
    """
    if config is None:
        config = read_toml(args.config) if args.config else {}
    return _model.model_from(args, config)


#: The [run] keys of a sweep over a grid (or an --initial file) of initial states: no [initial],
#: which the grid replaces, and no keep_every, as no trajectory is kept.
GRID_READS = {"t_end": "t_end", "dt": "dt", "capsize_angle": "capsize_angle"}


def add_grid_options(p: Any, default_n: int) -> None:
    p.add_argument("--x-range", nargs=2, type=float, metavar=("LOW", "HIGH"),
                   help="initial angles of the grid (rad; default: +-1.2 x the angle of "
                   "vanishing stability)")  # fmt: skip
    p.add_argument(
        "--v-range",
        nargs=2,
        type=float,
        metavar=("LOW", "HIGH"),
        help="initial velocities of the grid (rad/s; default: +-1.2 x the well's)",
    )
    p.add_argument(
        "--n",
        nargs=2,
        type=int,
        default=(default_n, default_n),
        metavar=("NX", "NV"),
        help=f"grid points along x and v (default: {default_n} {default_n})",
    )
    p.add_argument("--t-end", dest="t_end", type=float,
                   help="end time (s); required here or as [run] t_end in --config")  # fmt: skip
    p.add_argument("--dt", type=float,
                   help="RK4 step (s); required here or as [run] dt in --config")  # fmt: skip
    p.add_argument("--capsize-angle", dest="capsize_angle", type=float,
                   help="capsize when |x| exceeds this (rad; default: [run] capsize_angle of "
                   "--config, else the angle of vanishing stability)")  # fmt: skip


def grid_ranges(args: argparse.Namespace, model: Any) -> tuple[Any, Any]:
    """The ``--x-range`` and ``--v-range`` of the grid (rad, rad/s), each given one checked or
    the default around the safe well.

    Raises
    ------
    CommandError
        A range given with a bound that is not finite or not LOW < HIGH (``sweep`` ran such a
        grid: NaN states refused as ``x0[0] = nan``, a reversed range backwards, ``0 0`` as
        NV copies of each state); both ranges missing for a model without a safe well.
    """
    from ..basin import safe_well_extent

    for option, given, unit in (("--x-range", args.x_range, "rad"),
                                ("--v-range", args.v_range, "rad/s")):  # fmt: skip
        if given is not None and not (math.isfinite(given[0]) and math.isfinite(given[1])
                                      and given[0] < given[1]):  # fmt: skip
            raise CommandError(
                f"{option} {given[0]:g} {given[1]:g}: must be finite with "
                f"LOW < HIGH ({unit}; for states of one value, use --initial)"
            )
    if args.x_range is not None:
        warn_if_degrees("--x-range", *args.x_range)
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


def read_initial(path: Path, coefficients: tuple[str, ...]) -> dict[str, Any]:
    """The columns of an ``--initial`` CSV file: x0, v0 and any of ``coefficients``.

    Raises
    ------
    CommandError
        The file cannot be read, is empty or has no data rows, a column is unknown (with the
        nearest name) or missing, a row has another number of cells than the header, or a cell
        is not a number (with its line).
    """
    import numpy as np

    where = f"--initial {path}"
    rows = csv_rows(path, where)
    if not rows:
        raise CommandError(f"{where}: is empty; needs a header row with x0, v0 and data rows")
    header = [name.strip() for name in rows[0][1]]
    allowed = ("x0", "v0", *coefficients)
    for name in header:
        if name not in allowed:
            raise CommandError(f"{where}: unknown column {name!r}{_suggest(name, allowed)} "
                               f"(columns: {', '.join(allowed)})")  # fmt: skip
    missing = [name for name in ("x0", "v0") if name not in header]
    if missing or len(set(header)) != len(header):
        raise CommandError(f"{where}: needs columns x0 and v0, once each (has {', '.join(header)})")
    if len(rows) == 1:
        raise CommandError(f"{where}: has a header but no data rows")
    values = np.empty((len(rows) - 1, len(header)))
    for i, (line, row) in enumerate(rows[1:]):
        if len(row) != len(header):
            raise CommandError(f"{where}, line {line}: {len(row)} cells, the header has "
                               f"{len(header)}")  # fmt: skip
        values[i] = _numbers(row, header, f"{where}, line {line}")
    return {name: np.ascontiguousarray(values[:, j]) for j, name in enumerate(header)}


def _numbers(row: list[str], header: list[str], where: str) -> list[float]:
    try:
        values = [float(cell) for cell in row]
    except ValueError:
        bad = next(j for j, cell in enumerate(row) if not _is_number(cell))
        raise CommandError(f"{where}: {header[bad]} = {row[bad].strip()!r}: not a number") from None
    # said by its line and column here: the sweep would name x0[41], counted from 0
    infinite = next((j for j, value in enumerate(values) if not math.isfinite(value)), None)
    if infinite is not None:
        raise CommandError(f"{where}: {header[infinite]} = {row[infinite].strip()!r}: must be "
                           "finite")  # fmt: skip
    return values


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def grid_states(args: argparse.Namespace, model: Any, max_bytes: int | None = None) -> Any:
    """The initial states of the ``--n`` grid over ``--x-range`` and ``--v-range``, as flat
    arrays (x0, v0); a grid whose sweep would exceed the memory limit is refused from its size,
    before anything is allocated.
    """
    import numpy as np

    from ..basin import check_grid_size

    nx, nv = args.n
    check_grid_size((nx, nv), t_end=args.t_end, dt=args.dt, max_bytes=max_bytes)
    (x_low, x_high), (v_low, v_high) = grid_ranges(args, model)
    xx, vv = np.meshgrid(np.linspace(x_low, x_high, nx), np.linspace(v_low, v_high, nv))
    return xx.ravel(), vv.ravel()
