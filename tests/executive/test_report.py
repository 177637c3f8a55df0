"""The run report's fields and the simulator's verdict on a goal."""

from __future__ import annotations

from executive.monitor import PlanRecord, RequestResult, StepOutcome, StepResult
from executive.report import REPORT_FIELDS, build_report, judge_goal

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


def test_failed_request_keeps_its_reason_without_world():
    report = build_report(result("(objectAt salad_bowl sideboard)", success=False), None)
    assert report["success"] is False and report["failure_reason"] == "it failed" and report["world"] is None
