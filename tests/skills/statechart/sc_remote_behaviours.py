"""Behaviours of the remote-group test charts; imported by the group's own process."""

from __future__ import annotations

from skills.statechart.behaviour import Extensions, StateBehaviour, StateContext


class EchoWork(StateBehaviour):
    def on_enter(self, ctx: StateContext) -> None:
        ctx.set_output("value", ctx.input["value"] * 2)
        ctx.emit("done")


def register(ext: Extensions) -> None:
    ext.behaviours.register("EchoWork", EchoWork)
