"""Plan clean-up: drop or merge consecutive steps (a dissertation future-work item).

Satisficing planners return valid plans, not minimal ones; two local rewrites remove the
usual padding, each leaving every later state unchanged, so the rest of the plan stays
valid:

* a pair of adjacent steps is dropped when the state after the second equals the state
  before the first (place then grasp of the same object at the same place; open then
  close);
* a pair of adjacent steps of the same operator is merged into one step of that operator
  whose arguments each come from one of the two, when that step is applicable and reaches
  the same state (``move a b`` then ``move b c`` becomes ``move a c``: no detour through a
  place where nothing is done).

Repeated until neither applies. Then, given the goal, greedy *action elimination*
(Nakhost & Müller 2010): leave out one step and every later step that is no longer
applicable; keep the shorter plan when it still reaches the goal (the whisk put down and
picked up again, a detour to the fridge for nothing). Every plan it returns is checked
by simulation, so the result is valid whenever the input was.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Sequence
from typing import Any

from domains.goal.ast import Formula, substitute
from domains.ground import GroundAction, apply, effect_instances, holds
from domains.model import DomainModel, Operator
from domains.providers.base import Fact

__all__ = [
    "drop_cancelling_steps",
    "eliminate_steps",
    "instantiate",
    "merge_pair",
    "simplify_plan",
    "simulate",
]

#: at most this many differing argument positions are recombined when merging two steps
_MAX_MERGE_POSITIONS = 3

logger = logging.getLogger(__name__)


def instantiate(model: DomainModel, operator: str, args: Sequence[str]) -> GroundAction:
    """The ground action of ``operator`` with ``args`` (PDDL names)."""
    op: Operator = next(o for o in model.operators if o.name == operator)
    binding = {p.name: a for p, a in zip(op.params, args, strict=True)}
    pre = substitute(op.precondition, binding)
    cond = tuple(effect_instances(op, binding, model))
    return GroundAction(op.name, tuple(args), pre, (), (), cond, op.cost)


def simulate(model: DomainModel, steps: Sequence[tuple[str, Sequence[str]]]) -> list[frozenset[Fact]] | None:
    """States along the plan (initial state first), or None if a precondition fails."""
    state = frozenset(model.init)
    states = [state]
    for operator, args in steps:
        ga = instantiate(model, operator, args)
        if not holds(ga.precondition, model, state):
            return None
        state = apply(ga, state, model)
        states.append(state)
    return states


def merge_pair(
    model: DomainModel,
    first: tuple[str, tuple[str, ...]],
    second: tuple[str, tuple[str, ...]],
    before: frozenset[Fact],
    after: frozenset[Fact],
) -> tuple[str, tuple[str, ...]] | None:
    """One step of the same operator that takes ``before`` to ``after``, or None.

    Its arguments are taken position by position from ``first`` or ``second``; both
    steps themselves are not candidates.
    """
    if first[0] != second[0] or len(first[1]) != len(second[1]):
        return None
    differ = [k for k, (a, b) in enumerate(zip(first[1], second[1], strict=True)) if a != b]
    if not differ or len(differ) > _MAX_MERGE_POSITIONS:
        return None
    for choice in itertools.product((0, 1), repeat=len(differ)):
        args = list(first[1])
        for k, pick in zip(differ, choice, strict=True):
            if pick:
                args[k] = second[1][k]
        candidate = (first[0], tuple(args))
        if candidate in (first, second):
            continue
        ga = instantiate(model, *candidate)
        if holds(ga.precondition, model, before) and apply(ga, before, model) == after:
            return candidate
    return None


def drop_cancelling_steps(
    model: DomainModel, steps: Sequence[tuple[str, Sequence[str]]]
) -> list[tuple[str, tuple[str, ...]]]:
    """``steps`` (operator name, PDDL args) without adjacent pairs that cancel or merge."""
    plan = [(op, tuple(args)) for op, args in steps]
    changed = True
    while changed:
        changed = False
        states = simulate(model, plan)
        if states is None:
            return plan
        for i in range(len(plan) - 1):
            if states[i + 2] == states[i]:
                logger.debug("dropping cancelling steps %s and %s", plan[i], plan[i + 1])
                plan = plan[:i] + plan[i + 2 :]
                changed = True
                break
            merged = merge_pair(model, plan[i], plan[i + 1], states[i], states[i + 2])
            if merged is not None:
                logger.debug("merging steps %s and %s into %s", plan[i], plan[i + 1], merged)
                plan = [*plan[:i], merged, *plan[i + 2 :]]
                changed = True
                break
    return plan


Step = tuple[str, tuple[str, ...]]


def eliminate_steps(
    model: DomainModel, steps: Sequence[tuple[str, Sequence[str]]], goal: Formula
) -> list[Step]:
    """Greedy action elimination: ``steps`` without steps the goal does not need.

    For each step in turn, drop it and every later step whose precondition then fails;
    if the rest still reaches ``goal`` from the model's initial state, keep that plan and
    try the same position again. Returns ``steps`` unchanged when it is no valid plan.
    """
    plan: list[Step] = [(op, tuple(args)) for op, args in steps]
    cache: dict[Step, GroundAction] = {}

    def ground(step: Step) -> GroundAction:
        if step not in cache:
            cache[step] = instantiate(model, *step)
        return cache[step]

    states = _states(model, plan, ground)
    if states is None or not holds(goal, model, states[-1]):
        return plan
    i = 0
    while i < len(plan):
        state = states[i]
        kept: list[Step] = plan[:i]
        for step in plan[i + 1 :]:
            ga = ground(step)
            if holds(ga.precondition, model, state):
                state = apply(ga, state, model)
                kept.append(step)
        if len(kept) < len(plan) and holds(goal, model, state):
            logger.debug("action elimination: %d -> %d steps (without %s)", len(plan), len(kept), plan[i])
            plan = kept
            new_states = _states(model, plan, ground)
            assert new_states is not None
            states = new_states
        else:
            i += 1
    return plan


def _states(model: DomainModel, plan: Sequence[Step], ground: Any) -> list[frozenset[Fact]] | None:
    state = frozenset(model.init)
    states = [state]
    for step in plan:
        ga = ground(step)
        if not holds(ga.precondition, model, state):
            return None
        state = apply(ga, state, model)
        states.append(state)
    return states


def simplify_plan(
    model: DomainModel, steps: Sequence[tuple[str, Sequence[str]]], goal: Formula | None = None
) -> list[Step]:
    """Cancelling pairs dropped, detours merged, then (given ``goal``) unneeded steps eliminated."""
    plan = drop_cancelling_steps(model, steps)
    if goal is None:
        return plan
    shorter = eliminate_steps(model, plan, goal)
    return drop_cancelling_steps(model, shorter) if len(shorter) < len(plan) else shorter
