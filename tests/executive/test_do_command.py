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
