"""The kitchen model's semantics: where the robot stands, what it stirs with, whom it hands to.

Each test builds the real model from the dinner memory and checks facts, simulates known
plans with the model's own semantics, or plans with the real planners.
"""

from __future__ import annotations

from typing import Any

import pytest

from domains.cleanup import simulate
from domains.generate import build_model, inputs_from_memory
from domains.planning import plan_goal
from domains.providers import ProviderConfig, ProviderContext, default_registry
from knowledge.geometry import Pose


def facts(memory: Any, name: str, goal: Any = None) -> set[tuple[str, ...]]:
    inputs = inputs_from_memory(memory)
    ctx = ProviderContext(inputs.snapshot, inputs.prior, ProviderConfig(), inputs.scene, goal)
    return set(default_registry().get(name).facts(ctx))


def _stand_at(memory: Any, landmark: str) -> None:
    node = memory.prior.navigation.node(landmark)
    memory.working.set_agent_pose(
        "robot", Pose.from_xyz_yaw(node.x, node.y, 0.0, node.yaw), memory.working.time
    )


def _hold(memory: Any, obj: str, hand: str) -> None:
    memory.working.attach(obj, hand, memory.working.time)


def test_robot_stands_at_one_landmark_and_reaches_its_placements(dinner_memory: Any) -> None:
    _stand_at(dinner_memory, "fridge")
    assert facts(dinner_memory, "robotAt") == {("robot", "fridge")}
    reach = facts(dinner_memory, "reachableFrom")
    assert ("fridge_shelf", "fridge") in reach
    assert {("placesetting_1", "dining_table"), ("placesetting_2", "dining_table")} <= reach
    assert ("dining_table", "dining_table") in reach and ("sideboard", "sideboard") in reach
    assert ("fridge", "fridge") not in reach  # the fridge landmark has no surface of its own
    assert facts(dinner_memory, "isLandmark") == {
        ("fridge",),
        ("sideboard",),
        ("counter",),
        ("dining_table",),
    }


def test_far_from_every_landmark_the_robot_is_nowhere(dinner_memory: Any) -> None:
    dinner_memory.working.set_agent_pose(
        "robot", Pose.from_xyz_yaw(-0.9, 0.3, 0.0, 0.0), dinner_memory.working.time
    )
    assert facts(dinner_memory, "robotAt") == set()


def test_move_goes_to_landmarks_only_and_leaves_one_robot_at(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl dining_table)")
    assert simulate(model, [("move", ("robot", "sideboard", "placesetting_2"))]) is None
    states = simulate(
        model,
        [
            ("move", ("robot", "sideboard", "counter")),
            ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
            ("move", ("robot", "counter", "dining_table")),
            ("place", ("robot", "left_hand", "salad_bowl", "placesetting_2")),
        ],
    )
    assert states is not None
    for state in states:
        assert len([f for f in state if f[0] == "robotAt"]) == 1
    assert ("robotAt", "robot", "dining_table") in states[-1]
    # a placement at another landmark is out of reach
    far = [
        ("move", ("robot", "sideboard", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("place", ("robot", "left_hand", "salad_bowl", "placesetting_2")),
    ]
    assert simulate(model, far) is None


def test_plan_to_a_place_setting_moves_to_its_table(dinner_memory: Any) -> None:
    result = plan_goal(dinner_memory, "(objectAt salad_bowl placesetting_1)", planner="pyperplan")
    assert result.solved
    moves = [s for s in result.steps if s.operator == "move"]
    assert [m.args[2] for m in moves] == ["counter", "dining_table"]
    assert str(result.steps[-1]).endswith("salad_bowl placesetting_1)")


def test_only_a_mixing_tool_stirs(hypothesis_memory: Any) -> None:
    dinner_memory = hypothesis_memory
    assert facts(dinner_memory, "mixingTool") == {("whisk",)}
    assert ("sponge",) in facts(dinner_memory, "particleRemover")
    dinner_memory.working.tell(
        "contains", ("salad_bowl", "corn"), True, source="test", time=dinner_memory.working.time
    )
    model = build_model(inputs_from_memory(dinner_memory), "(mixed salad_bowl)")
    start = [("move", ("robot", "sideboard", "counter"))]
    with_sponge = [*start, ("grasp", ("robot", "left_hand", "sponge", "counter"))]
    with_sponge.append(("stir", ("robot", "left_hand", "sponge", "salad_bowl", "counter")))
    assert simulate(model, with_sponge) is None
    with_whisk = [*start, ("grasp", ("robot", "left_hand", "whisk", "counter"))]
    with_whisk.append(("stir", ("robot", "left_hand", "whisk", "salad_bowl", "counter")))
    states = simulate(model, with_whisk)
    assert states is not None and ("mixed", "salad_bowl") in states[-1]
    result = plan_goal(dinner_memory, "(mixed salad_bowl)")
    assert result.solved and any(s.operator == "stir" and s.args[2] == "whisk" for s in result.steps)


def test_pouring_after_stirring_needs_stirring_again(hypothesis_memory: Any) -> None:
    goal = "(and (contains salad_bowl corn) (contains salad_bowl oil) (mixed salad_bowl))"
    result = plan_goal(hypothesis_memory, goal)
    assert result.solved
    ops = [s.operator for s in result.steps]
    last_pour = max(i for i, op in enumerate(ops) if op == "pour")
    assert "stir" in ops[last_pour + 1 :]


def test_person_is_met_at_the_table(dinner_memory: Any) -> None:
    assert facts(dinner_memory, "humanAt") == {("human", "dining_table")}


def test_requested_only_what_the_goal_puts_in_a_persons_hand(dinner_memory: Any) -> None:
    from domains.goal import parse_formula

    assert facts(dinner_memory, "requested", parse_formula("(inHand juice human_hand)")) == {
        ("juice", "human_hand")
    }
    assert facts(dinner_memory, "requested", parse_formula("(objectAt salad_bowl sideboard)")) == set()
    some = facts(dinner_memory, "requested", parse_formula("(exists (?d - beverage) (inHand ?d human_hand))"))
    assert some == {("juice", "human_hand"), ("milk", "human_hand")}
    # a robot hand is never "requested"; without a request nothing is forbidden
    assert facts(dinner_memory, "requested", parse_formula("(inHand juice left_hand)")) == set()
    assert ("salad_bowl", "human_hand") in facts(dinner_memory, "requested")


@pytest.mark.parametrize("planner", ["pyperplan", "fast-downward"])
def test_a_full_hand_is_freed_on_a_surface_not_by_a_handover(dinner_memory: Any, planner: str) -> None:
    _hold(dinner_memory, "blue_cup", "left_hand")
    _hold(dinner_memory, "red_cup", "right_hand")
    result = plan_goal(dinner_memory, "(objectAt salad_bowl sideboard)", planner=planner)
    assert result.solved
    assert all(s.operator != "handover" for s in result.steps)


def test_handover_happens_where_the_person_is(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(inHand red_cup human_hand)")
    grasp = ("grasp", ("robot", "left_hand", "red_cup", "sideboard"))
    at_sideboard = [
        grasp,
        ("handover", ("robot", "left_hand", "red_cup", "human", "human_hand", "sideboard")),
    ]
    assert simulate(model, at_sideboard) is None
    result = plan_goal(dinner_memory, "(inHand red_cup human_hand)")
    assert result.solved
    assert [str(s) for s in result.steps][-2:] == [
        "(move robot sideboard dining_table)",
        f"(handover robot {result.steps[0].args[1]} red_cup human human_hand dining_table)",
    ]


def test_binding_prefers_instances_within_reach(dinner_memory: Any) -> None:
    """A seen cup far away (on the counter) loses to the cups where the robot stands."""
    import numpy as np

    from domains.binding import bind_goal

    w = dinner_memory.working
    w.add_object(
        "far_cup", "cup", Pose.make((2.4, 2.1, 0.95), (1.0, 0.0, 0.0, 0.0)), np.eye(3) * 1e-4, time=w.time
    )
    model = build_model(inputs_from_memory(dinner_memory), "(exists (?c - cup) (objectAt ?c dining_table))")
    assert ("objectAt", "far_cup", "counter") in model.init and (
        "objectAt",
        "blue_cup",
        "counter",
    ) in model.init
    chosen = bind_goal(model).chosen
    assert chosen["c"] in {"red_cup", "green_cup"}  # on the sideboard, where the robot is


def test_pouring_goes_into_open_receptacles_only(hypothesis_memory: Any) -> None:
    """A bowl receives corn; a packaged good (the oil bottle) never does, though both are containers."""
    into_bottle = plan_goal(hypothesis_memory, "(contains oil corn)")
    assert not into_bottle.solved, into_bottle.steps
    into_bowl = plan_goal(hypothesis_memory, "(contains salad_bowl corn)")
    assert into_bowl.solved
    assert any(s.operator == "pour" and s.args[3] == "salad_bowl" for s in into_bowl.steps)


def test_behind_the_left_hinged_door_only_the_left_hand_reaches(dinner_memory: Any) -> None:
    assert facts(dinner_memory, "outOfReach") == {("right_hand", "fridge_shelf")}
    result = plan_goal(dinner_memory, "(inHand juice human_hand)")
    assert result.solved
    assert all(s.args[1] == "left_hand" for s in result.steps if s.operator in ("open", "grasp"))
