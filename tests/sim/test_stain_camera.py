"""The stain camera: what it sees of a surface, and how its colour reads the world's dirt."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.dirt import spread_dirt
from sim.errors import SimError
from sim.robot_interface import SimRobot
from sim.stain_camera import StainCamera, StainConfig, StainLook


def _patch_ahead(robot: SimRobot, ahead: float = 0.62) -> tuple[list[float], float]:
    x, y, yaw = robot.base_pose()
    return [x + ahead * np.cos(yaw), y + ahead * np.sin(yaw)], yaw


def _at_counter(robot: SimRobot) -> None:
    from skills.library import run_skill

    assert run_skill(robot, "MovePlatformToLandmark", {"target": "counter"}).success


def test_a_dirty_patch_reads_stained_and_a_wiped_strip_reads_clean(sim_robot: SimRobot) -> None:
    _at_counter(sim_robot)
    dirt = spread_dirt(sim_robot.world, "counter")
    centre, yaw = _patch_ahead(sim_robot)
    look = sim_robot.perceive_stains("counter", centre, (0.1, 0.04), yaw + np.pi / 2)
    cfg = StainConfig()
    assert look.view > 0.9
    assert look.stained == pytest.approx(1.0 - cfg.miss, abs=0.08)
    # the world's dirt wiped off under the patch (as a sponge would): the camera sees it gone
    gone = (np.abs(dirt.spots[:, 0] - centre[0]) < 0.15) & (np.abs(dirt.spots[:, 1] - centre[1]) < 0.08)
    dirt.present[gone] = False
    clean = sim_robot.perceive_stains("counter", centre, (0.1, 0.04), yaw + np.pi / 2)
    assert clean.view > 0.9 and clean.stained < 0.08


def test_a_clean_counter_reads_clean_and_what_stands_on_it_hides_the_surface(sim_robot: SimRobot) -> None:
    _at_counter(sim_robot)
    bowl = sim_robot.memory.working.object("salad_bowl").pose.position  # where the robot believes it
    look = sim_robot.perceive_stains("counter", [float(bowl[0]), float(bowl[1])], (0.1, 0.1), 0.0)
    assert look.stained < 0.1  # no dirt: only the camera's false stains
    assert look.view < 0.5  # the bowl stands on the patch and hides more behind it


def test_the_blinded_camera_sees_no_surface(sim_robot: SimRobot) -> None:
    _at_counter(sim_robot)
    sim_robot.perception.faults.blind_until = sim_robot.world.time + 5.0
    centre, yaw = _patch_ahead(sim_robot)
    assert sim_robot.perceive_stains("counter", centre, (0.1, 0.04), yaw).view == 0.0


def test_a_location_without_a_surface_is_refused(sim_robot: SimRobot) -> None:
    from knowledge.errors import UnknownEntity

    names = [loc.name for loc in sim_robot.memory.scenario.world.locations if loc.surface is None]
    assert names, "the dinner scene has a location without a surface"
    with pytest.raises(UnknownEntity, match="location with a surface"):
        sim_robot.perceive_stains(names[0], [0.0, 0.0], (0.1, 0.1), 0.0)


@pytest.mark.parametrize(
    "kw", [{"spacing": 0.0}, {"miss": 1.5}, {"false_stain": -0.1}, {"reach": 0.0}, {"range_sigma": -1.0}]
)
def test_bad_stain_config_is_refused(kw: dict[str, float]) -> None:
    with pytest.raises(SimError, match="stain look"):
        StainConfig(**kw)


@settings(max_examples=50, deadline=None)
@given(points=st.integers(0, 500), seen=st.integers(0, 500), stained=st.integers(0, 500))
def test_a_look_s_shares_stay_shares(points: int, seen: int, stained: int) -> None:
    seen, stained = min(seen, points), min(stained, seen, points)
    look = StainLook(points, seen, stained)
    assert 0.0 <= look.view <= 1.0 and 0.0 <= look.stained_share <= 1.0
    assert (look.view == 0.0) == (seen == 0)


def test_the_camera_aims_only_at_the_patch_it_is_given(sim_robot: SimRobot) -> None:
    """Rays aimed off the counter, beyond its back, see no counter surface at its height."""
    _at_counter(sim_robot)
    camera = StainCamera(sim_robot.world, np.random.default_rng(0), frame=sim_robot.localizer.frame)
    x, y, yaw = sim_robot.base_pose()
    far = (x + 2.0 * np.cos(yaw), y + 2.0 * np.sin(yaw))  # behind the counter, at its height: the wall
    assert camera.look_at(far, (0.05, 0.05), 0.0, 0.9).view < 0.2
