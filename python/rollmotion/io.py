"""Reading decay records: ``read_decay`` for CSV files with a time column and an angle column."""

from __future__ import annotations

import csv
import math
import os
from pathlib import Path
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from ._validation import choice, path_like, shown
from .errors import InvalidArgumentError

__all__ = ["DecayRecord", "read_decay"]

FloatArray = NDArray[np.float64]


class DecayRecord(NamedTuple):
    """A decay record: times (s) and roll angles (rad); unpacks as ``t, x = record``.

    Attributes
    ----------
    t : ndarray
        Times (s), increasing.
    x : ndarray
        Roll angles (rad).
    """

    t: FloatArray
    x: FloatArray


def read_decay(
    path: str | os.PathLike[str],
    time: str = "time",
    angle: str = "phi",
    units: Literal["rad", "deg"] = "rad",
    *,
    delimiter: str = ",",
) -> DecayRecord:
    """Reads the time and roll-angle columns of a CSV file with a header row.

    Lines that start with ``#`` are comments and skipped, wherever they are (rollmotion's own
    CSV exports put their title, units and notes in such lines); so are empty lines.

    Parameters
    ----------
    path : path-like
        The CSV file.
    time, angle : str
        The names of the time column (s) and of the roll-angle column.
    units : "rad" or "deg"
        The unit of the angle column; the record returned is always in radians.
    delimiter : str
        The column separator (default ",").

    Returns
    -------
    DecayRecord
        ``(t, x)`` as float arrays, x in radians.

    Raises
    ------
    InvalidArgumentError
        A missing column (the message lists those present) or one whose name appears twice, a
        value that is not a number (with its line), times that do not increase strictly (with
        the line), fewer than two rows, or an unknown unit.
    OSError
        The file cannot be read.

    Warns
    -----
    RangeWarning
        With ``units="rad"``, angles beyond π/2, which a ship that stays upright never
        reaches: the column is most likely in degrees (pass ``units="deg"``).
    """
    units = choice("units", units, ("rad", "deg"))  # type: ignore[assignment]
    path = path_like("path", path)
    for option, value in (("time", time), ("angle", angle)):
        if not isinstance(value, str):
            raise InvalidArgumentError(f"{option} = {shown(value)}: must be a column name (str)")
    if not (isinstance(delimiter, str) and len(delimiter) == 1) or delimiter in "\r\n'\"":
        raise InvalidArgumentError(
            f"delimiter = {shown(delimiter)}: must be one character (not a quote or line break)"
        )
    try:
        values, lines = _read_columns(path, time, angle, delimiter)
    except (UnicodeDecodeError, csv.Error) as err:
        raise InvalidArgumentError(
            f"path = {os.fspath(path)!r}: not a CSV text file ({err})"
        ) from None
    if len(values) < 2:
        raise InvalidArgumentError(
            f"{os.fspath(path)}: {len(values)} data row(s); a decay record needs more"
        )
    data = np.asarray(values, dtype=np.float64)
    back = np.flatnonzero(np.diff(data[:, 0]) <= 0)
    if back.size:
        i = int(back[0]) + 1
        raise InvalidArgumentError(
            f"{os.fspath(path)}, line {lines[i]}: {time} = {float(data[i, 0])!r} after "
            f"{float(data[i - 1, 0])!r} (line {lines[i - 1]}): times must increase strictly "
            "(sort the record, or drop the repeated rows)"
        )
    x = np.radians(data[:, 1]) if units == "deg" else data[:, 1]
    if units == "rad":
        from .decay import warn_if_not_radians

        warn_if_not_radians(x, f"{os.fspath(path)}, column {angle!r}")
    return DecayRecord(np.ascontiguousarray(data[:, 0]), np.ascontiguousarray(x))


def _read_columns(
    path: Path, time: str, angle: str, delimiter: str
) -> tuple[list[tuple[float, float]], list[int]]:
    """The (time, angle) pairs of the file's rows, every value a finite number, and the line
    of each; ``#`` comment lines and empty lines are skipped.
    """
    with open(path, newline="", encoding="utf-8-sig") as handle:
        reader = csv.reader(handle, delimiter=delimiter)
        rows = (
            (reader.line_num, row)
            for row in reader
            if row and any(cell.strip() for cell in row) and not row[0].lstrip().startswith("#")
        )
        header = [name.strip() for name in next(rows, (0, []))[1]]
        columns = []
        for option, name in (("time", time), ("angle", angle)):
            if name not in header:
                raise InvalidArgumentError(
                    f"{option} = {name!r}: no such column in {os.fspath(path)} "
                    f"(columns: {', '.join(header) or 'none'}){_separator_hint(header, delimiter)}"
                )
            if header.count(name) > 1:
                raise InvalidArgumentError(
                    f"{option} = {name!r}: {header.count(name)} columns of that name in "
                    f"{os.fspath(path)} (columns: {', '.join(header)}): rename them"
                )
            columns.append(header.index(name))
        values: list[tuple[float, float]] = []
        lines: list[int] = []
        for line, row in rows:
            pair = _pair(row, columns)
            if pair is None:
                cells = [row[c] if c < len(row) else "" for c in columns]
                raise InvalidArgumentError(
                    f"{os.fspath(path)}, line {line}: {time} = {cells[0]!r}, {angle} = "
                    f"{cells[1]!r}: not numbers, or not finite"
                )
            values.append(pair)
            lines.append(line)
    return values, lines


def _pair(row: list[str], columns: list[int]) -> tuple[float, float] | None:
    """The row's (time, angle), or None when a cell is missing, not a number or not finite."""
    try:
        pair = (float(row[columns[0]]), float(row[columns[1]]))
    except (IndexError, ValueError):
        return None
    return pair if math.isfinite(pair[0]) and math.isfinite(pair[1]) else None


def _separator_hint(header: list[str], delimiter: str) -> str:
    """'; the header is split by ';', not ','...' when the header is one cell that another
    common separator splits (a spreadsheet's export with ';' or tabs).
    """
    if len(header) != 1:
        return ""
    found = [c for c in (";", "\t", "|", ",") if c != delimiter and c in header[0]]
    if not found:
        return ""
    shown_as = {"\t": "a tab"}.get(found[0], repr(found[0]))
    return (
        f"; the header is one column that {shown_as} splits: pass delimiter={found[0]!r} "
        f"(rollmotion fit --delimiter {found[0]!r})"
    )
