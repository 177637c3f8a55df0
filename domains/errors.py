"""Exceptions of domain generation, the goal language and the planner adapters.

Every error names the bad input and, where a list of valid choices exists, the closest
valid names, so the command line can print one line a person can act on.
"""

from __future__ import annotations

from collections.abc import Iterable

from knowledge.errors import InternalError, TaskexecError, WrongType, close_matches

__all__ = [
    "ArityError",
    "DomainError",
    "GoalFileError",
    "GoalSyntaxError",
    "MissingProvider",
    "NoInstance",
    "NoProblemGenerated",
    "NotAFormula",
    "PlannerFailure",
    "TypeMismatch",
    "UnknownConstant",
    "UnknownPlanner",
    "UnknownPlannerOption",
    "UnknownPredicate",
    "UnknownType",
]


def _hint(name: str, known: Iterable[str]) -> str:
    matches = close_matches(name, known)
    return f"; did you mean {', '.join(repr(m) for m in matches)}?" if matches else ""


def _a(word: str) -> str:
    return ("an " if word[:1].lower() in "aeiou" else "a ") + word


class DomainError(TaskexecError):
    """A planning domain or problem cannot be built from what was given."""


class MissingProvider(DomainError):
    """An operator uses a predicate that no registered predicate provider computes."""

    def __init__(self, predicate: str, known: Iterable[str] = (), *, where: str = "") -> None:
        self.predicate = predicate
        known = sorted(known)
        place = f" (used in {where})" if where else ""
        super().__init__(
            f"no predicate provider for {predicate!r}{place}{_hint(predicate, known)}; "
            f"registered: {', '.join(known)}"
        )


class GoalSyntaxError(DomainError):
    """A goal expression that is not well formed; carries the line and column [1-based]."""

    def __init__(self, message: str, line: int, column: int, source: str = "<goal>") -> None:
        self.line = line
        self.column = column
        self.source = source
        self.detail = message
        super().__init__(f"{source}:{line}:{column}: {message}")


class GoalFileError(DomainError):
    """A goal file that cannot be read or has the wrong shape."""


class UnknownPredicate(DomainError):
    """A goal or operator names a predicate the domain does not have."""

    def __init__(self, name: str, known: Iterable[str], *, line: int = 0, column: int = 0) -> None:
        self.name = name
        known = sorted(known)
        where = f"{line}:{column}: " if line else ""
        super().__init__(
            f"{where}unknown predicate {name!r}{_hint(name, known)}; known predicates: {', '.join(known)}"
        )


class UnknownConstant(DomainError):
    """A goal names an object, agent or location that is neither in memory nor a class."""

    def __init__(self, name: str, known: Iterable[str], *, line: int = 0, column: int = 0) -> None:
        self.name = name
        where = f"{line}:{column}: " if line else ""
        super().__init__(f"{where}unknown constant {name!r}: no such entity in memory{_hint(name, known)}")


class ArityError(DomainError):
    """A predicate used with the wrong number of arguments."""

    def __init__(self, predicate: str, expected: int, got: int, *, line: int = 0, column: int = 0) -> None:
        self.predicate = predicate
        self.expected = expected
        self.got = got
        where = f"{line}:{column}: " if line else ""
        super().__init__(f"{where}predicate {predicate!r} takes {expected} argument(s), got {got}")


class TypeMismatch(DomainError):
    """An argument whose type does not fit the predicate's parameter type."""

    def __init__(
        self,
        predicate: str,
        position: int,
        argument: str,
        expected: str,
        actual: str,
        *,
        line: int = 0,
        column: int = 0,
    ) -> None:
        self.predicate = predicate
        self.argument = argument
        self.expected = expected
        self.actual = actual
        where = f"{line}:{column}: " if line else ""
        super().__init__(
            f"{where}argument {position} of {predicate!r} must be {_a(expected)}; "
            f"{argument!r} is {_a(actual)}"
        )


class UnknownType(DomainError):
    """A quantified variable typed with a name that is not a class of the ontology."""

    def __init__(self, name: str, known: Iterable[str], *, line: int = 0, column: int = 0) -> None:
        self.name = name
        where = f"{line}:{column}: " if line else ""
        super().__init__(f"{where}unknown type {name!r}: not a class of the ontology{_hint(name, known)}")


class NoInstance(DomainError):
    """The goal names a known class that has no instance in memory (not a syntax error).

    The symbol replacement manager catches this to look for the object (``names`` lists
    every such class in the goal, so one call can ask for all of them).
    """

    def __init__(self, names: Iterable[str]) -> None:
        self.names = tuple(dict.fromkeys(names))
        super().__init__("; ".join(f"no instance of {n} in memory" for n in self.names))


class UnknownPlanner(DomainError):
    """A planner name that is not registered."""

    def __init__(self, name: str, known: Iterable[str]) -> None:
        self.name = name
        known = sorted(known)
        super().__init__(f"unknown planner {name!r}{_hint(name, known)}; registered: {', '.join(known)}")


class PlannerFailure(DomainError, InternalError):
    """A planner crashed or reported an internal error (not: unsolvable, timeout)."""


class UnknownPlannerOption(DomainError):
    """A planner setting (pyperplan's search or heuristic) named by a name the engine lacks."""

    def __init__(self, option: str, name: str, known: Iterable[str]) -> None:
        self.option = option
        self.name = name
        known = list(known)
        super().__init__(f"unknown {option} {name!r}{_hint(name, known)}; known: {', '.join(known)}")


class NotAFormula(DomainError, WrongType):
    """A value handed to a function over goal formulas that is no formula node (a bug of the
    caller: the goal parser builds formula nodes only)."""

    def __init__(self, value: object) -> None:
        self.value = value
        super().__init__(f"not a formula: {value!r} (a {type(value).__name__})")


class NoProblemGenerated(DomainError, InternalError, ValueError):
    """A plan result asked for its UP plan that has no generated problem, and none was given
    (a bug of the caller: only a result that reached the planner has one)."""
