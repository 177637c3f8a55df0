"""Robot control: base to a pose, hands to Cartesian targets (mink IK) within limits, grippers by force."""

from __future__ import annotations

import itertools
import math

import mujoco
import numpy as np
import pytest

from sim.arm_ik import hand_orientation
from sim.control import RobotControl
from sim.errors import ControlError, UnknownSimEntity
from sim.robot import HANDS, arm_joint_names
from sim.session import Simulation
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


def _bulge(
    control: RobotControl, names: tuple[str, ...], path: list, p0: np.ndarray, p1: np.ndarray
) -> float:
    """How far the joint-space blend between consecutive waypoints leaves the line p0 -> p1."""
    worst, run = 0.0, p1 - p0
    for qa, qb in itertools.pairwise(path):
        for a in np.linspace(0.0, 1.0, 9):
            control.ik.set_joints(
                dict(zip(names, (1 - a) * np.asarray(qa) + a * np.asarray(qb), strict=True))
            )
            p, _ = control.ik.site_pose("left_hand")
            t = min(max(float((p - p0) @ run) / float(run @ run), 0.0), 1.0)
            worst = max(worst, float(np.linalg.norm(p - (p0 + t * run))))
    return worst


def test_a_straight_hand_motion_gets_waypoints_where_the_joint_blend_bulges(tiny_world: KitchenWorld) -> None:
    """Two IK solutions 30 cm apart, blended in joint space, swing the hand 3 cm off the line
    (the servo deep in the fridge swung it 3.6 cm sideways into the oil bottle): the path is
    split until every blend stays near the line, and the waypoints keep their order."""
    from sim import control as control_module

    control = RobotControl(tiny_world)
    names = arm_joint_names("left_hand")
    quat = np.asarray(hand_orientation((0.0, 1.0, 0.0)))
    control.ik.set_joints(control._commanded_joints())
    control.ik.solve("left_hand", np.array([-0.2, -0.3, 1.0]), quat, iterations=300)
    p0, q0 = control.ik.site_pose("left_hand")
    qa = [control.ik.joint(j) for j in names]
    control.ik.solve("left_hand", np.array([-0.2, 0.0, 1.0]), quat, iterations=300)
    p1, _ = control.ik.site_pose("left_hand")
    qb = [control.ik.joint(j) for j in names]
    assert _bulge(control, names, [qa, qb], p0, p1) > 0.02  # the set-up bulges
    path, fractions = control._straighten(
        "left_hand", names, p0, q0, p1, quat, [qa, qb], [0.0, 1.0], continuous=False
    )
    assert len(path) > 2 and fractions[0] == 0.0 and fractions[-1] == 1.0
    assert all(a < b for a, b in itertools.pairwise(fractions))
    assert _bulge(control, names, path, p0, p1) <= control_module.LINE_TOLERANCE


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


@pytest.mark.parametrize("width", [0.05, 0.08, 0.11])
def test_a_pre_shaped_hand_opens_to_its_width_and_stays_there(tiny_world: KitchenWorld, width: float) -> None:
    control = RobotControl(tiny_world)
    control.close_gripper("left_hand", force=10.0)
    opened = control.open_gripper("left_hand", width)
    assert opened.opening == pytest.approx(width, abs=0.003)
    tiny_world.step(2.0)  # held by the servo, not drifting open or ringing
    assert control.gripper("left_hand").opening == pytest.approx(width, abs=0.003)
    closed = control.close_gripper("left_hand", force=20.0)  # closing ends the pre-shape
    assert closed.opening < 0.01
    assert control.open_gripper("left_hand").opening > 0.1
    with pytest.raises(ControlError, match="width"):
        control.open_gripper("left_hand", 0.5)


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


# Deep in the open fridge, the left hand 12 cm in front of the corn (the servo of a
# GraspObject run, seed 5): the forearm's clearance from the shelf's front edge holds the IK
# waypoint 80 % of the way 2 cm off the line, though the grasp point itself is reachable.
FRIDGE_BASE = (-1.6721, 1.4503, 1.5778)
FRIDGE_ARM = {
    "left_shoulder_pan": 0.3757,
    "left_shoulder_lift": 1.7416,
    "left_upper_arm_roll": 0.3285,
    "left_elbow": -2.2685,
    "left_forearm_roll": -0.0547,
    "left_wrist_pitch": 0.7891,
    "left_wrist_roll": 0.1054,
}
SERVO_TARGET = (-1.9327, 2.0535, 1.0223)
SERVO_QUAT = (0.6960, -0.0889, 0.0875, 0.7071)


def _left_hand_in_the_fridge(
    base: tuple[float, float, float] = FRIDGE_BASE, arm: dict[str, float] = FRIDGE_ARM
) -> tuple[Simulation, np.ndarray]:
    """Set-up: the robot where a servo started (that one unless given); returns the
    simulation and the hand's position."""
    sim = Simulation.from_scenario("dinner_fridge_open")
    assert sim.control.move_base(*base).success
    assert sim.control.move_arm_joints("left_hand", arm).success
    start, _ = sim.control.hand_pose("left_hand")
    return sim, start


def test_a_hand_closing_in_does_not_swerve_past_a_waypoint_it_cannot_reach() -> None:
    """A motion with a ``line_tolerance`` fails before it moves when a point on its line is
    out of the arm's reach by more: followed anyway, the hand swung 4.5 cm sideways there
    and its finger toppled the oil bottle beside the corn."""
    sim, start = _left_hand_in_the_fridge()
    control = sim.control
    target = np.array(SERVO_TARGET)
    quat = np.array(SERVO_QUAT)
    result = control.move_hand("left_hand", target, quat, speed=0.05, continuous=True, line_tolerance=0.015)
    assert not result.success and "leaves the arm's reach" in result.reason, result.reason
    assert result.duration == 0.0
    assert np.linalg.norm(control.hand_pose("left_hand")[0] - start) < 0.005  # it did not move


# Reaching for the juice at the end of the arm's reach into the shelf (the servo of a
# GraspObject run, bench seed 1016): the last 2.4 cm to the grasp point need the shoulder
# turned 0.7 rad further than the waypoint before.
JUICE_BASE = (-1.9403, 1.4511, 1.5838)
JUICE_ARM = {
    "left_shoulder_pan": 0.4546,
    "left_shoulder_lift": 1.6612,
    "left_upper_arm_roll": 0.4319,
    "left_elbow": -2.3445,
    "left_forearm_roll": -0.0147,
    "left_wrist_pitch": 0.9418,
    "left_wrist_roll": 0.0499,
}
JUICE_TARGET = (-2.198, 2.0521, 1.0655)
JUICE_QUAT = (0.6998, -0.0884, 0.0879, 0.7034)


def test_a_hand_closing_in_does_not_swing_its_arm_over_to_a_new_configuration() -> None:
    """With a ``line_tolerance``, a continuous motion whose last waypoint needs the joints to
    jump fails before it moves: followed anyway, the hand swerves 3 cm off the line on the
    way (on the shelf, the finger beside the juice toppled the milk). 1 cm less deep, the arm
    gets there without the jump."""
    target, quat = np.array(JUICE_TARGET), np.array(JUICE_QUAT)
    sim, start = _left_hand_in_the_fridge(JUICE_BASE, JUICE_ARM)
    control = sim.control
    result = control.move_hand("left_hand", target, quat, speed=0.08, continuous=True, line_tolerance=0.015)
    assert not result.success and "would swing" in result.reason, result.reason
    assert result.duration == 0.0
    assert np.linalg.norm(control.hand_pose("left_hand")[0] - start) < 0.005  # it did not move
    approach = (target - start) / np.linalg.norm(target - start)
    shorter = control.move_hand(
        "left_hand", target - 0.01 * approach, quat, speed=0.08, continuous=True, line_tolerance=0.015
    )
    assert shorter.success, shorter.reason

    # the same motion without the bound: the hand leaves its line
    sim, start = _left_hand_in_the_fridge(JUICE_BASE, JUICE_ARM)
    run = target - start
    off: list[float] = []

    def watch(world: object) -> None:
        p = sim.control.hand_pose("left_hand")[0] - start
        along = min(max(float(p @ run) / float(run @ run), 0.0), 1.0)
        off.append(float(np.linalg.norm(p - along * run)))

    stop = sim.world.add_ticker(watch, 0.02, "line watch")
    unbounded = sim.control.move_hand("left_hand", target, quat, speed=0.08, continuous=True)
    stop()
    assert unbounded.success, unbounded.reason
    assert max(off) > 0.02, max(off)


def test_an_ik_held_off_its_target_stops_at_its_fixed_point(monkeypatch: pytest.MonkeyPatch) -> None:
    """The waypoint deep in the fridge that the forearm's clearance from the shelf holds 2 cm
    off: the solve ends once its steps stop moving the joints, well inside its budget, where
    the whole budget would have left it (to 1e-5 m)."""
    import mink

    from sim import arm_ik
    from sim import control as control_module

    sim, start = _left_hand_in_the_fridge()
    control = sim.control
    before = start + 0.6 * (np.array(SERVO_TARGET) - start)
    waypoint = start + 0.8 * (np.array(SERVO_TARGET) - start)
    quat = np.array(SERVO_QUAT)
    calls = []
    solve_ik = mink.solve_ik

    def counting(*args, **kwargs):  # type: ignore[no-untyped-def]
        calls.append(1)
        return solve_ik(*args, **kwargs)

    monkeypatch.setattr(mink, "solve_ik", counting)
    names = arm_joint_names("left_hand")

    def solve() -> tuple[float, list[float]]:  # from the waypoint before, as move_hand solves it
        control.ik.set_joints(control._commanded_joints())
        control.ik.solve("left_hand", before, quat, iterations=40)
        calls.clear()
        err = control.ik.solve("left_hand", waypoint, quat, iterations=400)
        return err, [control.ik.joint(j) for j in names]

    err, stopped = solve()
    assert err > control_module.LINE_TOLERANCE and len(calls) < 300, (err, len(calls))
    monkeypatch.setattr(arm_ik, "IK_FIXED_POINT", 0.0)  # no early stop: the full budget
    full_err, full = solve()
    assert abs(full_err - err) < 1e-5
    assert np.max(np.abs(np.subtract(full, stopped))) < 1e-4
