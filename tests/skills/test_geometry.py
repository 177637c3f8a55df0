"""Hand orientations, heading vectors and the base's footprint against the furniture."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from skills.errors import DegenerateFrame
from skills.geometry import (
    approach_direction,
    clear_advance,
    footprints_overlap,
    hand_orientation,
    horizontal,
    quat_from_matrix,
    rotate_z,
    step_out_of_sight,
    yaw_difference,
)


def _matrix(q: tuple[float, float, float, float]) -> np.ndarray:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@given(st.floats(-math.pi, math.pi), st.floats(-1.2, 1.2))
def test_hand_frame_x_axis_is_the_approach_and_z_points_up(yaw: float, pitch: float) -> None:
    a = approach_direction(yaw, pitch)
    m = _matrix(hand_orientation(a))
    assert np.allclose(m[:, 0], a / np.linalg.norm(a), atol=1e-9)
    assert m[2, 2] > 0
    assert np.allclose(m.T @ m, np.eye(3), atol=1e-9)


def test_parallel_approach_and_up_is_rejected() -> None:
    with pytest.raises(DegenerateFrame, match=r"approach \[0.0, 0.0, 1.0\] is parallel to up \[0.0, 0.0"):
        hand_orientation((0.0, 0.0, 1.0))


@given(st.floats(-math.pi, math.pi))
def test_quaternion_round_trip_of_a_yaw_rotation(yaw: float) -> None:
    c, s = math.cos(yaw), math.sin(yaw)
    q = quat_from_matrix(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]))
    assert np.allclose(_matrix(q), [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-9)


def test_yaw_difference_wraps_and_rotate_z_turns_counter_clockwise() -> None:
    assert math.isclose(yaw_difference(3.1, -3.1), 3.1 - (-3.1) - 2 * math.pi, abs_tol=1e-12)
    assert np.allclose(rotate_z((1.0, 0.0, 0.5), math.pi / 2), (0.0, 1.0, 0.5))


_coord = st.floats(-2.0, 2.0, allow_nan=False)


@given(_coord, _coord, st.floats(-1.98, 1.98), _coord, st.floats(0.02, 0.2))
def test_a_column_stepped_out_of_sight_stands_margin_beside_the_line(
    tx: float, ty: float, along: float, side: float, margin: float
) -> None:
    eye, target = np.array([0.0, 0.0, 1.6]), np.array([tx, ty, 0.9])
    run = target[:2] - eye[:2]
    if np.linalg.norm(run) < 0.1:
        return
    u = run / np.linalg.norm(run)
    n = np.array([-u[1], u[0]])
    frac = (along + 2.0) / 4.0  # somewhere between the eye and the target
    column = eye[:2] + frac * run + side * 0.1 * n
    height = eye[2] + frac * (target[2] - eye[2])
    step = step_out_of_sight(eye, target, column, height - 0.1, height + 0.1, margin, (1.0, 0.0))
    if abs(side * 0.1) >= margin:
        # at the margin exactly, rounding may leave a step of 1e-17 m
        assert step is None or float(np.linalg.norm(step)) < 1e-9, step
        return
    assert step is not None and step[2] == 0.0
    moved = column + step[:2]
    assert abs(float((moved - eye[:2]) @ n)) >= margin - 1e-9  # now ``margin`` beside the sight line
    assert abs(float(step[:2] @ u)) < 1e-9  # straight across it, not along it
    assert np.linalg.norm(step) <= margin + 1e-9  # never farther than needed


def test_a_column_below_or_behind_the_sight_line_does_not_move() -> None:
    eye, target = (0.0, 0.0, 1.6), (0.0, 1.0, 0.9)
    assert (
        step_out_of_sight(eye, target, (0.0, 0.5), 0.0, 0.9, 0.05, (1.0, 0.0)) is None
    )  # line passes 1.25 m
    assert step_out_of_sight(eye, target, (0.0, -0.3), 1.0, 1.8, 0.05, (1.0, 0.0)) is None  # behind the eye
    step = step_out_of_sight(eye, target, (0.0, 0.5), 1.1, 1.4, 0.05, (1.0, 0.0))
    assert step is not None and step[0] > 0  # on the line: to the preferred side


@given(
    st.lists(st.floats(min_value=-1.0, max_value=1.0), min_size=3, max_size=3),
    st.floats(min_value=1e-6, max_value=0.9),
)
def test_horizontal_is_the_unit_floor_projection_or_none(axis: list[float], bound: float) -> None:
    flat = horizontal(axis, min_norm=bound)
    length = float(np.linalg.norm([axis[0], axis[1], 0.0]))
    if length < bound:
        assert flat is None
        return
    assert flat is not None
    assert flat[2] == 0.0 and math.isclose(float(np.linalg.norm(flat)), 1.0, rel_tol=1e-9)
    assert np.allclose(flat[:2] * length, axis[:2], atol=1e-9)


@settings(max_examples=300, deadline=None)
@given(
    ax=st.floats(-2.0, 2.0),
    ay=st.floats(-2.0, 2.0),
    bx=st.floats(-2.0, 2.0),
    by=st.floats(-2.0, 2.0),
    ha=st.tuples(st.floats(0.01, 1.0), st.floats(0.01, 1.0)),
    hb=st.tuples(st.floats(0.01, 1.0), st.floats(0.01, 1.0)),
    gap=st.floats(0.0, 0.2),
)
def test_axis_aligned_footprints_overlap_as_their_intervals_do(
    ax: float, ay: float, bx: float, by: float, ha: tuple[float, float], hb: tuple[float, float], gap: float
) -> None:
    expected = abs(ax - bx) <= ha[0] + hb[0] + gap and abs(ay - by) <= ha[1] + hb[1] + gap
    assert footprints_overlap(((ax, ay), 0.0, ha), ((bx, by), 0.0, hb), gap) == expected
    # a quarter turn swaps a footprint's half extents
    turned = ((bx, by), math.pi / 2, (hb[1], hb[0]))
    assume(
        abs(abs(ax - bx) - (ha[0] + hb[0] + gap)) > 1e-6 and abs(abs(ay - by) - (ha[1] + hb[1] + gap)) > 1e-6
    )
    assert footprints_overlap(((ax, ay), 0.0, ha), turned, gap) == expected


def test_a_turned_square_overlaps_by_its_corner() -> None:
    """A square turned 45 degrees reaches half its diagonal along the axes, not half its side."""
    square = ((0.0, 0.0), math.pi / 4, (0.5, 0.5))
    assert footprints_overlap(square, ((1.2, 0.0), 0.0, (0.5, 0.5)))  # 0.707 + 0.5 > 1.2
    assert not footprints_overlap(square, ((1.25, 0.0), 0.0, (0.5, 0.5)))


@settings(max_examples=100, deadline=None)
@given(front=st.floats(0.0, 0.6), advance=st.floats(-0.3, 0.8), gap=st.floats(0.0, 0.05))
def test_clear_advance_stops_gap_short_of_the_furniture_ahead(
    front: float, advance: float, gap: float
) -> None:
    """A 50 cm base facing +y with a sideboard ``front`` ahead of its front edge."""
    base, half = (0.0, 0.0, math.pi / 2), (0.25, 0.25)
    sideboard = ((0.0, 0.25 + front + 0.25), 0.0, (0.7, 0.25))
    got = clear_advance(base, half, advance, 0.0, [sideboard], gap)
    if advance <= 0.0:
        assert got == advance  # stepping back is not limited here
    else:
        assert 0.0 <= got <= advance
        assert got == pytest.approx(min(advance, max(0.0, front - gap)), abs=0.0051)
