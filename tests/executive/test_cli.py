"""The command line in process: exit codes, one-line errors, JSON on stdout."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from executive.cli import main


def test_no_verb_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([]) == 2
    assert "COMMAND" in capsys.readouterr().err


def test_unknown_verb_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["frobnicate"]) == 2
    assert "invalid choice" in capsys.readouterr().err


def test_unknown_scenario_is_one_line_and_status_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["memory", "show", "--scenario", "diner", "--memory", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith("taskexec memory: error:") and "dinner" in err[0]


def test_bad_scenario_file_names_file_and_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("scenario: bad\nworld:\n  objects:\n    - {name: cup}\n", encoding="utf-8")
    assert main(["memory", "show", "--scenario", str(bad), "--memory", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:4" in err and "Traceback" not in err


def test_memory_show_json_lists_classes_instances_relations_graph(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["memory", "show", "--json", "--memory", str(memory_home)]) == 0
    data = json.loads(capsys.readouterr().out)
    names = {o["name"] for o in data["instances"]}
    assert "green_cup" in names and "corn" not in names
    cup_class = next(o["class"] for o in data["instances"] if o["name"] == "green_cup")
    cls = next(c for c in data["classes"]["classes"] if c["name"] == cup_class)
    assert "graspable" in cls["ancestors"] and "container" in cls["ancestors"]
    assert data["classes"]["count"] >= 2000
    assert {"predicate": "open", "args": ["fridge_door"], "value": False}.items() <= data["relations"][
        0
    ].items()
    nodes = {n["name"]: n for n in data["navigation"]["nodes"]}
    assert nodes["fridge_shelf"]["landmark"] == "fridge" and nodes["sideboard"]["type"] == "landmark"
    assert data["navigation"]["edges"]
    assert {op["name"] for op in data["longterm"]["operators"]} >= {"move", "grasp", "place", "pour"}
    assert data["longterm"]["observations"] > 0


def test_console_script_exits_2_without_traceback(tmp_path: Path) -> None:
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "executive.cli",
            "memory",
            "show",
            "--scenario",
            "nowhere.yaml",
            "--memory",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and "no such scenario file" in proc.stderr


def test_memory_export_and_query(
    memory_home: Path, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    out = tmp_path / "memory.ttl"
    assert (
        main(["memory", "export", "--format", "turtle", "--out", str(out), "--memory", str(memory_home)]) == 0
    )
    assert "object:green_cup" in out.read_text(encoding="utf-8")
    sparql = "PREFIX m: <https://taskexec.dev/memory#> SELECT ?o WHERE { ?o m:existence ?e } ORDER BY ?o"
    assert main(["memory", "query", sparql, "--json", "--memory", str(memory_home)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert any(r["o"].endswith("/green_cup") for r in rows)
    assert main(["memory", "query", "SELEC nothing", "--memory", str(memory_home)]) == 2
    assert "SPARQL" in capsys.readouterr().err
