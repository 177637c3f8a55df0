"""The PlanExecution chart and the behaviours of its states.

Each state's ``on_enter`` asks the request's run record (the ``monitor`` service) to do
that state's work and emits the event naming the next state; the chart, not Python
control flow, decides what follows, so the plan execution can be rendered
(``plan_execution.yaml``), traced and inspected like every other statechart.
"""

from __future__ import annotations

import functools
import logging
from pathlib import Path
from typing import Protocol

from skills.statechart import ChartSpec, Extensions, StateBehaviour, StateContext, load_chart

__all__ = ["CHART_PATH", "EXTENSIONS", "RequestRun", "plan_execution_chart"]

logger = logging.getLogger(__name__)

#: The chart file.
CHART_PATH = Path(__file__).resolve().parent / "plan_execution.yaml"


class RequestRun(Protocol):
    """What the chart's states need from the request being run (the ``monitor`` service):
    the monitor's run record implements it, so this module does not import the monitor."""

    error: BaseException | None

    @property
    def stop_requested(self) -> bool:
        """The person asked the robot to stop."""

    def work(self, name: str) -> str:
        """Do the monitor's step ``name`` (``do_plan``, ...) and return the event to emit."""


class _MonitorState(StateBehaviour):
    """Runs one of the monitor's ``do_*`` steps and emits the event it returns."""

    work = ""

    def on_enter(self, ctx: StateContext) -> None:
        run: RequestRun = ctx.service("monitor")
        if run.error is not None:
            return
        if run.stop_requested:
            ctx.emit("stop")
            return
        try:
            event = run.work(self.work)
        except Exception as exc:  # kept and raised again by TaskMonitor.run: bugs and bad input surface there
            run.error = exc
            ctx.emit("stop")
            return
        if run.stop_requested and event != "stop":
            event = "stop"
        ctx.emit(event)


class ResolveSymbols(_MonitorState):
    """The goal's symbols resolved by the replacement manager."""

    work = "do_resolve"


class MakePlan(_MonitorState):
    """A plan made on the current memory (or the rest of the old one kept)."""

    work = "do_plan"


class CheckPreconditions(_MonitorState):
    """The step's preconditions checked on the current memory."""

    work = "do_check"


class ExecuteStep(_MonitorState):
    """The step's operator run on the robot."""

    work = "do_execute"


class VerifyEffects(_MonitorState):
    """The step's effects compared with what perception put into memory."""

    work = "do_verify"


class Recover(_MonitorState):
    """The failed step's recovery ladder climbed one rung."""

    work = "do_recover"


BEHAVIOURS: dict[str, type[StateBehaviour]] = {
    cls.__name__: cls
    for cls in (ResolveSymbols, MakePlan, CheckPreconditions, ExecuteStep, VerifyEffects, Recover)
}


def _extensions() -> Extensions:
    ext = Extensions.default()
    for name, cls in BEHAVIOURS.items():
        ext.behaviours.register(name, cls)
    return ext


#: Types, checks and the monitor's behaviours (for loading and interpreting the chart).
EXTENSIONS = _extensions()


@functools.cache
def plan_execution_chart() -> ChartSpec:
    """The validated PlanExecution chart (loaded once)."""
    return load_chart(CHART_PATH, extensions=EXTENSIONS)
