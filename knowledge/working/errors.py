"""Errors specific to the working memory.

Shared errors (unknown class, unknown or duplicate instance, bad pose or covariance) come
from :mod:`knowledge.errors`; the ones here cover what only a time-stamped, fused memory
can get wrong: time running backwards, a localizer confidence out of range, an attachment
that would form a cycle, a configuration value out of range.
"""

from __future__ import annotations

from knowledge.errors import KnowledgeError

__all__ = [
    "InvalidAttachment",
    "InvalidConfidence",
    "InvalidConfig",
    "InvalidValue",
    "TimeWentBackwards",
    "WorkingMemoryError",
]


class WorkingMemoryError(KnowledgeError):
    """Something given to the working memory is not valid."""


class TimeWentBackwards(WorkingMemoryError):
    """An update stamped earlier than the memory's current time."""

    def __init__(self, what: str, time: float, now: float) -> None:
        self.time = time
        self.now = now
        super().__init__(
            f"{what}: time {time!r} is before the memory's current time {now!r}; "
            "updates must come in time order (time >= memory.time)"
        )


class InvalidConfidence(WorkingMemoryError):
    """A localizer confidence outside (0, 1]."""

    def __init__(self, what: str, confidence: object) -> None:
        self.confidence = confidence
        super().__init__(f"{what}: confidence {confidence!r} must be a number in (0, 1]")


class InvalidValue(WorkingMemoryError):
    """A scalar, name or mapping argument that is out of range or of the wrong type."""


class InvalidAttachment(WorkingMemoryError):
    """An attach request that names no holder, the object itself, or would form a cycle."""


class InvalidConfig(WorkingMemoryError):
    """A :class:`~knowledge.working.config.WorkingMemoryConfig` value out of range."""
