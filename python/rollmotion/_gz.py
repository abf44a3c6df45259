"""GZ-table restoring: a ship's righting-lever curve as the restoring moment.

.. math::

    R(x) = \\frac{\\omega_n^2}{GM}\\, GZ(x)

GZ is the monotone cubic interpolant of the table that ``scipy.interpolate.PchipInterpolator``
builds (Fritsch–Carlson slopes, scipy's end conditions) on the table extended as an odd function,
so R(−x) = −R(x); GM is the given metacentric height or the curve's slope at 0. The slopes, pieces
and evaluation live in the Rust core (``rollcore::model::gz``); beyond the table's last angle the
moment is NaN and the integrators end a run there with ``Status.OUT_OF_RANGE``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _rollcore
from ._validation import float_array, real_number, shown
from .errors import ConvergenceWarning, InvalidArgumentError, RangeWarning

if TYPE_CHECKING:
    from .models import Restoring

__all__ = ["GzRestoring", "PolynomialFit"]

FloatArray = NDArray[np.float64]

#: A table in rad ends at 180° = π at most (the ship upside down); beyond π by this factor it
#: is a table in degrees read as radians (whose last angle is 5, 10, ..., 180).
DEGREES_LIMIT = 1.01 * math.pi

#: Terms a polynomial fit may use.
_POLYNOMIAL_TERMS = {"c1": 1, "c3": 3, "c5": 5}


def _vector(name: str, value: Any) -> FloatArray:
    """``value`` as a 1-D float64 array (the core checks the values)."""
    return float_array(name, value, finite=False)


def _evaluate(function: Any, x: ArrayLike) -> FloatArray:
    array = float_array("x", x, ndim=None, finite=False)
    flat = np.ascontiguousarray(array.ravel())
    return np.asarray(function(flat).reshape(array.shape))


class PolynomialFit(NamedTuple):
    """A least-squares polynomial of a GZ restoring (see :meth:`GzRestoring.to_polynomial`).

    Attributes
    ----------
    restoring : Restoring
        ``c1·x + c3·x³ + c5·x⁵`` with the fitted terms (the others 0), in 1/s².
    max_error : float
        max |R_gz(x) − R_poly(x)| over [0, max_angle], in 1/s² (64 samples on every table
        interval, the largest refined by a bounded search).
    max_angle : float
        The upper end of the fitted range (rad).
    """

    restoring: Restoring
    max_error: float
    max_angle: float


def _check_scale(omega: float, gm: float, given: bool, levers: FloatArray, last: float) -> None:
    """Refuses a table whose moment ωn²·GZ/GM (or its potential, at most max|R|·last angle)
    is beyond the range of a float: a GM or ωn far outside any ship's.
    """
    peak = omega**2 * float(np.max(np.abs(levers))) / gm
    if math.isfinite(peak * max(last, 1.0) * 1e3):  # the margin: the pieces' integrals
        return
    if not math.isfinite(omega**2 * 1e3):
        raise InvalidArgumentError(
            f"natural_frequency = {shown(omega)} rad/s: ωn² overflows the moment ωn²·GZ/GM"
        )
    what = f"gm = {shown(gm)}" if given else f"gm = {shown(gm)} (the curve's slope at 0)"
    raise InvalidArgumentError(
        f"{what} m: the moment ωn²·GZ/GM would reach {peak:.3g} 1/s², beyond the range of a "
        "float (a GM in m of a real ship)"
    )


def _warn_unlikely_degrees(last: float) -> None:
    """The RangeWarning of a table in deg whose last angle is beyond 180° (where a GZ curve
    ends) or within π (a table in radians passed as degrees: 1.571 for 90°).
    """
    if last > math.degrees(DEGREES_LIMIT):
        why = "beyond 180 deg, where a GZ curve ends"
    elif last <= DEGREES_LIMIT:
        why = "below π: is the table in radians? Pass units='rad'"
    else:
        return
    warnings.warn(
        f"angle: the table's last angle {last:.4g} deg (units='deg') is {why}",
        RangeWarning,
        stacklevel=4,
    )


def _warn_degrees(last: float, slope_gm: float | None) -> None:
    """The RangeWarning of a table in rad whose last angle is beyond π (from_table)."""
    gm = "" if slope_gm is None else (
        f"; GM from the slope at 0 is {slope_gm:.4g} m, in degrees it would be "
        f"{math.degrees(slope_gm):.4g} m"
    )  # fmt: skip
    warnings.warn(
        f"angle: the table's last angle {last:.4g} rad ({math.degrees(last):.4g} deg) is "
        f"beyond π = 3.142 rad (180 deg), where a GZ curve ends: is the table in degrees? "
        f"Pass units='deg'{gm}",
        RangeWarning,
        stacklevel=4,
    )


@dataclass(frozen=True)
class GzRestoring:
    """Restoring moment ``R(x) = ωn²·GZ(x)/GM`` from a GZ table (build it with
    :meth:`rollmotion.Restoring.from_gz`).

    Attributes
    ----------
    angle : tuple of float
        Heel angles (rad), strictly increasing from 0.
    gz : tuple of float
        Righting levers (m) at those angles, gz[0] = 0.
    natural_frequency : float
        ωn (rad/s), the roll natural frequency of small motions.
    gm : float
        The metacentric height (m) that scales GZ: the one given, or the curve's slope at 0.
    """

    angle: tuple[float, ...]
    gz: tuple[float, ...]
    natural_frequency: float
    gm: float
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CoreGzTable = field(init=False)

    def __post_init__(self) -> None:
        angle = _vector("angle", self.angle)
        gz = _vector("gz", self.gz)
        omega = real_number("natural_frequency", self.natural_frequency)
        gm = real_number("gm", self.gm)
        core = _rollcore.CoreGzTable(angle, gz, omega, gm)
        for name, value in (("angle", tuple(angle.tolist())), ("gz", tuple(gz.tolist())),
                            ("natural_frequency", omega), ("gm", gm), ("_core", core)):  # fmt: skip
            object.__setattr__(self, name, value)

    def __reduce__(self) -> tuple[Any, ...]:
        return (type(self), (self.angle, self.gz, self.natural_frequency, self.gm))

    @classmethod
    def from_table(
        cls,
        angle: ArrayLike,
        gz: ArrayLike,
        *,
        natural_frequency: float | None = None,
        natural_period: float | None = None,
        gm: float | None = None,
        units: str = "rad",
    ) -> GzRestoring:
        """The restoring of a GZ table; the same as :meth:`rollmotion.Restoring.from_gz`.

        Parameters
        ----------
        angle : array_like
            Heel angles, strictly increasing from 0, at least 3 (rad, or deg with ``units``).
        gz : array_like
            The righting lever GZ (m) at each angle; gz[0] must be 0.
        natural_frequency : float, optional
            ωn (rad/s) of small roll motions; give this or ``natural_period``.
        natural_period : float, optional
            Tn = 2π/ωn (s).
        gm : float, optional
            The metacentric height (m); default: the curve's slope at 0 (m/rad).
        units : {"rad", "deg"}
            The unit of ``angle``.

        Returns
        -------
        GzRestoring

        Raises
        ------
        InvalidArgumentError
            A table that is not strictly increasing from 0, gz[0] != 0, non-finite values,
            fewer than 3 points, angles too unevenly spaced, unknown units, both or neither of
            ``natural_frequency`` and ``natural_period``, or ``gm`` <= 0.

        Warns
        -----
        RangeWarning
            With ``units="rad"``, a last angle beyond π (by more than 1 %): a table in degrees
            read as radians (pass ``units="deg"``). With ``units="deg"``, a last angle beyond
            180° (by more than 1 %), or below 3.17° (π·1.01: a table in radians passed as
            degrees).
        """
        if units not in ("rad", "deg"):
            raise InvalidArgumentError(f"units = {units!r}: must be 'rad' or 'deg'")
        if (natural_frequency is None) == (natural_period is None):
            raise InvalidArgumentError(
                "natural_frequency and natural_period: give exactly one (rad/s, or s)"
            )
        if natural_period is not None:
            period = real_number("natural_period", natural_period)
            if not (math.isfinite(period) and period > 0):
                raise InvalidArgumentError(
                    f"natural_period = {period!r}: must be finite and > 0 (s)"
                )
            omega = 2.0 * math.pi / period
        else:
            omega = real_number("natural_frequency", natural_frequency)
        angles = _vector("angle", angle)
        if units == "deg":
            angles = np.deg2rad(angles)
        levers = _vector("gz", gz)
        given = None if gm is None else real_number("gm", gm)
        core = _rollcore.CoreGzTable(angles, levers, omega, given)
        _check_scale(omega, core.gm, given is not None, levers, float(angles[-1]))
        if units == "rad" and angles[-1] > DEGREES_LIMIT:
            _warn_degrees(float(angles[-1]), None if given is not None else core.gm)
        if units == "deg":
            _warn_unlikely_degrees(float(np.rad2deg(angles[-1])))
        return cls(tuple(angles.tolist()), tuple(levers.tolist()), omega, core.gm)

    # -- moments -------------------------------------------------------------------------------
    def moment(self, x: ArrayLike) -> FloatArray:
        """R(x) = ωn²·GZ(x)/GM, elementwise.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The restoring moment per unit inertia (1/s², i.e. rad/s² per rad of
            GZ/GM); NaN where |x| is beyond the last angle.

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        return _evaluate(self._core.moment, x)

    def stiffness(self, x: ArrayLike) -> FloatArray:
        """R'(x), the derivative of the PCHIP moment, elementwise.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The stiffness (1/s² per rad); NaN where |x| is beyond the last angle.

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        return _evaluate(self._core.stiffness, x)

    def potential(self, x: ArrayLike) -> FloatArray:
        """V(x) = ∫0^x R: the energy per unit roll inertia needed to heel to x, elementwise.

        The exact integral of the cubic pieces (no quadrature).

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The potential (1/s²·rad², i.e. J per kg·m² of roll inertia); NaN where |x| is
            beyond the last angle.

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        return _evaluate(self._core.potential, x)

    def gz_at(self, x: ArrayLike) -> FloatArray:
        """The interpolated GZ at x: R(x)·GM/ωn², elementwise.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The righting lever (m); NaN where |x| is beyond the last angle.

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        return self.moment(x) / self._core.scale

    # -- properties ----------------------------------------------------------------------------
    @property
    def max_angle(self) -> float:
        """The table's last angle (rad): the moment is not defined beyond it."""
        return float(self._core.max_angle)

    @property
    def angle_of_vanishing_stability(self) -> float | None:
        """The first angle past upright where GZ returns to zero (rad); None when GZ stays
        positive to the end of the table; 0.0 when it is <= 0 at the first angle after 0.
        """
        return self._core.vanishing_stability_angle()

    @property
    def slopes(self) -> FloatArray:
        """The PCHIP slopes of GZ at the table's angles (m/rad)."""
        return np.asarray(self._core.slopes)

    # -- the polynomial of the analytic methods ------------------------------------------------
    def to_polynomial(
        self,
        max_angle: float | None = None,
        terms: tuple[str, ...] = ("c1", "c3", "c5"),
        *,
        tol: float = 0.1,
    ) -> PolynomialFit:
        """The polynomial restoring closest to this curve in least squares over [0, max_angle].

        Minimises ∫0^A (R_gz − Σ c_k x^k)² dx, integrated exactly by 8-point Gauss–Legendre
        quadrature on every table interval (the integrand is a polynomial of degree 10 on each),
        for the HPM series and other methods that need a polynomial.

        Parameters
        ----------
        max_angle : float, optional
            A (rad), in (0, self.max_angle]; default: the angle of vanishing stability, or the
            last angle when GZ stays positive (a curve with no range of stability, GZ <= 0 at
            the first angle, has no default: pass it).
        terms : tuple of str
            Any of "c1", "c3", "c5".
        tol : float
            The largest ``max_error`` relative to max |R_gz| over the range before a
            :class:`~rollmotion.ConvergenceWarning` is issued (0.1: 10 %), >= 0.

        Returns
        -------
        PolynomialFit
            ``(restoring, max_error, max_angle)``: the fitted :class:`rollmotion.Restoring`, its
            largest deviation over the range (1/s²) and the range's end.

        Raises
        ------
        InvalidArgumentError
            ``max_angle`` out of range (or not given for a curve with no range of stability),
            unknown or repeated terms, or ``tol`` not finite and >= 0.

        Warns
        -----
        ConvergenceWarning
            ``max_error`` beyond ``tol`` times the curve's largest moment on the range: the
            polynomial is not the curve (a straight line over a whole GZ curve, a quintic over
            one with several bends), and what is computed with it is not the ship's.
        """
        from .models import Restoring

        names = tuple(terms)
        if not names or len(set(names)) != len(names) or not set(names) <= _POLYNOMIAL_TERMS.keys():
            raise InvalidArgumentError(
                f"terms = {terms!r}: must be distinct names among 'c1', 'c3', 'c5'"
            )
        tolerance = real_number("tol", tol)
        if not (math.isfinite(tolerance) and tolerance >= 0):
            raise InvalidArgumentError(f"tol = {shown(tolerance)}: must be finite and >= 0")
        if max_angle is None:
            vanishing = self.angle_of_vanishing_stability
            if vanishing == 0.0:
                raise InvalidArgumentError(
                    f"max_angle = None: the default range ends at the angle of vanishing "
                    f"stability, 0 here (GZ = {self.gz[1]:.4g} m <= 0 at the first angle "
                    f"{self.angle[1]:.4g} rad: no range of stability); pass max_angle (rad)"
                )
            top = self.max_angle if vanishing is None else vanishing
        else:
            top = real_number("max_angle", max_angle)
        if not (0 < top <= self.max_angle):
            raise InvalidArgumentError(
                f"max_angle = {top!r}: must be in (0, {self.max_angle!r}] (rad), the table's range"
            )
        edges = np.array([a for a in self.angle if a < top] + [top])
        nodes, weights = np.polynomial.legendre.leggauss(8)
        half = np.diff(edges) / 2
        middle = (edges[1:] + edges[:-1]) / 2
        x = (middle[:, None] + half[:, None] * nodes[None, :]).ravel()
        w = (half[:, None] * weights[None, :]).ravel()
        powers = [_POLYNOMIAL_TERMS[n] for n in names]
        design = np.stack([x**p for p in powers], axis=1)
        root = np.sqrt(w)
        solution = np.linalg.lstsq(design * root[:, None], self.moment(x) * root, rcond=None)[0]
        coefficients = {"c1": 0.0, "c3": 0.0, "c5": 0.0}
        coefficients.update(zip(names, solution.tolist()))
        fitted = Restoring(**coefficients)
        max_error, peak = self._max_error(fitted, edges)
        if max_error > tolerance * peak:
            warnings.warn(
                f"to_polynomial: the fit of {', '.join(names)} over [0, {top:.4g}] rad is off "
                f"the GZ curve by up to {max_error:.4g} 1/s², {max_error / peak:.1%} of its "
                f"largest moment {peak:.4g} 1/s² (tol = {tolerance:g}); c1 = "
                f"{coefficients['c1']:.4g} 1/s² against the curve's R'(0) = "
                f"{float(self.stiffness(0.0)):.4g}: add terms or shorten max_angle",
                ConvergenceWarning,
                stacklevel=2,
            )
        return PolynomialFit(fitted, max_error, top)

    def _max_error(self, fitted: Restoring, edges: FloatArray) -> tuple[float, float]:
        """Max |R_gz − R_poly| on [edges[0], edges[-1]]: 64 samples per interval, the largest
        refined by a bounded scalar search around it; and max |R_gz| on the same samples.
        """
        from scipy.optimize import minimize_scalar

        fractions = np.linspace(0.0, 1.0, 65)
        samples = np.unique((edges[:-1, None] + np.diff(edges)[:, None] * fractions).ravel())
        samples = np.append(samples, edges[-1])

        def error(x: FloatArray) -> FloatArray:
            return np.abs(self.moment(x) - fitted.moment(x))

        values = error(samples)
        best = float(values.max())
        peak = float(np.max(np.abs(self.moment(samples))))
        for i in np.argsort(values)[-3:]:
            low, high = samples[max(i - 1, 0)], samples[min(i + 1, samples.size - 1)]
            if high > low:
                found = minimize_scalar(lambda x: -float(error(np.array([x]))[0]),
                                        bounds=(low, high), method="bounded",
                                        options={"xatol": 1e-12})  # fmt: skip
                best = max(best, -float(found.fun))
        return best, peak

    def __repr__(self) -> str:
        return (
            f"GzRestoring({len(self.angle)} angles to {math.degrees(self.max_angle):.4g} deg, "
            f"GM = {self.gm:.4g} m, natural_frequency = {self.natural_frequency:.4g} rad/s)"
        )
