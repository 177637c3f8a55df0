"""The memory facade: scenario beliefs into working memory, long-term seeding, persistence."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from knowledge.errors import ScenarioError
from knowledge.memory import RobotMemory, navigation_from_world
from knowledge.scenario import load_scenario, load_scenario_text
from knowledge.working import MotionModel


def test_beliefs_load_as_aged_uncertain_instances(dinner_memory: RobotMemory) -> None:
    snap = dinner_memory.working.snapshot()
    assert set(snap.objects) == {
        "red_cup",
        "green_cup",
        "blue_cup",
        "plate_1",
        "plate_2",
        "salad_bowl",
        "juice",
        "milk",
        "sponge",
        "whisk",
    }
    cup = snap.objects["green_cup"]
    assert cup.class_name == "cup" and cup.motion_model is MotionModel.STATIC
    assert cup.last_seen == pytest.approx(0.0)  # seen 600 s before the start at t = 600 s
    # the covariance grew from the sighting's sigma with the static motion model
    assert np.trace(cup.covariance) > 3 * 0.03**2
    assert snap.time == pytest.approx(600.0)
    # upright on the sideboard: centre above the surface at 0.9 m
    assert cup.pose.position[2] > 0.9
    assert snap.agents["robot"].pose.position[:2].tolist() == pytest.approx([0.0, 1.3])
    assert any(
        r.predicate == "open" and r.args == ("fridge_door",) and r.value is False for r in snap.relations
    )


def test_a_class_placed_lying_is_believed_lying_as_the_simulator_builds_it(
    dinner_memory: RobotMemory,
) -> None:
    """The whisk lies on the counter: its centre 3 cm over the top (its 6 cm thickness), not
    14 cm (half its length), and its long axis (the model's z) horizontal along the scenario's yaw."""
    from sim.scene import build_world

    whisk = dinner_memory.working.object("whisk").pose
    counter = dinner_memory.scenario.support_height("counter")
    assert whisk.position[2] == pytest.approx(counter + 0.03, abs=1e-6)
    w, x, y, z = whisk.orientation
    long_axis = np.array([2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)])
    assert abs(long_axis[2]) < 1e-6 and abs(long_axis[1]) == pytest.approx(1.0, abs=1e-6)
    world = build_world(dinner_memory.scenario.world)
    sim_quat = world.model.body(world.objects["whisk"].body_id).quat
    assert abs(float(np.dot(sim_quat, whisk.orientation))) == pytest.approx(1.0, abs=1e-5)


def test_navigation_graph_has_landmarks_placements_and_paths() -> None:
    graph = navigation_from_world(load_scenario("dinner").world)
    assert {n.name for n in graph.landmarks()} == {"fridge", "sideboard", "counter", "dining_table"}
    assert graph.node("fridge_shelf").landmark == "fridge"
    assert graph.node("placesetting_1").parent_location == "dining_table"
    assert graph.shortest_path("placesetting_2", "fridge_shelf")[0] == "dining_table"
    inside = graph.placement_containing((0.2, -0.8, 0.8))
    assert inside is not None and inside.name == "placesetting_1"
    on_sideboard = graph.placement_containing((0.0, 2.1, 0.95))
    assert on_sideboard is not None and on_sideboard.name == "sideboard"


def test_longterm_is_seeded_once_and_keeps_what_was_learned(memory_home: Path) -> None:
    scenario = load_scenario("dinner")
    with RobotMemory.open(memory_home, scenario) as memory:
        first = len(memory.longterm.observations())
        memory.longterm.record_trial("grasp", True)
        places = memory.longterm.common_places("bowl", memory.prior.navigation)
        assert places and places[0].location == "counter"
    with RobotMemory.open(memory_home, scenario) as memory:
        assert len(memory.longterm.observations()) == first  # not seeded twice
        grasp = memory.longterm.operator("grasp")
        assert (grasp.trials, grasp.successes) == (1, 1)  # survives the restart
        assert {op.name for op in memory.longterm.operators()} >= {
            "move",
            "grasp",
            "place",
            "open",
            "close",
            "pour",
            "stir",
            "handover",
            "wipe",
        }


def test_stale_shipped_operator_is_refreshed_and_keeps_its_counts(memory_home: Path) -> None:
    """A home written by an older taskexec must not keep planning with old preconditions."""
    scenario = load_scenario("dinner")
    with RobotMemory.open(memory_home, scenario) as memory:
        shipped = memory.longterm.operator("stir")
        stale = dataclasses.replace(shipped, precondition="(free ?h)", trials=0, successes=0)
        memory.longterm.put_operator(stale)
        memory.longterm.record_trial("stir", False)
        assert memory.longterm.operator("stir").precondition == "(free ?h)"
    with RobotMemory.open(memory_home, scenario) as memory:
        stir = memory.longterm.operator("stir")
        assert stir.precondition == shipped.precondition
        assert (stir.trials, stir.successes) == (1, 0)


def test_unknown_class_in_beliefs_names_the_scenario_line(memory_home: Path) -> None:
    text = (
        "scenario: odd\nextends: dinner\nbeliefs:\n  objects:\n"
        "    - {name: teapot_1, class: flying_teapot, on: sideboard, xy: [0.2, 2.0]}\n"
    )
    with pytest.raises(ScenarioError) as info:
        RobotMemory.open(memory_home, load_scenario_text(text, "odd.yaml"))
    assert "flying_teapot" in str(info.value) and info.value.line == 5


def test_a_class_changed_in_a_variant_is_blamed_on_the_variant_s_line(memory_home: Path) -> None:
    """The base file's belief of the green cup takes its class from the world's object, which
    the variant changed: the error names the variant's line, not the base file's belief."""
    text = (
        "scenario: odd\nextends: dinner\nworld:\n  objects:\n    - {name: green_cup, class: flying_teapot}\n"
    )
    with pytest.raises(ScenarioError) as info:
        RobotMemory.open(memory_home, load_scenario_text(text, "odd.yaml"))
    assert "flying_teapot" in str(info.value)
    assert info.value.source == "odd.yaml" and info.value.line == 5, (info.value.source, info.value.line)


def test_rejected_scenario_leaves_no_half_loaded_store_open(memory_home: Path) -> None:
    text = (
        "scenario: odd\nextends: dinner\nbeliefs:\n  objects:\n    - {name: red_cup, class: no_such_class}\n"
    )
    with pytest.raises(ScenarioError):
        RobotMemory.open(memory_home, load_scenario_text(text, "odd.yaml"))
    # the long-term store was closed again: a second open works and sees a consistent store
    with RobotMemory.open(memory_home, load_scenario("dinner")) as memory:
        assert memory.longterm.operator("move").name == "move"
