"""A statechart clock on the robot's time, so that chart timers run on simulated seconds."""

from __future__ import annotations

import heapq
import itertools
import threading
from collections.abc import Callable

from skills.interface import RobotInterface
from skills.statechart.clock import TimerHandle

__all__ = ["RobotClock"]


class RobotClock:
    """:class:`skills.statechart.clock.Clock` reading ``robot.now()``.

    Timers are due in robot time; :meth:`fire_due` (called by the skill runner while it
    waits) runs those whose time has come.
    """

    def __init__(self, robot: RobotInterface) -> None:
        self._robot = robot
        self._timers: list[tuple[float, int, TimerHandle, Callable[[], None]]] = []
        self._count = itertools.count()
        self._lock = threading.Lock()

    def now(self) -> float:
        return self._robot.now()

    def call_later(self, delay: float, callback: Callable[[], None]) -> TimerHandle:
        due = self.now() + delay
        handle = TimerHandle(due, callback)
        with self._lock:
            heapq.heappush(self._timers, (due, next(self._count), handle, callback))
        return handle

    def fire_due(self) -> int:
        """Run every timer that is due and not cancelled; returns how many ran."""
        now = self.now()
        due = []
        with self._lock:
            while self._timers and self._timers[0][0] <= now:
                due.append(heapq.heappop(self._timers))
        n = 0
        for _, _, handle, callback in due:
            if not handle.cancelled:
                callback()
                n += 1
        return n
