"""Bind the goal's quantifiers to instances from memory before planning.

Quantified goals are the planners' weak spot (MEASURED.md: "set the table" makes
lama-first erratic and pyperplan's quantifier removal explodes), while the same goal
with the cups and plates chosen beforehand behaves like an ordinary goal. So:

* ``forall`` over a class is expanded over the class's constants (always equivalent);
* each ``exists`` in the top-level conjunction is bound to constants, chosen greedily:
  an instance that already satisfies the body where it is comes first, then instances no
  other binding took, then seen instances before hypotheses, then those within reach of
  where the robot stands (its landmark reaches their place: no trip), then by
  :func:`domains.costs.instance_cost`, then name order. Pairwise inequalities inside the
  body are kept.

The bound goal implies the original one, so every plan for it is a plan for the
original; when the bound goal is unsolvable, :mod:`domains.planning` plans for the
original goal instead.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass

from domains.costs import instance_cost
from domains.goal.ast import (
    And,
    Atom,
    Const,
    Equals,
    Exists,
    Forall,
    Formula,
    Not,
    Var,
    conjuncts,
    lower_counts,
    substitute,
    walk,
)
from domains.model import DomainModel

__all__ = ["Binding", "bind_goal", "expand_foralls"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Binding:
    """The goal after binding, and which constant each quantified variable got."""

    goal: Formula
    chosen: Mapping[str, str]

    @property
    def changed(self) -> bool:
        return bool(self.chosen)


def expand_foralls(formula: Formula, model: DomainModel) -> Formula:
    """Replace top-level (conjunctive) ``forall`` by the conjunction over its class's constants."""
    if isinstance(formula, And):
        return And(tuple(expand_foralls(a, model) for a in formula.args))
    if isinstance(formula, Forall):
        parts: list[Formula] = [formula.body]
        for v in formula.vars:
            members = sorted(model.types.members(v.type))
            parts = [substitute(p, {v.name: c}) for p in parts for c in members]
        return And(tuple(expand_foralls(p, model) for p in parts))
    return formula


def bind_goal(model: DomainModel, goal: Formula | None = None) -> Binding:
    """Bind the top-level existentials of ``goal`` (default: the model's goal)."""
    goal = lower_counts(model.goal if goal is None else goal)
    goal = expand_foralls(goal, model)
    used: set[str] = set()
    chosen: dict[str, str] = {}
    parts: list[Formula] = []
    for part in conjuncts(goal):
        if isinstance(part, Exists):
            bound = _bind_exists(part, model, used, chosen)
            parts.extend(conjuncts(bound) if bound is not None else [part])
        else:
            parts.append(part)
    return Binding(And(tuple(parts)) if len(parts) != 1 else parts[0], chosen)


def _bind_exists(part: Exists, model: DomainModel, used: set[str], chosen: dict[str, str]) -> Formula | None:
    body = part.body
    binding: dict[str, str] = {}
    distinct = _inequalities(body)
    near = _within_reach(model)
    for v in part.vars:
        candidates = model.types.members(v.type)
        if not candidates:
            return None
        banned = {binding[o] for o in distinct.get(v.name, ()) if o in binding}

        def score(c: str, v_name: str = v.name) -> tuple[float, int, int, int, int, str]:
            entity = model.entities[c]
            sat = _satisfied_here(body, v_name, c, model)
            cost = round(instance_cost(entity.existence) * 100)
            return (-sat, int(c in used), int(entity.hypothesis), int(c not in near), cost, c)

        pool = [c for c in candidates if c not in banned]
        if not pool:
            return None
        best = min(pool, key=score)
        binding[v.name] = best
        used.add(best)
    for k, c in binding.items():
        chosen[k] = c
    return substitute(body, binding)


def _within_reach(model: DomainModel) -> set[str]:
    """Objects on a place the robot reaches from the landmark it stands at (no move needed)."""
    here = {f[2] for f in model.init if f[0] == "robotAt"}
    places = {f[1] for f in model.init if f[0] == "reachableFrom" and f[2] in here}
    return {f[1] for f in model.init if f[0] == "objectAt" and f[2] in places}


def _inequalities(body: Formula) -> dict[str, set[str]]:
    out: dict[str, set[str]] = {}
    for node in walk(body):
        if isinstance(node, Not) and isinstance(node.arg, Equals):
            a, b = node.arg.left, node.arg.right
            if isinstance(a, Var) and isinstance(b, Var):
                out.setdefault(a.name, set()).add(b.name)
                out.setdefault(b.name, set()).add(a.name)
    return out


def _satisfied_here(body: Formula, var: str, const: str, model: DomainModel) -> int:
    """How many positive atoms of ``body`` about ``var`` alone already hold with ``const``."""
    count = 0
    for node in walk(body):
        if (
            isinstance(node, Atom)
            and any(isinstance(t, Var) and t.name == var for t in node.args)
            and all(isinstance(t, Const) or t.name == var for t in node.args)
        ):
            fact = (node.predicate, *(const if isinstance(t, Var) else t.name for t in node.args))
            count += fact in model.init
    return count
