"""A state while it is active: its parameters and what its behaviour may do (``ctx``).

:class:`ActiveState` implements :class:`skills.statechart.behaviour.StateContext` for
one visit of a state. It reaches the interpreter that runs it only through
:class:`StateRuntime`, so this module does not import the interpreter.
"""

from __future__ import annotations

import enum
import threading
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any, Protocol

from skills.statechart.behaviour import Extensions, Note, StateBehaviour
from skills.statechart.clock import Clock, TimerHandle
from skills.statechart.compiled import CompiledState
from skills.statechart.conditions import parse_condition
from skills.statechart.errors import (
    ParameterMappingError,
    UnknownName,
    UnknownParameter,
)
from skills.statechart.model import (
    ChartSpec,
    SubstateKind,
)
from skills.statechart.observers import InstalledCondition

__all__ = ["ActiveState", "EventKind", "Extras", "RemoteHandle", "ServiceProvider", "StateRuntime"]


class EventKind(enum.IntEnum):
    """What an event in the interpreter's queues is."""

    NORMAL = 0  # raised by a state (``ctx.emit``) or sent to it
    COMPLETION = 1  # a state ended
    FAILURE = 2  # a state's phase raised
    STOP = 3  # the chart is stopped
    REMOTE_DONE = 4  # a remote state reported its outcome
    USER = 5  # sent from outside (``Interpreter.send``)


#: an emitted event's kind, as the interpreter's queues hold it (a plain int: compared per event)
_NORMAL = int(EventKind.NORMAL)


class StateRuntime(Protocol):
    """What an active state needs of the interpreter that runs it."""

    @property
    def clock(self) -> Clock: ...

    @property
    def config(self) -> Mapping[str, Any]: ...

    @property
    def extensions(self) -> Extensions: ...

    @property
    def chart(self) -> ChartSpec: ...

    @property
    def services(self) -> ServiceProvider | None: ...

    @property
    def notes(self) -> tuple[Note, ...]: ...

    def _add_note(self, note: Note) -> None: ...

    def _post(self, name: str, payload: Any, act: ActiveState | None, kind: int) -> None: ...

    def _start_timer(self, act: ActiveState, event: str, delay: float) -> TimerHandle: ...

    def _install_condition(self, act: ActiveState, event: str, expr: Any) -> None: ...


class RemoteHandle(Protocol):
    """What a remote substate needs from the group that offers its state."""

    def enter(
        self,
        state: str,
        inputs: Mapping[str, Any],
        on_done: Callable[[str, Mapping[str, Any]], None],
        on_failure: Callable[[str], None],
    ) -> int:
        """Start ``state`` with ``inputs``; report its outcome or a failure through the callbacks."""
        ...

    def cancel(self, call: int) -> None:
        """Break a started state (the parent left it)."""
        ...


class ServiceProvider(Protocol):
    """Named services (robot interface, memory, ...) states may use."""

    def get(self, name: str) -> Any: ...


class Extras:
    """Per-activation resources that only some states have (run thread, timers, ...)."""

    __slots__ = ("cancelled", "conditions", "remote", "thread", "timers")

    def __init__(self) -> None:
        self.cancelled: threading.Event | None = None
        self.thread: threading.Thread | None = None
        self.timers: list[TimerHandle] = []
        self.conditions: list[InstalledCondition] = []
        self.remote: tuple[RemoteHandle, int] | None = None


class _NeverSet:
    """Stand-in for ``ctx.cancelled`` of states without a run phase."""

    def is_set(self) -> bool:
        return False

    def wait(self, timeout: float | None = None) -> bool:
        return False


_NEVER = _NeverSet()


class ActiveState:
    """One visit (activation) of a state: the interpreter's side of what a behaviour gets as
    ``ctx`` (:class:`skills.statechart.behaviour.ActiveState` says what it may do)."""

    __slots__ = (
        "_behaviour",
        "_extras",
        "_in",
        "_interp",
        "_loc",
        "_out",
        "active",
        "child",
        "entered_at",
        "id",
        "node",
        "parent",
    )

    def __init__(
        self, interp: StateRuntime, node: CompiledState, parent: ActiveState | None, inputs: dict[str, Any]
    ):
        self._interp = interp
        self.node = node
        self.parent = parent
        self._in = inputs
        self._loc = node.defaults_local.copy()
        self._out: dict[str, Any] = {}
        self.child: ActiveState | None = None
        self.active = True
        self._behaviour: StateBehaviour | None = None
        self._extras: Extras | None = None
        self.id = 0
        self.entered_at = interp.clock.now()

    # -- inspection
    @property
    def path(self) -> str:
        """``Root/Sub/Leaf``: the path of this state instance."""
        return self.node.path

    @property
    def name(self) -> str:
        return self.node.name

    @property
    def state(self) -> str:
        """The template this instance was made from."""
        return self.node.spec.name if self.node.spec is not None else self.node.name

    @property
    def input(self) -> Mapping[str, Any]:
        return MappingProxyType(self._in)

    @property
    def local(self) -> dict[str, Any]:
        return self._loc

    @property
    def output(self) -> dict[str, Any]:
        return self._out

    @property
    def cancelled(self) -> threading.Event | _NeverSet:
        """Set when the state is left; a run phase should return soon after."""
        ex = self._extras
        return ex.cancelled if ex is not None and ex.cancelled is not None else _NEVER

    @property
    def clock(self) -> Clock:
        return self._interp.clock

    @property
    def config(self) -> Mapping[str, Any]:
        """The selected profile's group configuration."""
        return self._interp.config

    def now(self) -> float:
        return self._interp.clock.now()

    # -- acting
    def set_output(self, key: str, value: Any) -> None:
        """Set a declared output, checking its type."""
        self._set(self.node.output_types, self._out, "output", key, value)

    def set_local(self, key: str, value: Any) -> None:
        """Set a declared local parameter, checking its type."""
        types = {p.key: p.type for p in self.node.spec.locals} if self.node.spec else {}
        self._set(types, self._loc, "local", key, value)

    def _set(self, types: Mapping[str, str], target: dict[str, Any], kind: str, key: str, value: Any) -> None:
        if key not in types and self.node.kind is not SubstateKind.DYNAMIC_REMOTE:
            raise UnknownParameter(key, self.state, kind, types)
        tname = types.get(key, "any")
        if not self._interp.extensions.types.check(tname, value):
            raise ParameterMappingError(
                self._interp.chart.name, self.state, key, f"{kind} value {value!r} is not a {tname}"
            )
        target[key] = value

    def note(self, text: str) -> None:
        """Record why this state ends the way it does (for the run's report, not for transitions).

        Why: an outcome event (``Missed``, ``Empty``) says what happened, not why; the
        reason is what a monitor or a person needs, and threading it through every
        transition's mappings would double each chart. Notes of a run are kept in order
        on the interpreter (:attr:`Interpreter.notes`) for whoever reports the outcome.
        """
        self._interp._add_note(Note(self._interp.clock.now(), self.node.path, str(text)))

    @property
    def notes(self) -> tuple[Note, ...]:
        """Every note of this run so far, oldest first."""
        return self._interp.notes

    def emit(self, event: str, payload: Mapping[str, Any] | None = None) -> None:
        """Raise ``event`` for this state; handled by the parent's transitions leaving it.

        Dropped if this state has been left by the time the event is processed.
        """
        self._interp._post(event, payload, self, _NORMAL)

    def service(self, name: str) -> Any:
        """A service this state's template declares in ``requires``."""
        spec = self.node.spec
        if spec is None or name not in spec.requires:
            raise UnknownName(
                name,
                f"service of state {self.state!r} (declare it in 'requires')",
                spec.requires if spec else (),
            )
        services = self._interp.services
        if services is None:
            raise UnknownName(name, "service (the interpreter has none)", ())
        return services.get(name)

    def start_timer(self, event: str, delay: float) -> TimerHandle:
        """Emit ``event`` for this state after ``delay`` seconds (cancelled when it is left)."""
        return self._interp._start_timer(self, event, delay)

    def install_condition(self, event: str, condition: str) -> None:
        """Emit ``event`` once ``condition`` holds on the observers (removed when left)."""
        self._interp._install_condition(self, event, parse_condition(condition))

    def __repr__(self) -> str:
        return f"<ActiveState {self.path} #{self.id}{'' if self.active else ' (left)'}>"
