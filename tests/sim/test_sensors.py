"""The robot's body sensors: declared in the model, read from sensordata, with noise."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim.errors import SimError
from sim.robot import HANDS, finger_joint_names
from sim.robot_interface import SimRobot
from sim.sensors import GripSense, RobotSensors, SensorNoise, grip_empty, grip_holds, hand_mass
from skills.grip import weigh
from skills.library import run_skill

CUP = "green_cup"


def test_the_model_declares_every_body_sensor(sim_robot: SimRobot) -> None:
    model = sim_robot.world.model
    names = {model.sensor(i).name for i in range(model.nsensor)}
    for hand in HANDS:
        a, b = finger_joint_names(hand)
        assert {f"{a}_touch", f"{b}_touch", f"{a}_encoder", f"{b}_encoder"} <= names
        assert {f"{hand}_wrist_force", f"{hand}_wrist_torque", f"{hand}_grip_force"} <= names
        side = hand.removesuffix("_hand")
        assert f"{side}_elbow_encoder" in names


def test_an_empty_hand_reads_its_own_weight_and_nothing_on_its_pads(sim_robot: SimRobot) -> None:
    sensors = RobotSensors(sim_robot.world, noiseless=True)
    force, _ = sensors.wrist_raw("left_hand")
    rot = np.array(sim_robot.world.data.site_xmat[sensors._ft_site["left_hand"]]).reshape(3, 3)
    # the wrist holds the hand up against gravity, nothing more
    assert (rot @ force)[2] == pytest.approx(hand_mass(sim_robot.world, "left_hand") * 9.81, abs=0.02)
    assert sensors.grip("left_hand").pads == (0.0, 0.0)
    load, _ = sensors.wrist_load("left_hand")
    assert np.abs(load).max() < 0.02


def test_a_held_cup_presses_both_pads_and_weighs_its_mass(sim_robot: SimRobot) -> None:
    res = run_skill(sim_robot, "GraspObject", {"object": CUP})
    assert res.outcome == "Success"
    hand = str(res.outputs["hand"])
    reading = sim_robot.gripper(hand)
    assert reading.holding and min(reading.pads) > 5.0
    assert sim_robot.wrist(hand).tared  # the grasp tared the sensor when it opened the hand
    weight = weigh(sim_robot, hand, 0.4)
    mass = sim_robot.memory.prior.object_models.get("cup").mass
    assert weight.load == pytest.approx(mass * 9.81, abs=0.15)
    assert weight.sigma < 0.03
    # the same cup dropped by the fault: the readings alone say the hand is empty
    sim_robot.faults.fire(f"drop_held:hand={hand}")
    sim_robot.wait(1.5)
    assert not sim_robot.gripper(hand).holding


def test_closing_on_nothing_is_not_a_grip(sim_robot: SimRobot) -> None:
    reading = sim_robot.close_gripper("right_hand", 20.0)
    assert not reading.holding
    assert reading.opening < 0.006  # the fingers closed past each other (the robot's parts do not collide)
    assert max(reading.pads) < 1.0  # nothing between them


def test_readings_are_noisy_but_the_noise_has_its_own_stream(sim_robot: SimRobot) -> None:
    draws = sim_robot.perception.rng.bit_generator.state
    a = sim_robot.wrist("left_hand").force
    b = sim_robot.wrist("left_hand").force
    assert a != b  # noise: two readings of the same instant differ
    assert sim_robot.perception.rng.bit_generator.state == draws  # perception's noise is untouched


def test_an_untared_sensor_keeps_its_bias_and_a_tare_removes_it(sim_robot: SimRobot) -> None:
    sensors = RobotSensors(
        sim_robot.world, SensorNoise(wrist_force=0.0, wrist_force_bias=0.3), np.random.default_rng(3)
    )
    before, _ = sensors.wrist_load("left_hand")
    assert np.abs(before).max() > 0.01
    sensors.tare_wrist("left_hand")
    after, _ = sensors.wrist_load("left_hand")
    assert np.abs(after).max() < 1e-6


def test_sensor_noise_rejects_a_negative_or_infinite_deviation() -> None:
    with pytest.raises(SimError, match="touch"):
        SensorNoise(touch=-0.1)
    with pytest.raises(SimError, match="encoder"):
        SensorNoise(encoder=float("inf"))


def test_an_unknown_sensor_is_a_clear_error(sim_robot: SimRobot) -> None:
    sensors = RobotSensors(sim_robot.world, noiseless=True)
    with pytest.raises(SimError, match="no sensor named"):
        sensors._raw("left_hand_nose")
    assert int(mujoco.mj_name2id(sim_robot.world.model, mujoco.mjtObj.mjOBJ_SENSOR, "left_hand_nose")) < 0


@settings(max_examples=200, deadline=None)
@given(
    closing=st.booleans(),
    opening=st.floats(0.0, 0.12),
    pad_a=st.floats(0.0, 50.0),
    pad_b=st.floats(0.0, 50.0),
)
def test_the_grip_rule_needs_a_closed_hand_a_gap_and_both_pads(
    closing: bool, opening: float, pad_a: float, pad_b: float
) -> None:
    sense = GripSense("left_hand", opening, closing, 20.0 if closing else 0.0, 0.0, (pad_a, pad_b))
    holds = grip_holds(sense, min_opening=0.006, min_touch=1.0)
    assert holds == (closing and opening >= 0.006 and min(pad_a, pad_b) >= 1.0)
    # empty only on evidence: open, closed to no gap, or no pad pressed; never both
    empty = grip_empty(sense, min_opening=0.006, min_touch=1.0)
    assert empty == (not closing or opening < 0.006 or max(pad_a, pad_b) < 1.0)
    assert not (holds and empty)
    if closing and opening >= 0.006 and (pad_a >= 1.0) != (pad_b >= 1.0):
        assert not holds and not empty  # one pad pressed at a gap: neither
