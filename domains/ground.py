"""Grounding of the typed model: simplification, relaxed reachability, STRIPS compilation.

Three uses: the relaxed (delete-free) reachability analysis behind the unsolvability
explanations, the evaluation of ground formulas in a state (plan clean-up, binding), and
the compilation of a small pruned problem to plain STRIPS for pyperplan, which supports
neither negative preconditions, equality nor quantifiers.
"""

from __future__ import annotations

import itertools
import logging
from collections import defaultdict
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

from domains.errors import NotAFormula
from domains.goal.ast import (
    FALSE,
    TRUE,
    And,
    AtLeast,
    Atom,
    Const,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Truth,
    Var,
    lower_counts,
    nnf,
    substitute,
)
from domains.model import DomainModel, Operator
from domains.providers.base import Fact

__all__ = [
    "GroundAction",
    "NotStrips",
    "StripsTask",
    "apply",
    "compile_strips",
    "dnf",
    "effect_instances",
    "fluent_predicates",
    "ground_operator",
    "holds",
    "relaxed_reachable",
    "simplify",
]

logger = logging.getLogger(__name__)


class NotStrips(Exception):
    """The problem cannot be compiled to STRIPS within the limits (internal; choose another engine)."""


def fluent_predicates(model: DomainModel) -> frozenset[str]:
    """Predicates some operator changes; every other predicate is static."""
    return frozenset(e.atom.predicate for op in model.operators for e in op.effects)


def _and(parts: Iterable[Formula]) -> Formula:
    out: list[Formula] = []
    for p in parts:
        if p == FALSE:
            return FALSE
        if p == TRUE:
            continue
        out.extend(p.args if isinstance(p, And) else (p,))
    return TRUE if not out else out[0] if len(out) == 1 else And(tuple(out))


def _or(parts: Iterable[Formula]) -> Formula:
    out: list[Formula] = []
    for p in parts:
        if p == TRUE:
            return TRUE
        if p == FALSE:
            continue
        out.extend(p.args if isinstance(p, Or) else (p,))
    return FALSE if not out else out[0] if len(out) == 1 else Or(tuple(out))


def simplify(
    formula: Formula,
    model: DomainModel,
    facts: frozenset[Fact] | set[Fact],
    static: frozenset[str] | None = None,
) -> Formula:
    """Evaluate what can be evaluated in a ground formula.

    Quantifiers are expanded over the constants of their class, equalities decided, and
    atoms decided against ``facts`` when their predicate is in ``static`` (all predicates
    when ``static`` is None: then the result is TRUE or FALSE).
    """
    f = formula
    if isinstance(f, Truth):
        return f
    if isinstance(f, Atom):
        if static is None or f.predicate in static:
            key = (f.predicate, *(t.name for t in f.args))
            return TRUE if key in facts else FALSE
        return f
    if isinstance(f, Equals):
        if isinstance(f.left, Const) and isinstance(f.right, Const):
            return TRUE if f.left.name == f.right.name else FALSE
        return f
    if isinstance(f, Not):
        inner = simplify(f.arg, model, facts, static)
        if isinstance(inner, Truth):
            return Truth(not inner.value)
        return Not(inner)
    if isinstance(f, And):
        parts = []
        for a in f.args:
            s = simplify(a, model, facts, static)
            if s == FALSE:
                return FALSE
            parts.append(s)
        return _and(parts)
    if isinstance(f, Or):
        parts = []
        for a in f.args:
            s = simplify(a, model, facts, static)
            if s == TRUE:
                return TRUE
            parts.append(s)
        return _or(parts)
    if isinstance(f, Imply):
        return simplify(Or((Not(f.left), f.right)), model, facts, static)
    if isinstance(f, Exists | Forall):
        domains = [model.types.members(v.type) for v in f.vars]
        parts = []
        for values in itertools.product(*domains):
            binding = {v.name: c for v, c in zip(f.vars, values, strict=True)}
            s = simplify(substitute(f.body, binding), model, facts, static)
            if isinstance(f, Exists) and s == TRUE:
                return TRUE
            if isinstance(f, Forall) and s == FALSE:
                return FALSE
            parts.append(s)
        return _or(parts) if isinstance(f, Exists) else _and(parts)
    if isinstance(f, AtLeast):
        return simplify(lower_counts(f), model, facts, static)
    raise NotAFormula(f)


def holds(formula: Formula, model: DomainModel, facts: frozenset[Fact] | set[Fact]) -> bool:
    """Whether a ground formula is true in the state ``facts``."""
    return simplify(formula, model, facts, None) == TRUE


def dnf(formula: Formula, limit: int = 64) -> list[list[tuple[Fact, bool]]]:
    """Disjunctive normal form of a quantifier-free ground formula, as literal lists.

    Raises:
        NotStrips: more than ``limit`` clauses.
    """
    f = nnf(formula)

    def rec(node: Formula) -> list[list[tuple[Fact, bool]]]:
        if isinstance(node, Truth):
            return [[]] if node.value else []
        if isinstance(node, Atom):
            return [[((node.predicate, *(_name(t) for t in node.args)), True)]]
        if isinstance(node, Not) and isinstance(node.arg, Atom):
            a = node.arg
            return [[((a.predicate, *(_name(t) for t in a.args)), False)]]
        if isinstance(node, Or):
            out: list[list[tuple[Fact, bool]]] = []
            for part in node.args:
                out.extend(rec(part))
                if len(out) > limit:
                    raise NotStrips("too many disjuncts")
            return out
        if isinstance(node, And):
            acc: list[list[tuple[Fact, bool]]] = [[]]
            for part in node.args:
                nxt = []
                for left in acc:
                    for right in rec(part):
                        nxt.append(left + right)
                        if len(nxt) > limit:
                            raise NotStrips("too many disjuncts")
                acc = nxt
            return acc
        raise NotStrips(f"cannot put {node!r} in DNF")

    clauses = rec(f)
    consistent = []
    for clause in clauses:
        pos = {lit for lit, sign in clause if sign}
        neg = {lit for lit, sign in clause if not sign}
        if not pos & neg:
            consistent.append(list(dict.fromkeys(clause)))
    return consistent


def _name(t: object) -> str:
    if isinstance(t, Const):
        return t.name
    raise NotStrips(f"free variable {t!r} in a ground formula")


@dataclass(frozen=True)
class GroundAction:
    """A ground operator instance: its precondition (simplified) and its literal effects."""

    operator: str
    args: tuple[str, ...]
    precondition: Formula
    add: tuple[Fact, ...]
    delete: tuple[Fact, ...]
    conditional: tuple[tuple[Formula, Fact, bool], ...] = ()
    cost: float = 1.0

    @property
    def label(self) -> str:
        return "(" + " ".join((self.operator, *self.args)) + ")"


def _top_positive_atoms(f: Formula) -> list[Atom]:
    n = nnf(f)
    out: list[Atom] = []
    stack = [n]
    while stack:
        x = stack.pop()
        if isinstance(x, And):
            stack.extend(x.args)
        elif isinstance(x, Atom):
            out.append(x)
    return out


def _effects(
    op: Operator,
    binding: Mapping[str, str],
    model: DomainModel,
    facts: frozenset[Fact],
    static: frozenset[str],
) -> tuple[list[Fact], list[Fact], list[tuple[Formula, Fact, bool]]]:
    add: list[Fact] = []
    delete: list[Fact] = []
    cond: list[tuple[Formula, Fact, bool]] = []
    for condition, fact, positive in effect_instances(op, binding, model):
        c = simplify(condition, model, facts, static)
        if c == FALSE:
            continue
        if c == TRUE:
            (add if positive else delete).append(fact)
        else:
            cond.append((c, fact, positive))
    return add, delete, cond


def effect_instances(
    op: Operator, binding: Mapping[str, str], model: DomainModel
) -> Iterator[tuple[Formula, Fact, bool]]:
    """Each effect of ``op`` under ``binding`` as (condition, fact, positive), with an effect's
    ``forall`` variables ranging over the members of their types."""
    for eff in op.effects:
        domains = [model.types.members(v.type) for v in eff.vars]
        for values in itertools.product(*domains):
            b = dict(binding)
            b.update({v.name: c for v, c in zip(eff.vars, values, strict=True)})
            atom = substitute(eff.atom, b)
            assert isinstance(atom, Atom)
            yield substitute(eff.condition, b), (atom.predicate, *(_name(t) for t in atom.args)), eff.positive


def ground_operator(
    op: Operator, model: DomainModel, reachable: set[Fact], static: frozenset[str], statics: frozenset[Fact]
) -> Iterator[GroundAction]:
    """Instances of ``op`` whose positive top-level preconditions are in ``reachable``."""
    by_pred: dict[str, list[Fact]] = defaultdict(list)
    for fact in reachable:
        by_pred[fact[0]].append(fact)
    atoms_ = [
        a for a in _top_positive_atoms(op.precondition) if all(isinstance(t, Var | Const) for t in a.args)
    ]
    params = {p.name for p in op.params}
    atoms_ = [a for a in atoms_ if all(isinstance(t, Const) or t.name in params for t in a.args)]
    atoms_.sort(key=lambda a: len(by_pred.get(a.predicate, ())))
    members = {p.name: set(model.types.members(p.type)) for p in op.params}

    def join(k: int, binding: dict[str, str]) -> Iterator[dict[str, str]]:
        if k == len(atoms_):
            yield binding
            return
        atom = atoms_[k]
        for fact in by_pred.get(atom.predicate, ()):
            b = dict(binding)
            ok = True
            for t, c in zip(atom.args, fact[1:], strict=True):
                if isinstance(t, Const):
                    ok = t.name == c
                elif t.name in b:
                    ok = b[t.name] == c
                else:
                    ok = c in members[t.name]
                    b[t.name] = c
                if not ok:
                    break
            if ok:
                yield from join(k + 1, b)

    for partial in join(0, {}):
        free = [p for p in op.params if p.name not in partial]
        for values in itertools.product(*(sorted(members[p.name]) for p in free)):
            binding = dict(partial)
            binding.update({p.name: c for p, c in zip(free, values, strict=True)})
            pre = simplify(substitute(op.precondition, binding), model, statics, static)
            if pre == FALSE:
                continue
            add, delete, cond = _effects(op, binding, model, statics, static)
            yield GroundAction(
                op.name,
                tuple(binding[p.name] for p in op.params),
                pre,
                tuple(add),
                tuple(delete),
                tuple(cond),
                op.cost,
            )


def relaxed_reachable(
    model: DomainModel, max_rounds: int = 1000, max_actions: int | None = None
) -> tuple[set[Fact], list[GroundAction]]:
    """Facts reachable when delete effects are ignored, and the ground actions that fire.

    Negative preconditions count as satisfiable (an over-approximation), so a fact that is
    not in the result cannot be reached in the real problem either.

    Raises:
        NotStrips: more than ``max_actions`` ground actions (when a limit is given).
    """
    static = frozenset(model.predicates) - fluent_predicates(model)
    statics = frozenset(f for f in model.init if f[0] in static)
    reachable: set[Fact] = set(model.init)
    actions: dict[tuple[str, tuple[str, ...]], GroundAction] = {}
    for _ in range(max_rounds):
        before = len(reachable)
        for op in model.operators:
            for ga in ground_operator(op, model, reachable, static, statics):
                key = (ga.operator, ga.args)
                if not _relaxed_ok(ga.precondition, reachable):
                    continue
                actions.setdefault(key, ga)
                if max_actions is not None and len(actions) > max_actions:
                    raise NotStrips(f"more than {max_actions} ground actions")
                reachable.update(ga.add)
                reachable.update(fact for _, fact, positive in ga.conditional if positive)
        if len(reachable) == before:
            break
    return reachable, list(actions.values())


def _relaxed_ok(f: Formula, reachable: set[Fact]) -> bool:
    """Whether ``f`` can hold when every atom in ``reachable`` may be true or false."""
    n = nnf(f)

    def rec(x: Formula) -> bool:
        if isinstance(x, Truth):
            return x.value
        if isinstance(x, Atom):
            return (x.predicate, *(_name(t) for t in x.args)) in reachable
        if isinstance(x, Not):
            return True
        if isinstance(x, And):
            return all(rec(a) for a in x.args)
        if isinstance(x, Or):
            return any(rec(a) for a in x.args)
        if isinstance(x, Equals):
            return True
        return True

    return rec(n)


def apply(action: GroundAction, facts: frozenset[Fact], model: DomainModel) -> frozenset[Fact]:
    """The state after ``action`` (conditional effects evaluated in ``facts``)."""
    state = set(facts)
    delete = list(action.delete)
    add = list(action.add)
    for cond, fact, positive in action.conditional:
        if holds(cond, model, facts):
            (add if positive else delete).append(fact)
    state.difference_update(delete)
    state.update(add)
    return frozenset(state)


@dataclass
class StripsTask:
    """A STRIPS compilation: ground actions with positive preconditions only.

    Negative literals ``not p(x)`` become atoms of a complement predicate ``not_p``.
    Attributes:
        actions: (ground action, precondition literals (fact, positive)) per STRIPS action.
        goal_clauses: the goal in DNF.
        negated: facts whose complement atom is maintained.
    """

    actions: list[tuple[GroundAction, list[tuple[Fact, bool]]]]
    goal_clauses: list[list[tuple[Fact, bool]]]
    negated: set[Fact] = field(default_factory=set)
    init: frozenset[Fact] = frozenset()


def compile_strips(model: DomainModel, goal: Formula, max_actions: int = 3000) -> StripsTask:
    """Compile ``model`` with ground ``goal`` to STRIPS for pyperplan.

    Raises:
        NotStrips: conditional effects on fluents, a goal or precondition with too many
            disjuncts, or more than ``max_actions`` reachable ground actions.
    """
    _, ground = relaxed_reachable(model, max_actions=max_actions)
    static = frozenset(model.predicates) - fluent_predicates(model)
    statics = frozenset(f for f in model.init if f[0] in static)
    actions: list[tuple[GroundAction, list[tuple[Fact, bool]]]] = []
    negated: set[Fact] = set()
    # Canonical order (by label, clauses sorted): grounding walks sets, whose order depends
    # on PYTHONHASHSEED, and pyperplan's tie-breaking follows the order it is given.
    for ga in sorted(ground, key=lambda g: g.label):
        if ga.conditional:
            raise NotStrips(f"conditional effect in {ga.label}")
        for clause in sorted(sorted(c) for c in dnf(ga.precondition, limit=8)):
            actions.append((ga, clause))
            negated.update(f for f, sign in clause if not sign)
    g = simplify(goal, model, statics, static)
    goal_clauses = sorted(sorted(c) for c in dnf(g, limit=16))
    for clause in goal_clauses:
        negated.update(f for f, sign in clause if not sign)
    return StripsTask(actions, goal_clauses, negated, model.init)
