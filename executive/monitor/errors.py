"""Exceptions of the task execution monitor."""

from __future__ import annotations

from executive.errors import ExecutiveError
from knowledge.errors import InternalError

__all__ = ["InvalidExecution", "InvalidMonitorConfig", "MonitorBusy", "MonitorError"]


class MonitorError(ExecutiveError):
    """The monitor was asked to do something it cannot do."""


class InvalidMonitorConfig(MonitorError):
    """A monitor setting out of range (names the setting and the valid range)."""

    def __init__(self, setting: str, value: object, valid: str) -> None:
        self.setting = setting
        super().__init__(f"monitor setting {setting}={value!r} is invalid; valid: {valid}")


class MonitorBusy(MonitorError):
    """A request was started while another one is still running on the same monitor."""

    def __init__(self) -> None:
        super().__init__("the robot is still working on a request; say 'stop' first or wait until it is done")


class InvalidExecution(MonitorError, InternalError, ValueError):
    """A step executor's report with an outcome no executor may report, or a negative
    duration (a bug of the executor)."""
