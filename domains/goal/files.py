"""Goal files: ``.pddl`` (an expression, or a full problem whose ``:goal`` is used) and
``.yaml`` (``goal:`` plus optional per-object affordance hints). See ``docs/goals.md``.

Loading goes in stages (read, check the shape, parse the goal), each with its own error
naming the file; nothing in the file is evaluated as code.
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from domains.errors import GoalFileError, GoalSyntaxError
from domains.goal.ast import Formula
from domains.goal.parser import goal_of_problem_text, parse_formula
from knowledge.textfile import TextFileError, load_yaml_bounded, read_user_text

__all__ = ["GoalSpec", "load_goal_file", "parse_goal_text"]

logger = logging.getLogger(__name__)

_YAML_KEYS = {"goal", "affordances", "description"}


@dataclass(frozen=True)
class GoalSpec:
    """A goal read from a file or a string.

    Attributes:
        goal: the parsed goal.
        text: the goal's text as written.
        affordances: object name -> affordances the person had in mind ("drink from"),
            hints for the replacement manager when the object is missing.
        source: where it came from (file name or ``<goal>``).
    """

    goal: Formula
    text: str
    affordances: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    source: str = "<goal>"


def parse_goal_text(text: str, source: str = "<goal>") -> GoalSpec:
    """Parse a goal expression, or a full PDDL problem (its ``:goal``)."""
    stripped = text.lstrip()
    if stripped.lower().startswith("(define"):
        return GoalSpec(goal_of_problem_text(text, source), text, {}, source)
    return GoalSpec(parse_formula(text, source=source), text, {}, source)


def load_goal_file(path: Path) -> GoalSpec:
    """Read a ``.pddl`` or ``.yaml``/``.yml`` goal file.

    Raises:
        GoalFileError: unreadable file, unknown suffix, or a YAML file of the wrong shape.
        GoalSyntaxError: the goal expression is malformed (line and column within the goal).
    """
    path = Path(path)
    try:
        text = read_user_text(path)
    except TextFileError as exc:
        raise GoalFileError(f"goal file {path} {exc.reason}") from None
    suffix = path.suffix.lower()
    if suffix == ".pddl":
        return parse_goal_text(text, str(path))
    if suffix in (".yaml", ".yml"):
        return _load_yaml(text, path)
    raise GoalFileError(f"goal file {path}: unknown suffix {path.suffix!r}; use .pddl, .yaml or .yml")


def _load_yaml(text: str, path: Path) -> GoalSpec:
    try:
        data, problem = load_yaml_bounded(yaml.SafeLoader(text))
        if problem is not None:
            raise GoalFileError(f"goal file {path} {problem}")
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
        raise GoalFileError(f"{path}{where}: not valid YAML: {getattr(exc, 'problem', exc)}") from exc
    except RecursionError:
        raise GoalFileError(f"goal file {path} is nested too deeply to read") from None
    if not isinstance(data, dict):
        raise GoalFileError(f"{path}: expected a mapping with a 'goal' key, found {type(data).__name__}")
    unknown = sorted(set(data) - _YAML_KEYS)
    if unknown:
        raise GoalFileError(
            f"{path}: unknown key(s) {', '.join(map(repr, unknown))}; allowed: "
            f"{', '.join(sorted(_YAML_KEYS))}"
        )
    goal_text = data.get("goal")
    if not isinstance(goal_text, str) or not goal_text.strip():
        raise GoalFileError(f"{path}: 'goal' must be a goal expression (a string)")
    raw = data.get("affordances") or {}
    if not isinstance(raw, dict):
        raise GoalFileError(f"{path}: 'affordances' must map object names to affordance lists")
    affordances: dict[str, tuple[str, ...]] = {}
    for name, value in raw.items():
        values = [value] if isinstance(value, str) else value
        if not isinstance(values, list) or not all(isinstance(v, str) for v in values):
            raise GoalFileError(f"{path}: affordances.{name} must be a string or a list of strings")
        affordances[str(name)] = tuple(values)
    line = _goal_line(text)
    try:
        goal = parse_formula(goal_text, source=f"{path} (goal)")
    except GoalSyntaxError as exc:
        raise GoalSyntaxError(exc.detail, exc.line + line, exc.column, f"{path}") from exc
    return GoalSpec(goal, goal_text, affordances, str(path))


def _goal_line(text: str) -> int:
    """Lines before the goal's text in the file (for error positions), when it can be told."""
    node = yaml.compose(text)
    if isinstance(node, yaml.MappingNode):
        for key, value in node.value:
            if getattr(key, "value", None) == "goal":
                style = getattr(value, "style", None)
                return int(value.start_mark.line) + (1 if style in ("|", ">") else 0)
    return 0
