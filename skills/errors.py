"""Errors of the robot skills and the operator executor (the statechart engine has its own)."""

from __future__ import annotations

from collections.abc import Iterable

from knowledge.errors import InternalError, TaskexecError, close_matches

__all__ = [
    "DegenerateFrame",
    "InvalidSkillInput",
    "NoPlacementRegion",
    "NoPourHeight",
    "OperatorArgumentError",
    "OperatorChartError",
    "SkillCrashed",
    "SkillError",
    "UnknownOperator",
    "UnknownSkill",
]


class SkillError(TaskexecError):
    """A skill was asked for something it cannot do (bad parameters, unknown entities)."""


class UnknownSkill(SkillError):
    """A chart name that no skill file defines."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        known = sorted(known)
        near = close_matches(name, known)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        super().__init__(f"unknown skill chart {name!r}{hint} (skills: {', '.join(known)})")


class UnknownOperator(SkillError):
    """An operator name the operator library does not hold."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        known = sorted(known)
        near = close_matches(name, known)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        super().__init__(f"unknown operator {name!r}{hint} (operators: {', '.join(known)})")


class OperatorArgumentError(SkillError):
    """The arguments given for an operator do not fit its parameters."""


class OperatorChartError(SkillError):
    """An operator whose ``inputs`` mapping does not fit the statechart that executes it."""


class InvalidSkillInput(SkillError):
    """A skill state's input (from the chart, its parameters or the robot's profile) that is
    none of the valid choices or out of range: a gripper shape, a wait condition, a joint
    name, a hand, a weighing time. The message names the input and what would be valid."""


class NoPlacementRegion(SkillError):
    """A location to put an object on that has no placement region (a landmark, a door)."""

    def __init__(self, location: str, node_type: str, regions: Iterable[str]) -> None:
        self.location = location
        super().__init__(
            f"location {location!r} has no placement region; it is a {node_type}; "
            f"places with one: {', '.join(sorted(regions)) or 'none'}"
        )


class NoPourHeight(SkillError):
    """No grip height within the search lets a source pour into a target without touching
    its rim: the source is too long or too wide for that target at that roll angle."""


class DegenerateFrame(SkillError):
    """A grasp frame asked for with an approach direction parallel to its up vector (a pitch
    of 90 degrees, or a ``hand_z`` along the approach): no unique frame exists."""


class SkillCrashed(SkillError, InternalError):
    """A state of a skill chart raised a bug (an exception that is no TaskexecError, or an
    InternalError): the chart was stopped at once and the robot halted, rather than the
    state's failure event starting the chart's and the monitor's recovery. The message
    names the chart, the state, the phase and the exception; ``__cause__`` is the
    exception, with its stack."""

    def __init__(self, chart: str, error: str) -> None:
        self.chart = chart
        super().__init__(f"skill chart {chart!r} stopped on a bug: {error}")
