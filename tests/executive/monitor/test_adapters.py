"""The monitor's replacement adapter on the real manager and memory: "object not found" handling."""

from __future__ import annotations

import numpy as np

from domains.goal import parse_formula, to_text
from executive.monitor.adapters import DomainsPlanner, HumanResponder, ReplacementAdapter
from executive.replacement import FixedResponder, Question, SymbolReplacementManager
from knowledge.geometry import Pose

GOAL = parse_formula("(contains salad_bowl can_of_corn)")


def adapter(memory):
    return ReplacementAdapter(SymbolReplacementManager(), memory, FixedResponder(True))


def test_a_seen_instance_supersedes_the_hypothesis(dinner_memory):
    a = adapter(dinner_memory)
    first = a.rewrite(GOAL, {"can_of_corn": ["pour"]})
    hyp = first.hypotheses[0]
    assert hyp["name"] == "can_of_corn" and dinner_memory.working.has_object("can_of_corn")
    node = dinner_memory.prior.navigation.node(hyp["location"])
    cx, cy, cz = node.region.center
    dinner_memory.working.add_object(
        "corn",
        "can_of_corn",
        Pose.make((cx, cy, cz + 0.05), (1.0, 0.0, 0.0, 0.0)),
        np.eye(3) * 1e-4,
        time=dinner_memory.working.time,
    )
    again = a.object_not_found("can_of_corn", GOAL, {"can_of_corn": ["pour"]})
    assert to_text(again.goal) == "(contains salad_bowl corn)"
    assert not dinner_memory.working.has_object("can_of_corn")
    assert a.manager.trust(dinner_memory).strategy(hyp["source"]).successes == 1


def test_an_unseen_hypothesis_is_refuted_and_the_next_place_tried(dinner_memory):
    a = adapter(dinner_memory)
    first = a.rewrite(GOAL, {"can_of_corn": ["pour"]}).hypotheses[0]
    again = a.object_not_found("can_of_corn", GOAL, {"can_of_corn": ["pour"]})
    assert to_text(again.goal) == "(contains salad_bowl can_of_corn)"
    second = a.manager.hypotheses.get("can_of_corn")
    assert second.status == "open" and second.location != first["location"]
    assert first["location"] in a.manager.hypotheses.refuted_places("can_of_corn")


def test_planner_adapter_plans_on_the_current_memory(dinner_memory):
    answer = DomainsPlanner(dinner_memory, planner="pyperplan").plan(
        parse_formula("(objectAt salad_bowl sideboard)")
    )
    assert answer.solved and [s.operator for s in answer.steps] == ["move", "grasp", "move", "place"]
    assert answer.planning_seconds > 0


def test_human_responder_uses_fixed_answers_and_the_persons_words():
    asked: list[str] = []

    def person(text: str) -> str:
        asked.append(text)
        return "I don't know" if "corn" in text else "yes, on the counter"

    confirm = Question("confirm", "May I use the juice?", "soda", "juice")
    assert HumanResponder(person, yes=False).confirm(confirm) is False and asked == []
    assert HumanResponder(person).confirm(confirm) is True
    assert HumanResponder(person).where(Question("where", "Where is the corn?", "corn")) is None
    assert (
        HumanResponder(person).where(Question("where", "Where is the oil?", "oil")) == "yes, on the counter"
    )
