"""The small Table type."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollmotion as rm


def test_columns_must_have_equal_lengths():
    with pytest.raises(ValueError, match="lengths differ"):
        rm.Table.from_columns("bad", {"a": [1, 2], "b": [1]})


def test_text_markdown_csv():
    table = rm.Table.from_columns("T", {"t": [0.0, 0.5], "x": [1.0, math.nan]},
                                  {"t": ".1f", "x": ".3f"}, ["a note"])  # fmt: skip
    assert table.to_text().splitlines()[2].split() == ["t", "x"]
    assert "0.5" in table.to_text() and "note: a note" in table.to_text()
    assert "| 0.0 | 1.000 |" in table.to_markdown()
    # the title and notes as # lines after the header (audit ikeda-identify-gz item 6)
    assert table.to_csv() == "t,x\n# T\n# note: a note\n0.0,1.0\n0.5,\n"
    wider = table.with_columns({"y": [2.0, 3.0]})
    assert wider.names == ["t", "x", "y"] and len(wider) == 2


# -- CSV with units and notes (audit ikeda-identify-gz, items 6 and 8) ----------------------------
def unit_table() -> rm.Table:
    return rm.Table.from_columns(
        "Decay", {"t": [0.0, 0.5], "x": [0.1, math.nan], "n": [1.0, 2.0]}, None,
        ["extrapolated, not physical", "two\nlines"], {"t": "s", "x": "rad"},
    )  # fmt: skip


def test_csv_carries_title_units_and_notes_and_reads_back(tmp_path):
    table = unit_table()
    text = table.to_csv(tmp_path / "t.csv")
    assert text.splitlines() == [
        "t,x,n",
        "# Decay",
        "# units: t s, x rad",
        "# note: extrapolated, not physical",
        "# note: two",
        "#   lines",
        "0.0,0.1,1.0",
        "0.5,,2.0",
    ]
    assert (tmp_path / "t.csv").read_text() == text
    data = np.genfromtxt(tmp_path / "t.csv", delimiter=",", names=True)
    assert data.dtype.names == ("t", "x", "n")
    np.testing.assert_array_equal(data["x"], [0.1, math.nan])
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(tmp_path / "t.csv", comment="#")
    assert list(frame.columns) == ["t", "x", "n"] and frame.dtypes.tolist() == [np.float64] * 3
    np.testing.assert_array_equal(frame["n"], [1.0, 2.0])
    assert table.to_pandas().attrs["units"] == {"t": "s", "x": "rad"}


def test_units_follow_the_columns():
    table = unit_table().with_columns({"v": [1.0, 2.0]}, units={"v": "rad/s"})
    assert table.units == {"t": "s", "x": "rad", "v": "rad/s"}
    assert "# units: t s, x rad, v rad/s" in table.to_csv()
    plain = rm.Table.from_columns("T", {"a": [1.0]})
    assert plain.units == {} and "units" not in plain.to_csv()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"units": {"y": "m"}}, r"units = .*: must map column names to units"),
        ({"units": {"t": 1.0}}, r"units = .*: must map column names to units"),
        ({"units": ["s"]}, r"units = .*: must map"),
        ({"notes": "a note"}, r"notes = 'a note': must be a sequence of str"),
        ({"notes": [1.0]}, r"notes = .*: must be a sequence of str"),
        # review 23: a bad format was a bare ValueError or TypeError when the table was printed
        ({"formats": {"t": ".9q"}}, r"^formats\['t'\] = '\.9q': not a format spec of a float"),
        ({"formats": {"t": 3}}, r"^formats\['t'\] = 3: not a format spec"),
        ({"formats": [".3f"]}, r"^formats = \['\.3f'\]: must map column names"),
    ],
)
def test_bad_units_and_notes_are_refused(kwargs, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.Table("T", {"t": [0.0]}, **kwargs)


@pytest.mark.parametrize("path", [3, b"x.csv", "", 2.5])
def test_csv_path_must_be_a_path(path):
    # it was a TypeError from os.fspath or pathlib
    with pytest.raises(rm.InvalidArgumentError, match=r"path = .*: must be a path"):
        unit_table().to_csv(path)


def test_a_note_with_any_line_break_stays_in_comment_lines():
    # review: a lone "\r" in a note left a line that pandas.read_csv(comment="#") read as data
    pd = pytest.importorskip("pandas")
    import io

    table = rm.Table.from_columns("T", {"a": [1.0], "b": [2.0]}, notes=["x\ry", "p\r\nq\nr"])
    text = table.to_csv()
    assert all(line.startswith("#") for line in text.splitlines()[1:-1])
    frame = pd.read_csv(io.StringIO(text), comment="#")
    assert frame.shape == (1, 2) and frame["a"][0] == 1.0 and frame["b"][0] == 2.0


@pytest.mark.parametrize("name", ["a,b", 'a"b', "#a", "a\nb", ""])
def test_a_column_name_that_would_break_the_csv_header_is_refused(name, tmp_path):
    # review 23: "a,b" was written as two header cells over one column of values
    with pytest.raises(rm.InvalidArgumentError, match=r"^columns: the name .* must be non-empty"):
        rm.Table("T", {name: [1.0], "c": [2.0]})
    table = rm.Table("T", {"a b": [1.0], "c": [2.0]}, formats={"c": ".3f"})
    table.to_csv(tmp_path / "t.csv")
    assert (tmp_path / "t.csv").read_text().splitlines()[0].split(",") == ["a b", "c"]
    assert "2.000" in table.to_text()
