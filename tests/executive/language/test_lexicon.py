"""Lexicon: phrases for classes and entities, built from Protocol-shaped sources."""

from __future__ import annotations

import pytest

from executive.language import Lexicon, LexiconError
from executive.language.lexicon import phrase_key

from .conftest import SMALL_TAXONOMY, SmallOntology, SmallSnapshot, _Obj, build_small_lexicon


def test_phrase_key_joins_words_with_underscores() -> None:
    assert phrase_key("Place-Setting") == "place_setting"
    assert phrase_key("  salad   bowl ") == "salad_bowl"


def test_entities_are_found_by_name_head_noun_and_class(small_lexicon: Lexicon) -> None:
    assert [e.name for e in small_lexicon.entities_for("green_cup")] == ["green_cup"]
    assert sorted(e.name for e in small_lexicon.entities_for("cup")) == ["blue_cup", "green_cup", "red_cup"]
    # "mug" is a synonym of the class cup, not a word of any name
    assert sorted(e.name for e in small_lexicon.entities_for("mug")) == ["blue_cup", "green_cup", "red_cup"]
    assert [e.name for e in small_lexicon.entities_for("setting")] == ["placesetting_1", "placesetting_2"]


def test_a_label_x_of_y_names_its_class_weakly_under_y(small_lexicon: Lexicon) -> None:
    # "corn" is a synonym of can_of_corn and the label of corn: both strong matches
    assert set(small_lexicon.classes_for("corn")) == {"can_of_corn", "corn"}
    # "juice" names the class juice strongly; the weak match carton_of_juice is not used then
    assert small_lexicon.classes_for("juice") == ("juice",)
    assert small_lexicon.weak_class_phrases.get("juice") is None


def test_agents_hands_locations_and_doors_are_entities(small_lexicon: Lexicon) -> None:
    assert small_lexicon.robot == "robot"
    assert small_lexicon.human_hand == "human_hand"
    assert small_lexicon.robot_hands == ("left_hand", "right_hand")
    assert small_lexicon.entities["left_hand"].owner == "robot"
    assert small_lexicon.door_of("fridge") == "fridge_door"
    assert small_lexicon.door_of("dining_table") is None


def test_things_put_in_the_fridge_go_on_its_shelf(small_lexicon: Lexicon) -> None:
    assert small_lexicon.placement_in("fridge") == "fridge_shelf"
    assert small_lexicon.placement_in("dining_table") == "dining_table"
    assert small_lexicon.placement_in("juice") == "juice"


def test_common_class_prefers_the_named_class_then_the_nearest_shared_ancestor(
    small_lexicon: Lexicon,
) -> None:
    cups = list(small_lexicon.entities_for("cup"))
    assert small_lexicon.common_class(cups) == "cup"
    mixed = [small_lexicon.entities["red_cup"], small_lexicon.entities["plate_1"]]
    assert small_lexicon.common_class(mixed) == "graspable"
    assert small_lexicon.common_class(cups, ("container",)) == "container"


def test_an_instance_of_a_class_the_ontology_lacks_is_refused() -> None:
    with pytest.raises(LexiconError, match="teapot"):
        Lexicon.build(SmallOntology(SMALL_TAXONOMY), SmallSnapshot(objects={"pot_1": _Obj("teapot")}))


def test_the_lexicon_follows_memory(small_lexicon: Lexicon) -> None:
    lexicon = build_small_lexicon({"yellow_cup": "cup"})
    assert [e.name for e in lexicon.entities_for("cup")] == ["yellow_cup"]
    assert "yellow_cup" not in small_lexicon.entities
