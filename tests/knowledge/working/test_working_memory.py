"""The working memory's core API: objects, agents, relations, time, subscribers."""

from __future__ import annotations

import json
import logging

import numpy as np
import pytest

import knowledge.working as working
from knowledge.errors import UnknownEntity
from knowledge.geometry import Pose
from knowledge.working import MemoryChange, MotionModel, ObjectInstance, Relation, WorkingMemory


def test_public_api_resolves() -> None:
    assert all(hasattr(working, name) for name in working.__all__)
    for name in ("WorkingMemory", "WorkingMemoryConfig", "ObjectInstance", "AgentInstance", "Relation"):
        assert name in working.__all__
    for name in ("MotionModel", "MemoryChange", "WorkingMemorySnapshot"):
        assert name in working.__all__
    assert [m.value for m in MotionModel] == ["static", "attached", "robot_hand"]


def test_add_object_defaults(memory: WorkingMemory) -> None:
    obj = memory.add_object("cup1", "cup", Pose.make((1.0, 2.0, 0.8)))
    assert isinstance(obj, ObjectInstance)
    assert obj.class_name == "cup"
    assert obj.existence == 1.0
    assert obj.motion_model is MotionModel.STATIC
    assert obj.attached_to is None and obj.hypothesis_source is None and obj.last_seen is None
    assert obj.priority == 1.0
    np.testing.assert_allclose(obj.covariance, np.eye(3) * memory.config.initial_variance)
    assert memory.object("cup1") is obj
    assert memory.objects() == (obj,)


def test_class_checker_result_is_the_stored_class(check_class) -> None:
    memory = WorkingMemory(lambda name: check_class(name.lower()))
    assert memory.add_object("cup1", "CUP", Pose.make((0, 0, 0))).class_name == "cup"


def test_add_hypothesis_with_all_fields(memory: WorkingMemory) -> None:
    cov = np.diag([0.3, 0.3, 0.01])
    obj = memory.add_object(
        "cup_hyp",
        "cup",
        Pose.make((3.0, 1.0, 0.9)),
        cov,
        existence=0.3,
        priority=2.5,
        time=5.0,
        hypothesis_source="common_places",
    )
    np.testing.assert_array_equal(obj.covariance, cov)
    assert obj.is_hypothesis and obj.hypothesis_source == "common_places"
    assert obj.priority == 2.5 and obj.existence == 0.3
    assert memory.time == 5.0
    cov[0, 0] = 9.0  # the caller's array is copied
    assert obj.covariance[0, 0] == 0.3


def test_time_defaults_to_the_memory_clock(memory: WorkingMemory) -> None:
    memory.advance(42.0)
    assert memory.add_object("cup1", "cup", Pose.make((0, 0, 0))).stamp == 42.0
    assert memory.tell("open", ("fridge",), source="human").time == 42.0


def test_remove_object(memory: WorkingMemory) -> None:
    memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))
    memory.add_object("cup2", "cup", Pose.make((1, 0, 0)))
    memory.remove_object("cup1")
    assert [o.name for o in memory.objects()] == ["cup2"]
    with pytest.raises(UnknownEntity, match="cup1"):
        memory.object("cup1")
    memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))  # the name is free again


def test_agents_hands_and_joint_state(memory: WorkingMemory) -> None:
    robot = memory.add_agent(
        "robot",
        "robot",
        Pose.from_xyz_yaw(1.0, 0.0, 0.0, 0.5),
        hands=("left_hand", "right_hand"),
        joint_state={"a": 1.0},
    )
    assert robot.hands == ("left_hand", "right_hand")
    assert robot.hand_poses["left_hand"] == robot.pose
    memory.add_agent("human", "human", Pose.make((3, 0, 0)), hands=("human_hand",))
    assert memory.hand_owner("human_hand") == "human"
    memory.set_joint_state("robot", {"b": 2.0}, 1.0)
    assert dict(memory.agent("robot").joint_state) == {"a": 1.0, "b": 2.0}
    memory.set_joint_state("robot", {"a": -1.0}, 1.0)
    assert memory.agent("robot").joint_state["a"] == -1.0
    memory.set_hand_pose("robot", "left_hand", Pose.make((1.5, 0.2, 1.0)), 2.0)
    assert memory.agent("robot").hand_poses["left_hand"].position.tolist() == [1.5, 0.2, 1.0]
    assert [a.name for a in memory.agents()] == ["robot", "human"]
    with pytest.raises(UnknownEntity, match="did you mean 'human'"):
        memory.agent("humann")


def test_relations_tell_retract_and_order(memory: WorkingMemory) -> None:
    a = memory.tell("open", ("fridge",), source="human", time=1.0)
    assert a == Relation("open", ("fridge",), True, "human", 1.0)
    memory.tell("in", ("corn", "fridge"), source="human", time=2.0)
    memory.tell("open", ["fridge"], False, source="effect:close_door", time=3.0)
    rels = memory.relations()
    assert [(r.predicate, r.args, r.value) for r in rels] == [
        ("open", ("fridge",), False),
        ("in", ("corn", "fridge"), True),
    ]
    assert rels[0].source == "effect:close_door" and rels[0].time == 3.0
    assert memory.holds("open", ("fridge",)) is False
    assert memory.holds("in", ("corn", "fridge")) is True
    assert memory.holds("in", ("fridge", "corn")) is None
    memory.retract("open", ("fridge",))
    assert memory.holds("open", ("fridge",)) is None
    assert len(memory.relations()) == 1


def test_subscribers_hear_every_change(memory: WorkingMemory) -> None:
    seen: list[MemoryChange] = []
    unsubscribe = memory.subscribe(seen.append)
    memory.add_agent("robot", "robot", Pose.make((0, 0, 0)), hands=("left_hand",))
    memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))
    memory.localize("cup1", Pose.make((0.01, 0, 0)), 0.9, 1.0)
    memory.attach("cup1", "left_hand", 1.0)
    memory.set_hand_pose("robot", "left_hand", Pose.make((1, 0, 0)), 2.0)
    memory.detach("cup1", None, 2.0)
    memory.tell("open", ("fridge",), source="human", time=2.0)
    memory.retract("open", ("fridge",))
    memory.advance(3.0)
    memory.remove_object("cup1")
    assert [(c.kind, c.name) for c in seen] == [
        ("agent_updated", "robot"),
        ("object_added", "cup1"),
        ("object_updated", "cup1"),
        ("object_updated", "cup1"),
        ("agent_updated", "robot"),
        ("object_updated", "cup1"),
        ("object_updated", "cup1"),
        ("relation_told", "open"),
        ("relation_retracted", "open"),
        ("object_updated", "cup1"),
        ("object_removed", "cup1"),
    ]
    assert seen[7].args == ("fridge",) and seen[7].time == 2.0
    assert all(c.kind in working.instances.CHANGE_KINDS for c in seen)
    assert memory.revision == len(seen)
    unsubscribe()
    memory.add_object("cup2", "cup", Pose.make((0, 0, 0)))
    assert len(seen) == 11


def test_failing_subscriber_is_logged_and_does_not_corrupt_memory(
    memory: WorkingMemory, caplog: pytest.LogCaptureFixture
) -> None:
    def broken(change: MemoryChange) -> None:
        raise RuntimeError("observer bug")

    after: list[str] = []
    memory.subscribe(broken)
    memory.subscribe(lambda c: after.append(c.name))
    with caplog.at_level(logging.ERROR, logger="knowledge.working.memory"):
        memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))
    assert memory.has_object("cup1")
    assert after == ["cup1"]
    assert "subscriber" in caplog.text and "observer bug" in caplog.text
    ((change, exc),) = memory.subscriber_errors
    assert change.kind == "object_added" and isinstance(exc, RuntimeError)
    obj = memory.localize("cup1", Pose.make((0.01, 0, 0)), 0.9, 1.0)
    assert memory.object("cup1") is obj


def test_subscriber_may_write_to_memory(memory: WorkingMemory) -> None:
    def mirror(change: MemoryChange) -> None:
        if change.kind == "object_added" and not change.name.endswith("_seen"):
            memory.tell("known", (change.name,), source="mirror", time=change.time)

    memory.subscribe(mirror)
    memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))
    assert memory.holds("known", ("cup1",)) is True


def test_records_serialise_to_json(memory: WorkingMemory) -> None:
    memory.add_agent("robot", "robot", Pose.make((0, 0, 0)), hands=("left_hand",), joint_state={"j": 0.2})
    memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))
    memory.tell("open", ("fridge",), source="human", time=0.0)
    text = json.dumps(
        {
            "objects": [o.to_dict() for o in memory.objects()],
            "agents": [a.to_dict() for a in memory.agents()],
            "relations": [r.to_dict() for r in memory.relations()],
        }
    )
    data = json.loads(text)
    assert data["objects"][0]["class"] == "cup"
    assert data["objects"][0]["motion_model"] == "static"
    assert data["agents"][0]["hand_poses"]["left_hand"]["position"] == [0.0, 0.0, 0.0]
    assert data["relations"][0]["args"] == ["fridge"]


def test_object_equality_compares_values(memory: WorkingMemory) -> None:
    a = memory.add_object("cup1", "cup", Pose.make((0, 0, 0)))
    b = ObjectInstance(**{f: getattr(a, f) for f in a.__dataclass_fields__})
    assert a == b
    c = memory.set_priority("cup1", 3.0)
    assert a != c and c.priority == 3.0


def test_object_record_derives_its_fast_covariance(memory: WorkingMemory) -> None:
    a = memory.add_object("cup1", "cup", Pose.make((0, 0, 0)), np.diag([1.0, 2.0, 3.0]))
    b = ObjectInstance(
        name=a.name,
        class_name=a.class_name,
        pose=a.pose,
        covariance=a.covariance,
        existence=a.existence,
        motion_model=a.motion_model,
        attached_to=None,
        priority=a.priority,
        last_seen=None,
        hypothesis_source=None,
    )
    assert b.cov6 == (1.0, 0.0, 0.0, 2.0, 0.0, 3.0)
    assert b.covariance_trace == 6.0


def test_readers_never_see_a_dictionary_in_mid_change(memory: WorkingMemory) -> None:
    import threading

    stop = threading.Event()
    failures: list[BaseException] = []

    def writer() -> None:
        k = 0
        while not stop.is_set():
            k += 1
            memory.add_object(f"cup{k}", "cup", Pose.make((0, 0, 0)))
            if k > 20:
                memory.remove_object(f"cup{k - 20}")

    thread = threading.Thread(target=writer)
    thread.start()
    try:
        for _ in range(2000):
            try:
                objects = memory.objects()
                snap = memory.snapshot()
                assert len(snap.objects) <= 21 and len(objects) <= 21
            except BaseException as exc:
                failures.append(exc)
                break
    finally:
        stop.set()
        thread.join()
    assert not failures
