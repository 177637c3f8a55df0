"""Spelling: one edit away, unique, names first."""

from __future__ import annotations

from executive.language.fuzzy import Speller
from executive.language.lemmatizer import noun_lemma, noun_lemmas, verb_lemma


def test_a_word_one_edit_away_is_corrected() -> None:
    speller = Speller(["green", "juice"], ["bring", "fridge"])
    assert speller.correct("jiuce") == "juice"  # swapped letters are one edit
    assert speller.correct("frige") == "fridge"
    assert speller.correct("brnig") == "bring"


def test_a_word_two_edits_away_or_known_is_left_alone() -> None:
    speller = Speller(["juice"])
    assert speller.correct("jcie") is None
    assert speller.correct("juice") is None


def test_ties_are_not_broken_by_guessing_but_by_vocabulary_order() -> None:
    assert Speller(["great", "green"]).correct("grean") is None
    assert Speller(["green"], ["great"]).correct("grean") == "green"


def test_a_tie_is_broken_by_a_swap_of_two_letters_only() -> None:
    assert Speller(["the", "ten"]).correct("teh") == "the"
    assert Speller(["cat", "bat"]).correct("rat") is None


def test_short_words_are_corrected_only_against_the_first_vocabularies() -> None:
    assert Speller(["names"], ["the"]).correct("teh") == "the"
    assert Speller(["names"], ["x"], ["cup"]).correct("cpu") is None


def test_lemmas_come_from_lemminflect_offline() -> None:
    assert noun_lemma("cups") == "cup"
    assert noun_lemma("knives") == "knife"
    assert noun_lemma("glasses") == "glass"
    assert "person" in noun_lemmas("people") or "people" in noun_lemmas("people")
    assert verb_lemma("brought") == "bring"
    assert verb_lemma("closed") == "close"
