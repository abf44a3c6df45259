"""The simplified Ikeda method: roll damping from a ship's main particulars, with its limits.

.. math::

    \\hat B_{44} = \\hat B_F + \\hat B_W + \\hat B_E + \\hat B_{BK},\\qquad
    B_{44} = \\hat B_{44}\\,\\rho \\nabla B^2 \\sqrt{\\frac{2g}{B}},\\qquad
    \\zeta = \\frac{B_{44}}{2 (I + A)\\,\\omega_n}
          = \\frac{B_{44}\\,\\omega_n}{2 \\rho g \\nabla GM}

at zero speed (Kawahara, Maekawa and Ikeda, STAB 2009; the components are in
:mod:`rollmotion.ikeda._components`). The regression was fitted to Ikeda's method over a range
of conventional cargo-ship hulls; outside that range (:data:`RANGES`) it extrapolates, and
:func:`simplified` says so with a :class:`~rollmotion.RangeWarning` for each quantity outside.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._validation import finite_float, flag, float_array, shown
from ..errors import InvalidArgumentError, RangeWarning
from ._components import NonFiniteComponent, bilge_keel, eddy, friction, wave

if TYPE_CHECKING:
    import pandas
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..tables import Table

__all__ = ["COMPONENTS", "RANGES", "IkedaDamping", "simplified"]

FloatArray = NDArray[np.float64]

#: The ranges of the quantities over which the regression was established (Kawahara et al.,
#: 2009, as its program Roll_Damping.for checks them): quantity -> (low, high), inclusive.
#: The bilge-keel ratios apply only to a ship with bilge keels.
RANGES: dict[str, tuple[float, float]] = {
    "Cb": (0.5, 0.85),
    "B/d": (2.5, 4.5),
    "OG/d": (-1.5, 0.2),
    "Cm": (0.9, 0.99),
    "bBK/B": (0.01, 0.06),
    "lBK/Lpp": (0.05, 0.4),
    "ω̂": (0.0, 1.0),
}

#: The components, in the order of the tables.
COMPONENTS = ("friction", "wave", "eddy", "bilge_keel")

_CITATION = "Kawahara et al. 2009"


@dataclass(frozen=True, eq=False)
class IkedaDamping:
    """The roll damping of :func:`simplified`: its components, non-dimensional and in N·m·s.

    Angles are in rad, frequencies in rad/s, lengths in m. The arrays (amplitude, frequency and
    the components) have the broadcast shape of the amplitudes and frequencies given.

    Attributes
    ----------
    lpp, beam, draft : float
        Length between perpendiculars, beam and draft (m).
    cb, cmid : float
        Block coefficient ∇/(Lpp·B·d) and midship-section coefficient (-).
    kg : float
        Height of G above the keel (m).
    bilge_keel_length, bilge_keel_breadth : float
        Length and breadth of each bilge keel (m); zero for none.
    rho, nu, g : float
        Water density (kg/m³), kinematic viscosity (m²/s), gravity (m/s²).
    gm : float or None
        Metacentric height (m), when given: it is what :attr:`damping_ratio` needs.
    amplitude : ndarray
        Roll amplitudes φa (rad).
    natural_frequency : ndarray
        Roll frequencies ω (rad/s) at which the damping is evaluated.
    friction, wave, eddy, bilge_keel : ndarray
        The components B̂_F, B̂_W, B̂_E, B̂_BK of B̂44 = B44/(ρ∇B²)·√(B/(2g)) (-).
    out_of_range : tuple of str
        One message per quantity outside :data:`RANGES` (each also issued as a RangeWarning).
    """

    lpp: float
    beam: float
    draft: float
    cb: float
    cmid: float
    kg: float
    bilge_keel_length: float
    bilge_keel_breadth: float
    rho: float
    nu: float
    g: float
    gm: float | None
    amplitude: FloatArray
    natural_frequency: FloatArray
    friction: FloatArray
    wave: FloatArray
    eddy: FloatArray
    bilge_keel: FloatArray
    out_of_range: tuple[str, ...] = ()

    @property
    def total(self) -> FloatArray:
        """B̂44 = B̂_F + B̂_W + B̂_E + B̂_BK (-)."""
        return np.asarray(self.friction + self.wave + self.eddy + self.bilge_keel)

    @property
    def og(self) -> float:
        """OG = d - KG (m), Ikeda's convention: positive when G is below the waterline."""
        return self.draft - self.kg

    @property
    def displacement(self) -> float:
        """The displaced volume ∇ = Cb·Lpp·B·d (m³)."""
        return self.cb * self.lpp * self.beam * self.draft

    @property
    def omega_hat(self) -> FloatArray:
        """ω̂ = ω·√(B/(2g)) (-)."""
        return np.asarray(self.natural_frequency * math.sqrt(self.beam / (2.0 * self.g)))

    @property
    def b44_scale(self) -> float:
        """ρ∇B²·√(2g/B) (N·m·s): B44 = B̂44 times this."""
        return self.rho * self.displacement * self.beam**2 * math.sqrt(2.0 * self.g / self.beam)

    @property
    def b44(self) -> FloatArray:
        """The total roll damping B44 (N·m·s), of the equivalent linear moment B44·φ'."""
        return np.asarray(self.total * self.b44_scale)

    @property
    def damping_ratio(self) -> FloatArray:
        """The equivalent linear damping ratio ζ = B44·ω/(2ρg∇GM) (-), with (I + A) from the
        natural frequency and GM: ``(I + A) = ρg∇GM/ω²``.

        Raises
        ------
        InvalidArgumentError
            When ``gm`` was not given to :func:`simplified`.
        """
        if self.gm is None:
            raise InvalidArgumentError(
                "gm = None: the damping ratio needs the metacentric height; pass gm=... (m) "
                "to rm.ikeda.simplified"
            )
        restoring = self.rho * self.g * self.displacement * self.gm
        return np.asarray(self.b44 * self.natural_frequency / (2.0 * restoring))

    @property
    def in_range(self) -> bool:
        """True when every quantity is inside the regression's :data:`RANGES`."""
        return not self.out_of_range

    def columns(self) -> dict[str, FloatArray]:
        """The results as flat columns (one row per amplitude and frequency), by name."""
        shape = self.total.shape
        out = {
            "amplitude": self.amplitude,
            "amplitude_deg": np.degrees(self.amplitude),
            "natural_frequency": self.natural_frequency,
            "omega_hat": self.omega_hat,
            "friction": self.friction,
            "wave": self.wave,
            "eddy": self.eddy,
            "bilge_keel": self.bilge_keel,
            "total": self.total,
            "b44": self.b44,
        }
        if self.gm is not None:
            out["damping_ratio"] = self.damping_ratio
        return {k: np.broadcast_to(v, shape).ravel().astype(np.float64) for k, v in out.items()}

    def table(self) -> Table:
        """The components against amplitude and frequency as a :class:`~rollmotion.Table`
        (text, Markdown, CSV, pandas).
        """
        from ..tables import Table

        formats = dict.fromkeys((*COMPONENTS, "total"), ".6e")
        formats |= {
            "amplitude_deg": ".3f",
            "omega_hat": ".4f",
            "b44": ".6e",
            "amplitude": ".5f",
            "natural_frequency": ".5f",
            "damping_ratio": ".5f",
        }
        notes = [
            f"B^44 = B44/(rho V B^2) sqrt(B/2g); B44 in N m s; OG = d - KG = {self.og:.4g} m "
            "(positive downwards); simplified Ikeda method (Kawahara et al. 2009)",
            f"particulars: {particulars_note(self.particulars())}",
            *self.out_of_range,
        ]
        columns = self.columns()
        units = dict.fromkeys(columns, "-") | {
            "amplitude": "rad",
            "amplitude_deg": "deg",
            "natural_frequency": "rad/s",
            "b44": "N m s",
        }
        return Table.from_columns(
            "Roll damping from hull particulars (simplified Ikeda method)",
            columns,
            formats,
            notes,
            units,
        )

    def to_pandas(self) -> pandas.DataFrame:
        """The columns as a DataFrame (needs pandas); the particulars go into ``attrs``."""
        frame = self.table().to_pandas()
        frame.attrs.update(self.particulars())
        return frame

    def to_csv(self, path: str | os.PathLike[str] | None = None) -> str:
        """The columns as CSV, full precision; written atomically when ``path`` is given.

        Comment lines (``#``) after the header carry the title, the columns' units, the
        conventions (B̂44, OG), the particulars and every RangeWarning of the estimate (see
        :meth:`rollmotion.Table.to_csv`); read it back with
        ``pandas.read_csv(path, comment="#")`` or
        ``numpy.genfromtxt(path, delimiter=",", names=True)``.

        Parameters
        ----------
        path : path-like, optional
            The file to write; None returns the text only.

        Returns
        -------
        str
            The CSV text.

        Raises
        ------
        InvalidArgumentError
            ``path`` is not a path (a str or os.PathLike).
        OSError
            ``path`` cannot be written.
        """
        return self.table().to_csv(path)

    def particulars(self) -> dict[str, float | None]:
        """The inputs that are not arrays, by name (lengths in m)."""
        names = (
            "lpp",
            "beam",
            "draft",
            "cb",
            "cmid",
            "kg",
            "bilge_keel_length",
            "bilge_keel_breadth",
            "rho",
            "nu",
            "g",
            "gm",
        )
        return {name: getattr(self, name) for name in names}

    def plot(self, path: str | os.PathLike[str] | None = None, ax: Axes | None = None) -> Figure:
        """The components stacked against the amplitude (or against ω̂ when only the frequency
        varies); see :func:`rollmotion.plotting.ikeda_components`.

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).
        ax : matplotlib.axes.Axes, optional
            Draw into these axes instead of a new figure.

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from ..plotting.ikeda import ikeda_components

        return ikeda_components(self, path=path, ax=ax)

    def __repr__(self) -> str:
        total = self.total
        span = (
            f"{float(total.min()):.4g} to {float(total.max()):.4g}"
            if total.size > 1
            else f"{float(total.reshape(-1)[0]):.4g}"
        )
        flag = "" if self.in_range else f", {len(self.out_of_range)} quantities out of range"
        return f"IkedaDamping(shape={total.shape}, total={span}{flag})"


#: The unit of each particular, for the notes of a table.
PARTICULAR_UNITS = {
    "lpp": "m", "beam": "m", "draft": "m", "kg": "m", "gm": "m", "bilge_keel_length": "m",
    "bilge_keel_breadth": "m", "rho": "kg/m^3", "nu": "m^2/s", "g": "m/s^2",
}  # fmt: skip


def particulars_note(particulars: Mapping[str, float | None]) -> str:
    """``lpp = 300 m, ..., cb = 0.65, ...``: the particulars at full precision, with units."""
    return ", ".join(
        f"{name} = {'None' if value is None else repr(float(value))}"
        + (f" {PARTICULAR_UNITS[name]}" if name in PARTICULAR_UNITS and value is not None else "")
        for name, value in particulars.items()
    )


def simplified(
    *,
    lpp: float,
    beam: float,
    draft: float,
    cb: float,
    cmid: float,
    kg: float,
    natural_frequency: ArrayLike,
    amplitude: ArrayLike,
    bilge_keel_length: float = 0.0,
    bilge_keel_breadth: float = 0.0,
    rho: float = 1025.0,
    nu: float = 1.14e-6,
    g: float = 9.81,
    gm: float | None = None,
    strict: bool = False,
) -> IkedaDamping:
    """Roll damping at zero speed from the main particulars: the simplified Ikeda method.

    .. math::

        \\hat B_{44} = \\hat B_F + \\hat B_W + \\hat B_E + \\hat B_{BK}
        = \\frac{B_{44}}{\\rho \\nabla B^2}\\sqrt{\\frac{B}{2g}},\\qquad
        \\hat\\omega = \\omega\\sqrt{\\frac{B}{2g}}

    with the regressions of Kawahara, Maekawa and Ikeda (2009) for the frictional, wave-making,
    eddy-making and bilge-keel components (see :func:`rollmotion.ikeda.friction`, ``wave``,
    ``eddy``, ``bilge_keel`` for each equation). B44 is the equivalent linear damping of the
    roll moment B44·φ' at the amplitude φa and frequency ω. Ikeda's OG is used: the depth of
    G below the waterline, **OG = draft - kg, positive when G is below the waterline** (many
    other sources take OG positive upwards).

    Parameters
    ----------
    lpp, beam, draft : float
        Length between perpendiculars, moulded beam and draft (m), > 0.
    cb : float
        Block coefficient ∇/(Lpp·B·d) (-), in (0, 1].
    cmid : float
        Midship-section coefficient A_M/(B·d) (-), in (0, 1].
    kg : float
        Height of the centre of gravity above the keel (m), > 0.
    natural_frequency : array_like
        Roll frequency ω (rad/s), > 0: the natural frequency for a decay.
    amplitude : array_like
        Roll amplitude φa (rad), in (0, π/2]; broadcasts with ``natural_frequency``.
    bilge_keel_length, bilge_keel_breadth : float
        Length and breadth of each bilge keel (m); both zero (default) for none; the length
        at most ``lpp``, the breadth less than ``beam``/2.
    rho : float
        Water density (kg/m³), for B44 in N·m·s (the non-dimensional results do not depend on it).
    nu : float
        Kinematic viscosity (m²/s): 1.14e-6 is water at about 15 °C. The friction scales as √ν.
    g : float
        Acceleration of gravity (m/s²).
    gm : float, optional
        Metacentric height (m), > 0: needed only for :attr:`IkedaDamping.damping_ratio`.
    strict : bool
        Raise instead of warn when a quantity is outside the regression's range (True or
        False).

    Returns
    -------
    IkedaDamping
        ``.friction``, ``.wave``, ``.eddy``, ``.bilge_keel``, ``.total`` (B̂44), ``.b44``
        (N·m·s), ``.damping_ratio``, ``.to_pandas()``, ``.plot()``.

    Raises
    ------
    InvalidArgumentError
        A particular that is not finite or outside its domain (the message names it), an empty
        ``amplitude`` or ``natural_frequency``, arrays that do not broadcast, only one of the
        two bilge-keel sizes, an amplitude above π/2 (degrees given as radians?), a regression
        that overflows far outside its range, a ``strict`` that is not True or False, or, with
        ``strict=True``, any quantity outside :data:`RANGES`.

    Warns
    -----
    RangeWarning
        For each of Cb, B/d, OG/d, Cm, bBK/B, lBK/Lpp and ω̂ outside :data:`RANGES`: the message
        names the quantity, its value and the range. The result is then an extrapolation.

    Examples
    --------
    >>> import rollmotion as rm
    >>> ik = rm.ikeda.simplified(lpp=300.0, beam=50.0, draft=12.5, cb=0.65, cmid=0.98,
    ...                          kg=15.0, natural_frequency=0.3, amplitude=0.1745,
    ...                          bilge_keel_length=60.0, bilge_keel_breadth=1.25)
    >>> round(float(ik.total), 6), [round(float(getattr(ik, c)), 6) for c in rm.ikeda.COMPONENTS]
    (0.006657, [1.3e-05, 0.001339, 0.000794, 0.004511])
    """
    p = _particulars(
        lpp=lpp,
        beam=beam,
        draft=draft,
        cb=cb,
        cmid=cmid,
        kg=kg,
        bilge_keel_length=bilge_keel_length,
        bilge_keel_breadth=bilge_keel_breadth,
        rho=rho,
        nu=nu,
        g=g,
        gm=gm,
    )
    strict = flag("strict", strict)
    phi, omega = _amplitude_and_frequency(amplitude, natural_frequency)
    with np.errstate(over="ignore"):  # a non-finite ω̂ is refused below, by name
        omega_hat = omega * math.sqrt(p["beam"] / (2.0 * p["g"]))
    ratios = {
        "Cb": p["cb"],
        "B/d": p["beam"] / p["draft"],
        "OG/d": (p["draft"] - p["kg"]) / p["draft"],
        "Cm": p["cmid"],
        "ω̂": omega_hat,
    }
    has_bilge_keel = p["bilge_keel_length"] > 0.0
    if has_bilge_keel:
        ratios["bBK/B"] = p["bilge_keel_breadth"] / p["beam"]
        ratios["lBK/Lpp"] = p["bilge_keel_length"] / p["lpp"]
    _check_finite_ratios(ratios, p)
    messages = _out_of_range(ratios)
    if messages and strict:
        raise InvalidArgumentError("; ".join(messages) + " (strict=True)")
    for message in messages:
        warnings.warn(message, RangeWarning, stacklevel=2)

    hull = {
        "beam_draft": ratios["B/d"],
        "cb": p["cb"],
        "cmid": p["cmid"],
        "og_draft": ratios["OG/d"],
        "omega_hat": omega_hat,
    }
    described = ", ".join(f"{k} = {_span(v)}" for k, v in ratios.items())
    try:
        components = _components(p, hull, ratios, phi, omega, has_bilge_keel)
    except NonFiniteComponent as err:  # told in the hull's ratios, not the regression's inputs
        raise InvalidArgumentError(
            f"the {err.component} regression gives non-finite values for these particulars "
            f"({described}): they are far outside its range"
        ) from None
    for name, values in components.items():  # finite: each component refuses inf and NaN
        if np.any(values < 0.0):
            # The eddy regression's A_E changes sign at Cb = 0.843 (B/d = 2.5) to 0.846 (4.5).
            message = (
                f"the {name} component is negative ({_span(values[values < 0.0])}) "
                f"for these particulars ({described}): the regression fails here and "
                "the damping it gives is not physical"
            )
            if strict:
                raise InvalidArgumentError(message + " (strict=True)")
            messages.append(message)
            warnings.warn(message, RangeWarning, stacklevel=2)
    arrays = {k: np.array(v, dtype=np.float64) for k, v in components.items()}
    return IkedaDamping(
        **p,
        amplitude=phi,
        natural_frequency=omega,
        friction=arrays["friction"],
        wave=arrays["wave"],
        eddy=arrays["eddy"],
        bilge_keel=arrays["bilge_keel"],
        out_of_range=tuple(messages),
    )


def _components(
    p: dict[str, Any],
    hull: dict[str, Any],
    ratios: dict[str, Any],
    phi: FloatArray,
    omega: FloatArray,
    has_bilge_keel: bool,
) -> dict[str, FloatArray]:
    keels = (
        bilge_keel(
            **hull, amplitude=phi, breadth_beam=ratios["bBK/B"], length_lpp=ratios["lBK/Lpp"]
        )
        if has_bilge_keel
        else np.zeros(phi.shape)
    )
    return {
        "friction": friction(
            lpp=p["lpp"],
            beam=p["beam"],
            draft=p["draft"],
            cb=p["cb"],
            og=p["draft"] - p["kg"],
            amplitude=phi,
            frequency=omega,
            nu=p["nu"],
            g=p["g"],
        ),
        "wave": np.broadcast_to(wave(**hull), phi.shape),
        "eddy": eddy(**hull, amplitude=phi),
        "bilge_keel": keels,
    }


def _particulars(**values: Any) -> dict[str, Any]:
    p: dict[str, Any] = {}
    for name in ("lpp", "beam", "draft", "rho", "nu", "g"):
        p[name] = finite_float(name, values[name])
        if p[name] <= 0.0:
            raise InvalidArgumentError(f"{name} = {p[name]}: must be > 0")
    for name in ("cb", "cmid"):
        p[name] = finite_float(name, values[name])
        if not 0.0 < p[name] <= 1.0:
            raise InvalidArgumentError(f"{name} = {p[name]}: must be in (0, 1]")
    p["kg"] = finite_float("kg", values["kg"])
    if p["kg"] <= 0.0:
        # G at or below the keel: the friction's radius r_f turns negative, a hull of no ship
        raise InvalidArgumentError(f"kg = {p['kg']}: must be > 0 (m above the keel)")
    for name in ("bilge_keel_length", "bilge_keel_breadth"):
        p[name] = finite_float(name, values[name])
        if p[name] < 0.0:
            raise InvalidArgumentError(f"{name} = {p[name]}: must be >= 0 (m)")
    # bilge keels along more than the ship, or reaching past the centreline from each side
    if p["bilge_keel_length"] > p["lpp"]:
        raise InvalidArgumentError(
            f"bilge_keel_length = {p['bilge_keel_length']}: must be <= lpp = {p['lpp']} (m)"
        )
    if p["bilge_keel_breadth"] > 0.0 and p["bilge_keel_breadth"] >= 0.5 * p["beam"]:
        raise InvalidArgumentError(
            f"bilge_keel_breadth = {p['bilge_keel_breadth']}: must be < beam/2 = "
            f"{0.5 * p['beam']} (m)"
        )
    if (p["bilge_keel_length"] > 0.0) != (p["bilge_keel_breadth"] > 0.0):
        raise InvalidArgumentError(
            f"bilge_keel_length = {p['bilge_keel_length']}, bilge_keel_breadth = "
            f"{p['bilge_keel_breadth']}: give both (bilge keels) or neither (none)"
        )
    gm = values["gm"]
    if gm is not None:
        gm = finite_float("gm", gm)
        if gm <= 0.0:
            raise InvalidArgumentError(f"gm = {gm}: must be > 0 (m)")
    p["gm"] = gm
    return p


def _check_finite_ratios(ratios: dict[str, Any], p: dict[str, Any]) -> None:
    """Refuses particulars whose ratios overflow (a beam of 5e-324 m, ωn of 1e308 rad/s): the
    regressions would give inf or NaN, or name their own internal ratio.
    """
    for name, value in ratios.items():
        if np.all(np.isfinite(value)):
            continue
        inputs = ", ".join(f"{k} = {shown(float(v))}" for k, v in p.items()
                           if k in ("lpp", "beam", "draft", "kg", "bilge_keel_length",
                                    "bilge_keel_breadth"))  # fmt: skip
        if name == "ω̂":
            inputs = f"natural_frequency (rad/s) and beam = {shown(float(p['beam']))} m"
        raise InvalidArgumentError(
            f"{name} is not finite: the particulars are far outside any hull's ({inputs})"
        )


def _amplitude_and_frequency(
    amplitude: ArrayLike, frequency: ArrayLike
) -> tuple[FloatArray, FloatArray]:
    arrays = []
    for name, value, low, high in (
        ("amplitude", amplitude, 0.0, 0.5 * math.pi),
        ("natural_frequency", frequency, 0.0, math.inf),
    ):
        # the package's reading of numbers: a string, a bool or a complex is refused, an
        # integer beyond a float (10**400) named instead of an OverflowError
        array = float_array(name, value, ndim=None, finite=False)
        if array.size == 0:
            raise InvalidArgumentError(
                f"{name} = {shown(value)}: empty (shape {array.shape}): give at least one value"
            )
        bad = np.flatnonzero(~(np.isfinite(array) & (array > low)).ravel())
        if bad.size:
            number = array.ravel()[bad[0]]
            raise InvalidArgumentError(f"{name} = {number}: must be finite and > 0")
        over = np.flatnonzero((array > high).ravel())
        if over.size:
            number = array.ravel()[over[0]]
            raise InvalidArgumentError(
                f"{name} = {number} rad ({math.degrees(number):.4g} deg): must be <= pi/2 "
                "(amplitudes are in radians)"
            )
        arrays.append(array)
    try:
        phi, omega = np.broadcast_arrays(*arrays)
    except ValueError:
        raise InvalidArgumentError(
            f"amplitude (shape {arrays[0].shape}) and natural_frequency (shape "
            f"{arrays[1].shape}) do not broadcast together"
        ) from None
    return np.array(phi), np.array(omega)


def _out_of_range(ratios: dict[str, Any]) -> list[str]:
    messages = []
    for name, value in ratios.items():
        low, high = RANGES[name]
        values = np.asarray(value, dtype=np.float64)
        slack = 1e-9 * max(abs(low), abs(high))  # a bound met up to rounding is met
        if np.any(values < low - slack) or np.any(values > high + slack):
            messages.append(
                f"{name} = {_span(values)} is outside the range of the simplified Ikeda "
                f"regression, {low:g} to {high:g} ({_CITATION}): the result is an extrapolation"
            )
    return messages


def _span(value: Any) -> str:
    values = np.asarray(value, dtype=np.float64)
    low, high = float(values.min()), float(values.max())
    return f"{low:.4g}" if low == high else f"{low:.4g} to {high:.4g}"
