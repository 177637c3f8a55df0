"""Fault injection: each fault does what it says, at its time or trigger, logged as injector's or human's."""

from __future__ import annotations

import pytest

from sim.errors import FaultError
from sim.faults import FAULTS, FaultSpec, parse_fault
from sim.scripts import go_to


def _actors(sim, kind: str) -> list[str]:  # type: ignore[no-untyped-def]
    return [e.actor for e in sim.world.events if e.kind == kind]


def test_drop_held_object(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    assert sim.manipulation.pick("left_hand", sim.world.object_position("green_cup")).success
    sim.faults.schedule(f"drop_held@{sim.world.time + 0.5}")
    sim.world.step(2.0)
    truth = sim.truth().objects["green_cup"]
    assert truth.held_by is None
    assert _actors(sim, "drop_held") == ["injector"]


def test_human_moves_an_object_when_the_robot_arrives(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.faults.schedule("human_moves_object:object=blue_cup,to=dining_table@robot_near=counter")
    sim.world.step(0.5)
    assert sim.truth().objects["blue_cup"].on == "counter"  # not yet: the robot is at the sideboard
    assert go_to(sim, "counter").success
    sim.world.step(0.5)
    assert sim.truth().objects["blue_cup"].on == "dining_table"
    assert _actors(sim, "moved_object") == ["human"]


def test_object_removed_before_the_robot_reaches_it(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.faults.schedule(
        FaultSpec("remove_object", {"object": "salad_bowl"}, trigger="robot_near", trigger_arg="counter")
    )
    assert go_to(sim, "counter").success
    truth = sim.truth().objects["salad_bowl"]
    assert truth.region is None and truth.on != "counter"
    assert _actors(sim, "remove_object") == ["injector"]


def test_human_closes_the_fridge(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.world.set_door_angle("fridge_door", 1.7)
    sim.faults.schedule("human_closes_door:door=fridge_door@1.0")
    sim.world.step(0.5)
    assert sim.truth().doors["fridge_door"].open
    sim.world.step(2.0)
    assert not sim.truth().doors["fridge_door"].open
    assert _actors(sim, "closed_door") == ["human"]


def test_camera_blind_for_n_seconds(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    assert sim.perception.look()
    sim.faults.fire("camera_blind:seconds=2")
    sim.world.step(1.0)
    assert sim.perception.look() == []
    sim.world.step(1.2)
    assert sim.perception.look()
    assert _actors(sim, "camera_blind") == ["injector"]


def test_perception_miss_at_next_look(kitchen, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from sim.perception import PerceptionConfig

    sim = kitchen
    monkeypatch.setattr(sim.perception, "config", PerceptionConfig(false_negative=0.0))
    sim.control.look_at((-0.3, 2.05, 0.95))
    sim.faults.fire("perception_miss:object=green_cup")
    first = {d.name for d in sim.perception.look()}
    second = {d.name for d in sim.perception.look()}
    assert "green_cup" not in first and "red_cup" in first
    assert "green_cup" in second


def test_an_arm_joint_stops_responding(kitchen) -> None:  # type: ignore[no-untyped-def]
    from sim.control import hand_orientation

    sim = kitchen
    before = sim.control.joint_positions()["left_elbow"]
    sim.faults.fire("joint_stuck:joint=left_elbow")
    result = sim.control.move_hand("left_hand", (-0.3, 1.9, 1.05), hand_orientation((0.0, 1.0, 0.0)))
    assert not result.success
    assert sim.control.joint_positions()["left_elbow"] == pytest.approx(before, abs=0.05)
    assert _actors(sim, "joint_stuck") == ["injector"]
    assert not [e for e in sim.world.events if e.actor == "robot"]


def test_bad_fault_specs_name_what_is_valid() -> None:
    with pytest.raises(FaultError, match="did you mean 'drop_held'"):
        parse_fault("drop_hold@3")
    with pytest.raises(FaultError, match="unknown parameter 'colour'"):
        parse_fault("remove_object:colour=red")
    with pytest.raises(FaultError, match="unknown trigger"):
        parse_fault("drop_held@when=now")
    with pytest.raises(FaultError, match="key=value"):
        parse_fault("remove_object:green_cup")
    assert set(FAULTS) >= {
        "drop_held",
        "human_moves_object",
        "remove_object",
        "human_closes_door",
        "camera_blind",
        "perception_miss",
        "joint_stuck",
    }
    spec = parse_fault("camera_blind:seconds=3@12.5")
    assert spec.at == 12.5 and spec.params == {"seconds": "3"}
