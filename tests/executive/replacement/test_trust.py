"""The learned trust table: its arithmetic, its file, and that a refuted place ranks lower next time."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from executive.replacement import (
    ScriptedResponder,
    SymbolReplacementManager,
    TrustFileError,
    TrustTable,
    default_registry,
)
from executive.replacement.trust import TRUST_FILE, Tally
from knowledge.memory import RobotMemory


def test_no_evidence_keeps_the_prior() -> None:
    assert TrustTable().strategy_confidence("common_places", 0.9) == pytest.approx(0.9)
    assert TrustTable().place_score("mug", "sideboard", 0.37) == pytest.approx(0.37)


def test_one_refutation_lowers_and_one_confirmation_raises() -> None:
    table = TrustTable(pseudo_count=2.0)
    table.record_place("can_of_corn", "counter", False)
    table.record_place("can_of_corn", "fridge_shelf", True)
    assert table.place_score("can_of_corn", "counter", 0.6) == pytest.approx(0.4)
    assert table.place_score("can_of_corn", "fridge_shelf", 0.6) == pytest.approx((1 + 1.2) / 3)


@given(st.floats(0.0, 1.0), st.integers(0, 50), st.integers(0, 50), st.floats(0.1, 10.0))
def test_posterior_stays_between_prior_and_observed_rate(prior: float, s: int, f: int, k: float) -> None:
    value = Tally(s, f).posterior(prior, k)
    assert 0.0 <= value <= 1.0
    if s + f:
        rate = s / (s + f)
        assert min(prior, rate) - 1e-12 <= value <= max(prior, rate) + 1e-12


def test_table_round_trips_through_its_file(tmp_path: Path) -> None:
    table = TrustTable.in_home(tmp_path)
    table.record_strategy("affordance", True)
    table.record_place("mug", "sideboard", False)
    table.save()
    again = TrustTable.in_home(tmp_path)
    assert again.strategy("affordance") == Tally(1, 0)
    assert again.place("mug", "sideboard") == Tally(0, 1)
    assert again.as_dict() == table.as_dict()


@pytest.mark.parametrize(
    "content",
    ["not json", json.dumps({"version": 99}), json.dumps({"version": 1, "strategies": {"a": [1, -1]}})],
    ids=["not json", "wrong version", "negative count"],
)
def test_damaged_file_is_reported_with_its_path(tmp_path: Path, content: str) -> None:
    (tmp_path / TRUST_FILE).write_text(content)
    with pytest.raises(TrustFileError, match=TRUST_FILE):
        TrustTable.in_home(tmp_path)


def _sightings(memory: RobotMemory, place: str, n: int, start: float) -> None:
    node = memory.prior.navigation.node(place)
    assert node.region is not None
    x, y, z = node.region.center
    for i in range(n):
        memory.longterm.record_observation(
            "water_glass", f"glass_{place}_{i}", (x + 0.02 * i, y, z), start - i
        )


def test_a_refuted_place_ranks_lower_in_the_next_request(memory: RobotMemory) -> None:
    """Glasses were seen 4 times at the counter and 3 times on the sideboard; the counter is refuted."""
    _sightings(memory, "counter", 4, -1000.0)
    _sightings(memory, "sideboard", 3, -2000.0)
    goal = "(exists (?g - water_glass) (objectAt ?g dining_table))"

    first = SymbolReplacementManager(
        default_registry(entry_points=False), trust=TrustTable.in_home(memory.home)
    )
    rewrite = first.rewrite(goal, memory, ScriptedResponder())
    (hyp,) = rewrite.hypotheses
    assert (hyp.location, hyp.source) == ("counter", "common_places")
    following = first.refute(hyp.name, memory, ScriptedResponder())
    assert following.location == "sideboard"
    first.conclude(memory)
    assert not memory.working.has_object(following.name)  # unchecked guesses end with the request

    second = SymbolReplacementManager(
        default_registry(entry_points=False), trust=TrustTable.in_home(memory.home)
    )
    again = second.rewrite(goal, memory, ScriptedResponder())
    assert again.hypotheses[0].location == "sideboard"
    table = TrustTable.in_home(memory.home)
    assert table.place("water_glass", "counter") == Tally(0, 1)
    assert table.strategy("common_places").failures == 1
