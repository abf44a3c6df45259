"""rollmotion: nonlinear ship roll motion in the time domain, with a Rust core.

.. math:: x'' + D(x') + R(x) = F(t)

Models (:class:`RollModel`, :class:`Damping`, :class:`Restoring`, :class:`Harmonic`), fast
fixed-step RK4 (:func:`simulate`), Monte-Carlo sweeps with capsize detection (:func:`sweep`),
safe basins and integrity curves (:func:`safe_basin`, :func:`integrity_curve`), and the paper's
examples and tables (:mod:`rollmotion.paper`).
Heavy optional dependencies (matplotlib, pandas, dask, tqdm) are imported only when used.
"""

from __future__ import annotations

from . import paper
from ._rollcore import __version__
from .basin import IntegrityCurve, SafeBasin, integrity_curve, safe_basin
from .errors import (
    ConvergenceError,
    InvalidArgumentError,
    MissingDependencyError,
    OutputTooLargeError,
    RollMotionError,
)
from .models import Damping, Harmonic, Restoring, RollModel
from .simulate import Status, Trajectory, simulate
from .sweep import SweepResult, sweep, sweep_isas
from .tables import Table

__all__ = [
    "ConvergenceError",
    "Damping",
    "Harmonic",
    "IntegrityCurve",
    "InvalidArgumentError",
    "MissingDependencyError",
    "OutputTooLargeError",
    "Restoring",
    "RollModel",
    "RollMotionError",
    "SafeBasin",
    "Status",
    "SweepResult",
    "Table",
    "Trajectory",
    "__version__",
    "integrity_curve",
    "paper",
    "safe_basin",
    "simulate",
    "sweep",
    "sweep_isas",
]
