"""HandOver's own states: where to offer the object, and whether the person took it.

The robot holds the object out between itself and the person (a point ahead of the
person's body, from the person's pose in working memory), waits for the person's hand to
come under it, lets go, withdraws and looks: the object must no longer be in the gripper
and must be seen near the offer point (not dropped onto the table or the floor).
"""

from __future__ import annotations

import math

import numpy as np

from skills.interface import RobotInterface
from skills.states.base import RobotAction, vector
from skills.states.perception import believed_position
from skills.statechart.interpreter import StateContext

__all__ = ["HandoverPoint", "VerifyHandover", "HANDOVER_BEHAVIOURS"]


class HandoverPoint(RobotAction):
    """Inputs: ``receiver`` (a hand of an agent in memory), ``reach`` [m] ahead of the
    person, ``side`` [m] to the person's right, ``height`` [m].

    Events: ``Chosen`` (output ``position``), ``NoReceiver`` (no agent has that hand)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        working = robot.memory.working
        try:
            owner = working.hand_owner(str(ctx.input["receiver"]))
        except Exception:
            return "NoReceiver"
        pose = working.agent(owner).pose
        x, y = float(pose.position[0]), float(pose.position[1])
        w, qx, qy, qz = (float(v) for v in pose.orientation)
        yaw = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        reach, side = float(ctx.input["reach"]), float(ctx.input["side"])
        px = x + reach * math.cos(yaw) + side * math.sin(yaw)
        py = y + reach * math.sin(yaw) - side * math.cos(yaw)
        ctx.set_output("position", [px, py, float(ctx.input["height"])])
        return "Chosen"


class VerifyHandover(RobotAction):
    """Inputs: ``hand``, ``object``, ``receiver``, ``position`` (the offer point),
    ``look_time`` [s], ``radius`` [m], ``min_height`` [m] (below it, the object fell).

    Events: ``Taken`` (the object is attached to the receiver in memory), ``NotTaken``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, name = str(ctx.input["hand"]), str(ctx.input["object"])
        if robot.gripper(hand).holding:
            return "NotTaken"
        offer = vector(ctx.input["position"], "VerifyHandover.position")
        working = robot.memory.working
        if working.has_object(name) and working.object(name).attached_to is not None:
            working.detach(name, None, robot.memory_time())
        robot.look_at(offer.tolist())
        if name not in robot.perceive(float(ctx.input["look_time"])):
            return "NotTaken"
        seen = believed_position(robot, name)
        if seen is None:
            return "NotTaken"
        p = np.asarray(seen)
        near = float(np.linalg.norm(p[:2] - offer[:2])) <= float(ctx.input["radius"])
        if not near or p[2] < float(ctx.input["min_height"]):
            return "NotTaken"
        working.attach(name, str(ctx.input["receiver"]), robot.memory_time())
        return "Taken"


HANDOVER_BEHAVIOURS = {"HandoverPoint": HandoverPoint, "VerifyHandover": VerifyHandover}
