"""GraspObject's chart logic with the recording robot: which outcome, in which order, no MuJoCo."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import pytest

from knowledge.memory import RobotMemory
from skills.errors import InvalidSkillInput
from skills.grasp import SelectArm
from skills.interface import MotionOutcome
from skills.library import run_skill
from tests.skills.recording_robot import RecordingRobot, StateStub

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


class _ShortReach(RecordingRobot):
    """A robot whose arm keeps a straight line only up to 2.5 cm short of the first line it
    is asked to close in along (as deep in the fridge, where the forearm meets the shelf)."""

    def __init__(self, memory: RobotMemory, **kw: Any) -> None:
        super().__init__(memory, **kw)
        self.limit: float | None = None
        self.bounded: list[tuple[float, bool]] = []  # (line length, success) per bounded try

    def move_hand(
        self, hand: str, position: Sequence[float], orientation: Sequence[float], **kw: Any
    ) -> MotionOutcome:
        if kw.get("line_tolerance") is None:
            return super().move_hand(hand, position, orientation, **kw)
        length = math.dist(self.hand_pose(hand)[0], position)
        if self.limit is None:
            self.limit = length - 0.025
        ok = length <= self.limit + 1e-9
        self.bounded.append((length, ok))
        if not ok:
            return MotionOutcome(False, "leaves the arm's reach", 0.02, 0.0, self.limit / length)
        return super().move_hand(hand, position, orientation, **kw)


def test_the_servo_skips_shorter_tries_that_run_through_where_the_line_was_lost(
    fresh_memory: RobotMemory,
) -> None:
    """After the full-depth line is lost 2.5 cm before its end, the 1 and 2 cm shorter tries
    (which pass that point) are not tried; the 3 cm shorter one is, and the grasp goes on."""
    robot = _ShortReach(fresh_memory, visible=(CUP,))
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Success", res.states
    assert [ok for _, ok in robot.bounded] == [False, True], robot.bounded
    first, taken = robot.bounded[0][0], robot.bounded[1][0]
    assert abs((first - taken) - 0.03) < 0.002, robot.bounded


def _cup_at(memory: RobotMemory, robot: RecordingRobot, y: float) -> None:
    """Memory (and the recording camera) put the green cup ``y`` deep on the sideboard."""
    from knowledge.geometry import Pose

    working = memory.working
    cup = working.object(CUP)
    x, _, z = (float(v) for v in cup.pose.position)
    working.remove_object(CUP)
    working.add_object(
        CUP, cup.class_name, Pose.make((x, y, z), tuple(cup.pose.orientation)), time=working.time
    )
    robot.positions[CUP] = (x, y, z)


def test_the_base_steps_no_nearer_the_sideboard_than_the_map_allows(fresh_memory: RobotMemory) -> None:
    """From the sideboard's stand pose (base front 0.30 m from the sideboard) a cup 0.33 m
    beyond the hand's best reach is out of reach: the base never drives into the furniture
    to bring it nearer (it stopped at the sideboard's front and pressed the held bowl onto it)."""
    robot = _robot(fresh_memory)
    _cup_at(fresh_memory, robot, 2.23)
    res = run_skill(robot, "GraspObject", {"object": CUP})
    assert res.outcome != "Success"
    assert "before the furniture" in res.reason, res.reason
    base_y = [c[1][1] for c in robot.calls if c[0] == "move_base"]
    assert all(y <= 1.3 + 0.30 - 0.01 + 1e-6 for y in base_y), base_y


def test_a_target_just_beyond_the_furniture_limit_is_reached_by_the_arm(fresh_memory: RobotMemory) -> None:
    """Within the reach slack the base steps as near as the map allows (0.29 m: 1 cm from the
    sideboard) and the grasp goes on."""
    robot = _robot(fresh_memory)
    _cup_at(fresh_memory, robot, 2.21)
    res = run_skill(robot, "GraspObject", {"object": CUP})
    base_y = [c[1][1] for c in robot.calls if c[0] == "move_base"]
    assert base_y and max(base_y) == pytest.approx(1.3 + 0.29, abs=0.006), base_y
    assert res.outcome == "Success", res.reason


def test_a_hand_the_robot_does_not_have_is_named_with_the_valid_ones(fresh_memory: RobotMemory) -> None:
    ctx = StateStub("SelectArm", hand="third_hand", target=[1.0, 1.0, 1.0])
    with pytest.raises(InvalidSkillInput, match=r"'third_hand' .*valid: 'auto', 'left_hand', 'right_hand'"):
        SelectArm().act(ctx, _robot(fresh_memory))  # type: ignore[arg-type]
