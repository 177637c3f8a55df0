"""Reasons for unsolvable goals, and the plan clean-up."""

from __future__ import annotations

from typing import Any

import pytest

from domains.cleanup import drop_cancelling_steps, simulate
from domains.explain import count_shortfall, english_list, relaxed_reasons
from domains.generate import build_model, inputs_from_memory
from domains.planning import plan_goal
from tests.domains.cases import CASES, case


def test_three_plates_answer_quickly_and_name_the_plates(dinner_memory: Any) -> None:
    c = case("three_plates")
    result = plan_goal(dinner_memory, c.goal, timeout=60)
    assert result.status == "unsolvable"
    assert result.reason == (
        "three distinct plates on dining_table need three plates; only plate_1 and plate_2 exist"
    )
    assert result.attempts == []  # answered by counting, no search


def test_counting_passes_when_enough_instances_exist(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), case("two_plates").goal)
    assert count_shortfall(model) is None
    none = build_model(inputs_from_memory(dinner_memory), "(at-least 1 (?x - whisk) (inHand ?x human_hand))")
    assert count_shortfall(none) is None


def test_class_without_instance_is_unsolvable_naming_it(dinner_memory: Any) -> None:
    result = plan_goal(dinner_memory, case("corn_unseen").goal)
    assert result.status == "unsolvable"
    assert result.missing == ("corn", "oil")
    assert result.reason == "no instance of corn in memory; no instance of oil in memory"


def test_static_goal_atoms_are_explained_without_search(dinner_memory: Any) -> None:
    result = plan_goal(dinner_memory, "(graspable salad_bowl human_hand)")
    assert result.status == "unsolvable"
    assert result.reason == "(graspable salad_bowl human_hand) is false and no operator makes it true"
    assert result.attempts == []


def test_conflicting_goal_on_a_large_memory_says_what_was_proven(dinner_memory: Any) -> None:
    """The pruned problem proves there is no plan; the full search may run out of time, and says so."""
    from tests.domains.test_relevance import add_clutter

    add_clutter(dinner_memory, 120)
    goal = "(and (objectAt salad_bowl sideboard) (inHand salad_bowl human_hand))"
    result = plan_goal(dinner_memory, goal, timeout=1.5)
    assert result.status in ("timeout", "unsolvable")
    assert result.attempts[0].pruned and result.attempts[0].status == "unsolvable"
    assert result.reason
    if result.status == "timeout":
        assert "constants the goal can need" in result.reason and "not all together" in result.reason


def test_relaxed_reasons_name_unreachable_atoms(dinner_memory: Any) -> None:
    """Without a known grasp for the bowl it can never be moved, and the missing grasp is
    named; the cup still can be moved."""
    from dataclasses import replace

    goal = "(and (objectAt salad_bowl sideboard) (objectAt green_cup counter))"
    model = build_model(inputs_from_memory(dinner_memory), goal)
    no_grasp = replace(model, init=frozenset(f for f in model.init if f[:2] != ("graspable", "salad_bowl")))
    reasons = relaxed_reasons(no_grasp)
    assert reasons == [
        "(objectAt salad_bowl sideboard) cannot be reached from the current state by any "
        "sequence of operators: every way there needs (graspable salad_bowl left_hand) or "
        "(graspable salad_bowl right_hand); neither holds, and no operator makes either true"
    ]
    assert relaxed_reasons(model) == []


def test_relaxed_reasons_without_a_nameable_cause_say_only_unreachable(dinner_memory: Any) -> None:
    """No operator puts anything into a hand but grasp and handover: with both gone there
    is no way to name a missing fact of."""
    from dataclasses import replace

    model = build_model(inputs_from_memory(dinner_memory), "(inHand green_cup left_hand)")
    ops = tuple(op for op in model.operators if op.name not in ("grasp", "handover"))
    assert relaxed_reasons(replace(model, operators=ops)) == [
        "(inHand green_cup left_hand) cannot be reached from the current state by any sequence of operators"
    ]


def test_a_plate_no_hand_can_grasp_is_answered_with_the_missing_grasps(dinner_memory: Any) -> None:
    """The shipped robot has no grasp for a plate: setting the table is refused before any
    execution, naming the grasps; the person's hand is no way to grasp and is not named."""
    result = plan_goal(dinner_memory, case("set_table_without_a_plate_grasp").goal, timeout=60)
    # Every planner proves it, none runs into the 60 s timeout (counted, not timed).
    assert result.attempts and all(a.status == "unsolvable" for a in result.attempts)
    assert result.status == "unsolvable" and not result.steps
    assert result.reason == (
        "(objectAt plate_1 placesetting_1) and (objectAt plate_1 placesetting_2) cannot be reached "
        "from the current state by any sequence of operators: every way there needs "
        "(graspable plate_1 left_hand) or (graspable plate_1 right_hand); neither holds, and no "
        "operator makes either true; (objectAt plate_2 placesetting_1) and (objectAt plate_2 "
        "placesetting_2) cannot be reached from the current state by any sequence of operators: "
        "every way there needs (graspable plate_2 left_hand) or (graspable plate_2 right_hand); "
        "neither holds, and no operator makes either true"
    )
    handed = plan_goal(dinner_memory, "(inHand plate_1 human_hand)")
    assert handed.status == "unsolvable"
    assert "(graspable plate_1 left_hand) or (graspable plate_1 right_hand)" in str(handed.reason)
    assert "hasHand" not in str(handed.reason)


def test_a_pruned_model_without_candidates_is_not_said_to_compete(
    dinner_memory: Any, monkeypatch: Any
) -> None:
    """Too large to analyse in full, explained on the pruned model: no plate can be carried,
    so relevance keeps none, and the pruned goal is false with no atom to name. The reason
    says so, not that the goal's parts compete."""
    from domains import explain
    from domains.ground import relaxed_reachable
    from domains.relevance import relevant_constants

    model = build_model(inputs_from_memory(dinner_memory), case("two_plates").goal)
    pruned = model.restrict(relevant_constants(model))
    assert not pruned.types.members("plate")
    small = len(relaxed_reachable(pruned)[1])
    assert small < len(relaxed_reachable(model)[1])
    monkeypatch.setattr(explain, "EXPLAIN_MAX_ACTIONS", small)
    assert explain.explain_unsolvable(model, pruned=pruned) == (
        f"none of the {len(pruned.entities)} constants examined is a plate, as the goal needs"
    )


@pytest.mark.parametrize("c", [c for c in CASES if not c.solvable], ids=lambda c: c.name)
def test_unsolvable_cases_say_why(dinner_memory: Any, c: Any) -> None:
    c.setup(dinner_memory)
    result = plan_goal(dinner_memory, c.goal, timeout=60)
    assert result.status == "unsolvable"
    assert all(m in str(result.reason) for m in c.reason_mentions), result.reason


def test_english_list() -> None:
    assert english_list(["a"]) == "a"
    assert english_list(["a", "b", "c"]) == "a, b and c"
    assert english_list(["a", "b"], "or") == "a or b"


def test_cleanup_drops_place_then_grasp_of_the_same_object(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    steps = [
        ("move", ("robot", "sideboard", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("place", ("robot", "left_hand", "salad_bowl", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("move", ("robot", "counter", "sideboard")),
        ("place", ("robot", "left_hand", "salad_bowl", "sideboard")),
    ]
    cleaned = drop_cancelling_steps(model, steps)
    assert cleaned == [steps[0], steps[1], steps[4], steps[5]]
    states = simulate(model, cleaned)
    assert states is not None and ("objectAt", "salad_bowl", "sideboard") in states[-1]


def test_cleanup_keeps_steps_that_do_not_cancel(dinner_memory: Any) -> None:
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    steps = [
        ("move", ("robot", "sideboard", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("move", ("robot", "counter", "dining_table")),
    ]
    assert drop_cancelling_steps(model, steps) == steps
    # move there and back cancels: the robot ends where it started
    back = [("move", ("robot", "sideboard", "counter")), ("move", ("robot", "counter", "sideboard"))]
    assert drop_cancelling_steps(model, back) == []


def test_cleanup_merges_a_detour_into_one_move(dinner_memory: Any) -> None:
    """counter -> fridge -> sideboard with nothing done at the fridge is one move."""
    model = build_model(inputs_from_memory(dinner_memory), "(objectAt salad_bowl sideboard)")
    steps = [
        ("move", ("robot", "sideboard", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("move", ("robot", "counter", "fridge")),
        ("move", ("robot", "fridge", "sideboard")),
        ("place", ("robot", "left_hand", "salad_bowl", "sideboard")),
    ]
    cleaned = drop_cancelling_steps(model, steps)
    assert cleaned == [steps[0], steps[1], ("move", ("robot", "counter", "sideboard")), steps[4]]
    states = simulate(model, cleaned)
    assert states is not None and ("objectAt", "salad_bowl", "sideboard") in states[-1]


def test_action_elimination_drops_what_the_goal_does_not_need(dinner_memory: Any) -> None:
    """A grasp of the sponge and a trip to the fridge serve nothing: both go, the plan stays valid."""
    from domains.cleanup import eliminate_steps, simplify_plan
    from domains.goal import parse_formula

    goal = "(objectAt salad_bowl sideboard)"
    model = build_model(inputs_from_memory(dinner_memory), goal)
    steps = [
        ("move", ("robot", "sideboard", "counter")),
        ("grasp", ("robot", "right_hand", "sponge", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("move", ("robot", "counter", "fridge")),
        ("move", ("robot", "fridge", "sideboard")),
        ("place", ("robot", "left_hand", "salad_bowl", "sideboard")),
    ]
    short = eliminate_steps(model, steps, parse_formula(goal))
    assert ("grasp", ("robot", "right_hand", "sponge", "counter")) not in short
    states = simulate(model, short)
    assert states is not None and ("objectAt", "salad_bowl", "sideboard") in states[-1]
    assert simplify_plan(model, steps, parse_formula(goal)) == [
        ("move", ("robot", "sideboard", "counter")),
        ("grasp", ("robot", "left_hand", "salad_bowl", "counter")),
        ("move", ("robot", "counter", "sideboard")),
        ("place", ("robot", "left_hand", "salad_bowl", "sideboard")),
    ]
    # a plan that is no valid plan comes back as it was
    assert eliminate_steps(model, steps[1:], parse_formula(goal)) == steps[1:]


def test_explanation_of_a_too_large_problem_is_a_sentence_not_an_error(
    dinner_memory: Any, monkeypatch: Any
) -> None:
    """When even the pruned model exceeds the grounding bound, the person still gets a reason."""
    from domains import explain

    goal = "(objectAt salad_bowl sideboard)"
    model = build_model(inputs_from_memory(dinner_memory), goal)
    monkeypatch.setattr(explain, "EXPLAIN_MAX_ACTIONS", 1)
    text = explain.explain_unsolvable(model, pruned=model)
    assert "too large" in text and "1 ground actions" in text
