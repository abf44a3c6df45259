"""``frequency_response``: the periodic responses of a forced roll model over a frequency range."""

from __future__ import annotations

import warnings

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import finite_array, finite_float, flag, positive_int
from ..errors import ConvergenceError, ConvergenceWarning, InvalidArgumentError
from ..models import RollModel
from ._assemble import assemble
from ._balance import Balance, model_terms
from ._result import FrequencyResponse
from ._stability import DEFAULT_STEPS
from ._trace import Issues, Limits, follow, natural, start_argument
from ._trace_parametric import follow_parametric

__all__ = ["MAX_HARMONICS", "frequency_response", "positive_tolerance"]

FloatArray = NDArray[np.float64]

#: The most harmonics a balance may keep.
MAX_HARMONICS = 200
#: The largest amplitude a curve is followed to (rad), where the model has no angle of vanishing
#: stability to stop it.
MAX_AMPLITUDE = 10.0
#: The widest range of wave frequencies accepted (rad/s): roll lives between 0.05 and 5.
FREQUENCY_LIMITS = (1e-8, 1e8)
#: The most frequencies solved one after the other without continuation (each a Newton solve).
MAX_FREQUENCIES = 100_000
#: The largest linear response (rad) to the wave moment at the start of the range accepted.
LARGEST_LINEAR_RESPONSE = 1e3
#: The most RK4 steps per period of the Floquet multipliers.
MAX_FLOQUET_STEPS = 1 << 16
#: Default largest accepted truncation estimate (first neglected harmonics over max |x|).
DEFAULT_TOL = 1e-6
#: The largest |μ - 1| of a fold's multiplier nearest +1 accepted without a warning (a true
#: fold has 1 to the harmonic truncation and the Floquet error, ~1e-7).
FOLD_MULTIPLIER_TOL = 1e-3


def frequency_response(
    model: RollModel,
    frequency: ArrayLike,
    *,
    amplitude: float | None = None,
    harmonics: int = 7,
    continuation: bool = True,
    start: tuple[float, float, float] | None = None,
    tol: float = DEFAULT_TOL,
    max_points: int = 2000,
    floquet_steps: int = DEFAULT_STEPS,
    strict: bool = False,
) -> FrequencyResponse:
    """Periodic responses of ``x'' + D(x') + R(x) = M·cos(W·t + φ)`` against the frequency W.

    Harmonic balance with the alternating frequency-time method: the response is a Fourier
    series of H harmonics of W whose residual is balanced harmonic by harmonic, the moments
    being evaluated on time samples (so |v|·v damping, the s2·v² term and any restoring law
    work as polynomials do) and taken back by numpy's FFT; Newton's method with the AFT
    Jacobian. The curve is followed by pseudo-arclength continuation in (c, ln W), through its
    folds, from the lower end of the range (or from ``start``) until it leaves the range, each
    step changing W by at most about 5 % of itself (so a wide range such as 0.3..700 rad/s is
    followed through the resonance without jumping between branches); where it does not reach
    the upper end (it turns back, or stops at capsize), the curve from the upper end down is
    followed as well, as a second branch (``branch``). At each end of the range every response
    of the first-harmonic (describing function) balance below 0.9 of the amplitude limit is
    solved on the full balance, and each one that no branch ends at starts a branch of its own
    (a range that ends inside a hysteresis band has three responses there); next to a fold,
    where the first-harmonic balance miscounts them, the branches near the end are followed a
    short way beyond it (one that turns back there brings the response it lacks; one that turns
    before the end shows that an estimate has none); at 96 frequencies inside the range, and
    at the frequencies where the first-harmonic ridge (the least of its response equation over
    W at each amplitude) dips below zero (an isola of any width), a first-harmonic response
    that no branch explains starts the branch through it (an isola, followed round: where
    Newton's method does not converge from the first-harmonic estimate an isola is not found,
    and ``start`` is needed). Folds are refined
    to the point; every point's stability comes from its Floquet multipliers, computed in the
    Rust core from the reconstructed orbit. Without a wave moment (parametric roll alone) the
    branches start from the upright state's branch points in the range, within half and
    twice its ends (a range that starts inside the instability tongue has its stable branch
    leave from the tongue's edge below it), near the principal tongue (at We ≈ 2·ω0) and near
    every odd tongue n = 3, 5, ... up to H where the upright state is unstable and whose
    rolling can reach the range along the backbone We ≈ 2·ω(A)/n; each is followed from half
    the range's lower end to twice its upper end (a branch may leave the range and fold back
    into it), in steps as fine inside the range as its width asks, and cut to the range. The
    upright state's multipliers (the crest of Hill's discriminant of every tongue, from
    0.1·ω0 up, however narrow its band) name any band in the range that no branch accounts
    for, and any tongue of even order (at We ≈ 2·ω0/n, n even) whose rolling at the encounter
    period, which the odd harmonics of We/2 leave out, may reach the range; a part of the
    range below 0.1·ω0 is said to be unchecked.

    Parameters
    ----------
    model : RollModel
        The equation. Its forcing gives M and φ (W is swept).
    frequency : (float, float) or array_like
        With ``continuation``: the range (low, high) of W in rad/s (the smallest and largest
        value of an array). Without: the frequencies, solved one after the other, each from the
        previous solution (natural continuation: it follows one branch and cannot pass a fold),
        at most 100 000 of them; a response past the angle of vanishing stability or a GZ
        table's last angle ends it there, as it ends the continuation.
    amplitude : float, optional
        M (rad/s²) instead of the model's forcing amplitude; required when it has none.
    harmonics : int
        H, the highest harmonic (1 to 200). A model symmetric under x -> -x (no s2·v² term, an
        odd restoring law) keeps the odd harmonics 1, 3, ..., H; any other keeps 0, 1, ..., H.
    continuation : bool
        Follow the curve by arclength (True) or solve at the given frequencies (False).
    start : (float, float, float), optional
        ``(W, x0, v0)``: follow the curve through the periodic response at W whose state at
        wave phase 0 is near (x0, v0) rad, rad/s (e.g. a steady state of
        :func:`rollmotion.response_sweep`), in both directions, and that alone; it finds an
        isola that the search from the first-harmonic balance misses. The result is then
        ``closed`` if it is one.
    tol : float
        Largest accepted truncation estimate (the first neglected harmonics' size, from the
        residual there, over max |x|), > 0;
        beyond it a ``ConvergenceWarning`` says to raise ``harmonics``.
    max_points : int
        The most points the continuation takes.
    floquet_steps : int
        RK4 steps per period for the Floquet multipliers (even, >= 16), for an orbit at its own
        natural frequency √R'; slower ones take a whole multiple more.
    strict : bool
        Raise ``ConvergenceError`` instead of warning.

    Returns
    -------
    FrequencyResponse

    Raises
    ------
    InvalidArgumentError
        A bad argument (named with its value: ``tol`` <= 0, ``strict`` or ``continuation``
        not a bool, ...), a model without forcing and no ``amplitude``.
    ConvergenceError
        No periodic solution found at the start (from the linear response, nor, at the lower
        end of a range, from the first-harmonic balance's); with ``strict``, any convergence
        warning.

    Warns
    -----
    ConvergenceWarning
        The corrector failed before the end of the range (the curve stops there), an end of
        the range where fewer responses were found than the first-harmonic balance has, or an
        even number of them (one missing: its branch turns beyond the end; named), the
        truncation estimate exceeds ``tol``, or ``max_points`` was reached; part of the range
        that no branch reaches (named: give ``start`` there); a fold whose multiplier nearest
        +1 is off 1 by more than 1e-3 (not a true fold, or an inaccurate orbit); orbits whose
        Floquet multipliers are not finite (NaN, reported not stable); without a wave moment,
        an empty curve (saying whether the upright state is stable there, by its multipliers)
        a range end inside an instability tongue whose edge was not found, or a band of
        encounter frequencies where the upright state is unstable and no branch point was
        found (named).
    RangeWarning
        The response passed the angle of vanishing stability (capsize), 10 rad where the
        model has none (an undamped resonance), or a GZ table's last angle (its orbit would
        leave the table): the curve stops there.

    Notes
    -----
    Every point's residual is below 1e-10 of the balancing terms. The Floquet multipliers are
    accurate to about 1e-10 (``floquet_error`` gives each estimate). Folds are where a
    multiplier passes +1; their kind (jump-up or jump-down) is where a sweep leaving the stable
    side lands (``Fold``). The responses are those of the period of the balance: subharmonic
    and period-doubled ones (whose period is a multiple of it) are outside it and not in the
    curve; :func:`rollmotion.response_sweep` finds them by time integration.
    """
    lo, hi, requested = _frequencies(frequency, continuation)
    harmonics = positive_int("harmonics", harmonics)
    if harmonics > MAX_HARMONICS:
        raise InvalidArgumentError(f"harmonics = {harmonics}: must be <= {MAX_HARMONICS}")
    if amplitude is not None:
        amplitude = finite_float("amplitude", amplitude)
    tol = positive_tolerance("tol", tol)
    continuation = flag("continuation", continuation)
    strict = flag("strict", strict)
    max_points = positive_int("max_points", max_points)
    floquet_steps = positive_int("floquet_steps", floquet_steps)
    if not (16 <= floquet_steps <= MAX_FLOQUET_STEPS and floquet_steps % 2 == 0):
        raise InvalidArgumentError(
            f"floquet_steps = {floquet_steps}: must be an even integer from 16 to "
            f"{MAX_FLOQUET_STEPS}"
        )
    terms = model_terms(model, amplitude)
    balance = Balance(terms, harmonics)
    _check_size(balance, lo / terms.sweep, amplitude)
    issues: Issues = []
    try:
        # the model's moments are evaluated far from where they were fitted: an overflow there
        # is a model or a wave moment too large for any periodic roll, said as such
        with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
            result = _trace(model, balance, (lo, hi, requested), continuation, start,
                            max_points, floquet_steps, issues)  # fmt: skip
    except FloatingPointError as err:
        raise InvalidArgumentError(
            f"model = {model!r}, amplitude = {terms.forcing_amplitude}: the harmonic balance "
            f"overflowed ({err}): coefficients or a wave moment too large for a periodic roll"
        ) from None
    worst = float(np.max(result.truncation)) if len(result) else 0.0
    if worst > tol:
        at = float(result.frequency[int(np.argmax(result.truncation))])
        issues.append((ConvergenceWarning,
                       f"harmonic truncation estimate {worst:.2e} at W = {at:.6g} rad/s exceeds "
                       f"tol = {tol:g}: raise harmonics (now {harmonics})"))  # fmt: skip
    for category, message in issues:
        if strict:
            raise ConvergenceError(message)
        warnings.warn(message, category, stacklevel=2)
    return result


def positive_tolerance(name: str, value: object) -> float:
    """A tolerance: a finite float > 0."""
    tol = finite_float(name, value)
    if not tol > 0:
        raise InvalidArgumentError(f"{name} = {tol!r}: a tolerance must be > 0")
    return tol


def _check_size(balance: Balance, w: float, amplitude: float | None) -> None:
    """Refuses a wave moment whose linear response at the range's start is beyond any roll."""
    guess = float(np.max(np.abs(balance.linear_guess(w)))) if balance.size else 0.0
    if guess > LARGEST_LINEAR_RESPONSE:
        m = balance.terms.forcing_amplitude
        name = "amplitude" if amplitude is not None else "model.forcing.amplitude"
        raise InvalidArgumentError(
            f"{name} = {m}: the linear response to it alone is {guess:.3g} rad, beyond any roll"
        )


def _trace(
    model: RollModel,
    balance: Balance,
    band: tuple[float, float, FloatArray],
    continuation: bool,
    start: tuple[float, float, float] | None,
    max_points: int,
    floquet_steps: int,
    issues: Issues,
) -> FrequencyResponse:
    """The curve: natural or arclength continuation, or the branches of parametric roll."""
    lo, hi, requested = band
    terms = balance.terms
    sweep = terms.sweep  # the swept frequency over the balance's base frequency
    limit = model.angle_of_vanishing_stability
    # past the angle of vanishing stability the ship capsizes; without one, past MAX_AMPLITUDE
    # the response is an undamped resonance's (or no ship's); past a table's last angle the
    # restoring moment is not defined
    capsize = MAX_AMPLITUDE if limit is None or limit <= 0 else min(float(limit), MAX_AMPLITUDE)
    limits = Limits(lo / sweep, hi / sweep, capsize, float(model.max_angle))
    parametric_only = terms.parametric is not None and terms.forcing_amplitude == 0.0
    bifurcations: list[float] = []
    closed = False
    if not continuation:
        if parametric_only:
            raise InvalidArgumentError(
                "continuation = False: a parametric response without a wave moment starts from "
                "the upright state's branch point; use continuation=True"
            )
        branches = [natural(balance, requested / sweep, issues, limits)]
        folds_z: list[list[tuple[int, FloatArray]]] = [[]]
    elif parametric_only and start is None:
        found = follow_parametric(model, balance, limits, max_points, issues)
        branches, folds_z, bifurcations = found.branches, found.folds, found.points
    else:
        begin = None
        if start is not None:
            w0, x0, v0 = start_argument(start, lo, hi)
            begin = (w0 / sweep, x0, v0)
        branches, folds_z, closed = follow(balance, limits, begin, max_points, issues)
    result = assemble(model, balance, branches, folds_z, closed, floquet_steps,
                      [w * sweep for w in bifurcations])  # fmt: skip
    _check_result(result, issues)
    return result


def _check_result(result: FrequencyResponse, issues: Issues) -> None:
    """Warnings on points whose Floquet multipliers are not finite and on folds whose
    multiplier nearest +1 is not 1 (a spurious fold: a jump between branches).
    """
    bad = ~np.all(np.isfinite(result.multipliers), axis=1)
    if bad.any():
        w = result.frequency[bad]
        message = (
            f"the Floquet multipliers of {int(bad.sum())} of {len(result)} orbits (W = "
            f"{w.min():.6g}..{w.max():.6g} rad/s) are not finite (an orbit past the table's "
            "range, or far slower than its natural frequency for RK4 at floquet_steps): their "
            "stability is unknown, reported as not stable"
        )
        issues.append((ConvergenceWarning, message))
    for fold in result.folds:
        if not abs(fold.multiplier - 1.0) <= FOLD_MULTIPLIER_TOL:
            issues.append((ConvergenceWarning,
                           f"the fold at W = {fold.frequency:.6g} rad/s has the multiplier "
                           f"{fold.multiplier:.6g} nearest +1, where a fold has 1 (|μ - 1| > "
                           f"{FOLD_MULTIPLIER_TOL:g}): it is not a true fold (a jump between "
                           "branches?) or its orbit is inaccurate (raise harmonics)"))  # fmt: skip


def _frequencies(frequency: ArrayLike, continuation: bool) -> tuple[float, float, FloatArray]:
    values = finite_array("frequency", frequency)
    if len(values) == 0:
        raise InvalidArgumentError("frequency = []: must hold a range (low, high) or frequencies")
    low, high = FREQUENCY_LIMITS
    outside = (values < low) | (values > high)
    if np.any(outside):
        bad = float(values[np.argmax(outside)])
        raise InvalidArgumentError(
            f"frequency = {bad}: must be > 0 and within {low:g}..{high:g} rad/s"
        )
    if not continuation and len(values) > MAX_FREQUENCIES:
        # refused before the solves: 10⁶ frequencies ran for many minutes
        raise InvalidArgumentError(
            f"frequency: {len(values)} values, more than {MAX_FREQUENCIES} (a curve needs a few "
            "hundred)"
        )
    lo, hi = float(values.min()), float(values.max())
    if continuation and not lo < hi:
        raise InvalidArgumentError(
            f"frequency = {values.tolist()}: a range (low, high) with low < high (rad/s)"
        )
    return lo, hi, values
