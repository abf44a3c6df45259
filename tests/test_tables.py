"""The small Table type."""

from __future__ import annotations

import math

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
    assert table.to_csv() == "t,x\n0.0,1.0\n0.5,\n"
    wider = table.with_columns({"y": [2.0, 3.0]})
    assert wider.names == ["t", "x", "y"] and len(wider) == 2
