"""One trajectory by classical fixed-step RK4, computed in the Rust core."""

from __future__ import annotations

import cmath
import enum
import math
import os
import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from . import _rollcore
from ._validation import positive_int, real_number
from .errors import InvalidArgumentError, RangeWarning
from .models import Harmonic, Harmonics, RollModel

if TYPE_CHECKING:
    import pandas

__all__ = ["DEFAULT_MAX_BYTES", "UNITS", "Status", "Trajectory", "simulate"]

#: The default limit of one output, 2 GiB.
DEFAULT_MAX_BYTES: int = _rollcore.DEFAULT_MAX_BYTES
#: The units of a :class:`Trajectory`'s columns and of its ``t_status``, as its CSV's
#: ``# units:`` line gives them (moments per unit roll inertia).
UNITS: Mapping[str, str] = MappingProxyType({"t": "s", "x": "rad", "v": "rad/s", "a": "rad/s^2",
                                             "restoring": "rad/s^2", "damping": "rad/s^2",
                                             "t_status": "s"})  # fmt: skip

FloatArray = NDArray[np.float64]
_T = TypeVar("_T")


class Status(str, enum.Enum):
    """How a run ended."""

    COMPLETED = "completed"
    CAPSIZED = "capsized"
    NON_FINITE = "non_finite"
    #: A stage of a step went beyond the last angle of a GZ table, where the moment is unknown;
    #: the run keeps the state that step started from.
    OUT_OF_RANGE = "out_of_range"

    def __str__(self) -> str:
        return self.value


@dataclass(frozen=True, eq=False)
class Trajectory:
    """The kept points of one run.

    Attributes
    ----------
    t, x, v : ndarray
        Time (s), roll angle (rad) and roll velocity (rad/s).
    a, restoring, damping : ndarray
        Acceleration x'', restoring moment R(x) and damping moment D(x') at the same points.
    status : Status
        COMPLETED, CAPSIZED (|x| passed ``capsize_angle``), NON_FINITE (the state overflowed) or
        OUT_OF_RANGE (a step left a GZ table's range).
    t_status : float
        When the run ended: t_end, the capsize time (interpolated within the step), or the end
        of the step in which the state stopped being finite or left the table.
    model : RollModel
        The model integrated.
    """

    t: FloatArray
    x: FloatArray
    v: FloatArray
    a: FloatArray
    restoring: FloatArray
    damping: FloatArray
    status: Status
    t_status: float
    model: RollModel

    @property
    def capsized(self) -> bool:
        """Whether the run ended by capsizing."""
        return self.status is Status.CAPSIZED

    @property
    def t_capsize(self) -> float:
        """The capsize time, NaN where the ship stayed up."""
        return self.t_status if self.capsized else float("nan")

    def __len__(self) -> int:
        return len(self.t)

    def __repr__(self) -> str:
        return (
            f"Trajectory({len(self)} points, t = 0..{self.t[-1]:g} s, status={self.status.value}"
            f", t_status={self.t_status:g})"
        )

    def columns(self) -> dict[str, FloatArray]:
        """The named arrays, in order."""
        return {
            "t": self.t,
            "x": self.x,
            "v": self.v,
            "a": self.a,
            "restoring": self.restoring,
            "damping": self.damping,
        }

    def status_lines(self) -> list[str]:
        """How the run ended, as the ``#`` lines :meth:`to_csv_text` writes with ``status``
        after the units line: ``# status: capsized (|x| passed capsize_angle)`` and
        ``# t_status: 41.25`` (s, in the units line; the shortest exact float).
        """
        return [f"# status: {self.status.value}{_STOPPED_WHY.get(self.status.value, '')}",
                f"# t_status: {self.t_status!r}"]  # fmt: skip

    def to_csv_text(self, *, status: bool = False) -> str:
        """The trajectory as CSV text, every float in its shortest exact form.

        Parameters
        ----------
        status : bool
            Also give the units and say how the run ended, in ``#`` lines after the header
            row, as rollmotion's tables do (:meth:`rollmotion.Table.to_csv`)::

                t,x,v,a,restoring,damping
                # units: t s, x rad, v rad/s, a rad/s^2, ..., damping rad/s^2, t_status s
                # status: capsized (|x| passed capsize_angle)
                # t_status: 6.667398860008179

            (see :meth:`status_lines`): read it with ``pandas.read_csv(path, comment="#")``
            or ``numpy.genfromtxt(path, delimiter=",", names=True)``. Off by default, so that
            ``pandas.read_csv(path)`` reads the file as it always did.

        Returns
        -------
        str

        Raises
        ------
        InvalidArgumentError
            ``status`` not a bool.
        """
        from ._validation import flag

        columns = self.columns()
        lines = [",".join(columns)]
        if flag("status", status):
            units = ", ".join(f"{name} {unit}" for name, unit in UNITS.items())
            lines += [f"# units: {units}", *self.status_lines()]
        lines += [",".join(map(repr, row)) for row in zip(*(c.tolist() for c in columns.values()))]
        return "\n".join(lines) + "\n"

    def to_csv(self, path: str | os.PathLike[str], *, status: bool = False) -> None:
        """Writes :meth:`to_csv_text` to ``path`` atomically.

        Parameters
        ----------
        path : path-like
            The file to write, in a folder that exists; it gets the mode of a file opened for
            writing (an existing file keeps its mode, a new one ``0o666 & ~umask``).
        status : bool
            Also write the units and how the run ended, in ``#`` lines after the header (see
            :meth:`to_csv_text`; read with ``pandas.read_csv(path, comment="#")``).

        Raises
        ------
        InvalidArgumentError
            ``path`` is not a path, is a folder, or its folder does not exist; ``status`` not a
            bool.
        OSError
            ``path`` cannot be written.
        """
        from ._files import atomic_write_text
        from ._validation import path_like

        text = self.to_csv_text(status=status)
        atomic_write_text(path_like("path", path), text)

    def to_pandas(self) -> pandas.DataFrame:
        """A DataFrame indexed by t (needs pandas); ``attrs`` hold ``status`` (its value, a
        str), ``t_status`` (s) and ``units`` (:data:`rollmotion.simulate.UNITS`, as a table's).
        """
        from ._optional import require

        pd = require("pandas", "pandas")
        frame = pd.DataFrame(self.columns()).set_index("t")
        frame.attrs.update(status=self.status.value, t_status=self.t_status, units=dict(UNITS))
        return frame


#: Why a run stopped before t_end (by its status's value), after the status.
_STOPPED_WHY = {
    "capsized": " (|x| passed capsize_angle)",
    "non_finite": " (the state overflowed; check dt and the model)",
    "out_of_range": " (a step left the GZ table's angles; the moment beyond them is unknown)",
}


def simulate(
    model: RollModel,
    x0: float,
    v0: float,
    *,
    t_end: float,
    dt: float,
    keep_every: int = 1,
    capsize_angle: float | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
) -> Trajectory:
    """Integrates ``x'' + D(x') + R(x, t) = F(t)`` from ``x(0) = x0, x'(0) = v0`` by RK4.

    Classical fixed-step fourth-order Runge-Kutta, in Rust, with the interpreter released
    (Ctrl-C still stops it within milliseconds). The wave moment and the parametric cosine are
    sampled at the stage times from exact phasor recurrences (within 1e-12 of the cosines,
    whatever the time); :func:`rollmotion.sweep` computes the same bits. Every 256 steps a state
    component below 2^-256 (8.6e-78) in magnitude is set to 0, so that a long decay ends at
    exactly 0 rather than in subnormal numbers (which would slow a sweep some 50 times).

    Parameters
    ----------
    model : RollModel
        The equation.
    x0, v0 : float
        Initial roll angle (rad) and velocity (rad/s).
    t_end : float
        End time (s), finite and >= 0. The last point is exactly ``t_end``: when ``t_end`` is
        not a multiple of ``dt`` the run takes ``floor(t_end / dt)`` full steps and then the
        shorter step that is left; within 1e-9 of one step (plus the rounding ``N·dt`` carries)
        it counts as a multiple and the last full step ends on ``t_end``. Times are ``i·dt``,
        not accumulated sums.
    dt : float
        Step (s), finite and > 0.
    keep_every : int
        Keep every n-th step; the start and the end are always kept.
    capsize_angle : float, optional
        Stop when |x| exceeds this angle (rad); the status then says CAPSIZED and ``t_status``
        gives the crossing time (x interpolated linearly within the step: |x| unless the step
        swings from one side through 0 to past the angle on the other). The angle is
        tested at the step ends: a swing past it and back within one step is not seen. Such a
        swing passes it by at most dt²·max|x''|/8 (3e-4 rad for a 1 rad roll at 1 rad/s and
        dt = 0.05 s), the most a peak between two step ends can exceed them.
    max_bytes : int
        Refuse, before allocating, an output larger than this (default 2 GiB).

    Returns
    -------
    Trajectory

    Raises
    ------
    InvalidArgumentError
        A bad argument, named with its value.
    OutputTooLargeError
        The output would exceed ``max_bytes``; the message gives the size asked.
    MemoryError
        An output within a raised ``max_bytes`` that the process cannot allocate.

    Warns
    -----
    RangeWarning
        |x0| beyond the last angle of a GZ table, where the restoring moment is unknown: the
        run ends at once, OUT_OF_RANGE at t = 0 with NaN in ``a`` and ``restoring``, as the
        same state does in :func:`rollmotion.sweep` (whose status says it, per trajectory).
        Leaving the table later in the run is told by the status alone.

        A step beyond RK4's stability at upright: λ² + d1·λ + k = 0 (k = R0'(0), with
        |a|·R1'(0) added for a parametric term) has a root with |R(λ·h)| > 1 where
        |e^(λ·h)| <= 1, R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 and h = min(dt, t_end), the
        longest step taken (for an undamped roll: ω0·h > 2√2); or a wave or encounter
        frequency W with W·h > 2√2, fewer than 2.2 steps a period. The run is then not an
        approximation of the equation (a small roll grows by |R(λ·h)| every step).
    """
    if not isinstance(model, RollModel):
        raise InvalidArgumentError(f"model = {model!r}: must be a rollmotion.RollModel")
    x0 = real_number("x0", x0)
    v0 = real_number("v0", v0)
    kwargs: dict[str, Any] = {
        "t_end": real_number("t_end", t_end),
        "dt": real_number("dt", dt),
        "keep_every": positive_int("keep_every", keep_every),
        "capsize_angle": (
            None if capsize_angle is None else real_number("capsize_angle", capsize_angle)
        ),
        "max_bytes": positive_int("max_bytes", max_bytes),
    }
    out = core_output(_rollcore.simulate, model._core, x0, v0, **kwargs)
    _check_step(model, kwargs["dt"], kwargs["t_end"])
    if out.status == Status.OUT_OF_RANGE.value and abs(x0) > model.max_angle:
        _warn_outside_the_table(x0, model.max_angle)
    t, x, v, a, restoring, damping = out.rows[:, : out.len]
    return Trajectory(
        t=t,
        x=x,
        v=v,
        a=a,
        restoring=restoring,
        damping=damping,
        status=Status(out.status),
        t_status=out.t_status,
        model=model,
    )


def core_output(call: Callable[..., _T], /, *args: Any, **kwargs: Any) -> _T:
    """``call(*args, **kwargs)``, a core function that allocates its outputs, with an output
    that ``max_bytes`` allows but the process cannot hold refused as a MemoryError that says
    what to change.

    The bindings allocate through ``numpy.empty`` (``rollcore-py/src/arrays.rs``), so numpy's
    own MemoryError arrives here (rust-numpy's constructors panicked instead: a pyo3
    PanicException, which ``except Exception`` does not catch; review 24).
    """
    try:
        return call(*args, **kwargs)
    except MemoryError as error:
        raise MemoryError(
            f"max_bytes = {kwargs.get('max_bytes')}: the output is within max_bytes but numpy "
            "could not allocate it (more than the memory this process can take): lower "
            "max_bytes, keep fewer points with a larger keep_every, or shorten t_end "
            f"({error})"
        ) from error


#: RK4 is stable on the imaginary axis for |λ·h| <= 2√2: |R(iy)|² = 1 - y⁶/72 + y⁸/576.
RK4_IMAGINARY_LIMIT = 2.0 * math.sqrt(2.0)


def _rk4_growth(z: complex) -> float:
    """|R(z)|, RK4's amplification of y' = λ·y over one step, z = λ·h."""
    return abs(1 + z * (1 + z * (1 / 2 + z * (1 / 6 + z / 24))))


def _check_step(model: RollModel, dt: float, t_end: float, *, stacklevel: int = 3) -> bool:
    """The RangeWarning of a step beyond RK4's stability at upright or that does not resolve
    a wave or encounter frequency (see :func:`simulate`, Warns); whether it was given.
    """
    h = min(dt, t_end)  # a dt beyond t_end is one step of t_end
    if not h > 0:
        return False
    k = float(model.restoring.stiffness(0.0))
    p = model.parametric
    if p is not None:  # the stiffest instant of R0'(0) + a·cos(ωe·t + φe)·R1'(0)
        r1 = model.restoring if p.restoring is None else p.restoring
        k += abs(p.amplitude * float(r1.stiffness(0.0)))
    d1 = model.damping.linear
    root = cmath.sqrt(d1 * d1 - 4 * k)
    for lam in ((-d1 + root) / 2, (-d1 - root) / 2):
        # only a mode that does not grow in the equation itself: RK4 should not make it grow
        if lam.real <= 0 and _rk4_growth(lam * h) > 1 + 1e-12:
            low, high = 0.0, h  # the largest stable step, by bisection on |R(λ·h)| = 1
            for _ in range(60):
                middle = (low + high) / 2
                low, high = (middle, high) if _rk4_growth(lam * middle) <= 1 else (low, middle)
            warnings.warn(
                f"dt = {dt!r} s: a step of {h:.6g} s is beyond RK4's stability at upright "
                f"(λ = {lam.real:.4g}{lam.imag:+.4g}i 1/s of λ² + d1·λ + R'(0) = 0, "
                f"|λ|·h = {abs(lam) * h:.4g}, RK4's limit 2.83 for an undamped roll): a small "
                f"roll grows {_rk4_growth(lam * h):.4g} times a step, the result is not a "
                f"solution of the equation; take dt < {low:.4g} s",
                RangeWarning,
                stacklevel=stacklevel,
            )
            return True
    frequencies = [] if model.forcing is None else list(_frequencies(model.forcing))
    if p is not None:
        frequencies.append(p.frequency)
    top = max(frequencies, default=0.0)
    if top * h > RK4_IMAGINARY_LIMIT:
        warnings.warn(
            f"dt = {dt!r} s: a step of {h:.6g} s does not resolve the frequency {top:.6g} rad/s "
            f"of the wave or encounter (W·h = {top * h:.4g} > 2.83, fewer than 2.2 steps a "
            f"period): the result is not a solution of the equation; take dt < "
            f"{RK4_IMAGINARY_LIMIT / top:.4g} s",
            RangeWarning,
            stacklevel=stacklevel,
        )
        return True
    return False


def _frequencies(forcing: Harmonic | Harmonics) -> tuple[float, ...]:
    return (forcing.frequency,) if isinstance(forcing, Harmonic) else forcing.frequency


def _warn_outside_the_table(x0: float, last: float) -> None:
    warnings.warn(
        f"x0 = {x0:.6g} rad ({math.degrees(x0):.4g} deg): beyond the GZ table's last angle "
        f"{last:.6g} rad ({math.degrees(last):.4g} deg), where the restoring moment is unknown; "
        "the run ends at once, out_of_range at t = 0 (start inside the table, or extend it)",
        RangeWarning,
        stacklevel=3,
    )
