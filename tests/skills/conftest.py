"""Fixtures of the skill tests: the dinner memory and the simulated robot on the dinner kitchen."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from knowledge.memory import RobotMemory
from knowledge.scenario import load_scenario


@pytest.fixture(scope="session")
def skill_world():  # type: ignore[no-untyped-def]
    """The dinner kitchen compiled once per session (each test resets it through SimRobot)."""
    from sim.scene import build_world

    return build_world(load_scenario("dinner").world)


@pytest.fixture
def sim_robot(skill_world, dinner_memory):  # type: ignore[no-untyped-def]
    """The simulated robot at the sideboard with the dinner beliefs, seed 0."""
    from sim.robot_interface import SimRobot

    robot = SimRobot(skill_world, dinner_memory, seed=0)
    yield robot
    robot.close()


@pytest.fixture
def fresh_memory(memory_home: Path) -> Iterator[RobotMemory]:
    """A dinner memory for chart-logic tests with the recording robot."""
    memory = RobotMemory.open(memory_home, load_scenario("dinner"))
    yield memory
    memory.close()
