"""What the monitor tells its listeners while it works (STYLE practice 14).

The command line prints progress from these, ``taskexec session`` shows them to the
person, tests and benchmarks record them; nobody reads the monitor's internals.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

from executive.monitor.outcomes import PlanRecord, Replan, RequestResult, StepResult
from executive.monitor.protection import Undone

__all__ = [
    "GoalUndone",
    "MonitorEvent",
    "MonitorListener",
    "PlanMade",
    "Replanning",
    "RequestFinished",
    "RequestStarted",
    "Resolved",
    "StepFinished",
    "StepStarted",
    "describe",
]


@dataclass(frozen=True)
class RequestStarted:
    goal: str


@dataclass(frozen=True)
class Resolved:
    """The replacement manager rewrote the goal."""

    goal: str
    replacements: tuple[Mapping[str, Any], ...]
    questions: tuple[Mapping[str, Any], ...]


@dataclass(frozen=True)
class PlanMade:
    plan: PlanRecord


@dataclass(frozen=True)
class StepStarted:
    plan: int
    index: int
    action: str


@dataclass(frozen=True)
class StepFinished:
    result: StepResult


@dataclass(frozen=True)
class Replanning:
    replan: Replan


@dataclass(frozen=True)
class GoalUndone:
    undone: Undone


@dataclass(frozen=True)
class RequestFinished:
    result: RequestResult


MonitorEvent = (
    RequestStarted
    | Resolved
    | PlanMade
    | StepStarted
    | StepFinished
    | Replanning
    | GoalUndone
    | RequestFinished
)


#: How each recovery rung reads in progress lines.
_RUNG_WORDS: dict[str, str] = {
    "retry": "retrying",
    "reperceive": "looked again",
    "other_hand": "other hand",
    "reapproach": "re-approached",
    "replan": "planned again",
    "replace": "replaced first",
}


class MonitorListener(Protocol):
    def __call__(self, event: MonitorEvent) -> None: ...


def describe(event: MonitorEvent) -> str | None:
    """One line a person reads for ``event`` (None for events not worth a line)."""
    if isinstance(event, RequestStarted):
        return f"goal: {event.goal}"
    if isinstance(event, Resolved):
        lines = [
            f"  {r.get('word')} -> {r.get('symbol')} ({r.get('kind')}, {r.get('source')})"
            for r in event.replacements
            if r.get("word") != r.get("symbol") or r.get("kind") == "hypothesis"
        ]
        return "\n".join(["replacement: " + event.goal, *lines]) if lines else None
    if isinstance(event, PlanMade):
        head = f"plan {len(event.plan.steps)} steps ({event.plan.planner}, {event.plan.seconds:.2f} s)"
        return "\n".join([head, *(f"  {k + 1}. {s}" for k, s in enumerate(event.plan.steps))])
    if isinstance(event, StepStarted):
        return None
    if isinstance(event, StepFinished):
        r = event.result
        extra = f": {r.reason}" if r.reason and not r.outcome.ok else ""
        return f"  [{r.outcome.value}] {r.action} ({r.sim_seconds:.1f} s){extra}"
    if isinstance(event, Replanning):
        rp = event.replan
        how = _RUNG_WORDS.get(rp.rung, rp.rung)
        how += ", kept the rest of the plan" if rp.repaired else ", new plan"
        ms = rp.seconds_to_plan * 1000
        fixed = "".join(f"\n  memory corrected: {c}" for c in rp.corrections)
        return f"replan {rp.number} ({rp.reason.value}): {rp.detail}; {how} in {ms:.0f} ms{fixed}"
    if isinstance(event, GoalUndone):
        return event.undone.text()
    if isinstance(event, RequestFinished):
        res = event.result
        return "done: goal reached" if res.success else f"failed: {res.failure_reason}"
    return None
