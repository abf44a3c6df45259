"""rollmotion: nonlinear ship roll motion in the time domain, with a Rust core.

.. math:: x'' + D(x') + R(x) = F(t)

Models (:class:`RollModel`, :class:`Damping`, :class:`Restoring`, :class:`Harmonic`), fast
fixed-step RK4 (:func:`simulate`), exact HPM series of any order (:func:`hpm`), the paper's
examples and tables (:mod:`rollmotion.paper`), roll-decay analysis (:mod:`rollmotion.decay`)
and identification (:func:`identify`), Monte-Carlo sweeps with capsize detection
(:func:`sweep`), safe basins and integrity curves (:func:`safe_basin`, :func:`integrity_curve`).
Heavy optional dependencies (matplotlib, pandas, dask, tqdm) are imported only when used.
"""

from __future__ import annotations

from . import decay, io, paper
from ._rollcore import __version__
from .basin import IntegrityCurve, SafeBasin, integrity_curve, safe_basin
from .decay import DecayAnalysis
from .errors import (
    ConvergenceError,
    InvalidArgumentError,
    MissingDependencyError,
    OutputTooLargeError,
    RollMotionError,
)
from .hpm import HpmSeries, hpm
from .identify import DecayFit, identify
from .io import DecayRecord
from .models import Damping, Harmonic, Restoring, RollModel
from .simulate import Status, Trajectory, simulate
from .sweep import SweepResult, sweep, sweep_isas
from .tables import Table

__all__ = [
    "ConvergenceError",
    "Damping",
    "DecayAnalysis",
    "DecayFit",
    "DecayRecord",
    "Harmonic",
    "HpmSeries",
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
    "decay",
    "hpm",
    "identify",
    "integrity_curve",
    "io",
    "paper",
    "safe_basin",
    "simulate",
    "sweep",
    "sweep_isas",
]
