"""rollmotion._validation: user values become numbers or an error naming the argument and value."""

from __future__ import annotations

import decimal
import fractions
import math
import warnings

import numpy as np
import pandas as pd
import pytest

import rollmotion as rm
from rollmotion._validation import (
    U64_MAX,
    dask_client,
    float_array,
    integer,
    path_like,
    real,
    real_number,
    shown,
)


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (1, 1.0),
        (-0.0, -0.0),
        (np.float32(0.5), 0.5),
        (np.int64(-3), -3.0),
        (np.array(2.5), 2.5),
        (fractions.Fraction(1, 4), 0.25),
        (decimal.Decimal("0.125"), 0.125),
        (2**70, 2.0**70),
        (5e-324, 5e-324),
    ],
)
def test_real_accepts_numbers(value, expected):
    got = real("c1", value)
    assert got == expected and math.copysign(1, got) == math.copysign(1, expected)
    assert type(got) is float


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            10**400,
            r"^c1 = 1\.000000e\+400 \(an integer of 401 digits\): beyond the range of a float",
        ),
        # no repr beyond 4300 digits, not even for pytest's test id
        pytest.param(
            -(10**5000),
            r"^c1 = -1\.000000e\+5000 \(an integer of 5001 digits\): beyond",
            id="-10**5000",
        ),
        (math.nan, r"^c1 = nan: must be finite"),
        (-math.inf, r"^c1 = -inf: must be finite"),
        (decimal.Decimal("1e400"), r"^c1 = Decimal\('1E\+400'\): must be finite"),
        ("1.5", r"^c1 = '1\.5': must be a real number, not a string"),
        (b"1", r"not a string"),
        (True, r"^c1 = True: must be a real number, not a bool"),
        (np.bool_(False), r"not a bool"),
        (1j, r"^c1 = 1j: must be a real number, not complex"),
        (np.array([1.0]), r"^c1 = array\(\[1\.\]\): must be a real number, not an array of shape"),
        (None, r"^c1 = None: must be a real number$"),
        ([1.0], r"^c1 = \[1\.0\]: must be a real number$"),
        (object(), r"^c1 = <object object at .*>: must be a real number$"),
    ],
)
def test_real_refuses_with_the_name_and_the_value(value, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        real("c1", value)


def test_real_number_lets_the_core_judge_infinities():
    assert real_number("t_end", math.inf) == math.inf
    with pytest.raises(rm.InvalidArgumentError, match="beyond the range"):
        real_number("t_end", 10**400)


@pytest.mark.parametrize("value", [1, np.uint64(U64_MAX), U64_MAX, np.int8(7)])
def test_integer_accepts_the_cores_range(value):
    assert integer("threads", value) == int(value)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            99999999999999999999999,
            r"^keep_every = 99999999999999999999999: must be an integer "
            r"<= 2\*\*64 - 1, the largest the core takes$",
        ),
        (2**64, r"<= 2\*\*64 - 1"),
        (
            10**400,
            r"^keep_every = 1\.000000e\+400 \(an integer of 401 digits\): must be an integer <=",
        ),
        (0, r"^keep_every = 0: must be an integer >= 1$"),
        (-(2**70), r">= 1"),
        (3.0, r"^keep_every = 3\.0: must be an integer$"),
        (True, r"not a bool"),
        ("3", r"not a string"),
        (None, r"^keep_every = None: must be an integer$"),
    ],
)
def test_integer_refuses_with_the_name_and_the_value(value, message):
    with pytest.raises(rm.InvalidArgumentError, match=message):
        integer("keep_every", value)


def test_integer_with_a_range_says_it():
    with pytest.raises(rm.InvalidArgumentError, match=r"^n = 1: must be an integer >= 2 and <= 9"):
        integer("n", 1, low=2, high=9)


def _big_endian():
    return np.arange(3.0).astype(">f8")


@pytest.mark.parametrize(
    "value",
    [
        [0.0, 1.0, 2.0],
        (0, 1, 2),
        np.arange(3, dtype=np.float32),
        np.arange(6.0)[::2] / 2,  # non-contiguous
        _big_endian(),
        pd.Series([0.0, 1.0, 2.0], index=[5, 6, 7]),
        np.array([0, 1, 2], dtype=object),
        np.array([fractions.Fraction(0), 1, 2.0], dtype=object),
        np.array([0, 1, 2], dtype=np.uint64),
    ],
)
def test_float_array_reads_every_numeric_form(value):
    array = float_array("x0", value)
    assert array.dtype == np.float64 and array.flags.c_contiguous and array.flags.aligned
    assert array.dtype.isnative
    np.testing.assert_array_equal(array, [0.0, 1.0, 2.0])


def test_float_array_makes_a_scalar_one_element_and_keeps_2d_when_asked():
    np.testing.assert_array_equal(float_array("x0", 0.5), [0.5])
    np.testing.assert_array_equal(float_array("x0", np.array(0.5)), [0.5])
    assert float_array("grid", np.ones((2, 3))[:, ::2], ndim=2).shape == (2, 2)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            np.array([0, 10**400], dtype=object),
            r"^x0\[1\] = 1\.000000e\+400 \(an integer of 401 digits\): beyond the range",
        ),
        ([1.0, 10**400], r"^x0\[1\] = 1\.000000e\+400 \(an integer of 401 digits\): beyond"),
        (np.array([[1.0, 2.0]]), r"^x0: must be 1-dimensional, has shape \(1, 2\)$"),
        ([0.0, np.nan], r"^x0\[1\] = nan: must be finite$"),
        (np.array([0.0, np.inf], dtype=np.float32), r"^x0\[1\] = inf: must be finite$"),
        (pd.Series([0.0, None]), r"^x0\[1\] = nan: must be finite$"),
        (pd.Series([1, None], dtype="Int64"), r"^x0\[1\] = (nan|<NA>): must be"),
        (["1", "2"], r"^x0: must be an array of real numbers, not strings$"),
        ([True, False], r"not booleans"),
        ([1j], r"not complex"),
        # an object array with a complex number: numpy dropped its imaginary part with a
        # ComplexWarning (the hostile suite's find)
        ([2**64, np.complex128(1j)], r"^x0\[1\] = np.complex128\(1j\): must be a real .*complex"),
        (np.array([0.5, 2 + 0j], dtype=object), r"^x0\[1\] = \(2\+0j\): must be a real number"),
        ([[1.0], [2.0, 3.0]], r"^x0: cannot be read as an array of numbers$"),
        (np.array([object()]), r"^x0\[0\] = <object object at .*>: must be a real number"),
        (None, r"^x0 = None: must be an array of numbers$"),
        ("abc", r"^x0 = 'abc': must be an array of numbers$"),
        (np.array(["2020-01-01"], dtype="datetime64[D]"), r"not dtype datetime64\[D\]"),
    ],
)
def test_float_array_refuses_with_the_element(value, message):
    with warnings.catch_warnings():
        warnings.simplefilter("error", np.exceptions.ComplexWarning)
        with pytest.raises(rm.InvalidArgumentError, match=message):
            float_array("x0", value)


def test_float_array_of_any_shape_keeps_a_scalar_0d_and_checks_it():
    assert float_array("t", 2.0, ndim=None).shape == ()
    assert float_array("t", [[1.0, 2.0]], ndim=None).shape == (1, 2)
    with pytest.raises(rm.InvalidArgumentError, match=r"^t = inf: must be finite$"):
        float_array("t", math.inf, ndim=None)  # np.argwhere finds nothing in a 0-d array
    assert math.isnan(float_array("t", math.nan, ndim=None, finite=False))


def test_float_array_2d_names_the_element_by_its_indices():
    grid = np.zeros((2, 3))
    grid[1, 2] = np.nan
    with pytest.raises(rm.InvalidArgumentError, match=r"^grid\[1, 2\] = nan: must be finite$"):
        float_array("grid", grid, ndim=2)


def test_paths_and_clients():
    assert str(path_like("store", "out")) == "out"
    for bad in (3, None, "", b"out"):
        with pytest.raises(rm.InvalidArgumentError, match=r"^store = .*: must be a path"):
            path_like("store", bad)
    with pytest.raises(rm.InvalidArgumentError, match=r"^client = 3: must be a dask"):
        dask_client("client", 3)


def test_shown_is_short_and_never_raises():
    class Hostile:
        def __repr__(self) -> str:
            raise RuntimeError

    assert shown(Hostile()) == "<Hostile>"
    assert len(shown(list(range(1000)))) == 80
    assert shown(np.float64(0.1)) == "0.1"
    assert shown(10**29) == str(10**29)
