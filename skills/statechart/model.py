"""The declarative statechart model: inert, frozen, name-indexed specs and their validation.

States are templates (:class:`StateSpec`); a state's substates are named instances of
templates (:class:`SubstateSpec`) of four kinds: local, end, remote (a state offered by
another group) and dynamic remote (turns on entry into the state named by an input).
Transitions connect siblings only and carry parameter mappings (:class:`MappingSpec`).
A :class:`ChartSpec` is a root template plus every template it uses; it holds no runtime
state (that lives in :mod:`skills.statechart.interpreter`).

:func:`skills.statechart.validation.validate_chart` runs the load-time checks on it.
"""

from __future__ import annotations

import enum
import logging
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

from skills.statechart.conditions import (
    Expr,
    to_text,
)
from skills.statechart.errors import (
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
