"""From memory and a goal to a checked plan: the pipeline every request and replan runs.

1. build the model from a memory snapshot and check the goal (named errors; a class
   with no instance becomes an *unsolvable* result naming it, for the replacement manager);
2. count instances for counting goals (answers "not enough plates" without searching);
3. bind the goal's quantifiers to instances (:mod:`domains.binding`);
4. prune to the relevant constants (:mod:`domains.relevance`) and plan;
5. sound fallbacks: unsolvable when pruned -> retry on the full problem; unsolvable when
   bound -> retry with the original quantified goal (hypothesis-aware costs then decide
   which instances to use);
6. simplify the plan (:mod:`domains.cleanup`: cancelling pairs, detours, steps the goal
   does not need), map names back to memory, and explain an unsolvable goal
   (:mod:`domains.explain`).
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from domains.binding import bind_goal
from domains.cleanup import simplify_plan
from domains.errors import NoInstance, NoProblemGenerated
from domains.explain import count_shortfall, explain_unsolvable, static_reasons
from domains.generate import DomainInputs, GeneratedProblem, build_model, inputs_from_memory, to_up
from domains.goal.ast import FALSE, Exists, Forall, Formula, constants, lower_counts, to_text, walk
from domains.ground import simplify
from domains.model import DomainModel
from domains.planners.base import PlannerResult, PlanStatus
from domains.planners.registry import DEFAULT_PLANNER, PlannerRegistry, default_planners
from domains.relevance import relevant_constants

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory

__all__ = ["Attempt", "PlanStep", "PlanningResult", "plan_goal"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class PlanStep:
    """One step: the operator and its arguments as memory entity names."""

    operator: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return "(" + " ".join((self.operator, *self.args)) + ")"


@dataclass(frozen=True)
class Attempt:
    """One planner call of the pipeline."""

    goal: str
    pruned: bool
    constants: int
    status: str
    planner: str
    time: float


@dataclass
class PlanningResult:
    """The answer to a planning request.

    Attributes:
        status: "solved", "unsolvable", "timeout" or "error".
        steps: the plan in memory names (empty when not solved).
        reason: why the goal cannot be reached (None when solved).
        missing: classes the goal names that have no instance in memory.
        timings: seconds spent in ``generate`` (model + UP problems), ``planning``, ``total``.
        attempts: every planner call made.
        generated: the UP problem the plan was found for (None if none was built).
        model: the full (unpruned) model, goal as given.
    """

    status: str
    steps: tuple[PlanStep, ...] = ()
    reason: str | None = None
    missing: tuple[str, ...] = ()
    planner: str = ""
    timings: dict[str, float] = field(default_factory=dict)
    attempts: list[Attempt] = field(default_factory=list)
    generated: GeneratedProblem | None = None
    model: DomainModel | None = None
    pddl_steps: tuple[tuple[str, tuple[str, ...]], ...] = ()
    removed_steps: int = 0

    @property
    def solved(self) -> bool:
        return self.status == "solved"

    def to_json(self) -> dict[str, Any]:
        return {
            "status": self.status,
            "plan": [str(s) for s in self.steps],
            "steps": [{"operator": s.operator, "args": list(s.args)} for s in self.steps],
            "reason": self.reason,
            "missing": list(self.missing),
            "planner": self.planner,
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
            "attempts": [a.__dict__ for a in self.attempts],
            "removed_steps": self.removed_steps,
        }

    def up_plan(self, generated: GeneratedProblem | None = None) -> Any:
        """The plan as a UP ``SequentialPlan`` over ``generated`` (default: the one solved)."""
        from unified_planning.plans import ActionInstance, SequentialPlan

        target = generated or self.generated
        if target is None:
            raise NoProblemGenerated(
                f"no problem was generated for this {self.status} result; give up_plan the GeneratedProblem"
            )
        problem = target.problem
        actions = {op: name for name, op in target.actions.items()}
        out = []
        for op, args in self.pddl_steps:
            action = problem.action(actions[op])
            out.append(ActionInstance(action, tuple(problem.object(a) for a in args)))
        return SequentialPlan(out, environment=problem.environment)


def _has_quantifiers(goal: Formula) -> bool:
    return any(isinstance(n, Exists | Forall) for n in walk(lower_counts(goal)))


def plan_goal(
    source: RobotMemory | DomainInputs,
    goal: Formula | str,
    *,
    planner: str = DEFAULT_PLANNER,
    timeout: float = 30.0,
    prune: bool = True,
    bind: bool = True,
    cleanup: bool = True,
    planners: PlannerRegistry | None = None,
    relevance: Callable[[DomainModel], set[str]] = relevant_constants,
) -> PlanningResult:
    """Plan for ``goal`` on the current memory.

    Args:
        source: the robot memory (a snapshot is taken) or prepared inputs.
        goal: goal text in the goal language, or a parsed formula.
        planner: a registered planner name ("auto", "fast-downward", "pyperplan").
        timeout: wall-clock budget for all planner calls together [s].
        prune / bind / cleanup: switch off relevance pruning, binding, clean-up.
        planners: the planner registry (default: :func:`default_planners`).
        relevance: the relevance analysis (constants to keep); the full problem is tried
            whenever the pruned one is unsolvable, so a wrong analysis costs time, not plans.

    Raises:
        GoalSyntaxError, UnknownPredicate, UnknownConstant, UnknownType, ArityError,
        TypeMismatch: the goal is malformed. UnknownPlanner: no such planner.
    """
    t0 = time.perf_counter()
    registry = planners or default_planners()
    engine = registry.create(planner)
    inputs = source if isinstance(source, DomainInputs) else inputs_from_memory(source)
    timings: dict[str, float] = {"generate": 0.0, "planning": 0.0}
    try:
        model = build_model(inputs, goal)
    except NoInstance as exc:
        timings["total"] = time.perf_counter() - t0
        return PlanningResult("unsolvable", reason=str(exc), missing=exc.names, timings=timings)
    timings["generate"] += time.perf_counter() - t0
    shortfall = count_shortfall(model) or "; ".join(static_reasons(model))
    if not shortfall and simplify(model.goal, model, frozenset(model.init), frozenset()) == FALSE:
        # false in every state (an empty (or), a quantifier over nothing): no planner is asked,
        # and unified-planning refuses such a goal with an internal error
        shortfall = f"the goal {to_text(model.goal)} is false whatever the world is, so no plan can reach it"
    if shortfall:
        timings["total"] = time.perf_counter() - t0
        return PlanningResult("unsolvable", reason=shortfall, timings=timings, model=model)

    deadline = t0 + timeout
    attempts: list[Attempt] = []
    plans: list[tuple[Formula, bool]] = []
    original = model.goal
    if bind:
        bound = bind_goal(model)
        plans.append((bound.goal, True))
        if bound.changed or bound.goal != original:
            plans.append((original, False))
    else:
        plans.append((original, False))

    last: PlannerResult | None = None
    last_pruned: DomainModel | None = None
    for goal_f, _ in plans:
        gmodel = model.with_goal(goal_f)
        variants: list[DomainModel] = []
        if prune:
            pruned = gmodel.restrict(relevance(gmodel) | constants(goal_f))
            variants.append(pruned)
            last_pruned = pruned
            if len(pruned.entities) < len(gmodel.entities):
                variants.append(gmodel)
        else:
            variants.append(gmodel)
        for variant in variants:
            remaining = deadline - time.perf_counter()
            if remaining <= 0.05:
                break
            tg = time.perf_counter()
            costs = _has_quantifiers(goal_f) and bool(variant.hypotheses())
            generated = to_up(variant, costs=costs)
            timings["generate"] += time.perf_counter() - tg
            tp = time.perf_counter()
            result = engine.solve(generated, remaining)
            timings["planning"] += time.perf_counter() - tp
            last = result
            attempts.append(
                Attempt(
                    to_text(goal_f),
                    variant is not gmodel,
                    len(variant.entities),
                    result.status.value,
                    result.planner,
                    round(result.time, 4),
                )
            )
            if result.status == PlanStatus.SOLVED and result.steps is not None:
                return _solved(result, generated, model, variant, cleanup, timings, attempts, t0)
            if result.status in (PlanStatus.TIMEOUT, PlanStatus.ERROR):
                break
        if last is not None and last.status in (PlanStatus.TIMEOUT, PlanStatus.ERROR):
            break
    timings["total"] = time.perf_counter() - t0
    if last is None or last.status == PlanStatus.TIMEOUT:
        reason = f"no plan found within {timeout:g} s"
        proven = [a for a in attempts if a.pruned and a.status == "unsolvable"]
        if proven and last_pruned is not None:
            why = explain_unsolvable(last_pruned.with_goal(model.goal))
            reason = (
                f"no plan exists with the {proven[-1].constants} constants the goal can need ({why}); "
                f"the search over the whole memory ({len(model.entities)} constants) found none "
                f"within {timeout:g} s"
            )
        timings["total"] = time.perf_counter() - t0
        return PlanningResult(
            "timeout",
            reason=reason,
            timings=timings,
            attempts=attempts,
            model=model,
            planner=last.planner if last else planner,
        )
    if last.status == PlanStatus.ERROR:
        return PlanningResult(
            "error",
            reason=last.message,
            timings=timings,
            attempts=attempts,
            model=model,
            planner=last.planner,
        )
    te = time.perf_counter()
    reason = explain_unsolvable(model, pruned=last_pruned.with_goal(model.goal) if last_pruned else None)
    timings["explain"] = time.perf_counter() - te
    timings["total"] = time.perf_counter() - t0
    return PlanningResult(
        "unsolvable", reason=reason, timings=timings, attempts=attempts, model=model, planner=last.planner
    )


def _solved(
    result: PlannerResult,
    generated: GeneratedProblem,
    model: DomainModel,
    variant: DomainModel,
    cleanup: bool,
    timings: dict[str, float],
    attempts: list[Attempt],
    t0: float,
) -> PlanningResult:
    assert result.steps is not None
    ops: Mapping[str, str] = generated.actions
    steps = [(ops[name], tuple(args)) for name, args in result.steps]
    removed = 0
    if cleanup and len(steps) > 1:
        cleaned = simplify_plan(variant, steps, lower_counts(variant.goal))
        removed = len(steps) - len(cleaned)
        steps = cleaned
    names = model.names
    plan = tuple(PlanStep(op, tuple(names.entity(a) for a in args)) for op, args in steps)
    timings["total"] = time.perf_counter() - t0
    return PlanningResult(
        "solved", plan, None, (), result.planner, timings, attempts, generated, model, tuple(steps), removed
    )
