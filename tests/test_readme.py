"""The README's Python examples run as written (in order, in one namespace, in a scratch folder
that holds the decay.csv the decay example reads)."""

from __future__ import annotations

import re

import numpy as np
import pytest

import rollmotion as rm
from conftest import ROOT


def python_blocks() -> list[str]:
    readme = ROOT / "README.md"
    if not readme.exists():
        pytest.skip("README.md is not available")
    return re.findall(r"```python\n(.*?)```", readme.read_text(encoding="utf-8"), re.S)


def test_readme_examples_run(tmp_path, monkeypatch):
    blocks = python_blocks()
    assert len(blocks) >= 6
    monkeypatch.chdir(tmp_path)
    # A measured-like decay in degrees, for rm.io.read_decay("decay.csv", ..., units="deg").
    model = rm.RollModel(rm.Damping(linear=0.01, quadratic=0.1), rm.Restoring(c1=6.0, c3=5.0))
    traj = rm.simulate(model, -0.16, 0.0, t_end=60.0, dt=0.01)
    noise = np.random.default_rng(0).normal(0.0, 1e-4, len(traj))
    angles = np.degrees(traj.x + noise).tolist()
    rows = "\n".join(f"{t!r},{x!r}" for t, x in zip(traj.t.tolist(), angles))
    (tmp_path / "decay.csv").write_text("time,phi\n" + rows + "\n")
    namespace: dict[str, object] = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)
    fit = namespace["fit"]
    assert abs(fit.model.damping.quadratic - 0.1) < 0.01  # type: ignore[attr-defined]
