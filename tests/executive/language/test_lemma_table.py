"""The lemma table kept in the memory folder gives lemminflect's answers, and only those."""

from __future__ import annotations

import marshal
from pathlib import Path

import lemminflect
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from executive.language import lemmatizer
from executive.language.lemma_table import LemmaTable, cache_path


@pytest.fixture(scope="module")
def table() -> LemmaTable:
    return LemmaTable.from_lemminflect()


@pytest.fixture(scope="module")
def words(table: LemmaTable) -> list[str]:
    # lemminflect looks every word up in lower case, and so do the sentence reader's callers
    return sorted(w for w in table if w.islower())


@pytest.fixture(autouse=True)
def _no_folder() -> object:
    yield
    lemmatizer.use_folder(None, write=False)


def test_table_holds_lemminflects_dictionary(table: LemmaTable) -> None:
    assert len(table) > 60_000
    assert table.lemmas("brought", "VERB") == lemminflect.getAllLemmas("brought", upos="VERB")["VERB"]
    assert table.lemmas("knives", "NOUN") == ("knife",)
    assert table.lemmas("knives", "VERB") == ()
    assert table.lemmas("zzqx", "NOUN") == ()


@settings(max_examples=300, deadline=None)
@given(data=st.data())
def test_every_lookup_agrees_with_lemminflect(
    table: LemmaTable, words: list[str], data: st.DataObject
) -> None:
    word = data.draw(st.sampled_from(words))
    for upos in ("NOUN", "VERB", "ADJ"):
        expected = lemminflect.getAllLemmas(word, upos=upos).get(upos, ())
        assert table.lemmas(word, upos) == tuple(expected), (word, upos)


def test_saved_table_loads_back(table: LemmaTable, tmp_path: Path) -> None:
    path = cache_path(tmp_path)
    assert table.save(path)
    loaded = LemmaTable.load(path)
    assert loaded is not None and len(loaded) == len(table)
    assert loaded.lemmas("glasses", "NOUN") == table.lemmas("glasses", "NOUN")


@pytest.mark.parametrize(
    "content",
    [b"", b"\x00\x01garbage", marshal.dumps(["a", "list"]), marshal.dumps({"cups": 3})],
    ids=["empty", "garbage", "not-a-table", "not-strings"],
)
def test_a_damaged_table_is_ignored(tmp_path: Path, content: bytes) -> None:
    path = cache_path(tmp_path)
    path.write_bytes(content)
    assert LemmaTable.load(path) is None
    lemmatizer.use_folder(tmp_path, write=False)
    assert lemmatizer.noun_lemma("cups") == "cup"  # lemminflect answers instead


def test_a_writing_command_makes_the_table_and_a_reading_one_does_not(tmp_path: Path) -> None:
    reading, writing = tmp_path / "reading", tmp_path / "writing"
    reading.mkdir()
    writing.mkdir()
    lemmatizer.use_folder(reading, write=False)
    assert lemmatizer.verb_lemma("brought") == "bring"
    assert list(reading.iterdir()) == []
    lemmatizer.use_folder(writing, write=True)
    assert lemmatizer.verb_lemma("brought") == "bring"
    assert [p.name for p in writing.iterdir()] == [cache_path(writing).name]
    lemmatizer.use_folder(reading, write=False)
    reading_table = cache_path(reading)
    reading_table.write_bytes(cache_path(writing).read_bytes())
    lemmatizer.use_folder(reading, write=False)
    assert lemmatizer.noun_lemmas("glasses") == ("glass", "glasses")
    for word in ("kitchen", "fridge", "fridgx", "spoons"):
        assert lemmatizer.is_english_word(word) == bool(lemminflect.getAllLemmas(word)), word


def test_table_answers_without_lemminflects_dictionary(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """With the folder's table, no lookup of a word it holds loads lemminflect's dictionary."""
    LemmaTable.from_lemminflect().save(cache_path(tmp_path))
    lemmatizer.use_folder(tmp_path, write=False)

    def refuse(*_args: object, **_kwargs: object) -> object:
        raise AssertionError("lemminflect's dictionary was consulted")

    monkeypatch.setattr(lemminflect, "getAllLemmas", refuse)
    assert lemmatizer.verb_lemma("took") == "take"
    assert lemmatizer.noun_lemma("bottles") == "bottle"


def test_a_folder_that_refuses_writes_still_answers(tmp_path: Path) -> None:
    missing = tmp_path / "gone"  # saving there fails: the folder does not exist
    lemmatizer.use_folder(missing, write=True)
    assert lemmatizer.verb_lemma("fetched") == "fetch"
    assert not missing.exists()
