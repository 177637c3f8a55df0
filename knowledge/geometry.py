"""Poses and covariances as the memory stores them, with the checks every update goes through.

Positions are in metres in the world frame, orientations unit quaternions in MuJoCo's
order (w, x, y, z). Validation lives here so that working memory, scenario files and
perception reject the same bad values with the same message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from knowledge.errors import InvalidCovariance, InvalidPose

__all__ = [
    "QUATERNION_TOLERANCE",
    "FloatArray",
    "Footprint",
    "Pose",
    "check_covariance",
    "check_position",
    "check_quaternion",
    "footprints_overlap",
    "quaternion_yaw",
    "yaw_quaternion",
]

FloatArray = npt.NDArray[np.float64]

#: Largest accepted deviation of a quaternion's norm from 1.
QUATERNION_TOLERANCE = 1e-3


def check_quaternion(q: Any, what: str = "orientation") -> FloatArray:
    """Return ``q`` as a normalised float array, or raise :class:`InvalidPose` naming ``what``."""
    arr = np.asarray(q, dtype=np.float64)
    if arr.shape != (4,):
        raise InvalidPose(f"{what}: a quaternion needs 4 numbers (w, x, y, z), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidPose(f"{what}: quaternion {arr.tolist()} contains NaN or infinity")
    norm = float(np.linalg.norm(arr))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise InvalidPose(
            f"{what}: quaternion {arr.tolist()} has norm {norm:.4f}; it must be a unit quaternion"
        )
    return arr / norm


def check_position(p: Any, what: str = "position") -> FloatArray:
    """Return ``p`` as a finite 3-vector, or raise :class:`InvalidPose` naming ``what``."""
    arr = np.asarray(p, dtype=np.float64)
    if arr.shape != (3,):
        raise InvalidPose(f"{what}: a position needs 3 numbers (x, y, z), got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidPose(f"{what}: position {arr.tolist()} contains NaN or infinity")
    return arr


def check_covariance(c: Any, what: str = "covariance") -> FloatArray:
    """Return ``c`` as a symmetric positive-definite 3x3 array, or raise :class:`InvalidCovariance`."""
    arr = np.asarray(c, dtype=np.float64)
    if arr.shape != (3, 3):
        raise InvalidCovariance(f"{what}: must be a 3x3 matrix, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidCovariance(f"{what}: contains NaN or infinity")
    if not np.allclose(arr, arr.T, rtol=1e-9, atol=1e-12):
        raise InvalidCovariance(f"{what}: matrix is not symmetric")
    try:
        np.linalg.cholesky(arr)
    except np.linalg.LinAlgError:
        raise InvalidCovariance(f"{what}: matrix is not positive definite") from None
    return arr


def yaw_quaternion(yaw: float) -> FloatArray:
    """Unit quaternion (w, x, y, z) of a rotation by ``yaw`` [rad] about the world z axis."""
    return np.array([math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)])


def quaternion_yaw(q: FloatArray) -> float:
    """Heading [rad] of the rotation ``q`` about the world z axis."""
    w, x, y, z = (float(v) for v in q)
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


@dataclass(frozen=True, eq=False)
class Pose:
    """A 6D pose: ``position`` [m] and unit quaternion ``orientation`` (w, x, y, z).

    Construct through :meth:`make` to validate; the arrays are made read-only so that a
    pose can be shared between snapshots without copying.
    """

    position: FloatArray
    orientation: FloatArray

    @classmethod
    def make(cls, position: Any, orientation: Any = (1.0, 0.0, 0.0, 0.0), what: str = "pose") -> Pose:
        """Validate and build a pose; raises :class:`InvalidPose` naming ``what``."""
        p = check_position(position, f"{what} position").copy()
        q = check_quaternion(orientation, f"{what} orientation").copy()
        p.setflags(write=False)
        q.setflags(write=False)
        return cls(p, q)

    @classmethod
    def from_xyz_yaw(cls, x: float, y: float, z: float = 0.0, yaw: float = 0.0) -> Pose:
        """A pose standing upright at (x, y, z) [m], turned by ``yaw`` [rad]."""
        return cls.make((x, y, z), yaw_quaternion(yaw))

    @property
    def yaw(self) -> float:
        """Heading about the world z axis [rad]."""
        return quaternion_yaw(self.orientation)

    def distance_to(self, other: Pose) -> float:
        """Euclidean distance between the positions [m]."""
        return float(np.linalg.norm(self.position - other.position))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Pose):
            return NotImplemented
        return bool(
            np.array_equal(self.position, other.position)
            and np.array_equal(self.orientation, other.orientation)
        )

    def __hash__(self) -> int:
        return hash((self.position.tobytes(), self.orientation.tobytes()))

    def to_dict(self) -> dict[str, list[float]]:
        """Plain lists for JSON output."""
        return {"position": self.position.tolist(), "orientation": self.orientation.tolist()}


#: a rectangle on the floor: centre (x, y), yaw [rad] and half extents along its own axes [m]
Footprint = tuple[tuple[float, float], float, tuple[float, float]]


def footprints_overlap(a: Footprint, b: Footprint, gap: float = 0.0) -> bool:
    """Whether two rectangles on the floor come within ``gap`` of each other (separating
    axes: they are apart when the projections on one of their four edge normals are)."""
    (ca, ya, ha), (cb, yb, hb) = a, b
    d = np.array(cb, dtype=float) - np.array(ca, dtype=float)
    axes_a = (np.array([math.cos(ya), math.sin(ya)]), np.array([-math.sin(ya), math.cos(ya)]))
    axes_b = (np.array([math.cos(yb), math.sin(yb)]), np.array([-math.sin(yb), math.cos(yb)]))
    for axis in (*axes_a, *axes_b):
        ra = sum(h * abs(float(u @ axis)) for h, u in zip(ha, axes_a, strict=True))
        rb = sum(h * abs(float(u @ axis)) for h, u in zip(hb, axes_b, strict=True))
        if abs(float(d @ axis)) > ra + rb + gap:
            return False
    return True
