"""A carton that fell over is grasped from above, clear of the carton lying beside it.

Judged by the simulator's ground truth: the fingers squeeze the lying carton, nothing is welded.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from knowledge.geometry import Pose
from sim.ground_truth import ground_truth
from sim.robot_interface import SimRobot
from skills.grasp import LyingGraspParams, lying_grasp
from skills.library import SIM_PROFILE, run_skill, skill_profiles

PARAMS = LyingGraspParams.from_inputs(skill_profiles().defaults_for(SIM_PROFILE, "SelectArm"))
S = math.sqrt(0.5)
JUICE_AT = (2.25, 2.05, 0.9 + 0.035)  # lying on the counter, its length pointing away from the robot
MILK_AT = (2.39, 2.07, 0.9 + 0.035)  # lying across, its end beside the juice's middle


def _knock_over(robot: SimRobot) -> None:
    world = robot.world
    world.set_object_pose("juice", JUICE_AT, (S, S, 0.0, 0.0))  # set-up: the person laid them down
    world.set_object_pose("milk", MILK_AT, (S, 0.0, S, 0.0))
    world.set_object_pose("sponge", (2.75, 2.3, 0.92))  # out of the cartons' way
    world.step(0.5)
    # the person tells the robot where they laid them: vague beliefs its sightings then refine
    working = robot.memory.working
    for name, at in (("juice", JUICE_AT), ("milk", MILK_AT)):
        cls = working.object(name).class_name
        working.remove_object(name)
        working.add_object(
            name, cls, Pose.make(at), np.eye(3) * 0.1**2, existence=0.5, time=robot.memory_time()
        )
    assert run_skill(robot, "MovePlatformToLandmark", {"target": "counter"}).outcome == "Success"
    robot.look_at(JUICE_AT)
    robot.perceive(1.0)


def test_standing_objects_get_no_lying_grasp(sim_robot: SimRobot) -> None:
    for name in ("green_cup", "juice", "salad_bowl"):
        assert lying_grasp(sim_robot, name, "left_hand", PARAMS) is None


@pytest.mark.slow
def test_a_lying_carton_is_grasped_from_above_beside_the_other(sim_robot: SimRobot) -> None:
    _knock_over(sim_robot)
    found = lying_grasp(sim_robot, "juice", "left_hand", PARAMS)
    assert found is not None
    grasp, height = found
    assert grasp.approach == (0.0, 0.0, -1.0) and abs(height - 0.07) < 0.01
    # the milk lies across the juice's middle: the fingers come down off it, along the juice
    assert abs(grasp.offset[1]) >= 0.025 and abs(grasp.offset[0]) < 0.01
    res = run_skill(sim_robot, "GraspObject", {"object": "juice", "hand": "left_hand"})
    assert res.outcome == "Success", res.reason
    assert "GraspObject/Descend" in res.states and "GraspObject/Servo" not in res.states
    truth = ground_truth(sim_robot.world).objects
    assert truth["juice"].held_by == "left_hand"
    assert truth["juice"].position[2] > JUICE_AT[2] + 0.1  # lifted off the counter
    assert np.linalg.norm(np.asarray(truth["milk"].position) - np.asarray(MILK_AT)) < 0.03  # not struck


def test_tilt_from_the_place_orientation_ignores_a_cylinders_roll(sim_robot: SimRobot) -> None:
    """A lying whisk that rolled about its own axis still lies as placed; a tipped carton does not."""
    from skills.object_shape import place_tilt

    lying = sim_robot.memory.prior.object_models.get("whisk").place_orientation  # about y by 90 deg
    q = np.zeros(4)
    mujoco.mju_mulQuat(q, np.asarray(lying), np.array([math.cos(0.6), 0.0, 0.0, math.sin(0.6)]))  # roll
    assert place_tilt(sim_robot, "whisk", q) < 1e-6
    assert abs(place_tilt(sim_robot, "orange_juice_carton", (S, S, 0.0, 0.0)) - math.pi / 2) < 1e-6
    assert place_tilt(sim_robot, "orange_juice_carton", (1.0, 0.0, 0.0, 0.0)) < 1e-9
