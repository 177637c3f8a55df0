"""Exceptions of the long-term memory.

The store itself reports :class:`knowledge.errors.StoreError` (a file that is not a
taskexec store, a damaged file, a newer schema); the classes here name bad records and bad
operator files, so that a caller can tell "the data you gave is wrong" from "the disk is".
"""

from __future__ import annotations

from knowledge.errors import KnowledgeError, StoreError, located

__all__ = [
    "ExperimentError",
    "ObservationError",
    "OperatorError",
    "OperatorFileError",
    "StoreError",
]


class ObservationError(KnowledgeError):
    """An observation with an empty class or instance name, or a non-finite time."""


class OperatorError(KnowledgeError):
    """An operator specification that breaks the rules (names, parameters, PDDL text, counts)."""


class OperatorFileError(OperatorError):
    """An operator file that cannot be read, parsed, or breaks the schema.

    The message names the file, the line where one is known, and the field path
    (``operators[2].effects[0].literal``).
    """

    def __init__(
        self, source: str, message: str, *, line: int | None = None, field: str | None = None
    ) -> None:
        self.source = source
        self.line = line
        self.field = field
        self.detail = message
        super().__init__(located(source, message, line, field))


class ExperimentError(KnowledgeError):
    """An execution experiment with missing or malformed fields."""
