"""``taskexec demo`` end to end on the real loop: five sub-tasks, pictures, timeline, reports."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from executive.cli import main
from executive.commands.demo import DINNER_TASKS
from executive.report import REPORT_FIELDS, judge_goal


@pytest.mark.slow
@pytest.mark.scenario
def test_demo_runs_the_five_subtasks_and_writes_its_outputs(
    memory_home: Path, tmp_path: Path, capsys
) -> None:
    out = tmp_path / "demo"
    code = main(["demo", "--out", str(out), "--memory", str(memory_home)])
    printed = capsys.readouterr().out
    body = json.loads((out / "demo.json").read_text())
    assert [t["task"] for t in body["tasks"]] == [t.title for t in DINNER_TASKS]
    for name in ("before_scene.png", "after_scene.png", "timeline.png"):
        assert (out / name).stat().st_size > 10_000, name
    for entry in body["tasks"]:
        report = entry["report"]
        assert tuple(report) == REPORT_FIELDS
        if report["success"]:  # the simulator agrees at the end of that sub-task
            assert judge_goal(report["goal"], report["world"]).holds
        else:
            assert report["failure_reason"], entry["task"]
            assert report["failure_reason"] in printed  # said in the output
    reached = {t["task"]: t["report"]["success"] for t in body["tasks"]}
    others = [t.title for k, t in enumerate(DINNER_TASKS) if k != 3]
    assert all(reached[t] for t in others), {t: r for t, r in reached.items() if not r}
    if not reached[DINNER_TASKS[3].title]:
        assert "chair" in body["tasks"][3]["report"]["failure_reason"]
    bowl = body["tasks"][2]["report"]["world"]["objects"]["salad_bowl"]
    assert bowl["on"] == "dining_table" and set(bowl["contains"]) >= {"corn", "oil"}
    assert (
        body["tasks"][4]["report"]["world"]["objects"][body["tasks"][4]["report"]["goal"].split()[1]][
            "held_by"
        ]
        == "human_hand"
    )
    assert code == (0 if body["success"] else 1)
