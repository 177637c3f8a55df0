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
            "--no-replace",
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


SALAD = (
    "(and (contains salad_bowl can_of_corn) (contains salad_bowl cooking_oil_bottle) (mixed salad_bowl)"
    " (not (open fridge_door)))"
)


def test_plan_runs_the_replacement_manager_first(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Never-seen corn and oil: hypotheses are placed and listed, and the plan uses them."""
    args = ["plan", "--goal", SALAD, "--afford", "can_of_corn=pour", "--memory", str(memory_home)]
    code, out, _ = run([*args, "--json"], capsys)
    body = json.loads(out)
    assert code == 0 and body["status"] == "solved"
    made = {h["name"]: h for h in body["hypotheses"]}
    assert set(made) == {"can_of_corn", "cooking_oil_bottle"}
    assert {r["kind"] for r in body["replacements"]} == {"hypothesis"}
    grasped = {s["args"][2] for s in body["steps"] if s["operator"] == "grasp"}
    assert {"can_of_corn", "cooking_oil_bottle", "whisk"} <= grasped
    ops = [s["operator"] for s in body["steps"]]
    assert ops.index("stir") > max(
        i for i, op in enumerate(ops) if op == "pour"
    )  # stirred after the last pour
    code, out, _ = run(args, capsys)
    assert code == 0
    assert "hypothesis: can_of_corn (can_of_corn) at " in out and "replaced: cooking_oil_bottle ->" in out
    assert out.index("hypothesis:") < out.index("status: solved")


def test_plan_without_replacement_names_the_missing_instances(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(["plan", "--goal", SALAD, "--no-replace", "--memory", str(memory_home)], capsys)
    assert code == 1 and "no instance of can_of_corn" in out and "hypothesis:" not in out


def test_plan_replaces_a_class_word_by_an_instance(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(
        ["plan", "--goal", "(inHand beverage human_hand)", "--memory", str(memory_home)], capsys
    )
    assert code == 0
    line = next(x for x in out.splitlines() if x.startswith("replaced: beverage -> "))
    drink = line.split("-> ")[1].split(" ")[0]
    assert f"goal: (inHand {drink} human_hand)" in out
    assert "human human_hand dining_table)" in out.splitlines()[-2]  # handed over where the person is


def test_plan_without_any_replacement_reports_unsolvable(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(
        ["plan", "--goal", "(objectAt chair dining_table)", "--memory", str(memory_home)], capsys
    )
    assert code == 1 and "status: unsolvable" in out and "found no replacement for 'chair'" in out


def test_plan_takes_a_sentence(memory_home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(
        [
            "plan",
            "fetch the salad bowl and place it on the sideboard",
            "--json",
            "--memory",
            str(memory_home),
        ],
        capsys,
    )
    body = json.loads(out)
    assert code == 0 and body["goal"] == "(objectAt salad_bowl sideboard)"
    assert body["plan"][-1].endswith("salad_bowl sideboard)") and not any(
        "handover" in s for s in body["plan"]
    )


def test_plan_needs_exactly_one_goal(memory_home: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(
        ["plan", "fetch the bowl", "--goal", "(objectAt salad_bowl sideboard)", "--memory", str(memory_home)],
        capsys,
    )
    assert code == 2 and "exactly one" in err


def test_dump_domain_holds_the_hypotheses_and_lists_them(
    memory_home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "out"
    code, out, _ = run(
        ["dump-domain", "--goal", SALAD, "--out", str(out_dir), "--memory", str(memory_home)], capsys
    )
    assert code == 0
    lines = out.splitlines()
    assert lines[:2] == [str(out_dir / "domain.pddl"), str(out_dir / "problem.pddl")]
    assert any(x.startswith("hypothesis: can_of_corn ") for x in lines)
    problem = (out_dir / "problem.pddl").read_text()
    assert "can_of_corn" in problem and "cooking_oil_bottle" in problem
    code, out, _ = run(
        ["dump-domain", "--goal", SALAD, "--no-replace", "--out", str(out_dir), "--memory", str(memory_home)],
        capsys,
    )
    assert code == 2 and out == ""  # without hypotheses the goal names classes with no instance
