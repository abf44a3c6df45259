"""The roll model family, as frozen and validated dataclasses.

.. math::

    x'' + D(x') + R(x, t) = F(t)

    D(v) = d_1 v + d_2 |v| v + d_3 v^3 + s_2 v^2

    R(x, t) = R_0(x) + a \\cos(\\omega_e t + \\varphi_e)\\, R_1(x), \\qquad
    R_0, R_1 = c_1 x + c_3 x^3 + c_5 x^5 \\ \\text{or}\\ \\frac{\\omega_n^2}{GM} GZ(x)

    F(t) = \\sum_k M_k \\cos(W_k t + \\varphi_k)

normalised by the roll inertia (I + A); angles in radians, time in seconds. ``s2`` is the
paper's "square" damping v², which is not dissipative (it pushes the same way whatever the sign
of v); ``d2`` is Bass and Haddara's physical quadratic damping |v|·v. R1 = R0 by default (the
Mathieu form R0·(1 + a·cos(ωe·t + φe)) of parametric roll).

Every part is checked when it is built, by the Rust core, whose messages name the field and the
value (``restoring.c3 = nan: must be finite``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Union

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _rollcore
from ._gz import GzRestoring, PolynomialFit
from ._validation import finite_float, float_array, real_number, shown
from .errors import InvalidArgumentError

if TYPE_CHECKING:
    from .ikeda import FittedDamping, IkedaDamping
    from .parametric import WaveRestoring

__all__ = [
    "COEFFICIENTS",
    "Damping",
    "GzRestoring",
    "Harmonic",
    "Harmonics",
    "Parametric",
    "PolynomialFit",
    "Restoring",
    "RestoringCurve",
    "RollModel",
]

#: The flat names of the polynomial, one-harmonic, Mathieu models, as used by
#: :meth:`RollModel.coefficients`, sweeps and fits.
COEFFICIENTS = ("d1", "d2", "d3", "s2", "c1", "c3", "c5", "amplitude", "frequency", "phase",
                "parametric_amplitude", "parametric_frequency", "parametric_phase")  # fmt: skip

FloatArray = NDArray[np.float64]


def _check_names(coefficients: dict[str, float]) -> None:
    """Refuses a name that is not one of :data:`COEFFICIENTS`."""
    unknown = sorted(set(coefficients) - set(COEFFICIENTS))
    if unknown:
        raise InvalidArgumentError(
            f"{unknown[0]} = {shown(coefficients[unknown[0]])}: not a coefficient name "
            f"(expected one of {', '.join(COEFFICIENTS)})"
        )


#: The flat names of the damping: linear, quadratic, cubic, square.
_DAMPING = ("d1", "d2", "d3", "s2")
_FORCING = ("amplitude", "frequency", "phase")
_PARAMETRIC = ("parametric_amplitude", "parametric_frequency", "parametric_phase")


def _real_fields(obj: Any, prefix: str) -> None:
    """Every init field of a dataclass converted to float (the core checks the values)."""
    for f in dataclasses.fields(obj):
        if f.init:
            object.__setattr__(obj, f.name, real_number(f"{prefix}.{f.name}", getattr(obj, f.name)))


class _Reduced:
    """Pickles a core-backed dataclass by its init fields, so that it is rebuilt (and checked)."""

    def __reduce__(self) -> tuple[Any, ...]:
        fields = dataclasses.fields(self)  # type: ignore[arg-type]
        return (type(self), tuple(getattr(self, f.name) for f in fields if f.init))


@dataclass(frozen=True)
class Damping(_Reduced):
    """Damping moment ``D(v) = linear·v + quadratic·|v|·v + cubic·v³ + square·v²``.

    Parameters
    ----------
    linear : float
        d1 (1/s): 2ζω for a linear oscillator.
    quadratic : float
        d2 (1/rad), Bass and Haddara's dissipative quadratic damping ``|v|·v``.
    cubic : float
        d3 (s/rad²), the cubic term ``v³``.
    square : float
        s2 (1/rad), the paper's ``v²`` (not dissipative; kept to reproduce its tables).

    Raises
    ------
    InvalidArgumentError
        A coefficient that is not a finite number (``damping.linear = nan: must be finite``).
    """

    linear: float = 0.0
    quadratic: float = 0.0
    cubic: float = 0.0
    square: float = 0.0
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CoreDamping = field(init=False)

    def __post_init__(self) -> None:
        _real_fields(self, "damping")
        core = _rollcore.CoreDamping(self.linear, self.quadratic, self.cubic, self.square)
        object.__setattr__(self, "_core", core)

    @classmethod
    def from_ikeda(
        cls,
        result: IkedaDamping,
        *,
        inertia: float | None = None,
        natural_frequency: float | None = None,
        gm: float | None = None,
        displacement: float | None = None,
        tol: float = 0.05,
    ) -> FittedDamping:
        """The damping fitted to a simplified Ikeda estimate: linear = B1/(I + A), quadratic =
        B2/(I + A) from B_eq = B1 + (8/3π)·ω·φa·B2, with the fit's error (``.fit_error``);
        (I + A) = ρg∇GM/ωn² unless ``inertia`` (kg·m²) is given. See
        :func:`rollmotion.ikeda.from_ikeda`.

        Parameters
        ----------
        result : IkedaDamping
            The estimate of :func:`rollmotion.ikeda.simplified`, at two or more amplitudes.
        inertia : float, optional
            The roll inertia I + A (kg·m²); by default ρg∇GM/ωn².
        natural_frequency : float, optional
            ωn (rad/s) for (I + A); by default the estimate's frequency.
        gm : float, optional
            The metacentric height GM (m) for (I + A); by default the ``gm`` given to
            :func:`~rollmotion.ikeda.simplified`.
        displacement : float, optional
            The displaced volume ∇ (m³) for (I + A); by default Cb·Lpp·B·d of the estimate.
        tol : float
            The fit's largest relative deviation from the estimate before a
            :class:`~rollmotion.ConvergenceWarning` is issued (0.05: 5 %), >= 0.

        Returns
        -------
        FittedDamping
            A :class:`Damping` with ``fit_error``, ``b1`` (N·m·s) and ``b2`` (N·m·s²).

        Raises
        ------
        InvalidArgumentError
            Not an IkedaDamping, more than one frequency or fewer than two amplitudes, or an
            inertia that cannot be formed (no ``gm``, or a value that is not finite and > 0).
        """
        from .ikeda import from_ikeda

        return from_ikeda(result, inertia=inertia, natural_frequency=natural_frequency, gm=gm,
                          displacement=displacement, tol=tol)  # fmt: skip

    def moment(self, v: ArrayLike) -> FloatArray:
        """D(v), elementwise.

        Parameters
        ----------
        v : array_like
            Roll velocities (rad/s).

        Returns
        -------
        ndarray
            The damping moment per unit inertia (rad/s²); inf or nan beyond 1e100 rad/s.

        Raises
        ------
        InvalidArgumentError
            ``v`` is not numeric.
        """
        v = float_array("v", v, ndim=None, finite=False)
        with np.errstate(over="ignore", invalid="ignore"):  # beyond 1e100 rad/s: inf or nan
            return np.asarray(
                v * (self.linear + self.quadratic * np.abs(v) + v * (self.square + self.cubic * v))
            )


@dataclass(frozen=True)
class Restoring(_Reduced):
    """Restoring moment ``R(x) = c1·x + c3·x³ + c5·x⁵`` (c3 < 0: a softening ship).

    Parameters
    ----------
    c1 : float
        The linear stiffness (1/s²): ω0² of the small-amplitude roll, ω0 in rad/s.
    c3 : float
        The cubic coefficient (1/(s²·rad²)); negative for a softening ship, which capsizes past
        the first positive root of R.
    c5 : float
        The quintic coefficient (1/(s²·rad⁴)).

    Raises
    ------
    InvalidArgumentError
        A coefficient that is not a finite number (``restoring.c3 = nan: must be finite``).
    """

    c1: float
    c3: float = 0.0
    c5: float = 0.0
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CorePolynomial = field(init=False)

    def __post_init__(self) -> None:
        _real_fields(self, "restoring")
        object.__setattr__(self, "_core", _rollcore.CorePolynomial(self.c1, self.c3, self.c5))

    @classmethod
    def from_gz(
        cls,
        angle: ArrayLike,
        gz: ArrayLike,
        *,
        natural_frequency: float | None = None,
        natural_period: float | None = None,
        gm: float | None = None,
        units: str = "rad",
    ) -> GzRestoring:
        """The restoring moment of a GZ curve: ``R(x) = ωn²·GZ(x)/GM``.

        GZ between the table's angles is the PCHIP interpolant (scipy's
        ``PchipInterpolator``) of the table extended as an odd function; the moment is not
        defined beyond the last angle (a run that gets there ends with ``OUT_OF_RANGE``).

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
            fewer than 3 points, angles too unevenly spaced (an interval below 1/4096 of the
            range), unknown units, both or neither of ``natural_frequency`` and
            ``natural_period``, ``gm`` <= 0 (or a curve whose slope at 0 is <= 0 and no ``gm``).

        Warns
        -----
        RangeWarning
            ``units="rad"`` and a last angle beyond 1.01·π rad: most likely a table in degrees
            (pass ``units="deg"``).

        Examples
        --------
        >>> import numpy as np, rollmotion as rm
        >>> angle = np.arange(0, 81, 10.0)
        >>> gz = [0, 0.18, 0.38, 0.55, 0.60, 0.50, 0.30, 0.05, -0.2]
        >>> ship = rm.Restoring.from_gz(angle, gz, natural_period=12.0, gm=1.0, units="deg")
        >>> round(float(np.degrees(ship.angle_of_vanishing_stability)), 2)
        72.0
        """
        return GzRestoring.from_table(
            angle, gz, natural_frequency=natural_frequency, natural_period=natural_period,
            gm=gm, units=units,
        )  # fmt: skip

    @staticmethod
    def gz_in_waves(
        angle: ArrayLike,
        crest: ArrayLike,
        trough: ArrayLike,
        *,
        natural_frequency: float | None = None,
        natural_period: float | None = None,
        gm: float | None = None,
        units: str = "rad",
    ) -> WaveRestoring:
        """R0 and R1 of a ship in longitudinal waves: ``ωn²/GM`` times the mean and half the
        difference of its GZ curves on a wave crest and in a trough (see
        :func:`rollmotion.parametric.gz_in_waves`, which documents the GM convention).

        Parameters
        ----------
        angle : array_like
            Heel angles, strictly increasing from 0 (rad, or deg with ``units``).
        crest, trough : array_like
            GZ (m) with the crest, and the trough, amidships.
        natural_frequency : float, optional
            ωn (rad/s) that goes with ``gm``; or ``natural_period``.
        natural_period : float, optional
            Tn = 2π/ωn (s).
        gm : float, optional
            The GM (m) that goes with ωn (calm water); default the mean curve's slope at 0.
        units : {"rad", "deg"}
            The unit of ``angle``.

        Returns
        -------
        rollmotion.parametric.WaveRestoring
            ``(restoring, variation)``, and ``.parametric(frequency)`` for the model.

        Raises
        ------
        InvalidArgumentError
            Curves of another length than ``angle``, or a table ``from_gz`` refuses.
        """
        from .parametric import gz_in_waves

        return gz_in_waves(angle, crest, trough, natural_frequency=natural_frequency,
                           natural_period=natural_period, gm=gm, units=units)  # fmt: skip

    def moment(self, x: ArrayLike) -> FloatArray:
        """R(x), elementwise.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The restoring moment per unit inertia (rad/s²).

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        x = float_array("x", x, ndim=None, finite=False)
        with np.errstate(over="ignore", invalid="ignore"):  # beyond 1e60 rad: inf or nan
            x2 = x * x
            return np.asarray(x * (self.c1 + x2 * (self.c3 + x2 * self.c5)))

    def stiffness(self, x: ArrayLike) -> FloatArray:
        """R'(x) = c1 + 3·c3·x² + 5·c5·x⁴, elementwise.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The stiffness (1/s² per rad); inf or nan beyond about 1e60 rad.

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        with np.errstate(over="ignore", invalid="ignore"):
            x2 = np.square(float_array("x", x, ndim=None, finite=False))
            return np.asarray(self.c1 + x2 * (3 * self.c3 + x2 * 5 * self.c5))

    def potential(self, x: ArrayLike) -> FloatArray:
        """V(x) = c1·x²/2 + c3·x⁴/4 + c5·x⁶/6, the energy per unit inertia to heel to x.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).

        Returns
        -------
        ndarray
            The potential (1/s²·rad²); inf or nan beyond about 1e50 rad.

        Raises
        ------
        InvalidArgumentError
            ``x`` is not numeric.
        """
        with np.errstate(over="ignore", invalid="ignore"):
            x2 = np.square(float_array("x", x, ndim=None, finite=False))
            return np.asarray(x2 * (self.c1 / 2 + x2 * (self.c3 / 4 + x2 * self.c5 / 6)))

    @property
    def max_angle(self) -> float:
        """inf: a polynomial is defined at every angle."""
        return math.inf

    @property
    def angle_of_vanishing_stability(self) -> float | None:
        """The first positive root of R (rad); None when R > 0 for every x > 0; 0.0 when
        c1 <= 0 (no range of stability).
        """
        return self._core.vanishing_stability_angle()


#: A restoring moment of either kind.
RestoringCurve = Union[Restoring, GzRestoring]  # noqa: UP007 (a runtime alias for py3.10)


@dataclass(frozen=True)
class Harmonic(_Reduced):
    """Regular beam-sea wave moment ``F(t) = amplitude·cos(frequency·t + phase)``.

    Parameters
    ----------
    amplitude : float
        M, the wave moment's amplitude per unit roll inertia (rad/s²).
    frequency : float
        W, the wave (encounter) frequency (rad/s), >= 0 (0 is a constant heeling moment).
    phase : float
        φ (rad).

    Raises
    ------
    InvalidArgumentError
        A field that is not a finite number, or a negative frequency.
    """

    amplitude: float
    frequency: float
    phase: float = 0.0
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CoreForcing = field(init=False)

    def __post_init__(self) -> None:
        _real_fields(self, "forcing")
        core = _rollcore.CoreForcing(np.array([self.amplitude]), np.array([self.frequency]),
                                     np.array([self.phase]))  # fmt: skip
        object.__setattr__(self, "_core", core)

    def moment(self, t: ArrayLike) -> FloatArray:
        """F(t), elementwise.

        Parameters
        ----------
        t : array_like
            Times (s).

        Returns
        -------
        ndarray
            The wave moment per unit inertia (rad/s²).

        Raises
        ------
        InvalidArgumentError
            ``t`` is not numeric.
        """
        t = float_array("t", t, ndim=None, finite=False)
        with np.errstate(over="ignore", invalid="ignore"):  # cos of inf: nan
            return np.asarray(self.amplitude * np.cos(self.frequency * t + self.phase))

    def __len__(self) -> int:
        return 1


def _components(name: str, value: Any, count: int | None) -> tuple[float, ...]:
    array = float_array(name, value, ndim=None, finite=False)
    if array.ndim == 0 and count is not None:
        array = np.full(count, float(array))
    if array.ndim != 1:
        raise InvalidArgumentError(f"{name}: must be 1-dimensional, has shape {array.shape}")
    return tuple(array.tolist())


@dataclass(frozen=True)
class Harmonics(_Reduced):
    """A wave moment of N components ``F(t) = Σ_k amplitude[k]·cos(frequency[k]·t + phase[k])``.

    In a sweep every trajectory shares the components; the integrators evaluate the sum from
    exact phasor recurrences (one complex product per component and half step), within 1e-12 of
    the direct sum of cosines.

    Parameters
    ----------
    amplitude : array_like (N,)
        M_k (rad/s²).
    frequency : array_like (N,)
        W_k (rad/s), each >= 0.
    phase : array_like (N,), optional
        φ_k (rad); zeros by default; a scalar is repeated.

    Raises
    ------
    InvalidArgumentError
        Arrays of different lengths, no component, a non-finite value or a negative frequency
        (the message names the component).
    """

    amplitude: tuple[float, ...]
    frequency: tuple[float, ...]
    phase: tuple[float, ...] | None = None
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CoreForcing = field(init=False)

    def __post_init__(self) -> None:
        amplitude = _components("forcing.amplitude", self.amplitude, None)
        frequency = _components("forcing.frequency", self.frequency, len(amplitude))
        phase = _components("forcing.phase", 0.0 if self.phase is None else self.phase,
                            len(amplitude))  # fmt: skip
        if not amplitude:
            raise InvalidArgumentError("forcing.amplitude: Harmonics needs at least one component")
        core = _rollcore.CoreForcing(np.array(amplitude), np.array(frequency), np.array(phase))
        for name, value in (("amplitude", amplitude), ("frequency", frequency),
                            ("phase", phase), ("_core", core)):  # fmt: skip
            object.__setattr__(self, name, value)

    @classmethod
    def from_harmonic(cls, harmonic: Harmonic) -> Harmonics:
        """The one-component sum of a :class:`Harmonic`.

        Parameters
        ----------
        harmonic : Harmonic
            The wave moment ``amplitude·cos(frequency·t + phase)`` (rad/s², rad/s, rad).

        Returns
        -------
        Harmonics
            ``Harmonics((amplitude,), (frequency,), (phase,))``.

        Raises
        ------
        InvalidArgumentError
            Not reached for a valid :class:`Harmonic` (its fields are already checked).
        """
        return cls((harmonic.amplitude,), (harmonic.frequency,), (harmonic.phase,))

    def __len__(self) -> int:
        return len(self.amplitude)

    def __getitem__(self, k: int) -> Harmonic:
        phase = self.phase or (0.0,) * len(self)
        return Harmonic(self.amplitude[k], self.frequency[k], phase[k])

    def moment(self, t: ArrayLike) -> FloatArray:
        """F(t) as the direct sum of the cosines, elementwise.

        Parameters
        ----------
        t : array_like
            Times (s).

        Returns
        -------
        ndarray
            The wave moment per unit inertia (rad/s²).

        Raises
        ------
        InvalidArgumentError
            ``t`` is not numeric.
        """
        t = float_array("t", t, ndim=None, finite=False)
        m, w = np.asarray(self.amplitude), np.asarray(self.frequency)
        p = np.asarray(self.phase)
        with np.errstate(over="ignore", invalid="ignore"):
            return np.asarray(np.sum(m * np.cos(np.multiply.outer(t, w) + p), axis=-1))


@dataclass(frozen=True)
class Parametric(_Reduced):
    """The restoring that varies in time: ``R(x, t) = R0(x) + a·cos(ωe·t + φe)·R1(x)``.

    Parameters
    ----------
    amplitude : float
        a: with R1 = R0 the relative amplitude h of the Mathieu form R0·(1 + h·cos(ωe·t + φe));
        with a separate R1 its scale (1 for GZ in waves).
    frequency : float
        ωe (rad/s), >= 0: the frequency of encounter of the waves that modulate the restoring.
    phase : float
        φe (rad).
    restoring : Restoring or GzRestoring, optional
        R1 (None: R1 = R0). For GZ in longitudinal waves: R0 the mean of the crest and trough
        curves, R1 half their difference, amplitude 1.

    Raises
    ------
    InvalidArgumentError
        A value that is not finite, a negative frequency, or a restoring of another type.
    """

    amplitude: float
    frequency: float
    phase: float = 0.0
    restoring: Restoring | GzRestoring | None = None
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CoreParametric = field(init=False)

    def __post_init__(self) -> None:
        for name in ("amplitude", "frequency", "phase"):
            value = real_number(f"parametric.{name}", getattr(self, name))
            object.__setattr__(self, name, value)
        r1 = self.restoring
        if r1 is not None and not isinstance(r1, (Restoring, GzRestoring)):
            raise InvalidArgumentError(
                f"parametric.restoring = {r1!r}: must be a rollmotion.Restoring, a GzRestoring "
                "(Restoring.from_gz) or None (R1 = R0)"
            )
        core = _rollcore.CoreParametric(self.amplitude, self.frequency, self.phase,
                                        None if r1 is None else r1._core)  # fmt: skip
        object.__setattr__(self, "_core", core)


def _restoring_description(r: Restoring | GzRestoring) -> dict[str, Any]:
    if isinstance(r, Restoring):
        return {"kind": "polynomial", "c1": r.c1, "c3": r.c3, "c5": r.c5}
    return {"kind": "gz", "angle": list(r.angle), "gz": list(r.gz),
            "natural_frequency": r.natural_frequency, "gm": r.gm}  # fmt: skip


def _described(
    where: str, d: Any, required: tuple[str, ...], optional: tuple[str, ...] = ()
) -> dict[str, Any]:
    """``d``, a part of a :meth:`RollModel.to_dict` description, checked to be a mapping with
    every ``required`` key and no key beyond ``optional`` (a misspelt key would otherwise be
    a bare TypeError, or be dropped).
    """
    if not isinstance(d, Mapping):
        raise InvalidArgumentError(f"{where} = {shown(d)}: must be a dict (as to_dict writes it)")
    known = (*required, *optional)
    unknown = [k for k in d if k not in known]
    if unknown:
        raise InvalidArgumentError(
            f"{where}: unknown key {unknown[0]!r} (its keys are {', '.join(known)})"
        )
    missing = [k for k in required if k not in d]
    if missing:
        raise InvalidArgumentError(f"{where}: the key {missing[0]!r} is missing")
    return dict(d)


def _restoring_from(d: Any, where: str) -> Restoring | GzRestoring:
    kind = d.get("kind", "polynomial") if isinstance(d, Mapping) else None
    if kind == "gz":
        d = _described(where, d, ("kind", "angle", "gz", "natural_frequency", "gm"))
        return GzRestoring(tuple(d["angle"]), tuple(d["gz"]), d["natural_frequency"], d["gm"])
    if kind is not None and kind != "polynomial":
        raise InvalidArgumentError(f"{where}['kind'] = {shown(kind)}: 'polynomial' or 'gz'")
    d = _described(where, d, ("c1",), ("kind", "c3", "c5"))
    return Restoring(d["c1"], d.get("c3", 0.0), d.get("c5", 0.0))


@dataclass(frozen=True)
class RollModel(_Reduced):
    """``x'' + D(x') + R(x, t) = F(t)``: one degree of freedom, normalised by the roll inertia.

    ``R(x, t) = R0(x) + a·cos(ωe·t + φe)·R1(x)``. Angles in rad, time in s, moments per unit
    roll inertia (rad/s²).

    Parameters
    ----------
    damping : Damping
        D(v); no damping by default.
    restoring : Restoring or GzRestoring
        R0(x), the still-water restoring moment; ``Restoring(c1=1.0)`` by default.
    forcing : Harmonic or Harmonics or None
        F(t), a wave moment of one or N components; None for a free (decay) motion.
    parametric : Parametric or None
        The time-varying restoring a·cos(ωe·t + φe)·R1(x); None in still water.

    Raises
    ------
    InvalidArgumentError
        A field of the wrong type.

    Examples
    --------
    >>> import rollmotion as rm
    >>> model = rm.RollModel(rm.Damping(linear=0.04, quadratic=0.004),
    ...                      rm.Restoring(c1=0.3948, c3=-0.2))
    >>> round(model.angle_of_vanishing_stability, 4)
    1.405
    """

    damping: Damping = field(default_factory=Damping)
    restoring: Restoring | GzRestoring = field(default_factory=lambda: Restoring(c1=1.0))
    forcing: Harmonic | Harmonics | None = None
    parametric: Parametric | None = None
    if TYPE_CHECKING:  # set in __post_init__; not a field (not compared, not described)
        _core: _rollcore.CoreModel = field(init=False)

    def __post_init__(self) -> None:
        checks: tuple[tuple[str, Any, tuple[type, ...], str], ...] = (
            ("damping", self.damping, (Damping,), "a rollmotion.Damping"),
            ("restoring", self.restoring, (Restoring, GzRestoring),
             "a rollmotion.Restoring or a GzRestoring (Restoring.from_gz)"),
            ("forcing", self.forcing, (Harmonic, Harmonics, type(None)),
             "a rollmotion.Harmonic, a Harmonics or None"),
            ("parametric", self.parametric, (Parametric, type(None)),
             "a rollmotion.Parametric or None"),
        )  # fmt: skip
        for name, value, kinds, text in checks:
            if not isinstance(value, kinds):
                raise InvalidArgumentError(f"{name} = {value!r}: must be {text}")
        core = _rollcore.CoreModel(
            self.damping._core,
            self.restoring._core,
            None if self.parametric is None else self.parametric._core,
            None if self.forcing is None else self.forcing._core,
        )
        object.__setattr__(self, "_core", core)

    # -- moments -------------------------------------------------------------------------------
    def damping_moment(self, v: ArrayLike) -> FloatArray:
        """D(v), elementwise (see :meth:`Damping.moment`).

        Parameters
        ----------
        v : array_like
            Roll velocities (rad/s).

        Returns
        -------
        ndarray
            The damping moment per unit inertia (rad/s²).
        """
        return self.damping.moment(v)

    def restoring_moment(self, x: ArrayLike, t: ArrayLike | None = None) -> FloatArray:
        """R0(x) (still water), or R(x, t) with the parametric term at times ``t``.

        Parameters
        ----------
        x : array_like
            Roll angles (rad).
        t : array_like, optional
            Times (s); None: the still-water R0(x).

        Returns
        -------
        ndarray
            The restoring moment per unit inertia (rad/s²).
        """
        r0 = self.restoring.moment(x)
        p = self.parametric
        if t is None or p is None:
            return r0
        times = float_array("t", t, ndim=None, finite=False)
        r1 = r0 if p.restoring is None else p.restoring.moment(x)
        with np.errstate(over="ignore", invalid="ignore"):
            q = p.amplitude * np.cos(p.frequency * times + p.phase)
            return np.asarray(r0 + q * r1)

    def forcing_moment(self, t: ArrayLike) -> FloatArray:
        """F(t), elementwise (zeros without forcing), the cosines evaluated directly.

        Parameters
        ----------
        t : array_like
            Times (s).

        Returns
        -------
        ndarray
            The wave moment per unit inertia (rad/s²).
        """
        if self.forcing is None:
            return np.zeros_like(float_array("t", t, ndim=None, finite=False))
        return self.forcing.moment(t)

    def acceleration(self, t: ArrayLike, x: ArrayLike, v: ArrayLike) -> FloatArray:
        """The roll acceleration x'' = F(t) - D(v) - R(x, t), elementwise.

        Parameters
        ----------
        t : array_like
            Times (s).
        x : array_like
            Roll angles (rad).
        v : array_like
            Roll velocities (rad/s).

        Returns
        -------
        ndarray
            The roll acceleration (rad/s²).
        """
        f, d, r = self.forcing_moment(t), self.damping_moment(v), self.restoring_moment(x, t)
        with np.errstate(over="ignore", invalid="ignore"):
            return np.asarray(f - d - r)

    @property
    def angle_of_vanishing_stability(self) -> float | None:
        """The first positive root of R0 (radians), where the restoring moment returns to zero;
        None when R0 > 0 for every x > 0 (for a table: up to its last angle), and 0.0 when
        R0 <= 0 just past upright (no range of stability).
        """
        return self._core.vanishing_stability_angle()

    @property
    def max_angle(self) -> float:
        """The largest |x| at which R is defined (rad): a GZ table's last angle, else inf."""
        return float(self._core.max_angle)

    @property
    def natural_frequency(self) -> float:
        """ω0 = √R0'(0) (rad/s) of the linearised model (√c1 for a polynomial); NaN when
        R0'(0) <= 0.
        """
        stiffness = float(self.restoring.stiffness(0.0))
        return math.sqrt(stiffness) if stiffness > 0 else math.nan

    # -- flat coefficients ---------------------------------------------------------------------
    def coefficients(self) -> dict[str, float]:
        """The flat coefficients d1, d2, d3, s2, c1, c3, c5 (and the forcing's and the Mathieu
        term's, when there are), the names that sweeps and fits use.

        Raises
        ------
        InvalidArgumentError
            A model that flat names cannot describe: a GZ table, several wave components, or a
            parametric term with its own R1 (use :meth:`to_dict`).
        """
        reason = self._not_flat()
        if reason is not None:
            raise InvalidArgumentError(reason)
        d, r, f, p = self.damping, self.restoring, self.forcing, self.parametric
        assert isinstance(r, Restoring)  # for mypy: _not_flat checked it
        out = {
            "d1": d.linear, "d2": d.quadratic, "d3": d.cubic, "s2": d.square,
            "c1": r.c1, "c3": r.c3, "c5": r.c5,
        }  # fmt: skip
        if f is not None:
            h = f if isinstance(f, Harmonic) else f[0]
            out.update(amplitude=h.amplitude, frequency=h.frequency, phase=h.phase)
        if p is not None:
            out.update(parametric_amplitude=p.amplitude, parametric_frequency=p.frequency,
                       parametric_phase=p.phase)  # fmt: skip
        return out

    def _not_flat(self) -> str | None:
        """Why flat names cannot describe the model (None when they can)."""
        f, p = self.forcing, self.parametric
        if not isinstance(self.restoring, Restoring):
            return ("model.restoring: a GZ table has no flat coefficients (use model.to_dict(), "
                    "or restoring.to_polynomial())")  # fmt: skip
        if f is not None and len(f) != 1:
            return (f"model.forcing: {len(f)} wave components have no flat coefficients (use "
                    "model.to_dict())")  # fmt: skip
        if p is not None and p.restoring is not None:
            return ("model.parametric: a parametric term with its own restoring has no flat "
                    "coefficients (use model.to_dict())")  # fmt: skip
        return None

    @classmethod
    def from_coefficients(cls, **coefficients: float) -> RollModel:
        """A model from flat coefficients (see :data:`COEFFICIENTS`); missing ones are zero.

        A forcing exists when ``amplitude`` and ``frequency`` are both given (``phase`` is
        optional), a Mathieu term when ``parametric_amplitude`` and ``parametric_frequency``
        are (``parametric_phase`` optional); one of a pair alone, or a phase alone, is refused
        rather than completed with a zero (a lone amplitude would be a constant heeling moment).

        Parameters
        ----------
        **coefficients : float
            Any of d1 (1/s), d2 and s2 (1/rad), d3 (s/rad²), c1 (1/s²), c3 (1/(s²·rad²)),
            c5 (1/(s²·rad⁴)), amplitude (rad/s²), frequency (rad/s) and phase (rad);
            parametric_amplitude (1), parametric_frequency (rad/s) and parametric_phase (rad).

        Returns
        -------
        RollModel

        Raises
        ------
        InvalidArgumentError
            An unknown name, a value that is not a finite number (named by its flat name), or
            an incomplete forcing or parametric term.
        """
        _check_names(coefficients)
        c = dict.fromkeys(COEFFICIENTS, 0.0)
        c.update({name: finite_float(name, value) for name, value in coefficients.items()})
        terms = []
        for names, what in ((_FORCING, "a forcing"), (_PARAMETRIC, "a parametric term")):
            given = [name for name in names if name in coefficients]
            missing = [name for name in names[:2] if name not in coefficients]
            if given and missing:
                raise InvalidArgumentError(
                    f"{given[0]} = {shown(coefficients[given[0]])}: {what} needs {names[0]} and "
                    f"{names[1]} together ({names[2]} is optional); {' and '.join(missing)} "
                    "missing"
                )
            terms.append(bool(given))
        forcing = Harmonic(c["amplitude"], c["frequency"], c["phase"]) if terms[0] else None
        parametric = None
        if terms[1]:
            parametric = Parametric(c["parametric_amplitude"], c["parametric_frequency"],
                                    c["parametric_phase"])  # fmt: skip
        return cls(
            Damping(c["d1"], c["d2"], c["d3"], c["s2"]),
            Restoring(c["c1"], c["c3"], c["c5"]),
            forcing,
            parametric,
        )

    def replace(self, **coefficients: float) -> RollModel:
        """A copy with some flat coefficients changed, e.g. ``model.replace(d2=0.01)``.

        Every value is validated (a finite number, named by its flat name). On a model without
        forcing, ``amplitude`` and ``frequency`` together add one; a forcing field alone
        (``phase=...``) is refused with the way to add a forcing; likewise for the parametric
        term. The damping (d1, d2, d3, s2) can be changed on every model, a GZ-table ship's too.

        Parameters
        ----------
        **coefficients : float
            Flat coefficients to change, as for :meth:`from_coefficients`.

        Returns
        -------
        RollModel

        Raises
        ------
        InvalidArgumentError
            An unknown name, a bad value, a name other than the damping's on a model that flat
            names cannot describe (a GZ table, several wave components: use
            ``dataclasses.replace``), or a forcing field on a model without forcing.
        """
        for names, present, how in (
            (_FORCING, self.forcing is not None,
             "model.replace(amplitude=..., frequency=..., phase=...) or dataclasses.replace("
             "model, forcing=rm.Harmonic(amplitude, frequency, phase))"),
            (_PARAMETRIC, self.parametric is not None,
             "model.replace(parametric_amplitude=..., parametric_frequency=...) or "
             "dataclasses.replace(model, parametric=rm.Parametric(amplitude, frequency))"),
        ):  # fmt: skip
            given = [name for name in names if name in coefficients]
            if not present and given and not set(names[:2]) <= set(given):
                for name in given:
                    finite_float(name, coefficients[name])
                raise InvalidArgumentError(
                    f"{given[0]} = {shown(coefficients[given[0]])}: the model has no "
                    f"{'forcing' if names is _FORCING else 'parametric term'} to change; add "
                    f"one with {how}"
                )
        _check_names(coefficients)
        if self._not_flat() is not None and set(coefficients) <= set(_DAMPING):
            d = self.damping
            c = {"d1": d.linear, "d2": d.quadratic, "d3": d.cubic, "s2": d.square}
            c.update({name: finite_float(name, value) for name, value in coefficients.items()})
            damping = Damping(linear=c["d1"], quadratic=c["d2"], cubic=c["d3"], square=c["s2"])
            return dataclasses.replace(self, damping=damping)
        return RollModel.from_coefficients(**{**self.coefficients(), **coefficients})

    # -- a complete description ----------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Every value of the model as plain JSON-able data (floats exact under ``json``), so
        that a store can fingerprint it and :meth:`from_dict` rebuild it.
        """
        d, f, p = self.damping, self.forcing, self.parametric
        forcing = None
        if f is not None:
            h = f if isinstance(f, Harmonics) else Harmonics.from_harmonic(f)
            forcing = {"kind": "harmonic" if isinstance(f, Harmonic) else "harmonics",
                       "amplitude": list(h.amplitude), "frequency": list(h.frequency),
                       "phase": list(h.phase or ())}  # fmt: skip
        parametric = None
        if p is not None:
            parametric = {"amplitude": p.amplitude, "frequency": p.frequency, "phase": p.phase,
                          "restoring": None if p.restoring is None
                          else _restoring_description(p.restoring)}  # fmt: skip
        return {
            "damping": {"linear": d.linear, "quadratic": d.quadratic, "cubic": d.cubic,
                        "square": d.square},
            "restoring": _restoring_description(self.restoring),
            "forcing": forcing,
            "parametric": parametric,
        }  # fmt: skip

    @classmethod
    def from_dict(cls, description: dict[str, Any]) -> RollModel:
        """The model that :meth:`to_dict` described.

        Parameters
        ----------
        description : dict
            ``{"damping": {...}, "restoring": {...}, "forcing": {...} or None,
            "parametric": {...} or None}`` as :meth:`to_dict` writes it: damping coefficients
            ``linear`` (1/s), ``quadratic`` (1/rad), ``cubic`` (s/rad²), ``square`` (1/rad);
            a polynomial or GZ-table restoring; forcing amplitudes (rad/s²), frequencies
            (rad/s) and phases (rad); the parametric amplitude (-), frequency (rad/s), phase
            (rad) and optional R1.

        Returns
        -------
        RollModel

        Raises
        ------
        InvalidArgumentError
            A value that is not valid for its part of the model; a part that is not a dict, a
            required part (``damping``, ``restoring``) or field missing, or a key it does not
            have (named, with the keys it has).
        """
        top = _described("description", description, ("damping", "restoring"),
                         ("forcing", "parametric"))  # fmt: skip
        forcing: Harmonic | Harmonics | None = None
        if top.get("forcing") is not None:
            f = _described("description['forcing']", top["forcing"],
                           ("amplitude", "frequency", "phase"), ("kind",))  # fmt: skip
            forcing = Harmonics(tuple(f["amplitude"]), tuple(f["frequency"]), tuple(f["phase"]))
            if f.get("kind") == "harmonic":
                forcing = forcing[0]
        parametric = None
        if top.get("parametric") is not None:
            p = _described("description['parametric']", top["parametric"],
                           ("amplitude", "frequency", "phase"), ("restoring",))  # fmt: skip
            r1 = None
            if p.get("restoring") is not None:
                r1 = _restoring_from(p["restoring"], "description['parametric']['restoring']")
            parametric = Parametric(p["amplitude"], p["frequency"], p["phase"], r1)
        damping = _described("description['damping']", top["damping"], (),
                             ("linear", "quadratic", "cubic", "square"))  # fmt: skip
        restoring = _restoring_from(top["restoring"], "description['restoring']")
        return cls(Damping(**damping), restoring, forcing, parametric)
