"""The planner engines.

* ``fast-downward``: the lifted problem (ADL) to up-fast-downward; costs ~0.15-0.2 s per
  call (process start and translation, MEASURED.md), robust on larger problems.
* ``pyperplan``: the problem compiled to STRIPS here (:func:`domains.ground.compile_strips`),
  then pyperplan's search in process within a counted work budget
  (:mod:`domains.planners.strips_search`); milliseconds on small pruned problems.
* ``auto``: pyperplan within a fixed work budget, then Fast Downward if pyperplan gave no
  answer. Which engine answers depends only on the problem, never on the machine's load.
"""

from __future__ import annotations

import logging
import time
import warnings
from dataclasses import dataclass
from typing import Any

from pyperplan.task import Task
from unified_planning.engines import PlanGenerationResultStatus as UPStatus
from unified_planning.environment import Environment
from unified_planning.model import Problem

from domains.generate import GeneratedProblem
from domains.ground import NotStrips, compile_strips
from domains.planners.base import PlannerResult, PlanStatus, Step
from domains.planners.strips_search import pyperplan_task, search_plan
from domains.planners.worker import Worker, start_worker, wait_first

__all__ = ["FallbackPlanner", "FastDownwardPlanner", "PyperplanPlanner"]

logger = logging.getLogger(__name__)

_SOLVED = {UPStatus.SOLVED_SATISFICING, UPStatus.SOLVED_OPTIMALLY}
_UNSOLVABLE = {UPStatus.UNSOLVABLE_PROVEN, UPStatus.UNSOLVABLE_INCOMPLETELY}
_TIMEOUT = {UPStatus.TIMEOUT}


def _status(up_status: Any) -> PlanStatus:
    if up_status in _SOLVED:
        return PlanStatus.SOLVED
    if up_status in _UNSOLVABLE:
        return PlanStatus.UNSOLVABLE
    if up_status in _TIMEOUT:
        return PlanStatus.TIMEOUT
    return PlanStatus.ERROR


def _steps(plan: Any) -> tuple[Step, ...]:
    return tuple((ai.action.name, tuple(str(p) for p in ai.actual_parameters)) for ai in plan.actions)


_WARM: set[str] = set()

#: what :meth:`PyperplanPlanner.prepare` returns for a goal that contradicts static facts
UNREACHABLE = "unreachable"


def warm_up(name: str) -> None:
    """Import an engine's modules once in this process, so forked workers start warm.

    Uses a private environment, so the global one (and its credits stream) is untouched.
    """
    if name in _WARM:
        return
    env = Environment()
    env.credits_stream = None
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with env.factory.OneshotPlanner(name=name):
            pass
    _WARM.add(name)


def _solve_up(
    problem: Problem, name: str, params: dict[str, Any], timeout: float | None
) -> tuple[str, Any, str]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        problem.environment.credits_stream = None
        with problem.environment.factory.OneshotPlanner(name=name, params=params) as planner:
            planner.skip_checks = True
            result = (
                planner.solve(problem, timeout=timeout) if timeout is not None else planner.solve(problem)
            )
    steps = _steps(result.plan) if result.plan is not None else None
    return (_status(result.status).value, steps, str(result.status))


def _collect(worker: Worker) -> PlannerResult:
    kind, payload = worker.receive()
    elapsed = time.perf_counter() - worker.started
    if kind != "ok":
        return PlannerResult(PlanStatus.ERROR, None, worker.name, elapsed, str(payload))
    status, steps, text = payload
    return PlannerResult(PlanStatus(status), steps, worker.name, elapsed, text if status == "error" else "")


@dataclass
class FastDownwardPlanner:
    """Fast Downward through UP; ``search`` is a search configuration (no spaces) or None for the alias.

    The default is weighted A* (w = 2) with the FF heuristic and preferred operators, not
    the ``lama-first`` alias: lama-first's first plans are long detours (a tool carried
    through every step it is not needed for), weighted A* stays near the shortest plan in
    the same time (docs/domains.md compares them).
    ``FastDownwardPlanner(alias="lama-first", search=None)`` gives the alias back.
    """

    name: str = "fast-downward"
    alias: str | None = "lama-first"
    search: str | None = "let(hff,ff(),eager_wastar([hff],preferred=[hff],w=2))"

    def params(self, timeout: float) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.search:
            out["fast_downward_search_config"] = self.search
        elif self.alias:
            out["fast_downward_alias"] = self.alias
        return out

    def start(self, generated: GeneratedProblem, timeout: float) -> Worker:
        problem = generated.problem
        params = self.params(timeout)
        warm_up("fast-downward")
        return start_worker(self.name, lambda: _solve_up(problem, "fast-downward", params, timeout))

    def solve(self, generated: GeneratedProblem, timeout: float) -> PlannerResult:
        worker = self.start(generated, timeout)
        return _finish(worker, time.perf_counter() + timeout + 0.5)


def _finish(worker: Worker, deadline: float) -> PlannerResult:
    if wait_first([worker], deadline) is None:
        worker.kill()
        return PlannerResult(PlanStatus.TIMEOUT, None, worker.name, time.perf_counter() - worker.started)
    return _collect(worker)


@dataclass
class PyperplanPlanner:
    """pyperplan in process on the STRIPS compilation, within a counted work budget.

    ``budget`` is in the work units of :func:`~domains.planners.strips_search.search_plan`
    (operators tested per expansion, relaxed operators walked per heuristic evaluation):
    the search stops at the same point on every machine, so a given problem always gets
    the same answer. ``None`` searches until the caller's timeout.
    """

    name: str = "pyperplan"
    search: str = "gbf"
    heuristic: str = "hff"
    max_actions: int = 5000
    budget: int | None = None

    def prepare(self, generated: GeneratedProblem) -> tuple[Task, dict[str, Any]] | str | None:
        """The pyperplan task; None when not (cheaply) STRIPS-compilable; ``UNREACHABLE``
        when the goal is false in every state (it contradicts facts no operator changes)."""
        if generated.has_costs:
            return None
        try:
            task = compile_strips(generated.model, generated.goal, self.max_actions)
        except NotStrips as exc:
            logger.debug("pyperplan skipped: %s", exc)
            return None
        if not task.goal_clauses:
            return UNREACHABLE
        return pyperplan_task(task)

    def run(
        self, prepared: tuple[Task, dict[str, Any]], generated: GeneratedProblem, deadline: float | None
    ) -> PlannerResult:
        """Search the prepared task; the steps come back as lifted (UP action, constants)."""
        t0 = time.perf_counter()
        task, back = prepared
        outcome = search_plan(task, self.search, self.heuristic, budget=self.budget, deadline=deadline)
        elapsed = time.perf_counter() - t0
        details = {"work": float(outcome.work), "operators": float(len(task.operators))}
        if outcome.plan is not None:
            actions = {v: k for k, v in generated.actions.items()}
            steps = []
            for name in outcome.plan:
                ground = back[name]
                if ground is not None:
                    op, args = ground
                    steps.append((actions[op], args))
            return PlannerResult(PlanStatus.SOLVED, tuple(steps), self.name, elapsed, details=details)
        if outcome.exhausted:
            return PlannerResult(PlanStatus.UNSOLVABLE, None, self.name, elapsed, details=details)
        message = f"stopped at its {outcome.stopped} after {outcome.work} work units"
        return PlannerResult(PlanStatus.TIMEOUT, None, self.name, elapsed, message, details)

    def solve(self, generated: GeneratedProblem, timeout: float) -> PlannerResult:
        t0 = time.perf_counter()
        prepared = self.prepare(generated)
        if prepared is None:
            return PlannerResult(
                PlanStatus.ERROR,
                None,
                self.name,
                time.perf_counter() - t0,
                "the problem is not STRIPS-compilable for pyperplan (or has action costs)",
            )
        if isinstance(prepared, str):
            return PlannerResult(PlanStatus.UNSOLVABLE, None, self.name, time.perf_counter() - t0)
        result = self.run(prepared, generated, t0 + timeout)
        return PlannerResult(
            result.status,
            result.steps,
            result.planner,
            time.perf_counter() - t0,
            result.message,
            result.details,
        )


@dataclass
class FallbackPlanner:
    """pyperplan within a fixed work budget first, Fast Downward when it gives no answer.

    Small pruned problems (most of the monitor's replans) are solved by pyperplan in
    milliseconds, below Fast Downward's 0.15-0.2 s floor; larger ones go to Fast Downward.
    The hand-over is decided by pyperplan's counted work, not by a clock: with a
    wall-clock race the engine that answered, and so the plan, changed with the load on
    the machine, and two runs of the demo on the same seed did different things.
    ``budget`` is sized so pyperplan gives up after about 0.25 s on this machine (it walks
    about 0.6 million units a second); the demo's plans take 200-15,000.
    """

    name: str = "auto"
    #: pyperplan's work budget (units of :func:`~domains.planners.strips_search.search_plan`)
    budget: int = 150_000
    #: ground actions above which pyperplan is not tried (its search degrades fast)
    fast_limit: int = 600
    fast: PyperplanPlanner | None = None
    robust: FastDownwardPlanner | None = None

    def solve(self, generated: GeneratedProblem, timeout: float) -> PlannerResult:
        t0 = time.perf_counter()
        deadline = t0 + timeout
        fast = self.fast or PyperplanPlanner(max_actions=self.fast_limit, budget=self.budget)
        robust = self.robust or FastDownwardPlanner()
        prepared = fast.prepare(generated)
        if isinstance(prepared, str):
            return PlannerResult(PlanStatus.UNSOLVABLE, None, fast.name, time.perf_counter() - t0)
        tried = ""
        if prepared is not None:
            result = fast.run(prepared, generated, deadline)
            if result.status in (PlanStatus.SOLVED, PlanStatus.UNSOLVABLE):
                return PlannerResult(
                    result.status, result.steps, result.planner, time.perf_counter() - t0, "", result.details
                )
            tried = f"{fast.name}: {result.message}; "
            logger.debug("pyperplan %s; Fast Downward takes over", result.message)
        remaining = deadline - time.perf_counter()
        if remaining <= 0:
            return PlannerResult(PlanStatus.TIMEOUT, None, self.name, time.perf_counter() - t0, tried)
        result = robust.solve(generated, remaining)
        message = (tried + result.message) if result.status is not PlanStatus.SOLVED else ""
        return PlannerResult(result.status, result.steps, result.planner, time.perf_counter() - t0, message)
