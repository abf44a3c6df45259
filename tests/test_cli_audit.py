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


# -- item 11: a TOML file that is not UTF-8 -----------------------------------------------------
def test_a_toml_file_that_is_not_utf8_is_one_line_naming_it(tmp_path):
    (tmp_path / "b.toml").write_bytes(b"\xff\xfe[restoring]\n")
    result = run("simulate", "--config", "b.toml", "--t-end", "1", "--dt", "0.1", cwd=tmp_path)
    one_error_line(result, "--config b.toml: not UTF-8 text (byte 0xff at position 0)")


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
