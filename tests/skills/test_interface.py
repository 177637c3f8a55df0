"""The robot interface: the simulator's adapter and the test fake both satisfy it."""

from __future__ import annotations

from knowledge.memory import RobotMemory
from sim.robot_interface import SimRobot
from skills import RobotInterface
from tests.skills.recording_robot import RecordingRobot


def test_recording_robot_and_sim_robot_implement_the_interface(
    fresh_memory: RobotMemory, sim_robot: SimRobot
) -> None:
    assert isinstance(RecordingRobot(fresh_memory), RobotInterface)
    assert isinstance(sim_robot, RobotInterface)
    assert sim_robot.memory_time() >= sim_robot.memory.working.time - 1e-9


def test_sim_perception_localizes_what_the_head_looks_at(sim_robot: SimRobot) -> None:
    before = sim_robot.memory.working.object("red_cup").covariance.trace()
    sim_robot.look_at((-0.5, 2.05, 0.95))
    assert "red_cup" in sim_robot.perceive(0.5)
    assert sim_robot.memory.working.object("red_cup").covariance.trace() < before
    door = sim_robot.perceive_door("fridge_door")
    assert door.angle < 0.1 and door.axis_sign in (-1.0, 1.0)
