"""``taskexec parse "sentence" [--json]``."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from executive.cli import main


@pytest.fixture(scope="module")
def home(prior_store: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    from knowledge.prior.paths import PRIOR_STORE_NAME

    home = tmp_path_factory.mktemp("parse-command")
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    return home


def test_parse_prints_the_request_as_json_and_as_text(home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse", "--memory", str(home), "--json", "I'd like to drink some juice"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["intent"] == "bring"
    assert data["goal"] == "(inHand juice human_hand)"
    assert data["affordances"] == {"juice": "drink"}
    assert data["certain"] is True

    assert main(["parse", "--memory", str(home), "bring", "me", "the", "cup"]) == 0
    text = capsys.readouterr().out
    assert "intent: bring  (not certain" in text
    assert "question: Which cup do you mean" in text


def test_a_sentence_not_understood_exits_2_with_one_line(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["parse", "--memory", str(home), "put the green cup"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert "a sentence that works: 'put the green cup on the dining table'" in err[0]
