"""Autonomous gaze selection: uncertainty times priority, rewarding views that cover several objects."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from knowledge.memory import RobotMemory
from skills.library import run_skill
from skills.scan import GazeObject, in_view_cone, select_gaze
from tests.skills.recording_robot import RecordingRobot

EYE = (0.0, 0.0, 1.6)
HALF = 0.3


def obj(name: str, x: float, y: float, u: float, p: float = 1.0) -> GazeObject:
    return GazeObject(name, (x, y, 0.9), u, p)


def test_the_most_uncertain_requested_object_is_looked_at_first() -> None:
    objects = [obj("a", 2.0, 0.0, 0.05), obj("b", 0.0, 2.0, 0.30)]
    choice = select_gaze(objects, ["a", "b"], EYE, HALF, other_weight=0.3)
    assert choice is not None and choice.target == "b"


def test_priority_weights_the_uncertainty() -> None:
    objects = [obj("a", 2.0, 0.0, 0.10, p=5.0), obj("b", 0.0, 2.0, 0.30, p=1.0)]
    choice = select_gaze(objects, ["a", "b"], EYE, HALF, other_weight=0.3)
    assert choice is not None and choice.target == "a"


def test_a_view_covering_two_objects_beats_a_slightly_more_uncertain_single() -> None:
    objects = [obj("a", 2.0, 0.0, 0.10), obj("a2", 2.0, 0.1, 0.10), obj("b", 0.0, 2.0, 0.15)]
    choice = select_gaze(objects, ["a", "a2", "b"], EYE, HALF, other_weight=0.3)
    assert choice is not None and set(choice.covered) == {"a", "a2"}


def test_visited_views_are_not_chosen_again_and_none_is_left_at_the_end() -> None:
    objects = [obj("a", 2.0, 0.0, 0.1), obj("b", 0.0, 2.0, 0.2)]
    first = select_gaze(objects, ["a", "b"], EYE, HALF, other_weight=0.3)
    assert first is not None and first.target == "b"
    second = select_gaze(objects, ["a", "b"], EYE, HALF, other_weight=0.3, visited=["b"])
    assert second is not None and second.target == "a"
    assert select_gaze(objects, ["a", "b"], EYE, HALF, other_weight=0.3, visited=["a", "b"]) is None


@given(
    st.lists(
        st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(0.0, 1.0), st.floats(0.1, 5.0)),
        min_size=1,
        max_size=8,
    )
)
def test_chosen_view_has_the_highest_score_of_all_candidates(
    raw: list[tuple[float, float, float, float]],
) -> None:
    objects = [obj(f"o{i}", x, y, u, p) for i, (x, y, u, p) in enumerate(raw)]
    names = [o.name for o in objects]
    choice = select_gaze(objects, names, EYE, HALF, other_weight=0.3)
    assert choice is not None

    def score(t: GazeObject) -> float:
        return sum(
            o.uncertainty * o.priority for o in objects if in_view_cone(EYE, t.position, o.position, HALF)
        )

    assert math.isclose(choice.score, max(score(t) for t in objects), rel_tol=1e-9, abs_tol=1e-12)
    assert choice.target in names


def test_scan_chart_finds_visible_objects_and_reports_the_rest_missing(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, visible=("red_cup",))
    res = run_skill(robot, "ScanForObject", {"objects": ["red_cup"]})
    assert res.outcome == "Success" and res.outputs["found"] == ["red_cup"]
    robot = RecordingRobot(fresh_memory, visible=())
    res = run_skill(robot, "ScanForObject", {"objects": ["red_cup", "juice"]})
    assert res.outcome == "ObjectNotFound"
    assert robot.names().count("look_at") == 2  # one view per requested object, then exhausted
