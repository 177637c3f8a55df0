"""Typed syntax tree of goal expressions and operator conditions.

One tree serves the user's goals and the operators' PDDL-text preconditions and
effects, so both are checked, pruned and translated by the same code. Nodes are frozen
dataclasses; source positions are kept for error messages but do not take part in
equality.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field

from domains.errors import NotAFormula

__all__ = [
    "FALSE",
    "TRUE",
    "And",
    "AtLeast",
    "Atom",
    "Const",
    "Effect",
    "Equals",
    "Exists",
    "Forall",
    "Formula",
    "Imply",
    "Not",
    "Or",
    "Term",
    "Truth",
    "TypedVar",
    "Var",
    "atoms",
    "conjuncts",
    "constants",
    "free_vars",
    "lower_counts",
    "nnf",
    "substitute",
    "substitute_consts",
    "to_text",
    "walk",
]


@dataclass(frozen=True)
class Const:
    """A constant: the PDDL name of a memory entity."""

    name: str
    pos: tuple[int, int] = field(default=(0, 0), compare=False)


@dataclass(frozen=True)
class Var:
    """A variable, written ``?name``; ``name`` excludes the question mark."""

    name: str
    pos: tuple[int, int] = field(default=(0, 0), compare=False)


Term = Const | Var


@dataclass(frozen=True)
class TypedVar:
    """A variable declaration ``?name - type`` in a quantifier or parameter list."""

    name: str
    type: str = "object"
    pos: tuple[int, int] = field(default=(0, 0), compare=False)


@dataclass(frozen=True)
class Truth:
    """A constant truth value (results of simplification)."""

    value: bool


@dataclass(frozen=True)
class Atom:
    """``(predicate arg...)``."""

    predicate: str
    args: tuple[Term, ...]
    pos: tuple[int, int] = field(default=(0, 0), compare=False)


@dataclass(frozen=True)
class Equals:
    """``(= a b)``."""

    left: Term
    right: Term


@dataclass(frozen=True)
class Not:
    arg: Formula


@dataclass(frozen=True)
class And:
    args: tuple[Formula, ...]


@dataclass(frozen=True)
class Or:
    args: tuple[Formula, ...]


@dataclass(frozen=True)
class Imply:
    left: Formula
    right: Formula


@dataclass(frozen=True)
class Exists:
    vars: tuple[TypedVar, ...]
    body: Formula


@dataclass(frozen=True)
class Forall:
    vars: tuple[TypedVar, ...]
    body: Formula


@dataclass(frozen=True)
class AtLeast:
    """Counting form ``(at-least N (?x - C) body)``: N distinct objects of class C satisfy body."""

    count: int
    var: TypedVar
    body: Formula
    pos: tuple[int, int] = field(default=(0, 0), compare=False)


Formula = Truth | Atom | Equals | Not | And | Or | Imply | Exists | Forall | AtLeast

TRUE = Truth(True)
FALSE = Truth(False)


@dataclass(frozen=True)
class Effect:
    """One literal an operator sets, optionally under a condition and for all values of ``vars``."""

    atom: Atom
    positive: bool
    condition: Formula = TRUE
    vars: tuple[TypedVar, ...] = ()


def walk(formula: Formula) -> Iterator[Formula]:
    """Yield every node of ``formula``, parents before children."""
    stack: list[Formula] = [formula]
    while stack:
        node = stack.pop()
        yield node
        if isinstance(node, Not):
            stack.append(node.arg)
        elif isinstance(node, And | Or):
            stack.extend(reversed(node.args))
        elif isinstance(node, Imply):
            stack.extend((node.right, node.left))
        elif isinstance(node, Exists | Forall | AtLeast):
            stack.append(node.body)


def conjuncts(formula: Formula) -> list[Formula]:
    """The parts of ``formula`` joined by ``and``, nested conjunctions flattened, in order."""
    if isinstance(formula, And):
        out: list[Formula] = []
        for part in formula.args:
            out.extend(conjuncts(part))
        return out
    return [formula]


def atoms(formula: Formula) -> Iterator[Atom]:
    """Every atom of ``formula`` (any polarity)."""
    for node in walk(formula):
        if isinstance(node, Atom):
            yield node


def constants(formula: Formula) -> set[str]:
    """Names of every constant mentioned in ``formula``."""
    out: set[str] = set()
    for node in walk(formula):
        if isinstance(node, Atom):
            out.update(t.name for t in node.args if isinstance(t, Const))
        elif isinstance(node, Equals):
            out.update(t.name for t in (node.left, node.right) if isinstance(t, Const))
    return out


def free_vars(formula: Formula) -> set[str]:
    """Variables of ``formula`` not bound by a quantifier inside it."""
    if isinstance(formula, Atom):
        return {t.name for t in formula.args if isinstance(t, Var)}
    if isinstance(formula, Equals):
        return {t.name for t in (formula.left, formula.right) if isinstance(t, Var)}
    if isinstance(formula, Not):
        return free_vars(formula.arg)
    if isinstance(formula, And | Or):
        return set().union(*(free_vars(a) for a in formula.args)) if formula.args else set()
    if isinstance(formula, Imply):
        return free_vars(formula.left) | free_vars(formula.right)
    if isinstance(formula, Exists | Forall):
        return free_vars(formula.body) - {v.name for v in formula.vars}
    if isinstance(formula, AtLeast):
        return free_vars(formula.body) - {formula.var.name}
    return set()


def _sub_term(term: Term, binding: Mapping[str, str]) -> Term:
    if isinstance(term, Var) and term.name in binding:
        return Const(binding[term.name], term.pos)
    return term


def substitute(formula: Formula, binding: Mapping[str, str]) -> Formula:
    """Replace free variables by constants (``binding``: variable name -> constant name)."""
    if not binding:
        return formula
    if isinstance(formula, Atom):
        return Atom(formula.predicate, tuple(_sub_term(t, binding) for t in formula.args), formula.pos)
    if isinstance(formula, Equals):
        return Equals(_sub_term(formula.left, binding), _sub_term(formula.right, binding))
    if isinstance(formula, Not):
        return Not(substitute(formula.arg, binding))
    if isinstance(formula, And):
        return And(tuple(substitute(a, binding) for a in formula.args))
    if isinstance(formula, Or):
        return Or(tuple(substitute(a, binding) for a in formula.args))
    if isinstance(formula, Imply):
        return Imply(substitute(formula.left, binding), substitute(formula.right, binding))
    if isinstance(formula, Exists | Forall):
        inner = {k: v for k, v in binding.items() if k not in {x.name for x in formula.vars}}
        return type(formula)(formula.vars, substitute(formula.body, inner))
    if isinstance(formula, AtLeast):
        inner = {k: v for k, v in binding.items() if k != formula.var.name}
        return AtLeast(formula.count, formula.var, substitute(formula.body, inner), formula.pos)
    return formula


def nnf(formula: Formula, positive: bool = True) -> Formula:
    """Negation normal form: ``not`` only directly above atoms and equalities; no ``imply``."""
    if isinstance(formula, Truth):
        return Truth(formula.value == positive)
    if isinstance(formula, Atom | Equals):
        return formula if positive else Not(formula)
    if isinstance(formula, Not):
        return nnf(formula.arg, not positive)
    if isinstance(formula, And | Or):
        args = tuple(nnf(a, positive) for a in formula.args)
        return (And if isinstance(formula, And) == positive else Or)(args)
    if isinstance(formula, Imply):
        return nnf(Or((Not(formula.left), formula.right)), positive)
    if isinstance(formula, Exists | Forall):
        body = nnf(formula.body, positive)
        keep = isinstance(formula, Exists) == positive
        return Exists(formula.vars, body) if keep else Forall(formula.vars, body)
    if isinstance(formula, AtLeast):
        return nnf(lower_counts(formula), positive)
    raise NotAFormula(formula)


def lower_counts(formula: Formula) -> Formula:
    """Compile every ``at-least`` into ``exists`` over N variables with pairwise inequality."""
    if isinstance(formula, AtLeast):
        body = lower_counts(formula.body)
        names = [f"{formula.var.name}_{i + 1}" for i in range(formula.count)]
        copies: list[Formula] = [substitute_var(body, formula.var.name, n) for n in names]
        distinct: list[Formula] = [
            Not(Equals(Var(a), Var(b))) for i, a in enumerate(names) for b in names[i + 1 :]
        ]
        typed = tuple(TypedVar(n, formula.var.type) for n in names)
        return Exists(typed, And(tuple(copies + distinct)))
    if isinstance(formula, Not):
        return Not(lower_counts(formula.arg))
    if isinstance(formula, And):
        return And(tuple(lower_counts(a) for a in formula.args))
    if isinstance(formula, Or):
        return Or(tuple(lower_counts(a) for a in formula.args))
    if isinstance(formula, Imply):
        return Imply(lower_counts(formula.left), lower_counts(formula.right))
    if isinstance(formula, Exists | Forall):
        return type(formula)(formula.vars, lower_counts(formula.body))
    return formula


def substitute_var(formula: Formula, old: str, new: str) -> Formula:
    """Rename the free variable ``old`` to ``new``."""

    def term(t: Term) -> Term:
        return Var(new, t.pos) if isinstance(t, Var) and t.name == old else t

    if isinstance(formula, Atom):
        return Atom(formula.predicate, tuple(term(t) for t in formula.args), formula.pos)
    if isinstance(formula, Equals):
        return Equals(term(formula.left), term(formula.right))
    if isinstance(formula, Not):
        return Not(substitute_var(formula.arg, old, new))
    if isinstance(formula, And | Or):
        return type(formula)(tuple(substitute_var(a, old, new) for a in formula.args))
    if isinstance(formula, Imply):
        return Imply(substitute_var(formula.left, old, new), substitute_var(formula.right, old, new))
    if isinstance(formula, Exists | Forall):
        if old in {v.name for v in formula.vars}:
            return formula
        return type(formula)(formula.vars, substitute_var(formula.body, old, new))
    if isinstance(formula, AtLeast):
        if formula.var.name == old:
            return formula
        return AtLeast(formula.count, formula.var, substitute_var(formula.body, old, new), formula.pos)
    return formula


def _term_text(t: Term) -> str:
    return f"?{t.name}" if isinstance(t, Var) else t.name


def _vars_text(vs: tuple[TypedVar, ...]) -> str:
    return " ".join(f"?{v.name} - {v.type}" for v in vs)


def to_text(formula: Formula) -> str:
    """The formula in the goal language's concrete syntax (parses back to an equal tree)."""
    if isinstance(formula, Truth):
        return "(and)" if formula.value else "(or)"
    if isinstance(formula, Atom):
        return "(" + " ".join([formula.predicate, *(_term_text(t) for t in formula.args)]) + ")"
    if isinstance(formula, Equals):
        return f"(= {_term_text(formula.left)} {_term_text(formula.right)})"
    if isinstance(formula, Not):
        return f"(not {to_text(formula.arg)})"
    if isinstance(formula, And | Or):
        word = "and" if isinstance(formula, And) else "or"
        return "(" + " ".join([word, *(to_text(a) for a in formula.args)]) + ")"
    if isinstance(formula, Imply):
        return f"(imply {to_text(formula.left)} {to_text(formula.right)})"
    if isinstance(formula, Exists | Forall):
        word = "exists" if isinstance(formula, Exists) else "forall"
        return f"({word} ({_vars_text(formula.vars)}) {to_text(formula.body)})"
    if isinstance(formula, AtLeast):
        return f"(at-least {formula.count} ({_vars_text((formula.var,))}) {to_text(formula.body)})"
    raise NotAFormula(formula)


def substitute_consts(formula: Formula, mapping: Mapping[str, str]) -> Formula:
    """Rename constants (``mapping``: old name -> new name; others kept)."""

    def term(t: Term) -> Term:
        return Const(mapping.get(t.name, t.name), t.pos) if isinstance(t, Const) else t

    if isinstance(formula, Atom):
        return Atom(formula.predicate, tuple(term(t) for t in formula.args), formula.pos)
    if isinstance(formula, Equals):
        return Equals(term(formula.left), term(formula.right))
    if isinstance(formula, Not):
        return Not(substitute_consts(formula.arg, mapping))
    if isinstance(formula, And | Or):
        return type(formula)(tuple(substitute_consts(a, mapping) for a in formula.args))
    if isinstance(formula, Imply):
        return Imply(substitute_consts(formula.left, mapping), substitute_consts(formula.right, mapping))
    if isinstance(formula, Exists | Forall):
        return type(formula)(formula.vars, substitute_consts(formula.body, mapping))
    if isinstance(formula, AtLeast):
        return AtLeast(formula.count, formula.var, substitute_consts(formula.body, mapping), formula.pos)
    return formula
