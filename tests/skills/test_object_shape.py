"""Object-model geometry the skills read (skills/object_shape.py), with the dinner prior."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.object_shape import tool_reach
from tests.skills.recording_robot import RecordingRobot


def test_the_whisk_reaches_half_its_length_plus_its_grasp_offset(fresh_memory: RobotMemory) -> None:
    """28 cm long, grasped 9 cm from its centre: its far end is 23 cm past the grasp point
    (Stir once assumed 10 cm and put the end down at the bowl's far rim)."""
    robot = RecordingRobot(fresh_memory)
    for hand in robot.hands:
        assert tool_reach(robot, "whisk", hand) == pytest.approx(0.23)


def test_a_flat_or_unknown_object_gives_no_reach(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    assert tool_reach(robot, "plate_1", "left_hand") is None  # no side grasp, not long along z
    assert tool_reach(robot, "no_such_thing", "left_hand") is None
