"""Helpers shared by the statechart tests: phase-recording behaviours and small charts."""

from __future__ import annotations

import threading
from collections.abc import Iterable
from typing import Any

from skills.statechart.behaviour import Extensions, StateBehaviour, StateContext
from skills.statechart.builder import ChartBuilder, constant, from_parent_input, param
from skills.statechart.model import ChartSpec


class PhaseLog:
    """Thread-safe list of (phase, path) records."""

    def __init__(self) -> None:
        self.records: list[tuple[str, str]] = []
        self._lock = threading.Lock()

    def add(self, phase: str, path: str) -> None:
        with self._lock:
            self.records.append((phase, path))

    def phases(self, path: str) -> list[str]:
        return [p for p, q in self.records if q == path]


def recording_behaviour(log: PhaseLog, *, with_break: bool = True) -> type[StateBehaviour]:
    """A behaviour class that logs each phase call with the state's path."""

    class Recording(StateBehaviour):
        def on_enter(self, ctx: StateContext) -> None:
            log.add("enter", ctx.path)

        def on_exit(self, ctx: StateContext) -> None:
            log.add("exit", ctx.path)

    if with_break:

        class RecordingWithBreak(Recording):
            def on_break(self, ctx: StateContext) -> None:
                log.add("break", ctx.path)

        return RecordingWithBreak
    return Recording


def extensions_with(behaviours: dict[str, type[StateBehaviour]]) -> Extensions:
    ext = Extensions.default()
    for name, cls in behaviours.items():
        ext.behaviours.register(name, cls)
    return ext


def nested_chart(behaviour: str | None = "Rec") -> ChartSpec:
    """Root -> Outer(Mid(Leaf, MidDone), OuterDone) and Other, three levels deep.

    Root: Outer --go--> Other, Outer --OuterDone--> Finished(end), Other --back--> Outer
    Outer: Mid (initial) --MidDone--> OuterDone(end)
    Mid:   Leaf (initial) --finish--> MidDone(end)
    """
    b = ChartBuilder("Root")
    root = b.state("Root", behaviour=behaviour)
    root.substate("Outer").substate("Other", "Plain").end("Finished")
    root.initial("Outer")
    root.transition("Outer", "go", "Other").transition("Other", "back", "Outer")
    root.transition("Outer", "OuterDone", "Finished")
    outer = b.state("Outer", behaviour=behaviour)
    outer.substate("Mid").end("OuterDone").initial("Mid").transition("Mid", "MidDone", "OuterDone")
    mid = b.state("Mid", behaviour=behaviour)
    mid.substate("Leaf", "Plain").end("MidDone").initial("Leaf").transition("Leaf", "finish", "MidDone")
    b.state("Plain", behaviour=behaviour)
    return b.build(extensions_with({"Rec": StateBehaviour}) if behaviour else None)


def loop_chart(steps: Iterable[str] = ("A", "B", "C")) -> ChartSpec:
    """A flat ring of states on event 'next', each with an int input 'n'."""
    names = list(steps)
    b = ChartBuilder("Ring")
    r = b.state("Ring", inputs=[param("start", "int", default=0)])
    for n in names:
        r.substate(n, "Step")
    r.initial(names[0], [from_parent_input("start", "n")])
    for i, n in enumerate(names):
        r.transition(n, "next", names[(i + 1) % len(names)], [constant(i, "n")])
    b.state("Step", inputs=[param("n", "int")])
    return b.build()


def values(d: Any) -> dict[str, Any]:
    return dict(d)
