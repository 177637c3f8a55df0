"""Reasons a person understands for goals that cannot be reached.

Two checks, cheapest first. *Instance counting*, before any search: a counting goal
("three distinct plates on the dining table") needs at least that many instances of the
class in memory. *Relaxed reachability*, after a planner reports unsolvable: the goal
atoms that cannot be reached even when delete effects are ignored, each with why
(a static fact that is false and that no operator changes, or no operator producing it).
"""

from __future__ import annotations

import logging
from collections.abc import Iterable

from domains.goal.ast import AtLeast, Atom, Const, Formula, Not, Var, atoms, nnf, to_text, walk
from domains.ground import NotStrips, fluent_predicates, relaxed_reachable, simplify
from domains.model import DomainModel
from domains.providers.base import Fact

__all__ = ["count_shortfall", "english_list", "explain_unsolvable", "number_word", "relaxed_reasons"]

logger = logging.getLogger(__name__)

_WORDS = [
    "zero",
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
]


def number_word(n: int) -> str:
    return _WORDS[n] if 0 <= n < len(_WORDS) else str(n)


def english_list(items: Iterable[str]) -> str:
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


def _plural(word: str, n: int) -> str:
    if n == 1:
        return word
    return word + ("es" if word.endswith(("s", "sh", "ch", "x")) else "s")


def _describe_body(node: AtLeast, model: DomainModel) -> str:
    """A short phrase for what the counted objects must satisfy ("on dining_table")."""
    v = node.var.name
    phrases = []
    for a in atoms(node.body):
        others = [t.name for t in a.args if isinstance(t, Const)]
        mentions = any(isinstance(t, Var) and t.name == v for t in a.args)
        if not mentions:
            continue
        if a.predicate == "objectAt" and others:
            phrases.append(f"on {model.names.entity(others[0])}")
        elif a.predicate == "inHand" and others:
            phrases.append(f"in {model.names.entity(others[0])}")
        else:
            phrases.append(f"with {to_text(a)}")
    return " ".join(phrases)


def count_shortfall(model: DomainModel, goal: Formula | None = None) -> str | None:
    """The reason a counting goal needs more instances than memory holds, or None.

    Only counts that must hold (not under a negation or inside an ``or``) are checked.
    """
    goal = model.goal if goal is None else goal
    reasons = []
    for node in _required(goal):
        members = sorted(model.types.members(node.var.type))
        if len(members) < node.count:
            cls = node.var.type
            need = number_word(node.count)
            what = _describe_body(node, model)
            names = [model.names.entity(m) for m in members]
            have = (
                f"only {english_list(names)} {'exist' if len(names) > 1 else 'exists'}"
                if names
                else "none exist"
            )
            reasons.append(
                f"{need} distinct {_plural(cls, node.count)}{' ' + what if what else ''} need "
                f"{need} {_plural(cls, node.count)}; {have}"
            )
    return "; ".join(reasons) if reasons else None


def _required(goal: Formula) -> Iterable[AtLeast]:
    """``at-least`` nodes reached only through ``and`` / ``exists`` / ``forall``."""
    from domains.goal.ast import And, Exists, Forall

    stack = [goal]
    while stack:
        node = stack.pop()
        if isinstance(node, AtLeast):
            yield node
        elif isinstance(node, And):
            stack.extend(node.args)
        elif isinstance(node, Exists | Forall):
            stack.append(node.body)


def static_reasons(model: DomainModel, goal: Formula | None = None) -> list[str]:
    """Goal literals over static predicates that are false now, so false forever.

    No grounding is needed, and the answer does not depend on pruning: a static goal fact
    mentions only goal constants, whose facts every pruned model keeps.
    """
    goal = model.goal if goal is None else goal
    static = frozenset(model.predicates) - fluent_predicates(model)
    ground = simplify(goal, model, frozenset(model.init), frozenset())
    reasons = []
    for node in walk(nnf(ground)):
        if isinstance(node, Atom) and node.predicate in static:
            fact: Fact = (node.predicate, *(t.name for t in node.args if isinstance(t, Const)))
            if fact not in model.init:
                reasons.append(f"{_fact_text(fact, model)} is false and no operator makes it true")
        elif isinstance(node, Not) and isinstance(node.arg, Atom) and node.arg.predicate in static:
            a = node.arg
            fact = (a.predicate, *(t.name for t in a.args if isinstance(t, Const)))
            if fact in model.init:
                reasons.append(f"{_fact_text(fact, model)} holds and no operator makes it false")
    return list(dict.fromkeys(reasons))


def relaxed_reasons(
    model: DomainModel, goal: Formula | None = None, max_actions: int | None = None
) -> list[str]:
    """Goal literals that cannot hold even when delete effects are ignored, with why.

    Raises:
        NotStrips: the relaxed grounding needs more than ``max_actions`` actions.
    """
    goal = model.goal if goal is None else goal
    reachable, _ = relaxed_reachable(model, max_actions=max_actions)
    static = frozenset(model.predicates) - fluent_predicates(model)
    changed_to_false = {e.atom.predicate for op in model.operators for e in op.effects if not e.positive}
    ground = simplify(goal, model, frozenset(model.init), frozenset())  # expands quantifiers only
    reasons: list[str] = []
    for node in walk(nnf(ground)):
        if isinstance(node, Atom):
            fact: Fact = (node.predicate, *(t.name for t in node.args if isinstance(t, Const)))
            if fact in reachable:
                continue
            text = _fact_text(fact, model)
            if node.predicate in static:
                reasons.append(f"{text} is false and no operator makes it true")
            else:
                reasons.append(
                    f"{text} cannot be reached from the current state by any sequence of operators"
                )
        elif isinstance(node, Not) and isinstance(node.arg, Atom):
            a = node.arg
            fact = (a.predicate, *(t.name for t in a.args if isinstance(t, Const)))
            if fact in model.init and a.predicate not in changed_to_false:
                reasons.append(f"{_fact_text(fact, model)} holds and no operator makes it false")
    return list(dict.fromkeys(reasons))


def _fact_text(fact: Fact, model: DomainModel) -> str:
    names = [model.names.pddl_to_entity.get(a, a) for a in fact[1:]]
    return "(" + " ".join([fact[0], *names]) + ")"


#: relaxed groundings larger than this are explained on the pruned model instead
EXPLAIN_MAX_ACTIONS = 4000


def explain_unsolvable(
    model: DomainModel, goal: Formula | None = None, pruned: DomainModel | None = None
) -> str:
    """One sentence on why ``goal`` cannot be reached in ``model``.

    The relaxed analysis grounds every operator; on a large memory it is bounded
    (:data:`EXPLAIN_MAX_ACTIONS`) and then run on the ``pruned`` model, the part of memory
    the goal can need.
    """
    goal = model.goal if goal is None else goal
    shortfall = count_shortfall(model, goal)
    if shortfall:
        return shortfall
    reasons: list[str] | None = None
    for candidate in (model, pruned):
        if candidate is None:
            continue
        try:
            reasons = relaxed_reasons(candidate, goal, EXPLAIN_MAX_ACTIONS)
            break
        except NotStrips:
            continue
    if reasons is None:  # too large to analyse even when pruned: say so rather than fail
        return (
            f"no plan was found, and the problem is too large (over {EXPLAIN_MAX_ACTIONS} ground "
            "actions) to tell which part of the goal is unreachable"
        )
    if reasons:
        return "; ".join(reasons)
    return (
        "every part of the goal can be reached on its own, but not all together "
        "(they compete for the same objects, hands or places)"
    )
