"""The dinner cases of the symbol replacement manager, on the real dinner memory."""

from __future__ import annotations

import numpy as np
import pytest

from domains.errors import GoalSyntaxError
from domains.goal.ast import AtLeast, to_text
from domains.goal.parser import parse_formula
from executive.replacement import (
    ReplacementFailed,
    ScriptedResponder,
    StrategyRegistry,
    SymbolReplacementManager,
    TrustTable,
    UnknownHypothesis,
    UnknownSymbol,
    default_registry,
)
from executive.replacement.strategies import (
    AffordanceStrategy,
    CommonPlacesStrategy,
    HumanFeedbackStrategy,
)
from knowledge.geometry import Pose
from knowledge.memory import RobotMemory

DRINK = {"soda": ["drink"]}


def _no_common_sense(memory: RobotMemory) -> SymbolReplacementManager:
    registry = StrategyRegistry([CommonPlacesStrategy(), HumanFeedbackStrategy(), AffordanceStrategy()])
    return SymbolReplacementManager(registry, trust=TrustTable.in_home(memory.home))


def test_instance_name_in_goal_is_left_alone(manager: SymbolReplacementManager, memory: RobotMemory) -> None:
    rewrite = manager.rewrite("(inHand juice human_hand)", memory, ScriptedResponder())
    assert to_text(rewrite.goal) == "(inHand juice human_hand)"
    assert rewrite.replacements == ()
    assert not rewrite.changed


def test_class_word_resolves_to_the_instance_holding_it(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    """'bring me the juice' as a class: orange_juice is in the carton named juice."""
    rewrite = manager.rewrite("(inHand orange_juice human_hand)", memory, ScriptedResponder())
    assert to_text(rewrite.goal) == "(inHand juice human_hand)"
    (rep,) = rewrite.replacements
    assert (rep.word, rep.symbol, rep.kind, rep.source) == ("orange_juice", "juice", "instance", "memory")
    assert rewrite.back("juice") == "orange_juice"
    assert rewrite.back("human_hand") == "human_hand"
    assert rewrite.questions == ()


def test_unseen_corn_gets_a_hypothesis_in_the_fridge(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    assert not memory.working.has_object("corn")
    rewrite = manager.rewrite("(contains salad_bowl corn)", memory, ScriptedResponder())
    (hyp,) = rewrite.hypotheses
    assert hyp.location == "fridge_shelf"
    assert hyp.source == "common_sense_locations"
    assert to_text(rewrite.goal) == f"(contains salad_bowl {hyp.name})"
    obj = memory.working.object(hyp.name)
    assert memory.prior.ontology.is_a(obj.class_name, "graspable")
    assert obj.hypothesis_source == "common_sense_locations"
    assert obj.existence < 0.5  # low existence certainty
    widest_seen = max(
        np.linalg.eigvalsh(o.covariance).max() for o in memory.working.objects() if o.name != obj.name
    )
    assert np.linalg.eigvalsh(obj.covariance).max() > 2 * widest_seen  # high position uncertainty
    region = memory.prior.navigation.node("fridge_shelf").region
    assert region is not None and region.contains(obj.pose.position.tolist())
    assert [r.kind for r in rewrite.replacements] == ["hypothesis"]


def test_corn_without_common_sense_asks_the_person(memory: RobotMemory) -> None:
    manager = _no_common_sense(memory)
    responder = ScriptedResponder(locations={"corn": "I think it is in the fridge"})
    rewrite = manager.rewrite("(contains salad_bowl corn)", memory, responder)
    (hyp,) = rewrite.hypotheses
    assert (hyp.location, hyp.source) == ("fridge_shelf", "human_feedback")
    (answer,) = rewrite.questions
    assert answer.question.kind == "where" and "corn" in answer.question.text
    assert answer.answer == "I think it is in the fridge"


def test_soda_is_replaced_by_a_drink_the_person_accepts(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    responder = ScriptedResponder([True])
    rewrite = manager.rewrite("(inHand soda human_hand)", memory, responder, affordances=DRINK)
    (rep,) = rewrite.replacements
    assert rep.kind == "object" and rep.source == "affordance"
    assert rep.symbol in {"juice", "milk"}
    assert to_text(rewrite.goal) == f"(inHand {rep.symbol} human_hand)"
    assert rewrite.back(rep.symbol) == "soda"
    (answer,) = rewrite.questions
    assert answer.question.kind == "confirm" and answer.answer is True
    assert "soda" in answer.question.text and answer.question.proposal is not None
    assert "drink" in rep.explanation


def test_declined_soda_replacement_moves_to_the_next_drink(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    rewrite = manager.rewrite(
        "(inHand soda human_hand)", memory, ScriptedResponder([False, True]), affordances=DRINK
    )
    first, second = (a.question.proposal for a in rewrite.questions)
    assert first != second
    (rep,) = rewrite.replacements
    assert rep.symbol in {"juice", "milk"}
    assert memory.working.object(rep.symbol).class_name == second


def test_every_refusal_fails_naming_every_strategy(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    with pytest.raises(ReplacementFailed) as info:
        manager.rewrite(
            "(inHand soda human_hand)", memory, ScriptedResponder([False, False]), affordances=DRINK
        )
    message = str(info.value)
    for name in ("common_places", "common_sense_locations", "human_feedback", "affordance"):
        assert name in message
    assert message.count("declined by the person") == 2
    assert {o.strategy for o in info.value.outcomes} == set(default_registry(entry_points=False).names())


def test_two_drinks_never_propose_a_class_with_one_instance(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    goal = "(at-least 2 (?x - soft_drink) (inHand ?x human_hand))"
    responder = ScriptedResponder([])  # strict: any confirmation question fails the test
    with pytest.raises(ReplacementFailed) as info:
        manager.rewrite(goal, memory, responder, affordances={"soft_drink": ["drink"]})
    assert responder.asked == []
    assert "1 instance(s), 2 needed" in str(info.value)


def test_two_glasses_become_mugs_when_there_are_three(memory: RobotMemory) -> None:
    """The user study's 'two glasses': only a class with enough instances may be proposed."""
    manager = SymbolReplacementManager(
        default_registry(entry_points=False),
        trust=TrustTable(),
        handleable=lambda cls: cls != "water_glass",  # no glass can be fetched here
    )
    goal = "(at-least 2 (?x - water_glass) (objectAt ?x dining_table))"
    responder = ScriptedResponder([True])
    rewrite = manager.rewrite(goal, memory, responder, affordances={"water_glass": ["drink"]})
    (rep,) = rewrite.replacements
    assert rep.kind == "type"
    assert isinstance(rewrite.goal, AtLeast) and rewrite.goal.var.type == rep.symbol
    mugs = [o for o in memory.working.objects() if o.class_name == rep.symbol]
    assert len(mugs) >= 2
    assert rewrite.back(rep.symbol) == "water_glass"


def test_refuting_a_hypothesis_places_the_next_one(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    rewrite = manager.rewrite("(contains salad_bowl corn)", memory, ScriptedResponder())
    first = rewrite.hypotheses[0]
    second = manager.refute(first.name, memory, ScriptedResponder())
    assert second.name == first.name  # the rewritten goal stays valid
    assert second.location != first.location
    assert manager.hypotheses.refuted_places("corn") == {first.location}
    region = memory.prior.navigation.node(second.location).region
    assert region is not None and region.contains(memory.working.object(second.name).pose.position.tolist())
    assert manager.hypotheses.get(first.name).location == second.location


def test_refuting_every_place_ends_with_the_person_then_fails(memory: RobotMemory) -> None:
    manager = _no_common_sense(memory)
    responder = ScriptedResponder(locations={"corn": "in the fridge"})
    rewrite = manager.rewrite("(contains salad_bowl corn)", memory, responder)
    name = rewrite.hypotheses[0].name
    with pytest.raises(ReplacementFailed) as info:
        manager.refute(name, memory, responder)
    assert "refuted earlier" in str(info.value)
    assert not memory.working.has_object(name)


def test_seeing_a_hypothesis_confirms_it(manager: SymbolReplacementManager, memory: RobotMemory) -> None:
    rewrite = manager.rewrite("(contains salad_bowl corn)", memory, ScriptedResponder())
    hyp = rewrite.hypotheses[0]
    obj = memory.working.object(hyp.name)
    memory.working.localize(
        hyp.name, Pose.make(obj.pose.position, (1.0, 0.0, 0.0, 0.0)), 1.0, memory.working.time
    )
    confirmed, refuted = manager.observe(memory)
    assert [h.name for h in confirmed] == [hyp.name] and refuted == []
    assert manager.hypotheses.get(hyp.name).status == "confirmed"
    trust = manager.trust(memory)
    assert trust.place(obj.class_name, hyp.location).successes == 1
    assert trust.strategy(hyp.source).successes == 1


def test_refute_of_an_unknown_name_is_an_error(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    with pytest.raises(UnknownHypothesis, match="no_such_thing"):
        manager.refute("no_such_thing", memory, ScriptedResponder())


def test_meaningless_word_raises_and_changes_nothing(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    before = memory.working.snapshot().revision
    with pytest.raises(UnknownSymbol, match="blorp"):
        manager.rewrite(
            "(and (contains salad_bowl corn) (inHand blorp human_hand))", memory, ScriptedResponder()
        )
    assert memory.working.snapshot().revision == before


def test_failed_rewrite_takes_its_hypotheses_back(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    goal = "(and (contains salad_bowl corn) (inHand soda human_hand))"
    with pytest.raises(ReplacementFailed):
        manager.rewrite(goal, memory, ScriptedResponder([False, False]), affordances=DRINK)
    assert not memory.working.has_object("corn")
    assert all(o.hypothesis_source is None for o in memory.working.objects())


def test_location_class_word_becomes_the_scenario_place(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    rewrite = manager.rewrite("(objectAt salad_bowl table)", memory, ScriptedResponder())
    assert to_text(rewrite.goal) == "(objectAt salad_bowl dining_table)"
    assert rewrite.replacements[0].kind == "location"


def test_goal_syntax_errors_come_from_the_goal_parser(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    with pytest.raises(GoalSyntaxError):
        manager.rewrite("(objectAt salad_bowl", memory, ScriptedResponder())


def test_formula_goals_and_report_dict(manager: SymbolReplacementManager, memory: RobotMemory) -> None:
    goal = parse_formula("(and (contains salad_bowl corn) (objectAt salad_bowl dining_table))")
    rewrite = manager.rewrite(goal, memory, ScriptedResponder())
    report = rewrite.as_dict()
    assert report["original_goal"] == to_text(goal)
    assert report["hypotheses"][0]["location"] == "fridge_shelf"
    assert report["replacements"][0]["word"] == "corn"


def test_a_seen_object_missing_from_its_place_is_looked_for_elsewhere(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    """The dissertation's 'not found at any known location': red_cup is not on the sideboard."""
    cup_class = memory.working.object("red_cup").class_name
    hyp = manager.refute("red_cup", memory, ScriptedResponder())
    assert hyp.name == "red_cup" and hyp.location != "sideboard"
    obj = memory.working.object("red_cup")
    assert obj.class_name == cup_class and obj.hypothesis_source == hyp.source
    assert "sideboard" in manager.hypotheses.refuted_places("red_cup")


def test_a_lost_object_is_replaced_by_another_of_its_class_only_with_consent(
    memory: RobotMemory,
) -> None:
    manager = SymbolReplacementManager(StrategyRegistry([AffordanceStrategy()]), trust=TrustTable())
    cup_class = memory.working.object("red_cup").class_name
    with pytest.raises(ReplacementFailed):
        manager.refute("red_cup", memory, ScriptedResponder())  # no location strategy at all
    assert not memory.working.has_object("red_cup")
    responder = ScriptedResponder([False, True])
    rewrite = manager.rewrite("(objectAt red_cup dining_table)", memory, responder)
    (rep,) = rewrite.replacements
    assert rep.kind == "object" and rep.source == "memory"
    assert memory.working.object(rep.symbol).class_name == cup_class and rep.symbol != "red_cup"
    assert [a.answer for a in rewrite.questions] == [False, True]
    assert rewrite.back(rep.symbol) == "red_cup"


def test_two_missing_glasses_get_two_hypotheses_apart(memory: RobotMemory) -> None:
    manager = SymbolReplacementManager(default_registry(entry_points=False), trust=TrustTable())
    goal = "(at-least 2 (?x - water_glass) (objectAt ?x dining_table))"
    rewrite = manager.rewrite(goal, memory, ScriptedResponder())
    assert rewrite.goal == rewrite.original  # the class is kept: two instances of it now exist
    first, second = rewrite.hypotheses
    assert first.name != second.name and first.location == second.location
    a = memory.working.object(first.name).pose.position
    b = memory.working.object(second.name).pose.position
    assert np.linalg.norm(a - b) > 0.05
    assert all(memory.working.object(h.name).class_name == "water_glass" for h in rewrite.hypotheses)


def test_when_the_person_does_not_know_the_failure_says_so(memory: RobotMemory) -> None:
    manager = SymbolReplacementManager(StrategyRegistry([HumanFeedbackStrategy()]), trust=TrustTable())
    with pytest.raises(ReplacementFailed) as info:
        manager.rewrite("(contains salad_bowl corn)", memory, ScriptedResponder(locations={"corn": None}))
    assert "human_feedback: the person does not know where the corn is" in info.value.reason
    assert not memory.working.has_object("corn")


def test_places_and_agents_in_goals_need_no_hypotheses(
    manager: SymbolReplacementManager, memory: RobotMemory
) -> None:
    before = memory.working.snapshot().revision
    goal = "(and (exists (?p - placesetting) (objectAt plate_1 ?p)) (inHand juice person))"
    rewrite = manager.rewrite(goal, memory, ScriptedResponder())
    assert rewrite.hypotheses == ()
    assert [(r.word, r.symbol) for r in rewrite.replacements] == [("person", "human")]
    assert memory.working.snapshot().revision == before
