"""A small Python API that builds the same model the YAML files describe.

Example::

    b = ChartBuilder("Fetch")
    fetch = b.state("Fetch", inputs=[param("object", "entity")],
                    outputs=[param("pose", "pose", optional=True)])
    fetch.substate("Find", "Search").end("Done").end("Failed")
    fetch.initial("Find", [from_parent_input("object", "what")])
    fetch.transition("Find", "found", "Done", [to_parent_output("pose", "pose")])
    fetch.transition("Find", "failure", "Failed")
    b.state("Search", inputs=[param("what", "entity")], outputs=[param("pose", "pose", optional=True)])
    chart = b.build()          # validated ChartSpec

Mapping helpers mirror the formal model's mapping types: :func:`from_output`,
:func:`from_parent_input`, :func:`from_parent_local`, :func:`constant`, :func:`from_event`
(into the destination's inputs) and :func:`to_parent_local`, :func:`to_parent_output`
(a source state's output into the parent).
"""

from __future__ import annotations

import inspect
from collections.abc import Iterable, Mapping
from typing import Any

from skills.statechart.behaviour import Extensions
from skills.statechart.conditions import Expr, parse_condition
from skills.statechart.errors import StatechartError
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
from skills.statechart.validation import validate_chart

__all__ = [
    "ChartBuilder",
    "StateBuilder",
    "constant",
    "from_event",
    "from_output",
    "from_parent_input",
    "from_parent_local",
    "param",
    "to_parent_local",
    "to_parent_output",
]


def _caller() -> str:
    frame = inspect.currentframe()
    try:
        f = frame.f_back.f_back if frame and frame.f_back else None
        return f"{f.f_code.co_filename}:{f.f_lineno}" if f else "builder"
    finally:
        del frame


def param(
    key: str, type: str, *, optional: bool = False, default: Any = NO_DEFAULT, description: str = ""
) -> ParameterSpec:
    """A parameter ``(key, type, optional, default)``."""
    return ParameterSpec(key, type, optional, default, description)


def from_output(key: str, to: str, *, via: str | None = None) -> MappingSpec:
    """The previous state's output ``key`` into the destination's input ``to``."""
    return MappingSpec(MappingSource.OUTPUT, to, key=key, via=via)


def from_parent_input(key: str, to: str, *, via: str | None = None) -> MappingSpec:
    """The parent's input ``key`` into the destination's input ``to``."""
    return MappingSpec(MappingSource.PARENT_INPUT, to, key=key, via=via)


def from_parent_local(key: str, to: str, *, via: str | None = None) -> MappingSpec:
    """The parent's local ``key`` into the destination's input ``to``."""
    return MappingSpec(MappingSource.PARENT_LOCAL, to, key=key, via=via)


def from_event(key: str, to: str, *, via: str | None = None) -> MappingSpec:
    """The event payload's ``key`` into the destination's input ``to`` (type-checked at run time)."""
    return MappingSpec(MappingSource.EVENT, to, key=key, via=via)


def constant(value: Any, to: str) -> MappingSpec:
    """A constant into the destination's input ``to``."""
    return MappingSpec(MappingSource.VALUE, to, value=value)


def to_parent_local(key: str, to: str, *, via: str | None = None) -> MappingSpec:
    """The source state's output ``key`` into the parent's local ``to``."""
    return MappingSpec(MappingSource.OUTPUT, to, key=key, target=MappingTarget.PARENT_LOCAL, via=via)


def to_parent_output(key: str, to: str, *, via: str | None = None) -> MappingSpec:
    """The source state's output ``key`` into the parent's output ``to``."""
    return MappingSpec(MappingSource.OUTPUT, to, key=key, target=MappingTarget.PARENT_OUTPUT, via=via)


def _guard(guard: str | Expr | None) -> Expr | None:
    return parse_condition(guard) if isinstance(guard, str) else guard


class StateBuilder:
    """Collects one template's parameters, substates and transitions."""

    def __init__(self, name: str, origin: str, **fields: Any) -> None:
        self.name = name
        self.origin = origin
        self.inputs: tuple[ParameterSpec, ...] = tuple(fields.get("inputs", ()))
        self.locals: tuple[ParameterSpec, ...] = tuple(fields.get("locals", ()))
        self.outputs: tuple[ParameterSpec, ...] = tuple(fields.get("outputs", ()))
        self.behaviour: str | None = fields.get("behaviour")
        self.requires: tuple[str, ...] = tuple(fields.get("requires", ()))
        self.description: str = fields.get("description", "")
        self.substates: list[SubstateSpec] = []
        self.transitions: list[TransitionSpec] = []
        self._initial: InitialSpec | None = None

    def substate(
        self,
        name: str,
        state: str | None = None,
        *,
        timers: Iterable[tuple[str, float | str]] = (),
        conditions: Iterable[tuple[str, str]] = (),
    ) -> StateBuilder:
        """A local substate ``name``, an instance of template ``state`` (default: ``name``).

        Args:
            timers: ``(event, seconds or input key)`` pairs.
            conditions: ``(event, condition text)`` pairs over the chart's observers.
        """
        self.substates.append(
            SubstateSpec(
                name,
                SubstateKind.LOCAL,
                state or name,
                timers=tuple(TimerSpec(e, a) for e, a in timers),
                conditions=tuple(ConditionSpec(e, parse_condition(c)) for e, c in conditions),
                origin=_caller(),
            )
        )
        return self

    def end(self, name: str) -> StateBuilder:
        """An end substate; reaching it fires ``name`` as this state's outgoing event."""
        self.substates.append(SubstateSpec(name, SubstateKind.END, origin=_caller()))
        return self

    def remote(self, name: str, state: str, group: str) -> StateBuilder:
        """A substate running ``state`` in the group ``group`` (another process)."""
        self.substates.append(SubstateSpec(name, SubstateKind.REMOTE, state, group=group, origin=_caller()))
        return self

    def dynamic(
        self, name: str, state_input: str, group: str | None = None, *, spread_input: str | None = None
    ) -> StateBuilder:
        """A substate that becomes, on entry, the state named by its input ``state_input``.

        With ``spread_input``, that input holds a dict whose entries become inputs of the
        state it turns into (inputs mapped one by one take precedence).
        """
        self.substates.append(
            SubstateSpec(
                name,
                SubstateKind.DYNAMIC_REMOTE,
                None,
                group=group,
                state_input=state_input,
                origin=_caller(),
                spread_input=spread_input,
            )
        )
        return self

    def initial(self, target: str, mappings: Iterable[MappingSpec] = ()) -> StateBuilder:
        """The initial substate and the mappings of the initial transition."""
        if self._initial is not None:
            raise StatechartError(
                f"{_caller()}: state {self.name!r} already has the initial substate "
                f"{self._initial.target!r}; a state has exactly one"
            )
        self._initial = InitialSpec(target, tuple(mappings), origin=_caller())
        return self

    def transition(
        self,
        source: str,
        event: str,
        target: str,
        mappings: Iterable[MappingSpec] = (),
        *,
        guard: str | Expr | None = None,
        function: str | None = None,
    ) -> StateBuilder:
        """``source --event [guard]--> target`` between two substates of this state."""
        self.transitions.append(
            TransitionSpec(source, event, target, tuple(mappings), _guard(guard), function, origin=_caller())
        )
        return self

    def spec(self) -> StateSpec:
        return StateSpec(
            self.name,
            self.inputs,
            self.locals,
            self.outputs,
            tuple(self.substates),
            self._initial,
            tuple(self.transitions),
            self.behaviour,
            self.requires,
            self.description,
            self.origin,
        )


class ChartBuilder:
    """Builds a :class:`ChartSpec`: templates, observers and the root."""

    def __init__(self, name: str, *, root: str | None = None, group: str | None = None) -> None:
        self.name = name
        self.root = root or name
        self.group = group
        self._states: dict[str, StateBuilder] = {}
        self._observers: dict[str, ObserverSpec] = {}
        self._extra: dict[str, StateSpec] = {}

    def state(
        self,
        name: str,
        *,
        inputs: Iterable[ParameterSpec] = (),
        locals: Iterable[ParameterSpec] = (),
        outputs: Iterable[ParameterSpec] = (),
        behaviour: str | None = None,
        requires: Iterable[str] = (),
        description: str = "",
    ) -> StateBuilder:
        """Declare a template; returns its builder for substates and transitions."""
        if name in self._states or name in self._extra:
            raise StatechartError(f"{_caller()}: state {name!r} is declared twice in chart {self.name!r}")
        sb = StateBuilder(
            name,
            _caller(),
            inputs=inputs,
            locals=locals,
            outputs=outputs,
            behaviour=behaviour,
            requires=requires,
            description=description,
        )
        self._states[name] = sb
        return sb

    def include(self, states: Iterable[StateSpec] | Mapping[str, StateSpec]) -> ChartBuilder:
        """Use templates defined elsewhere (another chart or file)."""
        items = states.values() if isinstance(states, Mapping) else states
        for s in items:
            if s.name not in self._states:
                self._extra[s.name] = s
        return self

    def observer(self, name: str, fields: Mapping[str, str]) -> ChartBuilder:
        """Declare an observer the chart's conditions read, with its typed fields."""
        self._observers[name] = ObserverSpec(name, dict(fields))
        return self

    def build(self, extensions: Extensions | None = None, *, validate: bool = True) -> ChartSpec:
        """The chart, validated (load-time checks) unless ``validate`` is false."""
        states = dict(self._extra)
        states.update({n: b.spec() for n, b in self._states.items()})
        chart = ChartSpec(
            self.name, self.root, states, dict(self._observers), self.group, origin=f"chart {self.name}"
        )
        return validate_chart(chart, extensions) if validate else chart
