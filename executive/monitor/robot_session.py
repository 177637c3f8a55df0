"""One robot at work: memory, the simulated kitchen, the monitor, faults, pictures, reports.

``taskexec run``, ``taskexec session``, ``taskexec demo``, the scenario tests and the
benchmark all go through :class:`RobotSession`, so they exercise the same loop: the same
monitor (one goal ledger for the whole session), the same robot, the same fault
injector, and reports whose ``world`` comes from the simulator.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from domains.goal.ast import Formula
from executive.monitor.adapters import HumanResponder, build_monitor
from executive.monitor.monitor import MonitorConfig, TaskMonitor
from executive.monitor.outcomes import RequestResult
from executive.replacement import Responder, SymbolReplacementManager

if TYPE_CHECKING:
    from knowledge.memory import RobotMemory
    from sim.faults import FaultSpec
    from sim.robot_interface import SimRobot

__all__ = ["RobotSession", "render_scene"]

logger = logging.getLogger(__name__)


class RobotSession:
    """The dinner-scenario robot with its monitor, for one or more requests.

    Args:
        memory: the robot memory (the scenario's beliefs loaded).
        seed: seeds the simulator (perception noise, the world's generator).
        yes: answer every yes/no question with this (``--yes``/``--no``); None lets the
            simulated person answer.
        responder: answers questions instead (a person typing, a test script).
        config: the monitor's recovery settings.
        planner: planner name for ``domains.plan_goal``.
    """

    def __init__(
        self,
        memory: RobotMemory,
        *,
        seed: int = 0,
        yes: bool | None = None,
        responder: Responder | None = None,
        config: MonitorConfig | None = None,
        planner: str = "auto",
    ) -> None:
        from sim.robot_interface import open_sim_robot

        self.memory = memory
        self.robot: SimRobot = open_sim_robot(memory, seed=seed)
        self.responder: Responder = responder or HumanResponder(self.robot.human.ask, yes)
        self.manager = SymbolReplacementManager()
        self.monitor: TaskMonitor = build_monitor(
            memory, self.robot, responder=self.responder, config=config, manager=self.manager, planner=planner
        )
        self.results: list[RequestResult] = []

    def inject(self, fault: str | FaultSpec) -> FaultSpec:
        """Schedule a fault; ``@TIME`` counts from now (the start of the next request)."""
        from sim.faults import parse_fault

        spec = parse_fault(fault) if isinstance(fault, str) else fault
        if spec.at is not None:
            spec = replace(spec, at=self.robot.now() + spec.at)
        return self.robot.faults.schedule(spec)

    def request(
        self, goal: Formula | str, affordances: Mapping[str, Sequence[str]] | None = None
    ) -> RequestResult:
        """Run one request to its end."""
        result = self.monitor.run(goal, affordances=affordances)
        self.results.append(result)
        return result

    def world(self) -> dict[str, Any]:
        """The simulator's ground truth now (JSON-ready)."""
        from executive.report import judged_world

        return judged_world(self.robot)

    def report(self, result: RequestResult) -> dict[str, Any]:
        """The ``run --json`` object of ``result``, judged by the simulator now."""
        from executive.report import build_report

        aliases = getattr(self.robot, "truth_aliases", None)
        return build_report(
            result,
            self.world(),
            aliases=aliases() if aliases is not None else None,
            classes=self.memory.prior.ontology,
        )

    def render(self, out: Path, name: str) -> list[Path]:
        """Scene pictures into ``out`` named ``<name>_scene.png`` / ``<name>_head_camera.png``."""
        return render_scene(self.robot, out, name)

    def close(self) -> None:
        self.robot.close()


def render_scene(robot: SimRobot, out: Path, name: str) -> list[Path]:
    """Render the overview and head cameras to ``out/<name>_*.png``; returns the files written."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    from sim.render import render_views

    out.mkdir(parents=True, exist_ok=True)
    tmp = out / f".{name}"
    written = []
    for path in render_views(robot.world, tmp):
        target = out / f"{name}_{path.name}"
        path.replace(target)
        written.append(target)
    tmp.rmdir()
    return written
