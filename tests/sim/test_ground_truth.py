"""Ground truth from the physics state: on, region, held_by, contains, position; door open."""

from __future__ import annotations

import json

import pytest

from sim.ground_truth import ground_truth


def test_initial_supports_of_the_dinner_scene(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.world.step(1.0)  # let everything settle and fall asleep: truth must not need contacts
    truth = sim.truth()
    expected = {
        "red_cup": "sideboard",
        "green_cup": "sideboard",
        "plate_1": "sideboard",
        "plate_2": "sideboard",
        "blue_cup": "counter",
        "salad_bowl": "counter",
        "sponge": "counter",
        "whisk": "counter",
        "juice": "fridge_shelf",
        "milk": "fridge_shelf",
        "corn": "fridge_shelf",
        "oil": "fridge_shelf",
    }
    for name, where in expected.items():
        assert truth.objects[name].on == where, name
        assert truth.objects[name].region == where, name
        assert truth.objects[name].held_by is None
    assert truth.objects["corn"].contains == ("corn",)
    assert truth.objects["oil"].contains == ("oil",)
    assert truth.objects["salad_bowl"].contains == ()
    assert truth.doors["fridge_door"].open is False


@pytest.mark.parametrize(
    ("place", "support"),
    [
        ("placesetting_2", "dining_table"),
        ("dining_table", "dining_table"),
        ("counter", "counter"),
        ("fridge_shelf", "fridge_shelf"),
    ],
)
def test_objects_put_on_each_surface(kitchen, place: str, support: str) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    assert sim.human is not None
    xy = (0.5, -1.25) if place == "dining_table" else None  # on the table, outside both place settings
    sim.human.move_object("blue_cup", place, xy)
    sim.world.step(0.5)
    truth = sim.truth().objects["blue_cup"]
    assert truth.on == support
    assert truth.region == place
    assert truth.upright


def test_object_in_a_hand_is_held_and_on_nothing(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    assert sim.manipulation.pick("left_hand", sim.world.object_position("green_cup")).success
    truth = sim.truth().objects["green_cup"]
    assert truth.held_by == "left_hand"
    assert truth.on is None and truth.region is None


def test_door_state_follows_the_hinge(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.world.set_door_angle("fridge_door", 1.2)
    assert sim.truth().doors["fridge_door"].open is True
    sim.world.set_door_angle("fridge_door", 0.1)
    assert sim.truth().doors["fridge_door"].open is False


def test_a_fallen_object_lies_on_the_floor(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.world.set_object_pose("sponge", (1.0, 0.5, 0.3))
    sim.world.step(1.0)
    truth = ground_truth(sim.world).objects["sponge"]
    assert truth.on == "floor"
    assert truth.region is None


def test_truth_is_plain_json(kitchen) -> None:  # type: ignore[no-untyped-def]
    data = kitchen.truth().to_dict()
    text = json.dumps(data)
    assert json.loads(text)["objects"]["green_cup"]["on"] == "sideboard"
    assert set(data["objects"]["green_cup"]) >= {"on", "region", "held_by", "contains", "position"}
    assert data["doors"]["fridge_door"]["open"] is False


def test_truth_names_classes_locations_hands_and_the_robot(kitchen) -> None:  # type: ignore[no-untyped-def]
    """What the verdict needs for quantified goals and ``robotAt``: classes from the
    simulator's object list, the scenario's stand poses, the hands, the true base pose."""
    data = kitchen.truth().to_dict()
    assert data["objects"]["corn"]["class"] == "can_of_corn"
    assert data["objects"]["green_cup"]["class"] == "cup"
    assert data["locations"]["sideboard"]["stand_at"] == [0.0, 1.3, 1.5708]
    assert data["locations"]["placesetting_1"]["part_of"] == "dining_table"
    assert data["hands"] == ["left_hand", "right_hand", "human_hand"]
    assert data["robot"]["name"] == "robot"
    x, y, _ = data["robot"]["pose"]
    assert abs(x - 0.0) < 0.05 and abs(y - 1.3) < 0.05  # starts at the sideboard


def test_counted_goal_judged_on_the_simulated_world(kitchen, prior_store) -> None:  # type: ignore[no-untyped-def]
    """Two cups on the dining table: false with one cup there, true once a second stands
    there (moved by the simulated person, settled by physics)."""
    from executive.report import judge_goal
    from knowledge.prior import Ontology

    sim = kitchen
    assert sim.human is not None
    goal = "(at-least 2 (?c - cup) (objectAt ?c dining_table))"
    with Ontology.open(prior_store) as onto:
        sim.human.move_object("red_cup", "placesetting_1")
        sim.world.step(0.5)
        verdict = judge_goal(goal, sim.truth().to_dict(), classes=onto)
        assert verdict.failed == (goal,)
        assert judge_goal("(robotAt robot sideboard)", sim.truth().to_dict()).holds
        sim.human.move_object("green_cup", "placesetting_2")
        sim.world.step(0.5)
        assert judge_goal(goal, sim.truth().to_dict(), classes=onto).holds
