"""The command line's audit fixes (core-cli items 5, 6, 7, 11, 12, 13), run as a user runs it:
in a subprocess through ``python -m rollmotion`` (:func:`rollmotion.cli.main`), each run equal to
the same call through the API, bit for bit.
"""

from __future__ import annotations

import re
import subprocess
import sys

import numpy as np
import pytest

import rollmotion as rm


def run(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rollmotion", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300, check=False)  # fmt: skip


def columns(text: str) -> dict[str, np.ndarray]:
    lines = text.splitlines()
    values = np.array([[float(c) for c in line.split(",")] for line in lines[1:]])
    return {name: values[:, k] for k, name in enumerate(lines[0].split(","))}


def one_error_line(result: subprocess.CompletedProcess[str], message: str) -> None:
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert result.stderr.startswith("rollmotion: error: ")
    assert message in result.stderr, result.stderr


# -- item 5: a negative number in any float notation is a value, not an option ----------------
@pytest.mark.parametrize("c3", ["-0.3948e-2", "-1E-3", "-.5", "-5.", "-3.948E+0", "-2"])
def test_negative_numbers_in_exponent_notation_are_values(c3):
    result = run("simulate", "--c1", "0.3948", "--c3", c3, "--x0", "-.3", "--v0", "-1e-1",
                 "--t-end", "2", "--dt", "0.5")  # fmt: skip
    assert result.returncode == 0, result.stderr
    model = rm.RollModel(rm.Damping(), rm.Restoring(0.3948, float(c3)))
    traj = rm.simulate(model, -0.3, -0.1, t_end=2.0, dt=0.5)
    got = columns(result.stdout)
    np.testing.assert_array_equal(got["x"], traj.x)
    np.testing.assert_array_equal(got["v"], traj.v)
    assert got["x"][0] == -0.3 and got["v"][0] == -0.1


def test_negative_exponents_in_pairs_of_values(tmp_path):
    out = tmp_path / "s.csv"
    result = run("sweep", "--c1", "1", "--c3", "-1", "--x-range", "-1e-1", "1E-1", "--v-range",
                 "-2.5e-2", "-1e-2", "--n", "3", "2", "--t-end", "1", "--dt", "0.1",
                 "--out", str(out))  # fmt: skip
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    np.testing.assert_array_equal(data["x0"], [-0.1, 0.0, 0.1, -0.1, 0.0, 0.1])
    np.testing.assert_array_equal(data["v0"], [-0.025] * 3 + [-0.01] * 3)


def test_a_negative_infinity_is_refused_by_name_not_taken_for_an_option():
    result = run("simulate", "--c1", "1", "--c3", "-inf", "--t-end", "1", "--dt", "0.5")
    one_error_line(result, "c3 = -inf: must be finite")


# -- item 6: sweep and basin use [run] t_end, dt, capsize_angle; options win -------------------
SHIP = "[damping]\nlinear = 0.1\n[restoring]\nc1 = 1.0\nc3 = -1.0\n"
MODEL = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, -1.0))  # angle of vanishing stability 1
GRID = ["--x-range", "-0.9", "0.9", "--v-range", "-0.4", "0.4", "--n", "7", "5"]


def test_sweep_uses_the_files_run_table_and_options_win(tmp_path):
    (tmp_path / "ship.toml").write_text(
        SHIP + "[run]\nt_end = 20\ndt = 0.05\ncapsize_angle = 0.5\n"
    )
    result = run("sweep", "--config", "ship.toml", *GRID, "--out", "file.csv", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(tmp_path / "file.csv", delimiter=",", names=True)
    expected = rm.sweep(MODEL, data["x0"], data["v0"], t_end=20.0, dt=0.05, capsize_angle=0.5)
    np.testing.assert_array_equal(data["status"], expected.status)
    np.testing.assert_array_equal(data["max_abs_x"], expected.max_abs_x)
    # every state past 0.5 rad counts as capsized at t = 0: 4 of the 7 angles, 20 states
    beyond = np.abs(data["x0"]) > 0.5
    assert beyond.sum() == 20 and (data["status"][beyond] == 1).all()
    assert (data["t_capsize"][beyond] == 0.0).all()
    capsized = int((data["status"] == 1).sum())
    assert f"35 trajectories, {capsized} capsized" in result.stderr
    # the options win over the file: the angle of vanishing stability (1 rad), 10 s
    result = run("sweep", "--config", "ship.toml", *GRID, "--capsize-angle", "1", "--t-end", "10",
                 "--out", "options.csv", cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(tmp_path / "options.csv", delimiter=",", names=True)
    expected = rm.sweep(MODEL, data["x0"], data["v0"], t_end=10.0, dt=0.05, capsize_angle=1.0)
    np.testing.assert_array_equal(data["status"], expected.status)
    np.testing.assert_array_equal(data["max_abs_x"], expected.max_abs_x)
    assert int((data["status"] == 1).sum()) < capsized  # 0.6 rad at rest is safe under 1 rad
    assert f"35 trajectories, {int((data['status'] == 1).sum())} capsized" in result.stderr


def test_basin_uses_the_files_capsize_angle_and_the_option_wins(tmp_path):
    forced = SHIP + "[forcing]\namplitude = 0.05\nfrequency = 0.85\n"
    (tmp_path / "ship.toml").write_text(
        forced + "[run]\nt_end = 10\ndt = 0.1\ncapsize_angle = 0.5\n"
    )
    model = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, -1.0), rm.Harmonic(0.05, 0.85))
    ranges = ((-1.2, 1.2), (-1.0, 1.0))
    grid = ["--x-range", "-1.2", "1.2", "--v-range", "-1", "1", "--n", "9", "9"]
    for extra, angle in (([], 0.5), (["--capsize-angle", "0.9"], 0.9)):
        result = run("basin", "--config", "ship.toml", *grid, *extra, cwd=tmp_path)
        assert result.returncode == 0, result.stderr
        basin = rm.safe_basin(model, *ranges, n=(9, 9), t_end=10.0, dt=0.1, capsize_angle=angle)
        assert f"safe {basin.safe_fraction:.3f}, t_end = 10 s, capsize_angle = {angle:g})" in (
            result.stdout
        )
        assert f"integrity {basin.integrity:.4f}" in result.stdout
    # the file's 0.5 rad capsizes more of the grid than the option's 0.9 rad
    wide = rm.safe_basin(model, *ranges, n=(9, 9), t_end=10.0, dt=0.1, capsize_angle=0.9)
    narrow = rm.safe_basin(model, *ranges, n=(9, 9), t_end=10.0, dt=0.1, capsize_angle=0.5)
    assert narrow.safe_fraction < wide.safe_fraction


@pytest.mark.parametrize("command", ["sweep", "basin"])
def test_a_grid_command_without_t_end_and_dt_says_where_to_give_them(command, tmp_path):
    (tmp_path / "ship.toml").write_text(SHIP + "[run]\ndt = 0.1\n")
    result = run(command, "--config", "ship.toml", *GRID, cwd=tmp_path)
    one_error_line(result, "--t-end is required (or [run] t_end in --config)")


@pytest.mark.parametrize(
    ("command", "table", "message"),
    [
        (["sweep", *GRID], "[initial]\nx0 = 0.3\n",
         "[initial] x0 = 0.3: rollmotion sweep does not use it (it reads [run] t_end, dt, "
         "capsize_angle from the file"),
        (["basin", *GRID, "--t-end", "1", "--dt", "0.1"], "[run]\nkeep_every = 10\n",
         "[run] keep_every = 10: rollmotion basin does not use it"),
        (["chart", "--ratio", "1", "3", "3"], "[run]\ncapsize_angle = 0.8\n",
         "[run] capsize_angle = 0.8: rollmotion chart does not use it (it reads no [initial] or "
         "[run] key"),
        (["response", "--range", "0.5", "1"], "[initial]\nv0 = 0.1\n",
         "[initial] v0 = 0.1: rollmotion response does not use it (it reads [run] t_end, dt"),
        (["parametric", "--t-end", "1", "--dt", "0.1"], "[run]\nkeep_every = 2\n",
         "[run] keep_every = 2: rollmotion parametric does not use it (it reads [initial] x0, "
         "v0 and [run] t_end, dt, capsize_angle"),
    ],
)  # fmt: skip
def test_a_run_key_a_command_does_not_use_is_refused(command, table, message, tmp_path):
    (tmp_path / "ship.toml").write_text(SHIP + table)
    one_error_line(run(*command, "--config", "ship.toml", cwd=tmp_path), message)


def test_parametric_uses_the_files_initial_and_run_tables(tmp_path):
    (tmp_path / "ship.toml").write_text(
        "[damping]\nlinear = 0.02\n[restoring]\nc1 = 0.25\nc3 = -0.1\n[initial]\nx0 = 0.5\n"
        "v0 = 0.01\n[run]\nt_end = 60\ndt = 0.1\ncapsize_angle = 1.2\n"
    )
    grid = ["--ratio", "1.8", "2.2", "3", "--amplitude-range", "0.2", "0.4", "2"]
    result = run("parametric", "--config", "ship.toml", *grid, "--dt", "0.2", "--out", "map.csv",
                 cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    model = rm.RollModel(rm.Damping(0.02), rm.Restoring(0.25, -0.1))
    expected = rm.parametric_roll(model, np.linspace(1.8, 2.2, 3), np.linspace(0.2, 0.4, 2),
                                  x0=0.5, v0=0.01, t_end=60.0, dt=0.2,
                                  capsize_angle=1.2)  # fmt: skip
    assert repr(expected) in result.stdout
    expected.to_csv(tmp_path / "api.csv")
    assert (tmp_path / "map.csv").read_text() == (tmp_path / "api.csv").read_text()


# -- item 7: a model without a safe well: the basin is printed and plotted, integrity n/a -------
HARDENING = ["--c1", "1", "--c3", "1", "--d1", "0.1", "--amplitude", "0.05", "--frequency", "0.85",
             "--x-range", "-1", "1", "--v-range", "-1", "1", "--capsize-angle", "0.8",
             "--n", "11", "11", "--t-end", "10", "--dt", "0.1"]  # fmt: skip


SHIP_OPTIONS = ["--d1", "0.1", "--c1", "1", "--c3", "-1", "--amplitude", "0.05", "--frequency",
                "0.85"]  # fmt: skip


def test_basin_of_a_model_without_a_safe_well_prints_and_plots(tmp_path):
    pytest.importorskip("matplotlib")
    result = run("basin", *HARDENING, "--plot", "b.png", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    model = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, 1.0), rm.Harmonic(0.05, 0.85))
    basin = rm.safe_basin(model, (-1, 1), (-1, 1), n=(11, 11), t_end=10.0, dt=0.1,
                          capsize_angle=0.8)  # fmt: skip
    assert 0 < basin.safe_fraction < 1
    assert f"safe {basin.safe_fraction:.3f}" in result.stdout
    assert "integrity n/a (no safe well: the model has no angle of vanishing stability)" in (
        result.stdout
    )
    assert (tmp_path / "b.png").stat().st_size > 5000
    assert "wrote b.png" in result.stderr


def test_basin_whose_grid_misses_the_safe_well_says_so():
    result = run("basin", *SHIP_OPTIONS, "--x-range", "1.5", "2", "--v-range", "1.5", "2",
                 "--n", "3", "3", "--t-end", "1", "--dt", "0.1")  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert "integrity n/a (no grid point lies in the safe well" in result.stdout


# -- item 11: a TOML file that is not UTF-8 -----------------------------------------------------
def test_a_toml_file_that_is_not_utf8_is_one_line_naming_it(tmp_path):
    (tmp_path / "b.toml").write_bytes(b"\xff\xfe[restoring]\n")
    result = run("simulate", "--config", "b.toml", "--t-end", "1", "--dt", "0.1", cwd=tmp_path)
    one_error_line(result, "--config b.toml: not UTF-8 text (byte 0xff at position 0)")


# -- item 12: simulate to standard output says why a run stopped --------------------------------
@pytest.mark.parametrize(
    ("options", "c3", "x0", "v0", "angle", "status"),
    [
        (["--c3", "-1", "--x0", "0.9", "--v0", "0.6", "--capsize-angle", "1"], -1.0, 0.9, 0.6,
         1.0, "capsized"),
        (["--c3", "1", "--x0", "1e100"], 1.0, 1e100, 0.0, None, "non_finite"),
    ],
)  # fmt: skip
def test_simulate_to_stdout_reports_a_run_that_stopped(options, c3, x0, v0, angle, status,
                                                       tmp_path):  # fmt: skip
    model = rm.RollModel(rm.Damping(), rm.Restoring(1.0, c3))
    traj = rm.simulate(model, x0, v0, t_end=10.0, dt=0.1, capsize_angle=angle)
    assert traj.status.value == status
    args = ["simulate", "--c1", "1", *options, "--t-end", "10", "--dt", "0.1"]
    result = run(*args)
    assert result.returncode == 0, result.stderr
    assert len(result.stdout.splitlines()) == 1 + len(traj)  # the CSV is still all there
    line = f"{len(traj)} points, status {status} at t = {traj.t_status:g} s"
    assert result.stderr.startswith(f"rollmotion simulate: {line} (")
    assert len(result.stderr.splitlines()) == 1
    # the same status line, and the same exit code, as with --out
    written = run(*args, "--out", str(tmp_path / "t.csv"))
    assert written.returncode == result.returncode
    assert f"wrote {tmp_path / 't.csv'}: {line} (" in written.stderr


def test_simulate_names_the_option_to_check_when_the_state_overflows():
    # review 19, F17: the command line said "check dt" (the API's word) instead of its option
    args = ["simulate", "--c1", "1", "--c3", "1", "--x0", "1e100", "--t-end", "10", "--dt", "0.1"]
    result = run(*args)
    assert result.returncode == 0, result.stderr
    assert result.stderr.rstrip().endswith("(the state overflowed; check --dt and the model)")
    # the file's line is Trajectory.to_csv's, as in Python
    line = "# status: non_finite (the state overflowed; check dt and the model)"
    assert line in run(*args, "--status").stdout.splitlines()


def test_simulate_to_stdout_reports_leaving_the_gz_table(tmp_path):
    (tmp_path / "gz.csv").write_text("angle,gz\n0,0\n20,0.38\n40,0.6\n60,0.3\n80,-0.2\n")
    (tmp_path / "gz.toml").write_text(
        "[restoring]\ngz_table = 'gz.csv'\nunits = 'deg'\nnatural_frequency = 0.5\n"
    )
    result = run("simulate", "--config", "gz.toml", "--x0", "1.5", "--t-end", "1", "--dt", "0.1",
                 "--capsize-angle", "10", cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert np.isnan(columns(result.stdout)["a"][0])  # x0 = 1.5 rad is past the table's 80 deg
    stopped = "1 points, status out_of_range at t = 0 s (a step left the GZ table's angles"
    assert stopped in result.stderr


def test_simulate_to_stdout_is_quiet_when_the_run_completes():
    result = run("simulate", "--c1", "1", "--x0", "0.1", "--t-end", "1", "--dt", "0.1")
    assert result.returncode == 0 and result.stderr == ""


# -- item 13: every coefficient option states its unit in --help --------------------------------
UNITS = {
    "--d1": "(1/s)", "--d2": "(1/rad)", "--d3": "(s/rad^2)", "--s2": "(1/rad)",
    "--c1": "(1/s^2)", "--c3": "(1/(s^2 rad^2))", "--c5": "(1/(s^2 rad^4))",
    "--amplitude": "(rad/s^2)", "--frequency": "(rad/s)", "--phase": "(rad)",
    "--parametric-amplitude": "(dimensionless)", "--parametric-frequency": "(rad/s)",
    "--parametric-phase": "(rad)",
}  # fmt: skip


@pytest.mark.parametrize("command", ["simulate", "sweep", "basin"])
def test_help_gives_the_unit_of_every_coefficient(command):
    result = run(command, "--help")
    assert result.returncode == 0
    text = " ".join(result.stdout.partition("options:")[2].split())
    for option, unit in UNITS.items():
        found = re.search(rf"{re.escape(option)} \S+ (.*?)(?= --|$)", text)
        assert found is not None, option
        assert unit in found.group(1), (option, found.group(1))


def test_the_csv_readers_skip_comment_lines_and_count_lines_of_the_file(tmp_path):
    # review: read_decay skips the "#" lines rollmotion writes, the CLI's readers did not, and
    # the gz_table reader numbered the lines after dropping blank ones
    (tmp_path / "gz.csv").write_text(
        "angle,gz\n# units: angle deg, gz m\n0,0\n\n10,0.17\n20,0.36\n30,x\n"
    )
    (tmp_path / "ship.toml").write_text(
        '[damping]\nlinear = 0.02\n[restoring]\ngz_table = "gz.csv"\nunits = "deg"\n'
        "natural_period = 12.0\n"
    )
    result = run("simulate", "--config", "ship.toml", "--t-end", "1", "--dt", "0.5", cwd=tmp_path)
    assert result.returncode != 0
    assert "line 7, gz = 'x': not a number" in result.stderr
    (tmp_path / "init.csv").write_text("x0,v0\n# two states\n0.1,0\n0.2,0\n")
    result = run("sweep", "--c1", "1", "--initial", "init.csv", "--t-end", "1", "--dt", "0.5",
                 cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr


# -- review 22 (store): an output that cannot be kept is refused before the run ----------------
@pytest.mark.parametrize(
    ("options", "message"),
    [
        (["--out", "{d}/typo/x.csv"], "--out {d}/typo/x.csv: its folder {d}/typo does not exist"),
        (["--out", "{d}"], "--out {d}: is a folder; give a file's name in it"),
        (
            ["--initial", "{d}/states.csv", "--out", "{d}/states.csv"],
            "--out {d}/states.csv: is also --initial (an input): writing it would replace that "
            "file",
        ),
        (["--out", "{d}/ship.toml"], "--out {d}/ship.toml: is also --config (an input)"),
    ],
)
def test_an_output_that_cannot_be_kept_is_refused_before_the_run(
    tmp_path, monkeypatch, capsys, options, message
):
    """`sweep --out /typo/x.csv` computed every trajectory, then failed; `--initial s.csv --out
    s.csv` replaced the states and their coefficients with the summaries."""
    from rollmotion import cli
    from rollmotion.cli import sweep as sweep_command

    states = tmp_path / "states.csv"
    states.write_text("x0,v0,d1\n0.1,0,0.05\n0.2,0,0.07\n")
    config = tmp_path / "ship.toml"
    config.write_text("[restoring]\nc1 = 1.0\nc3 = -1.0\n[run]\nt_end = 20.0\ndt = 0.05\n")
    kept = {p: p.read_bytes() for p in (states, config)}
    monkeypatch.setattr(sweep_command, "_sweep", lambda args: pytest.fail("ran"))
    given = [o.format(d=tmp_path) for o in options]
    assert cli.main(["sweep", "--config", str(config), *given]) == 1
    err = capsys.readouterr().err
    assert err.startswith("rollmotion: error: ") and message.format(d=tmp_path) in err, err
    assert {p: p.read_bytes() for p in kept} == kept


def test_two_outputs_on_one_file_are_refused_before_the_run(tmp_path, monkeypatch, capsys):
    from rollmotion import cli
    from rollmotion.cli import chart as chart_command

    monkeypatch.setattr(chart_command, "_chart", lambda args: pytest.fail("ran"))
    target = tmp_path / "chart.svg"
    assert cli.main(["chart", "--c1", "1", "--out", str(target), "--plot", str(target)]) == 1
    err = capsys.readouterr().err
    assert f"--plot {target}: is also --out (another output): writing it would" in err, err
    assert not target.exists()


def test_a_command_with_its_outputs_in_order_still_writes_them(tmp_path):
    out = tmp_path / "s.csv"
    result = run("sweep", "--c1", "1", "--c3", "-1", "--t-end", "5", "--dt", "0.05",
                 "--n", "3", "3", "--out", str(out))  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert out.read_text().startswith("x0,v0,status,")
    assert [p.name for p in tmp_path.iterdir()] == ["s.csv"]  # no check file left behind
