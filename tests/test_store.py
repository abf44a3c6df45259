"""Sweep stores (rollmotion._store): every block knows what determines it.

A store must never hand back results of another sweep (another model, grid, inputs or split),
nor a block in the place of another; a block that cannot be read is computed again with a
warning; a sweep killed at any moment resumes to exactly the uninterrupted result.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

import rollmotion as rm
from rollmotion._store import RESULTS_VERSION, canonical, digest
from rollmotion.models import COEFFICIENTS

# A softening ship in a beam sea: part of the states capsize (capsize angle 1.0 rad).
WAVE = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0), rm.Harmonic(0.1, 0.85))
# A ship that capsizes from every state of the grid below (the wave is far too strong).
STORM = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0), rm.Harmonic(2.0, 0.85))
RUN = {"t_end": 40.0, "dt": 0.05, "capsize_angle": 1.0}
_grid = np.meshgrid(np.linspace(-0.9, 0.9, 30), np.linspace(-0.6, 0.6, 20))
X0, V0 = (np.ascontiguousarray(a.ravel()) for a in _grid)  # 600 states


def identical(a: rm.SweepResult, b: rm.SweepResult) -> bool:
    arrays_a, arrays_b = a.arrays(), b.arrays()
    return arrays_a.keys() == arrays_b.keys() and all(
        np.array_equal(arrays_a[k], arrays_b[k], equal_nan=True) for k in arrays_a
    )


@pytest.fixture(scope="module")
def wave() -> rm.SweepResult:
    return rm.sweep(WAVE, X0, V0, **RUN)


def stored(folder: Path, model: rm.RollModel = WAVE, **options: object) -> rm.SweepResult:
    kwargs = {**RUN, "block_size": 100, **options}
    x0 = kwargs.pop("x0", X0)
    return rm.sweep(model, x0, V0, store=folder, **kwargs)  # type: ignore[arg-type]


def blocks(folder: Path) -> list[Path]:
    return sorted(folder.glob("block-*.npz"))


# -- identity ------------------------------------------------------------------------------------
def test_a_stored_sweep_equals_the_plain_one_and_reads_back(tmp_path: Path, wave) -> None:
    assert identical(stored(tmp_path), wave)
    assert len(blocks(tmp_path)) == 6
    manifest = json.loads((tmp_path / "sweep.json").read_text())
    assert manifest["described"]["results_version"] == RESULTS_VERSION
    assert manifest["described"]["model"]["fields"]["restoring"]["fields"]["c3"] == -1.0
    assert identical(stored(tmp_path), wave)  # every block read back


def test_without_the_manifest_another_model_never_reuses_the_blocks(tmp_path: Path) -> None:
    # The case: the manifest gone, a sweep of another model found the old blocks and
    # returned their capsize fraction (0.537) instead of its own (1.0).
    assert rm.sweep(STORM, X0, V0, **RUN).capsize_fraction == 1.0
    assert stored(tmp_path).capsize_fraction < 0.9
    (tmp_path / "sweep.json").unlink()
    with pytest.raises(rm.InvalidArgumentError, match=r"block-000000\.npz is not block 0") as err:
        stored(tmp_path, STORM)
    assert "the model differs" in str(err.value)
    assert "use an empty folder, or delete the file" in str(err.value)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            {"model": STORM},
            r"the model differs \(model\.forcing\.amplitude = 0\.1 in the store, "
            r"2\.0 now\)",
        ),
        ({"dt": 0.04}, r"the grid .* differs \(grid\.dt = 0\.05 in the store, 0\.04 now\)"),
        ({"capsize_angle": 1.1}, r"grid\.capsize_angle = 1\.0 in the store, 1\.1 now"),
        ({"keep_every": 10}, r"grid\.keep_every = None in the store, 10 now"),
        ({"x0": X0 + 1e-12}, "the initial states and per-trajectory parameters differ"),
        ({"params": {"d1": np.full(600, 0.1)}}, "the initial states and per-trajectory"),
        # another split of other states: both are said (the same states: see below)
        (
            {"block_size": 120, "x0": X0 + 1e-12},
            r"the initial states .* differ, the split into blocks differs \(6 in the store, 5 now",
        ),
    ],
)
def test_a_manifest_of_another_sweep_names_what_differs(
    tmp_path: Path, change: dict[str, object], message: str
) -> None:
    stored(tmp_path)
    with pytest.raises(rm.InvalidArgumentError, match="holds another sweep") as err:
        stored(tmp_path, **change)  # type: ignore[arg-type]
    assert err.match(message)
    assert len(str(err.value).splitlines()) == 1


def test_a_block_copied_over_another_is_detected(tmp_path: Path) -> None:
    stored(tmp_path)
    shutil.copyfile(tmp_path / "block-000000.npz", tmp_path / "block-000003.npz")
    with pytest.raises(rm.InvalidArgumentError, match=r"block-000003\.npz is not block 3") as err:
        stored(tmp_path)
    assert "the block's range differs (it holds trajectories 0 to 99)" in str(err.value)
    assert "trajectories 300 to 399" in str(err.value)


def test_the_same_states_in_another_order_are_not_the_same_sweep(tmp_path: Path) -> None:
    stored(tmp_path)
    (tmp_path / "sweep.json").unlink()
    swapped = np.concatenate([X0[100:200], X0[:100], X0[200:]])
    with pytest.raises(rm.InvalidArgumentError, match="the initial states"):
        stored(tmp_path, x0=swapped)


def test_an_older_store_is_refused(tmp_path: Path) -> None:
    (tmp_path / "sweep.json").write_text(json.dumps({"fingerprint": "ab12", "format": 1}))
    with pytest.raises(rm.InvalidArgumentError, match="older rollmotion"):
        stored(tmp_path)


def test_an_unreadable_manifest_is_rewritten_and_the_blocks_still_checked(
    tmp_path: Path, wave
) -> None:
    stored(tmp_path)
    (tmp_path / "sweep.json").write_text("{not json")
    with pytest.warns(rm.RollMotionWarning, match="sweep.json is unreadable"):
        assert identical(stored(tmp_path), wave)
    assert json.loads((tmp_path / "sweep.json").read_text())["kind"] == "rollmotion sweep store"


# -- damaged block files ----------------------------------------------------------------------
def _truncate(path: Path) -> None:
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def _empty(path: Path) -> None:
    path.write_bytes(b"")


def _flip_a_bit(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0x10  # inside the arrays: the zip's CRC-32 no longer matches
    path.write_bytes(bytes(data))


def _garbage(path: Path) -> None:
    path.write_bytes(b"PK\x03\x04" + os.urandom(200))


@pytest.mark.parametrize("damage", [_truncate, _empty, _flip_a_bit, _garbage])
def test_a_damaged_block_is_computed_again_with_a_warning(tmp_path: Path, wave, damage) -> None:
    stored(tmp_path)
    target = tmp_path / "block-000002.npz"
    damage(target)
    with pytest.warns(rm.RollMotionWarning, match=r"block-000002\.npz is unreadable") as caught:
        assert identical(stored(tmp_path), wave)
    ours = [w for w in caught if issubclass(w.category, rm.RollMotionWarning)]
    assert len(ours) == len(caught) == 1, "only the damaged block is computed again"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert identical(stored(tmp_path), wave)  # and it was written again, whole


def test_a_block_with_other_arrays_is_computed_again(tmp_path: Path, wave) -> None:
    stored(tmp_path)
    target = tmp_path / "block-000001.npz"
    with np.load(target) as data:
        members = {name: data[name] for name in data.files}
    members["status"] = members["status"][:50]  # a hand-edited block
    np.savez(target, **members)
    with pytest.warns(rm.RollMotionWarning, match="array status is"):
        assert identical(stored(tmp_path), wave)


# -- a real kill -----------------------------------------------------------------------------------
_CHILD = """
import numpy as np, rollmotion as rm, sys
m = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0), rm.Harmonic(0.1, 0.85))
x0 = np.linspace(-0.3, 0.3, 2000); v0 = np.linspace(0.2, -0.2, 2000)
print("started", flush=True)
rm.sweep(m, x0, v0, t_end=20000.0, dt=0.05, capsize_angle=1.0, store=sys.argv[1], block_size=100,
         threads=1, progress=False)
print("finished", flush=True)
"""


def test_a_sweep_killed_mid_way_resumes_to_the_uninterrupted_result(tmp_path: Path) -> None:
    folder = tmp_path / "store"
    child = subprocess.Popen([sys.executable, "-c", _CHILD, str(folder)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        assert child.stdout is not None and child.stdout.readline() == "started\n"
        deadline = time.monotonic() + 120
        while len(blocks(folder)) < 3 and time.monotonic() < deadline and child.poll() is None:
            time.sleep(0.01)
        os.kill(child.pid, signal.SIGKILL)
    finally:
        child.kill()
        child.communicate()
    assert child.returncode == -signal.SIGKILL
    before = {p.name: p.stat().st_mtime_ns for p in blocks(folder)}
    assert 3 <= len(before) < 20, f"{len(before)} of 20 blocks were finished before the kill"

    x0, v0 = np.linspace(-0.3, 0.3, 2000), np.linspace(0.2, -0.2, 2000)
    run = {"t_end": 20000.0, "dt": 0.05, "capsize_angle": 1.0}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no block was damaged by the kill
        resumed = rm.sweep(WAVE, x0, v0, store=folder, block_size=100, **run)  # type: ignore[arg-type]
    assert identical(resumed, rm.sweep(WAVE, x0, v0, **run))  # type: ignore[arg-type]
    after = {p.name: p.stat().st_mtime_ns for p in blocks(folder)}
    assert len(after) == 20
    assert all(after[name] == mtime for name, mtime in before.items()), "finished blocks kept"


# -- the description of a model -------------------------------------------------------------------
def test_every_coefficient_of_the_model_is_part_of_its_identity() -> None:
    base = rm.RollModel.from_coefficients(**dict.fromkeys(COEFFICIENTS, 0.5))
    seen = {digest(canonical(base))}
    for name in COEFFICIENTS:
        changed = base.replace(**{name: 0.25})
        seen.add(digest(canonical(changed)))
    assert len(seen) == 1 + len(COEFFICIENTS)
    assert digest(canonical(base)) == digest(canonical(dataclasses.replace(base)))


def test_a_forcing_of_zero_is_not_the_absence_of_forcing() -> None:
    still = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0))
    zero = rm.RollModel(rm.Damping(0.1), rm.Restoring(1.0), rm.Harmonic(0.0, 1.0))
    assert digest(canonical(still)) != digest(canonical(zero))


def test_canonical_describes_arrays_exactly_and_refuses_what_it_does_not_know() -> None:
    small, large = np.arange(4.0), np.linspace(0.0, 1.0, 1000)
    assert canonical(small)["values"] == [0.0, 1.0, 2.0, 3.0]
    changed = large.copy()
    changed[500] = np.nextafter(changed[500], 2.0)
    assert canonical(large)["sha256"] != canonical(changed)["sha256"]
    assert digest(canonical(-0.0)) != digest(canonical(0.0))  # other bits, other results
    assert canonical(float("nan")) == {"float": "nan"}
    with pytest.raises(TypeError, match="add it there"):
        canonical(object())


def test_store_that_is_not_a_path_or_a_folder_is_refused(tmp_path: Path) -> None:
    with pytest.raises(rm.InvalidArgumentError, match=r"store = 3: must be a path"):
        rm.sweep(WAVE, X0, V0, store=3, **RUN)  # type: ignore[arg-type]
    (tmp_path / "file").write_text("")
    with pytest.raises(rm.InvalidArgumentError, match=r"store = .*file.*: cannot be used"):
        stored(tmp_path / "file")


def test_a_refused_store_is_left_as_it_was(tmp_path: Path, wave) -> None:
    # Refusing a folder without a manifest must not write one for the refused sweep: the next
    # run of the sweep the blocks belong to still finds them.
    stored(tmp_path)
    (tmp_path / "sweep.json").unlink()
    with pytest.raises(rm.InvalidArgumentError, match="the model differs"):
        stored(tmp_path, STORM)
    assert not (tmp_path / "sweep.json").exists()
    assert identical(stored(tmp_path), wave)


def test_blocks_beyond_the_sweep_are_another_sweeps(tmp_path: Path) -> None:
    stored(tmp_path)
    (tmp_path / "sweep.json").unlink()
    # the first 300 states are the same blocks 0 to 2; blocks 3 to 5 are not this sweep's
    with pytest.raises(rm.InvalidArgumentError, match=r"holds block-000003\.npz, beyond the 3"):
        rm.sweep(WAVE, X0[:300], V0[:300], store=tmp_path, block_size=100, **RUN)  # type: ignore[arg-type]


def test_a_store_filled_on_a_dask_cluster_with_a_progress_bar_resumes_here(
    tmp_path: Path, wave, monkeypatch: pytest.MonkeyPatch
) -> None:
    distributed = pytest.importorskip("dask.distributed")
    pytest.importorskip("tqdm")
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:  # fmt: skip
        on_cluster = stored(tmp_path, client=client, progress=True)
    assert identical(on_cluster, wave) and len(blocks(tmp_path)) == 6

    import importlib

    sweep_module = importlib.import_module("rollmotion._sweep")
    monkeypatch.setattr(sweep_module, "_run_block", lambda *a: pytest.fail("computed again"))
    assert identical(stored(tmp_path, progress=True), wave)  # every block read back


# -- the split (audit core-cli item 4) ------------------------------------------------------------
def test_the_same_sweep_in_another_split_is_told_as_only_the_split(tmp_path: Path) -> None:
    """The inputs' digest is of the blocks' digests: another block_size changed it, and the
    store said the initial states differ although they were the same."""
    stored(tmp_path)
    with pytest.raises(rm.InvalidArgumentError) as err:
        stored(tmp_path, block_size=120)
    assert err.match(r"holds this sweep split into blocks of 100 trajectories, block_size = 120 "
                     r"now; pass block_size=100")  # fmt: skip
    assert "differ" not in str(err.value)


def test_a_store_resumes_in_its_own_split_by_default(tmp_path: Path, wave, monkeypatch) -> None:
    """A dask run's default block size depends on the workers: without block_size the store's
    split is taken, so that it resumes on another cluster, or here."""
    stored(tmp_path, block_size=64)
    assert json.loads((tmp_path / "sweep.json").read_text())["block_size"] == 64
    import importlib

    sweep_module = importlib.import_module("rollmotion._sweep")
    monkeypatch.setattr(sweep_module, "_run_block", lambda *a: pytest.fail("computed again"))
    resumed = rm.sweep(WAVE, X0, V0, store=tmp_path, **RUN)  # type: ignore[arg-type]
    assert identical(resumed, wave)


def test_an_older_manifest_in_another_split_does_not_claim_other_inputs(tmp_path: Path) -> None:
    stored(tmp_path)
    manifest = tmp_path / "sweep.json"
    meta = json.loads(manifest.read_text())
    del meta["block_size"], meta["n"]  # as written before the split was recorded
    manifest.write_text(json.dumps(meta))
    with pytest.raises(rm.InvalidArgumentError, match="holds another sweep") as err:
        stored(tmp_path, block_size=120)
    assert err.match(
        r"cannot be compared under another split \(pass the block_size the store was written "
        r"with\), the split into blocks differs \(6 in the store, 5 now\)"
    )
    assert identical(stored(tmp_path), rm.sweep(WAVE, X0, V0, **RUN))  # its own split: resumes


# -- a refused sweep does not claim the folder (audit core-cli item 3) ---------------------------
@pytest.mark.parametrize(
    ("bad", "message"),
    [
        ({"x0": np.where(np.arange(600) == 3, np.nan, X0)}, r"x0\[3\] = nan: must be finite"),
        ({"params": {"d2": np.full(600, np.inf)}}, r"params\['d2'\]\[0\] = inf"),
        ({"params": {"d11": np.zeros(600)}}, r"params = \"d11\": not a value that can vary"),
        ({"params": {"d1": np.zeros(599)}}, r"params\['d1'\] has 599 values"),
        ({"params": {"frequency": np.full(600, -1.0)}}, r"a frequency must be >= 0"),
        ({"capsize_angle": -1.0}, "capsize_angle = -1"),
    ],
)
def test_a_sweep_the_core_refuses_leaves_the_store_unclaimed(
    tmp_path: Path, wave, bad: dict[str, object], message: str
) -> None:
    folder = tmp_path / "store"
    with pytest.raises(rm.InvalidArgumentError, match=message):
        stored(folder, **bad)
    assert not (folder / "sweep.json").exists() and not blocks(folder)
    assert identical(stored(folder), wave)  # the corrected call is this folder's sweep


# -- the build of the core (review 22, store) ----------------------------------------------------
def test_a_store_of_another_version_of_the_core_is_never_resumed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The kernels' numerics changed within one results' format (the seaway's recurrences, the
    GZ seaway's out-of-range stop): a store of another build resumed with its bits."""
    from rollmotion import _rollcore

    stored(tmp_path)
    monkeypatch.setattr(_rollcore, "__version__", "0.0.9")
    with pytest.raises(rm.InvalidArgumentError, match="holds another sweep") as err:
        stored(tmp_path)
    assert err.match(r"the build of rollmotion's core that computed it differs \(core\.version = "
                     + re.escape(f"{rm.__version__!r} in the store, '0.0.9' now)"))  # fmt: skip
    (tmp_path / "sweep.json").unlink()  # and block by block, without the manifest
    with pytest.raises(rm.InvalidArgumentError, match=r"block-000000\.npz is not block 0") as err:
        stored(tmp_path)
    assert "the build of rollmotion's core that computed it differs" in str(err.value)


def test_a_store_of_another_build_of_the_same_version_is_never_resumed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, wave
) -> None:
    from rollmotion import _rollcore

    folder = tmp_path / "store"
    stored(folder)
    rebuilt = tmp_path / "_rollcore.abi3.so"
    rebuilt.write_bytes(Path(_rollcore.__file__).read_bytes() + b"\0")  # another build's file
    monkeypatch.setattr(_rollcore, "__file__", str(rebuilt))
    with pytest.raises(rm.InvalidArgumentError, match=r"core\.build = '[0-9a-f]{64}' in the st"):
        stored(folder)
    monkeypatch.undo()
    assert identical(stored(folder), wave)  # the build that wrote it resumes it


# -- a store that cannot be written (review 22, store) -------------------------------------------
def test_a_read_only_store_is_refused_before_a_block_is_computed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, wave
) -> None:
    """A partial store that cannot be written: the first missing block was computed, then the
    save failed with a bare PermissionError and the block was lost."""
    import importlib
    import tempfile

    stored(tmp_path)
    for path in blocks(tmp_path)[3:]:
        path.unlink()
    kept = {p.name: p.read_bytes() for p in blocks(tmp_path)}

    def read_only(*args: object, **kwargs: object) -> None:
        raise PermissionError(13, "Permission denied")

    sweep_module = importlib.import_module("rollmotion._sweep")
    monkeypatch.setattr(tempfile, "mkstemp", read_only)
    monkeypatch.setattr(sweep_module, "_run_block", lambda *a: pytest.fail("computed, then lost"))
    with pytest.raises(rm.InvalidArgumentError) as err:
        stored(tmp_path)
    assert err.match(r"^store = '.*': cannot be written \(Permission denied\): the 3 missing "
                     r"blocks of 6 would be computed and lost")  # fmt: skip
    assert {p.name: p.read_bytes() for p in blocks(tmp_path)} == kept
    monkeypatch.undo()
    assert identical(stored(tmp_path), wave)  # writable again: it resumes


# -- files that are not the store's (review 22, store) ---------------------------------------------
def test_a_json_file_of_the_users_named_sweep_json_is_never_written_over(tmp_path: Path) -> None:
    """It was taken for a damaged manifest and replaced (with a warning)."""
    mine = json.dumps({"t_end": 40.0, "note": "my settings"})
    (tmp_path / "sweep.json").write_text(mine)
    with pytest.raises(rm.InvalidArgumentError) as err:
        stored(tmp_path)
    assert err.match(r"^store = '.*': sweep\.json is a JSON file that is not a store's manifest, "
                     r"not one rollmotion wrote; it is never written over")  # fmt: skip
    assert (tmp_path / "sweep.json").read_text() == mine and not blocks(tmp_path)


def test_an_npz_file_of_the_users_named_like_a_block_is_never_written_over(tmp_path: Path) -> None:
    """A readable npz without identity was taken for a damaged block and replaced."""
    np.savez(tmp_path / "block-000002.npz", measured=np.arange(5.0))
    mine = (tmp_path / "block-000002.npz").read_bytes()
    with pytest.raises(rm.InvalidArgumentError) as err:
        stored(tmp_path)
    assert err.match(r"block-000002\.npz is an npz file of arrays \['measured'\], without "
                     r"identity, not one rollmotion wrote")  # fmt: skip
    assert (tmp_path / "block-000002.npz").read_bytes() == mine
    assert not (tmp_path / "sweep.json").exists()


@pytest.mark.parametrize("name", ["sweep.json", "block-000001.npz"])
def test_a_folder_where_a_store_file_goes_is_refused_before_a_block_is_computed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    """It was taken for an unreadable file, and the write over it failed (after a block was
    computed, for a block) with an error naming an internal 'path'."""
    import importlib

    (tmp_path / name).mkdir()
    (tmp_path / name / "kept.txt").write_text("mine")
    sweep_module = importlib.import_module("rollmotion._sweep")
    monkeypatch.setattr(sweep_module, "_run_block", lambda *a: pytest.fail("computed"))
    with pytest.raises(rm.InvalidArgumentError) as err:
        stored(tmp_path)
    assert err.match(rf"^store = '.*': {re.escape(name)} is not a file, not one rollmotion wrote")
    assert (tmp_path / name / "kept.txt").read_text() == "mine"


# -- two sweeps writing to one folder (review 22, store) -------------------------------------------
_WRITER = """
import sys, time, numpy as np, rollmotion as rm, rollmotion._store as store
check = store.BlockStore._check_existing_blocks
def slow(self):  # the window between reading the missing manifest and writing it, widened
    check(self)
    if float(sys.argv[3]):
        print("in the window", flush=True)
        time.sleep(float(sys.argv[3]))
store.BlockStore._check_existing_blocks = slow
m = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0),
                 rm.Harmonic(float(sys.argv[2]), 0.85))
x0, v0 = (a.ravel() for a in np.meshgrid(np.linspace(-0.9, 0.9, 30), np.linspace(-0.6, 0.6, 20)))
try:
    rm.sweep(m, x0, v0, t_end=40.0, dt=0.05, capsize_angle=1.0, store=sys.argv[1],
             block_size=100, progress=False)
    print("finished")
except rm.InvalidArgumentError as err:
    print(err)
"""


def test_two_sweeps_started_on_one_empty_folder_do_not_write_over_each_other(
    tmp_path: Path, wave
) -> None:
    """Both read the missing manifest, both wrote one, then each other's blocks: the folder
    ended with one sweep's manifest and the other's blocks, and neither resumed."""
    first = subprocess.Popen([sys.executable, "-c", _WRITER, str(tmp_path), "2.0", "1.5"],
                             stdout=subprocess.PIPE, text=True)  # fmt: skip
    assert first.stdout is not None and first.stdout.readline() == "in the window\n"
    second = subprocess.run([sys.executable, "-c", _WRITER, str(tmp_path), "0.1", "0"],
                            capture_output=True, text=True, timeout=120)  # fmt: skip
    out, _ = first.communicate(timeout=120)
    assert out.strip() == "finished"
    held = rf"\(process {first.pid} on .*\); wait for it to end"
    assert re.match(r"store = '.*': in use by another sweep that writes to it " + held,
                    second.stdout), second.stdout  # fmt: skip
    # the folder is the first sweep's, whole
    storm = rm.sweep(STORM, X0, V0, **RUN)  # type: ignore[arg-type]
    assert identical(stored(tmp_path, STORM), storm)
    with pytest.raises(rm.InvalidArgumentError, match="holds another sweep"):
        stored(tmp_path)


def test_reading_a_complete_store_takes_no_lock(tmp_path: Path, wave) -> None:
    stored(tmp_path)
    import fcntl

    with open(tmp_path / ".lock", "rb") as held:
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)  # another process's lock, as it were
        assert identical(stored(tmp_path), wave)  # an open file description of its own: refused
        # if it tried to lock (flock locks of two descriptions conflict in one process too)


# -- what does not change a bit does not invalidate (review 22, store) -----------------------------
def test_a_seaway_s_duration_does_not_invalidate_its_store(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The duration only bounds t_end and the repeat check: a store of the same seaway with
    another duration (or none) was refused as another sweep."""
    import importlib

    ship = rm.RollModel(rm.Damping(linear=0.05, quadratic=0.02), rm.Restoring(c1=0.3, c3=-0.2))
    excitation = rm.waves.beam_sea(rm.waves.jonswap(hs=4.0, tp=10.0), ship)
    sea = rm.waves.Seaway(excitation, seed=1, components=60, warmup=5.0)
    run = {"t_end": 60.0, "dt": 0.1, "capsize_angle": 1.0, "block_size": 16}
    x0 = np.zeros(40)
    first = rm.sweep(ship, x0, x0, store=tmp_path, sea=sea, **run)  # type: ignore[arg-type]
    sweep_module = importlib.import_module("rollmotion._sweep")
    monkeypatch.setattr(sweep_module, "_run_block", lambda *a: pytest.fail("computed again"))
    for duration in (100.0, 60.0):
        again = dataclasses.replace(sea, duration=duration)
        assert identical(rm.sweep(ship, x0, x0, store=tmp_path, sea=again, **run), first)  # type: ignore[arg-type]
    with pytest.raises(rm.InvalidArgumentError, match=r"extra\.sea\.warmup = 5\.0 in the store"):
        rm.sweep(ship, x0, x0, store=tmp_path, sea=dataclasses.replace(sea, warmup=6.0), **run)  # type: ignore[arg-type]


# -- what a store keeps beside the results (review 23) -----------------------------------------
def test_a_sweep_read_back_whole_names_the_kernel_copy_that_computed_it(tmp_path: Path) -> None:
    first = stored(tmp_path)
    assert first.isa in rm.sweep_isas()
    again = stored(tmp_path)  # every block read back: the copy is the stored one
    assert again.isa == first.isa


def test_the_temporaries_of_a_killed_writer_are_removed_and_nothing_else(tmp_path: Path) -> None:
    stored(tmp_path, x0=X0[::-1].copy())
    for path in blocks(tmp_path)[:2]:
        path.unlink()  # two blocks to compute again, so the sweep takes the write lock
    for name in (".block-000000.npz.ab3_9xyz.tmp", ".sweep.json.q1w2e3r4.tmp",
                 ".write-check.zzzzzzzz.tmp"):  # fmt: skip
        (tmp_path / name).write_bytes(b"half")
    theirs = [".notes.tmp", "block-000000.npz.ab3_9xyz.tmp", ".block-000000.npz.short.tmp"]
    for name in theirs:
        (tmp_path / name).write_bytes(b"the user's")
    stored(tmp_path, x0=X0[::-1].copy())
    left = sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp"))
    assert left == sorted(theirs)
    assert all((tmp_path / name).read_bytes() == b"the user's" for name in theirs)
