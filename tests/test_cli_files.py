"""The user's files through the command line (review 24): a file the ``--config`` TOML names is
an input no output may replace, a figure's suffix is checked before the run, a file that cannot
be read is named by its option, a grid's ranges are checked by option, ``--out`` may be a pipe
(``/dev/stdout``) or a symbolic link, and ``[model_test] decay`` is relative to the TOML file as
``[restoring] gz_table`` is. Each run in a subprocess, as a user runs it.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from conftest import shared_path


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rollmotion", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=300, check=False)  # fmt: skip


def one_error_line(result: subprocess.CompletedProcess[str], message: str) -> None:
    assert result.returncode == 1, result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rollmotion: error: "), result.stderr
    assert message in result.stderr, result.stderr


GZ_SHIP = """[damping]
linear = 0.05
[restoring]
gz_table = "tables/gz.csv"
natural_period = 10.0
gm = 1.0
[run]
t_end = 2.0
dt = 0.05
"""


def gz_ship(tmp_path: Path) -> tuple[Path, Path]:
    (tmp_path / "tables").mkdir()
    table = tmp_path / "tables" / "gz.csv"
    table.write_text("angle,gz\n0,0\n0.2,0.2\n0.5,0.45\n1.0,0.3\n1.4,-0.1\n")
    config = tmp_path / "ship.toml"
    config.write_text(GZ_SHIP)
    return config, table


@pytest.mark.parametrize("option", ["--out", "--plot"])
def test_an_output_over_the_gz_table_of_the_config_is_refused(tmp_path, option):
    """`simulate --config ship.toml --out tables/gz.csv` replaced the ship's GZ table with the
    trajectory (exit 0): only the options' own files were compared."""
    config, table = gz_ship(tmp_path)
    kept = table.read_bytes()
    command = "simulate" if option == "--out" else "basin"
    extra = [] if command == "simulate" else ["--n", "3", "3"]
    target = tmp_path / "tables" / ".." / "tables" / "gz.csv"  # the same file, spelled otherwise
    result = run(command, "--config", str(config), *extra, option, str(target))
    one_error_line(result, f"{option} {target}: is also [restoring] gz_table of --config (an "
                           "input): writing it would replace that file")  # fmt: skip
    assert table.read_bytes() == kept


def test_the_gz_table_of_the_config_does_not_stop_other_outputs(tmp_path):
    config, _ = gz_ship(tmp_path)
    result = run("simulate", "--config", str(config), "--out", str(tmp_path / "roll.csv"))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "roll.csv").read_text().startswith("t,x,v,a,restoring,damping\n")


@pytest.mark.parametrize("name", ["basin.jpg", "basin.eps", "basin.csv"])
def test_a_figure_suffix_that_is_no_format_is_refused_before_the_run(tmp_path, monkeypatch,
                                                                     capsys, name):  # fmt: skip
    """`basin --plot basin.jpg` ran the whole grid, then wrote PNG data under the .jpg name."""
    from rollmotion import cli
    from rollmotion.cli import basin as basin_command

    monkeypatch.setattr(basin_command, "_basin", lambda args: pytest.fail("ran"))
    target = tmp_path / name
    assert cli.main(["basin", "--c1", "1", "--c3", "-1", "--t-end", "5", "--dt", "0.05",
                     "--plot", str(target)]) == 1  # fmt: skip
    err = capsys.readouterr().err
    assert err == (f"rollmotion: error: --plot {target}: {Path(name).suffix} is not a figure "
                   "format rollmotion writes; name the file .png, .pdf or .svg\n")  # fmt: skip
    assert not target.exists()


def test_a_plot_without_matplotlib_is_refused_before_the_run(tmp_path, monkeypatch, capsys):
    """Review 25: without matplotlib, `basin --plot b.png` ran the whole grid, printed its
    summary, then failed on the figure; it is refused before the run now, naming the extra."""
    import importlib.util

    from rollmotion import cli
    from rollmotion.cli import basin as basin_command

    found = importlib.util.find_spec

    def missing(name, *args):
        return None if name == "matplotlib" else found(name, *args)

    monkeypatch.setattr(importlib.util, "find_spec", missing)
    monkeypatch.setattr(basin_command, "_basin", lambda args: pytest.fail("ran"))
    target = tmp_path / "b.png"
    assert cli.main(["basin", "--c1", "1", "--c3", "-1", "--t-end", "5", "--dt", "0.05",
                     "--plot", str(target)]) == 1  # fmt: skip
    err = capsys.readouterr().err
    assert err == (f"rollmotion: error: --plot {target}: matplotlib is needed for figures: "
                   "pip install 'rollmotion[plot]'\n")  # fmt: skip
    assert not target.exists()


def test_a_figure_suffix_in_capitals_is_its_format(tmp_path):
    target = tmp_path / "basin.SVG"
    result = run("basin", "--c1", "1", "--c3", "-1", "--t-end", "5", "--dt", "0.05", "--n", "3",
                 "3", "--plot", str(target))  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert target.read_bytes().lstrip().startswith((b"<?xml", b"<svg"))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["fit", "{d}/missing.csv"], "CSV {d}/missing.csv: No such file or directory"),
        (["fit", "{d}"], "CSV {d}: Is a directory"),
        (["ikeda", "--lpp", "4.7", "--beam", "0.85", "--draft", "0.31", "--cb", "0.81", "--cmid",
          "0.98", "--kg", "0.27", "--gm", "0.084", "--decay", "{d}/missing.csv"],
         "--decay {d}/missing.csv: No such file or directory"),
    ],
)  # fmt: skip
def test_a_file_that_cannot_be_read_is_named_by_its_option(tmp_path, args, message):
    """They said '[Errno 2] No such file or directory: ...', naming neither the option nor
    the argument."""
    result = run(*(a.format(d=tmp_path) for a in args))
    one_error_line(result, message.format(d=tmp_path))
    assert "[Errno" not in result.stderr


@pytest.mark.parametrize(
    ("ranges", "message"),
    [
        (["--x-range", "1", "-1", "--v-range", "-1", "1"], "--x-range 1 -1: must be finite with "
                                                          "LOW < HIGH (rad;"),
        (["--x-range", "-1", "1", "--v-range", "0", "0"], "--v-range 0 0: must be finite with "
                                                         "LOW < HIGH (rad/s;"),
        (["--x-range", "-inf", "1"], "--x-range -inf 1: must be finite"),
        (["--v-range", "nan", "1"], "--v-range nan 1: must be finite"),
    ],
)  # fmt: skip
def test_sweep_refuses_a_grid_range_by_its_option(tmp_path, ranges, message):
    """sweep ran a reversed range and `--v-range 0 0` (101 copies of each state) with exit 0,
    and refused -inf as 'x0[0] = nan' after two RuntimeWarnings."""
    out = tmp_path / "s.csv"
    result = run("sweep", "--c1", "1", "--c3", "-1", "--t-end", "1", "--dt", "0.1", "--n", "3",
                 "3", *ranges, "--out", str(out))  # fmt: skip
    one_error_line(result, message)
    assert not out.exists()


def test_out_may_be_a_pipe_which_stays_one(tmp_path):
    """`--out /dev/stdout` (a pipe) was replaced by a regular file: the temporary file was
    renamed over it (as root, `--out /dev/full` left a 548-byte file in /dev)."""
    fifo = tmp_path / "roll.fifo"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()), daemon=True)
    reader.start()
    result = run("simulate", "--c1", "1", "--x0", "0.1", "--t-end", "1", "--dt", "0.1",
                 "--out", str(fifo))  # fmt: skip
    reader.join(timeout=30)
    if reader.is_alive():  # nothing was written to the pipe: let the reader go
        os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        reader.join(timeout=30)
    assert result.returncode == 0, result.stderr
    assert fifo.is_fifo()
    lines = received[0].decode().splitlines()
    assert lines[0] == "t,x,v,a,restoring,damping" and len(lines) == 12
    np.testing.assert_allclose(float(lines[-1].split(",")[1]), 0.1 * np.cos(1.0), atol=1e-5)


def test_out_through_a_symbolic_link_replaces_its_file_and_keeps_the_link(tmp_path):
    (tmp_path / "results").mkdir()
    real = tmp_path / "results" / "roll.csv"
    real.write_text("old\n")
    link = tmp_path / "latest.csv"
    link.symlink_to(real)
    result = run("simulate", "--c1", "1", "--x0", "0.1", "--t-end", "1", "--dt", "0.1",
                 "--out", str(link))  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert real.read_text().startswith("t,x,v,a,restoring,damping\n")
    assert sorted(p.name for p in (tmp_path / "results").iterdir()) == ["roll.csv"]


def test_ikeda_reads_the_decay_of_the_config_relative_to_the_toml_file(tmp_path):
    """`[model_test] decay = "decay.csv"` was read relative to the working folder, while
    `[restoring] gz_table` (and the docs) say relative to the TOML file."""
    record = shared_path("data", "kvlcc2-roll-decay", "model_test_21337.csv")
    (tmp_path / "ship").mkdir()
    (tmp_path / "ship" / "decay.csv").symlink_to(record)  # beside the TOML file, not copied
    config = tmp_path / "ship" / "kvlcc2.toml"
    config.write_text('[ship]\nlpp = 320.0\nbeam = 58.0\ndraft = 20.8\ndisplacement = 312653.0\n'
                      'cmid = 0.99538\nkg = 18.6\ngm = 5.73\n'
                      '[model_test]\nscale = 68.0\ndecay = "decay.csv"\n')  # fmt: skip
    result = run("ikeda", "--config", str(config), cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "zeta_ikeda / zeta_measured: mean 2.07" in result.stdout


@pytest.mark.parametrize(
    ("store", "out", "said"), [("s.csv", "s.csv", "is also"), ("runs/store", "runs", "would hold")]
)
def test_an_output_on_the_store_folder_is_refused_before_the_run(tmp_path, store, out, said):
    """`sweep --store s.csv --out s.csv` computed every trajectory into the store folder, then
    failed as "path = 's.csv': is a folder"."""
    result = run("sweep", "--c1", "1", "--c3", "-1", "--t-end", "5", "--dt", "0.05", "--n", "3",
                 "3", "--store", str(tmp_path / store), "--out", str(tmp_path / out))  # fmt: skip
    one_error_line(result, f"--out {tmp_path / out}: {said} --store {tmp_path / store} (the "
                           "folder of finished blocks, which the run makes)")  # fmt: skip
    assert list(tmp_path.iterdir()) == []  # nothing computed, nothing made


@pytest.mark.parametrize(("cells", "said"), [("0.2,nan", "line 3: v0 = 'nan'"),
                                             ("1e400,0", "line 3: x0 = '1e400'")])  # fmt: skip
def test_a_cell_of_initial_that_is_not_finite_is_named_by_its_line(tmp_path, cells, said):
    """It was refused as 'v0[1] = nan: must be finite', an index counted from 0 of the
    states, not a line of the file."""
    states = tmp_path / "states.csv"
    states.write_text(f"x0,v0\n0.1,0\n{cells}\n")
    result = run("sweep", "--c1", "1", "--c3", "-1", "--t-end", "1", "--dt", "0.1",
                 "--initial", str(states))  # fmt: skip
    one_error_line(result, f"--initial {states}, {said}: must be finite")


def test_an_output_over_a_read_only_file_is_refused_before_the_run(tmp_path):
    """A read-only result (how a user keeps one) was replaced by `--out` without a word."""
    kept = tmp_path / "kept.csv"
    kept.write_text("kept\n")
    kept.chmod(0o444)
    result = run("sweep", "--c1", "1", "--c3", "-1", "--t-end", "1", "--dt", "0.1", "--n", "3",
                 "3", "--out", str(kept))  # fmt: skip
    one_error_line(result, f"--out {kept}: read-only (mode 0o444); make it writable to replace "
                           "it, or write another file")  # fmt: skip
    assert "trajectories" not in result.stderr  # refused before the run
    assert kept.read_text() == "kept\n"
