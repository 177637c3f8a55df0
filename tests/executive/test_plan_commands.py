"""``taskexec plan`` and ``taskexec dump-domain``, run in process."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from executive.cli import main


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_plan_prints_steps_status_and_timings(memory_home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        ["plan", "--goal", "(objectAt salad_bowl sideboard)", "--memory", str(memory_home)], capsys
    )
    assert code == 0
    assert out.splitlines()[0] == "status: solved"
    assert "1. (move robot sideboard counter)" in out
    assert "planner:" in out and "total" in out


@pytest.mark.parametrize("planner", ["fast-downward", "pyperplan"])
def test_plan_json_with_each_planner(
    memory_home: Path, capsys: pytest.CaptureFixture[str], planner: str
) -> None:
    code, out, _ = run(
        [
            "plan",
            "--goal",
            "(objectAt salad_bowl dining_table)",
            "--planner",
            planner,
            "--json",
            "--memory",
            str(memory_home),
        ],
        capsys,
    )
    body = json.loads(out)
    assert code == 0 and body["status"] == "solved" and body["planner"] == planner
    assert body["plan"][-1] == "(place robot " + body["steps"][-1]["args"][1] + " salad_bowl dining_table)"
    assert set(body["timings"]) >= {"generate", "planning", "total"}


def test_plan_unsolvable_prints_reason_and_exits_1(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(
        [
            "plan",
            "--goal",
            "(at-least 3 (?p - plate) (objectAt ?p dining_table))",
            "--memory",
            str(memory_home),
        ],
        capsys,
    )
    assert code == 1
    assert "status: unsolvable" in out
    assert "only plate_1 and plate_2 exist" in out


@pytest.mark.parametrize(
    ("goal", "words"),
    [
        ("(objectAt salad_bowl sideboard", "never closed"),
        ("(objAt salad_bowl sideboard)", "unknown predicate 'objAt'"),
        ("(objectAt salad_bowl sidebord)", "did you mean 'sideboard'"),
        ("(objectAt salad_bowl)", "takes 2 argument(s)"),
        ("(objectAt dining_table salad_bowl)", "must be a graspable"),
    ],
)
def test_bad_goal_is_one_line_and_exit_2(
    memory_home: Path, capsys: pytest.CaptureFixture[str], goal: str, words: str
) -> None:
    code, out, err = run(["plan", "--goal", goal, "--memory", str(memory_home)], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err and "Traceback" not in err


def test_plan_goal_file(memory_home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    goal = tmp_path / "g.yaml"
    goal.write_text("goal: |\n  (forall (?d - door) (not (open ?d)))\n")
    code, out, _ = run(["plan", "--goal-file", str(goal), "--memory", str(memory_home)], capsys)
    assert code == 0 and "status: solved" in out  # the door is closed already: the empty plan


def test_dump_domain_writes_files(
    memory_home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "out"
    code, out, _ = run(
        [
            "dump-domain",
            "--goal",
            "(objectAt salad_bowl sideboard)",
            "--out",
            str(out_dir),
            "--memory",
            str(memory_home),
        ],
        capsys,
    )
    assert code == 0
    assert out.split() == [str(out_dir / "domain.pddl"), str(out_dir / "problem.pddl")]
    assert "(:requirements" in (out_dir / "domain.pddl").read_text()


def test_dump_domain_needs_a_goal(
    memory_home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(["dump-domain", "--out", str(tmp_path), "--memory", str(memory_home)], capsys)
    assert code == 2 and "--goal" in err
