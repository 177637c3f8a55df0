"""ShapeGripper's inputs."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.errors import InvalidSkillInput
from skills.states.gripper import ShapeGripper
from tests.skills.recording_robot import RecordingRobot, StateStub


def test_a_shape_other_than_open_or_close_is_named_with_the_two_valid_ones(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    ctx = StateStub("Shape", hand="left_hand", shape="half", force=20.0, min_opening=0.01)
    with pytest.raises(InvalidSkillInput, match=r"gripper shape 'half' is not one of 'open', 'close'"):
        ShapeGripper().act(ctx, robot)  # type: ignore[arg-type]
    assert "close_gripper" not in robot.names()
