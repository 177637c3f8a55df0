"""Exceptions of the robot memory, and the root of every taskexec exception.

The root lives here because ``knowledge`` is the bottom of the package stack: every other
package may import it. Two kinds hang under it, and the command line tells them apart by
their exit status: what the user gave is wrong (every :class:`TaskexecError` that is not an
:class:`InternalError`: status 2, the input named in one line), or something failed inside
taskexec (:class:`InternalError`, and any other exception, a bug: status 1, one line and
``-v`` for the stack).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = [
    "AlreadyRegistered",
    "DuplicateInstance",
    "InternalError",
    "InvalidCovariance",
    "InvalidPose",
    "KnowledgeError",
    "NoSurface",
    "ScenarioError",
    "StoreError",
    "StoreNotReady",
    "TaskexecError",
    "UnknownClass",
    "UnknownEntity",
    "WrongType",
    "close_matches",
    "is_internal",
    "located",
]


def close_matches(name: str, known: Iterable[str], n: int = 3) -> list[str]:
    """Return up to ``n`` names from ``known`` that look like ``name`` (for error messages)."""
    return difflib.get_close_matches(name, list(known), n=n, cutoff=0.6)


def located(source: str, message: str, line: int | None = None, field: str | None = None) -> str:
    """``file:line at field: message``: where in a file a problem is, as every file error says it."""
    where = source if line is None else f"{source}:{line}"
    at = f" at {field}" if field else ""
    return f"{where}{at}: {message}"


def _suggestion(name: str, known: Iterable[str]) -> str:
    matches = close_matches(name, known)
    return f"; did you mean {', '.join(repr(m) for m in matches)}?" if matches else ""


class TaskexecError(Exception):
    """Root of all errors taskexec raises; by itself, bad input or an impossible request."""


class InternalError(TaskexecError):
    """A failure inside taskexec (the simulator, the interpreter, a planner's process), not in
    what the user gave: the command line exits with status 1, not 2.

    Subclasses mix it in beside their package's root, e.g.
    ``class ControlError(SimError, InternalError)``; one that replaces a builtin raise keeps
    the builtin among its bases, so that code catching the builtin still catches it.
    """


def is_internal(exc: BaseException) -> bool:
    """Whether ``exc`` is a failure inside taskexec (a bug), not bad input or an expected
    failure: an :class:`InternalError`, or any exception that is no :class:`TaskexecError`.

    The command line's exit status follows this rule (1, not 2); the skill runner follows
    it too (a bug in a skill state stops the skill instead of becoming a failure to recover).
    """
    return isinstance(exc, InternalError) or not isinstance(exc, TaskexecError)


class WrongType(InternalError, TypeError):
    """An argument of the wrong type handed to an API by taskexec's own code (a bug)."""


class AlreadyRegistered(InternalError, ValueError):
    """A name registered twice in a registry that code fills (planners, grammar rule
    builders): a bug, since the second registration would replace the first unseen."""


class KnowledgeError(TaskexecError):
    """Something given to the robot memory is not valid."""


class UnknownClass(KnowledgeError):
    """A class name that the ontology does not hold."""

    def __init__(self, name: str, known: Iterable[str] = ()) -> None:
        self.name = name
        super().__init__(f"unknown object class {name!r}{_suggestion(name, known)}")


class UnknownEntity(KnowledgeError):
    """An entity (instance, agent, location, operator) looked up by a name memory lacks."""

    def __init__(self, name: str, segment: str, known: Iterable[str] = ()) -> None:
        self.name = name
        self.segment = segment
        known = list(known)
        super().__init__(f"no {segment} named {name!r} in memory{_suggestion(name, known)}")


class InvalidPose(KnowledgeError):
    """A pose with NaN/inf entries or a quaternion that is not of unit length."""


class InvalidCovariance(KnowledgeError):
    """A covariance matrix that is not 3x3, symmetric and positive definite."""


class DuplicateInstance(KnowledgeError):
    """An instance name that already exists in the memory segment."""

    def __init__(self, name: str, segment: str = "object instance") -> None:
        self.name = name
        super().__init__(f"{segment} {name!r} already exists in memory; instance names must be unique")


class ScenarioError(KnowledgeError):
    """A scenario file that cannot be read, or breaks the schema; names file, line and field."""

    def __init__(
        self, source: str, message: str, *, line: int | None = None, field: str | None = None
    ) -> None:
        self.source = source
        self.line = line
        self.field = field
        super().__init__(located(source, message, line, field))


class NoSurface(KnowledgeError):
    """A location asked for the height objects rest on that has no surface in the scenario
    (a landmark, or a place whose region is no table, counter or shelf)."""

    def __init__(self, location: str, surfaces: Iterable[str]) -> None:
        self.location = location
        super().__init__(
            f"location {location!r} has no surface objects can rest on; "
            f"locations with one: {', '.join(sorted(surfaces)) or 'none'}"
        )


class StoreError(KnowledgeError):
    """The persistent memory store cannot be opened or is damaged."""


class StoreNotReady(StoreError):
    """A store a read-only open needs is missing or out of date (an open that may write
    would create or update it)."""
