"""The run report's fields and the simulator's verdict on a goal."""

from __future__ import annotations

import copy
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from executive.monitor import PlanRecord, RequestResult, StepOutcome, StepResult
from executive.report import REPORT_FIELDS, build_report, judge_goal
from knowledge.prior import Ontology

WORLD = {
    "objects": {
        "salad_bowl": {
            "on": "sideboard",
            "region": "sideboard",
            "held_by": None,
            "contains": ["corn"],
            "position": [0.0, 2.1, 0.95],
        },
        "juice": {
            "on": None,
            "region": None,
            "held_by": "human_hand",
            "contains": [],
            "position": [0.5, -1.5, 1.0],
        },
        "green_cup": {
            "on": "dining_table",
            "region": "placesetting_1",
            "held_by": None,
            "contains": [],
            "position": [0.2, -0.8, 0.8],
        },
    },
    "doors": {"fridge_door": {"open": False, "angle": 0.0}},
}


def result(goal: str, success: bool = True) -> RequestResult:
    step = StepResult(0, 0, "(move robot sideboard counter)", StepOutcome.SUCCESS, 6.5, 0.7)
    return RequestResult(
        success,
        goal,
        goal,
        (),
        (),
        (),
        (PlanRecord((step.action,), goal, "request", "x", 0.1),),
        (step,),
        (),
        None if success else "it failed",
        False,
        (),
        {"planning": 0.1},
    )


def test_report_has_exactly_the_architecture_fields():
    report = build_report(result("(objectAt salad_bowl sideboard)"), WORLD)
    assert tuple(report) == REPORT_FIELDS
    assert report["steps"][0]["action"] == "(move robot sideboard counter)"
    assert report["steps"][0]["outcome"] == "success" and report["steps"][0]["sim_seconds"] == 6.5
    assert report["world"] == WORLD and report["success"] is True and report["failure_reason"] is None
    assert report["failure_cause"] is None


def test_the_simulator_overrules_the_robot():
    report = build_report(result("(objectAt salad_bowl dining_table)"), WORLD)
    assert report["success"] is False
    assert "(objectAt salad_bowl dining_table) does not hold" in report["failure_reason"]


def test_judge_reads_regions_hands_doors_and_contents():
    assert judge_goal("(objectAt green_cup placesetting_1)", WORLD).holds
    assert judge_goal("(objectAt green_cup dining_table)", WORLD).holds
    assert judge_goal("(inHand juice human_hand)", WORLD).holds
    assert not judge_goal("(objectAt juice dining_table)", WORLD).holds
    assert judge_goal("(and (contains salad_bowl corn) (not (open fridge_door)))", WORLD).holds
    verdict = judge_goal("(and (contains salad_bowl oil) (mixed salad_bowl))", WORLD)
    assert verdict.failed == ("(contains salad_bowl oil)",) and verdict.unjudged == ("(mixed salad_bowl)",)
    assert judge_goal("(contains salad_bowl can_of_corn)", WORLD, {"can_of_corn": "corn"}).holds


# -- quantified goals, robotAt and handEmpty over a world with classes ---------------------


@pytest.fixture(scope="module")
def ontology(prior_store: Path) -> Iterator[Ontology]:
    onto = Ontology.open(prior_store)
    yield onto
    onto.close()


def _obj(cls: str, on: str | None, held_by: str | None = None, region: str | None = None) -> dict[str, Any]:
    return {
        "class": cls,
        "on": on,
        "region": region if region is not None else on,
        "held_by": held_by,
        "contains": [],
        "position": [0.0, 0.0, 0.0],
    }


#: The issue's run: one cup on the dining table, one on the floor, one in the person's hand
#: (which rests on the table), and the robot at the dining table with both hands empty.
CUPS = {
    "objects": {
        "red_cup": _obj("cup", "dining_table", region="placesetting_1"),
        "green_cup": _obj("cup", "floor", region=None),
        "blue_cup": _obj("cup", None, held_by="human_hand", region=None),
        "plate_1": _obj("plate", "dining_table"),
        "juice": _obj("orange_juice_carton", None, held_by="human_hand", region=None),
    },
    "doors": {"fridge_door": {"open": False, "angle": 0.0}},
    "robot": {"name": "robot", "pose": [0.52, -0.2, -1.57]},
    "hands": ["left_hand", "right_hand", "human_hand"],
    "locations": {
        "dining_table": {"class": "table", "stand_at": [0.5, -0.15, -1.5708], "part_of": None},
        "sideboard": {"class": "sideboard", "stand_at": [0.0, 1.3, 1.5708], "part_of": None},
        "placesetting_1": {"class": "placesetting", "stand_at": None, "part_of": "dining_table"},
    },
}

TWO_CUPS = "(at-least 2 (?c - cup) (objectAt ?c dining_table))"


def test_two_cups_on_the_table_fail_when_the_world_has_one(ontology: Ontology) -> None:
    """The issue's run: memory counted two cups on the table, the world has one (the cup in
    the person's hand resting on the table is held, not standing on it)."""
    verdict = judge_goal(TWO_CUPS, CUPS, classes=ontology)
    assert not verdict.holds and verdict.failed == (TWO_CUPS,)
    report = build_report(result(TWO_CUPS), CUPS, classes=ontology)
    assert report["success"] is False and TWO_CUPS in report["failure_reason"]
    assert report["failure_cause"] == {
        "kind": "not_confirmed",
        "objects": [],
        "locations": ["dining_table"],
        "trigger": None,
        "step": None,
    }


def test_two_cups_on_the_table_hold_when_the_world_agrees(ontology: Ontology) -> None:
    world = copy.deepcopy(CUPS)
    world["objects"]["green_cup"] = _obj("cup", "dining_table")
    verdict = judge_goal(TWO_CUPS, world, classes=ontology)
    assert verdict.holds and verdict.judged == (TWO_CUPS,) and not verdict.unjudged
    assert build_report(result(TWO_CUPS), world, classes=ontology)["success"] is True
    assert not judge_goal("(at-least 3 (?c - cup) (objectAt ?c dining_table))", world, classes=ontology).holds


def test_exists_and_forall_range_over_the_world_by_class(ontology: Ontology) -> None:
    # juice is an orange_juice_carton: a beverage as the grocery it stands for
    assert judge_goal("(exists (?d - beverage) (inHand ?d human_hand))", CUPS, classes=ontology).holds
    assert not judge_goal("(exists (?d - beverage) (inHand ?d left_hand))", CUPS, classes=ontology).holds
    assert not judge_goal("(forall (?c - cup) (objectAt ?c dining_table))", CUPS, classes=ontology).holds
    assert judge_goal("(forall (?c - cup) (not (inHand ?c left_hand)))", CUPS, classes=ontology).holds
    assert judge_goal("(forall (?d - door) (not (open ?d)))", CUPS, classes=ontology).holds
    setting = "(forall (?s - placesetting) (exists (?c - cup) (objectAt ?c ?s)))"
    assert judge_goal(setting, CUPS, classes=ontology).holds
    assert not judge_goal(
        "(forall (?s - placesetting) (exists (?p - plate) (objectAt ?p ?s)))", CUPS, classes=ontology
    ).holds
    # a subclass counts for its ancestor: cups and plates are both tableware
    assert judge_goal(
        "(at-least 3 (?t - tableware) (objectAt ?t dining_table))",
        {**CUPS, "objects": {**CUPS["objects"], "green_cup": _obj("cup", "dining_table")}},
        classes=ontology,
    ).holds


def test_quantifiers_without_classes_are_unjudged_not_held() -> None:
    """WORLD lists no classes: a quantifier over it cannot be decided, and a goal of nothing
    but undecidable parts does not hold (the robot's belief alone is no success)."""
    verdict = judge_goal("(exists (?c - cup) (objectAt ?c dining_table))", WORLD)
    assert not verdict.holds and verdict.unjudged and not verdict.judged
    report = build_report(result("(exists (?c - cup) (objectAt ?c dining_table))"), WORLD)
    assert report["success"] is False and "could not confirm" in report["failure_reason"]
    assert not judge_goal("(mixed salad_bowl)", WORLD).holds


def test_robot_at_reads_the_true_base_pose(ontology: Ontology) -> None:
    assert judge_goal("(robotAt robot dining_table)", CUPS).holds
    assert not judge_goal("(robotAt robot sideboard)", CUPS).holds
    away = {**CUPS, "robot": {"name": "robot", "pose": [0.5, 0.4, -1.57]}}  # 55 cm off the stand
    assert judge_goal("(robotAt robot dining_table)", away).failed == ("(robotAt robot dining_table)",)
    assert judge_goal("(exists (?l - table) (robotAt robot ?l))", CUPS, classes=ontology).holds


def test_hand_empty_reads_held_by() -> None:
    assert judge_goal("(and (handEmpty left_hand) (handEmpty right_hand))", CUPS).holds
    assert judge_goal("(handEmpty human_hand)", CUPS).failed == ("(handEmpty human_hand)",)
    held = copy.deepcopy(CUPS)
    held["objects"]["plate_1"] = _obj("plate", None, held_by="left_hand", region=None)
    assert judge_goal("(handEmpty left_hand)", held).failed == ("(handEmpty left_hand)",)


def test_failed_request_keeps_its_reason_without_world():
    report = build_report(result("(objectAt salad_bowl sideboard)", success=False), None)
    assert report["success"] is False and report["failure_reason"] == "it failed" and report["world"] is None


_PLACES = ("dining_table", "sideboard", "floor")


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.sampled_from(("cup", "plate")), st.sampled_from(_PLACES)), max_size=6),
    st.integers(min_value=1, max_value=4),
)
def test_counting_agrees_with_counting_the_world(
    ontology: Ontology, placed: list[tuple[str, str]], n: int
) -> None:
    """at-least, exists and forall over cups on the table agree with counting them in the world."""
    world = {
        **CUPS,
        "objects": {f"thing_{i}": _obj(cls, on) for i, (cls, on) in enumerate(placed)},
    }
    cups = [on for cls, on in placed if cls == "cup"]
    there = sum(on == "dining_table" for on in cups)
    at_least = judge_goal(f"(at-least {n} (?c - cup) (objectAt ?c dining_table))", world, classes=ontology)
    assert at_least.holds == (there >= n)
    exists = judge_goal("(exists (?c - cup) (objectAt ?c dining_table))", world, classes=ontology)
    assert exists.holds == (there >= 1)
    forall = judge_goal("(forall (?c - cup) (objectAt ?c dining_table))", world, classes=ontology)
    assert forall.holds == (there == len(cups))
