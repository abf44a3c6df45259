"""The Rust core's own tests (cargo test), run from the Python suite so that one command runs
everything."""

from __future__ import annotations

import shutil
import subprocess

import pytest

from conftest import ROOT


def test_cargo_test_rollcore():
    cargo = shutil.which("cargo")
    if cargo is None or not (ROOT / "Cargo.toml").exists():
        pytest.skip("cargo or the Rust sources are not available")
    result = subprocess.run(
        [cargo, "test", "-p", "rollcore", "--release", "--quiet"],
        cwd=ROOT, capture_output=True, text=True, timeout=1800,
    )  # fmt: skip
    assert result.returncode == 0, result.stdout[-4000:] + result.stderr[-4000:]
    assert "test result: ok" in result.stdout
