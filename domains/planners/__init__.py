"""Planner adapters over unified-planning's OneshotPlanner, with enforced timeouts."""

from domains.planners.base import Planner, PlannerResult, PlanStatus, Step
from domains.planners.engines import FastDownwardPlanner, PyperplanPlanner, RacePlanner, strips_problem
from domains.planners.registry import DEFAULT_PLANNER, PlannerRegistry, default_planners

__all__ = [
    "DEFAULT_PLANNER",
    "FastDownwardPlanner",
    "PlanStatus",
    "Planner",
    "PlannerRegistry",
    "PlannerResult",
    "PyperplanPlanner",
    "RacePlanner",
    "Step",
    "default_planners",
    "strips_problem",
]
