"""Snapshots: read-only, unaffected by later changes, consistent under a concurrent writer."""

from __future__ import annotations

import dataclasses
import threading
import time

import numpy as np
import pytest

from knowledge.geometry import Pose
from knowledge.working import WorkingMemory, WorkingMemorySnapshot


def _filled(memory: WorkingMemory) -> WorkingMemory:
    memory.add_agent("robot", "robot", Pose.make((0, 0, 0)), hands=("left_hand",), joint_state={"j1": 0.1})
    memory.add_object("cup1", "cup", Pose.make((1.0, 0.0, 0.8)))
    memory.add_object("plate1", "plate", Pose.make((1.2, 0.0, 0.8)))
    memory.tell("open", ("fridge",), source="human", time=0.0)
    return memory


def test_snapshot_is_read_only(memory: WorkingMemory) -> None:
    snap = _filled(memory).snapshot()
    with pytest.raises(TypeError):
        snap.objects["cup2"] = snap.objects["cup1"]  # type: ignore[index]
    with pytest.raises(TypeError):
        del snap.agents["robot"]  # type: ignore[attr-defined]
    with pytest.raises(dataclasses.FrozenInstanceError):
        snap.time = 3.0  # type: ignore[misc]
    cup = snap.objects["cup1"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        cup.existence = 0.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        cup.covariance[0, 0] = 1.0
    with pytest.raises(ValueError):
        cup.pose.position[0] = 1.0
    with pytest.raises(TypeError):
        snap.agents["robot"].joint_state["j1"] = 2.0  # type: ignore[index]
    with pytest.raises(TypeError):
        snap.agents["robot"].hand_poses["left_hand"] = Pose.make((0, 0, 0))  # type: ignore[index]
    assert isinstance(snap.relations, tuple)


def test_snapshot_does_not_change_when_memory_does(memory: WorkingMemory) -> None:
    snap = _filled(memory).snapshot()
    cup_before = snap.objects["cup1"]
    memory.localize("cup1", Pose.make((1.5, 0.0, 0.8)), 1.0, 1.0)
    memory.add_object("bowl1", "bowl", Pose.make((0, 1, 0)), time=1.0)
    memory.remove_object("plate1")
    memory.tell("open", ("fridge",), False, source="robot", time=2.0)
    memory.tell("closed", ("drawer",), source="robot", time=2.0)
    memory.set_joint_state("robot", {"j1": 0.5}, 2.0)
    memory.advance(5.0)
    assert snap.time == 0.0
    assert set(snap.objects) == {"cup1", "plate1"}
    assert snap.objects["cup1"] is cup_before
    assert snap.objects["cup1"].position.tolist() == [1.0, 0.0, 0.8]
    assert snap.holds("open", ("fridge",)) is True
    assert snap.holds("closed", ("drawer",)) is None
    assert len(snap.relations) == 1
    assert snap.agents["robot"].joint_state["j1"] == 0.1
    now = memory.snapshot()
    assert set(now.objects) == {"cup1", "bowl1"}
    assert now.holds("open", ["fridge"]) is False
    assert now.time == 5.0
    assert now.revision > snap.revision


def test_unchanged_memory_gives_the_same_snapshot(memory: WorkingMemory) -> None:
    _filled(memory)
    a = memory.snapshot()
    assert memory.snapshot() is a
    memory.tell("open", ("fridge",), source="human", time=0.0)
    assert memory.snapshot() is not a


def test_snapshot_lookup_helpers(memory: WorkingMemory) -> None:
    snap = _filled(memory).snapshot()
    assert snap.object("cup1").class_name == "cup"
    assert snap.agent("robot").kind == "robot"
    assert snap.hand_pose("left_hand") is not None
    assert snap.hand_pose("right_hand") is None


def test_snapshots_are_consistent_under_a_concurrent_writer(memory: WorkingMemory) -> None:
    """A held tray and cup move in one update; no snapshot may show them out of step."""
    memory.add_agent("robot", "robot", Pose.make((0, 0, 0)), hands=("left_hand",))
    memory.add_object("tray1", "tray", Pose.make((0.1, 0.0, 0.0)))
    memory.add_object("cup1", "cup", Pose.make((0.2, 0.0, 0.05)))
    memory.attach("tray1", "left_hand", 0.0)
    memory.attach("cup1", "tray1", 0.0)
    stop = threading.Event()
    wrote = threading.Event()
    errors: list[BaseException] = []

    def writer() -> None:
        try:
            k = 0
            while not stop.is_set():
                k += 1
                memory.set_hand_pose("robot", "left_hand", Pose.make((0.001 * k, 0.0, 0.0)), float(k))
                memory.localize("tray1", Pose.make((0.1 + 0.001 * k, 0.0, 0.0)), 0.5, float(k))
                wrote.set()
        except BaseException as exc:  # pragma: no cover - reported below
            errors.append(exc)

    thread = threading.Thread(target=writer)
    thread.start()
    snaps: list[WorkingMemorySnapshot] = []
    try:
        # on a loaded machine the writer may start late: snapshots taken before its first
        # write all show one revision, and the test would judge nothing
        assert wrote.wait(10.0), "the writer thread never wrote"
        deadline = time.monotonic() + 5.0
        while len({s.revision for s in snaps}) < 30 and time.monotonic() < deadline:
            snaps.append(memory.snapshot())
            time.sleep(0.0005)  # let the writer run between snapshots
    finally:
        stop.set()
        thread.join()
    assert not errors
    assert len({s.revision for s in snaps}) > 1
    for snap in snaps:
        hand = snap.agents["robot"].hand_poses["left_hand"].position
        tray = snap.objects["tray1"].position
        cup = snap.objects["cup1"].position
        np.testing.assert_allclose(cup - tray, [0.1, 0.0, 0.05], atol=1e-9)
        assert tray[0] - hand[0] > 0.0
        assert snap.time >= 0.0
