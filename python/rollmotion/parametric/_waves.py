"""GZ in longitudinal waves: the mean and the swing of the crest and trough curves.

.. math::

    R(x, t) = \\frac{\\omega_n^2}{GM}\\left(\\overline{GZ}(x)
              + \\cos(\\omega_e t + \\varphi_e)\\, \\widetilde{GZ}(x)\\right), \\qquad
    \\overline{GZ} = \\frac{GZ_c + GZ_t}{2},\\ \\widetilde{GZ} = \\frac{GZ_c - GZ_t}{2}

GZ_c with a wave crest amidships, GZ_t with a trough amidships, both at the same heel angles;
t = 0 (with φe = 0) has the crest amidships. The mean and the swing are each interpolated by
PCHIP, so R(x, t) is the crest's (trough's) GZ exactly at the tabulated angles, and between them
the sum of the two interpolants (PCHIP is not linear in the data).
"""

from __future__ import annotations

from typing import Any, NamedTuple

from numpy.typing import ArrayLike

from .._gz import GzRestoring
from .._validation import float_array, real_number
from ..errors import InvalidArgumentError
from ..models import Parametric

__all__ = ["WaveRestoring", "gz_in_waves"]


class WaveRestoring(NamedTuple):
    """R0 and R1 of a ship in longitudinal waves (see :func:`gz_in_waves`).

    Attributes
    ----------
    restoring : GzRestoring
        R0 = ωn²·(GZ_crest + GZ_trough)/(2·GM): the model's ``restoring``.
    variation : GzRestoring
        R1 = ωn²·(GZ_crest - GZ_trough)/(2·GM), scaled by the same ωn²/GM: the parametric
        term's ``restoring``.
    """

    restoring: GzRestoring
    variation: GzRestoring

    def parametric(
        self, frequency: float, phase: float = 0.0, amplitude: float = 1.0
    ) -> Parametric:
        """The parametric term ``amplitude·cos(frequency·t + phase)·R1(x)``.

        Parameters
        ----------
        frequency : float
            ωe, the encounter frequency (rad/s), >= 0 (see
            :func:`rollmotion.waves.encounter_frequency`).
        phase : float
            φe (rad): 0 has the crest amidships at t = 0.
        amplitude : float
            The scale of R1 (1: the tabulated wave).

        Returns
        -------
        Parametric
        """
        return Parametric(amplitude, frequency, phase, self.variation)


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
    """The restoring of a ship in longitudinal waves from its GZ curves on crest and trough.

    R0 = ωn²·(GZ_c + GZ_t)/(2·GM) and R1 = ωn²·(GZ_c - GZ_t)/(2·GM), two PCHIP tables (as
    :meth:`rollmotion.Restoring.from_gz`) scaled by the same factor ωn²/GM = ρ·g·∇/(I + A),
    which belongs to the ship (its displacement and roll inertia), not to the wave: ``gm`` and
    ``natural_frequency`` are one consistent pair. The usual pair (Bulian 2005; IMO MSC.1/Circ.
    1627, the second-generation criteria) is the calm-water one: give the calm-water GM and the
    calm-water natural frequency. By default ``gm`` is the slope at 0 of the mean curve, and
    ``natural_frequency`` is then read as the natural frequency of the mean curve.

    At the table's angles R0 ± R1 are the crest and trough curves exactly; between them the sum
    of the two interpolants is not the interpolant of the crest table (PCHIP is not linear in
    its data), by up to 2.2 % of the crest's largest moment in the guide's example
    (parametric.rst): give the angles densely where the curves bend.

    Parameters
    ----------
    angle : array_like
        Heel angles, strictly increasing from 0, at least 3 (rad, or deg with ``units``).
    crest, trough : array_like
        GZ (m) at those angles with a wave crest, and a trough, amidships; both 0 at angle 0.
    natural_frequency : float, optional
        ωn (rad/s) that goes with ``gm``; give this or ``natural_period``.
    natural_period : float, optional
        Tn = 2π/ωn (s).
    gm : float, optional
        The metacentric height (m) that goes with ωn: the calm-water GM of the loading condition
        with the calm-water ωn; default the mean curve's slope at 0 (m/rad).
    units : {"rad", "deg"}
        The unit of ``angle``.

    Returns
    -------
    WaveRestoring
        ``(restoring, variation)``: R0 for :class:`rollmotion.RollModel` and R1 for
        :class:`rollmotion.Parametric` (its :meth:`WaveRestoring.parametric` builds the term).

    Raises
    ------
    InvalidArgumentError
        Curves of another length than ``angle``, non-finite values, a crest or trough value
        other than 0 at angle 0, a mean curve (crest + trough)/2 with no positive slope at 0
        and no ``gm``, or anything :meth:`rollmotion.Restoring.from_gz` refuses.

    Examples
    --------
    >>> import numpy as np, rollmotion as rm
    >>> angle = np.arange(0, 61, 10.0)
    >>> crest = [0, 0.08, 0.15, 0.18, 0.15, 0.08, -0.02]
    >>> trough = [0, 0.25, 0.50, 0.70, 0.78, 0.70, 0.50]
    >>> ship = rm.Restoring.gz_in_waves(angle, crest, trough, natural_period=20.0, gm=1.0,
    ...                                 units="deg")
    >>> model = rm.RollModel(rm.Damping(linear=0.01), ship.restoring,
    ...                      parametric=ship.parametric(frequency=0.63))
    """
    angles = float_array("angle", angle, finite=False)  # the core checks the values
    crest_a = float_array("crest", crest)
    trough_a = float_array("trough", trough)
    if angles.size and angles[0] != 0.0:  # before crest[0]: a reversed table's cause is here
        raise InvalidArgumentError(
            f"angle[0] = {float(angles[0])!r}: must be 0 (the table starts upright, increasing)"
        )
    for name, values in (("crest", crest_a), ("trough", trough_a)):
        if values.size != angles.size:
            raise InvalidArgumentError(
                f"{name} has {values.size} values: must have one per angle ({angles.size})"
            )
        if values.size and values[0] != 0.0:
            raise InvalidArgumentError(
                f"{name}[0] = {float(values[0])!r}: must be 0 (GZ vanishes upright)"
            )
    kwargs = {"natural_frequency": natural_frequency, "natural_period": natural_period,
              "units": units}  # fmt: skip
    given = None if gm is None else real_number("gm", gm)
    r0 = _table("(crest + trough)/2", angles, (crest_a + trough_a) / 2, gm=given, **kwargs)
    r1 = _table("(crest - trough)/2", angles, (crest_a - trough_a) / 2, gm=r0.gm, **kwargs)
    return WaveRestoring(r0, r1)


def _table(name: str, angle: ArrayLike, levers: ArrayLike, **kwargs: Any) -> GzRestoring:
    """:meth:`GzRestoring.from_table` of a derived curve, its errors naming the curve (the core
    names its lever argument ``gz``, which gz_in_waves does not have).
    """
    try:
        return GzRestoring.from_table(angle, levers, **kwargs)
    except InvalidArgumentError as error:
        text = str(error)
        if not text.startswith("gz"):
            raise
        raise InvalidArgumentError(name + text[2:]) from None
