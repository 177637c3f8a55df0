"""MoveJoints' joint names: a suffix must name exactly one joint of the arm."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.errors import InvalidSkillInput
from skills.states.motion import MoveJoints
from tests.skills.recording_robot import RecordingRobot, StateStub


def test_a_joint_suffix_that_names_no_joint_is_named_with_the_arm_s_joints(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    ctx = StateStub("Tilt", hand="left_hand", posture="none", joints={}, offsets={"elbow": 0.5}, duration=1.0)
    with pytest.raises(
        InvalidSkillInput,
        match=r"joint 'elbow' matches none of the arm's joints \['left_shoulder', 'left_wrist_roll'\]",
    ):
        MoveJoints().act(ctx, robot)  # type: ignore[arg-type]
    assert "move_arm_joints" not in robot.names()
