"""Shared test fixtures: where the project's shared material (paper, references, data) lives.

CI clones the repository into a fresh folder with a copy of ``shared/`` beside it, so the
material is always found as the sibling of the repository root; tests that need it skip when it
is absent (a user's checkout without it).
"""

from __future__ import annotations

from pathlib import Path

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
