"""``taskexec session``'s dialogue: requests, answers to the robot's questions, stop, quit.

The robot here is the monitor over the set-of-facts fakes (the real loop is covered by
test_run.py and tests/scenarios); what is tested is the conversation around it.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import Any

import pytest

from executive.commands.session import ConsoleResponder, Conversation, run_conversation
from executive.monitor import Execution, StepOutcome, TaskMonitor
from executive.replacement import Question
from executive.report import build_report
from tests.executive.monitor.fakes import BfsPlanner, FakeState, FakeWorld, ScriptedExecutor, kitchen_actions


@dataclass
class FakeSession:
    monitor: TaskMonitor
    memory: Any = None
    results: list[Any] = field(default_factory=list)

    def request(self, goal, affordances=None):
        result = self.monitor.run(goal, affordances=affordances)
        self.results.append(result)
        return result

    def report(self, result):
        return build_report(result, None)


def conversation(script=None):
    world = FakeWorld({"(robotAt robot a)", "(objectAt cup b)", "(handEmpty hand)"}, kitchen_actions())
    executor = ScriptedExecutor(world, script)
    monitor = TaskMonitor(planner=BfsPlanner(world), executor=executor, state=FakeState(world))
    lines: list[str] = []
    responder = ConsoleResponder(lines.append, timeout=5.0)
    return Conversation(FakeSession(monitor), responder, lines.append), lines, world, executor


def test_a_goal_expression_is_executed_and_progress_is_shown():
    conv, lines, world, _ = conversation()
    assert conv.handle("(objectAt cup c)")
    conv.wait(10)
    assert "(objectAt cup c)" in world.facts
    assert any(line.startswith("plan 4 steps") for line in lines)
    assert any("[success] (place robot hand cup c)" in line for line in lines)
    assert lines[-1] == "done: goal reached" and conv.reports[-1]["success"]


def test_stop_while_working_stops_the_robot():
    started, release = threading.Event(), threading.Event()

    def slow():
        started.set()
        release.wait(5)
        return Execution(StepOutcome.STOPPED, 1.0, "stopped") if conv.session.monitor.stop_requested else None

    conv, lines, _, executor = conversation({"(grasp robot hand cup b)": [slow]})
    conv.handle("(objectAt cup c)")
    assert started.wait(5)
    assert conv.busy
    conv.handle("please do something else")  # refused while busy
    assert "still working" in lines[-1]
    conv.handle("stop")
    release.set()
    conv.wait(10)
    assert executor.stops >= 1
    assert not conv.reports[-1]["success"] and "stopped by the person" in conv.reports[-1]["failure_reason"]


def test_the_robots_question_takes_the_next_line_as_answer():
    conv, lines, _, _ = conversation()
    got: list[bool] = []
    asker = threading.Thread(
        target=lambda: got.append(
            conv.responder.confirm(
                Question("confirm", "May I bring you the juice instead of the soda?", "soda", "juice")
            )
        )
    )
    asker.start()
    for _ in range(100):
        if conv.responder.pending is not None:
            break
        threading.Event().wait(0.02)
    assert "robot asks: May I bring you the juice" in lines[-1]
    conv.handle("yes")
    asker.join(5)
    assert got == [True]


def test_status_quit_and_end_of_input():
    conv, lines, _, _ = conversation()
    conv.handle("status")
    assert "idle" in lines[-1]
    assert conv.handle("quit") is False
    feed = iter(["(objectAt cup c)"])

    def read():
        try:
            return next(feed)
        except StopIteration:
            raise EOFError from None

    conv2, _, world2, _ = conversation()
    assert run_conversation(conv2, read, None) == 0
    assert "(objectAt cup c)" in world2.facts


def test_terminal_lines_leave_stdin_unlocked_for_forked_planner_workers(monkeypatch):
    """A worker forked while the person's line is awaited starts (it closes sys.stdin first)."""
    import io
    import multiprocessing
    import os
    import threading

    from executive.commands.terminal import TerminalLines

    rfd, wfd = os.pipe()
    stdin = os.fdopen(rfd, "r")
    monkeypatch.setattr("sys.stdin", stdin)
    lines = TerminalLines(stdin, io.StringIO())
    got: list[str] = []
    reader = threading.Thread(target=lambda: got.append(lines()), daemon=True)
    reader.start()
    reader.join(0.2)  # now blocked waiting for a line
    child = multiprocessing.get_context("fork").Process(target=int, daemon=True)
    child.start()
    child.join(10)
    alive = child.is_alive()
    if alive:
        child.kill()
    os.write(wfd, b"put the bowl away\n")
    reader.join(5)
    os.close(wfd)
    lines.close()
    stdin.close()
    assert not alive and child.exitcode == 0
    assert got == ["put the bowl away"]


def test_terminal_lines_read_a_stream_without_a_descriptor():
    import io

    from executive.commands.terminal import TerminalLines

    out = io.StringIO()
    lines = TerminalLines(io.StringIO("first\nsecond"), out)
    assert [lines(), lines()] == ["first", "second"]
    assert out.getvalue() == "you> you> "
    with pytest.raises(EOFError):
        lines()
