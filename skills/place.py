"""PlaceObject's own states: choose a free spot on the location, verify the placement.

The chart (``skills/charts/robot/place_object.yaml``): choose a free spot in the
location's region (away from what memory knows lies there), step the base, move the held
object above the spot, lower it slowly until it touches, let go, withdraw and tuck, then
look: the object must be seen inside the region and the hand must be empty.
"""

from __future__ import annotations

import math

import numpy as np

from knowledge.geometry import Pose
from skills.geometry import heading_vectors
from skills.interface import RobotInterface
from skills.states.base import RobotAction, vector
from skills.states.perception import believed_position
from skills.statechart.interpreter import StateContext

__all__ = ["ChoosePlacement", "VerifyPlacement", "object_height", "PLACE_BEHAVIOURS"]


def object_height(robot: RobotInterface, name: str, fallback: float) -> float:
    """Full height [m] of an object from its class's model in prior knowledge."""
    working, models = robot.memory.working, robot.memory.prior.object_models
    if working.has_object(name):
        cls = working.object(name).class_name
        if models.has(cls):
            return float(models.get(cls).size[2])
    return fallback


class ChoosePlacement(RobotAction):
    """Inputs: ``object``, ``location``, ``hand``, ``clearance`` [m] (free radius around the
    spot), ``margin`` [m] (kept from the region's edges), ``grid`` [m] (candidate
    spacing), ``forward``, ``lateral`` [m] (the hand's preferred work point relative to
    the base), ``default_height`` [m] (for objects without a model).

    Candidates on a grid over the region are ranked by distance to the hand's work point;
    the first with ``clearance`` to every other object memory knows is chosen. Events:
    ``Chosen`` (output ``position``: the object's centre when standing there), ``NoSpace``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        inp = ctx.input
        name, location, hand = str(inp["object"]), str(inp["location"]), str(inp["hand"])
        node = robot.memory.prior.navigation.node(location)
        if node.region is None:
            raise ValueError(f"location {location!r} has no placement region; it is a {node.node_type}")
        surface = float(robot.memory.scenario.support_height(location))
        height = object_height(robot, name, float(inp["default_height"]))
        cx, cy, _ = node.region.center
        hx, hy, _ = node.region.half_extents
        margin, grid = float(inp["margin"]), float(inp["grid"])
        xs = np.arange(cx - hx + margin, cx + hx - margin + 1e-9, grid) if hx > margin else np.array([cx])
        ys = np.arange(cy - hy + margin, cy + hy - margin + 1e-9, grid) if hy > margin else np.array([cy])
        x, y, yaw = robot.base_pose()
        forward, left = heading_vectors(yaw)
        sign = 1.0 if hand == robot.hands[0] else -1.0
        work = np.array([x, y]) + float(inp["forward"]) * forward[:2] + sign * float(inp["lateral"]) * left[:2]
        others = [
            np.asarray(o.pose.position, dtype=float)[:2]
            for o in robot.memory.working.objects()
            if o.name != name and o.attached_to is None
        ]
        candidates = sorted(((float(np.hypot(px - work[0], py - work[1])), px, py) for px in xs for py in ys))
        for _, px, py in candidates:
            if all(math.hypot(px - o[0], py - o[1]) >= float(inp["clearance"]) for o in others):
                ctx.set_output("position", [float(px), float(py), surface + height / 2])
                return "Chosen"
        return "NoSpace"


class VerifyPlacement(RobotAction):
    """Inputs: ``hand``, ``object``, ``location``, ``position`` (vector3, where it was put),
    ``look_time`` [s], ``tolerance`` [m] (how far outside the region still counts).

    Records the release in working memory, then looks: ``Placed`` when the hand is empty
    and the camera sees the object inside the location's region, else ``NotPlaced``.
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand, name, location = str(ctx.input["hand"]), str(ctx.input["object"]), str(ctx.input["location"])
        target = vector(ctx.input["position"], "VerifyPlacement.position")
        working = robot.memory.working
        if working.has_object(name) and working.object(name).attached_to is not None:
            working.detach(name, Pose.make(target.tolist()), robot.memory_time())
        if robot.gripper(hand).holding:
            return "NotPlaced"
        robot.look_at(target.tolist())
        if name not in robot.perceive(float(ctx.input["look_time"])):
            return "NotPlaced"
        seen = believed_position(robot, name)
        region = robot.memory.prior.navigation.node(location).region
        if seen is None or region is None:
            return "NotPlaced"
        tol = float(ctx.input["tolerance"])
        inside = all(abs(seen[i] - region.center[i]) <= region.half_extents[i] + tol for i in range(2))
        return "Placed" if inside else "NotPlaced"


PLACE_BEHAVIOURS = {"ChoosePlacement": ChoosePlacement, "VerifyPlacement": VerifyPlacement}
