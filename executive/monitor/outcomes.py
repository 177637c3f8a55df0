"""What happened to one plan step, and why the monitor made a new plan (STYLE practice 12).

Every executed or refused step becomes one frozen :class:`StepResult` whose ``outcome`` is
a :class:`StepOutcome`; the report, the timeline plot and the tests read these records and
nothing else, so a step's fate is never inferred from log text.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from executive.monitor.errors import InvalidExecution
from executive.monitor.protection import Undone

__all__ = [
    "CauseKind",
    "Execution",
    "FailureCause",
    "PlanRecord",
    "Replan",
    "ReplanReason",
    "RequestResult",
    "StepOutcome",
    "StepResult",
]


class StepOutcome(enum.Enum):
    """How one step ended.

    The first three come from the operator's statechart (the OAC executor); the others are
    the monitor's own verdicts around it.
    """

    SUCCESS = "success"  #: the skill succeeded and every observable effect was perceived
    FAILURE = "failure"  #: the skill reported failure
    OBJECT_NOT_FOUND = "object_not_found"  #: the skill could not find an object where memory put it
    PRECONDITION_FAILED = "precondition_failed"  #: not started: a precondition no longer holds in memory
    EFFECT_MISSING = "effect_missing"  #: the skill said success but an observable effect was not perceived
    STOPPED = "stopped"  #: stopped by the person (``stop`` / Ctrl-C) while running

    @property
    def ok(self) -> bool:
        return self is StepOutcome.SUCCESS


#: Outcomes a step executor may report (the monitor adds the others).
EXECUTOR_OUTCOMES = frozenset(
    {StepOutcome.SUCCESS, StepOutcome.FAILURE, StepOutcome.OBJECT_NOT_FOUND, StepOutcome.STOPPED}
)


@dataclass(frozen=True)
class Execution:
    """What a step executor reports for one operator run.

    Attributes:
        outcome: one of SUCCESS, FAILURE, OBJECT_NOT_FOUND, STOPPED.
        sim_seconds: time the run took on the robot's clock [s].
        reason: why it failed, in words (empty on success).
        missing_object: for OBJECT_NOT_FOUND, the object that was not found.
    """

    outcome: StepOutcome
    sim_seconds: float = 0.0
    reason: str = ""
    missing_object: str | None = None

    def __post_init__(self) -> None:
        if self.outcome not in EXECUTOR_OUTCOMES:
            raise InvalidExecution(
                f"an executor reports one of {sorted(o.value for o in EXECUTOR_OUTCOMES)}, "
                f"got {self.outcome.value!r}"
            )
        if self.sim_seconds < 0:
            raise InvalidExecution(f"sim_seconds must be >= 0, got {self.sim_seconds!r}")


@dataclass(frozen=True)
class StepResult:
    """One step as the monitor saw it.

    Attributes:
        plan: index of the plan the step belongs to (0 = the first plan of the request).
        index: position of the step in that plan (0-based).
        action: the step as text, ``(grasp robot left_hand salad_bowl counter)``.
        outcome: how it ended.
        sim_seconds: robot-clock time the skill took [s] (0 when it was not started).
        wall_seconds: wall-clock time of the whole step, checks included [s].
        start: robot-clock time when the step began [s].
        reason: why it did not succeed, in words.
        missing: literals that did not hold (unmet preconditions or unperceived effects).
        written: unobservable effects written into memory.
    """

    plan: int
    index: int
    action: str
    outcome: StepOutcome
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    start: float = 0.0
    reason: str = ""
    missing: tuple[str, ...] = ()
    written: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """Plain data for the report (``steps``)."""
        return {
            "action": self.action,
            "outcome": self.outcome.value,
            "sim_seconds": round(self.sim_seconds, 3),
            "plan": self.plan,
            "index": self.index,
            "start": round(self.start, 3),
            "wall_seconds": round(self.wall_seconds, 4),
            "reason": self.reason or None,
            "missing": list(self.missing),
            "written": list(self.written),
        }


class ReplanReason(enum.Enum):
    """Why the monitor made a new plan (the dissertation's three triggers plus object not found)."""

    SKILL_FAILED = "skill_failed"
    EFFECT_MISSING = "effect_missing"
    PRECONDITION_FAILED = "precondition_failed"
    OBJECT_NOT_FOUND = "object_not_found"
    GOAL_NOT_REACHED = "goal_not_reached"  #: the plan ran out but the goal does not hold in memory


class CauseKind(enum.Enum):
    """Why a request ended without its goal (the structured twin of ``failure_reason``)."""

    UNRESOLVABLE = "unresolvable"  #: the goal could not be made plannable (no replacement)
    NO_PLAN = "no_plan"  #: the planner found no plan (unsolvable or out of time)
    ONLY_GUESSED = "only_guessed"  #: the goal holds only in guesses no plan checks
    NOT_FOUND = "not_found"  #: an object was looked for and no idea is left where it is
    GAVE_UP = "gave_up"  #: the replan bound was reached
    STOPPED = "stopped"  #: the person stopped the robot
    INTERNAL_ERROR = "internal_error"  #: the plan execution chart ended abnormally
    NOT_CONFIRMED = "not_confirmed"  #: the robot believed it done; the simulator disagrees or cannot tell


@dataclass(frozen=True)
class FailureCause:
    """What a failed request names, as data: checked by kind and names, never by words.

    Attributes:
        kind: what ended the request.
        objects: the objects the reason is about (the missing one, the failed step's
            object, the goal's objects for a missing plan).
        locations: the locations it is about (the failed step's places, the goal's).
        trigger: for :attr:`CauseKind.GAVE_UP`, the last failure's :class:`ReplanReason`.
        step: the failed step's text, where one failed.
    """

    kind: CauseKind
    objects: tuple[str, ...] = ()
    locations: tuple[str, ...] = ()
    trigger: ReplanReason | None = None
    step: str | None = None

    def names(self) -> frozenset[str]:
        """Every entity the cause names."""
        return frozenset(self.objects) | frozenset(self.locations)

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind.value,
            "objects": list(self.objects),
            "locations": list(self.locations),
            "trigger": self.trigger.value if self.trigger is not None else None,
            "step": self.step,
        }


@dataclass(frozen=True)
class Replan:
    """One replanning: what triggered it and how long it took to have the next plan.

    Attributes:
        number: 1 for the first replan of the request.
        reason: the trigger.
        detail: the trigger in words (the failed step and what was missing).
        after_step: the failed step's text.
        seconds_to_plan: wall-clock time from the detected failure to the next plan (or
            to the verdict that there is none) [s].
        repaired: the rest of the old plan was still valid on the current memory and was kept.
        replaced: the replacement manager was asked first (object not found).
        time: robot-clock time of the failure [s].
        replacing_seconds: the part of ``seconds_to_plan`` the replacement manager took [s].
        rung: the recovery ladder's rung taken (``reperceive``, ``other_hand``,
            ``reapproach``, ``replan``, ``replace``; see :mod:`executive.monitor.recovery`).
        recovery_seconds: wall-clock time of the rung's own robot actions (looking,
            driving), *not* part of ``seconds_to_plan`` [s].
        corrections: what memory was corrected to after comparing it with the sensors.
    """

    number: int
    reason: ReplanReason
    detail: str
    after_step: str
    seconds_to_plan: float
    repaired: bool = False
    replaced: bool = False
    time: float = 0.0
    replacing_seconds: float = 0.0
    rung: str = "replan"
    recovery_seconds: float = 0.0
    corrections: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "number": self.number,
            "reason": self.reason.value,
            "detail": self.detail,
            "after_step": self.after_step,
            "seconds_to_plan": round(self.seconds_to_plan, 4),
            "repaired": self.repaired,
            "replaced": self.replaced,
            "replacing_seconds": round(self.replacing_seconds, 4),
            "rung": self.rung,
            "recovery_seconds": round(self.recovery_seconds, 4),
            "corrections": list(self.corrections),
            "time": round(self.time, 3),
        }


@dataclass(frozen=True)
class PlanRecord:
    """One plan of a request.

    Attributes:
        steps: the steps as text.
        goal: the goal it was made for (after replacement and protection), as text.
        why: "request" for the first plan, else the replan trigger.
        planner: which engine found it ("repair" when the old plan's rest was kept).
        seconds: planning wall-clock time [s].
        protected: earlier goals kept as part of this plan's goal.
        undone: earlier goals given up for this plan, each with the reason.
    """

    steps: tuple[str, ...]
    goal: str
    why: str
    planner: str
    seconds: float
    protected: tuple[str, ...] = ()
    undone: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict[str, Any]:
        return {
            "steps": list(self.steps),
            "goal": self.goal,
            "why": self.why,
            "planner": self.planner,
            "seconds": round(self.seconds, 4),
            "protected": list(self.protected),
            "undone": list(self.undone),
        }


@dataclass(frozen=True)
class RequestResult:
    """Everything one request did, for the report, the timeline and the tests.

    Attributes:
        success: the goal holds in memory at the end (the report adds the simulator's verdict).
        request: the goal as the person gave it (text).
        goal: the goal as planned, after replacement (text).
        replacements / questions / hypotheses: what the replacement manager did (JSON-ready).
        plans: every plan made, in order.
        steps: every step executed or refused, in order.
        replans: every replanning, in order.
        failure_reason: why the request failed, for a person (None on success).
        stopped: the person stopped the robot.
        undone: earlier goals given up for this request.
        timings: wall-clock seconds of ``replacement``, ``generate``, ``planning``,
            ``monitoring`` (the checks), ``execution_wall`` and ``total``; ``execution`` is the
            skills' time on the robot's clock [s].
        cause: ``failure_reason`` as data (kind, objects, locations); None on success.
    """

    success: bool
    request: str
    goal: str
    replacements: tuple[Mapping[str, Any], ...]
    questions: tuple[Mapping[str, Any], ...]
    hypotheses: tuple[Mapping[str, Any], ...]
    plans: tuple[PlanRecord, ...]
    steps: tuple[StepResult, ...]
    replans: tuple[Replan, ...]
    failure_reason: str | None
    stopped: bool
    undone: tuple[Undone, ...]
    timings: Mapping[str, float]
    cause: FailureCause | None = None
