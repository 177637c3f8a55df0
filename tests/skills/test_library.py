"""run_chart's cancel event and failure reasons, with the recording robot (no MuJoCo)."""

from __future__ import annotations

import threading

import pytest

from knowledge.memory import RobotMemory
from skills.library import CANCELLED, load_skill, run_chart, skill_extensions
from tests.skills.recording_robot import RecordingRobot


class SlowRobot(RecordingRobot):
    """Every base motion takes real time, so that a cancel arrives while one runs."""

    def __init__(self, memory: RobotMemory, started: threading.Event) -> None:
        super().__init__(memory)
        self.started = started

    def move_base(self, x: float, y: float, yaw: float, *, speed: float, timeout: float):  # type: ignore[no-untyped-def]
        self.started.set()
        threading.Event().wait(0.3)
        return super().move_base(x, y, yaw, speed=speed, timeout=timeout)


def test_cancel_halts_the_chart_and_then_stops_the_robot(fresh_memory: RobotMemory) -> None:
    started, cancel = threading.Event(), threading.Event()
    robot = SlowRobot(fresh_memory, started)
    ext = skill_extensions()
    chart = load_skill("MovePlatformToLandmark", ext)
    threading.Thread(target=lambda: (started.wait(5.0), cancel.set()), daemon=True).start()
    res = run_chart(robot, chart, {"target": "dining_table"}, extensions=ext, cancel=cancel)
    assert res.outcome == CANCELLED and not res.success
    assert res.reason.startswith("cancelled")
    names = robot.names()
    assert names[-1] == "stop"  # told to stop after the motion in progress returned
    assert names.count("move_base") == 1  # the path's other segments were not driven


def test_a_finished_chart_is_not_cancelled(fresh_memory: RobotMemory) -> None:
    robot = RecordingRobot(fresh_memory)
    ext = skill_extensions()
    res = run_chart(
        robot,
        load_skill("MovePlatformToLandmark", ext),
        {"target": "counter"},
        extensions=ext,
        cancel=threading.Event(),
    )
    assert res.outcome == "Success" and res.reason == ""
    assert "stop" not in robot.names()


def test_failure_reason_names_the_first_cause_then_what_followed() -> None:
    from skills.runner import failure_reason
    from skills.statechart.behaviour import Note

    notes = [
        Note(1.0, "GraspObject/Verify", "Verify: corn is not in left_hand after the lift"),
        Note(2.0, "GraspObject/Withdraw", "Withdraw: left_hand did not reach its rest posture"),
        Note(3.0, "GraspObject/Withdraw", "Withdraw: left_hand did not reach its rest posture"),
    ]
    assert failure_reason(notes) == (
        "Verify: corn is not in left_hand after the lift; "
        "then Withdraw: left_hand did not reach its rest posture"
    )
    assert failure_reason([]) == ""


def test_a_skill_chart_is_read_once_until_a_chart_file_changes(monkeypatch: pytest.MonkeyPatch) -> None:
    """Kept between calls (GraspObject's YAML took 42 ms to read and validate), read
    again after an edit; a call with its own extensions always reads the file."""
    from skills import library

    first = load_skill("Pour")
    assert load_skill("Pour") is first
    assert load_skill("Pour", skill_extensions()) is not first
    monkeypatch.setattr(library, "_charts_stamp", lambda: (0,))  # as if a chart file changed
    edited = load_skill("Pour")
    assert edited is not first and edited.name == first.name
    assert load_skill("Pour") is edited
