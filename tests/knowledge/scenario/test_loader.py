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


# -- impossible worlds (knowledge/scenario/consistency.py) --------------------------------


def test_furniture_overlapping_furniture_is_rejected_at_its_line() -> None:
    text = (
        "scenario: odd\nextends: dinner\nworld:\n  furniture:\n"
        "    - {name: stool, class: stool, position: [0.3, 2.0], size: [0.4, 0.4, 0.5]}\n"
    )
    err = _error(text)
    assert "'stool' overlaps 'sideboard'" in str(err) and err.source == "bad.yaml" and err.line == 5


def test_furniture_that_only_touches_is_allowed() -> None:
    """A stool flush against the sideboard's side (x from 0.7) touches it and is possible."""
    text = (
        "scenario: odd\nextends: dinner\nworld:\n  furniture:\n"
        "    - {name: stool, class: stool, position: [0.9, 2.1], size: [0.4, 0.4, 0.5]}\n"
    )
    assert any(f.name == "stool" for f in load_scenario_text(text, "ok.yaml").world.furniture)


def test_a_stand_pose_inside_furniture_is_rejected() -> None:
    text = (
        "scenario: odd\nextends: dinner\nworld:\n  locations:\n"
        "    - {name: sideboard, class: sideboard, stand_at: [0.0, 2.0, 1.5708]}\n"
    )
    err = _error(text)
    assert "stand_at" in str(err) and "inside furniture 'sideboard'" in str(err) and err.line == 5


def test_an_agent_starting_inside_furniture_is_rejected() -> None:
    """The person's start in the middle of the dining table's top is between its legs: the
    top is over the floor there, so what stands on the floor is judged, and a start on a
    leg is rejected."""
    head = "scenario: odd\nextends: dinner\nworld:\n  agents:\n"
    between_legs = head + "    - {name: human, kind: human, pose: [0.5, -1.0, 0.0]}\n"
    assert load_scenario_text(between_legs, "ok.yaml").world.agent_pose("human")[:2] == (0.5, -1.0)
    on_a_leg = head + "    - {name: human, kind: human, pose: [-0.14, -0.66, 0.0]}\n"
    err = _error(on_a_leg)
    assert "'human' starts inside furniture 'dining_table'" in str(err) and err.line == 5


def test_two_objects_in_one_spot_are_rejected() -> None:
    text = (
        "scenario: odd\nextends: dinner\nworld:\n  objects:\n"
        "    - {name: twin_cup, class: cup, on: sideboard, xy: [-0.3, 2.06]}\n"
    )
    err = _error(text)
    assert "'green_cup' and 'twin_cup' stand in one spot" in str(err) and err.line == 5


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-3.0, 3.0), y=st.floats(-3.0, 3.0))
def test_a_stool_anywhere_loads_or_is_rejected_for_an_overlap(x: float, y: float) -> None:
    """Wherever a 40 cm stool is put, the loader either builds the world or names the piece
    it overlaps, and it is rejected exactly when its footprint meets another's."""
    from knowledge.geometry import footprints_overlap

    text = (
        "scenario: odd\nextends: dinner\nworld:\n  furniture:\n"
        f"    - {{name: stool, class: stool, position: [{x:.4f}, {y:.4f}], size: [0.4, 0.4, 0.5]}}\n"
    )
    x, y = round(x, 4), round(y, 4)
    base = load_scenario("dinner").world.furniture
    hits = [
        f.name
        for f in base
        if footprints_overlap(
            ((x, y), 0.0, (0.2, 0.2)), (f.position, f.yaw, (f.size[0] / 2, f.size[1] / 2)), -1e-6
        )
    ]
    try:
        load_scenario_text(text, "s.yaml")
    except ScenarioError as err:
        assert (hits and f"overlaps {hits[0]!r}" in str(err)) or "inside furniture" in str(err), str(err)
    else:
        assert not hits


@pytest.mark.parametrize("rgba", ["[1, 0, 0]", "[1, 0, 0, 1, 1]", "[1.5, 0, 0, 1]", "red"])
def test_a_particle_colour_is_four_numbers_in_0_to_1(rgba: str) -> None:
    err = _error(
        "scenario: x\nworld:\n  objects:\n"
        "    - {name: corn, class: can_of_corn, on: counter, xy: [2, 2], particles: 3,"
        f" particle_rgba: {rgba}}}\n"
    )
    assert err.line == 4 and err.field is not None and "particle_rgba" in err.field
