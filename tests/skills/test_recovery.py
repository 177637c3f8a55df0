"""A failed skill leaves the robot ready for the next one; the door skills pick the hinge-side hand."""

from __future__ import annotations

import numpy as np

from knowledge.memory import RobotMemory
from skills.grasp import top_grasp
from skills.library import SIM_PROFILE, run_skill, skill_profiles
from skills.states.motion import withdraw_hand
from tests.skills.recording_robot import RecordingRobot

# the profile's Withdraw defaults: the test runs the function with what the chart would give it
WITHDRAW = {k: float(v) for k, v in skill_profiles().defaults_for(SIM_PROFILE, "Withdraw").items()}


def test_withdraw_draws_a_deep_hand_straight_back_then_tucks(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(0.0, 1.3, np.pi / 2))
    robot._hand_pos["left_hand"] = (-0.2, 1.95, 1.0)  # 0.65 m ahead of the base, inside furniture
    assert withdraw_hand(robot, "left_hand", **WITHDRAW) == ""
    names = robot.names()
    assert names == ["open_gripper", "move_hand", "move_arm_joints"]
    _, (hand, target) = robot.calls[1]
    assert hand == "left_hand" and target == (-0.2, 1.6, 1.02)  # 0.3 m ahead, same side, a little up


def test_withdraw_backs_the_base_away_when_the_arm_cannot_move(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(0.0, 1.3, np.pi / 2), reachable=False)
    robot._hand_pos["right_hand"] = (0.2, 1.9, 1.0)
    withdraw_hand(robot, "right_hand", **WITHDRAW)
    [(_, (x, y, yaw))] = [c for c in robot.calls if c[0] == "move_base"]
    assert abs(x) < 1e-9 and abs(y - 1.0) < 1e-9 and abs(yaw - np.pi / 2) < 1e-9  # 0.3 m straight back
    assert robot.names()[-1] == "move_arm_joints"


def test_a_holding_hand_is_drawn_out_but_keeps_its_object(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(0.0, 1.3, np.pi / 2))
    robot.hold("left_hand")
    robot._hand_pos["left_hand"] = (-0.2, 1.95, 1.0)
    withdraw_hand(robot, "left_hand", **WITHDRAW)
    assert robot.names() == ["move_hand"]  # neither opened nor tucked


def test_the_sponge_is_taken_from_above_across_its_narrow_side(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(2.0, 1.25, np.pi / 2))
    assert top_grasp(robot, "sponge", "right_hand", min_width=0.15) is None  # wide enough for the side
    top = top_grasp(robot, "sponge", "right_hand", min_width=0.15, max_side_height=0.05)
    assert top is not None and top.up is not None
    closing = np.cross(np.asarray(top.up), np.asarray(top.approach))  # the grasp frame's y axis
    w, x, y, z = (float(v) for v in fresh_memory.working.object("sponge").pose.orientation)
    short_axis = np.array([2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)])  # object y
    assert abs(float(closing @ short_axis)) > 0.95  # fingers close across the 7 cm, not the 11 cm


def test_the_door_is_opened_with_the_hinge_side_hand_when_it_is_free(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory, base=(-2.0, 1.05, np.pi / 2))
    run_skill(robot, "OpenDoor", {"hand": "right_hand", "door": "fridge_door"})
    hands = {c[1][0] for c in robot.calls if c[0] in ("move_hand", "close_gripper")}
    assert hands == {"left_hand"}  # the fridge door hinges on the left


def test_the_named_hand_opens_the_door_when_the_hinge_side_hand_holds_something(
    fresh_memory: RobotMemory,
) -> None:
    robot = RecordingRobot(fresh_memory, base=(-2.0, 1.05, np.pi / 2))
    robot.hold("left_hand")
    run_skill(robot, "OpenDoor", {"hand": "right_hand", "door": "fridge_door"})
    hands = {c[1][0] for c in robot.calls if c[0] in ("move_hand", "close_gripper")}
    assert hands == {"right_hand"}
