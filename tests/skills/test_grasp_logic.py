"""GraspObject's chart logic with the recording robot: which outcome, in which order, no MuJoCo."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.library import run_skill
from tests.skills.recording_robot import RecordingRobot

CUP = "green_cup"


def _robot(memory: RobotMemory, **kw: object) -> RecordingRobot:
    return RecordingRobot(memory, visible=kw.pop("visible", (CUP,)), **kw)  # type: ignore[arg-type]


def test_grasp_succeeds_and_runs_the_hierarchy_in_order(fresh_memory: RobotMemory) -> None:
    robot = _robot(fresh_memory)
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Success", res.states
    names = [s.split("/")[-1] for s in res.states[1:]]
    assert names == [
        "Localize",
        "SelectArm",
        "MakeRoom",
        "Reposition",
        "OpenHand",
        "PreGrasp",
        "Approach",
        "Servo",
        "Close",
        "Lift",
        "Carry",
        "Verify",
        "Success",
    ]
    calls = robot.names()
    assert calls.index("open_gripper") < calls.index("close_gripper")
    assert res.outputs["hand"] == "left_hand"  # the cup lies left of the robot's heading
    assert fresh_memory.working.object(CUP).attached_to == "left_hand"


def test_the_hand_opens_only_as_wide_as_the_cup_needs(fresh_memory: RobotMemory) -> None:
    """Pre-shaped to the class's grasp opening (10 cm for a cup) plus the profile's margin:
    fully open, the fingers reaching for the corn in the fridge struck the oil beside it."""
    robot = _robot(fresh_memory)
    assert run_skill(robot, "GraspObject", {"object": CUP}).outcome == "Success"
    opens = [c[1] for c in robot.calls if c[0] == "open_gripper"]
    assert opens and opens[0][1] == pytest.approx(0.10 + 0.01)


def test_grasp_reports_object_not_found_when_the_camera_does_not_see_it(fresh_memory: RobotMemory) -> None:
    robot = _robot(fresh_memory, visible=())
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome == "ObjectNotFound"
    assert "close_gripper" not in robot.names() and "move_hand" not in robot.names()


def test_grasp_of_an_unknown_object_is_object_not_found(fresh_memory: RobotMemory) -> None:
    res = run_skill(
        _robot(fresh_memory), "GraspObject", {"object": "corn"}
    )  # never seen in the dinner beliefs
    assert res.outcome == "ObjectNotFound"


def test_closing_on_nothing_withdraws_opens_tucks_and_fails_saying_why(fresh_memory: RobotMemory) -> None:
    robot = _robot(fresh_memory, grip_holds=False)
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Failure"
    tail = [s.split("/")[-1] for s in res.states[-3:]]
    assert tail == ["Close", "Withdraw", "Failure"]
    calls = robot.names()
    last_close = len(calls) - 1 - calls[::-1].index("close_gripper")
    assert "open_gripper" in calls[last_close:]  # the empty hand is opened again
    assert calls[-1] == "move_arm_joints"  # and tucked last
    assert res.reason.startswith("Close: left_hand closed on nothing"), res.reason
    assert fresh_memory.working.object(CUP).attached_to is None


def test_object_moved_during_approach_is_lost_and_fails(fresh_memory: RobotMemory) -> None:
    robot = _robot(fresh_memory)
    believed = fresh_memory.working.object(CUP).pose.position
    # The first looks see the cup where memory has it; the servo's look sees it 30 cm away.
    looks = {"n": 0}
    original = robot.perceive

    def perceive(seconds: float) -> tuple[str, ...]:
        looks["n"] += 1
        if looks["n"] >= 2:
            robot.positions[CUP] = (float(believed[0]) + 0.3, float(believed[1]), float(believed[2]))
        return original(seconds)

    robot.perceive = perceive  # type: ignore[method-assign]
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Failure"
    assert "GraspObject/Servo" in res.states and "GraspObject/Close" not in res.states
    assert "close_gripper" not in robot.names()
    assert res.reason.startswith("Servo: green_cup is ") and "it moved" in res.reason, res.reason


def test_requested_busy_hand_fails_without_moving(fresh_memory: RobotMemory) -> None:
    robot = _robot(fresh_memory)
    robot.hold("right_hand")
    res = run_skill(robot, "GraspObject", {"object": CUP, "hand": "right_hand"})
    assert res.outcome == "Failure"
    assert "move_hand" not in robot.names()
    assert res.reason == "SelectArm: right_hand already holds something"


@pytest.mark.parametrize("reachable", [False])
def test_unreachable_pregrasp_tucks_and_fails(fresh_memory: RobotMemory, reachable: bool) -> None:
    robot = _robot(fresh_memory, reachable=reachable)
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Failure"
    assert res.states[-2].endswith("Withdraw")
    assert res.reason.startswith("PreGrasp: no motion found for left_hand"), res.reason


def test_a_carrying_hand_moves_aside_before_the_other_grasps(fresh_memory: RobotMemory) -> None:
    robot = _robot(fresh_memory)
    robot.hold("left_hand")
    res = run_skill(robot, "GraspObject", {"object": CUP, "hand": "right_hand"})
    assert res.outcome == "Success", res.reason
    first = next(c for c in robot.calls if c[0] == "move_hand")
    hand, (x, y, _) = first[1]
    assert hand == "left_hand"  # the carrying hand first, out to its side of the base
    assert abs(x - (0.0 - 0.2)) < 1e-3 and abs(y - (1.3 + 0.42)) < 1e-3
