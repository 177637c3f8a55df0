"""Running a loaded skill chart on a robot: its profile, clock and services, and how it ended.

Both the skill library (:mod:`skills.library`, which runs skills by name) and the OAC
executor's direct mode run charts through :func:`run_chart`, so this module imports
neither of them.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from knowledge.errors import is_internal
from skills.clock import RobotClock
from skills.interface import RobotInterface
from skills.statechart.behaviour import Extensions, Note
from skills.statechart.groups import Services
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_profiles
from skills.statechart.listeners import Listener
from skills.statechart.model import ChartSpec
from skills.statechart.profiles import ProfileTree
from skills.states import ROBOT_SERVICE

__all__ = [
    "CANCELLED",
    "PROFILE_FILE",
    "SIM_PROFILE",
    "SKILL_DIR",
    "SkillResult",
    "failure_reason",
    "halt_chart",
    "run_chart",
    "skill_profiles",
]

logger = logging.getLogger(__name__)

SKILL_DIR = Path(__file__).resolve().parent / "charts" / "robot"
PROFILE_FILE = SKILL_DIR / "sim_robot_profile.yaml"
#: the profile holding the simulated robot's parameter values
SIM_PROFILE = "sim_robot"


@dataclass(frozen=True)
class SkillResult:
    """How one skill run ended.

    Attributes:
        chart: the skill's chart name.
        outcome: the end state reached (``Success``, ``Failure``, ``ObjectNotFound``), or
            ``Aborted`` when the chart did not finish in time or failed internally (a
            state raised a bug: ``exception``).
        outputs: the chart's outputs.
        sim_seconds: robot time the skill took [s].
        wall_seconds: real time it took [s].
        error: the interpreter's error text, if any.
        states: paths of the states entered, in order (for traces and tests).
        reason: for an outcome other than success, which state failed and why (from the
            states' notes, :func:`failure_reason`; for a bug, ``error``); empty on success.
        exception: the bug a state raised (an exception that is no TaskexecError, or an
            InternalError, see :func:`knowledge.errors.is_internal`), which stopped the
            chart at once instead of becoming that state's failure event; None otherwise.
    """

    chart: str
    outcome: str
    outputs: Mapping[str, Any]
    sim_seconds: float
    wall_seconds: float
    error: str | None = None
    states: tuple[str, ...] = field(default_factory=tuple)
    reason: str = ""
    exception: BaseException | None = None

    @property
    def success(self) -> bool:
        return self.outcome == "Success"


#: the outcome of a chart stopped through ``run_chart``'s ``cancel`` event
CANCELLED = "Cancelled"


def skill_profiles() -> ProfileTree:
    """The profile tree of the robot skills (root -> sim_robot)."""
    return load_profiles(PROFILE_FILE)


def failure_reason(notes: Sequence[Note], *, limit: int = 3) -> str:
    """A failed run's reason in words, from the notes its states made (first cause first).

    The first note names the state that failed and why; the notes after it are what
    went wrong while recovering (a retreat that did not arrive), joined with "then".
    Empty when no state said anything.
    """
    texts: list[str] = []
    for note in notes:
        if note.text not in texts:
            texts.append(note.text)
    return "; then ".join(texts[:limit])


class _Trace:
    def __init__(self) -> None:
        self.entered: list[str] = []

    def __call__(self, event: Any) -> None:
        if getattr(event, "kind", "") == "state_entered":
            self.entered.append(str(event.path))


def run_chart(
    robot: RobotInterface,
    chart: ChartSpec,
    inputs: Mapping[str, Any],
    *,
    extensions: Extensions,
    profile: str = SIM_PROFILE,
    profiles: ProfileTree | None = None,
    wall_timeout: float = 300.0,
    listeners: Iterable[Listener] = (),
    services: Mapping[str, Any] | None = None,
    cancel: threading.Event | None = None,
) -> SkillResult:
    """Run a loaded chart on ``robot`` until it ends, times out or is cancelled.

    The chart's states reach the robot as the service ``robot``; timers run on robot time.
    Setting ``cancel`` (from any thread) stops the chart safely (:func:`halt_chart`: its
    states are broken, the motion in progress ends, then the robot stops where it is);
    the outcome is then :data:`CANCELLED`. A wall-clock timeout halts the same way and
    ends ``Aborted``. So does a bug in a state (:func:`knowledge.errors.is_internal`): the
    interpreter stops the chart on it, the robot is halted, and the result's ``error``
    names the state and the exception, ``exception`` holds it; an expected failure (a
    TaskexecError such as a refused motion) stays the state's ``failure`` event.
    """
    clock = RobotClock(robot)
    provided = Services({ROBOT_SERVICE: robot, **(services or {})})
    it = Interpreter(
        chart,
        extensions=extensions,
        clock=clock,
        profiles=profiles or skill_profiles(),
        profile=profile,
        services=provided,
        fatal=is_internal,
    )
    trace = _Trace()
    it.attach(trace)
    for listener in listeners:
        it.attach(listener)
    t0, s0 = time.perf_counter(), robot.now()
    it.start(dict(inputs))
    deadline = t0 + wall_timeout
    cancelled = False
    while not it.wait(0.02):
        clock.fire_due()
        cancelled = cancel is not None and cancel.is_set()
        if cancelled or time.perf_counter() > deadline:
            halt_chart(it, robot)
            break
    if it.exception is not None:
        halt_chart(it, robot)  # the chart stopped itself: let its motions end, then stop the robot
    outcome = CANCELLED if cancelled else it.outcome or "Aborted"
    if it.error:
        logger.warning("chart %s ended with error: %s", chart.name, it.error)
    reason = ""
    if it.exception is not None:
        reason = str(it.error)
    elif outcome != "Success":
        reason = failure_reason(it.notes) or str(it.outputs.get("reason") or it.error or "")
        if cancelled:
            reason = "cancelled" + (f" ({reason})" if reason else "")
    return SkillResult(
        chart.name,
        outcome,
        dict(it.outputs),
        robot.now() - s0,
        time.perf_counter() - t0,
        it.error,
        tuple(trace.entered),
        reason,
        it.exception,
    )


def halt_chart(it: Interpreter, robot: RobotInterface, *, join_timeout: float = 60.0) -> None:
    """Stop a running chart and leave the robot standing still.

    Why in this order: a robot state's worker thread cannot be interrupted inside a
    motion call, and a simulator must not be driven from two threads, so the chart's
    states are broken first (their ``cancelled`` events are set; looping states return),
    the worker threads (named ``run:<root state>/...``) are let finish the motion in
    progress, and only then is the robot told to stop every motion.
    """
    it.stop()
    it.wait(2.0)
    me = threading.current_thread()
    for thread in threading.enumerate():
        if thread is not me and thread.name.startswith(f"run:{it.chart.root}"):
            thread.join(join_timeout)
    try:
        robot.stop()
    except Exception:  # the robot must be told to stop even if a motion failed
        logger.exception("robot.stop() failed while halting chart %s", it.chart.name)
