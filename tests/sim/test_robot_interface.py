"""The simulator implements the skills' RobotInterface, and perception reaches memory through it."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from knowledge.errors import UnknownEntity
from knowledge.geometry import Pose
from sim.robot_interface import SimRobot
from skills.interface import RobotInterface


@pytest.fixture
def robot(kitchen):  # type: ignore[no-untyped-def]
    working = pytest.importorskip("knowledge.working").WorkingMemory(lambda c: c)
    working.add_object("green_cup", "cup", Pose.make((-0.3, 2.0, 0.95)), time=600.0)
    from knowledge.prior.object_models import ObjectModelLibrary

    # the robot's knowledge of the world (its map and where it starts) is the scenario's
    memory = SimpleNamespace(
        working=working,
        prior=SimpleNamespace(object_models=ObjectModelLibrary.load()),
        scenario=SimpleNamespace(world=kitchen.world.world),
    )
    bot = SimRobot(kitchen.world, memory)  # type: ignore[arg-type]
    yield bot
    bot.close()


def test_sim_robot_is_a_robot_interface(robot: SimRobot) -> None:
    assert isinstance(robot, RobotInterface)
    assert robot.hands == ("left_hand", "right_hand")
    assert robot.memory_time() >= 600.0


def test_perceive_updates_working_memory_and_contents(robot: SimRobot) -> None:
    assert robot.look_at((-0.3, 2.05, 0.95)).success
    seen = robot.perceive(0.5)
    assert "green_cup" in seen
    cup = robot.memory.working.object("green_cup")
    assert cup.last_seen is not None and cup.last_seen > 600.0
    assert robot.perceive_contents("green_cup").particles == 0
    with pytest.raises(UnknownEntity, match="salad_bowl"):  # memory knows no such container
        robot.perceive_contents("salad_bowl")
    reading = robot.gripper("left_hand")
    assert reading.opening > 0.1 and not reading.holding
