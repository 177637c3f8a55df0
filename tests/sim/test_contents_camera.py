"""Looking into a container with depth rays aimed where memory believes it is."""

from __future__ import annotations

import numpy as np
import pytest

from knowledge.geometry import Pose
from sim.contents_camera import ContentsCamera, ContentsConfig
from sim.errors import SimError
from sim.ground_truth import particles_inside
from sim.robot_interface import SimRobot
from skills.library import run_skill


@pytest.fixture
def at_counter(sim_robot: SimRobot) -> SimRobot:
    """The robot standing at the counter, where the salad bowl is (from the start, 2 m away
    and 0.6 m below the camera, the bowl's near wall hides all of its bottom)."""
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).outcome == "Success"
    return sim_robot


def _fill_bowl(robot: SimRobot, grains: int) -> None:
    """The world's act: ``grains`` of the corn lie in the salad bowl (moved kinematically)."""
    world = robot.world
    bowl = world.object_position("salad_bowl")
    info = world.objects["corn"]
    for i, (bid, adr) in enumerate(zip(info.particle_body_ids, info.particle_qpos_adrs, strict=True)):
        if i >= grains:
            break
        angle = 2 * np.pi * i / max(grains, 1)
        target = bowl + np.array([0.06 * np.cos(angle), 0.06 * np.sin(angle), -0.035])
        world.data.qpos[adr : adr + 3] += target - np.asarray(world.data.xpos[bid])
    world.step(0.5)


def test_an_empty_bowl_in_view_shows_no_grains_and_part_of_its_inside(at_counter: SimRobot) -> None:
    sim_robot = at_counter
    reading = sim_robot.perceive_contents("salad_bowl")
    assert reading.particles == 0
    assert 0.2 < reading.view < 1.0  # seen from beside, the near wall hides part of the bottom


def test_grains_in_the_bowl_are_seen_but_never_more_than_lie_there(at_counter: SimRobot) -> None:
    sim_robot = at_counter
    _fill_bowl(sim_robot, 8)
    assert particles_inside(sim_robot.world, "salad_bowl").get("corn") == 8
    counts = [sim_robot.perceive_contents("salad_bowl").particles for _ in range(5)]
    assert max(counts) <= 8
    assert max(counts) >= 2  # the far half of the bottom is in view


def test_the_rays_go_where_memory_believes_the_container_not_where_it_is(at_counter: SimRobot) -> None:
    sim_robot = at_counter
    """Memory believes the bowl half a metre away from where it stands: the rays aimed there
    reach no bowl's inside, whatever lies in the real one."""
    _fill_bowl(sim_robot, 8)
    working = sim_robot.memory.working
    bowl = working.object("salad_bowl")
    moved = np.asarray(bowl.pose.position) + np.array([0.5, 0.0, 0.0])
    working.localize("salad_bowl", Pose.make(moved, bowl.pose.orientation), 1.0, sim_robot.memory_time())
    reading = sim_robot.perceive_contents("salad_bowl")
    assert reading.particles == 0


def test_from_afar_the_rim_hides_the_inside(sim_robot: SimRobot) -> None:
    assert sim_robot.perceive_contents("salad_bowl").view < 0.05  # at the sideboard, 2 m from the bowl


def test_a_box_shaped_object_is_not_looked_into(at_counter: SimRobot) -> None:
    sim_robot = at_counter
    with pytest.raises(SimError, match="round open containers"):
        sim_robot.perceive_contents("juice")


def test_a_bad_contents_config_is_refused() -> None:
    with pytest.raises(SimError, match="spacing"):
        ContentsConfig(spacing=0.0)
    with pytest.raises(SimError, match="shares"):
        ContentsConfig(grain_miss=1.5)


def test_a_missing_camera_is_a_clear_error(at_counter: SimRobot) -> None:
    sim_robot = at_counter
    with pytest.raises(SimError, match="no camera named"):
        ContentsCamera(sim_robot.world, np.random.default_rng(0), camera="tail_camera")


def test_grains_beside_the_bowl_are_seen_spilled_and_not_inside(at_counter: SimRobot) -> None:
    """The world's act: four corn grains lie on the counter just beside the bowl, on the side
    the camera sees."""
    world = at_counter.world
    bowl = world.object_position("salad_bowl")
    eye = np.asarray(at_counter.head_position())
    toward = (eye - bowl)[:2] / np.linalg.norm((eye - bowl)[:2])
    side = np.array([-toward[1], toward[0]])
    info = world.objects["corn"]
    for i, (bid, adr) in enumerate(zip(info.particle_body_ids[:4], info.particle_qpos_adrs[:4], strict=True)):
        spot = bowl[:2] + 0.18 * toward + (i - 1.5) * 0.03 * side
        target = np.array([spot[0], spot[1], bowl[2] - 0.06 + 0.011])
        world.data.qpos[adr : adr + 3] += target - np.asarray(world.data.xpos[bid])
    world.step(0.3)
    reading = at_counter.perceive_contents("salad_bowl")
    assert 2 <= reading.spilled <= 4
    assert reading.particles == 0
