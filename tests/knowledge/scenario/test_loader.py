"""Scenario files: the shipped ones load, variants merge, and every mistake names file, line and field."""

from __future__ import annotations

import contextlib
from pathlib import Path

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.errors import ScenarioError
from knowledge.scenario import load_scenario, load_scenario_text, shipped_scenarios

DINNER_OBJECTS = {
    "red_cup",
    "green_cup",
    "blue_cup",
    "plate_1",
    "plate_2",
    "salad_bowl",
    "juice",
    "milk",
    "corn",
    "oil",
    "sponge",
    "whisk",
}


def test_dinner_scenario_has_the_fixed_names() -> None:
    s = load_scenario("dinner")
    assert {o.name for o in s.world.objects} == DINNER_OBJECTS
    assert {loc.name for loc in s.world.locations} == {
        "fridge",
        "fridge_shelf",
        "sideboard",
        "counter",
        "dining_table",
        "placesetting_1",
        "placesetting_2",
    }
    assert {d.name for d in s.world.doors} == {"fridge_door"}
    assert not s.world.doors[0].open
    assert s.world.agent("robot").hands == ("left_hand", "right_hand")
    assert s.world.agent("human").hands == ("human_hand",)
    assert "chair" in {f.name for f in s.world.furniture}


def test_dinner_beliefs_leave_out_corn_and_oil() -> None:
    s = load_scenario("dinner")
    believed = {b.name for b in s.beliefs.objects}
    assert believed == DINNER_OBJECTS - {"corn", "oil"}
    assert s.beliefs.robot_at == "sideboard"
    juice = next(b for b in s.beliefs.objects if b.name == "juice")
    assert (
        juice.on == "fridge_shelf" and juice.seen_ago == 600.0 and juice.class_name == "orange_juice_carton"
    )


def test_world_starting_placements_match_architecture() -> None:
    s = load_scenario("dinner")
    on = {o.name: o.on for o in s.world.objects}
    assert {n for n, loc in on.items() if loc == "sideboard"} == {
        "red_cup",
        "green_cup",
        "plate_1",
        "plate_2",
    }
    assert {n for n, loc in on.items() if loc == "counter"} == {"blue_cup", "salad_bowl", "sponge", "whisk"}
    assert {n for n, loc in on.items() if loc == "fridge_shelf"} == {"juice", "milk", "corn", "oil"}
    assert s.world.location("fridge_shelf").behind == "fridge_door"
    assert s.world.location("placesetting_1").landmark == "dining_table"


@pytest.mark.parametrize("name", shipped_scenarios())
def test_every_shipped_scenario_loads(name: str) -> None:
    assert load_scenario(name).name == name


def test_variant_removes_world_object_but_keeps_belief() -> None:
    s = load_scenario("dinner_cup_gone")
    assert "green_cup" not in {o.name for o in s.world.objects}
    assert "green_cup" in {b.name for b in s.beliefs.objects}
    assert len(s.world.objects) == len(DINNER_OBJECTS) - 1


def test_variant_overrides_a_named_entry_field_by_field() -> None:
    s = load_scenario("dinner_fridge_open")
    door = s.world.doors[0]
    assert door.open and door.of == "fridge"  # 'of' kept from the base
    assert s.beliefs.doors == {"fridge_door": True}
    assert any(o.instance == "corn" for o in s.beliefs.observations)


def _error(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        load_scenario_text(text, "bad.yaml")
    return info.value


def test_schema_error_names_line_and_field() -> None:
    err = _error(
        "scenario: x\nworld:\n  objects:\n    - {name: cup, class: cup, on: sideboard, xy: [1, 2, 3]}\n"
    )
    assert err.line == 4
    assert err.field == "world.objects[0].xy"
    assert "bad.yaml:4" in str(err)


def test_unknown_field_lists_the_allowed_ones() -> None:
    err = _error(
        "scenario: x\nworld:\n  furniture:\n"
        "    - {name: t, class: table, position: [0, 0], size: [1, 1, 1], colour: red}\n"
    )
    assert "colour" in str(err) and "allowed:" in str(err) and err.line == 4


def test_unknown_reference_suggests_close_match() -> None:
    text = (
        "scenario: x\nworld:\n  locations:\n    - {name: sideboard, class: sideboard, stand_at: [0, 0, 0],"
        " surface: {center: [0, 1], size: [1, 1], height: 0.9}}\n"
        "  objects:\n    - {name: cup, class: cup, on: sidebord, xy: [0, 1]}\n"
    )
    err = _error(text)
    assert "sidebord" in str(err) and "did you mean 'sideboard'" in str(err) and err.line == 6


def test_object_off_its_surface_is_rejected() -> None:
    text = (
        "scenario: x\nworld:\n  locations:\n    - {name: sideboard, class: sideboard, stand_at: [0, 0, 0],"
        " surface: {center: [0, 1], size: [1, 1], height: 0.9}}\n"
        "  objects:\n    - {name: cup, class: cup, on: sideboard, xy: [3, 1]}\n"
    )
    assert "is not on the surface" in str(_error(text))


def test_duplicate_names_and_keys_are_rejected() -> None:
    dup = (
        "scenario: x\nworld:\n  furniture:\n"
        "    - {name: t, class: table, position: [0, 0], size: [1, 1, 1]}\n"
        "    - {name: t, class: table, position: [2, 0], size: [1, 1, 1]}\n"
    )
    assert "duplicate furniture name 't'" in str(_error(dup))
    assert "duplicate key" in str(_error("scenario: x\nscenario: y\n"))


def test_nan_and_malformed_yaml_are_rejected() -> None:
    err = _error(
        "scenario: x\nworld:\n  furniture:\n"
        "    - {name: t, class: table, position: [.nan, 0], size: [1, 1, 1]}\n"
    )
    assert "NaN" in str(err)
    assert _error("scenario: x\nworld: [unclosed\n").line is not None
    assert "mapping" in str(_error("- just a list\n"))


def test_belief_of_unknown_object_needs_class_and_place() -> None:
    text = "extends: dinner\nscenario: y\nbeliefs:\n  objects:\n    - {name: ghost_cup}\n"
    assert "ghost_cup" in str(_error(text))


def test_unknown_shipped_name_lists_shipped_scenarios() -> None:
    with pytest.raises(ScenarioError, match=r"shipped: .*dinner"):
        load_scenario("diner")


def test_file_path_and_missing_file(tmp_path: Path) -> None:
    f = tmp_path / "v.yaml"
    f.write_text("scenario: v\nextends: dinner\nremove:\n  objects: [whisk]\n", encoding="utf-8")
    assert "whisk" not in {o.name for o in load_scenario(f).world.objects}
    with pytest.raises(ScenarioError, match="no such scenario file"):
        load_scenario(tmp_path / "missing.yaml")


def test_removing_an_unknown_entry_is_an_error(tmp_path: Path) -> None:
    f = tmp_path / "v.yaml"
    f.write_text("scenario: v\nextends: dinner\nremove:\n  objects: [spoon]\n", encoding="utf-8")
    with pytest.raises(ScenarioError, match="'spoon' is not in the base scenario"):
        load_scenario(f)


_yaml_values = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=8),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=20,
)


@settings(max_examples=150, deadline=None)
@given(_yaml_values)
def test_arbitrary_yaml_gives_scenario_error_or_a_scenario(value: object) -> None:
    text = yaml.safe_dump({"scenario": "fuzz", "world": value})
    with contextlib.suppress(ScenarioError):
        load_scenario_text(text, "fuzz.yaml")


@settings(max_examples=150, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_text_never_raises_anything_else(text: str) -> None:
    with contextlib.suppress(ScenarioError):
        load_scenario_text(text, "fuzz.yaml")
