"""``--responder``: who answers the simulated person's questions in ``run`` and ``demo``.

The request is for a soda, which the kitchen does not have: the replacement manager asks
the person whether the milk, then the orange juice, may stand in for it. With the
default responder the person answers from the scenario ("I don't know": declined); with
``--responder prompt`` the person at the terminal answers on stdin, and those answers
decide what the robot does.
"""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from executive.cli import main

SODA = "(objectAt soda fridge_shelf)"  # milk and juice stand on the fridge shelf already


def _run_json(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, dict, str]:
    code = main(["run", "--goal", SODA, "--json", *args])
    captured = capsys.readouterr()
    return code, json.loads(captured.out), captured.err


@pytest.mark.parametrize("verb", ["run", "demo"])
def test_an_unknown_responder_is_one_error_line_and_status_2(
    memory_home: Path, capsys: pytest.CaptureFixture[str], verb: str
) -> None:
    assert main([verb, "--responder", "oracle", "--memory", str(memory_home)]) == 2
    err = capsys.readouterr().err
    [line] = [x for x in err.splitlines() if "error" in x]
    assert "unknown responder 'oracle' (choose from knows, prompt, scripted)" in line
    assert "Traceback" not in err


@pytest.mark.slow
def test_prompt_answers_typed_on_stdin_reach_the_executive(
    memory_home: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO("no\nyes\n"))
    code, report, err = _run_json(capsys, "--responder", "prompt", "--memory", str(memory_home))
    assert [(q["kind"], q["answer"]) for q in report["questions"]] == [("confirm", False), ("confirm", True)]
    assert "milk" in report["questions"][0]["question"] and "juice" in report["questions"][1]["question"]
    assert code == 0 and report["success"] and report["goal"] == "(objectAt juice fridge_shelf)"
    assert err.count("the robot asks you: ") == 2 and "May I use the milk carton" in err


@pytest.mark.slow
def test_yes_still_answers_replacements_without_asking_the_prompt(
    memory_home: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(sys, "stdin", io.StringIO(""))
    code, report, err = _run_json(capsys, "--responder", "prompt", "--yes", "--memory", str(memory_home))
    assert code == 0 and report["goal"] == "(objectAt milk fridge_shelf)"
    assert "the robot asks you" not in err
    code, report, err = _run_json(capsys, "--memory", str(memory_home))  # the default: knows, asks nobody
    assert code == 1 and "declined by the person" in report["failure_reason"]
    assert "the robot asks you" not in err


@pytest.mark.slow
def test_the_console_script_reads_the_answers_from_a_piped_stdin(memory_home: Path) -> None:
    command = [sys.executable, "-m", "executive.cli", "run", "--goal", SODA, "--json"]
    proc = subprocess.run(
        [*command, "--responder", "prompt", "--memory", str(memory_home)],
        input="no\nno\n",
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")},
    )
    report = json.loads(proc.stdout)  # the questions went to stderr: stdout is the report alone
    assert proc.returncode == 1 and not report["success"]
    assert "rejected milk_carton (declined by the person)" in report["failure_reason"]
    assert proc.stderr.count("the robot asks you: ") == 2 and "Traceback" not in proc.stderr


@pytest.mark.slow
def test_demo_with_the_prompt_responder_lets_the_person_decide(
    dinner_memory, monkeypatch: pytest.MonkeyPatch
) -> None:  # type: ignore[no-untyped-def]
    from executive.commands.demo import SubTask, run_demo

    monkeypatch.setattr(sys, "stdin", io.StringIO("no\nyes\n"))
    body = run_demo(dinner_memory, tasks=(SubTask("a soda, please", SODA),), render=False, responder="prompt")
    [entry] = body["tasks"]
    assert body["success"] and entry["report"]["goal"] == "(objectAt juice fridge_shelf)"
    assert [q["answer"] for q in entry["report"]["questions"]] == [False, True]
