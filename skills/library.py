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
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from skills.charts import CHART_FILES, ROBOT_SKILL_PREFIX
from skills.doors import DOOR_BEHAVIOURS
from skills.errors import UnknownSkill
from skills.grasp import GRASP_BEHAVIOURS
from skills.handover import HANDOVER_BEHAVIOURS
from skills.interface import RobotInterface
from skills.move_platform import MOVE_BEHAVIOURS
from skills.oac import OAC_BEHAVIOURS, bind_arguments, check_operator_chart, operator_spec
from skills.place import PLACE_BEHAVIOURS
from skills.pour import POUR_BEHAVIOURS
from skills.runner import (
    CANCELLED,
    PROFILE_FILE,
    SIM_PROFILE,
    SKILL_DIR,
    SkillResult,
    failure_reason,
    halt_chart,
    run_chart,
    skill_profiles,
)
from skills.scan import SCAN_BEHAVIOURS
from skills.statechart.behaviour import Extensions, StateBehaviour
from skills.statechart.io import load_chart
from skills.statechart.listeners import Listener
from skills.statechart.model import ChartSpec
from skills.states import COMMON_BEHAVIOURS
from skills.stir import STIR_BEHAVIOURS
from skills.wipe import WIPE_BEHAVIOURS

__all__ = [
    "CANCELLED",
    "PROFILE_FILE",
    "SIM_PROFILE",
    "SKILL_BEHAVIOURS",
    "SKILL_DIR",
    "SKILL_FILES",
    "OperatorResult",
    "SkillResult",
    "execute_operator",
    "executor_chart",
    "failure_reason",
    "halt_chart",
    "load_skill",
    "run_chart",
    "run_skill",
    "skill_extensions",
    "skill_names",
    "skill_profiles",
]

logger = logging.getLogger(__name__)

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


def skill_extensions(extra: Mapping[str, type[StateBehaviour]] | None = None) -> Extensions:
    """Extensions with every skill behaviour (plus ``extra``)."""
    ext = Extensions.default()
    for name, cls in {**SKILL_BEHAVIOURS, **(extra or {})}.items():
        ext.behaviours.register(name, cls)
    return ext


def executor_chart(extensions: Extensions | None = None) -> ChartSpec:
    """The OAC executor chart (it includes every skill chart, so it can become any of them)."""
    return load_skill("OACExecutor", extensions)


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
    changes. Why: parsing and validating a skill's YAML costs about a tenth of the skill's
    own run on every ``run_skill`` (``taskexec do``, the tests, the bench); the executive
    loads its chart once. (``SkillResult.wall_seconds`` starts when the chart does, so
    the load is never part of a skill's time.)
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


@dataclass(frozen=True, kw_only=True)
class OperatorResult(SkillResult):
    """One operator run through the OAC executor: the run's result (``chart`` is the
    executor's) with the operator, its arguments, its chart and the experiment's literals."""

    operator: str
    arguments: tuple[str, ...]
    statechart: str
    predicted: tuple[str, ...] = ()
    perceived: tuple[str, ...] = ()


def execute_operator(
    robot: RobotInterface, operator: str, arguments: Sequence[str], *, wall_timeout: float = 300.0
) -> OperatorResult:
    """Run one fully parametrized operator through the OAC executor chart (direct-command mode).

    Raises:
        UnknownOperator, OperatorArgumentError, OperatorChartError: before anything moves.
    """
    spec = operator_spec(robot, operator)
    bind_arguments(spec, arguments)
    ext = skill_extensions()
    chart = executor_chart(ext)
    check_operator_chart(spec, chart)
    result = run_chart(
        robot,
        chart,
        {"operator": operator, "arguments": list(arguments)},
        extensions=ext,
        wall_timeout=wall_timeout,
    )
    out = result.outputs
    run = {f.name: getattr(result, f.name) for f in fields(SkillResult)}  # every field of the run
    return OperatorResult(
        **{**run, "reason": str(out.get("reason") or result.reason)},
        operator=operator,
        arguments=tuple(arguments),
        statechart=spec.statechart,
        predicted=tuple(out.get("predicted", ())),
        perceived=tuple(out.get("perceived", ())),
    )
