"""The base class of a robot state: one action in the run phase, its outcome as the event.

Why a run phase: a robot action takes seconds of robot time; the interpreter runs it in
its own worker thread and the state reports how it ended by emitting an event (the
parent's transitions decide what follows). All tunable numbers arrive as inputs, whose
defaults come from the robot's profile.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from typing import Any

import numpy as np

from knowledge.errors import TaskexecError, is_internal
from knowledge.geometry import FloatArray
from skills.errors import SkillError
from skills.interface import MotionOutcome, RobotInterface
from skills.statechart.behaviour import StateBehaviour, StateContext

__all__ = ["ROBOT_SERVICE", "RobotAction", "motion_reason", "robot_of", "vector"]

logger = logging.getLogger(__name__)

#: the service name under which charts reach the robot (``requires: [robot]``)
ROBOT_SERVICE = "robot"


def robot_of(ctx: StateContext) -> RobotInterface:
    """The robot a state acts through."""
    robot: RobotInterface = ctx.service(ROBOT_SERVICE)
    return robot


def vector(value: Any, what: str) -> FloatArray:
    """A 3-vector from a parameter value (a list, a tuple or a pose's position)."""
    if isinstance(value, Mapping) and "position" in value:
        value = value["position"]
    elif hasattr(value, "position"):
        value = value.position
    arr = np.asarray(list(value), dtype=float)
    if arr.shape != (3,):
        raise SkillError(f"{what}: expected three numbers [x, y, z], got {value!r}")
    return arr


def motion_reason(res: MotionOutcome, what: str) -> str:
    """Why a motion failed, in words: what was asked and what the backend said.

    A motion that failed without moving (``duration`` 0) found no way there (the
    backend's inverse kinematics or reach check refused it); one that moved ended off
    its target (blocked on the way, or held back by contact).
    """
    said = res.reason or "failed"
    if res.duration <= 0.0:
        return f"no motion found for {what}: {said}"
    return f"{what} ended {res.error:.3f} m off: {said}"


class RobotAction(StateBehaviour):
    """A leaf state that does one robot action; override :meth:`act`.

    ``act`` runs in the state's worker thread and returns the event to emit (an outcome
    name such as ``Reached``). An expected failure (a :class:`TaskexecError` that is no
    ``InternalError``: a motion the simulator refuses, an unknown entity, a bad input)
    becomes the state's ``failure`` event, its reason noted first. Any other exception
    is a bug: it is not noted as the robot's failure, and the skill runner's interpreter
    stops the chart on it (:func:`skills.runner.run_chart`). If the state was left
    meanwhile, the event is dropped by the interpreter.
    """

    def run(self, ctx: StateContext) -> None:
        robot = robot_of(ctx)
        try:
            event = self.act(ctx, robot)
        except TaskexecError as exc:
            if not is_internal(exc):  # the state's failure event: say why first
                ctx.note(f"{ctx.name}: {type(exc).__name__}: {exc}")
            raise
        logger.debug("%s -> %s at t=%.2f", ctx.path, event, robot.now())
        ctx.emit(event)

    @staticmethod
    def failed(ctx: StateContext, event: str, why: str) -> str:
        """Note why the state ends with ``event`` (a failure outcome) and return the event.

        The note (``"<state>: <why>"``) reaches the skill's report and the monitor
        (:func:`skills.runner.failure_reason`).
        """
        ctx.note(f"{ctx.name}: {why}")
        return event

    def act(self, ctx: StateContext, robot: RobotInterface) -> str:
        """Do the action; return the outcome event."""
        raise NotImplementedError(f"{type(self).__name__} must override act()")
