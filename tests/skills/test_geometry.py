"""Hand orientations and heading vectors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from skills.geometry import approach_direction, hand_orientation, quat_from_matrix, rotate_z, yaw_difference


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
    with pytest.raises(ValueError, match="parallel"):
        hand_orientation((0.0, 0.0, 1.0))


@given(st.floats(-math.pi, math.pi))
def test_quaternion_round_trip_of_a_yaw_rotation(yaw: float) -> None:
    c, s = math.cos(yaw), math.sin(yaw)
    q = quat_from_matrix(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]))
    assert np.allclose(_matrix(q), [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-9)


def test_yaw_difference_wraps_and_rotate_z_turns_counter_clockwise() -> None:
    assert math.isclose(yaw_difference(3.1, -3.1), 3.1 - (-3.1) - 2 * math.pi, abs_tol=1e-12)
    assert np.allclose(rotate_z((1.0, 0.0, 0.5), math.pi / 2), (0.0, 1.0, 0.5))
