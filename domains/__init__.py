"""Planning domains generated from the robot's memory, the goal language, PDDL dumps, planners.

Typical use::

    from domains import plan_goal
    result = plan_goal(memory, "(objectAt salad_bowl sideboard)")
    result.status, [str(s) for s in result.steps], result.reason
"""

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
from domains.generate import DomainInputs, GeneratedProblem, build_model, generate, inputs_from_memory, to_up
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
