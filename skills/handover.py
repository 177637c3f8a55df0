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
from skills.object_shape import points_down
from skills.place import look_again
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction, vector

__all__ = ["HANDOVER_BEHAVIOURS", "HandoverPoint", "VerifyHandover"]


class HandoverPoint(RobotAction):
    """Inputs: ``receiver`` (a hand of an agent in memory), ``reach`` [m] ahead of the
    person, ``side`` [m] to the person's right, ``height`` [m], ``hand`` (optional: the
    robot hand that offers).

    Events: ``Chosen`` (output ``position``; ``from_above``: the offering hand points down,
    holding the object from above, and keeps that orientation on the way: turned to the
    side-grasp pose, a carton picked up lying swung round in the fingers and fell out of
    them before the person's palm was under it), ``NoReceiver`` (no agent has that hand)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        working = robot.memory.working
        try:
            owner = working.hand_owner(str(ctx.input["receiver"]))
        except Exception:
            return self.failed(
                ctx, "NoReceiver", f"no agent in memory has the hand {ctx.input['receiver']!r}"
            )
        pose = working.agent(owner).pose
        x, y = float(pose.position[0]), float(pose.position[1])
        w, qx, qy, qz = (float(v) for v in pose.orientation)
        yaw = math.atan2(2 * (w * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        reach, side = float(ctx.input["reach"]), float(ctx.input["side"])
        px = x + reach * math.cos(yaw) + side * math.sin(yaw)
        py = y + reach * math.sin(yaw) - side * math.cos(yaw)
        ctx.set_output("position", [px, py, float(ctx.input["height"])])
        hand = ctx.input.get("hand")
        ctx.set_output("from_above", hand is not None and points_down(robot.hand_pose(str(hand))[1]))
        return "Chosen"


class VerifyHandover(RobotAction):
    """Inputs: ``hand``, ``object``, ``receiver``, ``position`` (the offer point),
    ``look_time`` [s], ``radius`` [m], ``min_height`` [m] (below it, the object fell),
    ``lost_sigma`` [m] (see :func:`skills.place.look_again`).

    Events: ``Taken`` (the object is attached to the receiver in memory), ``NotTaken``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, name = str(ctx.input["hand"]), str(ctx.input["object"])
        if robot.gripper(hand).holding:
            return self.failed(ctx, "NotTaken", f"{hand} still holds {name}")
        offer = vector(ctx.input["position"], "VerifyHandover.position")
        seen = look_again(
            robot, name, offer.tolist(), float(ctx.input["look_time"]), float(ctx.input["lost_sigma"])
        )
        if seen is None:
            return self.failed(ctx, "NotTaken", f"{name} not seen after the release")
        p = np.asarray(seen)
        near = float(np.linalg.norm(p[:2] - offer[:2])) <= float(ctx.input["radius"])
        if not near or p[2] < float(ctx.input["min_height"]):
            return self.failed(ctx, "NotTaken", f"{name} seen away from the offer point or fallen")
        robot.memory.working.attach(name, str(ctx.input["receiver"]), robot.memory_time())
        return "Taken"


HANDOVER_BEHAVIOURS = {"HandoverPoint": HandoverPoint, "VerifyHandover": VerifyHandover}
