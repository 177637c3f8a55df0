"""Wipe's own states with the recording robot (no MuJoCo): the press is felt by the wrist,
and the strokes follow the surface by force."""

from __future__ import annotations

from collections.abc import Callable

from knowledge.memory import RobotMemory
from skills.wipe import PressDown, WipeStrokes
from tests.skills.recording_robot import BELOW, WEIGHT, OverSurface, StateStub

HAND = "left_hand"


def _flat(height: float) -> Callable[[float, float], float]:
    return lambda _x, _y: height


def _press(robot: OverSurface, force: float = 1.0) -> StateStub:
    ctx = StateStub("Press", hand=HAND, force=force, step=0.002, reach=0.03, speed=0.05)
    ctx.output["event"] = PressDown().act(ctx, robot)  # type: ignore[arg-type]
    return ctx


def test_the_press_stops_where_the_wrist_feels_it(fresh_memory: RobotMemory) -> None:
    robot = OverSurface(fresh_memory, HAND, _flat(0.9))
    robot._hand_pos[HAND] = (0.3, 1.7, 0.9 + BELOW + 0.01)  # the sponge 1 cm over the surface
    ctx = _press(robot, force=1.0)
    assert ctx.output["event"] == "Pressed", ctx.notes
    assert abs(float(ctx.output["free_load"]) - WEIGHT) < 1e-9
    # 1 N at 500 N/m is 2 mm into the surface; the steps are 2 mm
    assert 0.9 + BELOW - 0.004 - 1e-9 <= float(ctx.output["height"]) <= 0.9 + BELOW - 0.002 + 1e-9


def test_a_press_over_nothing_fails_and_says_so(fresh_memory: RobotMemory) -> None:
    robot = OverSurface(fresh_memory, HAND, _flat(0.5))  # far below the reach
    robot._hand_pos[HAND] = (0.3, 1.7, 0.93)
    ctx = _press(robot)
    assert ctx.output["event"] == "NoContact"
    assert "felt no surface within 0.030 m" in ctx.notes[0]
    assert robot._hand_pos[HAND][2] >= 0.93 - 0.03 - 1e-9  # it went no deeper than its reach


def _stroke(robot: OverSurface, height: float, *, step: float, follow: float = 0.01) -> StateStub:
    ctx = StateStub(
        "Strokes",
        hand=HAND,
        free_load=WEIGHT,
        height=height,
        length=0.2,
        strokes=4,
        speed=0.1,
        tolerance=0.04,
        force=1.0,
        step=step,
        follow=follow,
        piece=0.05,
        min_contact=0.8,
    )
    ctx.output["event"] = WipeStrokes().act(ctx, robot)  # type: ignore[arg-type]
    return ctx


def _sloped(robot: OverSurface) -> float:
    """A surface rising 6 mm over the stroke's 20 cm to the robot's left (-x here: the
    robot faces +y); the hand pressed 1 N into it at the stroke's middle. Returns the height."""
    robot.surface = lambda x, _y: 0.9 + 0.03 * (0.3 - x)
    pressed = 0.9 + BELOW - 0.002
    robot._hand_pos[HAND] = (0.3, 1.7, pressed)
    return pressed


def test_the_strokes_follow_a_sloped_surface_by_force(fresh_memory: RobotMemory) -> None:
    robot = OverSurface(fresh_memory, HAND, _flat(0.9))
    ctx = _stroke(robot, _sloped(robot), step=0.002)
    assert ctx.output["event"] == "Wiped", ctx.notes
    assert float(ctx.output["contact_share"]) >= 0.8
    # where the surface rose, the hand went up: no stroke end was pushed 5 N into it
    heights = [c[1][1][2] for c in robot.calls if c[0] == "move_hand"]
    assert max(heights) > 0.9 + BELOW - 0.002


def test_strokes_held_at_one_height_lose_the_surface_and_say_so(fresh_memory: RobotMemory) -> None:
    robot = OverSurface(fresh_memory, HAND, _flat(0.9))
    ctx = _stroke(robot, _sloped(robot), step=0.0)  # no correction: a position-only wipe
    assert ctx.output["event"] == "LostContact"
    assert "felt the surface at the end of" in ctx.notes[0]


def test_a_slipping_tool_is_followed_no_further_than_allowed(fresh_memory: RobotMemory) -> None:
    """A surface that gives way without end (a sponge sliding up between the fingers feels
    so) is followed only ``follow`` down, not until the fingers meet the table."""
    robot = OverSurface(fresh_memory, HAND, _flat(0.5))
    ctx = _stroke(robot, 0.92, step=0.002, follow=0.004)
    assert ctx.output["event"] == "LostContact"
    assert min(c[1][1][2] for c in robot.calls if c[0] == "move_hand") >= 0.92 - 0.004 - 1e-9


def test_a_tool_lost_while_stroking_is_reported(fresh_memory: RobotMemory) -> None:
    robot = OverSurface(fresh_memory, HAND, _flat(0.9))
    pressed = _sloped(robot)
    robot.open_gripper(HAND)
    ctx = _stroke(robot, pressed, step=0.002)
    assert ctx.output["event"] == "Dropped"
