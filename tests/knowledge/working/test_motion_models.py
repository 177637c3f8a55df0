"""Motion models: static covariance growth, attached-to (hand, object, agent) motion, robot hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from knowledge.geometry import Pose
from knowledge.working import InvalidAttachment, MotionModel, WorkingMemory, WorkingMemoryConfig
from knowledge.working.transforms import Transform, compose, inverse, relative


def _rot(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion (w, x, y, z): an independent reference."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _axis_angle(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    a = np.array(axis) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * a])


def _robot(memory: WorkingMemory) -> None:
    memory.add_agent(
        "robot",
        "robot",
        Pose.make((0.0, 0.0, 0.0)),
        hands=("left_hand", "right_hand"),
        hand_poses={"left_hand": Pose.make((0.5, 0.2, 1.0))},
    )


def test_static_covariance_grows_linearly_with_time(memory: WorkingMemory) -> None:
    cov0 = np.diag([0.01, 0.02, 0.03])
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)), cov0)
    memory.advance(10.0)
    rate = memory.config.static_process_noise
    np.testing.assert_allclose(memory.object("cup1").covariance, cov0 + 10.0 * rate * np.eye(3))
    memory.advance(25.0)
    np.testing.assert_allclose(memory.object("cup1").covariance, cov0 + 25.0 * rate * np.eye(3))
    assert memory.object("cup1").pose.position.tolist() == [1.0, 0.0, 0.8]
    assert memory.time == 25.0


def test_static_growth_is_capped(check_class) -> None:
    memory = WorkingMemory(
        check_class, WorkingMemoryConfig(static_process_noise=1.0, max_position_variance=2.0)
    )
    memory.add_object("cup1", "cup", Pose.make((0, 0, 0)), np.diag([0.5, 0.1, 0.1]))
    memory.advance(1000.0)
    np.testing.assert_allclose(np.diag(memory.object("cup1").covariance), [2.0, 1.6, 1.6])


def test_localize_predicts_before_fusing(check_class) -> None:
    soon, late = WorkingMemory(check_class), WorkingMemory(check_class)
    for mem in (soon, late):
        mem.add_object("cup1", "cup", Pose.make((0.0, 0.0, 0.0)))
    a = soon.localize("cup1", Pose.make((0.1, 0.0, 0.0)), 0.5, 1.0)
    b = late.localize("cup1", Pose.make((0.1, 0.0, 0.0)), 0.5, 1000.0)
    assert b.position[0] > a.position[0]  # an older belief trusts the new measurement more


def test_old_sighting_gives_a_vaguer_initial_belief(memory: WorkingMemory) -> None:
    fresh = memory.add_object("cup1", "cup", Pose.make((0, 0, 0)), time=100.0, last_seen=100.0)
    stale = memory.add_object("cup2", "cup", Pose.make((0, 0, 0)), time=100.0, last_seen=-3500.0)
    grown = stale.covariance_trace - fresh.covariance_trace
    assert math.isclose(grown, 3 * 3600.0 * memory.config.static_process_noise)
    assert stale.last_seen == -3500.0


def test_object_in_hand_moves_with_the_hand(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object("cup1", "cup", Pose.make((0.55, 0.2, 0.95)))
    memory.attach("cup1", "left_hand", 1.0)
    hand_q = _axis_angle((0.3, -0.2, 1.0), 0.9)
    hand_p = np.array([1.0, -0.5, 1.2])
    memory.set_hand_pose("robot", "left_hand", Pose.make(hand_p, hand_q), 2.0)
    cup = memory.object("cup1")
    offset = np.array([0.05, 0.0, -0.05])  # cup relative to the old hand pose (identity rotation)
    np.testing.assert_allclose(cup.position, hand_p + _rot(hand_q) @ offset, atol=1e-12)
    np.testing.assert_allclose(_rot(cup.pose.orientation), _rot(hand_q), atol=1e-12)
    assert cup.motion_model is MotionModel.ATTACHED and cup.attached_to == "left_hand"


def test_an_object_taken_earlier_is_attached_where_the_hand_took_it(memory: WorkingMemory) -> None:
    """A grasp is verified after the lift: the object is attached as it was when the fingers
    closed, and moves to where the hand has carried it since."""
    _robot(memory)
    memory.add_object("cup1", "cup", Pose.make((0.55, 0.2, 0.95)))
    closed_q = _axis_angle((0.0, 0.0, 1.0), 0.4)
    closed = Pose.make((0.5, 0.2, 1.0), closed_q)  # the hand when it closed: 5 cm from the cup
    now_p, now_q = np.array([0.3, 0.4, 1.3]), _axis_angle((0.0, 1.0, 0.0), 0.3)
    memory.set_hand_pose("robot", "left_hand", Pose.make(now_p, now_q), 1.0)
    memory.attach("cup1", "left_hand", 1.0, taken_at=closed)
    offset = _rot(closed_q).T @ (np.array([0.55, 0.2, 0.95]) - np.array([0.5, 0.2, 1.0]))
    cup = memory.object("cup1")
    np.testing.assert_allclose(cup.position, now_p + _rot(now_q) @ offset, atol=1e-12)
    # and it keeps following the hand from there
    memory.set_hand_pose("robot", "left_hand", Pose.make((0.0, 0.0, 1.0), closed_q), 2.0)
    np.testing.assert_allclose(
        memory.object("cup1").position, np.array([0.0, 0.0, 1.0]) + _rot(closed_q) @ offset, atol=1e-12
    )


def test_moving_the_robot_carries_hands_and_held_objects(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object("cup1", "cup", Pose.make((0.5, 0.2, 0.9)))
    memory.attach("cup1", "left_hand", 0.0)
    memory.set_agent_pose("robot", Pose.from_xyz_yaw(2.0, 1.0, 0.0, math.pi / 2), 1.0)
    robot = memory.agent("robot")
    np.testing.assert_allclose(
        robot.hand_poses["left_hand"].position, [2.0 - 0.2, 1.0 + 0.5, 1.0], atol=1e-12
    )
    np.testing.assert_allclose(robot.hand_poses["right_hand"].position, [2.0, 1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(memory.object("cup1").position, [2.0 - 0.2, 1.0 + 0.5, 0.9], atol=1e-12)


def test_attachment_chains_move_transitively(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object("tray1", "tray", Pose.make((0.5, 0.2, 1.0)))
    memory.add_object("cup1", "cup", Pose.make((0.6, 0.2, 1.05)))
    memory.attach("tray1", "right_hand", 0.0)
    memory.attach("cup1", "tray1", 0.0)
    memory.set_hand_pose("robot", "right_hand", Pose.make((0.0, 0.0, 0.0)), 1.0)
    np.testing.assert_allclose(
        memory.object("tray1").position, [0.5, 0.2, 1.0]
    )  # hand started at base (0,0,0)
    memory.set_hand_pose("robot", "right_hand", Pose.make((1.0, 0.0, 0.0)), 2.0)
    np.testing.assert_allclose(memory.object("tray1").position, [1.5, 0.2, 1.0])
    np.testing.assert_allclose(memory.object("cup1").position, [1.6, 0.2, 1.05])
    with pytest.raises(InvalidAttachment, match="attached"):
        memory.attach("tray1", "cup1", 3.0)


def test_attached_covariance_does_not_grow_and_detach_restarts_growth(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object("cup1", "cup", Pose.make((0.5, 0.2, 1.0)))
    memory.attach("cup1", "left_hand", 0.0)
    cov = memory.object("cup1").covariance.copy()
    memory.advance(100.0)
    np.testing.assert_array_equal(memory.object("cup1").covariance, cov)
    memory.detach("cup1", Pose.make((2.0, 0.0, 0.8)), 100.0)
    cup = memory.object("cup1")
    assert cup.motion_model is MotionModel.STATIC and cup.attached_to is None
    assert cup.position.tolist() == [2.0, 0.0, 0.8]
    memory.advance(110.0)
    grown = memory.object("cup1").covariance_trace - float(np.trace(cov))
    assert math.isclose(grown, 3 * 10.0 * memory.config.static_process_noise)
    memory.set_hand_pose("robot", "left_hand", Pose.make((5.0, 5.0, 5.0)), 111.0)
    assert memory.object("cup1").position.tolist() == [2.0, 0.0, 0.8]


def test_detaching_a_holder_carries_its_load_to_the_new_pose(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object("tray1", "tray", Pose.make((0.5, 0.2, 1.0)))
    memory.add_object("cup1", "cup", Pose.make((0.6, 0.2, 1.05)))
    memory.attach("tray1", "left_hand", 0.0)
    memory.attach("cup1", "tray1", 0.0)
    memory.detach("tray1", Pose.make((3.0, 0.0, 0.75)), 1.0)
    np.testing.assert_allclose(memory.object("cup1").position, [3.1, 0.0, 0.8], atol=1e-12)
    assert memory.object("cup1").attached_to == "tray1"


def test_localizing_an_attached_object_corrects_its_grip(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object("cup1", "cup", Pose.make((0.5, 0.2, 0.9)), np.eye(3) * 1.0)
    memory.attach("cup1", "left_hand", 0.0)
    seen = memory.localize("cup1", Pose.make((0.5, 0.3, 0.9)), 1.0, 1.0)
    assert seen.position[1] > 0.29  # a vague belief takes the measurement almost fully
    memory.set_hand_pose("robot", "left_hand", Pose.make((0.5, 1.2, 1.0)), 2.0)
    np.testing.assert_allclose(
        memory.object("cup1").position, seen.position + np.array([0.0, 1.0, 0.0]), atol=1e-12
    )


def test_robot_hand_model_follows_the_kinematics(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object(
        "marker",
        "hand_marker",
        Pose.make((0.52, 0.2, 1.0)),
        motion_model="robot_hand",
        attached_to="left_hand",
    )
    memory.set_hand_pose("robot", "left_hand", Pose.make((0.6, 0.2, 1.0)), 1.0)
    np.testing.assert_allclose(memory.object("marker").position, [0.62, 0.2, 1.0], atol=1e-12)
    with pytest.raises(InvalidAttachment, match="needs a hand"):
        memory.add_object(
            "m2", "hand_marker", Pose.make((0, 0, 0)), motion_model="robot_hand", attached_to="robot"
        )


def test_object_attached_to_an_agent_moves_with_its_base(memory: WorkingMemory) -> None:
    _robot(memory)
    memory.add_object(
        "tray1", "tray", Pose.make((0.2, 0.0, 0.5)), motion_model="attached", attached_to="robot"
    )
    memory.set_agent_pose("robot", Pose.make((1.0, 0.0, 0.0)), 1.0)
    np.testing.assert_allclose(memory.object("tray1").position, [1.2, 0.0, 0.5])


unit_quat = (
    st.tuples(*[st.floats(-1, 1)] * 4)
    .filter(lambda q: sum(v * v for v in q) > 0.1)
    .map(lambda q: tuple(v / math.sqrt(sum(u * u for u in q)) for v in q))
)
point = st.tuples(*[st.floats(-5, 5)] * 3)


@given(point, unit_quat, point, unit_quat)
def test_relative_undoes_compose(hp, hq, cp, cq) -> None:
    holder = Transform(hp, hq)
    child = Transform(cp, cq)
    back = compose(holder, relative(holder, child))
    np.testing.assert_allclose(back.position, cp, atol=1e-9)
    assert abs(abs(float(np.dot(back.orientation, cq))) - 1.0) < 1e-9
    ident = compose(holder, inverse(holder))
    np.testing.assert_allclose(ident.position, (0, 0, 0), atol=1e-9)
    # the float rotation agrees with the matrix reference
    np.testing.assert_allclose(
        compose(holder, Transform(cp, (1.0, 0.0, 0.0, 0.0))).position,
        np.array(hp) + _rot(np.array(hq)) @ np.array(cp),
        atol=1e-9,
    )


def test_let_go_releases_a_held_object_where_it_is_guessed(memory: WorkingMemory) -> None:
    _robot(memory)
    q = _axis_angle((0.0, 0.0, 1.0), 0.4)
    memory.add_object(
        "cup1",
        "cup",
        Pose.make((0.55, 0.2, 0.95), q),
        existence=0.8,
        priority=2.0,
        colour="green",
        time=0.5,
        last_seen=0.5,
    )
    memory.attach("cup1", "left_hand", 1.0)
    assert memory.attached_to("left_hand") == ("cup1",)
    cup = memory.let_go("cup1", (0.6, 0.1, 0.0), 0.09, 2.0)
    assert memory.attached_to("left_hand") == ()
    assert cup.attached_to is None and cup.motion_model is MotionModel.STATIC
    np.testing.assert_allclose(cup.pose.position, (0.6, 0.1, 0.0))
    np.testing.assert_allclose(cup.pose.orientation, q)
    np.testing.assert_allclose(cup.covariance, 0.09 * np.eye(3))
    assert (cup.class_name, cup.existence, cup.priority, cup.colour) == ("cup", 0.8, 2.0, "green")
    assert cup.last_seen == 0.5
