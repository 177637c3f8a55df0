"""Predicate providers: the strategy that turns continuous memory into one predicate's facts.

Each provider declares the predicate it computes (name and parameter types) and returns
the ground facts that hold in a working-memory snapshot, using prior knowledge where it
needs to. Providers are registered by name in a :class:`ProviderRegistry`; a user adds one
with ``registry.register(provider)`` and never edits ours.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from domains.errors import DomainError, MissingProvider

if TYPE_CHECKING:
    from domains.goal.ast import Formula
    from knowledge.prior import NavNode, PriorKnowledge
    from knowledge.working import WorkingMemorySnapshot

__all__ = [
    "Fact",
    "PredicateProvider",
    "PredicateSignature",
    "ProviderConfig",
    "ProviderContext",
    "ProviderRegistry",
    "SceneInfo",
]

logger = logging.getLogger(__name__)

#: A ground fact: the predicate name, then the memory entity names of its arguments.
Fact = tuple[str, ...]


@dataclass(frozen=True)
class PredicateSignature:
    """A predicate's name and parameter types (ontology classes)."""

    name: str
    types: tuple[str, ...]

    @property
    def arity(self) -> int:
        return len(self.types)


@dataclass(frozen=True)
class ProviderConfig:
    """Thresholds of the distance rules [m]; tolerant enough for aged, uncertain poses."""

    robot_at_distance: float = 0.35
    #: a person this close to a landmark, or to a surface reached from it, is at that landmark
    human_at_distance: float = 1.0
    object_at_distance: float = 0.25
    in_hand_distance: float = 0.08
    #: existence certainty below which an instance is left out of the domain
    min_existence: float = 0.05


@dataclass(frozen=True)
class SceneInfo:
    """Static facts of the scene that are not object poses: doors and what lies behind them.

    Attributes:
        doors: door name -> the furniture it belongs to.
        behind: location name -> the door that must be open to reach it.
        hinges: door name -> the side its hinge is on (``left`` or ``right``, seen from
            the front).
    """

    doors: Mapping[str, str] = field(default_factory=dict)
    behind: Mapping[str, str] = field(default_factory=dict)
    hinges: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ProviderContext:
    """What a provider may read: a consistent snapshot plus prior knowledge.

    ``goal`` is the request the problem is built for (memory names), or None when facts
    are computed for no request (the monitor's checks of a plan already made): providers
    of request-derived facts (``requested``) then allow what no request forbids.
    """

    snapshot: WorkingMemorySnapshot
    prior: PriorKnowledge
    config: ProviderConfig = field(default_factory=ProviderConfig)
    scene: SceneInfo = field(default_factory=SceneInfo)
    goal: Formula | None = None

    def hands(self) -> dict[str, str]:
        """Hand name -> name of the agent it belongs to."""
        return {h: a.name for a in self.snapshot.agents.values() for h in a.hands}

    def robot_hands(self) -> dict[str, str]:
        """Hands of robots -> "left"|"right" (the grasp side; from the hand's name)."""
        out: dict[str, str] = {}
        for agent in self.snapshot.agents.values():
            if agent.kind != "robot":
                continue
            for h in agent.hands:
                side = "left" if "left" in h else "right" if "right" in h else h
                out[h] = side
        return out

    def locations(self) -> tuple[NavNode, ...]:
        return self.prior.navigation.nodes()

    def relation_values(self, predicate: str) -> Iterator[tuple[tuple[str, ...], bool]]:
        """Latest told value of every ``predicate`` relation (later relations win)."""
        latest: dict[tuple[str, ...], bool] = {}
        for rel in self.snapshot.relations:
            if rel.predicate == predicate:
                latest[tuple(rel.args)] = bool(rel.value)
        yield from latest.items()


@runtime_checkable
class PredicateProvider(Protocol):
    """Computes the facts of one predicate.

    ``signature`` names the predicate and its parameter types; ``facts`` returns the
    argument tuples (memory entity names, without the predicate name) that hold now.
    """

    @property
    def signature(self) -> PredicateSignature: ...

    def facts(self, context: ProviderContext) -> Iterable[tuple[str, ...]]: ...


def distance_xy(a: tuple[float, float], b: tuple[float, float]) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


class ProviderRegistry:
    """Predicate name -> provider; the domain's predicate vocabulary is this registry."""

    def __init__(self, providers: Iterable[PredicateProvider] = ()) -> None:
        self._providers: dict[str, PredicateProvider] = {}
        for p in providers:
            self.register(p)

    def register(self, provider: PredicateProvider, *, replace: bool = False) -> PredicateProvider:
        """Add ``provider``; refuses a second provider for the same predicate unless ``replace``."""
        name = provider.signature.name
        if name in self._providers and not replace:
            raise DomainError(f"a provider for predicate {name!r} is already registered; pass replace=True")
        self._providers[name] = provider
        return provider

    def get(self, name: str, *, where: str = "") -> PredicateProvider:
        try:
            return self._providers[name]
        except KeyError:
            raise MissingProvider(name, self._providers, where=where) from None

    def names(self) -> tuple[str, ...]:
        return tuple(self._providers)

    def signatures(self) -> Mapping[str, PredicateSignature]:
        return {n: p.signature for n, p in self._providers.items()}

    def __contains__(self, name: object) -> bool:
        return name in self._providers

    def copy(self) -> ProviderRegistry:
        return ProviderRegistry(self._providers.values())

    def compute(self, names: Iterable[str], context: ProviderContext) -> set[tuple[str, ...]]:
        """Facts (predicate first) of the named predicates."""
        out: set[tuple[str, ...]] = set()
        for name in names:
            provider = self.get(name)
            for args in provider.facts(context):
                out.add((name, *args))
        return out
