"""The interpreter: runs a validated :class:`ChartSpec` and holds all of its runtime state.

Design for speed and consistency:

* the chart is compiled once into a tree of nodes with per-event transition tables and
  pre-resolved defaults (profiles applied), so taking a transition is a dict lookup, a few
  dict copies and the mapping loop; no deepcopy, no per-event allocation of meta-events
  unless a listener is attached, no thread unless a state has a ``run`` phase;
* events are processed run-to-completion inside one critical section per interpreter
  (which covers every level of the chart, so a transition is taken once and a state is
  entered and exited once). The thread that sends an event processes it unless another
  thread is already processing, which then processes it before it leaves the section.
  Events raised while processing (end states, ``ctx.emit`` in a phase) are queued
  internally and run before external ones;
* every event carries its destination activation; an event for a state that has been
  left is dropped and reported as :class:`EventDropped`.

An event emitted by (or for) a substate is handled at its parent's level by the
transitions leaving that substate; if none matches, it moves up one level at a time
(the active ancestors' own transitions). Taking a transition breaks the active
substates of the source leaf first (``on_break``), exits the source (``on_exit``), maps
the parameters, runs the transition function and enters the target and its initial
substates recursively.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from types import MappingProxyType
from typing import Any, Protocol

from skills.statechart.behaviour import Extensions, Note, StateBehaviour, TransitionData
from skills.statechart.clock import Clock, SimulatedClock, TimerHandle
from skills.statechart.conditions import MISSING, FieldRef, compile_condition, parse_condition, to_text
from skills.statechart.errors import (
    InterpreterError,
    ParameterMappingError,
    ProfileError,
    StatechartError,
    UnknownName,
    UnknownParameter,
    UnknownState,
)
from skills.statechart.listeners import (
    ChartFinished,
    ConditionFired,
    EventDropped,
    EventReceived,
    Listener,
    MetaEvent,
    StateEntered,
    StateExited,
    StateFailed,
    TransitionTaken,
)
from skills.statechart.model import (
    FAILURE_EVENT,
    ChartSpec,
    MappingSource,
    MappingSpec,
    MappingTarget,
    StateSpec,
    SubstateKind,
    SubstateSpec,
)
from skills.statechart.observers import InstalledCondition, Observer, ObserverHub
from skills.statechart.profiles import ProfileTree
from skills.statechart.snapshot import ConfigurationSnapshot, StateSnapshot
from skills.statechart.validation import validate_chart

__all__ = ["ActiveState", "Interpreter", "RemoteHandle", "ServiceProvider"]


logger = logging.getLogger(__name__)

_EMPTY: Mapping[str, Any] = MappingProxyType({})

# event kinds
_NORMAL, _COMPLETION, _FAILURE, _STOP, _REMOTE_DONE, _USER = range(6)
_SRC_CODES = {
    MappingSource.OUTPUT: 0,
    MappingSource.PARENT_INPUT: 1,
    MappingSource.PARENT_LOCAL: 2,
    MappingSource.VALUE: 3,
    MappingSource.EVENT: 4,
}
_GUARD_SCOPES = {"event": 0, "output": 1, "input": 2, "local": 3}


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


class _Ops:
    """Compiled mappings: tuples ``(source code, source key, target key, converter, value)``."""

    __slots__ = ()


_Op = tuple[int, "str | None", str, "Callable[[Any], Any] | None", Any]


def _apply(
    ops: tuple[_Op, ...],
    src_out: Mapping[str, Any],
    p_in: Mapping[str, Any],
    p_loc: Mapping[str, Any],
    payload: Mapping[str, Any],
    into: dict[str, Any],
) -> None:
    for code, sk, dk, conv, val in ops:
        if code == 0:
            v = src_out.get(sk, MISSING)  # type: ignore[arg-type]
        elif code == 1:
            v = p_in.get(sk, MISSING)  # type: ignore[arg-type]
        elif code == 2:
            v = p_loc.get(sk, MISSING)  # type: ignore[arg-type]
        elif code == 3:
            v = val
        else:
            v = payload.get(sk, MISSING)  # type: ignore[arg-type]
        if v is MISSING:
            continue
        into[dk] = v if conv is None else conv(v)


class _Trans:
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
        self.source: _Node | None = None
        self.target: _Node = None  # type: ignore[assignment]
        self.guard: Callable[[Any], bool] | None = None
        self.guard_text = ""
        self.ops: tuple[_Op, ...] = ()
        self.to_local: tuple[_Op, ...] = ()
        self.to_output: tuple[_Op, ...] = ()
        self.function: Callable[[TransitionData], None] | None = None
        self.required: frozenset[str] = frozenset()
        self.checks: tuple[tuple[str, str], ...] = ()


class _Node:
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

    def __init__(self, name: str, path: str, parent: _Node | None, sub: SubstateSpec | None) -> None:
        self.name = name
        self.path = path
        self.parent = parent
        self.sub = sub
        self.kind = sub.kind if sub is not None else SubstateKind.LOCAL
        self.spec: StateSpec | None = None
        self.children: dict[str, _Node] = {}
        self.initial: _Trans | None = None
        self.out: dict[str, tuple[_Trans, ...]] = {}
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
        self.morphs: dict[str, _Node] = {}


class _Extras:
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

    def __init__(self, interp: Interpreter, node: _Node, parent: ActiveState | None, inputs: dict[str, Any]):
        self._interp = interp
        self.node = node
        self.parent = parent
        self._in = inputs
        self._loc = node.defaults_local.copy()
        self._out: dict[str, Any] = {}
        self.child: ActiveState | None = None
        self.active = True
        self._behaviour: StateBehaviour | None = None
        self._extras: _Extras | None = None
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


class Interpreter:
    """Runs one chart.

    Args:
        chart: the chart (validated here with ``extensions``).
        extensions: types, checks, behaviours and functions the chart refers to.
        clock: time source (default: a :class:`SimulatedClock` at 0).
        profiles, profile: the profile tree and the selected profile (default: its root).
        observers: observers the chart's conditions read, by name.
        services: named services states may use (``ctx.service``).
        remote_groups: handles of the groups remote substates use, by group name.
        fatal: which exceptions of a phase (``on_enter``, ``run``, a transition function)
            are bugs rather than failures of the state: one for which it returns True does
            not become the state's ``failure`` event (which the chart would handle, and a
            caller might retry) but stops the chart at once, as :meth:`stop` does, with no
            outcome, ``error`` naming the state, the phase and the exception, and
            ``exception`` holding it (its stack is logged at debug level). Default: none
            is fatal, every exception is the state's ``failure`` event.
    """

    def __init__(
        self,
        chart: ChartSpec,
        *,
        extensions: Extensions | None = None,
        clock: Clock | None = None,
        profiles: ProfileTree | None = None,
        profile: str | None = None,
        observers: Mapping[str, Observer] | Iterable[Observer] | None = None,
        services: ServiceProvider | None = None,
        remote_groups: Mapping[str, RemoteHandle] | None = None,
        fatal: Callable[[BaseException], bool] | None = None,
    ) -> None:
        self.extensions = extensions or Extensions.default()
        validate_chart(chart, self.extensions)
        self.chart = chart
        self.clock: Clock = clock or SimulatedClock()
        self.profiles = profiles or ProfileTree()
        self.profile = profile or self.profiles.root
        self.config = self.profiles.config(self.profile)
        if observers is None:
            obs: dict[str, Observer] = {}
        elif isinstance(observers, Mapping):
            obs = dict(observers)
        else:
            obs = {o.name: o for o in observers}
        for name, ospec in chart.observers.items():
            o = obs.get(name)
            if o is None:
                continue
            missing = set(ospec.fields) - set(o.fields)
            if missing:
                raise StatechartError(
                    f"observer {name!r} lacks fields {sorted(missing)} that chart {chart.name!r} reads"
                )
        self._hub = ObserverHub(obs)
        self.services = services
        self.remote_groups: dict[str, RemoteHandle] = dict(remote_groups or {})
        self._listeners: list[Listener] = []
        self._lock = threading.Lock()
        self._owner: int | None = None
        self._internal: deque[tuple[str, Any, ActiveState | None, int]] = deque()
        self._external: deque[tuple[str, Any, ActiveState | None, int]] = deque()
        self._cv = threading.Condition()
        self._waiters = 0
        self._root: ActiveState | None = None
        self._next_id = 0
        self._started = False
        self._done = threading.Event()
        self.outcome: str | None = None
        self.outputs: dict[str, Any] = {}
        self.error: str | None = None
        #: the first exception of a phase that ``fatal`` called a bug (the chart was stopped)
        self.exception: BaseException | None = None
        self._fatal = fatal
        self.transitions_taken = 0
        self._notes: list[Note] = []
        self._notes_lock = threading.Lock()
        self._root_node = self._compile_root()

    # ------------------------------------------------------------ compilation

    def _compile_root(self) -> _Node:
        root = _Node(self.chart.root, self.chart.root, None, None)
        self._compile_state(root, self.chart.root_state, 0)
        return root

    def _compile_state(self, node: _Node, spec: StateSpec, depth: int) -> None:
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
            child = _Node(sub.name, f"{node.path}/{sub.name}", node, sub)
            node.children[sub.name] = child
            if sub.kind is SubstateKind.LOCAL and sub.state is not None:
                self._compile_state(child, self.chart.state(sub.state), depth + 1)
            elif sub.kind is SubstateKind.REMOTE and sub.state is not None:
                tpl = self.chart.state(sub.state)
                child.spec = tpl
                child.input_types = {p.key: p.type for p in tpl.inputs}
                child.output_types = {p.key: p.type for p in tpl.outputs}
                child.defaults_in = {p.key: p.default for p in tpl.inputs if p.has_default}
        if spec.initial is not None:
            t = _Trans()
            t.target = node.children[spec.initial.target]
            self._compile_mappings(t, spec.initial.mappings, None)
            node.initial = t
        table: dict[str, dict[str, list[_Trans]]] = {}
        for ts in spec.transitions:
            t = _Trans()
            t.event = ts.event
            t.source = node.children[ts.source]
            t.target = node.children[ts.target]
            if ts.guard is not None:
                t.guard = compile_condition(ts.guard, _guard_getter, ext.checks)
                t.guard_text = to_text(ts.guard)
            if ts.function is not None:
                fn = ext.functions.function(ts.function)
                t.function = fn.fn
                extra = tuple((k, t.target.input_types.get(k, "any")) for k in sorted(fn.provides))
            else:
                extra = ()
            self._compile_mappings(t, ts.mappings, ts.function)
            t.checks = t.checks + extra
            table.setdefault(ts.source, {}).setdefault(ts.event, []).append(t)
        for src, by_event in table.items():
            node.children[src].out = {e: tuple(lst) for e, lst in by_event.items()}

    def _compile_mappings(self, t: _Trans, mappings: tuple[MappingSpec, ...], function: str | None) -> None:
        ext = self.extensions
        ins: list[_Op] = []
        loc: list[_Op] = []
        outs: list[_Op] = []
        checks: list[tuple[str, str]] = []
        target = t.target
        for m in mappings:
            conv = ext.functions.converter(m.via).fn if m.via else None
            op: _Op = (_SRC_CODES[m.source], m.key, m.target_key, conv, m.value)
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

    def _morph(self, node: _Node, template: str) -> _Node:
        cached = node.morphs.get(template)
        if cached is not None:
            return cached
        spec = self.chart.state(template)
        m = _Node(node.name, node.path, node.parent, node.sub)
        m.kind = SubstateKind.LOCAL
        m.out = node.out
        m.timers, m.conditions = node.timers, node.conditions
        self._compile_state(m, spec, 0)
        node.morphs[template] = m
        return m

    # ------------------------------------------------------------ public API

    @property
    def notes(self) -> tuple[Note, ...]:
        """What states noted about this run (:meth:`ActiveState.note`), oldest first."""
        with self._notes_lock:
            return tuple(self._notes)

    def _add_note(self, note: Note) -> None:
        with self._notes_lock:  # run phases note from their worker threads
            self._notes.append(note)

    def attach(self, listener: Listener) -> None:
        """Feed ``listener`` every meta-event from now on (called in the processing thread)."""
        self._listeners.append(listener)

    def detach(self, listener: Listener) -> None:
        self._listeners.remove(listener)

    @property
    def running(self) -> bool:
        """Started and not yet finished or stopped."""
        return self._started and not self._done.is_set()

    @property
    def finished(self) -> bool:
        return self._done.is_set()

    def start(self, inputs: Mapping[str, Any] | None = None) -> Interpreter:
        """Enter the root with ``inputs`` (checked against its declared inputs) and its
        initial substates recursively; returns ``self``."""
        if self._started:
            raise InterpreterError(f"chart {self.chart.name!r} was already started; make a new Interpreter")
        node = self._root_node
        spec = self.chart.root_state
        values = node.defaults_in.copy()
        for key, value in (inputs or {}).items():
            if key not in node.input_types:
                raise UnknownParameter(key, spec.name, "input", node.input_types)
            if not self.extensions.types.check(node.input_types[key], value):
                raise ParameterMappingError(
                    self.chart.name, spec.name, key, f"value {value!r} is not a {node.input_types[key]}"
                )
            values[key] = value
        missing = [p.key for p in spec.inputs if p.required and p.key not in values]
        if missing:
            raise ParameterMappingError(
                self.chart.name, spec.name, missing[0], "required input of the chart was not given"
            )
        self._started = True
        self._locked(lambda: self._enter(node, None, values))
        return self

    def send(
        self,
        event: str,
        payload: Mapping[str, Any] | None = None,
        *,
        target: str | ActiveState | None = None,
    ) -> None:
        """Send ``event`` to the chart.

        Without ``target`` the event starts at the innermost active state and moves up
        until a level has a transition for it. With a target (a state path or context)
        it is handled for that state only if it is still active; else it is dropped.
        """
        if not self._started:
            raise InterpreterError(f"chart {self.chart.name!r} is not started; call start() first")
        act: ActiveState | None
        if target is None or isinstance(target, ActiveState):
            act = target
        else:
            act = self._find(target)
            if act is None:
                self._drop(event, target, "state not active")
                return
        self._post(event, payload, act, _USER)

    def stop(self) -> None:
        """Break every active state, leaf first; the chart ends without an outcome."""
        if not self._started or self._done.is_set():
            return
        if self._owner == threading.get_ident():
            self._internal.append(("", None, None, _STOP))
            return
        self._locked(self._stop_all)

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the chart finished (or was stopped); returns whether it did."""
        return self._done.wait(timeout)

    def wait_for(self, predicate: Callable[[Interpreter], bool], timeout: float = 5.0) -> bool:
        """Block until ``predicate(self)`` holds after some processing, up to ``timeout`` [s]."""
        deadline = time.monotonic() + timeout
        with self._cv:
            self._waiters += 1
            try:
                while not predicate(self):
                    left = deadline - time.monotonic()
                    if left <= 0:
                        return False
                    self._cv.wait(min(left, 0.05))
                return True
            finally:
                self._waiters -= 1

    @property
    def configuration(self) -> tuple[str, ...]:
        """Paths of the active states, root first (one per level)."""
        out = []
        a = self._root
        while a is not None:
            out.append(a.node.path)
            a = a.child
        return tuple(out)

    def is_active(self, path: str) -> bool:
        return path in self.configuration

    def context(self, path: str) -> ActiveState:
        """The live context of an active state (for tests and tools)."""
        act = self._find(path)
        if act is None:
            raise UnknownState(path, self.configuration, where="the active configuration")
        return act

    def snapshot(self) -> ConfigurationSnapshot:
        """A frozen copy of the active configuration and each active state's parameters."""
        mine = self._owner == threading.get_ident()
        if not mine:
            self._lock.acquire()
        try:
            states = []
            a = self._root
            while a is not None:
                states.append(
                    StateSnapshot(
                        path=a.node.path,
                        state=a.state,
                        kind=a.node.kind.value,
                        activation=a.id,
                        inputs=MappingProxyType(dict(a._in)),
                        locals=MappingProxyType(dict(a._loc)),
                        outputs=MappingProxyType(dict(a._out)),
                        entered_at=a.entered_at,
                    )
                )
                a = a.child
        finally:
            if not mine:
                self._lock.release()
                self._drain()  # events other threads queued while we held the section
        return ConfigurationSnapshot(
            chart=self.chart.name,
            time=self.clock.now(),
            states=tuple(states),
            finished=self._done.is_set(),
            outcome=self.outcome,
            outputs=MappingProxyType(dict(self.outputs)),
        )

    # ------------------------------------------------------------ event plumbing

    def _find(self, path: str) -> ActiveState | None:
        a = self._root
        while a is not None:
            if a.node.path == path:
                return a
            a = a.child
        return None

    def _post(self, name: str, payload: Any, act: ActiveState | None, kind: int) -> None:
        if self._owner == threading.get_ident():
            self._internal.append((name, payload, act, kind))
            return
        self._external.append((name, payload, act, kind))
        self._drain()

    def _locked(self, fn: Callable[[], None]) -> None:
        with self._lock:
            self._owner = threading.get_ident()
            try:
                fn()
                self._drain_locked()
            finally:
                self._owner = None
        self._drain()
        self._notify()

    def _drain(self) -> None:
        internal, external = self._internal, self._external
        while internal or external:
            if not self._lock.acquire(False):
                return
            self._owner = threading.get_ident()
            try:
                self._drain_locked()
            finally:
                self._owner = None
                self._lock.release()
            if self._waiters:
                self._notify()

    def _drain_locked(self) -> None:
        internal, external = self._internal, self._external
        process = self._process
        while True:
            if internal:
                ev = internal.popleft()
            elif external:
                ev = external.popleft()
            else:
                return
            process(*ev)

    def _notify(self) -> None:
        with self._cv:
            self._cv.notify_all()

    def _emit(self, meta: MetaEvent) -> None:
        for listener in self._listeners:
            listener(meta)

    def _drop(self, name: str, target: str | None, reason: str) -> None:
        logger.debug("chart %s: dropped event %r for %s: %s", self.chart.name, name, target, reason)
        if self._listeners:
            self._emit(EventDropped(self.clock.now(), name, target, reason))

    def _process(self, name: str, payload: Any, act: ActiveState | None, kind: int) -> None:
        if kind == _STOP:
            self._stop_all()
            return
        root = self._root
        if root is None or self._done.is_set():
            self._drop(name, act.node.path if act else None, "chart not running")
            return
        if act is None:
            a = root
            while a.child is not None:
                a = a.child
        elif not act.active:
            self._drop(name, act.node.path, "state already left")
            return
        else:
            a = act
        if kind == _REMOTE_DONE:
            a._out.update(payload)
        elif kind == _USER and self._listeners:
            self._emit(
                EventReceived(self.clock.now(), name, act.node.path if act else None, dict(payload or {}))
            )
        src = a
        x: ActiveState | None = a
        while x is not None:
            ts = x.node.out.get(name)
            if ts is not None:
                par = x.parent
                assert par is not None
                for t in ts:
                    g = t.guard
                    if g is None or g((payload or _EMPTY, x._out, par._in, par._loc)):
                        self._take(t, x, name, payload or _EMPTY)
                        return
            x = x.parent
        if src is root and kind == _COMPLETION:
            self._finish(name)
        elif kind == _FAILURE:
            self.error = str((payload or {}).get("error", "failure"))
            logger.warning(
                "chart %s: unhandled failure of %s: %s", self.chart.name, src.node.path, self.error
            )
            self._finish(FAILURE_EVENT)
        else:
            self._drop(name, src.node.path, "no transition for this event")

    # ------------------------------------------------------------ transitions

    def _take(self, t: _Trans, a: ActiveState, name: str, payload: Mapping[str, Any]) -> None:
        par = a.parent
        assert par is not None
        if a.child is None:
            self._leave(a, True)
        else:
            self._leave_subtree(a)
        inputs = t.target.defaults_in.copy()
        src_out = a._out
        if t.ops:
            _apply(t.ops, src_out, par._in, par._loc, payload, inputs)
        if t.to_local:
            _apply(t.to_local, src_out, par._in, par._loc, payload, par._loc)
        if t.to_output:
            _apply(t.to_output, src_out, par._in, par._loc, payload, par._out)
        if t.function is not None:
            try:
                t.function(
                    TransitionData(
                        MappingProxyType(src_out),
                        MappingProxyType(par._in),
                        MappingProxyType(par._loc),
                        payload,
                        inputs,
                    )
                )
            except Exception as exc:
                self._fail(par, f"transition function of {a.node.path} --{name}-->", exc)
                return
        if not self._check_inputs(t, inputs, par, f"{a.node.path} --{name}--> {t.target.path}"):
            return
        self.transitions_taken += 1
        if self._listeners:
            self._emit(
                TransitionTaken(
                    self.clock.now(), name, a.node.path, t.target.path, dict(inputs), dict(payload)
                )
            )
        self._enter(t.target, par, inputs)

    def _check_inputs(self, t: _Trans, inputs: dict[str, Any], par: ActiveState, what: str) -> bool:
        if t.required and not t.required.issubset(inputs):
            missing = sorted(t.required - set(inputs))
            self._fail(
                par,
                what,
                ParameterMappingError(
                    self.chart.name,
                    t.target.spec.name if t.target.spec else t.target.name,
                    missing[0],
                    "required input has no value at run time (an optional source was not set)",
                ),
            )
            return False
        if t.checks:
            types = self.extensions.types
            for key, tname in t.checks:
                if key in inputs and not types.check(tname, inputs[key]):
                    self._fail(
                        par,
                        what,
                        ParameterMappingError(
                            self.chart.name,
                            t.target.spec.name if t.target.spec else t.target.name,
                            key,
                            f"value {inputs[key]!r} is not a {tname}",
                        ),
                    )
                    return False
        return True

    def _leave_subtree(self, a: ActiveState) -> None:
        chain = []
        x: ActiveState | None = a
        while x is not None:
            chain.append(x)
            x = x.child
        for x in reversed(chain):
            self._leave(x, x is a or x.node.kind is SubstateKind.END)

    def _leave(self, x: ActiveState, exit_: bool) -> None:
        x.active = False
        if x.parent is not None:
            x.parent.child = None
        if x._extras is not None:
            self._teardown(x, x._extras)
        b = x._behaviour
        if b is not None:
            try:
                if exit_:
                    b.on_exit(x)
                else:
                    b.on_break(x)
            except Exception as exc:
                logger.exception(
                    "chart %s: %s of %s raised",
                    self.chart.name,
                    "on_exit" if exit_ else "on_break",
                    x.node.path,
                )
                if self._listeners:
                    self._emit(
                        StateFailed(
                            self.clock.now(), x.node.path, "on_exit" if exit_ else "on_break", repr(exc)
                        )
                    )
        if self._listeners:
            self._emit(
                StateExited(self.clock.now(), x.node.path, "exit" if exit_ else "break", x.id, dict(x._out))
            )

    def _teardown(self, x: ActiveState, ex: _Extras) -> None:
        if ex.cancelled is not None:
            ex.cancelled.set()
        for h in ex.timers:
            h.cancel()
        for c in ex.conditions:
            c.remove()
        if ex.remote is not None:
            handle, call = ex.remote
            ex.remote = None
            try:
                handle.cancel(call)
            except Exception:
                logger.exception("chart %s: cancelling remote state %s failed", self.chart.name, x.node.path)

    def _enter(self, node: _Node, parent: ActiveState | None, inputs: dict[str, Any]) -> None:
        act = ActiveState(self, node, parent, inputs)
        self._next_id += 1
        act.id = self._next_id
        if parent is not None:
            parent.child = act
        else:
            self._root = act
        if self._listeners:
            self._emit(StateEntered(self.clock.now(), node.path, act.state, dict(inputs), act.id))
        kind = node.kind
        if kind is not SubstateKind.LOCAL:
            if kind is SubstateKind.END:
                self._internal.append((node.name, None, parent, _COMPLETION))
            elif kind is SubstateKind.REMOTE:
                self._enter_remote(act, node.spec.name if node.spec else node.name, inputs)
            else:
                self._enter_dynamic(act)
            return
        self._activate(act)

    def _activate(self, act: ActiveState) -> None:
        node = act.node
        cls = node.behaviour_cls
        if cls is not None:
            b = cls()
            act._behaviour = b
            try:
                b.on_enter(act)
            except Exception as exc:
                self._fail(act, "on_enter", exc)
                return
        if node.timers or node.conditions:
            self._install_triggers(act)
        if node.has_run:
            ex = act._extras or _Extras()
            act._extras = ex
            ex.cancelled = threading.Event()
            ex.thread = threading.Thread(
                target=self._run_phase, args=(act,), name=f"run:{node.path}", daemon=True
            )
            ex.thread.start()
        init = node.initial
        if init is not None:
            inp = init.target.defaults_in.copy()
            if init.ops:
                _apply(init.ops, _EMPTY, act._in, act._loc, _EMPTY, inp)
            if not self._check_inputs(init, inp, act, f"initial transition of {node.path}"):
                return
            self._enter(init.target, act, inp)

    def _run_phase(self, act: ActiveState) -> None:
        b = act._behaviour
        assert b is not None
        try:
            b.run(act)
        except Exception as exc:
            if act.active:
                self._fail(act, "run", exc)
            else:
                logger.debug("run of %s raised after the state was left: %r", act.node.path, exc)

    def _fail(self, act: ActiveState, phase: str, exc: BaseException | str) -> None:
        msg = exc if isinstance(exc, str) else f"{type(exc).__name__}: {exc}"
        if isinstance(exc, BaseException) and not isinstance(exc, StatechartError):
            logger.warning("chart %s: %s of %s failed: %s", self.chart.name, phase, act.node.path, msg)
        if self._listeners:
            self._emit(StateFailed(self.clock.now(), act.node.path, phase, msg))
        if isinstance(exc, BaseException) and self._fatal is not None and self._fatal(exc):
            # a bug: no failure event for the chart to recover from; the chart stops here
            logger.debug("chart %s: %s of %s raised", self.chart.name, phase, act.node.path, exc_info=exc)
            if self.exception is None:
                self.exception = exc
                self.error = f"{phase} of {act.node.path} raised {msg}"
            self._post("", None, None, _STOP)
            return
        self._post(FAILURE_EVENT, {"error": msg, "state": act.node.path}, act, _FAILURE)

    def _install_triggers(self, act: ActiveState) -> None:
        for timer in act.node.timers:
            delay = timer.after if not isinstance(timer.after, str) else act._in.get(timer.after, MISSING)
            if delay is MISSING:
                self._fail(act, "timer", f"timer {timer.event!r}: input {timer.after!r} has no value")
                return
            self._start_timer(act, timer.event, float(delay))
        for cond in act.node.conditions:
            self._install_condition(act, cond.event, cond.when)

    def _start_timer(self, act: ActiveState, event: str, delay: float) -> TimerHandle:
        ex = act._extras or _Extras()
        act._extras = ex
        handle = self.clock.call_later(delay, lambda: self._post(event, None, act, _NORMAL))
        ex.timers.append(handle)
        return handle

    def _install_condition(self, act: ActiveState, event: str, expr: Any) -> None:
        ex = act._extras or _Extras()
        act._extras = ex
        text = to_text(expr)

        def fire() -> None:
            if self._listeners and act.active:
                self._emit(ConditionFired(self.clock.now(), event, act.node.path, text))
            self._post(event, None, act, _NORMAL)

        try:
            cond = self._hub.install(expr, fire, self.extensions.checks, act._in, text)
        except StatechartError as exc:
            self._fail(act, "condition", exc)
            return
        ex.conditions.append(cond)
        if not act.active:  # left while installing from another thread
            cond.remove()

    def _enter_remote(self, act: ActiveState, state: str, inputs: Mapping[str, Any]) -> None:
        group = act.node.group or ""
        handle = self.remote_groups.get(group)
        if handle is None:
            self._fail(
                act,
                "remote",
                f"no remote group {group!r} is connected (connected: "
                f"{', '.join(self.remote_groups) or 'none'})",
            )
            return
        ex = act._extras or _Extras()
        act._extras = ex

        def done(outcome: str, outputs: Mapping[str, Any]) -> None:
            ex.remote = None
            self._post(outcome, dict(outputs), act, _REMOTE_DONE)

        def failed(message: str) -> None:
            ex.remote = None
            self._post(FAILURE_EVENT, {"error": message, "state": act.node.path}, act, _FAILURE)

        try:
            call = handle.enter(state, dict(inputs), done, failed)
        except StatechartError as exc:
            self._fail(act, "remote", exc)
            return
        if ex.remote is None and act.active:
            ex.remote = (handle, call)
        if act.node.timers or act.node.conditions:
            self._install_triggers(act)

    def _enter_dynamic(self, act: ActiveState) -> None:
        node = act.node
        key = node.state_input or ""
        name = act._in.get(key)
        if not isinstance(name, str) or not name:
            self._fail(act, "dynamic", f"input {key!r} must name the state to become, got {name!r}")
            return
        spread_key = node.sub.spread_input if node.sub is not None else None
        spread = act._in.get(spread_key, {}) if spread_key else {}
        if not isinstance(spread, Mapping) or not all(isinstance(k, str) for k in spread):
            self._fail(act, "dynamic", f"input {spread_key!r} must map input names to values, got {spread!r}")
            return
        # the spread entries first: an input mapped on its own takes precedence
        inputs = dict(spread)
        inputs.update((k, v) for k, v in act._in.items() if k not in (key, spread_key))
        if node.group:
            self._enter_remote(act, name, inputs)
            return
        if name not in self.chart.states:
            self._fail(
                act, "dynamic", UnknownState(name, self.chart.states, where=f"chart {self.chart.name!r}")
            )
            return
        morph = self._morph(node, name)
        spec = morph.spec
        assert spec is not None
        undeclared = sorted(k for k in spread if k not in spec.input_map)
        if undeclared:
            self._fail(
                act,
                "dynamic",
                ParameterMappingError(
                    self.chart.name,
                    name,
                    undeclared[0],
                    f"no such input (spread from input {spread_key!r} of {node.path}); "
                    f"inputs: {', '.join(spec.input_map) or 'none'}",
                ),
            )
            return
        values = morph.defaults_in.copy()
        values.update(inputs)
        types = self.extensions.types
        for p in spec.inputs:
            if p.required and p.key not in values:
                self._fail(
                    act,
                    "dynamic",
                    ParameterMappingError(self.chart.name, name, p.key, "required input not mapped"),
                )
                return
            if p.key in values and not types.check(p.type, values[p.key]):
                self._fail(
                    act,
                    "dynamic",
                    ParameterMappingError(
                        self.chart.name, name, p.key, f"value {values[p.key]!r} is not a {p.type}"
                    ),
                )
                return
        act.node = morph
        act._in = values
        act._loc = morph.defaults_local.copy()
        self._activate(act)

    def _finish(self, outcome: str) -> None:
        root = self._root
        if root is not None:
            self.outputs = dict(root._out)
            self._leave_subtree(root)
        self._root = None
        self.outcome = outcome
        if self._listeners:
            self._emit(ChartFinished(self.clock.now(), self.chart.name, outcome, dict(self.outputs)))
        self._done.set()

    def _stop_all(self) -> None:
        root = self._root
        if root is None:
            return
        chain = []
        x: ActiveState | None = root
        while x is not None:
            chain.append(x)
            x = x.child
        for x in reversed(chain):
            self._leave(x, False)
        self._root = None
        self._done.set()


def _guard_getter(f: FieldRef) -> Callable[[Any], Any]:
    idx = _GUARD_SCOPES[f.scope]
    key = f.key
    return lambda env: env[idx].get(key, MISSING)
