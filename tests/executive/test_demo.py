"""``taskexec demo`` end to end on the real loop: five sub-tasks, pictures, timeline, reports.

The demo runs once per module (about half a minute); the tests read what it wrote.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path
from typing import Any

import pytest

from executive.cli import main
from executive.commands.demo import DINNER_TASKS
from executive.report import REPORT_FIELDS, judge_goal

pytestmark = [pytest.mark.slow, pytest.mark.scenario]


@pytest.fixture(scope="module")
def demo(prior_store: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    from knowledge.prior.paths import PRIOR_STORE_NAME

    home = tmp_path_factory.mktemp("demo-memory")
    shutil.copy2(prior_store / PRIOR_STORE_NAME, home / PRIOR_STORE_NAME)
    out = tmp_path_factory.mktemp("demo-out")
    code = main(["demo", "--out", str(out), "--memory", str(home)])
    body = json.loads((out / "demo.json").read_text())
    return {"code": code, "body": body, "out": out}


def test_demo_writes_pictures_timeline_and_one_report_per_subtask(demo: dict[str, Any]) -> None:
    out, body = demo["out"], demo["body"]
    for name in ("before_scene.png", "after_scene.png", "timeline.png"):
        assert (out / name).stat().st_size > 10_000, name
    assert [t["task"] for t in body["tasks"]] == [t.title for t in DINNER_TASKS]
    assert demo["code"] == (0 if body["success"] else 1)
    for entry in body["tasks"]:
        report = entry["report"]
        assert tuple(report) == REPORT_FIELDS
        assert len(report["replans"]) <= 5
        if report["success"]:  # the simulator agreed at the end of that sub-task
            assert judge_goal(report["goal"], report["world"]).holds
        else:
            assert report["failure_reason"], entry["task"]


def test_the_chair_is_reported_as_impossible(demo: dict[str, Any]) -> None:
    chair = demo["body"]["tasks"][3]
    assert not chair["report"]["success"]
    assert "chair" in chair["report"]["failure_reason"]
    assert "cannot move the chair" in chair["note"]


def test_the_other_four_subtasks_reach_their_goals(demo: dict[str, Any]) -> None:
    """Seed 0, the README's run. The planner's answer depends only on the problem (pyperplan
    stops at a counted work budget), so the run is the same each time on this machine. Not
    every seed gets there: on seed 4 of 0-6 the hand coming down onto the bowl's rim on the
    sideboard ends 6 cm off, five times (docs/BENCHMARKS.md)."""
    tasks = demo["body"]["tasks"]
    assert all(t["report"]["success"] for k, t in enumerate(tasks) if k != 3), [
        (t["task"], t["report"]["failure_reason"]) for t in tasks if not t["report"]["success"]
    ]
    bowl = tasks[2]["report"]["world"]["objects"]["salad_bowl"]
    assert bowl["on"] == "dining_table" and set(bowl["contains"]) >= {"corn", "oil"}
