"""The recovery ladder: what the monitor varies when a step fails again (dissertation §6.7, extended).

The dissertation's monitor replans on every failure with the same goal on the current
memory. On a robot most failures are local (a pose estimate a few centimetres off, an
arm that cannot reach from where the base stands, a stuck joint), and the planner, which
knows none of this, returns the same plan, so retrying it unchanged fails the same way.
A real executive varies something each time, cheapest first:

1. ``reperceive``: look at the step's objects (and doors) again, so the skill starts
   from fresh pose estimates, and reconcile what memory believes the hands hold with the
   grippers' sensors; an "effect missing" is verified again after looking, without
   running the skill a second time;
2. ``other_hand``: the rest of the plan with the failed step's hand swapped for another
   free one;
3. ``reapproach``: drive the base onto the step's landmark again, then retry;
4. ``replan``: the planner on the current memory with the same goal (a base that a failed
   skill left between landmarks first drives onto the nearest, so that the robot's place
   is a symbol the planner can start from);
5. ``replace``: the replacement manager for the step's object (a refuted or superseded
   location hypothesis: the next hypothesis), then plan.

An object that is gone from memory (perception looked where it should be and did not see
it) or was only ever a location hypothesis goes to the replacement manager at once, as in
the dissertation; an "object not found" for an object memory still holds first gets the
cheap rungs (the robot may have stood or looked badly).

Each rung taken counts as one replan against the request's bound. A rung that cannot
apply (one hand only, the base already on its landmark, no hypothesis in the step) is
skipped. Failures are grouped per step *without its hand* (``grasp corn fridge_shelf``)
so that trying the other hand climbs the same ladder. Ladders are registered per
failure kind in :data:`LADDERS`; a user adds or reorders rungs without editing the
monitor.
"""

from __future__ import annotations

import enum
import logging
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from domains.planning import PlanStep
from executive.monitor.errors import InvalidMonitorConfig
from executive.monitor.outcomes import Execution, ReplanReason

__all__ = [
    "LADDERS",
    "RecoveryActions",
    "Rung",
    "ladder_for",
    "register_ladder",
    "step_key",
]

logger = logging.getLogger(__name__)


class Rung(enum.Enum):
    """One way of recovering from a failed step."""

    REPERCEIVE = "reperceive"
    OTHER_HAND = "other_hand"
    REAPPROACH = "reapproach"
    REPLAN = "replan"
    REPLACE = "replace"


#: Failure kind -> rungs in the order they are tried for the same step.
LADDERS: dict[ReplanReason, tuple[Rung, ...]] = {
    ReplanReason.SKILL_FAILED: (Rung.REPERCEIVE, Rung.OTHER_HAND, Rung.REAPPROACH, Rung.REPLAN, Rung.REPLACE),
    ReplanReason.EFFECT_MISSING: (Rung.REPERCEIVE, Rung.REPLAN),
    ReplanReason.PRECONDITION_FAILED: (Rung.REPLAN,),
    ReplanReason.GOAL_NOT_REACHED: (Rung.REPERCEIVE, Rung.REPLAN),
    # the object is still in memory (else the replacement manager is asked at once): the
    # robot may have stood or looked badly; then the manager (another instance, a
    # hypothesis elsewhere); the planner alone would plan the same object again
    ReplanReason.OBJECT_NOT_FOUND: (Rung.REAPPROACH, Rung.REPERCEIVE, Rung.REPLACE, Rung.REPLAN),
}


def register_ladder(reason: ReplanReason, rungs: Sequence[Rung]) -> None:
    """Set the rungs tried for ``reason`` (replaces the shipped ladder for it).

    Raises:
        InvalidMonitorConfig: ``rungs`` is empty or holds something that is not a :class:`Rung`.
    """
    rungs = tuple(rungs)
    if not rungs or not all(isinstance(r, Rung) for r in rungs):
        raise InvalidMonitorConfig("ladder", rungs, f"a non-empty sequence of {[r.value for r in Rung]}")
    LADDERS[reason] = rungs


def ladder_for(
    reason: ReplanReason, ladders: Mapping[ReplanReason, Sequence[Rung]] | None = None
) -> tuple[Rung, ...]:
    """The rungs for ``reason``; a kind with no ladder just replans."""
    table = LADDERS if ladders is None else ladders
    return tuple(table.get(reason, (Rung.REPLAN,)))


def step_key(step: PlanStep | None, hands: Sequence[str]) -> str:
    """The failed step without its hand, so that the same action with the other hand shares a ladder."""
    if step is None:
        return "(end of plan)"
    rest = [a for a in step.args if a not in hands]
    return f"({' '.join([step.operator, *rest])})"


@dataclass(frozen=True)
class Reconciled:
    """One correction of memory after comparing it with the grippers' sensors (for the report)."""

    hand: str
    obj: str
    change: str  # "released" (memory had it in the hand, the gripper holds nothing) or "held"

    def text(self) -> str:
        if self.change == "released":
            return f"{self.obj} is no longer in {self.hand} (the gripper holds nothing)"
        return f"{self.obj} is in {self.hand} (the gripper holds it)"


@runtime_checkable
class RecoveryActions(Protocol):
    """What a step executor can do for the recovery ladder besides running operators.

    Optional for a :class:`~executive.monitor.protocols.StepExecutor`: without it the
    ``reperceive`` and ``reapproach`` rungs are skipped and memory is not reconciled.
    """

    def reconcile(self) -> tuple[Reconciled, ...]:
        """Make memory's hand contents agree with the gripper sensors; returns the corrections."""
        ...

    def reperceive(self, step: PlanStep) -> Execution:
        """Look at ``step``'s objects and doors again (memory is updated by perception)."""
        ...

    def reapproach(self, step: PlanStep) -> Execution | None:
        """Drive the base onto ``step``'s landmark again; None when the step has no landmark."""
        ...

    def settle(self) -> Execution | None:
        """Before a replan: drive onto the nearest landmark if the base stands at none; None if it does."""
        ...
