"""Rigid transforms in plain floats, for objects that move with their holder.

An attached object keeps its pose relative to the holder (a hand, an object, an agent's
base) fixed: ``world_object = world_holder * relative``. These few operations are all the
attached-to and robot-hand motion models need, and plain floats avoid numpy's per-call
overhead on 3- and 4-vectors.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from knowledge.working.fusion import Quat, Vec3

__all__ = ["Transform", "compose", "inverse", "quat_conj", "quat_mul", "relative", "rotate"]


class Transform(NamedTuple):
    """A rigid transform: translation [m] and unit quaternion (w, x, y, z)."""

    position: Vec3
    orientation: Quat


def quat_mul(a: Quat, b: Quat) -> Quat:
    """Hamilton product ``a * b`` (apply ``b`` first, then ``a``)."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    )


def quat_conj(q: Quat) -> Quat:
    """Conjugate, the inverse of a unit quaternion."""
    return (q[0], -q[1], -q[2], -q[3])


def rotate(q: Quat, v: Vec3) -> Vec3:
    """Rotate ``v`` by the unit quaternion ``q``."""
    w, x, y, z = q
    vx, vy, vz = v
    # t = 2 * (q_vec x v); v' = v + w t + q_vec x t
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    return (
        vx + w * tx + (y * tz - z * ty),
        vy + w * ty + (z * tx - x * tz),
        vz + w * tz + (x * ty - y * tx),
    )


def compose(a: Transform, b: Transform) -> Transform:
    """``a * b``: ``b`` expressed in the frame ``a``, mapped to ``a``'s parent frame."""
    p = rotate(a.orientation, b.position)
    w, x, y, z = quat_mul(a.orientation, b.orientation)
    n = 1.0 / math.sqrt(w * w + x * x + y * y + z * z)
    return Transform(
        (a.position[0] + p[0], a.position[1] + p[1], a.position[2] + p[2]), (w * n, x * n, y * n, z * n)
    )


def inverse(a: Transform) -> Transform:
    """The inverse transform."""
    qi = quat_conj(a.orientation)
    p = rotate(qi, a.position)
    return Transform((-p[0], -p[1], -p[2]), qi)


def relative(holder: Transform, child: Transform) -> Transform:
    """``holder^-1 * child``: the child's pose in the holder's frame."""
    return compose(inverse(holder), child)
