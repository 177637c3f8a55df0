"""A chart compiled for running: the tree of states and transitions the interpreter walks.

The specs (:mod:`skills.statechart.model`) are compiled once into :class:`CompiledState`
nodes with per-event transition tables, behaviour classes looked up, the selected
profile's defaults applied, guards compiled and parameter mappings turned into tuples
of small integers (:class:`Fetch`), so that taking a transition is a dict lookup, a few
dict copies and :func:`apply_mappings`. A dynamic remote state is compiled again, once
per template it turns into (:meth:`ChartCompiler.morph`).
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Mapping
from typing import Any

from skills.statechart.behaviour import Extensions, StateBehaviour, TransitionData
from skills.statechart.conditions import MISSING, FieldRef, compile_condition, to_text
from skills.statechart.errors import (
    ProfileError,
)
from skills.statechart.model import (
    ChartSpec,
    MappingSource,
    MappingSpec,
    MappingTarget,
    StateSpec,
    SubstateKind,
    SubstateSpec,
)
from skills.statechart.profiles import ProfileTree

__all__ = [
    "GUARD_SCOPES",
    "ChartCompiler",
    "CompiledState",
    "CompiledTransition",
    "Fetch",
    "MappingOp",
    "apply_mappings",
]


class Fetch(enum.IntEnum):
    """Where a compiled mapping reads its value (one per :class:`MappingSource`); an IntEnum
    so that :func:`apply_mappings` compares small integers."""

    OUTPUT = 0
    PARENT_INPUT = 1
    PARENT_LOCAL = 2
    VALUE = 3
    EVENT = 4


FETCH_OF: Mapping[MappingSource, Fetch] = {source: Fetch.__members__[source.name] for source in MappingSource}

#: a guard reads its fields from ``(event payload, source outputs, parent inputs, parent locals)``
GUARD_SCOPES = {"event": 0, "output": 1, "input": 2, "local": 3}

#: a compiled mapping: (where from, source key, target key, converter, constant value)
MappingOp = tuple[Fetch, "str | None", str, "Callable[[Any], Any] | None", Any]

_OUTPUT, _PARENT_INPUT, _PARENT_LOCAL, _VALUE = (
    Fetch.OUTPUT,
    Fetch.PARENT_INPUT,
    Fetch.PARENT_LOCAL,
    Fetch.VALUE,
)


def apply_mappings(
    ops: tuple[MappingOp, ...],
    src_out: Mapping[str, Any],
    p_in: Mapping[str, Any],
    p_loc: Mapping[str, Any],
    payload: Mapping[str, Any],
    into: dict[str, Any],
) -> None:
    """Write each mapped value into ``into``; a source without the key maps nothing."""
    for fetch, sk, dk, conv, val in ops:
        if fetch is _OUTPUT:
            v = src_out.get(sk, MISSING)  # type: ignore[arg-type]
        elif fetch is _PARENT_INPUT:
            v = p_in.get(sk, MISSING)  # type: ignore[arg-type]
        elif fetch is _PARENT_LOCAL:
            v = p_loc.get(sk, MISSING)  # type: ignore[arg-type]
        elif fetch is _VALUE:
            v = val
        else:
            v = payload.get(sk, MISSING)  # type: ignore[arg-type]
        if v is MISSING:
            continue
        into[dk] = v if conv is None else conv(v)


class CompiledTransition:
    """One transition (or an initial one) with its guard, mappings and required inputs compiled."""

    __slots__ = (
        "checks",
        "event",
        "function",
        "guard",
        "guard_text",
        "ops",
        "required",
        "source",
        "target",
        "to_local",
        "to_output",
    )

    def __init__(self) -> None:
        self.event = ""
        self.source: CompiledState | None = None
        self.target: CompiledState = None  # type: ignore[assignment]
        self.guard: Callable[[Any], bool] | None = None
        self.guard_text = ""
        self.ops: tuple[MappingOp, ...] = ()
        self.to_local: tuple[MappingOp, ...] = ()
        self.to_output: tuple[MappingOp, ...] = ()
        self.function: Callable[[TransitionData], None] | None = None
        self.required: frozenset[str] = frozenset()
        self.checks: tuple[tuple[str, str], ...] = ()


class CompiledState:
    """One state of the compiled tree: its template, behaviour, children, transitions, defaults."""

    __slots__ = (
        "behaviour_cls",
        "children",
        "conditions",
        "defaults_in",
        "defaults_local",
        "group",
        "has_run",
        "initial",
        "input_types",
        "kind",
        "morphs",
        "name",
        "out",
        "output_types",
        "parent",
        "path",
        "spec",
        "state_input",
        "sub",
        "timers",
    )

    def __init__(self, name: str, path: str, parent: CompiledState | None, sub: SubstateSpec | None) -> None:
        self.name = name
        self.path = path
        self.parent = parent
        self.sub = sub
        self.kind = sub.kind if sub is not None else SubstateKind.LOCAL
        self.spec: StateSpec | None = None
        self.children: dict[str, CompiledState] = {}
        self.initial: CompiledTransition | None = None
        self.out: dict[str, tuple[CompiledTransition, ...]] = {}
        self.behaviour_cls: type[StateBehaviour] | None = None
        self.has_run = False
        self.defaults_in: dict[str, Any] = {}
        self.defaults_local: dict[str, Any] = {}
        self.input_types: dict[str, str] = {}
        self.output_types: dict[str, str] = {}
        self.timers = sub.timers if sub is not None else ()
        self.conditions = sub.conditions if sub is not None else ()
        self.group = sub.group if sub is not None else None
        self.state_input = sub.state_input if sub is not None else None
        self.morphs: dict[str, CompiledState] = {}


def guard_getter(f: FieldRef) -> Callable[[Any], Any]:
    idx = GUARD_SCOPES[f.scope]
    key = f.key
    return lambda env: env[idx].get(key, MISSING)


class ChartCompiler:
    """Compiles a chart's templates into :class:`CompiledState` trees, with one profile's defaults."""

    def __init__(self, chart: ChartSpec, extensions: Extensions, profiles: ProfileTree, profile: str) -> None:
        self.chart = chart
        self.extensions = extensions
        self.profiles = profiles
        self.profile = profile

    def root(self) -> CompiledState:
        root = CompiledState(self.chart.root, self.chart.root, None, None)
        self._state(root, self.chart.root_state, 0)
        return root

    def _state(self, node: CompiledState, spec: StateSpec, depth: int) -> None:
        ext = self.extensions
        node.spec = spec
        if spec.behaviour is not None:
            cls = ext.behaviours.get(spec.behaviour, source=spec.origin)
            node.behaviour_cls = cls
            node.has_run = cls.has_run()
        node.input_types = {p.key: p.type for p in spec.inputs}
        node.output_types = {p.key: p.type for p in spec.outputs}
        overrides = self.profiles.defaults_for(self.profile, spec.name)
        declared = {p.key: p for p in (*spec.inputs, *spec.locals)}
        for key, value in overrides.items():
            p = declared.get(key)
            if p is None:
                raise ProfileError(
                    f"profile {self.profile!r} sets {spec.name}.{key}, "
                    "which is not an input or local parameter "
                    f"of {spec.name!r} (parameters: {', '.join(declared) or 'none'})"
                )
            if not ext.types.check(p.type, value):
                raise ProfileError(
                    f"profile {self.profile!r} sets {spec.name}.{key} = {value!r}, not a {p.type}"
                )
        node.defaults_in = {
            p.key: overrides.get(p.key, p.default) for p in spec.inputs if p.has_default or p.key in overrides
        }
        node.defaults_local = {
            p.key: overrides.get(p.key, p.default) for p in spec.locals if p.has_default or p.key in overrides
        }
        for sub in spec.substates:
            child = CompiledState(sub.name, f"{node.path}/{sub.name}", node, sub)
            node.children[sub.name] = child
            if sub.kind is SubstateKind.LOCAL and sub.state is not None:
                self._state(child, self.chart.state(sub.state), depth + 1)
            elif sub.kind is SubstateKind.REMOTE and sub.state is not None:
                tpl = self.chart.state(sub.state)
                child.spec = tpl
                child.input_types = {p.key: p.type for p in tpl.inputs}
                child.output_types = {p.key: p.type for p in tpl.outputs}
                child.defaults_in = {p.key: p.default for p in tpl.inputs if p.has_default}
        if spec.initial is not None:
            t = CompiledTransition()
            t.target = node.children[spec.initial.target]
            self._mappings(t, spec.initial.mappings, None)
            node.initial = t
        table: dict[str, dict[str, list[CompiledTransition]]] = {}
        for ts in spec.transitions:
            t = CompiledTransition()
            t.event = ts.event
            t.source = node.children[ts.source]
            t.target = node.children[ts.target]
            if ts.guard is not None:
                t.guard = compile_condition(ts.guard, guard_getter, ext.checks)
                t.guard_text = to_text(ts.guard)
            if ts.function is not None:
                fn = ext.functions.function(ts.function)
                t.function = fn.fn
                extra = tuple((k, t.target.input_types.get(k, "any")) for k in sorted(fn.provides))
            else:
                extra = ()
            self._mappings(t, ts.mappings, ts.function)
            t.checks = t.checks + extra
            table.setdefault(ts.source, {}).setdefault(ts.event, []).append(t)
        for src, by_event in table.items():
            node.children[src].out = {e: tuple(lst) for e, lst in by_event.items()}

    def _mappings(
        self, t: CompiledTransition, mappings: tuple[MappingSpec, ...], function: str | None
    ) -> None:
        ext = self.extensions
        ins: list[MappingOp] = []
        loc: list[MappingOp] = []
        outs: list[MappingOp] = []
        checks: list[tuple[str, str]] = []
        target = t.target
        for m in mappings:
            conv = ext.functions.converter(m.via).fn if m.via else None
            op: MappingOp = (FETCH_OF[m.source], m.key, m.target_key, conv, m.value)
            if m.target is MappingTarget.INPUT:
                ins.append(op)
                if m.source is MappingSource.EVENT or target.kind is SubstateKind.DYNAMIC_REMOTE:
                    checks.append((m.target_key, target.input_types.get(m.target_key, "any")))
            elif m.target is MappingTarget.PARENT_LOCAL:
                loc.append(op)
            else:
                outs.append(op)
        t.ops, t.to_local, t.to_output = tuple(ins), tuple(loc), tuple(outs)
        t.checks = tuple(c for c in checks if c[1] != "any")
        if target.spec is not None and target.kind in (SubstateKind.LOCAL, SubstateKind.REMOTE):
            t.required = frozenset(p.key for p in target.spec.inputs if p.required)

    def morph(self, node: CompiledState, template: str) -> CompiledState:
        cached = node.morphs.get(template)
        if cached is not None:
            return cached
        spec = self.chart.state(template)
        m = CompiledState(node.name, node.path, node.parent, node.sub)
        m.kind = SubstateKind.LOCAL
        m.out = node.out
        m.timers, m.conditions = node.timers, node.conditions
        self._state(m, spec, 0)
        node.morphs[template] = m
        return m
