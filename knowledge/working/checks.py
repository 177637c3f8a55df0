"""The checks every working-memory update runs on its arguments before it changes anything.

Each returns the value in the form the memory stores, or raises the memory's error naming
the argument and what would be valid, so that a rejected update leaves memory as it was.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Mapping
from typing import Any, TypeVar

from knowledge.errors import InvalidPose
from knowledge.geometry import QUATERNION_TOLERANCE, Pose
from knowledge.working.errors import InvalidValue
from knowledge.working.fusion import Quat, Vec3
from knowledge.working.instances import MotionModel, Track
from knowledge.working.snapshot import RelationKey

__all__ = [
    "check_joint_state",
    "check_motion_model",
    "check_optional_text",
    "check_pose",
    "check_priority",
    "check_relation_key",
    "check_track",
    "check_unit",
    "enum_value",
    "is_number",
]


_E = TypeVar("_E", bound=enum.Enum)


def enum_value(kind: type[_E], value: _E | str, what: str) -> _E:
    """``value`` as a member of ``kind``, or InvalidValue naming the valid ones."""
    if isinstance(value, kind):
        return value
    try:
        return kind(value)
    except ValueError:
        valid = ", ".join(repr(m.value) for m in kind)
        raise InvalidValue(f"{what}: {value!r} is not one of {valid}") from None


def is_number(value: object) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def check_pose(pose: Any, what: str) -> tuple[Vec3, Quat]:
    """Plain-float position and orientation of a valid pose, else :class:`InvalidPose`."""
    if not isinstance(pose, Pose):
        raise InvalidPose(
            f"{what}: expected a knowledge.geometry.Pose (use Pose.make), got {type(pose).__name__}"
        )
    try:
        p0, p1, p2 = pose.position.tolist()
        w, x, y, z = pose.orientation.tolist()
    except (AttributeError, ValueError, TypeError):
        raise InvalidPose(f"{what}: position needs 3 numbers and orientation 4 (w, x, y, z)") from None
    if not math.isfinite(p0 + p1 + p2):
        raise InvalidPose(f"{what}: position {[p0, p1, p2]} contains NaN or infinity")
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if not math.isfinite(norm):
        raise InvalidPose(f"{what}: quaternion {[w, x, y, z]} contains NaN or infinity")
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise InvalidPose(
            f"{what}: quaternion {[w, x, y, z]} has norm {norm:.4f}; it must be a unit quaternion"
        )
    if norm != 1.0:
        w, x, y, z = w / norm, x / norm, y / norm, z / norm
    return (p0, p1, p2), (w, x, y, z)


def check_track(value: Track | str, what: str) -> Track:
    return enum_value(Track, value, f"track of {what}")


def check_motion_model(value: MotionModel | str, what: str) -> MotionModel:
    return enum_value(MotionModel, value, f"motion model of {what}")


def check_unit(value: float, what: str) -> float:
    if not (is_number(value) and 0.0 <= value <= 1.0):
        raise InvalidValue(f"{what}: {value!r} must be a number in [0, 1]")
    return float(value)


def check_priority(value: float, what: str) -> float:
    if not (is_number(value) and math.isfinite(value) and value >= 0.0):
        raise InvalidValue(f"priority of {what}: {value!r} must be a finite number >= 0")
    return float(value)


def check_optional_text(value: str | None, what: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or not value.strip():
        raise InvalidValue(f"{what}: {value!r} must be a non-empty string or None")
    return value


def check_joint_state(state: Mapping[str, float], what: str) -> dict[str, float]:
    if not isinstance(state, Mapping):
        raise InvalidValue(f"joint state of {what}: expected a mapping joint name -> position, got {state!r}")
    result: dict[str, float] = {}
    for joint, position in state.items():
        if not isinstance(joint, str) or not joint:
            raise InvalidValue(f"joint state of {what}: joint name {joint!r} must be a non-empty string")
        if not (is_number(position) and math.isfinite(position)):
            raise InvalidValue(
                f"joint state of {what}: position of {joint!r} is {position!r}; need a finite number"
            )
        result[joint] = float(position)
    return result


def check_relation_key(predicate: str, args: Iterable[str]) -> RelationKey:
    if not isinstance(predicate, str) or not predicate or any(ch in predicate for ch in " ()\t\n"):
        raise InvalidValue(
            f"relation predicate {predicate!r}: must be a non-empty name without spaces or parentheses"
        )
    if isinstance(args, str):
        raise InvalidValue(
            f"relation {predicate!r}: args must be a sequence of names, not the string {args!r} "
            f"(write ({args!r},) for one argument)"
        )
    arg_tuple = tuple(args)
    for arg in arg_tuple:
        if not isinstance(arg, str) or not arg:
            raise InvalidValue(f"relation {predicate!r}: argument {arg!r} must be a non-empty name")
    return predicate, arg_tuple
