"""Exact homotopy-perturbation (HPM) series of any order, single-stage or multistage.

.. math::

    x'' + d_1 x' + c_1 x + N(x, x', t) = F(t), \\qquad x = x_0 + x_1 + \\dots + x_{n-1}

    L[x_0] = F(t), \\quad L[x_k] = -[p^{k-1}]\\, N(x_0 + p x_1 + \\dots, t), \\quad
    L[y] = y'' + d_1 y' + c_1 y

    F(t) = \\sum_k M_k \\cos(W_k t + p_k), \\qquad
    N = s_2 v^2 + d_3 v^3 + d_2 |v| v + c_3 x^3 + c_5 x^5 + a \\cos(\\omega_e t + \\phi_e)\\, R_1(x)

Every :math:`x_k` is a finite sum of terms :math:`c\\, t^m e^{s t}` (complex c and s), built
exactly in the Rust core (no symbolic algebra, no quadrature): the square, cubic, c3 and c5 terms
by truncated power series in p, |v|·v by Fourier series in the phase of the sinusoid x0 with
``harmonics`` harmonics. ``order`` counts the terms: ``order=2`` is the paper's two-term HPM
x0 + x1. A multistage series (``stage=h``) restarts every h seconds from the state reached and
stays accurate over a whole decay. A term c·t^m·e^(st) is dropped as it appears when its size
over the series' horizon H, |c|·H^m, is below 1e-17 of x0's largest coefficient: H is the stage
length h, or ten periods of the linear operator for a single stage, so that secular terms
(undamped, or forced at the natural frequency) keep their high orders (x'' + x + 0.1·x³ =
0.05·cos t from x = 0.1 over 0-30 s: 4.7e-5, 7.3e-6, 3.1e-7 and 6.7e-8 rad at orders 4 to 7).
Beyond the horizon a dropped term may grow past the rounding; the error estimate measures the
series as built, so it shows this.

The wave moment may have any number of components (:class:`~rollmotion.Harmonics`): they are
superposed in x0, exactly. The parametric term of :class:`~rollmotion.Parametric` (R1 = R0, the
Mathieu form R0·(1 + a·cos(ωe·t + φe)), or a separate polynomial R1) is a quasi-polynomial too
and is expanded in p with the nonlinear terms, so x0 stays the solution of the linear operator:
one stage is then a series in powers of a·t, whose secular terms leave it after some periods
(the error estimate says so): use stages of a fraction of the natural period (order 5 with
h = 1 s is within 3e-9 of the exact motion on Example 1 with a = 0.2 over 100 s). Near
principal parametric resonance (ωe ≈ 2ωd) terms of nearly equal frequency carry coefficients of
order 1/(ωe - 2ωd) that cancel in the sum; the estimate's rounding floor covers it. A GZ table
(as R0 or R1) is refused: fit a polynomial with :meth:`~rollmotion.GzRestoring.to_polynomial`.

Resonance (undamped, or forced at a natural frequency) gives secular terms t·e^(st). A term
whose exponent lies within 1e-3·|r| of a root r of the linear operator without equalling it (a
nearly undamped ship) is written on the root as e^(rt)·Σ (δt)^k/k!, exact to 1e-17 over 300
natural periods; solved as it stood it would cancel catastrophically. A single-stage series of
such a model evaluated beyond those 300 periods loses accuracy: use stages.

Every series estimates its own error (:meth:`HpmSeries.error_estimate`): the residual of the
equation along the series, x_s'' + D(x_s') + R(x_s) - F(t), is exact to evaluate, and the error
e = x - x_s obeys the model's own equation driven by it,

.. math::

    e'' = -\\rho(t) - [D(x_s' + e') - D(x_s')] - [R(x_s + e, t) - R(x_s, t)], \\qquad
    \\rho = x_s'' + D(x_s') + R(x_s, t) - F(t),

which is integrated by RK4 on a grid of 32 steps per period of the fastest motion (64 with |v|·v
damping), from the error of the start state (the rounding of x(0) when huge terms cancel). The
estimate is therefore the true error up to the RK4 error of e (a few per cent on the paper's
examples, measured against DOP853 at rtol 1e-13), plus a rounding floor 128·ε·Σ|c|. A multistage
series carries each stage's end error into the next, so that errors propagate through the
model's dynamics. When the estimate exceeds ``rtol`` times the amplitude of the motion, the
series is not converging: a :class:`~rollmotion.errors.ConvergenceWarning` (or, with
``strict=True``, a :class:`~rollmotion.errors.ConvergenceError`) says so, with advice.

Rekha et al. (2022), Eqs. (5)-(14) and (17)-(19); corrections in the project's ERRATA.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _rollcore
from ._validation import finite_float, flag, float_array, integer, positive_int, real
from .errors import ConvergenceError, ConvergenceWarning, InvalidArgumentError, RangeWarning
from .models import Restoring, RollModel
from .tables import Table

__all__ = [
    "DEFAULT_HARMONICS",
    "DEFAULT_RTOL",
    "MAX_CHECK_STEPS",
    "MAX_HARMONICS",
    "MAX_ORDER",
    "MAX_PRODUCTS",
    "MAX_TERMS",
    "MAX_TOTAL_TERMS",
    "HpmErrorEstimate",
    "HpmSeries",
    "hpm",
]

#: Harmonics K of the Fourier series of |v|·v when ``harmonics=None``: 31. The coefficients of
#: |cos θ|·cos θ fall as 8/(π k³), so the series of |v0|·v0 is within about 1/(π K²) ≈ 3e-4 of
#: its amplitude; Example 2 with physical damping, multistage h = 0.25 s, order 4, is then
#: within 2.3e-6 of the exact decay over 0-10 s (the remaining floor, ~1e-7, is the truncation).
DEFAULT_HARMONICS: int = _rollcore.HPM_DEFAULT_HARMONICS
#: The highest order accepted (terms x0 ... x11).
MAX_ORDER: int = _rollcore.HPM_MAX_ORDER
#: The most harmonics accepted.
MAX_HARMONICS: int = _rollcore.HPM_MAX_HARMONICS
#: The most terms one stage may hold (all orders and intermediate products); a larger series is
#: refused with advice (a lower order, or stages).
MAX_TERMS: int = _rollcore.HPM_MAX_TERMS
#: The most term products (pairs of terms multiplied) the build of one stage may take: 3e7, at
#: most about two minutes of work (a product costs 0.03 to 3.3 µs, more when the series
#: holds many distinct exponents, as with hundreds of harmonics); a costlier series is refused
#: with advice (fewer harmonics, a lower order, or stages).
MAX_PRODUCTS: int = _rollcore.HPM_MAX_PRODUCTS
#: The most terms all stages of a multistage series may hold together; stages that would hold
#: more (estimated from those built) are refused before they are built.
MAX_TOTAL_TERMS: int = _rollcore.HPM_MAX_TOTAL_TERMS
#: The most RK4 steps of the error estimate of a single-stage series, each way from t = 0.
MAX_CHECK_STEPS: int = _rollcore.HPM_MAX_CHECK_STEPS
#: The default ``rtol``: the largest error estimate accepted, relative to the amplitude of the
#: motion (1 %). Converging series are far below it (Example 1 at order 5: 3e-9; the paper's
#: two-term tables: 4e-3 at most); diverging ones are at or above 1.
DEFAULT_RTOL: float = 1e-2

FloatArray = NDArray[np.float64]


def hpm(
    model: RollModel,
    x0: float,
    v0: float,
    *,
    order: int = 2,
    stage: float | None = None,
    harmonics: int | None = None,
    max_terms: int | None = None,
    max_products: int | None = None,
    rtol: float = DEFAULT_RTOL,
    strict: bool = False,
) -> HpmSeries:
    """The HPM series of ``model`` from x(0) = x0, x'(0) = v0.

    Parameters
    ----------
    model : RollModel
        A model of the family with polynomial restoring, c1 > 0: any number of wave components
        (:class:`~rollmotion.Harmonics`, rad/s², rad/s, rad) and the parametric term
        (:class:`~rollmotion.Parametric`, R1 = R0 or a polynomial R1; use stages with it).
        |v|·v damping (``quadratic``) needs an unforced, underdamped linear part (x0 must be one
        damped sinusoid).
    x0, v0 : float
        Initial roll angle (rad) and velocity (rad/s).
    order : int
        The number of terms x0 ... x_(order-1), from 1 to :data:`MAX_ORDER` (2: the paper's).
    stage : float or None
        None for one series from t = 0; h > 0 for a multistage series restarted every h
        seconds from the state reached (stages are built as far as the times asked for).
    harmonics : int or None
        Harmonics K of the |v|·v Fourier series (None: :data:`DEFAULT_HARMONICS`).
    max_terms, max_products : int or None
        Limits of one stage: terms held (None: :data:`MAX_TERMS`) and term products spent
        building it (None: :data:`MAX_PRODUCTS`). Beyond them the series is refused, with advice,
        rather than left to exhaust memory or time; a build whose cost, extrapolated from the
        orders built, would exceed them is refused at once.
    rtol : float
        The largest error estimate accepted (:meth:`HpmSeries.error_estimate`), relative to the
        amplitude of the motion (default :data:`DEFAULT_RTOL`, 1 %; ``math.inf``: never warn).
        It is checked at once (at t = 0, or over the first stage) and whenever later times are
        evaluated.
    strict : bool
        False: a series whose estimate exceeds ``rtol`` gives a ``ConvergenceWarning`` (once per
        series); True: a ``ConvergenceError``.

    Returns
    -------
    HpmSeries

    Raises
    ------
    InvalidArgumentError
        An argument out of its domain (named in the message), a GZ-table restoring (R0 or the
        parametric R1: fit a polynomial with ``GzRestoring.to_polynomial()``), a series that
        would hold more
        than :data:`MAX_TERMS` terms or take more than :data:`MAX_PRODUCTS` products, stages
        beyond :data:`MAX_TOTAL_TERMS` (named by ``stage`` and the time), or a state whose
        series overflows (a coefficient, x(0) or x'(0) not finite; named by x0 and v0).
    ConvergenceError
        With ``strict=True``, a series whose error estimate exceeds ``rtol``.

    Warns
    -----
    ConvergenceWarning
        A series whose error estimate exceeds ``rtol`` (it is not converging), with advice.

    Examples
    --------
    >>> import rollmotion as rm
    >>> ex = rm.paper.example1()
    >>> s = rm.hpm(ex.model, ex.x0, ex.v0, order=5)
    >>> round(float(s.x(1.0)), 8)
    0.80973945
    """
    if not isinstance(model, RollModel):
        raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")
    x0 = finite_float("x0", x0)
    v0 = finite_float("v0", v0)
    order = positive_int("order", order)
    if order > MAX_ORDER:
        raise InvalidArgumentError(f"order = {order}: must be at most {MAX_ORDER} (MAX_ORDER)")
    if stage is not None:
        stage = finite_float("stage", stage)
        if stage <= 0:
            raise InvalidArgumentError(f"stage = {stage}: the stage length must be > 0 (or None)")
    k = DEFAULT_HARMONICS if harmonics is None else positive_int("harmonics", harmonics)
    if k > MAX_HARMONICS:
        raise InvalidArgumentError(
            f"harmonics = {k}: must be at most {MAX_HARMONICS} (MAX_HARMONICS)"
        )
    restoring = model.restoring  # a GZ table is refused by the core, with advice
    if isinstance(restoring, Restoring) and not restoring.c1 > 0:
        raise InvalidArgumentError(
            f"restoring.c1 = {restoring.c1}: the HPM series expands around "
            "x'' + d1·x' + c1·x, which needs c1 > 0"
        )
    limits = {
        "max_terms": MAX_TERMS if max_terms is None else positive_int("max_terms", max_terms),
        "max_products": MAX_PRODUCTS if max_products is None else positive_int("max_products",
                                                                                max_products),
    }  # fmt: skip
    rtol = _rtol(rtol)
    strict = flag("strict", strict)
    core = _rollcore.HpmCore(model._core, x0, v0, order=order, stage=stage, harmonics=k,
                             **limits)  # fmt: skip
    _refuse_overflow(core, x0, v0)
    series = HpmSeries(model, x0, v0, order, stage, k, rtol, strict, core)
    series._check(0.0, 0.0, stacklevel=3)
    return series


def _refuse_overflow(core: Any, x0: float, v0: float) -> None:
    """Refuses a series with a coefficient that overflowed: it is inf or NaN at every time
    (x0 = 1e308 of a linear model gave x = 0 everywhere, v0 = 1e308 NaN; with ``rtol=inf``
    without a word).
    """
    raw = core.terms(0)
    own = np.asarray(raw["order"]) >= 0  # the merged rows (order -1) repeat them
    finite = np.isfinite(np.asarray(raw["c_re"])) & np.isfinite(np.asarray(raw["c_im"]))
    bad = np.flatnonzero(own & ~finite)
    start = np.concatenate([core.evaluate(q, np.zeros(1))[0] for q in ("x", "v")])
    if bad.size or not np.all(np.isfinite(start)):
        where = f"a coefficient of x{int(raw['order'][bad[0]])}" if bad.size else "x(0) or x'(0)"
        raise InvalidArgumentError(
            f"x0 = {x0!r}, v0 = {v0!r}: the HPM series overflows ({where} is not finite); "
            "scale the state or the model's coefficients, or use RK4 (simulate)"
        )


def _rtol(value: Any) -> float:
    """``rtol`` as a float > 0 (inf allowed: never warn)."""
    rtol = real("rtol", value, finite=False)
    if not rtol > 0:
        raise InvalidArgumentError(f"rtol = {rtol}: must be > 0 (math.inf: never warn)")
    return rtol


@dataclass(frozen=True)
class HpmErrorEstimate:
    """The estimated error of an HPM series over [``t_start``, ``t_end``].

    ``max_error`` is the largest |x(t) - x_series(t)| of the error equation integrated along the
    series (see the module's docstring): the true error to a few per cent where the series
    converges, plus the rounding floor ``rounding``; ``inf`` where the series or its error
    overflows. A multistage series reports whole stages, so ``t_end`` may pass the time asked.

    Attributes
    ----------
    max_error : float
        The largest estimated error |x - x_series| (rad), the rounding floor included.
    t_max_error : float
        Where it is reached (s).
    amplitude : float
        The amplitude of the estimated true motion (rad): the largest √(x² + (x'/ω)²),
        ω² the larger of |c1| and the nonlinear stiffness 3·|c3|·x² + 5·|c5|·x⁴ at the
        series' largest |x| (so that a linear spring weak against the cubic one does not
        inflate it: c1 = 1e-6, c3 = 1 from 0.1 rad gave 4.2 rad with ω = √c1), and at least
        half the size of the linear solution's terms.
    rounding : float
        The rounding floor included in ``max_error``, 128·ε·Σ|c| over the series' terms (rad).
    t_start, t_end : float
        The interval the estimate covers (s).
    rtol : float
        The tolerance of the series, relative to ``amplitude``.
    """

    max_error: float
    t_max_error: float
    amplitude: float
    rounding: float
    t_start: float
    t_end: float
    rtol: float

    @property
    def relative(self) -> float:
        """``max_error / amplitude`` (0 for a series that is exactly zero; inf where the error
        overflows, even when the amplitude does too).
        """
        if self.max_error == 0:
            return 0.0
        ratio = self.max_error / self.amplitude if self.amplitude > 0 else math.inf
        return math.inf if math.isnan(ratio) else ratio  # inf / inf

    @property
    def acceptable(self) -> bool:
        """Whether the estimate is finite and within ``rtol`` of the amplitude (always, for
        ``rtol = inf``).
        """
        if self.rtol == math.inf:
            return True
        return math.isfinite(self.max_error) and self.relative <= self.rtol

    def __str__(self) -> str:
        return (f"estimated error {self.max_error:.3g} rad at t = {self.t_max_error:.6g} s "
                f"({self.relative:.3g} of the amplitude {self.amplitude:.3g} rad) over "
                f"[{self.t_start:.6g}, {self.t_end:.6g}] s")  # fmt: skip


@dataclass(frozen=True, eq=False)
class HpmSeries:
    """An HPM series, evaluated in the Rust core (in parallel, the interpreter released).

    ``x``, ``v``, ``a`` are the series and its derivatives (Eqs. (11), (12)); ``restoring`` and
    ``damping`` are the model's moments R(x(t)) and D(x'(t)) (Eqs. (13), (14), corrected).
    ``terms`` lists every term; :meth:`formula` prints the closed form;
    :meth:`error_estimate` and :meth:`stage_errors` give the series' own error estimate, which
    every evaluation checks against ``rtol`` over the times asked (warning, or raising with
    ``strict=True``, when the series does not converge there).

    Attributes
    ----------
    model : RollModel
        The model the series solves.
    x0, v0 : float
        The initial state (rad, rad/s).
    order : int
        The number of terms x0 ... x_(order-1).
    stage : float or None
        The stage length h (s) of a multistage series, None for one series from t = 0.
    harmonics : int
        Harmonics K of the Fourier series of |v|·v.
    rtol : float
        The tolerance of the error estimate, relative to the amplitude (inf: unchecked).
    strict : bool
        Whether a series that does not converge raises instead of warning.
    """

    model: RollModel
    x0: float
    v0: float
    order: int
    stage: float | None
    harmonics: int
    rtol: float
    strict: bool
    _core: Any = field(repr=False)
    # The span checked so far and whether a warning was given (mutable, not compared).
    _checked: dict[str, Any] = field(default_factory=dict, repr=False, compare=False)

    # -- evaluation --------------------------------------------------------------------------
    def _evaluate(self, quantity: str, t: ArrayLike) -> FloatArray:
        times = float_array("t", t, ndim=None, finite=False)
        flat = np.ascontiguousarray(times.ravel())
        bad = np.flatnonzero(~np.isfinite(flat))
        if bad.size:
            i = int(bad[0])
            raise InvalidArgumentError(f"t[{i}] = {flat[i]}: times must be finite")
        if self.stage is not None and flat.size and flat.min() < 0:
            i = int(np.argmin(flat))
            raise InvalidArgumentError(
                f"t[{i}] = {flat[i]}: a multistage series starts at t = 0, times must be >= 0"
            )
        out: FloatArray
        out, lo, hi = self._core.evaluate(quantity, flat)
        if flat.size:
            self._check(lo, hi)
        shaped: FloatArray = out.reshape(times.shape)
        return shaped

    def x(self, t: ArrayLike) -> FloatArray:
        """Roll angle x(t) (rad), same shape as ``t``.

        Parameters
        ----------
        t : array_like
            Times (s), finite; >= 0 for a multistage series.

        Returns
        -------
        ndarray
            x(t) (rad), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            A time that is not finite, or negative for a multistage series.
        ConvergenceError
            With ``strict=True``, when the series' error estimate over the times asked exceeds
            ``rtol`` (otherwise a :class:`~rollmotion.ConvergenceWarning`).
        """
        return self._evaluate("x", t)

    def v(self, t: ArrayLike) -> FloatArray:
        """Roll velocity x'(t) (rad/s), Eq. (11).

        Parameters
        ----------
        t : array_like
            Times (s), finite; >= 0 for a multistage series.

        Returns
        -------
        ndarray
            x'(t) (rad/s), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            A time that is not finite, or negative for a multistage series.
        ConvergenceError
            With ``strict=True``, when the series' error estimate over the times asked exceeds
            ``rtol`` (otherwise a :class:`~rollmotion.ConvergenceWarning`).
        """
        return self._evaluate("v", t)

    def a(self, t: ArrayLike) -> FloatArray:
        """Roll acceleration x''(t) of the series (rad/s²), Eq. (12).

        Parameters
        ----------
        t : array_like
            Times (s), finite; >= 0 for a multistage series.

        Returns
        -------
        ndarray
            x''(t) (rad/s²), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            A time that is not finite, or negative for a multistage series.
        ConvergenceError
            With ``strict=True``, when the series' error estimate over the times asked exceeds
            ``rtol`` (otherwise a :class:`~rollmotion.ConvergenceWarning`).
        """
        return self._evaluate("a", t)

    def restoring(self, t: ArrayLike) -> FloatArray:
        """Restoring moment R(x(t), t) = R0(x) + a·cos(ωe·t + φe)·R1(x), R0 = c1·x + c3·x³ + c5·x⁵,
        Eq. (13) (R0 alone without a parametric term).

        Parameters
        ----------
        t : array_like
            Times (s), finite; >= 0 for a multistage series.

        Returns
        -------
        ndarray
            R(x(t), t) per unit inertia (rad/s²), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            A time that is not finite, or negative for a multistage series.
        ConvergenceError
            With ``strict=True``, when the series' error estimate over the times asked exceeds
            ``rtol`` (otherwise a :class:`~rollmotion.ConvergenceWarning`).
        """
        return self._evaluate("restoring", t)

    def damping(self, t: ArrayLike) -> FloatArray:
        """Damping moment D(x'(t)) of the model, Eq. (14) corrected (the paper prints
        α1·x' + α1·x'² for 2α1·x' + 2α2·x'²).

        Parameters
        ----------
        t : array_like
            Times (s), finite; >= 0 for a multistage series.

        Returns
        -------
        ndarray
            D(x'(t)) per unit inertia (rad/s²), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            A time that is not finite, or negative for a multistage series.
        ConvergenceError
            With ``strict=True``, when the series' error estimate over the times asked exceeds
            ``rtol`` (otherwise a :class:`~rollmotion.ConvergenceWarning`).
        """
        return self._evaluate("damping", t)

    __call__ = x

    # -- the error estimate --------------------------------------------------------------------
    def _estimate(self, lo: float, hi: float) -> HpmErrorEstimate:
        raw = self._core.error_estimate(lo, hi)
        return HpmErrorEstimate(
            max_error=float(raw["max_error"]),
            t_max_error=float(raw["t_max_error"]),
            amplitude=float(raw["amplitude"]),
            rounding=float(raw["rounding"]),
            t_start=float(raw["t_start"]),
            t_end=float(raw["t_end"]),
            rtol=self.rtol,
        )

    def error_estimate(self, t_end: float | None = None) -> HpmErrorEstimate:
        """The series' estimate of its own error over [0, ``t_end``] (s).

        Parameters
        ----------
        t_end : float or None
            The end of the interval (s; negative for a single-stage series: [t_end, 0]); None:
            the times evaluated so far (at least t = 0; a multistage series: the stages built).

        Returns
        -------
        HpmErrorEstimate
            The largest estimated |x - x_series| (rad), where it is, the amplitude of the
            motion and the interval covered. A single-stage series is checked at most
            :data:`MAX_CHECK_STEPS` RK4 steps each way from t = 0 (``t_end`` then says how far).

        Raises
        ------
        InvalidArgumentError
            ``t_end`` not finite, or negative for a multistage series.
        """
        if t_end is None:
            return self._estimate(self._checked.get("lo", 0.0), self._checked.get("hi", 0.0))
        end = finite_float("t_end", t_end)
        if self.stage is not None and end < 0:
            raise InvalidArgumentError(
                f"t_end = {end}: a multistage series starts at t = 0, t_end must be >= 0"
            )
        return self._estimate(min(0.0, end), max(0.0, end))

    def stage_errors(self) -> Table:
        """The error estimate of every stage built, one row per stage: ``t_start``, ``t_end``
        (s), ``max_error`` (rad, the stage alone, with the error it starts from),
        ``t_max_error`` (s), ``end_error`` (rad) and ``end_rate_error`` (rad/s) carried into the
        next stage, ``accumulated`` (rad, the largest error up to the stage's end), ``amplitude``
        and ``rounding`` (rad). A single-stage series has one row, at t = 0.
        """
        raw = self._core.stage_estimates()
        cols = {"stage": np.arange(len(raw["t_start"]), dtype=np.float64)}
        cols.update({name: np.asarray(raw[name], dtype=np.float64) for name in _STAGE_COLUMNS})
        formats = dict.fromkeys(cols, ".4g")
        formats["stage"] = ".0f"
        return Table.from_columns(f"HPM error estimate by stage (order {self.order})", cols,
                                  formats)  # fmt: skip

    def _check(self, lo: float, hi: float, stacklevel: int = 4) -> None:
        """Extends the estimate to [lo, hi] and warns (or raises) when it exceeds ``rtol``;
        ``stacklevel`` points the warning at the user's call (x -> _evaluate -> _check: 4).
        A span that raised is not recorded as checked, so every later evaluation over it raises
        again.
        """
        state = self._checked
        if "lo" in state and state["lo"] <= lo and hi <= state["hi"]:
            return
        lo, hi = min(lo, state.get("lo", lo)), max(hi, state.get("hi", hi))
        estimate = self._estimate(lo, hi)
        if not estimate.acceptable:
            message = (f"HPM series (order {self.order}"
                       f"{'' if self.stage is None else f', stage = {self.stage:g} s'}): "
                       f"{estimate}, above rtol = {self.rtol:g}: the series does not converge "
                       f"there; {self._advice(estimate)}")  # fmt: skip
            if self.strict:
                raise ConvergenceError(message)
            if not state.get("warned"):
                state["warned"] = True
                warnings.warn(message, ConvergenceWarning, stacklevel=stacklevel)
        state["lo"], state["hi"] = lo, hi
        uncovered = estimate.t_end < hi or estimate.t_start > lo
        if uncovered and not state.get("range_warned"):
            state["range_warned"] = True
            beyond = hi if estimate.t_end < hi else lo
            warnings.warn(
                f"t = {beyond:g} s: the error estimate of a single-stage series covers"
                f" [{estimate.t_start:.6g}, {estimate.t_end:.6g}] s "
                f"({MAX_CHECK_STEPS} RK4 steps each way), the series is not checked beyond; "
                "use stages (stage = h)",
                RangeWarning,
                stacklevel=stacklevel,
            )

    def _advice(self, estimate: HpmErrorEstimate) -> str:
        """What to change, from where the error comes."""
        quarter = 0.5 * math.pi / self.model.natural_frequency
        stages = (f"stages (stage = h: a quarter of the natural period is {quarter:.3g} s)"
                  if self.stage is None else
                  f"a shorter stage than {self.stage:g} s (a quarter of the natural period is "
                  f"{quarter:.3g} s)")  # fmt: skip
        fewer = ", or fewer harmonics" if self.model.damping.quadratic != 0 else ""
        if estimate.rounding >= 0.1 * estimate.max_error:
            return (f"its terms cancel in floating point (rounding alone {estimate.rounding:.2g}"
                    f" rad): use a lower order, or {stages}{fewer}")  # fmt: skip
        return f"use {stages}, or a lower order{fewer}"

    # -- structure ---------------------------------------------------------------------------
    @property
    def n_stages(self) -> int:
        """Stages built so far (1 for a single stage; grows as later times are evaluated)."""
        n: int = self._core.n_stages
        return n

    @property
    def term_count(self) -> int:
        """Complex terms c·t^m·e^(st) of x0 ... x_(order-1), over the stages built."""
        n: int = self._core.term_count
        return n

    def _raw_terms(self, stage: int) -> dict[str, Any]:
        stage = integer("stage", stage, low=0)
        if self.stage is not None:
            self._core.extend_to(stage * self.stage)
        raw: dict[str, Any] = self._core.terms(stage)
        return raw

    @property
    def terms(self) -> Table:
        """The terms of the (first) stage, one row per real term
        ``amplitude·t^power·e^(-decay·t)·cos(frequency·t + phase)``, by order (see
        :meth:`terms_of`).
        """
        return self.terms_of(0)

    def terms_of(self, stage: int = 0, merged: bool = False) -> Table:
        """The real terms of stage ``stage`` (local time t - t0), by order, or, with
        ``merged=True``, of the sum x0 + x1 + ... with terms of one exponent merged (order -1).

        Columns: order, amplitude, decay (rate λ of e^(-λt)), frequency (rad/s), phase (rad),
        power (of t). A conjugate pair c·e^(st) + c̄·e^(s̄t) is one row with amplitude 2|c| and
        phase arg c; a real exponent has a signed amplitude and phase 0.

        Parameters
        ----------
        stage : int
            The stage, from 0 (a single-stage series has only 0).
        merged : bool
            Merge the terms of one exponent across orders (order -1).

        Returns
        -------
        Table

        Raises
        ------
        InvalidArgumentError
            A negative stage, or a stage other than 0 of a single-stage series (a multistage
            series builds the stages up to the one asked for); ``merged`` not True or False.
        """
        merged = flag("merged", merged)
        raw = self._raw_terms(stage)
        rows = _real_rows(raw, merged)
        cols = {name: np.array([r[i] for r in rows], dtype=np.float64)
                for i, name in enumerate(_TERM_COLUMNS)}  # fmt: skip
        where = "" if self.stage is None else f", stage {stage} from t0 = {raw['t0']:g} s"
        return Table.from_columns(
            f"HPM terms (order {self.order}{where})",
            cols,
            {
                "order": ".0f",
                "power": ".0f",
                "amplitude": ".6g",
                "decay": ".6g",
                "frequency": ".6g",
                "phase": ".6f",
            },
        )

    def formula(self, digits: int = 6, stage: int = 0) -> str:
        """The closed form of x(t) in the paper's style (Eq. (21)): the sum x0 + x1 + ...,
        terms of one exponent merged and grouped by decay rate and power of t.

        Parameters
        ----------
        digits : int
            Significant digits of each coefficient, 1 to 17.
        stage : int
            The stage of a multistage series, given in its local time τ = t - t0.

        Returns
        -------
        str

        Raises
        ------
        InvalidArgumentError
            ``digits`` out of 1-17, a negative stage, or a stage other than 0 of a single-stage
            series.
        """
        digits = integer("digits", digits, low=1, high=17)  # a float has 17 significant digits
        raw = self._raw_terms(stage)
        rows = _real_rows(raw, merged=True)
        var = "t" if self.stage is None else "τ"
        groups: dict[tuple[float, int], list[tuple[float, float, float]]] = {}
        for _, amplitude, decay, frequency, phase, power in rows:
            key = (round(decay, 12), int(power))
            groups.setdefault(key, []).append((amplitude, frequency, phase))
        parts = []
        for (decay, power), items in sorted(groups.items(), key=lambda kv: (-kv[0][0], kv[0][1])):
            inner = []
            for amplitude, frequency, phase in sorted(items, key=lambda r: r[1]):
                a = _num(amplitude, digits)
                if frequency == 0:
                    inner.append(a)
                else:
                    angle = f"{_num(frequency, digits)}{var}"
                    if abs(phase) >= 0.5 * 10.0 ** (1 - digits):
                        angle += f" {'+' if phase >= 0 else '-'} {_num(abs(phase), digits)}"
                    inner.append(f"{a}·cos({angle})")
            body = " + ".join(inner).replace("+ -", "- ")
            factor = f"e^(-{_num(decay, digits)}{var})" if decay != 0 else ""
            if power:
                monomial = var if power == 1 else f"{var}^{power}"
                factor = f"{monomial}·{factor}" if factor else monomial
            parts.append(f"{factor}·({body})" if factor else f"({body})")
        lhs = "x(t)" if self.stage is None else f"x(t0 + τ), t0 = {raw['t0']:g} s"
        return f"{lhs} = " + ("\n    + ".join(parts) if parts else "0")


_TERM_COLUMNS = ("order", "amplitude", "decay", "frequency", "phase", "power")
_STAGE_COLUMNS = ("t_start", "t_end", "max_error", "t_max_error", "end_error", "end_rate_error",
                  "accumulated", "amplitude", "rounding")  # fmt: skip


def _real_rows(raw: dict[str, Any], merged: bool) -> list[tuple[float, ...]]:
    """Rows (order, amplitude, decay, frequency, phase, power), the lower half-plane of each
    conjugate pair dropped; sorted by order, decay (fastest first), frequency.
    """
    tol = float(raw["exponent_tolerance"])
    order = raw["order"]
    keep = order < 0 if merged else order >= 0
    rows: list[tuple[float, ...]] = []
    columns = [raw[name][keep] for name in ("power", "c_re", "c_im", "s_re", "s_im")]
    for n, m, cr, ci, sr, si in zip(order[keep], *columns):
        if si < -tol:
            continue
        if si > tol:
            amplitude, phase, frequency = 2 * math.hypot(cr, ci), math.atan2(ci, cr), si
        else:
            amplitude, phase, frequency = cr, 0.0, 0.0
        rows.append((float(n), float(amplitude), float(-sr + 0.0), float(frequency),
                     float(phase), float(m)))  # fmt: skip
    rows.sort(key=lambda r: (r[0], -r[2], r[3], r[5]))
    return rows


def _num(value: float, digits: int) -> str:
    return f"{value:.{digits}g}"
