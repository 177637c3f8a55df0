"""Simulated perception: view and occlusion by raycasts, the closed fridge, noise, rates, memory updates."""

from __future__ import annotations

import math

import numpy as np
import pytest

from knowledge.geometry import Pose
from sim.errors import SimError
from sim.perception import Perception, PerceptionConfig
from sim.scripts import go_to

FRIDGE_ITEMS = {"juice", "milk", "corn", "oil"}


def _seen(perception: Perception, looks: int = 3) -> set[str]:
    names: set[str] = set()
    for _ in range(looks):
        names |= {d.name for d in perception.look() if not d.spurious}
    return names


def test_nothing_behind_the_closed_fridge_door_then_seen_once_open(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(1))
    assert go_to(sim, "fridge").success
    sim.control.look_at((-2.0, 2.1, 1.05))
    assert perception.in_view(sim.world.object_position("juice"))  # in the frustum, yet hidden
    assert not _seen(perception, looks=10) & FRIDGE_ITEMS
    assert sim.human is not None
    sim.human.open_door("fridge_door")
    sim.world.step(1.5)
    assert _seen(perception) >= FRIDGE_ITEMS


def test_objects_out_of_view_or_occluded_are_not_reported(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(2))
    sim.control.look_at((0.0, 2.1, 0.9))  # the sideboard, in front of the robot
    seen = _seen(perception)
    assert {"red_cup", "green_cup", "plate_1", "plate_2"} <= seen
    assert "salad_bowl" not in seen  # on the counter, far off to the side
    sim.control.set_head(math.pi / 2 + 0.3, 0.3)  # look away
    assert not _seen(perception) & {"red_cup", "green_cup"}
    # a box held right in front of the camera hides what is behind it
    sim.control.look_at((-0.3, 2.05, 0.95))
    assert "green_cup" in _seen(perception)
    cam, rot = perception.camera_pose()
    blocker = cam + 0.3 * (-rot[:, 2])
    sim.world.set_object_pose("juice", blocker)
    shares = perception.visible_shares()
    assert shares["green_cup"] < 0.25


def test_poses_are_noisy_around_the_truth(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(
        sim.world, PerceptionConfig(false_negative=0.0, position_sigma=0.01), np.random.default_rng(3)
    )
    sim.control.look_at((-0.3, 2.05, 0.95))
    true = sim.world.object_position("green_cup")
    errors = [
        np.linalg.norm(d.pose.position - true)
        for _ in range(20)
        for d in perception.look()
        if d.name == "green_cup"
    ]
    assert len(errors) == 20
    assert 0.0 < float(np.median(errors)) < 0.05
    assert all(0.0 < d.confidence <= 1.0 for d in perception.history)


def test_false_negative_and_false_positive_rates(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    never = Perception(sim.world, PerceptionConfig(false_negative=1.0), np.random.default_rng(4))
    assert never.look() == []
    ghosts = Perception(
        sim.world, PerceptionConfig(false_negative=0.0, false_positive=1.0), np.random.default_rng(5)
    )
    spurious = [d for d in ghosts.look() if d.spurious]
    assert len(spurious) == 1
    assert spurious[0].name not in {"red_cup", "green_cup", "plate_1", "plate_2"}
    with pytest.raises(SimError, match="false_negative"):
        PerceptionConfig(false_negative=1.5)


def test_self_localization_is_noisy_and_centred(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    perception = Perception(
        sim.world, PerceptionConfig(base_sigma=(0.02, 0.02, 0.01)), np.random.default_rng(6)
    )
    true = sim.control.base_pose()
    samples = np.array([perception.base_pose() for _ in range(200)])
    assert np.all(np.abs(samples.mean(axis=0) - true) < 0.01)
    assert 0.01 < samples[:, 0].std() < 0.03
    state = perception.joint_state()
    assert state["left_hand_opening"] > 0.1 and "right_elbow" in state


class _Memory:
    """A minimal working memory with the contract's update methods, recording every call."""

    def __init__(self, objects: dict[str, Pose]) -> None:
        self.poses = dict(objects)
        self.calls: list[tuple[str, str]] = []

    def has_object(self, name: str) -> bool:
        return name in self.poses

    def localize(self, name: str, pose: Pose, confidence: float, time: float) -> None:
        self.calls.append(("localize", name))
        self.poses[name] = pose

    def add_object(self, name: str, class_name: str, pose: Pose, covariance: object, **_kw: object) -> None:
        self.calls.append(("add_object", name))
        self.poses[name] = pose

    def not_seen(self, name: str, time: float) -> None:
        self.calls.append(("not_seen", name))

    def objects(self) -> list[object]:
        class _O:
            def __init__(self, name: str, pose: Pose) -> None:
                self.name, self.pose, self.attached_to = name, pose, None

        return [_O(n, p) for n, p in self.poses.items()]


def test_perception_updates_memory_through_its_interface(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    believed_gone = Pose.make((-0.5, 2.05, 0.95))  # red_cup, which someone has taken away
    memory = _Memory({"green_cup": Pose.make((-0.28, 2.06, 0.95)), "red_cup": believed_gone})
    sim.world.set_object_pose("red_cup", (30.0, 30.0, 0.05))
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(7))
    sim.control.look_at((-0.3, 2.05, 0.95))
    remove = perception.attach(memory, time_offset=600.0)
    sim.world.step(0.55)
    remove()
    kinds = {(k, n) for k, n in memory.calls}
    assert ("localize", "green_cup") in kinds
    assert ("add_object", "plate_1") in kinds  # never believed before: a first sighting adds it
    assert ("not_seen", "red_cup") in kinds
    localizations = [c for c in memory.calls if c == ("localize", "green_cup")]
    assert 4 <= len(localizations) <= 7  # 10 Hz for 0.55 s


def test_real_working_memory_takes_the_updates(kitchen) -> None:  # type: ignore[no-untyped-def]
    working = pytest.importorskip("knowledge.working")
    sim = kitchen
    memory = working.WorkingMemory(lambda c: c)
    memory.add_object("green_cup", "cup", Pose.make((-0.25, 2.0, 0.95)), time=0.0)
    perception = Perception(sim.world, PerceptionConfig(false_negative=0.0), np.random.default_rng(8))
    sim.control.look_at((-0.3, 2.05, 0.95))
    for _ in range(5):
        perception.update_memory(memory, time_offset=10.0)
        sim.world.step(0.1)
    believed = memory.object("green_cup").pose.position
    assert np.linalg.norm(believed - sim.world.object_position("green_cup")) < 0.03
    assert memory.object("plate_1").class_name == "plate"


def test_not_even_a_false_positive_comes_from_behind_the_closed_door(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    ghosts = Perception(sim.world, PerceptionConfig(false_positive=1.0), np.random.default_rng(9))
    names = {d.name for _ in range(40) for d in ghosts.look() if d.spurious}
    assert names  # ghosts do appear ...
    assert not names & FRIDGE_ITEMS  # ... but never of what the closed fridge holds
