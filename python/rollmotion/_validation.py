"""The one place where user values become the numbers, arrays and paths the package computes with.

Every public function converts its arguments here, so that a bad value is refused the same way
everywhere: an :class:`~rollmotion.errors.InvalidArgumentError` (a ``ValueError``) whose message
names the argument and shows the value, never a bare ``OverflowError`` (``10**400``, an integer
beyond what the core takes), ``TypeError`` (a string, ``None``, a list where a number belongs) or
a silently converted value (a string ``"1.5"``, a bool, an array of one element, a complex).

What is accepted:

- reals: ``int``, ``float``, numpy scalars and 0-d arrays, ``fractions.Fraction``,
  ``decimal.Decimal`` and other objects with ``__float__``; not bools, strings, complex numbers
  or arrays of one element;
- integers: ``int`` and numpy integers within the range the core takes (unsigned 64-bit for
  counts and sizes), not floats (``3.0``) or bools;
- arrays: anything numpy reads as numbers (lists, tuples, arrays of any float or integer dtype,
  float32, non-contiguous views, big-endian data, pandas Series, object arrays of Python
  numbers), returned as C-contiguous aligned float64; a scalar is an array of one element.
"""

from __future__ import annotations

import decimal
import math
import numbers
import os
from collections.abc import Mapping
from collections.abc import Set as AbstractSet
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidArgumentError

__all__ = [
    "U64_MAX",
    "choice",
    "dask_client",
    "finite_array",
    "finite_float",
    "float_array",
    "integer",
    "integers",
    "path_like",
    "positive_int",
    "real",
    "real_number",
    "shown",
]

#: The largest count or size the core takes (its integers are unsigned 64-bit).
U64_MAX = 2**64 - 1

_LONG_REPR = 80  # characters of a value's repr kept in a message
_LONG_INT = 30  # digits beyond which an integer is shown in scientific notation


def shown(value: Any) -> str:
    """``value`` as a message shows it: short, exact for numbers, never raising."""
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)):
        number = int(value)
        if abs(number) >= 10**_LONG_INT:
            # 10**5000 has no repr (4300 digits); said to be an int, not a float's 1e+30
            exact = decimal.Decimal(number)
            return f"{exact:.6e} (an integer of {exact.adjusted() + 1} digits)"
        return str(number)
    try:
        text = repr(value)
    except Exception:  # a user's object whose repr fails is still named
        text = f"<{type(value).__name__}>"
    return text if len(text) <= _LONG_REPR else f"{text[: _LONG_REPR - 3]}..."


def _scalar(name: str, value: Any, what: str) -> Any:
    """``value`` unwrapped from a 0-d array; refuses what is never a number."""
    if isinstance(value, (bool, np.bool_)):
        raise InvalidArgumentError(f"{name} = {value!r}: must be {what}, not a bool")
    if isinstance(value, (str, bytes)):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be {what}, not a string")
    if isinstance(value, np.ndarray):
        if value.ndim != 0:
            raise InvalidArgumentError(
                f"{name} = {shown(value)}: must be {what}, not an array of shape {value.shape}"
            )
        return _scalar(name, value[()], what)
    if isinstance(value, (complex, np.complexfloating)):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be {what}, not complex")
    return value


def real(name: str, value: Any, *, finite: bool = True) -> float:
    """``value`` as a float; an InvalidArgumentError naming ``name`` when it is not a real number,
    is beyond the range of a float (``10**400``), or (with ``finite``) is nan or ±inf.
    """
    value = _scalar(name, value, "a real number")
    try:
        result = float(value)
    except OverflowError:
        raise InvalidArgumentError(
            f"{name} = {shown(value)}: beyond the range of a float (|x| < 1.8e308)"
        ) from None
    except (TypeError, ValueError, ArithmeticError):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be a real number") from None
    if finite and not math.isfinite(result):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be finite")
    return result


def finite_float(name: str, value: Any) -> float:
    """``value`` as a finite float (see :func:`real`)."""
    return real(name, value, finite=True)


def real_number(name: str, value: Any) -> float:
    """``value`` as a float, possibly nan or ±inf: the core checks the range and names it."""
    return real(name, value, finite=False)


def integer(name: str, value: Any, *, low: int = 1, high: int = U64_MAX) -> int:
    """``value`` as an int in ``[low, high]`` (by default the core's counts: 1 to 2⁶⁴ − 1)."""
    value = _scalar(name, value, "an integer")
    if not isinstance(value, numbers.Integral):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be an integer")
    number = int(value)
    if number < low:
        upper = "" if high == U64_MAX else f" and <= {high}"
        raise InvalidArgumentError(f"{name} = {shown(number)}: must be an integer >= {low}{upper}")
    if number > high:
        top = "2**64 - 1, the largest the core takes" if high == U64_MAX else str(high)
        raise InvalidArgumentError(f"{name} = {shown(number)}: must be an integer <= {top}")
    return number


def flag(name: str, value: object) -> bool:
    """True or False (a numpy bool too), never a truthy string, array or number."""
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidArgumentError(f"{name} = {value!r}: must be True or False")
    return bool(value)


def positive_int(name: str, value: Any) -> int:
    """``value`` as an int from 1 to 2⁶⁴ − 1."""
    return integer(name, value, low=1)


def _numeric(name: str, value: Any) -> NDArray[Any]:
    """``value`` read by numpy as an array of real numbers (any dtype), or an error."""
    if value is None or isinstance(value, (str, bytes)):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be an array of numbers")
    if hasattr(value, "to_numpy") and not isinstance(value, np.ndarray):  # pandas
        try:
            value = value.to_numpy()
        except (TypeError, ValueError):
            raise InvalidArgumentError(f"{name}: cannot be read as an array of numbers") from None
    try:
        array = np.asarray(value)
    except (TypeError, ValueError, OverflowError):
        raise InvalidArgumentError(f"{name}: cannot be read as an array of numbers") from None
    kind = array.dtype.kind
    if kind == "O":
        return _object_array(name, array)
    if kind in "iuf":
        return array
    what = {"b": "booleans", "c": "complex", "U": "strings", "S": "bytes"}.get(kind)
    raise InvalidArgumentError(
        f"{name}: must be an array of real numbers, not {what or f'dtype {array.dtype}'}"
    )


def first_bad(bad: NDArray[np.bool_]) -> tuple[int, ...] | None:
    """The index of the first True element of ``bad`` (C order; () for a 0-d array), or None."""
    found = np.argwhere(bad)
    return tuple(int(i) for i in found[0]) if len(found) else None


def index_text(index: tuple[int, ...]) -> str:
    """How an error names an element: "[i, j]", or "" for the one value of a 0-d array."""
    return f"[{', '.join(map(str, index))}]" if index else ""


def _object_array(name: str, array: NDArray[Any]) -> NDArray[np.float64]:
    """An object array (Python ints beyond int64, Fractions, mixtures) element by element; a
    complex element is refused by name (numpy would drop its imaginary part with a
    ComplexWarning). An object array is not a fast path: its elements are Python objects.
    """
    complex_at = next(
        (i for i, v in enumerate(array.flat) if isinstance(v, (complex, np.complexfloating))), None
    )
    if complex_at is None:
        try:
            with np.errstate(over="ignore", invalid="ignore"):
                return np.asarray(array, dtype=np.float64)
        except (TypeError, ValueError, OverflowError):
            pass
    for index in np.ndindex(array.shape):
        real(f"{name}{index_text(index)}", array[index], finite=False)  # raises, naming it
    raise InvalidArgumentError(f"{name}: cannot be read as an array of numbers")


def float_array(
    name: str, value: ArrayLike, *, ndim: int | None = 1, finite: bool = True
) -> NDArray[np.float64]:
    """``value`` as a C-contiguous, aligned float64 array of ``ndim`` dimensions (a scalar
    becomes one element when ``ndim`` is 1; any shape, a scalar 0-d, when ``ndim`` is None);
    with ``finite``, an error names the first element that is nan or ±inf (or beyond the range
    of a float).
    """
    array = _numeric(name, value)
    if array.ndim == 0 and ndim == 1:
        array = array.reshape(1)
    if ndim is not None and array.ndim != ndim:
        raise InvalidArgumentError(f"{name}: must be {ndim}-dimensional, has shape {array.shape}")
    with np.errstate(over="ignore", invalid="ignore"):  # float128 beyond float64: inf, then named
        result = np.require(array, dtype=np.float64, requirements=["C", "A"])
    if finite:
        if result.ndim == 0:
            if not math.isfinite(float(result)):
                raise InvalidArgumentError(f"{name} = {shown(array[()])}: must be finite")
            return result
        index = first_bad(~np.isfinite(result))
        if index is not None:
            raise InvalidArgumentError(
                f"{name}{index_text(index)} = {shown(array[index])}: must be finite"
            )
    return result


def finite_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """A 1-D float64 array, every element finite, or an error naming the first bad index."""
    return float_array(name, value, ndim=1, finite=True)


def choice(name: str, value: Any, options: tuple[str, ...]) -> str:
    """``value`` if it is one of the strings ``options``."""
    if isinstance(value, str) and value in options:
        return value
    listed = ", ".join(repr(o) for o in options)
    raise InvalidArgumentError(f"{name} = {shown(value)}: must be one of {listed}")


def integers(name: str, value: Any, *, low: int = 1, high: int = U64_MAX) -> tuple[int, ...]:
    """``value`` (a sequence of integers, not a string) as a non-empty tuple of ints in range."""
    zero_d = isinstance(value, np.ndarray) and value.ndim == 0
    if isinstance(value, (str, bytes)) or zero_d or not hasattr(value, "__iter__"):
        raise InvalidArgumentError(f"{name} = {shown(value)}: must be a sequence of integers")
    if isinstance(value, (Mapping, AbstractSet)):
        # a dict gives its keys and a set an order of its own: neither is what was meant
        kind = "dict" if isinstance(value, Mapping) else "set"
        raise InvalidArgumentError(
            f"{name} = {shown(value)}: must be a sequence of integers (a tuple, list or "
            f"array), not a {kind}"
        )
    items = tuple(value)
    if not items:
        raise InvalidArgumentError(f"{name} = {shown(value)}: must hold at least one integer")
    return tuple(integer(f"{name}[{i}]", item, low=low, high=high) for i, item in enumerate(items))


def path_like(name: str, value: Any) -> Path:
    """``value`` (a str or os.PathLike, not empty) as a Path."""
    if isinstance(value, (str, os.PathLike)) and not isinstance(value, bytes):
        path = Path(value)
        if os.fspath(value) != "":
            return path
    raise InvalidArgumentError(f"{name} = {shown(value)}: must be a path (a str or os.PathLike)")


def dask_client(name: str, value: Any) -> Any:
    """``value`` if it looks like a dask.distributed Client (``submit`` and ``scheduler_info``)."""
    if all(callable(getattr(value, method, None)) for method in ("submit", "scheduler_info")):
        return value
    raise InvalidArgumentError(
        f"{name} = {shown(value)}: must be a dask.distributed.Client (or None)"
    )
