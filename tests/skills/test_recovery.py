"""A failed skill leaves the robot ready for the next one; the door skills pick the hinge-side hand."""

from __future__ import annotations

import numpy as np

from knowledge.memory import RobotMemory
from skills.grasp import top_grasp
from skills.library import SIM_PROFILE, run_skill, skill_profiles
from skills.states.motion import withdraw_hand
from tests.skills.recording_robot import RecordingRobot, StateStub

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


# the profile's BackOffHand defaults
BACK_OFF = {k: float(v) for k, v in skill_profiles().defaults_for(SIM_PROFILE, "BackOffHand").items()}


def test_backing_off_a_handle_follows_the_fingers_not_the_heading(fresh_memory: RobotMemory) -> None:
    """The base steps back along the fingers' axis, 8 degrees off its heading here, and
    keeps its heading: drawn back along the heading, a fingertip hooked behind the bar."""
    from skills.states.motion import BackOffHand

    robot = RecordingRobot(fresh_memory, base=(0.0, 1.3, np.pi / 2))
    fingers = np.pi / 2 + np.radians(8.0)  # the hand's x axis, level, turned about z
    robot._hand_quat["left_hand"] = (float(np.cos(fingers / 2)), 0.0, 0.0, float(np.sin(fingers / 2)))
    event = BackOffHand().act(StateStub("Retract", hand="left_hand", **BACK_OFF), robot)  # type: ignore[arg-type]
    assert event == "Backed"
    [(_, (x, y, yaw))] = [c for c in robot.calls if c[0] == "move_base"]
    d = BACK_OFF["distance"]
    assert np.allclose([x, y], [-d * np.cos(fingers), 1.3 - d * np.sin(fingers)], atol=1e-9)
    assert yaw == np.pi / 2
    assert robot.names() == ["move_base"]  # the arm is held still


def test_a_hand_pointing_down_backs_off_along_the_heading(fresh_memory: RobotMemory) -> None:
    from skills.states.motion import BackOffHand

    robot = RecordingRobot(fresh_memory, base=(0.0, 1.3, 0.0))
    down = np.pi / 2  # about y: the hand's x axis points down
    robot._hand_quat["right_hand"] = (float(np.cos(down / 2)), 0.0, float(np.sin(down / 2)), 0.0)
    assert BackOffHand().act(StateStub("Retract", hand="right_hand", **BACK_OFF), robot) == "Backed"  # type: ignore[arg-type]
    [(_, (x, y, _))] = [c for c in robot.calls if c[0] == "move_base"]
    assert np.allclose([x, y], [-BACK_OFF["distance"], 1.3], atol=1e-9)
