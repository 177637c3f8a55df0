"""``taskexec do``: one operator, no planning, outcome and ground truth printed."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from executive.cli import main


def test_do_grasp_prints_the_outcome_and_the_ground_truth(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(
        [
            "do",
            "grasp",
            "robot",
            "left_hand",
            "green_cup",
            "sideboard",
            "--memory",
            str(memory_home),
            "--json",
        ]
    )
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"] is True
    assert out["steps"][0]["outcome"] == "Success"
    assert out["world"]["objects"]["green_cup"]["held_by"] == "left_hand"


def test_do_with_a_bad_operator_is_a_usage_error(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert (
        main(["do", "grab", "robot", "left_hand", "green_cup", "sideboard", "--memory", str(memory_home)])
        == 2
    )
    assert "grasp" in capsys.readouterr().err
    assert main(["do", "move", "robot", "sideboard", "--memory", str(memory_home)]) == 2


def _longterm(home: Path) -> tuple[list[tuple[object, ...]], list[tuple[object, ...]]]:
    """Every row of the operator library and of the experiments, from the database file."""
    import sqlite3

    with sqlite3.connect(home / "longterm.sqlite3") as db:
        tables = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")]
        rows = {t: sorted(db.execute(f"SELECT * FROM {t}").fetchall(), key=repr) for t in tables}
    ops = [r for t, rs in rows.items() if "operator" in t for r in rs]
    exps = [r for t, rs in rows.items() if "experiment" in t for r in rs]
    return ops, exps


@pytest.mark.parametrize(
    ("call", "says"),
    [
        (["grasp", "robot", "left_hand", "green_cup", "counter"], "(objectAt green_cup counter) does not"),
        (["move", "human", "dining_table", "sideboard"], "(robotAt human dining_table) does not hold"),
        (["grasp", "robot", "left_hand", "green_cupx", "sideboard"], "did you mean 'green_cup'"),
    ],
)
def test_a_step_memory_says_cannot_start_is_refused_and_recorded_nowhere(
    call: list[str], says: str, memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """These ran: the grasp "from the counter" took the cup from the sideboard and reported
    Success, the move of the person reported Success with nothing moved, the unknown cup
    exited 1 after a simulated attempt; each wrote an experiment."""
    assert main(["memory", "show", "--memory", str(memory_home)]) == 0  # the databases exist
    before = _longterm(memory_home)
    capsys.readouterr()
    assert main(["do", *call, "--memory", str(memory_home)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("taskexec do: error:") and says in err[0], err
    assert _longterm(memory_home) == before


def test_a_later_step_memory_says_cannot_start_ends_the_call_after_reporting_the_ones_run(
    memory_home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The grasp runs; the place at the counter cannot start from the sideboard (the robot
    is not where it reaches the counter): status 1, the grasp still reported."""
    before = "grasp robot left_hand green_cup sideboard"
    args = ["do", "place", "robot", "left_hand", "green_cup", "counter", "--before", before]
    assert main([*args, "--memory", str(memory_home), "--json"]) == 1
    out = capsys.readouterr()
    body = json.loads(out.out)
    assert body["success"] is False and [s["outcome"] for s in body["steps"]] == ["Success"]
    assert "(place robot left_hand green_cup counter) cannot start" in out.err
