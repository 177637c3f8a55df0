"""One module per command-line verb; each exposes ``register(subparsers)``.

A verb's module binds its handler with ``set_defaults(handler=...)``; the handler takes the
parsed arguments and returns the exit status. ``COMMAND_MODULES`` is the one list to edit
when a verb is added.
"""

from __future__ import annotations

COMMAND_MODULES: tuple[str, ...] = (
    "executive.commands.demo",
    "executive.commands.memory",
    "executive.commands.parse",
    "executive.commands.statechart",
    "executive.commands.sim",
    "executive.commands.plan",
    "executive.commands.dump_domain",
    "executive.commands.run",
    "executive.commands.session",
    "executive.commands.do",
)

__all__ = ["COMMAND_MODULES"]
