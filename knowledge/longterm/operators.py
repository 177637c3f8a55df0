"""The operator library: planning operators linked to the statecharts that execute them.

An Object-Action Complex (dissertation §6.6) joins three things: a prediction (the
planning operator's precondition and effects), an execution (the statechart that runs
it on the robot) and a success measure (trials and successes, updated after every run).
:class:`OperatorSpec` is that record; the long-term memory stores it, the ``domains``
package turns it into a planning action, and the execution monitor reads the
``observable`` flag of each effect to decide which effects to check by perception and
which to write into memory.

The record also says how a step's arguments reach the statechart: ``inputs`` maps some
of the operator's parameters onto inputs of its chart (``?o -> object``); parameters not
named there (the robot itself, the start of a move) are not passed. The OAC executor reads
this mapping from the library, so a new operator needs its data file entry and its chart,
no code.

Operator files are YAML, loaded in stages (parse, schema check, build), each with errors
that name the file, the line and the field path; see :func:`load_operator_file`.
"""

from __future__ import annotations

import json
import logging
import math
import re
import sqlite3
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from knowledge.longterm.errors import OperatorError, OperatorFileError
from knowledge.longterm.pddl_text import (
    NAME_PATTERN,
    VARIABLE_PATTERN,
    PddlTextError,
    check_expression,
    check_literal,
    parse_typed_parameters,
)

__all__ = [
    "CHART_INPUT_PATTERN",
    "OPERATOR_FILE_SCHEMA",
    "EffectSpec",
    "OperatorSpec",
    "Parameter",
    "increment_trial",
    "load_operator_file",
    "load_operator_text",
    "select_operator",
    "select_operators",
    "upsert_operator",
]

logger = logging.getLogger(__name__)

#: what a statechart input key looks like (the statechart files' parameter keys)
CHART_INPUT_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _input_problem(param: object, key: object, parameters: Iterable[str]) -> str | None:
    """Why ``param -> key`` is not a valid entry of an operator's ``inputs``, or None."""
    names = list(parameters)
    if not isinstance(param, str) or not VARIABLE_PATTERN.fullmatch(param):
        hint = (
            f" (in a YAML flow mapping an unquoted '?{param}' reads as {param!r}: quote it)"
            if isinstance(param, str) and f"?{param}" in names
            else ""
        )
        return f"{param!r} is not a parameter variable such as '?o'{hint}; parameters: {', '.join(names)}"
    if param not in names:
        return f"maps {param}, which the operator does not declare; parameters: {', '.join(names)}"
    if not isinstance(key, str) or not CHART_INPUT_PATTERN.fullmatch(key):
        return (
            f"{param} -> {key!r}: a chart input must be a name of letters, digits and '_' "
            "that does not start with a digit"
        )
    return None


@dataclass(frozen=True)
class Parameter:
    """A typed operator parameter: ``name`` is a PDDL variable (``?o``), ``type`` a class name."""

    name: str
    type: str

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not VARIABLE_PATTERN.fullmatch(self.name):
            raise OperatorError(f"parameter name {self.name!r} must be a PDDL variable such as '?o'")
        if not isinstance(self.type, str) or not NAME_PATTERN.fullmatch(self.type):
            raise OperatorError(f"parameter {self.name}: type {self.type!r} is not a PDDL name")


@dataclass(frozen=True)
class EffectSpec:
    """One effect literal (``"(inHand ?o ?h)"``, ``"(not (open ?d))"``) and whether perception can see it."""

    expression: str
    observable: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.expression, str):
            raise OperatorError(f"effect expression must be text, got {self.expression!r}")
        if not isinstance(self.observable, bool):
            raise OperatorError(
                f"effect {self.expression}: observable must be true or false, got {self.observable!r}"
            )
        try:
            check_literal(self.expression)
        except PddlTextError as exc:
            raise OperatorError(f"effect {self.expression!r}: {exc}") from None

    @property
    def positive(self) -> bool:
        """False for ``(not ...)`` effects (delete effects)."""
        return check_literal(self.expression)[0]

    @property
    def predicate(self) -> str:
        """The predicate name of the literal."""
        return check_literal(self.expression)[1]


@dataclass(frozen=True)
class OperatorSpec:
    """A planning operator with its statechart and statistics (an Object-Action Complex).

    Attributes:
        name: operator name (PDDL-safe), unique in the library.
        parameters: typed parameters, in call order.
        precondition: PDDL expression text over the parameters (``""`` for none);
            ``forall``/``exists`` may bind further variables.
        effects: effect literals, each flagged observable or not.
        statechart: name of the statechart that executes the operator.
        trials: how often the operator was executed.
        successes: how many of those runs succeeded (``<= trials``).
        cost: planning cost of one application (> 0).
        inputs: ``(parameter, chart input)`` pairs, in file order: which parameters the
            executor passes to the statechart, under which input names (each parameter and
            each input at most once); see :meth:`chart_inputs`.
    """

    name: str
    parameters: tuple[Parameter, ...]
    precondition: str
    effects: tuple[EffectSpec, ...]
    statechart: str
    trials: int = 0
    successes: int = 0
    cost: float = 1.0
    inputs: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "parameters", tuple(self.parameters))
        object.__setattr__(self, "effects", tuple(self.effects))
        if isinstance(self.inputs, Mapping):
            object.__setattr__(self, "inputs", tuple(self.inputs.items()))
        if not isinstance(self.name, str) or not NAME_PATTERN.fullmatch(self.name):
            raise OperatorError(f"operator name {self.name!r} is not a PDDL name (letters, digits, '_', '-')")
        where = f"operator {self.name!r}"
        for p in self.parameters:
            if not isinstance(p, Parameter):
                raise OperatorError(f"{where}: parameters must be Parameter records, got {p!r}")
        names = [p.name for p in self.parameters]
        duplicates = sorted({n for n in names if names.count(n) > 1})
        if duplicates:
            raise OperatorError(f"{where}: parameter {', '.join(duplicates)} declared more than once")
        if not isinstance(self.precondition, str):
            raise OperatorError(f"{where}: precondition must be PDDL text, got {self.precondition!r}")
        try:
            check_expression(self.precondition, names)
        except PddlTextError as exc:
            raise OperatorError(f"{where}: precondition: {exc}") from None
        if not self.effects:
            raise OperatorError(f"{where}: needs at least one effect")
        for e in self.effects:
            if not isinstance(e, EffectSpec):
                raise OperatorError(f"{where}: effects must be EffectSpec records, got {e!r}")
            try:
                check_literal(e.expression, names)
            except PddlTextError as exc:
                raise OperatorError(f"{where}: effect {e.expression!r}: {exc}") from None
        if not isinstance(self.statechart, str) or not NAME_PATTERN.fullmatch(self.statechart):
            raise OperatorError(f"{where}: statechart name {self.statechart!r} is not a valid name")
        for what, value in (("trials", self.trials), ("successes", self.successes)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise OperatorError(f"{where}: {what} must be a non-negative integer, got {value!r}")
        if self.successes > self.trials:
            raise OperatorError(f"{where}: successes ({self.successes}) exceed trials ({self.trials})")
        if (
            isinstance(self.cost, bool)
            or not isinstance(self.cost, int | float)
            or not math.isfinite(self.cost)
        ):
            raise OperatorError(f"{where}: cost must be a finite number, got {self.cost!r}")
        if self.cost <= 0:
            raise OperatorError(f"{where}: cost must be positive, got {self.cost!r}")
        object.__setattr__(self, "cost", float(self.cost))
        self._check_inputs(where, names)

    def _check_inputs(self, where: str, names: list[str]) -> None:
        items = self.inputs if isinstance(self.inputs, tuple | list) else None
        if items is None or not all(isinstance(i, tuple | list) and len(i) == 2 for i in items):
            raise OperatorError(
                f"{where}: inputs must map parameters onto chart inputs "
                f"((parameter, input) pairs), got {self.inputs!r}"
            )
        pairs = tuple((param, key) for param, key in items)
        object.__setattr__(self, "inputs", pairs)
        seen_params: set[str] = set()
        seen_keys: dict[str, str] = {}
        for param, key in pairs:
            problem = _input_problem(param, key, names)
            if problem is not None:
                raise OperatorError(f"{where}: inputs: {problem}")
            if param in seen_params:
                raise OperatorError(f"{where}: inputs: {param} is mapped more than once")
            if key in seen_keys:
                raise OperatorError(
                    f"{where}: inputs: {seen_keys[key]} and {param} both map onto chart input {key!r}"
                )
            seen_params.add(param)
            seen_keys[key] = param

    @property
    def input_map(self) -> dict[str, str]:
        """Parameter -> chart input (:attr:`inputs` as a dictionary)."""
        return dict(self.inputs)

    def chart_inputs(self, binding: Mapping[str, str]) -> dict[str, str]:
        """The statechart's inputs for a step: each mapped parameter's value under its input name.

        ``binding`` maps parameters to constants (``{"?o": "green_cup", ...}``); parameters
        that are not bound are left out.
        """
        return {key: binding[param] for param, key in self.inputs if param in binding}

    @property
    def success_rate(self) -> float:
        """Laplace estimate of the success probability, ``(successes + 1) / (trials + 2)``.

        Unlike ``successes / trials`` it is defined before the first trial (0.5) and does not
        jump to 0 or 1 after a single run.
        """
        return (self.successes + 1) / (self.trials + 2)

    def observable_effects(self) -> tuple[EffectSpec, ...]:
        """Effects the monitor checks against perception."""
        return tuple(e for e in self.effects if e.observable)

    def unobservable_effects(self) -> tuple[EffectSpec, ...]:
        """Effects the monitor writes into memory instead of checking."""
        return tuple(e for e in self.effects if not e.observable)


# --- the store ---------------------------------------------------------------------------


def _row(spec: OperatorSpec) -> tuple[str, str, str, str, str, int, int, float, str]:
    return (
        spec.name,
        json.dumps([[p.name, p.type] for p in spec.parameters]),
        spec.precondition,
        json.dumps([[e.expression, e.observable] for e in spec.effects]),
        spec.statechart,
        spec.trials,
        spec.successes,
        spec.cost,
        json.dumps([list(pair) for pair in spec.inputs]),
    )


def _spec(row: tuple[Any, ...]) -> OperatorSpec:
    name, parameters, precondition, effects, statechart, trials, successes, cost, inputs = row
    return OperatorSpec(
        name=name,
        parameters=tuple(Parameter(n, t) for n, t in json.loads(parameters)),
        precondition=precondition,
        effects=tuple(EffectSpec(x, bool(o)) for x, o in json.loads(effects)),
        statechart=statechart,
        trials=int(trials),
        successes=int(successes),
        cost=float(cost),
        inputs=tuple((p, k) for p, k in json.loads(inputs)),
    )


_COLUMNS = "name, parameters, precondition, effects, statechart, trials, successes, cost, inputs"


def upsert_operator(conn: sqlite3.Connection, spec: OperatorSpec, *, keep_statistics: bool = True) -> None:
    """Insert or replace ``spec`` inside the caller's transaction.

    With ``keep_statistics`` an operator already in the store keeps its trial and success
    counts (re-loading the operator file must not erase what the robot learned); without
    it the counts of ``spec`` are written.
    """
    conn.execute(
        f"INSERT INTO operators ({_COLUMNS}) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?) "
        "ON CONFLICT(name) DO UPDATE SET parameters = excluded.parameters, "
        "precondition = excluded.precondition, effects = excluded.effects, "
        "statechart = excluded.statechart, cost = excluded.cost, inputs = excluded.inputs"
        + ("" if keep_statistics else ", trials = excluded.trials, successes = excluded.successes"),
        _row(spec),
    )


def select_operators(conn: sqlite3.Connection) -> tuple[OperatorSpec, ...]:
    """All stored operators, by name."""
    return tuple(_spec(r) for r in conn.execute(f"SELECT {_COLUMNS} FROM operators ORDER BY name"))


def select_operator(conn: sqlite3.Connection, name: str) -> OperatorSpec | None:
    """The stored operator ``name``, or None."""
    row = conn.execute(f"SELECT {_COLUMNS} FROM operators WHERE name = ?", (name,)).fetchone()
    return None if row is None else _spec(row)


def increment_trial(conn: sqlite3.Connection, name: str, success: bool) -> bool:
    """Count one run of ``name`` in a single UPDATE (atomic); False if there is no such operator."""
    cur = conn.execute(
        "UPDATE operators SET trials = trials + 1, successes = successes + ? WHERE name = ?",
        (1 if success else 0, name),
    )
    return cur.rowcount == 1


# --- operator files ----------------------------------------------------------------------

_NAME = {"type": "string", "pattern": f"^{NAME_PATTERN.pattern}$"}

#: JSON Schema of an operator file (after YAML parsing).
OPERATOR_FILE_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "taskexec operator library",
    "type": "object",
    "required": ["operators"],
    "additionalProperties": False,
    "properties": {
        "version": {"const": 1},
        "operators": {
            "type": "array",
            "items": {
                "type": "object",
                "required": ["name", "parameters", "precondition", "effects", "statechart"],
                "additionalProperties": False,
                "properties": {
                    "name": _NAME,
                    "parameters": {
                        "type": "string",
                        "description": "PDDL typed list: '?r - robot ?l - location'",
                    },
                    "precondition": {"type": "string"},
                    "effects": {
                        "type": "array",
                        "minItems": 1,
                        "items": {
                            "type": "object",
                            "required": ["literal"],
                            "additionalProperties": False,
                            "properties": {"literal": {"type": "string"}, "observable": {"type": "boolean"}},
                        },
                    },
                    "statechart": _NAME,
                    "inputs": {
                        "type": "object",
                        "description": "operator parameter -> input of the statechart: {'?o': object}",
                        "additionalProperties": {"type": "string"},
                    },
                    "cost": {"type": "number", "exclusiveMinimum": 0},
                },
            },
        },
    },
}

_VALIDATOR = jsonschema.Draft202012Validator(OPERATOR_FILE_SCHEMA)

PathItem = str | int


def _field(path: Iterable[PathItem]) -> str:
    out = ""
    for item in path:
        out += f"[{item}]" if isinstance(item, int) else (f".{item}" if out else str(item))
    return out


def _line(root: yaml.Node | None, path: Iterable[PathItem]) -> int | None:
    """1-based line of the YAML node at ``path`` (or of its deepest existing ancestor)."""
    if root is None:
        return None
    node: yaml.Node = root
    for item in path:
        child: yaml.Node | None = None
        if isinstance(node, yaml.MappingNode):
            for key, value in node.value:
                if isinstance(key, yaml.ScalarNode) and key.value == str(item):
                    child = value
                    break
        elif isinstance(node, yaml.SequenceNode) and isinstance(item, int) and 0 <= item < len(node.value):
            child = node.value[item]
        if child is None:
            break
        node = child
    return int(node.start_mark.line) + 1


def _parse(text: str, source: str) -> tuple[Any, yaml.Node | None]:
    loader: yaml.SafeLoader | None = None
    try:
        loader = yaml.SafeLoader(text)  # the reader rejects control characters already here
        node = loader.get_single_node()
        data = None if node is None else loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = None if mark is None else mark.line + 1
        raise OperatorFileError(source, f"not valid YAML: {exc.problem or exc}", line=line) from None
    except yaml.YAMLError as exc:
        raise OperatorFileError(source, f"not valid YAML: {exc}") from None
    except (ValueError, TypeError, OverflowError, RecursionError) as exc:
        # PyYAML's constructors raise these for values such as an impossible date (2001-13-45).
        raise OperatorFileError(source, f"YAML value cannot be read: {exc}") from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, node


def _build(data: dict[str, Any], root: yaml.Node | None, source: str) -> tuple[OperatorSpec, ...]:
    specs: list[OperatorSpec] = []
    seen: dict[str, int] = {}
    for i, op in enumerate(data["operators"]):
        base: list[PathItem] = ["operators", i]

        def fail(message: str, *sub: PathItem, _base: list[PathItem] = base) -> OperatorFileError:
            path = [*_base, *sub]
            return OperatorFileError(source, message, line=_line(root, path), field=_field(path))

        if op["name"] in seen:
            raise fail(
                f"operator {op['name']!r} is defined twice (first as operators[{seen[op['name']]}])", "name"
            )
        seen[op["name"]] = i
        try:
            typed = parse_typed_parameters(op["parameters"])
        except PddlTextError as exc:
            raise fail(str(exc), "parameters") from None
        names = [n for n, _ in typed]
        try:
            check_expression(op["precondition"], names)
        except PddlTextError as exc:
            raise fail(str(exc), "precondition") from None
        effects: list[EffectSpec] = []
        for j, eff in enumerate(op["effects"]):
            try:
                check_literal(eff["literal"], names)
            except PddlTextError as exc:
                raise fail(str(exc), "effects", j, "literal") from None
            effects.append(EffectSpec(eff["literal"], eff.get("observable", True)))
        inputs = op.get("inputs", {})
        used: dict[str, str] = {}
        for param, key in inputs.items():
            problem = _input_problem(param, key, names)
            if problem is not None:
                raise fail(f"operator {op['name']!r}: {problem}", "inputs", param)
            if key in used:
                raise fail(
                    f"operator {op['name']!r}: {used[key]} and {param} both map onto chart input "
                    f"{key!r}; each input takes one parameter",
                    "inputs",
                    param,
                )
            used[key] = param
        try:
            specs.append(
                OperatorSpec(
                    name=op["name"],
                    parameters=tuple(Parameter(n, t) for n, t in typed),
                    precondition=op["precondition"],
                    effects=tuple(effects),
                    statechart=op["statechart"],
                    cost=op.get("cost", 1.0),
                    inputs=tuple(inputs.items()),
                )
            )
        except OperatorError as exc:
            raise fail(str(exc)) from None
    return tuple(specs)


def load_operator_text(text: str, source: str = "<operators>") -> tuple[OperatorSpec, ...]:
    """Load operators from YAML text; ``source`` names it in error messages.

    Stages: parse (YAML) -> schema check (:data:`OPERATOR_FILE_SCHEMA`) -> build (typed
    parameters, light PDDL check of preconditions and effects, duplicate names).

    Raises:
        OperatorFileError: for any problem, naming ``source``, the line where known and the
            field path. No other exception escapes for bad text.
    """
    data, root = _parse(text, source)
    errors = list(_VALIDATOR.iter_errors(data))
    if errors:
        error = jsonschema.exceptions.best_match(errors)
        assert error is not None
        path = list(error.absolute_path)
        raise OperatorFileError(
            source, error.message, line=_line(root, path), field=_field(path) or "(top level)"
        )
    specs = _build(data, root, source)
    logger.debug("loaded %d operators from %s", len(specs), source)
    return specs


def load_operator_file(path: Path | str) -> tuple[OperatorSpec, ...]:
    """Load the operators of a YAML file (see :func:`load_operator_text`).

    Raises:
        OperatorFileError: the file cannot be read, is not UTF-8, or its content is invalid.
    """
    p = Path(path)
    try:
        text = p.read_bytes().decode("utf-8")
    except OSError as exc:
        raise OperatorFileError(str(p), f"cannot read the operator file: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise OperatorFileError(str(p), f"not UTF-8 text: {exc.reason} at byte {exc.start}") from None
    return load_operator_text(text, str(p))
