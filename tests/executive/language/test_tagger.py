"""Tagging: normalising, phrases, word classes with position rules."""

from __future__ import annotations

from executive.language import Lexicon
from executive.language.tagger import normalise, tag


def _types(text: str, lexicon: Lexicon) -> list[str]:
    return [t.type for t in tag(text, lexicon)]


def test_normalise_expands_contractions_and_keeps_sentence_marks() -> None:
    assert normalise("I'd like some juice, please.") == [
        "i",
        "would",
        "like",
        "some",
        "juice",
        ",",
        "please",
        ".",
    ]
    assert normalise("Don't!  Stop?") == ["do", "not", ".", "stop", "."]
    assert normalise("the robot's cup") == ["the", "robot", "cup"]


def test_politeness_is_one_terminal_that_the_grammar_ignores(small_lexicon: Lexicon) -> None:
    assert _types("could you please bring me the juice", small_lexicon) == [
        "_POLITE",
        "V_BRING",
        "ME",
        "DET_DEF",
        "WORD",
    ]
    assert _types("I want you to open the fridge", small_lexicon)[:2] == ["_POLITE", "V_OPEN"]


def test_a_verb_that_is_also_a_noun_is_a_verb_only_where_a_clause_starts(small_lexicon: Lexicon) -> None:
    assert _types("place the cup on the place setting", small_lexicon) == [
        "V_PUT",
        "DET_DEF",
        "WORD",
        "ON",
        "DET_DEF",
        "WORD",
        "WORD",
    ]
    assert _types("take the cup with your left hand", small_lexicon)[-1] == "WORD"
    assert _types("hand me the cup", small_lexicon)[0] == "V_BRING"


def test_and_before_a_verb_joins_clauses_and_before_a_noun_joins_nouns(small_lexicon: Lexicon) -> None:
    assert _types("take the cup and place it on the table", small_lexicon)[3:5] == ["_THEN", "V_PUT"]
    assert "AND" in _types("bring me the cup and the plate", small_lexicon)
    assert _types("go to the fridge, then open it", small_lexicon).count("_THEN") == 1


def test_states_after_be_and_numbers(small_lexicon: Lexicon) -> None:
    assert _types("the fridge is closed", small_lexicon) == ["DET_DEF", "WORD", "BE", "STATE"]
    tagged = tag("bring me two cups", small_lexicon)
    assert tagged[2].type == "NUMBER" and tagged[2].number == 2
    assert tag("the green one", small_lexicon)[-1].type == "ONE"


def test_misspelt_words_are_read_as_the_lexicon_word_and_remembered(small_lexicon: Lexicon) -> None:
    tagged = tag("brnig me the jiuce", small_lexicon)
    assert [t.type for t in tagged] == ["V_BRING", "ME", "DET_DEF", "WORD"]
    assert [(w.text, w.read) for t in tagged for w in t.words if w.text != w.read] == [
        ("brnig", "bring"),
        ("jiuce", "juice"),
    ]
