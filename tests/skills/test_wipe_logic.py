"""Wipe's judgement by the camera's look at the band the strokes swept (recording robot, no MuJoCo)."""

from __future__ import annotations

import pytest

from knowledge.memory import RobotMemory
from skills.library import run_skill
from skills.wipe import band_half, clean_area, tool_halves
from tests.skills.recording_robot import RecordingRobot


def _holding_the_sponge(memory: RobotMemory) -> tuple[RecordingRobot, str]:
    robot = RecordingRobot(memory, base=(2.0, 1.25, 1.5708), visible=("sponge",))
    grasp = run_skill(robot, "GraspObject", {"object": "sponge"})
    assert grasp.outcome == "Success", grasp.reason
    return robot, str(grasp.outputs["hand"])


@pytest.mark.parametrize(
    ("view", "stained", "outcome", "why"),
    [
        (1.0, 0.02, "Success", ""),  # the band reads clean (the camera's false stains only)
        (1.0, 0.9, "Failure", "reads clean"),  # the strokes left it stained
        (0.3, 0.0, "Failure", "not seen well enough"),  # the arm hid most of it
    ],
)
def test_the_wipe_succeeds_only_when_the_band_reads_clean(
    fresh_memory: RobotMemory, view: float, stained: float, outcome: str, why: str
) -> None:
    robot, hand = _holding_the_sponge(fresh_memory)
    robot.stains = [(view, stained)]
    res = run_skill(robot, "Wipe", {"hand": hand, "tool": "sponge", "location": "counter"})
    assert res.outcome == outcome, res.reason
    assert why in res.reason
    looks = [c for c in robot.calls if c[0] == "perceive_stains"]
    assert len(looks) == 1  # one look, after the strokes
    _, (location, centre, half, _yaw) = looks[0]
    assert location == "counter"
    region = fresh_memory.prior.navigation.node("counter").region
    assert region is not None
    assert all(abs(centre[i] - region.center[i]) <= region.half_extents[i] for i in range(2))
    assert half == pytest.approx(band_half(robot, "sponge", 0.2, 0.05))
    # the look comes after the hand was held out of the way, not over the band
    names = robot.names()
    assert names.index("perceive_stains") > max(i for i, n in enumerate(names) if n == "move_hand")


def test_the_band_covers_the_strokes_and_the_sponge_beside_them(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    long, narrow = tool_halves(robot, "sponge")
    assert (long, narrow) == pytest.approx((0.055, 0.035))  # the sponge's model: 11 x 7 cm
    along, across = band_half(robot, "sponge", 0.2, 0.05)
    assert along == pytest.approx(0.1 + 0.055 + 0.05) and across == pytest.approx(0.035 + 0.05)


def test_clean_area_counts_the_camera_s_false_stains_as_clean() -> None:
    half = (0.2, 0.1)  # a 0.08 m^2 band
    assert clean_area(0.02, half, 0.02, 0.88) == pytest.approx(0.08)
    assert clean_area(0.90, half, 0.02, 0.88) == pytest.approx(0.0)
    assert clean_area(0.46, half, 0.02, 0.88) == pytest.approx(0.04)
    assert clean_area(1.0, half, 0.02, 0.88) == 0.0  # never negative
