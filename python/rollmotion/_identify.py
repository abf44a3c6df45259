"""Identification of the damping and restoring coefficients from a measured roll decay.

.. math::

    \\min_{p}\\ \\sum_i \\left(x_i - o - \\hat x(t_i - t_0;\\ x_0, v_0, d, c)\\right)^2

where ``x̂`` is the free decay of ``x'' + D(x') + R(x) = 0`` simulated by the Rust RK4 on the
record's own sampling grid, ``o`` the offset of the mean angle, ``t_0`` the release, and
``p = (x0, v0, o, d..., c...)``. The least squares is scipy's trust-region reflective method
with a finite-difference Jacobian; its start comes from :func:`rollmotion.decay.analyze` by the
energy method (Bass and Haddara): per cycle of amplitude A and frequency ω,

.. math::

    2\\zeta\\omega = d_1 + \\tfrac{8}{3\\pi}\\,\\omega A\\, d_2 + \\tfrac{3}{4}\\,\\omega^2 A^2 d_3,
    \\qquad
    \\omega_n^2 = c_1 + \\tfrac{3}{4} c_3 A^2 + \\tfrac{5}{8} c_5 A^4

(equivalent linearisation: equal energy lost per cycle, equal mean stiffness), solved by linear
least squares over the cycles. So the fit never starts from nonsense. The fit runs on the record
divided by its largest excursion S (the decay of the model whose d2, d3, c3, c5 are multiplied
by S, S², S², S⁴), so that it is the same at any scale. The standard errors are the HAC sandwich
of :mod:`rollmotion._covariance`, which accounts for autocorrelated residuals.

The steps: the terms (:func:`_fit_terms`), the record and its window (:func:`_fit_record`),
the parametrised model (:class:`_ModelSpace`, the one place that builds a model from the
parameters), the start (:func:`_start_values`), the least squares (:func:`_solve`), its checks
(:func:`_check_solution`) and the result (:func:`_result`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import warnings
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._covariance import hac_covariance
from ._decay_fit import DecayFit, check_damping
from ._peaks import correlation_time
from ._validation import finite_float, positive_int
from .decay import DecayAnalysis, analyze_resampled, as_record, warn_if_not_radians
from .errors import (
    ConvergenceError,
    ConvergenceWarning,
    InvalidArgumentError,
    NegativeDampingWarning,
    RangeWarning,
)
from .models import GzRestoring, Restoring, RollModel
from .simulate import Status, Trajectory, simulate

__all__ = ["DAMPING_TERMS", "RESTORING_TERMS", "DecayFit", "NegativeDampingWarning", "identify"]

FloatArray = NDArray[np.float64]

#: The damping terms a fit may use, and their flat coefficient names.
DAMPING_TERMS = {"linear": "d1", "quadratic": "d2", "cubic": "d3"}
#: The restoring terms a fit may use (their own names).
RESTORING_TERMS = {"c1": "c1", "c3": "c3", "c5": "c5"}

#: RK4 steps are kept below this fraction of a radian of the natural period (ω·dt).
MAX_PHASE_STEP = 0.1
#: A fit whose rms exceeds this fraction of the release amplitude has not found the decay.
MAX_RELATIVE_RMS = 0.25
#: A negative damping coefficient is warned of when it is below -2 standard errors (or the model
#: gains energy within the record's amplitudes); nearer zero it is only noted.
NEGATIVE_SIGNIFICANCE = 2.0
#: The excursions (rad) a fit accepts. The fit itself is scale-free (module doc), but the
#: coefficients of a record of scale S go as 1/S (d2), 1/S² (d3, c3) and 1/S⁴ (c5): beyond
#: these bounds they leave floating point, and no roll decay comes near them.
FIT_SCALE = (1e-60, 1e60)


# -- the fit -------------------------------------------------------------------------------------
def identify(
    t: ArrayLike,
    x: ArrayLike | None = None,
    *,
    damping: str | Iterable[str] = ("linear", "quadratic"),
    restoring: str | Iterable[str] | Restoring | GzRestoring = ("c1", "c3"),
    t_start: float | str = "auto",
    t_end: float | None = None,
    method: str = "rk4",
    max_nfev: int = 400,
) -> DecayFit:
    """Fits the damping and restoring coefficients of a roll model to a measured free decay.

    Least squares on the decay simulated by the Rust RK4 (module doc), started from the
    energy method on the peaks that :func:`rollmotion.decay.analyze` finds.

    Parameters
    ----------
    t, x : array_like or pandas.Series
        The record: times (s, strictly increasing) and roll angles (rad); or one pandas Series
        indexed by time (s; an index of sample numbers, integers of step 1, is refused). A
        record that is not uniformly sampled is interpolated onto a uniform grid
        (``DecayFit.resampled`` says so).
    damping : str or sequence of str
        Damping terms to fit, some of "linear" (d1·v), "quadratic" (d2·|v|·v), "cubic" (d3·v³).
    restoring : str or sequence of str, or Restoring or GzRestoring
        Restoring terms to fit, "c1" (required), "c3", "c5"; or a restoring held fixed (a
        polynomial, or a GZ table from :meth:`rollmotion.Restoring.from_gz`, in 1/s²), with
        which only the damping is fitted (``DecayFit.model`` then carries that restoring).
    t_start : "auto" or float
        The release (s); "auto" finds it (the largest swing, at the end of a hold if any).
    t_end : float, optional
        The end of the fit window (s); the end of the record by default.
    method : "rk4"
        The only method: least squares on the RK4-simulated decay.
    max_nfev : int
        The most simulations the least squares may make.

    Returns
    -------
    DecayFit
        With standard errors that account for autocorrelated residuals (HAC).

    Raises
    ------
    InvalidArgumentError
        A bad argument (it names the argument and the value), a record whose angles are beyond
        what floating point can fit (excursions outside 1e-60 to 1e60 rad), or one that is too
        short, too noisy or not a decay (from ``analyze``). With a fixed GZ table, a record
        whose largest excursion in the fit window (about its offset, less three times its
        noise) is beyond the table's last angle.
    ConvergenceError
        The least squares did not converge; its fitted decay does not run to the end of the
        window (it left a GZ table, diverged or overflowed); or it does not follow the record
        (an rms above 25 % of the record's amplitude). The message names the cause.

    Warns
    -----
    RangeWarning
        Angles beyond π/2: not radians of a ship that stays upright (degrees read as radians?).
        A gap in a resampled record longer than a twelfth of the damped period.
    ConvergenceWarning
        The fit converged but misses the record: an rms above 2 % of the record's amplitude and
        above five times its noise (a model that lacks a term); also in ``DecayFit.notes``.
    NegativeDampingWarning
        A fitted damping coefficient is negative by more than two standard errors, or the
        fitted model gains energy within the record's amplitudes; the message says over which
        amplitudes the model produces energy. Every negative coefficient, significant or not,
        is said in ``DecayFit.notes`` and ``summary()``.

    Notes
    -----
    With white noise of 2, 5 and 10 % of the release amplitude the coefficients are recovered
    about as well as the noise allows (tests/test_identify_noise.py states the accuracy), and
    the 95 % intervals (±1.96 standard errors) hold the truth in about 95 % of records, with
    autocorrelated noise too (tests/test_identify_errors.py).

    Examples
    --------
    >>> import numpy as np, rollmotion as rm
    >>> true = rm.RollModel(rm.Damping(linear=0.02, quadratic=0.1), rm.Restoring(c1=1.0, c3=-0.4))
    >>> decay = rm.simulate(true, 0.3, 0.0, t_end=80.0, dt=0.05)
    >>> fit = rm.identify(decay.t, decay.x)
    >>> {k: round(v, 4) for k, v in fit.coefficients.items()}
    {'d1': 0.02, 'd2': 0.1, 'c1': 1.0, 'c3': -0.4}
    """
    if method != "rk4":
        raise InvalidArgumentError(f"method = {method!r}: the only method is 'rk4'")
    fixed = restoring if isinstance(restoring, (Restoring, GzRestoring)) else None
    space = _ModelSpace(_fit_terms(damping, () if fixed else restoring, fixed=fixed), fixed)
    max_nfev = positive_int("max_nfev", max_nfev)
    record = _fit_record(t, x, t_start, t_end, n_params=3 + len(space.names))
    if isinstance(fixed, GzRestoring):
        _check_table_covers(fixed, record)
    problem = _Problem.build(record, space)
    solution = _solve(problem, max_nfev)
    _check_solution(problem, solution, max_nfev)
    return _result(record, problem, solution)


# -- the terms -----------------------------------------------------------------------------------
def _fit_terms(damping: Any, restoring: Any, *, fixed: Any = None) -> tuple[str, ...]:
    """The flat names of the fitted coefficients, damping first, each list checked (no
    restoring term with a ``fixed`` restoring).
    """
    damping_names = _terms("damping", damping, DAMPING_TERMS)
    restoring_names = _terms("restoring", restoring, RESTORING_TERMS)
    if not damping_names:
        raise InvalidArgumentError(f"damping = {damping!r}: name at least one term")
    if fixed is None and "c1" not in restoring_names:
        raise InvalidArgumentError(f"restoring = {restoring!r}: must include 'c1'")
    return (*damping_names, *restoring_names)


def _terms(name: str, value: Any, known: dict[str, str]) -> tuple[str, ...]:
    expected = ", ".join(known)
    if isinstance(value, str):
        items: tuple[Any, ...] = (value,)
    elif isinstance(value, Iterable):
        items = tuple(value)
    else:
        raise InvalidArgumentError(
            f"{name} = {value!r}: must be a term name or a sequence of them ({expected})"
        )
    for item in items:
        if not isinstance(item, str) or item not in known:
            raise InvalidArgumentError(
                f"{name} = {value!r}: {item!r} is not a term (expected some of {expected})"
            )
    if len(set(items)) != len(items):
        raise InvalidArgumentError(f"{name} = {value!r}: a term is repeated")
    return tuple(known[item] for item in known if item in items)


#: How a coefficient scales with the angle: the record ``x = S·y`` is the decay of the model
#: whose coefficient k is ``k_y = k_x·S^power`` (y'' + d1·y' + d2·S·|y'|·y' + ... = 0).
SCALE_POWERS = {"d1": 0, "d2": 1, "d3": 2, "c1": 0, "c3": 2, "c5": 4}


@dataclass(frozen=True)
class _ModelSpace:
    """The models a fit explores: the coefficients ``names`` free, every other one zero. The
    one place that builds a model from the fitted values. The fit runs on the normalised
    record, so a fixed part added here (a GZ restoring, say) must be given in its normalised
    form too, ``R_y(y) = R(S·y) / S``.
    """

    names: tuple[str, ...]
    #: A restoring held fixed (in the record's own units), or None: fitted.
    fixed: Restoring | GzRestoring | None = None
    #: The scale S of the record the models are for: 1 for the record itself.
    scale: float = 1.0

    def model(self, values: Iterable[float]) -> RollModel:
        coefficients = dict(zip(self.names, values))
        if self.fixed is None:
            return RollModel.from_coefficients(**coefficients)
        model = RollModel.from_coefficients(c1=1.0, **coefficients)  # c1: replaced below
        return dataclasses.replace(model, restoring=self._fixed_restoring)

    @functools.cached_property
    def _fixed_restoring(self) -> Restoring | GzRestoring:
        """The fixed restoring of the record over its scale: R_y(y) = R(S·y)/S."""
        r, s = self.fixed, self.scale
        if s == 1.0 and r is not None:
            return r
        if isinstance(r, Restoring):
            return Restoring(r.c1, r.c3 * s**2, r.c5 * s**4)
        assert r is not None
        # PCHIP commutes with scaling both axes alike: GZ_y(y) = GZ(S·y)/S
        return GzRestoring(tuple(a / s for a in r.angle), tuple(g / s for g in r.gz),
                           r.natural_frequency, r.gm)  # fmt: skip

    def at_scale(self, scale: float) -> _ModelSpace:
        """The same space for the record over ``scale``."""
        return dataclasses.replace(self, scale=scale)

    def to_physical(self, scale: float) -> FloatArray:
        """The factors from the parameters ``(x0, v0, offset, *coefficients)`` of the record
        normalised by ``scale`` to those of the record itself.
        """
        powers = [SCALE_POWERS[n] for n in self.names]
        return np.array([scale, scale, scale, *(scale ** -float(k) for k in powers)])


# -- the record ----------------------------------------------------------------------------------
class _Record(NamedTuple):
    """The fit window of a checked, uniformly sampled record, with its analysis; ``y`` is the
    record over its scale (its largest excursion), on which the fit runs.
    """

    t: FloatArray
    x: FloatArray
    h: float
    analysis: DecayAnalysis
    resample_note: str | None
    scale: float
    y: FloatArray


def _fit_record(
    t: ArrayLike, x: ArrayLike | None, t_start: Any, t_end: Any, n_params: int
) -> _Record:
    """The record checked (finite, increasing, radians, a scale floating point can fit), on a
    uniform grid, analysed, and cut to the window from the release to ``t_end``.
    """
    t_raw, x_raw = as_record(t, x)
    if t_raw.size < 3:
        raise InvalidArgumentError(f"x: the record is too short ({t_raw.size} samples)")
    warn_if_not_radians(x_raw, stacklevel=4)
    scale = _check_scale(x_raw)
    t_grid, x_grid, h, resample_note, analysis = analyze_resampled(
        t_raw, x_raw, t_start=t_start, min_amplitude=None, stacklevel=4
    )
    first = int(np.searchsorted(t_grid, analysis.t_start - 1e-6 * h))
    last = t_grid.size
    if t_end is not None:
        end = finite_float("t_end", t_end)
        if end <= analysis.t_start:
            raise InvalidArgumentError(
                f"t_end = {end}: must be after the release t_start = {analysis.t_start:g} s"
            )
        last = int(np.searchsorted(t_grid, end + 1e-6 * h, side="right"))
    if last - first <= 2 * n_params:
        raise InvalidArgumentError(
            f"t_end = {t_end}: the fit window holds {last - first} samples, too few for "
            f"{n_params} parameters"
        )
    x_fit = x_grid[first:last]
    return _Record(t_grid[first:last], x_fit, h, analysis, resample_note, scale, x_fit / scale)


def _check_scale(x: FloatArray) -> float:
    """The record's largest excursion from its median, or an error when it is outside
    :data:`FIT_SCALE`.
    """
    excursion = float(np.max(np.abs(x - np.median(x))))
    low, high = FIT_SCALE
    if excursion == 0.0:
        raise InvalidArgumentError(f"x: not a decay: the record is constant ({x[0]:.6g})")
    if not low <= excursion <= high:
        side = "below" if excursion < low else "above"
        raise InvalidArgumentError(
            f"x: the record's largest excursion {excursion:.3g} rad is {side} the {low:g} to "
            f"{high:g} rad a fit can take (its coefficients c3, c5 would go as 1/S², 1/S⁴ of "
            "that scale S and leave floating point): a roll decay is a fraction of a radian; "
            "check the record's unit"
        )
    return excursion


#: A record may pass a GZ table's last angle by this many times its noise (a noisy sample).
TABLE_NOISE_MARGIN = 3.0


def _check_table_covers(table: GzRestoring, record: _Record) -> None:
    """An error when the record's largest excursion about its offset, less its noise, is
    beyond the last angle of a fixed GZ table: the decay of the model would leave the table
    (its simulation stops OUT_OF_RANGE) and nothing could be fitted.
    """
    analysis = record.analysis
    excursion = float(np.max(np.abs(record.x - analysis.offset)))
    if excursion - TABLE_NOISE_MARGIN * analysis.noise <= table.max_angle:
        return
    raise InvalidArgumentError(
        f"restoring = {table!r}: the record's largest excursion {excursion:.4g} rad "
        f"({math.degrees(excursion):.4g} deg, about its offset {analysis.offset:.3g} rad, from "
        f"t = {record.t[0]:.4g} s) is beyond the GZ table's last angle {table.max_angle:.4g} "
        f"rad ({math.degrees(table.max_angle):.4g} deg), where the moment is unknown (extend "
        "the table to cover the record, or start the fit later with t_start)"
    )


# -- the problem ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Problem:
    """The least-squares problem on the normalised record: the parameters ``(x0, v0, offset,
    *coefficients)`` of ``y`` (see :data:`SCALE_POWERS`), their start, and the simulated decay
    on the fit window.
    """

    space: _ModelSpace
    record: _Record
    p0: FloatArray
    notes: tuple[str, ...]
    substeps: int
    limit: float

    @classmethod
    def build(cls, record: _Record, space: _ModelSpace) -> _Problem:
        """The problem on the normalised record ``y``, started from the energy method."""
        analysis, h = record.analysis, record.h
        start, notes = _start_values(analysis, space.names)
        if record.resample_note:
            notes.insert(0, record.resample_note)
        offset0 = analysis.offset
        x00 = float(record.x[0] - offset0)
        samples = max(5, round(analysis.damped_period / h / 20))
        v00 = _release_velocity(record.x - offset0, h, samples)
        physical = np.array([x00, v00, offset0, *(start[n] for n in space.names)])
        p0 = physical / space.to_physical(record.scale)
        substeps = max(1, math.ceil(analysis.natural_frequency * h / MAX_PHASE_STEP))
        limit = 50.0 * float(np.max(np.abs(record.y - p0[2])))
        return cls(space.at_scale(record.scale), record, p0, tuple(notes), substeps, limit)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        return ("x0", "v0", "offset", *self.space.names)

    def run_of(self, p: FloatArray) -> Trajectory:
        """The simulated decay of the parameters ``p`` on the window (normalised record)."""
        h, size = self.record.h, self.record.t.size
        with warnings.catch_warnings():
            # an iterate may start beyond a GZ table: its run ends OUT_OF_RANGE at once, which
            # the residual counts (decay_of); the warning is for users, not for the optimiser
            warnings.filterwarnings("ignore", "x0 = .* beyond the GZ table", RangeWarning)
            return simulate(self.space.model(p[3:].tolist()), float(p[0]), float(p[1]),
                            t_end=(size - 1) * h, dt=h / self.substeps,
                            keep_every=self.substeps, capsize_angle=self.limit)  # fmt: skip

    def decay_of(self, p: FloatArray) -> FloatArray:
        """The decay of the parameters ``p`` on the window, about the offset."""
        size = self.record.t.size
        run = self.run_of(p)
        if run.x.size == size:
            return run.x
        # Diverged or left a GZ table: the residual stays finite but large. The offset can
        # cancel this constant, so a solution that ends here is refused by _check_solution.
        return np.concatenate([run.x, np.full(size - run.x.size, self.limit)])

    def residual(self, p: FloatArray) -> FloatArray:
        return np.asarray(p[2] + self.decay_of(p) - self.record.y)


def _start_values(
    analysis: DecayAnalysis, names: tuple[str, ...]
) -> tuple[dict[str, float], list[str]]:
    """Coefficients from the cycles of ``analysis`` by equivalent linearisation (module doc)."""
    damping = tuple(n for n in names if n.startswith("d"))
    restoring = tuple(n for n in names if n.startswith("c"))
    notes: list[str] = []
    a = analysis.cycle_amplitudes
    zeta = analysis.damping_ratios
    omega = 2.0 * math.pi / analysis.natural_periods
    weights = a  # a cycle's error is the noise over its amplitude
    start: dict[str, float] = {}

    columns = {"c1": np.ones_like(a), "c3": 0.75 * a**2, "c5": 0.625 * a**4}
    values = (_lstsq([columns[n] for n in restoring], omega**2, weights)
              if restoring and a.size > len(restoring) else None)  # fmt: skip
    if not restoring:  # a fixed restoring
        values = np.zeros(0)
    elif values is None or values[0] <= 0:
        values = np.zeros(len(restoring))
        values[0] = analysis.natural_frequency**2
        notes.append("the period against amplitude gave no restoring start: c1 = ω_n², others 0")
    start.update(zip(restoring, values.tolist()))

    columns = {
        "d1": np.ones_like(a),
        "d2": 8.0 / (3.0 * math.pi) * omega * a,
        "d3": 0.75 * (omega * a) ** 2,
    }
    target = 2.0 * zeta * omega
    values = (_lstsq([columns[n] for n in damping], target, weights)
              if a.size > len(damping) else None)  # fmt: skip
    # The start must dissipate at every amplitude of the record, or it is nonsense.
    if values is None or np.any(sum(v * columns[n] for n, v in zip(damping, values)) <= 0):
        first = damping[0]
        values = np.zeros(len(damping))
        values[0] = float(np.average(target / columns[first], weights=weights**2))
        notes.append(f"the decrement against amplitude gave no damping start: {first} alone")
    start.update(zip(damping, values.tolist()))
    return start, notes


def _lstsq(columns: list[FloatArray], target: FloatArray, weights: FloatArray) -> FloatArray | None:
    matrix = np.column_stack(columns) * weights[:, None]
    raw, _, rank, _ = np.linalg.lstsq(matrix, target * weights, rcond=None)
    solution: FloatArray = np.asarray(raw, dtype=np.float64)
    return solution if rank == matrix.shape[1] and np.all(np.isfinite(solution)) else None


def _release_velocity(x: FloatArray, h: float, samples: int) -> float:
    """dx/dt at the first sample, from a quadratic least-squares fit over the next samples."""
    n = min(samples, x.size)
    u = np.arange(n, dtype=np.float64)
    return float(np.polynomial.Polynomial.fit(u, x[:n], 2, domain=[0, n - 1]).deriv()(0.0)) / h


# -- solving and checking ------------------------------------------------------------------------
def _solve(problem: _Problem, max_nfev: int) -> Any:
    """The least squares (scipy's trust-region reflective method) from the start."""
    from scipy.optimize import least_squares

    try:
        return least_squares(problem.residual, problem.p0, method="trf", x_scale="jac",
                             max_nfev=max_nfev)  # fmt: skip
    except InvalidArgumentError as err:
        raise ConvergenceError(
            f"identify: the least squares reached a model the core refuses ({err})"
        ) from err


def _check_solution(problem: _Problem, solution: Any, max_nfev: int) -> None:
    """A ConvergenceError when the least squares did not converge, lost the restoring moment
    or does not follow the record.
    """
    scale = problem.record.scale
    rms = scale * float(np.sqrt(np.mean(solution.fun**2)))
    if solution.status <= 0:
        raise ConvergenceError(
            f"identify: the least squares did not converge within max_nfev = {max_nfev} "
            f"simulations (rms {rms:.3g}, {solution.message})"
        )
    fitted = dict(zip(problem.space.names, solution.x[3:].tolist()))
    c1 = fitted.get("c1", 1.0)  # a fixed restoring is checked where it is built
    if c1 <= 0:
        raise ConvergenceError(
            f"identify: the fit went to c1 = {c1:.3g} <= 0, no restoring moment: the record "
            f"is not a decay of this model, or {_noise_text(problem)}"
        )
    _check_run(problem, solution.x)
    # The record's own amplitude, not the fitted x0: a fit that went astray can make x0 as
    # large as it likes (and the offset cancel it).
    amplitude = record_amplitude(problem.record.analysis)
    if rms > MAX_RELATIVE_RMS * amplitude:
        raise ConvergenceError(
            f"identify: the fitted decay does not follow the record (rms {rms:.3g} is "
            f"{100 * rms / amplitude:.3g} % of the record's amplitude {amplitude:.3g}): not a "
            "free decay of this model family, or a wrong release (pass t_start)"
        )
    physical = solution.x * problem.space.to_physical(scale)
    if not np.all(np.isfinite(physical)):
        raise ConvergenceError(
            f"identify: the fitted coefficients of a record of scale {scale:.3g} rad are beyond "
            "floating point"
        )


def _check_run(problem: _Problem, p: FloatArray) -> None:
    """A ConvergenceError when the decay of the fitted parameters ``p`` does not run to the
    end of the window: it left a GZ table, capsized past the divergence limit or overflowed.
    """
    run = problem.run_of(p)
    if run.status is Status.COMPLETED and run.x.size == problem.record.t.size:
        return
    window = (problem.record.t.size - 1) * problem.record.h
    scale = problem.record.scale
    fixed = problem.space.fixed
    # name the likely cause: what the fit could not change, or the record's noise
    if isinstance(fixed, GzRestoring):
        why = "the GZ table does not cover it, or does not fit it"
    elif fixed is not None:
        why = "the fixed restoring does not fit it"
    else:
        why = "the restoring terms fitted do not describe it"
    raise ConvergenceError(
        f"identify: the fitted decay does not complete: its simulation ended {run.status} at "
        f"t = {run.t_status:.4g} s of the {window:.4g} s window (x0 = {scale * p[0]:.4g}, "
        f"offset = {scale * p[2]:.4g}); the record is not a decay of this model ({why}), or "
        f"{_noise_text(problem)}"
    )


def _noise_text(problem: _Problem) -> str:
    """The clause that names the record's noise, for the errors of a fit that went astray (at
    20 % noise a free fit ran to x0 = 21 rad, or to c1 < 0): "too noisy to fit (its noise is
    N % of its amplitude)".
    """
    analysis = problem.record.analysis
    noise = analysis.noise / max(record_amplitude(analysis), 1e-300)
    return f"too noisy to fit (its noise is {100 * noise:.3g} % of its amplitude)"


def record_amplitude(analysis: DecayAnalysis) -> float:
    """The record's amplitude about its offset: the larger of the release and the first peak."""
    largest = float(np.max(analysis.amplitudes)) if analysis.amplitudes.size else 0.0
    return max(abs(analysis.x_release), largest)


#: A fit whose rms exceeds this fraction of the record's amplitude, and MISFIT_NOISE times the
#: noise the analysis found, misses the record visibly: its model lacks a term.
MISFIT_FRACTION = 0.02
MISFIT_NOISE = 5.0


def _misfit(rms: float, analysis: DecayAnalysis, correlation: float) -> str | None:
    """What to say of a fit that converged but misses the record by much more than its noise
    (a linear damping fitted to a quadratic decay: 3 % of the amplitude, 1e4 times the noise),
    or None.
    """
    amplitude = record_amplitude(analysis)
    if rms <= MISFIT_FRACTION * amplitude or rms <= MISFIT_NOISE * analysis.noise:
        return None
    return (
        f"the fitted decay misses the record by more than its noise: rms {rms:.3g} is "
        f"{100 * rms / amplitude:.3g} % of the record's amplitude and "
        f"{rms / max(analysis.noise, 1e-300):.3g} times the noise of the record "
        f"({analysis.noise:.3g}), the residuals correlated over {correlation:.2g} s: the model "
        "lacks a term (compare fits with other damping and restoring terms), or the record is "
        "not a free decay from t_start"
    )


# -- the result ----------------------------------------------------------------------------------
def _result(record: _Record, problem: _Problem, solution: Any) -> DecayFit:
    """The :class:`DecayFit` in the record's own units, with its HAC standard errors and a
    check of negative damping.
    """
    factors = problem.space.to_physical(record.scale)
    p = solution.x * factors
    names = problem.parameter_names
    model = problem.space.at_scale(1.0).model(p[3:].tolist())
    covariance = hac_covariance(np.asarray(solution.jac, dtype=np.float64), solution.fun)
    matrix = covariance.matrix * np.outer(factors, factors)
    errors = np.sqrt(np.maximum(np.diag(matrix), 0.0))
    notes = list(problem.notes)
    analysis = record.analysis
    amplitudes = analysis.cycle_amplitudes
    check = check_damping(model, (float(np.min(amplitudes)), float(np.max(amplitudes))))
    if check is not None:
        every = model.coefficients()
        values = {n: (every[n], float(errors[names.index(n)])) for n in check.negative}
        message = check.message(values)
        # A coefficient within its noise of zero (a pure quadratic damping fitted with d1 gives
        # d1 < 0 in half the records) is said in the notes, not warned of, unless the model
        # then gains energy within the record's own amplitudes.
        significant = any(v < -NEGATIVE_SIGNIFICANCE * e for v, e in values.values())
        if not significant:
            message += (f" (within {NEGATIVE_SIGNIFICANCE:g} standard errors of zero: "
                        "indistinguishable from no such term)")  # fmt: skip
        notes.append(message)
        if significant or check.gains_energy_in_record:
            warnings.warn(f"identify: {message}", NegativeDampingWarning, stacklevel=3)
    h = record.h
    residual = record.scale * solution.fun
    correlation = h * correlation_time(solution.fun, solution.fun.size // 4)
    misfit = _misfit(float(np.sqrt(np.mean(residual**2))), analysis, correlation)
    if misfit is not None:
        notes.append(misfit)
        warnings.warn(f"identify: {misfit}", ConvergenceWarning, stacklevel=3)
    return DecayFit(
        model=model,
        x0=float(p[0]),
        v0=float(p[1]),
        t_start=float(record.t[0]),
        offset=float(p[2]),
        rms=float(np.sqrt(np.mean(residual**2))),
        standard_errors=dict(zip(names, errors.tolist())),
        method=(
            "least squares (scipy trf, finite-difference Jacobian) on the decay simulated by "
            f"RK4 with dt = {h / problem.substeps:.6g} s; start from the energy method over "
            f"{analysis.n_cycles} cycles"
        ),
        resampled=record.resample_note is not None,
        sample_step=h,
        t=record.t,
        measured=record.x,
        fitted=np.asarray(record.x + residual),
        analysis=analysis,
        start=dict(zip(names, (problem.p0 * factors).tolist())),
        nfev=int(solution.nfev + solution.njev * len(p) if solution.njev else solution.nfev),
        fitted_names=problem.space.names,
        notes=tuple(notes),
        substeps=problem.substeps,
        covariance=matrix,
        residual_correlation_time=correlation,
        hac_bandwidth=covariance.bandwidth,
        damping_check=check,
    )
