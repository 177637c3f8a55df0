"""Frozen pictures of a running chart: the active state at each level and its parameters."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from skills.statechart.errors import NotActive

__all__ = ["ConfigurationSnapshot", "StateSnapshot"]


@dataclass(frozen=True)
class StateSnapshot:
    """One active state: its path, template, kind and a copy of its parameters."""

    path: str
    state: str
    kind: str
    activation: int
    inputs: Mapping[str, Any]
    locals: Mapping[str, Any]
    outputs: Mapping[str, Any]
    entered_at: float


@dataclass(frozen=True)
class ConfigurationSnapshot:
    """The active configuration, outermost state first.

    Attributes:
        states: one entry per active level (root first, leaf last).
        outcome: the end state the root reached, once finished.
    """

    chart: str
    time: float
    states: tuple[StateSnapshot, ...]
    finished: bool
    outcome: str | None
    outputs: Mapping[str, Any]

    @property
    def configuration(self) -> tuple[str, ...]:
        """Active state paths, root first."""
        return tuple(s.path for s in self.states)

    def get(self, path: str) -> StateSnapshot:
        """The active state at ``path``; :class:`NotActive` (a ``KeyError``) naming the active
        paths otherwise."""
        for s in self.states:
            if s.path == path:
                return s
        raise NotActive(path, self.configuration)
