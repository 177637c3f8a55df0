"""Check a parsed goal against the domain's vocabulary and the memory's entities.

Errors name the offending symbol with its line and column. A constant that is not an
entity but is a class of the ontology ("corn" before any corn was seen) is collected and
reported as :class:`~domains.errors.NoInstance` once the rest of the goal is known to be
well formed, so the replacement manager gets every missing class at once.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field

from domains.errors import (
    ArityError,
    NoInstance,
    TypeMismatch,
    UnknownConstant,
    UnknownPredicate,
    UnknownType,
)
from domains.goal.ast import AtLeast, Atom, Const, Equals, Exists, Forall, Formula, Term, Var, walk

__all__ = ["Vocabulary", "check_goal"]

ROOT = "object"


@dataclass(frozen=True)
class Vocabulary:
    """What a goal may mention.

    Attributes:
        predicates: predicate name -> parameter types (ontology classes).
        constants: constant name -> every class it belongs to (with ancestors).
        has_class: whether a name is a class of the ontology.
        is_a: reflexive subclass test of the ontology.
        class_names: every class name (for close-match suggestions).
    """

    predicates: Mapping[str, tuple[str, ...]]
    constants: Mapping[str, frozenset[str]]
    has_class: Callable[[str], bool]
    is_a: Callable[[str, str], bool]
    class_names: Callable[[], Iterable[str]] = lambda: ()
    leaf: Mapping[str, str] = field(default_factory=dict)


def _pos(node: Term | Atom) -> tuple[int, int]:
    return node.pos


def check_goal(goal: Formula, vocabulary: Vocabulary) -> None:
    """Raise the first named error in ``goal``; then :class:`NoInstance` for missing classes.

    Raises:
        UnknownPredicate, ArityError, UnknownConstant, UnknownType, TypeMismatch, NoInstance.
    """
    missing: list[str] = []
    var_types: dict[str, str] = {}
    for node in walk(goal):
        if isinstance(node, Exists | Forall):
            for v in node.vars:
                _check_type(v.type, v.pos, vocabulary)
                var_types[v.name] = v.type
        elif isinstance(node, AtLeast):
            _check_type(node.var.type, node.var.pos, vocabulary)
            var_types[node.var.name] = node.var.type
    for node in walk(goal):
        if isinstance(node, Atom):
            _check_atom(node, vocabulary, var_types, missing)
        elif isinstance(node, Equals):
            for t in (node.left, node.right):
                if isinstance(t, Const):
                    _check_constant(t, vocabulary, missing)
    if missing:
        raise NoInstance(missing)


def _check_type(name: str, pos: tuple[int, int], vocabulary: Vocabulary) -> None:
    if name != ROOT and not vocabulary.has_class(name):
        raise UnknownType(name, vocabulary.class_names(), line=pos[0], column=pos[1])


def _check_constant(term: Const, vocabulary: Vocabulary, missing: list[str]) -> bool:
    if term.name in vocabulary.constants:
        return True
    if vocabulary.has_class(term.name):
        missing.append(term.name)
        return False
    line, col = _pos(term)
    raise UnknownConstant(term.name, vocabulary.constants, line=line, column=col)


def _check_atom(atom: Atom, vocabulary: Vocabulary, var_types: Mapping[str, str], missing: list[str]) -> None:
    line, col = atom.pos
    sig = vocabulary.predicates.get(atom.predicate)
    if sig is None:
        raise UnknownPredicate(atom.predicate, vocabulary.predicates, line=line, column=col)
    if len(sig) != len(atom.args):
        raise ArityError(atom.predicate, len(sig), len(atom.args), line=line, column=col)
    for i, (term, expected) in enumerate(zip(atom.args, sig, strict=True), start=1):
        tl, tc = _pos(term)
        if isinstance(term, Const):
            if not _check_constant(term, vocabulary, missing):
                continue  # reported as NoInstance: its type is the replacement's business
            classes = vocabulary.constants[term.name]
            if expected != ROOT and expected not in classes:
                own = vocabulary.leaf.get(term.name) or next(iter(sorted(classes)), ROOT)
                raise TypeMismatch(atom.predicate, i, term.name, expected, own, line=tl, column=tc)
        elif isinstance(term, Var):
            vtype = var_types.get(term.name, ROOT)
            if expected == ROOT or vtype == ROOT:
                continue
            if not (
                vocabulary.is_a(vtype, expected)
                or vocabulary.is_a(expected, vtype)
                or any(vtype in cls and expected in cls for cls in vocabulary.constants.values())
            ):
                raise TypeMismatch(atom.predicate, i, f"?{term.name}", expected, vtype, line=tl, column=tc)
