"""The salad bowl, too wide for a side grasp, is held by its rim from above (object model's grasp).

Judged by the simulator's ground truth: nothing is welded, the fingers squeeze the rim.
"""

from __future__ import annotations

import numpy as np

from sim.ground_truth import ground_truth
from sim.robot_interface import SimRobot
from skills.geometry import heading_vectors
from skills.grasp import top_grasp
from skills.library import run_skill
from skills.object_shape import grasp_offset

BOWL = "salad_bowl"


def test_top_grasp_puts_the_rim_point_on_the_hands_side_of_the_base(sim_robot: SimRobot) -> None:
    _, left = heading_vectors(sim_robot.base_pose()[2])
    for hand, side in (("left_hand", 1.0), ("right_hand", -1.0)):
        top = top_grasp(sim_robot, BOWL, hand)
        assert top is not None
        offset = np.asarray(top.offset)
        assert abs(float(offset @ left) - side * 0.11) < 1e-3  # perceived heading noise
        assert abs(offset[2] - 0.05) < 1e-9 and top.approach[2] < -0.99 and top.pregrasp == 0.08


def test_narrow_classes_keep_the_side_grasp(sim_robot: SimRobot) -> None:
    assert top_grasp(sim_robot, "green_cup", "left_hand") is None  # no grasp from above at all
    assert top_grasp(sim_robot, "green_cup", "right_hand") is not None  # one from above, but narrow:
    assert top_grasp(sim_robot, "green_cup", "right_hand", min_width=0.15) is None
    assert top_grasp(sim_robot, "sponge", "left_hand", min_width=0.15) is None
    assert top_grasp(sim_robot, BOWL, "left_hand", min_width=0.15) is not None
    assert grasp_offset(sim_robot, BOWL, "left_hand") == [0.0, 0.0, 0.0]  # the bowl has no side grasp


def test_bowl_is_grasped_by_its_rim_on_the_counter_and_placed_on_the_sideboard(sim_robot: SimRobot) -> None:
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "counter"}).outcome == "Success"
    res = run_skill(sim_robot, "GraspObject", {"object": BOWL, "hand": "left_hand"})
    assert res.outcome == "Success", res.states
    assert "GraspObject/Descend" in res.states and "GraspObject/Servo" not in res.states
    truth = ground_truth(sim_robot.world).objects[BOWL]
    assert truth.held_by == "left_hand" and truth.on is None
    assert truth.position[2] < sim_robot.hand_pose("left_hand")[0][2]  # hangs under the hand on its rim
    assert run_skill(sim_robot, "MovePlatformToLandmark", {"target": "sideboard"}).outcome == "Success"
    assert ground_truth(sim_robot.world).objects[BOWL].held_by == "left_hand"
    res = run_skill(sim_robot, "PlaceObject", {"hand": "left_hand", "object": BOWL, "location": "sideboard"})
    assert res.outcome == "Success", res.states
    assert "PlaceObject/RiseRim" in res.states
    truth = ground_truth(sim_robot.world).objects[BOWL]
    assert truth.region == "sideboard" and truth.on == "sideboard" and truth.held_by is None and truth.upright
    assert not sim_robot.gripper("left_hand").holding
