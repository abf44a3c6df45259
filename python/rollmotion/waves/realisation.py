"""Realisations of a seaway: the wave moment of one trajectory as a finite sum of harmonics.

.. math:: F_j(t) = \\sum_{k=0}^{N-1} a_{jk} \\cos(\\omega_{jk} t + \\varphi_{jk})

Every component carries one N-th of the excitation's variance m0 = ∫S_F dω. Its frequency is
drawn from the density S_F/m0 restricted to the k-th of N bins of equal energy (stratified
sampling: ω_jk = C⁻¹((k + u_jk)/N), C the cumulative energy of the piecewise-linear S_F), so
that

- the ensemble is exact at second order for any N: E[Σ_k g(ω_jk)·m0/N] = ∫g·S_F dω for every
  g, hence E[F²] = m0 and a linear ship's mean-square roll is ∫|H|²·S_F exactly;
- the frequencies of a record are random reals, never multiples of a common step, so the record
  has no period and does not repeat within any duration (an equally spaced set repeats after
  2π/Δω); :meth:`Realisation.repeat_correlation` measures how close it comes to itself.

Phases are uniform in [0, 2π); amplitudes are √(2·m0/N) (``amplitudes="equal"``) or Rayleigh
with the same mean square (``"rayleigh"``: a² exponential, mean 2·m0/N), which makes F Gaussian
over the ensemble at any instant as N grows.

The random numbers of trajectory j are fixed by (seed, j) alone: component k takes the four
64-bit words of the counter-based generator Philox4x64-10 (Salmon et al., SC'11; numpy's
``Philox``) at key (seed, 0x7365617761790001) and counter (k + 1, j, 0, 0): word 0 for the
frequency, 1 for the phase, 2 for the amplitude, each as (w >> 11)·2⁻⁵³ in [0, 1), as numpy's
``Generator.random``. So a trajectory's forcing does not depend on the threads, chunks, blocks
or dask split that computed it, or on how many other trajectories there are.
"""

from __future__ import annotations

import functools
import math
import numbers
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _rollcore
from .._validation import (
    finite_float,
    first_bad,
    flag,
    float_array,
    index_text,
    positive_int,
    shown,
)
from ..errors import InvalidArgumentError, OutputTooLargeError, RangeWarning
from .excitation import Excitation

if TYPE_CHECKING:
    from ..models import Harmonics

__all__ = [
    "DEFAULT_COMPONENTS",
    "MAX_COMPONENTS",
    "SEAWAY_KEY",
    "Realisation",
    "core_seaway",
    "draw_components",
    "realisation",
    "realisations",
]

FloatArray = NDArray[np.float64]

#: Components per realisation when none is given. See the README section "Irregular seas".
DEFAULT_COMPONENTS = 100
#: The second word of every seaway's Philox key ("seaway" and a format version), so that the
#: same seed used for something else draws other numbers.
SEAWAY_KEY: int = _rollcore.SEAWAY_KEY
#: The most components a :class:`Seaway` takes (a sweep tile holds about 6 kB per component).
MAX_COMPONENTS = 1_000_000
#: The largest phase ω·t (rad) at which :meth:`Realisation.moment` sums the components: its
#: rounding is 2.4e-4 rad there.
MAX_PHASE = 2.0**40
#: A record whose autocorrelation comes back above this within its duration is flagged.
REPEAT_LIMIT = 0.5
#: The most (lag, component) pairs :meth:`Realisation.repeat_correlation` evaluates (a few
#: seconds; at least 64 components are counted); a longer record is searched over its first
#: lags only, with a warning.
REPEAT_WORK = 2**31
# the repeat check's blocks of lags: at most about 1e6 cosines of offsets per chunk of
# components, ρ held 2**20 lags at a time, and matrix products below OpenBLAS's threading
# threshold (M·N·K < 2**18): on a loaded machine its threads made the check 4 times slower
# (32 ms against 7.6 ms at N = 100 over 3 h, load 4)
_LAG_BLOCK = 256
_OFFSET_VALUES = 1_000_000
_PRODUCT_VALUES = 1 << 18
_RHO_VALUES = 1 << 20
# bytes of one drawn component in the arrays of `realisations` (amplitude, frequency, phase)
_COMPONENT_BYTES = 3 * 8

AmplitudeKind = Literal["equal", "rayleigh"]


def seed_value(seed: Any) -> int:
    """``seed`` as an integer in [0, 2⁶⁴), or an error naming it."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral):
        raise InvalidArgumentError(f"seed = {seed!r}: must be an integer in [0, 2**64)")
    value = int(seed)
    if not 0 <= value < 2**64:
        raise InvalidArgumentError(f"seed = {value}: must be an integer in [0, 2**64)")
    return value


def index_value(index: Any, name: str = "index") -> int:
    """``index`` as an integer in [0, 2⁶⁴), or an error naming it (as ``name``)."""
    if isinstance(index, bool) or not isinstance(index, numbers.Integral):
        raise InvalidArgumentError(f"{name} = {shown(index)}: must be an integer >= 0")
    value = int(index)
    if not 0 <= value < 2**64:
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be an integer in [0, 2**64)")
    return value


def _kind(amplitudes: Any) -> AmplitudeKind:
    if amplitudes not in ("equal", "rayleigh"):
        raise InvalidArgumentError(f"amplitudes = {amplitudes!r}: must be 'equal' or 'rayleigh'")
    kind: AmplitudeKind = amplitudes
    return kind


def _check_excitation(excitation: Any) -> Excitation:
    if not isinstance(excitation, Excitation):
        raise InvalidArgumentError(
            f"excitation = {excitation!r}: must be a rollmotion.waves.Excitation "
            "(from rm.waves.beam_sea or rm.waves.excitation)"
        )
    if not excitation.m0 > 0:
        raise InvalidArgumentError("excitation: has no energy (∫S_F dω = 0)")
    return excitation


@functools.lru_cache(maxsize=16)
def _core(excitation: Excitation, seed: int, n: int, kind: AmplitudeKind) -> _rollcore.CoreSeaway:
    return _rollcore.CoreSeaway(excitation.frequency, excitation.density, seed=seed,
                                components=n, rayleigh=kind == "rayleigh")  # fmt: skip


def core_seaway(
    excitation: Excitation, seed: int, components: int | None, amplitudes: AmplitudeKind
) -> _rollcore.CoreSeaway:
    """The core's seaway of these (already checked) arguments, built once and kept."""
    n = DEFAULT_COMPONENTS if components is None else components
    return _core(excitation, seed, n, amplitudes)


def first_repeat_peak(
    excitation: Excitation,
    seed: int,
    components: int | None,
    amplitudes: AmplitudeKind,
    duration: float,
) -> tuple[float, float]:
    """:func:`repeat_peak` of realisation 0 of the seaway (``excitation``, ``seed``,
    ``components``, ``amplitudes``, all already checked) over ``duration`` (s): the sweep's
    repeat check, computed once per seaway and duration and kept (an LRU of 32, keyed like the
    core's seaway by the excitation itself, frozen with read-only arrays, and the numbers that
    fix the draw), so that the sweeps of one seaway pay for it once.

    Returns
    -------
    rho, searched : float
        As :func:`repeat_peak`.
    """
    n = DEFAULT_COMPONENTS if components is None else components
    return _first_repeat_peak(excitation, seed, n, amplitudes, float(duration))


@functools.lru_cache(maxsize=32)
def _first_repeat_peak(excitation: Excitation, seed: int, n: int, kind: AmplitudeKind,
                       duration: float) -> tuple[float, float]:  # fmt: skip
    amplitude, frequency, _ = draw_components(excitation, seed=seed, index=0, components=n,
                                              amplitudes=kind)  # fmt: skip
    return repeat_peak(amplitude, frequency, duration)


def _check_size(count: int, n: int, max_bytes: int) -> None:
    """Refuses arrays of 3·count·n doubles beyond ``max_bytes``, before the core allocates."""
    size = _COMPONENT_BYTES * count * (n + 1)  # and one realisation's scratch
    if size > max_bytes:
        asked = f"count = {count}, components = {n}" if count > 1 else f"components = {n}"
        raise OutputTooLargeError(
            f"{asked}: the components would take {size} bytes ({size / 2**30:.3f} GiB), more "
            f"than max_bytes = {max_bytes} ({max_bytes / 2**30:.3f} GiB): ask for fewer "
            "trajectories or components, or raise max_bytes"
        )


def realisations(
    excitation: Excitation,
    *,
    seed: int,
    first: int,
    count: int,
    components: int | None = None,
    amplitudes: AmplitudeKind = "equal",
    max_bytes: int = _rollcore.DEFAULT_MAX_BYTES,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(amplitude, frequency, phase), each (count, N), of trajectories ``first..first + count``
    of the seaway ``seed``, as the sweep draws them.

    Parameters
    ----------
    excitation : Excitation
        The moment spectrum S_F(ω) (from :func:`beam_sea` or :func:`excitation`).
    seed : int
        The seaway's seed, in [0, 2⁶⁴).
    first : int
        The index of the first trajectory, in [0, 2⁶⁴).
    count : int
        How many trajectories, >= 1 (first + count <= 2⁶⁴).
    components : int, optional
        N, the number of harmonics (default :data:`DEFAULT_COMPONENTS`).
    amplitudes : {"equal", "rayleigh"}
        √(2·m0/N) each, or Rayleigh with that mean square.
    max_bytes : int
        The most memory (bytes) the arrays may take, 3·8·count·N (default 2 GiB, as
        :func:`rollmotion.sweep`).

    Returns
    -------
    amplitude, frequency, phase : ndarray
        Each (count, N), in rad/s², rad/s and rad.

    Raises
    ------
    InvalidArgumentError
        Not an Excitation, one without energy, a bad seed, index, count, number of components
        or max_bytes.
    OutputTooLargeError
        Arrays beyond ``max_bytes``, refused before anything is allocated; the message names
        ``count`` and ``components`` and gives the size.
    MemoryError
        Arrays within ``max_bytes`` that the allocator refuses; all three are reserved before
        any is written, so a refusal costs no memory. Under the operating system's overcommit a
        granted reservation can still run out when written: ``max_bytes`` is the bound that
        holds everywhere.

    Notes
    -----
    The components are drawn with the interpreter released, and Ctrl-C stops the draw between
    blocks of 2²⁰ components.
    """
    excitation = _check_excitation(excitation)
    n = DEFAULT_COMPONENTS if components is None else positive_int("components", components)
    count = positive_int("count", count)
    first = index_value(first, "first")
    if first + count > 2**64:
        raise InvalidArgumentError(f"first + count = {first + count}: must be <= 2**64")
    _check_size(count, n, positive_int("max_bytes", max_bytes))
    core = core_seaway(excitation, seed_value(seed), n, _kind(amplitudes))
    return core.components(first, count)


def draw_components(
    excitation: Excitation,
    *,
    seed: int,
    index: int,
    components: int | None = None,
    amplitudes: AmplitudeKind = "equal",
    max_bytes: int = _rollcore.DEFAULT_MAX_BYTES,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(amplitude, frequency, phase) of trajectory ``index`` of the seaway ``seed``: arrays of N
    components, in rad/s², rad/s and rad; see the module's description of how they are drawn.

    Parameters
    ----------
    excitation : Excitation
        The moment spectrum S_F(ω) (from :func:`beam_sea` or :func:`excitation`).
    seed : int
        The seaway's seed, in [0, 2⁶⁴).
    index : int
        The trajectory's index in its sweep, in [0, 2⁶⁴).
    components : int, optional
        N, the number of harmonics (default :data:`DEFAULT_COMPONENTS`).
    amplitudes : {"equal", "rayleigh"}
        √(2·m0/N) each, or Rayleigh with that mean square.
    max_bytes : int
        The most memory (bytes) the arrays may take, 3·8·N (default 2 GiB).

    Returns
    -------
    amplitude, frequency, phase : ndarray
        N values each, in rad/s², rad/s and rad.

    Raises
    ------
    InvalidArgumentError
        Not an Excitation, one without energy, a bad seed, index, number of components or
        max_bytes.
    OutputTooLargeError
        Arrays beyond ``max_bytes`` (N above 89 million by default), refused before anything is
        allocated.
    MemoryError
        Arrays within ``max_bytes`` that the allocator refuses (see :func:`realisations`).
    """
    a, w, p = realisations(excitation, seed=seed, first=index_value(index), count=1,
                           components=components, amplitudes=amplitudes,
                           max_bytes=max_bytes)  # fmt: skip
    return a[0], w[0], p[0]


@dataclass(frozen=True, eq=False)
class Realisation:
    """One trajectory's wave moment ``F(t) = Σ_k amplitude[k]·cos(frequency[k]·t + phase[k])``.

    Attributes
    ----------
    amplitude, frequency, phase : ndarray (N,)
        rad/s² (moment per unit roll inertia), rad/s and rad.
    seed, index : int
        What fixes it: the seaway's seed and the trajectory's index.
    duration : float
        The record length (s) it was checked for.
    """

    amplitude: FloatArray
    frequency: FloatArray
    phase: FloatArray
    seed: int
    index: int
    duration: float

    def __len__(self) -> int:
        return len(self.amplitude)

    def moment(self, t: ArrayLike) -> FloatArray:
        """F(t) by the direct sum, in blocks so that memory stays small.

        Parameters
        ----------
        t : array_like
            Times (s).

        Returns
        -------
        ndarray
            F(t) (rad/s², a moment per unit roll inertia), of the shape of ``t``.

        Raises
        ------
        InvalidArgumentError
            ``t`` not an array of finite real numbers, or a time at which the phase ω·t of a
            component is beyond 2⁴⁰ rad (|t| > 4e11 s at 2.5 rad/s), where its rounding
            (2.4e-4 rad) no longer leaves the sum its meaning.
        """
        t = float_array("t", t, ndim=None, finite=True)
        top = float(np.max(np.abs(self.frequency))) if len(self) else 0.0
        with np.errstate(over="ignore"):
            index = first_bad(np.abs(t) * top > MAX_PHASE)
        if index is not None:
            raise InvalidArgumentError(
                f"t{index_text(index)} = {shown(t[index])}: the phase ω·t of the component at "
                f"{top:.4g} rad/s is beyond 2**40 rad, where it is not resolved (|t| <= "
                f"{MAX_PHASE / top:.4g} s)"
            )
        flat = t.ravel()
        out = np.empty_like(flat)
        step = max(1, 2_000_000 // max(1, len(self)))
        for start in range(0, len(flat), step):
            block = flat[start : start + step]
            angle = np.multiply.outer(block, self.frequency) + self.phase
            out[start : start + step] = np.cos(angle) @ self.amplitude
        return out.reshape(t.shape)

    @property
    def harmonics(self) -> Harmonics:
        """The same sum as a model's wave moment: ``dataclasses.replace(ship,
        forcing=real.harmonics)`` in :func:`rollmotion.simulate` reproduces the sweep's
        trajectory ``index``, bit for bit when the seaway's ``evaluation="direct"`` (both step
        the components' canonical phasors), within about 1e-12 of the roll rms when it is
        ``"interpolated"``.

        Returns
        -------
        rollmotion.Harmonics
            The N components (rad/s², rad/s, rad).
        """
        from ..models import Harmonics

        return Harmonics(
            tuple(self.amplitude.tolist()),
            tuple(self.frequency.tolist()),
            tuple(self.phase.tolist()),
        )

    @property
    def variance(self) -> float:
        """The time-average of F² over an infinitely long record: Σ a²/2."""
        return float(0.5 * np.sum(self.amplitude**2))

    def repeat_correlation(self, duration: float | None = None) -> float:
        """How close the record comes to repeating itself within ``duration`` (default: its own).

        The largest autocorrelation ρ(τ) = Σa²·cos(ωτ) / Σa² over lags τ from twice the time
        ρ first falls below 1/2 up to the duration: 1 for a record that repeats exactly (an
        equally spaced set of frequencies at τ = 2π/Δω), about √(2·ln(B·T)/N) for N random
        frequencies over a band B. A record shorter than that (ρ does not fall below 1/2
        within it: shorter than its correlation time) has no lag at which to repeat: 0.

        The lags are spaced π/(8·ω_max) (ρ within 2 % of its maxima) and ρ is evaluated in
        blocks of lags as matrix products (``repeat_peak``). At most ``REPEAT_WORK``
        (lag, component) pairs are evaluated: a longer record is searched over its first lags
        only, with a warning, and the result is then a lower bound.

        Parameters
        ----------
        duration : float, optional
            The record length (s), > 0; by default the realisation's own.

        Returns
        -------
        float
            The largest ρ(τ), between 0 and 1.

        Warns
        -----
        RangeWarning
            The record is too long to search in full (more than ``REPEAT_WORK`` lags ×
            components): the lags searched and the duration are given.

        Raises
        ------
        InvalidArgumentError
            A ``duration`` that is not finite and > 0.
        """
        duration = self.duration if duration is None else finite_float("duration", duration)
        if not duration > 0:
            raise InvalidArgumentError(f"duration = {duration}: must be > 0 (s)")
        rho, searched = repeat_peak(self.amplitude, self.frequency, duration)
        if searched < duration:
            warnings.warn(
                f"repeat_correlation: searched lags up to {searched:.4g} s of the duration "
                f"{duration:g} s only (the lags of {len(self.frequency)} components over it are "
                f"more than REPEAT_WORK = {REPEAT_WORK} pairs); the value is a lower bound",
                RangeWarning,
                stacklevel=2,
            )
        return rho

    def __repr__(self) -> str:
        return (
            f"Realisation(seed={self.seed}, index={self.index}, {len(self)} components over "
            f"{self.frequency.min():.4g}..{self.frequency.max():.4g} rad/s, "
            f"std {math.sqrt(self.variance):.4g} rad/s²)"
        )


def repeat_peak(
    amplitude: FloatArray, frequency: FloatArray, duration: float
) -> tuple[float, float]:
    """The largest ρ(τ) = Σa²·cos(ωτ) / Σa² of a record over the lags τ = j·δ, δ = π/(8·max ω),
    from twice the first lag where ρ < 1/2 up to ``duration`` (s); 0 when ρ does not fall
    below 1/2 within it (a record shorter than its correlation time cannot repeat).

    The lags j = J·b + m, in blocks of b ≈ √(lags) (at most ``_LAG_BLOCK``), split cos(ω·τ) by
    the angle-addition formula into two matrix products, of the cosines and sines of the block
    starts J·b·δ and of the offsets m·δ, so that only about 4·√(lags)·N cosines are taken; the
    components go in chunks of at most ``_OFFSET_VALUES`` offset values, their sums added up,
    so that memory stays bounded for any N. At most ``REPEAT_WORK`` (lag, component) pairs are
    evaluated (at least 64 components counted).

    Returns
    -------
    rho : float
        The largest ρ, between 0 and 1 (a lower bound when not every lag was searched).
    searched : float
        ``duration`` when every lag was searched, else the longest lag searched (s).
    """
    w = np.asarray(frequency, dtype=np.float64)
    a2 = np.asarray(amplitude, dtype=np.float64) ** 2
    weights = a2 / np.sum(a2)
    n = len(w)
    dtau = math.pi / (8.0 * max(float(np.max(np.abs(w))), 1e-300))
    every = int(min(duration / dtau, 2.0**62)) + 1
    lags = min(every, max(2, REPEAT_WORK // max(n, 64)))  # few components: the per-lag work counts
    block = max(1, min(_LAG_BLOCK, math.isqrt(lags - 1) + 1))
    # components at a time: offsets within _OFFSET_VALUES, products within _PRODUCT_VALUES
    chunk = max(1, min(n, _OFFSET_VALUES // block, _PRODUCT_VALUES // block))
    parts = [slice(c, min(c + chunk, n)) for c in range(0, n, chunk)]
    offset_lags = np.arange(block) * dtau

    def offsets(part: slice) -> tuple[FloatArray, FloatArray]:
        angle = np.multiply.outer(w[part], offset_lags)  # (chunk, block)
        return np.cos(angle), np.sin(angle)

    kept = offsets(parts[0]) if len(parts) == 1 else None  # else recomputed per pass
    blocks = -(-lags // block)
    per_pass = max(1, _RHO_VALUES // block)  # the blocks of ρ held at once
    first, best = -1, 0.0
    for b0 in range(0, blocks, per_pass):
        b1 = min(b0 + per_pass, blocks)
        rho = np.zeros((b1 - b0, block))
        for part in parts:
            cos_offsets, sin_offsets = kept if kept is not None else offsets(part)
            wp, wt = w[part], weights[part]
            starts = max(1, _PRODUCT_VALUES // (len(wp) * block))  # M·K·block < the threshold
            for j0 in range(b0, b1, starts):
                j1 = min(j0 + starts, b1)
                phase = np.multiply.outer(np.arange(j0, j1) * (block * dtau), wp)
                rho[j0 - b0 : j1 - b0] += (np.cos(phase) * wt) @ cos_offsets - (
                    np.sin(phase) * wt
                ) @ sin_offsets
        base = b0 * block
        flat = rho.ravel()[: lags - base]
        if first < 0:
            below = np.flatnonzero(flat < 0.5)
            if below.size == 0:
                continue
            first = base + int(below[0])
        rest = flat[max(0, 2 * first - base) :]
        if rest.size:
            best = max(best, float(rest.max()))
    # ρ(τ) of a record that repeats exactly sums to 1 + an ulp (1.0000000000000002)
    return min(best, 1.0), duration if lags == every else (lags - 1) * dtau


def realisation(
    excitation: Excitation,
    *,
    seed: int,
    index: int,
    duration: float,
    components: int | None = None,
    amplitudes: AmplitudeKind = "equal",
    check: bool = True,
) -> Realisation:
    """The wave moment of trajectory ``index`` of the seaway ``seed``, as the sweep draws it.

    Parameters
    ----------
    excitation : Excitation
        The moment spectrum S_F(ω) (from :func:`beam_sea` or :func:`excitation`).
    seed : int
        The seaway's seed, in [0, 2⁶⁴).
    index : int
        The trajectory's index in its sweep (0 for the first), in [0, 2⁶⁴).
    duration : float
        The record length (s), > 0, over which it must not repeat.
    components : int, optional
        N, the number of harmonics (default :data:`DEFAULT_COMPONENTS`, 100).
    amplitudes : {"equal", "rayleigh"}
        √(2·m0/N) each, or Rayleigh with that mean square.
    check : bool
        Measure :meth:`Realisation.repeat_correlation` over ``duration`` and issue a
        :class:`~rollmotion.RangeWarning` when it exceeds 0.5 (too few components).

    Returns
    -------
    Realisation

    Warns
    -----
    RangeWarning
        With ``check``: the record comes back above 0.5 of itself within ``duration``, or is
        too long for the check to search in full.

    Raises
    ------
    InvalidArgumentError
        A bad excitation, seed, index, duration or number of components.
    """
    duration = finite_float("duration", duration)
    if duration <= 0:
        raise InvalidArgumentError(f"duration = {duration}: must be > 0 (s)")
    a, w, p = draw_components(
        excitation, seed=seed, index=index, components=components, amplitudes=amplitudes
    )
    out = Realisation(a, w, p, seed_value(seed), index_value(index), duration)
    if flag("check", check):
        rho = out.repeat_correlation()
        if rho > REPEAT_LIMIT:
            warnings.warn(
                f"realisation: with {len(out)} components the record comes back to "
                f"{rho:.2f} of itself within {duration:g} s; use more components",
                RangeWarning,
                stacklevel=2,
            )
    return out
