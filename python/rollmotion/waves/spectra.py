"""Wave spectra: one-sided densities S(ω) over angular frequency.

.. math::

    m_n = \\int_0^\\infty \\omega^n S(\\omega)\\,d\\omega, \\qquad
    H_s = 4\\sqrt{m_0}, \\quad T_z = 2\\pi\\sqrt{m_0/m_2}, \\quad T_1 = 2\\pi m_0/m_1

ω in rad/s and S(ω) in m²·s/rad (m² per rad/s), both sampled on a grid; every moment is the
trapezoidal integral over that grid. A spectrum of :func:`pierson_moskowitz` or :func:`jonswap`
also carries its closed-form ω⁻⁵ tail beyond the grid, whose integral its moments add (a PM's
tail beyond the default grid's 6·ωp holds 0.1 % of m0, but 3.5 % of m2, which sets Tz); what
is realised (:func:`beam_sea`, the seaway's components) is the grid alone. A grid that does not
hold the spectrum is flagged with a :class:`~rollmotion.RangeWarning` when it is built.
"""

from __future__ import annotations

import dataclasses
import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import finite_array, finite_float, first_bad, index_text, integer, real, shown
from ..errors import InvalidArgumentError, OutputTooLargeError, RangeWarning

if TYPE_CHECKING:
    import pandas
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "DEFAULT_POINTS",
    "MAX_POINTS",
    "Spectrum",
    "default_frequencies",
    "dnv_gamma",
    "jonswap",
    "pierson_moskowitz",
]

FloatArray = NDArray[np.float64]

#: Points of the default frequency grid, enough to resolve a JONSWAP peak of γ = 7.
DEFAULT_POINTS = 2000
# the default grid spans [0.3, 6]·ωp: below 0.3·ωp the PM density is below 1e-40 of its peak;
# above 6·ωp lies 0.1 % of m0 (the ω⁻⁵ tail: 1.25·(ωp/ω)⁴ of m0), so Hs is within 0.05 %
_GRID = (0.3, 6.0)
# a spectrum whose Hs over its grid is off the nominal Hs by more than this is flagged
_HS_TOLERANCE = 0.01
# beyond a grid's end where JONSWAP's peak factor γ^exp(...) is 1 within this, the density is
# A_γ·S_PM and its tail has a closed form (at 6·ωp the exponent is −1543: exactly 1)
_PEAK_FACTOR_ONE = 1e-15
# DNV's normalising factor A_γ = 1 − 0.287·ln γ is > 0 for γ below this (e^(1/0.287) ≈ 32.6)
_GAMMA_MAX = math.exp(1.0 / 0.287)
#: The most points :func:`default_frequencies` makes (80 MB of float64; the default is 2000).
MAX_POINTS = 10_000_000
# the smallest normal float and the log of the largest: a moment outside is computed in logs
_TINY = float(np.finfo(np.float64).tiny)
_LOG_MAX = math.log(float(np.finfo(np.float64).max))
# a parametric density beyond this (an eighth of the largest float) is refused as an overflow
_DENSITY_MAX = float(np.finfo(np.float64).max) / 8.0


def default_frequencies(tp: float, points: int = DEFAULT_POINTS) -> FloatArray:
    """The default grid of a spectrum peaked at 2π/tp: ``points`` uniform angular frequencies
    over [0.3, 6]·ωp (rad/s), which hold all but 0.1 % of a JONSWAP's or PM's m0.

    Parameters
    ----------
    tp : float
        The peak period Tp (s), > 0.
    points : int
        The number of frequencies, from 2 to ``waves.spectra.MAX_POINTS`` (10⁷).

    Returns
    -------
    ndarray
        Angular frequencies (rad/s).

    Raises
    ------
    InvalidArgumentError
        ``tp`` not a finite number > 0 (or so small that 2π/tp overflows), ``points`` not an
        integer >= 2.
    OutputTooLargeError
        ``points`` above ``waves.spectra.MAX_POINTS``, refused before anything is allocated.
    """
    period = finite_float("tp", tp)
    count = integer("points", points, low=2)
    if count > MAX_POINTS:
        raise OutputTooLargeError(
            f"points = {shown(count)}: a grid of {shown(8 * count)} bytes; at most "
            f"{MAX_POINTS} points (a spectrum needs a few thousand)"
        )
    if period <= 0 or not math.isfinite(_GRID[1] * 2.0 * math.pi / period):
        raise InvalidArgumentError(
            f"tp = {shown(period)}: must be a finite period > 0 (s), with 6·2π/tp within the "
            "range of a float"
        )
    wp = 2.0 * math.pi / period
    return np.linspace(_GRID[0] * wp, _GRID[1] * wp, count)


@dataclass(frozen=True, eq=False)
class Spectrum:
    """A one-sided spectral density on a grid of angular frequencies.

    Parameters
    ----------
    frequency : array_like
        Angular frequencies ω (rad/s), strictly increasing, >= 0; at least 2.
    density : array_like
        S(ω) >= 0 at those frequencies, in ``unit`` (m²·s/rad for a wave elevation).
    quantity, unit : str
        What the density is of and its unit, for labels ("wave elevation", "m²·s/rad").
    parameters : dict
        How it was built (Hs, Tp, γ), for reference; not used in any computation. Names (str)
        to finite numbers (kept as float), strings or bools, so that a sweep store can key on
        them.
    tail : (float, float), optional
        (C, B) of the density S(ω) = C·ω⁻⁵·exp(−B·ω⁻⁴) beyond the grid's last frequency
        (C in m²·s⁻⁴, B in s⁻⁴ for a wave elevation), whose exact integral the moments add
        (see :meth:`moment`); C >= 0 and B > 0, finite. Set by :func:`pierson_moskowitz` and
        :func:`jonswap`; kept by ``dataclasses.replace`` (give ``tail=None`` with arrays that do
        not continue as that form). Not part of a sweep store's identity: what a seaway
        realises is the grid alone.

    Raises
    ------
    InvalidArgumentError
        Arrays of different lengths, fewer than 2 points, a non-finite or negative value,
        frequencies not strictly increasing, a variance ∫S dω beyond the range of a float,
        ``quantity`` or ``unit`` not a string, ``parameters`` not a mapping of names to
        finite numbers, strings or bools, a ``tail`` that is not None or a pair (C >= 0,
        B > 0) of finite numbers.

    Notes
    -----
    Between grid points the density is linear; the moments are trapezoidal sums of ωⁿ·S over
    the grid. A spectrum made by :func:`pierson_moskowitz` or :func:`jonswap` adds to them the
    exact integral of its closed form beyond the grid's last frequency (see :meth:`moment`);
    one built from arrays has only its grid. The arrays are copies of those given, read-only.
    """

    frequency: FloatArray
    density: FloatArray
    quantity: str = "wave elevation"
    unit: str = "m²·s/rad"
    parameters: dict[str, float | str | bool] = field(default_factory=dict)
    # left out of a sweep store's identity (rollmotion._store.canonical): the arrays alone
    # decide what is realised; keyword-only, so that Excitation's positional `wave` stays where
    # it was
    tail: tuple[float, float] | None = field(default=None, repr=False, kw_only=True,
                                             metadata={"identity": False})  # fmt: skip

    def __post_init__(self) -> None:
        w = finite_array("frequency", self.frequency)
        s = finite_array("density", self.density)
        if len(w) != len(s):
            raise InvalidArgumentError(
                f"density has {len(s)} values: must have one per frequency ({len(w)})"
            )
        if len(w) < 2:
            raise InvalidArgumentError(f"frequency has {len(w)} values: needs at least 2")
        if w[0] < 0:
            raise InvalidArgumentError(f"frequency[0] = {w[0]}: must be >= 0 (rad/s)")
        steps = np.flatnonzero(np.diff(w) <= 0)
        if steps.size:
            i = int(steps[0]) + 1
            raise InvalidArgumentError(
                f"frequency[{i}] = {w[i]}: must be strictly increasing "
                f"(frequency[{i - 1}] = {w[i - 1]})"
            )
        negative = np.flatnonzero(s < 0)
        if negative.size:
            i = int(negative[0])
            raise InvalidArgumentError(f"density[{i}] = {s[i]}: must be >= 0")
        for name in ("quantity", "unit"):
            if not isinstance(getattr(self, name), str):
                raise InvalidArgumentError(
                    f"{name} = {shown(getattr(self, name))}: must be a string (a label)"
                )
        variance_overflow("density", w, s)
        parameters = _parameters(self.parameters)
        # copies: freezing the caller's arrays, or a view whose base can still change, would not
        w, s = w.copy(), s.copy()
        w.setflags(write=False)
        s.setflags(write=False)
        object.__setattr__(self, "frequency", w)
        object.__setattr__(self, "density", s)
        object.__setattr__(self, "parameters", parameters)
        object.__setattr__(self, "tail", _checked_tail(self.tail))

    # -- constructors --------------------------------------------------------------------------
    @classmethod
    def from_arrays(
        cls,
        frequency: ArrayLike,
        density: ArrayLike,
        *,
        units: Literal["rad/s", "Hz"] = "rad/s",
    ) -> Spectrum:
        """A wave spectrum from arrays, as MHKiT, wavespectra or a buoy give them.

        Parameters
        ----------
        frequency : array_like
            Angular frequency ω (rad/s) or frequency f (Hz), strictly increasing.
        density : array_like
            S(ω) in m²·s/rad, or S(f) in m²/Hz.
        units : {"rad/s", "Hz"}
            With "Hz", ω = 2π·f and S(ω) = S(f)/(2π), so that every moment of order 0 is kept:
            S(ω)·dω = S(f)·df. (Moments of order n scale by (2π)ⁿ, as ωⁿ = (2π f)ⁿ.)

        Returns
        -------
        Spectrum

        Raises
        ------
        InvalidArgumentError
            Unknown ``units``, or arrays that :class:`Spectrum` refuses.
        """
        w = finite_array("frequency", frequency)
        s = finite_array("density", density)
        if units == "Hz":
            with np.errstate(over="ignore"):
                omega = 2.0 * math.pi * w
            index = first_bad(~np.isfinite(omega))
            if index is not None:
                raise InvalidArgumentError(
                    f"frequency{index_text(index)} = {shown(w[index])} Hz: ω = 2π·f overflows "
                    "a float"
                )
            w, s = omega, s / (2.0 * math.pi)
        elif units != "rad/s":
            raise InvalidArgumentError(f"units = {shown(units)}: must be 'rad/s' or 'Hz'")
        return cls(w, s)

    def to_arrays(self, units: Literal["rad/s", "Hz"] = "rad/s") -> tuple[FloatArray, FloatArray]:
        """(frequency, density) in rad/s and m²·s/rad, or in Hz and m²/Hz (the inverse of
        :meth:`from_arrays`).

        Parameters
        ----------
        units : {"rad/s", "Hz"}
            The frequency unit of the result.

        Returns
        -------
        frequency, density : ndarray

        Raises
        ------
        InvalidArgumentError
            ``units`` is neither "rad/s" nor "Hz".
        """
        if units == "Hz":
            with np.errstate(over="ignore"):
                density = self.density * (2.0 * math.pi)
            if not np.all(np.isfinite(density)):
                raise InvalidArgumentError(
                    f"units = 'Hz': S(f) = 2π·S(ω) overflows a float (max S(ω) = "
                    f"{shown(float(self.density.max()))})"
                )
            return self.frequency / (2.0 * math.pi), density
        if units != "rad/s":
            raise InvalidArgumentError(f"units = {shown(units)}: must be 'rad/s' or 'Hz'")
        return self.frequency.copy(), self.density.copy()

    # -- moments and periods -------------------------------------------------------------------
    def moment(self, n: float) -> float:
        """m_n = ∫ ωⁿ·S(ω) dω, in the density's unit × (rad/s)ⁿ⁺¹: the trapezoidal sum over the
        grid, plus, for a spectrum of :func:`pierson_moskowitz` or :func:`jonswap`, the exact
        integral of its ω⁻⁵ tail beyond the grid's last frequency ω_c.

        .. math:: \\int_{\\omega_c}^\\infty \\omega^n C\\,\\omega^{-5} e^{-B\\omega^{-4}}\\,d\\omega
                  = \\tfrac{C}{4} B^{(n-4)/4}\\, \\gamma\\!\\left(1 - \\tfrac{n}{4},\\,
                  B\\,\\omega_c^{-4}\\right),
                  \\qquad C = \\tfrac{5}{16} A_\\gamma H_s^2 \\omega_p^4,
                  \\quad B = \\tfrac{5}{4}\\omega_p^4

        γ(a, x) the lower incomplete gamma function. Beyond ω_c a JONSWAP is A_γ·S_PM exactly
        (its peak factor is 1 there to 1e-15; on a grid ending closer to ωp no tail is added).
        With the default grid's tail, beyond 6·ωp, m0 gains 0.1 %, m1 0.6 % and m2 3.6 % for a
        PM (2.8 % for a JONSWAP of γ = 3.3), which lengthened Tz by 1.4 to 1.7 % without it. The
        moments of order n >= 4 of such a spectrum are infinite (the ω⁻⁵ tail), and returned
        as inf. What a seaway realises is the grid alone: an :class:`Excitation` built on the
        grid, whose moments have no tail.

        A moment whose terms overflow or fall below the normal range of a float (a grid at
        1e200 rad/s, a Tp of 1e300 s) is summed in logarithms (to about 1e-13, relative), and
        the periods :attr:`tz` and :attr:`t1` are ratios of such sums: they are finite whenever
        the period is.

        Parameters
        ----------
        n : float
            The order of the moment (0: the variance, in the density's unit × rad/s).

        Returns
        -------
        float
            m_n; 0 when it is below the smallest float.

        Raises
        ------
        InvalidArgumentError
            A non-finite ``n``, n < 0 on a grid that starts at ω = 0, or an m_n beyond the
            range of a float (n = -1000 on a grid below 1 rad/s).
        """
        n = finite_float("n", n)
        w = self.frequency
        if n < 0 and w[0] == 0.0:
            raise InvalidArgumentError(f"n = {n}: a negative moment needs a grid above ω = 0")
        value = self._plain_moment(n)
        if not math.isnan(value):
            return value
        log_value = self._log_moment(n)
        with np.errstate(over="ignore"):
            value = float(np.exp(log_value))
        if not math.isfinite(value):
            raise InvalidArgumentError(
                f"n = {shown(n)}: m_n = ∫ωⁿ·S dω is about e^{log_value:.6g}, beyond the range of "
                "a float (|x| < 1.8e308)"
            )
        return value

    def _plain_moment(self, n: float) -> float:
        """m_n in plain floats (the grid's trapezoidal sum and the tail), or nan where that is
        not to be trusted: an overflow, or a value below the normal range (then in logs).
        """
        tail = self._log_tail_moment(n)
        if tail == math.inf:
            return math.inf
        grid = _grid_moment(self.frequency, self.density, n)
        if math.isnan(grid) or tail >= _LOG_MAX:
            return math.nan
        total = grid + math.exp(tail)
        return total if total < math.inf else math.nan

    def _log_moment(self, n: float) -> float:
        """The logarithm of m_n (−inf for 0), from those of its terms: any n and grid."""
        tail = self._log_tail_moment(n)
        if tail == math.inf:
            return math.inf
        return float(np.logaddexp(_log_grid_moment(self.frequency, self.density, n), tail))

    def _log_tail_moment(self, n: float) -> float:
        """The logarithm of the tail's m_n (−inf without a tail), in closed form.

        .. math:: \\ln\\int_{\\omega_c}^\\infty \\omega^n C\\omega^{-5} e^{-B\\omega^{-4}}
                  d\\omega = \\ln\\left[\\tfrac{C}{4}\\, B^{-a}\\,
                  \\gamma\\left(a, B\\,\\omega_c^{-4}\\right)\\right], \\qquad a = 1 - n/4

        summed in logarithms, so that no grid end or order overflows it.
        """
        if self.tail is None:
            return -math.inf
        c, b = self.tail
        if c == 0.0:
            return -math.inf
        if n >= 4.0:
            return math.inf
        from scipy.special import gammainc, gammaln

        a = 1.0 - n / 4.0
        log_b = math.log(b)
        with np.errstate(over="ignore", under="ignore"):
            u = np.exp(log_b - 4.0 * math.log(float(self.frequency[-1])))  # B·ωc⁻⁴
        fraction = float(gammainc(a, u))  # the regularised P(a, u) = γ(a, u)/Γ(a)
        if fraction == 0.0:
            return -math.inf
        return math.log(0.25 * c) - a * log_b + float(gammaln(a)) + math.log(fraction)

    @property
    def m0(self) -> float:
        """The variance ∫S(ω)dω."""
        return self.moment(0)

    @property
    def hs(self) -> float:
        """The significant wave height 4·√m0 (m, for a wave elevation)."""
        return 4.0 * math.sqrt(self.m0)

    @property
    def std(self) -> float:
        """√m0, the standard deviation of the process."""
        return math.sqrt(self.m0)

    @property
    def peak_frequency(self) -> float:
        """ωp (rad/s): the grid's maximum, refined by the parabola through it and its two
        neighbours.
        """
        w, s = self.frequency, self.density
        i = int(np.argmax(s))
        if 0 < i < len(w) - 1 and s[i] > 0:
            # the vertex of the parabola through three points (any spacing), in steps scaled by
            # the larger and densities by the peak's, so that no grid or density overflows it
            h0, h2 = float(w[i] - w[i - 1]), float(w[i + 1] - w[i])
            scale = max(h0, h2)
            u0, u2 = h0 / scale, h2 / scale
            fall0, fall2 = 1.0 - float(s[i - 1] / s[i]), 1.0 - float(s[i + 1] / s[i])
            den = u0 * fall2 + u2 * fall0
            if den != 0.0:
                num = u0 * u0 * fall2 - u2 * u2 * fall0
                return float(w[i]) - 0.5 * scale * (num / den)
        return float(w[i])

    def _energy(self) -> float:
        """m0, or an error for a spectrum without energy (which has no period); an m0 below the
        smallest float (0.0) is energy still, whose periods are taken in logarithms.
        """
        m0 = self.m0
        if not m0 > 0 and self._log_moment(0) == -math.inf:
            raise InvalidArgumentError(
                f"{self.quantity} spectrum: has no energy (m0 = {m0:g}), so it has no period"
            )
        return m0

    @property
    def tp(self) -> float:
        """The peak period 2π/ωp (s); inf for a density that peaks at ω = 0.

        Raises
        ------
        InvalidArgumentError
            The spectrum has no energy (S = 0 everywhere).
        """
        self._energy()
        wp = self.peak_frequency
        return 2.0 * math.pi / wp if wp > 0 else math.inf

    @property
    def tz(self) -> float:
        """The mean zero up-crossing period 2π·√(m0/m2) (s); inf when m2 = 0 (all the energy
        at ω = 0).

        Raises
        ------
        InvalidArgumentError
            The spectrum has no energy (S = 0 everywhere).
        """
        return self._period(2)

    @property
    def t1(self) -> float:
        """The mean period 2π·m0/m1 (s); inf when m1 = 0 (all the energy at ω = 0).

        Raises
        ------
        InvalidArgumentError
            The spectrum has no energy (S = 0 everywhere).
        """
        return self._period(1)

    def _period(self, order: int) -> float:
        """2π·(m0/m_order)^(1/order): Tz (order 2) or T1 (order 1); in logarithms when the
        moments or their ratio leave the normal range of a float; inf when m_order = 0.
        """
        m0 = self._energy()
        mk = self._plain_moment(order)
        if m0 >= _TINY and not math.isnan(mk):
            period = (2.0 * math.pi * math.sqrt(m0 / mk) if order == 2
                      else 2.0 * math.pi * m0 / mk)  # fmt: skip
            if _TINY <= period < math.inf:
                return period
        log_mk = self._log_moment(order)
        if log_mk == -math.inf:
            return math.inf
        with np.errstate(over="ignore", under="ignore"):
            return float(2.0 * math.pi * np.exp((self._log_moment(0) - log_mk) / order))

    def __len__(self) -> int:
        return len(self.frequency)

    def __repr__(self) -> str:
        built = ", ".join(f"{k}={_brief(v)}" for k, v in self.parameters.items())
        built = f" [{built}]" if built else ""
        energy = f"std {self.std:.4g}, Tp {self.tp:.4g} s" if self.m0 > 0 else "no energy"
        return (
            f"Spectrum({self.quantity}{built}: {len(self)} points over "
            f"{self.frequency[0]:.4g}..{self.frequency[-1]:.4g} rad/s, {energy})"
        )

    # -- output --------------------------------------------------------------------------------
    def columns(self) -> dict[str, FloatArray]:
        """{"frequency": ω (rad/s), "density": S(ω)}."""
        return {"frequency": self.frequency, "density": self.density}

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame indexed by ω (needs pandas)."""
        from .._optional import require

        pd = require("pandas", "pandas")
        return pd.DataFrame(
            {"density": self.density}, index=pd.Index(self.frequency, name="frequency")
        )

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Writes ``frequency,density`` rows (rad/s, the density's unit) atomically.

        Parameters
        ----------
        path : path-like
            The file to write.

        Raises
        ------
        InvalidArgumentError
            ``path`` is not a path, is a folder, or its folder does not exist.
        OSError
            ``path`` cannot be written.
        """
        from .._files import atomic_write_text

        rows = ["frequency,density"]
        rows += [f"{w!r},{s!r}" for w, s in zip(self.frequency.tolist(), self.density.tolist())]
        atomic_write_text(path, "\n".join(rows) + "\n")

    def plot(
        self, path: str | os.PathLike[str] | None = None, ax: Axes | None = None, **kwargs: Any
    ) -> Figure:
        """The density against ω with Hs, Tp and Tz in the legend (needs matplotlib); see
        :func:`rollmotion.plotting.waves.spectrum`.

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes instead of a new figure.
        **kwargs
            Passed to the plotting function (``label``, matplotlib line keywords).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from ..plotting.waves import spectrum

        return spectrum(self, path, ax, **kwargs)


def _checked_tail(value: Any) -> tuple[float, float] | None:
    """``tail``: None, or (C, B) as floats, C >= 0 and B > 0, finite."""
    if value is None:
        return None
    try:
        items = () if isinstance(value, (str, bytes, Mapping)) else tuple(value)
    except TypeError:  # not iterable
        items = ()
    if len(items) != 2:
        raise InvalidArgumentError(
            f"tail = {shown(value)}: must be None or (C, B) of the density C·ω⁻⁵·exp(−B·ω⁻⁴) "
            "beyond the grid"
        )
    c, b = finite_float("tail[0]", items[0]), finite_float("tail[1]", items[1])
    if not (c >= 0 and b > 0):
        raise InvalidArgumentError(
            f"tail = ({shown(c)}, {shown(b)}): C must be >= 0 and B > 0 (the density "
            "C·ω⁻⁵·exp(−B·ω⁻⁴) beyond the grid)"
        )
    return (c, b)


def _brief(value: Any) -> str:
    """A parameter's value as a repr shows it: numbers with :g, anything else by its repr."""
    if isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, bool):
        return f"{value:g}"
    return shown(value)


def _parameters(value: Any) -> dict[str, float | str | bool]:
    """``parameters`` as a dict of names to finite floats, strings or bools (what a sweep store
    keys on and a repr shows), or an error naming the first entry that is not.
    """
    if not isinstance(value, Mapping):
        raise InvalidArgumentError(f"parameters = {shown(value)}: must be a dict (name to value)")
    out: dict[str, float | str | bool] = {}
    for key, item in value.items():
        if not isinstance(key, str):
            raise InvalidArgumentError(
                f"parameters: the key {shown(key)} must be a string (a name)"
            )
        if isinstance(item, (bool, np.bool_)):
            out[key] = bool(item)
        elif isinstance(item, str):
            out[key] = item
        else:
            out[key] = real(f"parameters[{key!r}]", item)
    return out


def _grid_moment(w: FloatArray, s: FloatArray, n: float) -> float:
    """The trapezoidal ∫ωⁿ·S dω over the grid in plain floats; nan when it is not to be trusted
    (an overflow, or a value below the normal range: then :func:`_log_grid_moment`).
    """
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        value = float(np.trapezoid(w**n * s, w))
    return value if _TINY <= value < math.inf else math.nan


def _log_grid_moment(w: FloatArray, s: FloatArray, n: float) -> float:
    """The logarithm of the trapezoidal ∫ωⁿ·S dω (−inf for 0), summed from those of its terms
    (log-sum-exp): finite for every grid and density a Spectrum takes.
    """
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        log_f = np.log(s) + (n * np.log(w) if n != 0 else 0.0)  # S = 0 or ω = 0 (n > 0): −inf
        terms = np.log(np.diff(w)) + np.logaddexp(log_f[:-1], log_f[1:]) - math.log(2.0)
    top = float(np.max(terms))
    if not math.isfinite(top):
        return top
    with np.errstate(over="ignore", under="ignore"):  # terms far below the top: exp(−inf) = 0
        return top + math.log(float(np.sum(np.exp(terms - top))))


def variance_overflow(what: str, w: FloatArray, s: FloatArray) -> None:
    """Refuses a density whose variance ∫S dω over the grid is beyond the range of a float; the
    message starts with ``what`` (the argument and value that made it).
    """
    if math.isnan(_grid_moment(w, s, 0)):
        log_m0 = _log_grid_moment(w, s, 0)
        if log_m0 > _LOG_MAX:
            raise InvalidArgumentError(
                f"{what}: the variance ∫S dω over the grid is about e^{log_m0:.6g}, beyond the "
                "range of a float (|x| < 1.8e308)"
            )


def _check_sea_state(hs: Any, tp: Any) -> tuple[float, float]:
    hs = finite_float("hs", hs)
    tp = finite_float("tp", tp)
    if hs <= 0:
        raise InvalidArgumentError(f"hs = {hs}: must be > 0 (m)")
    if tp <= 0:
        raise InvalidArgumentError(f"tp = {tp}: must be > 0 (s)")
    if not math.isfinite(2.0 * math.pi / tp):
        raise InvalidArgumentError(f"tp = {shown(tp)}: so small that ωp = 2π/tp overflows (s)")
    return hs, tp


def _grid(frequency: ArrayLike | None, tp: float) -> FloatArray:
    if frequency is None:
        return default_frequencies(tp)
    w = finite_array("frequency", frequency)
    if len(w) < 2:  # before the density: an empty grid is not an underflow of hs and tp's
        raise InvalidArgumentError(f"frequency has {len(w)} values: needs at least 2")
    index = first_bad(w <= 0)
    if index is not None:
        raise InvalidArgumentError(
            f"frequency{index_text(index)} = {shown(w[index])}: must be > 0 (rad/s)"
        )
    return w


def _pm_shape(w: FloatArray, hs: float, wp: float) -> FloatArray:
    # 5/16·Hs²·ωp⁴·ω⁻⁵·exp(-5/4·(ω/ωp)⁻⁴), written in r = ωp/ω to keep the powers small;
    # hs·hs, not hs**2, which raises OverflowError (an overflow is named by _checked_density)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        r = wp / w
        density = np.asarray(5.0 / 16.0 * (hs * hs) / wp * r**5 * np.exp(-1.25 * r**4))
        bad = ~np.isfinite(density)
        if bad.any():
            # an intermediate overflowed (r⁵ while the exponential is 0, or Hs²/ωp): the same
            # in logarithms, which is inf only where the density itself overflows
            log_r = math.log(wp) - np.log(w[bad])
            density[bad] = np.exp(math.log(5.0 / 16.0) + 2.0 * math.log(hs) - math.log(wp)
                                  + 5.0 * log_r - 1.25 * np.exp(4.0 * log_r))  # fmt: skip
    return density


def _checked_density(density: FloatArray, hs: float, tp: float) -> FloatArray:
    """The density, or an error naming hs and tp when it overflows (or comes within a factor 8
    of it, where its sums and its density per Hz would) or underflows to nothing.
    """
    if not np.all(np.isfinite(density) & (density <= _DENSITY_MAX)):
        raise InvalidArgumentError(
            f"hs = {shown(hs)}, tp = {shown(tp)}: the spectral density (of order "
            "5/16·Hs²·Tp/(2π) m²·s/rad) overflows a float (give Hs in m and Tp in s)"
        )
    if not np.any(density > 0):
        raise InvalidArgumentError(
            f"hs = {shown(hs)}, tp = {shown(tp)}: the spectral density underflows to 0 on the "
            "grid (give Hs in m and Tp in s, and a grid around ωp = 2π/Tp)"
        )
    return density


def _with_tail(spectrum: Spectrum, scale: float, wp: float, *, pm_beyond: bool) -> Spectrum:
    """``spectrum`` with the tail C·ω⁻⁵·exp(−B·ω⁻⁴) beyond its grid, C = scale·5/16·Hs²·ωp⁴ and
    B = 5/4·ωp⁴, when the density beyond the grid is that form (``pm_beyond``); an error naming
    hs and tp when C or B is beyond the range of a float (B is for Tp of 6e-77 to 5e77 s).
    """
    if pm_beyond:
        hs, tp = float(spectrum.parameters["hs"]), float(spectrum.parameters["tp"])
        # products, not **, which raises OverflowError: C or B beyond a float is refused
        wp4 = (wp * wp) * (wp * wp)
        c = scale * 5.0 / 16.0 * (hs * hs) * wp4
        b = 1.25 * wp4
        if not (_TINY <= c < math.inf and _TINY <= b < math.inf):
            raise InvalidArgumentError(
                f"hs = {shown(hs)}, tp = {shown(tp)}: the closed form's tail C·ω⁻⁵·exp(−B·ω⁻⁴) "
                f"beyond the grid has C = {c:.3g}, B = 5/4·ωp⁴ = {b:.3g}, beyond the range of "
                "a float (give Hs in m and Tp in s; Tp from 6e-77 to 5e77 s)"
            )
        return dataclasses.replace(spectrum, tail=(c, b))
    return spectrum


def _check_hs(spectrum: Spectrum, hs: float, what: str) -> Spectrum:
    # the grid's own Hs (without the tail): what a seaway on this grid realises
    w = spectrum.frequency
    m0 = _grid_moment(w, spectrum.density, 0)
    if math.isnan(m0):  # a grid at 1e300 rad/s, or a density of 1e300 m²·s/rad
        m0 = math.exp(_log_grid_moment(w, spectrum.density, 0))  # finite: the Spectrum's check
    found = 4.0 * math.sqrt(m0)
    if abs(found / hs - 1.0) > _HS_TOLERANCE:
        warnings.warn(
            f"{what}: Hs over the grid {w[0]:.4g}..{w[-1]:.4g} rad/s is {found:.4g} m, "
            f"{found / hs - 1.0:+.1%} off hs = {hs:g} m (a grid that does not hold the spectrum, "
            "or γ outside 1..7 where A_γ normalises it)",
            RangeWarning,
            stacklevel=3,
        )
    return spectrum


def pierson_moskowitz(hs: float, tp: float, *, frequency: ArrayLike | None = None) -> Spectrum:
    """The Pierson–Moskowitz spectrum in the form of DNV-RP-C205 (3.5.5.1).

    .. math:: S_{PM}(\\omega) = \\frac{5}{16} H_s^2\\,\\omega_p^4\\,\\omega^{-5}
              \\exp\\left(-\\frac{5}{4}\\left(\\frac{\\omega}{\\omega_p}\\right)^{-4}\\right),
              \\qquad \\omega_p = 2\\pi/T_p

    Parameters
    ----------
    hs : float
        Significant wave height Hs (m), > 0.
    tp : float
        Peak period Tp (s), > 0.
    frequency : array_like, optional
        Angular frequencies (rad/s, > 0, increasing); by default :func:`default_frequencies`,
        2000 points over [0.3, 6]·ωp.

    Returns
    -------
    Spectrum
        In m²·s/rad. Its moments (``hs``, ``tz``, ``t1``) are those of the closed form: the
        grid's plus the exact integral of the tail beyond it (see :meth:`Spectrum.moment`), so
        that Tz = 0.7104·Tp (DNV) on the default grid. A seaway realises the grid alone, whose
        variance on the default grid is 0.1 % below m0.

    Warns
    -----
    RangeWarning
        The Hs of the grid alone is more than 1 % off ``hs`` (a grid that cuts the spectrum).

    Raises
    ------
    InvalidArgumentError
        hs or tp not finite and > 0, a density that overflows or underflows (hs of 1e200 m), a
        bad frequency grid.
    """
    hs, tp = _check_sea_state(hs, tp)
    w = _grid(frequency, tp)
    wp = 2.0 * math.pi / tp
    density = _checked_density(_pm_shape(w, hs, wp), hs, tp)
    s = Spectrum(w, density, parameters={"hs": hs, "tp": tp})
    return _check_hs(_with_tail(s, 1.0, wp, pm_beyond=True), hs, "pierson_moskowitz")


def dnv_gamma(hs: float, tp: float) -> float:
    """DNV's peak enhancement factor of a JONSWAP sea from its Hs and Tp (DNV-RP-C205 §3.5.5.5).

    .. math::

        \\gamma = \\begin{cases}
            5 & T_p/\\sqrt{H_s} \\le 3.6 \\\\
            \\exp(5.75 - 1.15\\,T_p/\\sqrt{H_s}) & 3.6 < T_p/\\sqrt{H_s} < 5 \\\\
            1 & T_p/\\sqrt{H_s} \\ge 5
        \\end{cases}

    with Tp in s and Hs in m (the ratio in s/√m), DNV's value "if no particular values are
    given": steep seas get γ = 5, swell-like ones the Pierson-Moskowitz γ = 1, continuously.

    Parameters
    ----------
    hs : float
        Significant wave height Hs (m), > 0.
    tp : float
        Peak period Tp (s), > 0.

    Returns
    -------
    float
        γ, from 1 to 5.

    Raises
    ------
    InvalidArgumentError
        hs or tp not finite and > 0.

    References
    ----------
    DNV-RP-C205, *Environmental conditions and environmental loads* (2010), §3.5.5.5.
    """
    hs, tp = _check_sea_state(hs, tp)
    ratio = tp / math.sqrt(hs)
    if ratio <= 3.6:
        return 5.0
    if ratio >= 5.0:
        return 1.0
    return math.exp(5.75 - 1.15 * ratio)


def jonswap(
    hs: float,
    tp: float,
    gamma: float | Literal["dnv"] = 3.3,
    *,
    frequency: ArrayLike | None = None,
) -> Spectrum:
    """The JONSWAP spectrum in the form of DNV-RP-C205 (3.5.5.2).

    .. math::

        S_J(\\omega) = A_\\gamma\\, S_{PM}(\\omega)\\,
            \\gamma^{\\exp\\left(-\\frac{(\\omega - \\omega_p)^2}{2\\sigma^2\\omega_p^2}\\right)},
        \\qquad A_\\gamma = 1 - 0.287\\ln\\gamma,
        \\qquad \\sigma = \\begin{cases} 0.07 & \\omega \\le \\omega_p \\\\
                                         0.09 & \\omega > \\omega_p \\end{cases}

    with :func:`pierson_moskowitz`'s S_PM. γ = 1 gives S_PM exactly. A_γ is DNV's normalising
    factor: the Hs of the result is within 0.2 % of ``hs`` for 1 <= γ <= 5 and 0.9 % at γ = 7;
    beyond that it drifts (3.5 % at γ = 10) and a :class:`~rollmotion.RangeWarning` says so.
    A_γ <= 0 for γ >= e^(1/0.287) ≈ 32.6, which is refused. Beyond the grid (6·ωp by
    default) the peak factor is 1 and the density A_γ·S_PM: its moments add that tail's exact
    integral (see :meth:`Spectrum.moment`), so that Tz and T1 are those of the closed form
    (Tz = 0.7774·Tp at γ = 3.3). A seaway realises the grid alone.

    Parameters
    ----------
    hs : float
        Significant wave height Hs (m), > 0.
    tp : float
        Peak period Tp (s), > 0.
    gamma : float or "dnv"
        Peak enhancement factor γ >= 1 (3.3 is the JONSWAP mean; DNV gives 1 to 7), or
        ``"dnv"``: DNV's γ of this Hs and Tp (:func:`dnv_gamma`, 1 to 5).
    frequency : array_like, optional
        Angular frequencies (rad/s, > 0, increasing); by default :func:`default_frequencies`.

    Returns
    -------
    Spectrum
        In m²·s/rad.

    Warns
    -----
    RangeWarning
        The Hs of the grid alone is more than 1 % off ``hs`` (a grid that cuts the spectrum,
        or γ > 7).

    Raises
    ------
    InvalidArgumentError
        hs or tp not finite and > 0, γ < 1, γ >= 32.6 (A_γ <= 0) or not finite, a density that
        overflows or underflows, a bad frequency grid.

    References
    ----------
    DNV-RP-C205, *Environmental conditions and environmental loads* (2010), §3.5.5.
    """
    hs, tp = _check_sea_state(hs, tp)
    if isinstance(gamma, str):
        if gamma != "dnv":
            raise InvalidArgumentError(
                f"gamma = {gamma!r}: a number >= 1, or 'dnv' (DNV-RP-C205's γ of Hs and Tp)"
            )
        gamma = dnv_gamma(hs, tp)
    gamma = finite_float("gamma", gamma)
    if gamma < 1:
        raise InvalidArgumentError(f"gamma = {gamma}: must be >= 1 (1 is Pierson-Moskowitz)")
    scale = 1.0 - 0.287 * math.log(gamma)
    if not scale > 0:
        raise InvalidArgumentError(
            f"gamma = {shown(gamma)}: DNV's A_γ = 1 - 0.287·ln γ = {scale:.3g} is <= 0 for "
            f"γ >= {_GAMMA_MAX:.3g} (DNV gives γ from 1 to 7)"
        )
    w = _grid(frequency, tp)
    wp = 2.0 * math.pi / tp
    sigma = np.where(w <= wp, 0.07, 0.09)
    with np.errstate(over="ignore", under="ignore"):  # far from ωp the exponent is −inf: γ⁰ = 1
        peak = gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    with np.errstate(over="ignore"):  # an overflow is named by _checked_density
        density = _checked_density(scale * _pm_shape(w, hs, wp) * peak, hs, tp)
    s = Spectrum(w, density, parameters={"hs": hs, "tp": tp, "gamma": gamma})
    # beyond a grid ending above ωp the peak factor only falls: the density is A_γ·S_PM there
    # when it is 1 at the end
    pm_beyond = bool(w[-1] > wp and abs(float(peak[-1]) - 1.0) <= _PEAK_FACTOR_ONE)
    return _check_hs(_with_tail(s, scale, wp, pm_beyond=pm_beyond), hs, "jonswap")
