"""Sweep stores: a folder of the finished blocks of one sweep, each block carrying its identity.

A block's results are decided by the model, the grid (every argument of the kernel that can
change a bit: t_end, dt, capsize_angle, keep_every, ...), the block's range and its slice of the
per-trajectory inputs (x0, v0, ``params``), the version of the results' format, and the build of
the core that computed them (rollmotion's version and the SHA-256 of the extension module's
file: the kernels' numerics change within one version number without a change of the results'
format, as the seaway's coarse grid by recurrences did (commit 5d01a43, after the stores), so
that a store of an older build resumed with the bits of another). Each block
file records a digest of each of these parts; the folder's manifest ``sweep.json`` records them
for the whole sweep, the model and the grid in full so that a mismatch can be told in words.

On resume:

- a manifest of another sweep is an error that names the parts that differ (the model's first
  differing coefficient and both values, the grid's, or "the initial states and parameters");
  the same sweep in another split into blocks is told as such, with the block_size to pass
  (the manifest records it, and :func:`rollmotion.sweep` takes it by default, so that a store
  filled on a dask cluster resumes on another one, or without one);
- a block file whose identity is not its slot's (the manifest was deleted and another sweep run,
  or a file was copied over another) is an error that names the file and the parts that differ:
  the folder holds results that are not this sweep's, and rollmotion never overwrites them;
- a block file that cannot be read (truncated, empty, corrupt: the zip's CRC catches flipped
  bits) is computed again, with a :class:`~rollmotion.errors.RollMotionWarning`;
- a file where the manifest or a block goes that rollmotion did not write (JSON that reads but
  is not a manifest, an npz that reads whole but has no identity, a folder) is an error: it is
  the user's, and never written over;
- a folder without a manifest (deleted, or never written) has its block files checked before a
  manifest is written for this sweep, so that a refused sweep never claims them.

The choice, error rather than recomputation for a file of another sweep: such a folder holds
results someone computed, perhaps for hours, and a mismatch is most often a wrong path or a
changed script; an error that says what differs lets them decide, and loses nothing.

Blocks are written atomically (a temporary file renamed over the target, the folder synced
after), so a process killed at any moment leaves whole blocks or none; the temporary files it
leaves behind are removed by the next sweep that takes the folder's write lock (below), which
no other writer then holds.

A sweep that writes to the folder (its manifest, or a missing block) holds an exclusive lock on
its file ``.lock`` (``flock``, which the system drops when the process ends, however it ends)
until it returns: another sweep that would write there meanwhile is an error that names the
holder, so that two sweeps started on one empty folder no longer both write a manifest and
then each other's blocks. Reading a complete store takes no lock (it works in a read-only
folder, and two readers at once); where ``flock`` is missing (Windows) or refused by the file
system, sweeps run unguarded, as before. The ``.lock`` file stays: removing it would let a
sweep that opened it before the removal and one that creates it anew hold two locks at once.

The inputs are hashed once, block by block, on all cores (SHA-256, the fastest of hashlib's
here): see BENCHMARKS.md for what it costs. The digest of the whole sweep is that of the
blocks' digests; when only the split differs from a manifest's, the inputs are hashed again in
the stored split to tell whether they are the same.

The checks of the values themselves (finite, names the model has, lengths) are the core's, and
:func:`rollmotion.sweep` runs them before a store is opened, so that a refused sweep never
claims a folder.
"""

from __future__ import annotations

import dataclasses
import enum
import errno
import functools
import hashlib
import io
import json
import math
import os
import re
import socket
import tempfile
import warnings
import zipfile
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._validation import path_like, shown

try:
    import fcntl
except ImportError:  # pragma: no cover (Windows: sweeps run without the lock)
    fcntl = None  # type: ignore[assignment]
from .errors import InvalidArgumentError, RollMotionWarning

__all__ = [
    "RESULTS_VERSION",
    "BlockStore",
    "canonical",
    "core_build",
    "digest",
    "stored_block_size",
]

#: The version of a block's results: bump it when the arrays a block holds, or their values for
#: the same inputs, change (a new status code, a new rule for the last step, a new array). It
#: does not depend on the kernel copy (AVX-512, AVX2, baseline), which gives the same bits.
RESULTS_VERSION = 2

_MANIFEST = "sweep.json"
_LOCK = ".lock"
# the temporary files of atomic_write_bytes (".<target>.<8 of mkstemp's characters>.tmp") for
# the manifest and the blocks, and those of check_writable
_TEMPORARY = re.compile(r"\.(?:block-\d{6}\.npz|sweep\.json|write-check)\.[a-z0-9_]{8}\.tmp")
_IDENTITY = "__identity__"
_KIND = "rollmotion sweep store"
# Parts of a sweep's identity, in the order a message lists them.
_PARTS = ("results_version", "core", "model", "grid", "extra", "inputs", "blocks")
_PART_NAMES = {
    "results_version": "the results' format version differs",
    "core": "the build of rollmotion's core that computed it differs",
    "model": "the model differs",
    "grid": "the grid (t_end, dt, capsize angle, kept points) differs",
    "extra": "the sweep's other inputs differ",
    "inputs": "the initial states and per-trajectory parameters differ",
    "blocks": "the split into blocks differs",
    "range": "the block's range differs",
}
_PARALLEL_BYTES = 1 << 24  # inputs above 16 MB are hashed on all cores
_SMALL_ARRAY = 32  # arrays up to this size are described by their values, larger by a digest


def core_build() -> dict[str, str]:
    """What identifies the compiled core: rollmotion's version and the SHA-256 of the extension
    module's file (hashed once per file, size and modification time: 6 ms for the 5.9 MB file here).

    Every kernel copy (AVX-512, AVX2, baseline) is in the one file and gives the same bits, so
    the processor does not enter; a rebuild of the same sources with the same toolchain gives
    the same file. A core whose file cannot be read is identified by its version alone.
    """
    from . import _rollcore

    version = str(getattr(_rollcore, "__version__", "unknown"))
    where = getattr(_rollcore, "__file__", None)
    try:
        found = os.stat(where) if where else None
    except OSError:
        found = None
    if where is None or found is None:
        return {"version": version, "build": "unknown"}
    return {"version": version,
            "build": _file_digest(os.fspath(where), found.st_size, found.st_mtime_ns)}  # fmt: skip


@functools.lru_cache(maxsize=4)
def _file_digest(path: str, size: int, mtime_ns: int) -> str:
    """The SHA-256 of a file (its size and time key the cache, so that a rebuilt file is read
    again).
    """
    del size, mtime_ns
    h = hashlib.sha256()
    try:
        with open(path, "rb") as handle:
            for chunk in iter(lambda: handle.read(1 << 20), b""):
                h.update(chunk)
    except OSError:
        return "unknown"
    return h.hexdigest()


def canonical(obj: Any) -> Any:
    """A JSON description of ``obj`` that determines it completely.

    Dataclasses (the model and its terms) are described field by field with their type, so a
    term added to the model is part of the description without any change here (a field whose
    ``metadata`` has ``"identity": False`` is left out: it does not change what a sweep
    computes, as a spectrum's closed-form tail beyond its grid); arrays by
    dtype, shape and values (or a SHA-256 of their bytes when large); floats exactly (JSON
    writes the shortest repr that round-trips). An object of any other type is a TypeError: a
    programming error, to be added here rather than left out of the identity.
    """
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, enum.Enum):
        return {"enum": _type_name(obj), "value": canonical(obj.value)}
    if isinstance(obj, (int, np.integer, float, np.floating)):
        return _number(obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        fields = {f.name: canonical(getattr(obj, f.name)) for f in dataclasses.fields(obj)
                  if f.metadata.get("identity", True)}  # fmt: skip
        return {"type": _type_name(obj), "fields": fields}
    return _container(obj)


def _number(value: float | np.integer[Any] | np.floating[Any]) -> Any:
    if isinstance(value, (int, np.integer)):
        return int(value)
    number = float(value)
    return number if math.isfinite(number) else {"float": repr(number)}


def _container(obj: Any) -> Any:
    if isinstance(obj, np.ndarray):
        return _array_description(obj)
    if isinstance(obj, Mapping):
        return {str(key): canonical(value) for key, value in sorted(obj.items())}
    if isinstance(obj, (tuple, list)):
        return [canonical(value) for value in obj]
    raise TypeError(
        f"rollmotion._store.canonical: cannot describe a {type(obj).__name__}; add it there so "
        "that sweep stores know what decides their results"
    )


def _type_name(obj: Any) -> str:
    kind = type(obj)
    return f"{kind.__module__}.{kind.__qualname__}"


def _array_description(array: NDArray[Any]) -> dict[str, Any]:
    described: dict[str, Any] = {"dtype": array.dtype.str, "shape": list(array.shape)}
    if array.size <= _SMALL_ARRAY and array.dtype.kind in "biuf":
        described["values"] = [canonical(v) for v in array.ravel().tolist()]
    else:
        described["sha256"] = hashlib.sha256(np.ascontiguousarray(array).data).hexdigest()
    return described


def digest(description: Any) -> str:
    """The SHA-256 of a :func:`canonical` description (keys sorted, no spaces)."""
    text = json.dumps(description, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _roundtrip(description: Any) -> Any:
    """The description as it reads back from JSON (tuples become lists)."""
    return json.loads(json.dumps(description))


def _first_difference(old: Any, new: Any, path: str) -> str | None:
    """Where two descriptions first differ, as 'restoring.c3 = -1.0 in the store, -0.5 now'."""
    if isinstance(old, dict) and isinstance(new, dict):
        return _first_difference_of_dicts(old, new, path)
    if isinstance(old, list) and isinstance(new, list) and len(old) == len(new):
        for i, (a, b) in enumerate(zip(old, new)):
            found = _first_difference(a, b, f"{path}[{i}]")
            if found:
                return found
        return None
    return None if old == new else f"{path} = {_short(old)} in the store, {_short(new)} now"


def _first_difference_of_dicts(old: dict[str, Any], new: dict[str, Any], path: str) -> str | None:
    if "type" in old and old.get("type") != new.get("type"):
        return f"{path} is a {old['type']} in the store, a {new.get('type')} now"
    for key in sorted((set(old) | set(new)) - {"type"}):
        step = path if key == "fields" else f"{path}.{key}"
        found = _first_difference(old.get(key), new.get(key), step)
        if found:
            return found
    return None


def _short(value: Any) -> str:
    return shown(value) if not isinstance(value, (dict, list)) else shown(json.dumps(value))


class BlockStore:
    """The folder of one sweep's finished blocks (see the module doc).

    Parameters
    ----------
    folder : path-like
        Created when missing.
    model : object
        The model, described by :func:`canonical`.
    grid : mapping
        Every argument of the kernel that can change its results.
    inputs : mapping of str to ndarray (n,)
        The per-trajectory inputs; each block holds its slice of every one.
    blocks : sequence of (start, end)
        The ranges of the blocks.
    extra : mapping, optional
        Other parts of the sweep's identity (a seaway, ...), described by :func:`canonical`.

    Raises
    ------
    InvalidArgumentError
        The folder cannot be used, or holds another sweep (the message names what differs).
    """

    def __init__(
        self,
        folder: Any,
        *,
        model: Any,
        grid: Mapping[str, Any],
        inputs: Mapping[str, NDArray[np.float64]],
        blocks: Sequence[tuple[int, int]],
        extra: Mapping[str, Any] | None = None,
    ) -> None:
        self.folder = path_like("store", folder)
        self.blocks = [(int(start), int(end)) for start, end in blocks]
        self._n = self.blocks[-1][1] if self.blocks else 0
        self._described = {
            "results_version": RESULTS_VERSION,
            "core": core_build(),
            "model": _roundtrip(canonical(model)),
            "grid": _roundtrip(canonical(dict(grid))),
            "extra": _roundtrip(canonical(dict(extra or {}))),
        }
        self._shared = {part: digest(value) for part, value in self._described.items()}
        names = sorted(inputs)
        arrays = [np.ascontiguousarray(inputs[name], dtype="<f8") for name in names]
        self._names, self._arrays = names, arrays
        self._block_inputs = _block_digests(names, arrays, self.blocks)
        self._whole = {
            **self._shared,
            "inputs": _whole_inputs_digest(names, arrays, self._block_inputs),
            "blocks": digest(self.blocks),
        }
        self._warned: set[Path] = set()
        self._lock_fd: int | None = None
        try:
            self._open()
        except BaseException:
            self.release()
            raise

    # -- the manifest ------------------------------------------------------------------------
    def _where(self) -> str:
        return f"store = {os.fspath(self.folder)!r}"

    def _open(self) -> None:
        from ._files import atomic_write_text

        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise InvalidArgumentError(f"{self._where()}: cannot be used ({err})") from None
        if not (self.folder / _MANIFEST).is_file():
            self.lock()  # this sweep will write the manifest, unless another has meanwhile
        found = self._read_manifest()
        if found is not None:
            differ = [p for p in _PARTS if found["digests"].get(p) != self._whole[p]]
            split = self._split_difference(found, differ)
            if split:
                raise InvalidArgumentError(f"{self._where()}: {split}")
            if differ:
                raise InvalidArgumentError(
                    f"{self._where()}: holds another sweep: "
                    f"{self._explain(differ, found)}; use an empty "
                    "folder (or delete this one to compute it again)"
                )
            return
        self.lock()  # an unreadable manifest, written again
        self._check_existing_blocks()
        meta = {"kind": _KIND, "digests": self._whole, "described": self._described,
                "n_blocks": len(self.blocks), "n": self._n,
                "block_size": _regular_block_size(self.blocks)}  # fmt: skip
        try:
            atomic_write_text(self.folder / _MANIFEST, json.dumps(meta, indent=1) + "\n")
        except OSError as err:
            raise InvalidArgumentError(f"{self._where()}: cannot be written ({err})") from None

    def _read_manifest(self) -> dict[str, Any] | None:
        """The manifest when there is a readable one (None, with a warning, when unreadable)."""
        manifest = self.folder / _MANIFEST
        if not manifest.exists():
            return None
        self._refuse_other_kind(manifest)
        try:
            found = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            found = None
        if isinstance(found, dict) and "fingerprint" in found:
            raise InvalidArgumentError(
                f"{self._where()}: was written by an older rollmotion (format "
                f"{found.get('format')}, without block identities); use an empty folder"
            )
        if found is not None and not (isinstance(found, dict) and found.get("kind") == _KIND):
            # JSON that reads, but not a manifest: a file of the user's, not a damaged one
            self._refuse_other_kind(manifest, "a JSON file that is not a store's manifest")
        if not (isinstance(found, dict) and isinstance(found.get("digests"), dict)):
            warnings.warn(
                f"{self._where()}: {_MANIFEST} is unreadable; it is written again and each "
                "block is checked against its own identity",
                RollMotionWarning,
                stacklevel=5,
            )
            return None
        return found

    def _split_difference(self, found: Mapping[str, Any], differ: Sequence[str]) -> str | None:
        """When only the split differs: what to pass (the inputs are digested block by block,
        so that they are compared under the split the store was written with); else None.
        """
        stored = found.get("block_size")
        if set(differ) != {"blocks", "inputs"} or not isinstance(stored, int) or stored < 1:
            return None
        if found.get("n") != self._n:
            return None
        blocks = [(s, min(s + stored, self._n)) for s in range(0, self._n, stored)]
        again = _whole_inputs_digest(
            self._names, self._arrays, _block_digests(self._names, self._arrays, blocks)
        )
        if again != found["digests"].get("inputs"):
            return None
        now = _regular_block_size(self.blocks)
        return (
            f"holds this sweep split into blocks of {stored} trajectories, block_size = "
            f"{now if now is not None else 'irregular'} now; pass block_size={stored} (or leave "
            "block_size out: a store's own split is the default)"
        )

    def _explain(self, differ: Sequence[str], found: Mapping[str, Any]) -> str:
        """Words for the parts that differ, with the first differing value where it is known."""
        described = found.get("described", {})
        said = []
        for part in differ:
            text = _PART_NAMES[part]
            if part == "blocks":
                text += f" ({found.get('n_blocks', '?')} in the store, {len(self.blocks)} now)"
            elif part == "inputs" and "blocks" in differ and "block_size" not in found:
                # an older manifest: its inputs' digest is of its own blocks' digests
                text = (
                    "the initial states and per-trajectory parameters cannot be compared under "
                    "another split (pass the block_size the store was written with)"
                )
            elif part == "core" and "core" not in described:
                text += " (the store does not record it: an older rollmotion wrote it)"
            elif part in ("core", "model", "grid", "extra") and part in described:
                detail = _first_difference(described[part], self._described[part], part)
                if detail:
                    text += f" ({detail})"
            elif part == "results_version" and "results_version" in described:
                text += (f" ({described['results_version']} in the store, "
                         f"{RESULTS_VERSION} now)")  # fmt: skip
            said.append(text)
        return ", ".join(said)

    def lock(self) -> None:
        """Takes the folder's write lock (once; kept until :meth:`release`).

        Raises
        ------
        InvalidArgumentError
            Another process holds it (the message names it, as it wrote itself in the file).
        """
        if self._lock_fd is not None or fcntl is None:
            return
        try:
            fd = os.open(self.folder / _LOCK, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError:
            return  # a folder this process cannot write: check_writable says so when it matters
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as err:
            holder = os.pread(fd, 200, 0).decode("utf-8", "replace").strip()
            os.close(fd)
            if err.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                return  # a file system without flock: unguarded, as before
            raise InvalidArgumentError(
                f"{self._where()}: in use by another sweep that writes to it "
                f"({holder or 'a process'}); wait for it to end, or use another folder"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"process {os.getpid()} on {socket.gethostname()}\n".encode(), 0)
        self._lock_fd = fd
        self._remove_temporaries()

    def _remove_temporaries(self) -> None:
        """Removes the temporary files of writers killed before their rename (only the names
        rollmotion gives them): with the write lock held, no writer has one open.
        """
        for path in self.folder.iterdir():
            if _TEMPORARY.fullmatch(path.name) and path.is_file() and not path.is_symlink():
                path.unlink(missing_ok=True)

    def release(self) -> None:
        """Drops the write lock, if held."""
        if self._lock_fd is not None:
            os.close(self._lock_fd)  # closing the descriptor drops its flock
            self._lock_fd = None

    def check_writable(self, missing: int) -> None:
        """Refuses, before a block is computed, a folder that cannot take a block file (a
        read-only store resumed: each block computed would be lost when it was saved).

        Raises
        ------
        InvalidArgumentError
            A temporary file cannot be created in the folder (the message says why).
        """
        try:
            fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=".write-check.", suffix=".tmp")
        except OSError as err:
            raise InvalidArgumentError(
                f"{self._where()}: cannot be written ({err.strerror or err}): the {missing} "
                f"missing blocks of {len(self.blocks)} would be computed and lost; make the "
                "folder writable, or copy it to one that is"
            ) from None
        os.close(fd)
        Path(tmp).unlink(missing_ok=True)

    # -- blocks ------------------------------------------------------------------------------
    def path(self, index: int) -> Path:
        """The file of block ``index``."""
        return self.folder / f"block-{index:06d}.npz"

    def _identity(self, index: int) -> dict[str, Any]:
        return {**self._shared, "inputs": self._block_inputs[index],
                "range": list(self.blocks[index])}  # fmt: skip

    def load(self, index: int) -> dict[str, NDArray[Any]] | None:
        """The results of block ``index`` when its file holds them; None when there is no file
        or it cannot be read (with a warning: it is computed again).

        Raises
        ------
        InvalidArgumentError
            The file holds the results of another block or another sweep.
        """
        path = self.path(index)
        if not path.exists():
            return None
        read = self._read(path)
        if read is None:
            return None
        out, identity = read
        self._check_identity(index, identity, path)
        complaint = _check_arrays(out, identity.get("arrays"))
        if complaint:
            self._unreadable(path, complaint)
            return None
        return out

    def _read(self, path: Path) -> tuple[dict[str, NDArray[Any]], dict[str, Any]] | None:
        """The arrays and the identity of a block file; None (with a warning) if unreadable.

        Raises
        ------
        InvalidArgumentError
            The path is not a file, or an npz file that reads whole but has no identity: not
            a block of a store (a file of the user's), which is never written over.
        """
        self._refuse_other_kind(path)
        try:
            # numpy leaves the file open when it is not a zip: the handle is ours to close
            with path.open("rb") as handle, np.load(handle, allow_pickle=False) as data:
                out = {name: data[name] for name in data.files}
        except (OSError, ValueError, EOFError, zipfile.BadZipFile) as err:
            self._unreadable(path, f"{type(err).__name__}: {err}")
            return None
        if _IDENTITY not in out:
            self._refuse_other_kind(path, f"an npz file of arrays {sorted(out)}, without identity")
        try:
            identity = json.loads(str(out.pop(_IDENTITY)[()]))
            if not isinstance(identity, dict):
                raise TypeError("its identity is not a mapping")  # noqa: TRY301 (one handler)
        except (ValueError, TypeError) as err:
            self._unreadable(path, f"{type(err).__name__}: {err}")
            return None
        return out, identity

    def _refuse_other_kind(self, path: Path, what: str | None = None) -> None:
        """Refuses a file the store would write over that is not one of its own: ``what`` it
        is, or anything but a regular file (a folder, a device) when ``what`` is None.
        """
        if what is None:
            if path.is_file() or not path.exists():
                return
            what = "not a file"
        raise InvalidArgumentError(
            f"{self._where()}: {path.name} is {what}, not one rollmotion wrote; it is never "
            "written over: use another folder for the store, or move it"
        )

    def _check_identity(self, index: int, identity: Mapping[str, Any], path: Path) -> None:
        if index >= len(self.blocks):
            raise InvalidArgumentError(
                f"{self._where()}: holds {path.name}, beyond the {len(self.blocks)} blocks of this "
                "sweep: the folder holds results of another sweep; use an empty folder"
            )
        expected = self._identity(index)
        differ = [key for key in (*_PARTS, "range") if key in expected
                  and identity.get(key) != expected[key]]  # fmt: skip
        if not differ:
            return
        what = ", ".join(_PART_NAMES[key] for key in differ)
        held = identity.get("range")
        if "range" in differ and isinstance(held, list) and len(held) == 2:
            what += f" (it holds trajectories {held[0]} to {held[1] - 1})"
        start, end = self.blocks[index]
        raise InvalidArgumentError(
            f"{self._where()}: {path.name} is not block {index} of this sweep (trajectories "
            f"{start} to {end - 1}): {what}; the folder holds results of another sweep, or a "
            "file was copied over another: use an empty folder, or delete the file to compute "
            "it again"
        )

    def _check_existing_blocks(self) -> None:
        """Before a new manifest is written over a folder without one: its blocks are this
        sweep's, or the folder is refused (it would otherwise claim them for this sweep).
        """
        for path in sorted(self.folder.glob("block-*.npz")):
            try:
                index = int(path.stem.removeprefix("block-"))
            except ValueError:
                continue
            read = self._read(path)
            if read is not None:
                self._check_identity(index, read[1], path)

    def _unreadable(self, path: Path, why: str) -> None:
        if path in self._warned:
            return
        self._warned.add(path)
        warnings.warn(
            f"{self._where()}: {path.name} is unreadable ({why}); the block is computed again",
            RollMotionWarning,
            stacklevel=4,
        )

    def save(self, index: int, out: Mapping[str, Any]) -> None:
        """Writes the arrays of ``out`` as block ``index``, atomically, with its identity."""
        from ._files import atomic_write_bytes

        arrays = {k: v for k, v in out.items() if isinstance(v, np.ndarray)}
        if isinstance(out.get("isa"), str):
            arrays["isa"] = np.array(out["isa"])  # the kernel copy, for SweepResult.isa on resume
        identity = self._identity(index)
        identity["arrays"] = {k: [v.dtype.str, list(v.shape)] for k, v in arrays.items()}
        buffer = io.BytesIO()
        members: dict[str, Any] = {_IDENTITY: np.array(json.dumps(identity, sort_keys=True))}
        members.update(arrays)
        np.savez(buffer, **members)
        atomic_write_bytes(self.path(index), buffer.getvalue())


def _regular_block_size(blocks: Sequence[tuple[int, int]]) -> int | None:
    """The size of the blocks when every block but the last has it (None otherwise)."""
    if not blocks:
        return None
    size = blocks[0][1] - blocks[0][0]
    regular = all(end - start == size and start == i * size
                  for i, (start, end) in enumerate(blocks[:-1]))  # fmt: skip
    last_start, last_end = blocks[-1]
    ok = regular and last_start == (len(blocks) - 1) * size and 0 < last_end - last_start <= size
    return size if ok else None


def stored_block_size(folder: Any) -> int | None:
    """The block size a store's manifest records (None without a readable one, or for a store
    written before it was recorded): the split a resumed sweep takes by default.
    """
    try:
        found = json.loads((Path(folder) / _MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError, TypeError):
        return None
    size = found.get("block_size") if isinstance(found, dict) else None
    return size if isinstance(size, int) and not isinstance(size, bool) and size > 0 else None


def _whole_inputs_digest(
    names: Sequence[str], arrays: Sequence[NDArray[np.float64]], block_digests: Sequence[str]
) -> str:
    return digest([len(arrays[0]) if arrays else 0, list(names), list(block_digests)])


def _block_digests(
    names: Sequence[str], arrays: Sequence[NDArray[np.float64]], blocks: Sequence[tuple[int, int]]
) -> list[str]:
    """The digest of each block's slices of the inputs, blocks hashed on all cores (hashlib
    releases the interpreter while it hashes).
    """

    def one(block: tuple[int, int]) -> str:
        start, end = block
        return _inputs_digest(names, [a[start:end] for a in arrays])

    size = sum(a.nbytes for a in arrays)
    workers = min(len(blocks), os.cpu_count() or 1)
    if workers < 2 or size < _PARALLEL_BYTES:
        return [one(block) for block in blocks]
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(workers) as pool:
        return list(pool.map(one, blocks))


def _inputs_digest(names: Sequence[str], slices: Sequence[NDArray[np.float64]]) -> str:
    h = hashlib.sha256(json.dumps([list(names), [len(s) for s in slices]]).encode())
    for array in slices:
        h.update(array.data)
    return h.hexdigest()


def _check_arrays(out: Mapping[str, NDArray[Any]], recorded: Any) -> str | None:
    """A complaint when the arrays read are not those the block was written with."""
    if not isinstance(recorded, dict) or set(recorded) != set(out):
        return "its arrays are not those it was written with"
    for name, array in out.items():
        if [array.dtype.str, list(array.shape)] != recorded[name]:
            found = f"{array.dtype.str} {list(array.shape)}"
            return f"array {name} is {found}, written as {recorded[name]}"
    return None
