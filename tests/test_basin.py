"""Safe basins and integrity curves; the classic check on the softening ship
x'' + 0.1x' + x - x³ = F·cos(0.85t), Melnikov threshold F_M ≈ 0.081."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rollmotion as rm
from rollmotion.basin import in_safe_well, melnikov_threshold
from rollmotion.cli import main

SHIP = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0), rm.Harmonic(0.0, 0.85))


def test_melnikov_threshold_value() -> None:
    expected = 0.1 * (2 / 3) * np.sinh(0.85 * np.pi / np.sqrt(2)) / (0.85 * np.pi)
    assert melnikov_threshold(0.1, 0.85) == pytest.approx(expected, rel=1e-15)
    assert 0.080 < expected < 0.081


def test_integrity_is_whole_below_the_melnikov_threshold_and_erodes_above() -> None:
    f_m = melnikov_threshold(0.1, 0.85)
    amplitudes = [0.0, 0.5 * f_m, 0.75 * f_m, 1.5 * f_m, 2.0 * f_m]
    curve = rm.integrity_curve(SHIP, amplitudes, n=(61, 61), t_end=100.0, dt=0.05)
    assert curve.points > 2000
    unforced, half, three_quarters, above, twice = curve.integrity
    assert unforced == 1.0  # every state of the well stays in it (energy decreases)
    assert half > 0.99 and three_quarters > 0.98  # nearly whole below F_M
    assert above < 0.75 and twice < 0.4  # eroded above it (the "Dover cliff")
    assert np.all(np.diff(curve.integrity) <= 1e-12)


def test_safe_basin_grid_matches_sweep_and_well() -> None:
    ship = SHIP.replace(amplitude=0.04)
    basin = rm.safe_basin(ship, (-1.2, 1.2), (-0.9, 0.9), n=(41, 31), t_end=60.0, dt=0.05)
    assert basin.safe.shape == (31, 41) and basin.capsize_angle == 1.0
    # row i is v[i], column k is x[k]
    i, k = 7, 30
    one = rm.simulate(ship, basin.x[k], basin.v[i], t_end=60.0, dt=0.05, capsize_angle=1.0)
    assert basin.safe[i, k] == (not one.capsized)
    assert np.isnan(basin.t_capsize[basin.safe]).all()
    assert (basin.t_capsize[~basin.safe] >= 0).all()
    # states beyond the hilltop capsize, the well's centre survives
    assert not basin.safe[:, 0].any() and basin.safe[15, 20]
    assert basin.integrity > 0.99
    assert in_safe_well(ship, 0.0, 0.0) and not in_safe_well(ship, 0.0, 0.8)


def test_plots_are_written(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    ship = SHIP.replace(amplitude=0.1)
    basin = rm.safe_basin(ship, (-1.2, 1.2), (-0.9, 0.9), n=(30, 30), t_end=30.0, dt=0.05)
    basin.plot(tmp_path / "basin.png")
    curve = rm.integrity_curve(ship, [0.0, 0.1], n=(21, 21), t_end=30.0, dt=0.05)
    curve.plot(tmp_path / "integrity.png")
    for name in ("basin.png", "integrity.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_basin_arguments() -> None:
    with pytest.raises(rm.InvalidArgumentError, match="x_range"):
        rm.safe_basin(SHIP, (1.0, -1.0), (-1, 1), t_end=1.0, dt=0.1)
    with pytest.raises(rm.InvalidArgumentError, match="n = "):
        rm.safe_basin(SHIP, (-1, 1), (-1, 1), n=(1, 5), t_end=1.0, dt=0.1)
    with pytest.raises(rm.InvalidArgumentError, match=r"model\.forcing = None"):
        rm.integrity_curve(rm.RollModel(restoring=rm.Restoring(1.0, -1.0)), [0.1], t_end=1.0,
                           dt=0.1)  # fmt: skip
    hard = rm.RollModel(restoring=rm.Restoring(1.0, 1.0))
    with pytest.raises(rm.InvalidArgumentError, match="no finite angle of vanishing stability"):
        rm.safe_basin(hard, (-1, 1), (-1, 1), t_end=1.0, dt=0.1)


def test_cli_basin_and_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("matplotlib")
    ship = ["--d1", "0.1", "--c1", "1", "--c3", "-1", "--amplitude", "0.04", "--frequency", "0.85"]
    run = ["--t-end", "30", "--dt", "0.05", "--n", "25", "25"]
    assert main(["basin", *ship, *run, "--plot", str(tmp_path / "basin.png")]) == 0
    assert "integrity" in capsys.readouterr().out
    assert (tmp_path / "basin.png").exists()
    initial = tmp_path / "initial.csv"
    initial.write_text("x0,v0,d1\n0.1,0.0,0.1\n0.0,1.5,0.2\n")
    assert main(["sweep", *ship, "--initial", str(initial), "--t-end", "30", "--dt", "0.05",
                 "--out", str(tmp_path / "out.csv")]) == 0  # fmt: skip
    lines = (tmp_path / "out.csv").read_text().splitlines()
    assert lines[0].startswith("x0,v0,status") and len(lines) == 3
    assert lines[1].split(",")[2] == "0" and lines[2].split(",")[2] == "1"
    assert "2 trajectories, 1 capsized" in capsys.readouterr().err
    assert main(["sweep", "--c1", "1", "--t-end", "-1", "--dt", "0.1", "--x-range", "0", "1",
                 "--v-range", "0", "1"]) == 1  # fmt: skip
    assert "t_end = -1" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("damping", "frequency", "match"),
    [
        (0.1, 0.0, r"^frequency = 0.0: must be > 0"),
        (0.1, -1.0, r"^frequency = -1.0: must be > 0"),
        (0.1, math.nan, r"^frequency = nan: must be finite"),
        (math.inf, 0.85, r"^damping = inf: must be finite"),
        (-0.1, 0.85, r"^damping = -0.1: must be >= 0"),
        ("a", 0.85, r"^damping = 'a': must be a real number"),
    ],
)
def test_melnikov_threshold_refuses_what_has_no_threshold(
    damping: object, frequency: object, match: str
) -> None:
    with pytest.raises(rm.InvalidArgumentError, match=match):
        melnikov_threshold(damping, frequency)  # type: ignore[arg-type]


def test_melnikov_threshold_beyond_sinh_range_is_infinite_not_an_overflow() -> None:
    assert melnikov_threshold(0.1, 400.0) == math.inf
    assert melnikov_threshold(0.0, 400.0) == 0.0
    # just below the cut, the closed form itself (sinh(709)/(√2·709) is finite)
    w = 709.0 * math.sqrt(2.0)
    assert melnikov_threshold(0.1, w / math.pi) == pytest.approx(
        0.1 * (2 / 3) * math.sinh(709.0) / w, rel=1e-14
    )


# -- audit fixes (core-cli items 7 and 8) ---------------------------------------------------------
def test_integrity_is_nan_for_a_model_without_a_safe_well() -> None:
    """A hardening ship has no angle of vanishing stability, hence no well: the basin is still
    computed with the capsize angle given, and its integrity is NaN (no error after the sweep).
    """
    hard = SHIP.replace(c3=1.0, amplitude=0.05)
    basin = rm.safe_basin(hard, (-1, 1), (-1, 1), n=(11, 11), t_end=10.0, dt=0.1,
                          capsize_angle=0.8)  # fmt: skip
    assert basin.in_safe_well(0.0, 0.0) is None
    assert math.isnan(basin.integrity)
    # the states beyond 0.8 rad count as capsized at t = 0, those near upright stay up
    assert not basin.safe[:, 0].any() and basin.safe[5, 5]


@pytest.mark.parametrize(
    ("x_range", "match"),
    [
        ((0, 10**400), r"^x_range = .*x_range\[1\] = .*beyond the range of a float"),
        ((-1e308, 1e308), r"^x_range = \(-1e\+308, 1e\+308\): the span high - low is beyond"),
        ((0, math.inf), r"^x_range = \(0, inf\): x_range\[1\] = inf: must be finite"),
        ((0, 1, 2), r"^x_range = \(0, 1, 2\): must be a pair"),
        (None, r"^x_range = None: must be a pair"),
    ],
)
def test_grid_bounds_beyond_a_float_are_refused_by_name(x_range: object, match: str) -> None:
    with pytest.raises(rm.InvalidArgumentError, match=match):
        rm.safe_basin(SHIP, x_range, (-1, 1), n=(5, 5), t_end=1.0, dt=0.1)  # type: ignore[arg-type]


def test_sweep_options_the_functions_set_themselves_are_refused_by_name() -> None:
    ship = SHIP.replace(amplitude=0.05)
    with pytest.raises(rm.InvalidArgumentError, match=r"^params = .*integrity_curve sets params"):
        rm.integrity_curve(ship, [0.1], n=(5, 5), t_end=1.0, dt=0.1, params={"d1": [0.1]})
    with pytest.raises(rm.InvalidArgumentError, match=r"^x0 = 0.1: safe_basin sets x0 itself"):
        rm.safe_basin(ship, (-1, 1), (-1, 1), n=(5, 5), t_end=1.0, dt=0.1, x0=0.1)
    with pytest.raises(rm.InvalidArgumentError, match=r"^treads = 2: not an option of safe_basin"):
        rm.safe_basin(ship, (-1, 1), (-1, 1), n=(5, 5), t_end=1.0, dt=0.1, treads=2)
    # the sweep's own options still pass through
    basin = rm.safe_basin(ship, (-1, 1), (-1, 1), n=(5, 5), t_end=1.0, dt=0.1, threads=1,
                          params={"d1": np.full(25, 0.1)})  # fmt: skip
    assert basin.safe.shape == (5, 5)
