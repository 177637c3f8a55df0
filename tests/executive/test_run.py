"""``taskexec run`` in process, on the real loop: memory, planner, OAC skills on the MuJoCo robot.

The verdicts come from the simulator's ground truth in the report's ``world``, never from
the robot's memory.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from executive.cli import main
from executive.report import REPORT_FIELDS
from sim.ground_truth import ground_truth


def run_json(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, dict]:
    code = main(["run", *args, "--json"])
    out = capsys.readouterr().out
    return code, json.loads(out)


@pytest.mark.parametrize(
    "args, message",
    [
        (["put the bowl on the sideboard", "--goal", "(objectAt salad_bowl sideboard)"], "exactly one of"),
        (["--goal", "(objectAt salad_bowl"], "never closed"),
        (["--goal", "(objectAt salad_bowl sideboard)", "--max-replans", "-1"], "--max-replans"),
        (
            ["--goal", "(objectAt salad_bowl sideboard)", "--inject", "earthquake@3"],
            "unknown fault 'earthquake'",
        ),
        (["--goal", "(objectAt salad_bowl sideboard)", "--yes", "--no"], "not allowed with"),
    ],
)
def test_bad_input_is_one_line_and_status_2(memory_home: Path, capsys, args, message) -> None:
    assert main(["run", *args, "--memory", str(memory_home)]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


@pytest.mark.slow
def test_goal_expression_reaches_the_goal_by_ground_truth(memory_home: Path, capsys) -> None:
    code, report = run_json(capsys, "--goal", "(objectAt salad_bowl sideboard)", "--memory", str(memory_home))
    assert tuple(report) == REPORT_FIELDS
    bowl = report["world"]["objects"]["salad_bowl"]
    assert code == 0 and report["success"], report["failure_reason"]
    assert bowl["on"] == "sideboard" and bowl["held_by"] is None
    actions = [s["action"].split()[0].strip("(") for s in report["steps"] if s["outcome"] == "success"]
    assert "grasp" in actions and "place" in actions
    assert all(s["sim_seconds"] >= 0 for s in report["steps"])
    assert report["timings"]["execution"] > 0 and report["plans"][0]["steps"]


@pytest.mark.slow
def test_removed_object_stops_within_the_bound_with_a_reason(memory_home: Path, capsys) -> None:
    code, report = run_json(
        capsys,
        "--goal",
        "(objectAt green_cup dining_table)",
        "--inject",
        "remove_object:object=green_cup@0",
        "--max-replans",
        "3",
        "--memory",
        str(memory_home),
    )
    assert code == 1 and not report["success"]
    assert len(report["replans"]) <= 3
    assert "green cup" in report["failure_reason"] or "green_cup" in report["failure_reason"]
    assert report["world"]["objects"]["green_cup"]["on"] != "dining_table"


@pytest.mark.slow
def test_sentence_with_out_writes_pictures_timeline_and_report(
    memory_home: Path, tmp_path: Path, capsys
) -> None:
    out = tmp_path / "out"
    code = main(
        ["run", "put the salad bowl on the sideboard", "--memory", str(memory_home), "--out", str(out)]
    )
    printed = capsys.readouterr().out
    assert "(objectAt salad_bowl sideboard)" in printed
    for name in ("before_scene.png", "after_scene.png", "timeline.png", "report.json"):
        assert (out / name).stat().st_size > 1000 or name == "report.json"
    report = json.loads((out / "report.json").read_text())
    assert code == (0 if report["success"] else 1)
    assert report["world"]["objects"]["salad_bowl"]["on"] == (
        "sideboard" if report["success"] else report["world"]["objects"]["salad_bowl"]["on"]
    )


@pytest.mark.slow
def test_stop_during_a_step_leaves_the_robot_standing(memory_home: Path) -> None:
    import threading

    from executive.monitor import StepStarted
    from executive.monitor.robot_session import RobotSession
    from knowledge.memory import RobotMemory
    from knowledge.scenario import load_scenario

    memory = RobotMemory.open(memory_home, load_scenario("dinner"))
    session = RobotSession(memory, seed=0, yes=True)
    try:

        def on_event(event: object) -> None:
            if isinstance(event, StepStarted) and event.index == 0:
                threading.Timer(0.3, session.monitor.stop).start()

        session.monitor.subscribe(on_event)
        result = session.request("(objectAt salad_bowl sideboard)")
        assert result.stopped and not result.success
        assert result.steps[-1].outcome.value == "stopped"
        assert "stopped by the person" in (result.failure_reason or "")
        before = ground_truth(session.robot.world).robot_pose
        session.robot.wait(1.0)
        after = ground_truth(session.robot.world).robot_pose
        assert max(abs(a - b) for a, b in zip(before, after, strict=True)) < 0.01
    finally:
        session.close()
        memory.close()


@pytest.mark.slow
def test_hand_over_to_the_person_by_ground_truth(memory_home: Path, tmp_path: Path, capsys) -> None:
    """Judged over three seeds, two of which must hand the cup over: on seed 0 the person's
    rising palm strikes a finger and knocks the cup out of the grip (known limit, docs/skills.md),
    and a single seed's contact outcome is not the capability."""
    import shutil

    handed = []
    for seed in (0, 1, 2):
        home = tmp_path / f"home-{seed}"
        shutil.copytree(memory_home, home)
        code, report = run_json(
            capsys, "--goal", "(inHand green_cup human_hand)", "--memory", str(home), "--seed", str(seed)
        )
        if code == 0 and report["success"]:
            assert report["world"]["objects"]["green_cup"]["held_by"] == "human_hand"
            assert [s["outcome"] for s in report["steps"]][-1] == "success"
            assert report["steps"][-1]["action"].startswith("(handover robot")
            handed.append(seed)
    assert len(handed) >= 2, handed


def test_setting_the_table_is_refused_at_once_naming_the_missing_plate_grasps(
    memory_home: Path, capsys
) -> None:
    """No hand of this robot can grasp a dinner plate: the request is answered when planning,
    with that reason, and nothing is executed."""
    code, report = run_json(capsys, "set the table for two people", "--yes", "--memory", str(memory_home))
    assert code == 1 and not report["success"]
    assert report["plans"] == [] and report["steps"] == []
    assert report["timings"]["execution"] == 0
    reason = report["failure_reason"]
    assert "(graspable plate_1 left_hand) or (graspable plate_1 right_hand)" in reason
    assert "(graspable plate_2 left_hand) or (graspable plate_2 right_hand)" in reason
    assert all(o["on"] != "placesetting_1" for o in report["world"]["objects"].values())


def test_a_bug_in_a_skill_ends_the_run_as_a_failure_inside_taskexec(
    memory_home: Path, capsys, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Status 1 with the exception named, not a failed step the recovery ladder retries."""
    from skills import move_platform

    def buggy(self, ctx, robot):  # type: ignore[no-untyped-def]
        return ctx.no_such_attribute

    monkeypatch.setattr(move_platform.PlanPath, "act", buggy)
    code = main(["run", "--goal", "(objectAt salad_bowl sideboard)", "--memory", str(memory_home)])
    err = capsys.readouterr().err
    assert code == 1
    assert "internal error: SkillCrashed: skill chart 'OACExecutor' stopped on a bug: (move robot" in err
    assert "raised AttributeError" in err and "Traceback" not in err
