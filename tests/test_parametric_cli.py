"""``rollmotion chart`` and ``rollmotion parametric``, run as a user runs them: in a subprocess."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import rollmotion as rm


def run(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rollmotion", *args], capture_output=True,
                          text=True, timeout=300, cwd=cwd, check=False)  # fmt: skip


@pytest.mark.parametrize("command", ["chart", "parametric"])
def test_help(command: str) -> None:
    out = run(command, "--help")
    assert out.returncode == 0 and "--ratio" in out.stdout and "--plot" in out.stdout


def test_chart_writes_the_csv_and_the_thresholds(tmp_path) -> None:
    (tmp_path / "ship.toml").write_text("[damping]\nlinear = 0.02\n[restoring]\nc1 = 0.25\n")
    grid = ("--ratio", "1.5", "2.5", "5", "--amplitude-range", "0", "0.5", "11")
    out = run("chart", "--config", "ship.toml", *grid, "--out", "chart.csv", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    rows = dict(line.split(",") for line in out.stdout.splitlines()[2:])
    model = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25))
    chart = rm.stability_chart(model, np.linspace(1.5, 2.5, 5), np.linspace(0, 0.5, 11))
    assert float(rows["2.0"]) == chart.threshold[2]
    lines = (tmp_path / "chart.csv").read_text().splitlines()
    assert len(lines) == 56 and lines[0].startswith("frequency_ratio,amplitude,multiplier")


def test_parametric_writes_the_map_and_the_plot(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    out = run("parametric", "--c1", "0.25", "--c3", "-0.1", "--d1", "0.02", "--ratio", "1.6",
              "2.4", "5", "--amplitude-range", "0", "0.4", "3", "--x0", "0.01", "0.5",
              "--t-end", "200", "--dt", "0.1", "--settle", "100", "--capsize-angle", "1.4",
              "--out", "map.csv", "--plot", "map.png", cwd=tmp_path)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "2 disturbances x 3 amplitudes x 5 ratios" in out.stdout
    assert len((tmp_path / "map.csv").read_text().splitlines()) == 31
    assert (tmp_path / "map.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["chart", "--c1", "0.25", "--ratio", "1", "2", "0"],
            "N must be an integer from 1 to 67108864",
        ),
        (["chart", "--c1", "0.25", "--ratio", "2", "1", "3"], "must be strictly increasing"),
        (["chart", "--d1", "0.1"], "--c1 is required"),
        # 1e9 columns: a loop over them ran for hours
        (["chart", "--c1", "0.25", "--ratio", "0.5", "3", "1e9"], "N must be an integer from 1"),
        (["parametric", "--c1", "0.25", "--t-end", "10", "--dt", "0"], "dt = 0.0"),
        (
            ["parametric", "--c1", "0.25", "--t-end", "10", "--dt", "0.1", "--settle", "20"],
            "settle = 20.0",
        ),
    ],
)
def test_bad_input_is_one_line_on_stderr(args: list[str], message: str) -> None:
    out = run(*args)
    assert out.returncode == 1
    assert message in out.stderr and len(out.stderr.strip().splitlines()) == 1
