"""Exceptions of the simulator: bad names, bad scenes, impossible motions, bad fault specs.

Every error derives from :class:`knowledge.errors.TaskexecError` so that the command line
reports it in one line; messages name the bad input and what would have been valid.
"""

from __future__ import annotations

from collections.abc import Iterable

from knowledge.errors import InternalError, TaskexecError, close_matches

__all__ = [
    "ControlError",
    "FaultError",
    "RenderError",
    "SceneError",
    "SimError",
    "UnknownGeometryKind",
    "UnknownSimEntity",
]


class SimError(TaskexecError):
    """Something given to the simulator is not valid."""


class SceneError(SimError):
    """A world description that cannot be built into a MuJoCo model."""


class UnknownSimEntity(SimError):
    """A name (object, hand, door, location, camera, fault) that the simulated world lacks."""

    def __init__(self, name: str, kind: str, known: Iterable[str] = ()) -> None:
        self.name = name
        self.kind = kind
        known = sorted(known)
        matches = close_matches(name, known)
        hint = f"; did you mean {', '.join(repr(m) for m in matches)}?" if matches else ""
        listing = f" (known: {', '.join(known)})" if known and len(known) <= 30 else ""
        super().__init__(f"no {kind} named {name!r} in the simulated world{hint}{listing}")


class ControlError(SimError):
    """A motion request that cannot be executed (target out of reach, bad argument)."""


class FaultError(SimError):
    """A fault specification with an unknown name, trigger or parameter."""


class RenderError(SimError, InternalError):
    """Offscreen rendering is not available or was asked for something impossible."""


class UnknownGeometryKind(SimError, InternalError, ValueError):
    """An object geometry of a kind the body builder has no shape for (a bug: the geometry
    tables made a kind that :func:`sim.objects.add_object_geoms` does not build)."""
