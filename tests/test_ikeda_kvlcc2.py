"""The simplified Ikeda method beside the KVLCC2 model test (shared/data, read in place), and
the ``rollmotion ikeda`` command run as a user runs it."""

from __future__ import annotations

import csv
import math
import subprocess
import sys
import warnings

import numpy as np
import pytest

import rollmotion as rm
from conftest import shared_path

DATA = ("data", "kvlcc2-roll-decay")


def run(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "rollmotion", "ikeda", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def kvlcc2_particulars():
    """Full scale, from model_test_parameters.csv: Cb = V/(Lpp B T), T the mean of TA and TF;
    A0 is the midship coefficient; BKL and BKB are empty (no bilge keels given)."""
    with shared_path(*DATA, "model_test_parameters.csv").open(encoding="utf-8") as handle:
        row = next(csv.DictReader(handle))
    draft = 0.5 * (float(row["TA"]) + float(row["TF"]))
    lpp, beam = float(row["lpp"]), float(row["beam"])
    assert row["BKL"] == "" and row["BKB"] == ""
    ship = {
        "lpp": lpp,
        "beam": beam,
        "draft": draft,
        "cb": float(row["Volume"]) / (lpp * beam * draft),
        "cmid": float(row["A0"]),
        "kg": float(row["kg"]),
        "gm": float(row["gm"]),
    }
    return ship, float(row["scale_factor"]), float(row["rho"]), float(row["g"])


@pytest.fixture(scope="module")
def comparison():
    ship, scale, rho, g = kvlcc2_particulars()
    t, x = rm.io.read_decay(shared_path(*DATA, "model_test_21337.csv"))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = rm.ikeda.compare_decay(t, x, particulars=ship, scale=scale, rho=rho, g=g)
    return result, [str(w.message) for w in caught if issubclass(w.category, rm.RangeWarning)]


def test_kvlcc2_particulars_and_range(comparison):
    result, messages = comparison
    model = result.model
    assert model.cb == pytest.approx(0.8098, abs=1e-4)
    assert model.lpp == pytest.approx(320.0 / 68.0, rel=1e-15)
    # Cm = 0.9954 is above the regression's 0.99: said once, and nothing else is out of range.
    assert len(messages) == 1 and messages[0].startswith("Cm = 0.9954 ")
    assert model.out_of_range == tuple(messages)
    assert np.all(model.omega_hat > 0.5) and np.all(model.omega_hat < 0.53)


def test_kvlcc2_froude_scaling_of_the_estimate(comparison):
    result, _ = comparison
    model, ship = result.model, result.ship
    np.testing.assert_array_equal(model.omega_hat, ship.omega_hat)
    for name in ("wave", "eddy", "bilge_keel"):
        np.testing.assert_allclose(getattr(model, name), getattr(ship, name), rtol=1e-12)
    # B^F ∝ √ν·λ^(-3/4) under Froude scaling: the model's friction is the larger.
    expected = 68.0**0.75 * math.sqrt(model.nu / ship.nu)
    np.testing.assert_allclose(model.friction / ship.friction, expected, rtol=1e-12)


def test_kvlcc2_simplified_ikeda_over_predicts_the_measured_damping(comparison):
    """The finding reported in the README, as measured: the simplified method over-predicts ζ
    of this full-form ship by a factor 1.7 to 2.5 over 3.8 to 9 degrees (model scale)."""
    result, _ = comparison
    a = result.analysis
    assert a.natural_period == pytest.approx(2.542, abs=0.002)
    assert np.degrees(result.amplitude.max()) == pytest.approx(8.98, abs=0.02)
    ratio = result.ratio
    assert np.all(ratio > 1.6) and np.all(ratio < 2.6)
    assert np.mean(ratio) == pytest.approx(2.07, abs=0.02)
    # Without bilge keels B44 is exactly linear in φa: the fitted model is the Ikeda damping.
    assert result.damping.fit_error < 1e-12
    # The decay simulated with it loses amplitude faster than the model did.
    last = result.t > result.t[-1] - a.damped_period
    assert np.max(np.abs(result.simulated[last])) < 0.6 * np.max(np.abs(result.measured[last]))


def test_kvlcc2_comparison_outputs(comparison, tmp_path):
    result, _ = comparison
    table = result.table()
    assert len(table) == result.analysis.n_cycles
    np.testing.assert_array_equal(table["ratio"], result.ratio)
    # the CSV keeps the scale, the particulars at both scales and the RangeWarning (audit item 6)
    text = table.to_csv(tmp_path / "comparison.csv")
    assert "# units: amplitude_deg deg, zeta_measured -," in text
    assert "# note: model scale 1:68;" in text and "OG = d - KG = " in text
    ship, scale, *_ = kvlcc2_particulars()
    assert f"# note: full-scale particulars: lpp = {ship['lpp']!r} m," in text
    assert f"# note: model-scale particulars: lpp = {ship['lpp'] / scale!r} m," in text
    assert "# note: Cm = 0.9954 is outside the range" in text
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(tmp_path / "comparison.csv", comment="#")
    np.testing.assert_array_equal(frame["ratio"], result.ratio)
    figure = result.plot(tmp_path / "kvlcc2.png")
    assert (tmp_path / "kvlcc2.png").stat().st_size > 30_000
    assert len(figure.axes) >= 3


def test_cli_compares_with_the_kvlcc2_decay(tmp_path):
    ship, scale, _, _ = kvlcc2_particulars()
    record = shared_path(*DATA, "model_test_21337.csv")
    options = [f"--{k.replace('_', '-')}={v!r}" for k, v in ship.items()]
    result = run(
        *options,
        "--decay",
        str(record),
        "--scale",
        str(scale),
        "--plot",
        str(tmp_path / "kvlcc2.png"),
        "--csv",
        str(tmp_path / "kvlcc2.csv"),
    )
    assert result.returncode == 0, result.stderr
    assert "zeta_ikeda / zeta_measured: mean 2.07" in result.stdout
    assert result.stderr.count("rollmotion: warning: Cm = 0.9954") == 1
    assert (tmp_path / "kvlcc2.png").stat().st_size > 30_000
    data = np.genfromtxt(tmp_path / "kvlcc2.csv", delimiter=",", names=True)
    assert len(data) == 50 and np.all(data["ratio"] > 1.6)


# -- the command without a record ------------------------------------------------------------------
BASE = [
    "--lpp",
    "300",
    "--beam",
    "50",
    "--draft",
    "12.5",
    "--cb",
    "0.65",
    "--cmid",
    "0.98",
    "--kg",
    "15",
    "--bilge-keel-length",
    "60",
    "--bilge-keel-breadth",
    "1.25",
]


def test_cli_table_matches_the_api(tmp_path):
    result = run(
        *BASE,
        "--natural-period",
        "20",
        "--gm",
        "2.5",
        "--amplitude",
        "5",
        "10",
        "15",
        "--csv",
        str(tmp_path / "ik.csv"),
        "--plot",
        str(tmp_path / "ik.png"),
    )
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    ik = rm.ikeda.simplified(
        lpp=300,
        beam=50,
        draft=12.5,
        cb=0.65,
        cmid=0.98,
        kg=15,
        bilge_keel_length=60,
        bilge_keel_breadth=1.25,
        gm=2.5,
        natural_frequency=2 * math.pi / 20,
        amplitude=np.radians([5.0, 10.0, 15.0]),
    )
    data = np.genfromtxt(tmp_path / "ik.csv", delimiter=",", names=True)
    np.testing.assert_array_equal(data["total"], ik.total)
    np.testing.assert_array_equal(data["damping_ratio"], ik.damping_ratio)
    for name in ("friction", "wave", "eddy", "bilge_keel", "d1 =", "d2 =", "fit error"):
        assert name in result.stdout
    assert f"{float(ik.total[1]):.6e}" in result.stdout
    assert (tmp_path / "ik.png").stat().st_size > 10_000


def test_cli_toml_with_option_override(tmp_path):
    config = tmp_path / "ship.toml"
    config.write_text(
        "[ship]\nlpp = 300.0\nbeam = 50.0\ndraft = 12.5\ndisplacement = 121875.0\n"
        "cmid = 0.98\nkg = 16.0\n[roll]\nnatural_frequency = 0.3\namplitude = [0.1, 0.2]\n"
        "units = 'rad'\n[water]\nnu = 1.2e-6\n"
    )
    result = run("--config", str(config), "--kg", "15", "--csv", str(tmp_path / "ik.csv"))
    assert result.returncode == 0, result.stderr
    ik = rm.ikeda.simplified(
        lpp=300,
        beam=50,
        draft=12.5,
        cb=0.65,
        cmid=0.98,
        kg=15,
        natural_frequency=0.3,
        amplitude=[0.1, 0.2],
        nu=1.2e-6,
    )
    data = np.genfromtxt(tmp_path / "ik.csv", delimiter=",", names=True)
    np.testing.assert_allclose(data["total"], ik.total, rtol=1e-14)


def test_cli_out_of_range_warns_and_strict_fails():
    result = run(*BASE, "--natural-frequency", "0.3", "--cmid", "0.995")
    assert result.returncode == 0, result.stderr
    assert result.stderr.startswith("rollmotion: warning: Cm = 0.995 is outside")
    strict = run(*BASE, "--natural-frequency", "0.3", "--cmid", "0.995", "--strict")
    assert strict.returncode == 1
    assert strict.stderr.count("\n") == 1 and "strict=True" in strict.stderr


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--lpp", "300", "--natural-period", "20"], "missing particulars: --beam"),
        ([*BASE], "--natural-period or --natural-frequency is required"),
        ([*BASE, "--natural-period", "20", "--amplitude", "100"], "must be <= pi/2"),
        ([*BASE, "--natural-period", "-3"], "--natural-period = -3.0: must be > 0"),
        (
            [*BASE, "--natural-period", "20", "--decay", "nonexistent.csv", "--gm", "2"],
            "No such file",
        ),
        ([*BASE, "--natural-period", "20", "--decay", "x.csv"], "--gm is required"),
        ([*BASE, "--cb", "1.5", "--natural-period", "20"], "cb = 1.5: must be in"),
        # Given both ways and disagreeing, one was silently dropped (Cb 0.65 used for a
        # displacement that gives 0.267; omega 0.5 rad/s used for T = 20 s, i.e. 0.314 rad/s).
        (
            [*BASE, "--displacement", "50000", "--natural-period", "20"],
            "--cb = 0.65 and --displacement = 50000.0 m^3 disagree",
        ),
        (
            [*BASE, "--natural-period", "20", "--natural-frequency", "0.5"],
            "--natural-period = 20.0 s and --natural-frequency = 0.5 rad/s disagree",
        ),
        (
            [*BASE[:6], *BASE[8:], "--displacement", "-5", "--natural-period", "20"],
            "--displacement = -5.0: must be finite and > 0 (m^3)",
        ),
    ],
)
def test_cli_bad_input_is_one_line_and_non_zero(args, message, tmp_path):
    result = run(*args, cwd=tmp_path)
    assert result.returncode == 1, result.stdout
    assert result.stderr.count("\n") == 1 and message in result.stderr, result.stderr


def test_cli_cb_and_displacement_or_period_and_frequency_that_agree_are_accepted(tmp_path):
    """Both ways of giving Cb (or the frequency) are accepted when they agree to 1e-6."""
    volume = 0.65 * 300 * 50 * 12.5
    both = run(*BASE, "--displacement", repr(volume), "--natural-period", "20",
               "--natural-frequency", repr(2 * math.pi / 20))  # fmt: skip
    one = run(*BASE, "--natural-period", "20")
    assert both.returncode == 0 and one.returncode == 0, both.stderr
    assert both.stdout == one.stdout


def test_cli_bad_toml(tmp_path):
    config = tmp_path / "ship.toml"
    config.write_text("[ship]\nlength = 300.0\n")
    result = run("--config", str(config))
    assert result.returncode == 1 and "unknown key 'length' in [ship]" in result.stderr
    config.write_text("[hull]\nlpp = 300.0\n")
    assert "unknown table [hull]" in run("--config", str(config)).stderr
    config.write_text("[ship]\nlpp = 'long'\n")
    result = run("--config", str(config))
    assert result.returncode == 1 and "[ship] lpp = 'long': must be a number" in result.stderr


def test_cli_help():
    result = run("--help")
    assert result.returncode == 0 and "simplified Ikeda" in result.stdout
    assert "--decay" in result.stdout and "--bilge-keel-length" in result.stdout
