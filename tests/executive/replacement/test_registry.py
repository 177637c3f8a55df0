"""The strategy registry: explicit registration, validation, ordering, entry points."""

from __future__ import annotations

from importlib import metadata
from typing import Literal

import pytest

from executive.replacement import (
    DuplicateStrategy,
    InvalidStrategy,
    ReplacementContext,
    StrategyRegistry,
    StrategyResult,
    SymbolQuery,
    TrustTable,
    UnknownStrategy,
    default_registry,
)
from executive.replacement.registry import BUILTIN_STRATEGIES, ENTRY_POINT_GROUP


class _Fixed:
    kind: Literal["location"] = "location"

    def __init__(self, name: str, confidence: float) -> None:
        self.name = name
        self.confidence = confidence

    def propose(self, query: SymbolQuery, context: ReplacementContext) -> StrategyResult:
        return StrategyResult((), "nothing")


def test_default_registry_holds_the_four_shipped_strategies() -> None:
    registry = default_registry(entry_points=False)
    assert set(registry.names()) == set(BUILTIN_STRATEGIES)
    assert [s.name for s in registry.ordered("object")] == ["affordance"]


def test_register_as_decorator_and_unregister() -> None:
    registry = StrategyRegistry()

    @registry.register
    class Mine(_Fixed):
        def __init__(self) -> None:
            super().__init__("mine", 0.5)

    assert "mine" in registry and len(registry) == 1
    assert isinstance(registry.get("mine"), Mine)
    registry.unregister("mine")
    assert "mine" not in registry


def test_duplicate_and_unknown_names_are_errors() -> None:
    registry = StrategyRegistry([_Fixed("a", 0.5)])
    with pytest.raises(DuplicateStrategy, match="'a'"):
        registry.register(_Fixed("a", 0.1))
    registry.register(_Fixed("a", 0.1), replace=True)
    assert registry.get("a").confidence == 0.1
    with pytest.raises(UnknownStrategy, match="did you mean 'a'"):
        registry.get("aa")


@pytest.mark.parametrize(
    ("obj", "fragment"),
    [
        (_Fixed("", 0.5), "name"),
        (_Fixed("x", 1.5), "confidence"),
        (_Fixed("x", float("nan")), "confidence"),
        (object(), "name"),
    ],
    ids=["empty name", "confidence above 1", "nan confidence", "not a strategy"],
)
def test_invalid_strategies_are_refused(obj: object, fragment: str) -> None:
    registry = StrategyRegistry()
    with pytest.raises(InvalidStrategy, match=fragment):
        registry.register(obj)
    assert len(registry) == 0


def test_trust_reorders_strategies() -> None:
    registry = StrategyRegistry([_Fixed("high", 0.8), _Fixed("low", 0.5)])
    trust = TrustTable()
    assert [s.name for s in registry.ordered("location", trust)] == ["high", "low"]
    for _ in range(4):
        trust.record_strategy("high", False)
    assert [s.name for s in registry.ordered("location", trust)] == ["low", "high"]


def test_entry_points_register_outside_strategies() -> None:
    registry = StrategyRegistry()
    ep = metadata.EntryPoint(
        "places", "executive.replacement.strategies.common_places:CommonPlacesStrategy", ENTRY_POINT_GROUP
    )
    assert registry.load_entry_points(entry_points=[ep]) == ["common_places"]
    broken = metadata.EntryPoint("broken", "no_such_module_here:Thing", ENTRY_POINT_GROUP)
    with pytest.raises(InvalidStrategy, match="broken"):
        registry.load_entry_points(entry_points=[broken])


def test_asking_the_person_stays_last_however_trusted() -> None:
    registry = default_registry(entry_points=False)
    trust = TrustTable()
    for _ in range(20):
        trust.record_strategy("human_feedback", True)
        trust.record_strategy("common_sense_locations", False)
    assert trust.strategy_confidence("human_feedback", 0.2) > trust.strategy_confidence(
        "common_sense_locations", 0.6
    )
    assert [s.name for s in registry.ordered("location", trust)][-1] == "human_feedback"
