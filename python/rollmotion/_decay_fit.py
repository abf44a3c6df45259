"""What :func:`rollmotion.identify` returns: :class:`DecayFit`, and the checks of a fitted
damping that can produce energy.

A damping moment ``D(v) = d1·v + d2·|v|·v + d3·v³`` dissipates at a velocity v when
``D(v)·v > 0``, that is ``d1 + d2·|v| + d3·v² > 0``; over a cycle of amplitude A its equivalent
linear damping ratio (energy method, Bass and Haddara) is

.. math::

    \\zeta_{eq}(A) = \\frac{d_1}{2\\omega} + \\frac{4}{3\\pi} d_2 A + \\frac{3}{8} d_3 \\omega A^2,
    \\qquad \\omega^2 = c_1 + \\tfrac{3}{4} c_3 A^2 + \\tfrac{5}{8} c_5 A^4 .

A negative coefficient is allowed (the least squares may trade it against the others), but where
ζ_eq(A) < 0 the model gains energy over a cycle: a decay started there grows.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._validation import float_array
from .decay import DecayAnalysis
from .models import Restoring, RollModel
from .simulate import Trajectory, simulate

__all__ = ["DampingCheck", "DecayFit", "check_damping"]

FloatArray = NDArray[np.float64]

#: Amplitudes (rad) over which a damping is checked when no vanishing angle bounds them.
UPRIGHT_LIMIT = 0.5 * math.pi


@dataclass(frozen=True, eq=False)
class DecayFit:
    """A fitted roll model and how well its decay reproduces the record.

    Attributes
    ----------
    model : RollModel
        The fitted model (unfitted coefficients are zero).
    x0, v0 : float
        The fitted state at the release, about the offset (rad, rad/s).
    t_start : float
        The release (s); the fit runs from here.
    offset : float
        The fitted mean angle (rad): the record is ``offset + x(t - t_start)``.
    rms : float
        Root mean square of the residual over the fit window (rad).
    standard_errors : dict
        One standard error per fitted parameter (the coefficients, ``x0``, ``v0``, ``offset``)
        that accounts for the residuals' autocorrelation: a heteroskedasticity- and
        autocorrelation-consistent (HAC) sandwich covariance, see ``covariance``.
    method : str
        What was done, in words.
    resampled : bool
        True when the record was not uniformly sampled and was interpolated onto a uniform grid.
    sample_step : float
        The uniform sampling step of the fit (s).
    t, measured, fitted : ndarray
        The fit window: times (s), the record, and the fitted decay (offset included), rad.
    analysis : DecayAnalysis
        The decay analysis the fit started from.
    start : dict
        The starting values of the parameters (the energy method).
    nfev : int
        Simulations made by the least squares (the Jacobian's included).
    fitted_names : tuple of str
        The flat names of the fitted coefficients, in order.
    notes : tuple of str
        Anything the caller should know (resampling, fallbacks of the start, a damping that can
        produce energy).
    substeps : int
        RK4 steps per sampling step (more than one only for records sampled coarsely).
    covariance : ndarray
        The covariance of ``parameter_names`` (``x0, v0, offset`` and the coefficients):
        Newey–West with a Bartlett kernel on the prewhitened scores (Andrews and Monahan 1992),
        its bandwidth from the residuals' autocorrelation (Andrews 1991); for white residuals
        it is the classical ``s²·(JᵀJ)⁻¹``.
    residual_correlation_time : float
        The correlation time of the residuals (s): the lag at which their autocorrelation
        falls to 1/e; 0 when they are white.
    hac_bandwidth : int
        The number of lags the HAC covariance spans.
    damping_check : DampingCheck or None
        Where a fitted damping can produce energy (only when a coefficient is negative).
    """

    model: RollModel
    x0: float
    v0: float
    t_start: float
    offset: float
    rms: float
    standard_errors: dict[str, float]
    method: str
    resampled: bool
    sample_step: float
    t: FloatArray
    measured: FloatArray
    fitted: FloatArray
    analysis: DecayAnalysis
    start: dict[str, float]
    nfev: int
    fitted_names: tuple[str, ...] = field(default=())
    notes: tuple[str, ...] = field(default=())
    substeps: int = 1
    covariance: FloatArray = field(default_factory=lambda: np.zeros((0, 0)))
    residual_correlation_time: float = 0.0
    hac_bandwidth: int = 0
    damping_check: DampingCheck | None = None

    @property
    def coefficients(self) -> dict[str, float]:
        """The fitted coefficients by flat name (d1, d2, d3, c1, c3, c5)."""
        d, r = self.model.damping, self.model.restoring
        every = {"d1": d.linear, "d2": d.quadratic, "d3": d.cubic, "s2": d.square}
        if isinstance(r, Restoring):  # a fixed GZ restoring has no flat coefficients
            every |= {"c1": r.c1, "c3": r.c3, "c5": r.c5}
        return {name: every[name] for name in self.fitted_names}

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The names of the rows and columns of ``covariance``."""
        return ("x0", "v0", "offset", *self.fitted_names)

    @property
    def residual(self) -> FloatArray:
        """``measured - fitted`` over the fit window (rad)."""
        return np.asarray(self.measured - self.fitted)

    @property
    def relative_rms(self) -> float:
        """Rms over the release amplitude ``|x0|``."""
        return self.rms / abs(self.x0) if self.x0 else math.inf

    def natural_frequency_at(self, amplitude: ArrayLike) -> FloatArray:
        """ω(A) = √(c1 + 3/4·c3·A² + 5/8·c5·A⁴), the equivalent linear frequency (rad/s).

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes A (rad).

        Returns
        -------
        ndarray
            ω(A) (rad/s).

        Raises
        ------
        InvalidArgumentError
            ``amplitude`` is not numeric.
        """
        return natural_frequency(self.model, amplitude)

    def damping_ratio_at(self, amplitude: ArrayLike) -> FloatArray:
        """The fitted model's equivalent linear damping ratio at amplitude A (rad):
        ``ζ(A) = d1/(2ω) + 4/(3π)·d2·A + 3/8·d3·ω·A²`` with ω = ω(A).

        Parameters
        ----------
        amplitude : array_like
            Roll amplitudes A (rad).

        Returns
        -------
        ndarray
            ζ(A) (-).

        Raises
        ------
        InvalidArgumentError
            ``amplitude`` is not numeric.
        """
        return equivalent_damping_ratio(self.model, amplitude)

    def simulate(self, t_end: float | None = None) -> Trajectory:
        """The fitted decay from the release (time 0 is ``t_start``; angles about the offset).

        Parameters
        ----------
        t_end : float, optional
            The duration (s); by default that of the fitted record.

        Returns
        -------
        Trajectory
            At the record's sampling step.

        Raises
        ------
        InvalidArgumentError
            A ``t_end`` that is not finite and >= 0.
        """
        duration = float(self.t[-1] - self.t[0]) if t_end is None else t_end
        return simulate(self.model, self.x0, self.v0, t_end=duration,
                        dt=self.sample_step / self.substeps, keep_every=self.substeps)  # fmt: skip

    def summary(self) -> str:
        """The coefficients with their standard errors, the periods, the rms and the notes
        (a negative damping coefficient among them).
        """
        lines = [f"fit of {len(self.t)} samples from t_start = {self.t_start:.4f} s "
                 f"({self.method})"]  # fmt: skip
        for name in self.parameter_names:
            value = self.coefficients.get(name, getattr(self, name, math.nan))
            error = self.standard_errors[name]
            relative = f" ({100 * error / abs(value):.2g} %)" if value else ""
            flag = "  <- negative damping" if name[0] == "d" and value < 0 else ""
            lines.append(f"  {name:>6} = {value: .6e} +- {error:.2e}{relative}{flag}")
        a = self.analysis
        lines.append(f"  damped period T_d = {a.damped_period:.5f} s, natural period "
                     f"T_n = {a.natural_period:.5f} s (from the peaks)")  # fmt: skip
        lines.append(f"  rms = {self.rms:.3e} ({100 * self.relative_rms:.3g} % of the release "
                     f"amplitude), {self.nfev} simulations")  # fmt: skip
        lines.append(f"  standard errors: HAC over {self.hac_bandwidth} lags (residuals "
                     f"correlated over {self.residual_correlation_time:.2g} s)")  # fmt: skip
        lines.extend(f"  note: {note}" for note in self.notes)
        return "\n".join(lines)

    def __repr__(self) -> str:
        coefficients = ", ".join(f"{k}={v:.6g}" for k, v in self.coefficients.items())
        return f"DecayFit({coefficients}, rms={self.rms:.3g}, t_start={self.t_start:g})"


def natural_frequency(model: RollModel, amplitude: ArrayLike) -> FloatArray:
    """ω(A) of the first harmonic, ω² = (4/(πA))·∫0^{π/2} R(A·cos θ)·cos θ dθ (rad/s); 0 where
    ω² is not positive. For a polynomial ω² = c1 + 3/4·c3·A² + 5/8·c5·A⁴ exactly; for a GZ
    table by Gauss–Legendre quadrature between the angles where A·cos θ meets the table's
    angles, exact to rounding (NaN beyond the table's last angle).
    """
    a = float_array("amplitude", amplitude, ndim=None, finite=False)
    r = model.restoring
    if isinstance(r, Restoring):
        big = np.abs(a) > _BIG_AMPLITUDE
        with np.errstate(over="ignore", invalid="ignore"):  # the big ones are replaced
            a2 = a**2
            omega = np.array(
                np.sqrt(np.maximum(r.c1 + a2 * (0.75 * r.c3 + 0.625 * r.c5 * a2), 0.0))
            )
        if big.any():
            omega[big] = _large_amplitude_frequency(r, np.abs(a[big]))
        return np.asarray(omega)
    # θ cut where A·cos θ crosses a table angle: a smooth integrand on each piece, so 8 Gauss
    # points a piece are exact to rounding (one grid too coarse for the kinks would give 3e-6)
    nodes, weights = np.polynomial.legendre.leggauss(8)
    flat = np.abs(a).ravel()
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.clip(np.asarray(r.angle)[None, :] / flat[:, None], 0.0, 1.0)
    edges = np.concatenate([np.arccos(np.nan_to_num(ratio, nan=1.0)),
                            np.zeros((flat.size, 1))], axis=1)  # fmt: skip
    high, low = edges[:, :-1, None], edges[:, 1:, None]
    theta = low + (high - low) * (nodes + 1.0) / 2
    moment = r.moment(flat[:, None, None] * np.cos(theta))
    integral = np.sum(moment * np.cos(theta) * (high - low) / 2 * weights, axis=(1, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        omega2 = np.where(flat != 0, 4.0 / (np.pi * flat) * integral, r.stiffness(0.0))
    omega2 = omega2.reshape(a.shape)
    return np.asarray(np.sqrt(np.maximum(omega2, 0.0)))


# beyond this amplitude ω(A) of a polynomial is taken as A·√(c1/A² + 3/4·c3 + 5/8·c5·A²), so
# that A² (which overflows beyond 1e154) does not make it inf·0
_BIG_AMPLITUDE = 1e100


def _large_amplitude_frequency(r: Restoring, b: FloatArray) -> FloatArray:
    """ω(A) = A·√(c1/A² + 3/4·c3 + 5/8·c5·A²) at amplitudes A = ``b`` > 1e100 (rad)."""
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        quintic = 0.625 * r.c5 * (b * b) if r.c5 else 0.0  # no 0·inf of c5 = 0
        root = np.sqrt(np.maximum(r.c1 / b / b + 0.75 * r.c3 + quintic, 0.0))
        return np.asarray(np.where(root > 0.0, b * root, 0.0))  # 0, not inf·0, at A = inf


def equivalent_damping_ratio(model: RollModel, amplitude: ArrayLike) -> FloatArray:
    """ζ_eq(A) of the module doc (A in rad)."""
    a = np.abs(float_array("amplitude", amplitude, ndim=None, finite=False))
    omega = natural_frequency(model, a)
    d = model.damping
    with np.errstate(divide="ignore"):
        linear = np.where(omega > 0, d.linear / (2.0 * np.where(omega > 0, omega, 1.0)),
                          np.where(np.isnan(omega), np.nan, np.inf))  # fmt: skip
    with np.errstate(over="ignore", invalid="ignore"):  # A beyond 1e154: inf, as at A = inf
        # no term of a zero coefficient (0·inf where A overflows it)
        quadratic = 4.0 / (3.0 * math.pi) * d.quadratic * a if d.quadratic else 0.0
        cubic = 0.375 * d.cubic * omega * a * a if d.cubic else 0.0
        return np.asarray(linear + quadratic + cubic)


# -- a damping that can produce energy -----------------------------------------------------------
class DampingCheck(NamedTuple):
    """Where a damping with a negative coefficient produces energy.

    Attributes
    ----------
    negative : tuple of str
        The negative coefficients, by flat name.
    amplitude_ranges : tuple of (float, float)
        The amplitude intervals (rad) within ``(0, checked_up_to]`` where ζ_eq(A) < 0.
    velocity_ranges : tuple of (float, float)
        The |velocity| intervals (rad/s) where ``d1 + d2·|v| + d3·v² < 0`` (the moment pushes
        with the motion).
    checked_up_to : float
        The largest amplitude checked (rad): the smallest of π/2, a GZ table's last angle and
        the angle of vanishing stability (of a softening polynomial, or of a GZ table where it
        is > 0; a table with none, GZ <= 0 at its first angle, is checked to its end).
    record_range : (float, float)
        The record's cycle amplitudes (rad), smallest and largest.
    """

    negative: tuple[str, ...]
    amplitude_ranges: tuple[tuple[float, float], ...]
    velocity_ranges: tuple[tuple[float, float], ...]
    checked_up_to: float
    record_range: tuple[float, float]

    @property
    def gains_energy_in_record(self) -> bool:
        """Whether ζ_eq(A) < 0 somewhere within the record's cycle amplitudes."""
        lo, hi = self.record_range
        return any(a < hi and b > lo for a, b in self.amplitude_ranges)

    def message(self, values: dict[str, tuple[float, float]] | None = None) -> str:
        """One sentence for a person: what is negative (with ``values``: name -> (value,
        standard error)) and where the model gains energy.
        """
        values = values or {}
        d = ", ".join(
            f"{n} = {values[n][0]:.4g} +- {values[n][1]:.2g}" if n in values else n
            for n in self.negative
        )
        lo, hi = self.record_range
        if self.amplitude_ranges:
            where = "; ".join(f"{_angle(a)} to {_angle(b)}" for a, b in self.amplitude_ranges)
            inside = self.gains_energy_in_record
            scope = ("within the record's amplitudes" if inside
                     else "outside the record's amplitudes")  # fmt: skip
            effect = (f"the equivalent linear damping is negative for amplitudes {where} "
                      f"({scope}, {_angle(lo)} to {_angle(hi)}): there the model gains "
                      "energy over a cycle and a decay grows")  # fmt: skip
        else:
            effect = (f"the equivalent linear damping stays positive at every amplitude up to "
                      f"{_angle(self.checked_up_to)}")  # fmt: skip
            if self.velocity_ranges:
                speeds = "; ".join(f"{a:.3g} to {b:.3g} rad/s" for a, b in self.velocity_ranges)
                effect += f", but the moment pushes with the motion at speeds {speeds}"
        return (
            f"negative damping coefficient {d}: {effect}; a negative coefficient stands in for "
            "a term the fit lacks or trades against correlated ones: compare fits with other "
            "damping terms"
        )


def _angle(a: float) -> str:
    return f"{a:.3g} rad ({math.degrees(a):.3g} deg)"


def check_damping(model: RollModel, record_range: tuple[float, float]) -> DampingCheck | None:
    """The :class:`DampingCheck` of a model whose damping has a negative coefficient (d1, d2,
    d3), or None when none is negative.
    """
    d = model.damping
    negative = tuple(n for n, v in (("d1", d.linear), ("d2", d.quadratic), ("d3", d.cubic))
                     if v < 0)  # fmt: skip
    if not negative:
        return None
    r = model.restoring
    limit = min(UPRIGHT_LIMIT, r.max_angle)
    if isinstance(r, Restoring):
        if r.c3 < 0 and r.c5 == 0 and r.c1 > 0:
            limit = min(limit, math.sqrt(-r.c1 / r.c3))  # vanishing stability
    elif (vanishing := r.angle_of_vanishing_stability) is not None and vanishing > 0:
        limit = min(limit, vanishing)  # a fixed GZ restoring (0: no range; check the table's)
    amplitudes = np.linspace(0.0, limit, 4001)[1:]
    zeta = equivalent_damping_ratio(model, amplitudes)
    top = max(float(np.max(np.abs(natural_frequency(model, amplitudes)) * amplitudes)), 1e-12)
    speeds = np.linspace(0.0, top, 4001)[1:]
    per_speed = d.linear + d.quadratic * speeds + d.cubic * speeds**2
    return DampingCheck(negative, _negative_ranges(amplitudes, zeta),
                        _negative_ranges(speeds, per_speed), limit, record_range)  # fmt: skip


def _negative_ranges(grid: FloatArray, values: FloatArray) -> tuple[tuple[float, float], ...]:
    """The intervals of ``grid`` where ``values < 0``, ends interpolated linearly."""
    negative = values < 0
    if not negative.any():
        return ()
    edges = np.flatnonzero(np.diff(negative.astype(np.int8))) + 1
    bounds = [0, *edges.tolist(), grid.size]
    ranges = []
    for a, b in itertools.pairwise(bounds):
        if not negative[a]:
            continue
        lo = 0.0 if a == 0 else _crossing(grid, values, a - 1)
        hi = grid[b - 1] if b == grid.size else _crossing(grid, values, b - 1)
        ranges.append((float(lo), float(hi)))
    return tuple(ranges)


def _crossing(grid: FloatArray, values: FloatArray, i: int) -> float:
    """Where ``values`` crosses zero between samples i and i + 1."""
    v0, v1 = float(values[i]), float(values[i + 1])
    return float(grid[i] + (grid[i + 1] - grid[i]) * v0 / (v0 - v1))
