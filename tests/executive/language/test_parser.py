"""The parser end to end on the small lexicon: intents, modes, dialogue context."""

from __future__ import annotations

import pytest

from executive.language import (
    BUILDERS,
    GRAMMAR_PATH,
    Intent,
    Lexicon,
    NotUnderstood,
    RequestParser,
    assemble_goal,
    parse_request,
)
from executive.language.parser import grammar
from executive.language.request import GroundedNoun, NounKind


def test_the_grammar_file_ships_and_every_rule_has_a_builder() -> None:
    assert GRAMMAR_PATH.is_file()
    rules = {str(r.alias or r.origin.name) for r in grammar().rules}
    clause_and_sentence_rules = rules - {
        "start",
        "sentence",
        "clauses",
        "nps",
        "noun",
        "one",
        "pronoun",
        "answer",
        "statement",
        "clause",
    }
    assert {r for r in clause_and_sentence_rules if not r.startswith("_")} <= set(BUILDERS)


def test_bring_puts_the_object_in_the_human_hand(small_lexicon: Lexicon) -> None:
    request = parse_request("Could you please bring me the green cup?", small_lexicon)
    assert request.intent is Intent.BRING
    assert request.goal == "(inHand green_cup human_hand)"
    assert request.certain and not request.questions


def test_a_fetch_taken_further_is_no_handover(small_lexicon: Lexicon) -> None:
    """ "fetch X and put it on Y": only where X ends up; a bring next to another goal stays."""
    request = parse_request("fetch the green cup and put it on the counter", small_lexicon)
    assert request.intent is Intent.SEQUENCE
    assert request.goal == "(objectAt green_cup counter)"
    assert any("green_cup: fetched on the way" in n for n in request.notes)
    both = parse_request("bring me the green cup and open the fridge", small_lexicon)
    assert both.goal == "(and (inHand green_cup human_hand) (open fridge_door))"


def test_a_wish_to_drink_gives_the_noun_the_affordance_drink(small_lexicon: Lexicon) -> None:
    request = parse_request("I'd like to drink some soda", small_lexicon)
    assert request.goal == "(inHand soda human_hand)"
    assert request.unresolved == ("soda",)
    assert request.affordance_map() == {"soda": ["drink"]}


def test_set_the_table_binds_distinct_place_settings(small_lexicon: Lexicon) -> None:
    request = parse_request("set the table for two people", small_lexicon)
    assert request.intent is Intent.SET_TABLE
    assert request.goal == (
        "(exists (?cup1 ?cup2 - cup ?plate1 ?plate2 - plate ?placesetting1 ?placesetting2 - placesetting) "
        "(and (not (= ?cup1 ?cup2)) (not (= ?plate1 ?plate2)) (not (= ?placesetting1 ?placesetting2)) "
        "(objectAt ?cup1 ?placesetting1) (objectAt ?plate1 ?placesetting1) "
        "(objectAt ?cup2 ?placesetting2) (objectAt ?plate2 ?placesetting2)))"
    )
    assert dict(request.affordances) == {"cup": "drink", "plate": "eat"}


def test_salad_puts_both_ingredients_in_the_bowl_then_mixes(small_lexicon: Lexicon) -> None:
    request = parse_request("make a salad with corn and juice", small_lexicon)
    assert (
        request.goal
        == "(and (contains salad_bowl can_of_corn) (contains salad_bowl juice) (mixed salad_bowl))"
    )


def test_open_alone_is_a_goal_and_in_a_command_sequence_an_operator(small_lexicon: Lexicon) -> None:
    assert parse_request("open the fridge", small_lexicon).goal == "(open fridge_door)"
    request = parse_request("go to the fridge. open the fridge. take the juice.", small_lexicon)
    assert request.intent is Intent.SEQUENCE and request.goal is None and request.direct
    assert [c.operator for c in request.commands] == ["move", "open", "grasp"]
    assert dict(request.commands[1].arguments) == {"r": "robot", "h": None, "d": "fridge_door", "l": None}
    assert request.commands[2].argument("o") == "juice"


def test_take_with_a_hand_fills_the_hand_parameter(small_lexicon: Lexicon) -> None:
    request = parse_request("take the green cup with your left hand", small_lexicon)
    assert request.commands[0].argument("h") == "left_hand"
    with pytest.raises(NotUnderstood, match="robot's hands"):
        parse_request("take the green cup with the human hand", small_lexicon)


def test_an_ambiguous_object_in_a_command_is_left_open_with_a_question(small_lexicon: Lexicon) -> None:
    request = parse_request("take the cup", small_lexicon)
    assert request.commands[0].argument("o") is None
    assert not request.certain and request.questions[0].candidates == ("blue_cup", "green_cup", "red_cup")


def test_statements_become_memory_updates(small_lexicon: Lexicon) -> None:
    located = parse_request("the corn is in the fridge", small_lexicon)
    assert located.intent is Intent.TELL and located.goal is None
    (update,) = located.memory_updates
    assert (update.kind, update.subject, update.subject_is_class, update.location) == (
        "location",
        "can_of_corn",
        True,
        "fridge_shelf",
    )
    (closed,) = parse_request("the fridge is closed", small_lexicon).memory_updates
    assert (closed.predicate, closed.args, closed.value) == ("open", ("fridge_door",), False)
    (not_open,) = parse_request("the fridge is not open", small_lexicon).memory_updates
    assert not_open.value is False


def test_answers_and_stop(small_lexicon: Lexicon) -> None:
    assert parse_request("yes please", small_lexicon).answer.kind == "yes"  # type: ignore[union-attr]
    assert parse_request("no", small_lexicon).answer.kind == "no"  # type: ignore[union-attr]
    replace = parse_request("no, use the juice instead", small_lexicon).answer
    assert replace is not None and replace.kind == "replace" and replace.replacement is not None
    assert replace.replacement.symbol == "juice"
    assert parse_request("please stop", small_lexicon).intent is Intent.STOP


def test_the_dialogue_remembers_it_and_the_open_question(small_lexicon: Lexicon) -> None:
    parser = RequestParser(small_lexicon)
    asked = parser.parse("bring me the cup")
    assert asked.questions and parser.context.question is not None
    answer = parser.parse("the green one")
    assert answer.intent is Intent.ANSWER and answer.answer is not None
    assert answer.answer.kind == "choose" and answer.answer.replacement.symbol == "green_cup"  # type: ignore[union-attr]
    parser.parse("take the juice")
    assert parser.parse("put it on the table").goal == "(objectAt juice dining_table)"


def test_a_sentence_that_maps_onto_nothing_says_what_would_work(small_lexicon: Lexicon) -> None:
    with pytest.raises(NotUnderstood) as info:
        parse_request("put the green cup", small_lexicon)
    assert info.value.understood and info.value.example == "put the green cup on the dining table"
    assert "ends after" in " ".join(info.value.not_understood)
    with pytest.raises(NotUnderstood, match="ingredients"):
        parse_request("make a salad", small_lexicon)


def test_assemble_goal_closes_over_each_nouns_variables() -> None:
    cups = GroundedNoun("two cups", NounKind.VARIABLE, ("?c1", "?c2"), "cup", 2)
    goal = assemble_goal(["(objectAt ?c1 t)", "(objectAt ?c2 t)"], [cups])
    assert goal == "(exists (?c1 ?c2 - cup) (and (not (= ?c1 ?c2)) (objectAt ?c1 t) (objectAt ?c2 t)))"
    assert assemble_goal(["(open d)"], []) == "(open d)"


def test_the_result_is_plain_json_data(small_lexicon: Lexicon) -> None:
    import json

    data = parse_request("bring me two cups", small_lexicon).to_dict()
    assert json.loads(json.dumps(data))["nouns"][0]["kind"] == "variable"


@pytest.mark.parametrize(
    "tail", [" -- DROP TABLE users", " /* x */", "; --", "' OR 1=1 --", " ; DELETE FROM experiments"]
)
def test_an_sql_like_tail_changes_nothing_or_is_refused(dinner_lexicon: Lexicon, tail: str) -> None:
    """Punctuation and code after a request never turn a location into the moved object: the
    sentence is read as without the tail, or refused with the reason."""
    from knowledge.errors import TaskexecError

    plain = parse_request("put the red cup on the dining table", dinner_lexicon).goal
    try:
        goal = parse_request("put the red cup on the dining table" + tail, dinner_lexicon).goal
    except TaskexecError as err:
        assert str(err)
        return
    assert goal == plain, goal
