"""Errors of the robot skills and the operator executor (the statechart engine has its own)."""

from __future__ import annotations

from collections.abc import Iterable

from knowledge.errors import TaskexecError, close_matches

__all__ = ["OperatorArgumentError", "OperatorChartError", "SkillError", "UnknownOperator", "UnknownSkill"]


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
