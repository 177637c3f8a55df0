"""The planner engines, all called through unified-planning's ``OneshotPlanner``.

* ``fast-downward``: the lifted problem (ADL) to up-fast-downward; costs ~0.15-0.2 s per
  call (process start and translation, MEASURED.md), robust on larger problems.
* ``pyperplan``: the problem compiled to STRIPS here (:func:`domains.ground.compile_strips`),
  then up-pyperplan in process; milliseconds on small pruned problems.
* ``auto``: a race on the two cores: pyperplan starts first, Fast Downward joins after a
  short head start; the first definite answer (solved or unsolvable) wins, the other
  worker is killed.
"""

from __future__ import annotations

import logging
import time
import warnings
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import unified_planning.model as upm
from unified_planning.engines import PlanGenerationResultStatus as UPStatus
from unified_planning.environment import Environment
from unified_planning.model import Problem

from domains.generate import GeneratedProblem
from domains.ground import NotStrips, StripsTask, compile_strips
from domains.planners.base import PlannerResult, PlanStatus, Step
from domains.planners.worker import Worker, start_worker, wait_first

__all__ = ["FastDownwardPlanner", "PyperplanPlanner", "RacePlanner", "strips_problem"]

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


def _collect(worker: Worker, map_steps: Any = None) -> PlannerResult:
    kind, payload = worker.receive()
    elapsed = time.perf_counter() - worker.started
    if kind != "ok":
        return PlannerResult(PlanStatus.ERROR, None, worker.name, elapsed, str(payload))
    status, steps, text = payload
    if steps is not None and map_steps is not None:
        steps = map_steps(steps)
    return PlannerResult(PlanStatus(status), steps, worker.name, elapsed, text if status == "error" else "")


@dataclass
class FastDownwardPlanner:
    """Fast Downward through UP; ``search`` is a search configuration (no spaces) or None for the alias.

    The default is weighted A* (w = 2) with the FF heuristic and preferred operators, not
    the ``lama-first`` alias: on the dinner kitchen's salad goal lama-first returned 17-18
    steps that carry the whisk to the fridge and back (and the carried whisk fell while the
    other hand opened the door), weighted A* 13-14 sensible steps in the same 0.3-0.4 s.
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


def _finish(worker: Worker, deadline: float, map_steps: Any = None) -> PlannerResult:
    if wait_first([worker], deadline) is None:
        worker.kill()
        return PlannerResult(PlanStatus.TIMEOUT, None, worker.name, time.perf_counter() - worker.started)
    return _collect(worker, map_steps)


def strips_problem(task: StripsTask) -> tuple[Problem, dict[str, Step]]:
    """A propositional UP problem of ``task`` and the map from its actions to lifted steps."""
    env = Environment()
    env.credits_stream = None
    tm, em = env.type_manager, env.expression_manager
    problem = Problem("taskexec_strips", environment=env)
    fluents: dict[tuple[str, ...], Any] = {}

    def fluent(fact: tuple[str, ...], positive: bool = True) -> Any:
        key = fact if positive else ("not_" + fact[0], *fact[1:])
        if key not in fluents:
            f = upm.Fluent("__".join(key).replace("-", "_"), tm.BoolType(), None, env)
            problem.add_fluent(f, default_initial_value=False)
            fluents[key] = f()
        return fluents[key]

    back: dict[str, Step] = {}
    for k, (ga, clause) in enumerate(task.actions):
        name = f"a{k}_{ga.operator}"
        action = upm.InstantaneousAction(name, OrderedDict(), env)
        for fact, positive in clause:
            action.add_precondition(fluent(fact, positive))
        # Sorted throughout: pyperplan breaks ties by the order it is given, and set order
        # changes with PYTHONHASHSEED, so unsorted input gives different plans per process.
        add = sorted(set(ga.add))
        delete = sorted(set(ga.delete) - set(add))
        for fact in add:
            action.add_effect(fluent(fact), em.TRUE())
            if fact in task.negated:
                action.add_effect(fluent(fact, False), em.FALSE())
        for fact in delete:
            action.add_effect(fluent(fact), em.FALSE())
            if fact in task.negated:
                action.add_effect(fluent(fact, False), em.TRUE())
        problem.add_action(action)
        back[name] = (ga.operator, ga.args)
    for fact in sorted(task.init):
        problem.set_initial_value(fluent(fact), True)
    for fact in sorted(task.negated):
        f = fluent(fact, False)
        if fact not in task.init:
            problem.set_initial_value(f, True)
    if len(task.goal_clauses) == 1:
        for fact, positive in task.goal_clauses[0]:
            problem.add_goal(fluent(fact, positive))
    elif task.goal_clauses:
        reached = upm.Fluent("goal_reached", tm.BoolType(), None, env)
        problem.add_fluent(reached, default_initial_value=False)
        for k, clause in enumerate(task.goal_clauses):
            action = upm.InstantaneousAction(f"reach_goal_{k}", OrderedDict(), env)
            for fact, positive in clause:
                action.add_precondition(fluent(fact, positive))
            action.add_effect(reached(), em.TRUE())
            problem.add_action(action)
        problem.add_goal(reached())
    else:
        problem.add_goal(em.FALSE())
    return problem, back


@dataclass
class PyperplanPlanner:
    """pyperplan through UP on the STRIPS compilation; stopped at its timeout by the worker."""

    name: str = "pyperplan"
    search: str = "gbf"
    heuristic: str = "hff"
    max_actions: int = 5000

    def prepare(self, generated: GeneratedProblem) -> tuple[Problem, dict[str, Step]] | str | None:
        """The STRIPS problem; None when not (cheaply) STRIPS-compilable; ``UNREACHABLE``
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
        return strips_problem(task)

    def start(
        self, prepared: tuple[Problem, dict[str, Step]], generated: GeneratedProblem
    ) -> tuple[Worker, Any]:
        problem, back = prepared
        params = {"search": self.search, "heuristic": self.heuristic}
        warm_up("pyperplan")
        worker = start_worker(self.name, lambda: _solve_up(problem, "pyperplan", params, None))
        actions = {v: k for k, v in generated.actions.items()}

        def map_steps(steps: tuple[Step, ...]) -> tuple[Step, ...]:
            out = []
            for name, _ in steps:
                if name.startswith("reach_goal_"):
                    continue
                op, args = back[name]
                out.append((actions[op], args))
            return tuple(out)

        return worker, map_steps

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
        worker, map_steps = self.start(prepared, generated)
        result = _finish(worker, t0 + timeout, map_steps)
        return PlannerResult(
            result.status, result.steps, result.planner, time.perf_counter() - t0, result.message
        )


@dataclass
class RacePlanner:
    """pyperplan and Fast Downward in a race; the first definite answer wins."""

    name: str = "auto"
    head_start: float = 0.3
    #: ground actions above which pyperplan sits the race out (its search degrades fast)
    fast_limit: int = 600
    fast: PyperplanPlanner | None = None
    robust: FastDownwardPlanner | None = None

    def solve(self, generated: GeneratedProblem, timeout: float) -> PlannerResult:
        t0 = time.perf_counter()
        deadline = t0 + timeout
        fast = self.fast or PyperplanPlanner(max_actions=self.fast_limit)
        robust = self.robust or FastDownwardPlanner()
        running: list[tuple[Worker, Any]] = []
        prepared = fast.prepare(generated)
        if isinstance(prepared, str):
            return PlannerResult(PlanStatus.UNSOLVABLE, None, fast.name, time.perf_counter() - t0)
        if prepared is not None:
            running.append(fast.start(prepared, generated))
            first = wait_first([w for w, _ in running], min(deadline, time.perf_counter() + self.head_start))
            if first is not None:
                result = _collect(first, running[0][1])
                running.clear()
                if result.status in (PlanStatus.SOLVED, PlanStatus.UNSOLVABLE):
                    return PlannerResult(
                        result.status, result.steps, result.planner, time.perf_counter() - t0
                    )
        running.append((robust.start(generated, max(0.1, deadline - time.perf_counter())), None))
        errors: list[str] = []
        statuses: list[PlanStatus] = []
        try:
            while running:
                first = wait_first([w for w, _ in running], deadline)
                if first is None:
                    return PlannerResult(
                        PlanStatus.TIMEOUT,
                        None,
                        "+".join(w.name for w, _ in running),
                        time.perf_counter() - t0,
                    )
                mapper = next(m for w, m in running if w is first)
                running = [(w, m) for w, m in running if w is not first]
                result = _collect(first, mapper)
                if result.status in (PlanStatus.SOLVED, PlanStatus.UNSOLVABLE):
                    return PlannerResult(
                        result.status, result.steps, result.planner, time.perf_counter() - t0
                    )
                errors.append(f"{result.planner}: {result.status.value} {result.message}".strip())
                statuses.append(result.status)
            status = PlanStatus.TIMEOUT if PlanStatus.TIMEOUT in statuses else PlanStatus.ERROR
            return PlannerResult(status, None, self.name, time.perf_counter() - t0, "; ".join(errors))
        finally:
            for w, _ in running:
                w.kill()
