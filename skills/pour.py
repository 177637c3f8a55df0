"""Pour's own states: where to hold the container, how to tilt it, and whether it poured.

The held container is brought over the target's opening, offset to the side its opening
turns to, then the wrist rolls it over (the contents fall out as particles, by physics),
holds, and rolls back. Success is judged by looking into the target: at least
``min_share`` of the particles the source held before must now lie in the target.
"""

from __future__ import annotations

from skills.geometry import heading_vectors
from skills.grasp import grasp_offset, object_height
from skills.interface import RobotInterface
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction, vector

__all__ = ["POUR_BEHAVIOURS", "MeasureContents", "PourPoint", "VerifyPour"]


class PourPoint(RobotAction):
    """Inputs: ``hand``, ``target`` (vector3: the target container's centre), ``height``
    [m] above it, ``offset`` [m] sideways (toward the hand's inner side), ``angle`` [rad]
    of the roll, ``roll_joint`` (suffix of the wrist roll joint); optional ``source`` and
    ``container`` (the held and the target object) with ``clear`` [m]: the source's bottom
    is held at least that far over the target's top (a 26 cm oil bottle held at its middle
    at ``height`` stood in the bowl and pushed it off the sideboard).

    Event: ``Chosen``; outputs ``position``, ``lift`` (how far the hand rises before it
    moves over), ``tilt`` and ``untilt`` (joint offsets)."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        hand = str(ctx.input["hand"])
        p = vector(ctx.input["target"], "PourPoint.target")
        _x, _y, yaw = robot.base_pose()
        _, left = heading_vectors(yaw)
        sign = 1.0 if hand == robot.hands[0] else -1.0
        pos = p + sign * float(ctx.input["offset"]) * left
        pos[2] += float(ctx.input["height"])
        source, container = ctx.input.get("source"), ctx.input.get("container")
        if source is not None and container is not None:
            top = float(p[2]) + object_height(robot, str(container), 0.0) / 2
            grip = object_height(robot, str(source), 0.0) / 2 + grasp_offset(robot, str(source), hand)[2]
            pos[2] = max(float(pos[2]), top + float(ctx.input["clear"]) + grip)
        angle = -sign * float(ctx.input["angle"])  # roll the opening inward, over the target
        joint = str(ctx.input["roll_joint"])
        ctx.set_output("position", pos.tolist())
        ctx.set_output("lift", max(0.0, float(pos[2]) - float(robot.hand_pose(hand)[0][2])))
        ctx.set_output("tilt", {joint: angle})
        ctx.set_output("untilt", {joint: -angle})
        return "Chosen"


class MeasureContents(RobotAction):
    """Inputs: ``container``, ``source``. Look into ``container``; output ``count``: how
    many of ``source``'s particles it holds. Event: ``Measured``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        contents = robot.perceive_contents(str(ctx.input["container"]))
        ctx.set_output("count", int(contents.get(str(ctx.input["source"]), 0)))
        return "Measured"


class VerifyPour(RobotAction):
    """Inputs: ``source``, ``target``, ``ingredient`` (optional), ``before`` (particles the
    source held), ``min_share``. Events: ``Poured`` (and ``contains(target, ingredient)`` is
    told to memory), ``NotPoured``; output ``share``."""

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        source, target = str(ctx.input["source"]), str(ctx.input["target"])
        before = int(ctx.input["before"])
        inside = int(robot.perceive_contents(target).get(source, 0))
        share = inside / before if before > 0 else 0.0
        ctx.set_output("share", share)
        if before <= 0:
            return self.failed(ctx, "NotPoured", f"{source} held nothing to pour")
        if share < float(ctx.input["min_share"]):
            return self.failed(
                ctx, "NotPoured", f"{inside} of the {before} particles {source} held reached {target}"
            )
        ingredient = ctx.input.get("ingredient")
        if ingredient:
            robot.memory.working.tell(
                "contains", (target, str(ingredient)), True, source="perception", time=robot.memory_time()
            )
        return "Poured"


POUR_BEHAVIOURS = {"PourPoint": PourPoint, "MeasureContents": MeasureContents, "VerifyPour": VerifyPour}
