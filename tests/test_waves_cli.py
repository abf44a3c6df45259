"""rollmotion sea: a small run end to end (summary, CSV, plot), --help, bad input as one line."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

SHIP = ["--d1", "0.05", "--d2", "0.1", "--c1", "0.4", "--c3", "-0.3"]


def run(*args, check=False):
    return subprocess.run([sys.executable, "-m", "rollmotion", "sea", *args],
                          capture_output=True, text=True, timeout=300, check=check)  # fmt: skip


def test_help():
    out = run("--help", check=True).stdout
    for option in ("--hs", "--tp", "--exposure", "--realisations", "--plot", "--out", "--store"):
        assert option in out


def test_a_small_run_writes_its_summary_csv_and_plot(tmp_path):
    toml = tmp_path / "ship.toml"
    toml.write_text("[damping]\nlinear = 0.05\nquadratic = 0.1\n[restoring]\nc1 = 0.4\nc3 = -0.3\n")
    files = ["--out", str(tmp_path / "r.csv"), "--plot", str(tmp_path / "e.png")]
    r = run("--config", str(toml), "--hs", "11", "--tp", "10", "--exposure", "600", "--dt", "0.1",
            "--realisations", "300", "--capsize-angle", "0.9", "--warmup", "60", *files,
            "--no-progress")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "capsize probability within the exposure" in r.stdout
    assert "Clopper-Pearson" in r.stdout and "per hour" in r.stdout
    assert "equivalent linearisation" in r.stdout
    data = np.genfromtxt(tmp_path / "r.csv", delimiter=",", names=True)
    assert len(data) == 300 and set(np.unique(data["status"])) <= {0.0, 1.0}
    assert (tmp_path / "e.png").stat().st_size > 5000
    # the same run in Python: the same numbers
    import rollmotion as rm

    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.1), rm.Restoring(c1=0.4, c3=-0.3))
    exc = rm.waves.beam_sea(rm.waves.jonswap(11.0, 10.0), ship)
    res = rm.sweep(ship, np.zeros(300), 0.0, t_end=600.0, dt=0.1, capsize_angle=0.9,
                   sea=rm.waves.Seaway(exc, seed=1, warmup=60.0))  # fmt: skip
    assert np.array_equal(res.max_abs_x, data["max_abs_x"])
    assert f"{int(res.capsized.sum())} capsized" in r.stdout


def test_a_heading_and_a_speed_meet_the_sea_under_way(tmp_path):
    r = run(*SHIP, "--hs", "6", "--tp", "10", "--heading", "150", "--speed", "5", "--exposure",
            "300", "--dt", "0.1", "--realisations", "20", "--capsize-angle", "0.9", "--out",
            str(tmp_path / "r.csv"), "--no-progress")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "heading 150 deg, speed 5 m/s: the roll moment is met at the frequency" in r.stdout
    data = np.genfromtxt(tmp_path / "r.csv", delimiter=",", names=True)
    import rollmotion as rm

    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.1), rm.Restoring(c1=0.4, c3=-0.3))
    exc = rm.waves.oblique_sea(rm.waves.jonswap(6.0, 10.0), ship, heading=150.0, speed=5.0)
    res = rm.sweep(ship, np.zeros(20), 0.0, t_end=300.0, dt=0.1, capsize_angle=0.9,
                   sea=rm.waves.Seaway(exc, seed=1))  # fmt: skip
    assert np.array_equal(res.max_abs_x, data["max_abs_x"])


def test_a_short_crested_sea(tmp_path):
    r = run(*SHIP, "--hs", "6", "--tp", "10", "--heading", "180", "--speed", "5", "--spreading",
            "2", "--exposure", "300", "--dt", "0.1", "--realisations", "10", "--capsize-angle",
            "0.9", "--out", str(tmp_path / "r.csv"), "--no-progress")  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "speed 5 m/s, short-crested (cos^2): the roll moment is met" in r.stdout
    data = np.genfromtxt(tmp_path / "r.csv", delimiter=",", names=True)
    import rollmotion as rm

    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.1), rm.Restoring(c1=0.4, c3=-0.3))
    exc = rm.waves.short_crested_sea(rm.waves.jonswap(6.0, 10.0), ship, heading=180.0,
                                     speed=5.0, spreading=2.0)  # fmt: skip
    res = rm.sweep(ship, np.zeros(10), 0.0, t_end=300.0, dt=0.1, capsize_angle=0.9,
                   sea=rm.waves.Seaway(exc, seed=1))  # fmt: skip
    assert np.array_equal(res.max_abs_x, data["max_abs_x"])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        ((*SHIP, "--tp", "10"), "--hs and --tp are required"),
        ((*SHIP, "--hs", "4", "--tp", "10", "--spreading", "0"), "spreading = 0"),
        ((*SHIP, "--hs", "4", "--tp", "10", "--heading", "180", "--speed", "5"), "heading = 180"),
        ((*SHIP, "--hs", "-1", "--tp", "10"), "hs = -1.0: must be > 0"),
        (
            (*SHIP, "--hs", "4", "--tp", "10", "--amplitude", "0.1", "--frequency", "0.6"),
            "the sea is the wave moment",
        ),
        ((*SHIP, "--hs", "4", "--tp", "10", "--realisations", "0"), "--realisations 0"),
        (("--d1", "0.05", "--c1", "0.4", "--hs", "4", "--tp", "10"), "--capsize-angle is required"),
        ((*SHIP, "--spectrum-file", "missing.csv"), "--spectrum-file missing.csv"),
    ],
)
def test_bad_input_is_one_line_and_non_zero(args, message):
    base = ["--exposure", "100", "--dt", "0.1", "--realisations", "10"]
    r = run(*base, *args)
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], r.stderr


def test_the_files_initial_and_run_tables_are_used_and_options_win(tmp_path):
    # [run] t_end is the exposure; --dt on the command line wins over the file's
    toml = tmp_path / "ship.toml"
    toml.write_text(
        "[damping]\nlinear = 0.05\nquadratic = 0.1\n[restoring]\nc1 = 0.4\nc3 = -0.3\n"
        "[initial]\nx0 = 0.2\nv0 = -0.05\n[run]\nt_end = 200\ndt = 0.5\ncapsize_angle = 0.8\n"
    )
    r = run("--config", str(toml), "--hs", "11", "--tp", "10", "--dt", "0.1", "--realisations",
            "40", "--out", str(tmp_path / "r.csv"), "--no-progress")  # fmt: skip
    assert r.returncode == 0, r.stderr
    import rollmotion as rm

    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.1), rm.Restoring(c1=0.4, c3=-0.3))
    exc = rm.waves.beam_sea(rm.waves.jonswap(11.0, 10.0), ship)
    res = rm.sweep(ship, np.full(40, 0.2), -0.05, t_end=200.0, dt=0.1, capsize_angle=0.8,
                   sea=rm.waves.Seaway(exc, seed=1))  # fmt: skip
    data = np.genfromtxt(tmp_path / "r.csv", delimiter=",", names=True)
    assert np.array_equal(res.max_abs_x, data["max_abs_x"])
    assert np.array_equal(res.status, data["status"])
    assert f"40 realisations of 200 s (0.0556 h), {int(res.capsized.sum())} capsized" in r.stdout
    assert 0 < int(res.capsized.sum()) < 40


def test_a_run_key_the_sea_does_not_use_is_refused(tmp_path):
    (tmp_path / "ship.toml").write_text("[restoring]\nc1 = 0.4\nc3 = -0.3\n[run]\nkeep_every = 5\n")
    r = run("--config", str(tmp_path / "ship.toml"), "--hs", "4", "--tp", "10", "--exposure", "10",
            "--dt", "0.1", "--realisations", "2")  # fmt: skip
    assert r.returncode == 1
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "[run] keep_every = 5: rollmotion sea does not use it" in lines[0]


def _sea_line(stdout):
    line = next(x for x in stdout.splitlines() if x.startswith("sea: "))
    return float(line.split("Hs ")[1].split(" m")[0])


def test_a_spectrum_file_without_a_header_keeps_its_first_row(tmp_path):
    """--spectrum-file skipped its first line whatever it held, so a file of numbers without a
    header (numpy.savetxt's) lost its first frequency without a word: on this 30-point grid
    from 0.5 rad/s, Hs 3.534 m instead of 4·√m0 = 3.884 m (review 22). The reference is the
    trapezoidal m0 of the file's rows, the Spectrum's own definition."""
    w = np.linspace(0.5, 3.0, 30)
    wp = 2 * math.pi / 10.0
    s = 5 / 16 * 4.0**2 * wp**4 * w**-5 * np.exp(-1.25 * (w / wp) ** -4)  # DNV's PM, Hs 4 m
    expected = 4 * math.sqrt(float(np.sum(0.5 * (s[1:] + s[:-1]) * np.diff(w))))
    plain, named = tmp_path / "plain.csv", tmp_path / "named.csv"
    np.savetxt(plain, np.c_[w, s], delimiter=",")
    named.write_text("# S(w) of a PM\nfrequency,density\n" + plain.read_text())
    base = ("--exposure", "20", "--dt", "0.1", "--realisations", "2", "--capsize-angle", "0.9",
            "--no-progress", *SHIP)  # fmt: skip
    for path in (plain, named):
        r = run("--spectrum-file", str(path), *base)
        assert r.returncode == 0, r.stderr
        assert _sea_line(r.stdout) == pytest.approx(expected, rel=5e-4), path.name


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--hs", "4", "--tp", "10", "--spectrum", "pm", "--gamma", "5"), "--gamma 5.0: "),
        (("--hs", "4", "--tp", "10", "--units", "Hz"), "--units Hz: "),
        (("--spectrum-file", "s.csv", "--gamma", "2"), "--gamma 2.0: "),
        (("--spectrum-file", "s.csv", "--spectrum", "pm"), "--spectrum pm: "),
    ],
)
def test_an_option_the_sea_does_not_use_is_refused(tmp_path, args, message):
    """--gamma with a PM or a spectrum file, --units without a file and --spectrum with one
    were dropped without a word (review 22)."""
    (tmp_path / "s.csv").write_text("frequency,density\n0.5,1.0\n0.6,2.0\n0.7,1.0\n")
    args = tuple(str(tmp_path / a) if a == "s.csv" else a for a in args)
    r = run(*args, *SHIP, "--exposure", "10", "--dt", "0.1", "--realisations", "2",
            "--capsize-angle", "0.9")  # fmt: skip
    assert r.returncode != 0
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], r.stderr


def test_gamma_dnv_is_dnv_rp_c205s_peak_factor_of_hs_and_tp():
    """--gamma dnv: γ = exp(5.75 − 1.15·Tp/√Hs) for Tp/√Hs = 8.6/2 = 4.3, which the summary
    prints; a word other than dnv is refused as one line."""
    base = ("--exposure", "20", "--dt", "0.1", "--realisations", "2", "--capsize-angle", "0.9",
            "--no-progress", *SHIP)  # fmt: skip
    r = run("--hs", "4", "--tp", "8.6", "--gamma", "dnv", *base)
    assert r.returncode == 0, r.stderr
    assert f"JONSWAP gamma {math.exp(5.75 - 1.15 * 4.3):.4g}" in r.stdout  # 2.237
    r = run("--hs", "4", "--tp", "8.6", "--gamma", "dnvx", *base)
    assert r.returncode != 0 and "'dnvx': a number, or dnv" in r.stderr
