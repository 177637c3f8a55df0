"""WaitFor: let time pass until a named condition on the robot holds, or a timeout.

Conditions are named (a small registry, ``WAIT_CONDITIONS``) rather than written as code
in charts, so a chart file never carries anything executable.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from skills.errors import InvalidSkillInput
from skills.interface import RobotInterface
from skills.statechart.behaviour import StateContext
from skills.states.base import RobotAction

__all__ = ["WAIT_CONDITIONS", "WaitFor", "register_wait_condition"]

WaitCondition = Callable[[RobotInterface, Mapping[str, Any]], bool]


def _always(robot: RobotInterface, inputs: Mapping[str, Any]) -> bool:
    return False


def _gripper_empty(robot: RobotInterface, inputs: Mapping[str, Any]) -> bool:
    return not robot.gripper(str(inputs["hand"])).holding


def _gripper_holding(robot: RobotInterface, inputs: Mapping[str, Any]) -> bool:
    return robot.gripper(str(inputs["hand"])).holding


#: condition name -> predicate(robot, the state's inputs)
WAIT_CONDITIONS: dict[str, WaitCondition] = {
    "elapsed": _always,
    "gripper_empty": _gripper_empty,
    "gripper_holding": _gripper_holding,
}


def register_wait_condition(name: str, predicate: WaitCondition) -> None:
    """Add a condition charts may name in ``WaitFor.condition``."""
    WAIT_CONDITIONS[name] = predicate


class WaitFor(RobotAction):
    """Inputs: ``condition`` (a name in ``WAIT_CONDITIONS``; ``elapsed`` waits the whole
    ``timeout``), ``timeout`` [s], ``period`` [s], ``hand`` (for gripper conditions).

    Events: ``Holds`` when the condition became true, ``Timeout`` otherwise (``elapsed``
    always ends with ``Timeout``... reported as ``Elapsed``).
    """

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        name = str(ctx.input["condition"])
        if name not in WAIT_CONDITIONS:
            raise InvalidSkillInput(
                f"wait condition {name!r} is unknown; known: {', '.join(sorted(WAIT_CONDITIONS))}"
            )
        check = WAIT_CONDITIONS[name]
        timeout, period = float(ctx.input["timeout"]), float(ctx.input["period"])
        end = robot.now() + timeout
        while robot.now() < end - 1e-9:
            if ctx.cancelled.is_set():
                return "Cancelled"
            if check(robot, ctx.input):
                return "Holds"
            robot.wait(min(period, end - robot.now()))
        if name == "elapsed":
            return "Elapsed"
        if check(robot, ctx.input):
            return "Holds"
        hand = ctx.input.get("hand")
        about = f" for {hand}" if hand else ""
        return self.failed(ctx, "Timeout", f"{name}{about} did not hold within {timeout:.1f} s")
