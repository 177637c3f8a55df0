"""Stir's own state: circle the held tool inside a container.

The tool's working end sits ahead of the grasp point; the hand is put so that this end is
over the container, lowered into it, moved around a few circles and lifted again. The
effect ``mixed`` is not observable: the skill reports Success when the motion ended with
the tool still held and the executor writes the effect into memory.
"""

from __future__ import annotations

import math

import numpy as np

from skills.geometry import approach_direction, hand_orientation
from skills.interface import RobotInterface
from skills.object_shape import tool_reach
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector

__all__ = ["STIR_BEHAVIOURS", "StirCircles", "ToolPoint"]


class ToolPoint(RobotAction):
    """Inputs: ``target`` (vector3), ``pitch`` [rad], ``hand`` and ``tool`` (optional),
    ``reach`` [m] (the tool end's distance ahead of the grasp point where the tool's model
    does not give it, :func:`~skills.object_shape.tool_reach`). Output ``position``: where
    the grasp point goes so that the tool end is over ``target``. Event ``Chosen``.

    Why the model's reach: tools reach different lengths past their grasp point (a whisk
    23 cm); with a fixed guess the tool's end comes down on the container's rim, and every
    stir pushes the container away, out of the other hand's reach.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        p = vector(ctx.input["target"], "ToolPoint.target")
        _, _, yaw = robot.base_pose()
        a = approach_direction(yaw, float(ctx.input["pitch"]))
        tool, hand = ctx.input.get("tool"), ctx.input.get("hand")
        reach = tool_reach(robot, str(tool), str(hand)) if tool and hand else None
        if reach is None:
            reach = float(ctx.input["reach"])
        ctx.set_output("position", (p - reach * a).tolist())
        return "Chosen"


class StirCircles(RobotAction):
    """Inputs: ``hand``, ``radius`` [m], ``turns``, ``points`` (per turn), ``pitch``, ``speed``,
    ``tolerance``. Circles around the hand's current position. Events: ``Stirred``, ``Dropped``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        centre = np.array(robot.hand_pose(hand)[0])
        _, _, yaw = robot.base_pose()
        quat = hand_orientation(approach_direction(yaw, float(ctx.input["pitch"])))
        r, n = float(ctx.input["radius"]), int(ctx.input["points"])
        for k in range(int(ctx.input["turns"]) * n + 1):
            a = 2 * math.pi * k / n
            p = centre + r * np.array([math.cos(a), math.sin(a), 0.0])
            robot.move_hand(
                hand,
                p.tolist(),
                quat,
                speed=float(ctx.input["speed"]),
                tolerance=float(ctx.input["tolerance"]),
            )
            if not robot.gripper(hand).holding:
                return self.failed(ctx, "Dropped", f"{hand} lost the tool while stirring")
        return "Stirred"


STIR_BEHAVIOURS = {"StirCircles": StirCircles, "ToolPoint": ToolPoint}
