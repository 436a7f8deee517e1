"""The private input checks and the angle wrap every module relies on."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kin import wrap
from kin._check import choice, finite_array


@given(st.floats(-1e6, 1e6))
def test_wrap_range_and_equivalence(a):
    w = wrap(a)
    assert -np.pi < w <= np.pi
    turns = (a - w) / (2 * np.pi)
    assert abs(turns - round(turns)) < 1e-6


@pytest.mark.parametrize(
    "a, expected",
    [
        (np.pi, np.pi),
        (-np.pi, np.pi),
        (3 * np.pi, np.pi),
        (-1e-17, -1e-17),
        (np.nextafter(-np.pi, 0), np.nextafter(-np.pi, 0)),
        (0.0, 0.0),
    ],
)
def test_wrap_edges(a, expected):
    assert wrap(a) == expected


def test_finite_array_messages():
    with pytest.raises(ValueError, match=r"x must be finite, got nan at index \(1,\)"):
        finite_array([1.0, np.nan], "x")
    with pytest.raises(ValueError, match="3 entries along its last axis"):
        finite_array(np.zeros((2, 4)), "x", last=3)
    with pytest.raises(ValueError, match="one of 'a', 'b'"):
        choice("c", "mode", ("a", "b"))


@pytest.mark.parametrize("value", [[True, 0.0], (1.0, np.True_), [[0.0, 1.0], [2.0, False]], [[[0.0, True]]]])
def test_a_bool_among_numbers_is_refused(value):
    # numpy turns [True, 0.0] into [1.0, 0.0]: a flag among numbers is refused, as a flag alone is
    with pytest.raises(ValueError, match=r"^x must be numeric, not boolean, got "):
        finite_array(value, "x")


def test_ragged_rows_are_refused():
    with pytest.raises(ValueError, match=r"^x must be a rectangular array \(rows of equal length\), got \[\[0"):
        finite_array([[0.0, 1.0], [2.0]], "x")


def test_allow_nan_passes_nan_and_still_refuses_inf():
    out = finite_array([1.0, np.nan, 2.0], "angle", allow_nan=True)
    assert out.dtype == np.float64 and np.isnan(out[1]) and out[[0, 2]].tolist() == [1.0, 2.0]
    with pytest.raises(ValueError, match=r"^angle must be finite, got -inf at index \(1, 0\)$"):
        finite_array([[np.nan, 0.0], [-np.inf, np.nan]], "angle", allow_nan=True)
    with pytest.raises(ValueError, match=r"^angle must be finite, got nan at index \(1,\)$"):
        finite_array([1.0, np.nan], "angle")
