"""Planner results and the planner interface."""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from domains.generate import GeneratedProblem

__all__ = ["PlanStatus", "Planner", "PlannerResult", "Step"]

#: one plan step: UP action name of the *lifted* problem, then PDDL constant names
Step = tuple[str, tuple[str, ...]]


class PlanStatus(enum.Enum):
    """Outcome of a planner call (an expected outcome, not an exception)."""

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"
    TIMEOUT = "timeout"
    ERROR = "error"


@dataclass(frozen=True)
class PlannerResult:
    """What a planner call returned.

    Attributes:
        status: solved, unsolvable, timeout or error.
        steps: the plan (lifted action name, constant names) when solved.
        planner: which engine answered.
        time: wall time of the call [s], process start included.
        message: the engine's error text, if any.
    """

    status: PlanStatus
    steps: tuple[Step, ...] | None
    planner: str
    time: float
    message: str = ""
    details: Mapping[str, float] = field(default_factory=dict)


class Planner(Protocol):
    """Solves a generated problem within ``timeout`` seconds."""

    name: str

    def solve(self, generated: GeneratedProblem, timeout: float) -> PlannerResult: ...
