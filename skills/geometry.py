"""Small geometry the skills share: hand orientations from approach directions, base frames.

Kept apart from the state code so that every skill computes an approach the same way and
so that the maths can be tested without a robot.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from knowledge.geometry import FloatArray, Footprint, footprints_overlap
from skills.errors import DegenerateFrame

VectorLike = Sequence[float] | FloatArray

__all__ = [
    "Footprint",
    "approach_direction",
    "approach_orientation",
    "clear_advance",
    "footprints_overlap",
    "hand_orientation",
    "heading_vectors",
    "horizontal",
    "quat_from_matrix",
    "rotate_z",
    "step_is_clear",
    "step_out_of_sight",
    "yaw_difference",
]


def quat_from_matrix(mat: FloatArray) -> tuple[float, float, float, float]:
    """Quaternion (w, x, y, z) of a 3x3 rotation matrix (Shepperd's method)."""
    m = np.asarray(mat, dtype=float)
    tr = float(m[0, 0] + m[1, 1] + m[2, 2])
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s)
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    n = math.sqrt(sum(v * v for v in q))
    w, x, y, z = (float(v) / n for v in q)
    return (w, x, y, z) if w >= 0 else (-w, -x, -y, -z)


def hand_orientation(
    approach: VectorLike, up: VectorLike = (0.0, 0.0, 1.0)
) -> tuple[float, float, float, float]:
    """Orientation of a grasp frame whose x axis is ``approach`` and whose z axis is nearest ``up``.

    Raises:
        DegenerateFrame: ``approach`` is parallel to ``up`` (no unique frame).
    """
    x = np.asarray(approach, dtype=float)
    x = x / np.linalg.norm(x)
    z = np.asarray(up, dtype=float)
    z = z - float(np.dot(z, x)) * x
    if np.linalg.norm(z) < 1e-6:
        raise DegenerateFrame(
            f"approach {list(approach)} is parallel to up {list(up)}; choose another up vector"
        )
    z = z / np.linalg.norm(z)
    y = np.cross(z, x)
    return quat_from_matrix(np.column_stack([x, y, z]))


def approach_orientation(approach: VectorLike, yaw: float) -> tuple[float, float, float, float]:
    """Grasp-frame orientation for ``approach`` with the frame's z axis nearest the base's forward.

    Why forward: for an approach from above (the hand pointing down) world z is parallel to
    the approach; the wrist then bends down from its level side-grasp pose, whose z axis
    was up and now points ahead of the base.
    """
    forward, _ = heading_vectors(yaw)
    a = np.asarray(approach, dtype=float)
    if abs(float(a @ forward)) > 0.99 * float(np.linalg.norm(a)):
        return hand_orientation(a)
    return hand_orientation(a, up=forward)


def heading_vectors(yaw: float) -> tuple[FloatArray, FloatArray]:
    """The base's forward and left unit vectors (world frame, horizontal) for a heading ``yaw``."""
    return np.array([math.cos(yaw), math.sin(yaw), 0.0]), np.array([-math.sin(yaw), math.cos(yaw), 0.0])


def horizontal(axis: VectorLike, min_norm: float = 1e-6) -> FloatArray | None:
    """``axis`` projected onto the floor and normalized; None when what is left of it is
    shorter than ``min_norm`` (the axis is vertical, or for a larger bound mostly so)."""
    flat = np.array(axis, dtype=float)
    flat[2] = 0.0
    norm = float(np.linalg.norm(flat))
    return None if norm < min_norm else flat / norm


def approach_direction(yaw: float, pitch: float) -> FloatArray:
    """A unit approach vector along the heading ``yaw``, pitched down by ``pitch`` [rad]."""
    forward, _ = heading_vectors(yaw)
    return forward * math.cos(pitch) - np.array([0.0, 0.0, math.sin(pitch)])


def yaw_difference(a: float, b: float) -> float:
    """Signed smallest angle a - b, in (-pi, pi]."""
    return math.atan2(math.sin(a - b), math.cos(a - b))


def rotate_z(v: VectorLike, angle: float) -> FloatArray:
    """Vector ``v`` turned by ``angle`` [rad] about the world z axis."""
    c, s = math.cos(angle), math.sin(angle)
    x, y, z = (float(t) for t in v)
    return np.array([c * x - s * y, s * x + c * y, z])


def step_out_of_sight(
    eye: VectorLike,
    target: VectorLike,
    column: VectorLike,
    bottom: float,
    top: float,
    margin: float,
    prefer: VectorLike,
) -> FloatArray | None:
    """Horizontal step [m] that takes a vertical column out of the sight line eye -> target.

    The column stands at ``column`` (x, y) from height ``bottom`` to ``top`` (a carried
    bottle). It blocks the view when it stands between the eye and the target, at most
    ``margin`` to the side of the sight line, where the line passes through its height
    range (padded by ``margin``). The step is across the line, to the side the column
    already leans to (``prefer`` when it stands on the line), just far enough to be
    ``margin`` from it. None when the column does not block the view.
    """
    e, t, c = (np.asarray(v, dtype=float) for v in (eye, target, column))
    run = t[:2] - e[:2]
    length = float(np.linalg.norm(run))
    if length < 1e-9:
        return None
    u = run / length
    rel = c[:2] - e[:2]
    along = float(rel @ u) / length
    if not 0.0 < along < 1.0:
        return None
    height = float(e[2] + along * (t[2] - e[2]))
    if not bottom - margin <= height <= top + margin:
        return None
    n = np.array([-u[1], u[0]])
    side = float(rel @ n)
    if abs(side) >= margin:
        return None
    lean = side if abs(side) > 1e-9 else float(np.asarray(prefer, dtype=float)[:2] @ n)
    sign = math.copysign(1.0, lean)
    step = (sign * margin - side) * n
    return np.array([step[0], step[1], 0.0])


def step_is_clear(
    base: tuple[float, float, float],
    half: tuple[float, float],
    advance: float,
    shift: float,
    obstacles: Sequence[Footprint],
    gap: float,
) -> bool:
    """Whether a base at ``base`` (x, y, yaw) with half extents ``half`` (along and across its
    heading), stepped ``advance`` along its heading and ``shift`` to its left, keeps ``gap``
    from every obstacle footprint."""
    x, y, yaw = base
    forward, left = heading_vectors(yaw)
    at = (
        float(x + advance * forward[0] + shift * left[0]),
        float(y + advance * forward[1] + shift * left[1]),
    )
    return not any(footprints_overlap((at, yaw, half), o, gap) for o in obstacles)


def clear_advance(
    base: tuple[float, float, float],
    half: tuple[float, float],
    advance: float,
    shift: float,
    obstacles: Sequence[Footprint],
    gap: float,
    step: float = 0.005,
) -> float:
    """How far of ``advance`` [m] along its heading a base at ``base`` (x, y, yaw) with half
    extents ``half`` (along and across its heading) can step, also shifted ``shift`` to its
    left, and keep ``gap`` from every obstacle footprint: ``advance`` itself where the end
    pose is clear (or ``advance`` <= 0: stepping back is never limited here), else the largest
    clear value down to 0, else 0. Why: a base driven into furniture stops short of its
    goal and presses what the hand holds onto the furniture's top; the map says where the
    furniture stands, so the step is limited before it is taken.
    """
    if advance <= 0.0:
        return advance
    a = advance
    while a > 0.0:
        if step_is_clear(base, half, a, shift, obstacles, gap):
            return a
        a -= step
    return 0.0
