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

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

from ._rollcore import __version__
from .errors import (
    ConvergenceError,
    InvalidArgumentError,
    MissingDependencyError,
    OutputTooLargeError,
    RollMotionError,
)
from .models import Damping, Harmonic, Restoring, RollModel
from .simulate import Status, Trajectory, simulate
from .tables import Table

# Loaded on first use, so that `import rollmotion` costs little more than `import numpy`:
# public name -> (submodule, attribute of it, or None for the submodule itself).
_LAZY: dict[str, tuple[str, str | None]] = {
    "paper": ("paper", None),
    "decay": ("decay", None),
    "io": ("io", None),
    "DecayAnalysis": ("decay", "DecayAnalysis"),
    "DecayRecord": ("io", "DecayRecord"),
    "hpm": ("hpm", "hpm"),
    "HpmSeries": ("hpm", "HpmSeries"),
    "identify": ("identify", "identify"),
    "DecayFit": ("identify", "DecayFit"),
    "sweep": ("sweep", "sweep"),
    "SweepResult": ("sweep", "SweepResult"),
    "sweep_isas": ("sweep", "sweep_isas"),
    "safe_basin": ("basin", "safe_basin"),
    "SafeBasin": ("basin", "SafeBasin"),
    "integrity_curve": ("basin", "integrity_curve"),
    "IntegrityCurve": ("basin", "IntegrityCurve"),
}

if TYPE_CHECKING:
    from . import decay, io, paper
    from .basin import IntegrityCurve, SafeBasin, integrity_curve, safe_basin
    from .decay import DecayAnalysis
    from .hpm import HpmSeries, hpm
    from .identify import DecayFit, identify
    from .io import DecayRecord
    from .sweep import SweepResult, sweep, sweep_isas


def __getattr__(name: str) -> Any:
    try:
        submodule, attribute = _LAZY[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    module = importlib.import_module(f"{__name__}.{submodule}")
    value = module if attribute is None else getattr(module, attribute)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


class _Package(types.ModuleType):
    """The package's module type. The import system binds a submodule, once loaded, as an
    attribute of its package; for hpm, identify and sweep that would shadow the function of the
    same name, so a submodule is not bound over a name that stands for a function."""

    def __setattr__(self, name: str, value: Any) -> None:
        if isinstance(value, types.ModuleType) and _LAZY.get(name, ("", None))[1] is not None:
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package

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
