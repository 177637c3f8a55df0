"""The goal language: parser with line/column errors, typed syntax tree, checks, goal files."""

from domains.goal.ast import (
    And,
    AtLeast,
    Atom,
    Const,
    Effect,
    Equals,
    Exists,
    Forall,
    Formula,
    Imply,
    Not,
    Or,
    Truth,
    TypedVar,
    Var,
    lower_counts,
    nnf,
    to_text,
)
from domains.goal.check import Vocabulary, check_goal
from domains.goal.files import GoalSpec, load_goal_file, parse_goal_text
from domains.goal.parser import goal_of_problem_text, parse_effects, parse_formula

__all__ = [
    "And",
    "AtLeast",
    "Atom",
    "Const",
    "Effect",
    "Equals",
    "Exists",
    "Forall",
    "Formula",
    "GoalSpec",
    "Imply",
    "Not",
    "Or",
    "Truth",
    "TypedVar",
    "Var",
    "Vocabulary",
    "check_goal",
    "goal_of_problem_text",
    "load_goal_file",
    "lower_counts",
    "nnf",
    "parse_effects",
    "parse_formula",
    "parse_goal_text",
    "to_text",
]
