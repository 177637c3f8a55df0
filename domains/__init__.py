"""Planning domains generated from the robot's memory, the goal language, PDDL dumps, planners.

Typical use::

    from domains import plan_goal
    result = plan_goal(memory, "(objectAt salad_bowl sideboard)")
    result.status, [str(s) for s in result.steps], result.reason
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from domains.errors import (
        ArityError,
        DomainError,
        GoalFileError,
        GoalSyntaxError,
        MissingProvider,
        NoInstance,
        TypeMismatch,
        UnknownConstant,
        UnknownPlanner,
        UnknownPredicate,
        UnknownType,
    )
    from domains.generate import (
        DomainInputs,
        GeneratedProblem,
        build_model,
        generate,
        inputs_from_memory,
        to_up,
    )
    from domains.goal import GoalSpec, load_goal_file, parse_formula, parse_goal_text
    from domains.model import DomainModel, Entity, NameMap, Operator
    from domains.pddl import dump, problem_to_pddl
    from domains.planners import DEFAULT_PLANNER, PlannerResult, PlanStatus, default_planners
    from domains.planning import PlanningResult, PlanStep, plan_goal
    from domains.providers import ProviderConfig, ProviderRegistry, default_registry

__all__ = [
    "DEFAULT_PLANNER",
    "ArityError",
    "DomainError",
    "DomainInputs",
    "DomainModel",
    "Entity",
    "GeneratedProblem",
    "GoalFileError",
    "GoalSpec",
    "GoalSyntaxError",
    "MissingProvider",
    "NameMap",
    "NoInstance",
    "Operator",
    "PlanStatus",
    "PlanStep",
    "PlannerResult",
    "PlanningResult",
    "ProviderConfig",
    "ProviderRegistry",
    "TypeMismatch",
    "UnknownConstant",
    "UnknownPlanner",
    "UnknownPredicate",
    "UnknownType",
    "build_model",
    "default_planners",
    "default_registry",
    "dump",
    "generate",
    "inputs_from_memory",
    "load_goal_file",
    "parse_formula",
    "parse_goal_text",
    "plan_goal",
    "problem_to_pddl",
    "to_up",
]

#: where each public name lives: loaded on first use (PEP 562), so that importing the
#: package (or one of its modules, such as the goal language) does not import unified-planning
_WHERE: dict[str, str] = {
    "ArityError": "domains.errors",
    "DEFAULT_PLANNER": "domains.planners",
    "DomainError": "domains.errors",
    "DomainInputs": "domains.generate",
    "DomainModel": "domains.model",
    "Entity": "domains.model",
    "GeneratedProblem": "domains.generate",
    "GoalFileError": "domains.errors",
    "GoalSpec": "domains.goal",
    "GoalSyntaxError": "domains.errors",
    "MissingProvider": "domains.errors",
    "NameMap": "domains.model",
    "NoInstance": "domains.errors",
    "Operator": "domains.model",
    "PlanStatus": "domains.planners",
    "PlanStep": "domains.planning",
    "PlannerResult": "domains.planners",
    "PlanningResult": "domains.planning",
    "ProviderConfig": "domains.providers",
    "ProviderRegistry": "domains.providers",
    "TypeMismatch": "domains.errors",
    "UnknownConstant": "domains.errors",
    "UnknownPlanner": "domains.errors",
    "UnknownPredicate": "domains.errors",
    "UnknownType": "domains.errors",
    "build_model": "domains.generate",
    "default_planners": "domains.planners",
    "default_registry": "domains.providers",
    "dump": "domains.pddl",
    "generate": "domains.generate",
    "inputs_from_memory": "domains.generate",
    "load_goal_file": "domains.goal",
    "parse_formula": "domains.goal",
    "parse_goal_text": "domains.goal",
    "plan_goal": "domains.planning",
    "problem_to_pddl": "domains.pddl",
    "to_up": "domains.generate",
}


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'domains' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
