"""WaitFor's condition names."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.errors import InvalidSkillInput
from skills.states.wait import WaitFor
from tests.skills.recording_robot import RecordingRobot, StateStub


def test_an_unknown_condition_is_named_with_the_known_ones(fresh_memory: RobotMemory) -> None:
    ctx = StateStub("Wait", condition="gripper_ful", timeout=1.0, period=0.1)
    with pytest.raises(
        InvalidSkillInput, match=r"wait condition 'gripper_ful' is unknown; known: elapsed, gripper_empty"
    ):
        WaitFor().act(ctx, RecordingRobot(fresh_memory))  # type: ignore[arg-type]
