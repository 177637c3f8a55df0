"""GraspObject's own states: choose the arm, carry pose, verify the grasp.

The chart (``skills/charts/robot/grasp_object.yaml``) is hierarchical, after the
dissertation's GraspObject (Figure 7.15): localize the object, select the arm, step the
base if the object is out of the arm's comfortable workspace, open the hand, move to the
pre-grasp pose, visually servo onto the perceived grasp point, close, lift, bring the
object to the carry pose and verify that it is still held. Outcomes: ``Success``,
``Failure``, ``ObjectNotFound``.
"""

from __future__ import annotations

import numpy as np

from skills.geometry import approach_direction, hand_orientation, heading_vectors
from skills.interface import RobotInterface
from skills.states.base import RobotAction, vector
from skills.statechart.interpreter import StateContext

__all__ = ["SelectArm", "CarryPose", "VerifyGrasp", "GRASP_BEHAVIOURS"]


class SelectArm(RobotAction):
    """Inputs: ``hand`` (a hand name, or ``auto``), ``target`` (vector3).

    With ``auto``, picks the free hand on the object's side of the base. Events:
    ``Selected`` (output ``hand``), ``NoHandFree``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        wanted = str(ctx.input["hand"])
        free = [h for h in robot.hands if not robot.gripper(h).holding]
        if wanted != "auto":
            if wanted not in robot.hands:
                raise ValueError(f"hand {wanted!r} is not one of the robot's hands {list(robot.hands)}")
            if wanted not in free:
                return "NoHandFree"
            ctx.set_output("hand", wanted)
            return "Selected"
        if not free:
            return "NoHandFree"
        p = vector(ctx.input["target"], "SelectArm.target")
        x, y, yaw = robot.base_pose()
        _, left = heading_vectors(yaw)
        side = float((p[:2] - np.array([x, y])) @ left[:2])
        preferred = robot.hands[0] if side >= 0 else robot.hands[1]
        ctx.set_output("hand", preferred if preferred in free else free[0])
        return "Selected"


class CarryPose(RobotAction):
    """Bring a hand to the carry pose in front of the base.

    Inputs: ``hand``, ``forward``, ``lateral``, ``height`` [m] (relative to the base),
    ``pitch`` [rad], ``speed`` [m/s], ``tolerance`` [m]. Events: ``Reached``, ``Missed``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        x, y, yaw = robot.base_pose()
        forward, left = heading_vectors(yaw)
        sign = 1.0 if hand == robot.hands[0] else -1.0
        pos = np.array([x, y, float(ctx.input["height"])]) + float(ctx.input["forward"]) * forward
        pos += sign * float(ctx.input["lateral"]) * left
        quat = hand_orientation(approach_direction(yaw, float(ctx.input["pitch"])))
        res = robot.move_hand(hand, pos.tolist(), quat, speed=float(ctx.input["speed"]),
                              tolerance=float(ctx.input["tolerance"]))
        return "Reached" if res.success else "Missed"


class VerifyGrasp(RobotAction):
    """Inputs: ``hand``, ``object``, ``settle`` [s].

    After a short wait, checks the gripper still holds something; on success the
    object is attached to the hand in working memory (it now moves with the hand).
    Events: ``Holding``, ``Lost``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, name = str(ctx.input["hand"]), str(ctx.input["object"])
        robot.wait(float(ctx.input["settle"]))
        if not robot.gripper(hand).holding:
            return "Lost"
        working = robot.memory.working
        if working.has_object(name):
            working.attach(name, hand, robot.memory_time())
        return "Holding"


GRASP_BEHAVIOURS = {"SelectArm": SelectArm, "CarryPose": CarryPose, "VerifyGrasp": VerifyGrasp}
