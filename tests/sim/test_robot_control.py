"""Robot control: base to a pose, hands to Cartesian targets (mink IK) within limits, grippers by force."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from sim.control import RobotControl, hand_orientation
from sim.errors import ControlError, UnknownSimEntity
from sim.robot import HANDS, arm_joint_names
from sim.world import KitchenWorld


def test_base_drives_to_a_pose(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    result = control.move_base(0.4, -0.9, 1.2)
    assert result.success, result.reason
    x, y, yaw = control.base_pose()
    assert math.hypot(x - 0.4, y + 0.9) < 0.02
    assert yaw == pytest.approx(1.2, abs=0.04)


def test_hand_reaches_a_cartesian_target_within_joint_limits(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    target = np.array([-0.15, -0.25, 1.0])  # above the table, in front of the left arm
    quat = hand_orientation((0.0, 1.0, 0.0))
    result = control.move_hand("left_hand", target, quat)
    assert result.success, result.reason
    pos, _ = control.hand_pose("left_hand")
    assert np.linalg.norm(pos - target) < 0.02
    m = tiny_world.model
    for name in arm_joint_names("left_hand"):
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
        lo, hi = m.jnt_range[jid]
        q = tiny_world.data.qpos[m.jnt_qposadr[jid]]
        assert lo - 0.02 <= q <= hi + 0.02, name


def test_unreachable_target_fails_without_moving(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    before = control.joint_positions()
    result = control.move_hand("right_hand", (3.0, 3.0, 1.0), hand_orientation((1.0, 0.0, 0.0)))
    assert not result.success
    assert "out of reach" in result.reason
    after = control.joint_positions()
    assert max(abs(before[j] - after[j]) for j in arm_joint_names("right_hand")) < 0.01


def test_arms_keep_clear_of_each_other(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    quat = hand_orientation((0.0, 1.0, 0.0))
    assert control.move_hand("right_hand", (0.0, -0.3, 1.05), quat).success
    # Ask the left hand for the very spot the right hand holds: the collision limit keeps them apart.
    control.move_hand("left_hand", (0.0, -0.3, 1.05), quat)
    m, d = tiny_world.model, tiny_world.data

    def arm_geoms(hand: str) -> list[int]:
        names = {f"{hand}_forearm_geom", f"{hand}_palm", f"{hand}_finger_a_pad", f"{hand}_finger_b_pad"}
        return [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n) for n in names]

    closest = min(
        mujoco.mj_geomDistance(m, d, a, b, 0.5, None)
        for a in arm_geoms("left_hand")
        for b in arm_geoms("right_hand")
    )
    assert closest > 0.005


def test_gripper_closes_by_force_and_reports_empty(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    opened = control.open_gripper("left_hand")
    assert opened.opening > 0.1
    closed = control.close_gripper("left_hand", force=20.0)
    assert closed.opening < 0.01
    assert closed.force == pytest.approx(20.0)
    assert not closed.holding


def test_bad_hand_and_force_are_rejected(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    with pytest.raises(UnknownSimEntity, match="left_hand"):
        control.close_gripper("left_paw")
    with pytest.raises(ControlError, match="out of range"):
        control.close_gripper(HANDS[0], force=500.0)


def test_head_looks_at_a_point(tiny_world: KitchenWorld) -> None:
    control = RobotControl(tiny_world)
    assert control.look_at((-0.1, -0.1, 0.8)).success
    cam = mujoco.mj_name2id(tiny_world.model, mujoco.mjtObj.mjOBJ_CAMERA, "head_camera")
    pos = tiny_world.data.cam_xpos[cam]
    view = -tiny_world.data.cam_xmat[cam].reshape(3, 3)[:, 2]
    to_cup = np.array([-0.1, -0.1, 0.8]) - pos
    assert float(view @ to_cup / np.linalg.norm(to_cup)) > 0.99
