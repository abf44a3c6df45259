"""Atomic output files (rollmotion._files, used by every to_csv, figure and sweep store): the
mode is that of an ordinary open(path, "w") -- 0o666 & ~umask for a new file, the old mode for
an existing one -- and a missing folder or a folder as the target is an error naming the path.
(Audit core-cli item 10, ikeda-identify-gz item 7: every result came out 0o600.)"""

from __future__ import annotations

import os
import re
import stat
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

import rollmotion as rm
from rollmotion._files import atomic_write_bytes, atomic_write_text

SHIP = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0, -1.0))


def mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.fixture
def umask() -> Iterator[None]:
    old = os.umask(0o022)
    try:
        yield
    finally:
        os.umask(old)


@pytest.mark.parametrize(("mask", "expected"), [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_a_new_file_follows_the_umask(tmp_path: Path, umask: None, mask: int, expected: int):
    os.umask(mask)
    path = atomic_write_text(tmp_path / "a.csv", "t,x\n")
    assert path.read_text() == "t,x\n"
    assert mode(path) == expected == 0o666 & ~mask


@pytest.mark.parametrize("old", [0o644, 0o640, 0o600, 0o666])
def test_an_existing_file_keeps_its_mode(tmp_path: Path, umask: None, old: int):
    path = tmp_path / "a.csv"
    path.write_text("old\n")
    path.chmod(old)
    atomic_write_bytes(path, b"new\n")
    assert path.read_bytes() == b"new\n" and mode(path) == old


def test_results_and_store_blocks_are_readable_by_the_group(tmp_path: Path, umask: None):
    traj = rm.simulate(SHIP, 0.1, 0.0, t_end=1.0, dt=0.1)
    traj.to_csv(tmp_path / "traj.csv")
    assert mode(tmp_path / "traj.csv") == 0o644
    rm.sweep(SHIP, np.linspace(0, 0.5, 5), 0.0, t_end=1.0, dt=0.1, store=tmp_path / "store",
             block_size=2)  # fmt: skip
    written = sorted((tmp_path / "store").iterdir())
    assert [p.name for p in written] == [".lock", "block-000000.npz", "block-000001.npz",
                                         "block-000002.npz", "sweep.json"]  # fmt: skip
    assert {mode(p) for p in written} == {0o644}
    # no temporary file is left beside them
    assert not [p for p in written if p.name.endswith(".tmp")]


def test_a_missing_folder_is_an_error_and_is_not_created(tmp_path: Path):
    target = tmp_path / "typo" / "dir" / "x.csv"
    with pytest.raises(rm.InvalidArgumentError, match=r"^path = '.*typo/dir/x\.csv': its folder "
                       r"'.*typo/dir' does not exist \(create it first\)"):  # fmt: skip
        atomic_write_text(target, "x\n")
    assert not (tmp_path / "typo").exists()
    traj = rm.simulate(SHIP, 0.1, 0.0, t_end=1.0, dt=0.1)
    with pytest.raises(rm.InvalidArgumentError, match="typo"):
        traj.to_csv(target)
    assert not (tmp_path / "typo").exists()


def test_a_folder_as_the_target_is_an_error_naming_it(tmp_path: Path):
    shown = re.escape(repr(str(tmp_path)))
    with pytest.raises(rm.InvalidArgumentError, match=rf"^path = {shown}: is a folder; give a"):
        atomic_write_text(tmp_path, "x\n")
    assert list(tmp_path.iterdir()) == []  # no temporary file left in the parent either
    (tmp_path / "file").write_text("")
    with pytest.raises(rm.InvalidArgumentError, match=r"its folder '.*/file' is not a folder"):
        atomic_write_text(tmp_path / "file" / "x.csv", "x\n")


@pytest.mark.parametrize("path", [3, None, b"x.csv", ""])
def test_every_writer_names_a_path_that_is_not_one(path):
    # review: the path check was at five call sites; Spectrum.to_csv(3) and .plot(3) still
    # raised a bare TypeError. It is now in the one helper every writer goes through.
    spectrum = rm.waves.jonswap(4.0, 10.0)
    writers = (spectrum.to_csv,) if path is None else (spectrum.to_csv, spectrum.plot)
    for write in writers:  # plot(None) returns the figure unsaved
        with pytest.raises(rm.InvalidArgumentError, match=r"path = .*: must be a path"):
            write(path)


def test_the_folder_is_synced_after_the_rename(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    """The rename is made durable too: an fsync of the folder after the file's (review 23)."""
    import rollmotion._files as files

    synced: list[str] = []
    real = os.fsync

    def record(fd: int) -> None:
        synced.append("folder" if stat.S_ISDIR(os.fstat(fd).st_mode) else "file")
        real(fd)

    monkeypatch.setattr(files.os, "fsync", record)
    atomic_write_bytes(tmp_path / "a.bin", b"x")
    assert synced == ["file", "folder"]


def test_a_symbolic_link_keeps_pointing_at_its_file_which_is_replaced(tmp_path: Path):
    """The temporary file was renamed over the link: the link became a regular file and the
    file it pointed to kept its old content (review 24)."""
    real = tmp_path / "store" / "latest.csv"
    real.parent.mkdir()
    real.write_text("old\n")
    real.chmod(0o640)
    link = tmp_path / "latest.csv"
    link.symlink_to(real)
    atomic_write_text(link, "new\n")
    assert link.is_symlink() and os.readlink(link) == os.fspath(real)
    assert real.read_text() == "new\n" and mode(real) == 0o640
    assert sorted(p.name for p in real.parent.iterdir()) == ["latest.csv"]


def test_a_pipe_is_written_through_and_stays_a_pipe(tmp_path: Path):
    """A pipe (as /dev/stdout is) was replaced by a regular file (review 24)."""
    import threading

    fifo = tmp_path / "out.fifo"
    os.mkfifo(fifo)
    received: list[bytes] = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()), daemon=True)
    reader.start()
    try:
        atomic_write_text(fifo, "t,x\n0,1\n")
    finally:
        reader.join(timeout=10)
        if reader.is_alive():  # nothing came through the pipe: release the reader
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
            reader.join(timeout=10)
    assert fifo.is_fifo() and received == [b"t,x\n0,1\n"]
    assert [p.name for p in tmp_path.iterdir()] == ["out.fifo"]


@pytest.mark.parametrize("name", ["basin.jpg", "basin.eps", "basin.txt"])
def test_a_figure_with_a_suffix_that_is_no_format_is_refused(tmp_path: Path, name: str):
    """PNG data were written under any other suffix (review 24)."""
    basin = rm.safe_basin(SHIP, (-1.2, 1.2), (-1.0, 1.0), n=(3, 3), t_end=1.0, dt=0.1)
    with pytest.raises(rm.InvalidArgumentError, match=rf"\.{name[-3:]} is not a figure format"):
        basin.plot(tmp_path / name)
    assert not (tmp_path / name).exists()
    basin.plot(tmp_path / "basin.PDF")
    basin.plot(tmp_path / "basin")
    assert (tmp_path / "basin.PDF").read_bytes().startswith(b"%PDF")
    assert (tmp_path / "basin").read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize("old", [0o444, 0o400])
def test_a_read_only_file_is_not_replaced(tmp_path: Path, old: int):
    """The rename replaced a read-only file, where open(path, "w") refuses it (review 24)."""
    path = tmp_path / "kept.csv"
    path.write_text("kept\n")
    path.chmod(old)
    with pytest.raises(PermissionError, match=rf"read-only \(mode {old:#o}\).*kept\.csv"):
        atomic_write_text(path, "new\n")
    assert path.read_text() == "kept\n" and mode(path) == old
    assert [p.name for p in tmp_path.iterdir()] == ["kept.csv"]
