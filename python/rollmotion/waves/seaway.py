"""A seaway for :func:`rollmotion.sweep`: every trajectory meets its own realisation.

.. math:: x_j'' + D(x_j') + R(x_j) = F_j(t), \\qquad
          F_j(t) = \\sum_k a_{jk}\\cos(\\omega_{jk} t + \\varphi_{jk})

F_j is the realisation of index j (:func:`rollmotion.waves.realisation`), drawn from (seed, j)
alone, so a sweep's results do not depend on how it was split.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

from .. import _rollcore
from .._validation import finite_float, positive_int
from ..errors import InvalidArgumentError
from .excitation import Excitation
from .realisation import (
    DEFAULT_COMPONENTS,
    MAX_COMPONENTS,
    AmplitudeKind,
    Realisation,
    _check_excitation,
    _kind,
    core_seaway,
    index_value,
    realisation,
    seed_value,
)

__all__ = ["Seaway"]

# The seaway state of one sweep tile (``rollcore::seaway::lanes::SeawayLanes``), per component
# and lane, in f64: the components (amplitude, frequency, phase) and the recurrences' y0, y1,
# 2·cos(ωΔ), e^(iωΔ), e^(iω·AΔ) and the anchor phasor (9 more); "direct" adds the canonical
# evaluation's amplitude and unit cosines (frequency, phase, rotation and carried phasor: 7).
_TILE_WORDS = {"interpolated": 12, "direct": 19}
# and one realisation's components, drawn lane by lane (3 f64 per component)
_DRAW_BYTES = 3 * 8
# what Seaway.realisation takes from the seaway, not from its caller
_FIXED = frozenset({"excitation", "seed", "components", "amplitudes"})


@dataclass(frozen=True, eq=False)
class Seaway:
    """Irregular beam seas for a sweep: one realisation of ``excitation`` per trajectory.

    Parameters
    ----------
    excitation : Excitation
        The moment spectrum S_F(ω) (:func:`beam_sea`, :func:`excitation`).
    seed : int
        Fixes every realisation, with the trajectory's index; in [0, 2⁶⁴).
    components : int, optional
        Harmonics per realisation, from 1 to 10⁶ (``realisation.MAX_COMPONENTS``); default
        100 (:data:`DEFAULT_COMPONENTS`). A sweep holds about 6 kB per component for each tile
        of 64 trajectories it runs at a time (:attr:`tile_bytes`).
    duration : float, optional
        The record length (s) the realisations are checked not to repeat within; by default
        the sweep's ``t_end``. A sweep longer than it is refused. It changes no result, so it
        is not part of a sweep store's identity.
    amplitudes : {"equal", "rayleigh"}
        √(2·m0/N) each, or Rayleigh with that mean square.
    warmup : float
        Roll and velocity rms per trajectory are taken over t >= warmup (s): the start-up
        transient from the initial state is left out.
    evaluation : {"interpolated", "direct"}
        How the core evaluates F at the RK4 stage times: "interpolated" advances the
        components on a coarse grid (by recurrences anchored on exact phasors) and interpolates
        with a band-limited filter (within 5e-12 of the rms of F for N = 100; about 20 times
        faster), "direct" steps every component's phasor at every stage time exactly as
        :func:`rollmotion.simulate` steps a model's :class:`~rollmotion.Harmonics`, so that
        trajectory j equals ``simulate`` of ``realisation(j).harmonics`` bit for bit (the
        reference; see :meth:`plan`).

    Raises
    ------
    InvalidArgumentError
        Not an Excitation, a bad seed, component count (not an integer from 1 to 1e6),
        duration, amplitude kind or warm-up.
    """

    excitation: Excitation
    seed: int
    components: int | None = None
    # what the sweep checks its record against, not what it computes: left out of a sweep
    # store's identity (a store resumes with a duration given, changed or dropped)
    duration: float | None = field(default=None, metadata={"identity": False})
    amplitudes: AmplitudeKind = "equal"
    warmup: float = 0.0
    evaluation: Literal["interpolated", "direct"] = "interpolated"

    def __post_init__(self) -> None:
        _check_excitation(self.excitation)
        object.__setattr__(self, "seed", seed_value(self.seed))
        n = DEFAULT_COMPONENTS if self.components is None else self.components
        n = positive_int("components", n)
        if n > MAX_COMPONENTS:
            raise InvalidArgumentError(
                f"components = {n}: must be <= {MAX_COMPONENTS} (a sweep holds about 6 kB per "
                "component for each tile of 64 trajectories; a few hundred hold the spectrum)"
            )
        object.__setattr__(self, "components", n)
        if self.duration is not None:
            duration = finite_float("duration", self.duration)
            if duration <= 0:
                raise InvalidArgumentError(f"duration = {duration}: must be > 0 (s)")
            object.__setattr__(self, "duration", duration)
        _kind(self.amplitudes)
        warmup = finite_float("warmup", self.warmup)
        if warmup < 0:
            raise InvalidArgumentError(f"warmup = {warmup}: must be >= 0 (s)")
        object.__setattr__(self, "warmup", warmup)
        if self.evaluation not in ("interpolated", "direct"):
            raise InvalidArgumentError(
                f"evaluation = {self.evaluation!r}: must be 'interpolated' or 'direct'"
            )

    @property
    def core(self) -> _rollcore.CoreSeaway:
        """The core's description of this seaway (built once per excitation and kept)."""
        return core_seaway(self.excitation, self.seed, self.components, self.amplitudes)

    def plan(self, dt: float) -> dict[str, float]:
        """How a sweep of step ``dt`` (s) evaluates the realisations: ``ratio`` R (stage values
        per coarse step of the components), ``taps`` W of the interpolating filter and
        its error ``bound`` per value relative to Σ|a_k| (R = 1, W = 0: direct).

        Parameters
        ----------
        dt : float
            The sweep's step (s).

        Returns
        -------
        dict of str to float
            ``ratio``, ``taps`` and ``bound``.

        Raises
        ------
        InvalidArgumentError
            A ``dt`` that is not finite and > 0.
        """
        step = finite_float("dt", dt)
        if not step > 0:
            raise InvalidArgumentError(f"dt = {step}: the step must be finite and > 0 (s)")
        if self.evaluation == "direct":
            return {"ratio": 1, "taps": 0, "bound": 0.0}
        ratio, taps, bound = self.core.plan(step)
        return {"ratio": ratio, "taps": taps, "bound": bound}

    @property
    def tile_bytes(self) -> int:
        """The memory (bytes) of the realisations of one sweep tile of ``LANES`` (64)
        trajectories: 8·64·12 bytes per component with "interpolated" (6.2 kB), 8·64·19 with
        "direct" (9.8 kB), and 24 per component for drawing them. A sweep holds one tile per
        thread at a time, on top of its outputs.

        Returns
        -------
        int
            Bytes, N·(8·LANES·words + 24).
        """
        words = _TILE_WORDS[self.evaluation]
        return self.n_components * (8 * _rollcore.LANES * words + _DRAW_BYTES)

    @property
    def n_components(self) -> int:
        """N, the harmonics per realisation."""
        assert self.components is not None
        return self.components

    def realisation(self, index: int, duration: float | None = None, **kwargs: Any) -> Realisation:
        """The wave moment of trajectory ``index`` (see :func:`rollmotion.waves.realisation`);
        ``duration`` defaults to the seaway's.

        Parameters
        ----------
        index : int
            The trajectory's index in its sweep, in [0, 2⁶⁴).
        duration : float, optional
            The record length (s) it must not repeat within; by default the seaway's.
        **kwargs
            Passed to :func:`rollmotion.waves.realisation`: ``check`` only (the seaway fixes
            the others).

        Returns
        -------
        Realisation

        Warns
        -----
        RangeWarning
            The record comes back above 0.5 of itself within ``duration`` (see
            :func:`rollmotion.waves.realisation`).

        Raises
        ------
        InvalidArgumentError
            No duration (neither given nor the seaway's), a bad index, a keyword other than
            ``check`` (the seaway's seed, components or amplitudes).
        """
        for name, value in kwargs.items():
            if name == "check":
                continue
            if name in _FIXED:
                why = f"fixed by the seaway ({name}={getattr(self, name)!r})"
            else:
                why = "not an argument"
            raise InvalidArgumentError(
                f"{name} = {value!r}: {why}; Seaway.realisation takes index, duration and check "
                "(make another Seaway for another seed, component count or amplitudes)"
            )
        duration = self.duration if duration is None else duration
        if duration is None:
            raise InvalidArgumentError("duration: the seaway has none; give one (s)")
        return realisation(
            self.excitation,
            seed=self.seed,
            index=index_value(index),
            duration=duration,
            components=self.components,
            amplitudes=self.amplitudes,
            **kwargs,
        )

    def __repr__(self) -> str:
        duration = "t_end" if self.duration is None else f"{self.duration:g} s"
        return (
            f"Seaway(seed={self.seed}, {self.components} {self.amplitudes} components, "
            f"duration {duration}, std {math.sqrt(self.excitation.m0):.4g} rad/s²)"
        )
