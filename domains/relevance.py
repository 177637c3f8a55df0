"""Backward relevance analysis: hand the planner only the constants the goal can need.

Memory may hold hundreds of objects and dozens of locations, and Fast Downward's
grounding grows with their product. Starting from the goal's literals, the analysis
regresses through every operator effect that can achieve a needed literal (with the
right polarity), collecting the operator's precondition literals with the parameters the
match binds; unbound parameters become *typed wildcards* (any constant of the
parameter's class). Every initial fact that matches a needed literal makes its constants
relevant (where a relevant object is now, which door a location lies behind). A needed
literal that already holds initially is not regressed further.

The last rule is what keeps the result small, and it is not sound on its own (a fact
that holds now may have to be re-achieved with an object nobody mentioned). Soundness
comes from :func:`domains.planning.plan_goal`, which retries on the full problem
whenever the pruned one is unsolvable.

That retry only covers a pruned problem that is harder than the full one. Dropping
constants makes a universally quantified goal easier instead (``forall`` over place
settings holds at once when none is left), so every constant of a type the goal
quantifies universally is kept.
"""

from __future__ import annotations

import logging
from collections import defaultdict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from domains.goal.ast import (
    And,
    Atom,
    Const,
    Equals,
    Exists,
    Forall,
    Formula,
    Not,
    Or,
    Truth,
    Var,
    lower_counts,
    nnf,
)
from domains.model import DomainModel

__all__ = ["Literal", "Wild", "literals_of", "prune", "relevant_constants"]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Wild:
    """A wildcard argument: any constant of class ``type``."""

    type: str


Arg = str | Wild
Literal = tuple[str, tuple[Arg, ...], bool]


def literals_of(
    formula: Formula, scope: Mapping[str, str], params: Mapping[str, Arg] | None = None
) -> list[Literal]:
    """Literals of ``formula`` in negation normal form, with their polarity.

    Args:
        formula: a precondition or goal.
        scope: variable -> type for free variables (operator parameters).
        params: variable -> bound value (a constant or a wildcard); missing ones are wild.
    """
    params = dict(params or {})
    out: list[Literal] = []
    stack: list[tuple[Formula, dict[str, str]]] = [(nnf(lower_counts(formula)), dict(scope))]
    while stack:
        node, sc = stack.pop()
        if isinstance(node, Atom | Not) and not isinstance(node, Truth):
            positive = isinstance(node, Atom)
            atom = node if isinstance(node, Atom) else node.arg
            if not isinstance(atom, Atom):
                continue  # negated equality
            args: list[Arg] = []
            for t in atom.args:
                if isinstance(t, Const):
                    args.append(t.name)
                elif t.name in params:
                    args.append(params[t.name])
                else:
                    args.append(Wild(sc.get(t.name, "object")))
            out.append((atom.predicate, tuple(args), positive))
        elif isinstance(node, And | Or):
            stack.extend((a, sc) for a in node.args)
        elif isinstance(node, Exists | Forall):
            inner = dict(sc)
            for v in node.vars:
                inner[v.name] = v.type
            stack.append((node.body, inner))
        elif isinstance(node, Equals | Truth):
            continue
    return out


class _Analysis:
    def __init__(self, model: DomainModel) -> None:
        self.model = model
        self.members: dict[str, frozenset[str]] = {}
        self.init_by_pred: dict[str, list[tuple[str, ...]]] = defaultdict(list)
        for fact in model.init:
            self.init_by_pred[fact[0]].append(fact[1:])
        self.achievers: dict[tuple[str, bool], list[tuple[int, int]]] = defaultdict(list)
        for i, op in enumerate(model.operators):
            for j, eff in enumerate(op.effects):
                self.achievers[(eff.atom.predicate, eff.positive)].append((i, j))

    def member_set(self, type_name: str) -> frozenset[str]:
        if type_name not in self.members:
            self.members[type_name] = frozenset(self.model.types.members(type_name))
        return self.members[type_name]

    def matches(self, arg: Arg, const: str) -> bool:
        if isinstance(arg, Wild):
            return arg.type == "object" or const in self.member_set(arg.type)
        return arg == const

    def narrower(self, a: Wild, b: Wild) -> Wild:
        if a.type == "object":
            return b
        if b.type == "object":
            return a
        return a if self.member_set(a.type) <= self.member_set(b.type) else b

    def run(self, goal: Formula) -> set[str]:
        from domains.goal.ast import constants as consts_of

        relevant: set[str] = set(consts_of(goal)) & set(self.model.entities)
        for type_name in _universal_types(goal):
            relevant.update(self.member_set(type_name))
        queue: list[Literal] = literals_of(goal, {})
        seen: set[Literal] = set()
        while queue:
            lit = queue.pop()
            if lit in seen:
                continue
            seen.add(lit)
            pred, args, positive = lit
            relevant.update(a for a in args if isinstance(a, str))
            holds = False
            for fact in self.init_by_pred.get(pred, ()):
                if all(self.matches(a, c) for a, c in zip(args, fact, strict=True)):
                    relevant.update(fact)
                    holds = holds or positive
            if not positive and all(isinstance(a, str) for a in args):
                holds = (pred, *args) not in self.model.init
            if holds:
                continue
            for i, j in self.achievers.get((pred, positive), ()):
                op = self.model.operators[i]
                eff = op.effects[j]
                types = {p.name: p.type for p in op.params} | {v.name: v.type for v in eff.vars}
                binding: dict[str, Arg] = {}
                ok = True
                for term, want in zip(eff.atom.args, args, strict=True):
                    if isinstance(term, Const):
                        if not (
                            self.matches(want, term.name) if isinstance(want, Wild) else want == term.name
                        ):
                            ok = False
                            break
                        continue
                    have = binding.get(term.name)
                    if isinstance(want, str):
                        if isinstance(have, str) and have != want:
                            ok = False
                            break
                        if not self.matches(Wild(types.get(term.name, "object")), want):
                            ok = False
                            break
                        binding[term.name] = want
                    elif not isinstance(have, str):
                        base = Wild(types.get(term.name, "object"))
                        binding[term.name] = self.narrower(want, base if have is None else have)
                if not ok:
                    continue
                scope = dict(types) | _exists_vars(op.precondition)
                required = And(tuple(_required_atoms(op.precondition)))
                for b in self.refine(op.precondition, scope, binding):
                    if not self.possible(required, scope, b):
                        continue
                    for new in literals_of(op.precondition, scope, b) + literals_of(eff.condition, scope, b):
                        if new not in seen:
                            queue.append(new)
        return relevant

    def possible(self, required: Formula, scope: Mapping[str, str], binding: Mapping[str, Arg]) -> bool:
        """False when a static atom the precondition requires matches no initial fact.

        Nothing makes a static atom true, so an achiever whose binding needs a missing one
        (a handover to a hand no person has; a door behind a place that has none) can
        never apply and adds nothing relevant.
        """
        for pred, args, positive in literals_of(required, scope, binding):
            if not positive or self.fluent_first_last((pred, args, positive)):
                continue
            if not any(
                all(self.matches(a, c) for a, c in zip(args, fact, strict=True))
                for fact in self.init_by_pred.get(pred, ())
            ):
                return False
        return True

    def fluent_first_last(self, lit: Literal) -> bool:
        """Whether some operator changes the literal's predicate (False: static)."""
        return (lit[0], True) in self.achievers or (lit[0], False) in self.achievers

    def binding_order(self, lit: Literal) -> tuple[bool, int]:
        """Static literals first, then those with fewer wild arguments."""
        return (self.fluent_first_last(lit), sum(isinstance(a, Wild) for a in lit[1]))

    def refine(
        self, pre: Formula, scope: Mapping[str, str], binding: dict[str, Arg], limit: int = 8
    ) -> list[dict[str, Arg]]:
        """Bind wild parameters through initial facts of literals whose other arguments are bound.

        ``inHand(?src, ?h)`` with ``contains(?src, corn)`` in the same precondition: ``?src``
        becomes each container that holds corn now, instead of any pourable object. Static
        literals bind first (``reachableFrom(counter, ?b)``: the landmark to stand at is
        the counter's, not any landmark), one wild argument at a time; a fluent literal
        may bind two (``contains(?src, ?x)``: the containers and what they hold now). The
        variables of the precondition's top-level ``exists`` are bound like parameters.
        """
        bindings = [dict(binding)]
        changed = True
        while changed:
            changed = False
            out: list[dict[str, Arg]] = []
            for b in bindings:
                split = None
                for pred, args, positive in sorted(literals_of(pre, scope, b), key=self.binding_order):
                    wild = [k for k, a in enumerate(args) if isinstance(a, Wild)]
                    fluent = self.fluent_first_last((pred, args, positive))
                    if not positive or not 1 <= len(wild) <= (2 if fluent else 1):
                        continue
                    values = {
                        tuple(fact[k] for k in wild)
                        for fact in self.init_by_pred.get(pred, ())
                        if all(self.matches(a, c) for a, c in zip(args, fact, strict=True))
                    }
                    if not values or len(values) > limit:
                        continue
                    names = [self.param_at(pre, scope, b, pred, args, k) for k in wild]
                    if any(n is None for n in names) or len(set(names)) != len(names):
                        continue
                    split = [
                        dict(b, **{str(n): v for n, v in zip(names, vs, strict=True)})
                        for vs in sorted(values)
                    ]
                    break
                if split is None:
                    out.append(b)
                else:
                    out.extend(split)
                    changed = True
            bindings = out[: limit * 4]
        return bindings

    @staticmethod
    def param_at(
        pre: Formula,
        scope: Mapping[str, str],
        binding: Mapping[str, Arg],
        pred: str,
        args: tuple[Arg, ...],
        k: int,
    ) -> str | None:
        """The parameter (free variable) at position ``k`` of the literal ``pred(args)``."""
        from domains.goal.ast import atoms as atoms_of

        for atom in atoms_of(pre):
            if atom.predicate != pred or len(atom.args) != len(args):
                continue
            t = atom.args[k]
            if isinstance(t, Var) and t.name in scope and t.name not in binding:
                ok = all(
                    (isinstance(u, Const) and u.name == a)
                    or (isinstance(u, Var) and binding.get(u.name) == a)
                    or (isinstance(a, Wild) and isinstance(u, Var) and u.name not in binding)
                    for u, a in zip(atom.args, args, strict=True)
                )
                if ok:
                    return t.name
        return None


def _universal_types(goal: Formula) -> set[str]:
    """Types of the variables a ``forall`` binds in the goal's negation normal form."""
    out: set[str] = set()
    stack = [nnf(lower_counts(goal))]
    while stack:
        node = stack.pop()
        if isinstance(node, And | Or):
            stack.extend(node.args)
        elif isinstance(node, Exists | Forall):
            if isinstance(node, Forall):
                out.update(v.type for v in node.vars)
            stack.append(node.body)
    return out


def _required_atoms(pre: Formula) -> list[Atom]:
    """The positive atoms every state satisfying ``pre`` has (under ``and``/``exists`` only)."""
    out: list[Atom] = []
    stack = [pre]
    while stack:
        node = stack.pop()
        if isinstance(node, And):
            stack.extend(node.args)
        elif isinstance(node, Exists):
            stack.append(node.body)
        elif isinstance(node, Atom):
            out.append(node)
    return out


def _exists_vars(pre: Formula) -> dict[str, str]:
    """Variables (name -> type) of the ``exists`` at the top of a precondition (under ``and`` only)."""
    out: dict[str, str] = {}
    stack = [pre]
    while stack:
        node = stack.pop()
        if isinstance(node, And):
            stack.extend(node.args)
        elif isinstance(node, Exists):
            out.update({v.name: v.type for v in node.vars})
            stack.append(node.body)
    return out


def relevant_constants(model: DomainModel, goal: Formula | None = None) -> set[str]:
    """Constants the goal can need, plus every agent and hand (see the module docstring)."""
    found = _Analysis(model).run(model.goal if goal is None else goal)
    found.update(k for k, e in model.entities.items() if e.kind in ("agent", "hand"))
    return found


def prune(model: DomainModel, keep: Iterable[str] = ()) -> DomainModel:
    """The model restricted to its relevant constants (and ``keep``)."""
    relevant = relevant_constants(model) | set(keep)
    pruned = model.restrict(relevant)
    logger.debug("relevance: kept %d of %d constants", len(pruned.entities), len(model.entities))
    return pruned
