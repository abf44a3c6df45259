"""The command line, run as a user runs it: in a subprocess, checking output and exit codes."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import rollmotion as rm


def run(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rollmotion", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)  # fmt: skip


def test_reproduce_prints_and_writes_both_tables(tmp_path):
    result = run("reproduce", "--out", str(tmp_path / "out"))
    assert result.returncode == 0, result.stderr
    assert "Table 1" in result.stdout and "Table 2" in result.stdout
    assert "0.809739454" in result.stdout
    t1 = np.genfromtxt(tmp_path / "out" / "table1.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(t1["rk4"], rm.paper.table1()["rk4"])
    assert (tmp_path / "out" / "table2.csv").exists()


def test_reproduce_default_folder(tmp_path):
    assert run("reproduce", cwd=tmp_path).returncode == 0
    assert (tmp_path / "rollmotion-output" / "table1.csv").exists()


def test_simulate_from_options_matches_the_api(tmp_path):
    out = tmp_path / "traj.csv"
    result = run("simulate", "--d1", "0.04", "--s2", "0.004", "--c1", "0.3948", "--c3",
                 "0.003948", "--c5", "3.948e-5", "--x0", "1", "--t-end", "1", "--dt", "0.01",
                 "--out", str(out))  # fmt: skip
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    ex = rm.paper.example1()
    traj = rm.simulate(ex.model, 1.0, 0.0, t_end=1.0, dt=0.01)
    np.testing.assert_array_equal(data["x"], traj.x)
    np.testing.assert_array_equal(data["damping"], traj.damping)


def test_simulate_from_toml_with_option_override(tmp_path):
    config = tmp_path / "ship.toml"
    config.write_text(
        "[damping]\nlinear = 0.1\nquadratic = 0.05\n[restoring]\nc1 = 1.0\nc3 = -1.0\n"
        "[forcing]\namplitude = 0.2\nfrequency = 0.85\n[initial]\nx0 = 0.1\n"
        "[run]\nt_end = 50\ndt = 0.01\ncapsize_angle = 1.0\nkeep_every = 10\n"
    )
    result = run("simulate", "--config", str(config), "--t-end", "2")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0] == "t,x,v,a,restoring,damping"
    assert len(lines) == 1 + 21 and lines[-1].startswith("2.0,")
    model = rm.RollModel(rm.Damping(0.1, 0.05), rm.Restoring(1.0, -1.0), rm.Harmonic(0.2, 0.85))
    traj = rm.simulate(model, 0.1, 0.0, t_end=2.0, dt=0.01, keep_every=10)
    assert float(lines[-1].split(",")[1]) == traj.x[-1]


def test_simulate_status_goes_into_the_csv_as_the_api_writes_it(tmp_path):
    pd = pytest.importorskip("pandas")
    upset = ("--d1", "0", "--c1", "-1", "--x0", "0.1", "--t-end", "10", "--dt", "0.01",
             "--capsize-angle", "1")  # fmt: skip
    traj = rm.simulate(rm.RollModel(rm.Damping(linear=0.0), rm.Restoring(c1=-1.0)), 0.1, 0.0,
                       t_end=10.0, dt=0.01, capsize_angle=1.0)  # fmt: skip
    # to a file: the bytes of Trajectory.to_csv(status=True), pandas reads it with comment="#"
    out = tmp_path / "traj.csv"
    result = run("simulate", *upset, "--status", "--out", str(out))
    assert result.returncode == 0, result.stderr
    assert out.read_text() == traj.to_csv_text(status=True)
    assert out.read_text().splitlines()[2] == "# status: capsized (|x| passed capsize_angle)"
    np.testing.assert_array_equal(pd.read_csv(out, comment="#")["x"].to_numpy(), traj.x)
    assert "status capsized at t = 2.99321 s" in result.stderr
    # to standard output: the same text, and the status on stderr as without --status
    result = run("simulate", *upset, "--status")
    assert result.returncode == 0, result.stderr
    assert result.stdout == traj.to_csv_text(status=True)
    assert "rollmotion simulate: 301 points, status capsized" in result.stderr
    # without --status: the plain CSV, as before
    result = run("simulate", *upset, "--out", str(out))
    assert out.read_text() == traj.to_csv_text() and "#" not in out.read_text()
    np.testing.assert_array_equal(pd.read_csv(out)["t"].to_numpy(), traj.t)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", "--c1", "1", "--t-end", "1", "--dt", "-0.5"], "dt = -0.5"),
        (["simulate", "--c1", "nan", "--t-end", "1", "--dt", "0.1"], "c1 = nan: must be finite"),
        (["simulate", "--c1", "1", "--dt", "0.1"], "--t-end is required"),
        (["simulate", "--t-end", "1", "--dt", "0.1"], "--c1 is required"),
        (["simulate", "--config", "missing.toml"], "missing.toml"),
        (["simulate", "--c1", "abc"], "invalid float value: 'abc'"),
        (["frobnicate"], "invalid choice: 'frobnicate'"),
    ],
)
def test_bad_input_is_one_clear_line(args, message, tmp_path):
    result = run(*args, cwd=tmp_path)
    assert result.returncode != 0
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert message in result.stderr


def test_bad_toml_is_one_clear_line(tmp_path):
    (tmp_path / "bad.toml").write_text("[ship]\nc1 = 1\n")
    result = run("simulate", "--config", "bad.toml", cwd=tmp_path)
    assert result.returncode == 1 and "unknown table [ship]" in result.stderr
    (tmp_path / "broken.toml").write_text("[run\n")
    result = run("simulate", "--config", "broken.toml", cwd=tmp_path)
    assert result.returncode == 1 and "not valid TOML" in result.stderr


@pytest.mark.parametrize("command", [[], ["reproduce"], ["simulate"]])
def test_help_everywhere(command):
    result = run(*command, "--help")
    assert result.returncode == 0 and "usage: rollmotion" in result.stdout


def test_console_script_is_installed():
    from shutil import which

    exe = which("rollmotion")
    if exe is None:
        pytest.skip("the rollmotion script is not on PATH (not installed with pip)")
    result = subprocess.run([exe, "--version"], capture_output=True, text=True, timeout=60)
    assert result.returncode == 0 and result.stdout.startswith("rollmotion ")


# -- hostile input: one line each, never a traceback (issue 8, items 11 and 12) ------------------
FILES = {
    "empty.csv": "",
    "header.csv": "x0,v0\n",
    "ragged.csv": "x0,v0\n0.1,0\n0.2\n",
    "column.csv": "x0,v0,d11\n0.1,0,1\n",
    "cell.csv": "x0,v0\n0.1,abc\n",
    "typo.toml": "[damping]\nlinaer = 0.1\n[restoring]\nc1 = 1\n[run]\nt_end = 1\ndt = 0.1\n",
    "misplaced.toml": "[damping]\nc1 = 1\n",
    "outside.toml": "c1 = 1\n",
    "type.toml": "[restoring]\nc1 = 1\n[run]\nt_end = 1\ndt = 0.1\nkeep_every = 1.5\n",
    "string.toml": "[restoring]\nc1 = '1'\n",
    "table.toml": "[restorin]\nc1 = 1\n",
    "notatable.toml": "damping = 1\n",
}
SHIP = ["--c1", "1", "--c3", "-1", "--t-end", "1", "--dt", "0.1"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["simulate", *SHIP, "--keep-every", "99999999999999999999999"],
         "keep_every = 99999999999999999999999: must be an integer <= 2**64 - 1"),
        (["sweep", *SHIP, "--n", "100000", "100000"],
         "n = (100000, 100000): a grid of 1e+10 states is too large"),
        (["basin", *SHIP, "--n", "100000", "100000"],
         "n = (100000, 100000): a grid of 1e+10 states is too large"),
        (["basin", *SHIP, "--n", "1", "5"], "n = (1, 5): nx = 1: must be an integer >= 2"),
        (["sweep", *SHIP, "--initial", "empty.csv"], "empty.csv: is empty"),
        (["sweep", *SHIP, "--initial", "header.csv"], "header.csv: has a header but no data"),
        (["sweep", *SHIP, "--initial", "ragged.csv"],
         "ragged.csv, line 3: 1 cells, the header has 2"),
        (["sweep", *SHIP, "--initial", "column.csv"],
         "unknown column 'd11'; did you mean d1?"),
        (["sweep", *SHIP, "--initial", "cell.csv"], "cell.csv, line 2: v0 = 'abc': not a number"),
        (["sweep", *SHIP, "--initial", "missing.csv"], "missing.csv: cannot be read"),
        (["simulate", "--config", "typo.toml"],
         "unknown key 'linaer' in [damping]; did you mean linear?"),
        (["simulate", "--config", "misplaced.toml"],
         "unknown key 'c1' in [damping]; c1 belongs in [restoring]"),
        (["simulate", "--config", "outside.toml"],
         "c1 = 1 is outside any table; c1 belongs in [restoring]"),
        (["simulate", "--config", "type.toml"], "[run] keep_every = 1.5: must be an integer"),
        (["simulate", "--config", "string.toml"], "[restoring] c1 = '1': must be a number"),
        (["simulate", "--config", "table.toml"],
         "unknown table [restorin]; did you mean restoring?"),
        (["simulate", "--config", "notatable.toml"], "[damping] must be a table, is 1"),
        (["simulate", "--c1", "1", "--t-end", "1", "--dt", "0.1", "--phase", "0.3"],
         "phase = 0.3: a forcing needs amplitude and frequency together"),
    ],
)  # fmt: skip
def test_hostile_input_is_one_clear_line(args, message, tmp_path):
    for name, text in FILES.items():
        (tmp_path / name).write_text(text)
    result = run(*args, cwd=tmp_path)
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert message in result.stderr
    assert result.stderr.startswith("rollmotion: error: ")


def test_a_warning_is_one_line(tmp_path):
    # a store block that cannot be read is computed again, with one line of warning
    store = tmp_path / "store"
    args = ["sweep", *SHIP, "--n", "5", "5", "--store", str(store)]
    assert run(*args).returncode == 0
    (store / "block-000000.npz").write_bytes(b"")
    result = run(*args)
    assert result.returncode == 0, result.stderr
    warning = [line for line in result.stderr.splitlines() if "warning" in line]
    assert len(warning) == 1 and warning[0].startswith("rollmotion: warning: store = ")
    assert "block-000000.npz is unreadable" in warning[0]


def test_the_toml_schema_knows_every_option_and_takes_new_tables_in_one_line(tmp_path):
    from rollmotion.cli import _common

    for table, key, *_ in (*_common.COEFFICIENT_OPTIONS.values(), *_common.RUN_OPTIONS.values()):
        assert key in _common._keys(_common.TOML_SCHEMA[table]), (table, key)
    schema = {
        **_common.TOML_SCHEMA,
        "parametric": {"amplitude": float, "frequency": float},  # a table
        "waves": ({"amplitude": [float]}, [{"amplitude": float}]),  # a table or [[waves]]
        "data": {"gz_table": str, "columns": [str], "deg": bool},
    }
    path = tmp_path / "ship.toml"
    path.write_text(
        "[parametric]\namplitude = 0.3\nfrequency = 1\n[[waves]]\namplitude = 0.1\n"
        "[[waves]]\namplitude = 0.2\n[data]\ngz_table = 'gz.csv'\ncolumns = ['a', 'b']\n"
        "deg = true\n"
    )
    assert _common.read_toml(path, schema)["waves"][1]["amplitude"] == 0.2
    for text, message in [
        ("[[waves]]\namplitud = 0.1\n", "unknown key 'amplitud' in [waves[0]]; did you mean"),
        ("[waves]\namplitude = [0.1, 'x']\n", "[waves] amplitude[1] = 'x': must be a number"),
        ("[data]\ncolumns = 'a'\n", "[data] columns = 'a': must be an array"),
        ("[data]\ndeg = 1\n", "[data] deg = 1: must be true or false"),
        ("[parametric]\nfrequency = true\n", "[parametric] frequency = True: must be a number"),
    ]:
        path.write_text(text)
        with pytest.raises(_common.CommandError) as err:
            _common.read_toml(path, schema)
        assert message in str(err.value)
