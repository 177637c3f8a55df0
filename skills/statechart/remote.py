"""Remote groups: a group running in its own process, used through remote substates.

The engine starts the process (``multiprocessing``, spawn start method) and talks to it
over a ``multiprocessing`` connection (a pipe on one host); no home-made network protocol.
The child loads the group's chart files, imports the modules that register its
behaviours, and answers:

* ``("enter", call, state, inputs)`` -> later ``("done", call, outcome, outputs)`` or
  ``("failed", call, message)``;
* ``("cancel", call)`` -> the state is broken;
* ``("reload", token, path)`` -> ``("reloaded", token, error or None, offered)``: an
  edited chart file is loaded again into the running group;
* ``("stop",)`` -> the process ends.

The parent side (:class:`RemoteGroup`) is a :class:`~skills.statechart.interpreter.RemoteHandle`.
One reader thread waits on the pipe and on the process sentinel; when the process dies
(even by SIGKILL) every pending call becomes a ``failure`` event of its remote substate
at once, so the parent's chart decides what happens next.
"""

from __future__ import annotations

import contextlib
import importlib
import itertools
import logging
import multiprocessing
import threading
from collections.abc import Callable, Iterable, Mapping, Sequence
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

from skills.statechart.errors import RemoteGroupError

__all__ = ["RemoteGroup", "serve_group"]

logger = logging.getLogger(__name__)


def _build_group(name: str, files: Sequence[str], modules: Sequence[str], profile: str | None) -> Any:
    from skills.statechart.behaviour import Extensions
    from skills.statechart.groups import Group
    from skills.statechart.io import load_profiles

    ext = Extensions.default()
    for mod_name in modules:
        module = importlib.import_module(mod_name)
        register = getattr(module, "register", None)
        if register is None:
            raise RemoteGroupError(f"module {mod_name!r} has no register(extensions) function")
        register(ext)
    profiles = None
    if files:
        profiles = load_profiles(files[0])
    group = Group(name, extensions=ext, profiles=profiles, profile=profile)
    for f in files:
        group.load(f)
    return group


def serve_group(
    conn: Connection, name: str, files: Sequence[str], modules: Sequence[str], profile: str | None
) -> None:
    """Entry point of the child process: serve one group over ``conn`` until told to stop."""
    from skills.statechart.clock import WallClock

    send_lock = threading.Lock()

    def send(msg: tuple[Any, ...]) -> None:
        with send_lock, contextlib.suppress(OSError, EOFError):
            conn.send(msg)

    try:
        group = _build_group(name, files, modules, profile)
        group.clock = WallClock()
    except Exception as exc:
        send(("error", f"{type(exc).__name__}: {exc}"))
        return
    send(("ready", group.offered()))
    calls: dict[int, int] = {}
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            break
        op = msg[0]
        if op == "enter":
            _, call, state, inputs = msg
            try:
                local = group.enter(
                    state,
                    inputs,
                    lambda outcome, outputs, c=call: send(("done", c, outcome, dict(outputs))),
                    lambda message, c=call: send(("failed", c, message)),
                )
                calls[call] = local
            except Exception as exc:
                send(("failed", call, f"{type(exc).__name__}: {exc}"))
        elif op == "cancel":
            local_call = calls.pop(msg[1], None)
            if local_call is not None:
                group.cancel(local_call)
        elif op == "ping":
            send(("pong", msg[1]))
        elif op == "reload":
            _, token, path = msg
            try:
                group.reload(path)
                send(("reloaded", token, None, group.offered()))
            except Exception as exc:  # reported to the caller, the group keeps its charts
                send(("reloaded", token, f"{type(exc).__name__}: {exc}", group.offered()))
        elif op == "stop":
            break
    for local_call in calls.values():
        group.cancel(local_call)


class RemoteGroup:
    """A group in its own process, started by :meth:`start`.

    Args:
        name: the group's name, as remote substates refer to it.
        files: chart files the child loads (the first one's ``profiles`` are used).
        modules: importable modules with a ``register(extensions)`` function that
            registers the group's behaviours and functions.
        profile: the profile the child selects.
    """

    def __init__(
        self,
        name: str,
        files: Iterable[str | Path],
        *,
        modules: Iterable[str] = (),
        profile: str | None = None,
    ) -> None:
        self.name = name
        self.files = [str(Path(f).resolve()) for f in files]
        self.modules = list(modules)
        self.profile = profile
        self._ctx = multiprocessing.get_context("spawn")
        self._process: Any = None
        self._conn: Connection | None = None
        self._send_lock = threading.Lock()
        self._pending: dict[int, tuple[Callable[[str, Mapping[str, Any]], None], Callable[[str], None]]] = {}
        self._plock = threading.Lock()
        self._ids = itertools.count(1)
        self._reader: threading.Thread | None = None
        self._offered: tuple[str, ...] = ()
        self._alive = False
        self._pongs: dict[int, threading.Event] = {}
        self._replies: dict[int, tuple[Any, ...]] = {}

    @property
    def pid(self) -> int | None:
        return self._process.pid if self._process is not None else None

    @property
    def alive(self) -> bool:
        return self._alive

    def offered(self) -> tuple[str, ...]:
        return self._offered

    def start(self, timeout: float = 30.0) -> RemoteGroup:
        """Start the process and wait until it offers its states."""
        parent, child = self._ctx.Pipe(duplex=True)
        self._process = self._ctx.Process(
            target=serve_group,
            args=(child, self.name, self.files, self.modules, self.profile),
            name=f"statechart-group-{self.name}",
            daemon=True,
        )
        self._process.start()
        child.close()
        self._conn = parent
        if not parent.poll(timeout):
            self._process.kill()
            raise RemoteGroupError(f"remote group {self.name!r} did not start within {timeout} s")
        try:
            msg = parent.recv()
        except EOFError as exc:
            raise RemoteGroupError(f"remote group {self.name!r} died while starting") from exc
        if msg[0] == "error":
            self._process.join(5)
            raise RemoteGroupError(f"remote group {self.name!r} failed to start: {msg[1]}")
        self._offered = tuple(msg[1])
        self._alive = True
        self._reader = threading.Thread(target=self._read, name=f"remote-{self.name}", daemon=True)
        self._reader.start()
        return self

    def _send(self, msg: tuple[Any, ...]) -> None:
        conn = self._conn
        if conn is None or not self._alive:
            raise RemoteGroupError(f"remote group {self.name!r} is not running")
        with self._send_lock:
            conn.send(msg)

    def enter(
        self,
        state: str,
        inputs: Mapping[str, Any],
        on_done: Callable[[str, Mapping[str, Any]], None],
        on_failure: Callable[[str], None],
    ) -> int:
        if state not in self._offered:
            raise RemoteGroupError(
                f"remote group {self.name!r} does not offer state {state!r} "
                f"(offered: {', '.join(self._offered)})"
            )
        call = next(self._ids)
        with self._plock:
            self._pending[call] = (on_done, on_failure)
        try:
            self._send(("enter", call, state, dict(inputs)))
        except (OSError, RemoteGroupError) as exc:
            with self._plock:
                self._pending.pop(call, None)
            raise RemoteGroupError(f"remote group {self.name!r}: cannot send: {exc}") from exc
        return call

    def cancel(self, call: int) -> None:
        with self._plock:
            known = self._pending.pop(call, None)
        if known is not None and self._alive:
            with contextlib.suppress(OSError, RemoteGroupError):
                self._send(("cancel", call))

    def ping(self, timeout: float = 1.0) -> bool:
        """One round trip through the child process (for latency measurements)."""
        token = next(self._ids)
        ev = threading.Event()
        self._pongs[token] = ev
        self._send(("ping", token))
        ok = ev.wait(timeout)
        self._pongs.pop(token, None)
        return ok

    def reload(self, path: str | Path, timeout: float = 10.0) -> None:
        """Load an edited chart file again inside the running group.

        States already running keep their version; later entries use the new one. On a
        load error the group keeps what it had and :class:`RemoteGroupError` carries the
        child's message.
        """
        token = next(self._ids)
        ev = threading.Event()
        self._pongs[token] = ev
        self._send(("reload", token, str(Path(path).resolve())))
        if not ev.wait(timeout):
            self._pongs.pop(token, None)
            raise RemoteGroupError(f"remote group {self.name!r} did not answer the reload within {timeout} s")
        self._pongs.pop(token, None)
        _, _, error, offered = self._replies.pop(token)
        self._offered = tuple(offered)
        if error is not None:
            raise RemoteGroupError(f"remote group {self.name!r} could not reload {path}: {error}")

    def _read(self) -> None:
        conn = self._conn
        assert conn is not None
        sentinel = self._process.sentinel
        reason = "connection closed"
        while True:
            ready = wait([conn, sentinel])
            if conn in ready:
                try:
                    msg = conn.recv()
                except (EOFError, OSError):
                    reason = "connection closed"
                    break
                self._dispatch(msg)
                continue
            if sentinel in ready:
                # drain what the child managed to send before it ended
                try:
                    while conn.poll():
                        self._dispatch(conn.recv())
                except (EOFError, OSError):
                    pass
                break
        self._alive = False
        self._process.join(1.0)
        code = self._process.exitcode
        if code is not None and code < 0:
            reason = f"process {self._process.pid} killed by signal {-code}"
        elif code is not None:
            reason = f"process {self._process.pid} exited with status {code}"
        with self._plock:
            pending = list(self._pending.values())
            self._pending.clear()
        if pending:
            logger.warning(
                "remote group %s died (%s); %d remote states fail", self.name, reason, len(pending)
            )
        for _, on_failure in pending:
            on_failure(f"remote group {self.name!r} died: {reason}")

    def _dispatch(self, msg: tuple[Any, ...]) -> None:
        op = msg[0]
        if op in ("pong", "reloaded"):
            if op == "reloaded":
                self._replies[msg[1]] = msg
            ev = self._pongs.get(msg[1])
            if ev is not None:
                ev.set()
            return
        with self._plock:
            cbs = self._pending.pop(msg[1], None)
        if cbs is None:
            return
        if op == "done":
            cbs[0](msg[2], msg[3])
        elif op == "failed":
            cbs[1](msg[2])

    def stop(self, timeout: float = 5.0) -> None:
        """Ask the process to end and wait for it (killed after ``timeout`` [s])."""
        if self._process is None:
            return
        if self._alive:
            with contextlib.suppress(OSError, RemoteGroupError):
                self._send(("stop",))
        self._process.join(timeout)
        if self._process.is_alive():
            self._process.kill()
            self._process.join(timeout)
        if self._reader is not None:
            self._reader.join(timeout)
        if self._conn is not None:
            self._conn.close()

    def __enter__(self) -> RemoteGroup:
        return self.start() if self._process is None else self

    def __exit__(self, *exc: object) -> None:
        self.stop()
