"""Grounding noun phrases: instances, variables, classes, questions, pronouns."""

from __future__ import annotations

import pytest

from executive.language import Lexicon, NothingToReferTo, NotUnderstood, NounKind, NounPhrase
from executive.language.grounding import Grounder
from executive.language.tagger import Word


def _np(
    text: str, determiner: str | None = "definite", number: int | None = None, **kw: object
) -> NounPhrase:
    return NounPhrase(tuple(Word(w, w) for w in text.split()), determiner, number, **kw)  # type: ignore[arg-type]


def test_a_colour_picks_the_one_instance(small_lexicon: Lexicon) -> None:
    noun = Grounder(small_lexicon).ground(_np("green cup"))
    assert noun.kind is NounKind.INSTANCE
    assert noun.symbols == ("green_cup",)


def test_the_with_several_candidates_asks_and_falls_back_to_any(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    noun = g.ground(_np("cup"))
    assert noun.kind is NounKind.VARIABLE and noun.class_name == "cup"
    assert noun.candidates == ("blue_cup", "green_cup", "red_cup")
    assert len(g.questions) == 1
    assert "blue cup" in g.questions[0].question and "red cup" in g.questions[0].question


def test_a_means_any_without_a_question(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    noun = g.ground(_np("cup", "indefinite"))
    assert noun.kind is NounKind.VARIABLE and not g.questions


def test_a_number_asks_for_that_many_distinct_ones(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    noun = g.ground(_np("cups", None, 2))
    assert noun.kind is NounKind.VARIABLE and noun.symbols == ("?cup1", "?cup2") and noun.count == 2
    too_many = g.ground(_np("plates", None, 3))
    assert too_many.count == 3
    assert any("memory knows 2" in n for n in g.notes)


def test_the_plural_means_all_of_them(small_lexicon: Lexicon) -> None:
    noun = Grounder(small_lexicon).ground(_np("plates"))
    assert noun.kind is NounKind.INSTANCES and noun.symbols == ("plate_1", "plate_2")


def test_ordinals_and_trailing_numbers_pick_by_the_number_in_the_name(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    assert g.ground(_np("second plate")).symbols == ("plate_2",)
    assert g.ground(_np("plate", trailing_number=1)).symbols == ("plate_1",)
    assert g.ground(_np("first place setting"), "location").symbols == ("placesetting_1",)


def test_a_class_without_instances_passes_through_with_its_preferred_class(small_lexicon: Lexicon) -> None:
    noun = Grounder(small_lexicon).ground(_np("corn"))
    assert noun.kind is NounKind.CLASS
    assert noun.symbol == "can_of_corn"  # graspable first for an object
    assert noun.alternatives == ("corn",)
    ingredient = Grounder(small_lexicon).ground(_np("soda", "indefinite"))
    assert ingredient.kind is NounKind.CLASS and ingredient.symbol == "soda"


def test_an_adjective_no_candidate_has_falls_back_to_the_class(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    noun = g.ground(_np("yellow cup"))
    assert noun.kind is NounKind.CLASS and noun.symbol == "cup"
    assert g.notes == ["memory knows no yellow cup"]


def test_an_unknown_noun_is_flagged(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    noun = g.ground(_np("flibber"))
    assert noun.kind is NounKind.UNKNOWN and g.unknown_words == ["flibber"]


def test_a_place_where_an_object_is_needed_is_refused(small_lexicon: Lexicon) -> None:
    with pytest.raises(NotUnderstood, match="location"):
        Grounder(small_lexicon, text="bring me the fridge").ground(_np("fridge"), "object")


def test_it_is_the_last_phrase_and_needs_one(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    with pytest.raises(NothingToReferTo):
        g.ground(NounPhrase((), pronoun=True))
    juice = g.ground(_np("juice"))
    g.ground(_np("left hand"), "hand")  # hands are not what "it" refers to
    assert g.ground(NounPhrase((), pronoun=True)) == juice


def test_the_green_one_narrows_the_last_ambiguous_phrase(small_lexicon: Lexicon) -> None:
    g = Grounder(small_lexicon)
    g.ground(_np("cup"))
    assert g.ground(_np("green", one=True), "any").symbols == ("green_cup",)


def test_counts_out_of_range_are_refused(small_lexicon: Lexicon) -> None:
    with pytest.raises(NotUnderstood, match="between 1 and"):
        Grounder(small_lexicon).ground(_np("cups", None, 0))
    with pytest.raises(NotUnderstood, match="between 1 and"):
        Grounder(small_lexicon).ground(_np("cups", None, 10**20))
