"""LocalizeObject: look where memory believes an object is and confirm it with the camera."""

from __future__ import annotations

import numpy as np

from skills.interface import RobotInterface
from skills.statechart.interpreter import StateContext
from skills.states.base import RobotAction

__all__ = ["LocalizeObject", "believed_position"]


def believed_position(robot: RobotInterface, name: str) -> list[float] | None:
    """Where working memory believes ``name`` is, or None when it knows no such object."""
    working = robot.memory.working
    if not working.has_object(name):
        return None
    return [float(v) for v in np.asarray(working.object(name).pose.position, dtype=float)]


class LocalizeObject(RobotAction):
    """Inputs: ``object``, ``looks`` (how many looks before giving up), ``look_time`` [s].

    Turns the head to the believed position and perceives. Events: ``Found`` (output
    ``position``: the fused position after the look) or ``NotFound`` (memory knows no
    such object, or the camera did not see it where memory said).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        name = str(ctx.input["object"])
        for _ in range(int(ctx.input["looks"])):
            belief = believed_position(robot, name)
            if belief is None:
                return self.failed(ctx, "NotFound", f"memory knows no {name!r} to look for")
            robot.look_at(belief)
            if name in robot.perceive(float(ctx.input["look_time"])):
                found = believed_position(robot, name)
                if found is not None:
                    ctx.set_output("position", found)
                    return "Found"
        return self.failed(ctx, "NotFound", f"{name} not seen where memory believes it is")
