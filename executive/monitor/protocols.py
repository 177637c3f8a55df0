"""The seams of the monitor: planner, step executor, symbolic state, replacement.

The monitor's logic (when to check, when to replan, when to give up) only talks to these
Protocols, so it is tested with small fakes, and the real parts (``domains.plan_goal``,
the OAC executor on the MuJoCo robot, the predicate providers over working memory, the
symbol replacement manager) are plugged in by :mod:`executive.monitor.adapters`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

from domains.goal.ast import Formula
from domains.planning import PlanStep
from executive.monitor.outcomes import Execution

__all__ = ["PlanAnswer", "Planner", "Replacer", "Resolution", "StepExecutor", "SymbolicState"]


@dataclass(frozen=True)
class PlanAnswer:
    """A planner's answer.

    Attributes:
        status: ``solved``, ``unsolvable``, ``timeout`` or ``error``.
        steps: the plan (memory names), empty unless solved.
        reason: why there is no plan, in words.
        planner: the engine that answered.
        generate_seconds / planning_seconds: wall-clock time of domain generation and search [s].
        missing: goal classes with no instance in memory (for the replacement manager).
    """

    status: str
    steps: tuple[PlanStep, ...] = ()
    reason: str | None = None
    planner: str = ""
    generate_seconds: float = 0.0
    planning_seconds: float = 0.0
    missing: tuple[str, ...] = ()

    @property
    def solved(self) -> bool:
        return self.status == "solved"


@runtime_checkable
class Planner(Protocol):
    """Plans for a goal on the *current* memory (every call reads memory afresh)."""

    def plan(self, goal: Formula) -> PlanAnswer: ...


@runtime_checkable
class StepExecutor(Protocol):
    """Runs one operator on the robot (the OAC executor) and stops the robot on request."""

    def execute(self, step: PlanStep) -> Execution:
        """Run ``step``'s statechart to its end; blocks in robot time."""
        ...

    def stop(self) -> None:
        """Stop every motion now, leaving the robot safe (called from the monitor's thread)."""
        ...

    def now(self) -> float:
        """The robot's clock [s]."""
        ...


@runtime_checkable
class SymbolicState(Protocol):
    """The symbolic view of the current memory, as the predicate providers compute it.

    ``refresh`` re-reads memory; the queries answer on the last refresh. Literals come
    back as goal-language text in memory names, e.g. ``(objectAt salad_bowl counter)``.
    """

    def refresh(self) -> None: ...

    def unmet_preconditions(self, step: PlanStep) -> tuple[str, ...]:
        """Preconditions of ``step`` that do not hold (empty: applicable)."""
        ...

    def missing_effects(self, step: PlanStep) -> tuple[str, ...]:
        """Observable effects of ``step`` that memory does not show."""
        ...

    def write_unobservable(self, step: PlanStep) -> tuple[str, ...]:
        """Write ``step``'s unobservable effects into memory relations; returns what was written."""
        ...

    def unmet_goal(self, goal: Formula) -> tuple[str, ...]:
        """Conjuncts of ``goal`` that do not hold (empty: the goal holds)."""
        ...

    def told(self, literal: Formula) -> bool:
        """Whether memory holds the ground atom ``literal`` as told (a relation written as an
        unobservable effect), even where one of its arguments is no longer in memory."""
        ...

    def plan_reaches(self, steps: Sequence[PlanStep], goal: Formula) -> bool:
        """Whether ``steps`` are applicable in turn from the current state and end in ``goal``."""
        ...

    def literal_holds(self, literal: Formula) -> bool:
        """Whether a ground literal holds now (False when it names something memory lacks)."""
        ...

    def robot_hands(self) -> tuple[str, ...]:
        """The robot's hands (for trying a failed step with the other hand)."""
        ...

    def guesses(self) -> frozenset[str]:
        """Objects memory holds only as location hypotheses (never seen)."""
        ...

    def knows(self, name: str) -> bool:
        """Whether ``name`` is an entity of the current memory (object, agent, hand, place, door)."""
        ...

    def stranded(self, names: Sequence[str]) -> tuple[str, ...]:
        """Of ``names``, the objects memory has on no place and in no hand (no operator reaches them)."""
        ...


@dataclass(frozen=True)
class Resolution:
    """A goal made plannable by the replacement manager, with what it did (JSON-ready records)."""

    goal: Formula
    replacements: tuple[Mapping[str, Any], ...] = ()
    questions: tuple[Mapping[str, Any], ...] = ()
    hypotheses: tuple[Mapping[str, Any], ...] = field(default=())


@runtime_checkable
class Replacer(Protocol):
    """The symbol replacement manager as the monitor uses it."""

    def rewrite(self, goal: Formula, affordances: Mapping[str, Sequence[str]]) -> Resolution:
        """Resolve every symbol of ``goal`` (the person's words); raises ``ReplacementFailed``."""
        ...

    def object_not_found(
        self, name: str, goal: Formula, affordances: Mapping[str, Sequence[str]]
    ) -> Resolution:
        """``name`` was not found: refute it and resolve ``goal`` (the person's words) again."""
        ...

    def conclude(self, success: bool) -> None:
        """End of the request: settle hypotheses and update the strategies' trust."""
        ...
