"""rm.io.read_decay: columns, units, bad files, and the KVLCC2 record."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rollmotion as rm
from conftest import shared_path


def write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


def test_reads_named_columns_in_radians_and_degrees(tmp_path):
    path = write(tmp_path / "d.csv", "x,time,phi\n9,0.0,1.5\n9,0.01,-3.0\n9,0.02,0.25\n")
    with pytest.warns(rm.RangeWarning, match="angles up to 3 exceed π/2"):
        t, x = rm.io.read_decay(path)
    np.testing.assert_array_equal(t, [0.0, 0.01, 0.02])
    np.testing.assert_array_equal(x, [1.5, -3.0, 0.25])
    record = rm.io.read_decay(path, units="deg")
    assert isinstance(record, rm.DecayRecord)
    np.testing.assert_allclose(record.x, np.radians([1.5, -3.0, 0.25]), rtol=1e-15)
    assert record.t.dtype == np.float64 and record.x.flags.c_contiguous


def test_other_names_delimiter_bom_and_blank_lines(tmp_path):
    path = tmp_path / "d.csv"
    path.write_bytes("\ufeffseconds; roll \n0;0.1\n\n1;0.2\n2;0.3\n".encode())
    t, x = rm.io.read_decay(path, time="seconds", angle="roll", delimiter=";")
    np.testing.assert_array_equal(t, [0, 1, 2])
    np.testing.assert_array_equal(x, [0.1, 0.2, 0.3])


@pytest.mark.parametrize(
    ("text", "kwargs", "message"),
    [
        ("time,roll\n0,1\n1,2\n", {}, r"angle = 'phi': no such column .*columns: time, roll"),
        ("t,phi\n0,1\n1,2\n", {}, "time = 'time': no such column"),
        ("time,phi\n0,1\n1,abc\n", {}, r"line 3: time = '1', phi = 'abc': not numbers"),
        ("time,phi\n0,1\n1\n", {}, "line 3"),
        ("time,phi\n0,1\n", {}, "1 data row"),
        ("", {}, "columns: none"),
        ("time,phi\n0,1\n1,2\n", {"units": "grad"}, "units = 'grad'"),
        # audit ikeda-identify-gz item 13: both were read without complaint
        ("time,phi\n1,0.1\n0,0.2\n", {}, r"d\.csv, line 3: time = 0\.0 after 1\.0 \(line 2\): "
         "times must increase strictly"),
        ("time,phi\n0,0.1\n1,0.2\n1,0.3\n", {}, r"line 4: time = 1\.0 after 1\.0 \(line 3\)"),
        ("time,phi,phi\n0,0.1,5\n1,0.2,6\n", {}, r"angle = 'phi': 2 columns of that name in .*"
         r"\(columns: time, phi, phi\): rename them"),
    ],
)  # fmt: skip
def test_bad_files(tmp_path, text, kwargs, message):
    path = write(tmp_path / "d.csv", text)
    with pytest.raises(rm.InvalidArgumentError, match=message):
        rm.io.read_decay(path, **kwargs)


def test_comment_lines_are_skipped_as_rollmotion_writes_them(tmp_path):
    # rollmotion's CSV exports put their title, units and notes in # lines (audit item 6)
    columns = {"time": [0.0, 0.5, 1.0], "phi": [0.1, -0.05, 0.02]}
    table = rm.Table.from_columns("a decay", columns, notes=["x in rad"],
                                  units={"time": "s", "phi": "rad"})  # fmt: skip
    path = tmp_path / "table.csv"
    table.to_csv(path)
    t, x = rm.io.read_decay(path)
    np.testing.assert_array_equal(t, table["time"])
    np.testing.assert_array_equal(x, table["phi"])
    # comments before the header and between the rows too; the line numbers stay the file's
    path = write(tmp_path / "c.csv", "# measured 2026\ntime,phi\n0,0.1\n# a gap\n1,x\n")
    with pytest.raises(rm.InvalidArgumentError, match=r"line 5: time = '1', phi = 'x'"):
        rm.io.read_decay(path)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        rm.io.read_decay(tmp_path / "absent.csv")


def test_kvlcc2_record():
    path = shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv")
    t, x = rm.io.read_decay(path, time="time", angle="phi", units="rad")
    assert t.size == x.size == 9166
    assert np.median(np.diff(t)) == pytest.approx(0.01, rel=1e-3)
    assert math.degrees(x.min()) == pytest.approx(-9.56, abs=0.01)


def test_degrees_read_as_radians_warn(tmp_path):
    path = write(tmp_path / "d.csv", "time,phi\n0,11.46\n0.01,11.2\n0.02,10.9\n")
    with pytest.warns(rm.RangeWarning, match=r"d\.csv, column 'phi': angles up to 11\.46 exceed "
                      r"π/2 .* \(656\.6 deg if they were radians\): is the record in degrees\? "
                      r"Read it with units='deg'"):  # fmt: skip
        rm.io.read_decay(path)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        x = rm.io.read_decay(path, units="deg").x  # read as degrees: no warning
        np.testing.assert_allclose(x[0], math.radians(11.46))
        rm.io.read_decay(write(tmp_path / "r.csv", "time,phi\n0,1.5\n0.01,-1.5\n"))
