"""The nonlinear parametric-roll map: the steady roll amplitude over (frequency ratio, amplitude).

.. math::

    x'' + D(x') + R_0(x) + a \\cos(\\omega_e t + \\varphi_e) R_1(x) = F(t),
    \\qquad \\omega_e = r\\,\\omega_0

A :func:`rollmotion.sweep` over the whole grid (and every initial disturbance) per leg of the
run, with the parametric amplitude a and frequency ωe per trajectory: each leg of each cell is
bit for bit :func:`rollmotion.simulate` of the model with those values (and the phases advanced
to the leg's start). The measured part is run in two halves, whose max |x| are compared, and
near the threshold their rate of change is compared with the rate at which the roll relaxes:
the Floquet exponent of upright where it is unstable (Landau's amplitude equation), the
roll's own where it is stable: the self-check of the steady amplitude.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import finite_float, float_array, real_number
from ..errors import ConvergenceWarning, InvalidArgumentError
from ..models import Harmonic, Harmonics, Parametric, RollModel
from ._chart import MAX_CELLS, MAX_RATIO, Linearisation, _csv_text, _grid, upright_exponents

if TYPE_CHECKING:
    import pandas
    from matplotlib.figure import Figure

    from ._chart import StabilityChart

__all__ = ["ParametricRollMap", "parametric_roll"]

FloatArray = NDArray[np.float64]
_CAPSIZED, _NON_FINITE, _OUT_OF_RANGE = 1, 2, 3


@dataclass(frozen=True, eq=False)
class ParametricRollMap:
    """The outcome of :func:`parametric_roll`.

    Arrays are of shape (len(x0), len(amplitude), len(frequency_ratio)), or (len(amplitude),
    len(frequency_ratio)) when ``x0`` was a scalar.

    Attributes
    ----------
    frequency_ratio : ndarray (nr,)
        r = ωe/ω0 (-).
    amplitude : ndarray (na,)
        The parametric amplitude a (-): h of the Mathieu form, or the scale of R1.
    x0, v0 : ndarray (nd,)
        The initial disturbances: roll angle (rad) and velocity (rad/s).
    steady_amplitude : ndarray
        max |x| (rad) over ``settle <= t <= t_end``; NaN where the run capsized, overflowed or
        left a GZ table.
    status : ndarray of uint8
        0 completed, 1 capsized, 2 not finite, 3 out of a GZ table's range (as
        the ``status`` of :class:`rollmotion.SweepResult`), in any leg of the run.
    steady : ndarray of bool
        The self-check of ``steady_amplitude``: True where the run completed, max |x| over
        the second half of ``settle <= t <= t_end`` differs from max |x| over the first half by
        at most ``steady_rtol`` of the largest of the two and of the disturbance
        √(x0² + (v0/ω0)²) (so a motion that dies out counts as settled once its change is
        that small), and, near the threshold, the rate σ = ln(second/first)/(the second half
        h) at which max |x| still changes puts it within ``steady_rtol`` of the steady
        amplitude A*: |σ|/κ <= ``steady_rtol``, times κh/(1 - e^(-κh)) where it decays (a
        decay's max |x| is at the start of the first half, farther off), κ the rate at which
        the distance relaxes. Where upright is unstable (Floquet exponent λ > 0 of the
        linearised cell, as :func:`rollmotion.stability_chart`) κ = λ: Landau's amplitude
        equation d ln A/dt = λ - β·A^n, steady at A*^n = λ/β, puts max |x| at
        A = A*·(1 - σ/λ)^(1/n), within |σ/λ| of A* for any saturation n >= 1 (n = 1 for
        quadratic damping, where the bound is reached, n = 2 for a cubic restoring); a roll
        that grows slowly, just above the threshold, grows at about λ and is not steady however
        small its change over the window. Where upright is stable (λ < 0) and max |x| is above
        ``steady_rtol`` of the disturbance, κ = -μ, μ the roll's own Floquet exponent (the
        slowest multiplier of the run's period map, at its final state and at the periodic roll
        one Newton step of shooting puts next to it, the slower of the two; μ = λ near upright;
        with a wave moment, |σ/λ| <= ``steady_rtol``): |σ/μ| is the Newton step towards the
        roll the run settles on, the distance itself where it relaxes towards a periodic roll
        of its own (whose rate has nothing to do with λ), 1 for a roll decaying at λ, just
        below the threshold, and at least 1/(n + 1) for one decaying at λ - β·A^n. False
        where it changed more (still growing or decaying: the amplitude is a transient), where
        μ >= 0, where each half is shorter than the cell's period (the natural period, two
        encounter periods and the wave periods), or where the run stopped.
    amplitude_change : ndarray
        max |x| over the second half minus max |x| over the first half (rad): > 0 still
        growing (``steady_amplitude`` too small), < 0 still decaying; NaN where the run stopped.
    x_end, v_end : ndarray
        The final states (rad, rad/s).
    natural_frequency : float
        ω0 = √R0'(0) (rad/s).
    settle, t_end, dt : float
        The run (s): the amplitude is measured from ``settle`` on.
    steady_rtol : float
        The tolerance of ``steady`` (-).
    model : RollModel
        The model swept (its parametric amplitude and frequency replaced per cell).
    """

    frequency_ratio: FloatArray
    amplitude: FloatArray
    x0: FloatArray
    v0: FloatArray
    steady_amplitude: FloatArray = field(repr=False)
    status: NDArray[np.uint8] = field(repr=False)
    steady: NDArray[np.bool_] = field(repr=False)
    amplitude_change: FloatArray = field(repr=False)
    x_end: FloatArray = field(repr=False)
    v_end: FloatArray = field(repr=False)
    natural_frequency: float
    settle: float
    t_end: float
    dt: float
    steady_rtol: float
    model: RollModel = field(repr=False)
    scalar_x0: bool = field(default=True, repr=False)

    @property
    def capsized(self) -> NDArray[np.bool_]:
        """Cells whose run capsized (|x| passed ``capsize_angle``)."""
        return np.asarray(self.status == _CAPSIZED)

    @property
    def non_finite(self) -> NDArray[np.bool_]:
        """Cells whose run overflowed (a softening polynomial past its vanishing angle without
        ``capsize_angle``): no amplitude.
        """
        return np.asarray(self.status == _NON_FINITE)

    @property
    def out_of_range(self) -> NDArray[np.bool_]:
        """Cells whose run left the GZ table's angles short of any ``capsize_angle``: no
        amplitude, not counted as capsized.
        """
        return np.asarray(self.status == _OUT_OF_RANGE)

    @property
    def steady_amplitude_deg(self) -> FloatArray:
        """``steady_amplitude`` (rad) in degrees."""
        return np.asarray(np.degrees(self.steady_amplitude))

    def chart(self, **kwargs: Any) -> StabilityChart:
        """The linear chart of the same model and grid (:func:`rollmotion.stability_chart`).

        Parameters
        ----------
        **kwargs
            Passed on (``steps_per_period``).

        Returns
        -------
        StabilityChart
        """
        from ._chart import stability_chart

        return stability_chart(self.model, self.frequency_ratio, self.amplitude, **kwargs)

    def columns(self) -> dict[str, NDArray[Any]]:
        """One row per cell and disturbance: x0, v0, frequency_ratio, amplitude,
        steady_amplitude (rad), steady, amplitude_change (rad), capsized, status.
        """
        shape = (self.x0.size, self.amplitude.size, self.frequency_ratio.size)
        d, a, r = np.meshgrid(np.arange(self.x0.size), self.amplitude, self.frequency_ratio,
                              indexing="ij")  # fmt: skip
        return {"x0": self.x0[d].ravel(), "v0": self.v0[d].ravel(),
                "frequency_ratio": r.ravel(), "amplitude": a.ravel(),
                "steady_amplitude": self.steady_amplitude.reshape(shape).ravel(),
                "steady": self.steady.reshape(shape).ravel(),
                "amplitude_change": self.amplitude_change.reshape(shape).ravel(),
                "capsized": self.capsized.reshape(shape).ravel(),
                "status": self.status.reshape(shape).ravel().astype(np.int64)}  # fmt: skip

    def to_pandas(self) -> pandas.DataFrame:
        """:meth:`columns` as a DataFrame (needs pandas)."""
        from .._optional import require

        return require("pandas", "pandas").DataFrame(self.columns())

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes :meth:`columns` as CSV to ``path``, atomically.

        Parameters
        ----------
        path : path-like
            The file to write.

        Raises
        ------
        OSError
            ``path`` cannot be written.
        """
        from .._files import atomic_write_text
        from .._validation import path_like

        atomic_write_text(path_like("path", path), _csv_text(self.columns()))

    def plot(self, path: str | os.PathLike[str] | None = None, *, chart: bool = True,
             units: str = "deg") -> Figure:  # fmt: skip
        """Heat maps of the steady amplitude, one panel per disturbance, with the linear tongue's
        boundary over them (see :func:`rollmotion.plotting.parametric_roll`).

        Parameters
        ----------
        path : path-like, optional
            Also write the figure there.
        chart : bool
            Draw the boundary of the linear chart's unstable set.
        units : {"deg", "rad"}
            The unit of the roll amplitude.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plotting.parametric import parametric_roll as draw

        return draw(self, path, chart=chart, units=units)

    def __repr__(self) -> str:
        # the runs that stopped otherwise than by capsizing: "0 capsized" alone hid them
        stopped = [f", {n} {what}" for n, what in ((int(self.non_finite.sum()), "non-finite"),
                   (int(self.out_of_range.sum()), "left the GZ table")) if n]  # fmt: skip
        return (f"ParametricRollMap({self.x0.size} disturbances x {self.amplitude.size} "
                f"amplitudes x {self.frequency_ratio.size} ratios, "
                f"{int(self.capsized.sum())} capsized{''.join(stopped)}, "
                f"{int((~self.steady & (self.status == 0)).sum())} not settled)")  # fmt: skip


def _with_parametric(model: RollModel) -> RollModel:
    """The model with a parametric term whose amplitude and frequency the lanes replace."""
    if model.parametric is not None:
        return model
    return dataclasses.replace(model, parametric=Parametric(0.0, 0.0))


def _shifted(model: RollModel, settle: float) -> RollModel:
    """The model seen from t = settle: the phases of its wave moment advanced by W·settle."""
    f = model.forcing
    if f is None or settle == 0.0:
        return model
    if isinstance(f, Harmonic):
        forcing: Harmonic | Harmonics = Harmonic(
            f.amplitude, f.frequency, math.fmod(f.phase + f.frequency * settle, 2 * math.pi)
        )
    else:
        phase = np.fmod(np.asarray(f.phase) + np.asarray(f.frequency) * settle, 2 * math.pi)
        forcing = Harmonics(f.amplitude, f.frequency, tuple(phase.tolist()))
    return dataclasses.replace(model, forcing=forcing)


def _settle_time(settle: float | None, t_end: float, dt: float) -> float:
    """``settle`` (s) rounded to a multiple of ``dt``, checked after the rounding:
    0 <= it < t_end.
    """
    if settle is None:
        return 0.0
    given = real_number("settle", settle)
    if not (0.0 <= given < t_end):
        raise InvalidArgumentError(f"settle = {given!r}: must be >= 0 and < t_end ({t_end!r})")
    rounded = round(given / dt) * dt
    if not rounded < t_end:
        raise InvalidArgumentError(
            f"settle = {given!r}: rounded to a multiple of dt = {dt!r} it is {rounded!r}, not "
            f"< t_end ({t_end!r}) (give a smaller settle or dt)"
        )
    return rounded


def _legs(settle: float, t_end: float, dt: float) -> list[tuple[float, float]]:
    """The legs (start, duration) of the run (s): 0 to ``settle``, then the measured part in two
    halves of whole steps (the second takes the rest), or in one leg if it lasts one step or
    less.
    """
    legs = [(0.0, settle)] if settle > 0 else []
    half = round((t_end - settle) / dt / 2)
    if half < 1:
        return [*legs, (settle, t_end - settle)]
    middle = settle + half * dt
    return [*legs, (settle, half * dt), (middle, t_end - middle)]


def _run_legs(base: RollModel, x0: FloatArray, v0: FloatArray, lanes: dict[str, FloatArray],
              legs: list[tuple[float, float]], common: dict[str, Any],
              ) -> tuple[NDArray[np.uint8], FloatArray, FloatArray, list[FloatArray]]:  # fmt: skip
    """One sweep per leg, each from the states the last one reached, with the phases of the
    parametric term and of the wave moment advanced to the leg's start: the status (the first
    stop), the final states (of the leg that stopped) and max |x| of every leg.
    """
    from .._sweep import sweep

    pe = base.parametric.phase if base.parametric is not None else 0.0
    status = np.zeros(x0.size, dtype=np.uint8)
    x_end, v_end, peaks = x0, v0, []
    for start, duration in legs:
        params = dict(lanes)
        if start > 0:
            params["parametric_phase"] = np.fmod(pe + lanes["parametric_frequency"] * start,
                                                 2 * math.pi)  # fmt: skip
        leg = sweep(_shifted(base, start), x_end, v_end, t_end=duration, params=params,
                    **common)  # fmt: skip
        running = status == 0
        status = np.where(running, leg.status, status).astype(np.uint8)
        x_end = np.where(running, leg.x_end, x_end)
        v_end = np.where(running, leg.v_end, v_end)
        peaks.append(leg.max_abs_x)
    return status, x_end, v_end, peaks


def _periods(model: RollModel, natural_frequency: float, we: FloatArray,
             amplitude: FloatArray) -> FloatArray:  # fmt: skip
    """Per lane, the longest period a window of max |x| must span (s): the natural period, two
    encounter periods (a parametric roll's own period) where a > 0, and the wave periods.
    """
    need = np.where(amplitude > 0, 4 * math.pi / we, 0.0)
    need = np.maximum(need, 2 * math.pi / natural_frequency)
    if model.forcing is not None:
        w = np.atleast_1d(np.asarray(model.forcing.frequency, dtype=np.float64))
        if np.any(w > 0):
            need = np.maximum(need, 2 * math.pi / float(np.min(w[w > 0])))
    return np.asarray(need)


@dataclass(frozen=True)
class _Check:
    """The steadiness check of the measured part of the runs (see ``ParametricRollMap.steady``)."""

    first: FloatArray  # max |x| over the first half (rad)
    second: FloatArray  # over the second half (rad)
    disturbance: FloatArray  # √(x0² + (v0/ω0)²) (rad)
    need: FloatArray  # the period each half must span (s)
    window: float  # the shorter half (s), 0 without halves
    times: tuple[float, float, float]  # settle, the middle, t_end (s)
    rtol: float

    def settled(self, completed: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """Completed, long enough, and changed by at most rtol between the halves."""
        scale = np.maximum(np.maximum(self.first, self.second), self.disturbance)
        small = np.abs(self.second - self.first) <= self.rtol * scale
        return np.asarray(completed & (self.window >= self.need) & small)

    @property
    def growth(self) -> FloatArray:
        """σ = ln(second/first)/(the second half) (1/s): max|x|'s rate of growth (< 0: decay)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.asarray(np.log(self.second / self.first) / (self.times[2] - self.times[1]))

    def landau(self, exponent: FloatArray, own: FloatArray) -> FloatArray:
        """A bound on the distance |A/A* - 1| of max|x| from the steady amplitude A*, from the
        rate σ at which max|x| changes and the rate κ at which the distance relaxes:
        |σ|/κ, times κh/(1 - e^(-κh)) where max|x| decays (σ < 0: its max|x| is at the start
        of the first half, h the second half; of a growth, at the end of the second half:
        nearer). Near A* the distance relaxes as e^(-κt), σ is the mean rate from the start of
        one half to the start of the other, and A/A* - 1 = σ·h/(e^(-κh) - 1) at the start of
        a decay.

        Where upright is unstable (λ > 0), κ = λ, by Landau's amplitude equation
        d ln A/dt = λ - β·A^n (the normal form of the instability, A*^n = λ/β), whatever
        saturates the growth (n >= 1): A/A* = (1 - σ/λ)^(1/n) at the rate σ, and
        |(1 - s)^(1/n) - 1| <= |s| for n >= 1, with equality at n = 1 (quadratic damping
        d2·|v|·v, or a GZ table's x·|x| term; n = 2 for a cubic restoring or damping); the
        distance relaxes at nλ >= λ. Where upright is stable (λ < 0) the roll relaxes at its
        own Floquet exponent μ < 0 (``own``, see :func:`_roll_exponents`), κ = -μ: the
        Newton step σ/μ towards the roll's fixed point, = 1 for a decay towards upright at
        λ (μ = λ near upright), and at least 1/(n + 1) for a decay at λ - β·A^n (|μ| at
        most (n + 1)·β·A^n - λ). Where μ was not computed (NaN: with a wave moment, or
        where the Newton step was no guide) |σ/λ| alone, with no window factor: max|x| is
        not known to relax at -λ (a forced roll beats with the transient, so that max|x|
        over a half need not be at its start). Not steady (inf) where μ >= 0 (the roll is not
        near an attracting one); 0 where λ is NaN (not tested).
        """
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            rate = np.where(exponent > 0, exponent, np.where(np.isnan(own), -exponent, -own))
            lag = rate * (self.times[2] - self.times[1])
            relaxes = (exponent > 0) | ~np.isnan(own)
            window = np.where(relaxes & (self.growth < 0), lag / -np.expm1(-lag), 1.0)
            distance = np.where(rate > 0, np.abs(self.growth) / rate * window, np.inf)
        return np.asarray(np.where(np.isnan(exponent) | (exponent == 0), 0.0, distance))

    def _named(self, runs: NDArray[np.intp], cells: tuple[FloatArray, ...], order: FloatArray,
               extra: tuple[FloatArray, FloatArray] | None = None) -> str:  # fmt: skip
        """Five of the runs, the largest ``order`` first: r, a, x0 and both maxima (and, with
        ``extra`` = (λ, μ), σ, λ and σ/λ, or where μ is known σ, λ, μ and σ/μ).
        """
        worst = runs[np.argsort(-order[runs], kind="stable")]
        shown = []
        for k in worst[:5]:
            text = (f"r = {cells[0][k]:.4g}, a = {cells[1][k]:.4g}, x0 = {cells[2][k]:.4g} rad: "
                    f"{self.first[k]:.4g} -> {self.second[k]:.4g} rad")  # fmt: skip
            if extra is not None:
                lam, own = extra[0][k], extra[1][k]
                text += f", σ = {self.growth[k]:.3g} 1/s, λ = {lam:.3g} 1/s "
                if math.isnan(own):
                    text += f"(σ/λ = {self.growth[k] / lam:.3g})"
                elif math.isinf(own):
                    text += (
                        "and no roll near (Newton's steps of shooting from the final "
                        "state do not shrink)"
                    )
                else:
                    text += (
                        f"and the roll's own μ = {own:.3g} 1/s (σ/μ = {self.growth[k] / own:.3g})"
                    )
            shown.append(text)
        return "; ".join(shown) + (f"; and {worst.size - 5} more" if worst.size > 5 else "")

    def _relative_change(self) -> FloatArray:
        larger = np.maximum(self.first, self.second)
        change = np.abs(self.second - self.first)
        # a run at rest (x0 = v0 = 0) beside the named ones: 0/0, ranked last
        return np.divide(change, larger, out=np.zeros_like(change), where=larger > 0)

    def warn(self, completed: NDArray[np.bool_], settled: NDArray[np.bool_],
             steady: NDArray[np.bool_], exponent: FloatArray, own: FloatArray,
             cells: tuple[FloatArray, FloatArray, FloatArray]) -> None:  # fmt: skip
        """One ConvergenceWarning naming the completed runs that did not pass: those still
        growing (their amplitude too small) first, then those still decaying (too large), then
        those that passed the halves but not Landau's test (λ the upright's exponent, ``own``
        the roll's, see :meth:`landau`).
        """
        short = completed & (self.window < self.need)
        changed = completed & ~settled & ~short
        slow = settled & ~steady
        settle, middle, t_end = self.times
        total = int(completed.sum())
        parts = []
        if changed.any():
            growing = np.flatnonzero(changed & (self.second > self.first))
            decaying = np.flatnonzero(changed & (self.second <= self.first))
            order = self._relative_change()
            kinds = [f"{runs.size} still {kind}: {self._named(runs, cells, order)}"
                     for runs, kind in ((growing, "growing (steady_amplitude too small)"),
                                        (decaying, "decaying (steady_amplitude too large)"))
                     if runs.size]  # fmt: skip
            parts.append(
                f"{int(changed.sum())} of {total} runs did not settle (max|x| over t = "
                f"{settle:g}..{middle:g} s and {middle:g}..{t_end:g} s differ by more than "
                f"steady_rtol = {self.rtol:g} of the larger, or of the disturbance): "
                + "; ".join(kinds)
                + " (raise t_end and settle)"
            )
        if slow.any():
            runs = np.flatnonzero(slow)
            order = self.landau(exponent, own)
            parts.append(
                f"{runs.size} of {total} runs changed by less than steady_rtol between the "
                "halves, but near the threshold (upright unstable, Floquet exponent λ > 0, or "
                "stable, λ < 0, with a roll above steady_rtol of the disturbance) max|x| "
                f"still changes at a rate σ = ln(max|x| over {middle:g}..{t_end:g} s / over "
                f"{settle:g}..{middle:g} s)/{t_end - middle:.4g} s that puts it more than "
                "steady_rtol from the steady amplitude A*: where upright is unstable by "
                "Landau's amplitude equation d ln A/dt = λ - β·A^n (|A/A* - 1| <= |σ/λ| for "
                "n >= 1, = for quadratic damping), where it is stable by the roll's own "
                "Floquet exponent μ (|A/A* - 1| = σ/μ, a Newton step; λ where μ is not "
                "computed); a decay towards A* κh/(1 - e^(-κh)) times that, κ = λ or -μ, h "
                "the half): "
                + self._named(runs, cells, order, (exponent, own))
                + " (raise t_end and settle: near the threshold a roll settles or decays at a "
                "rate of the order of |λ|, or of its own |μ|)"
            )
        if short.any():
            halves = (f"each half of t = {settle:g}..{t_end:g} s lasts {self.window:.4g} s"
                      if self.window > 0 else
                      f"t = {settle:g}..{t_end:g} s is too short to halve")  # fmt: skip
            parts.append(
                f"{int(short.sum())} of {total} runs were not checked: {halves}, less than "
                f"their period (up to {float(np.max(self.need[short])):.4g} s: the natural "
                "period, two encounter periods, the wave period) (give a longer t_end - settle)"
            )
        if parts:
            message = "; also ".join(parts)
            warnings.warn(f"parametric_roll: {message} (see ParametricRollMap.steady)",
                          ConvergenceWarning, stacklevel=3)  # fmt: skip


def _warn_out_of_range(model: RollModel, status: NDArray[np.uint8],
                       cells: tuple[FloatArray, FloatArray, FloatArray]) -> None:  # fmt: skip
    """A RangeWarning naming the runs that left the GZ table (as :func:`rollmotion.response_sweep`
    gives): no amplitude (NaN), and not counted as capsized.
    """
    from ..errors import RangeWarning

    beyond = np.flatnonzero(status == _OUT_OF_RANGE)
    if beyond.size == 0:
        return
    table = float(model.max_angle)
    listed = "; ".join(f"r = {cells[0][k]:.4g}, a = {cells[1][k]:.4g}, x0 = {cells[2][k]:.4g} rad"
                       for k in beyond[:5])  # fmt: skip
    more = f"; and {beyond.size - 5} more" if beyond.size > 5 else ""
    warnings.warn(
        f"parametric_roll: {beyond.size} of {status.size} runs left the GZ table's range at "
        f"{table:.4g} rad ({math.degrees(table):.4g} deg), short of any capsize_angle ({listed}"
        f"{more}): no amplitude (NaN), not counted as capsized (see ParametricRollMap."
        "out_of_range); give a capsize_angle within the table, or extend it",
        RangeWarning,
        stacklevel=3,
    )


def _upright_exponents(lin: Linearisation, check: _Check, settled: NDArray[np.bool_],
                       ratio: FloatArray, amplitude: FloatArray,
                       dt: float) -> FloatArray:  # fmt: skip
    """λ (1/s) of each run that passed the halves from a motion, where upright is unstable, or
    stable with a roll above steady_rtol of the disturbance (a slow decay just below the
    threshold passes the halves as well as a slow growth above it; a run decayed to within
    steady_rtol of upright is steady at rest); NaN elsewhere (runs laid out disturbance-major
    over the amplitude-major cells).
    """
    exponent = np.full(settled.size, np.nan)
    rolling = np.maximum(check.first, check.second) > check.rtol * check.disturbance
    runs = np.flatnonzero(settled & (check.first > 0))
    if runs.size == 0:
        return exponent
    cells, which = np.unique(runs % (amplitude.size * ratio.size), return_inverse=True)
    rows, columns = np.divmod(cells, ratio.size)
    lam, unstable = upright_exponents(lin, ratio[columns], amplitude[rows], dt)
    lam, unstable = lam[which.ravel()], unstable[which.ravel()]
    exponent[runs] = np.where(unstable | (rolling[runs] & (lam < 0)), lam, np.nan)
    return exponent


#: A Newton step (a share of max|x|) below which it is the rounding of the period map (RK4
#: over P to about 1e-13 of max|x|) times (I - M)^-1 (up to about 1e4 for a slow roll), not a
#: distance from a roll.
_STEP_FLOOR = 1e-8


def _period_map(base: RollModel, x: FloatArray, v: FloatArray, dx: FloatArray,
                params: dict[str, FloatArray], period: float, natural_frequency: float,
                common: dict[str, Any]
                ) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:  # fmt: skip
    """φ_P - y and M = ∂φ_P/∂y by central differences (δx = ``dx``, δv = ω0·δx): one sweep of 5
    trajectories per state y = (x, v) over ``period`` (s). Returns (M as (2, 2, n), φ_P - y as
    (2, n), whether all 5 completed).
    """
    from .._sweep import sweep

    n, dv = x.size, natural_frequency * dx
    run = sweep(base, np.concatenate([x + dx, x - dx, x, x, x]),
                np.concatenate([v, v, v + dv, v - dv, v]), t_end=period,
                params={name: np.tile(value, 5) for name, value in params.items()},
                dt=common["dt"], threads=common["threads"], progress=False)  # fmt: skip
    xs, vs = run.x_end.reshape(5, n), run.v_end.reshape(5, n)
    m = np.array([[(xs[0] - xs[1]) / (2 * dx), (xs[2] - xs[3]) / (2 * dv)],
                  [(vs[0] - vs[1]) / (2 * dx), (vs[2] - vs[3]) / (2 * dv)]])  # fmt: skip
    ok = np.all(run.status.reshape(5, n) == 0, axis=0) & np.all(np.isfinite(m), axis=(0, 1))
    return m, np.array([xs[4] - x, vs[4] - v]), ok


def _newton_step(m: FloatArray, gap: FloatArray) -> FloatArray:
    """Newton's step (I - M)^-1 (φ_P(y) - y) of shooting towards φ_P(y) = y, (2, n)."""
    a, b, c, d = 1 - m[0, 0], -m[0, 1], -m[1, 0], 1 - m[1, 1]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        det = a * d - b * c
        return np.asarray(np.array([d * gap[0] - b * gap[1], a * gap[1] - c * gap[0]]) / det)


def _largest_exponent(m: FloatArray, period: float) -> FloatArray:
    """ln(max|eig M|)/P (1/s) of 2 x 2 matrices M (2, 2, n)."""
    half, det = (m[0, 0] + m[1, 1]) / 2, m[0, 0] * m[1, 1] - m[0, 1] * m[1, 0]
    disc = half * half - det
    with np.errstate(invalid="ignore", divide="ignore"):
        largest = np.where(disc >= 0, np.abs(half) + np.sqrt(np.abs(disc)), np.sqrt(np.abs(det)))
        return np.asarray(np.log(largest) / period)


def _roll_exponents(base: RollModel, natural_frequency: float, exponent: FloatArray,
                    check: _Check, x_end: FloatArray, v_end: FloatArray,
                    lanes: dict[str, FloatArray],
                    common: dict[str, Any]) -> FloatArray:  # fmt: skip
    """The roll's own Floquet exponent μ (1/s) of each run tested where upright is stable
    (λ < 0): the larger of its period map's at the final state and at the fixed point one
    Newton step of shooting predicts from it.

    .. math::

        \\mu(y) = \\frac{\\ln \\max |\\operatorname{eig} M(y)|}{P}, \\quad
        M = \\frac{\\partial \\varphi_P}{\\partial y}, \\quad
        y_1 = y + (I - M(y))^{-1} (\\varphi_P(y) - y), \\quad
        \\mu = \\max(\\mu(y_{end}), \\mu(y_1))

    φ_P is the run's own RK4 (at the map's dt) over P, the smallest multiple of two encounter
    periods 4π/ωe (the period of a parametric roll, and a period of the equation) that spans
    the natural period 2π/ω0 (the natural period where a = 0, the equation then autonomous),
    from y = (x, v) at t_end; M by central differences, δx = 1e-6·max|x|, δv = ω0·δx (one
    :func:`rollmotion.sweep` of 5 trajectories per run, per distinct P and per point): M
    within about 1e-9, μ within 1e-10 1/s. Near a periodic roll μ is its slowest multiplier's,
    the rate at which max|x| relaxes towards it; near upright μ = λ. The distance relaxes at
    a rate between μ(y_end) and μ(y*) (a slow flow whose slope changes monotonically on the
    way), and μ(y_1) is μ(y*) to second order in the distance: the larger μ, the slower, is the
    conservative one. +inf (not steady) where Newton's second step, from y_1, is more than
    half the first (in x and v/ω0) and above ``_STEP_FLOOR``·max|x|: no periodic roll is
    near (past a fold a run lingers by its ghost for thousands of seconds, σ/μ small, and then
    falls to upright). NaN elsewhere: with a wave moment (the equation is not periodic: λ is
    used), where a perturbed run stopped, or where y_1 is not finite or not within 10 times
    max|x| (the Newton step was no guide).
    """
    own = np.full(exponent.size, np.nan)
    runs = np.flatnonzero(exponent < 0)
    if runs.size == 0 or base.forcing is not None:
        return own
    we, amp = lanes["parametric_frequency"][runs], lanes["parametric_amplitude"][runs]
    natural = 2 * math.pi / natural_frequency
    orbit = 4 * math.pi / we
    period = np.where(amp > 0, orbit * np.ceil(natural / orbit), natural)
    pe = base.parametric.phase if base.parametric is not None else 0.0
    t_end = check.times[2]
    for p in np.unique(period):
        k = runs[period == p]
        scale = np.maximum(check.first[k], check.second[k])
        params = {name: value[k] for name, value in lanes.items()}
        params["parametric_phase"] = np.fmod(pe + params["parametric_frequency"] * t_end,
                                             2 * math.pi)  # fmt: skip
        y = np.array([x_end[k], v_end[k]])
        m, gap, ok = _period_map(base, y[0], y[1], 1e-6 * scale, params, float(p),
                                 natural_frequency, common)  # fmt: skip
        y1 = y + _newton_step(m, gap)
        with np.errstate(invalid="ignore", over="ignore"):
            near = np.hypot(y1[0], y1[1] / natural_frequency) <= 10 * scale
        ok &= np.all(np.isfinite(y1), axis=0) & near
        mu = np.where(ok, _largest_exponent(m, float(p)), np.nan)
        if ok.any():
            j = np.flatnonzero(ok)
            m1, gap1, ok1 = _period_map(base, y1[0, j], y1[1, j], 1e-6 * scale[j],
                                        {name: value[j] for name, value in params.items()},
                                        float(p), natural_frequency, common)  # fmt: skip
            mu[j] = np.where(ok1, np.maximum(mu[j], _largest_exponent(m1, float(p))), np.nan)
            # Near a periodic roll Newton's steps shrink (quadratically): where the second,
            # from y1, is not at most half the first, there is no roll near to relax to (a
            # slow passage by the ghost of a fold), and the run is not steady (+inf).
            first = np.hypot(y1[0, j] - y[0, j], (y1[1, j] - y[1, j]) / natural_frequency)
            second = np.hypot(*_newton_step(m1, gap1) * [[1.0], [1.0 / natural_frequency]])
            astray = ok1 & (second > 0.5 * first) & (second > _STEP_FLOOR * scale[j])
            mu[j] = np.where(astray, np.inf, mu[j])
        own[k] = mu
    return own


def parametric_roll(
    model: RollModel,
    frequency_ratio: ArrayLike,
    amplitude: ArrayLike,
    *,
    x0: ArrayLike = 0.01,
    v0: ArrayLike = 0.0,
    t_end: float,
    dt: float,
    settle: float | None = None,
    capsize_angle: float | None = None,
    steady_rtol: float = 0.01,
    threads: int | None = None,
    progress: bool | None = None,
) -> ParametricRollMap:
    """The nonlinear parametric-roll map: the steady roll amplitude from small disturbances.

    Every cell (r, a) and every disturbance (x0[k], v0[k]) is one trajectory of
    :func:`rollmotion.sweep` of ``model`` with its parametric frequency ωe = r·ω0 (ω0 = √R0'(0))
    and amplitude a per trajectory. The run has legs, one sweep each: 0 to ``settle`` (with
    ``settle``), then the measured part ``settle`` to ``t_end`` in two halves; each leg starts
    from the states the last one reached, with the phases of the parametric term and of the
    wave moment advanced by ω·(its start), and is bit for bit :func:`rollmotion.simulate` of
    that leg (the whole run agrees with one simulate to rounding, 1e-14). The amplitude is
    max |x| over the measured part (the whole run without ``settle``).

    It is steady only if the motion has settled: a run still growing towards its steady roll,
    or still decaying, reports a transient. Every run is checked (``ParametricRollMap.steady``):
    max |x| over the second half of the measured part must be within ``steady_rtol`` of max
    |x| over the first half, relative to the larger of the two or to the disturbance
    √(x0² + (v0/ω0)²), and each half must span the natural period, two encounter periods and
    the wave periods. Where upright is unstable (the Floquet exponent λ of the cell's
    linearisation, from the monodromies of :func:`rollmotion.stability_chart` at a relative
    error of about 1e-8 per period, > 0), the growth rate σ = ln(second/first)/(the second
    half h) of max |x| must also be small beside λ: |σ/λ| <= ``steady_rtol``, a bound on the
    distance of max |x| from the steady amplitude A* by Landau's amplitude equation
    d ln A/dt = λ - β·A^n (the normal form of the instability near its threshold), which puts
    max |x| at A*·(1 - σ/λ)^(1/n): the bound holds for every n >= 1 and is reached at n = 1,
    the saturation by quadratic damping d2·|v|·v (a cubic restoring or damping has n = 2,
    A/A* ≈ 1 - σ/(2λ), and the test then asks for twice the accuracy). A roll decaying
    towards A* (σ/λ < 0) has its max |x| at the start of the first half, where it was
    λh/(1 - e^(-λh)) times farther off (it relaxes as e^(-nλt)): the distance is |σ/λ| times
    that. Just above
    the threshold λ is small and a roll growing at it changes by less than ``steady_rtol``
    over any short window: this test still refuses it (σ ≈ λ), and accepts it once settled
    (σ ≈ 0; it settles at a rate of about 2λ). Where upright is stable (λ < 0) and max |x| is
    above ``steady_rtol`` of the disturbance, a roll relaxes at its own Floquet exponent μ, not
    at λ (a roll far from upright, on a branch beside the stable upright, relaxes at its own
    orbit's slowest multiplier: 22 times faster than λ = -8.7e-7 1/s at r = 2, a = 0.08 with
    c3 = +0.1, where |σ/λ| refused a roll 0.3 % from its steady amplitude): the test asks
    |σ/μ| <= ``steady_rtol`` (times |μ|h/(1 - e^(-|μ|h)) for a decay), the Newton step
    towards the roll the run settles on. μ = ln(max|eig M|)/P, M the derivative of the run's
    own period map (RK4 at ``dt`` over P, the smallest multiple of two encounter periods
    spanning the natural period, by central differences: within about 1e-10 1/s), the larger
    of μ at the final state and at the fixed point one Newton step of shooting predicts from
    it (the distance relaxes at a rate between μ at the run's state and μ at the steady
    roll, where it changes monotonically on the way, and the predicted point's is the
    latter to second order in the distance: the slower bounds the distance). Near upright
    μ = λ: just below the
    threshold a roll decaying at about λ passes the halves as well (σ/μ ≈ 1: refused); a
    roll decaying towards upright at λ - β·A^n has σ/μ >= 1/(n + 1) (refused);
    a steady roll of a subcritical branch does not change (σ ≈ 0). With a wave moment (the
    equation is not periodic) the test stays |σ/λ|. σ is measured from the two maxima, so within
    about (the period)/(the half) of itself, and from |x| at the step times, each maximum low
    by up to (ω·dt)²/8 of itself and by a different amount in each half: the distance has a
    floor of about (ω·dt)²/(8κh), κ = λ or -μ, and a roll settled but relaxing at
    κ < (ω·dt)²/(8h·``steady_rtol``) (7.8e-6 1/s at ω = 0.5 rad/s, dt = 0.05 s, h = 1000 s)
    may be refused: very near the threshold it needs a longer window or a smaller ``dt`` to
    pass. With a wave moment the forced roll dilutes σ (a parametric roll still small beside
    the forced one may pass). The runs that fail are named in one ConvergenceWarning.

    A softening GZ curve or quadratic damping makes the map differ from the linear chart: the
    amplitude saturates inside the tongue, and outside it (the subcritical region) a large
    disturbance may grow where a small one decays: give several ``x0`` to see it.

    Parameters
    ----------
    model : RollModel
        The ship. Without a parametric term, the Mathieu form R0·(1 + a·cos(ωe·t)) is used; with
        one, its R1 and phase are kept and its amplitude and frequency replaced per cell.
    frequency_ratio : array_like (nr,)
        r = ωe/ω0 (-), > 0 and <= 1000, strictly increasing.
    amplitude : array_like (na,)
        The parametric amplitude a (-), >= 0, strictly increasing.
    x0, v0 : float or array_like (nd,)
        The initial disturbances, roll angle (rad) and velocity (rad/s); a scalar v0 is
        repeated.
    t_end, dt : float
        The run (s), as for :func:`rollmotion.simulate`.
    settle : float, optional
        Measure the amplitude from this time on (s), rounded to a multiple of ``dt``; 0 <=
        settle < t_end after the rounding. Default: the whole run.
    capsize_angle : float, optional
        A run stops, capsized, when |x| exceeds this angle (rad).
    steady_rtol : float
        The tolerance of the steadiness check (-), > 0: the change of max |x| between the two
        halves of the measured part, relative to the larger or to the disturbance, and (where
        upright is unstable, or stable with a roll above it of the disturbance) the distance
        from the steady amplitude |σ|/κ (times κh/(1 - e^(-κh)) for a decay towards it), κ = λ
        by Landau's amplitude equation, or -μ, the roll's own exponent, where upright is
        stable.
    threads : int, optional
        Threads of the kernel.
    progress : bool, optional
        A progress bar (see :func:`rollmotion.sweep`).

    Returns
    -------
    ParametricRollMap

    Raises
    ------
    InvalidArgumentError
        Not a RollModel, R0'(0) <= 0, a bad grid, no disturbance or disturbances of different
        lengths, more than 2^26 runs (disturbances x cells), a bad run (``t_end``, ``dt``,
        ``settle``, also once rounded to a multiple of ``dt``), a bad ``capsize_angle``, or
        ``steady_rtol`` <= 0.

    Warns
    -----
    RangeWarning
        Runs that left the GZ table's range short of any ``capsize_angle`` (their number and
        the first five): no amplitude, not counted as capsized (``out_of_range``).
    ConvergenceWarning
        Runs that completed but did not pass the steadiness check (their number, the worst
        five with max |x| over both halves; for those that failed only the test against the
        Floquet exponent, also σ, λ and σ/λ, or σ, λ, μ and σ/μ), and runs whose halves are
        too short to check.

    Examples
    --------
    >>> import numpy as np, rollmotion as rm
    >>> ship = rm.RollModel(rm.Damping(linear=0.02), rm.Restoring(c1=0.25, c3=-0.1))
    >>> m = rm.parametric_roll(ship, [1.5, 2.0], [0.3], t_end=1200.0, dt=0.1, settle=900.0)
    >>> bool(m.steady_amplitude[0, 1] > 0.1), bool(m.steady_amplitude[0, 0] < 0.01)
    (True, True)
    >>> m.steady.tolist()
    [[True, True]]
    """
    from ._chart import linearisation

    lin = linearisation(model)
    ratio = _grid("frequency_ratio", frequency_ratio, low=0.0, strict=True, high=MAX_RATIO)
    amp = _grid("amplitude", amplitude, low=0.0, strict=False)
    scalar = np.ndim(x0) == 0
    x0s = float_array("x0", x0)
    if x0s.size == 0:  # else named as v0's fault ("must have one per x0 (0)")
        raise InvalidArgumentError("x0: must hold at least one initial angle")
    v0s = float_array("v0", v0)
    if v0s.size == 1 and x0s.size > 1:
        v0s = np.full(x0s.size, float(v0s[0]))
    if v0s.size != x0s.size:
        raise InvalidArgumentError(f"v0 has {v0s.size} values: must have one per x0 ({x0s.size})")
    if x0s.size * amp.size * ratio.size > MAX_CELLS:  # before the grids are laid out
        raise InvalidArgumentError(
            f"x0 x amplitude x frequency_ratio = {x0s.size} x {amp.size} x {ratio.size} = "
            f"{x0s.size * amp.size * ratio.size} runs: more than {MAX_CELLS} (2^26, about "
            "10 GiB); split the grid"
        )
    t_end = real_number("t_end", t_end)
    dt = real_number("dt", dt)
    if not (math.isfinite(dt) and dt > 0):
        raise InvalidArgumentError(f"dt = {dt!r}: must be finite and > 0")
    if not (math.isfinite(t_end) and t_end >= 0):
        raise InvalidArgumentError(f"t_end = {t_end!r}: the duration must be finite and >= 0")
    if not t_end / dt < 2.0**53:
        raise InvalidArgumentError(
            f"t_end / dt = {t_end / dt:e}: more steps than one run can count (2^53): raise dt"
        )
    rtol = finite_float("steady_rtol", steady_rtol)
    if not rtol > 0:
        raise InvalidArgumentError(f"steady_rtol = {rtol!r}: must be > 0 (a relative change)")
    settle_time = _settle_time(settle, t_end, dt)
    shape = (x0s.size, amp.size, ratio.size)
    d, a, r = np.meshgrid(np.arange(x0s.size), amp, ratio, indexing="ij")
    we = (r * lin.natural_frequency).ravel()
    base = _with_parametric(model)
    lanes = {"parametric_amplitude": a.ravel(), "parametric_frequency": we}
    common: dict[str, Any] = {"dt": dt, "capsize_angle": capsize_angle, "threads": threads,
                              "progress": progress}  # fmt: skip
    legs = _legs(settle_time, t_end, dt)
    status, x_end, v_end, peaks = _run_legs(base, x0s[d].ravel(), v0s[d].ravel(), lanes, legs,
                                            common)  # fmt: skip
    halves = legs[-1][0] > settle_time
    first, second = (peaks[-2], peaks[-1]) if halves else (peaks[-1], peaks[-1])
    check = _Check(first, second, np.hypot(x0s[d], v0s[d] / lin.natural_frequency).ravel(),
                   _periods(base, lin.natural_frequency, we, a.ravel()),
                   min(legs[-2][1], legs[-1][1]) if halves else 0.0,
                   (settle_time, legs[-1][0] if halves else t_end, t_end), rtol)  # fmt: skip
    completed = status == 0
    settled = check.settled(completed)
    exponent = _upright_exponents(lin, check, settled, ratio, amp, dt)
    own = _roll_exponents(base, lin.natural_frequency, exponent, check, x_end, v_end, lanes,
                          common)  # fmt: skip
    steady = settled & (check.landau(exponent, own) <= rtol)
    check.warn(completed, settled, steady, exponent, own,
               (r.ravel(), a.ravel(), x0s[d].ravel()))  # fmt: skip
    _warn_out_of_range(base, status, (r.ravel(), a.ravel(), x0s[d].ravel()))
    amplitude_out = np.where(completed, np.maximum(first, second), np.nan)
    change = np.where(completed, second - first, np.nan)

    def out(array: NDArray[Any]) -> NDArray[Any]:
        return array.reshape(shape[1:]) if scalar else array.reshape(shape)

    return ParametricRollMap(ratio, amp, x0s, v0s, out(amplitude_out), out(status), out(steady),
                             out(change), out(x_end), out(v_end), lin.natural_frequency,
                             settle_time, t_end, dt, rtol, base, scalar)  # fmt: skip
