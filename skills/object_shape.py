"""What prior knowledge says about an object's shape: its height, width and grasp point.

The skills that hold, carry, place and pour an object all need its extent in the class's
place orientation and where a side grasp holds it; they read it from the prior object
models here, in one place, so that every skill reasons about the same object. (This module
imports no state code, so the small reusable states may use it too.)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from knowledge.geometry import FloatArray
from knowledge.prior.object_models import GraspDefinition, ObjectModel
from knowledge.working.instances import ObjectInstance
from skills.interface import RobotInterface

__all__ = [
    "Footprint",
    "footprint",
    "grasp_offset",
    "half_width",
    "lowest_point",
    "modelled",
    "object_height",
    "place_tilt",
    "points_down",
    "posed_box",
    "quat_matrix",
    "side_opening",
]


def quat_matrix(q: Sequence[float] | FloatArray) -> FloatArray:
    """Rotation matrix of a quaternion (w, x, y, z)."""
    w, x, y, z = (float(v) for v in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def points_down(hand_quat: Sequence[float] | FloatArray) -> bool:
    """Whether a hand with this orientation holds from above: its grasp frame's x (the
    approach) points down."""
    return float(quat_matrix(hand_quat)[2, 0]) < -0.5


def place_tilt(robot: RobotInterface, class_name: str, orientation: Sequence[float] | FloatArray) -> float:
    """Angle [rad] between the axis that is up in the class's place orientation and where
    ``orientation`` turns it; a class without a model is compared with upright.

    A cylinder is the same turned about its own axis (a lying whisk rolls), so for one only
    the angles of its axis to the vertical are compared.
    """
    models = robot.memory.prior.object_models
    model = models.get(class_name) if models.has(class_name) else None
    place = quat_matrix(model.place_orientation if model is not None else (1.0, 0.0, 0.0, 0.0))
    now = quat_matrix(orientation)
    if model is not None and model.shape.kind == "cylinder":
        placed = float(np.arccos(np.clip(place[2, 2], -1.0, 1.0)))
        seen = float(np.arccos(np.clip(now[2, 2], -1.0, 1.0)))
        return abs(seen - placed)
    up_now = now @ (place.T @ np.array([0.0, 0.0, 1.0]))
    return float(np.arccos(np.clip(up_now[2], -1.0, 1.0)))


def object_height(robot: RobotInterface, name: str, fallback: float) -> float:
    """Height [m] of an object standing in its class's place orientation (prior knowledge)."""
    working, models = robot.memory.working, robot.memory.prior.object_models
    if working.has_object(name):
        cls = working.object(name).class_name
        if models.has(cls):
            return models.get(cls).placed_height
    return fallback


def half_width(robot: RobotInterface, class_name: str) -> float:
    """Horizontal half-width [m] of a class's bounding box (prior knowledge); 0 when unknown."""
    models = robot.memory.prior.object_models
    if not models.has(class_name):
        return 0.0
    size = models.get(class_name).size
    return float(max(size[0], size[1])) / 2


@dataclass(frozen=True)
class Footprint:
    """The rectangle an object covers on a surface, seen from above.

    Attributes:
        axis: unit vector (x, y) along its longer side.
        half_length: half the rectangle's extent along ``axis`` [m].
        half_across: half its extent across ``axis`` [m].
    """

    axis: tuple[float, float]
    half_length: float
    half_across: float

    @property
    def spine(self) -> float:
        """Half-length [m] of the segment that, widened by ``half_across`` on every side,
        covers the rectangle: zero for a round or square object, which the neighbour rule
        on its centre already covers."""
        return max(0.0, self.half_length - self.half_across)


def modelled(robot: RobotInterface, name: str) -> tuple[ObjectInstance, ObjectModel] | None:
    """Memory's instance ``name`` and its class's object model; None when either is unknown."""
    working, models = robot.memory.working, robot.memory.prior.object_models
    if not working.has_object(name):
        return None
    obj = working.object(name)
    if not models.has(obj.class_name):
        return None
    return obj, models.get(obj.class_name)


def posed_box(robot: RobotInterface, name: str) -> tuple[FloatArray, FloatArray, FloatArray] | None:
    """``name``'s model box as memory believes it is posed now: its centre, its rotation
    matrix and its half-extents along the model's axes; None when the object or its model
    is unknown."""
    found = modelled(robot, name)
    if found is None:
        return None
    obj, model = found
    centre = np.asarray(obj.pose.position, dtype=float)
    return centre, quat_matrix(obj.pose.orientation), np.asarray(model.size, dtype=float) / 2


def lowest_point(robot: RobotInterface, name: str) -> float | None:
    """[m] the height of the lowest corner of ``name``'s model box, posed as memory believes
    it is (held: where the hand is); None when memory or the models do not know it."""
    box = posed_box(robot, name)
    if box is None:
        return None
    centre, rot, half = box
    return float(centre[2] - np.abs(rot[2]) @ half)


def footprint(robot: RobotInterface, name: str) -> Footprint | None:
    """The footprint of ``name``'s model box turned as memory believes the object is now.

    Why: the model box's half-width across x and y says nothing of a long object lying
    horizontal (a whisk: 3 cm across, 28 cm long); kept only that far from a neighbour,
    its far end would rest on the neighbour. None when the object or its model is unknown.
    """
    box = posed_box(robot, name)
    if box is None:
        return None
    _, rot, half = box
    spans = rot[:2, :] * half  # each model axis's horizontal half-extent, as columns
    longest = int(np.argmax(np.linalg.norm(spans, axis=0)))
    norm = float(np.linalg.norm(spans[:, longest]))
    axis = spans[:, longest] / norm if norm > 1e-9 else np.array([1.0, 0.0])
    across = np.array([-axis[1], axis[0]])
    return Footprint(
        (float(axis[0]), float(axis[1])),
        float(np.sum(np.abs(axis @ spans))),
        float(np.sum(np.abs(across @ spans))),
    )


def _side_grasp(robot: RobotInterface, name: str, hand: str) -> GraspDefinition | None:
    """The first side grasp (horizontal approach) prior knowledge defines for ``name``'s
    class and ``hand``; None when the object, its class or such a grasp is unknown."""
    working, models = robot.memory.working, robot.memory.prior.object_models
    if not working.has_object(name):
        return None
    cls = working.object(name).class_name
    if not models.has(cls):
        return None
    side = [g for g in models.get(cls).grasps_for(hand) if abs(g.approach[2]) < 0.5]
    return side[0] if side else None


def grasp_offset(robot: RobotInterface, name: str, hand: str) -> list[float]:
    """World offset [m] from an object's centre to its grasp point for ``hand``.

    From the first side grasp (horizontal approach) prior knowledge defines for the
    object's class and hand, turned by the object's orientation in memory; zero when there
    is none (the centre is grasped).
    """
    grasp = _side_grasp(robot, name, hand)
    if grasp is None:
        return [0.0, 0.0, 0.0]
    rot = quat_matrix(robot.memory.working.object(name).pose.orientation)
    return [float(v) for v in rot @ np.asarray(grasp.grasp_point, dtype=float)]


def tool_reach(robot: RobotInterface, name: str, hand: str) -> float | None:
    """How far [m] a tool held by ``hand`` reaches past its grasp point: from the grasp point
    of its class's first side grasp to the far end of its long axis (the model's z), so half
    its length plus the grasp point's distance from its centre. None when the object, its
    model or such a grasp is unknown, or the model is not longest along z."""
    grasp = _side_grasp(robot, name, hand)
    if grasp is None:
        return None
    size = robot.memory.prior.object_models.get(robot.memory.working.object(name).class_name).size
    if size[2] <= max(size[0], size[1]):
        return None
    return float(size[2]) / 2 + abs(float(grasp.grasp_point[2]))


def side_opening(robot: RobotInterface, name: str, hand: str) -> float | None:
    """The finger gap [m] prior knowledge gives the first side grasp of ``name``'s class for
    ``hand``; None when there is none (the hand then opens fully)."""
    grasp = _side_grasp(robot, name, hand)
    return None if grasp is None else float(grasp.opening)
