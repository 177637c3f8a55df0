"""VisualServo: re-localize the object with the camera, then move the hand onto it.

The approach starts from a pose computed from an earlier estimate; just before the hand
closes in, the head looks again and the grasp point is corrected by what the camera sees
now. A correction larger than ``max_correction`` means the object moved (knocked away):
the state reports ``Lost`` instead of chasing it.
"""

from __future__ import annotations

import numpy as np

from skills.geometry import approach_direction, hand_orientation
from skills.interface import RobotInterface
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction, vector
from skills.states.perception import believed_position

__all__ = ["VisualServo"]


class VisualServo(RobotAction):
    """Inputs: ``hand``, ``object``, ``target`` (vector3: the grasp point the approach used),
    ``offset`` (vector3: from the object's centre to the grasp point),
    ``above`` [m] (grasp point above the object's centre), ``pitch`` [rad],
    ``max_correction`` [m], ``look_time`` [s], ``steps`` (correction cycles), ``speed``
    [m/s], ``tolerance`` [m].

    Events: ``Reached``, ``Lost`` (the object is no longer where it was), ``Missed`` (the
    hand did not arrive). Output ``position``: the object position used.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        hand, name = str(inp["hand"]), str(inp["object"])
        offset = vector(inp["offset"], "VisualServo.offset")
        target = vector(inp["target"], "VisualServo.target") - offset  # the object's centre
        steps = max(int(inp["steps"]), 1)
        res = None
        for i in range(steps):
            robot.look_at(target.tolist())
            if name in robot.perceive(float(inp["look_time"])):
                seen = believed_position(robot, name)
                if seen is not None:
                    now = np.asarray(seen)
                    if float(np.linalg.norm(now[:2] - target[:2])) > float(inp["max_correction"]):
                        ctx.set_output("position", (now + offset).tolist())
                        return "Lost"
                    target = now
            _, _, yaw = robot.base_pose()
            approach = approach_direction(yaw, float(inp["pitch"]))
            # Close in over the steps: the last step ends on the grasp point.
            back = (steps - 1 - i) * float(inp["tolerance"])
            goal = target + offset + np.array([0.0, 0.0, float(inp["above"])]) - back * approach
            res = robot.move_hand(
                hand,
                goal.tolist(),
                hand_orientation(approach),
                speed=float(inp["speed"]),
                tolerance=float(inp["tolerance"]),
            )
        ctx.set_output("position", (target + offset).tolist())
        return "Reached" if res is not None and res.success else "Missed"
