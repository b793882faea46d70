"""CPU stroke geometry: joints, mitre decisions, degenerate polylines (no GL)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from freeform.render.plane.strokes import ALWAYS_MITRE, Polylines, polyline_strokes, segment_strokes


def test_segments_have_open_ends() -> None:
    g = segment_strokes(np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0]]))
    assert g.count == 2 and np.all(g.join < 0)
    assert g.n0[1].tolist() == [1.0, 0.0]  # degenerate direction is (1, 0), not NaN


@given(
    st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=2, max_size=12),
    st.booleans(),
)
def test_joints_are_shared_bit_for_bit(points, closed) -> None:
    g = polyline_strokes(Polylines.from_list([np.array(points)], closed=closed))
    for i in range(g.count):  # the end of each segment is the start of the next
        j = (i + 1) % g.count
        if np.array_equal(g.p1[i], g.p0[j]) and g.join[i, 1] >= 0:
            assert np.array_equal(g.n1[i], g.n0[j])
            assert g.join[i, 1] == g.join[j, 0]
    assert np.all(np.isfinite(g.n0)) and np.all(np.isfinite(g.n1))


def test_square_joints_and_closing() -> None:
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]], dtype=float)
    g = polyline_strokes(Polylines.from_list([square], closed=True))
    assert g.count == 4  # the repeated closing point is dropped
    # a right angle: mitre tip reaches h·tan(45°) = h, so h <= half the side (0.5) is mitred
    np.testing.assert_allclose(g.join, 0.5)
    np.testing.assert_allclose(g.n1[0], [np.sqrt(0.5), np.sqrt(0.5)])


def test_open_polyline_ends_are_caps_and_straight_joints_always_mitre() -> None:
    g = polyline_strokes(Polylines.from_list([[[0, 0], [1, 0], [3, 0]]]))
    assert g.join[0, 0] < 0 and g.join[1, 1] < 0
    assert g.join[0, 1] == ALWAYS_MITRE


def test_sharp_turn_beyond_miter_limit_is_round() -> None:
    # turning by 170°: 1/cos(85°) ≈ 11.5 > 4
    ang = np.radians(10.0)
    g = polyline_strokes(Polylines.from_list([[[0, 0], [1, 0], [1 - np.cos(ang), np.sin(ang)]]]))
    assert g.join[0, 1] == 0.0
    g = polyline_strokes(
        Polylines.from_list([[[0, 0], [1, 0], [1 - np.cos(ang), np.sin(ang)]]]), miter_limit=20.0
    )
    assert g.join[0, 1] > 0.0


def test_duplicates_and_tiny_polylines() -> None:
    p = Polylines.from_list(
        [[[0, 0], [0, 0], [1, 0], [1, 0]], [[5, 5]], [[2, 2], [3, 3]]], closed=[False, False, True]
    )
    g = polyline_strokes(p)
    assert g.count == 2 and g.line.tolist() == [0, 2]
    assert g.k0.tolist() == [0, 0]  # index of p0 among the polyline's input points
    assert np.all(g.join < 0)  # a "closed" two-point polyline is drawn open


def test_polylines_validation() -> None:
    with pytest.raises(ValueError):
        Polylines(np.array([0, 3]), np.zeros((2, 2)), np.array([False]))
    with pytest.raises(ValueError):
        Polylines(np.array([0, 2]), np.array([[0, 0], [np.nan, 0]]), np.array([False]))
