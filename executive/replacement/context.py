"""What a strategy is asked (a query) and what it may read while answering (the context).

Strategies get read-only views: the ontology, the navigation graph, a working-memory
snapshot, long-term memory and the responder. They never write to memory; the manager
does, after it has chosen a proposal (so a failing strategy leaves nothing behind).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from executive.replacement.classes import OntologyView
from executive.replacement.places import NavigationView
from executive.replacement.responder import Responder
from executive.replacement.trust import TrustTable
from knowledge.working import ObjectInstance

__all__ = ["LongTermView", "ReplacementContext", "SymbolQuery"]


@dataclass(frozen=True)
class SymbolQuery:
    """One goal symbol that needs a replacement or a location.

    Attributes:
        symbol: the word as the goal has it (``corn``, ``soda``, a quantifier's type).
        classes: candidate ontology classes for it, best first (may be empty: unknown word).
        affordances: verbs the request attached to it (``drink``), lower case.
        needed: how many distinct instances the goal needs (``at-least 2``: 2).
        class_name: for location queries, the class of the instance to be placed.
        refuted: places already refuted for this symbol in this request.
    """

    symbol: str
    classes: tuple[str, ...] = ()
    affordances: tuple[str, ...] = ()
    needed: int = 1
    class_name: str | None = None
    refuted: frozenset[str] = field(default_factory=frozenset)


class LongTermView(Protocol):
    """What replacement needs from long-term memory (``knowledge.longterm.LongTermMemory`` fits)."""

    def common_places(
        self,
        class_name: str,
        navigation: Any = None,
        *,
        descendants: Callable[[str], Any] | None = None,
        clustering: Any = None,
    ) -> list[Any]: ...


@dataclass(frozen=True)
class ReplacementContext:
    """Read-only knowledge a strategy may use.

    Attributes:
        ontology: class hierarchy, properties and word lookup.
        navigation: the scenario's locations.
        objects: working-memory object instances by name (a snapshot).
        longterm: long-term memory (common places), or None.
        responder: who answers questions (only the human-feedback strategy asks here).
        trust: the learned trust table (strategies may read it; the manager applies it).
    """

    ontology: OntologyView
    navigation: NavigationView
    objects: Mapping[str, ObjectInstance]
    longterm: LongTermView | None
    responder: Responder
    trust: TrustTable = field(default_factory=TrustTable)
