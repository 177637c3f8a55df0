"""Property tests: any text gives a Request or NotUnderstood, quickly; nothing else escapes."""

from __future__ import annotations

import contextlib
import json
import time
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from executive.language import Lexicon, NotUnderstood, Request, RequestParser, parse_request
from executive.language.vocabulary import PHRASES, VERBS, WORDS

CORPUS = [
    e["text"] for e in yaml.safe_load((Path(__file__).parent / "corpus.yaml").read_text(encoding="utf-8"))
]
#: "Never a hang": each parse must finish within this bound [s]. It is far above the real
#: cost (< 1 ms a sentence; docs/BENCHMARKS.md) so that a loaded CI machine does not flake,
#: and hypothesis's own deadline is off for the same reason.
BOUND_S = 2.0
SETTINGS = settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)

VOCABULARY = sorted(
    set(VERBS)
    | set(WORDS)
    | {w for p in PHRASES for w in p}
    | {
        "cup",
        "cups",
        "juice",
        "table",
        "fridge",
        "corn",
        "oil",
        "salad",
        "green",
        "red",
        "plate",
        "people",
        "two",
        "1",
        "0",
        "21",
        "99999999999999999999",
        ",",
        ".",
        "?",
        "and",
        "then",
        "it",
        "instead",
        "sponge",
        "door",
        "one",
    }
)


@pytest.fixture(scope="module", autouse=True)
def _warm(dinner_lexicon: Lexicon) -> None:
    """Build the LALR tables and load the lemma tables once, outside the timed examples."""
    parse_request("bring me the juice", dinner_lexicon)


def _outcome(text: str, lexicon: Lexicon) -> Request | None:
    start = time.perf_counter()
    try:
        request = parse_request(text, lexicon)
    except NotUnderstood as exc:
        assert time.perf_counter() - start < BOUND_S, text
        assert str(exc)  # the message says what was and was not understood
        assert exc.example
        return None
    assert time.perf_counter() - start < BOUND_S, text
    json.dumps(request.to_dict())  # every result is plain data
    return request


@SETTINGS
@given(st.text(max_size=200))
def test_random_text_gives_a_request_or_not_understood(dinner_lexicon: Lexicon, text: str) -> None:
    _outcome(text, dinner_lexicon)


@SETTINGS
@given(st.lists(st.sampled_from(VOCABULARY), max_size=25))
def test_random_word_sequences_give_a_request_or_not_understood(
    dinner_lexicon: Lexicon, words: list[str]
) -> None:
    _outcome(" ".join(words), dinner_lexicon)


@st.composite
def mangled(draw: st.DrawFn) -> str:
    """A corpus sentence with a few random edits: characters and words dropped, doubled, swapped."""
    text = draw(st.sampled_from(CORPUS))
    for _ in range(draw(st.integers(0, 4))):
        kind = draw(st.sampled_from(["drop", "insert", "swap", "dup_word", "drop_word", "case"]))
        if not text:
            break
        i = draw(st.integers(0, len(text) - 1))
        if kind == "drop":
            text = text[:i] + text[i + 1 :]
        elif kind == "insert":
            text = text[:i] + draw(st.characters()) + text[i:]
        elif kind == "swap" and i + 1 < len(text):
            text = text[:i] + text[i + 1] + text[i] + text[i + 2 :]
        elif kind in {"dup_word", "drop_word"}:
            words = text.split()
            if words:
                j = draw(st.integers(0, len(words) - 1))
                words = words[: j + 1] + words[j:] if kind == "dup_word" else words[:j] + words[j + 1 :]
                text = " ".join(words)
        elif kind == "case":
            text = text.upper()
    return text


@SETTINGS
@given(mangled())
def test_mangled_corpus_sentences_give_a_request_or_not_understood(
    dinner_lexicon: Lexicon, text: str
) -> None:
    _outcome(text, dinner_lexicon)


@SETTINGS
@given(st.lists(mangled(), min_size=1, max_size=4))
def test_a_dialogue_of_mangled_sentences_never_breaks_the_context(
    dinner_lexicon: Lexicon, texts: list[str]
) -> None:
    parser = RequestParser(dinner_lexicon)
    for text in texts:
        with contextlib.suppress(NotUnderstood):
            parser.parse(text)


def test_a_very_long_utterance_is_refused_at_once(dinner_lexicon: Lexicon) -> None:
    try:
        parse_request("bring me the juice " * 500, dinner_lexicon)
    except NotUnderstood as exc:
        assert "at most" in str(exc)
    else:
        raise AssertionError("a 9,500-character utterance was accepted")
