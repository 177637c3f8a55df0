"""The simulated human: a physical handover into human_hand, and pluggable question responders."""

from __future__ import annotations

import numpy as np

from sim.human import RESPONDERS, KnowsResponder, PromptResponder, ScriptedResponder


def test_handover_puts_the_cup_in_the_human_hand(kitchen) -> None:  # type: ignore[no-untyped-def]
    sim = kitchen
    human = sim.human
    assert human is not None
    assert sim.manipulation.pick("left_hand", sim.world.object_position("green_cup")).success
    assert sim.control.move_base(0.5, -0.15, -1.5708).success
    point = human.reach_out()
    half = sim.world.object_info("green_cup").geometry.rest_half_height()
    assert sim.manipulation.place("left_hand", point + np.array([0.0, 0.0, half])).success
    assert human.take() == "green_cup"
    sim.world.step(3.0)
    truth = sim.truth().objects["green_cup"]
    assert truth.held_by == "human_hand"
    assert truth.upright
    assert [e.kind for e in sim.world.events if e.actor == "human"] == ["took"]


def test_responders_are_pluggable(kitchen) -> None:  # type: ignore[no-untyped-def]
    human = kitchen.human
    assert human is not None
    assert human.ask("Where is the corn?") == "fridge_shelf"  # the scenario's `knows`
    human.responder = ScriptedResponder({"juice": "yes, please"}, default="no")
    assert human.ask("Would you like some juice?") == "yes, please"
    assert human.ask("Anything else?") == "no"
    human.responder = PromptResponder(ask=lambda prompt: "  counter \n")
    assert human.ask("Where is the sponge?") == "counter"
    assert human.questions[-1] == ("Where is the sponge?", "counter")
    assert set(RESPONDERS) >= {"scripted", "knows", "prompt"}
    assert KnowsResponder({"oil": "fridge_shelf"}).answer("where's the whisk") == "I don't know"


def test_the_person_does_not_swing_the_fridge_door_into_the_robots_arm(kitchen) -> None:  # type: ignore[no-untyped-def]
    """Closing the fridge while the robot reaches in, the door waits until the arm is out
    (swung on regardless, it went through the arm and shoved it 20 cm aside)."""
    from sim.arm_ik import hand_orientation
    from sim.robot import rest_posture
    from sim.scripts import go_to

    sim = kitchen
    human = sim.human
    assert human is not None
    human.open_door("fridge_door", 1.85)
    sim.world.step(1.5)
    assert go_to(sim, "fridge").success
    inside = np.array([-2.0, 1.9, 1.1])  # the hand reaches in over the shelf
    assert sim.control.move_hand("left_hand", inside, hand_orientation((0.0, 1.0, 0.0))).success
    human.close_door("fridge_door")
    sim.world.step(3.0)
    pos, _ = sim.control.hand_pose("left_hand")
    assert np.linalg.norm(pos - inside) < 0.03  # the arm was not pushed
    assert sim.world.door_angle("fridge_door") > 0.5  # the door waited, open
    assert sim.control.move_arm_joints("left_hand", rest_posture("left_hand")).success
    assert sim.control.move_base(-2.0, 0.6, 1.5708).success  # the robot steps back
    sim.world.step(3.0)
    assert sim.world.door_angle("fridge_door") < 0.05  # now it closed


def test_the_persons_fingers_close_on_what_the_still_hand_touches(kitchen) -> None:  # type: ignore[no-untyped-def]
    """The person grips only what it reached for, once the hand is still and touches it; a
    gripped tall carton travels with a quick hand, standing; let go, the same motion leaves
    it behind (a cradle alone let a carton tip over its walls once the robot let go)."""
    sim = kitchen
    human = sim.human
    assert human is not None
    world = sim.world
    point = human.handover_point()
    world.step(human.move_hand(point) + 0.1)
    # the carton stood on the palm's top (6 mm above the hand's centre)
    top = point + np.array([0.0, 0.0, 0.006 + world.object_info("milk").geometry.rest_half_height()])
    world.set_object_pose("milk", top)
    world.step(0.3)
    assert human.gripping is None  # not reached for: the fingers stay open
    human.move_hand(point + np.array([0.0, 0.02, 0.0]), speed=0.02)
    human.reach_for("milk")
    world.step(0.2)
    assert human.gripping is None  # the hand is still moving
    world.step(1.2)
    assert human.gripping == "milk"
    offset = world.object_position("milk") - human.hand_position
    away = point + np.array([0.3, -0.2, 0.1])
    world.step(human.move_hand(away, speed=0.6) + 0.5)
    truth = sim.truth().objects["milk"]
    assert truth.held_by == "human_hand" and truth.upright
    assert np.linalg.norm(world.object_position("milk") - human.hand_position - offset) < 0.01
    assert human.let_go() == "milk" and human.gripping is None
    assert [e.kind for e in world.events if e.actor == "human"] == ["gripped", "let_go"]
    world.step(human.move_hand(point, speed=0.6) + 0.5)
    assert np.linalg.norm(world.object_position("milk")[:2] - human.hand_position[:2]) > 0.1
