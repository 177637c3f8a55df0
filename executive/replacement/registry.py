"""The registry of replacement strategies: each declares its kind and a prior confidence.

The manager asks strategies of a kind in order of confidence (the dissertation's
"overall strategy confidence", §6.3.1), adjusted by what the trust table learned.
Strategies are registered explicitly (``registry.register(obj)``, or as a class
decorator); outside packages add theirs through the ``taskexec.strategies`` entry-point
group, whose entries point at a strategy object or a class/factory called without
arguments. Nothing is found by scanning files.
"""

from __future__ import annotations

import importlib
import logging
import math
from collections.abc import Iterable, Iterator
from importlib import metadata
from typing import Any, Literal, Protocol, TypeVar, runtime_checkable

from executive.replacement.context import ReplacementContext, SymbolQuery
from executive.replacement.errors import DuplicateStrategy, InvalidStrategy, UnknownStrategy
from executive.replacement.proposals import StrategyResult
from executive.replacement.trust import TrustTable

__all__ = [
    "BUILTIN_STRATEGIES",
    "ENTRY_POINT_GROUP",
    "KINDS",
    "LocationStrategy",
    "ObjectStrategy",
    "Strategy",
    "StrategyKind",
    "StrategyRegistry",
    "default_registry",
]

logger = logging.getLogger(__name__)

#: Entry-point group outside packages use to add strategies.
ENTRY_POINT_GROUP = "taskexec.strategies"

StrategyKind = Literal["object", "location"]
KINDS: tuple[StrategyKind, ...] = ("object", "location")


@runtime_checkable
class ObjectStrategy(Protocol):
    """Proposes classes (or instances) that may stand in for an object the goal names.

    Attributes:
        name: unique registry key, also the ``source`` of its proposals.
        kind: ``"object"``.
        confidence: prior confidence in [0, 1]; orders the strategies of a kind.
    """

    name: str
    kind: Literal["object"]
    confidence: float

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        """Proposals for ``query.symbol`` and a note saying why (never raises for "nothing found")."""
        ...


@runtime_checkable
class LocationStrategy(Protocol):
    """Proposes places of the scenario where an instance of ``query.class_name`` may be."""

    name: str
    kind: Literal["location"]
    confidence: float

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        """Proposals (symbols are place names) and a note saying why."""
        ...


Strategy = ObjectStrategy | LocationStrategy
S = TypeVar("S")

#: The strategies that ship with taskexec: name -> (module, class); imported when used.
BUILTIN_STRATEGIES: dict[str, tuple[str, str]] = {
    "common_places": ("executive.replacement.strategies.common_places", "CommonPlacesStrategy"),
    "affordance": ("executive.replacement.strategies.affordance", "AffordanceStrategy"),
    "common_sense_locations": (
        "executive.replacement.strategies.common_sense_locations",
        "CommonSenseLocationsStrategy",
    ),
    "human_feedback": ("executive.replacement.strategies.human_feedback", "HumanFeedbackStrategy"),
}


def _check(strategy: Any) -> Strategy:
    name = getattr(strategy, "name", None)
    kind = getattr(strategy, "kind", None)
    confidence = getattr(strategy, "confidence", None)
    if not isinstance(name, str) or not name:
        raise InvalidStrategy(f"{strategy!r}: a strategy needs a non-empty string attribute 'name'")
    if kind not in KINDS:
        raise InvalidStrategy(f"strategy {name!r}: kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if (
        not isinstance(confidence, int | float)
        or isinstance(confidence, bool)
        or not math.isfinite(confidence)
        or not 0.0 <= confidence <= 1.0
    ):
        raise InvalidStrategy(f"strategy {name!r}: confidence must be a number in [0, 1], got {confidence!r}")
    if not callable(getattr(strategy, "propose", None)):
        raise InvalidStrategy(f"strategy {name!r}: needs a method propose(query, context) -> StrategyResult")
    return strategy


class StrategyRegistry:
    """Strategies by name, in registration order; ordered by confidence on request."""

    def __init__(self, strategies: Iterable[Any] = ()) -> None:
        self._by_name: dict[str, Strategy] = {}
        for s in strategies:
            self.register(s)

    def register(self, strategy: S, *, replace: bool = False) -> S:
        """Register a strategy object (or a class, instantiated without arguments); returns it.

        Usable as a class decorator: ``@registry.register`` on a strategy class registers
        an instance and leaves the class unchanged.

        Raises:
            InvalidStrategy: missing ``name``/``kind``/``confidence``/``propose`` or bad values.
            DuplicateStrategy: the name is taken and ``replace`` is False.
        """
        obj: Any = strategy() if isinstance(strategy, type) else strategy
        checked = _check(obj)
        if checked.name in self._by_name and not replace:
            raise DuplicateStrategy(checked.name)
        self._by_name[checked.name] = checked
        logger.debug(
            "registered %s strategy %r (confidence %.2f)", checked.kind, checked.name, checked.confidence
        )
        return strategy

    def unregister(self, name: str) -> Strategy:
        """Remove and return the strategy ``name``."""
        if name not in self._by_name:
            raise UnknownStrategy(name, self._by_name)
        return self._by_name.pop(name)

    def get(self, name: str) -> Strategy:
        try:
            return self._by_name[name]
        except KeyError:
            raise UnknownStrategy(name, self._by_name) from None

    def names(self) -> tuple[str, ...]:
        return tuple(self._by_name)

    def __contains__(self, name: object) -> bool:
        return name in self._by_name

    def __iter__(self) -> Iterator[Strategy]:
        return iter(tuple(self._by_name.values()))

    def __len__(self) -> int:
        return len(self._by_name)

    def ordered(self, kind: StrategyKind, trust: TrustTable | None = None) -> tuple[Strategy, ...]:
        """Strategies of ``kind``, highest (trust-adjusted) confidence first; ties keep registration order.

        Strategies that declare ``asks_person = True`` come after all others whatever
        their confidence: asking the person is the last resort, however reliable the
        answers have been.
        """
        if kind not in KINDS:
            raise InvalidStrategy(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
        pool = [s for s in self._by_name.values() if s.kind == kind]
        return tuple(
            sorted(
                pool,
                key=lambda s: (bool(getattr(s, "asks_person", False)), -self.effective_confidence(s, trust)),
            )
        )

    @staticmethod
    def effective_confidence(strategy: Strategy, trust: TrustTable | None) -> float:
        """The prior confidence, moved by the strategy's record in ``trust``."""
        if trust is None:
            return float(strategy.confidence)
        return trust.strategy_confidence(strategy.name, float(strategy.confidence))

    def load_entry_points(
        self, group: str = ENTRY_POINT_GROUP, entry_points: Iterable[metadata.EntryPoint] | None = None
    ) -> list[str]:
        """Register the strategies outside packages declare in ``group``; returns their names.

        An entry point that fails to load raises :class:`InvalidStrategy` naming it (no
        silent absence, STYLE C2).
        """
        found = metadata.entry_points(group=group) if entry_points is None else entry_points
        names: list[str] = []
        for ep in found:
            try:
                target = ep.load()
            except Exception as exc:
                raise InvalidStrategy(
                    f"entry point {ep.name!r} ({ep.value}) in {group!r} failed to load: {exc}"
                ) from exc
            obj = target() if isinstance(target, type) or not hasattr(target, "propose") else target
            self.register(obj)
            names.append(_check(obj).name)
        return names


def default_registry(*, entry_points: bool = True) -> StrategyRegistry:
    """A new registry with taskexec's four strategies (and those of installed plugins)."""
    registry = StrategyRegistry()
    for module, cls in BUILTIN_STRATEGIES.values():
        registry.register(getattr(importlib.import_module(module), cls)())
    if entry_points:
        registry.load_entry_points()
    return registry
