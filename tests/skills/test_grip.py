"""Judging a grip by the wrist's weight: the check, and VerifyGrasp with a tared sensor."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.memory import RobotMemory
from skills.errors import InvalidSkillInput
from skills.grasp import VerifyGrasp
from skills.grip import GRAVITY, Weight, check_load, weigh
from tests.skills.recording_robot import RecordingRobot, StateStub


def _Weighing(memory: RobotMemory, load: float) -> RecordingRobot:
    """A recording robot whose tared wrist reads ``load`` [N] down while a hand holds."""
    robot = RecordingRobot(memory)
    robot.wrist_load = load
    return robot


@settings(max_examples=200, deadline=None)
@given(load=st.floats(-5.0, 50.0), mass=st.floats(0.01, 3.0))
def test_a_load_fits_exactly_within_its_bounds(load: float, mass: float) -> None:
    check = check_load(Weight(load, 0.01, 10, True), mass)
    expected = mass * GRAVITY
    assert check.fits == (0.5 * expected - 0.3 <= load <= 1.6 * expected + 0.3)
    assert check.fits or "wrist carries" in check.reason


def test_an_untared_weight_is_not_judged_and_says_so() -> None:
    check = check_load(Weight(40.0, 0.01, 10, False), 0.25)
    assert check.fits and "not tared" in check.reason


def test_weigh_averages_readings_while_the_robot_waits(fresh_memory: RobotMemory) -> None:
    robot = _Weighing(fresh_memory, 2.45)
    robot.hold("left_hand")
    t0 = robot.time
    weight = weigh(robot, "left_hand", 0.3)
    assert weight.load == pytest.approx(2.45) and weight.samples == 15 and weight.tared
    assert robot.time == pytest.approx(t0 + 0.3)
    assert math.isclose(weight.mass, 2.45 / GRAVITY)
    with pytest.raises(InvalidSkillInput, match=r"positive finite seconds and period, got 0.0, 0.02"):
        weigh(robot, "left_hand", 0.0)


def _verify(robot: RecordingRobot, obj: str) -> str:
    robot.hold("left_hand")
    ctx = StateStub("Verify", hand="left_hand", object=obj, settle=0.2)
    return str(VerifyGrasp().act(ctx, robot))  # type: ignore[arg-type]


@pytest.mark.parametrize(("load", "held"), [(2.45, True), (0.05, False), (12.0, False)])
def test_verify_grasp_holds_only_what_weighs_like_the_object(
    fresh_memory: RobotMemory, load: float, held: bool
) -> None:
    """The cup's model weighs 0.25 kg (2.45 N): a grip on nothing heavy, or on something four
    times heavier, is not the cup."""
    robot = _Weighing(fresh_memory, load)
    outcome = _verify(robot, "green_cup")
    assert ("Holding" in outcome) == held
    assert (fresh_memory.working.object("green_cup").attached_to == "left_hand") == held


def test_a_side_grip_narrower_than_half_the_object_is_not_it(fresh_memory: RobotMemory) -> None:
    """The cup's model is 8 cm across; held from the side with the fingers 2 cm apart, the hand
    closed on something else, however much that weighs."""
    robot = _Weighing(fresh_memory, 2.45)
    robot.hold("left_hand")
    robot._opening["left_hand"] = 0.02
    ctx = StateStub("Verify", hand="left_hand", object="green_cup", settle=0.2)
    assert VerifyGrasp().act(ctx, robot) == "Lost"  # type: ignore[arg-type]
    assert "2.0 cm apart" in ctx.notes[0]
