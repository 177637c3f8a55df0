"""Reasons a person understands for goals that cannot be reached.

Two checks, cheapest first. *Instance counting*, before any search: a counting goal
("three distinct plates on the dining table") needs at least that many instances of the
class in memory. *Relaxed reachability*, after a planner reports unsolvable: the goal
atoms that cannot be reached even when delete effects are ignored, each with why
(a static fact that is false and that no operator changes, or no operator producing it).
Where every way to an unreachable atom needs a missing static fact about its constants,
that fact is named: a plate that no hand has a grasp for can never be put anywhere, and
the answer says ``(graspable plate_1 left_hand)`` is false rather than only that the plate
cannot get there.
"""

from __future__ import annotations

import itertools
import logging
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from domains.goal.ast import (
    FALSE,
    And,
    AtLeast,
    Atom,
    Const,
    Exists,
    Formula,
    Not,
    Term,
    Var,
    atoms,
    lower_counts,
    nnf,
    to_text,
    walk,
)
from domains.ground import NotStrips, fluent_predicates, relaxed_reachable, simplify
from domains.model import DomainModel
from domains.providers.base import Fact
from domains.types import ROOT_TYPE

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


def english_list(items: Iterable[str], conjunction: str = "and") -> str:
    items = list(items)
    if len(items) <= 1:
        return "".join(items)
    return ", ".join(items[:-1]) + f" {conjunction} " + items[-1]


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
    causes = _Causes(model, reachable, static)
    reasons: list[str | tuple[_Pattern, ...]] = []  # a tuple: the causes of a group in ``blocked``
    #: unreachable atoms whose every way needs the same missing static facts, in goal order
    blocked: dict[tuple[_Pattern, ...], list[Fact]] = {}
    for node in walk(nnf(ground)):
        if isinstance(node, Atom):
            fact: Fact = (node.predicate, *(t.name for t in node.args if isinstance(t, Const)))
            if fact in reachable:
                continue
            text = _fact_text(fact, model)
            if node.predicate in static:
                reasons.append(f"{text} is false and no operator makes it true")
                continue
            missing = causes.of(fact)
            if not missing:
                reasons.append(
                    f"{text} cannot be reached from the current state by any sequence of operators"
                )
                continue
            key = tuple(missing)
            if key not in blocked:
                blocked[key] = []
                reasons.append(key)
            if fact not in blocked[key]:
                blocked[key].append(fact)
        elif isinstance(node, Not) and isinstance(node.arg, Atom):
            a = node.arg
            fact = (a.predicate, *(t.name for t in a.args if isinstance(t, Const)))
            if fact in model.init and a.predicate not in changed_to_false:
                reasons.append(f"{_fact_text(fact, model)} holds and no operator makes it false")
    texts = [r if isinstance(r, str) else _blocked_text(blocked[r], r, model) for r in reasons]
    return list(dict.fromkeys(texts))


@dataclass(frozen=True)
class _Wild:
    """An argument left open: any constant of class ``type`` (``name``: the variable, for the text)."""

    type: str
    name: str


#: entity kinds of the agents' bodies: a way that needs another agent or hand is no way (see _Causes)
_BODY = frozenset({"agent", "hand"})

#: a static fact with open arguments: predicate and arguments (PDDL names or wildcards)
_Pattern = tuple[str, tuple[str | _Wild, ...]]


class _Causes:
    """The missing static facts that block every way to a fact, found by regression.

    A way is an operator effect that produces the fact. It is blocked when a positive
    atom its precondition requires (under ``and``/``exists``) matches nothing reachable:
    a static one is named; a fluent one is regressed in turn, each of its groundings
    that the way's static atoms allow (the hand of a ``place`` is a robot hand). A way
    blocked by a missing static fact that mentions none of the explained fact's objects,
    places or doors (agents and hands do not count) is no way at all and is passed over:
    a handover into a robot hand, a grasp with the person's hand. Regression goes
    ``depth`` levels deep and grounds at most ``limit`` values per atom; beyond that, or
    for a way blocked by something else (a negation, a ``forall``), nothing is named.
    """

    def __init__(
        self,
        model: DomainModel,
        reachable: set[Fact],
        static: frozenset[str],
        depth: int = 3,
        limit: int = 16,
    ) -> None:
        self.model, self.static, self.depth, self.limit = model, static, depth, limit
        self.by_pred: dict[str, list[tuple[str, ...]]] = defaultdict(list)
        for fact in reachable:
            self.by_pred[fact[0]].append(fact[1:])
        self.members: dict[str, frozenset[str]] = {}
        self.known: dict[tuple[Fact, frozenset[str], int], list[_Pattern] | None] = {}

    def of(self, fact: Fact) -> list[_Pattern]:
        """The named causes of unreachable ``fact`` (empty: none can be named)."""
        entities = self.model.entities
        top = frozenset(c for c in fact[1:] if c not in entities or entities[c].kind not in _BODY)
        found = self._blockers(fact, top, self.depth, frozenset())
        return found or []

    def member_set(self, type_name: str) -> frozenset[str]:
        if type_name not in self.members:
            self.members[type_name] = frozenset(self.model.types.members(type_name))
        return self.members[type_name]

    def fits(self, const: str, type_name: str) -> bool:
        return type_name == ROOT_TYPE or const in self.member_set(type_name)

    def holds(self, pattern: _Pattern) -> bool:
        pred, args = pattern
        return any(
            all(a == c if isinstance(a, str) else self.fits(c, a.type) for a, c in zip(args, f, strict=True))
            for f in self.by_pred.get(pred, ())
        )

    def _blockers(
        self, fact: Fact, top: frozenset[str], depth: int, trail: frozenset[Fact]
    ) -> list[_Pattern] | None:
        """Missing static facts naming a constant of ``top`` that block every way to ``fact``;
        None when some way is not shown blocked."""
        key = (fact, top, depth)
        if key not in self.known:
            self.known[key] = self._regress(fact, top, depth, trail)
        return self.known[key]

    def _regress(
        self, fact: Fact, top: frozenset[str], depth: int, trail: frozenset[Fact]
    ) -> list[_Pattern] | None:
        named: list[_Pattern] = []
        for op in self.model.operators:
            for eff in op.effects:
                if not eff.positive or eff.atom.predicate != fact[0] or len(eff.atom.args) != len(fact) - 1:
                    continue
                scope = {p.name: p.type for p in op.params} | {v.name: v.type for v in eff.vars}
                binding = self._bind(eff.atom.args, fact[1:], scope)
                if binding is None:
                    continue
                required = _required_atoms(op.precondition, scope) + _required_atoms(eff.condition, scope)
                way = self._way(required, binding, top, depth, trail | {fact})
                if way is None:
                    return None
                named.extend(way)
        return list(dict.fromkeys(named))

    def _way(
        self,
        required: list[tuple[Atom, dict[str, str]]],
        binding: Mapping[str, str],
        top: frozenset[str],
        depth: int,
        trail: frozenset[Fact],
    ) -> list[_Pattern] | None:
        """What blocks one way ([] when it is no way at all); None when it is not blocked."""
        statics: list[_Pattern] = []
        fluents: list[tuple[Atom, dict[str, str]]] = []
        for atom, scope in required:
            pattern = _pattern(atom, binding, scope)
            if self.holds(pattern):
                continue
            if atom.predicate in self.static:
                statics.append(pattern)
            else:
                fluents.append((atom, scope))
        if statics:
            if any(not {a for a in args if isinstance(a, str)} & top for _, args in statics):
                return []
            return statics[:1]
        for atom, scope in fluents:
            found = self._fluent(atom, scope, binding, required, top, depth, trail)
            if found is not None:
                return found
        return None

    def _fluent(
        self,
        atom: Atom,
        scope: Mapping[str, str],
        binding: Mapping[str, str],
        required: list[tuple[Atom, dict[str, str]]],
        top: frozenset[str],
        depth: int,
        trail: frozenset[Fact],
    ) -> list[_Pattern] | None:
        """The blockers of every grounding of a missing fluent atom, or None."""
        if depth <= 0:
            return None
        open_vars = list(
            dict.fromkeys(t.name for t in atom.args if isinstance(t, Var) and t.name not in binding)
        )
        choices = [sorted(self.member_set(scope.get(v, ROOT_TYPE))) for v in open_vars]
        if any(len(c) > self.limit for c in choices):
            return None
        statics = [(a, s) for a, s in required if a.predicate in self.static]
        named: list[_Pattern] = []
        for values in itertools.product(*choices):
            full = dict(binding) | dict(zip(open_vars, values, strict=True))
            if not all(self.holds(_pattern(a, full, s)) for a, s in statics):
                continue  # a grounding the way's static facts rule out (a person's hand for a place)
            ground: Fact = (atom.predicate, *(str(_arg(t, full, scope)) for t in atom.args))
            if ground in trail:
                continue  # a cycle: blocked if the rest is
            found = self._blockers(ground, top, depth - 1, trail)
            if found is None:
                return None
            named.extend(found)
        return named

    def _bind(
        self, terms: tuple[Term, ...], consts: tuple[str, ...], scope: Mapping[str, str]
    ) -> dict[str, str] | None:
        binding: dict[str, str] = {}
        for term, const in zip(terms, consts, strict=True):
            if isinstance(term, Const):
                if term.name != const:
                    return None
                continue
            if binding.get(term.name, const) != const or not self.fits(
                const, scope.get(term.name, ROOT_TYPE)
            ):
                return None
            binding[term.name] = const
        return binding


def _pattern(atom: Atom, binding: Mapping[str, str], scope: Mapping[str, str]) -> _Pattern:
    return atom.predicate, tuple(_arg(t, binding, scope) for t in atom.args)


def _arg(term: Term, binding: Mapping[str, str], scope: Mapping[str, str]) -> str | _Wild:
    if isinstance(term, Const):
        return term.name
    if term.name in binding:
        return binding[term.name]
    return _Wild(scope.get(term.name, ROOT_TYPE), term.name)


def _required_atoms(formula: Formula, scope: Mapping[str, str]) -> list[tuple[Atom, dict[str, str]]]:
    """The positive atoms (under ``and``/``exists`` only) with the variable types in scope there."""
    out: list[tuple[Atom, dict[str, str]]] = []
    stack: list[tuple[Formula, dict[str, str]]] = [(formula, dict(scope))]
    while stack:
        node, sc = stack.pop()
        if isinstance(node, And):
            stack.extend((a, sc) for a in reversed(node.args))
        elif isinstance(node, Exists):
            stack.append((node.body, sc | {v.name: v.type for v in node.vars}))
        elif isinstance(node, Atom):
            out.append((node, sc))
    return out


def _pattern_text(pattern: _Pattern, model: DomainModel) -> str:
    pred, args = pattern
    names = [model.names.pddl_to_entity.get(a, a) if isinstance(a, str) else f"?{a.name}" for a in args]
    text = "(" + " ".join([pred, *names]) + ")"
    wild = [a for a in args if isinstance(a, _Wild)]
    if wild:
        text += " for some " + english_list([f"{a.type} ?{a.name}" for a in wild])
    return text


def _blocked_text(facts: list[Fact], missing: tuple[_Pattern, ...], model: DomainModel) -> str:
    """One reason for unreachable ``facts`` whose every way needs one of ``missing``."""
    what = english_list(_fact_text(f, model) for f in facts)
    needs = english_list((_pattern_text(m, model) for m in missing), "or")
    if len(missing) == 1:
        false = "holds for none" if any(isinstance(a, _Wild) for a in missing[0][1]) else "is false"
        why = f"{needs}, which {false}, and no operator makes it true"
    elif len(missing) == 2:
        why = f"{needs}; neither holds, and no operator makes either true"
    else:
        why = f"{needs}; none holds, and no operator makes any true"
    return (
        f"{what} cannot be reached from the current state by any sequence of operators: "
        f"every way there needs {why}"
    )


def _fact_text(fact: Fact, model: DomainModel) -> str:
    names = [model.names.pddl_to_entity.get(a, a) for a in fact[1:]]
    return "(" + " ".join([fact[0], *names]) + ")"


def _uninstantiated(model: DomainModel, goal: Formula) -> list[str]:
    """Classes the goal's ``exists`` (or count) ranges over that have no constant in ``model``.

    A pruned model can lack them all (no plate can be carried, so relevance keeps none);
    the goal is then false without any atom to name.
    """
    if simplify(goal, model, frozenset(model.init), frozenset()) != FALSE:
        return []
    types = [v.type for node in walk(nnf(lower_counts(goal))) if isinstance(node, Exists) for v in node.vars]
    return [t for t in dict.fromkeys(types) if not model.types.members(t)]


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
    analysed = model
    for candidate in (model, pruned):
        if candidate is None:
            continue
        try:
            reasons = relaxed_reasons(candidate, goal, EXPLAIN_MAX_ACTIONS)
            analysed = candidate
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
    lacking = _uninstantiated(analysed, goal)
    if lacking:  # the goal's exists had nothing to range over: no atom to blame, and nothing competes
        return (
            f"none of the {len(analysed.entities)} constants examined is "
            f"{english_list([f'a {t}' for t in lacking], 'or')}, as the goal needs"
        )
    return (
        "every part of the goal can be reached on its own, but not all together "
        "(they compete for the same objects, hands or places)"
    )
