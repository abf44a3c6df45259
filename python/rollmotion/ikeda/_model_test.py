"""The Ikeda estimate beside a measured roll decay: ζ against amplitude, and the decay itself.

A model test is run at a scale λ with Froude similarity: lengths L_m = L_s/λ, volumes ∇_s/λ³,
times t_m = t_s/√λ, frequencies ω_m = ω_s·√λ; angles, Cb, Cm and the damping ratio ζ are the
same at both scales, except for what depends on the Reynolds number. In the simplified Ikeda
method that is the friction term: B̂_F ∝ √(ν·ω/L), so at one ω̂ (ω ∝ L^(-1/2)) B̂_F ∝
√ν·L^(-3/4), λ^(3/4) times larger at model scale in the same water. The comparison with the
measurement is therefore made with the particulars scaled down to the model and the basin's
water, at the measured natural frequency; the full-scale estimate is given beside it.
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

from .._validation import finite_float
from ..errors import InvalidArgumentError, RangeWarning
from ._fit import FittedDamping, from_ikeda
from ._simplified import IkedaDamping, particulars_note, simplified

if TYPE_CHECKING:
    import pandas
    from matplotlib.figure import Figure

    from ..decay import DecayAnalysis
    from ..tables import Table

__all__ = ["DecayComparison", "compare_decay", "froude_scale"]

FloatArray = NDArray[np.float64]

#: How each particular scales with λ under Froude similarity: the power of λ it is divided by.
FROUDE_POWERS = {
    "lpp": 1.0,
    "beam": 1.0,
    "draft": 1.0,
    "kg": 1.0,
    "gm": 1.0,
    "bilge_keel_length": 1.0,
    "bilge_keel_breadth": 1.0,
    "displacement": 3.0,
    "natural_period": 0.5,
    "natural_frequency": -0.5,
    "cb": 0.0,
    "cmid": 0.0,
}

#: ITTC sea water at 15 °C (m²/s), the default viscosity of the full-scale estimate.
SEA_WATER_NU = 1.1892e-6


def froude_scale(particulars: Mapping[str, float | None], scale: float) -> dict[str, float | None]:
    """Particulars at model scale 1:λ from those at full scale, by Froude similarity.

    Lengths (lpp, beam, draft, kg, gm, bilge_keel_length, bilge_keel_breadth) are divided by λ,
    the displacement (volume, m³) by λ³, the natural period by √λ; the natural frequency is
    multiplied by √λ; cb and cmid are unchanged. None stays None.

    Parameters
    ----------
    particulars : mapping
        Full-scale values by name (m, m³, s, rad/s).
    scale : float
        λ, the full-scale length over the model's (> 0; 1 for none).

    Returns
    -------
    dict
        The same names at model scale.

    Raises
    ------
    InvalidArgumentError
        ``particulars`` that is not a mapping, a name that is not one of the above, or a scale
        that is not finite and > 0.
    """
    lam = finite_float("scale", scale)
    if lam <= 0.0:
        raise InvalidArgumentError(f"scale = {lam}: must be > 0")
    out: dict[str, float | None] = {}
    for name, value in _mapping(particulars).items():
        if name not in FROUDE_POWERS:
            raise InvalidArgumentError(
                f"{name} = {value!r}: not a particular that Froude scaling knows "
                f"({', '.join(FROUDE_POWERS)})"
            )
        out[name] = (
            None if value is None else finite_float(name, value) / lam ** FROUDE_POWERS[name]
        )
    return out


def _mapping(particulars: Any) -> Mapping[str, Any]:
    """``particulars`` when it is a mapping of names, or an error."""
    if isinstance(particulars, Mapping) and all(isinstance(k, str) for k in particulars):
        return particulars
    shown = repr(particulars)
    shown = shown if len(shown) <= 80 else shown[:77] + "..."
    raise InvalidArgumentError(
        f"particulars = {shown}: must be a mapping of name -> value (a dict such as "
        "{'lpp': 320.0, 'beam': 58.0, ...})"
    )


@dataclass(frozen=True, eq=False)
class DecayComparison:
    """The simplified Ikeda method beside a measured free roll decay (see :func:`compare_decay`).

    Attributes
    ----------
    analysis : DecayAnalysis
        The measured decay's peaks, cycles and periods (:func:`rollmotion.decay.analyze`).
    scale : float
        λ of the model test.
    model : IkedaDamping
        The Ikeda estimate at model scale (the basin's water), at the measured natural frequency
        and the measured cycles' amplitudes.
    ship : IkedaDamping
        The same at full scale (frequency ω_m/√λ, sea water).
    damping : FittedDamping
        The model-scale Ikeda damping as d1 and d2 of a roll model (normalised by (I + A)).
    t, measured, simulated : ndarray
        The record from the release on (s, model scale; rad) and the decay simulated with that
        damping and the linear restoring ωn² from the same release.
    """

    analysis: DecayAnalysis
    scale: float
    model: IkedaDamping
    ship: IkedaDamping
    damping: FittedDamping
    t: FloatArray
    measured: FloatArray
    simulated: FloatArray

    @property
    def amplitude(self) -> FloatArray:
        """The measured cycles' amplitudes (rad)."""
        return self.analysis.cycle_amplitudes

    @property
    def zeta_measured(self) -> FloatArray:
        """ζ of each measured cycle (logarithmic decrement)."""
        return self.analysis.damping_ratios

    @property
    def zeta_ikeda(self) -> FloatArray:
        """ζ of the Ikeda estimate at model scale, at the cycles' amplitudes."""
        return self.model.damping_ratio

    @property
    def zeta_ikeda_ship(self) -> FloatArray:
        """ζ of the Ikeda estimate at full scale, at the same amplitudes."""
        return self.ship.damping_ratio

    @property
    def ratio(self) -> FloatArray:
        """ζ_Ikeda / ζ_measured per cycle (model scale): above 1, the method over-predicts."""
        return np.asarray(self.zeta_ikeda / self.zeta_measured)

    def table(self) -> Table:
        """ζ against amplitude, measured and estimated, and the components, per cycle.

        Its notes hold the scale, the fitted d1 and d2, the conventions, the particulars at
        both scales and every RangeWarning of the estimate; ``table().to_csv(path)`` writes
        them as ``#`` lines after the header (read it back with
        ``pandas.read_csv(path, comment="#")``, see :meth:`rollmotion.Table.to_csv`).
        """
        from ..tables import Table

        columns = {
            "amplitude_deg": np.degrees(self.amplitude),
            "zeta_measured": self.zeta_measured,
            "zeta_ikeda": self.zeta_ikeda,
            "ratio": self.ratio,
            "zeta_ikeda_ship": self.zeta_ikeda_ship,
        }
        columns |= {
            f"{name}": getattr(self.model, name)
            for name in ("friction", "wave", "eddy", "bilge_keel")
        }
        notes = [
            f"model scale 1:{self.scale:g}; T_n = {self.analysis.natural_period:.4f} s measured; "
            f"the components are B^ at model scale; zeta_ikeda_ship at full scale",
            f"d1 = {self.damping.linear:.5g} 1/s, d2 = {self.damping.quadratic:.5g} 1/rad "
            f"(model scale), fit error {100 * self.damping.fit_error:.2g} %",
            f"B^ = B44/(rho V B^2) sqrt(B/2g); OG = d - KG = {self.ship.og:.4g} m at full scale "
            "(Ikeda's, positive downwards); simplified Ikeda method (Kawahara et al. 2009)",
            f"full-scale particulars: {particulars_note(self.ship.particulars())}",
            f"model-scale particulars: {particulars_note(self.model.particulars())}",
            *self.model.out_of_range,
        ]
        formats = {"amplitude_deg": ".3f", "ratio": ".3f"}
        formats |= dict.fromkeys(("zeta_measured", "zeta_ikeda", "zeta_ikeda_ship"), ".5f")
        formats |= dict.fromkeys(("friction", "wave", "eddy", "bilge_keel"), ".4e")
        units = dict.fromkeys(columns, "-") | {"amplitude_deg": "deg"}
        return Table.from_columns(
            "Simplified Ikeda method against the measured decay", columns, formats, notes, units
        )

    def to_pandas(self) -> pandas.DataFrame:
        """The per-cycle table as a DataFrame (needs pandas)."""
        return self.table().to_pandas()

    def plot(self, path: str | os.PathLike[str] | None = None) -> Figure:
        """ζ against amplitude and the decays; see :func:`rollmotion.plotting.ikeda_decay`.

        Parameters
        ----------
        path : path-like, optional
            Where to write the figure (PNG, PDF or SVG by its suffix).

        Returns
        -------
        matplotlib.figure.Figure

        Raises
        ------
        MissingDependencyError
            matplotlib is not installed (the extra ``[plot]``).
        """
        from ..plotting.ikeda import ikeda_decay

        return ikeda_decay(self, path=path)


def compare_decay(
    t: ArrayLike,
    x: ArrayLike,
    *,
    particulars: Mapping[str, float | None],
    scale: float = 1.0,
    rho: float = 1000.0,
    nu: float = 1.14e-6,
    g: float = 9.81,
    ship_rho: float = 1025.0,
    ship_nu: float = SEA_WATER_NU,
) -> DecayComparison:
    """The simplified Ikeda method set beside a measured free roll decay.

    The record (model scale, angles in rad) is analysed (:func:`rollmotion.decay.analyze`);
    the Ikeda damping is computed with the particulars Froude-scaled to the model
    (:func:`froude_scale`), the basin's water, the measured natural frequency and the measured
    cycles' amplitudes, and at full scale beside it; its ζ is compared cycle by cycle, and a
    decay is simulated from the measured release with the fitted Ikeda damping
    (:func:`rollmotion.ikeda.from_ikeda`) and the linear restoring ωn², the measured ωn.

    Parameters
    ----------
    t, x : array_like
        The decay record at model scale: times (s) and roll angles (rad).
    particulars : mapping
        Full-scale ``lpp``, ``beam``, ``draft``, ``cb``, ``cmid``, ``kg``, ``gm`` (m) and
        optionally ``bilge_keel_length`` and ``bilge_keel_breadth`` (m).
    scale : float
        λ, full-scale length over model length (1 when the record is at full scale).
    rho, nu, g : float
        The basin's water density (kg/m³), viscosity (m²/s) and gravity (m/s²).
    ship_rho, ship_nu : float
        The full-scale water's density and viscosity (default sea water at 15 °C).

    Returns
    -------
    DecayComparison

    Raises
    ------
    InvalidArgumentError
        A bad record (not a decay), ``particulars`` that is not a mapping, a missing or bad
        particular (``gm`` is required).

    Warns
    -----
    RangeWarning
        Particulars outside the simplified method's range (see :func:`simplified`).
    """
    from ..decay import analyze
    from ..models import Restoring, RollModel
    from ..simulate import simulate

    ship: dict[str, Any] = dict(_mapping(particulars))
    required = ("lpp", "beam", "draft", "cb", "cmid", "kg", "gm")
    missing = [name for name in required if ship.get(name) is None]
    unknown = sorted(set(ship) - {*required, "bilge_keel_length", "bilge_keel_breadth"})
    if missing or unknown:
        raise InvalidArgumentError(
            f"particulars: {', '.join(missing) or 'none'} missing, {', '.join(unknown) or 'none'}"
            f" unknown (needed: {', '.join(required)}; optional: bilge_keel_length, "
            "bilge_keel_breadth)"
        )
    lam = finite_float("scale", scale)
    model: dict[str, Any] = froude_scale(ship, lam)
    analysis = analyze(t, x)
    omega_n = analysis.natural_frequency
    amplitude = analysis.cycle_amplitudes
    with warnings.catch_warnings():
        # The same quantities are out of range at both scales: warn once, below.
        warnings.simplefilter("ignore", RangeWarning)
        ikeda_model = simplified(
            **model,
            natural_frequency=omega_n,
            amplitude=amplitude,
            rho=rho,
            nu=nu,
            g=g,
        )
        ikeda_ship = simplified(
            **ship,
            natural_frequency=omega_n / math.sqrt(lam),
            amplitude=amplitude,
            rho=ship_rho,
            nu=ship_nu,
            g=g,
        )
    for message in dict.fromkeys((*ikeda_model.out_of_range, *ikeda_ship.out_of_range)):
        warnings.warn(message, RangeWarning, stacklevel=2)
    damping = from_ikeda(ikeda_model)
    t_all = np.asarray(t, dtype=np.float64)
    x_all = np.asarray(x, dtype=np.float64)
    after = t_all >= analysis.t_start
    t_rec = t_all[after]
    step = min(analysis.sample_step, analysis.natural_period / 200.0)
    decay_model = RollModel(damping, Restoring(c1=omega_n**2))
    trajectory = simulate(
        decay_model, analysis.x_release, 0.0, t_end=float(t_rec[-1] - analysis.t_start), dt=step
    )
    simulated = analysis.offset + np.interp(t_rec - analysis.t_start, trajectory.t, trajectory.x)
    return DecayComparison(
        analysis=analysis,
        scale=lam,
        model=ikeda_model,
        ship=ikeda_ship,
        damping=damping,
        t=t_rec,
        measured=x_all[after],
        simulated=np.asarray(simulated),
    )
