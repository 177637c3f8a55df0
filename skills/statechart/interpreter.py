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

One idea: running a compiled chart (:mod:`skills.statechart.compiled`): events run to
completion, states entered and left (:mod:`skills.statechart.active`) with their timers,
conditions, remote and dynamic substates.
"""

from __future__ import annotations

import logging
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Mapping
from types import MappingProxyType
from typing import Any

from skills.statechart.active import ActiveState, EventKind, Extras, RemoteHandle, ServiceProvider
from skills.statechart.behaviour import Extensions, Note, TransitionData
from skills.statechart.clock import Clock, SimulatedClock, TimerHandle
from skills.statechart.compiled import ChartCompiler, CompiledState, CompiledTransition, apply_mappings
from skills.statechart.conditions import MISSING, to_text
from skills.statechart.errors import (
    InterpreterError,
    ParameterMappingError,
    StatechartError,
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
    SubstateKind,
)
from skills.statechart.observers import Observer, ObserverHub
from skills.statechart.profiles import ProfileTree
from skills.statechart.snapshot import ConfigurationSnapshot, StateSnapshot
from skills.statechart.validation import validate_chart

__all__ = ["Interpreter"]


logger = logging.getLogger(__name__)

_EMPTY: Mapping[str, Any] = MappingProxyType({})

# plain ints in the queues: compared on every event, an int is cheaper than an enum member
_NORMAL, _COMPLETION, _FAILURE, _STOP, _REMOTE_DONE, _USER = (int(kind) for kind in EventKind)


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
        self._compiler = ChartCompiler(chart, self.extensions, self.profiles, self.profile)
        self._root_node = self._compiler.root()

    # ------------------------------------------------------------ compilation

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

    def _take(self, t: CompiledTransition, a: ActiveState, name: str, payload: Mapping[str, Any]) -> None:
        par = a.parent
        assert par is not None
        if a.child is None:
            self._leave(a, True)
        else:
            self._leave_subtree(a)
        inputs = t.target.defaults_in.copy()
        src_out = a._out
        if t.ops:
            apply_mappings(t.ops, src_out, par._in, par._loc, payload, inputs)
        if t.to_local:
            apply_mappings(t.to_local, src_out, par._in, par._loc, payload, par._loc)
        if t.to_output:
            apply_mappings(t.to_output, src_out, par._in, par._loc, payload, par._out)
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

    def _check_inputs(
        self, t: CompiledTransition, inputs: dict[str, Any], par: ActiveState, what: str
    ) -> bool:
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

    def _teardown(self, x: ActiveState, ex: Extras) -> None:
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

    def _enter(self, node: CompiledState, parent: ActiveState | None, inputs: dict[str, Any]) -> None:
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
            ex = act._extras or Extras()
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
                apply_mappings(init.ops, _EMPTY, act._in, act._loc, _EMPTY, inp)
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
        ex = act._extras or Extras()
        act._extras = ex
        handle = self.clock.call_later(delay, lambda: self._post(event, None, act, _NORMAL))
        ex.timers.append(handle)
        return handle

    def _install_condition(self, act: ActiveState, event: str, expr: Any) -> None:
        ex = act._extras or Extras()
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
        ex = act._extras or Extras()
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
        morph = self._compiler.morph(node, name)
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
