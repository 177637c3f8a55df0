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
