"""Every place an object was ever seen: the raw material of common places.

Observations are kept, never summarised in place: clustering parameters may change, and
the clusters are cheap to recompute from the points (:mod:`knowledge.longterm.common_places`).
"""

from __future__ import annotations

import math
import sqlite3
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from knowledge.geometry import check_position
from knowledge.longterm.errors import ObservationError

__all__ = ["Observation", "insert_observations", "make_observation", "select_observations"]


@dataclass(frozen=True)
class Observation:
    """One sighting: ``instance`` of ``class_name`` seen at ``position`` [m] at ``time`` [s]."""

    class_name: str
    instance: str
    position: tuple[float, float, float]
    time: float


def make_observation(class_name: str, instance: str, position: Any, time: float) -> Observation:
    """Validate and build an observation.

    Raises:
        ObservationError: empty class or instance name, or a non-finite time.
        InvalidPose: the position is not three finite numbers.
    """
    for what, value in (("class name", class_name), ("instance name", instance)):
        if not isinstance(value, str) or not value.strip():
            raise ObservationError(f"observation {what} must be a non-empty string, got {value!r}")
    p = _position(position, instance)
    try:
        t = float(time)
    except (TypeError, ValueError):
        raise ObservationError(f"observation of {instance!r}: time {time!r} is not a number") from None
    if not math.isfinite(t):
        raise ObservationError(f"observation of {instance!r}: time {time!r} must be finite")
    return Observation(class_name, instance, p, t)


def _position(position: Any, instance: str) -> tuple[float, float, float]:
    # Fast path for the common case (three plain numbers); check_position for the rest,
    # so that errors read the same as everywhere else in memory.
    if isinstance(position, tuple | list) and len(position) == 3:
        try:
            x, y, z = (float(v) for v in position)
        except (TypeError, ValueError):
            pass
        else:
            if math.isfinite(x) and math.isfinite(y) and math.isfinite(z):
                return (x, y, z)
    p = check_position(position, f"observation of {instance!r} position")
    return (float(p[0]), float(p[1]), float(p[2]))


def insert_observations(conn: sqlite3.Connection, observations: Iterable[Observation]) -> int:
    """Append observations inside the caller's transaction; returns how many were written."""
    count = 0

    def rows() -> Iterable[tuple[str, str, float, float, float, float]]:
        nonlocal count
        for o in observations:
            count += 1
            yield (o.class_name, o.instance, *o.position, o.time)

    conn.executemany(
        "INSERT INTO observations (class_name, instance, x, y, z, time) VALUES (?, ?, ?, ?, ?, ?)", rows()
    )
    return count


def select_observations(
    conn: sqlite3.Connection, class_names: Sequence[str] | None = None
) -> list[Observation]:
    """Observations in the order they were recorded, optionally only of ``class_names``."""
    sql = "SELECT class_name, instance, x, y, z, time FROM observations"
    params: tuple[str, ...] = ()
    if class_names is not None:
        names = tuple(dict.fromkeys(class_names))
        if not names:
            return []
        sql += f" WHERE class_name IN ({', '.join('?' * len(names))})"
        params = names
    sql += " ORDER BY id"
    return [Observation(c, i, (x, y, z), t) for c, i, x, y, z, t in conn.execute(sql, params)]
