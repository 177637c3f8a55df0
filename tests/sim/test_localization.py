"""Localization on the MuJoCo kitchen: the map from knowledge, scan matching, odometry drift, move_base.

These tests may read the simulator's truth (the base's joints through ``sim.control``): they
judge the estimator, which itself reads only sensordata and ray results.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from types import SimpleNamespace

import numpy as np
import pytest

from knowledge.geometry import Pose
from sim.localization import LocalizationConfig, Localizer, floor_map
from sim.pose_filter import OdometryNoise, compose, relative, wrap_angle
from sim.robot_interface import SimRobot, SimRobotConfig
from sim.scan_match import FloorMap, MapBox, cast_scan, match_scan
from sim.session import Simulation

#: landmarks of the dinner kitchen, in the order a dinner run visits them
ROUTE = [
    (0.5, -0.15, -1.5708),
    (2.0, 1.25, 1.5708),
    (0.0, 1.3, 1.5708),
    (-2.0, 1.05, 1.5708),
    (0.5, -0.15, -1.5708),
    (0.0, 1.3, 1.5708),
]


def _error(
    est: tuple[float, float, float] | np.ndarray, true: tuple[float, float, float]
) -> tuple[float, float]:
    return math.hypot(est[0] - true[0], est[1] - true[1]), abs(wrap_angle(float(est[2]) - true[2]))


def test_a_synthetic_scan_is_cast_and_matched_exactly() -> None:
    room = FloorMap(
        [MapBox((0.0, 3.0), (3.0, 0.1)), MapBox((3.0, 0.0), (0.1, 3.0)), MapBox((-1.0, -1.0), (0.2, 0.2))]
    )
    angles = np.linspace(-math.pi, math.pi, 180, endpoint=False)
    truth = np.array([0.3, 0.2, 0.4])
    ranges, edge = cast_scan(room, truth, angles, 8.0)
    ahead = int(np.argmin(np.abs(wrap_angle_array(angles + truth[2] - math.pi / 2))))
    assert edge[ahead] >= 0 and abs(ranges[ahead] - (2.9 - 0.2)) < 0.05  # the wall 2.7 m north
    fix = match_scan(room, truth + np.array([0.05, -0.04, 0.03]), angles, ranges, 8.0)
    assert fix is not None
    assert np.allclose(fix.pose, truth, atol=1e-3)
    assert np.linalg.eigvalsh(fix.covariance)[0] > 0


def wrap_angle_array(a: np.ndarray) -> np.ndarray:
    return np.arctan2(np.sin(a), np.cos(a))


def test_the_floor_map_from_knowledge_matches_what_the_laser_sees(kitchen: Simulation) -> None:
    """The map is the scenario's furniture cut at the scanner's height; the built kitchen agrees."""
    loc = kitchen.perception.localizer
    assert len(loc.map.boxes) == len(floor_map(kitchen.world.world).boxes) > 4
    for target in ROUTE[:4]:
        assert kitchen.control.move_base(*target).success
        true = np.array(kitchen.control.base_pose())
        measured = loc.scan()
        expected, _ = cast_scan(loc.map, true, loc.angles, loc.config.max_range)
        both = np.isfinite(measured) & np.isfinite(expected)
        close = np.abs(measured[both] - expected[both]) < 0.03
        assert both.sum() > 40
        assert close.mean() > 0.8, (target, close.mean())


@pytest.mark.parametrize("offset", [(0.06, -0.04, 0.03), (-0.05, 0.05, -0.04)])
def test_scan_matching_recovers_a_known_offset_on_the_kitchen(
    kitchen: Simulation, offset: tuple[float, float, float]
) -> None:
    loc = kitchen.perception.localizer
    for target in ROUTE[:4]:
        assert kitchen.control.move_base(*target).success
        true = kitchen.control.base_pose()
        fix = match_scan(
            loc.map, np.array(true) + np.array(offset), loc.angles, loc.scan(), loc.config.max_range
        )
        assert fix is not None
        err, turn = _error(fix.pose, true)
        assert err < 0.01 and turn < math.radians(0.5), (target, err, math.degrees(turn))
        sd = np.sqrt(np.diag(fix.covariance))
        assert np.all(sd < 0.02) and np.all(sd > 0)


def _drive(sim: Simulation, laps: int, localizers: list[Localizer]) -> list[list[tuple[float, float]]]:
    errors: list[list[tuple[float, float]]] = [[] for _ in localizers]
    for _ in range(laps):
        for target in ROUTE:
            assert sim.control.move_base(*target, timeout=30.0).success
            true = sim.control.base_pose()
            for i, loc in enumerate(localizers):
                errors[i].append(_error(loc.pose(), true))
    return errors


def test_odometry_drifts_without_the_laser_and_stays_bounded_with_it(kitchen: Simulation) -> None:
    spec = kitchen.world.world
    blind = Localizer(kitchen.world, spec, LocalizationConfig(laser=False), np.random.default_rng(5))
    seeing = Localizer(kitchen.world, spec, LocalizationConfig(laser=True), np.random.default_rng(5))
    start_sd = float(np.sqrt(blind.covariance()[0, 0]))
    without, with_laser = _drive(kitchen, 2, [blind, seeing])
    # about 40 m and 30 rad of driving: odometry alone ends decimetres off, and knows it is uncertain
    assert max(e for e, _ in without) > 0.1
    assert float(np.sqrt(blind.covariance()[0, 0])) > 5 * start_sd
    # the laser keeps the estimate within 2 cm and 1 degree at every stop, and certain
    assert max(e for e, _ in with_laser) < 0.02 and max(t for _, t in with_laser) < math.radians(1.0)
    assert np.all(np.sqrt(np.diag(seeing.covariance())) < 0.01)
    assert seeing.fixes > 50 and seeing.refused <= seeing.fixes // 10
    blind.close()
    seeing.close()


def test_odometry_is_exact_without_its_errors_and_reads_only_the_encoders(kitchen: Simulation) -> None:
    exact = OdometryNoise(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    loc = Localizer(kitchen.world, kitchen.world.world, LocalizationConfig(laser=False, odometry=exact))
    _drive(kitchen, 1, [])
    err, turn = _error(loc.pose(), kitchen.control.base_pose())
    assert err < 1e-3 and turn < 1e-3
    assert np.allclose(loc.read_encoders(), kitchen.control.base_pose(), atol=1e-3)
    loc.close()


@pytest.fixture
def robot(kitchen: Simulation) -> Iterator[SimRobot]:
    working = pytest.importorskip("knowledge.working").WorkingMemory(lambda c: c)
    working.add_object("green_cup", "cup", Pose.make((-0.3, 2.0, 0.95)), time=600.0)
    working.add_agent("robot", "robot", Pose.from_xyz_yaw(0.0, 1.3, 0.0, 1.5708), ("left_hand", "right_hand"))
    memory = SimpleNamespace(working=working, scenario=SimpleNamespace(world=kitchen.world.world))
    bot = SimRobot(kitchen.world, memory, config=SimRobotConfig(localization=LocalizationConfig(laser=False)))  # type: ignore[arg-type]
    yield bot
    bot.close()


def test_move_base_goes_where_the_estimate_says(robot: SimRobot) -> None:
    """A robot that believes itself 8 cm and 3 degrees off where it stands drives by its belief."""
    joints0 = np.array(robot.control.base_pose())
    belief0 = compose(joints0, np.array([0.08, -0.05, 0.05]))
    robot.localizer.filter.mean = belief0.copy()
    target = (0.5, -0.15, -1.5708)
    res = robot.move_base(*target, speed=0.5, timeout=30.0)
    assert res.success, res.reason
    est_err, est_turn = _error(robot.base_pose(), target)
    assert est_err < 0.02 and est_turn < 0.04  # where it believes it is: the target
    # where it really is: the target as seen from its mistaken belief, laid onto the joints
    expected = compose(joints0, relative(belief0, np.array(target)))
    true_err, true_turn = _error(expected, robot.control.base_pose())
    assert true_err < 0.02 and true_turn < 0.04
    assert _error(target, robot.control.base_pose())[0] > 0.05
    # and memory has the robot where it believes it is
    robot.perceive(0.1)
    agent = robot.memory.working.agent("robot")
    assert math.hypot(agent.pose.position[0] - target[0], agent.pose.position[1] - target[1]) < 0.02


def test_the_laser_relocalizes_a_robot_that_was_wrong_and_knew_it(kitchen: Simulation) -> None:
    working = pytest.importorskip("knowledge.working").WorkingMemory(lambda c: c)
    memory = SimpleNamespace(working=working, scenario=SimpleNamespace(world=kitchen.world.world))
    bot = SimRobot(kitchen.world, memory)  # type: ignore[arg-type]
    try:
        joints0 = np.array(bot.control.base_pose())
        bot.localizer.filter.mean = compose(joints0, np.array([0.05, 0.04, -0.03]))
        bot.localizer.filter.covariance = np.diag([0.05**2, 0.05**2, 0.05**2])
        target = (2.0, 1.25, 1.5708)
        assert bot.move_base(*target, speed=0.5, timeout=30.0).success
        true = bot.control.base_pose()
        assert _error(bot.base_pose(), true)[0] < 0.015
        assert _error(target, true)[0] < 0.025  # so it stands where it meant to
        cov = np.array(bot.base_pose_covariance())
        assert np.allclose(cov, cov.T) and np.sqrt(cov[0, 0]) < 0.01
    finally:
        bot.close()


def test_an_open_door_does_not_pull_the_fit_off(kitchen: Simulation) -> None:
    """Reaching into the open fridge, the beams into it and onto the swung door are left out."""
    kitchen.world.set_door_angle("fridge_door", 1.86)
    assert kitchen.control.move_base(-1.56, 1.25, 1.56).success
    assert kitchen.control.move_base(-1.56, 1.46, 1.56).success
    true = kitchen.control.base_pose()
    shared = kitchen.perception.localizer
    fix = match_scan(shared.map, np.array(true), shared.angles, shared.scan(), shared.config.max_range)
    assert fix is not None and _error(fix.pose, true)[0] < 0.015
    for offset in [(0.02, 0.0, 0.0), (0.01, 0.01, 0.01), (0.0, -0.015, -0.01)]:
        loc = Localizer(kitchen.world, kitchen.world.world, LocalizationConfig(), np.random.default_rng(4))
        loc.filter.mean = np.array(true) + np.array(offset)
        loc.filter.covariance = np.diag([0.015**2, 0.015**2, 0.01**2])
        worst = 0.0
        for _ in range(20):  # 5 s of scans standing there
            kitchen.world.step(0.25)
            worst = max(worst, _error(loc.pose(), true)[0])
        err, turn = _error(loc.pose(), true)
        # reaching in, the robot sees little of the map (the sideboard's front, a fridge wall,
        # a few legs): the fit has room for 1 cm and 1 degree, but no false match farther off
        assert err < 0.02 and turn < math.radians(1.2), (offset, err, math.degrees(turn))
        assert worst < 0.03, (offset, worst)
        loc.close()


def test_a_confidently_wrong_filter_doubts_itself_and_finds_the_map_again(kitchen: Simulation) -> None:
    loc = Localizer(kitchen.world, kitchen.world.world, LocalizationConfig(), np.random.default_rng(2))
    loc.filter.mean = loc.filter.mean + np.array([0.08, -0.06, 0.04])
    loc.filter.covariance = np.diag([0.002**2, 0.002**2, 0.002**2])
    kitchen.world.step(6.0)
    err, turn = _error(loc.pose(), kitchen.control.base_pose())
    assert err < 0.01 and turn < math.radians(0.5), (err, turn)
    assert loc.refused >= loc.config.doubt_after
    loc.close()


def test_points_go_between_the_map_and_the_joints_frames_through_the_estimate(kitchen: Simulation) -> None:
    loc = Localizer(kitchen.world, kitchen.world.world, LocalizationConfig(laser=False))
    joints = loc.read_encoders()
    loc.filter.mean = compose(joints, np.array([0.1, 0.0, 0.1]))  # believes itself 10 cm ahead, turned
    ahead = compose(loc.filter.mean, np.array([1.0, 0.0, 0.0]))  # 1 m ahead as the robot believes
    frame = loc.frame()
    x, y, z = frame.to_joint(np.array([float(ahead[0]), float(ahead[1]), 0.8]))
    assert np.allclose([x, y], compose(joints, np.array([1.0, 0.0, 0.0]))[:2], atol=1e-9) and z == 0.8
    back = frame.to_map(np.array([x, y, z]))
    assert np.allclose(back, (ahead[0], ahead[1], 0.8), atol=1e-9)
    # orientations turn by the yaw between the frames, there and back
    q = (math.cos(0.2), 0.0, 0.0, math.sin(0.2))  # turned 0.4 rad about the vertical
    there = frame.quat_to_map(q)
    assert math.isclose(2 * math.atan2(there[3], there[0]), 0.4 + frame.turn, abs_tol=1e-9)
    assert np.allclose(frame.quat_to_joint(there), q, atol=1e-12)
    assert math.isclose(frame.turn, float(loc.filter.mean[2] - joints[2]), abs_tol=1e-9)
    # a pose goes to the map and back unchanged
    pos, quat = loc.joint_to_map_pose((x, y, z), q)
    assert np.allclose(loc.map_to_joint_pose(pos, quat)[0], (x, y, z), atol=1e-9)
    loc.close()
