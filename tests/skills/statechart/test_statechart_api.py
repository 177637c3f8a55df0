"""The engine's public surface, its independence from the rest of taskexec, and inspection."""

from __future__ import annotations

import ast
import io
import json
import logging
from pathlib import Path

import pytest

import skills.statechart as sc
from skills.statechart.builder import ChartBuilder, constant, from_event, param

PACKAGE = Path(sc.__file__).parent


def test_every_public_name_resolves() -> None:
    missing = [n for n in sc.__all__ if not hasattr(sc, n)]
    assert not missing
    assert len(sc.__all__) == len(set(sc.__all__))


def test_the_engine_imports_nothing_of_taskexec_but_the_root_error_and_the_text_reader() -> None:
    offenders = []
    for path in PACKAGE.glob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for name in names:
                top = name.split(".")[0]
                # the root error, and the one reader of a person's text files (UTF-8, size and
                # YAML alias limits), which imports nothing of taskexec but the root error either
                if top in {"domains", "sim", "executive"} or (
                    top == "knowledge" and name not in ("knowledge.errors", "knowledge.textfile")
                ):
                    offenders.append(f"{path.name}: {name}")
                if top == "skills" and not name.startswith("skills.statechart"):
                    offenders.append(f"{path.name}: {name}")
    assert not offenders


def chart():  # type: ignore[no-untyped-def]
    b = ChartBuilder("I")
    r = b.state("I", inputs=[param("who", "entity")], locals=[param("n", "int", default=3)])
    r.substate("A", "S").substate("B", "S").initial("A", [constant(1, "k")])
    r.transition("A", "next", "B", [from_event("k", "k")])
    b.state("S", inputs=[param("k", "int", default=0)])
    return b.build()


def test_snapshot_shows_the_active_state_at_each_level_with_its_parameters() -> None:
    it = sc.Interpreter(chart()).start({"who": "robot"})
    snap = it.snapshot()
    assert snap.configuration == ("I", "I/A")
    assert dict(snap.get("I").inputs) == {"who": "robot"} and dict(snap.get("I").locals) == {"n": 3}
    assert dict(snap.get("I/A").inputs) == {"k": 1}
    with pytest.raises(KeyError, match="active: I, I/A"):
        snap.get("I/B")
    it.context("I").local["n"] = 9
    assert snap.get("I").locals["n"] == 3  # a snapshot is a copy


def test_trace_records_time_event_source_destination_and_mapped_parameters() -> None:
    clock = sc.SimulatedClock(start=10.0)
    stream = io.StringIO()
    it = sc.Interpreter(chart(), clock=clock)
    it.attach(sc.JsonLinesTrace(stream))
    it.start({"who": "robot"})
    clock.advance(0.5)
    it.send("next", {"k": 7})
    records = sc.read_trace(stream.getvalue().splitlines())
    taken = [r for r in records if r["kind"] == "transition_taken"]
    assert taken == [
        {
            "kind": "transition_taken",
            "time": 10.5,
            "event": "next",
            "source": "I/A",
            "target": "I/B",
            "parameters": {"k": 7},
            "payload": {"k": 7},
        }
    ]
    assert all(json.dumps(r) for r in records)


def test_transitions_are_logged_through_logging(caplog: pytest.LogCaptureFixture) -> None:
    it = sc.Interpreter(chart())
    it.attach(sc.LoggingListener(logging.getLogger("test.statechart")))
    it.start({"who": "robot"})
    with caplog.at_level(logging.INFO, logger="test.statechart"):
        it.send("next", {"k": 2})
    assert any("I/A --next--> I/B" in r.getMessage() for r in caplog.records)
