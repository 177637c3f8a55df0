"""The real parts behind the monitor's Protocols: domains planner, OAC executor, replacement manager.

:func:`build_monitor` wires them for one memory and one robot; the command line, the demo,
the scenario tests and the benchmark all use it, so they run the same loop.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from domains.goal.ast import Formula
from domains.planning import PlanStep, plan_goal
from executive.monitor.monitor import MonitorConfig, TaskMonitor
from executive.monitor.outcomes import Execution, StepOutcome
from executive.monitor.protection import GoalLedger
from executive.monitor.protocols import PlanAnswer, Resolution
from executive.monitor.symbolic import MemoryState
from executive.replacement import (
    Question,
    ReplacementFailed,
    Responder,
    SymbolReplacementManager,
    UnknownSymbol,
)
from executive.replacement.errors import StrategyOutcome

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory
    from skills.interface import RobotInterface

__all__ = [
    "OBJECT_PARAMETERS",
    "DomainsPlanner",
    "HumanResponder",
    "OACStepExecutor",
    "ReplacementAdapter",
    "build_monitor",
]

logger = logging.getLogger(__name__)

#: operator -> the parameter naming the object an ObjectNotFound is about (in search order).
OBJECT_PARAMETERS: dict[str, tuple[str, ...]] = {
    "grasp": ("?o",),
    "place": ("?o",),
    "handover": ("?o",),
    "pour": ("?src", "?dst"),
    "stir": ("?tool", "?c"),
    "wipe": ("?sponge",),
}


class DomainsPlanner:
    """The monitor's planner: :func:`domains.plan_goal` on the current memory."""

    def __init__(self, memory: RobotMemory, *, planner: str = "auto", timeout: float = 30.0) -> None:
        self.memory = memory
        self.planner = planner
        self.timeout = timeout

    def plan(self, goal: Formula) -> PlanAnswer:
        result = plan_goal(self.memory, goal, planner=self.planner, timeout=self.timeout)
        return PlanAnswer(
            status=result.status,
            steps=tuple(result.steps),
            reason=result.reason,
            planner=result.planner,
            generate_seconds=float(result.timings.get("generate", 0.0)),
            planning_seconds=float(result.timings.get("planning", 0.0)),
            missing=tuple(result.missing),
        )


class OACStepExecutor:
    """:class:`~executive.monitor.protocols.StepExecutor` through the OAC executor chart of ``skills``.

    The chart runs like :func:`skills.library.run_chart` runs it, with one addition: a
    stop request (from :meth:`stop`, or Ctrl-C in the calling thread) breaks the chart's
    states and then stops the robot's motions, so the robot is left standing still.

    Args:
        robot: the robot (``sim.SimRobot`` or a real backend).
        wall_timeout: wall-clock bound per operator [s]; a chart still running then is
            stopped and reported as a failure.
    """

    def __init__(self, robot: RobotInterface, *, wall_timeout: float = 120.0) -> None:
        from skills.library import executor_chart, skill_extensions

        self.robot = robot
        self.wall_timeout = wall_timeout
        self._ext = skill_extensions()
        self._chart = executor_chart(self._ext)
        self._stop = threading.Event()

    def now(self) -> float:
        return float(self.robot.now())

    def stop(self) -> None:
        self._stop.set()

    def execute(self, step: PlanStep) -> Execution:
        from skills.clock import RobotClock
        from skills.library import SIM_PROFILE, skill_profiles
        from skills.statechart import Interpreter, Services
        from skills.states import ROBOT_SERVICE

        self._stop.clear()
        clock = RobotClock(self.robot)
        it = Interpreter(
            self._chart,
            extensions=self._ext,
            clock=clock,
            profiles=skill_profiles(),
            profile=SIM_PROFILE,
            services=Services({ROBOT_SERVICE: self.robot}),
        )
        s0, t0 = self.robot.now(), time.perf_counter()
        stopped = False
        try:
            it.start({"operator": step.operator, "arguments": list(step.args)})
            while not it.wait(0.02):
                clock.fire_due()
                if self._stop.is_set() or time.perf_counter() - t0 > self.wall_timeout:
                    stopped = self._stop.is_set()
                    break
        except KeyboardInterrupt:
            self._halt(it)
            raise
        if not it.finished:
            self._halt(it)
        sim = max(float(self.robot.now() - s0), 0.0)
        if stopped:
            return Execution(StepOutcome.STOPPED, sim, "stopped on request")
        outcome = it.outcome or "Aborted"
        reason = str(it.outputs.get("reason") or it.error or "")
        if outcome == "Success":
            return Execution(StepOutcome.SUCCESS, sim)
        if outcome == "ObjectNotFound":
            missing = self._missing_object(step, reason)
            return Execution(StepOutcome.OBJECT_NOT_FOUND, sim, reason or f"{missing} not found", missing)
        if outcome == "Aborted" and not reason:
            reason = f"{step.operator} did not finish within {self.wall_timeout:g} s"
        return Execution(StepOutcome.FAILURE, sim, reason or f"{step.operator} failed")

    def _halt(self, it: Any) -> None:
        it.stop()
        it.wait(2.0)
        try:
            self.robot.stop()
        except Exception:  # the robot must be told to stop even if a motion failed
            logger.exception("robot.stop() failed")

    def _missing_object(self, step: PlanStep, reason: str) -> str:
        from skills.oac import operator_spec

        spec = operator_spec(self.robot, step.operator)
        binding = {p.name: a for p, a in zip(spec.parameters, step.args, strict=True)}
        candidates = [binding[p] for p in OBJECT_PARAMETERS.get(step.operator, ()) if p in binding]
        named = [c for c in candidates if c in reason]
        return (named or candidates or [step.args[-1]])[0]


class HumanResponder:
    """The replacement manager's :class:`~executive.replacement.Responder` for non-interactive runs.

    Yes/no confirmations are answered by ``yes`` (``--yes`` / ``--no``) or, when it is
    None, by the simulated person; open questions ("where is the corn?") always go to the
    simulated person, who answers from what the scenario says they believe (possibly
    wrong, possibly "I don't know").
    """

    def __init__(self, ask: Any | None, yes: bool | None = None) -> None:
        self._ask = ask
        self.yes = yes

    def confirm(self, question: Question) -> bool:
        if self.yes is not None:
            return self.yes
        if self._ask is None:
            return False
        answer = str(self._ask(question.text)).strip().lower()
        return answer.startswith(("yes", "y", "ok", "sure"))

    def where(self, question: Question) -> str | None:
        if self._ask is None:
            return None
        answer = str(self._ask(question.text)).strip()
        return (
            None
            if not answer or "don't know" in answer.lower() or "do not know" in answer.lower()
            else answer
        )


class ReplacementAdapter:
    """:class:`~executive.monitor.protocols.Replacer` over :class:`SymbolReplacementManager`.

    On "object not found" it first asks whether perception has seen a real instance of
    the missing hypothesis's class meanwhile (the robot looked for "can_of_corn" and saw
    ``corn``): then the hypothesis is taken out of memory and the person's words are
    resolved again, which now finds that instance. Otherwise the hypothesis is refuted and
    the manager places the next one (or raises ``ReplacementFailed`` when none is left).
    """

    def __init__(self, manager: SymbolReplacementManager, memory: RobotMemory, responder: Responder) -> None:
        self.manager = manager
        self.memory = memory
        self.responder = responder

    def _resolution(self, rewrite: Any) -> Resolution:
        data = rewrite.as_dict()
        return Resolution(
            rewrite.goal, tuple(data["replacements"]), tuple(data["questions"]), tuple(data["hypotheses"])
        )

    def rewrite(self, goal: Formula, affordances: Mapping[str, Sequence[str]]) -> Resolution:
        return self._resolution(
            self.manager.rewrite(goal, self.memory, self.responder, affordances=affordances)
        )

    def object_not_found(
        self, name: str, goal: Formula, affordances: Mapping[str, Sequence[str]]
    ) -> Resolution:
        working = self.memory.working
        self.manager.observe(self.memory)
        book = self.manager.hypotheses
        if name in book.open_names():
            hyp = book.get(name)
            seen = self._seen_instances(hyp.class_name, exclude=name)
            if seen:
                logger.info("hypothesis %s is superseded by %s, seen meanwhile", name, seen[0])
                if working.has_object(name):
                    working.remove_object(name)
                self.manager.observe(self.memory)
            else:
                self.manager.refute(name, self.memory, self.responder)
        try:
            return self.rewrite(goal, affordances)
        except UnknownSymbol as exc:
            raise ReplacementFailed(
                name,
                [
                    StrategyOutcome(
                        "memory",
                        name,
                        f"it was not where I believed, and memory knows no other place ({exc})",
                    )
                ],
            ) from exc

    def _seen_instances(self, class_name: str, *, exclude: str) -> list[str]:
        onto = self.memory.prior.ontology
        return sorted(
            o.name
            for o in self.memory.working.snapshot().objects.values()
            if o.hypothesis_source is None and o.name != exclude and onto.is_a(o.class_name, class_name)
        )

    def conclude(self, success: bool) -> None:
        self.manager.conclude(self.memory)


def build_monitor(
    memory: RobotMemory,
    robot: RobotInterface,
    *,
    responder: Responder,
    config: MonitorConfig | None = None,
    manager: SymbolReplacementManager | None = None,
    ledger: GoalLedger | None = None,
    planner: str = "auto",
    planning_timeout: float = 30.0,
) -> TaskMonitor:
    """The monitor with the real planner, OAC executor, memory state and replacement manager."""
    return TaskMonitor(
        planner=DomainsPlanner(memory, planner=planner, timeout=planning_timeout),
        executor=OACStepExecutor(robot),
        state=MemoryState(memory),
        replacer=ReplacementAdapter(manager or SymbolReplacementManager(), memory, responder),
        config=config,
        ledger=ledger,
    )
