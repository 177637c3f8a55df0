"""User code of states, transition functions and converters, and the registries that name them.

A chart file refers to code only by name (``behaviour: GraspObject``, ``via: position_of``);
the names are looked up in an :class:`Extensions` bundle the loader and the interpreter
are given, so nothing written in a chart is ever evaluated as code.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Mapping, MutableMapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from skills.statechart.clock import Clock, TimerHandle
from skills.statechart.conditions import CheckRegistry
from skills.statechart.datatypes import TypeRegistry, position_of, vector_magnitude
from skills.statechart.errors import NotABehaviour, UnknownName

__all__ = [
    "BehaviourRegistry",
    "Cancellation",
    "Converter",
    "Extensions",
    "FunctionRegistry",
    "Note",
    "StateBehaviour",
    "StateContext",
    "TransitionData",
    "TransitionFunction",
]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class Note:
    """Something a state said about its run: why it failed, in words (see :meth:`StateContext.note`).

    Attributes:
        time: the chart clock when it was said.
        path: the saying state's path (``OACExecutor/Action/Verify``).
        text: the words.
    """

    time: float
    path: str
    text: str


class Cancellation(Protocol):
    """``ctx.cancelled``: set when the state is left (a ``threading.Event`` for a run phase)."""

    def is_set(self) -> bool: ...

    def wait(self, timeout: float | None = None) -> bool: ...


class StateContext(Protocol):
    """One visit (activation) of a state: its parameters and what its user code may do.

    Behaviour phases receive it as ``ctx``. ``ctx.input`` is read-only; ``ctx.local`` and
    ``ctx.output`` are dictionaries the code may change (prefer :meth:`set_output`, which
    checks the key and the type). Everything is discarded when the state is left. The
    interpreter's :class:`~skills.statechart.interpreter.ActiveState` is the one
    implementation; user code depends on this description only, so that the engine's
    runtime and the code it runs do not import each other.
    """

    @property
    def path(self) -> str:
        """``Root/Sub/Leaf``: the path of this state instance."""

    @property
    def name(self) -> str:
        """The state's name in its parent."""

    @property
    def state(self) -> str:
        """The template this instance was made from."""

    @property
    def input(self) -> Mapping[str, Any]:
        """The mapped inputs (read-only)."""

    @property
    def local(self) -> dict[str, Any]:
        """Local parameters, shared with the substates."""

    @property
    def output(self) -> dict[str, Any]:
        """Outputs, mapped by the transition that leaves the state."""

    @property
    def cancelled(self) -> Cancellation:
        """Set when the state is left; a run phase should return soon after."""

    @property
    def clock(self) -> Clock:
        """The chart's clock."""

    @property
    def config(self) -> Mapping[str, Any]:
        """The selected profile's group configuration."""

    @property
    def notes(self) -> tuple[Note, ...]:
        """Every note of this run so far, oldest first."""

    def now(self) -> float:
        """The chart clock's time [s]."""

    def set_output(self, key: str, value: Any) -> None:
        """Set a declared output, checking its type."""

    def set_local(self, key: str, value: Any) -> None:
        """Set a declared local parameter, checking its type."""

    def note(self, text: str) -> None:
        """Record why this state ends the way it does (for the run's report, not for transitions)."""

    def emit(self, event: str, payload: Mapping[str, Any] | None = None) -> None:
        """Raise ``event`` for this state; dropped if the state has been left by then."""

    def service(self, name: str) -> Any:
        """A service this state's template declares in ``requires``."""

    def start_timer(self, event: str, delay: float) -> TimerHandle:
        """Emit ``event`` for this state after ``delay`` seconds (cancelled when it is left)."""

    def install_condition(self, event: str, condition: str) -> None:
        """Emit ``event`` once ``condition`` holds on the observers (removed when left)."""


class StateBehaviour:
    """Base class of a state's user code; override the phases you need.

    The interpreter calls, for every visit of the state and in this order:

    1. ``on_enter(ctx)``: a short coordination step. Inputs are already mapped (read them
       from ``ctx.input``); set ``ctx.local`` here for substates. The initial substate is
       entered right after it returns.
    2. ``run(ctx)``: only if overridden; runs in its own worker thread while the state is
       active. Poll ``ctx.cancelled`` (a ``threading.Event``) and return when it is set;
       emit the outcome with ``ctx.emit(event)``. Anything it does after the state was
       left is ignored (its events are dropped as stale).
    3. ``on_exit(ctx)`` when this state's own transition is taken, or ``on_break(ctx)``
       when a higher level leaves while this state is still active. ``on_break`` defaults
       to ``on_exit``. Outputs set here are still mapped by the transition.

    After the exit all three parameter dictionaries are discarded: the next visit starts
    from the declared defaults again. An exception in a phase becomes the event
    ``failure`` of this state, carrying ``{"error": message}``, unless the interpreter's
    ``fatal`` predicate calls it a bug: then the chart stops at once.
    """

    def on_enter(self, ctx: StateContext) -> None:
        """Called when the state is entered, before its initial substate."""

    def run(self, ctx: StateContext) -> None:
        """The long-running computation; only started when a subclass overrides it."""

    def on_break(self, ctx: StateContext) -> None:
        """Called when a higher level leaves while this state is active; defaults to on_exit."""
        self.on_exit(ctx)

    def on_exit(self, ctx: StateContext) -> None:
        """Called when the state is left through one of its own transitions."""

    @classmethod
    def has_run(cls) -> bool:
        """Whether this behaviour has a run phase (a worker thread is started only then)."""
        return cls.run is not StateBehaviour.run


BehaviourFactory = Callable[[], StateBehaviour]


class BehaviourRegistry:
    """State behaviours by name; a chart's ``behaviour:`` field refers to these names."""

    def __init__(self) -> None:
        self._factories: dict[str, type[StateBehaviour]] = {}

    def register(self, name: str, cls: type[StateBehaviour]) -> type[StateBehaviour]:
        """Register ``cls`` under ``name``; returns ``cls``."""
        if not (isinstance(cls, type) and issubclass(cls, StateBehaviour)):
            raise NotABehaviour(f"behaviour {name!r} must be a StateBehaviour subclass, got {cls!r}")
        self._factories[name] = cls
        return cls

    def behaviour(self, name: str | None = None) -> Callable[[type[StateBehaviour]], type[StateBehaviour]]:
        """Decorator form: ``@registry.behaviour("Grasp")`` (default name: the class name)."""

        def deco(cls: type[StateBehaviour]) -> type[StateBehaviour]:
            return self.register(name or cls.__name__, cls)

        return deco

    def get(self, name: str, *, source: str | None = None) -> type[StateBehaviour]:
        try:
            return self._factories[name]
        except KeyError:
            raise UnknownName(name, "behaviour", self._factories, source=source) from None

    def has(self, name: str) -> bool:
        return name in self._factories

    def names(self) -> tuple[str, ...]:
        return tuple(self._factories)


@dataclass(frozen=True)
class Converter:
    """A typed one-value conversion used on a mapping (``via: position_of``)."""

    name: str
    fn: Callable[[Any], Any]
    from_type: str
    to_type: str


@dataclass
class TransitionData:
    """What a transition function sees: read-only sources and the destination's inputs.

    Attributes:
        source_output: outputs of the state being left.
        parent_input, parent_local: the parent's parameters.
        payload: the event's payload.
        target_input: the destination's inputs after the mappings; change them here.
    """

    source_output: Mapping[str, Any]
    parent_input: Mapping[str, Any]
    parent_local: Mapping[str, Any]
    payload: Mapping[str, Any]
    target_input: MutableMapping[str, Any]


@dataclass(frozen=True)
class TransitionFunction:
    """User code run on a transition after the mappings.

    Attributes:
        provides: input keys the function sets; they count as mapped in the load-time
            completeness check and their values are type-checked when it runs.
    """

    name: str
    fn: Callable[[TransitionData], None]
    provides: frozenset[str] = field(default_factory=frozenset)


class FunctionRegistry:
    """Converters and transition functions by name."""

    def __init__(self) -> None:
        self._converters: dict[str, Converter] = {}
        self._functions: dict[str, TransitionFunction] = {}

    @classmethod
    def default(cls) -> FunctionRegistry:
        """A registry with the built-in converters ``position_of`` (pose -> vector3) and
        ``magnitude`` (vector3 -> float)."""
        reg = cls()
        reg.register_converter(Converter("position_of", lambda v: list(position_of(v)), "pose", "vector3"))
        reg.register_converter(Converter("magnitude", vector_magnitude, "vector3", "float"))
        return reg

    def register_converter(self, converter: Converter) -> None:
        self._converters[converter.name] = converter

    def register_function(
        self, name: str, fn: Callable[[TransitionData], None], provides: Iterable[str] = ()
    ) -> None:
        self._functions[name] = TransitionFunction(name, fn, frozenset(provides))

    def converter(self, name: str, *, source: str | None = None) -> Converter:
        try:
            return self._converters[name]
        except KeyError:
            raise UnknownName(name, "converter", self._converters, source=source) from None

    def function(self, name: str, *, source: str | None = None) -> TransitionFunction:
        try:
            return self._functions[name]
        except KeyError:
            raise UnknownName(name, "transition function", self._functions, source=source) from None


@dataclass
class Extensions:
    """Everything a chart may refer to by name: types, checks, behaviours and functions."""

    types: TypeRegistry = field(default_factory=TypeRegistry.default)
    checks: CheckRegistry = field(default_factory=CheckRegistry.default)
    behaviours: BehaviourRegistry = field(default_factory=BehaviourRegistry)
    functions: FunctionRegistry = field(default_factory=FunctionRegistry.default)

    @classmethod
    def default(cls) -> Extensions:
        """Built-in types, checks and converters, no behaviours."""
        return cls()
