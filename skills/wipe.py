"""Wipe's own states: strokes of the held sponge over a surface, and judging them by sight.

The sponge is pressed lightly onto the surface (the hand is lowered until contact) and
moved back and forth sideways. Then the head camera looks at the band the strokes can
sweep (:meth:`skills.interface.RobotInterface.perceive_stains`): Success means the sponge
is still held and the band reads clean over most of one stroke's strip.
The executor writes the effect into memory.
"""

from __future__ import annotations

import numpy as np

from skills.geometry import heading_vectors
from skills.interface import RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction, vector

__all__ = ["WIPE_BEHAVIOURS", "VerifyWipe", "WipeStrokes", "band_half", "clean_area", "tool_halves"]


def tool_halves(robot: RobotInterface, tool: str) -> tuple[float, float]:
    """The tool's long and narrow half-widths [m], from its class's model shape."""
    shape = robot.memory.prior.object_models.get(robot.memory.working.object(tool).class_name).shape
    if shape.kind == "box":
        a, b = float(shape.size[0]), float(shape.size[1])
        return max(a, b), min(a, b)
    return float(shape.size[0]), float(shape.size[0])


def band_half(robot: RobotInterface, tool: str, length: float, slack: float) -> tuple[float, float]:
    """Half extents (along the strokes, across them) of the band the strokes of ``tool`` can
    sweep: a stroke's length plus the tool's long half-width along, its narrow half-width
    across, each with ``slack`` for where the tool sits in the hand (a pinched sponge
    slides a few centimetres from the grasp point)."""
    long, narrow = tool_halves(robot, tool)
    return length / 2 + long + slack, narrow + slack


def clean_area(share: float, half: tuple[float, float], floor: float, contrast: float) -> float:
    """[m^2] the clean area of a band whose seen points read ``share`` stained: the camera
    reads ``floor`` of clean points stained and ``floor + contrast`` of stained ones."""
    stained = min(max(share - floor, 0.0) / contrast, 1.0)
    return (1.0 - stained) * 4.0 * half[0] * half[1]


class VerifyWipe(RobotAction):
    """Inputs: ``hand``, ``tool``, ``location``, ``position`` (vector3: where the tool stood
    to wipe), ``length`` [m] (of a stroke), ``slack`` [m] (:func:`band_half`), ``min_view``
    (the share of the band the look must see), ``floor`` and ``contrast`` (the camera's:
    the share of clean points it reads stained, and how many more of stained ones),
    ``min_clean`` (of one stroke's strip, a stroke long and the tool's narrow width wide,
    the share that must read clean). Events: ``Wiped``, ``NotWiped``; output ``clean`` [m^2].

    One look after the strokes, with the hand held out of the way: the band the strokes
    can sweep must read clean over at least ``min_clean`` of one stroke's strip. A band that
    was clean before passes too: the wipe's effect is a clean surface, not dirt removed,
    and no look before is needed (each extra motion of the held sponge lets it slide in the
    hand). Why by sight: the grip says the sponge is held, not that it touched the surface.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        hand, tool, location = str(inp["hand"]), str(inp["tool"]), str(inp["location"])
        if not robot.gripper(hand).holding:
            return self.failed(ctx, "NotWiped", f"{hand} no longer holds {tool} after the strokes")
        centre = vector(inp["position"], "VerifyWipe.position")
        length = float(inp["length"])
        half = band_half(robot, tool, length, float(inp["slack"]))
        yaw = robot.base_pose()[2] + np.pi / 2  # the strokes run along the base's left axis
        look = robot.perceive_stains(location, centre[:2].tolist(), half, float(yaw))
        min_view = float(inp["min_view"])
        if look.view < min_view:
            return self.failed(
                ctx,
                "NotWiped",
                f"the strokes' band on {location} was not seen well enough to judge the wipe "
                f"({look.view:.0%} of it; {min_view:.0%} needed)",
            )
        clean = clean_area(look.stained, half, float(inp["floor"]), float(inp["contrast"]))
        ctx.set_output("clean", clean)
        needed = float(inp["min_clean"]) * length * 2.0 * tool_halves(robot, tool)[1]
        if clean < needed:
            return self.failed(
                ctx,
                "NotWiped",
                f"{clean * 1e4:.0f} cm^2 of the strokes' band on {location} reads clean "
                f"({needed * 1e4:.0f} needed; {look.stained:.0%} of it stained)",
            )
        return "Wiped"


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


WIPE_BEHAVIOURS = {"WipeStrokes": WipeStrokes, "VerifyWipe": VerifyWipe}
