"""``backbone``: the frequency of the free undamped roll against its amplitude."""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import finite_array, flag, path_like, positive_int
from ..errors import ConvergenceError, ConvergenceWarning, InvalidArgumentError, RangeWarning
from ..models import RollModel
from ._balance import Balance, ModelTerms, model_terms
from ._curve import MAX_HARMONICS, positive_tolerance

if TYPE_CHECKING:
    import pandas

__all__ = ["Backbone", "backbone"]

FloatArray = NDArray[np.float64]

#: The most amplitudes a backbone takes (a curve needs a few hundred; each is a Newton solve).
MAX_AMPLITUDES = 100_000


@dataclass(frozen=True, eq=False)
class Backbone:
    """The free undamped oscillations of :func:`rollmotion.backbone`.

    Attributes
    ----------
    amplitude : ndarray (n,)
        The turning angle x(0) = max x of each oscillation (rad), in the order given.
    frequency : ndarray (n,)
        Its frequency 2π/T (rad/s); NaN where there is none (beyond the angle of vanishing
        stability).
    period : ndarray (n,)
        T (s).
    coefficients : ndarray (n, 2H + 1)
        ``[a0, a1, b1, ..., aH, bH]`` of x(t) = a0 + Σ a_k·cos(k·ω·t) (all b_k = 0: the
        oscillation is even about its turning point).
    truncation : ndarray (n,)
        The size of the first neglected harmonics over the amplitude: the truncation error
        estimate (see ``FrequencyResponse.truncation``).
    harmonics : int
        H, the highest harmonic kept.
    """

    amplitude: FloatArray
    frequency: FloatArray
    period: FloatArray
    coefficients: FloatArray
    truncation: FloatArray
    harmonics: int
    model: RollModel = field(repr=False)

    def __len__(self) -> int:
        return len(self.amplitude)

    def columns(self) -> dict[str, FloatArray]:
        """amplitude, frequency, period and truncation by name."""
        return {"amplitude": self.amplitude, "frequency": self.frequency,
                "period": self.period, "truncation": self.truncation}  # fmt: skip

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame of :meth:`columns` (needs pandas)."""
        from .._optional import require

        return require("pandas", "pandas").DataFrame(self.columns())

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """The columns as CSV, written atomically.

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

        path = path_like("path", path)
        columns = self.columns()
        lines = [",".join(columns)]
        lines += [",".join(map(repr, row)) for row in zip(*(c.tolist() for c in columns.values()))]
        atomic_write_text(path, "\n".join(lines) + "\n")


def backbone(
    model: RollModel,
    amplitudes: ArrayLike,
    *,
    harmonics: int = 7,
    tol: float = 1e-6,
    strict: bool = False,
) -> Backbone:
    """The frequency of the free undamped oscillation ``x'' + R(x) = 0`` against its amplitude.

    The same harmonic balance as :func:`rollmotion.frequency_response`, on the model without its
    damping and forcing: x(τ) = Σ a_k·cos kτ, τ = ω·t (even about the turning point x(0) = A),
    the cosine residuals balanced and x(0) = A imposed, with ω the extra unknown. The amplitudes
    are solved from the smallest up, each from the previous solution, and the first from the
    linear oscillation (ω0 = √R'(0)).

    Parameters
    ----------
    model : RollModel
        The restoring law is used; damping, forcing (of any kind) and a parametric term are
        ignored.
    amplitudes : array_like (n,)
        Turning angles A > 0 (rad), at most 100 000.
    harmonics : int
        H, the highest harmonic, 1 to 200 (odd ones only for an odd restoring law).
    tol : float
        Largest accepted truncation estimate before a ``ConvergenceWarning``, > 0.
    strict : bool
        Raise ``ConvergenceError`` instead of warning (True or False).

    Returns
    -------
    Backbone

    Raises
    ------
    InvalidArgumentError
        An amplitude that is not finite and > 0, more than 100 000 of them, a bad
        ``harmonics`` (not 1 to 200), ``tol`` <= 0, a ``strict`` that is not a bool, a model
        with R'(0) <= 0, an amplitude so large that the restoring moment overflows.
    ConvergenceError
        With ``strict``: an amplitude without a solution or a truncation estimate above ``tol``.

    Warns
    -----
    ConvergenceWarning
        No oscillation of that amplitude (past the angle of vanishing stability, or the balance
        did not converge: frequency NaN), or the truncation estimate above ``tol``.
    RangeWarning
        An amplitude beyond a GZ table's last angle, where the restoring moment is not defined
        (frequency NaN).

    Notes
    -----
    For the Duffing oscillator x'' + x + ε·x³ = 0 the exact period is 4K(m)/√(1 + ε·A²),
    m = ε·A²/(2(1 + ε·A²)); the balance converges to it geometrically in H (see the tests).
    """
    values, harmonics = _amplitudes_and_harmonics(amplitudes, harmonics)
    tol = positive_tolerance("tol", tol)
    strict = flag("strict", strict)
    terms = model_terms(model, None, unforced=True)
    stiffness = float(terms.restoring_slope(np.zeros(1))[0])
    if not stiffness > 0:
        raise InvalidArgumentError(
            f"model.restoring = {model.restoring!r}: R'(0) = {stiffness} must be > 0 for free "
            "oscillations about upright"
        )
    _check_moment(terms, values, float(model.max_angle))
    balance = Balance(terms, harmonics, cosine_only=True)
    order = np.argsort(values)
    size = balance.size
    solutions = np.full((len(values), size + 1), np.nan)
    guess = np.append(np.zeros(size), np.sqrt(stiffness))
    issues: list[tuple[type[Warning], str]] = []
    table = float(model.max_angle)
    vanishing = model.angle_of_vanishing_stability
    for j in order:
        a = float(values[j])
        if a > table:
            issues.append((RangeWarning,
                           f"amplitude {a:g} rad is beyond the GZ table's last angle {table:.4g} "
                           f"rad ({np.degrees(table):.4g} deg), where the restoring moment is not "
                           "defined: frequency NaN (extend the table)"))  # fmt: skip
            continue
        previous = guess[:size]
        scale = a / max(float(np.sum(previous)), 1e-300) if np.any(previous) else 0.0
        start = guess.copy()
        if scale:
            start[:size] = previous * scale
        else:
            start[list(balance.orders).index(1)] = a
        # a Newton step that runs away is reported below as no oscillation, not by numpy
        with np.errstate(over="ignore", invalid="ignore"):
            z, ok = _solve(balance, a, start)
        if not ok:
            issues.append((ConvergenceWarning, _no_oscillation(a, vanishing)))
            continue
        solutions[j] = z
        guess = z
    full = balance.full_coefficients(solutions[:, :size])
    w = np.ascontiguousarray(solutions[:, size])
    truncation = np.array([
        balance.neglected(z[:size], float(z[size])) if np.isfinite(z[size]) else np.nan
        for z in solutions
    ])  # fmt: skip
    worst = float(np.nanmax(truncation)) if np.any(np.isfinite(truncation)) else 0.0
    if worst > tol:
        issues.append((ConvergenceWarning,
                       f"harmonic truncation estimate {worst:.2e} exceeds tol = {tol:g}: raise "
                       f"harmonics (now {harmonics})"))  # fmt: skip
    for category, message in issues:
        if strict:
            raise ConvergenceError(message)
        warnings.warn(message, category, stacklevel=2)
    return Backbone(amplitude=values, frequency=w, period=2 * np.pi / w, coefficients=full,
                    truncation=truncation, harmonics=harmonics, model=model)  # fmt: skip


def _amplitudes_and_harmonics(amplitudes: ArrayLike, harmonics: object) -> tuple[FloatArray, int]:
    """The amplitudes (finite, > 0, at most MAX_AMPLITUDES) and H (1 to MAX_HARMONICS)."""
    values = finite_array("amplitudes", amplitudes)
    if np.any(values <= 0):
        bad = float(values[np.argmax(values <= 0)])
        raise InvalidArgumentError(f"amplitudes = {bad}: must be > 0 (rad)")
    if len(values) > MAX_AMPLITUDES:
        # refused before the solves, which would run for a quarter of an hour or more
        raise InvalidArgumentError(
            f"amplitudes: {len(values)} values, more than {MAX_AMPLITUDES} (a backbone needs a "
            "few hundred)"
        )
    count = positive_int("harmonics", harmonics)
    if count > MAX_HARMONICS:
        # the Newton matrix is (H + 1)², solved at every step: 5000 harmonics ran for minutes
        raise InvalidArgumentError(f"harmonics = {count}: must be <= {MAX_HARMONICS}")
    return values, count


#: The largest restoring moment (1/s², at the largest amplitude) a balance is solved with: its
#: products in the Newton matrix stay far from overflow.
_LARGEST_MOMENT = 1e100


def _check_moment(terms: ModelTerms, values: FloatArray, table: float) -> None:
    """Refuses amplitudes where the restoring moment overflows (far beyond any roll)."""
    within = values[values <= table]
    if not len(within):
        return
    top = float(np.max(within))
    with np.errstate(over="ignore", invalid="ignore"):
        moment = np.abs(terms.restoring(np.array([top, -top])))
        slope = np.abs(terms.restoring_slope(np.array([top, -top]))) * top
    largest = np.concatenate([moment, slope])
    if not np.all(largest <= _LARGEST_MOMENT):
        size = f"{float(np.max(largest)):.3g}" if np.all(np.isfinite(largest)) else "overflowed"
        raise InvalidArgumentError(
            f"amplitudes = {top:g}: the restoring moment there is {size} 1/s² (beyond "
            f"{_LARGEST_MOMENT:g}): an amplitude far beyond any roll (rad)"
        )


def _no_oscillation(amplitude: float, vanishing: float | None) -> str:
    """Why no free oscillation of this amplitude was found, as far as it is known."""
    if vanishing is not None and 0 < vanishing <= amplitude:
        why = f"beyond the angle of vanishing stability {vanishing:.4g} rad"
    else:
        why = "the balance did not converge from the previous one: give amplitudes closer together"
    return f"no free oscillation of amplitude {amplitude:g} rad found ({why}): frequency NaN"


def _solve(balance: Balance, amplitude: float, z: FloatArray) -> tuple[FloatArray, bool]:
    """Newton on [g(c, ω) = 0 (cosine harmonics), Σ a_k = A]."""
    size = balance.size
    z = z.copy()
    for _ in range(50):
        c, w = z[:size], float(z[size])
        g, jac_c, jac_w = balance.residual(c, w)
        f = np.append(g, np.sum(c) - amplitude)
        jac = np.vstack([np.column_stack([jac_c, jac_w]), np.append(np.ones(size), 0.0)])
        try:
            step = np.linalg.solve(jac, -f)
        except np.linalg.LinAlgError:
            return z, False
        z = z + step
        if not (np.all(np.isfinite(z)) and z[size] > 0):
            return z, False
        if float(np.max(np.abs(step))) <= 1e-13 * max(1.0, float(np.max(np.abs(z)))):
            return z, _converged(balance, z)
    return z, False


def _converged(balance: Balance, z: FloatArray) -> bool:
    size = balance.size
    g, _, _ = balance.residual(z[:size], float(z[size]))
    return bool(float(np.max(np.abs(g))) <= 1e-10 * balance.scale(z[:size], float(z[size])))
