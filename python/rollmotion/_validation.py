"""Argument checks shared by the Python layer: each error names the argument and the value."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import InvalidArgumentError


def finite_float(name: str, value: Any) -> float:
    """``value`` as a float, or an InvalidArgumentError naming ``name`` when it is not finite."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise InvalidArgumentError(f"{name} = {value!r}: must be a real number") from None
    result = float(value)
    if not math.isfinite(result):
        raise InvalidArgumentError(f"{name} = {result}: must be finite")
    return result


def real_number(name: str, value: Any) -> float:
    """``value`` as a float, finite or not: the core checks the range and names the argument."""
    try:
        return float(value)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{name} = {value!r}: must be a real number") from None


def positive_int(name: str, value: Any) -> int:
    """``value`` as an int >= 1."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < 1:
        raise InvalidArgumentError(f"{name} = {value!r}: must be an integer >= 1")
    return int(value)


def finite_array(name: str, value: ArrayLike) -> NDArray[np.float64]:
    """A 1-D float64 array, every element finite, or an error naming the first bad index."""
    try:
        array = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{name}: cannot be read as an array of numbers") from None
    if array.ndim == 0:
        array = array.reshape(1)
    if array.ndim != 1:
        raise InvalidArgumentError(f"{name}: must be one-dimensional, has shape {array.shape}")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        i = int(bad[0])
        raise InvalidArgumentError(f"{name}[{i}] = {array[i]}: must be finite")
    return array
