"""Run a planner call in a forked worker process that can be stopped at its deadline.

UP's pyperplan engine ignores ``timeout`` and Fast Downward leaves ``output.sas`` behind
when it is killed, so every call runs in a child process forked from this one (the
problem is inherited, nothing is pickled on the way in), in its own process group and
its own temporary directory. On timeout the whole group is killed, Fast Downward's
subprocesses included. Results come back through a pipe as plain tuples.
"""

from __future__ import annotations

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
    try:
        os.setpgrp()
    except OSError:
        pass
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
        """Stop the worker and every process it started."""
        if self.process.is_alive():
            try:
                os.killpg(self.process.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                self.process.kill()
        self.process.join(timeout=1.0)
        self.conn.close()

    def receive(self) -> tuple[str, Any]:
        try:
            msg = self.conn.recv()
        except EOFError:
            msg = ("error", "worker exited without an answer")
        self.process.join(timeout=1.0)
        return msg  # type: ignore[no-any-return]


def start_worker(name: str, fn: Callable[[], Any]) -> Worker:
    """Fork a worker that runs ``fn()`` and sends back its result."""
    gc.freeze()  # objects that exist now are not touched by the child's GC: fewer page copies
    parent, child = _CTX.Pipe(duplex=False)
    proc = _CTX.Process(target=_child, args=(child, fn), daemon=True)
    proc.start()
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
