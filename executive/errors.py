"""Exceptions of the executive (request understanding, replacement, monitoring, command line)."""

from __future__ import annotations

from knowledge.errors import TaskexecError

__all__ = ["ExecutiveError", "UsageError"]


class ExecutiveError(TaskexecError):
    """The executive was given something it cannot act on."""


class UsageError(ExecutiveError):
    """A command-line argument combination that makes no sense (exit status 2)."""
