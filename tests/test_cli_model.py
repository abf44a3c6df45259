"""The model terms of the command line and its TOML file ([restoring] gz_table, [parametric],
[[forcing]]), run in subprocesses: each run equals the same model through the API, bit for bit,
and each bad file or mix of options is one clear line on stderr with a non-zero exit.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import rollmotion as rm

ANGLE_DEG = [0, 10, 20, 30, 40, 50, 60, 70, 80]
GZ = [0, 0.18, 0.38, 0.55, 0.60, 0.50, 0.30, 0.05, -0.2]
RUN = "[initial]\nx0 = 0.3\n[run]\nt_end = 20\ndt = 0.01\nkeep_every = 50\n"


def run(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rollmotion", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300)  # fmt: skip


def write_gz(folder, name="gz.csv", header="heel_deg,gz_m"):
    rows = [header] + [f"{a},{g}" for a, g in zip(ANGLE_DEG, GZ)]
    (folder / name).write_text("\n".join(rows) + "\n")


def columns(stdout: str) -> dict[str, np.ndarray]:
    lines = stdout.splitlines()
    names = lines[0].split(",")
    values = np.array([[float(c) for c in line.split(",")] for line in lines[1:]])
    return {name: values[:, k] for k, name in enumerate(names)}


def test_gz_table_parametric_and_components_equal_the_api(tmp_path):
    (tmp_path / "tables").mkdir()
    write_gz(tmp_path / "tables")
    (tmp_path / "ship.toml").write_text(
        "[damping]\nlinear = 0.02\nquadratic = 0.1\n"
        "[restoring]\ngz_table = 'tables/gz.csv'\nangle_column = 'heel_deg'\n"
        "gz_column = 'gz_m'\nunits = 'deg'\nnatural_period = 12.0\ngm = 1.0\n"
        "[parametric]\namplitude = 0.3\nfrequency = 1.0\n"
        "[[forcing]]\namplitude = 0.02\nfrequency = 0.5\n"
        "[[forcing]]\namplitude = 0.01\nfrequency = 0.7\nphase = 1.0\n" + RUN
    )
    # run from another folder: the table's path is relative to the TOML file
    result = run("simulate", "--config", str(tmp_path / "ship.toml"), "--parametric-phase", "0.5")
    assert result.returncode == 0, result.stderr
    restoring = rm.Restoring.from_gz(ANGLE_DEG, GZ, natural_period=12.0, gm=1.0, units="deg")
    model = rm.RollModel(rm.Damping(0.02, 0.1), restoring,
                         rm.Harmonics([0.02, 0.01], [0.5, 0.7], [0.0, 1.0]),
                         rm.Parametric(0.3, 1.0, 0.5))  # fmt: skip
    traj = rm.simulate(model, 0.3, 0.0, t_end=20.0, dt=0.01, keep_every=50)
    got = columns(result.stdout)
    np.testing.assert_array_equal(got["t"], traj.t)
    np.testing.assert_array_equal(got["x"], traj.x)
    np.testing.assert_array_equal(got["restoring"], traj.restoring)


def test_one_forcing_table_and_parametric_options(tmp_path):
    (tmp_path / "ship.toml").write_text(
        "[restoring]\nc1 = 1.0\nc3 = -0.2\n[forcing]\namplitude = 0.05\nfrequency = 0.9\n" + RUN
    )
    result = run("simulate", "--config", "ship.toml", "--parametric-amplitude", "0.2",
                 "--parametric-frequency", "2.0", cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    model = rm.RollModel(rm.Damping(), rm.Restoring(1.0, -0.2), rm.Harmonic(0.05, 0.9),
                         rm.Parametric(0.2, 2.0))  # fmt: skip
    traj = rm.simulate(model, 0.3, 0.0, t_end=20.0, dt=0.01, keep_every=50)
    np.testing.assert_array_equal(columns(result.stdout)["x"], traj.x)


def test_sweep_with_a_gz_table_ends_out_of_range_beyond_the_table(tmp_path):
    write_gz(tmp_path, header="angle,gz")
    (tmp_path / "ship.toml").write_text(
        "[damping]\nlinear = 0.02\n[restoring]\ngz_table = 'gz.csv'\nunits = 'deg'\n"
        "natural_frequency = 0.5\n"
    )
    out = tmp_path / "summary.csv"
    result = run("sweep", "--config", "ship.toml", "--x-range", "0", "1.3", "--v-range", "0",
                 "0.1", "--n", "5", "2", "--t-end", "40", "--dt", "0.05", "--capsize-angle", "10",
                 "--out", str(out), cwd=tmp_path)  # fmt: skip
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    model = rm.RollModel(rm.Damping(0.02), rm.Restoring.from_gz(
        ANGLE_DEG, GZ, natural_frequency=0.5, units="deg"))  # fmt: skip
    expected = rm.sweep(model, data["x0"], data["v0"], t_end=40.0, dt=0.05, capsize_angle=10.0)
    np.testing.assert_array_equal(data["status"], expected.status)
    np.testing.assert_array_equal(data["max_abs_x"], expected.max_abs_x)
    assert 3 in data["status"]  # x0 = 1.3 rad is past the table's 80 deg: OUT_OF_RANGE


BAD_FILES = {
    "both.toml": "[restoring]\ngz_table = 'gz.csv'\nc1 = 1\nnatural_frequency = 0.5\n" + RUN,
    "nofile.toml": "[restoring]\ngz_table = 'absent.csv'\nnatural_frequency = 0.5\n" + RUN,
    "column.toml": "[restoring]\ngz_table = 'gz.csv'\ngz_column = 'GZ'\n"
    "natural_frequency = 0.5\n" + RUN,
    "cell.toml": "[restoring]\ngz_table = 'text.csv'\nnatural_frequency = 0.5\n" + RUN,
    "table.toml": "[restoring]\ngz_table = 'shifted.csv'\nnatural_frequency = 0.5\n" + RUN,
    "stray.toml": "[restoring]\nc1 = 1\nnatural_period = 10\n" + RUN,
    "neither.toml": "[restoring]\ngz_table = 'gz.csv'\n" + RUN,
    "component.toml": "[restoring]\nc1 = 1\n[[forcing]]\namplitude = 0.1\n" + RUN,
    "typo.toml": "[restoring]\nc1 = 1\n[parametric]\namplitud = 0.1\nfrequency = 1\n" + RUN,
    "lone.toml": "[restoring]\nc1 = 1\n[parametric]\namplitude = 0.1\n" + RUN,
    "ftype.toml": "[restoring]\nc1 = 1\n[[forcing]]\namplitude = 'x'\nfrequency = 1\n" + RUN,
    # review 23: TOML's nan and inf were refused by a flat name the file does not use ("d1 = nan")
    "nan.toml": "[damping]\nlinear = nan\n[restoring]\nc1 = 1\n" + RUN,
    "inf.toml": "[restoring]\nc1 = 1\n[initial]\nx0 = inf\n[run]\nt_end = 2\ndt = 0.1\n",
    "big.toml": "[restoring]\nc1 = 1" + "0" * 400 + "\n" + RUN,
    "periods.toml": "[restoring]\ngz_table = 'gz.csv'\nnatural_frequency = 0.5\n"
    "natural_period = 10\n" + RUN,
    "units.toml": "[restoring]\ngz_table = 'gz.csv'\nunits = 'degrees'\nnatural_frequency = 0.5\n"
    + RUN,
    # a header naming gz twice took the first; a row with a cell more than the header, silently
    "dup.toml": "[restoring]\ngz_table = 'dup.csv'\nnatural_frequency = 0.5\n" + RUN,
    "extra.toml": "[restoring]\ngz_table = 'extra.csv'\nnatural_frequency = 0.5\n" + RUN,
    "empty.toml": "[restoring]\ngz_table = ''\nnatural_frequency = 0.5\n" + RUN,
}


@pytest.mark.parametrize(
    ("config", "extra", "message"),
    [
        ("both.toml", [], "[restoring] gz_table and c1: give a GZ table or polynomial"),
        ("nofile.toml", [], "absent.csv'"),
        ("column.toml", [], "no column 'GZ' (columns: angle, gz; set angle_column"),
        ("cell.toml", [], "line 3, gz = 'abc': not a number"),
        ("table.toml", [], "gz[0] = 0.1: must be 0"),
        ("stray.toml", [], "[restoring] natural_period: only with gz_table"),
        ("neither.toml", [], "natural_frequency and natural_period: give exactly one"),
        ("component.toml", [], "[forcing[0]]: every [[forcing]] component needs amplitude"),
        ("typo.toml", [], "unknown key 'amplitud' in [parametric]; did you mean amplitude?"),
        ("lone.toml", [], "parametric_amplitude"),
        ("ftype.toml", [], "[forcing[0]] amplitude = 'x': must be a number"),
        ("gz.toml", ["--c3", "-0.1"], "[restoring] gz_table and c3"),
        ("components.toml", ["--amplitude", "0.1"], "--amplitude: [[forcing]] gives 2 components"),
        ("nan.toml", [], "--config nan.toml: [damping] linear = nan: must be a finite number"),
        ("inf.toml", [], "--config inf.toml: [initial] x0 = inf: must be a finite number"),
        (
            "big.toml",
            [],
            "[restoring] c1 = 1.000000e+400 (an integer of 401 digits): must be a finite number",
        ),
        (
            "periods.toml",
            [],
            "[restoring] natural_frequency = 0.5 and natural_period = 10: give one of them",
        ),
        ("units.toml", [], "[restoring] gz_table = 'gz.csv': units = 'degrees': must be 'rad'"),
        ("dup.toml", [], "'dup.csv': column 'gz' appears 2 times in the header (angle, gz, gz)"),
        ("extra.toml", [], "'extra.csv': line 3: 3 cells, the header has 2"),
        ("empty.toml", [], "[restoring] gz_table = '': must name a CSV file"),
    ],
)
def test_bad_model_files_are_one_clear_line(tmp_path, config, extra, message):
    (tmp_path / "gz.csv").write_text("angle,gz\n0,0\n0.3,0.1\n0.6,0.15\n")
    (tmp_path / "text.csv").write_text("angle,gz\n0,0\n0.3,abc\n0.6,0.15\n")
    (tmp_path / "shifted.csv").write_text("angle,gz\n0,0.1\n0.3,0.1\n0.6,0.15\n")
    (tmp_path / "dup.csv").write_text("angle,gz,gz\n0,0,0\n0.3,0.1,0.2\n0.6,0.15,0.3\n")
    (tmp_path / "extra.csv").write_text("angle,gz\n0,0\n0.3,0.1,0.2\n0.6,0.15\n")
    (tmp_path / "gz.toml").write_text(
        "[restoring]\ngz_table = 'gz.csv'\nnatural_frequency = 0.5\n" + RUN
    )
    (tmp_path / "components.toml").write_text(
        "[restoring]\nc1 = 1\n[[forcing]]\namplitude = 0.1\nfrequency = 1\n"
        "[[forcing]]\namplitude = 0.1\nfrequency = 2\n" + RUN
    )
    for name, text in BAD_FILES.items():
        (tmp_path / name).write_text(text)
    result = run("simulate", "--config", config, *extra, cwd=tmp_path)
    assert result.returncode != 0
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert message in result.stderr, result.stderr
