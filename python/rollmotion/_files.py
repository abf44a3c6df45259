"""Atomic file output: write to a temporary file beside the target, then rename over it, so
that an interrupted run never leaves a half-written result. A symbolic link's file is the one
replaced (the link stays); a device, a pipe or a socket (``/dev/stdout``) is written through.

The file gets the mode an ordinary ``open(path, "w")`` would give it: an existing file keeps its
own, a new one gets ``0o666 & ~umask`` (``tempfile.mkstemp`` alone would leave every result
``0o600``, unreadable to colleagues or a web server). A missing folder is an error, not created:
``--out /typo/dir/x.csv`` must not leave ``/typo/dir`` behind.
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from pathlib import Path

from ._validation import path_like
from .errors import InvalidArgumentError


def _umask() -> int:
    """The process's umask, read without changing it where the system says it (Linux 4.7+),
    else by setting and restoring it.
    """
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _mode_for(target: Path) -> int:
    """The permission bits of ``target`` when it exists, else those a new file gets."""
    try:
        return stat.S_IMODE(target.stat().st_mode) & 0o777
    except OSError:
        return 0o666 & ~_umask()


def _checked_target(path: str | os.PathLike[str]) -> Path:
    target = path_like("path", path)  # every writer's check: 3 or None is named, not a TypeError
    shown = repr(os.fspath(path))
    if target.is_dir():
        raise InvalidArgumentError(f"path = {shown}: is a folder; give a file's name in it")
    folder = target.parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise InvalidArgumentError(
            f"path = {shown}: its folder {os.fspath(folder)!r} {what} (create it first)"
        )
    return target


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Writes ``data`` to ``path`` atomically (a temporary file in its folder, renamed over it).

    Where ``path`` is a symbolic link, the file it points to is replaced and the link kept;
    where it is a device, a pipe or a socket (``/dev/stdout``), the data are written through; a
    read-only file is not replaced (see :func:`check_replaceable`).

    Parameters
    ----------
    path : path-like
        The file; its folder must exist.
    data : bytes
        The content.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InvalidArgumentError
        ``path`` is not a path, is a folder, or its folder does not exist (it is not created).
    OSError
        The file cannot be written, or is read-only (the message names ``path``).
    """
    target = _checked_target(path)
    if is_stream(target):
        # /dev/stdout, a named pipe, a device: written through; a file renamed over it would
        # replace it (as root, `--out /dev/full` left a regular file in /dev)
        try:
            with open(target, "wb") as handle:
                handle.write(data)
        except OSError as err:
            raise type(err)(err.errno, err.strerror, os.fspath(target)) from None
        return target
    # a symbolic link's file is replaced, not the link (which would become a copy beside it)
    real = Path(os.path.realpath(target))
    mode = _mode_for(real)
    check_replaceable(real, os.fspath(target))
    try:
        fd, tmp = tempfile.mkstemp(dir=real.parent, prefix=f".{real.name}.", suffix=".tmp")
    except OSError as err:
        raise type(err)(err.errno, err.strerror, os.fspath(target)) from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, real)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _sync_folder(real.parent)
    return target


def check_replaceable(path: Path, shown: str) -> None:
    """Refuses to replace an existing file that is read-only (no write bit, or not writable by
    this user): renaming over it would succeed where ``open(path, "w")`` fails, and a read-only
    file is how a result is kept.

    Raises
    ------
    PermissionError
        Naming ``shown`` and the file's mode.
    """
    try:
        mode = stat.S_IMODE(path.stat().st_mode)
    except OSError:
        return  # a new file
    if not mode & 0o222 or not os.access(path, os.W_OK):
        raise PermissionError(errno.EACCES, f"read-only (mode {mode:#o}); make it writable to "
                              "replace it, or write another file", shown)  # fmt: skip


def is_stream(path: Path) -> bool:
    """Whether ``path`` exists and is not a regular file or a folder: a device, a pipe or a
    socket (``/dev/stdout``), which is written through rather than replaced.
    """
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def _sync_folder(folder: Path) -> None:
    """Syncs ``folder`` (fsync), so that the rename itself survives a power cut (POSIX; where a
    folder cannot be opened or synced, as on Windows, the file's own fsync is all there is).
    """
    try:
        fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        return  # some file systems refuse fsync of a folder: nothing more can be done
    finally:
        os.close(fd)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Writes ``text`` as UTF-8 to ``path`` atomically (see :func:`atomic_write_bytes`).

    Parameters
    ----------
    path : path-like
        The file; its folder must exist.
    text : str
        The content.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InvalidArgumentError
        ``path`` is not a path, is a folder, or its folder does not exist (it is not created).
    OSError
        The file cannot be written (the message names ``path``).
    """
    return atomic_write_bytes(path, text.encode("utf-8"))
