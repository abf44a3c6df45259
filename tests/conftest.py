"""Shared test fixtures: where the project's shared material (paper, references, data) lives.

CI clones the repository into a fresh folder with a copy of ``shared/`` beside it, so the
material is always found as the sibling of the repository root; tests that need it skip when it
is absent (a user's checkout without it).
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import NamedTuple

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"


def shared_path(*parts: str) -> Path:
    """A path under shared/, or skip the test when it is not there."""
    path = SHARED.joinpath(*parts)
    if not path.exists():
        pytest.skip(f"{path} is not available")
    return path


#: First lines of a child process that is sent SIGINT: a process started in the background by a
#: non-interactive shell (as CI may start the suite) inherits SIGINT ignored, and Python then
#: installs no KeyboardInterrupt handler; this restores what an interactive user has.
SIGINT_AS_AT_A_TERMINAL = (
    "import signal\nsignal.signal(signal.SIGINT, signal.default_int_handler)\n"
)


class InterruptedRun(NamedTuple):
    returncode: int
    stdout: str
    stderr: str
    #: Seconds from SIGINT to the child's exit.
    elapsed: float


def run_and_interrupt(code: str, wait: float, timeout: float) -> InterruptedRun:
    """Runs ``code`` in a fresh interpreter, sends it SIGINT ``wait`` seconds after its first
    line of output, and returns how it ended; fails the test if it is still running
    ``timeout`` seconds later (and kills it, so that nothing is left running)."""
    child = subprocess.Popen([sys.executable, "-c", SIGINT_AS_AT_A_TERMINAL + code],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)  # fmt: skip
    assert child.stdout is not None
    first = child.stdout.readline()
    time.sleep(wait)
    sent = time.perf_counter()
    child.send_signal(signal.SIGINT)
    try:
        out, err = child.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        child.kill()
        child.communicate()
        pytest.fail(f"the child did not stop within {timeout} s of SIGINT")
    return InterruptedRun(child.returncode, first + out, err, time.perf_counter() - sent)
