"""The record of one request while the monitor runs it: the goal as it changes, the plans,
the steps' results, the replans, the failure being recovered from and the timings.

The PlanExecution chart's states reach it as their ``monitor`` service
(:class:`executive.monitor.chart.RequestRun`); it reaches the monitor that owns it only
through :class:`RunOwner`, so this module does not import the monitor.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from domains.goal.ast import Formula, to_text
from domains.planning import PlanStep
from executive.monitor.events import (
    MonitorEvent,
    Resolved,
    StepFinished,
)
from executive.monitor.outcomes import (
    CauseKind,
    Execution,
    FailureCause,
    PlanRecord,
    Replan,
    ReplanReason,
    StepOutcome,
    StepResult,
)
from executive.monitor.protection import Undone
from executive.monitor.protocols import Resolution, StepExecutor
from executive.monitor.recovery import Reconciled

__all__ = ["Failure", "RunOwner", "RunRecord"]


class RunOwner(Protocol):
    """What a run record needs of the monitor that runs it."""

    @property
    def executor(self) -> StepExecutor: ...

    @property
    def stop_requested(self) -> bool: ...

    def _notify(self, event: MonitorEvent) -> None: ...

    def _split_names(self, names: Sequence[str]) -> tuple[tuple[str, ...], tuple[str, ...]]: ...


@dataclass
class Failure:
    """The failure a run is recovering from: why, at which step, when it was detected."""

    reason: ReplanReason
    step: PlanStep | None
    detail: str
    missing_object: str | None
    detected: float  # perf_counter
    time: float  # robot clock
    acting: float = 0.0  # wall-clock seconds of the recovery's own robot actions


@dataclass
class RunRecord:
    """The mutable record of one request while the chart runs (the ``monitor`` service)."""

    monitor: RunOwner
    original: Formula
    affordances: Mapping[str, Sequence[str]]
    goal: Formula
    planned: Formula | None = None
    steps: tuple[PlanStep, ...] = ()
    index: int = 0
    replacements: list[Mapping[str, Any]] = field(default_factory=list)
    questions: list[Mapping[str, Any]] = field(default_factory=list)
    hypotheses: list[Mapping[str, Any]] = field(default_factory=list)
    plans: list[PlanRecord] = field(default_factory=list)
    results: list[StepResult] = field(default_factory=list)
    replans: list[Replan] = field(default_factory=list)
    undone: list[Undone] = field(default_factory=list)
    failure: Failure | None = None
    failure_reason: str | None = None
    cause: FailureCause | None = None
    stopped: bool = False
    error: BaseException | None = None
    timings: dict[str, float] = field(
        default_factory=lambda: {
            "replacement": 0.0,
            "generate": 0.0,
            "planning": 0.0,
            "monitoring": 0.0,
            "execution": 0.0,
            "execution_wall": 0.0,
        }
    )
    step_wall: float = 0.0
    step_start: float = 0.0
    last_execution: Execution | None = None
    in_step: bool = False
    pending_replan: Replan | None = None
    rungs: dict[str, int] = field(default_factory=dict)  # step without hand -> rungs climbed
    renaming: dict[str, str] | None = None  # old goal symbol -> new, after the last replacement
    stuck: str | None = None  # why the robot could not drive onto a landmark before planning
    corrections: list[Reconciled] = field(default_factory=list)  # not yet in a Replan record
    kept: list[str] = field(default_factory=list)  # goal literals kept as told about a lost object

    # -- helpers ------------------------------------------------------------------------------

    @property
    def step(self) -> PlanStep:
        return self.steps[self.index]

    def emit(self, event: MonitorEvent) -> None:
        self.monitor._notify(event)

    @property
    def stop_requested(self) -> bool:
        return self.monitor.stop_requested

    def work(self, name: str) -> str:
        """Do the monitor's step ``name`` on this run (the PlanExecution chart's states)."""
        step: Callable[[RunRecord], str] = getattr(self.monitor, name)
        return step(self)

    def take_resolution(self, res: Resolution) -> None:
        self.goal = res.goal
        seen = {(r.get("word"), r.get("symbol")) for r in self.replacements}
        for r in res.replacements:
            if (r.get("word"), r.get("symbol")) not in seen:
                self.replacements.append(r)
        self.questions.extend(res.questions)
        self.hypotheses.extend(res.hypotheses)
        self.emit(Resolved(to_text(res.goal), tuple(res.replacements), tuple(res.questions)))

    def fail(self, reason: ReplanReason, detail: str, *, missing_object: str | None = None) -> None:
        step = self.steps[self.index] if self.index < len(self.steps) else None
        self.failure = Failure(
            reason, step, detail, missing_object, time.perf_counter(), self.monitor.executor.now()
        )

    def end(
        self,
        kind: CauseKind,
        text: str,
        names: Sequence[str] = (),
        *,
        trigger: ReplanReason | None = None,
        step: PlanStep | None = None,
    ) -> None:
        """End the request with ``text`` for the person and its cause as data (``names``: the
        entities it is about; split into objects and locations by memory)."""
        self.failure_reason = text
        objects, locations = self.monitor._split_names(names)
        self.cause = FailureCause(kind, objects, locations, trigger, str(step) if step is not None else None)

    def record_step(
        self,
        outcome: StepOutcome,
        *,
        sim_seconds: float = 0.0,
        reason: str = "",
        missing: Sequence[str] = (),
        written: Sequence[str] = (),
    ) -> StepResult:
        result = StepResult(
            plan=len(self.plans) - 1,
            index=self.index,
            action=str(self.step),
            outcome=outcome,
            sim_seconds=sim_seconds,
            wall_seconds=time.perf_counter() - self.step_wall,
            start=self.step_start,
            reason=reason,
            missing=tuple(missing),
            written=tuple(written),
        )
        self.results.append(result)
        self.emit(StepFinished(result))
        return result
