"""Hypothesis strategies of hostile values, for tests/test_hostile.py and any test that wants them.

Each ``hostile_*`` strategy draws values a careless or malicious caller might pass where a
number, an integer, an array, a path or a model belongs; each ``sane_*`` draws values that
should work and keep a call cheap (milliseconds).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import rollmotion as rm

SPECIAL_FLOATS = [
    math.nan, math.inf, -math.inf, -0.0, 0.0, 1e308, -1e308, 1.7976931348623157e308,
    5e-324, -5e-324, 1e-310, 2.2250738585072014e-308, 1e-300, 1e300,
]  # fmt: skip
HUGE_INTS = [2**63 - 1, 2**63, 2**64 - 1, 2**64, -(2**63) - 1, -(2**64), 10**30, 10**400,
             -(10**400)]  # fmt: skip
WRONG_TYPES = [
    None, "", "1.5", "nan", "abc", b"1", [], [1.0], [[1.0]], (0.5, 0.5), {}, {"x": 1}, True,
    False, 1j, np.complex128(1j), object(), np.array([1.0, 2.0]), np.zeros((2, 2)),
    np.array("x"), np.bool_(True), np.array([1.0], dtype=np.float32), slice(1), ...,
]  # fmt: skip


def _numpy_scalar(value: float) -> Any:
    return np.float32(value) if abs(value) < 3e38 else np.float64(value)


#: A real number that is not, or that is at the edge: nan, ±inf, -0.0, 1e308, subnormals, huge
#: integers, numpy scalars, 0-d arrays, and wrong types.
hostile_real = st.one_of(
    st.sampled_from(SPECIAL_FLOATS),
    st.floats(),
    st.sampled_from(HUGE_INTS),
    st.integers(),
    st.sampled_from(WRONG_TYPES),
    st.floats(allow_nan=True).map(_numpy_scalar),
    st.floats().map(np.array),  # 0-d arrays: taken as their value
    st.integers(-(2**63), 2**63 - 1).map(np.int64),
)

# A valid request for hours of work is not a defect (Ctrl-C stops it): the strategies of the
# arguments that set the amount of work (durations, steps, counts) draw the values that must be
# refused (<= 0, nan, ±inf, more steps than a run can count, wrong types) and valid values that
# keep the work small, not the valid values in between.

#: A duration t_end (s) that is refused, or small.
hostile_duration = st.one_of(
    st.sampled_from(
        [
            math.nan,
            math.inf,
            -math.inf,
            -1.0,
            -1e-300,
            -5e-324,
            1e308,
            1.7976931348623157e308,
            2**64,
            10**400,
            -(10**400),
        ]
    ),
    st.floats(max_value=-1e-300),
    st.floats(0.0, 20.0),
    st.sampled_from(WRONG_TYPES),
    st.floats(0.0, 20.0).map(np.float32),
    st.floats(0.0, 20.0).map(np.array),
)

#: A step dt (s) that is refused (including subnormals: more steps than a run can count), or
#: large.
hostile_step = st.one_of(
    st.sampled_from(
        [
            math.nan,
            math.inf,
            -math.inf,
            0.0,
            -0.0,
            -1.0,
            5e-324,
            1e-320,
            1e-300,
            1e308,
            2**64,
            10**400,
        ]
    ),
    st.floats(max_value=0.0),
    st.floats(0.02, 1e6),
    st.sampled_from(WRONG_TYPES),
    st.floats(0.02, 1.0).map(np.float32),
)

#: A count that sets the amount of work (periods measured, harmonics): refused, or small.
hostile_count = st.one_of(
    st.sampled_from([0, -1, -(2**63), 2**64, 10**400, 2.5, 3.0, math.nan]),
    st.integers(max_value=0),
    st.integers(1, 16),
    st.sampled_from(WRONG_TYPES),
)

#: An integer that is not, or beyond what the core takes.
hostile_int = st.one_of(
    st.sampled_from([0, -1, 1, 2, *HUGE_INTS]),
    st.integers(),
    st.floats(),
    st.sampled_from(WRONG_TYPES),
    st.integers(0, 2**64 - 1).map(np.uint64),
    st.integers(-128, 127).map(np.int8),
    st.sampled_from([3.0, 2.5, math.nan]),
)


def _non_contiguous(a: np.ndarray) -> np.ndarray:
    return np.repeat(a, 2)[::2]


def _big_endian(a: np.ndarray) -> np.ndarray:
    return a.astype(">f8")


def _as_object(a: np.ndarray) -> np.ndarray:
    return np.array(a.tolist(), dtype=object)


#: Ways to hand over the same numbers: every one of them must give the same result.
FORMATS: dict[str, Callable[[np.ndarray], Any]] = {
    "float64": lambda a: a,
    "float32": lambda a: a.astype(np.float32),
    "list": lambda a: a.tolist(),
    "tuple": lambda a: tuple(a.tolist()),
    "non-contiguous": _non_contiguous,
    "big-endian": _big_endian,
    "object": _as_object,
    "pandas": lambda a: pd.Series(a, index=np.arange(a.size) + 7),
    "readonly": lambda a: np.frombuffer(a.tobytes()),
}


def reformatted(arrays: st.SearchStrategy[np.ndarray]) -> st.SearchStrategy[Any]:
    """The sane arrays of ``arrays`` handed over in any of :data:`FORMATS`."""
    return st.tuples(arrays, st.sampled_from(sorted(FORMATS))).map(lambda p: FORMATS[p[1]](p[0]))


def hostile_array(size: int = 8) -> st.SearchStrategy[Any]:
    """Arrays of hostile numbers, of the wrong shape or kind, empty, or not arrays at all."""
    shapes = hnp.array_shapes(min_dims=0, max_dims=2, min_side=0, max_side=size)
    return st.one_of(
        hnp.arrays(np.float64, shapes, elements=st.floats()),
        hnp.arrays(np.float64, st.integers(0, 2 * size), elements=st.floats()),
        hnp.arrays(np.float32, st.integers(1, size), elements=st.floats(width=32)),
        st.lists(hostile_real, max_size=4),
        st.lists(st.sampled_from([*HUGE_INTS, 1, 0.5]), min_size=1, max_size=4).map(
            lambda v: np.array(v, dtype=object)
        ),
        st.just(np.empty(0)),
        st.just(np.empty((0, 2))),
        st.sampled_from(WRONG_TYPES),
        st.sampled_from(
            [
                np.array([1 + 1j]),
                np.array([True, False]),
                np.array(["1", "2"]),
                np.array(["2020-01-01"], dtype="datetime64[D]"),
                pd.Series([1.0, None]),
                pd.Series(["a", "b"]),
            ]
        ),
        reformatted(hnp.arrays(np.float64, size, elements=st.floats(-1.0, 1.0))),
    )


def sane_array(size: int, low: float, high: float) -> st.SearchStrategy[np.ndarray]:
    """A float64 array of ``size`` values in [low, high]."""
    return hnp.arrays(np.float64, size, elements=st.floats(low, high))


#: Not a model at all.
hostile_model = st.sampled_from([None, 3, "ship", rm.Damping(0.1), rm.Restoring(1.0),
                                 {"c1": 1.0}, [1.0], object()])  # fmt: skip


@st.composite
def sane_model(
    draw: st.DrawFn, forced: bool | None = None, softening: bool = False, quadratic: bool = True
) -> rm.RollModel:
    """A model of the family with c1 > 0 (softening: c3 < 0, a hilltop to capsize over)."""
    d1 = draw(st.floats(0.0, 0.5))
    d2 = draw(st.floats(0.0, 0.3)) if quadratic else 0.0
    c1 = draw(st.floats(0.2, 2.0))
    c3 = draw(st.floats(-1.0, -0.2)) if softening else draw(st.floats(-1.0, 0.5))
    with_forcing = draw(st.booleans()) if forced is None else forced
    forcing = None
    if with_forcing:
        forcing = rm.Harmonic(draw(st.floats(0.0, 0.2)), draw(st.floats(0.2, 1.5)),
                              draw(st.floats(-3.0, 3.0)))  # fmt: skip
    return rm.RollModel(rm.Damping(d1, d2), rm.Restoring(c1, c3), forcing)


@st.composite
def sane_wave_model(draw: st.DrawFn) -> rm.RollModel:
    """A polynomial model with 1 to 3 wave components and, or, a Mathieu parametric term
    (R1 = R0) or a separate polynomial R1: the wave terms of the HPM series."""
    d1 = draw(st.floats(0.02, 0.5))
    c1 = draw(st.floats(0.2, 2.0))
    restoring = rm.Restoring(c1, draw(st.floats(-0.5, 0.5)))
    n = draw(st.integers(0, 3))
    forcing = None
    if n:
        components = [draw(st.lists(st.floats(lo, hi), min_size=n, max_size=n))
                      for lo, hi in ((0.0, 0.1), (0.0, 2.0), (-3.0, 3.0))]  # fmt: skip
        forcing = rm.Harmonics(*components)
    parametric = None
    if draw(st.booleans()) or not n:
        r1 = draw(st.sampled_from([None, rm.Restoring(0.5 * c1, -0.1)]))
        parametric = rm.Parametric(draw(st.floats(0.0, 0.3)), draw(st.floats(0.0, 3.0)),
                                   draw(st.floats(-3.0, 3.0)), r1)  # fmt: skip
    return rm.RollModel(rm.Damping(d1), restoring, forcing, parametric)


#: Paths that are not, or that cannot be written.
hostile_path = st.sampled_from([3, None, "", b"out", 1.5, ["out"], object(), "/proc/forbidden",
                                "/dev/null/inside"])  # fmt: skip

#: Strings where a name or a choice belongs.
hostile_text = st.one_of(st.text(max_size=12), st.sampled_from([None, 3, b"rad", ["rad"], "RAD",
                                                                 "deg ", "\x00"]))  # fmt: skip

#: A True/False switch that is not one: truthy or falsy strings, numbers, arrays, None.
hostile_flag = st.sampled_from([None, 0, 1, 1.0, math.nan, "", "yes", "no", "False", b"1", [],
                                [False], np.array([True, False]), np.array(1.5), 1j,
                                object()])  # fmt: skip

#: A number of wave components, realisations or points: refused (including the valid integers
#: whose arrays no machine holds), or small. Not the valid counts in between, which are work.
hostile_components = st.one_of(
    hostile_count,
    st.sampled_from([10**12, 2**62, 2**63, 2**64 - 1, 2**64, 10**400]),
)

#: A limit in bytes: refused, or small. Not the valid limits of exabytes: those let a request
#: through to the allocator (a request the caller allowed).
hostile_max_bytes = st.one_of(
    st.sampled_from([0, -1, 2**64, 10**400, -(2**63), 2.5, 3.0, math.nan, math.inf]),
    st.integers(max_value=0),
    st.integers(1, 2**31),
    st.sampled_from(WRONG_TYPES),
)


def sane_grid(
    low: float, high: float, size: int | None = None, max_size: int = 30
) -> st.SearchStrategy[np.ndarray]:
    """A strictly increasing float64 array of ``size`` values (by default 2 to ``max_size``) in
    [low, high]."""
    shape = st.integers(2, max_size) if size is None else st.just(size)
    values = hnp.arrays(np.float64, shape, elements=st.floats(low, high), unique=True)
    return values.map(np.sort)
