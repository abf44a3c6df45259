"""rollmotion: nonlinear ship roll motion in the time domain, with a Rust core.

.. math:: x'' + D(x') + R(x, t) = F(t)

Models (:class:`RollModel`, :class:`Damping`, :class:`Restoring` and GZ tables through
:meth:`Restoring.from_gz`, :class:`Parametric`, :class:`Harmonic`, :class:`Harmonics`), fast
fixed-step RK4 (:func:`simulate`), exact HPM series of any order (:func:`hpm`), the paper's
examples and tables (:mod:`rollmotion.paper`), roll-decay analysis (:mod:`rollmotion.decay`)
and identification (:func:`identify`), Monte-Carlo sweeps with capsize detection
(:func:`sweep`), safe basins and integrity curves (:func:`safe_basin`, :func:`integrity_curve`),
nonlinear response curves by harmonic balance with Floquet stability (:func:`frequency_response`,
:func:`backbone`) and their time-integration check (:func:`response_sweep`), parametric roll
(:func:`stability_chart`, :func:`parametric_roll`).
Heavy optional dependencies (matplotlib, pandas, dask, tqdm) are imported only when used.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._rollcore import __version__
from .errors import (
    ConvergenceError,
    ConvergenceWarning,
    InvalidArgumentError,
    MissingDependencyError,
    NegativeDampingWarning,
    OutputTooLargeError,
    RangeWarning,
    RollMotionError,
    RollMotionWarning,
)
from .models import (
    Damping,
    GzRestoring,
    Harmonic,
    Harmonics,
    Parametric,
    PolynomialFit,
    Restoring,
    RollModel,
)
from .simulate import Status, Trajectory, simulate
from .tables import Table

# Loaded on first use, so that `import rollmotion` costs little more than `import numpy`:
# public name -> (submodule, attribute of it, or None for the submodule itself).
_LAZY: dict[str, tuple[str, str | None]] = {
    "paper": ("paper", None),
    "decay": ("decay", None),
    "io": ("io", None),
    "ikeda": ("ikeda", None),
    "waves": ("waves", None),
    "DecayAnalysis": ("decay", "DecayAnalysis"),
    "DecayRecord": ("io", "DecayRecord"),
    "hpm": ("_hpm", "hpm"),
    "HpmSeries": ("_hpm", "HpmSeries"),
    "HpmErrorEstimate": ("_hpm", "HpmErrorEstimate"),
    "identify": ("_identify", "identify"),
    "DecayFit": ("_identify", "DecayFit"),
    "sweep": ("_sweep", "sweep"),
    "SweepResult": ("_sweep", "SweepResult"),
    "sweep_isas": ("_sweep", "sweep_isas"),
    "SWEEP_PARAMS": ("_sweep", "SWEEP_PARAMS"),
    "safe_basin": ("basin", "safe_basin"),
    "SafeBasin": ("basin", "SafeBasin"),
    "integrity_curve": ("basin", "integrity_curve"),
    "IntegrityCurve": ("basin", "IntegrityCurve"),
    "response": ("response", None),
    "frequency_response": ("response", "frequency_response"),
    "FrequencyResponse": ("response", "FrequencyResponse"),
    "backbone": ("response", "backbone"),
    "Backbone": ("response", "Backbone"),
    "response_sweep": ("response", "response_sweep"),
    "ResponseSweep": ("response", "ResponseSweep"),
    "parametric": ("parametric", None),
    "stability_chart": ("parametric", "stability_chart"),
    "StabilityChart": ("parametric", "StabilityChart"),
    "parametric_roll": ("parametric", "parametric_roll"),
    "ParametricRollMap": ("parametric", "ParametricRollMap"),
}

if TYPE_CHECKING:
    from . import decay, ikeda, io, paper, parametric, response, waves
    from ._hpm import HpmErrorEstimate, HpmSeries, hpm
    from ._identify import DecayFit, identify
    from ._sweep import SWEEP_PARAMS, SweepResult, sweep, sweep_isas
    from .basin import IntegrityCurve, SafeBasin, integrity_curve, safe_basin
    from .decay import DecayAnalysis
    from .io import DecayRecord
    from .parametric import ParametricRollMap, StabilityChart, parametric_roll, stability_chart
    from .response import (
        Backbone,
        FrequencyResponse,
        ResponseSweep,
        backbone,
        frequency_response,
        response_sweep,
    )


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


__all__ = [
    "SWEEP_PARAMS",
    "Backbone",
    "ConvergenceError",
    "ConvergenceWarning",
    "Damping",
    "DecayAnalysis",
    "DecayFit",
    "DecayRecord",
    "FrequencyResponse",
    "GzRestoring",
    "Harmonic",
    "Harmonics",
    "HpmErrorEstimate",
    "HpmSeries",
    "IntegrityCurve",
    "InvalidArgumentError",
    "MissingDependencyError",
    "NegativeDampingWarning",
    "OutputTooLargeError",
    "Parametric",
    "ParametricRollMap",
    "PolynomialFit",
    "RangeWarning",
    "ResponseSweep",
    "Restoring",
    "RollModel",
    "RollMotionError",
    "RollMotionWarning",
    "SafeBasin",
    "StabilityChart",
    "Status",
    "SweepResult",
    "Table",
    "Trajectory",
    "__version__",
    "backbone",
    "decay",
    "frequency_response",
    "hpm",
    "identify",
    "ikeda",
    "integrity_curve",
    "io",
    "paper",
    "parametric",
    "parametric_roll",
    "response",
    "response_sweep",
    "safe_basin",
    "simulate",
    "stability_chart",
    "sweep",
    "sweep_isas",
    "waves",
]
