"""Whether a scenario's world could stand: nothing built inside anything else.

The schema and the references say a scenario is well formed; these checks say the world
it describes is possible. A simulator would build an impossible one anyway, and the run
would fail far from the line that caused it (a robot started inside the sideboard is
pushed out by the contact solver, or sticks). Each check names the entry and its line.
"""

from __future__ import annotations

import math

from knowledge.errors import ScenarioError
from knowledge.geometry import Footprint, footprints_overlap
from knowledge.scenario.model import FurnitureSpec, Source, WorldSpec, floor_footprints

__all__ = ["SAME_SPOT", "check_world"]

#: [m] two objects on one support whose centres are nearer than this stand in one spot
SAME_SPOT = 0.02


def _fail(source: Source | None, file: str, message: str) -> ScenarioError:
    return ScenarioError(source.file if source else file, message, line=source.line if source else None)


def _whole(f: FurnitureSpec) -> Footprint:
    return (f.position, f.yaw, (f.size[0] / 2, f.size[1] / 2))


def _inside(point: tuple[float, float], f: FurnitureSpec) -> bool:
    """Whether ``point`` (x, y) lies on what of ``f`` stands on the floor."""
    return any(footprints_overlap((point, 0.0, (0.0, 0.0)), fp, -1e-9) for fp in floor_footprints(f))


def check_world(world: WorldSpec, file: str) -> None:
    """Raise :class:`ScenarioError` for the first impossible thing in ``world``: two pieces
    of furniture overlapping, a stand pose or an agent inside a piece of furniture, or two
    objects in one spot on one support."""
    furniture = list(world.furniture)
    for i, a in enumerate(furniture):
        for b in furniture[i + 1 :]:
            if footprints_overlap(_whole(a), _whole(b), -1e-6):  # touching is allowed
                raise _fail(b.source, file, f"furniture {b.name!r} overlaps {a.name!r} on the floor")
    for loc in world.locations:
        if loc.stand_at is None:
            continue
        point = (loc.stand_at[0], loc.stand_at[1])
        for f in furniture:
            if _inside(point, f):
                raise _fail(
                    loc.source,
                    file,
                    f"location {loc.name!r}: its stand_at {point} lies inside furniture {f.name!r}",
                )
    for agent in world.agents:
        if agent.pose is None:
            continue  # at a landmark: its stand_at is checked above
        point = (agent.pose[0], agent.pose[1])
        for f in furniture:
            if _inside(point, f):
                raise _fail(agent.source, file, f"agent {agent.name!r} starts inside furniture {f.name!r}")
    objects = list(world.objects)
    for i, first in enumerate(objects):
        for second in objects[i + 1 :]:
            apart = math.dist(first.xy, second.xy)
            if first.on == second.on and apart < SAME_SPOT:
                raise _fail(
                    second.source,
                    file,
                    f"objects {first.name!r} and {second.name!r} stand in one spot on {first.on!r} "
                    f"({apart * 100:.1f} cm apart)",
                )
