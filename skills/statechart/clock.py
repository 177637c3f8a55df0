"""Injected time: the interpreter never reads the wall clock itself.

A :class:`Clock` tells the time and schedules callbacks (timers). :class:`SimulatedClock`
advances only when told (tests, simulation time); :class:`WallClock` follows
``time.monotonic`` and runs due callbacks on one scheduler thread.
"""

from __future__ import annotations

import heapq
import itertools
import logging
import threading
import time
from collections.abc import Callable
from typing import Protocol, runtime_checkable

from skills.statechart.errors import ClockWentBack

__all__ = ["Clock", "SimulatedClock", "TimerHandle", "WallClock"]

logger = logging.getLogger(__name__)


class TimerHandle:
    """A scheduled callback; :meth:`cancel` stops it if it has not run yet."""

    __slots__ = ("_cancelled", "callback", "due")

    def __init__(self, due: float, callback: Callable[[], None]) -> None:
        self.due = due
        self.callback = callback
        self._cancelled = False

    def cancel(self) -> None:
        self._cancelled = True

    @property
    def cancelled(self) -> bool:
        return self._cancelled


@runtime_checkable
class Clock(Protocol):
    """What the interpreter needs from time."""

    def now(self) -> float:
        """The current time [s]."""
        ...

    def call_later(self, delay: float, callback: Callable[[], None]) -> TimerHandle:
        """Run ``callback`` once, ``delay`` seconds from now; returns a cancellable handle."""
        ...


class SimulatedClock:
    """A clock that moves only through :meth:`advance` or :meth:`set_time`.

    Due callbacks run in the thread that advances the clock, in order of their due time.
    """

    def __init__(self, start: float = 0.0) -> None:
        self._time = float(start)
        self._queue: list[tuple[float, int, TimerHandle]] = []
        self._seq = itertools.count()
        self._lock = threading.Lock()

    def now(self) -> float:
        return self._time

    def call_later(self, delay: float, callback: Callable[[], None]) -> TimerHandle:
        handle = TimerHandle(self._time + max(0.0, float(delay)), callback)
        with self._lock:
            heapq.heappush(self._queue, (handle.due, next(self._seq), handle))
        return handle

    def advance(self, seconds: float) -> None:
        """Move time forward by ``seconds`` [s], running every callback that becomes due."""
        if seconds < 0:
            raise ClockWentBack(f"a simulated clock cannot go back in time (advance by {seconds})")
        self.set_time(self._time + seconds)

    def set_time(self, t: float) -> None:
        """Move time forward to ``t`` [s], running due callbacks in order."""
        if t < self._time:
            raise ClockWentBack(f"a simulated clock cannot go back in time ({t} < {self._time})")
        while True:
            with self._lock:
                if not self._queue or self._queue[0][0] > t:
                    break
                due, _, handle = heapq.heappop(self._queue)
            self._time = max(self._time, due)
            if not handle.cancelled:
                handle.callback()
        self._time = t

    @property
    def pending(self) -> int:
        """Number of scheduled callbacks not yet run or cancelled."""
        with self._lock:
            return sum(1 for _, _, h in self._queue if not h.cancelled)


class WallClock:
    """Monotonic wall time; callbacks run on one daemon scheduler thread started lazily."""

    def __init__(self) -> None:
        self._queue: list[tuple[float, int, TimerHandle]] = []
        self._seq = itertools.count()
        self._cv = threading.Condition()
        self._thread: threading.Thread | None = None

    def now(self) -> float:
        return time.monotonic()

    def call_later(self, delay: float, callback: Callable[[], None]) -> TimerHandle:
        handle = TimerHandle(time.monotonic() + max(0.0, float(delay)), callback)
        with self._cv:
            heapq.heappush(self._queue, (handle.due, next(self._seq), handle))
            if self._thread is None:
                self._thread = threading.Thread(target=self._loop, name="statechart-clock", daemon=True)
                self._thread.start()
            self._cv.notify()
        return handle

    def _loop(self) -> None:
        while True:
            with self._cv:
                while not self._queue:
                    self._cv.wait()
                due, _, handle = self._queue[0]
                delay = due - time.monotonic()
                if delay > 0:
                    self._cv.wait(delay)
                    continue
                heapq.heappop(self._queue)
            if handle.cancelled:
                continue
            try:
                handle.callback()
            except Exception:  # a timer callback must not kill the scheduler
                logger.exception("timer callback failed")
