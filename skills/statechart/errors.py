"""Errors of the statechart engine.

Every error a chart author can cause (a bad file, an unknown state, a mapping between
incompatible types) is a :class:`StatechartError`, so a caller can tell bad input from a
bug. Messages name the chart, the state and the parameter involved, where the input came
from (file and line, or the builder call), and the valid choices.
"""

from __future__ import annotations

from collections.abc import Iterable

from knowledge.errors import InternalError, TaskexecError, close_matches, located

__all__ = [
    "ChartLoadError",
    "ClockWentBack",
    "ConditionError",
    "GroupNotReady",
    "InterpreterError",
    "InvalidTransition",
    "NotABehaviour",
    "NotActive",
    "ParameterMappingError",
    "ParameterTypeError",
    "ProfileError",
    "RemoteGroupError",
    "StatechartError",
    "UnknownName",
    "UnknownParameter",
    "UnknownState",
    "UnknownType",
]


def _suggest(name: str, known: Iterable[str]) -> str:
    known = sorted(set(known))
    matches = close_matches(name, known)
    if matches:
        return f"; did you mean {', '.join(repr(m) for m in matches)}?"
    if known:
        shown = ", ".join(repr(k) for k in known[:12])
        more = f" (and {len(known) - 12} more)" if len(known) > 12 else ""
        return f"; known: {shown}{more}"
    return ""


def _where(source: str | None) -> str:
    return f"{source}: " if source else ""


class StatechartError(TaskexecError):
    """Root of the statechart engine's errors (bad chart, bad parameters, bad use)."""


class ChartLoadError(StatechartError):
    """A chart file that cannot be parsed or breaks the schema; names file, line and path."""

    def __init__(
        self, source: str, message: str, *, line: int | None = None, path: str | None = None
    ) -> None:
        self.source = source
        self.line = line
        self.path = path
        super().__init__(located(source, message, line, path))


class UnknownState(StatechartError):
    """A state (template or substate) looked up by a name the chart does not hold."""

    def __init__(self, name: str, known: Iterable[str] = (), *, where: str = "", source: str | None = None):
        self.name = name
        context = f" in {where}" if where else ""
        super().__init__(f"{_where(source)}unknown state {name!r}{context}{_suggest(name, known)}")


class UnknownType(StatechartError):
    """A parameter type name that the type registry does not hold."""

    def __init__(self, name: str, known: Iterable[str] = (), *, source: str | None = None) -> None:
        self.name = name
        super().__init__(f"{_where(source)}unknown parameter type {name!r}{_suggest(name, known)}")


class UnknownParameter(StatechartError):
    """A parameter key a state does not declare."""

    def __init__(
        self, key: str, state: str, kind: str, known: Iterable[str] = (), *, source: str | None = None
    ):
        self.key = key
        self.state = state
        super().__init__(
            f"{_where(source)}state {state!r} has no {kind} parameter {key!r}{_suggest(key, known)}"
        )


class UnknownName(StatechartError):
    """A registered name (behaviour, transition function, observer, check, group) that is unknown."""

    def __init__(self, name: str, what: str, known: Iterable[str] = (), *, source: str | None = None) -> None:
        self.name = name
        self.what = what
        super().__init__(f"{_where(source)}unknown {what} {name!r}{_suggest(name, known)}")


class InvalidTransition(StatechartError):
    """A transition that breaks the model: inter-level, from an end state, to an unknown state."""


class ParameterMappingError(StatechartError):
    """A required input with no mapping or default, or a mapping that cannot be applied."""

    def __init__(self, chart: str, state: str, parameter: str, message: str, *, source: str | None = None):
        self.chart = chart
        self.state = state
        self.parameter = parameter
        super().__init__(
            f"{_where(source)}chart {chart!r}, state {state!r}, parameter {parameter!r}: {message}"
        )


class ParameterTypeError(StatechartError):
    """A value that does not fit the declared type of a parameter."""


class ConditionError(StatechartError):
    """A condition or guard expression that cannot be parsed or does not fit its data."""


class ProfileError(StatechartError):
    """A profile tree with an unknown parent, a cycle, or a value of the wrong type."""


class GroupNotReady(StatechartError, InternalError):
    """A chart was started while services it depends on are missing."""

    def __init__(self, group: str, chart: str, missing: Iterable[str]) -> None:
        self.group = group
        self.chart = chart
        self.missing = tuple(sorted(missing))
        super().__init__(
            f"group {group!r} cannot start chart {chart!r}: missing services {', '.join(self.missing)}"
        )


class RemoteGroupError(StatechartError, InternalError):
    """A remote group that cannot be started, or does not offer the state asked for."""


class InterpreterError(StatechartError, InternalError):
    """Misuse of an interpreter (starting it twice, sending to a stopped chart)."""


class ClockWentBack(StatechartError, InternalError, ValueError):
    """A simulated clock asked to move back in time (a bug of the code driving it: the
    time of a clock only grows)."""


class NotABehaviour(StatechartError, InternalError, TypeError):
    """Something registered as a state behaviour that is no StateBehaviour subclass (a bug
    of the registering code)."""


class NotActive(StatechartError, InternalError, KeyError):
    """A configuration snapshot asked for a state that was not active when it was taken (a
    bug of the caller: the active paths are the snapshot's ``configuration``)."""

    def __init__(self, path: str, active: Iterable[str]) -> None:
        self.path = path
        super().__init__(f"{path!r} is not active; active: {', '.join(active) or 'none'}")

    def __str__(self) -> str:
        return str(self.args[0])  # the message as written: KeyError's own str quotes it
