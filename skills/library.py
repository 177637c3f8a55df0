"""The robot skills as a library: their chart files, behaviours, profile, and a runner.

``SKILL_FILES`` names every skill chart (chart name -> file under
``skills/charts/robot/``); :func:`skill_extensions` registers every state behaviour the
charts refer to; :func:`run_skill` runs one skill on a robot with the simulated robot's
profile and returns a typed :class:`SkillResult`. Adding a skill: write its chart and
behaviours, add the file here and its behaviours in :data:`SKILL_BEHAVIOURS`.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from skills.charts import CHART_FILES, ROBOT_SKILL_PREFIX
from skills.clock import RobotClock
from skills.doors import DOOR_BEHAVIOURS
from skills.errors import UnknownSkill
from skills.grasp import GRASP_BEHAVIOURS
from skills.handover import HANDOVER_BEHAVIOURS
from skills.interface import RobotInterface
from skills.move_platform import MOVE_BEHAVIOURS
from skills.oac import OAC_BEHAVIOURS
from skills.place import PLACE_BEHAVIOURS
from skills.pour import POUR_BEHAVIOURS
from skills.scan import SCAN_BEHAVIOURS
from skills.statechart.behaviour import Extensions, StateBehaviour
from skills.statechart.groups import Services
from skills.statechart.interpreter import Interpreter
from skills.statechart.io import load_chart, load_profiles
from skills.statechart.listeners import Listener
from skills.statechart.model import ChartSpec
from skills.statechart.profiles import ProfileTree
from skills.states import COMMON_BEHAVIOURS, ROBOT_SERVICE
from skills.stir import STIR_BEHAVIOURS
from skills.wipe import WIPE_BEHAVIOURS

__all__ = [
    "CANCELLED",
    "PROFILE_FILE",
    "SIM_PROFILE",
    "SKILL_BEHAVIOURS",
    "SKILL_DIR",
    "SKILL_FILES",
    "SkillResult",
    "executor_chart",
    "halt_chart",
    "load_skill",
    "run_chart",
    "run_skill",
    "skill_extensions",
    "skill_names",
    "skill_profiles",
]

logger = logging.getLogger(__name__)

SKILL_DIR = Path(__file__).resolve().parent / "charts" / "robot"
PROFILE_FILE = SKILL_DIR / "sim_robot_profile.yaml"
#: the profile holding the simulated robot's parameter values
SIM_PROFILE = "sim_robot"

#: chart name -> file in SKILL_DIR
SKILL_FILES: dict[str, str] = {
    name: file.removeprefix(ROBOT_SKILL_PREFIX)
    for name, file in CHART_FILES.items()
    if file.startswith(ROBOT_SKILL_PREFIX)
}

#: behaviour name -> class, for every behaviour a skill chart names
SKILL_BEHAVIOURS: dict[str, type[StateBehaviour]] = {
    **COMMON_BEHAVIOURS,
    **GRASP_BEHAVIOURS,
    **PLACE_BEHAVIOURS,
    **MOVE_BEHAVIOURS,
    **SCAN_BEHAVIOURS,
    **DOOR_BEHAVIOURS,
    **POUR_BEHAVIOURS,
    **STIR_BEHAVIOURS,
    **HANDOVER_BEHAVIOURS,
    **WIPE_BEHAVIOURS,
    **OAC_BEHAVIOURS,
}


@dataclass(frozen=True)
class SkillResult:
    """How one skill run ended.

    Attributes:
        chart: the skill's chart name.
        outcome: the end state reached (``Success``, ``Failure``, ``ObjectNotFound``), or
            ``Aborted`` when the chart did not finish in time or failed internally.
        outputs: the chart's outputs.
        sim_seconds: robot time the skill took [s].
        wall_seconds: real time it took [s].
        error: the interpreter's error text, if any.
        states: paths of the states entered, in order (for traces and tests).
        reason: for an outcome other than success, which state failed and why (from the
            states' notes, :func:`skills.oac.failure_reason`); empty on success.
    """

    chart: str
    outcome: str
    outputs: Mapping[str, Any]
    sim_seconds: float
    wall_seconds: float
    error: str | None = None
    states: tuple[str, ...] = field(default_factory=tuple)
    reason: str = ""

    @property
    def success(self) -> bool:
        return self.outcome == "Success"


#: the outcome of a chart stopped through ``run_chart``'s ``cancel`` event
CANCELLED = "Cancelled"


def skill_extensions(extra: Mapping[str, type[StateBehaviour]] | None = None) -> Extensions:
    """Extensions with every skill behaviour (plus ``extra``)."""
    ext = Extensions.default()
    for name, cls in {**SKILL_BEHAVIOURS, **(extra or {})}.items():
        ext.behaviours.register(name, cls)
    return ext


def executor_chart(extensions: Extensions | None = None) -> ChartSpec:
    """The OAC executor chart (it includes every skill chart, so it can become any of them)."""
    return load_skill("OACExecutor", extensions)


def skill_profiles() -> ProfileTree:
    """The profile tree of the robot skills (root -> sim_robot)."""
    return load_profiles(PROFILE_FILE)


def skill_names() -> tuple[str, ...]:
    """Every skill chart name."""
    return tuple(SKILL_FILES)


def skill_path(name: str) -> Path:
    """The file of skill chart ``name``."""
    if name not in SKILL_FILES:
        raise UnknownSkill(name, SKILL_FILES)
    return SKILL_DIR / SKILL_FILES[name]


#: chart name -> (when the chart files last changed, the chart loaded with the default extensions)
_LOADED: dict[str, tuple[tuple[int, ...], ChartSpec]] = {}
_LOADED_LOCK = threading.Lock()


def _charts_stamp() -> tuple[int, ...]:
    """When each chart file last changed: an edit to any of them (an included one too)
    makes the next :func:`load_skill` read the charts again."""
    return tuple(p.stat().st_mtime_ns for p in sorted(SKILL_DIR.glob("*.yaml")))


def load_skill(name: str, extensions: Extensions | None = None) -> ChartSpec:
    """Load and validate skill chart ``name``.

    With the default extensions the chart is kept (specs are frozen) until a chart file
    changes. Why: parsing and validating GraspObject's YAML took 42 ms on every
    ``run_skill`` (``taskexec do``, the tests, the bench), as long as a tenth of the grasp
    itself; the executive loads its chart once. (The bench's wall ratios never counted the
    load: ``SkillResult.wall_seconds`` starts when the chart does.)
    """
    if extensions is not None:
        return load_chart(skill_path(name), extensions=extensions)
    stamp = _charts_stamp()
    with _LOADED_LOCK:
        kept = _LOADED.get(name)
    if kept is not None and kept[0] == stamp:
        return kept[1]
    chart = load_chart(skill_path(name), extensions=skill_extensions())
    with _LOADED_LOCK:
        _LOADED[name] = (stamp, chart)
    return chart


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
    ends ``Aborted``.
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
    outcome = CANCELLED if cancelled else it.outcome or "Aborted"
    if it.error:
        logger.warning("chart %s ended with error: %s", chart.name, it.error)
    from skills.oac import failure_reason

    reason = ""
    if outcome != "Success":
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


def run_skill(
    robot: RobotInterface,
    name: str,
    inputs: Mapping[str, Any],
    *,
    profile: str = SIM_PROFILE,
    wall_timeout: float = 300.0,
    listeners: Iterable[Listener] = (),
    extensions: Extensions | None = None,
) -> SkillResult:
    """Run skill ``name`` with ``inputs`` on ``robot``; blocks until it ends (or ``wall_timeout``)."""
    ext = extensions or skill_extensions()
    return run_chart(
        robot,
        load_skill(name, extensions),
        inputs,
        extensions=ext,
        profile=profile,
        wall_timeout=wall_timeout,
        listeners=listeners,
    )
