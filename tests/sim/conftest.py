"""Fixtures of the simulator tests: a tiny world built in code, and the dinner kitchen built once."""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from knowledge.scenario.model import (
    AgentSpec,
    FurnitureSpec,
    LocationSpec,
    ObjectSpec,
    SurfaceSpec,
    WorldSpec,
)
from sim.scene import build_world
from sim.session import Simulation
from sim.world import KitchenWorld


def tiny_world_spec() -> WorldSpec:
    """One table, one cup, the robot facing the table."""
    return WorldSpec(
        furniture=(FurnitureSpec("table", "table", (0.0, 0.0), 0.0, (1.0, 0.6, 0.75)),),
        doors=(),
        locations=(
            LocationSpec(
                "table",
                "table",
                stand_at=(0.0, -0.75, 1.5708),
                surface=SurfaceSpec((0.0, 0.0), (1.0, 0.6), 0.75),
            ),
        ),
        paths=(),
        agents=(AgentSpec("robot", "robot", "table", None, ("left_hand", "right_hand")),),
        objects=(ObjectSpec("cup", "cup", "table", (-0.1, -0.1)),),
    )


@pytest.fixture
def tiny_world() -> KitchenWorld:
    """A freshly built tiny world (cheap: a few bodies)."""
    return build_world(tiny_world_spec())


@pytest.fixture(scope="session")
def kitchen_world() -> Simulation:
    """The dinner scenario's simulation, built once per session; call ``reset(seed)`` before use."""
    return Simulation.from_scenario("dinner")


@pytest.fixture
def kitchen(kitchen_world: Simulation) -> Iterator[Simulation]:
    """The dinner simulation reset to its initial state with seed 0."""
    kitchen_world.reset(0)
    yield kitchen_world


@pytest.fixture
def sim_robot(kitchen: Simulation, dinner_memory):  # type: ignore[no-untyped-def]
    """The simulated robot on the dinner kitchen (seed 0) with the dinner beliefs."""
    from sim.robot_interface import SimRobot

    robot = SimRobot(kitchen.world, dinner_memory, seed=0)
    yield robot
    robot.close()
