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
    from sim.control import hand_orientation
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
