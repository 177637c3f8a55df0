"""Exceptions of the executive (request understanding, replacement, monitoring, command line)."""

from __future__ import annotations

from knowledge.errors import TaskexecError

__all__ = ["ExecutiveError", "Interrupted", "UsageError"]


class ExecutiveError(TaskexecError):
    """The executive was given something it cannot act on."""


class UsageError(ExecutiveError):
    """A command-line argument combination that makes no sense (exit status 2)."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C during a command that writes memory; the message says what memory kept.

    Every write to memory is one transaction, so what an interrupted run kept is whole:
    the steps that ended before it, each with its trial count and its experiment.
    """
