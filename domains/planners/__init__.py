"""Planner adapters: Fast Downward through unified-planning in a worker, pyperplan in process,
and the default that tries pyperplan within a work budget, then Fast Downward."""

from domains.planners.base import Planner, PlannerResult, PlanStatus, Step
from domains.planners.engines import FallbackPlanner, FastDownwardPlanner, PyperplanPlanner
from domains.planners.registry import DEFAULT_PLANNER, PlannerRegistry, default_planners

__all__ = [
    "DEFAULT_PLANNER",
    "FallbackPlanner",
    "FastDownwardPlanner",
    "PlanStatus",
    "Planner",
    "PlannerRegistry",
    "PlannerResult",
    "PyperplanPlanner",
    "Step",
    "default_planners",
]
