"""Run a planner call in a forked worker process that can be stopped at its deadline.

Fast Downward leaves ``output.sas`` behind when it is killed and starts subprocesses of its
own, so every call runs in a child process forked from this one (the
problem is inherited, nothing is pickled on the way in), in its own process group and
its own temporary directory. On timeout the whole group is killed, Fast Downward's
subprocesses included. Results come back through a pipe as plain tuples.
"""

from __future__ import annotations

import contextlib
import gc
import logging
import multiprocessing
import multiprocessing.connection
import os
import signal
import tempfile
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

__all__ = ["Worker", "start_worker", "wait_first"]

logger = logging.getLogger(__name__)

_CTX = multiprocessing.get_context("fork")


def _child(conn: Any, fn: Callable[[], Any]) -> None:
    with contextlib.suppress(OSError):
        os.setpgrp()
    try:
        with tempfile.TemporaryDirectory(prefix="taskexec-plan-") as tmp:
            os.chdir(tmp)
            result = ("ok", fn())
    except BaseException as exc:  # reported to the parent, which decides
        result = ("error", f"{type(exc).__name__}: {exc}\n{traceback.format_exc(limit=4)}")
    try:
        conn.send(result)
    finally:
        conn.close()
        os._exit(0)


@dataclass
class Worker:
    """A running planner call."""

    name: str
    process: Any
    conn: Any
    started: float

    def kill(self) -> None:
        """Stop the worker and every process it started.

        UP starts Fast Downward in a new session (``start_new_session=True``), out of the
        worker's process group, so the whole process tree is collected from ``/proc`` first.
        """
        pids = _descendants(self.process.pid)
        if self.process.is_alive():
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                self.process.kill()
        for pid in pids:
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(pid, signal.SIGKILL)
        self.process.join(timeout=1.0)
        self.conn.close()

    def receive(self) -> tuple[str, Any]:
        try:
            msg = self.conn.recv()
        except EOFError:
            msg = ("error", "worker exited without an answer")
        self.process.join(timeout=1.0)
        return msg


def _descendants(root: int) -> list[int]:
    """Every live descendant of process ``root`` (Linux ``/proc``; empty elsewhere)."""
    children: dict[int, list[int]] = {}
    try:
        entries = os.listdir("/proc")
    except OSError:
        return []
    for entry in entries:
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat", encoding="utf-8") as fh:
                stat = fh.read()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[-1].split()
        if len(fields) > 1:
            children.setdefault(int(fields[1]), []).append(int(entry))
    out: list[int] = []
    stack = [root]
    while stack:
        for child in children.get(stack.pop(), ()):
            out.append(child)
            stack.append(child)
    return out


def start_worker(name: str, fn: Callable[[], Any]) -> Worker:
    """Fork a worker that runs ``fn()`` and sends back its result."""
    parent, child = _CTX.Pipe(duplex=False)
    proc = _CTX.Process(target=_child, args=(child, fn), daemon=True)
    gc.freeze()  # the child's collector leaves the inherited objects alone: fewer page copies
    try:
        proc.start()
    finally:
        gc.unfreeze()  # the parent collects as before
    child.close()
    return Worker(name, proc, parent, time.perf_counter())


def wait_first(workers: Sequence[Worker], deadline: float) -> Worker | None:
    """The first worker with an answer before ``deadline`` (perf_counter), or None."""
    remaining = deadline - time.perf_counter()
    if remaining <= 0 or not workers:
        return None
    ready = multiprocessing.connection.wait([w.conn for w in workers], timeout=remaining)
    for w in workers:
        if w.conn in ready:
            return w
    return None
