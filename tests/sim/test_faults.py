"""Fault injection: each fault does what it says, at its time or trigger, logged as injector's or human's."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from sim.errors import FaultError
from sim.faults import FAULTS, TRIGGERS, FaultSpec, format_fault, parse_fault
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
    from sim.observations import PerceptionConfig

    sim = kitchen
    monkeypatch.setattr(sim.perception, "config", PerceptionConfig(false_negative=0.0))
    sim.control.look_at((-0.3, 2.05, 0.95))
    sim.faults.fire("perception_miss:object=green_cup")
    first = {d.truth_name for d in sim.perception.look()}
    second = {d.truth_name for d in sim.perception.look()}
    assert "green_cup" not in first and "red_cup" in first
    assert "green_cup" in second


def test_an_arm_joint_stops_responding(kitchen) -> None:  # type: ignore[no-untyped-def]
    from sim.arm_ik import hand_orientation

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


# -- scheduled by time or trigger, through the text form ``taskexec run --inject`` takes ----------
# (``RobotSession.inject`` parses the text with ``parse_fault``, adds the request's start time
# to ``@TIME`` and hands the spec to ``FaultInjector.schedule``; here the world starts at 0.)


def _events(sim, kind: str) -> list:  # type: ignore[no-untyped-def]
    return [e for e in sim.world.events if e.kind == kind]


def test_camera_blind_scheduled_by_time(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    sim.control.look_at((0.0, 2.1, 0.9))
    t0 = sim.world.time
    sim.faults.schedule(f"camera_blind:seconds=1.5@{t0 + 1.0}")
    sim.world.step(0.8)
    assert sim.perception.look()  # not before its time
    assert not _events(sim, "camera_blind") and sim.faults.pending
    sim.world.step(0.4)
    [event] = _events(sim, "camera_blind")
    assert event.actor == "injector" and t0 + 1.0 <= event.time <= t0 + 1.1
    assert sim.perception.look() == []
    sim.world.step(event.time + 1.3 - sim.world.time)
    assert sim.perception.look() == []  # still within its 1.5 s
    sim.world.step(event.time + 1.6 - sim.world.time)
    assert sim.perception.look()
    assert not sim.faults.pending and [s.name for _, s in sim.faults.fired] == ["camera_blind"]


def _assert_injectors_miss(sim, name: str) -> None:  # type: ignore[no-untyped-def]
    """The miss is logged once, as the injector's act, and nothing is logged as the robot's."""
    assert [(e.actor, e.details) for e in _events(sim, "perception_miss")] == [("injector", {"object": name})]
    assert all(e.actor != "robot" for e in sim.world.events)


def test_perception_miss_scheduled_by_time_is_the_injectors_doing(kitchen, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from sim.observations import PerceptionConfig

    sim = kitchen
    monkeypatch.setattr(sim.perception, "config", PerceptionConfig(false_negative=0.0))
    sim.control.look_at((-0.3, 2.05, 0.95))
    t0 = sim.world.time
    sim.faults.schedule(f"perception_miss:object=green_cup@{t0 + 0.5}")
    sim.world.step(0.3)
    assert "green_cup" in {d.truth_name for d in sim.perception.look()}  # before its time: seen
    assert not _events(sim, "perception_miss")
    sim.world.step(0.3)
    first = {d.truth_name for d in sim.perception.look()}
    second = {d.truth_name for d in sim.perception.look()}
    assert "green_cup" not in first and "red_cup" in first  # only the named object, only once
    assert "green_cup" in second
    assert _events(sim, "perception_miss")[0].time >= t0 + 0.5
    _assert_injectors_miss(sim, "green_cup")


def test_perception_miss_on_a_trigger_is_the_injectors_doing(kitchen, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    from sim.observations import PerceptionConfig

    sim = kitchen
    monkeypatch.setattr(sim.perception, "config", PerceptionConfig(false_negative=0.0))
    sim.faults.schedule("perception_miss:object=salad_bowl@robot_near=counter")
    sim.world.step(0.3)
    assert sim.faults.pending and not _events(sim, "perception_miss")  # the robot is at the sideboard
    assert go_to(sim, "counter").success
    region = sim.world.region("counter")
    sim.control.look_at((*region.center[:2], region.center[2] - region.half_extents[2]))
    first = {d.truth_name for d in sim.perception.look()}
    second = {d.truth_name for d in sim.perception.look()}
    assert "salad_bowl" not in first and "blue_cup" in first
    assert "salad_bowl" in second
    _assert_injectors_miss(sim, "salad_bowl")


def test_an_arm_joint_stops_responding_at_its_time_mid_motion(kitchen) -> None:  # type: ignore[no-untyped-def]
    from sim.arm_ik import hand_orientation

    sim = kitchen
    elbow: list[tuple[float, float]] = []
    sim.world.add_ticker(
        lambda w: elbow.append((w.time, sim.control.joint_positions()["left_elbow"])), 0.02, "probe"
    )
    t0 = sim.world.time
    start = sim.control.joint_positions()["left_elbow"]
    sim.faults.schedule(f"joint_stuck:joint=left_elbow@{t0 + 0.6}")
    result = sim.control.move_hand("left_hand", (-0.3, 1.9, 1.05), hand_orientation((0.0, 1.0, 0.0)))
    assert not result.success
    [event] = _events(sim, "joint_stuck")
    assert event.actor == "injector" and t0 + 0.6 <= event.time <= t0 + 0.7
    at_fault = min(elbow, key=lambda s: abs(s[0] - event.time))[1]
    assert abs(at_fault - start) > 0.03  # the elbow answered until the fault
    assert all(abs(q - at_fault) < 0.02 for t, q in elbow if t > event.time + 0.1)  # and not after
    assert all(e.actor != "robot" for e in sim.world.events)


def test_a_trigger_argument_the_world_does_not_know_fails_when_scheduled(kitchen) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(FaultError, match="unknown location 'nowhere'"):
        kitchen.faults.schedule("joint_stuck@robot_near=nowhere")
    with pytest.raises(FaultError, match="neither a time nor a trigger"):
        kitchen.faults.schedule(FaultSpec("joint_stuck"))
    assert not kitchen.faults.pending


# -- the text form: a property test of parse_fault / format_fault ---------------------------

_WORD = st.text(alphabet="abcdefghijklmnopqrstuvwxyz_0123456789.-", min_size=1, max_size=12)


@st.composite
def fault_specs(draw: st.DrawFn) -> FaultSpec:
    name = draw(st.sampled_from(sorted(FAULTS)))
    keys = draw(st.lists(st.sampled_from(FAULTS[name][1]), unique=True)) if FAULTS[name][1] else []
    params = {k: draw(_WORD | st.just("")) for k in keys}
    if draw(st.booleans()):
        at = draw(st.floats(min_value=0.0, max_value=1e6, allow_nan=False, allow_infinity=False))
        return FaultSpec(name, params, at=at)
    trigger = draw(st.sampled_from(sorted(TRIGGERS)))
    return FaultSpec(name, params, trigger=trigger, trigger_arg=draw(_WORD | st.just("")))


@given(fault_specs())
def test_fault_specs_round_trip_through_their_text_form(spec: FaultSpec) -> None:
    text = format_fault(spec)
    assert parse_fault(text) == spec
    assert parse_fault(f"  {text.replace(',', ' , ')} ") == spec  # spaces around the parts are ignored


@given(
    st.one_of(
        st.builds(lambda n: f"{n}@1", _WORD.filter(lambda n: n not in FAULTS)),  # unknown fault
        st.builds(lambda k: f"camera_blind:{k}=2", _WORD.filter(lambda k: k != "seconds")),  # unknown key
        st.builds(lambda k: f"remove_object:{k}", _WORD),  # not key=value
        st.builds(lambda w: f"drop_held@{w}x", _WORD.filter(lambda w: w.rstrip("x") not in TRIGGERS)),
        st.builds(lambda t: f"drop_held@{t}", st.sampled_from(["-1", "-0.5", "inf", "nan", "-inf"])),
    )
)
def test_bad_fault_texts_raise_a_fault_error_naming_the_input(text: str) -> None:
    with pytest.raises(FaultError) as caught:
        parse_fault(text)
    assert repr(text) in str(caught.value)


def test_a_time_of_zero_is_the_default_and_times_keep_their_value() -> None:
    assert parse_fault("drop_held").at == 0.0 == parse_fault("drop_held@").at
    assert parse_fault(format_fault(FaultSpec("drop_held", at=math.pi))).at == math.pi
    with pytest.raises(FaultError, match="no text form"):
        format_fault(FaultSpec("remove_object", {"object": "a,b"}, at=1.0))
