"""Load charts from YAML or JSON files in explicit stages: parse, schema, build, validate.

Each stage has its own failure, and every error names the file, the line and the path
inside the document (``states[2].transitions[0].target``), so a chart author can go
straight to the mistake. Nothing in a file is evaluated as code: behaviours, converters
and transition functions are names looked up in :class:`Extensions`, and conditions are
parsed into the typed AST of :mod:`skills.statechart.conditions`.

The format (see ``docs/statecharts.md``)::

    chart: Fetch                  # the chart's name; root defaults to it
    include: [common.yaml]        # templates from other files (relative paths)
    observers: {hand: {pose: pose, force: vector3}}
    profiles: [{name: root, defaults: {Search: {timeout: 5.0}}}]
    states:
      - name: Fetch
        inputs: {object: entity, speed: {type: float, default: 0.5}}
        outputs: {pose: {type: pose, optional: true}}
        substates:
          - {name: Find, state: Search}
          - {name: Done, kind: end}
        initial: {target: Find, mappings: [{from: parent.input.object, to: what}]}
        transitions:
          - source: Find
            event: found
            target: Done
            mappings: [{from: output.pose, to: parent.output.pose}]
"""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jsonschema
import yaml

from knowledge.textfile import TextFileError, read_user_text, yaml_node_problem
from skills.statechart.behaviour import Extensions
from skills.statechart.conditions import parse_condition
from skills.statechart.errors import ChartLoadError, ConditionError, StatechartError
from skills.statechart.model import (
    NO_DEFAULT,
    ChartSpec,
    ConditionSpec,
    InitialSpec,
    MappingSource,
    MappingSpec,
    MappingTarget,
    ObserverSpec,
    ParameterSpec,
    StateSpec,
    SubstateKind,
    SubstateSpec,
    TimerSpec,
    TransitionSpec,
)
from skills.statechart.profiles import Profile, ProfileTree
from skills.statechart.validation import validate_chart

__all__ = [
    "SCHEMA",
    "Document",
    "format_path",
    "load_chart",
    "load_chart_text",
    "load_profiles",
    "parse_document",
]

logger = logging.getLogger(__name__)

_NAME = {"type": "string", "pattern": r"^[A-Za-z_][A-Za-z0-9_\-]*$"}
_PARAM = {
    "anyOf": [
        {"type": "string"},
        {
            "type": "object",
            "properties": {
                "type": {"type": "string"},
                "optional": {"type": "boolean"},
                "default": {},
                "description": {"type": "string"},
            },
            "required": ["type"],
            "additionalProperties": False,
        },
    ]
}
_PARAMS = {"type": "object", "additionalProperties": _PARAM}
_MAPPING = {
    "type": "object",
    "properties": {
        "from": {
            "type": "string",
            "pattern": r"^(output|parent\.input|parent\.local|event)\.[A-Za-z_][A-Za-z0-9_]*$",
        },
        "value": {},
        "to": {
            "type": "string",
            "pattern": r"^((input|parent\.local|parent\.output)\.)?[A-Za-z_][A-Za-z0-9_]*$",
        },
        "via": {"type": "string"},
    },
    "required": ["to"],
    "oneOf": [{"required": ["from"]}, {"required": ["value"]}],
    "additionalProperties": False,
}
_SUBSTATE = {
    "type": "object",
    "properties": {
        "name": _NAME,
        "kind": {"enum": [k.value for k in SubstateKind]},
        "state": _NAME,
        "group": {"type": "string"},
        "state_input": {"type": "string"},
        "spread_input": {"type": "string"},
        "timers": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {"event": {"type": "string"}, "after": {"type": ["number", "string"]}},
                "required": ["event", "after"],
                "additionalProperties": False,
            },
        },
        "conditions": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {"event": {"type": "string"}, "when": {"type": "string"}},
                "required": ["event", "when"],
                "additionalProperties": False,
            },
        },
    },
    "required": ["name"],
    "additionalProperties": False,
}
_TRANSITION = {
    "type": "object",
    "properties": {
        "source": {"type": "string"},
        "event": {"type": "string", "minLength": 1},
        "target": {"type": "string"},
        "guard": {"type": "string"},
        "function": {"type": "string"},
        "mappings": {"type": "array", "items": _MAPPING},
    },
    "required": ["source", "event", "target"],
    "additionalProperties": False,
}
_STATE = {
    "type": "object",
    "properties": {
        "name": _NAME,
        "description": {"type": "string"},
        "behaviour": {"type": "string"},
        "requires": {"type": "array", "items": {"type": "string"}},
        "inputs": _PARAMS,
        "locals": _PARAMS,
        "outputs": _PARAMS,
        "substates": {"type": "array", "items": _SUBSTATE},
        "initial": {
            "anyOf": [
                {"type": "string"},
                {
                    "type": "object",
                    "properties": {
                        "target": {"type": "string"},
                        "mappings": {"type": "array", "items": _MAPPING},
                    },
                    "required": ["target"],
                    "additionalProperties": False,
                },
            ]
        },
        "transitions": {"type": "array", "items": _TRANSITION},
    },
    "required": ["name"],
    "additionalProperties": False,
}
_PROFILE = {
    "type": "object",
    "properties": {
        "name": {"type": "string"},
        "parent": {"type": ["string", "null"]},
        "defaults": {"type": "object", "additionalProperties": {"type": "object"}},
        "config": {"type": "object"},
    },
    "required": ["name"],
    "additionalProperties": False,
}

#: JSON schema of a chart file (stage 2).
SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "type": "object",
    "properties": {
        "chart": _NAME,
        "root": _NAME,
        "group": {"type": "string"},
        "description": {"type": "string"},
        "include": {"type": "array", "items": {"type": "string"}},
        "observers": {
            "type": "object",
            "additionalProperties": {"type": "object", "additionalProperties": {"type": "string"}},
        },
        "profiles": {"type": "array", "items": _PROFILE},
        "states": {"type": "array", "items": _STATE},
    },
    "required": ["chart"],
    "additionalProperties": False,
}


def format_path(path: tuple[str | int, ...]) -> str:
    """``("states", 2, "transitions", 0, "target")`` -> ``states[2].transitions[0].target``."""
    out = ""
    for p in path:
        if isinstance(p, int):
            out += f"[{p}]"
        else:
            out += f".{p}" if out else str(p)
    return out


@dataclass(frozen=True)
class Document:
    """A parsed file: plain data plus the line of every node (by path)."""

    source: str
    data: Any
    lines: Mapping[tuple[str | int, ...], int]

    def line(self, path: tuple[str | int, ...]) -> int | None:
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return self.lines.get((), None)

    def origin(self, path: tuple[str | int, ...]) -> str:
        line = self.line(path)
        where = self.source if line is None else f"{self.source}:{line}"
        return f"{where} at {format_path(path)}" if path else where

    def error(self, path: tuple[str | int, ...], message: str) -> ChartLoadError:
        return ChartLoadError(self.source, message, line=self.line(path), path=format_path(path) or None)


#: libyaml's parser where PyYAML was built with it: the same nodes and marks, several times
#: faster (a skill runs its chart file through here each time it starts)
_Loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def parse_document(text: str, source: str = "<string>") -> Document:
    """Stage 1: parse YAML (or JSON) and record the line of every node."""
    loader = _Loader(text)
    try:
        node = loader.get_single_node()
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = mark.line + 1 if mark is not None else None
        problem = getattr(exc, "problem", None) or str(exc)
        raise ChartLoadError(source, f"not valid YAML/JSON: {problem}", line=line) from exc
    except RecursionError:
        raise ChartLoadError(source, "nested too deeply to read") from None
    finally:
        loader.dispose()
    if node is None:
        raise ChartLoadError(source, "the file is empty; a chart needs at least 'chart' and 'states'")
    lines: dict[tuple[str | int, ...], int] = {}
    try:
        too_large = yaml_node_problem(node)
        if too_large is not None:
            raise ChartLoadError(source, too_large)
        data = _convert(loader, node, (), lines, source)
    except RecursionError:
        raise ChartLoadError(source, "nested too deeply to read") from None
    return Document(source, data, lines)


def _convert(
    loader: yaml.SafeLoader, node: yaml.Node, path: tuple[str | int, ...], lines: dict[Any, int], source: str
) -> Any:
    lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Any] = {}
        for knode, vnode in node.value:
            key = loader.construct_object(knode)
            if not isinstance(key, str):
                key = str(key)
            if key in out:
                raise ChartLoadError(
                    source,
                    f"key {key!r} appears twice",
                    line=knode.start_mark.line + 1,
                    path=format_path(path) or None,
                )
            out[key] = _convert(loader, vnode, (*path, key), lines, source)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_convert(loader, v, (*path, i), lines, source) for i, v in enumerate(node.value)]
    return loader.construct_object(node)


def check_schema(doc: Document) -> None:
    """Stage 2: the document against :data:`SCHEMA`; the error names the failing path and line."""
    validator = jsonschema.Draft202012Validator(SCHEMA)
    errors = list(validator.iter_errors(doc.data))
    if not errors:
        return
    best = jsonschema.exceptions.best_match(errors)
    assert best is not None
    deepest = best
    while deepest.context:
        deepest = jsonschema.exceptions.best_match(deepest.context) or deepest
        if not deepest.context:
            break
    path = tuple(deepest.absolute_path)
    message = deepest.message
    if deepest.validator == "additionalProperties":
        allowed = sorted(deepest.schema.get("properties", {}))
        message += f"; allowed keys: {', '.join(allowed)}" if allowed else ""
    raise doc.error(path, message)


class _Builder:
    """Stage 3: plain data -> specs, each carrying its origin (file:line at path)."""

    def __init__(self, doc: Document) -> None:
        self.doc = doc

    def params(
        self, data: Mapping[str, Any] | None, path: tuple[str | int, ...]
    ) -> tuple[ParameterSpec, ...]:
        out = []
        for key, value in (data or {}).items():
            if isinstance(value, str):
                out.append(ParameterSpec(key, value))
            else:
                out.append(
                    ParameterSpec(
                        key,
                        value["type"],
                        bool(value.get("optional", False)),
                        value.get("default", NO_DEFAULT),
                        value.get("description", ""),
                    )
                )
        return tuple(out)

    def mapping(self, data: Mapping[str, Any], path: tuple[str | int, ...]) -> MappingSpec:
        to = str(data["to"])
        target = MappingTarget.INPUT
        for t in (MappingTarget.PARENT_LOCAL, MappingTarget.PARENT_OUTPUT, MappingTarget.INPUT):
            prefix = t.value + "."
            if to.startswith(prefix):
                target = t
                to = to[len(prefix) :]
                break
        via = data.get("via")
        if "from" in data:
            src_text = str(data["from"])
            for s in (
                MappingSource.PARENT_INPUT,
                MappingSource.PARENT_LOCAL,
                MappingSource.OUTPUT,
                MappingSource.EVENT,
            ):
                prefix = s.value + "."
                if src_text.startswith(prefix):
                    return MappingSpec(s, to, key=src_text[len(prefix) :], target=target, via=via)
            raise self.doc.error((*path, "from"), f"unknown mapping source {src_text!r}")
        return MappingSpec(MappingSource.VALUE, to, value=data["value"], target=target, via=via)

    def condition(self, text: str, path: tuple[str | int, ...]) -> Any:
        try:
            return parse_condition(text)
        except ConditionError as exc:
            raise self.doc.error(path, str(exc)) from None

    def state(self, data: Mapping[str, Any], path: tuple[str | int, ...]) -> StateSpec:
        doc = self.doc
        subs = []
        for i, s in enumerate(data.get("substates", [])):
            sp = (*path, "substates", i)
            kind = SubstateKind(s.get("kind", "local"))
            state = s.get("state")
            if kind is SubstateKind.LOCAL and state is None:
                state = s["name"]
            timers = tuple(TimerSpec(t["event"], t["after"]) for t in s.get("timers", []))
            conds = tuple(
                ConditionSpec(c["event"], self.condition(c["when"], (*sp, "conditions", j, "when")))
                for j, c in enumerate(s.get("conditions", []))
            )
            subs.append(
                SubstateSpec(
                    s["name"],
                    kind,
                    state,
                    s.get("group"),
                    s.get("state_input"),
                    timers,
                    conds,
                    doc.origin(sp),
                    s.get("spread_input"),
                )
            )
        initial = None
        init = data.get("initial")
        if init is not None:
            ip = (*path, "initial")
            if isinstance(init, str):
                initial = InitialSpec(init, (), doc.origin(ip))
            else:
                maps = tuple(
                    self.mapping(m, (*ip, "mappings", j)) for j, m in enumerate(init.get("mappings", []))
                )
                initial = InitialSpec(init["target"], maps, doc.origin(ip))
        trans = []
        for i, t in enumerate(data.get("transitions", [])):
            tp = (*path, "transitions", i)
            maps = tuple(self.mapping(m, (*tp, "mappings", j)) for j, m in enumerate(t.get("mappings", [])))
            guard = self.condition(t["guard"], (*tp, "guard")) if "guard" in t else None
            trans.append(
                TransitionSpec(
                    t["source"], t["event"], t["target"], maps, guard, t.get("function"), doc.origin(tp)
                )
            )
        return StateSpec(
            name=data["name"],
            inputs=self.params(data.get("inputs"), (*path, "inputs")),
            locals=self.params(data.get("locals"), (*path, "locals")),
            outputs=self.params(data.get("outputs"), (*path, "outputs")),
            substates=tuple(subs),
            initial=initial,
            transitions=tuple(trans),
            behaviour=data.get("behaviour"),
            requires=tuple(data.get("requires", ())),
            description=data.get("description", ""),
            origin=doc.origin(path),
        )


def _build(
    doc: Document, ext: Extensions, library: Mapping[str, StateSpec], seen: tuple[Path, ...]
) -> ChartSpec:
    data = doc.data
    builder = _Builder(doc)
    states: dict[str, StateSpec] = dict(library)
    observers: dict[str, ObserverSpec] = {}
    base = Path(doc.source).parent
    for i, inc in enumerate(data.get("include", [])):
        inc_path = (base / inc).resolve()
        if inc_path in seen:
            raise doc.error(("include", i), f"include cycle through {inc_path}")
        if not inc_path.is_file():
            raise doc.error(("include", i), f"included file {inc_path} does not exist")
        sub = _load(inc_path, ext, {}, (*seen, inc_path), validate=False)
        states.update(sub.states)
        observers.update(sub.observers)
    own: set[str] = set()
    for i, s in enumerate(data.get("states", [])):
        spec = builder.state(s, ("states", i))
        if spec.name in own:
            raise doc.error(("states", i, "name"), f"state {spec.name!r} is defined twice in this file")
        own.add(spec.name)
        states[spec.name] = spec
    for name, fields in data.get("observers", {}).items():
        observers[name] = ObserverSpec(name, dict(fields))
    root = data.get("root", data["chart"])
    if root not in states:
        path: tuple[str | int, ...] = ("root",) if "root" in data else ("chart",)
        known = ", ".join(sorted(states)) or "none"
        raise doc.error(path, f"the root state {root!r} is not defined (states: {known})")
    return ChartSpec(
        data["chart"], root, states, observers, data.get("group"), data.get("description", ""), doc.source
    )


def _load(
    path: Path, ext: Extensions, library: Mapping[str, StateSpec], seen: tuple[Path, ...], *, validate: bool
) -> ChartSpec:
    try:
        text = read_user_text(path)
    except TextFileError as exc:
        raise ChartLoadError(str(path), exc.reason) from None
    return load_chart_text(text, str(path), extensions=ext, library=library, validate=validate, _seen=seen)


def load_chart_text(
    text: str,
    source: str = "<string>",
    *,
    extensions: Extensions | None = None,
    library: Mapping[str, StateSpec] | None = None,
    validate: bool = True,
    _seen: tuple[Path, ...] = (),
) -> ChartSpec:
    """Parse, schema-check, build and validate a chart given as text.

    Args:
        source: the file name used in error messages and for relative includes.
        library: templates defined elsewhere that this chart may use.
    """
    ext = extensions or Extensions.default()
    doc = parse_document(text, source)
    check_schema(doc)
    chart = _build(doc, ext, library or {}, _seen)
    if validate:
        try:
            validate_chart(chart, ext)
        except ChartLoadError:
            raise
        except StatechartError:
            raise
    return chart


def load_chart(
    path: str | Path, *, extensions: Extensions | None = None, library: Mapping[str, StateSpec] | None = None
) -> ChartSpec:
    """Load and validate the chart file ``path`` (YAML or JSON)."""
    p = Path(path).resolve()
    return _load(p, extensions or Extensions.default(), library or {}, (p,), validate=True)


def load_profiles(path: str | Path) -> ProfileTree:
    """The ``profiles`` section of a chart or profile file as a :class:`ProfileTree`."""
    p = Path(path)
    try:
        text = read_user_text(p)
    except TextFileError as exc:
        raise ChartLoadError(str(p), exc.reason) from None
    doc = parse_document(text, str(p))
    data = doc.data if isinstance(doc.data, Mapping) else {}
    raw = data.get("profiles", [])
    if not isinstance(raw, list):
        raise doc.error(("profiles",), "'profiles' must be a list of profiles")
    validator = jsonschema.Draft202012Validator(_PROFILE)
    out = []
    for i, item in enumerate(raw):
        for err in validator.iter_errors(item):
            raise doc.error(("profiles", i, *err.absolute_path), err.message)
        out.append(
            Profile(item["name"], item.get("parent"), item.get("defaults", {}), item.get("config", {}))
        )
    return ProfileTree(out)
