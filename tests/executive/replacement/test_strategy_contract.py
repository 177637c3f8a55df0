"""One contract, run over every registered strategy (STYLE practice 17).

Whatever a strategy knows, it answers a query with a note and proposals that the manager
can use: its own name as source, confidences in [0, 1], best first, symbols that name a
place of the scenario (location strategies) or a class/instance with enough instances
(object strategies); it never writes to working memory, and it never raises for
"nothing found".
"""

from __future__ import annotations

import pytest

from executive.replacement import (
    ReplacementContext,
    ScriptedResponder,
    StrategyResult,
    SymbolQuery,
    TrustTable,
    default_registry,
)
from executive.replacement.classes import candidate_classes, instances_of
from knowledge.memory import RobotMemory

REGISTRY = default_registry()  # with installed plugins: they keep the contract too


def _queries(memory: RobotMemory) -> list[SymbolQuery]:
    onto = memory.prior.ontology
    return [
        SymbolQuery("corn", candidate_classes(onto, "corn"), (), 1, "can_of_corn"),
        SymbolQuery(
            "corn", candidate_classes(onto, "corn"), (), 1, "can_of_corn", frozenset({"fridge_shelf"})
        ),
        SymbolQuery("soda", candidate_classes(onto, "soda"), ("drink",), 1),
        SymbolQuery("soft_drink", ("soft_drink",), ("drink",), 2),
        SymbolQuery("whisk", ("whisk",), ("stir",), 1, "whisk"),
        SymbolQuery("blorp", (), ("frobnicate",), 1),
    ]


@pytest.mark.parametrize("name", REGISTRY.names())
def test_strategy_keeps_the_contract(name: str, shared_memory: RobotMemory) -> None:
    memory = shared_memory
    strategy = REGISTRY.get(name)
    assert strategy.kind in ("object", "location")
    assert 0.0 <= strategy.confidence <= 1.0
    responder = ScriptedResponder(locations={"corn": "on the counter", "whisk": "I don't know"})
    before = memory.working.snapshot()
    ctx = ReplacementContext(
        memory.prior.ontology,
        memory.prior.navigation,
        before.objects,
        memory.longterm,
        responder,
        TrustTable(),
    )
    for query in _queries(memory):
        result = strategy.propose(query, ctx)
        assert isinstance(result, StrategyResult)
        assert result.note, f"{name} gave no reason for {query.symbol}"
        confidences = [p.confidence for p in result.proposals]
        assert confidences == sorted(confidences, reverse=True)
        for p in result.proposals:
            assert p.source == name
            assert 0.0 <= p.confidence <= 1.0
            assert p.explanation
            if strategy.kind == "location":
                assert memory.prior.navigation.node(p.symbol).region is not None
            else:
                pool = (
                    [before.objects[p.symbol]]
                    if p.symbol in before.objects
                    else instances_of(memory.prior.ontology, before.objects, (p.symbol,))
                )
                assert len(pool) >= query.needed
                assert p.symbol not in query.classes
    assert memory.working.snapshot().revision == before.revision


def test_registry_orders_location_strategies_with_the_person_last() -> None:
    order = [s.name for s in REGISTRY.ordered("location")]
    assert order[0] == "common_places"
    assert order[-1] == "human_feedback"
    assert order.index("common_sense_locations") == 1
