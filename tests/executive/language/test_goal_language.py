"""Every goal of the corpus is valid in the goal language of domains/ against the dinner memory.

A goal whose nouns are all in memory builds a planning model; one that names classes
without instances fails with exactly those classes (``NoInstance``: the replacement
manager's input); an unknown noun is an unknown constant.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from executive.language import Lexicon, NotUnderstood, NounKind, parse_request

CORPUS = yaml.safe_load((Path(__file__).parent / "corpus.yaml").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def domain_inputs(language_memory: Any) -> Any:
    from domains.generate import inputs_from_memory

    return inputs_from_memory(language_memory)


def test_every_corpus_goal_builds_a_model_or_names_its_missing_classes(
    dinner_lexicon: Lexicon, domain_inputs: Any
) -> None:
    from domains.errors import NoInstance, UnknownConstant
    from domains.generate import build_model
    from domains.goal import parse_formula

    checked = 0
    for entry in CORPUS:
        try:
            request = parse_request(entry["text"], dinner_lexicon)
        except NotUnderstood:
            continue
        for clause in request.clauses:
            if clause.goal is None:
                continue
            parse_formula(clause.goal, source=entry["text"])
            classes = {n.symbol for n in clause.nouns if n.kind is NounKind.CLASS}
            unknown = {n.symbol for n in clause.nouns if n.kind is NounKind.UNKNOWN}
            try:
                build_model(domain_inputs, clause.goal, source=entry["text"])
            except NoInstance as exc:
                assert set(exc.names) == classes, entry["text"]
            except UnknownConstant:
                assert unknown, entry["text"]
            else:
                assert not classes and not unknown, entry["text"]
            checked += 1
    assert checked >= 100
