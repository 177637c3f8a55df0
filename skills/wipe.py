"""Wipe's own state: strokes of the held sponge over a surface.

The sponge is pressed lightly onto the surface (the hand is lowered until contact) and
moved back and forth sideways. ``cleaned`` is not observable: Success means the strokes
were done with the sponge still held; the executor writes the effect into memory.
"""

from __future__ import annotations

import numpy as np

from skills.geometry import heading_vectors
from skills.interface import RobotInterface
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction

__all__ = ["WIPE_BEHAVIOURS", "WipeStrokes"]


class WipeStrokes(RobotAction):
    """Inputs: ``hand``, ``length`` [m] (of a stroke), ``strokes``, ``speed`` [m/s],
    ``tolerance`` [m]. Strokes go sideways (along the base's left axis) around the hand's
    current position, keeping its orientation. Events: ``Wiped``, ``Dropped``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        pos, quat = robot.hand_pose(hand)
        start = np.array(pos)
        _, _, yaw = robot.base_pose()
        _, left = heading_vectors(yaw)
        half = float(ctx.input["length"]) / 2
        for k in range(int(ctx.input["strokes"])):
            side = half if k % 2 == 0 else -half
            robot.move_hand(
                hand,
                (start + side * left).tolist(),
                quat,
                speed=float(ctx.input["speed"]),
                tolerance=float(ctx.input["tolerance"]),
            )
            if not robot.gripper(hand).holding:
                return self.failed(ctx, "Dropped", f"{hand} lost the tool while wiping")
        robot.move_hand(
            hand,
            start.tolist(),
            quat,
            speed=float(ctx.input["speed"]),
            tolerance=float(ctx.input["tolerance"]),
        )
        return "Wiped"


WIPE_BEHAVIOURS = {"WipeStrokes": WipeStrokes}
