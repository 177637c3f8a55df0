"""Mapping words and bddl places onto the dinner scenario; the affordance table; responders."""

from __future__ import annotations

from pathlib import Path

import pytest

from executive.replacement import (
    FixedResponder,
    Question,
    ReplacementError,
    ScriptedResponder,
    ScriptExhausted,
)
from executive.replacement.classes import candidate_classes, instances_of, package_content
from executive.replacement.places import place_at, place_for_text, places_for_class
from executive.replacement.strategies import AffordanceStrategy, load_affordance_table
from knowledge.memory import RobotMemory


@pytest.mark.parametrize(
    ("text", "place"),
    [
        ("in the fridge", "fridge_shelf"),
        ("fridge_shelf", "fridge_shelf"),
        ("It's on the counter", "counter"),
        ("on the dining table", "dining_table"),
        ("on the sideboard, I think", "sideboard"),
        ("no idea", None),
        ("", None),
    ],
)
def test_free_text_answers_name_scenario_places(
    shared_memory: RobotMemory, text: str, place: str | None
) -> None:
    assert place_for_text(shared_memory.prior.ontology, shared_memory.prior.navigation, text) == place


def test_bddl_location_classes_map_onto_scenario_places(shared_memory: RobotMemory) -> None:
    onto, nav = shared_memory.prior.ontology, shared_memory.prior.navigation
    assert places_for_class(onto, nav, "electric_refrigerator") == ["fridge_shelf"]
    assert "counter" in places_for_class(onto, nav, "countertop")
    assert "dining_table" in places_for_class(onto, nav, "breakfast_table")
    assert places_for_class(onto, nav, "floor") == [] or "floor" not in onto.class_names()


def test_place_at_finds_the_smallest_region(shared_memory: RobotMemory) -> None:
    nav = shared_memory.prior.navigation
    setting = nav.node("placesetting_1").region
    assert setting is not None
    assert place_at(nav, setting.center) == "placesetting_1"
    assert place_at(nav, (50.0, 50.0, 0.0)) is None


def test_packages_stand_for_their_content(shared_memory: RobotMemory) -> None:
    onto = shared_memory.prior.ontology
    assert package_content(onto, "carton_of_orange_juice") == "orange_juice"
    assert package_content(onto, "can_of_corn") == "corn"
    assert package_content(onto, "mug") is None
    objects = shared_memory.working.snapshot().objects
    assert [o.name for o in instances_of(onto, objects, ("beverage",))] and all(
        o.name in {"juice", "milk"} for o in instances_of(onto, objects, ("beverage",))
    )
    assert candidate_classes(onto, "corn")[0] in {"corn", "can_of_corn"}
    assert candidate_classes(onto, "zzzz") == ()


def test_affordances_come_from_classes_and_contents(shared_memory: RobotMemory) -> None:
    onto = shared_memory.prior.ontology
    strategy = AffordanceStrategy()
    assert ("drink", "instrument") in strategy.affordances(onto, "mug")
    juice = strategy.affordances(onto, "carton_of_orange_juice")
    assert ("drink", "patient") in juice and "orange_juice" in juice[("drink", "patient")]
    assert ("stir", "instrument") in strategy.affordances(onto, "whisk")
    assert ("drink", "patient") not in strategy.affordances(onto, "plate")


def test_affordance_table_errors_name_the_field(tmp_path: Path) -> None:
    assert {r.verb for r in load_affordance_table()} >= {"drink", "pour", "cut", "stir", "wipe", "eat"}
    bad = tmp_path / "a.yaml"
    bad.write_text("verbs:\n  drink:\n    drinker: {under: [beverage]}\n")
    with pytest.raises(ReplacementError, match=r"verbs\.drink\.drinker"):
        load_affordance_table(bad)
    bad.write_text("verbs:\n  drink:\n    patient: {under: beverage}\n")
    with pytest.raises(ReplacementError, match="list of names"):
        load_affordance_table(bad)


def test_scripted_and_fixed_responders() -> None:
    q = Question("confirm", "May I?", "soda", "carton_of_milk")
    scripted = ScriptedResponder([True], {"corn": "fridge"})
    assert scripted.confirm(q) is True
    with pytest.raises(ScriptExhausted, match="May I"):
        scripted.confirm(q)
    assert ScriptedResponder(strict=False).confirm(q) is False
    assert scripted.where(Question("where", "Where is the corn?", "corn")) == "fridge"
    assert scripted.where(Question("where", "Where is the oil?", "oil")) is None
    assert FixedResponder(yes=True).confirm(q) and not FixedResponder(yes=False).confirm(q)
    assert (
        FixedResponder(yes=True, locations={"oil": "counter"}).where(Question("where", "?", "oil"))
        == "counter"
    )


def test_simulated_human_answers_from_the_scenario(shared_memory: RobotMemory) -> None:
    human = FixedResponder.from_scenario(shared_memory.scenario, yes=False)
    assert human.where(Question("where", "Where is the corn?", "corn")) == "fridge_shelf"
    assert human.where(Question("where", "Where is the whisk?", "whisk")) is None
    assert human.confirm(Question("confirm", "May I?", "soda")) is False
