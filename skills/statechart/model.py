"""The declarative statechart model: inert, frozen, name-indexed specs and their validation.

States are templates (:class:`StateSpec`); a state's substates are named instances of
templates (:class:`SubstateSpec`) of four kinds: local, end, remote (a state offered by
another group) and dynamic remote (turns on entry into the state named by an input).
Transitions connect siblings only and carry parameter mappings (:class:`MappingSpec`).
A :class:`ChartSpec` is a root template plus every template it uses; it holds no runtime
state (that lives in :mod:`skills.statechart.interpreter`).

:meth:`ChartSpec.validate` runs the load-time checks: unknown states and types,
inter-level transitions, exactly one initial substate, required inputs without mapping
or default, and mappings between incompatible types. Errors name the chart, the state,
the parameter and where the spec came from (``file:line`` or the builder call).
"""

from __future__ import annotations

import enum
import logging
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from skills.statechart.behaviour import Extensions
from skills.statechart.conditions import (
    Expr,
    FieldRef,
    params_of,
    to_text,
    validate_condition,
)
from skills.statechart.errors import (
    ChartLoadError,
    ConditionError,
    InvalidTransition,
    ParameterMappingError,
    StatechartError,
    UnknownName,
    UnknownState,
)

__all__ = [
    "FAILURE_EVENT",
    "NO_DEFAULT",
    "ChartSpec",
    "ConditionSpec",
    "InitialSpec",
    "MappingSource",
    "MappingSpec",
    "MappingTarget",
    "ObserverSpec",
    "ParameterSpec",
    "StateSpec",
    "SubstateKind",
    "SubstateSpec",
    "TimerSpec",
    "TransitionSpec",
]

logger = logging.getLogger(__name__)

#: The event a state produces when its code raised, its remote group died, or its
#: inputs could not be mapped at run time; the parent's chart decides what happens.
FAILURE_EVENT = "failure"


class _NoDefault:
    __slots__ = ()

    def __repr__(self) -> str:
        return "NO_DEFAULT"

    def __reduce__(self) -> str:
        return "NO_DEFAULT"


#: Marks a parameter without a default value.
NO_DEFAULT: Any = _NoDefault()


class SubstateKind(enum.Enum):
    """The four kinds of substate instances."""

    LOCAL = "local"
    END = "end"
    REMOTE = "remote"
    DYNAMIC_REMOTE = "dynamic_remote"


class MappingSource(enum.Enum):
    """Where a mapped value comes from (the formal model's mapping types)."""

    OUTPUT = "output"  # the source state's outputs
    PARENT_INPUT = "parent.input"
    PARENT_LOCAL = "parent.local"
    VALUE = "value"  # a constant
    EVENT = "event"  # the event's payload


class MappingTarget(enum.Enum):
    """Where a mapped value goes."""

    INPUT = "input"  # the destination state's inputs
    PARENT_LOCAL = "parent.local"
    PARENT_OUTPUT = "parent.output"


@dataclass(frozen=True)
class ParameterSpec:
    """One parameter: ``(key, type, optional, default)``."""

    key: str
    type: str
    optional: bool = False
    default: Any = NO_DEFAULT
    description: str = ""

    @property
    def has_default(self) -> bool:
        return self.default is not NO_DEFAULT

    @property
    def required(self) -> bool:
        """Needs a mapping: neither optional nor defaulted."""
        return not self.optional and not self.has_default


@dataclass(frozen=True)
class MappingSpec:
    """``(source, source key) -> (target, target key)``, optionally through a converter."""

    source: MappingSource
    target_key: str
    key: str | None = None
    value: Any = None
    target: MappingTarget = MappingTarget.INPUT
    via: str | None = None

    def describe(self) -> str:
        src = (
            f"value {self.value!r}"
            if self.source is MappingSource.VALUE
            else f"{self.source.value}.{self.key}"
        )
        via = f" via {self.via}" if self.via else ""
        return f"{src}{via} -> {self.target.value}.{self.target_key}"


@dataclass(frozen=True)
class TimerSpec:
    """Fire ``event`` for the substate ``after`` seconds (a number or an input key)."""

    event: str
    after: float | str


@dataclass(frozen=True)
class ConditionSpec:
    """Fire ``event`` for the substate once ``when`` holds on the observers' data."""

    event: str
    when: Expr


@dataclass(frozen=True)
class SubstateSpec:
    """A named instance of a state template inside a parent state."""

    name: str
    kind: SubstateKind = SubstateKind.LOCAL
    state: str | None = None  # template (local/remote); None for end and dynamic remote
    group: str | None = None  # remote: the offering group; dynamic remote: None = this chart's templates
    state_input: str | None = None  # dynamic remote: the input naming the state to become
    timers: tuple[TimerSpec, ...] = ()
    conditions: tuple[ConditionSpec, ...] = ()
    origin: str | None = None
    # dynamic remote: the input holding a dict of further inputs for the state it becomes,
    # spread into that state's inputs on entry (so the parent need not name each key)
    spread_input: str | None = None


@dataclass(frozen=True)
class InitialSpec:
    """The initial transition into the first substate, with its mappings."""

    target: str
    mappings: tuple[MappingSpec, ...] = ()
    origin: str | None = None


@dataclass(frozen=True)
class TransitionSpec:
    """``source --event [guard]--> target`` between two siblings, with its data flow."""

    source: str
    event: str
    target: str
    mappings: tuple[MappingSpec, ...] = ()
    guard: Expr | None = None
    function: str | None = None
    origin: str | None = None

    def label(self) -> str:
        return f"{self.event} [{to_text(self.guard)}]" if self.guard is not None else self.event


@dataclass(frozen=True)
class StateSpec:
    """A state template ``(id, I, T, i_start, E, P, F)``: parameters, substates, transitions
    and the name of its user code."""

    name: str
    inputs: tuple[ParameterSpec, ...] = ()
    locals: tuple[ParameterSpec, ...] = ()
    outputs: tuple[ParameterSpec, ...] = ()
    substates: tuple[SubstateSpec, ...] = ()
    initial: InitialSpec | None = None
    transitions: tuple[TransitionSpec, ...] = ()
    behaviour: str | None = None
    requires: tuple[str, ...] = ()
    description: str = ""
    origin: str | None = None

    @cached_property
    def input_map(self) -> dict[str, ParameterSpec]:
        return {p.key: p for p in self.inputs}

    @cached_property
    def local_map(self) -> dict[str, ParameterSpec]:
        return {p.key: p for p in self.locals}

    @cached_property
    def output_map(self) -> dict[str, ParameterSpec]:
        return {p.key: p for p in self.outputs}

    @cached_property
    def substate_map(self) -> dict[str, SubstateSpec]:
        return {s.name: s for s in self.substates}

    @property
    def outcomes(self) -> tuple[str, ...]:
        """Names of the end substates: the events this state produces when it completes."""
        return tuple(s.name for s in self.substates if s.kind is SubstateKind.END)

    def substate(self, name: str) -> SubstateSpec:
        try:
            return self.substate_map[name]
        except KeyError:
            raise UnknownState(
                name, self.substate_map, where=f"state {self.name!r}", source=self.origin
            ) from None


@dataclass(frozen=True)
class ObserverSpec:
    """An observer a chart's conditions read, with its fields and their types."""

    name: str
    fields: Mapping[str, str]


@dataclass(frozen=True)
class ChartSpec:
    """A chart: the root template ``root`` and every template it uses (``states``)."""

    name: str
    root: str
    states: Mapping[str, StateSpec]
    observers: Mapping[str, ObserverSpec] = field(default_factory=dict)
    group: str | None = None
    description: str = ""
    origin: str | None = None

    @property
    def root_state(self) -> StateSpec:
        return self.state(self.root)

    def state(self, name: str) -> StateSpec:
        """The template ``name``, or :class:`UnknownState` with close matches."""
        try:
            return self.states[name]
        except KeyError:
            raise UnknownState(name, self.states, where=f"chart {self.name!r}", source=self.origin) from None

    def rooted_at(self, template: str) -> ChartSpec:
        """The same templates with ``template`` as the root (a state offered by a group)."""
        self.state(template)
        return ChartSpec(template, template, self.states, self.observers, self.group, "", self.origin)

    def reachable(self, template: str | None = None) -> tuple[str, ...]:
        """Templates reachable from ``template`` (default: the root) through local substates."""
        seen: list[str] = []
        stack = [template or self.root]
        while stack:
            name = stack.pop()
            if name in seen or name not in self.states:
                continue
            seen.append(name)
            for sub in self.states[name].substates:
                if sub.kind is SubstateKind.LOCAL and sub.state:
                    stack.append(sub.state)
        return tuple(seen)

    def requires(self) -> frozenset[str]:
        """Services needed by the root and every local state under it."""
        return frozenset(s for n in self.reachable() for s in self.states[n].requires)

    def walk(self) -> Iterator[tuple[str, SubstateSpec, StateSpec | None]]:
        """Every substate instance as ``(path, substate, template)``, depth first."""

        def rec(path: str, template: str, depth: int) -> Iterator[tuple[str, SubstateSpec, StateSpec | None]]:
            if depth > 64:
                return
            for sub in self.states[template].substates:
                tpl = self.states.get(sub.state) if sub.state else None
                p = f"{path}/{sub.name}"
                yield p, sub, tpl
                if sub.kind is SubstateKind.LOCAL and tpl is not None:
                    yield from rec(p, tpl.name, depth + 1)

        yield from rec(self.root, self.root, 0)

    def validate(self, extensions: Extensions | None = None) -> ChartSpec:
        """Run every load-time check; returns ``self`` or raises a :class:`StatechartError`."""
        _Validator(self, extensions or Extensions.default()).run()
        return self


class _Validator:
    def __init__(self, chart: ChartSpec, ext: Extensions) -> None:
        self.chart = chart
        self.ext = ext

    def run(self) -> None:
        chart = self.chart
        if chart.root not in chart.states:
            raise UnknownState(
                chart.root, chart.states, where=f"chart {chart.name!r} (root)", source=chart.origin
            )
        for obs in chart.observers.values():
            for fname, ftype in obs.fields.items():
                self.ext.types.get(ftype, source=f"{chart.origin or chart.name}: observer {obs.name}.{fname}")
        self._check_cycles()
        for name in chart.reachable():
            self._check_state(chart.states[name])
        # remote interfaces and templates only reachable from dynamic states are checked too
        for state in chart.states.values():
            if state.name not in chart.reachable():
                self._check_state(state)

    def fail_mapping(
        self, state: StateSpec, param: str, message: str, origin: str | None
    ) -> ParameterMappingError:
        return ParameterMappingError(
            self.chart.name, state.name, param, message, source=origin or state.origin
        )

    def _check_cycles(self) -> None:
        chart = self.chart
        visiting: list[str] = []
        done: set[str] = set()

        def visit(name: str) -> None:
            if name in done:
                return
            if name in visiting:
                cycle = " -> ".join([*visiting[visiting.index(name) :], name])
                raise InvalidTransition(
                    f"{chart.origin or chart.name}: state {name!r} contains itself ({cycle}); "
                    "entering it would recurse for ever"
                )
            visiting.append(name)
            for sub in chart.states[name].substates:
                if sub.kind is SubstateKind.LOCAL and sub.state is not None and sub.state in chart.states:
                    visit(sub.state)
            visiting.pop()
            done.add(name)

        for n in chart.states:
            visit(n)

    def _check_params(self, state: StateSpec) -> None:
        types = self.ext.types
        for kind, params in (("input", state.inputs), ("local", state.locals), ("output", state.outputs)):
            seen: set[str] = set()
            for p in params:
                where = f"{state.origin or self.chart.name}: state {state.name!r}, {kind} {p.key!r}"
                if p.key in seen:
                    raise StatechartError(f"{where}: declared twice")
                seen.add(p.key)
                types.get(p.type, source=where)
                if p.has_default and p.default is not None and not types.check(p.type, p.default):
                    raise self.fail_mapping(
                        state,
                        p.key,
                        f"default {p.default!r} is not a {p.type} (it fits: {types.describe(p.default)})",
                        state.origin,
                    )

    def _check_state(self, state: StateSpec) -> None:
        chart = self.chart
        self._check_params(state)
        if state.behaviour is not None and self.ext.behaviours.names():
            self.ext.behaviours.get(state.behaviour, source=state.origin)
        names: set[str] = set()
        for sub in state.substates:
            where = sub.origin or state.origin
            if sub.name in names:
                raise StatechartError(f"{where}: state {state.name!r} has two substates named {sub.name!r}")
            if "/" in sub.name or not sub.name:
                raise StatechartError(
                    f"{where}: substate name {sub.name!r} must be non-empty and without '/'"
                )
            names.add(sub.name)
            if sub.kind in (SubstateKind.LOCAL, SubstateKind.REMOTE):
                if not sub.state:
                    raise StatechartError(
                        f"{where}: substate {sub.name!r} ({sub.kind.value}) needs a 'state'"
                    )
                if sub.state not in chart.states:
                    raise UnknownState(
                        sub.state, chart.states, where=f"substate {state.name}/{sub.name}", source=where
                    )
            if sub.kind is SubstateKind.REMOTE and not sub.group:
                raise StatechartError(
                    f"{where}: remote substate {sub.name!r} needs the 'group' that offers it"
                )
            if sub.kind is SubstateKind.DYNAMIC_REMOTE and not sub.state_input:
                raise StatechartError(
                    f"{where}: dynamic remote substate {sub.name!r} needs 'state_input', "
                    "the input naming its state"
                )
            if sub.spread_input is not None:
                if sub.kind is not SubstateKind.DYNAMIC_REMOTE:
                    raise StatechartError(
                        f"{where}: substate {sub.name!r} ({sub.kind.value}) cannot have 'spread_input'; "
                        "only a dynamic remote substate spreads an input into the state it becomes"
                    )
                if sub.spread_input == sub.state_input:
                    raise StatechartError(
                        f"{where}: dynamic remote substate {sub.name!r}: 'spread_input' and "
                        f"'state_input' must be different inputs, both are {sub.state_input!r}"
                    )
            if sub.kind is SubstateKind.END and (sub.state or sub.timers or sub.conditions):
                raise StatechartError(
                    f"{where}: end state {sub.name!r} cannot have a template, timers or conditions"
                )
            self._check_triggers(state, sub)
        if state.substates and state.initial is None:
            raise InvalidTransition(
                f"{state.origin or chart.name}: state {state.name!r} has substates but no initial substate; "
                f"choose one of {', '.join(repr(s.name) for s in state.substates)}"
            )
        if not state.substates and state.initial is not None:
            raise InvalidTransition(
                f"{state.origin or chart.name}: state {state.name!r} has an initial substate but no substates"
            )
        if state.initial is not None:
            init = state.initial
            if init.target not in names:
                raise self._inter_level(state, "initial", init.target, init.origin)
            for m in init.mappings:
                if m.source is MappingSource.OUTPUT:
                    raise self.fail_mapping(
                        state,
                        m.target_key,
                        "the initial transition has no previous state to map outputs from",
                        init.origin,
                    )
            self._check_mappings(state, None, state.substate(init.target), init.mappings, None, init.origin)
        for t in state.transitions:
            where = t.origin or state.origin
            if t.source not in names:
                raise self._inter_level(state, "source", t.source, where)
            if t.target not in names:
                raise self._inter_level(state, "target", t.target, where)
            src = state.substate(t.source)
            if src.kind is SubstateKind.END:
                raise InvalidTransition(
                    f"{where}: end state {t.source!r} of {state.name!r} cannot have transitions"
                )
            if not t.event:
                raise InvalidTransition(f"{where}: transition {t.source} -> {t.target} needs an event")
            fn = self.ext.functions.function(t.function, source=where) if t.function else None
            if t.guard is not None:
                self._check_guard(state, src, t.guard, where)
            self._check_mappings(
                state, src, state.substate(t.target), t.mappings, fn.provides if fn else None, where
            )
        self._warn_unhandled_outcomes(state)

    def _inter_level(self, state: StateSpec, role: str, name: str, origin: str | None) -> InvalidTransition:
        where = origin or state.origin or self.chart.name
        siblings = ", ".join(repr(s.name) for s in state.substates)
        hint = ""
        if "/" in name or name not in state.substate_map:
            hint = (
                " (transitions only connect substates of the same parent; "
                "inter-level transitions are not allowed)"
            )
        return InvalidTransition(
            f"{where}: {role} {name!r} of a transition in state {state.name!r} is not one of its substates "
            f"[{siblings}]{hint}"
        )

    def _template(self, sub: SubstateSpec) -> StateSpec | None:
        return self.chart.states.get(sub.state) if sub.state else None

    def _check_guard(self, parent: StateSpec, src: SubstateSpec, guard: Expr, where: str | None) -> None:
        tpl = self._template(src)
        dynamic = src.kind is SubstateKind.DYNAMIC_REMOTE

        def field_type(f: FieldRef) -> str | None:
            scopes: dict[str, Mapping[str, Any] | None] = {
                "event": None,
                "output": None if dynamic else (tpl.output_map if tpl else {}),
                "input": parent.input_map,
                "local": parent.local_map,
            }
            if f.scope not in scopes:
                raise ConditionError(
                    f"{where}: guard {to_text(guard)!r}: unknown scope {f.scope!r}; guards read "
                    "event.KEY, output.KEY (source outputs), input.KEY and local.KEY (parent)"
                )
            params = scopes[f.scope]
            if params is None:
                return "any"
            if f.key not in params:
                known = ", ".join(sorted(params)) or "none"
                raise ConditionError(
                    f"{where}: guard {to_text(guard)!r}: no {f.scope} parameter {f.key!r}; known: {known}"
                )
            return str(params[f.key].type)

        try:
            validate_condition(guard, field_type, {}, self.ext.checks, what="guard")
        except ConditionError as exc:
            msg = str(exc)
            raise ConditionError(msg if where and msg.startswith(where) else f"{where}: {msg}") from None

    def _check_triggers(self, parent: StateSpec, sub: SubstateSpec) -> None:
        chart = self.chart
        tpl = self._template(sub)
        where = sub.origin or parent.origin
        inputs = {p.key: p.type for p in tpl.inputs} if tpl else {}
        for timer in sub.timers:
            if isinstance(timer.after, str):
                ptype = inputs.get(timer.after)
                if ptype not in ("int", "float"):
                    raise StatechartError(
                        f"{where}: timer {timer.event!r} of {sub.name!r} waits for input {timer.after!r}, "
                        f"which is not an int or float input of {sub.state!r} "
                        f"(inputs: {', '.join(inputs) or 'none'})"
                    )
            elif not (isinstance(timer.after, (int, float)) and timer.after >= 0):
                raise StatechartError(
                    f"{where}: timer {timer.event!r} needs a delay >= 0 [s], got {timer.after!r}"
                )
        for cond in sub.conditions:

            def field_type(f: FieldRef, cond: ConditionSpec = cond) -> str | None:
                obs = chart.observers.get(f.scope)
                if obs is None:
                    raise ConditionError(
                        f"{where}: condition {to_text(cond.when)!r} reads observer {f.scope!r}, "
                        "which the chart "
                        f"does not declare (observers: {', '.join(sorted(chart.observers)) or 'none'})"
                    )
                if f.key not in obs.fields:
                    raise ConditionError(
                        f"{where}: condition {to_text(cond.when)!r}: observer {f.scope!r} "
                        f"has no field {f.key!r} "
                        f"(fields: {', '.join(sorted(obs.fields))})"
                    )
                return obs.fields[f.key]

            missing = params_of(cond.when) - set(inputs)
            if missing:
                raise ConditionError(
                    f"{where}: condition {to_text(cond.when)!r} uses ${sorted(missing)[0]}, not an input of "
                    f"{sub.state!r} (inputs: {', '.join(inputs) or 'none'})"
                )
            validate_condition(cond.when, field_type, inputs, self.ext.checks)

    def _check_mappings(
        self,
        parent: StateSpec,
        src: SubstateSpec | None,
        dst: SubstateSpec,
        mappings: tuple[MappingSpec, ...],
        provided: frozenset[str] | None,
        where: str | None,
    ) -> None:
        types = self.ext.types
        src_tpl = self._template(src) if src is not None else None
        dst_tpl = self._template(dst)
        dst_open = dst.kind is SubstateKind.DYNAMIC_REMOTE
        mapped: set[str] = set()
        for m in mappings:
            # type of the value before conversion
            if m.source is MappingSource.OUTPUT:
                if src is None:
                    raise self.fail_mapping(
                        parent, m.target_key, "no previous state to map an output from", where
                    )
                if src.kind is SubstateKind.DYNAMIC_REMOTE or src_tpl is None:
                    stype = "any"
                else:
                    p = src_tpl.output_map.get(m.key or "")
                    if p is None:
                        raise self.fail_mapping(
                            src_tpl,
                            m.key or "",
                            f"mapping {m.describe()}: {src.name!r} ({src_tpl.name}) has no such "
                            f"output (outputs: {', '.join(src_tpl.output_map) or 'none'})",
                            where,
                        )
                    stype = p.type
            elif m.source in (MappingSource.PARENT_INPUT, MappingSource.PARENT_LOCAL):
                params = parent.input_map if m.source is MappingSource.PARENT_INPUT else parent.local_map
                p = params.get(m.key or "")
                if p is None:
                    raise self.fail_mapping(
                        parent,
                        m.key or "",
                        f"mapping {m.describe()}: the parent has no such "
                        f"{m.source.value.split('.')[1]} parameter (known: {', '.join(params) or 'none'})",
                        where,
                    )
                stype = p.type
            elif m.source is MappingSource.EVENT:
                stype = "any"
            else:
                stype = ""
            if m.via:
                conv = self.ext.functions.converter(m.via, source=where)
                if stype and not types.compatible(stype, conv.from_type):
                    raise self.fail_mapping(
                        dst_tpl or parent,
                        m.target_key,
                        f"mapping {m.describe()}: converter {m.via!r} takes {conv.from_type}, got {stype}",
                        where,
                    )
                stype = conv.to_type
            # type of the target
            if m.target is MappingTarget.INPUT:
                if dst.kind is SubstateKind.END:
                    raise self.fail_mapping(
                        parent,
                        m.target_key,
                        f"mapping {m.describe()}: end state {dst.name!r} has no inputs; "
                        "map into parent.output instead",
                        where,
                    )
                if dst_open:
                    ttype = "any"
                else:
                    assert dst_tpl is not None
                    tp = dst_tpl.input_map.get(m.target_key)
                    if tp is None:
                        raise self.fail_mapping(
                            dst_tpl,
                            m.target_key,
                            f"mapping {m.describe()}: {dst.name!r} ({dst_tpl.name}) has no such "
                            f"input (inputs: {', '.join(dst_tpl.input_map) or 'none'})",
                            where,
                        )
                    ttype = tp.type
                mapped.add(m.target_key)
                owner = dst_tpl or parent
            else:
                params = parent.local_map if m.target is MappingTarget.PARENT_LOCAL else parent.output_map
                tp = params.get(m.target_key)
                if tp is None:
                    raise self.fail_mapping(
                        parent,
                        m.target_key,
                        f"mapping {m.describe()}: the parent has no such "
                        f"{m.target.value.split('.')[1]} parameter (known: {', '.join(params) or 'none'})",
                        where,
                    )
                ttype = tp.type
                owner = parent
            if m.source is MappingSource.VALUE and not m.via:
                if not types.check(ttype, m.value):
                    raise self.fail_mapping(
                        owner,
                        m.target_key,
                        f"mapping {m.describe()}: the value is not a {ttype} "
                        f"(it fits: {types.describe(m.value)})",
                        where,
                    )
            elif stype and not types.compatible(stype, ttype):
                raise self.fail_mapping(
                    owner,
                    m.target_key,
                    f"mapping {m.describe()}: type mismatch, {stype} cannot be mapped into {ttype}"
                    + (
                        "; add a converter with 'via' (e.g. position_of for pose -> vector3)"
                        if stype == "pose"
                        else ""
                    ),
                    where,
                )
        if provided:
            mapped |= provided
        if dst_tpl is not None and dst.kind in (SubstateKind.LOCAL, SubstateKind.REMOTE):
            for p in dst_tpl.inputs:
                if p.required and p.key not in mapped:
                    how = f"the transition from {src.name!r}" if src is not None else "the initial transition"
                    raise self.fail_mapping(
                        dst_tpl,
                        p.key,
                        f"required input ({p.type}) of substate {parent.name}/{dst.name} "
                        f"has no mapping on {how} "
                        "and no default; add a mapping or a default",
                        where,
                    )
        if dst.kind is SubstateKind.DYNAMIC_REMOTE and dst.state_input not in mapped:
            raise self.fail_mapping(
                parent,
                dst.state_input or "",
                f"dynamic remote substate {dst.name!r} needs its state name mapped "
                f"into input {dst.state_input!r}",
                where,
            )

    def _warn_unhandled_outcomes(self, state: StateSpec) -> None:
        handled = {(t.source, t.event) for t in state.transitions}
        for sub in state.substates:
            tpl = self._template(sub)
            if sub.kind is SubstateKind.LOCAL and tpl is not None:
                for outcome in tpl.outcomes:
                    if (sub.name, outcome) not in handled:
                        logger.debug(
                            "chart %s: outcome %r of %s/%s has no transition (it will bubble up)",
                            self.chart.name,
                            outcome,
                            state.name,
                            sub.name,
                        )


def chart_error_location(exc: StatechartError) -> str | None:
    """The ``file:line`` an error names, when it is a load error."""
    if isinstance(exc, ChartLoadError):
        return exc.source if exc.line is None else f"{exc.source}:{exc.line}"
    return None


def ensure_known(name: str, known: Mapping[str, Any], what: str) -> None:
    """Raise :class:`UnknownName` unless ``name`` is in ``known``."""
    if name not in known:
        raise UnknownName(name, what, known)
