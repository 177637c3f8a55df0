"""How the ontology's class graph becomes PDDL types.

The ontology lets a class have several parents (a cup is a container and graspable);
PDDL's ``(either ...)`` would express that but planners support it poorly. So each class
gets one *primary* parent and the classes form a tree that is declared as ``:types``;
every other ancestor is a unary *class predicate* ``is_<class>`` that holds for the
constants of that class. A parameter (or quantified variable) whose type the tree does
not cover for all its members is declared with the lowest tree type that does, guarded
by the class predicate. See ``docs/domains.md``.

The primary parent is the parent whose ancestry contains the most of the types the
operators and predicates use (ties: the ontology's order), so the common case needs no
guard at all.
"""

from __future__ import annotations

import logging
from collections.abc import Collection, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Protocol

__all__ = ["ROOT_TYPE", "Taxonomy", "TypeSystem", "build_type_system", "class_predicate_name"]

logger = logging.getLogger(__name__)

ROOT_TYPE = "object"


class Taxonomy(Protocol):
    """What the type system needs from the ontology (``knowledge.prior.Ontology`` fits)."""

    def parents(self, name: str) -> tuple[str, ...]: ...

    def ancestors(self, name: str) -> tuple[str, ...]: ...

    def has_class(self, name: str) -> bool: ...


def class_predicate_name(class_name: str) -> str:
    """Name of the unary predicate that stands for membership of ``class_name``."""
    return f"is_{class_name}"


@dataclass(frozen=True)
class TypeSystem:
    """The declared type tree and, per class used as a type, how to express it.

    Attributes:
        parent: declared tree type -> its parent (``None`` for the root ``object``).
        classes: constant name -> every class it belongs to (its class and all ancestors).
        leaf: constant name -> its own class (its declared PDDL type).
        guarded: used types that need a class predicate -> the tree type to declare instead.
    """

    parent: Mapping[str, str | None]
    classes: Mapping[str, frozenset[str]]
    leaf: Mapping[str, str]
    guarded: Mapping[str, str] = field(default_factory=dict)

    def chain(self, type_name: str) -> list[str]:
        """``type_name`` and its tree ancestors, nearest first."""
        out: list[str] = []
        t: str | None = type_name
        while t is not None:
            out.append(t)
            t = self.parent.get(t)
        return out

    def members(self, type_name: str) -> list[str]:
        """Constants that belong to ``type_name`` (by the ontology, not the tree)."""
        if type_name == ROOT_TYPE:
            return list(self.leaf)
        return [c for c, cls in self.classes.items() if type_name in cls]

    def lca(self, a: str, b: str) -> str:
        """Lowest common tree ancestor of two declared types."""
        chain_a = self.chain(a)
        chain_b = set(self.chain(b))
        return next((t for t in chain_a if t in chain_b), ROOT_TYPE)

    def is_subtype(self, a: str, b: str) -> bool:
        """Whether declared type ``a`` lies at or below ``b`` in the tree."""
        return b == ROOT_TYPE or b in self.chain(a)

    def declared_type(self, type_name: str) -> str:
        """The tree type used where the goal or an operator says ``type_name``."""
        return self.guarded.get(type_name, type_name)

    def needs_guard(self, type_name: str) -> bool:
        return type_name in self.guarded


def _primary_parent(cls: str, taxonomy: Taxonomy, used: Collection[str]) -> str | None:
    parents = [p for p in taxonomy.parents(cls) if p != cls]
    if not parents:
        return None

    def score(p: str) -> int:
        return sum(1 for t in (p, *taxonomy.ancestors(p)) if t in used)

    best = max(parents, key=score)  # max keeps the first of equal scores
    if best == ROOT_TYPE:
        # the ontology's own class "object" (a physical object) is not PDDL's root type:
        # skip it in the tree (its members are all constants anyway) and go on above it
        return _primary_parent(ROOT_TYPE, taxonomy, used) if taxonomy.has_class(ROOT_TYPE) else None
    return best


def build_type_system(
    constant_classes: Mapping[str, str],
    used_types: Iterable[str],
    taxonomy: Taxonomy,
    extra_classes: Mapping[str, Iterable[str]] | None = None,
) -> TypeSystem:
    """Build the type tree for the constants and the types operators/goal/predicates use.

    Args:
        constant_classes: PDDL constant name -> its ontology class.
        used_types: types named by parameters, quantified variables and predicate signatures.
        taxonomy: the ontology.
        extra_classes: constant -> further classes it belongs to (with their ancestors),
            such as the contents a packaged grocery stands for.
    """
    extra_classes = extra_classes or {}
    used = set(used_types) - {ROOT_TYPE}
    parent: dict[str, str | None] = {ROOT_TYPE: None}
    classes: dict[str, frozenset[str]] = {}
    primary_cache: dict[str, str | None] = {}

    def add_chain(cls: str) -> None:
        c: str | None = cls
        seen: set[str] = set()
        while c is not None and c not in parent and c not in seen:
            seen.add(c)
            if c not in primary_cache:
                primary_cache[c] = _primary_parent(c, taxonomy, used) if taxonomy.has_class(c) else None
            p = primary_cache[c]
            parent[c] = p if p is not None else ROOT_TYPE
            c = p
        # guard against cycles in a damaged ontology: anything left points at the root

    for name, cls in constant_classes.items():
        add_chain(cls)
        anc = taxonomy.ancestors(cls) if taxonomy.has_class(cls) else ()
        more: list[str] = []
        for extra in extra_classes.get(name, ()):
            more.append(extra)
            more.extend(taxonomy.ancestors(extra) if taxonomy.has_class(extra) else ())
        classes[name] = frozenset((cls, *anc, *more))

    ts = TypeSystem(parent, classes, dict(constant_classes))
    guarded: dict[str, str] = {}
    for t in sorted(used):
        members = ts.members(t)
        if t in parent and all(t in ts.chain(constant_classes[m]) for m in members):
            continue
        if not members:
            parent.setdefault(t, ROOT_TYPE)
            continue
        # lowest tree type that covers every member
        chains = [ts.chain(constant_classes[m]) for m in members]
        common = set(chains[0]).intersection(*chains[1:])
        cover = next(x for x in chains[0] if x in common)
        guarded[t] = cover
    if guarded:
        logger.debug("types expressed by class predicates: %s", guarded)
    return TypeSystem(parent, classes, dict(constant_classes), guarded)
