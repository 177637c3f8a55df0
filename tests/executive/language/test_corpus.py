"""The sentence corpus (corpus.yaml) against the dinner scenario's memory."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pytest
import yaml

from executive.language import Lexicon, NotUnderstood, NounKind, Request, parse_request
from executive.language.vocabulary import GENERIC_NOUNS

CORPUS_PATH = Path(__file__).parent / "corpus.yaml"
CORPUS: list[dict[str, Any]] = yaml.safe_load(CORPUS_PATH.read_text(encoding="utf-8"))


def test_corpus_has_at_least_150_understood_sentences() -> None:
    understood = [e for e in CORPUS if not e.get("error")]
    assert len(understood) >= 150
    intents = {e["intent"] for e in understood}
    assert {
        "bring",
        "put",
        "set_table",
        "make_salad",
        "clean",
        "open",
        "close",
        "direct",
        "sequence",
        "tell",
        "answer",
        "stop",
    } <= intents


def _scenario_classes() -> dict[str, str]:
    from knowledge.scenario import load_scenario

    scenario = load_scenario("dinner")
    classes = {b.name: b.class_name for b in scenario.beliefs.objects}
    classes.update({loc.name: loc.class_name for loc in scenario.world.locations})
    return classes


def _var_base(class_name: str) -> str:
    return "".join(ch for ch in class_name.split("_")[0] if ch.isalnum())


def _expand(template: str, classes: dict[str, str]) -> str:
    text = re.sub(r"\{var:([a-z0-9_]+)\}", lambda m: _var_base(classes[m.group(1)]), template)
    return re.sub(r"\{class:([a-z0-9_]+)\}", lambda m: classes[m.group(1)], text)


_NAMED: dict[str, frozenset[str]] = {}


def _classes_named_by(word: str, ontology: Any) -> frozenset[str]:
    """Classes the ontology names by ``word`` (name, label, synonym) or as "... of WORD"."""
    if word in _NAMED:
        return _NAMED[word]
    found = set(ontology.classes_for_word(word))
    suffix = f" of {word}"
    for name in ontology.class_names():
        if any(label.endswith(suffix) for label in ontology.labels(name)):
            found.add(name)
    _NAMED[word] = frozenset(found)
    return _NAMED[word]


def _normalise(text: str, request: Request, lexicon: Lexicon) -> str:
    """Write each class pass-through symbol of ``request`` as ``{word:TEXT}``, after checking it."""
    assert lexicon.ontology is not None
    for noun in request.nouns:
        if noun.kind is not NounKind.CLASS or noun.text.split()[0] in GENERIC_NOUNS:  # "something to drink"
            continue
        head = noun.text.split()[-1]
        allowed = _classes_named_by(head, lexicon.ontology) | _classes_named_by(
            head.rstrip("s"), lexicon.ontology
        )
        assert noun.symbol in allowed, f"{noun.symbol!r} is not a class named by {head!r}: {sorted(allowed)}"
        if len(noun.text.split()) == 1:  # "corn": memory has no instance; "yellow cup": none that is yellow
            assert all(e.class_name != noun.symbol for e in lexicon.entities.values()), noun.symbol
        text = re.sub(rf"(?<![\w?]){re.escape(noun.symbol)}(?!\w)", f"{{word:{noun.text}}}", text)
    return text


def _command_text(request: Request) -> list[str]:
    return [
        f"{c.operator}({', '.join(f'{k}={v}' for k, v in c.arguments if v is not None)})"
        for c in request.commands
    ]


def _update_text(request: Request) -> list[str]:
    out = []
    for u in request.memory_updates:
        sign = "" if u.value else "not "
        out.append(
            f"{sign}{u.subject} at {u.location}"
            if u.kind == "location"
            else f"{sign}({u.predicate} {' '.join(u.args)})"
        )
    return out


@pytest.mark.parametrize("entry", CORPUS, ids=[f"{i:03d}:{e['text'][:40]}" for i, e in enumerate(CORPUS)])
def test_corpus_sentence(entry: dict[str, Any], dinner_lexicon: Lexicon) -> None:
    text = entry["text"]
    if entry.get("error"):
        with pytest.raises(NotUnderstood) as info:
            parse_request(text, dinner_lexicon)
        assert info.value.example, "a NotUnderstood names a sentence that would work"
        parse_request(info.value.example, dinner_lexicon)  # ... and that sentence does work
        return
    classes = _scenario_classes()
    request = parse_request(text, dinner_lexicon)

    def norm(s: str) -> str:
        return _normalise(s, request, dinner_lexicon)

    def exp(s: str) -> str:
        return _expand(s, classes)

    assert request.intent.value == entry["intent"]
    assert (norm(request.goal) if request.goal else None) == (exp(entry["goal"]) if "goal" in entry else None)
    assert [norm(c) for c in _command_text(request)] == [exp(c) for c in entry.get("commands", [])]
    assert [norm(u) for u in _update_text(request)] == [exp(u) for u in entry.get("updates", [])]
    answer = None
    if request.answer is not None:
        answer = request.answer.kind + (
            f" {request.answer.replacement.symbol}" if request.answer.replacement else ""
        )
    assert answer == entry.get("answer")
    assert len(request.questions) == entry.get("questions", 0)
    assert [norm(u) for u in request.unresolved] == [exp(u) for u in entry.get("unresolved", [])]
    expected_affordances = {exp(k): v for k, v in entry.get("affordances", {}).items()}
    for symbol, affordance in request.affordances:
        key = norm(symbol)
        if key.startswith("{word:") and key not in expected_affordances:
            # not said in the sentence: the class's own, which depends on the ontology's version
            lineage = dinner_lexicon.lineage(symbol)
            assert affordance == ("drink" if "beverage" in lineage else "eat"), (symbol, affordance)
            continue
        assert expected_affordances.pop(key, None) == affordance, (symbol, affordance)
    assert expected_affordances == {}
    assert dict(request.corrections) == entry.get("corrections", {})
    assert list(request.unknown_words) == entry.get("unknown", [])
    assert request.certain is entry.get("certain", True)
