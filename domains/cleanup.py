"""Plan clean-up: drop consecutive steps whose effects cancel (a dissertation future-work item).

A pair of adjacent steps is dropped when the state after the second equals the state
before the first (place then grasp of the same object at the same place; open then
close). Removing such a pair leaves every later state unchanged, so the rest of the plan
stays valid. Repeated until no pair cancels.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Sequence

from domains.goal.ast import Atom, substitute
from domains.ground import GroundAction, apply, holds
from domains.model import DomainModel, Operator
from domains.providers.base import Fact

__all__ = ["drop_cancelling_steps", "instantiate", "simulate"]

logger = logging.getLogger(__name__)


def instantiate(model: DomainModel, operator: str, args: Sequence[str]) -> GroundAction:
    """The ground action of ``operator`` with ``args`` (PDDL names)."""
    op: Operator = next(o for o in model.operators if o.name == operator)
    binding = {p.name: a for p, a in zip(op.params, args, strict=True)}
    pre = substitute(op.precondition, binding)
    cond = []

    for eff in op.effects:
        domains = [model.types.members(v.type) for v in eff.vars]
        for values in itertools.product(*domains):
            b = dict(binding)
            b.update({v.name: c for v, c in zip(eff.vars, values, strict=True)})
            atom = substitute(eff.atom, b)
            assert isinstance(atom, Atom)
            fact = (atom.predicate, *(t.name for t in atom.args))
            c = substitute(eff.condition, b)
            cond.append((c, fact, eff.positive))
    return GroundAction(op.name, tuple(args), pre, (), (), tuple(cond), op.cost)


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


def drop_cancelling_steps(
    model: DomainModel, steps: Sequence[tuple[str, Sequence[str]]]
) -> list[tuple[str, tuple[str, ...]]]:
    """``steps`` (operator name, PDDL args) without adjacent pairs that cancel each other."""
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
    return plan
