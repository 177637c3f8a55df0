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
from typing import TYPE_CHECKING

from skills.statechart import ChartSpec, Extensions, StateBehaviour, StateContext, load_chart

if TYPE_CHECKING:
    from executive.monitor.monitor import _Run

__all__ = ["CHART_PATH", "EXTENSIONS", "plan_execution_chart"]

logger = logging.getLogger(__name__)

#: The chart file.
CHART_PATH = Path(__file__).resolve().parent / "plan_execution.yaml"


class _MonitorState(StateBehaviour):
    """Runs one of the monitor's ``do_*`` steps and emits the event it returns."""

    work = ""

    def on_enter(self, ctx: StateContext) -> None:
        run: _Run = ctx.service("monitor")
        if run.error is not None:
            return
        if run.monitor.stop_requested:
            ctx.emit("stop")
            return
        try:
            event = getattr(run.monitor, self.work)(run)
        except Exception as exc:  # kept and raised again by TaskMonitor.run: bugs and bad input surface there
            run.error = exc
            ctx.emit("stop")
            return
        if run.monitor.stop_requested and event not in ("stop",):
            event = "stop"
        ctx.emit(event)


def _state(name: str, work: str) -> type[StateBehaviour]:
    return type(name, (_MonitorState,), {"work": work, "__doc__": f"PlanExecution state {name} ({work})."})


BEHAVIOURS: dict[str, type[StateBehaviour]] = {
    "ResolveSymbols": _state("ResolveSymbols", "do_resolve"),
    "MakePlan": _state("MakePlan", "do_plan"),
    "CheckPreconditions": _state("CheckPreconditions", "do_check"),
    "ExecuteStep": _state("ExecuteStep", "do_execute"),
    "VerifyEffects": _state("VerifyEffects", "do_verify"),
    "Recover": _state("Recover", "do_recover"),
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
