"""HandOver's own states: where to offer the object, and whether the person took it.

The robot holds the object out between itself and the person (a point ahead of the
person's body, from the person's pose in working memory), waits for the person's hand to
come under it, lets go, withdraws and looks: the object must no longer be in the gripper
and must be seen near the offer point (not dropped onto the table or the floor).
"""

from __future__ import annotations

import math

import numpy as np

from knowledge.errors import NoSurface, UnknownEntity
from skills.interface import RobotInterface
from skills.object_shape import lowest_point, object_height, points_down
from skills.place import look_again
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector

__all__ = ["HANDOVER_BEHAVIOURS", "HandoverPoint", "VerifyHandover", "surface_below"]


def surface_below(robot: RobotInterface, x: float, y: float, z: float) -> float | None:
    """[m] the top of the highest surface under (``x``, ``y``) no higher than ``z``: the
    scenario's support height of each place whose region covers the point; None where
    there is none (the floor)."""
    best: float | None = None
    scenario = robot.memory.scenario
    for node in robot.memory.prior.navigation.nodes():
        region = node.region
        if region is None or not region.contains((x, y)):
            continue
        try:
            top = float(scenario.support_height(node.name))
        except NoSurface:  # a region that is no surface of the scenario's (a landmark's)
            continue
        if top <= z and (best is None or top > best):
            best = top
    return best


class HandoverPoint(RobotAction):
    """Inputs: ``receiver`` (a hand of an agent in memory), ``reach`` [m] ahead of the
    person, ``side`` [m] to the person's right, ``height`` [m] (of the hand, at least),
    ``hand`` (optional: the robot hand that offers), ``object`` (optional: what it holds)
    and ``clearance`` [m] (optional: how far the object's bottom stays above the surface
    under the offer point; the hand is raised above ``height`` for it).

    Events: ``Chosen`` (output ``position``; ``from_above``: the offering hand points down,
    holding the object from above, and keeps that orientation on the way: an object
    picked up lying and turned to the side-grasp pose would swing round in the fingers and
    fall before the person's palm is under it), ``NoReceiver`` (no agent has that hand)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        working = robot.memory.working
        try:
            owner = working.hand_owner(str(ctx.input["receiver"]))
        except UnknownEntity:  # no agent has that hand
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
        height = float(ctx.input["height"])
        hand = ctx.input.get("hand")
        here = robot.hand_pose(str(hand)) if hand is not None else None
        name = ctx.input.get("object")
        low = lowest_point(robot, str(name)) if here is not None and name is not None else None
        if here is not None and low is not None:
            # Held out high enough that the object's bottom clears the table by ``clearance``,
            # room for the person's palm to come under it: an object held by its top hangs
            # far below the hand, and offered at the hand's usual height it would stand on
            # the table beside the person's hand instead of in it.
            drop = float(here[0][2]) - low
            surface = surface_below(robot, px, py, height - drop)
            if surface is not None:
                height = max(height, surface + drop + float(ctx.input.get("clearance") or 0.0))
        ctx.set_output("position", [px, py, height])
        ctx.set_output("from_above", here is not None and points_down(here[1]))
        return "Chosen"


class VerifyHandover(RobotAction):
    """Inputs: ``hand``, ``object``, ``receiver``, ``position`` (the offer point),
    ``look_time`` [s], ``radius`` [m], ``min_height`` [m] (below it, the object fell),
    ``lost_sigma`` [m] (see :func:`skills.place.look_again`), ``stand_margin`` [m]
    (optional: an object seen no more than this above its standing height on the surface
    under it stands there, not in the person's hand).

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
        # Near the offer point is not in the person's hand: standing on the table under it
        # is near it too, at the height the table gives it.
        surface = surface_below(robot, float(p[0]), float(p[1]), float(p[2]))
        standing = None if surface is None else surface + object_height(robot, name, 0.0) / 2.0
        if standing is not None and p[2] <= standing + float(ctx.input.get("stand_margin") or 0.0):
            return self.failed(
                ctx,
                "NotTaken",
                f"{name} seen standing on the surface under the offer point ({p[2]:.3f} m high), "
                "not in the person's hand",
            )
        robot.memory.working.attach(name, str(ctx.input["receiver"]), robot.memory_time())
        return "Taken"


HANDOVER_BEHAVIOURS = {"HandoverPoint": HandoverPoint, "VerifyHandover": VerifyHandover}
