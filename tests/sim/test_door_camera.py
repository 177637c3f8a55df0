"""A door's angle from depth rays aimed at the map's door, and from the hand on its handle."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from knowledge.errors import KnowledgeError
from knowledge.scenario import load_scenario
from knowledge.scenario.doors import DOOR_PANEL_OUT, door_geometry, fit_angle
from sim.door_camera import DoorCameraConfig, angle_from_hand
from sim.errors import SimError, UnknownSimEntity
from sim.robot_interface import SimRobot

DOOR = "fridge_door"
FRIDGE = door_geometry(load_scenario("dinner").world, DOOR)


def _handle_geom(robot: SimRobot) -> int:
    m = robot.world.model
    return next(g for g in range(m.ngeom) if m.geom(g).name == f"{DOOR}_handle")


@pytest.mark.parametrize("angle", [0.0, 0.7, 1.5, 1.95])
def test_the_maps_door_is_where_the_world_built_it(sim_robot: SimRobot, angle: float) -> None:
    sim_robot.world.set_door_angle(DOOR, angle)
    sim_robot.world.step(0.05)
    true = np.asarray(sim_robot.world.data.geom_xpos[_handle_geom(sim_robot)])
    assert np.allclose(FRIDGE.handle(sim_robot.world.door_angle(DOOR)), true, atol=1e-3)


@pytest.mark.parametrize("angle", [0.0, 0.45, 1.2, 1.9])
def test_the_camera_measures_the_angle_the_world_has(sim_robot: SimRobot, angle: float) -> None:
    world = sim_robot.world
    world.set_door_angle(DOOR, angle)
    world.step(0.2)
    reading = sim_robot.perceive_door(DOOR)
    assert reading.seen
    assert reading.angle == pytest.approx(world.door_angle(DOOR), abs=0.02)
    handle = np.asarray(world.data.geom_xpos[_handle_geom(sim_robot)])
    assert np.allclose(reading.handle, handle, atol=0.02)


def test_a_door_out_of_sight_keeps_its_last_angle_and_says_it_was_not_seen(sim_robot: SimRobot) -> None:
    world = sim_robot.world
    assert sim_robot.perceive_door(DOOR).seen
    world.set_door_angle(DOOR, 1.0)  # the person opens it while the camera is blind
    sim_robot.faults.fire("camera_blind:seconds=5")
    reading = sim_robot.perceive_door(DOOR)
    assert not reading.seen and reading.angle == pytest.approx(0.0, abs=0.02)


def test_a_door_never_seen_has_no_angle(sim_robot: SimRobot) -> None:
    sim_robot.faults.fire("camera_blind:seconds=5")
    reading = sim_robot.perceive_door(DOOR)
    assert not reading.seen and math.isnan(reading.angle)


def test_an_unknown_door_is_a_clear_error(sim_robot: SimRobot) -> None:
    with pytest.raises(UnknownSimEntity, match="oven_door"):
        sim_robot.perceive_door("oven_door")
    with pytest.raises(KnowledgeError, match="no door named"):
        door_geometry(load_scenario("dinner").world, "oven_door")


def test_the_hand_on_the_handle_knows_the_angle() -> None:
    assert angle_from_hand(FRIDGE, FRIDGE.handle(0.8)) == pytest.approx(0.8, abs=0.011)
    near = FRIDGE.handle(1.3) + np.array([0.02, -0.01, 0.03])
    assert angle_from_hand(FRIDGE, near) == pytest.approx(1.3, abs=0.05)
    assert angle_from_hand(FRIDGE, FRIDGE.handle(0.8) + np.array([0.3, 0.0, 0.0])) is None


@settings(max_examples=60, deadline=None)
@given(
    angle=st.floats(0.0, 2.0),
    seed=st.integers(0, 2**16),
    # from 6 hits: 5 noisy hits once fitted 0.09 rad off (angle 1.0, seed 1110), where they
    # lie 3.0 mm RMS from the door against 4.8 mm at the true angle: noise no fit can tell
    # from the door (1,500 other draws stayed within 0.011); the camera accepts 4 (min_hits)
    n=st.integers(6, 40),
)
def test_the_fit_finds_the_angle_of_noisy_points_on_the_panel(angle: float, seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    along = rng.uniform(0.1, FRIDGE.width - 0.02, n)
    height = rng.uniform(0.2, FRIDGE.height - 0.2, n)
    points = np.array(
        [FRIDGE.point(angle, a, DOOR_PANEL_OUT + 0.02, h) for a, h in zip(along, height, strict=True)]
    )
    points += rng.normal(0.0, 0.004, points.shape)
    fitted, rms = fit_angle(FRIDGE, points)
    assert fitted == pytest.approx(angle, abs=0.03)
    assert rms < 0.02


def test_the_fit_refuses_what_is_not_points() -> None:
    with pytest.raises(KnowledgeError, match="fit_angle"):
        fit_angle(FRIDGE, np.zeros((0, 3)))


def test_a_bad_door_camera_config_is_refused() -> None:
    with pytest.raises(SimError, match="min_hits"):
        DoorCameraConfig(min_hits=0)
