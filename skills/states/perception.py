"""LocalizeObject: look where memory believes an object is and confirm it with the camera.

A hand carrying something in front of the body can stand on the camera's line of sight:
a 26 cm oil bottle in the carry pose hid the salad bowl at the sideboard's front-left on
every look, and each replan failed the same way. When the object is not seen, every hand
whose carried object blocks the line of sight steps aside, across it, and the camera
looks once more before the object counts as not found.
"""

from __future__ import annotations

import logging

import numpy as np

from skills.geometry import heading_vectors, step_out_of_sight
from skills.interface import RobotInterface
from skills.object_shape import grasp_offset, half_width, object_height
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction

__all__ = ["LocalizeObject", "believed_position", "clear_line_of_sight"]

logger = logging.getLogger(__name__)


def believed_position(robot: RobotInterface, name: str) -> list[float] | None:
    """Where working memory believes ``name`` is, or None when it knows no such object."""
    working = robot.memory.working
    if not working.has_object(name):
        return None
    return [float(v) for v in np.asarray(working.object(name).pose.position, dtype=float)]


def clear_line_of_sight(
    robot: RobotInterface, point: list[float], margin: float, *, speed: float, tolerance: float
) -> list[str]:
    """Step every carrying hand whose object blocks the camera's view of ``point`` aside.

    The carried object is the column from its bottom to its top in the hand (prior
    knowledge of its size and grasp point), ``margin`` [m] plus its own half-width to the
    side of the sight line; each hand keeps its orientation (its object stays upright) and
    steps to its own outer side when it stands on the line. Returns the hands that moved.
    """
    working = robot.memory.working
    _x, _y, yaw = robot.base_pose()
    _, left = heading_vectors(yaw)
    eye = robot.head_position()
    moved: list[str] = []
    for hand in robot.hands:
        held = [o for o in working.objects() if o.attached_to == hand]
        if not held or not robot.gripper(hand).holding:
            continue
        name = held[0].name
        pos, quat = robot.hand_pose(hand)
        height = object_height(robot, name, 0.0)
        grip = height / 2 + grasp_offset(robot, name, hand)[2]
        sign = 1.0 if hand == robot.hands[0] else -1.0
        step = step_out_of_sight(
            eye,
            point,
            pos,
            pos[2] - grip,
            pos[2] + height - grip,
            margin + half_width(robot, held[0].class_name),
            sign * left,
        )
        if step is None:
            continue
        res = robot.move_hand(hand, (np.asarray(pos) + step).tolist(), quat, speed=speed, tolerance=tolerance)
        logger.info(
            "%s carries %s into the view of %s: stepped %.2f m aside (%s)",
            hand,
            name,
            point,
            float(np.linalg.norm(step)),
            res.reason or "reached",
        )
        moved.append(hand)
    return moved


class LocalizeObject(RobotAction):
    """Inputs: ``object``, ``looks`` (how many looks before giving up), ``look_time`` [s];
    ``clear_margin`` [m], ``clear_speed`` [m/s], ``clear_tolerance`` [m] for a carrying
    hand that steps out of the line of sight (:func:`clear_line_of_sight`).

    Turns the head to the believed position and perceives. Events: ``Found`` (output
    ``position``: the fused position after the look) or ``NotFound`` (memory knows no
    such object, or the camera did not see it where memory said, also after the carrying
    hands stepped out of its view; where another object was seen on the believed spot
    meanwhile, within ``occupied_radius`` [m] (default 0.08), memory marks it lost, for a search).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        name = str(ctx.input["object"])
        started = robot.memory_time()
        if self._look(ctx, robot, name, int(ctx.input["looks"])):
            return "Found"
        belief = believed_position(robot, name)
        if belief is None:
            return self.failed(ctx, "NotFound", f"memory knows no {name!r} to look for")
        moved = clear_line_of_sight(
            robot,
            belief,
            float(ctx.input["clear_margin"]),
            speed=float(ctx.input["clear_speed"]),
            tolerance=float(ctx.input["clear_tolerance"]),
        )
        if moved and self._look(ctx, robot, name, 1):
            return "Found"
        working = robot.memory.working
        if working.has_object(name) and working.object(name).attached_to is None:
            # another object seen on the believed spot in these looks: the spot shows it, not
            # the one looked for, which is not there (a plate where the bowl was believed;
            # the glances never count such a spot against the bowl). A spot that showed
            # nothing may have been hidden: perception's glances decide about that one.
            spot = np.asarray(belief, dtype=float)
            occupied = any(
                o.name != name
                and o.plannable
                and o.last_seen is not None
                and o.last_seen >= started
                and float(np.linalg.norm(np.asarray(o.pose.position, dtype=float) - spot))
                <= float(ctx.input.get("occupied_radius") or 0.08)
                for o in working.objects()
            )
            if occupied:
                working.lose(name, robot.memory_time())
        return self.failed(ctx, "NotFound", f"{name} not seen where memory believes it is")

    @staticmethod
    def _look(ctx: StateContext, robot: RobotInterface, name: str, looks: int) -> bool:
        for _ in range(looks):
            belief = believed_position(robot, name)
            if belief is None:
                return False
            robot.look_at(belief)
            if name in robot.perceive(float(ctx.input["look_time"])):
                found = believed_position(robot, name)
                if found is not None:
                    ctx.set_output("position", found)
                    return True
        return False
