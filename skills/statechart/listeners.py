"""Typed meta-events of a running chart, and listeners built on them.

:meth:`Interpreter.attach` feeds every listener the same :class:`MetaEvent` stream:
states entered and exited (exit or break), transitions taken with their mapped
parameters, events received and dropped, conditions fired, failures and the end of the
chart. Tracing (:class:`JsonLinesTrace`, :class:`LoggingListener`), test recorders
(:class:`Recorder`) and replay (:func:`replay_configuration`) all build on these.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable, Iterable, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import IO, Any, ClassVar

__all__ = [
    "ChartFinished",
    "ConditionFired",
    "EventDropped",
    "EventReceived",
    "JsonLinesTrace",
    "Listener",
    "LoggingListener",
    "MetaEvent",
    "Recorder",
    "StateEntered",
    "StateExited",
    "StateFailed",
    "TransitionTaken",
    "read_trace",
    "replay_configuration",
]

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class MetaEvent:
    """Base of every meta-event; ``time`` is the interpreter clock's time [s]."""

    time: float
    kind: ClassVar[str] = "meta"

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["kind"] = self.kind
        return d


@dataclass(frozen=True)
class StateEntered(MetaEvent):
    path: str = ""
    state: str = ""
    inputs: Mapping[str, Any] = field(default_factory=dict)
    activation: int = 0
    kind: ClassVar[str] = "state_entered"


@dataclass(frozen=True)
class StateExited(MetaEvent):
    path: str = ""
    reason: str = "exit"  # "exit" | "break"
    activation: int = 0
    outputs: Mapping[str, Any] = field(default_factory=dict)
    kind: ClassVar[str] = "state_exited"


@dataclass(frozen=True)
class TransitionTaken(MetaEvent):
    event: str = ""
    source: str = ""
    target: str = ""
    parameters: Mapping[str, Any] = field(default_factory=dict)
    payload: Mapping[str, Any] = field(default_factory=dict)
    kind: ClassVar[str] = "transition_taken"


@dataclass(frozen=True)
class EventReceived(MetaEvent):
    """An event sent from outside the interpreter's own processing (user, timer, observer)."""

    event: str = ""
    target: str | None = None
    payload: Mapping[str, Any] = field(default_factory=dict)
    kind: ClassVar[str] = "event_received"


@dataclass(frozen=True)
class EventDropped(MetaEvent):
    event: str = ""
    target: str | None = None
    reason: str = ""
    kind: ClassVar[str] = "event_dropped"


@dataclass(frozen=True)
class ConditionFired(MetaEvent):
    event: str = ""
    path: str = ""
    condition: str = ""
    kind: ClassVar[str] = "condition_fired"


@dataclass(frozen=True)
class StateFailed(MetaEvent):
    path: str = ""
    phase: str = ""
    error: str = ""
    kind: ClassVar[str] = "state_failed"


@dataclass(frozen=True)
class ChartFinished(MetaEvent):
    chart: str = ""
    outcome: str = ""
    outputs: Mapping[str, Any] = field(default_factory=dict)
    kind: ClassVar[str] = "chart_finished"


Listener = Callable[[MetaEvent], Any]

_KINDS: dict[str, type[MetaEvent]] = {
    cls.kind: cls
    for cls in (
        StateEntered,
        StateExited,
        TransitionTaken,
        EventReceived,
        EventDropped,
        ConditionFired,
        StateFailed,
        ChartFinished,
    )
}


class Recorder:
    """Keeps every meta-event in a list (tests, coverage)."""

    def __init__(self) -> None:
        self.events: list[MetaEvent] = []

    def __call__(self, event: MetaEvent) -> None:
        self.events.append(event)

    def of(self, cls: type[MetaEvent]) -> list[Any]:
        """The recorded events of one class."""
        return [e for e in self.events if isinstance(e, cls)]

    def entered(self) -> list[str]:
        return [e.path for e in self.of(StateEntered)]

    def exited(self) -> list[tuple[str, str]]:
        return [(e.path, e.reason) for e in self.of(StateExited)]


def _jsonable(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    if hasattr(value, "tolist"):
        return value.tolist()
    if hasattr(value, "position") and hasattr(value, "orientation"):
        return {
            "position": _jsonable(list(value.position)),
            "orientation": _jsonable(list(value.orientation)),
        }
    return repr(value)


class JsonLinesTrace:
    """Writes each meta-event as one JSON object per line (to a stream or a file)."""

    def __init__(self, target: IO[str] | Path | str) -> None:
        if isinstance(target, (str, Path)):
            self._stream: IO[str] = open(target, "a", encoding="utf-8")  # noqa: SIM115 - closed in close()
            self._owned = True
        else:
            self._stream = target
            self._owned = False

    def __call__(self, event: MetaEvent) -> None:
        self._stream.write(json.dumps(_jsonable(event.to_dict()), sort_keys=True) + "\n")

    def close(self) -> None:
        if self._owned:
            self._stream.close()


class LoggingListener:
    """Logs every transition (INFO) and every other meta-event (DEBUG) through ``logging``."""

    def __init__(self, log: logging.Logger | None = None) -> None:
        self._log = log or logger

    def __call__(self, event: MetaEvent) -> None:
        if isinstance(event, TransitionTaken):
            self._log.info(
                "t=%.3f %s --%s--> %s %s",
                event.time,
                event.source,
                event.event,
                event.target,
                dict(event.parameters),
            )
        elif isinstance(event, (StateFailed, EventDropped)):
            self._log.warning("t=%.3f %s", event.time, event.to_dict())
        elif self._log.isEnabledFor(logging.DEBUG):
            self._log.debug("t=%.3f %s", event.time, event.to_dict())


def read_trace(lines: Iterable[str]) -> list[dict[str, Any]]:
    """Parse JSON-lines trace records (blank lines skipped)."""
    return [json.loads(line) for line in lines if line.strip()]


def replay_configuration(records: Iterable[MetaEvent | Mapping[str, Any]]) -> tuple[str, ...]:
    """The active configuration a trace leads to: entered states minus exited ones, in
    entry order. Works on meta-events and on parsed JSON-lines records alike."""
    active: dict[int, str] = {}
    for rec in records:
        d = rec.to_dict() if isinstance(rec, MetaEvent) else rec
        if d["kind"] == StateEntered.kind:
            active[int(d["activation"])] = str(d["path"])
        elif d["kind"] == StateExited.kind:
            active.pop(int(d["activation"]), None)
    return tuple(active.values())


def from_dict(record: Mapping[str, Any]) -> MetaEvent:
    """Rebuild a meta-event from a parsed trace record."""
    cls = _KINDS[str(record["kind"])]
    kwargs = {k: v for k, v in record.items() if k != "kind"}
    return cls(**kwargs)
