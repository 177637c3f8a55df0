"""Object-model geometry the skills read (skills/object_shape.py), with the dinner prior."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.object_shape import footprint, tool_reach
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


def test_the_lying_whisk_covers_its_length_along_its_axis(fresh_memory: RobotMemory) -> None:
    """Lying turned 90 degrees on the counter, the whisk's 28 cm run along world y, its 6 cm across."""
    shape = footprint(RecordingRobot(fresh_memory), "whisk")
    assert shape is not None
    assert abs(shape.axis[1]) == pytest.approx(1.0, abs=1e-6)
    assert shape.half_length == pytest.approx(0.14, abs=1e-6)
    assert shape.half_across == pytest.approx(0.03, abs=1e-6)
    assert shape.spine == pytest.approx(0.11, abs=1e-6)


def test_an_upright_cup_has_no_spine_and_an_unknown_object_no_footprint(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    cup = footprint(robot, "green_cup")
    assert cup is not None and cup.spine == 0.0 and cup.half_length == pytest.approx(cup.half_across)
    assert footprint(robot, "no_such_thing") is None
