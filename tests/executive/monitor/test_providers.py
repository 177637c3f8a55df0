"""The executive's robotAt: a placement reached from the landmark the robot stands at counts too."""

from __future__ import annotations

from domains.generate import build_model, inputs_from_memory
from executive.monitor.providers import PlacementRobotAtProvider, executive_registry
from knowledge.geometry import Pose


def robot_at(memory) -> set[tuple[str, ...]]:
    model = build_model(inputs_from_memory(memory, registry=executive_registry()))
    return {f[1:] for f in model.init if f[0] == "robotAt"}


def test_standing_at_the_fridge_reaches_its_shelf(dinner_memory):
    assert robot_at(dinner_memory) == {("robot", "sideboard")}
    fridge = dinner_memory.prior.navigation.node("fridge")
    dinner_memory.working.set_agent_pose(
        "robot", Pose.from_xyz_yaw(fridge.x, fridge.y, 0.0, fridge.yaw), dinner_memory.working.time
    )
    assert robot_at(dinner_memory) == {("robot", "fridge"), ("robot", "fridge_shelf")}


def test_far_from_every_landmark_the_robot_is_nowhere(dinner_memory):
    dinner_memory.working.set_agent_pose(
        "robot", Pose.from_xyz_yaw(-0.9, 0.3, 0.0, 0.0), dinner_memory.working.time
    )
    assert robot_at(dinner_memory) == set()
    assert executive_registry().get("robotAt").__class__ is PlacementRobotAtProvider
