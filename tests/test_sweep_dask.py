"""rm.sweep split into blocks: on a dask LocalCluster (worker processes), with a resumable chunk
store, with a progress bar; every path gives the local result bit for bit."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rollmotion as rm

WAVE = rm.RollModel(rm.Damping(linear=0.1), rm.Restoring(c1=1.0, c3=-1.0),
                    rm.Harmonic(0.1, 0.85))  # fmt: skip
X0 = np.linspace(-1.0, 1.0, 1500)
V0 = np.cos(7 * X0) * 0.6
RUN = {"t_end": 40.0, "dt": 0.05, "capsize_angle": 1.0, "keep_every": 40}


def identical(a: rm.SweepResult, b: rm.SweepResult) -> bool:
    arrays_a, arrays_b = a.arrays(), b.arrays()
    return arrays_a.keys() == arrays_b.keys() and all(
        arrays_a[k].tobytes() == arrays_b[k].tobytes() for k in arrays_a
    )


@pytest.fixture(scope="module")
def local() -> rm.SweepResult:
    params = {"amplitude": np.linspace(0.0, 0.2, X0.size)}
    return rm.sweep(WAVE, X0, V0, params=params, **RUN)  # type: ignore[arg-type]


def test_dask_local_cluster_gives_the_local_result(local: rm.SweepResult) -> None:
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:  # fmt: skip
        params = {"amplitude": np.linspace(0.0, 0.2, X0.size)}
        r = rm.sweep(WAVE, X0, V0, params=params, client=client, block_size=200,
                     **RUN)  # type: ignore[arg-type]  # fmt: skip
        workers = client.run(lambda: __import__("os").getpid())
    assert len(set(workers.values())) == 2, "two worker processes"
    assert identical(r, local)
    assert r.capsized.sum() > 100 and (~r.capsized).sum() > 100


def test_dask_runs_every_new_term_bit_for_bit() -> None:
    """A GZ table, the Mathieu term, three wave components and frequencies per trajectory on a
    2-process LocalCluster: the local result, bit for bit."""
    distributed = pytest.importorskip("dask.distributed")
    angle = np.linspace(0, 60, 31)
    gz = rm.Restoring.from_gz(angle, 0.5 * np.sin(np.deg2rad(2.5 * angle)), units="deg",
                              natural_frequency=1.0, gm=1.0)  # fmt: skip
    ship = rm.RollModel(rm.Damping(0.05, 0.05), gz, rm.Harmonic(0.1, 0.9),
                        rm.Parametric(0.2, 1.9))  # fmt: skip
    waves = rm.RollModel(rm.Damping(0.05), rm.Restoring(1.0, -1.0),
                         rm.Harmonics([0.05, 0.04, 0.03], [0.7, 1.1, 0.4]))  # fmt: skip
    params = {"frequency": np.linspace(0.6, 1.2, X0.size)}
    runs = [(ship, {"params": params}), (waves, {})]
    local = [rm.sweep(m, X0, V0, **kw, **RUN) for m, kw in runs]  # type: ignore[arg-type]
    with distributed.LocalCluster(processes=True, n_workers=2, threads_per_worker=1,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:  # fmt: skip
        for (model, kw), expected in zip(runs, local):
            r = rm.sweep(model, X0, V0, client=client, block_size=300, **kw,
                         **RUN)  # type: ignore[arg-type]  # fmt: skip
            assert identical(r, expected)
    assert local[0].capsized.any() and (local[0].status == 0).any()


def test_store_resumes_with_only_the_missing_blocks(
    local: rm.SweepResult, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import importlib

    sweep_module = importlib.import_module("rollmotion._sweep")

    params = {"amplitude": np.linspace(0.0, 0.2, X0.size)}
    store = tmp_path / "store"
    calls: list[int] = []
    real = sweep_module._run_block

    def cut_off(*args: object) -> dict[str, object]:
        if len(calls) == 4:
            raise KeyboardInterrupt  # the sweep is cut off after four blocks
        calls.append(1)
        return real(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(sweep_module, "_run_block", cut_off)
    with pytest.raises(KeyboardInterrupt):
        rm.sweep(WAVE, X0, V0, params=params, store=store, block_size=100,
                 **RUN)  # type: ignore[arg-type]  # fmt: skip
    assert len(list(store.glob("block-*.npz"))) == 4
    assert not list(store.glob(".*tmp")), "no half-written file"

    calls.clear()
    monkeypatch.setattr(sweep_module, "_run_block", lambda *a: calls.append(1) or real(*a))
    r = rm.sweep(WAVE, X0, V0, params=params, store=store, block_size=100,
                 **RUN)  # type: ignore[arg-type]  # fmt: skip
    assert len(calls) == 15 - 4, "only the missing blocks ran"
    assert identical(r, local)
    calls.clear()
    again = rm.sweep(WAVE, X0, V0, params=params, store=store, block_size=100,
                     **RUN)  # type: ignore[arg-type]  # fmt: skip
    assert calls == [] and identical(again, local)


def test_store_of_another_sweep_is_refused(tmp_path: Path) -> None:
    rm.sweep(WAVE, X0[:300], V0[:300], store=tmp_path, block_size=100, t_end=1.0, dt=0.1)
    with pytest.raises(rm.InvalidArgumentError, match="holds another sweep"):
        rm.sweep(WAVE, X0[:300], V0[:300], store=tmp_path, block_size=100, t_end=2.0, dt=0.1)


def test_progress_bar_shows_blocks(
    local: rm.SweepResult, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("tqdm")
    params = {"amplitude": np.linspace(0.0, 0.2, X0.size)}
    r = rm.sweep(WAVE, X0, V0, params=params, progress=True, block_size=500,
                 **RUN)  # type: ignore[arg-type]  # fmt: skip
    assert identical(r, local)
    assert "/3 [" in capsys.readouterr().err  # a bar over the three blocks


@pytest.mark.parametrize("with_store", [False, True])
def test_a_worker_with_another_build_of_the_core_is_told(
    local: rm.SweepResult, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, with_store: bool
) -> None:
    """A block a worker computed with another build is refused with a store (keyed by this
    process's build) and warned of, once, without one (review 23)."""
    import importlib
    import warnings

    distributed = pytest.importorskip("dask.distributed")
    sweep_module = importlib.import_module("rollmotion._sweep")
    real = sweep_module._run_remote

    def other_build(*args: object) -> dict[str, object]:
        out = real(*args)
        out["core"] = {"version": "0.0.1", "build": "f" * 64}
        return out

    monkeypatch.setattr(sweep_module, "_run_remote", other_build)
    params = {"amplitude": np.linspace(0.0, 0.2, X0.size)}
    store = tmp_path / "store" if with_store else None
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=1,
                                  dashboard_address=None, silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:  # fmt: skip
        run = {**RUN, "params": params, "client": client, "block_size": 300, "store": store}
        if with_store:
            store.mkdir()  # type: ignore[union-attr]
            with pytest.raises(rm.InvalidArgumentError, match=r"another build .*0\.0\.1.*ffff"):
                rm.sweep(WAVE, X0, V0, **run)  # type: ignore[arg-type]
            assert not list(store.glob("block-*.npz")), "no block of another build kept"  # type: ignore[union-attr]
            return
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            r = rm.sweep(WAVE, X0, V0, **run)  # type: ignore[arg-type]
    told = [w for w in caught if issubclass(w.category, rm.RollMotionWarning)]
    assert len(told) == 1 and "another build" in str(told[0].message), told
    assert told[0].filename == __file__
    assert identical(r, local)


def test_a_bad_value_on_dask_is_refused_before_any_block_with_the_callers_index() -> None:
    """Each block used to check its own slice on a worker: x0[13] in blocks of 4 came back as
    x0[1], after the other blocks had been sent (review 24)."""
    distributed = pytest.importorskip("dask.distributed")
    x0 = np.zeros(20)
    x0[13] = np.nan
    with distributed.LocalCluster(processes=False, n_workers=1, dashboard_address=None,
                                  silence_logs=40) as cluster, \
            distributed.Client(cluster) as client:  # fmt: skip
        with pytest.raises(rm.InvalidArgumentError, match=r"^x0\[13\] = nan: must be finite"):
            rm.sweep(WAVE, x0, 0.0, t_end=1.0, dt=0.1, client=client, block_size=4)
        assert not client.has_what() or all(not keys for keys in client.has_what().values())
