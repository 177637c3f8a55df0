"""The monitor's checks on the real dinner memory, through the domains predicate providers."""

from __future__ import annotations

import numpy as np

from domains.goal import parse_formula
from domains.planning import PlanStep
from executive.monitor import MemoryState
from knowledge.geometry import Pose

MOVE = PlanStep("move", ("robot", "sideboard", "counter"))
GRASP = PlanStep("grasp", ("robot", "left_hand", "salad_bowl", "counter"))
STIR = PlanStep("stir", ("robot", "left_hand", "whisk", "salad_bowl", "counter"))


def test_preconditions_are_checked_on_the_current_memory(dinner_memory):
    state = MemoryState(dinner_memory)
    state.refresh()
    assert state.unmet_preconditions(MOVE) == ()
    (unmet,) = state.unmet_preconditions(GRASP)  # the robot must stand where it reaches the counter
    assert "robotAt robot" in unmet and "counter" in unmet
    dinner_memory.working.set_agent_pose(
        "robot", Pose.from_xyz_yaw(2.0, 1.25, 0.0, 1.5708), dinner_memory.working.time
    )
    state.refresh()
    assert state.unmet_preconditions(GRASP) == ()


def test_observable_effects_are_compared_with_memory(dinner_memory):
    state = MemoryState(dinner_memory)
    state.refresh()
    assert state.missing_effects(MOVE) == ("(robotAt robot counter)", "(not (robotAt robot sideboard))")
    dinner_memory.working.set_agent_pose(
        "robot", Pose.from_xyz_yaw(2.0, 1.25, 0.0, 1.5708), dinner_memory.working.time
    )
    state.refresh()
    assert state.missing_effects(MOVE) == ()


def test_unobservable_effects_become_relations_and_count_afterwards(dinner_memory):
    state = MemoryState(dinner_memory)
    assert state.missing_effects(STIR) == ()  # mixed is not observable: never "missing"
    assert state.unmet_goal(parse_formula("(mixed salad_bowl)")) == ("(mixed salad_bowl)",)
    assert state.write_unobservable(STIR) == ("(mixed salad_bowl)",)
    relation = next(r for r in dinner_memory.working.relations() if r.predicate == "mixed")
    assert relation.args == ("salad_bowl",) and relation.value and relation.source == "effect:stir"
    assert state.unmet_goal(parse_formula("(mixed salad_bowl)")) == ()


def test_plan_validity_from_the_current_state(dinner_memory):
    state = MemoryState(dinner_memory)
    goal = parse_formula("(objectAt salad_bowl sideboard)")
    plan = [
        MOVE,
        GRASP,
        PlanStep("move", ("robot", "counter", "sideboard")),
        PlanStep("place", ("robot", "left_hand", "salad_bowl", "sideboard")),
    ]
    assert state.plan_reaches(plan, goal)
    assert not state.plan_reaches(plan[1:], goal)
    assert not state.plan_reaches(plan[:3], goal)


def test_vanished_objects_and_guesses(dinner_memory):
    working = dinner_memory.working
    state = MemoryState(dinner_memory)
    assert state.knows("salad_bowl") and state.knows("fridge_door") and state.guesses() == frozenset()
    working.remove_object("salad_bowl")
    state.refresh()
    assert not state.knows("salad_bowl")
    assert state.unmet_preconditions(GRASP) == ("salad_bowl is no longer in memory",)
    working.add_object(
        "corn_guess",
        "can_of_corn",
        Pose.make((-2.0, 2.1, 1.0), (1.0, 0.0, 0.0, 0.0)),
        np.eye(3) * 0.25,
        existence=0.3,
        hypothesis_source="common_places",
    )
    assert state.guesses() == frozenset({"corn_guess"})
    assert state.literal_holds(parse_formula("(objectAt corn_guess fridge_shelf)"))
    assert not state.literal_holds(parse_formula("(objectAt corn_guess counter)"))


def test_objects_on_no_placement_are_stranded(dinner_memory):
    state = MemoryState(dinner_memory)
    working = dinner_memory.working
    whisk = working.object("whisk")
    working.remove_object("whisk")
    working.add_object(
        "whisk", whisk.class_name, Pose.make((-1.94, 1.29, 0.03), (1.0, 0.0, 0.0, 0.0)), time=working.time
    )
    assert state.stranded(["whisk", "salad_bowl", "robot", "nothing_like_it"]) == ("whisk",)


def test_a_guess_is_superseded_by_a_confirmed_sighting_of_its_class(dinner_memory):
    """Perception names nothing: the oil seen in the fridge becomes its own instance, and the
    guess on the counter is flagged for the replacement manager, unless the plan uses it."""
    from knowledge.working.association import Sighting

    working = dinner_memory.working
    working.add_object(
        "cooking_oil_bottle",
        "cooking_oil_bottle",
        Pose.make((2.0, 2.1, 1.0)),
        np.eye(3) * 0.5**2,
        existence=0.3,
        hypothesis_source="common_sense_locations",
    )
    state = MemoryState(dinner_memory)
    assert state.superseded("cooking_oil_bottle", ()) is None  # nothing seen yet
    seen = Sighting("cooking_oil_bottle", Pose.make((-1.8, 2.05, 1.05)), np.eye(3) * 1e-4, 0.9)
    t = working.time
    (name,) = working.observe([seen], t + 0.1)
    assert name != "cooking_oil_bottle"  # far outside the guess's gate: an instance of its own
    assert state.superseded("cooking_oil_bottle", ()) is None  # tentative: maybe a ghost
    working.observe([seen], t + 0.2)
    assert state.superseded("cooking_oil_bottle", ()) == name
    assert state.superseded("cooking_oil_bottle", (name,)) is None  # the plan uses it already
    assert state.superseded("juice", ()) is None  # no guess
