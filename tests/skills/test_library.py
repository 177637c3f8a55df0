"""run_chart's cancel event and failure reasons, with the recording robot (no MuJoCo)."""

from __future__ import annotations

import threading

import pytest

from knowledge.errors import UnknownEntity
from knowledge.memory import RobotMemory
from skills import move_platform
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


def test_a_bug_in_a_state_stops_the_skill_as_an_error_not_a_failure_to_recover(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    """An AttributeError in a state's act is no failure of the robot: the chart does not
    take the state's failure transition (Drive --failure--> Stop), it is stopped at once,
    the robot is halted, and the result names the state and the exception."""

    def buggy(self: move_platform.FollowPath, ctx: object, robot: object) -> str:
        return ctx.no_such_attribute  # type: ignore[attr-defined,no-any-return]

    monkeypatch.setattr(move_platform.FollowPath, "act", buggy)
    robot = RecordingRobot(fresh_memory)
    ext = skill_extensions()
    res = run_chart(robot, load_skill("MovePlatformToLandmark", ext), {"target": "counter"}, extensions=ext)
    assert res.outcome == "Aborted" and not res.success
    assert isinstance(res.exception, AttributeError)
    assert str(res.error).startswith("run of MovePlatformToLandmark/Drive raised AttributeError")
    assert "no_such_attribute" in res.reason
    assert "MovePlatformToLandmark/Stop" not in res.states  # the failure path was not taken
    assert robot.names()[-1] == "stop"  # halted


def test_an_expected_error_in_a_state_stays_its_failure_event_with_its_reason(
    fresh_memory: RobotMemory, monkeypatch: pytest.MonkeyPatch
) -> None:
    def lost(self: move_platform.FollowPath, ctx: object, robot: object) -> str:
        raise UnknownEntity("nowhere", "location", ("counter",))

    monkeypatch.setattr(move_platform.FollowPath, "act", lost)
    ext = skill_extensions()
    res = run_chart(
        RecordingRobot(fresh_memory),
        load_skill("MovePlatformToLandmark", ext),
        {"target": "counter"},
        extensions=ext,
    )
    assert res.outcome == "Failure" and res.exception is None
    assert "MovePlatformToLandmark/Stop" in res.states  # Drive --failure--> Stop, as the chart says
    assert res.reason.startswith("Drive: UnknownEntity: no location named 'nowhere' in memory")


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
