"""Command-line runs (review 24): a sweep whose --initial rows carry their own restoring does not
count a ship inside its own range of stability as capsized; a value is refused in the unit it
was given; a closed pipe (``| head``) ends a command quietly.
"""

from __future__ import annotations

import io
import subprocess
import sys

import numpy as np
import pytest

import rollmotion as rm


def run(*args: str, cwd=None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rollmotion", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300, check=False)  # fmt: skip


SHIP = ["--d1", "0.05", "--c1", "1", "--c3", "-1", "--t-end", "60", "--dt", "0.01"]


def test_sweep_rows_with_their_own_restoring_are_not_capsized_at_the_options_angle(tmp_path):
    """The default capsize angle was the options' angle of vanishing stability (1 rad) for
    every row: x0 = 1.2 rad of a row with c3 = -0.25 (its own angle 2 rad, a ship that rolls
    back) was reported capsized at t = 0, exit 0."""
    states = tmp_path / "states.csv"
    states.write_text("x0,v0,c3\n1.2,0,-0.25\n1.2,0,-1\n0.6,0,-4\n")
    out = tmp_path / "out.csv"
    result = run("sweep", *SHIP, "--initial", str(states), "--out", str(out))
    assert result.returncode == 1 and not out.exists()
    assert result.stderr == (
        "rollmotion: error: --initial varies c3: the rows' angles of vanishing stability differ "
        "(0.5 to 2 rad); give --capsize-angle (rad), the angle beyond which a trajectory counts "
        "as capsized\n"
    )
    # with the angle given, each row is what rm.simulate says of it
    result = run("sweep", *SHIP, "--initial", str(states), "--capsize-angle", "2.5",
                 "--out", str(out))  # fmt: skip
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    for row, c3, x0 in zip(data, (-0.25, -1.0, -4.0), (1.2, 1.2, 0.6)):
        model = rm.RollModel(rm.Damping(0.05), rm.Restoring(1.0, c3))
        traj = rm.simulate(model, x0, 0.0, t_end=60.0, dt=0.01, capsize_angle=2.5)
        assert row["status"] == (0 if c3 == -0.25 else 1)
        assert row["max_abs_x"] == np.max(np.abs(traj.x))


def test_sweep_rows_whose_restoring_share_one_angle_use_it(tmp_path):
    """c1 and c3 scaled together keep sqrt(-c1/c3) = 2 rad: that is the default capsize angle."""
    states = tmp_path / "states.csv"
    states.write_text("x0,v0,c1,c3\n1.9,0,2,-0.5\n0.5,0,0.5,-0.125\n")
    out = tmp_path / "out.csv"
    result = run("sweep", *SHIP, "--initial", str(states), "--out", str(out))
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(out, delimiter=",", names=True)
    np.testing.assert_array_equal(data["status"], [0, 0])  # 1.9 rad was past the options' 1 rad
    expected = rm.sweep(rm.RollModel(rm.Damping(0.05), rm.Restoring(1.0, -1.0)), data["x0"],
                        data["v0"], t_end=60.0, dt=0.01, capsize_angle=2.0,
                        params={"c1": [2.0, 0.5], "c3": [-0.5, -0.125]})  # fmt: skip
    np.testing.assert_array_equal(data["max_abs_x"], expected.max_abs_x)


def test_sweep_help_names_every_per_row_value_and_the_status_codes():
    result = run("sweep", "--help")
    text = " ".join(result.stdout.split())
    for name in rm.SWEEP_PARAMS:
        assert name in text
    assert "status (0 completed, 1 capsized, 2 non-finite, 3 out of the GZ table)" in text


def test_ikeda_refuses_an_amplitude_in_the_unit_it_was_given():
    """`--amplitude -5` (deg) was refused as 'amplitude = -0.08726646259971647'."""
    ship = ["--lpp", "320", "--beam", "58", "--draft", "20.8", "--cb", "0.81", "--cmid", "0.98",
            "--kg", "18.6", "--natural-period", "15"]  # fmt: skip
    result = run("ikeda", *ship, "--amplitude", "5", "-5")
    assert result.returncode == 1
    assert result.stderr == "rollmotion: error: --amplitude -5: must be finite and > 0 (deg)\n"
    result = run("ikeda", *ship, "--amplitude", "0.1", "nan", "--units", "rad")
    assert result.stderr == "rollmotion: error: --amplitude nan: must be finite and > 0 (rad)\n"


class ClosedPipe(io.StringIO):
    def write(self, text: str) -> int:
        raise BrokenPipeError(32, "Broken pipe")


def test_a_closed_pipe_ends_the_command_quietly(monkeypatch, capsys):
    """`rollmotion simulate ... | head` printed 'rollmotion: error: [Errno 32] Broken pipe'
    and exited 1, as if the run had failed."""
    from rollmotion import cli

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    status = cli.main(["simulate", "--c1", "1", "--x0", "0.1", "--t-end", "1", "--dt", "0.1"])
    assert status == 141
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("command", [["sweep", "--n", "3", "3"], ["basin", "--n", "3", "3"]])
def test_grid_commands_still_run_on_a_model_with_a_safe_well(command):
    result = run(*command, *SHIP[:6], "--t-end", "2", "--dt", "0.1")
    assert result.returncode == 0, result.stderr


def decay_files(tmp_path):
    model = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.1), rm.Restoring(c1=1.5, c3=-0.5))
    traj = rm.simulate(model, 0.3, 0.0, t_end=40.0, dt=0.05)
    noise = np.random.default_rng(2).normal(0.0, 1e-4, len(traj))
    rows = list(zip(traj.t.tolist(), (traj.x + noise).tolist()))
    files = {}
    for name, sep in (("comma.csv", ","), ("semicolon.csv", ";"), ("tab.csv", "\t")):
        files[sep] = tmp_path / name
        files[sep].write_text(f"time{sep}phi\n" + "".join(f"{t!r}{sep}{x!r}\n" for t, x in rows))
    return files


def test_fit_reads_a_record_separated_by_semicolons_or_tabs(tmp_path):
    """fit had no --delimiter (read_decay has one): a spreadsheet's ';' export could not be
    read, and the error did not say why ('no such column ... (columns: time;phi)')."""
    files = decay_files(tmp_path)
    comma = run("fit", str(files[","]))
    assert comma.returncode == 0, comma.stderr
    for sep, option in ((";", ";"), ("\t", "\\t")):
        result = run("fit", str(files[sep]))
        assert result.returncode == 1
        shown = "a tab" if sep == "\t" else "';'"
        hint = (f"the header is one column that {shown} splits: pass delimiter={sep!r} "
                f"(rollmotion fit --delimiter {sep!r})")  # fmt: skip
        assert hint in result.stderr, result.stderr
        result = run("fit", str(files[sep]), "--delimiter", option)
        assert result.returncode == 0, result.stderr
        # the same record, the same report, but for the file's name
        assert result.stdout.split("\n", 1)[1] == comma.stdout.split("\n", 1)[1]


def test_read_decay_says_which_separator_splits_a_one_column_header(tmp_path):
    files = decay_files(tmp_path)
    with pytest.raises(rm.InvalidArgumentError, match=r"one column that ';' splits: pass "
                       r"delimiter=';'"):  # fmt: skip
        rm.io.read_decay(files[";"])
    t, x = rm.io.read_decay(files[";"], delimiter=";")
    t2, x2 = rm.io.read_decay(files[","])
    np.testing.assert_array_equal(t, t2)
    np.testing.assert_array_equal(x, x2)


def test_simulate_says_a_ship_past_its_vanishing_angle_capsized():
    """A ship rolled past its angle of vanishing stability (1 rad) was reported as 'the state
    overflowed; check --dt and the model', as if the step were at fault."""
    model = rm.RollModel(rm.Damping(), rm.Restoring(1.0, -1.0))
    traj = rm.simulate(model, 0.5, 2.0, t_end=100.0, dt=0.01)
    assert traj.status.value == "non_finite" and np.nanmax(np.abs(traj.x)) > 1.0
    result = run("simulate", "--c1", "1", "--c3", "-1", "--x0", "0.5", "--v0", "2", "--t-end",
                 "100", "--dt", "0.01")  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stderr == (
        f"rollmotion simulate: {len(traj)} points, status non_finite at t = {traj.t_status:g} s "
        "(the state overflowed after |x| passed the angle of vanishing stability, 1 rad: the "
        "ship capsized; --capsize-angle stops the run there)\n"
    )
    # with the angle given, the run stops there, capsized
    result = run("simulate", "--c1", "1", "--c3", "-1", "--x0", "0.5", "--v0", "2", "--t-end",
                 "100", "--dt", "0.01", "--capsize-angle", "1")  # fmt: skip
    assert "status capsized at t = " in result.stderr


@pytest.mark.parametrize(
    ("args", "said"),
    [
        (["sweep", "--n", "3", "3", "--capsize-angle", "40"], "--capsize-angle 40"),
        (["basin", "--n", "3", "3", "--x-range", "-80", "80", "--v-range", "-1", "1"],
         "--x-range -80"),
        (["sweep", "--n", "3", "3", "--config", "{d}/deg.toml"], "[run] capsize_angle = 40"),
    ],
)  # fmt: skip
def test_an_angle_beyond_pi_is_said_to_look_like_degrees(tmp_path, args, said):
    """`--capsize-angle 40` (meant as degrees) counted no capsize below 40 rad, without a word."""
    (tmp_path / "deg.toml").write_text("[run]\ncapsize_angle = 40.0\n")
    given = [a.format(d=tmp_path) for a in args]
    result = run(*given, *SHIP[:6], "--t-end", "2", "--dt", "0.1")
    assert result.returncode == 0, result.stderr
    value = float(said.split()[-1])
    warning = (f"rollmotion: warning: {said}: beyond π rad (180 deg), where a ship is upside "
               f"down: is it in degrees? Angles are in radians ({value:g} deg = "
               f"{np.radians(value):.4g} rad)\n")  # fmt: skip
    assert result.stderr.startswith(warning), result.stderr
    # an angle in radians is not warned of
    quiet = run("sweep", "--n", "3", "3", "--capsize-angle", "1.4", *SHIP[:6], "--t-end", "2",
                "--dt", "0.1")  # fmt: skip
    assert "warning" not in quiet.stderr


@pytest.mark.parametrize(("extra", "message"), [
    (["--sweep", "5"], "--sweep needs --t-end and --dt (or [run] t_end, dt in --config)"),
    (["--sweep", "1", "--t-end", "10", "--dt", "0.1"], "--sweep 1: needs at least 2 frequencies"),
])  # fmt: skip
def test_response_refuses_a_bad_sweep_before_computing_the_curve(monkeypatch, capsys, extra,
                                                                 message):  # fmt: skip
    """The curve was computed (seconds to minutes with many harmonics), then --sweep refused."""
    from rollmotion import cli, response

    monkeypatch.setattr(response, "frequency_response", lambda *a, **k: pytest.fail("computed"))
    args = ["response", "--c1", "1", "--d1", "0.05", "--amplitude", "0.02", "--range", "0.5",
            "1.5", *extra]  # fmt: skip
    assert cli.main(args) == 1
    assert capsys.readouterr().err == f"rollmotion: error: {message}\n"
