"""Planner registry: name -> factory, so a user can add an engine without editing ours."""

from __future__ import annotations

from collections.abc import Callable

from domains.errors import UnknownPlanner
from domains.planners.base import Planner
from domains.planners.engines import FallbackPlanner, FastDownwardPlanner, PyperplanPlanner
from knowledge.errors import AlreadyRegistered

__all__ = ["DEFAULT_PLANNER", "PlannerRegistry", "default_planners"]

#: pyperplan within a work budget, then Fast Downward
DEFAULT_PLANNER = "auto"


class PlannerRegistry:
    """Planner name -> zero-argument factory."""

    def __init__(self) -> None:
        self._factories: dict[str, Callable[[], Planner]] = {}

    def register(self, name: str, factory: Callable[[], Planner], *, replace: bool = False) -> None:
        if name in self._factories and not replace:
            raise AlreadyRegistered(f"planner {name!r} is already registered; replace=True replaces it")
        self._factories[name] = factory

    def create(self, name: str) -> Planner:
        try:
            factory = self._factories[name]
        except KeyError:
            raise UnknownPlanner(name, self._factories) from None
        return factory()

    def names(self) -> tuple[str, ...]:
        return tuple(self._factories)


def default_planners() -> PlannerRegistry:
    """A registry with ``auto``, ``fast-downward`` and ``pyperplan``."""
    reg = PlannerRegistry()
    reg.register("auto", FallbackPlanner)
    reg.register("fast-downward", FastDownwardPlanner)
    reg.register("pyperplan", PyperplanPlanner)
    return reg
