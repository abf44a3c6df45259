"""The frequency response curve as a result: points, stability, folds, tables and the plot."""

from __future__ import annotations

import numbers
import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidArgumentError
from ..models import RollModel
from ._balance import evaluate_orbit

if TYPE_CHECKING:
    import pandas
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ._backbone import Backbone
    from ._sweep import ResponseSweep

__all__ = ["Fold", "FrequencyResponse"]

FloatArray = NDArray[np.float64]


class Fold(NamedTuple):
    """A fold (saddle-node) of the response curve, where a stable branch ends.

    Attributes
    ----------
    frequency : float
        Wave frequency of the fold (rad/s), refined to rounding.
    amplitude : float
        max |x| of the orbit there (rad).
    kind : str
        Where a stable branch ends here, the way a sweep that reaches it jumps: ``"jump-up"``
        (it lands above the fold's amplitude) or ``"jump-down"`` (below), on the curve's one
        stable response just beyond the fold, or where there is none or several, by the
        stable side (the lower branch of an S jumps up); ``"none"`` where no stable branch
        ends here. Decided from the fold itself (two points 1e-3 off it along the curve and
        the responses 1e-6 beyond it), not from the spacing of the curve's points.
    sweep : str
        ``"up"`` when a sweep of increasing frequency reaches it (the frequency is a local
        maximum along the curve), ``"down"`` when a decreasing one does.
    multiplier : float
        The Floquet multiplier of the fold's orbit nearest +1 (its real part): 1 at a true fold,
        a check of the refinement and of the multipliers.
    """

    frequency: float
    amplitude: float
    kind: str
    sweep: str
    multiplier: float


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Periodic responses along the curve of :func:`rollmotion.frequency_response`.

    Attributes
    ----------
    frequency : ndarray (m,)
        The swept frequency of each point (rad/s), in the order of the curve (arclength): the
        wave frequency W, or the encounter frequency We for parametric roll without a wave
        moment.
    amplitude : ndarray (m,)
        max |x| over the period (rad).
    x_max, x_min : ndarray (m,)
        The largest and smallest angle over the period (rad); ``-x_min == x_max`` for a
        symmetric orbit.
    first_harmonic, phase : ndarray (m,)
        Amplitude (rad) of the first harmonic and its phase lag behind the wave moment (rad,
        in [-π/2, 3π/2)): x₁(t) = first_harmonic·cos(W·t + φ_F - phase), φ_F the forcing's phase.
    coefficients : ndarray (m, 2H + 1)
        ``[a0, a1, b1, ..., aH, bH]``: x(t) = a0 + Σ a_k·cos(k·ω·t) + b_k·sin(k·ω·t), ω the
        base frequency (W without a parametric term).
    multipliers : ndarray (m, 2) complex
        Floquet multipliers, largest modulus first (Rust core, RK4 on the variational equation).
    stable : ndarray (m,) bool
        Both multipliers inside the unit circle by more than their error estimate (an undamped
        orbit, |μ| = 1, is not asymptotically stable).
    floquet_error : ndarray (m,)
        Richardson estimate of the error of the monodromy matrix.
    truncation : ndarray (m,)
        The harmonic truncation error estimate: the size of the first two neglected harmonics
        (from the residual on them, |r_k| / |k²W² - κ|, κ the mean stiffness) over max |x|.
    folds : tuple of Fold
        The folds, in the order of the curve.
    closed : bool
        The curve returned to its start (an isola, or a loop).
    harmonics : int
        H, the highest harmonic kept.
    forcing_amplitude : float
        M of the wave moment M·cos(W·t + φ_F) (rad/s²).
    base_frequency : ndarray (m,)
        ω, the fundamental of the response (rad/s): W, W/p when a parametric term at
        We = (q/p)·W sets a period of p wave periods, We/2 for parametric roll without a wave
        moment (the coefficients are harmonics of ω).
    branch : ndarray (m,) of int
        Which traced branch each point belongs to: parametric roll may have several, and a
        forced curve that does not reach the upper end of the range from the lower one has a
        second branch, followed down from the upper end.
    bifurcations : tuple of float
        Without a wave moment: the encounter frequencies where rolling branches leave the
        upright state (the edges of the parametric instability tongue), rad/s, sorted: those in the
        range, those found within half and twice its ends and those of the principal tongue.
    """

    frequency: FloatArray
    amplitude: FloatArray
    x_max: FloatArray
    x_min: FloatArray
    first_harmonic: FloatArray
    phase: FloatArray
    coefficients: FloatArray
    multipliers: NDArray[np.complex128]
    stable: NDArray[np.bool_]
    floquet_error: FloatArray
    truncation: FloatArray
    folds: tuple[Fold, ...]
    closed: bool
    harmonics: int
    forcing_amplitude: float
    model: RollModel = field(repr=False)
    base_frequency: FloatArray = field(default_factory=lambda: np.zeros(0), repr=False)
    branch: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64), repr=False)
    bifurcations: tuple[float, ...] = ()
    #: the harmonic balance the curve was computed with, for :meth:`at`
    balance: Any = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.frequency)

    def __repr__(self) -> str:
        unstable = int((~self.stable).sum())
        span = f"{self.frequency.min():.4g}..{self.frequency.max():.4g} rad/s" if len(self) else ""
        closed = ", closed" if self.closed else ""
        return (
            f"FrequencyResponse({len(self)} points, {span}, max amplitude "
            f"{self.amplitude.max() if len(self) else float('nan'):.4g} rad, {unstable} unstable, "
            f"{len(self.folds)} folds{closed}, H = {self.harmonics})"
        )

    @property
    def jump_up(self) -> FloatArray:
        """Frequencies (rad/s) of the folds where a sweep jumps up to a larger response."""
        return np.array([f.frequency for f in self.folds if f.kind == "jump-up"])

    @property
    def jump_down(self) -> FloatArray:
        """Frequencies (rad/s) of the folds where a sweep jumps down."""
        return np.array([f.frequency for f in self.folds if f.kind == "jump-down"])

    @property
    def max_multiplier(self) -> FloatArray:
        """The largest |multiplier| of each point (< 1: stable)."""
        return np.asarray(np.abs(self.multipliers[:, 0]))

    def at(self, frequency: float) -> FrequencyResponse:
        """Every periodic response of the curve at this wave frequency (rad/s), in the order of
        the curve: where a segment between two points spans it, its chord's point is corrected
        there by Newton's method. An empty result where the curve does not reach it.

        At a fold's frequency (``folds``, ``jump_up``, ``jump_down``) the two responses that
        meet there are one double root: the fold's point is given once, with every other
        response at W, so one response fewer than just inside the fold and one more than just
        outside. Within 1e-11 (relative) inside a fold the two are given apart where Newton's
        method tells them apart (they differ by about ``sqrt(|W - W_fold|)`` of the amplitude),
        and as the fold's point once where it does not (the fold's frequency is refined to about
        1e-13).

        Parameters
        ----------
        frequency : float
            The wave frequency W (rad/s).

        Returns
        -------
        FrequencyResponse
            The points at W (none, one, or several where the curve folds).

        Raises
        ------
        InvalidArgumentError
            A frequency that is not a finite number.
        """
        from .._validation import finite_float
        from ._assemble import responses_at

        return responses_at(self, finite_float("frequency", frequency))

    def orbit(self, index: int, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """x(t) (rad) and x'(t) (rad/s) of the periodic response at point ``index``, at times t
        (s, a number or a 1-D array) measured from the wave moment's phase φ_F (the model's
        forcing phase).

        Parameters
        ----------
        index : int
            The point of the curve.
        t : float or array_like
            Times (s), a number or a 1-D array.

        Returns
        -------
        x, v : ndarray
            The roll angle (rad) and velocity (rad/s), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            An index outside the curve, times that are not finite.
        """
        from .._validation import finite_array, integer

        if len(self) == 0:
            raise InvalidArgumentError("index: the curve has no points")
        i = integer("index", index, low=0, high=len(self) - 1)
        scalar = isinstance(t, numbers.Real) or (isinstance(t, np.ndarray) and t.ndim == 0)
        times = finite_array("t", t)
        w = float(self.base_frequency[i])
        # the phase of t within its period (fmod is exact), so that no t overflows w·t
        x, u = evaluate_orbit(self.coefficients[i], w * np.fmod(times, 2.0 * np.pi / w))
        if scalar:
            return x.reshape(()), (w * u).reshape(())
        return x, w * u

    def columns(self) -> dict[str, NDArray[Any]]:
        """The per-point arrays by name, coefficients as a0, a1, b1, ... (for tables)."""
        out: dict[str, NDArray[Any]] = {
            "frequency": self.frequency,
            "amplitude": self.amplitude,
            "x_max": self.x_max,
            "x_min": self.x_min,
            "first_harmonic": self.first_harmonic,
            "phase": self.phase,
            "stable": self.stable,
            "max_multiplier": self.max_multiplier,
            "truncation": self.truncation,
        }
        out["a0"] = self.coefficients[:, 0]
        for k in range(1, self.harmonics + 1):
            out[f"a{k}"] = self.coefficients[:, 2 * k - 1]
            out[f"b{k}"] = self.coefficients[:, 2 * k]
        return out

    def to_csv_text(self) -> str:
        """The curve as CSV text, one row per point, floats in their shortest exact form."""
        columns = self.columns()
        rows = [",".join(columns)]
        values = [c.tolist() for c in columns.values()]
        rows += [",".join(map(repr, row)) for row in zip(*values)]
        return "\n".join(rows) + "\n"

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes :meth:`to_csv_text` to ``path`` atomically.

        Parameters
        ----------
        path : path-like
            The file to write.

        Raises
        ------
        InvalidArgumentError
            ``path`` is not a path (a str or os.PathLike).
        OSError
            ``path`` cannot be written.
        """
        from .._files import atomic_write_text
        from .._validation import path_like

        atomic_write_text(path_like("path", path), self.to_csv_text())

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame of :meth:`columns`, one row per point along the curve (needs pandas)."""
        from .._optional import require

        pd = require("pandas", "pandas")
        return pd.DataFrame(self.columns())

    def folds_table(self) -> pandas.DataFrame:
        """The folds as a DataFrame (frequency, amplitude, kind, sweep)."""
        from .._optional import require

        pd = require("pandas", "pandas")
        return pd.DataFrame(list(self.folds), columns=list(Fold._fields))

    def plot(
        self,
        path: str | os.PathLike[str] | None = None,
        ax: Axes | None = None,
        *,
        backbone: Backbone | bool = False,
        sweep: ResponseSweep | None = None,
        quantity: str = "amplitude",
    ) -> Figure:
        """The curve (see :func:`rollmotion.plotting.frequency_response`).

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes instead of a new figure.
        backbone : Backbone or bool
            A backbone to draw, or True to compute one over the curve's amplitudes.
        sweep : ResponseSweep, optional
            RK4 sweeps to draw as points beside the curve.
        quantity : str
            What to draw against frequency: "amplitude" (max |x|) or another per-point array of
            :meth:`columns` ("first_harmonic", "x_max", ...).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from ..plotting.response import frequency_response

        return frequency_response(self, path=path, ax=ax, backbone=backbone, sweep=sweep,
                                  quantity=quantity)  # fmt: skip
