"""run_chart's cancel event and failure reasons, with the recording robot (no MuJoCo)."""

from __future__ import annotations

import threading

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
    from skills.oac import failure_reason
    from skills.statechart.interpreter import Note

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
