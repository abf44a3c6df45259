"""A small table type: named numeric columns that print as text, Markdown and CSV."""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import float_array, path_like, shown
from .errors import InvalidArgumentError

if TYPE_CHECKING:
    import pandas

__all__ = ["Table"]


@dataclass(frozen=True)
class Table:
    """Columns of equal length with a title, per-column formats, notes and units.

    ``formats`` maps a column to a format spec (``".9f"``, ``".2e"``); others print with ``".6g"``.

    Parameters
    ----------
    title : str
        The title, printed above.
    columns : mapping of str to array_like
        The columns by name, of equal length (converted to float64).
    formats : mapping of str to str
        Format specs by column.
    notes : sequence of str
        Lines printed below the table (and written as ``# note:`` lines in the CSV).
    units : mapping of str to str
        The unit of each column that has one (``"rad"``, ``"N m s"``, ``"-"`` for none), by
        column name; in the CSV's ``# units:`` line and ``to_pandas().attrs["units"]``.

    Raises
    ------
    InvalidArgumentError
        A title that is not a str, column names that are not str (or are empty, or hold a
        comma, a quote, '#' or a line break, which would break the CSV header), values that are
        not numbers, columns of different lengths, formats that are not a format spec of a
        float, notes that are not str, or units that are not str or name no
        column.
    """

    title: str
    columns: Mapping[str, NDArray[np.float64]]
    formats: Mapping[str, str] = field(default_factory=dict)
    notes: Sequence[str] = ()
    units: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.title, str):
            raise InvalidArgumentError(f"title = {shown(self.title)}: must be a str")
        if not isinstance(self.columns, Mapping) or not all(
            isinstance(name, str) for name in self.columns
        ):
            raise InvalidArgumentError(
                f"columns = {shown(self.columns)}: must map column names (str) to arrays"
            )
        for name in self.columns:
            # the CSV header is written as is: a comma, quote, '#' or line break would split or
            # hide the column when it is read back
            if not name or any(c in name for c in ',"#\r\n'):
                raise InvalidArgumentError(
                    f"columns: the name {name!r} must be non-empty, without a comma, a quote, "
                    "'#' or a line break (it heads a CSV column)"
                )
        columns = {
            name: float_array(f"columns[{name!r}]", v, finite=False)
            for name, v in self.columns.items()
        }
        lengths = {name: len(values) for name, values in columns.items()}
        if len(set(lengths.values())) > 1:
            raise InvalidArgumentError(f"columns: lengths differ: {lengths}")
        object.__setattr__(self, "columns", columns)
        if isinstance(self.notes, str) or not all(isinstance(n, str) for n in self.notes):
            raise InvalidArgumentError(f"notes = {shown(self.notes)}: must be a sequence of str")
        if not isinstance(self.units, Mapping) or not all(
            isinstance(name, str) and name in columns and isinstance(unit, str)
            for name, unit in self.units.items()
        ):
            raise InvalidArgumentError(
                f"units = {shown(self.units)}: must map column names to units (str)"
            )
        object.__setattr__(self, "units", {n: self.units[n] for n in columns if n in self.units})
        object.__setattr__(self, "formats", _checked_formats(self.formats))

    @classmethod
    def from_columns(
        cls,
        title: str,
        columns: Mapping[str, ArrayLike],
        formats: Mapping[str, str] | None = None,
        notes: Sequence[str] = (),
        units: Mapping[str, str] | None = None,
    ) -> Table:
        """A table from named columns (converted to float64 arrays).

        Parameters
        ----------
        title : str
            The title.
        columns : mapping of str to array_like
            The columns by name, of equal length.
        formats : mapping of str to str, optional
            Format specs by column.
        notes : sequence of str
            Lines printed below the table.
        units : mapping of str to str, optional
            The unit of each column that has one, by name (see :class:`Table`).

        Returns
        -------
        Table

        Raises
        ------
        InvalidArgumentError
            As for :class:`Table`.
        """
        return cls(title, columns, dict(formats or {}), tuple(notes),  # type: ignore[arg-type]
                   dict(units or {}))  # fmt: skip

    def __getitem__(self, name: str) -> NDArray[np.float64]:
        return self.columns[name]

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()), ()))

    @property
    def names(self) -> list[str]:
        """The column names, in order."""
        return list(self.columns)

    def with_columns(self, columns: Mapping[str, ArrayLike],
                     formats: Mapping[str, str] | None = None,
                     notes: Sequence[str] = (),
                     units: Mapping[str, str] | None = None) -> Table:  # fmt: skip
        """A copy with columns added (or replaced).

        Parameters
        ----------
        columns : mapping of str to array_like
            The new columns, of the table's length.
        formats : mapping of str to str, optional
            Their format specs.
        notes : sequence of str
            Notes to add.
        units : mapping of str to str, optional
            Their units (a replaced column keeps its unit unless given here).

        Returns
        -------
        Table

        Raises
        ------
        InvalidArgumentError
            As for :class:`Table`.
        """
        return Table.from_columns(
            self.title, {**self.columns, **columns}, {**self.formats, **(formats or {})},
            (*self.notes, *notes), {**self.units, **(units or {})},
        )  # fmt: skip

    def _cells(self) -> list[list[str]]:
        return [
            [self._format(name, values[i]) for name, values in self.columns.items()]
            for i in range(len(self))
        ]

    def _format(self, name: str, value: float) -> str:
        if np.isnan(value):
            return ""
        return format(value, self.formats.get(name, ".6g"))

    def to_text(self) -> str:
        """An aligned plain-text table with the title above and the notes below."""
        names = self.names
        cells = self._cells()
        widths = [max([len(n)] + [len(r[j]) for r in cells]) for j, n in enumerate(names)]
        line = "  ".join("-" * w for w in widths)
        out = [self.title, line, "  ".join(n.rjust(w) for n, w in zip(names, widths)), line]
        out += ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in cells]
        out.append(line)
        out += [f"note: {note}" for note in self.notes]
        return "\n".join(out)

    def to_markdown(self) -> str:
        """A GitHub-flavoured Markdown table, title in bold above."""
        out = [f"**{self.title}**", "", "| " + " | ".join(self.names) + " |",
               "|" + "|".join("---:" for _ in self.names) + "|"]  # fmt: skip
        out += ["| " + " | ".join(row) + " |" for row in self._cells()]
        out += [""] + [f"- {note}" for note in self.notes] if self.notes else []
        return "\n".join(out)

    def to_csv(self, path: str | os.PathLike[str] | None = None) -> str:
        """CSV with full precision (``repr`` of each float): the header, then ``#`` comment
        lines with the title, the units and the notes, then the rows; written atomically when
        ``path`` is given. Returns the text.

        The file reads like this::

            amplitude,amplitude_deg,...,b44,damping_ratio
            # Roll damping from hull particulars (simplified Ikeda method)
            # units: amplitude rad, ..., b44 N m s, damping_ratio -
            # note: B^44 = B44/(rho V B^2) sqrt(B/2g); B44 in N m s; OG = d - KG = ...
            0.05,2.864788975654116,...

        (no ``# units:`` line when no column has a unit, no ``# note:`` line without notes).
        The comments follow the header so that both usual readers skip them: read it back
        with ``pandas.read_csv(path, comment="#")`` or
        ``numpy.genfromtxt(path, delimiter=",", names=True)``; an empty cell is NaN. The
        comments are the lines that start with ``#``.

        Parameters
        ----------
        path : path-like, optional
            The file to write; None returns the text only.

        Returns
        -------
        str
            The CSV text.

        Raises
        ------
        InvalidArgumentError
            ``path`` is not a path (a str or os.PathLike).
        OSError
            ``path`` cannot be written.
        """
        target = None if path is None else path_like("path", path)
        lines = [",".join(self.names), *self._comments()]
        lines += [
            ",".join(_csv_number(v[i]) for v in self.columns.values()) for i in range(len(self))
        ]
        text = "\n".join(lines) + "\n"
        if target is not None:
            from ._files import atomic_write_text

            atomic_write_text(target, text)
        return text

    def _comments(self) -> list[str]:
        """The ``#`` lines of the CSV: title, units, notes (a line break continues a note)."""
        lines = [f"# {line}" for line in self.title.splitlines() or [""]]
        if self.units:
            lines.append("# units: " + ", ".join(f"{n} {u}" for n, u in self.units.items()))
        for note in self.notes:  # any line break (\r too) continues the note on a # line
            first, *rest = note.splitlines() or [""]
            lines += [f"# note: {first}", *(f"#   {line}" for line in rest)]
        return lines

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame of the columns (needs pandas); title, notes and units go into ``attrs``
        (which most writers drop: :meth:`to_csv` keeps them).
        """
        from ._optional import require

        pd = require("pandas", "pandas")
        frame = pd.DataFrame(dict(self.columns))
        frame.attrs.update(title=self.title, notes=list(self.notes), units=dict(self.units))
        return frame

    def __str__(self) -> str:
        return self.to_text()


def _checked_formats(formats: object) -> dict[str, str]:
    """``formats`` as a dict of a column's name to a format spec that formats a float."""
    if not isinstance(formats, Mapping):
        raise InvalidArgumentError(f"formats = {shown(formats)}: must map column names to "
                                   "format specs (str)")  # fmt: skip
    # a format of a column not (yet) there is kept: with_columns may add the column
    bad = next(((n, spec) for n, spec in formats.items() if not _formats_a_float(spec)), None)
    if bad is not None:
        raise InvalidArgumentError(
            f"formats[{bad[0]!r}] = {shown(bad[1])}: not a format spec of a float (e.g. '.6g')"
        )
    return dict(formats)


def _formats_a_float(spec: object) -> bool:
    try:
        format(1.0, spec)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False
    return isinstance(spec, str)


def _csv_number(value: float) -> str:
    return "" if np.isnan(value) else repr(float(value))
